//! Each MSS oddity that fathom reproduces by default has a named correction; these tests
//! show what each one changes, and that the corrected physics is what it claims to be.

use fathom_model::crossflow::{BlockStrips, CrossflowPitchSign, block_strips};
use fathom_model::current::CurrentFrame;
use fathom_model::kinematics::EulerTrig;
use fathom_model::vehicles::remus100::{Remus100Command, Remus100State};
use fathom_model::{
    Current, NpsAuv2, NpsAuv2Corrections, NpsAuv2Params, Remus100, Remus100Corrections,
    Remus100Params, Vehicle,
};
use nalgebra::Vector3;

fn strips(pitch_sign: CrossflowPitchSign) -> BlockStrips {
    BlockStrips {
        length: 5.3,
        intervals: 10,
        cd_y: 0.5,
        cd_z: 0.6,
        height: 0.53,
        width: 0.53,
        rho: 1025.0,
        eps: 1e-6,
        pitch_sign,
    }
}

#[test]
fn consistent_crossflow_moment_is_the_moment_of_the_strip_forces() {
    let (v_r, w_r, q, r) = (0.05, 0.2, 0.05, 0.02);
    let s = strips(CrossflowPitchSign::Consistent);
    let tau = block_strips(&s, v_r, w_r, q, r);
    // Independent: the heave force of each strip and its moment M = -sum x dZ.
    let dx = s.length / 10.0;
    let mut moment = 0.0;
    let mut heave = 0.0;
    for i in 0..=10 {
        let x = -s.length / 2.0 + i as f64 * dx;
        let (vx, wx) = (v_r + x * r, w_r - x * q);
        let speed = (vx * vx + wx * wx).sqrt() + s.eps;
        let dz =
            -0.5 * s.rho * dx * (s.cd_y * s.height * vx * vx + s.cd_z * s.width * wx * wx) * wx
                / speed;
        heave += dz;
        moment -= x * dz;
    }
    assert!(
        (tau[2] - heave).abs() < 1e-9 * heave.abs(),
        "Z {} vs {heave}",
        tau[2]
    );
    assert!(
        (tau[4] - moment).abs() < 1e-9 * moment.abs(),
        "M {} vs {moment}",
        tau[4]
    );
    // MSS's integrand differs from it once both w_r and q are nonzero...
    let mss = block_strips(&strips(CrossflowPitchSign::Mss), v_r, w_r, q, r);
    assert!(
        (mss[4] - moment).abs() > 0.1 * moment.abs(),
        "MSS {} vs {moment}",
        mss[4]
    );
    // ...and agrees for pure pitching.
    let a = block_strips(&strips(CrossflowPitchSign::Mss), 0.0, 0.0, q, 0.0);
    let b = block_strips(&s, 0.0, 0.0, q, 0.0);
    assert!((a[4] - b[4]).abs() < 1e-12 * a[4].abs());
}

#[test]
fn exact_propeller_trims_at_the_analytic_speed() {
    let u0 = 1.2;
    let n_analytic = 60.0 * u0 / (2.0 * std::f64::consts::PI * 0.012);
    let exact = NpsAuv2::new(
        NpsAuv2Params {
            eps_prop: 0.0,
            ..NpsAuv2Params::default()
        },
        NpsAuv2Corrections::default(),
    )
    .expect("valid");
    let mss = NpsAuv2::default();
    let x = exact.state_at_speed(u0, 10.0);
    assert!((x[16] - n_analytic).abs() < 1e-9);
    let udot_exact = exact
        .xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)
        .expect("ok")[0];
    let udot_mss = mss
        .xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)
        .expect("ok")[0];
    assert!(
        udot_exact.abs() < 1e-15,
        "exact propeller: udot = {udot_exact:e} at n = u/a"
    );
    // MSS's 1e-10 leaves a residual surge force at the analytic trim speed.
    assert!(
        udot_mss.abs() > 1e3 * udot_exact.abs().max(1e-18),
        "MSS: udot = {udot_mss:e}"
    );
}

#[test]
fn remus100_speed_over_ground_correction_changes_surge_damping() {
    let mss = Remus100::default();
    let fixed = Remus100::new(
        Remus100Params::default(),
        Remus100Corrections {
            speed_over_ground_squared: true,
            ..Remus100Corrections::default()
        },
    )
    .expect("valid");
    let u = Remus100Command::new(0.0, 0.0, 0.0);
    let mut x = Remus100State::zeros();
    // At u = 1, v = 0: u^1 = u^2, so the two agree exactly.
    x[0] = 1.0;
    let a = mss.xdot(&x, &u, &Current::NONE).expect("ok");
    let b = fixed.xdot(&x, &u, &Current::NONE).expect("ok");
    assert!((a[0] - b[0]).abs() < 1e-15);
    // At u = 0.3 they differ, and the corrected damping is smaller (U_g = 0.3, not 0.548).
    x[0] = 0.3;
    let a = mss.xdot(&x, &u, &Current::NONE).expect("ok");
    let b = fixed.xdot(&x, &u, &Current::NONE).expect("ok");
    assert!(
        b[0] < a[0] && (a[0] - b[0]).abs() > 1e-4,
        "MSS {} vs corrected {}",
        a[0],
        b[0]
    );
    // Going astern: MSS's sqrt(u + v^2) is imaginary and refused; corrected is finite.
    x[0] = -0.5;
    assert!(mss.xdot(&x, &u, &Current::NONE).is_err());
    assert!(fixed.xdot(&x, &u, &Current::NONE).is_ok());
}

#[test]
fn remus100_uniform_density_changes_the_mass_by_1026_over_1025() {
    let mss = Remus100Params::default();
    let uniform = Remus100Params::default().with_uniform_density(1026.0);
    assert!(
        (mss.mass() - 31.9).abs() < 0.1,
        "MSS mass {} kg",
        mss.mass()
    );
    let ratio = uniform.mass() / mss.mass();
    assert!((ratio - 1026.0 / 1025.0).abs() < 1e-15, "ratio {ratio}");
    let a = Remus100::default();
    let b = Remus100::new(uniform, Remus100Corrections::default()).expect("valid");
    let mut x = Remus100State::zeros();
    x[0] = 1.5;
    x[1] = 0.2;
    let u = Remus100Command::new(0.1, 0.0, 1200.0);
    let da = a.xdot(&x, &u, &Current::NONE).expect("ok");
    let db = b.xdot(&x, &u, &Current::NONE).expect("ok");
    assert!(
        (da[1] - db[1]).abs() > 1e-6 * da[1].abs(),
        "sway: {} vs {}",
        da[1],
        db[1]
    );
}

#[test]
fn full_current_rotation_reduces_to_mss_when_level() {
    let c = Current {
        speed: 0.4,
        direction: 0.7,
        vertical: 0.0,
    };
    let omega = Vector3::new(0.01, -0.02, 0.05);
    let (a, da) = c.body(
        CurrentFrame::Mss,
        &EulerTrig::new(0.0, 0.0, 1.1),
        1.1,
        &omega,
    );
    let (b, db) = c.body(
        CurrentFrame::Full,
        &EulerTrig::new(0.0, 0.0, 1.1),
        1.1,
        &omega,
    );
    assert!((a - b).abs().max() < 1e-15);
    // With omega = (0, 0, r) the derivatives agree too.
    let yaw_only = Vector3::new(0.0, 0.0, 0.05);
    let (_, da2) = c.body(
        CurrentFrame::Mss,
        &EulerTrig::new(0.0, 0.0, 1.1),
        1.1,
        &yaw_only,
    );
    let (_, db2) = c.body(
        CurrentFrame::Full,
        &EulerTrig::new(0.0, 0.0, 1.1),
        1.1,
        &yaw_only,
    );
    assert!((da2 - db2).abs().max() < 1e-15);
    assert!(
        (da - db).abs().max() > 1e-6,
        "p and q terms are what MSS drops"
    );
    // Rolled 0.5 rad: the full rotation moves part of the current into heave.
    let (c_rolled, _) = c.body(
        CurrentFrame::Full,
        &EulerTrig::new(0.5, 0.0, 1.1),
        1.1,
        &omega,
    );
    assert!(c_rolled[2].abs() > 0.05, "w_c = {}", c_rolled[2]);
    // The horizontal speed is preserved by a rotation.
    assert!((c_rolled.fixed_rows::<3>(0).norm() - 0.4).abs() < 1e-14);
    let _ = NpsAuv2::NAME;
}
