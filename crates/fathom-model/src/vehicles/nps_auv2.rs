//! NPS AUV II (Healey and Lienard 1993): 5.3 m long, 5443 kg, rudder, stern plane, two bow
//! planes and one propeller, with first-order actuator lag on all five channels.
//!
//! The equations and every number follow MSS `CRAFT/AUV/models/npsauv.m` (MIT licence,
//! blob `d875dd0d`), which this port reproduces to round-off; see `docs/MODEL.md`.

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::params::parameters;
use crate::actuator::{first_order_rate, sat};
use crate::crossflow::{BlockStrips, CrossflowPitchSign, block_strips};
use crate::current::CurrentFrame;
use crate::kinematics::{EulerTrig, eta_dot_trig};
use crate::restoring::g_eta_trig;
use crate::rigid_body::m_rb;
use crate::vehicle::{check_finite, require_positive};
use crate::vehicles::matlab_sign;
use crate::{Current, Eta, ModelError, Nu, Vehicle};

/// The 17-component state `[u v w p q r x y z phi theta psi delta_r delta_s delta_bp
/// delta_bs n_p_rpm]` (m/s, rad/s, m, rad, rpm).
pub type NpsAuv2State = SVector<f64, 17>;
/// The 5 commands `[delta_r_c delta_s_c delta_bp_c delta_bs_c n_c_rpm]` (rad, rpm).
pub type NpsAuv2Command = SVector<f64, 5>;

/// Index of the first actuator state (delta_r) in [`NpsAuv2State`].
pub const ACTUATOR_OFFSET: usize = 12;

parameters! {
    /// Parameters of the NPS AUV II: geometry, mass, actuators and the nondimensional
    /// hydrodynamic derivatives (prime system, \[Fossen2021\] App. D.2, scaled by L and rho).
    ///
    /// Every default is the value of MSS `npsauv.m`, which takes them from
    /// \[HealeyLienard1993\]. Scene files override any field by its name.
    #[expect(non_snake_case, reason = "SNAME notation")]
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct NpsAuv2Params {
        /// Hull length L (m).
        pub length: f64,
        /// Acceleration of gravity g (m/s^2).
        pub g: f64,
        /// Weight W (N); the mass is W/g.
        pub weight: f64,
        /// Buoyancy B (N).
        pub buoyancy: f64,
        /// Water density rho (kg/m^3).
        pub rho: f64,
        /// Centre of gravity from CO, x_g (m).
        pub x_g: f64,
        /// Centre of gravity from CO, y_g (m).
        pub y_g: f64,
        /// Centre of gravity from CO, z_g (m).
        pub z_g: f64,
        /// Centre of buoyancy from CO, x_b (m).
        pub x_b: f64,
        /// Centre of buoyancy from CO, y_b (m).
        pub y_b: f64,
        /// Centre of buoyancy from CO, z_b (m).
        pub z_b: f64,
        /// Moment of inertia about x, I_x (kg m^2).
        pub i_x: f64,
        /// Moment of inertia about y, I_y (kg m^2).
        pub i_y: f64,
        /// Moment of inertia about z, I_z (kg m^2).
        pub i_z: f64,
        /// Product of inertia I_xy (kg m^2), entering I_g as -I_xy.
        pub i_xy: f64,
        /// Product of inertia I_yz (kg m^2).
        pub i_yz: f64,
        /// Product of inertia I_xz (kg m^2).
        pub i_xz: f64,
        /// Cross-flow drag coefficient in sway C_dy (-).
        pub cd_y: f64,
        /// Cross-flow drag coefficient in heave C_dz (-).
        pub cd_z: f64,
        /// Average height of the submerged body H_x (m).
        pub hull_height: f64,
        /// Average width of the submerged body B_x (m).
        pub hull_width: f64,
        /// Number of strip intervals of the cross-flow integral (11 stations for 10).
        pub crossflow_intervals: usize,
        /// Added to the cross-flow speed against 0/0 (m/s).
        pub crossflow_eps: f64,
        /// Propeller drag coefficient C_d0 in `X_prop = C_d0 (|eta| eta - 1)` (-).
        pub prop_cd0: f64,
        /// Propeller advance coefficient: `eta = prop_advance n_p / u` (m/rad).
        pub prop_advance: f64,
        /// Propeller thrust coefficient in `C_t = prop_thrust L^2 |eta| eta / 2` (-).
        pub prop_thrust: f64,
        /// Added to u in the propeller terms against division by zero (m/s). MSS: 1e-10; set 0
        /// for the exact propeller model (trim at `n = u / prop_advance` exactly).
        pub eps_prop: f64,
        /// Time constant of all five actuators (s).
        pub actuator_time_constant: f64,
        /// Fin deflection limit (rad), for all four fins.
        pub delta_max: f64,
        /// Propeller speed limit (rpm).
        pub n_max_rpm: f64,

        /// X_p_p (-)
        pub X_p_p: f64,
        /// X_q_q (-)
        pub X_q_q: f64,
        /// X_r_r (-)
        pub X_r_r: f64,
        /// X_p_r (-)
        pub X_p_r: f64,
        /// X_udot (-)
        pub X_udot: f64,
        /// X_w_q (-)
        pub X_w_q: f64,
        /// X_v_p (-)
        pub X_v_p: f64,
        /// X_v_r (-)
        pub X_v_r: f64,
        /// X_q_ds (-)
        pub X_q_ds: f64,
        /// X_q_db2 (-): per bow plane, each of delta_bp and delta_bs.
        pub X_q_db2: f64,
        /// X_r_dr (-)
        pub X_r_dr: f64,
        /// X_v_v (-)
        pub X_v_v: f64,
        /// X_w_w (-)
        pub X_w_w: f64,
        /// X_v_dr (-)
        pub X_v_dr: f64,
        /// X_w_ds (-)
        pub X_w_ds: f64,
        /// X_w_db2 (-)
        pub X_w_db2: f64,
        /// X_ds_ds (-)
        pub X_ds_ds: f64,
        /// X_dr_dr (-)
        pub X_dr_dr: f64,
        /// X_q_ds_n (-): propeller-wake term, times epsilon.
        pub X_q_ds_n: f64,
        /// X_w_ds_n (-)
        pub X_w_ds_n: f64,
        /// X_ds_ds_n (-)
        pub X_ds_ds_n: f64,

        /// Y_pdot (-)
        pub Y_pdot: f64,
        /// Y_rdot (-)
        pub Y_rdot: f64,
        /// Y_p_q (-)
        pub Y_p_q: f64,
        /// Y_q_r (-)
        pub Y_q_r: f64,
        /// Y_vdot (-)
        pub Y_vdot: f64,
        /// Y_p (-)
        pub Y_p: f64,
        /// Y_r (-)
        pub Y_r: f64,
        /// Y_v_q (-)
        pub Y_v_q: f64,
        /// Y_w_p (-)
        pub Y_w_p: f64,
        /// Y_w_r (-)
        pub Y_w_r: f64,
        /// Y_v (-)
        pub Y_v: f64,
        /// Y_v_w (-)
        pub Y_v_w: f64,
        /// Y_dr (-)
        pub Y_dr: f64,

        /// Z_qdot (-)
        pub Z_qdot: f64,
        /// Z_p_p (-)
        pub Z_p_p: f64,
        /// Z_p_r (-)
        pub Z_p_r: f64,
        /// Z_r_r (-)
        pub Z_r_r: f64,
        /// Z_wdot (-)
        pub Z_wdot: f64,
        /// Z_q (-)
        pub Z_q: f64,
        /// Z_v_p (-)
        pub Z_v_p: f64,
        /// Z_v_r (-)
        pub Z_v_r: f64,
        /// Z_w (-)
        pub Z_w: f64,
        /// Z_v_v (-)
        pub Z_v_v: f64,
        /// Z_ds (-)
        pub Z_ds: f64,
        /// Z_db2 (-)
        pub Z_db2: f64,
        /// Z_q_n (-)
        pub Z_q_n: f64,
        /// Z_w_n (-)
        pub Z_w_n: f64,
        /// Z_ds_n (-)
        pub Z_ds_n: f64,

        /// K_pdot (-)
        pub K_pdot: f64,
        /// K_rdot (-)
        pub K_rdot: f64,
        /// K_p_q (-)
        pub K_p_q: f64,
        /// K_q_r (-)
        pub K_q_r: f64,
        /// K_vdot (-)
        pub K_vdot: f64,
        /// K_p (-)
        pub K_p: f64,
        /// K_r (-)
        pub K_r: f64,
        /// K_v_q (-)
        pub K_v_q: f64,
        /// K_w_p (-)
        pub K_w_p: f64,
        /// K_w_r (-)
        pub K_w_r: f64,
        /// K_v (-)
        pub K_v: f64,
        /// K_v_w (-)
        pub K_v_w: f64,
        /// K_db2 (-)
        pub K_db2: f64,
        /// K_p_n (-)
        pub K_p_n: f64,
        /// K_prop (-): propeller roll moment.
        pub K_prop: f64,

        /// M_qdot (-)
        pub M_qdot: f64,
        /// M_p_p (-)
        pub M_p_p: f64,
        /// M_p_r (-)
        pub M_p_r: f64,
        /// M_r_r (-)
        pub M_r_r: f64,
        /// M_wdot (-)
        pub M_wdot: f64,
        /// M_q (-): multiplies u_r q (MSS `Muq`).
        pub M_q: f64,
        /// M_v_p (-)
        pub M_v_p: f64,
        /// M_v_r (-)
        pub M_v_r: f64,
        /// M_w (-): multiplies u_r w_r (MSS `Muw`).
        pub M_w: f64,
        /// M_v_v (-)
        pub M_v_v: f64,
        /// M_ds (-)
        pub M_ds: f64,
        /// M_db2 (-)
        pub M_db2: f64,
        /// M_q_n (-)
        pub M_q_n: f64,
        /// M_w_n (-)
        pub M_w_n: f64,
        /// M_ds_n (-)
        pub M_ds_n: f64,

        /// N_pdot (-)
        pub N_pdot: f64,
        /// N_rdot (-)
        pub N_rdot: f64,
        /// N_p_q (-)
        pub N_p_q: f64,
        /// N_q_r (-)
        pub N_q_r: f64,
        /// N_vdot (-)
        pub N_vdot: f64,
        /// N_p (-)
        pub N_p: f64,
        /// N_r (-)
        pub N_r: f64,
        /// N_v_q (-)
        pub N_v_q: f64,
        /// N_w_p (-)
        pub N_w_p: f64,
        /// N_w_r (-)
        pub N_w_r: f64,
        /// N_v (-)
        pub N_v: f64,
        /// N_v_w (-)
        pub N_v_w: f64,
        /// N_dr (-)
        pub N_dr: f64,
        /// N_prop (-): propeller yaw moment.
        pub N_prop: f64,
    }
}

impl Default for NpsAuv2Params {
    fn default() -> Self {
        Self {
            length: 5.3,                   // MSS npsauv.m, L
            g: 9.81,                       // MSS npsauv.m
            weight: 53400.0,               // MSS npsauv.m, W (N)
            buoyancy: 53400.0,             // MSS npsauv.m, B (N)
            rho: 1025.0,                   // MSS npsauv.m
            x_g: 0.0,                      // MSS npsauv.m, xG
            y_g: 0.0,                      // MSS npsauv.m, yG
            z_g: 0.061,                    // MSS npsauv.m, zG
            x_b: 0.0,                      // MSS npsauv.m, xB
            y_b: 0.0,                      // MSS npsauv.m, yB
            z_b: 0.0,                      // MSS npsauv.m, zB
            i_x: 2038.0,                   // MSS npsauv.m, Ix
            i_y: 13587.0,                  // MSS npsauv.m, Iy
            i_z: 13587.0,                  // MSS npsauv.m, Iz
            i_xy: -13.58,                  // MSS npsauv.m, Ixy
            i_yz: -13.58,                  // MSS npsauv.m, Iyz
            i_xz: -13.58,                  // MSS npsauv.m, Ixz
            cd_y: 0.5,                     // MSS npsauv.m, Cdy
            cd_z: 0.6,                     // MSS npsauv.m, Cdz
            hull_height: 0.53,             // MSS npsauv.m, Hx
            hull_width: 0.53,              // MSS npsauv.m, Bx
            crossflow_intervals: 10,       // MSS npsauv.m, dxL = L/10
            crossflow_eps: 1e-6,           // MSS npsauv.m, epsilon_drag
            prop_cd0: 0.00385,             // MSS npsauv.m, Cd0
            prop_advance: 0.012,           // MSS npsauv.m, prop = 0.012 n_p / u
            prop_thrust: 0.008,            // MSS npsauv.m, Ct = 0.008 L^2 |prop| prop / 2
            eps_prop: 1e-10,               // MSS npsauv.m, eps_prop
            actuator_time_constant: 0.1,   // MSS npsauv.m, T_actuator
            delta_max: 20f64.to_radians(), // MSS npsauv.m, deg2rad(20)
            n_max_rpm: 1500.0,             // MSS npsauv.m, max_u(5)

            X_p_p: 7.0e-3,      // MSS npsauv.m, Xpp
            X_q_q: -1.5e-2,     // MSS npsauv.m, Xqq
            X_r_r: 4.0e-3,      // MSS npsauv.m, Xrr
            X_p_r: 7.5e-4,      // MSS npsauv.m, Xpr
            X_udot: -7.6e-3,    // MSS npsauv.m, Xudot
            X_w_q: -2.0e-1,     // MSS npsauv.m, Xwq
            X_v_p: -3.0e-3,     // MSS npsauv.m, Xvp
            X_v_r: 2.0e-2,      // MSS npsauv.m, Xvr
            X_q_ds: 2.5e-2,     // MSS npsauv.m, Xqds
            X_q_db2: -1.3e-3,   // MSS npsauv.m, Xqdb2
            X_r_dr: -1.0e-3,    // MSS npsauv.m, Xrdr
            X_v_v: 5.3e-2,      // MSS npsauv.m, Xvv
            X_w_w: 1.7e-1,      // MSS npsauv.m, Xww
            X_v_dr: 1.7e-3,     // MSS npsauv.m, Xvdr
            X_w_ds: 4.6e-2,     // MSS npsauv.m, Xwds
            X_w_db2: 0.5e-2,    // MSS npsauv.m, Xwdb2
            X_ds_ds: -1.0e-2,   // MSS npsauv.m, Xdsds
            X_dr_dr: -1.0e-2,   // MSS npsauv.m, Xdrdr
            X_q_ds_n: 2.0e-3,   // MSS npsauv.m, Xqdsn
            X_w_ds_n: 3.5e-3,   // MSS npsauv.m, Xwdsn
            X_ds_ds_n: -1.6e-3, // MSS npsauv.m, Xdsdsn

            Y_pdot: 1.2e-4,  // MSS npsauv.m, Ypdot
            Y_rdot: 1.2e-3,  // MSS npsauv.m, Yrdot
            Y_p_q: 4.0e-3,   // MSS npsauv.m, Ypq
            Y_q_r: -6.5e-3,  // MSS npsauv.m, Yqr
            Y_vdot: -5.5e-2, // MSS npsauv.m, Yvdot
            Y_p: 3.0e-3,     // MSS npsauv.m, Yp
            Y_r: 3.0e-2,     // MSS npsauv.m, Yr
            Y_v_q: 2.4e-2,   // MSS npsauv.m, Yvq
            Y_w_p: 2.3e-1,   // MSS npsauv.m, Ywp
            Y_w_r: -1.9e-2,  // MSS npsauv.m, Ywr
            Y_v: -1.0e-1,    // MSS npsauv.m, Yv
            Y_v_w: 6.8e-2,   // MSS npsauv.m, Yvw
            Y_dr: 2.7e-2,    // MSS npsauv.m, Ydr

            Z_qdot: -6.8e-3, // MSS npsauv.m, Zqdot
            Z_p_p: 1.3e-4,   // MSS npsauv.m, Zpp
            Z_p_r: 6.7e-3,   // MSS npsauv.m, Zpr
            Z_r_r: -7.4e-3,  // MSS npsauv.m, Zrr
            Z_wdot: -2.4e-1, // MSS npsauv.m, Zwdot
            Z_q: -1.4e-1,    // MSS npsauv.m, Zq
            Z_v_p: -4.8e-2,  // MSS npsauv.m, Zvp
            Z_v_r: 4.5e-2,   // MSS npsauv.m, Zvr
            Z_w: -3.0e-1,    // MSS npsauv.m, Zw
            Z_v_v: -6.8e-2,  // MSS npsauv.m, Zvv
            Z_ds: -7.3e-2,   // MSS npsauv.m, Zds
            Z_db2: -1.3e-2,  // MSS npsauv.m, Zdb2
            Z_q_n: -2.9e-3,  // MSS npsauv.m, Zqn
            Z_w_n: -5.1e-3,  // MSS npsauv.m, Zwn
            Z_ds_n: -1.0e-2, // MSS npsauv.m, Zdsn

            K_pdot: -1.0e-3, // MSS npsauv.m, Kpdot
            K_rdot: -3.4e-5, // MSS npsauv.m, Krdot
            K_p_q: -6.9e-5,  // MSS npsauv.m, Kpq
            K_q_r: 1.7e-2,   // MSS npsauv.m, Kqr
            K_vdot: 1.2e-4,  // MSS npsauv.m, Kvdot
            K_p: -1.1e-2,    // MSS npsauv.m, Kp
            K_r: -8.4e-4,    // MSS npsauv.m, Kr
            K_v_q: -5.1e-3,  // MSS npsauv.m, Kvq
            K_w_p: -1.3e-4,  // MSS npsauv.m, Kwp
            K_w_r: 1.4e-2,   // MSS npsauv.m, Kwr
            K_v: 3.1e-3,     // MSS npsauv.m, Kv
            K_v_w: -1.9e-1,  // MSS npsauv.m, Kvw
            K_db2: 0.0,      // MSS npsauv.m, Kdb2
            K_p_n: -5.7e-4,  // MSS npsauv.m, Kpn
            K_prop: 0.0,     // MSS npsauv.m, Kprop

            M_qdot: -1.7e-2, // MSS npsauv.m, Mqdot
            M_p_p: 5.3e-5,   // MSS npsauv.m, Mpp
            M_p_r: 5.0e-3,   // MSS npsauv.m, Mpr
            M_r_r: 2.9e-3,   // MSS npsauv.m, Mrr
            M_wdot: -6.8e-3, // MSS npsauv.m, Mwdot
            M_q: -6.8e-2,    // MSS npsauv.m, Muq
            M_v_p: 1.2e-3,   // MSS npsauv.m, Mvp
            M_v_r: 1.7e-2,   // MSS npsauv.m, Mvr
            M_w: 1.0e-1,     // MSS npsauv.m, Muw
            M_v_v: -2.6e-2,  // MSS npsauv.m, Mvv
            M_ds: -4.1e-2,   // MSS npsauv.m, Mds
            M_db2: 3.5e-3,   // MSS npsauv.m, Mdb2
            M_q_n: -1.6e-3,  // MSS npsauv.m, Mqn
            M_w_n: -2.9e-3,  // MSS npsauv.m, Mwn
            M_ds_n: -5.2e-3, // MSS npsauv.m, Mdsn

            N_pdot: -3.4e-5, // MSS npsauv.m, Npdot
            N_rdot: -3.4e-3, // MSS npsauv.m, Nrdot
            N_p_q: -2.1e-2,  // MSS npsauv.m, Npq
            N_q_r: 2.7e-3,   // MSS npsauv.m, Nqr
            N_vdot: 1.2e-3,  // MSS npsauv.m, Nvdot
            N_p: -8.4e-4,    // MSS npsauv.m, Np
            N_r: -1.6e-2,    // MSS npsauv.m, Nr
            N_v_q: -1.0e-2,  // MSS npsauv.m, Nvq
            N_w_p: -1.7e-2,  // MSS npsauv.m, Nwp
            N_w_r: 7.4e-3,   // MSS npsauv.m, Nwr
            N_v: -7.4e-3,    // MSS npsauv.m, Nv
            N_v_w: -2.7e-2,  // MSS npsauv.m, Nvw
            N_dr: -1.3e-2,   // MSS npsauv.m, Ndr
            N_prop: 0.0,     // MSS npsauv.m, Nprop
        }
    }
}

impl NpsAuv2Params {
    /// Vehicle mass m = W/g (kg).
    pub fn mass(&self) -> f64 {
        self.weight / self.g
    }

    /// Centre of gravity `r_bg` (m).
    pub fn r_bg(&self) -> Vector3<f64> {
        Vector3::new(self.x_g, self.y_g, self.z_g)
    }

    /// Centre of buoyancy `r_bb` (m).
    pub fn r_bb(&self) -> Vector3<f64> {
        Vector3::new(self.x_b, self.y_b, self.z_b)
    }

    /// Prime-system scale `1/2 rho L^k` (k = 2..5), \[Fossen2021\] App. D.2.
    fn half_rho_l(&self, k: i32) -> f64 {
        0.5 * self.rho * self.length.powi(k)
    }

    /// The rigid-body mass matrix M_RB about CO (kg, kg m, kg m^2).
    ///
    /// # Model
    /// `M_RB = [m I_3  -m S(r_bg); m S(r_bg)  I_g]`,
    /// `I_g = [I_x -I_xy -I_xz; -I_xy I_y -I_yz; -I_xz -I_yz I_z]`.
    ///
    /// # Source
    /// \[Fossen2021\] Eq. 3.44; MSS `npsauv.m` (`MRB`).
    pub fn m_rb(&self) -> Matrix6<f64> {
        let i_g = Matrix3::new(
            self.i_x, -self.i_xy, -self.i_xz, -self.i_xy, self.i_y, -self.i_yz, -self.i_xz,
            -self.i_yz, self.i_z,
        );
        m_rb(self.mass(), &self.r_bg(), &i_g)
    }

    /// The hydrodynamic added-mass matrix M_A (kg, kg m, kg m^2).
    ///
    /// # Model
    /// `M_A = -1/2 rho L^3 T^-1 A' T^-1`, `T^-1 = diag(1, 1, 1, L, L, L)`, where `A'` holds
    /// the prime acceleration derivatives (X_udot, Y_vdot, Y_pdot, Y_rdot, Z_wdot, Z_qdot,
    /// K_vdot, K_pdot, K_rdot, M_wdot, M_qdot, N_vdot, N_pdot, N_rdot).
    ///
    /// # Source
    /// \[Fossen2021\] App. D.2; MSS `npsauv.m` (`MA`).
    pub fn m_a(&self) -> Matrix6<f64> {
        #[rustfmt::skip]
        let a = Matrix6::new(
            self.X_udot, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, self.Y_vdot, 0.0, self.Y_pdot, 0.0, self.Y_rdot,
            0.0, 0.0, self.Z_wdot, 0.0, self.Z_qdot, 0.0,
            0.0, self.K_vdot, 0.0, self.K_pdot, 0.0, self.K_rdot,
            0.0, 0.0, self.M_wdot, 0.0, self.M_qdot, 0.0,
            0.0, self.N_vdot, 0.0, self.N_pdot, 0.0, self.N_rdot,
        );
        let l = self.length;
        let t_inv = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, l, l, l));
        self.half_rho_l(3) * t_inv * (-a) * t_inv
    }
}

/// Switches that replace MSS behaviour by corrected physics. The defaults reproduce MSS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NpsAuv2Corrections {
    /// Sign of the cross-flow pitch moment integrand (`docs/MODEL.md`, MSS oddity 1).
    pub crossflow_pitch_sign: CrossflowPitchSign,
    /// How the NED current is turned into the body frame (MSS: psi only).
    pub current_frame: CurrentFrame,
}

impl NpsAuv2Corrections {
    /// Every correction on.
    pub fn all() -> Self {
        Self {
            crossflow_pitch_sign: CrossflowPitchSign::Consistent,
            current_frame: CurrentFrame::Full,
        }
    }
}

/// The NPS AUV II model, ready to evaluate: parameters, corrections, and the constant mass
/// matrix factored once.
#[derive(Debug, Clone)]
pub struct NpsAuv2 {
    params: NpsAuv2Params,
    corrections: NpsAuv2Corrections,
    m: Matrix6<f64>,
    /// M^-1, formed once: the mass matrix is constant.
    m_inv: Matrix6<f64>,
    strips: BlockStrips,
    // Prime-system scales 1/2 rho L^k, and the nondimensional mass m' = m / (1/2 rho L^3).
    r2: f64,
    r3: f64,
    r4: f64,
    r5: f64,
    m_prime: f64,
    /// m' x_g / L, m' y_g / L, m' z_g / L (the nondimensional CG terms of X_h).
    m_xg_l: f64,
    m_yg_l: f64,
    m_zg_l: f64,
    /// m = W/g (kg).
    mass: f64,
    /// The constant denominator `sqrt(C_t1 + 1) - 1 + eps_prop` of epsilon.
    eps_den: f64,
}

impl Default for NpsAuv2 {
    fn default() -> Self {
        Self::new(NpsAuv2Params::default(), NpsAuv2Corrections::default())
            .expect("the MSS parameters of the NPS AUV II are valid")
    }
}

impl NpsAuv2 {
    /// Build the model; fails on parameters it cannot use (non-positive length, mass,
    /// density, time constant or limits, a singular mass matrix).
    pub fn new(params: NpsAuv2Params, corrections: NpsAuv2Corrections) -> Result<Self, ModelError> {
        let positive = [
            ("length", params.length),
            ("g", params.g),
            ("weight", params.weight),
            ("rho", params.rho),
            ("actuator_time_constant", params.actuator_time_constant),
            ("delta_max", params.delta_max),
            ("n_max_rpm", params.n_max_rpm),
            ("prop_advance", params.prop_advance),
        ];
        require_positive(Self::NAME, &positive)?;
        if params.crossflow_intervals == 0 {
            return Err(ModelError::InvalidParameter {
                vehicle: Self::NAME,
                name: "crossflow_intervals",
                value: 0.0,
                expected: "at least 1",
            });
        }
        let m = params.m_rb() + params.m_a();
        let m_inv = m
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(ModelError::SingularMassMatrix {
                vehicle: Self::NAME,
            })?;
        let strips = BlockStrips {
            length: params.length,
            intervals: params.crossflow_intervals,
            cd_y: params.cd_y,
            cd_z: params.cd_z,
            height: params.hull_height,
            width: params.hull_width,
            rho: params.rho,
            eps: params.crossflow_eps,
            pitch_sign: corrections.crossflow_pitch_sign,
        };
        let r3 = params.half_rho_l(3);
        let m_prime = params.mass() / r3;
        let l = params.length;
        let c_t1 = params.prop_thrust * l * l / 2.0;
        Ok(Self {
            r2: params.half_rho_l(2),
            r3,
            r4: params.half_rho_l(4),
            r5: params.half_rho_l(5),
            m_prime,
            m_xg_l: m_prime * params.x_g / l,
            m_yg_l: m_prime * params.y_g / l,
            m_zg_l: m_prime * params.z_g / l,
            mass: params.mass(),
            eps_den: (c_t1 + 1.0).sqrt() - 1.0 + params.eps_prop,
            params,
            corrections,
            m,
            m_inv,
            strips,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &NpsAuv2Params {
        &self.params
    }

    /// `M^-1`, formed once when the model was built.
    pub fn mass_matrix_inverse(&self) -> Matrix6<f64> {
        self.m_inv
    }

    /// The corrections in force.
    pub fn corrections(&self) -> &NpsAuv2Corrections {
        &self.corrections
    }

    /// A state moving straight ahead at surge speed `u` (m/s) at depth `z` (m), level, fins
    /// at zero and the propeller at the speed that makes the propeller term vanish
    /// (`n = u / prop_advance`, in rpm).
    pub fn state_at_speed(&self, u: f64, z: f64) -> NpsAuv2State {
        let p = &self.params;
        let mut x = NpsAuv2State::zeros();
        x[0] = u;
        x[8] = z;
        x[16] = u / p.prop_advance * 60.0 / (2.0 * std::f64::consts::PI);
        x
    }

    /// The commands that hold the actuators where they are in `x`.
    pub fn command_hold(x: &NpsAuv2State) -> NpsAuv2Command {
        NpsAuv2Command::new(x[12], x[13], x[14], x[15], x[16])
    }

    /// Propeller force terms: the thrust/drag coefficient `X_prop` and the wake factor
    /// `epsilon` of the prop-dependent derivatives.
    ///
    /// # Model
    /// `eta = a n_p / (u + eps)` (n_p in rad/s), `X_prop = C_d0 (|eta| eta - 1)`,
    /// `C_t = c L^2 |eta| eta / 2`, `C_t1 = c L^2 / 2`,
    /// `epsilon = -1 + sign(n_p)/sign(u + eps) (sqrt(C_t + 1) - 1)/(sqrt(C_t1 + 1) - 1 + eps)`.
    ///
    /// # Source
    /// \[HealeyLienard1993\]; MSS `npsauv.m`.
    ///
    /// # Deviation from source
    /// MSS uses the absolute surge speed `u` here while the force uses `u_r^2`; kept.
    /// `sqrt(C_t + 1)` is imaginary for `C_t < -1` (strong reverse thrust): refused.
    pub(crate) fn propeller(&self, u: f64, n_p: f64) -> Result<(f64, f64), ModelError> {
        let p = &self.params;
        let eps = p.eps_prop;
        let prop = p.prop_advance * n_p / (u + eps);
        let x_prop = p.prop_cd0 * (prop.abs() * prop - 1.0);
        let l2 = p.length * p.length;
        let c_t = p.prop_thrust * l2 * prop.abs() * prop / 2.0;
        if c_t + 1.0 < 0.0 {
            return Err(ModelError::OutsideValidity {
                vehicle: Self::NAME,
                quantity: "n_p_rpm",
                value: n_p * 60.0 / (2.0 * std::f64::consts::PI),
                valid: "reverse thrust small enough that C_t > -1 (sqrt(C_t + 1) real)",
            });
        }
        // sign(n)/sign(u + eps) = sign(n) sign(u + eps): u > 0 was checked, so the divisor is 1.
        let epsilon = -1.0
            + matlab_sign(n_p) * matlab_sign(u + eps) * ((c_t + 1.0).sqrt() - 1.0) / self.eps_den;
        Ok((x_prop, epsilon))
    }

    /// The five actuators' positions, saturated (fins in rad, the propeller in rpm), with
    /// their first-order lag rates written into `xdot` (MSS npsauv.m).
    #[inline(always)]
    fn actuators(
        &self,
        x: &NpsAuv2State,
        ui: &NpsAuv2Command,
        xdot: &mut NpsAuv2State,
    ) -> [f64; 5] {
        let p = &self.params;
        let limits = [
            p.delta_max,
            p.delta_max,
            p.delta_max,
            p.delta_max,
            p.n_max_rpm,
        ];
        let mut u_actual = [0.0; 5];
        for k in 0..5 {
            let state = x[ACTUATOR_OFFSET + k];
            u_actual[k] = sat(state, limits[k]);
            xdot[ACTUATOR_OFFSET + k] =
                first_order_rate(ui[k], state, limits[k], p.actuator_time_constant);
        }
        u_actual
    }

    /// Control forces and moments `tau1 .. tau6` of the fins `[delta_r, delta_s, delta_bp,
    /// delta_bs]` (rad) and the propeller (`x_prop`, `epsilon` from [`NpsAuv2::propeller`]).
    ///
    /// # Source
    /// \[HealeyLienard1993\] via MSS `npsauv.m` (tau1..tau6), term by term.
    #[inline(always)]
    fn tau_control(&self, flow: &Flow, fins: [f64; 4], x_prop: f64, epsilon: f64) -> Vector6<f64> {
        let p = &self.params;
        let Flow {
            u_r,
            v_r,
            w_r,
            pr,
            q,
            r,
        } = *flow;
        let [delta_r, delta_s, delta_bp, delta_bs] = fins;
        let (r2, r3, r4) = (self.r2, self.r3, self.r4);
        Vector6::new(
            r3 * (p.X_r_dr * u_r * r * delta_r
                + (p.X_q_ds * delta_s + p.X_q_db2 * delta_bp + p.X_q_db2 * delta_bs) * u_r * q)
                + r2 * (p.X_v_dr * u_r * v_r * delta_r
                    + (p.X_w_ds * delta_s + p.X_w_db2 * delta_bs + p.X_w_db2 * delta_bp)
                        * u_r
                        * w_r
                    + (p.X_ds_ds * delta_s * delta_s + p.X_dr_dr * delta_r * delta_r) * u_r * u_r)
                + r3 * p.X_q_ds_n * u_r * q * delta_s * epsilon
                + r2 * (p.X_w_ds_n * u_r * w_r * delta_s
                    + p.X_ds_ds_n * u_r * u_r * delta_s * delta_s)
                    * epsilon
                + r2 * u_r * u_r * x_prop,
            r2 * p.Y_dr * u_r * u_r * delta_r,
            r2 * u_r * u_r * (p.Z_ds * delta_s + p.Z_db2 * delta_bs + p.Z_db2 * delta_bp)
                + r3 * p.Z_q_n * u_r * q * epsilon
                + r2 * (p.Z_w_n * u_r * w_r + p.Z_ds_n * u_r * u_r * delta_s) * epsilon,
            r4 * p.K_p_n * u_r * pr * epsilon
                + r3 * u_r * u_r * u_r * p.K_prop
                + r3 * u_r * u_r * (p.K_db2 * delta_bp + p.K_db2 * delta_bs),
            r4 * p.M_q_n * u_r * q * epsilon
                + r3 * (p.M_w_n * w_r * u_r + p.M_ds_n * u_r * u_r * delta_s) * epsilon
                + r3 * u_r * u_r * (p.M_ds * delta_s + p.M_db2 * delta_bp + p.M_db2 * delta_bs),
            r3 * u_r * u_r * p.N_prop + r3 * u_r * u_r * p.N_dr * delta_r,
        )
    }

    /// Hydrodynamic and rigid-body Coriolis forces `X_h .. N_h`: Healey and Lienard's
    /// damping, lift and added-mass polynomial in the prime system, with the rigid-body
    /// Coriolis terms in the relative velocities.
    ///
    /// # Source
    /// \[HealeyLienard1993\]; MSS `npsauv.m` (X_h .. N_h), term by term.
    #[expect(non_snake_case, reason = "SNAME notation: X_h .. N_h")]
    #[inline(always)]
    fn tau_hydrodynamic(&self, flow: &Flow) -> Vector6<f64> {
        let p = &self.params;
        let Flow {
            u_r,
            v_r,
            w_r,
            pr,
            q,
            r,
        } = *flow;
        let (r2, r3, r4, r5, m) = (self.r2, self.r3, self.r4, self.r5, self.m_prime);
        let (x_g, y_g, z_g) = (p.x_g, p.y_g, p.z_g);
        let mass = self.mass;
        let (m_xg_l, m_yg_l, m_zg_l) = (self.m_xg_l, self.m_yg_l, self.m_zg_l);
        let (i_x, i_y, i_z) = (p.i_x, p.i_y, p.i_z);
        let (i_xy, i_yz, i_xz) = (p.i_xy, p.i_yz, p.i_xz);
        let X_h = r2 * (p.X_v_v * v_r * v_r + p.X_w_w * w_r * w_r)
            + r3 * ((m + p.X_v_r) * v_r * r + (p.X_w_q - m) * w_r * q + p.X_v_p * v_r * pr)
            + r4 * ((m_xg_l + p.X_q_q) * q * q + (m_xg_l + p.X_r_r) * r * r - m_yg_l * pr * q
                + (p.X_p_r - m_zg_l) * pr * r
                + p.X_p_p * pr * pr);
        let Y_h = r2 * (p.Y_v * u_r * v_r + p.Y_v_w * v_r * w_r)
            + r3 * (p.Y_p * u_r * pr
                + p.Y_r * u_r * r
                + p.Y_v_q * v_r * q
                + p.Y_w_p * w_r * pr
                + p.Y_w_r * w_r * r)
            + r4 * (p.Y_p_q * pr * q + p.Y_q_r * q * r)
            - mass * (u_r * r - w_r * pr + x_g * pr * q - y_g * (pr * pr + r * r) + z_g * q * r);
        let Z_h = r2 * (p.Z_w * w_r * u_r + p.Z_v_v * v_r * v_r)
            + r3 * (p.Z_q * u_r * q + p.Z_v_p * v_r * pr + p.Z_v_r * v_r * r)
            + r4 * (p.Z_p_p * pr * pr + p.Z_p_r * pr * r + p.Z_r_r * r * r)
            + mass * (v_r * pr - u_r * q + x_g * pr * r + y_g * q * r - z_g * (pr * pr + q * q));
        let K_h = r3 * (p.K_v * u_r * v_r + p.K_v_w * v_r * w_r)
            + r4 * (p.K_p * u_r * pr
                + p.K_r * u_r * r
                + p.K_v_q * v_r * q
                + p.K_w_p * w_r * pr
                + p.K_w_r * w_r * r)
            + r5 * (p.K_p_q * pr * q + p.K_q_r * q * r)
            + (i_y - i_z) * q * r
            - i_xy * pr * r
            - (r * r - q * q) * i_yz
            + i_xz * pr * q
            - mass * (y_g * (v_r * pr - u_r * q) - z_g * (u_r * r - w_r * pr));
        let M_h = r3 * (p.M_w * u_r * w_r + p.M_v_v * v_r * v_r)
            + r4 * (p.M_q * u_r * q + p.M_v_p * v_r * pr + p.M_v_r * v_r * r)
            + r5 * (p.M_p_p * pr * pr + p.M_p_r * pr * r + p.M_r_r * r * r)
            - (i_z - i_x) * pr * r
            + i_xy * q * r
            - i_yz * pr * q
            - (pr * pr - r * r) * i_xz
            + mass * (x_g * (v_r * pr - u_r * q) - z_g * (w_r * q - v_r * r));
        let N_h = r3 * (p.N_v * u_r * v_r + p.N_v_w * v_r * w_r)
            + r4 * (p.N_p * u_r * pr
                + p.N_r * u_r * r
                + p.N_v_q * v_r * q
                + p.N_w_p * w_r * pr
                + p.N_w_r * w_r * r)
            + r5 * (p.N_p_q * pr * q + p.N_q_r * q * r)
            + (i_x - i_y) * pr * q
            + (pr * pr - q * q) * i_xy
            + i_yz * pr * r
            - i_xz * q * r
            - mass * (x_g * (u_r * r - w_r * pr) - y_g * (w_r * q - v_r * r));
        Vector6::new(X_h, Y_h, Z_h, K_h, M_h, N_h)
    }
}

/// The body's velocity relative to the water (m/s) and its rates (rad/s): what the force
/// terms of [`NpsAuv2`] read. The roll rate p is `pr`, as in MSS's formulas beside the
/// parameters `p`.
#[derive(Debug, Clone, Copy)]
struct Flow {
    u_r: f64,
    v_r: f64,
    w_r: f64,
    pr: f64,
    q: f64,
    r: f64,
}

impl Vehicle for NpsAuv2 {
    type State = NpsAuv2State;
    type Command = NpsAuv2Command;
    const NAME: &'static str = "nps-auv2";
    const STATE_NAMES: &'static [&'static str] = &[
        "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi", "delta_r", "delta_s",
        "delta_bp", "delta_bs", "n_p_rpm",
    ];
    const COMMAND_NAMES: &'static [&'static str] = &[
        "delta_r_com",
        "delta_s_com",
        "delta_bp_com",
        "delta_bs_com",
        "n_com_rpm",
    ];

    fn mass_matrix(&self) -> Matrix6<f64> {
        self.m
    }

    /// `x_dot = [nu_c_dot + M^-1 (tau_control + tau_hydrodynamic + tau_crossflow - g(eta));
    /// J(eta) nu; actuator rates]`.
    ///
    /// # Model
    /// The rigid-body Coriolis terms are part of `X_h .. N_h` and use the relative
    /// velocities, as in MSS; the damping, lift and wake terms are Healey and Lienard's
    /// polynomial in the prime system; `tau_crossflow` is [`block_strips`];
    /// `g(eta)` is [`crate::restoring::g_eta`].
    ///
    /// # Source
    /// \[HealeyLienard1993\]; MSS `npsauv.m`, line by line.
    ///
    /// # Deviation from source
    /// Returns [`ModelError::OutsideValidity`] for `u <= 0` (MSS divides by u and returns
    /// a blow-up or a complex value there) and [`ModelError::NonFinite`] instead of NaN.
    fn xdot(
        &self,
        x: &NpsAuv2State,
        ui: &NpsAuv2Command,
        current: &Current,
    ) -> Result<NpsAuv2State, ModelError> {
        let p = &self.params;
        let nu = Nu::new(x[0], x[1], x[2], x[3], x[4], x[5]);
        let eta = Eta::new(x[6], x[7], x[8], x[9], x[10], x[11]);
        let (u, pr, q, r) = (nu.u(), nu.p(), nu.q(), nu.r());
        let (v, w) = (nu.v(), nu.w());
        if u.is_nan() || u <= 0.0 {
            return Err(ModelError::OutsideValidity {
                vehicle: Self::NAME,
                quantity: "u",
                value: u,
                valid: "u > 0 m/s",
            });
        }

        // Ocean current in BODY and its time derivative (MSS npsauv.m).
        let trig = EulerTrig::new(eta.phi(), eta.theta(), eta.psi());
        let (nu_c, nu_c_dot) = current.body(
            self.corrections.current_frame,
            &trig,
            eta.psi(),
            &nu.angular(),
        );
        let u_r = u - nu_c[0];
        let v_r = v - nu_c[1];
        let w_r = w - nu_c[2];

        // Actuators: first-order lag on the saturated state (MSS npsauv.m).
        let mut xdot = NpsAuv2State::zeros();
        let [delta_r, delta_s, delta_bp, delta_bs, n_rpm] = self.actuators(x, ui, &mut xdot);
        let n_p = n_rpm / 60.0 * 2.0 * std::f64::consts::PI; // rad/s
        let flow = Flow {
            u_r,
            v_r,
            w_r,
            pr,
            q,
            r,
        };

        // Control forces and moments (tau1..tau6).
        let (x_prop, epsilon) = self.propeller(u, n_p)?;
        let fins = [delta_r, delta_s, delta_bp, delta_bs];
        let tau_control = self.tau_control(&flow, fins, x_prop, epsilon);

        // Cross-flow drag by strip theory (MSS npsauv.m).
        let tau_crossflow = block_strips(&self.strips, v_r, w_r, q, r);

        // Restoring forces: tau_hydrostatic = -g(eta) (\[Fossen2021\] Eq. 4.6, MSS gvect.m).
        let g = g_eta_trig(
            p.weight,
            p.buoyancy,
            trig.sphi,
            trig.cphi,
            trig.sth,
            trig.cth,
            &p.r_bg(),
            &p.r_bb(),
        );

        // Hydrodynamic and rigid-body Coriolis forces (X_h .. N_h). Formed last: this order
        // measured 5-10 % faster than forming them beside the control forces.
        let tau_hydrodynamic = self.tau_hydrodynamic(&flow);

        // nu_dot = nu_c_dot + M^-1 (tau_control + tau_hydrodynamic + tau_crossflow - g(eta))
        let rhs = tau_control + tau_hydrodynamic + tau_crossflow - g;
        let nu_dot = nu_c_dot + self.m_inv * rhs;
        let eta_dot = eta_dot_trig(&trig, &nu)?;
        xdot.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        xdot.fixed_rows_mut::<6>(6).copy_from(&eta_dot);
        check_finite(Self::NAME, Self::STATE_NAMES, xdot)
    }
}

impl crate::Actuated for NpsAuv2 {
    const INPUT_NAMES: &'static [&'static str] = &["delta_r", "delta_s", "delta_bp", "delta_bs"];

    fn thrust_max(&self) -> f64 {
        self.params.n_max_rpm
    }

    fn operating_point(&self, u0: f64, depth: f64, n_rpm: f64) -> (NpsAuv2State, NpsAuv2Command) {
        let mut x = NpsAuv2State::zeros();
        x[0] = u0;
        x[8] = depth;
        x[16] = n_rpm;
        (x, NpsAuv2::command_hold(&x))
    }

    fn set_thrust(&self, x: &mut NpsAuv2State, u: &mut NpsAuv2Command, n_rpm: f64) {
        x[16] = n_rpm;
        u[4] = n_rpm;
    }

    fn set_input(&self, x: &mut NpsAuv2State, u: &mut NpsAuv2Command, fin: usize, delta: f64) {
        x[ACTUATOR_OFFSET + fin] = delta;
        u[fin] = delta;
    }

    fn input(&self, x: &NpsAuv2State, _u: &NpsAuv2Command, fin: usize) -> f64 {
        x[ACTUATOR_OFFSET + fin]
    }

    fn thrust(&self, x: &NpsAuv2State, _u: &NpsAuv2Command) -> f64 {
        x[16]
    }
}

impl crate::BuiltIn for NpsAuv2 {
    type Params = NpsAuv2Params;
    const DESCRIPTION: &'static str =
        "NPS AUV II (Healey and Lienard 1993), MSS npsauv.m: 17 states, 5 commands";
    const CORRECTIONS: &'static [&'static str] =
        &["crossflow_pitch_sign", "current_frame", "eps_prop"];
    const MASS_PARAMETERS: &'static [&'static str] = &["weight"];
    const INERTIA_PARAMETERS: &'static [&'static str] = &["i_x", "i_y", "i_z"];
    const ACTUATOR_NAMES: &'static [&'static str] =
        &["delta_r", "delta_s", "delta_bp", "delta_bs", "n_rpm"];

    /// The four fins as they act (saturated states) and the propeller (rpm).
    fn actuators(&self, x: &NpsAuv2State, u: &NpsAuv2Command, out: &mut [f64]) {
        use crate::Actuated;
        for (k, o) in out.iter_mut().enumerate().take(4) {
            *o = self.input(x, u, k);
        }
        out[4] = Actuated::thrust(self, x, u);
    }

    /// `eps_prop`: the propeller's `1e-10` guard in `prop = 0.012 n / (u + eps_prop)` set
    /// to zero (docs/MODEL.md).
    fn build(mut params: NpsAuv2Params, physics: &crate::Physics) -> Result<Self, ModelError> {
        physics.check::<Self>()?;
        let mut c = NpsAuv2Corrections::default();
        if physics.wants::<Self>("crossflow_pitch_sign") {
            c.crossflow_pitch_sign = NpsAuv2Corrections::all().crossflow_pitch_sign;
        }
        if physics.wants::<Self>("current_frame") {
            c.current_frame = NpsAuv2Corrections::all().current_frame;
        }
        if physics.wants::<Self>("eps_prop") {
            params.eps_prop = 0.0;
        }
        Self::new(params, c)
    }
    fn params(&self) -> &NpsAuv2Params {
        &self.params
    }
    fn hull(&self) -> crate::hull::Hull {
        crate::hull::Hull::Revolution(crate::hull::HullProfile::nps_auv2(
            self.params.length,
            self.params.hull_width,
        ))
    }
    fn mass_properties(&self) -> crate::MassProperties {
        let p = &self.params;
        crate::MassProperties {
            rho: p.rho,
            g: p.g,
            mass: p.mass(),
            buoyancy: p.buoyancy,
            inertia: [p.i_x, p.i_y, p.i_z],
            waterline: None,
        }
    }
    fn paper_models(&self, speed: f64, n_rpm: f64) -> Option<crate::vehicles::PaperModels> {
        Some(crate::vehicles::PaperModels {
            steering: self.paper_steering(speed, n_rpm),
            diving: self.paper_diving(speed, n_rpm),
            diving_with_heave: self.paper_diving_with_heave(speed, n_rpm),
        })
    }
}
