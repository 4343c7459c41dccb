//! Invariants of the Fossen building blocks, checked on random inputs (proptest):
//! R_zyx in SO(3), Coriolis matrices that do no work, kinetic energy conserved in an ideal
//! fluid, restoring forces that vanish when W = B and r_g = r_b, and the system
//! transformation H(r) with H(r)^-1 = H(-r).

use approx::assert_relative_eq;
use fathom_model::coriolis::m2c;
use fathom_model::integrators::rk4_step;
use fathom_model::kinematics::{quaternion, rzyx, skew};
use fathom_model::restoring::g_eta;
use fathom_model::rigid_body::{c_rb_from_cg, hmtrx, m_rb, m_rb_from_cg};
use fathom_model::{ModelError, NpsAuv2, Remus100, Vehicle};
use nalgebra::{Matrix3, Vector3, Vector4, Vector6};
use proptest::prelude::*;

fn angle() -> impl Strategy<Value = f64> {
    -std::f64::consts::PI..std::f64::consts::PI
}

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn vec6(r: f64) -> impl Strategy<Value = Vector6<f64>> {
    (vec3(r), vec3(r)).prop_map(|(a, b)| Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn rzyx_is_orthonormal_with_unit_determinant(phi in angle(), theta in angle(), psi in angle()) {
        let r = rzyx(phi, theta, psi);
        let err = (r.transpose() * r - Matrix3::identity()).abs().max();
        prop_assert!(err < 1e-14, "|R^T R - I| = {err:e}");
        prop_assert!((r.determinant() - 1.0).abs() < 1e-14, "det R = {}", r.determinant());
    }

    #[test]
    fn quaternion_rotation_equals_rzyx(phi in angle(), theta in -1.5f64..1.5, psi in angle()) {
        let q = quaternion::from_euler(phi, theta, psi);
        let err = (quaternion::rquat(&q) - rzyx(phi, theta, psi)).abs().max();
        prop_assert!(err < 1e-14, "|R(q) - R_zyx| = {err:e}");
        let (a, b, c) = quaternion::to_euler(&q);
        prop_assert!((rzyx(a, b, c) - rzyx(phi, theta, psi)).abs().max() < 1e-12);
    }

    #[test]
    fn rigid_body_coriolis_does_no_work(nu in vec6(3.0), r_g in vec3(0.5), m in 1.0f64..1e4) {
        let i_g = Matrix3::from_diagonal(&Vector3::new(0.2 * m, 1.1 * m, 1.3 * m));
        let c = c_rb_from_cg(m, &r_g, &i_g, &nu.fixed_rows::<3>(3).into());
        let work = nu.dot(&(c * nu));
        let scale = m * nu.norm_squared() * (1.0 + nu.norm());
        prop_assert!(work.abs() <= 1e-12 * scale, "nu^T C_RB nu = {work:e}");
        // The Kirchhoff form of the same M_RB does no work either.
        let c2 = m2c(&m_rb_from_cg(m, &r_g, &i_g), &nu);
        prop_assert!(nu.dot(&(c2 * nu)).abs() <= 1e-12 * scale);
    }

    #[test]
    fn restoring_forces_vanish_when_neutral_and_cg_on_cb(
        phi in angle(), theta in angle(), w in 1.0f64..1e5, r in vec3(1.0)
    ) {
        let g = g_eta(w, w, phi, theta, &r, &r);
        prop_assert!(g.abs().max() <= 1e-12 * w, "g(eta) = {g}");
    }

    #[test]
    fn restoring_moment_opposes_a_roll_offset(phi in 0.01f64..1.5, bg in 0.001f64..0.5) {
        let g = g_eta(1000.0, 1000.0, phi, 0.0, &Vector3::new(0.0, 0.0, bg), &Vector3::zeros());
        // g enters as M nu_dot + ... + g = tau, so a restoring moment has g_K > 0 for phi > 0.
        prop_assert!(g[3] > 0.0, "g_K = {} at phi = {phi}", g[3]);
    }

    #[test]
    fn system_transformation_inverse_is_h_of_minus_r(r in vec3(2.0)) {
        let prod = hmtrx(&r) * hmtrx(&(-r));
        prop_assert!((prod - nalgebra::Matrix6::identity()).abs().max() < 1e-14);
    }

    #[test]
    fn skew_matrix_is_the_cross_product(a in vec3(10.0), b in vec3(10.0)) {
        prop_assert!((skew(&a) * b - a.cross(&b)).abs().max() < 1e-12);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// With damping, drag, restoring forces and inputs removed, the REMUS 100's
    /// `M nu_dot + C(nu) nu = 0` conserves `T = 1/2 nu^T M nu`; RK4 keeps it to its accuracy.
    #[test]
    fn kinetic_energy_is_conserved_in_an_ideal_fluid(nu0 in vec6(1.0)) {
        let auv = Remus100::default();
        let m = auv.mass_matrix();
        let m_lu = m.lu();
        let energy = |nu: &Vector6<f64>| 0.5 * nu.dot(&(m * nu));
        let mut f = |_t: f64, nu: &Vector6<f64>| -> Result<Vector6<f64>, ModelError> {
            Ok(-m_lu.solve(&(auv.coriolis(nu, nu) * nu)).expect("M invertible"))
        };
        let t0 = energy(&nu0);
        let mut nu = nu0;
        let h = 0.005;
        for k in 0..2000 {
            nu = rk4_step(&mut f, k as f64 * h, &nu, h).expect("finite");
        }
        let drift = (energy(&nu) - t0).abs() / t0.max(1e-12);
        prop_assert!(drift < 1e-7, "relative energy drift over 10 s: {drift:e}");
    }
}

#[test]
fn mass_matrices_are_symmetric_positive_definite() {
    for (name, m) in [
        ("nps-auv2", NpsAuv2::default().mass_matrix()),
        ("remus100", Remus100::default().mass_matrix()),
    ] {
        assert_relative_eq!(m, m.transpose(), epsilon = 1e-9 * m.abs().max());
        let eig = m.symmetric_eigenvalues();
        assert!(
            eig.iter().all(|&l| l > 0.0),
            "{name}: eigenvalues of M {eig}"
        );
    }
}

#[test]
fn m_rb_from_cg_is_the_parallel_axes_theorem() {
    let (m, r) = (30.0, Vector3::new(0.1, -0.05, 0.02));
    let i_g = Matrix3::from_diagonal(&Vector3::new(0.15, 2.3, 2.4));
    let s = skew(&r);
    let i_b = i_g - m * s * s;
    assert_relative_eq!(
        m_rb_from_cg(m, &r, &i_g),
        m_rb(m, &r, &i_b),
        epsilon = 1e-12
    );
}

#[test]
fn quaternion_kinematics_passes_through_the_euler_singularity() {
    // Pitch up at 1 rad/s for 2 s: theta passes +90 deg at t = pi/2. The quaternion form
    // integrates through it; its angle of rotation about y is exactly 2 rad at the end.
    let omega = Vector3::new(0.0, 1.0, 0.0);
    let mut q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    let mut f = |_t: f64, q: &Vector4<f64>| -> Result<Vector4<f64>, ModelError> {
        Ok(quaternion::q_dot(q, &omega))
    };
    let h = 0.001;
    for k in 0..2000 {
        q = quaternion::normalize(&rk4_step(&mut f, k as f64 * h, &q, h).expect("finite"));
    }
    assert_relative_eq!(
        q,
        Vector4::new(1f64.cos(), 0.0, 1f64.sin(), 0.0),
        epsilon = 1e-12
    );
}
