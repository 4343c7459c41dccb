//! Linear models of the NPS AUV II built from its coefficients, as in the seed paper:
//! the exact analytic linearization (no simplification, to check the Jacobians against),
//! and the paper's steering (eq. 10-14) and diving (eq. 18-19) models with their
//! simplifications.

use nalgebra::{DMatrix, DVector, Matrix6, SMatrix, SVector};

use crate::Actuated;
use crate::linearize::{LinearModel, Linearization};
use crate::vehicles::nps_auv2::NpsAuv2;

/// Dimensional linear hydrodynamic derivatives of the NPS AUV II at a forward speed.
///
/// # Model
/// From the prime system (\[Fossen2021\] App. D.2) with `r_k = 1/2 rho L^k`:
/// `Y_v = r2 Y_v' u0`, `Y_r = r3 Y_r' u0`, `N_v = r3 N_v' u0`, `N_r = r4 N_r' u0`,
/// `Z_w = r2 Z_w' u0`, `Z_q = r3 Z_q' u0`, `M_w = r3 M_w' u0`, `M_q = r4 M_q' u0`,
/// `Y_delta = r2 Y_dr' u0^2`, `N_delta = r3 N_dr' u0^2`, `Z_delta = r2 Z_ds' u0^2`,
/// `M_delta = r3 M_ds' u0^2`, and the acceleration derivatives `Y_vdot = r3 Y_vdot'`,
/// `Y_rdot = r4 Y_rdot'`, `N_vdot = r4 N_vdot'`, `N_rdot = r5 N_rdot'`, `Z_wdot = r3 Z_wdot'`,
/// `Z_qdot = r4 Z_qdot'`, `M_wdot = r4 M_wdot'`, `M_qdot = r5 M_qdot'` (SI units).
/// The wake terms (`*_n`, times epsilon) are added with epsilon at the trim; MSS's epsilon
/// is -1.8e-9 there, so they are negligible but kept for exactness.
///
/// # Source
/// \[HealeyLienard1993\]; seed eq. 9 and 16; MSS `npsauv.m`.
#[expect(non_snake_case, reason = "SNAME notation")]
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(
    missing_docs,
    reason = "each field is the SNAME derivative of its name"
)]
pub struct LinearCoefficients {
    pub u0: f64,
    pub mass: f64,
    pub I_y: f64,
    pub I_z: f64,
    /// `W BG_z = W (z_g - z_b)` (N m), with W = B.
    pub W_BG: f64,
    pub X_u: f64,
    pub Y_v: f64,
    pub Y_p: f64,
    pub Y_r: f64,
    pub K_v: f64,
    pub K_p: f64,
    pub K_r: f64,
    pub N_v: f64,
    pub N_p: f64,
    pub N_r: f64,
    pub Z_w: f64,
    pub Z_q: f64,
    pub M_w: f64,
    pub M_q: f64,
    pub Y_vdot: f64,
    pub Y_rdot: f64,
    pub N_vdot: f64,
    pub N_rdot: f64,
    pub Z_wdot: f64,
    pub Z_qdot: f64,
    pub M_wdot: f64,
    pub M_qdot: f64,
    pub Y_dr: f64,
    pub K_dr: f64,
    pub N_dr: f64,
    pub Z_ds: f64,
    pub M_ds: f64,
    pub Z_db: f64,
    pub K_db: f64,
    pub M_db: f64,
}

impl NpsAuv2 {
    /// The dimensional linear derivatives at forward speed `u0` (m/s) and propeller speed
    /// `n_rpm` (which sets the wake factor epsilon).
    #[expect(non_snake_case, reason = "SNAME notation")]
    pub fn linear_coefficients(&self, u0: f64, n_rpm: f64) -> LinearCoefficients {
        let p = self.params();
        let l = p.length;
        let r = |k: i32| 0.5 * p.rho * l.powi(k);
        let (r2, r3, r4, r5) = (r(2), r(3), r(4), r(5));
        let mass = p.mass();
        let n_p = n_rpm / 60.0 * 2.0 * std::f64::consts::PI;
        // Trim states are inside the model's validity (u > 0, forward thrust); outside it
        // the wake terms are left out.
        let eps = self.propeller(u0, n_p).map_or(0.0, |(_, eps)| eps);
        // d/du of r2 u^2 C_d0 (|prop| prop - 1), prop = a n / (u + eps_prop)
        let prop = p.prop_advance * n_p / (u0 + p.eps_prop);
        let X_u = r2
            * p.prop_cd0
            * (2.0 * u0 * (prop.abs() * prop - 1.0)
                - u0 * u0 * 2.0 * prop.abs() * prop / (u0 + p.eps_prop));
        LinearCoefficients {
            u0,
            mass,
            I_y: p.i_y,
            I_z: p.i_z,
            W_BG: p.weight * p.z_g - p.buoyancy * p.z_b,
            X_u,
            Y_v: r2 * p.Y_v * u0,
            Y_p: r3 * p.Y_p * u0,
            Y_r: r3 * p.Y_r * u0,
            K_v: r3 * p.K_v * u0,
            K_p: r4 * p.K_p * u0 + r4 * p.K_p_n * u0 * eps,
            K_r: r4 * p.K_r * u0,
            N_v: r3 * p.N_v * u0,
            N_p: r4 * p.N_p * u0,
            N_r: r4 * p.N_r * u0,
            Z_w: r2 * p.Z_w * u0 + r2 * p.Z_w_n * u0 * eps,
            Z_q: r3 * p.Z_q * u0 + r3 * p.Z_q_n * u0 * eps,
            M_w: r3 * p.M_w * u0 + r3 * p.M_w_n * u0 * eps,
            M_q: r4 * p.M_q * u0 + r4 * p.M_q_n * u0 * eps,
            Y_vdot: r3 * p.Y_vdot,
            Y_rdot: r4 * p.Y_rdot,
            N_vdot: r4 * p.N_vdot,
            N_rdot: r5 * p.N_rdot,
            Z_wdot: r3 * p.Z_wdot,
            Z_qdot: r4 * p.Z_qdot,
            M_wdot: r4 * p.M_wdot,
            M_qdot: r5 * p.M_qdot,
            Y_dr: r2 * p.Y_dr * u0 * u0,
            K_dr: 0.0,
            N_dr: r3 * p.N_dr * u0 * u0,
            Z_ds: r2 * p.Z_ds * u0 * u0 + r2 * p.Z_ds_n * u0 * u0 * eps,
            M_ds: r3 * p.M_ds * u0 * u0 + r3 * p.M_ds_n * u0 * u0 * eps,
            Z_db: r2 * p.Z_db2 * u0 * u0,
            K_db: r3 * p.K_db2 * u0 * u0,
            M_db: r3 * p.M_db2 * u0 * u0,
        }
    }

    /// The exact linearization at straight-and-level trim, from the coefficients: the full
    /// mass matrix, every linear force derivative, the restoring terms and the kinematics,
    /// with no simplification. It must agree with the Jacobian route of
    /// [`crate::linearize::linearize`] to the finite-difference error.
    ///
    /// # Model
    /// `M nu_dot = (d tau / d nu) nu - (d g / d eta) eta + B_delta delta`,
    /// `eta_dot = J(0) nu + [u0 psi in y_dot, -u0 theta in z_dot]`.
    pub fn analytic_linearization(&self, u0: f64, n_rpm: f64) -> Linearization {
        let c = self.linear_coefficients(u0, n_rpm);
        let p = self.params();
        let m_inv = self.mass_matrix_inverse();
        // d tau / d nu, including the rigid-body Coriolis terms linearized at u0 (which
        // npsauv.m keeps in X_h .. N_h).
        let mut d = Matrix6::<f64>::zeros();
        d[(0, 0)] = c.X_u;
        d[(1, 1)] = c.Y_v;
        d[(1, 3)] = c.Y_p;
        d[(1, 5)] = c.Y_r - c.mass * u0;
        d[(2, 2)] = c.Z_w;
        d[(2, 4)] = c.Z_q - c.mass * u0;
        d[(3, 1)] = c.K_v;
        d[(3, 3)] = c.K_p;
        d[(3, 4)] = c.mass * p.y_g * u0;
        d[(3, 5)] = c.K_r + c.mass * p.z_g * u0;
        d[(4, 2)] = c.M_w;
        d[(4, 4)] = c.M_q - c.mass * p.x_g * u0;
        d[(5, 1)] = c.N_v;
        d[(5, 3)] = c.N_p;
        d[(5, 5)] = c.N_r - c.mass * p.x_g * u0;
        // d g / d eta at phi = theta = 0 ([Fossen2021] Eq. 4.6), columns x y z phi theta psi.
        let (w, b) = (p.weight, p.buoyancy);
        let xw = p.x_g * w - p.x_b * b;
        let yw = p.y_g * w - p.y_b * b;
        let zw = p.z_g * w - p.z_b * b;
        let mut g = Matrix6::<f64>::zeros();
        g[(0, 4)] = w - b;
        g[(1, 3)] = -(w - b);
        g[(3, 3)] = zw;
        g[(4, 4)] = zw;
        g[(5, 3)] = -xw;
        g[(5, 4)] = -yw;
        let mut bd = SMatrix::<f64, 6, 4>::zeros();
        bd[(1, 0)] = c.Y_dr;
        bd[(5, 0)] = c.N_dr;
        bd[(2, 1)] = c.Z_ds;
        bd[(4, 1)] = c.M_ds;
        for k in [2, 3] {
            bd[(2, k)] = c.Z_db;
            bd[(3, k)] = c.K_db;
            bd[(4, k)] = c.M_db;
        }
        let mut a = SMatrix::<f64, 12, 12>::zeros();
        a.fixed_view_mut::<6, 6>(0, 0).copy_from(&(m_inv * d));
        a.fixed_view_mut::<6, 6>(0, 6).copy_from(&(-(m_inv * g)));
        // Kinematics at phi = theta = psi = 0: eta_dot = J(eta) nu.
        for i in 0..6 {
            a[(6 + i, i)] = 1.0;
        }
        a[(7, 11)] = u0; // y_dot = ... + u sin(psi) cos(theta)
        a[(8, 10)] = -u0; // z_dot = -u sin(theta) + ...
        let bm = m_inv * bd;
        let mut bfull = DMatrix::zeros(12, 4);
        bfull.view_mut((0, 0), (6, 4)).copy_from(&bm);
        Linearization {
            vehicle: "nps-auv2",
            speed: u0,
            a,
            b: bfull,
            bn: SVector::zeros(),
            input_names: <NpsAuv2 as Actuated>::INPUT_NAMES,
            rudder: <NpsAuv2 as Actuated>::RUDDER,
            stern_plane: <NpsAuv2 as Actuated>::DIVING,
        }
    }

    /// The seed paper's steering model, eq. 10-14: states `[v r psi]`, rudder, output psi.
    ///
    /// # Model
    /// `[m - Y_vdot, 0; 0, I_z - N_rdot] [v_dot; r_dot] = [Y_v, Y_r - m u0; N_v, N_r] [v; r]
    /// + [Y_delta; N_delta] delta_r`, `psi_dot = r`.
    ///
    /// # Deviation from source
    /// As the paper's final assumption says, the cross-coupling mass terms `Y_rdot`, `N_vdot`
    /// are dropped (its eq. 11 still prints `-N_vdot`; both are dropped here, as the text
    /// says). Roll is left out, and the origin is taken at the CG (x_g = 0 for this vehicle).
    #[expect(non_snake_case, reason = "SNAME notation")]
    pub fn paper_steering(&self, u0: f64, n_rpm: f64) -> LinearModel {
        let c = self.linear_coefficients(u0, n_rpm);
        let m11 = c.mass - c.Y_vdot;
        let m22 = c.I_z - c.N_rdot;
        let (Y_r_m, N_r) = (c.Y_r - c.mass * u0, c.N_r);
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(3, 3, &[
            c.Y_v / m11, Y_r_m / m11, 0.0,
            c.N_v / m22, N_r / m22, 0.0,
            0.0, 1.0, 0.0,
        ]);
        let b = DVector::from_column_slice(&[c.Y_dr / m11, c.N_dr / m22, 0.0]);
        LinearModel {
            states: vec!["v", "r", "psi"],
            input: "delta_r",
            output: "psi",
            a,
            b,
            c: DVector::from_column_slice(&[0.0, 0.0, 1.0]),
        }
    }

    /// The seed paper's diving model, eq. 19: states `[q theta z]`, stern plane, output z.
    ///
    /// # Model
    /// `q_dot = (M_q q - W BG_z theta + M_delta delta_s) / (I_y - M_qdot)`, `theta_dot = q`,
    /// `z_dot = -u0 theta`.
    ///
    /// # Deviation from source
    /// Eq. 19 prints `M_q` in A(1,1) without the division by `(I_y - M_qdot)` that the other
    /// entries of the row have; the division is applied (DESIGN.md section 4). The heave
    /// velocity and its coupling (`Z_qdot`, `M_wdot`, `M_w`) are neglected as the paper does.
    pub fn paper_diving(&self, u0: f64, n_rpm: f64) -> LinearModel {
        let c = self.linear_coefficients(u0, n_rpm);
        let iy = c.I_y - c.M_qdot;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(3, 3, &[
            c.M_q / iy, -c.W_BG / iy, 0.0,
            1.0, 0.0, 0.0,
            0.0, -u0, 0.0,
        ]);
        LinearModel {
            states: vec!["q", "theta", "z"],
            input: "delta_s",
            output: "z",
            a,
            b: DVector::from_column_slice(&[c.M_ds / iy, 0.0, 0.0]),
            c: DVector::from_column_slice(&[0.0, 0.0, 1.0]),
        }
    }

    /// The seed paper's diving model with heave, eq. 18: states `[w q theta z]`.
    ///
    /// # Deviation from source
    /// Eq. 18 prints `Z_w` (not `-Z_w`) in N(1,1); the sign that follows from eq. 15-16 is
    /// used.
    pub fn paper_diving_with_heave(&self, u0: f64, n_rpm: f64) -> LinearModel {
        let c = self.linear_coefficients(u0, n_rpm);
        #[rustfmt::skip]
        let m = DMatrix::from_row_slice(4, 4, &[
            c.mass - c.Z_wdot, -c.Z_qdot, 0.0, 0.0,
            -c.M_wdot, c.I_y - c.M_qdot, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
        ]);
        #[rustfmt::skip]
        let n = DMatrix::from_row_slice(4, 4, &[
            -c.Z_w, c.mass * u0 - c.Z_q, 0.0, 0.0,
            -c.M_w, -c.M_q, c.W_BG, 0.0,
            0.0, -1.0, 0.0, 0.0,
            -1.0, 0.0, u0, 0.0,
        ]);
        let m_inv = m.try_inverse().expect("positive mass and inertia");
        let a = (-(&m_inv * n)).map(|v| v + 0.0); // + 0.0 turns -0 into 0
        let b = &m_inv * DVector::from_column_slice(&[c.Z_ds, c.M_ds, 0.0, 0.0]);
        LinearModel {
            states: vec!["w", "q", "theta", "z"],
            input: "delta_s",
            output: "z",
            a,
            b,
            c: DVector::from_column_slice(&[0.0, 0.0, 0.0, 1.0]),
        }
    }
}
