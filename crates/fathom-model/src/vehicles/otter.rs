//! Otter USV (Maritime Robotics): a 2 m catamaran with two propellers, a payload of mass
//! `mp` at `r_p`, pontoon hydrostatics, cross-flow drag and 2-D currents, in the matrix form
//! `M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + G (eta - eta_0) = tau`.
//!
//! Equations and numbers follow MSS `CRAFT/USV/models/otter.m` (MIT licence, blob
//! `0fd92541`) and the MSS functions it calls, reproduced to round-off; see
//! `docs/VEHICLES.md`. Unlike the AUVs, the restoring is the linear hydrostatics of the two
//! pontoons about the waterline (`G`), and the payload is a constant NED force that shifts
//! the equilibrium to `eta_0`.

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::params::parameters;
use crate::actuator::satlim;
use crate::added_mass::{added_mass_surge, c_a};
use crate::crossflow::hoerner_strips;
use crate::current::CurrentFrame;
use crate::hull::{Hull, Pontoons};
use crate::kinematics::{EulerTrig, eta_dot_trig, skew};
use crate::linearize::{TrimLayout, TrimUnknown};
use crate::rigid_body::{c_rb_from_cg, hmtrx, m_rb_from_cg};
use crate::vehicle::{check_finite, require_positive};
use crate::{Current, ModelError, Nu, Vehicle};

/// The 12-component state `[u v w p q r x y z phi theta psi]` (m/s, rad/s, m, rad).
pub type OtterState = SVector<f64, 12>;
/// The 2 commands `[n1 n2]`, left and right propeller shaft speed (rad/s), saturated at
/// `[n_min, n_max]` inside the model.
pub type OtterCommand = SVector<f64, 2>;

/// rad/s per rpm.
const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

parameters! {
    /// Parameters of the Otter. Every default is the value in MSS `otter.m`, except the
    /// payload (MSS `SIMotter.m`'s) and the hull's freeboard (ours: MSS has no hull form).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct OtterParams {
        /// Payload mass m_p (kg), 0 to 45 kg.
        pub mp: f64,
        /// Payload position from the CO, x_p (m).
        pub xp: f64,
        /// Payload position from the CO, y_p (m).
        pub yp: f64,
        /// Payload position from the CO, z_p (m).
        pub zp: f64,
        /// Acceleration of gravity g (m/s^2).
        pub g: f64,
        /// Water density rho (kg/m^3).
        pub rho: f64,
        /// Length L (m).
        pub length: f64,
        /// Beam B (m).
        pub beam: f64,
        /// Hull mass m, without payload (kg).
        pub mass: f64,
        /// Hull centre of gravity from the CO, x_g (m).
        pub x_g: f64,
        /// Hull centre of gravity from the CO, y_g (m).
        pub y_g: f64,
        /// Hull centre of gravity from the CO, z_g (m).
        pub z_g: f64,
        /// Roll radius of gyration as a fraction of the beam, R44 = r44 B (-).
        pub r44: f64,
        /// Pitch radius of gyration as a fraction of the length, R55 = r55 L (-).
        pub r55: f64,
        /// Yaw radius of gyration as a fraction of the length, R66 = r66 L (-).
        pub r66: f64,
        /// Sway time constant T_sway, Y_v = -M_22 / T_sway (s).
        pub t_sway: f64,
        /// Yaw time constant T_yaw, N_r = -M_66 / T_yaw (s).
        pub t_yaw: f64,
        /// Maximum forward speed U_max, which sets X_u (m/s).
        pub u_max: f64,
        /// Beam of one pontoon B_pont (m).
        pub pontoon_beam: f64,
        /// Centre line to the waterline-area centre of a pontoon, y_pont (m); also the
        /// propellers' lever arm.
        pub pontoon_y: f64,
        /// Waterline area coefficient of a pontoon C_w (-).
        pub cw_pontoon: f64,
        /// Block coefficient of a pontoon C_b (-).
        pub cb_pontoon: f64,
        /// Longitudinal centre of flotation from the CO, LCF (m).
        pub lcf: f64,
        /// Bollard pull of both propellers ahead (kgf); with `k_pos` it sets n_max, and it
        /// sets the surge damping X_u = -bollard_ahead g / U_max.
        pub bollard_ahead: f64,
        /// Bollard pull of both propellers astern (kgf); with `k_neg` it sets n_min.
        pub bollard_astern: f64,
        /// Thrust coefficient of one propeller ahead, T = k_pos n |n| (N s^2).
        pub k_pos: f64,
        /// Thrust coefficient of one propeller astern (N s^2).
        pub k_neg: f64,
        /// Added mass in sway as a fraction of m, -Y_vdot / m (-).
        pub sway_added_mass: f64,
        /// Added mass in heave as a fraction of m, -Z_wdot / m (-).
        pub heave_added_mass: f64,
        /// Added roll inertia as a fraction of I_x, -K_pdot / I_x (-).
        pub roll_added_inertia: f64,
        /// Added pitch inertia as a fraction of I_y, -M_qdot / I_y (-).
        pub pitch_added_inertia: f64,
        /// Added yaw inertia as a fraction of I_z, -N_rdot / I_z (-).
        pub yaw_added_inertia: f64,
        /// Relative damping ratio in heave (-).
        pub zeta_heave: f64,
        /// Relative damping ratio in roll (-).
        pub zeta_roll: f64,
        /// Relative damping ratio in pitch (-).
        pub zeta_pitch: f64,
        /// Nonlinear yaw damping, N = N_r (1 + c |r|) r, c (s/rad).
        pub yaw_damping_quadratic: f64,
        /// Fraction of the pontoons' rectangular waterplane inertia in the longitudinal
        /// I_L (-).
        pub longitudinal_inertia_factor: f64,
        /// Deck height above the CO, for the hull shape only (m).
        pub freeboard: f64,
    }
}

impl Default for OtterParams {
    fn default() -> Self {
        Self {
            mp: 25.0,                         // MSS SIMotter.m, mp
            xp: 0.05,                         // MSS SIMotter.m, rp
            yp: 0.0,                          // MSS SIMotter.m, rp
            zp: -0.35,                        // MSS SIMotter.m, rp
            g: 9.81,                          // MSS otter.m, g
            rho: 1025.0,                      // MSS otter.m, rho
            length: 2.0,                      // MSS otter.m, L
            beam: 1.08,                       // MSS otter.m, B
            mass: 55.0,                       // MSS otter.m, m
            x_g: 0.2,                         // MSS otter.m, rg
            y_g: 0.0,                         // MSS otter.m, rg
            z_g: -0.2,                        // MSS otter.m, rg
            r44: 0.4,                         // MSS otter.m, R44 = 0.4 B
            r55: 0.25,                        // MSS otter.m, R55 = 0.25 L
            r66: 0.25,                        // MSS otter.m, R66 = 0.25 L
            t_sway: 1.0,                      // MSS otter.m, T_sway
            t_yaw: 1.0,                       // MSS otter.m, T_yaw
            u_max: 6.0 * 0.5144,              // MSS otter.m, Umax (6 knots)
            pontoon_beam: 0.25,               // MSS otter.m, B_pont
            pontoon_y: 0.395,                 // MSS otter.m, y_pont
            cw_pontoon: 0.75,                 // MSS otter.m, Cw_pont
            cb_pontoon: 0.4,                  // MSS otter.m, Cb_pont
            lcf: -0.2,                        // MSS otter.m, LCF
            bollard_ahead: 24.4,              // MSS otter.m, n_max and Xu
            bollard_astern: 13.6,             // MSS otter.m, n_min
            k_pos: 0.02216 / 2.0,             // MSS otter.m, k_pos
            k_neg: 0.01289 / 2.0,             // MSS otter.m, k_neg
            sway_added_mass: 1.5,             // MSS otter.m, Yvdot = -1.5 m
            heave_added_mass: 1.0,            // MSS otter.m, Zwdot = -1.0 m
            roll_added_inertia: 0.2,          // MSS otter.m, Kpdot = -0.2 Ig(1,1)
            pitch_added_inertia: 0.8,         // MSS otter.m, Mqdot = -0.8 Ig(2,2)
            yaw_added_inertia: 1.7,           // MSS otter.m, Nrdot = -1.7 Ig(3,3)
            zeta_heave: 0.3,                  // MSS otter.m, Zw
            zeta_roll: 0.2,                   // MSS otter.m, Kp
            zeta_pitch: 0.4,                  // MSS otter.m, Mq
            yaw_damping_quadratic: 10.0,      // MSS otter.m, Nh
            longitudinal_inertia_factor: 0.8, // MSS otter.m, I_L
            freeboard: 0.25,                  // ours
        }
    }
}

/// The largest payload MSS `otter.m` allows (kg).
pub const MAX_PAYLOAD_KG: f64 = 45.0;

impl OtterParams {
    /// Payload position r_p (m).
    pub fn r_p(&self) -> Vector3<f64> {
        Vector3::new(self.xp, self.yp, self.zp)
    }
    /// Hull CG r_g (m).
    pub fn r_g(&self) -> Vector3<f64> {
        Vector3::new(self.x_g, self.y_g, self.z_g)
    }
    /// Displaced volume nabla = (m + m_p) / rho (m^3).
    pub fn displacement(&self) -> f64 {
        (self.mass + self.mp) / self.rho
    }
    /// Draft T = nabla / (2 C_b B_pont L) (m), MSS `otter.m`.
    pub fn draft(&self) -> f64 {
        self.displacement() / (2.0 * self.cb_pontoon * self.pontoon_beam * self.length)
    }
}

/// Switches that replace MSS behaviour by corrected physics. The defaults reproduce MSS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OtterCorrections {
    /// Use the true attitude in `J(eta)`; MSS uses the attitude relative to the payload's
    /// static heel and trim, `eta - eta_0`, also in the kinematics.
    pub unshifted_kinematics: bool,
    /// How the NED current is turned into the body frame (MSS: psi only).
    pub current_frame: CurrentFrame,
}

/// The Otter with its constant matrices built once.
#[derive(Debug, Clone)]
pub struct Otter {
    params: OtterParams,
    corrections: OtterCorrections,
    /// M = M_RB + M_A and its inverse.
    m: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    m_a: Matrix6<f64>,
    /// Total mass m + m_p, the CG of hull and payload, and the inertia about it.
    m_total: f64,
    r_g: Vector3<f64>,
    i_g: Matrix3<f64>,
    /// Restoring matrix about the CO and the inverse of its heave-roll-pitch block.
    g_matrix: Matrix6<f64>,
    g_345_inv: Matrix3<f64>,
    /// Linear damping `[X_u Y_v Z_w K_p M_q N_r]`.
    d: [f64; 6],
    draft: f64,
    n_min: f64,
    n_max: f64,
}

impl Default for Otter {
    fn default() -> Self {
        Self::new(OtterParams::default(), OtterCorrections::default())
            .expect("the MSS parameters of the Otter are valid")
    }
}

/// `Err` naming `name` and what was `expected` unless `lo <= value <= hi`.
fn in_range(
    name: &'static str,
    value: f64,
    (lo, hi): (f64, f64),
    expected: &'static str,
) -> Result<(), ModelError> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            vehicle: Otter::NAME,
            name,
            value,
            expected,
        })
    }
}

impl Otter {
    /// Build the model; fails on parameters it cannot use.
    pub fn new(params: OtterParams, corrections: OtterCorrections) -> Result<Self, ModelError> {
        let p = &params;
        Self::check(p)?;
        let (m_total, r_g, i_g) = Self::mass_distribution(p);
        let m_rb = m_rb_from_cg(m_total, &r_g, &i_g);
        // Added mass, "best practice" (MSS otter.m).
        let m_a = Matrix6::from_diagonal(&Vector6::new(
            added_mass_surge(p.mass, p.length, p.rho), // -X_udot
            p.sway_added_mass * p.mass,                // -Y_vdot
            p.heave_added_mass * p.mass,               // -Z_wdot
            p.roll_added_inertia * i_g[(0, 0)],        // -K_pdot
            p.pitch_added_inertia * i_g[(1, 1)],       // -M_qdot
            p.yaw_added_inertia * i_g[(2, 2)],         // -N_rdot
        ));
        let m = m_rb + m_a;
        let m_inv = m
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(ModelError::SingularMassMatrix {
                vehicle: Self::NAME,
            })?;
        let (g_matrix, g_cf) = Self::restoring(p, r_g.z);
        let g_345_inv = g_matrix
            .fixed_view::<3, 3>(2, 2)
            .into_owned()
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(ModelError::InvalidParameter {
                vehicle: Self::NAME,
                name: "pontoon_y",
                value: p.pontoon_y,
                expected: "a hull that is stable in heave, roll and pitch (GM_T, GM_L > 0)",
            })?;
        let d = Self::damping(p, &m, &g_cf)?;
        // Shaft-speed limits from the bollard pull of one propeller (MSS otter.m).
        let n_max = (0.5 * p.bollard_ahead * p.g / p.k_pos).sqrt();
        let n_min = -(0.5 * p.bollard_astern * p.g / p.k_neg).sqrt();
        let draft = p.draft();
        Ok(Self {
            params,
            corrections,
            m,
            m_inv,
            m_a,
            m_total,
            r_g,
            i_g,
            g_matrix,
            g_345_inv,
            d,
            draft,
            n_min,
            n_max,
        })
    }

    /// Refuse parameters the model cannot use, naming the first.
    fn check(p: &OtterParams) -> Result<(), ModelError> {
        require_positive(
            Self::NAME,
            &[
                ("g", p.g),
                ("rho", p.rho),
                ("length", p.length),
                ("beam", p.beam),
                ("mass", p.mass),
                ("t_sway", p.t_sway),
                ("t_yaw", p.t_yaw),
                ("u_max", p.u_max),
                ("pontoon_beam", p.pontoon_beam),
                ("pontoon_y", p.pontoon_y),
                ("bollard_ahead", p.bollard_ahead),
                ("bollard_astern", p.bollard_astern),
                ("k_pos", p.k_pos),
                ("k_neg", p.k_neg),
                ("freeboard", p.freeboard),
            ],
        )?;
        in_range(
            "mp",
            p.mp,
            (0.0, MAX_PAYLOAD_KG),
            "0 to 45 kg (MSS otter.m)",
        )?;
        in_range(
            "cw_pontoon",
            p.cw_pontoon,
            (f64::MIN_POSITIVE, 1.0),
            "in (0, 1]",
        )?;
        in_range(
            "cb_pontoon",
            p.cb_pontoon,
            (f64::MIN_POSITIVE, 1.0),
            "in (0, 1]",
        )?;
        for (name, v) in [
            ("r44", p.r44),
            ("r55", p.r55),
            ("r66", p.r66),
            ("xp", p.xp),
            ("yp", p.yp),
            ("zp", p.zp),
            ("x_g", p.x_g),
            ("y_g", p.y_g),
            ("z_g", p.z_g),
            ("lcf", p.lcf),
            ("sway_added_mass", p.sway_added_mass),
            ("heave_added_mass", p.heave_added_mass),
            ("roll_added_inertia", p.roll_added_inertia),
            ("pitch_added_inertia", p.pitch_added_inertia),
            ("yaw_added_inertia", p.yaw_added_inertia),
            ("zeta_heave", p.zeta_heave),
            ("zeta_roll", p.zeta_roll),
            ("zeta_pitch", p.zeta_pitch),
            ("yaw_damping_quadratic", p.yaw_damping_quadratic),
            ("longitudinal_inertia_factor", p.longitudinal_inertia_factor),
        ] {
            // Positions within 100 hull lengths, factors and ratios up to 100.
            in_range(
                name,
                v,
                (-100.0 * p.length.max(1.0), 100.0 * p.length.max(1.0)),
                "within 100 hull lengths (a ratio within 100)",
            )?;
        }
        Ok(())
    }

    /// The linear damping `[X_u Y_v Z_w K_p M_q N_r]` (MSS otter.m): X_u from the top
    /// speed, Y_v and N_r from time constants, Z_w, K_p, M_q from relative damping at the
    /// natural frequencies `sqrt(G_ii / M_ii)`.
    fn damping(p: &OtterParams, m: &Matrix6<f64>, g_cf: &[f64; 6]) -> Result<[f64; 6], ModelError> {
        let w3 = (g_cf[2] / m[(2, 2)]).sqrt();
        let w4 = (g_cf[3] / m[(3, 3)]).sqrt();
        let w5 = (g_cf[4] / m[(4, 4)]).sqrt();
        let d = [
            -p.bollard_ahead * p.g / p.u_max,
            -m[(1, 1)] / p.t_sway,
            -2.0 * p.zeta_heave * w3 * m[(2, 2)],
            -2.0 * p.zeta_roll * w4 * m[(3, 3)],
            -2.0 * p.zeta_pitch * w5 * m[(4, 4)],
            -m[(5, 5)] / p.t_yaw,
        ];
        if let Some(bad) = d.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::InvalidParameter {
                vehicle: Self::NAME,
                name: [
                    "u_max",
                    "t_sway",
                    "zeta_heave",
                    "zeta_roll",
                    "zeta_pitch",
                    "t_yaw",
                ][bad],
                value: d[bad],
                expected: "a hull with GM_T, GM_L > 0 (a real natural frequency)",
            });
        }
        Ok(d)
    }

    /// Total mass, CG of hull and payload, and the inertia dyadic about that CG: the hull's
    /// `m diag(R44^2, R55^2, R66^2)` moved by the parallel-axis theorem, plus the payload
    /// as a point mass, `I_g = I_CG - m S(r_hull)^2 - m_p S(r_payload)^2`.
    ///
    /// # Source
    /// MSS `otter.m` (revision 2026-04-20, "Correct payload lever arm moment of inertia");
    /// \[Fossen2021\] Eq. 3.37.
    fn mass_distribution(p: &OtterParams) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let (r44, r55, r66) = (p.r44 * p.beam, p.r55 * p.length, p.r66 * p.length);
        let i_cg = p.mass * Matrix3::from_diagonal(&Vector3::new(r44 * r44, r55 * r55, r66 * r66));
        let m_total = p.mass + p.mp;
        let r_g = (p.mass * p.r_g() + p.mp * p.r_p()) / m_total;
        let s_hull = skew(&(p.r_g() - r_g));
        let s_payload = skew(&(p.r_p() - r_g));
        let i_g = i_cg - p.mass * s_hull * s_hull - p.mp * s_payload * s_payload;
        (m_total, r_g, i_g)
    }

    /// The restoring matrix `G = H(r_f)^T G_CF H(r_f)` about the CO, `r_f = [LCF 0 0]`, and
    /// the diagonal of `G_CF = diag(0, 0, G33, G44, G55, 0)` in the centre of flotation.
    ///
    /// # Model
    /// Per pontoon `A_w = C_w L B_p`; `I_T = 2 (1/12) L B_p^3 (6 C_w^3 / ((1 + C_w)(1 + 2 C_w)))
    /// + 2 A_w y_p^2`, `I_L = f_L 2 (1/12) B_p L^3`; `KB = (1/3)(5T/2 - nabla/(2 L B_p))`,
    /// `BM = I / nabla`, `KG = T - z_g`, `GM = KB + BM - KG`; `G33 = rho g 2 A_w`,
    /// `G44 = rho g nabla GM_T`, `G55 = rho g nabla GM_L`.
    ///
    /// # Source
    /// MSS `otter.m` ("Hydrostatic quantities"); \[Fossen2021\] Sec. 4.2-4.3.
    fn restoring(p: &OtterParams, z_g: f64) -> (Matrix6<f64>, [f64; 6]) {
        let (l, b_p, cw) = (p.length, p.pontoon_beam, p.cw_pontoon);
        let nabla = p.displacement();
        let t = p.draft();
        let aw_pont = cw * l * b_p;
        let i_t = 2.0
            * (1.0 / 12.0)
            * l
            * b_p.powi(3)
            * (6.0 * cw.powi(3) / ((1.0 + cw) * (1.0 + 2.0 * cw)))
            + 2.0 * aw_pont * p.pontoon_y.powi(2);
        let i_l = p.longitudinal_inertia_factor * 2.0 * (1.0 / 12.0) * b_p * l.powi(3);
        let kb = (1.0 / 3.0) * (5.0 * t / 2.0 - 0.5 * nabla / (l * b_p));
        let kg = t - z_g;
        let gm_t = kb + i_t / nabla - kg;
        let gm_l = kb + i_l / nabla - kg;
        let rg = p.rho * p.g;
        let g_cf = [
            0.0,
            0.0,
            rg * (2.0 * aw_pont),
            rg * nabla * gm_t,
            rg * nabla * gm_l,
            0.0,
        ];
        let h = hmtrx(&Vector3::new(p.lcf, 0.0, 0.0));
        let g = h.transpose() * Matrix6::from_diagonal(&Vector6::from(g_cf)) * h;
        (g, g_cf)
    }

    /// The parameters.
    pub fn params(&self) -> &OtterParams {
        &self.params
    }
    /// The shaft-speed limits `(n_min, n_max)` (rad/s).
    pub fn shaft_limits(&self) -> (f64, f64) {
        (self.n_min, self.n_max)
    }
    /// Mass of hull and payload (kg), their CG from the CO (m) and the inertia dyadic
    /// about it (kg m^2).
    pub fn rigid_body(&self) -> (f64, Vector3<f64>, Matrix3<f64>) {
        (self.m_total, self.r_g, self.i_g)
    }
    /// The added-mass matrix M_A.
    pub fn m_a(&self) -> Matrix6<f64> {
        self.m_a
    }
    /// The restoring matrix G about the CO.
    pub fn restoring_matrix(&self) -> Matrix6<f64> {
        self.g_matrix
    }
    /// The linear damping coefficients `[X_u Y_v Z_w K_p M_q N_r]`.
    pub fn linear_damping(&self) -> [f64; 6] {
        self.d
    }

    /// `C(nu, nu_r) = C_RB(nu_2) + C_A(nu_r)`, MSS `otter.m` (no entry zeroed).
    pub fn coriolis(&self, nu_2: &Vector3<f64>, nu_r: &Vector6<f64>) -> Matrix6<f64> {
        c_rb_from_cg(self.m_total, &self.r_g, &self.i_g, nu_2) + c_a(&self.m_a, nu_r)
    }

    /// Thrust of one propeller (N) at shaft speed `n` (rad/s), saturated:
    /// `T = k_pos n |n|` ahead, `k_neg n |n|` astern (MSS `otter.m`).
    pub fn thrust(&self, n: f64) -> f64 {
        let n = satlim(n, self.n_min, self.n_max);
        if n > 0.0 {
            self.params.k_pos * n * n.abs()
        } else {
            self.params.k_neg * n * n.abs()
        }
    }

    /// The static equilibrium `eta_0` the payload shifts the vessel to at attitude
    /// `(phi, theta)`: `G eta_0 = g_0`, solved in heave, roll and pitch, with the payload
    /// force `f = R^T [0 0 m_p g]` and moment `r_p x f` (MSS `otter.m`, "Trim condition").
    pub fn equilibrium(&self, trig: &EulerTrig) -> Vector3<f64> {
        let w = self.params.mp * self.params.g;
        let f = Vector3::new(-trig.sth, trig.cth * trig.sphi, trig.cth * trig.cphi) * w;
        let moment = self.params.r_p().cross(&f);
        self.g_345_inv * Vector3::new(f.z, moment.x, moment.y)
    }

    /// The floating equilibrium at rest `[z, phi, theta]`: the fixed point of
    /// [`Self::equilibrium`] (the payload force turns with the hull), from the level hull.
    /// The angles are small, so a few iterations reach round-off.
    pub fn rest(&self) -> Vector3<f64> {
        let mut e = Vector3::zeros();
        for _ in 0..50 {
            let next = self.equilibrium(&EulerTrig::new(e[1], e[2], 0.0));
            if next == e {
                break;
            }
            e = next;
        }
        e
    }

    /// The body current and its rate: MSS `otter.m` takes a 2-D current
    /// `nu_c = [V cos(beta - psi), V sin(beta - psi), 0]` with `nu_c_dot = -S(omega) nu_c`
    /// (the heave term `u_c q - v_c p` included); [`CurrentFrame::Full`] rotates it by the
    /// whole attitude. The vertical current is not used (a surface vessel).
    fn current(
        &self,
        current: &Current,
        trig: &EulerTrig,
        psi: f64,
        omega: &Vector3<f64>,
    ) -> (Vector6<f64>, Vector6<f64>) {
        let flat = Current {
            vertical: 0.0,
            ..*current
        };
        match self.corrections.current_frame {
            CurrentFrame::Full => flat.body(CurrentFrame::Full, trig, psi, omega),
            CurrentFrame::Mss => {
                let v = Vector3::new(
                    flat.speed * (flat.direction - psi).cos(),
                    flat.speed * (flat.direction - psi).sin(),
                    0.0,
                );
                let d = -(skew(omega) * v);
                (
                    Vector6::new(v.x, v.y, 0.0, 0.0, 0.0, 0.0),
                    Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0),
                )
            }
        }
    }
}

impl Vehicle for Otter {
    type State = OtterState;
    type Command = OtterCommand;
    const NAME: &'static str = "otter";
    const STATE_NAMES: &'static [&'static str] = &[
        "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi",
    ];
    const COMMAND_NAMES: &'static [&'static str] = &["n1", "n2"];

    fn mass_matrix(&self) -> Matrix6<f64> {
        self.m
    }

    /// `x_dot = [nu_c_dot + M^-1 (tau + tau_damp + tau_crossflow - C nu_r - G (eta - eta_0));
    /// J(eta - eta_0) nu]`.
    ///
    /// # Source
    /// MSS `otter.m`; \[Fossen2021\] Sec. 6.7 (the relative-velocity form), Ch. 4
    /// (hydrostatics of a floating vessel).
    ///
    /// # Deviation from source
    /// None by default. [`OtterCorrections::unshifted_kinematics`] uses `J(eta)`.
    fn xdot(
        &self,
        x: &OtterState,
        n: &OtterCommand,
        current: &Current,
    ) -> Result<OtterState, ModelError> {
        let p = &self.params;
        let nu: Vector6<f64> = x.fixed_rows::<6>(0).into();
        let omega = Vector3::new(x[3], x[4], x[5]);
        let trig = EulerTrig::new(x[9], x[10], x[11]);
        let (nu_c, nu_c_dot) = self.current(current, &trig, x[11], &omega);
        let nu_r = nu - nu_c;

        // Propellers (MSS otter.m): tau = [T1 + T2, 0, 0, 0, 0, -l1 T1 - l2 T2], l1 = -y_pont.
        let (t1, t2) = (self.thrust(n[0]), self.thrust(n[1]));
        let tau = Vector6::new(t1 + t2, 0.0, 0.0, 0.0, 0.0, p.pontoon_y * (t1 - t2));
        // Linear damping in relative velocities, plus nonlinear yaw damping.
        let d = &self.d;
        let tau_damp = Vector6::new(
            d[0] * nu_r[0],
            d[1] * nu_r[1],
            d[2] * nu_r[2],
            d[3] * nu_r[3],
            d[4] * nu_r[4],
            d[5] * (1.0 + p.yaw_damping_quadratic * nu_r[5].abs()) * nu_r[5],
        );
        let tau_crossflow = hoerner_strips(p.length, p.pontoon_beam, self.draft, p.rho, &nu_r);

        // The shifted equilibrium: G (eta - eta_0), eta_0 = [0 0 z_0 phi_0 theta_0 0].
        let eta_0 = self.equilibrium(&trig);
        let mut eta = Vector6::from_column_slice(&x.as_slice()[6..12]);
        eta[2] -= eta_0[0];
        eta[3] -= eta_0[1];
        eta[4] -= eta_0[2];

        let c = self.coriolis(&omega, &nu_r);
        let rhs = tau + tau_damp + tau_crossflow - c * nu_r - self.g_matrix * eta;
        let nu_dot = nu_c_dot + self.m_inv * rhs;
        let kinematic = if self.corrections.unshifted_kinematics {
            trig
        } else {
            EulerTrig::new(eta[3], eta[4], eta[5])
        };
        let eta_dot = eta_dot_trig(&kinematic, &Nu(nu))?;
        let mut xdot = OtterState::zeros();
        xdot.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        xdot.fixed_rows_mut::<6>(6).copy_from(&eta_dot);
        check_finite(Self::NAME, Self::STATE_NAMES, xdot)
    }
}

/// The steering input of the Otter: the differential shaft speed `dn = (n1 - n2) / 2`
/// (rad/s), with the common speed `(n1 + n2) / 2` as its propeller.
impl crate::Actuated for Otter {
    const INPUT_NAMES: &'static [&'static str] = &["dn"];
    const DIVING: Option<usize> = None;
    /// Surge, heave, pitch, roll, sway and yaw balanced by the common shaft speed, the
    /// heave, pitch and roll of the floating hull, the sway velocity and `dn`.
    const TRIM: TrimLayout = TrimLayout {
        unknowns: &[
            TrimUnknown::Thrust,
            TrimUnknown::State(8),
            TrimUnknown::State(10),
            TrimUnknown::State(9),
            TrimUnknown::State(1),
            TrimUnknown::Input(0),
        ],
        equations: &[0, 2, 4, 3, 1, 5],
    };

    const INPUT_UNIT: &'static str = "rad/s";

    /// `dn` up to `n_max`: beyond it one shaft saturates whatever the common speed.
    fn input_limit(&self, _fin: usize) -> Option<f64> {
        Some(self.n_max)
    }

    /// `dn` is a combination of n1 and n2: a schedule of them sets the common speed.
    fn input_channel(_fin: usize) -> Option<usize> {
        None
    }

    fn thrust_max(&self) -> f64 {
        self.n_max / RAD_S_PER_RPM
    }

    /// Floating in its static equilibrium with the payload ([`Otter::rest`]), moving
    /// ahead at `u0`; `depth` does not apply to a surface vessel.
    fn operating_point(&self, u0: f64, _depth: f64, n_rpm: f64) -> (OtterState, OtterCommand) {
        let mut x = OtterState::zeros();
        x[0] = u0;
        let eta_0 = self.rest();
        x[8] = eta_0[0];
        x[9] = eta_0[1];
        x[10] = eta_0[2];
        let n = n_rpm * RAD_S_PER_RPM;
        (x, OtterCommand::new(n, n))
    }

    fn set_thrust(&self, _x: &mut OtterState, u: &mut OtterCommand, n_rpm: f64) {
        let dn = (u[0] - u[1]) / 2.0;
        let n = n_rpm * RAD_S_PER_RPM;
        u[0] = n + dn;
        u[1] = n - dn;
    }

    fn set_input(&self, _x: &mut OtterState, u: &mut OtterCommand, _fin: usize, dn: f64) {
        let n = (u[0] + u[1]) / 2.0;
        u[0] = n + dn;
        u[1] = n - dn;
    }

    fn set_input_command(&self, u: &mut OtterCommand, fin: usize, dn: f64) {
        let mut x = OtterState::zeros();
        self.set_input(&mut x, u, fin, dn);
    }

    fn input(&self, _x: &OtterState, u: &OtterCommand, _fin: usize) -> f64 {
        (u[0] - u[1]) / 2.0
    }

    fn thrust(&self, _x: &OtterState, u: &OtterCommand) -> f64 {
        (u[0] + u[1]) / 2.0 / RAD_S_PER_RPM
    }
}

impl crate::BuiltIn for Otter {
    type Params = OtterParams;
    const DESCRIPTION: &'static str =
        "Otter USV (Maritime Robotics), MSS otter.m: 12 states, 2 shaft speeds (rad/s)";
    const CORRECTIONS: &'static [&'static str] = &["unshifted_kinematics", "current_frame"];
    const MASS_PARAMETERS: &'static [&'static str] = &["mass"];
    const INERTIA_PARAMETERS: &'static [&'static str] = &["r44", "r55", "r66"];
    const ACTUATOR_NAMES: &'static [&'static str] = &["n1", "n2"];
    const ROW_PARAMETERS: &'static [&'static str] = &["mp", "xp", "yp", "zp"];
    const CURRENT_COLUMNS: [&'static str; 3] = ["V_c", "beta_c", "w_c"];

    /// The shaft speeds as they act (saturated at `n_min`, `n_max`).
    fn actuators(&self, _x: &OtterState, u: &OtterCommand, out: &mut [f64]) {
        out[0] = satlim(u[0], self.n_min, self.n_max);
        out[1] = satlim(u[1], self.n_min, self.n_max);
    }

    fn set_row_parameter(params: &mut OtterParams, index: usize, value: f64) {
        match index {
            0 => params.mp = value,
            1 => params.xp = value,
            2 => params.yp = value,
            _ => params.zp = value,
        }
    }

    fn build(params: OtterParams, physics: &crate::Physics) -> Result<Self, ModelError> {
        physics.check::<Self>()?;
        let mut c = OtterCorrections::default();
        if physics.wants::<Self>("unshifted_kinematics") {
            c.unshifted_kinematics = true;
        }
        if physics.wants::<Self>("current_frame") {
            c.current_frame = CurrentFrame::Full;
        }
        Self::new(params, c)
    }
    fn params(&self) -> &OtterParams {
        &self.params
    }
    /// Two pontoons whose draft is the model's at zero payload (MSS: "T = 13.4 cm when
    /// mp = 0 ... corresponds to z = 0").
    fn hull(&self) -> Hull {
        let p = &self.params;
        let empty = OtterParams {
            mp: 0.0,
            ..p.clone()
        };
        Hull::Catamaran(Pontoons {
            length: p.length,
            beam: p.pontoon_beam,
            draft: empty.draft(),
            freeboard: p.freeboard,
            y_offset: p.pontoon_y,
            cw: p.cw_pontoon,
            cb: p.cb_pontoon,
        })
    }
    /// Hull and payload; the buoyancy at rest equals the weight, and the waterline is where
    /// the payload's static heave puts it.
    fn mass_properties(&self) -> crate::MassProperties {
        let level = self.rest();
        crate::MassProperties {
            rho: self.params.rho,
            g: self.params.g,
            mass: self.m_total,
            buoyancy: self.m_total * self.params.g,
            inertia: [self.i_g[(0, 0)], self.i_g[(1, 1)], self.i_g[(2, 2)]],
            waterline: Some(-level[0]),
        }
    }
}
