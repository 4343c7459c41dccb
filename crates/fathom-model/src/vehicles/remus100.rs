//! REMUS 100 (Allen et al. 2000): 1.6 m long, 0.19 m diameter, 31.9 kg, tail rudder, stern
//! planes and one propeller, in the matrix form
//! `M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau`.
//!
//! Equations and numbers follow MSS `CRAFT/AUV/models/remus100.m` (MIT licence, blob
//! `0e571821`) and the MSS functions it calls, reproduced to round-off; see `docs/MODEL.md`.

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::params::parameters;
use crate::actuator::sat;
use crate::added_mass::{c_a, imlay61};
use crate::crossflow::cylinder_strips;
use crate::current::CurrentFrame;
use crate::damping::{DampingTimeConstants, linear_damping};
use crate::kinematics::{EulerTrig, eta_dot_trig};
use crate::lift_drag::force_lift_drag;
use crate::restoring::{g_eta_trig, gravity_wgs84};
use crate::rigid_body::{c_rb_from_cg, c_rb_times_from_cg, m_rb_from_cg};
use crate::vehicle::{check_finite, require_positive};
use crate::{Current, Eta, ModelError, Nu, Vehicle};

/// The 12-component state `[u v w p q r x y z phi theta psi]` (m/s, rad/s, m, rad).
pub type Remus100State = SVector<f64, 12>;
/// The 3 commands `[delta_r delta_s n_rpm]` (rad, rad, rpm), saturated inside the model.
pub type Remus100Command = SVector<f64, 3>;

parameters! {
    /// Parameters of the REMUS 100. Every default is the value in MSS `remus100.m` (or the MSS
    /// function named on its line).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    pub struct Remus100Params {
        /// Hull length L (m).
        pub length: f64,
        /// Hull diameter D (m).
        pub diameter: f64,
        /// Planform area as a fraction of L D (-).
        pub planform_fraction: f64,
        /// Scale of the spheroid semi-axes a = s L/2, b = s D/2 (-), chosen to give m = 31.9 kg.
        pub spheroid_scale: f64,
        /// Added roll inertia as a fraction of I_x, r44 (-).
        pub r44: f64,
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
        /// Latitude that sets g (rad).
        pub latitude: f64,
        /// Water density in the added mass, lift/drag and fin forces (kg/m^3).
        pub rho: f64,
        /// Water density used for the rigid-body mass of the spheroid (kg/m^3).
        pub rho_mass: f64,
        /// Water density in the cross-flow drag (kg/m^3).
        pub rho_crossflow: f64,
        /// Hull drag coefficient C_d (-), on the frontal area pi b^2.
        pub cd_hull: f64,
        /// Propeller diameter (m).
        pub prop_diameter: f64,
        /// Thrust deduction number t (-).
        pub thrust_deduction: f64,
        /// Advance-speed ratio, V_a = ratio U (-); 1 - w with wake fraction w.
        pub advance_ratio: f64,
        /// Largest advance number of the linear K_T, K_Q fits (-).
        pub ja_max: f64,
        /// Thrust coefficient at J_a = 0 (-).
        pub kt_0: f64,
        /// Torque coefficient at J_a = 0 (-).
        pub kq_0: f64,
        /// Thrust coefficient at J_a = ja_max (-).
        pub kt_max: f64,
        /// Torque coefficient at J_a = ja_max (-).
        pub kq_max: f64,
        /// Scale of the propeller roll moment (-); MSS divides it by 10.
        pub prop_roll_scale: f64,
        /// Area of one fin (m^2); rudder and stern plane each have two.
        pub fin_area: f64,
        /// Rudder lift coefficient C_L_delta_r (-).
        pub cl_delta_r: f64,
        /// Stern-plane lift coefficient C_L_delta_s (-).
        pub cl_delta_s: f64,
        /// Surge time constant T1 of the low-speed linear damping (s).
        pub t_surge: f64,
        /// Sway (and heave) time constant T2 (s).
        pub t_sway: f64,
        /// Yaw time constant T6 (s).
        pub t_yaw: f64,
        /// Relative damping ratio in roll zeta4 (-).
        pub zeta_roll: f64,
        /// Relative damping ratio in pitch zeta5 (-).
        pub zeta_pitch: f64,
        /// Fin deflection limit (rad).
        pub delta_max: f64,
        /// Propeller speed limit (rpm).
        pub n_max_rpm: f64,
    }
}

impl Default for Remus100Params {
    fn default() -> Self {
        Self {
            length: 1.6,                         // MSS remus100.m, L_auv
            diameter: 0.19,                      // MSS remus100.m, D_auv
            planform_fraction: 0.7,              // MSS remus100.m, S = 0.7 L D
            spheroid_scale: 1.0096,              // MSS remus100.m, a = 1.0096 L/2
            r44: 0.3,                            // MSS remus100.m, r44
            x_g: 0.0,                            // MSS remus100.m, r_bG
            y_g: 0.0,                            // MSS remus100.m, r_bG
            z_g: 0.02,                           // MSS remus100.m, r_bG
            x_b: 0.0,                            // MSS remus100.m, r_bB
            y_b: 0.0,                            // MSS remus100.m, r_bB
            z_b: 0.0,                            // MSS remus100.m, r_bB
            latitude: 63.446827f64.to_radians(), // MSS remus100.m, mu (Trondheim)
            rho: 1026.0,                         // MSS remus100.m, imlay61.m, forceLiftDrag.m
            rho_mass: 1025.0,                    // MSS spheroid.m
            rho_crossflow: 1025.0,               // MSS crossFlowDrag.m
            cd_hull: 0.42,                       // MSS remus100.m, Cd (Allen et al. 2000)
            prop_diameter: 0.14,                 // MSS remus100.m, D_prop
            thrust_deduction: 0.1,               // MSS remus100.m, t_prop
            advance_ratio: 0.944,                // MSS remus100.m, Va = 0.944 U
            ja_max: 0.6632,                      // MSS remus100.m, Ja_max
            kt_0: 0.4566,                        // MSS remus100.m, KT_0
            kq_0: 0.0700,                        // MSS remus100.m, KQ_0
            kt_max: 0.1798,                      // MSS remus100.m, KT_max
            kq_max: 0.0312,                      // MSS remus100.m, KQ_max
            prop_roll_scale: 0.1,                // MSS remus100.m, tau(4) = K_prop / 10
            fin_area: 0.00665,                   // MSS remus100.m, S_fin
            cl_delta_r: 0.5,                     // MSS remus100.m, CL_delta_r
            cl_delta_s: 0.7,                     // MSS remus100.m, CL_delta_s
            t_surge: 20.0,                       // MSS remus100.m, T1
            t_sway: 20.0,                        // MSS remus100.m, T2
            t_yaw: 1.0,                          // MSS remus100.m, T6
            zeta_roll: 0.3,                      // MSS remus100.m, zeta4
            zeta_pitch: 0.8,                     // MSS remus100.m, zeta5
            delta_max: 20f64.to_radians(),       // MSS remus100.m, delta_max
            n_max_rpm: 1525.0,                   // MSS remus100.m, n_max
        }
    }
}

impl Remus100Params {
    /// The same vehicle with one water density everywhere (MSS mixes 1025 and 1026 kg/m^3).
    pub fn with_uniform_density(mut self, rho: f64) -> Self {
        self.rho = rho;
        self.rho_mass = rho;
        self.rho_crossflow = rho;
        self
    }

    /// Spheroid semi-axes `(a, b)` (m).
    pub fn semi_axes(&self) -> (f64, f64) {
        (
            self.spheroid_scale * self.length / 2.0,
            self.spheroid_scale * self.diameter / 2.0,
        )
    }

    /// Mass of the spheroid `m = 4/3 pi rho_mass a b^2` (kg), MSS `spheroid.m`.
    pub fn mass(&self) -> f64 {
        let (a, b) = self.semi_axes();
        4.0 / 3.0 * std::f64::consts::PI * self.rho_mass * a * b * b
    }

    /// Inertia of the spheroid about its CG,
    /// `I_g = diag(2/5 m b^2, 1/5 m (a^2 + b^2), 1/5 m (a^2 + b^2))` (kg m^2), MSS `spheroid.m`.
    pub fn i_g(&self) -> Matrix3<f64> {
        let (a, b) = self.semi_axes();
        let m = self.mass();
        let i_x = (2.0 / 5.0) * m * b * b;
        let i_y = (1.0 / 5.0) * m * (a * a + b * b);
        Matrix3::from_diagonal(&Vector3::new(i_x, i_y, i_y))
    }

    /// Centre of gravity `r_bg` (m).
    pub fn r_bg(&self) -> Vector3<f64> {
        Vector3::new(self.x_g, self.y_g, self.z_g)
    }

    /// Centre of buoyancy `r_bb` (m).
    pub fn r_bb(&self) -> Vector3<f64> {
        Vector3::new(self.x_b, self.y_b, self.z_b)
    }
}

/// Switches that replace MSS behaviour by corrected physics. The defaults reproduce MSS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Remus100Corrections {
    /// Use `U_g = sqrt(u^2 + v^2)` in the low-speed surge damping; MSS has `u^1`.
    pub speed_over_ground_squared: bool,
    /// How the NED current is turned into the body frame (MSS: psi only).
    pub current_frame: CurrentFrame,
}

impl Remus100Corrections {
    /// Every correction on (the uniform density is a parameter choice:
    /// [`Remus100Params::with_uniform_density`]).
    pub fn all() -> Self {
        Self {
            speed_over_ground_squared: true,
            current_frame: CurrentFrame::Full,
        }
    }
}

/// The REMUS 100 model with its constant matrices built once.
#[derive(Debug, Clone)]
pub struct Remus100 {
    params: Remus100Params,
    corrections: Remus100Corrections,
    m_rb: Matrix6<f64>,
    m_a: Matrix6<f64>,
    m: Matrix6<f64>,
    /// M^-1, formed once: the mass matrix is constant.
    m_inv: Matrix6<f64>,
    d_linear: Matrix6<f64>,
    weight: f64,
    planform: f64,
    cd_0: f64,
    mass: f64,
    i_g: Matrix3<f64>,
}

impl Default for Remus100 {
    fn default() -> Self {
        Self::new(Remus100Params::default(), Remus100Corrections::default())
            .expect("the MSS parameters of the REMUS 100 are valid")
    }
}

impl Remus100 {
    /// Build the model; fails on parameters it cannot use.
    pub fn new(
        params: Remus100Params,
        corrections: Remus100Corrections,
    ) -> Result<Self, ModelError> {
        let positive = [
            ("length", params.length),
            ("diameter", params.diameter),
            ("spheroid_scale", params.spheroid_scale),
            ("rho", params.rho),
            ("rho_mass", params.rho_mass),
            ("rho_crossflow", params.rho_crossflow),
            ("prop_diameter", params.prop_diameter),
            ("ja_max", params.ja_max),
            ("t_surge", params.t_surge),
            ("t_sway", params.t_sway),
            ("t_yaw", params.t_yaw),
            ("delta_max", params.delta_max),
            ("n_max_rpm", params.n_max_rpm),
        ];
        require_positive(Self::NAME, &positive)?;
        if params.length <= params.diameter {
            return Err(ModelError::InvalidParameter {
                vehicle: Self::NAME,
                name: "length",
                value: params.length,
                expected: "longer than the diameter (a prolate spheroid, a > b)",
            });
        }
        if params.z_g - params.z_b <= 0.0 {
            return Err(ModelError::InvalidParameter {
                vehicle: Self::NAME,
                name: "z_g",
                value: params.z_g,
                expected: "below the centre of buoyancy (z_g > z_b), so BG > 0",
            });
        }
        let (a, b) = params.semi_axes();
        let mass = params.mass();
        let i_g = params.i_g();
        let m_rb = m_rb_from_cg(mass, &params.r_bg(), &i_g);
        let m_a = imlay61(a, b, params.r44, params.rho);
        let m = m_rb + m_a;
        let m_inv = m
            .try_inverse()
            .filter(|inv| inv.iter().all(|v| v.is_finite()))
            .ok_or(ModelError::SingularMassMatrix {
                vehicle: Self::NAME,
            })?;
        let weight = mass * gravity_wgs84(params.latitude);
        let d_linear = linear_damping(
            &DampingTimeConstants {
                t_surge: params.t_surge,
                t_sway: params.t_sway,
                t_yaw: params.t_yaw,
                zeta_roll: params.zeta_roll,
                zeta_pitch: params.zeta_pitch,
            },
            &m,
            weight,
            &params.r_bg(),
            &params.r_bb(),
        );
        let planform = params.planform_fraction * params.length * params.diameter;
        let cd_0 = params.cd_hull * std::f64::consts::PI * b * b / planform;
        Ok(Self {
            params,
            corrections,
            m_rb,
            m_a,
            m,
            m_inv,
            d_linear,
            weight,
            planform,
            cd_0,
            mass,
            i_g,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &Remus100Params {
        &self.params
    }

    /// The rigid-body mass matrix M_RB (MSS `spheroid.m`).
    pub fn m_rb(&self) -> Matrix6<f64> {
        self.m_rb
    }

    /// The added-mass matrix M_A (MSS `imlay61.m`).
    pub fn m_a(&self) -> Matrix6<f64> {
        self.m_a
    }

    /// Weight W = m g(latitude) (N); the buoyancy equals it (neutrally buoyant).
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// `C(nu) = C_RB(nu_2) + C_A(nu_r)` with the entries MSS zeroes by hand.
    ///
    /// # Deviation from source
    /// None: as MSS, `C_A` (5,3), (3,5), (5,1), (1,5), (6,1), (1,6), (6,2), (2,6) (1-based)
    /// are set to zero ("can destabilize the model if quadratic rotational damping is
    /// missing"). The pairs are zeroed together, so C stays skew-symmetric.
    pub fn coriolis(&self, nu: &Vector6<f64>, nu_r: &Vector6<f64>) -> Matrix6<f64> {
        let c_rb = c_rb_from_cg(
            self.mass,
            &self.params.r_bg(),
            &self.i_g,
            &nu.fixed_rows::<3>(3).into(),
        );
        c_rb + self.c_a_without_munk(nu_r)
    }

    /// The diagonal of the damping matrix: linear, with the surge term faded by
    /// `exp(-3 U_g)` (MSS remus100.m).
    fn damping_diagonal(&self, nu: &Nu) -> Result<Vector6<f64>, ModelError> {
        let mut d = self.d_linear.diagonal();
        let u_g_arg = if self.corrections.speed_over_ground_squared {
            nu.u().powi(2) + nu.v().powi(2)
        } else {
            // MSS: U_g = sqrt(nu(1)^1 + nu(2)^2)
            nu.u() + nu.v().powi(2)
        };
        if u_g_arg < 0.0 {
            return Err(ModelError::OutsideValidity {
                vehicle: <Self as Vehicle>::NAME,
                quantity: "u",
                value: nu.u(),
                valid: "u >= -v^2 (MSS U_g = sqrt(u + v^2)); enable speed_over_ground_squared",
            });
        }
        let u_g = u_g_arg.sqrt();
        d[0] *= (-3.0 * u_g).exp();
        Ok(d)
    }

    /// The propeller's thrust and roll moment and the fins' forces: drag, rudder sway
    /// force, stern-plane heave force, and their moments about CO (MSS remus100.m).
    fn tau_actuators(
        &self,
        nu_r: &Vector6<f64>,
        delta_r: f64,
        delta_s: f64,
        x_prop: f64,
        k_prop: f64,
    ) -> Vector6<f64> {
        let p = &self.params;
        let (a, _) = p.semi_axes();
        let (x_r, x_s) = (-a, -a);
        let a_r = 2.0 * p.fin_area;
        let a_s = 2.0 * p.fin_area;
        let u_rh2 = nu_r[0].powi(2) + nu_r[1].powi(2);
        let u_rv2 = nu_r[0].powi(2) + nu_r[2].powi(2);
        let x_fin_r = -0.5 * p.rho * u_rh2 * a_r * p.cl_delta_r * delta_r * delta_r;
        let x_fin_s = -0.5 * p.rho * u_rv2 * a_s * p.cl_delta_s * delta_s * delta_s;
        let tau_rudder = -0.5 * p.rho * u_rh2 * a_r * p.cl_delta_r * delta_r;
        let tau_stern = -0.5 * p.rho * u_rv2 * a_s * p.cl_delta_s * delta_s;
        Vector6::new(
            (1.0 - p.thrust_deduction) * x_prop + x_fin_r + x_fin_s,
            tau_rudder,
            tau_stern,
            k_prop * p.prop_roll_scale,
            -x_s * tau_stern,
            x_r * tau_rudder,
        )
    }

    /// `C(nu, nu_r) nu_r` of [`Remus100::coriolis`], with `C_RB` applied through
    /// [`c_rb_times_from_cg`] instead of formed (the model's hot path; equal up to
    /// round-off).
    pub fn coriolis_times(&self, nu: &Vector6<f64>, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let c_rb = c_rb_times_from_cg(
            self.mass,
            &self.params.r_bg(),
            &self.i_g,
            &nu.fixed_rows::<3>(3).into(),
            nu_r,
        );
        c_rb + self.c_a_without_munk(nu_r) * nu_r
    }

    /// `C_A(nu_r)` with the entries MSS `remus100.m` zeroes (the Munk moments, since only
    /// linear damping is used).
    fn c_a_without_munk(&self, nu_r: &Vector6<f64>) -> Matrix6<f64> {
        let mut c_a = c_a(&self.m_a, nu_r);
        for (i, j) in [
            (4, 2),
            (2, 4),
            (4, 0),
            (0, 4),
            (5, 0),
            (0, 5),
            (5, 1),
            (1, 5),
        ] {
            c_a[(i, j)] = 0.0;
        }
        c_a
    }

    /// Propeller thrust and roll moment `(X_prop, K_prop)` (N, N m) for `n_p` in rev/s.
    ///
    /// # Model
    /// Linear fits `K_T = K_T0 + (K_Tmax - K_T0)/J_max J_a`, the same for K_Q, with
    /// `J_a = V_a / (n D)`; forward: `X = rho D^4 (K_T0 |n| n + (K_Tmax - K_T0)/J_max (V_a/D) |n|)`,
    /// and `K = rho D^5 (...)` likewise; reverse (n <= 0): `X = rho D^4 K_T0 |n| n`.
    ///
    /// # Source
    /// MSS `remus100.m`; Allen et al. (2000); Wageningen B-series fits.
    fn propeller(&self, n_p: f64, speed: f64) -> (f64, f64) {
        let p = &self.params;
        let d = p.prop_diameter;
        let rho = p.rho;
        let v_a = p.advance_ratio * speed;
        if n_p > 0.0 {
            (
                rho * d.powi(4)
                    * (p.kt_0 * n_p.abs() * n_p
                        + (p.kt_max - p.kt_0) / p.ja_max * (v_a / d) * n_p.abs()),
                rho * d.powi(5)
                    * (p.kq_0 * n_p.abs() * n_p
                        + (p.kq_max - p.kq_0) / p.ja_max * (v_a / d) * n_p.abs()),
            )
        } else {
            (
                rho * d.powi(4) * p.kt_0 * n_p.abs() * n_p,
                rho * d.powi(5) * p.kq_0 * n_p.abs() * n_p,
            )
        }
    }
}

impl Vehicle for Remus100 {
    type State = Remus100State;
    type Command = Remus100Command;
    const NAME: &'static str = "remus100";
    const STATE_NAMES: &'static [&'static str] = &[
        "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi",
    ];
    const COMMAND_NAMES: &'static [&'static str] = &["delta_r", "delta_s", "n_rpm"];

    fn mass_matrix(&self) -> Matrix6<f64> {
        self.m
    }

    /// `x_dot = [nu_c_dot + M^-1 (tau + tau_liftdrag + tau_crossflow - C nu_r - D nu_r - g);
    /// J(eta) nu]`.
    ///
    /// # Source
    /// \[Fossen2021\] Eq. 8.1 and Sec. 8.4; MSS `remus100.m`.
    ///
    /// # Deviation from source
    /// With [`Remus100Corrections::speed_over_ground_squared`] off (the default, as MSS),
    /// `U_g = sqrt(u + v^2)` is imaginary for `u < -v^2`; that is refused as
    /// [`ModelError::OutsideValidity`]. Non-finite results are [`ModelError::NonFinite`].
    fn xdot(
        &self,
        x: &Remus100State,
        ui: &Remus100Command,
        current: &Current,
    ) -> Result<Remus100State, ModelError> {
        let p = &self.params;
        let nu_v: Vector6<f64> = x.fixed_rows::<6>(0).into();
        let nu = Nu(nu_v);
        let eta = Eta::new(x[6], x[7], x[8], x[9], x[10], x[11]);

        // Amplitude saturation of the commands (MSS remus100.m).
        let delta_r = sat(ui[0], p.delta_max);
        let delta_s = sat(ui[1], p.delta_max);
        let n_p = sat(ui[2], p.n_max_rpm) / 60.0; // rev/s

        // Ocean current in BODY and relative velocity.
        let trig = EulerTrig::new(eta.phi(), eta.theta(), eta.psi());
        let (nu_c, nu_c_dot) = current.body(
            self.corrections.current_frame,
            &trig,
            eta.psi(),
            &nu.angular(),
        );
        let nu_r = nu_v - nu_c;
        let alpha = nu_r[2].atan2(nu_r[0]);
        let u_r_speed = (nu_r[0].powi(2) + nu_r[1].powi(2) + nu_r[2].powi(2)).sqrt();
        let speed = (nu.u().powi(2) + nu.v().powi(2) + nu.w().powi(2)).sqrt();

        let (x_prop, k_prop) = self.propeller(n_p, speed);

        // Coriolis and damping: C(nu, nu_r) nu_r and the diagonal D nu_r, without forming
        // 6x6 products (the terms of MSS remus100.m, to round-off).
        let c_nu_r = self.coriolis_times(&nu_v, &nu_r);
        let d = self.damping_diagonal(&nu)?;

        let tau_liftdrag = force_lift_drag(
            p.diameter,
            self.planform,
            self.cd_0,
            alpha,
            u_r_speed,
            p.rho,
        );
        let tau_crossflow =
            cylinder_strips(p.length, p.diameter, p.diameter, p.rho_crossflow, &nu_r);
        let g = g_eta_trig(
            self.weight,
            self.weight,
            trig.sphi,
            trig.cphi,
            trig.sth,
            trig.cth,
            &p.r_bg(),
            &p.r_bb(),
        );

        let tau = self.tau_actuators(&nu_r, delta_r, delta_s, x_prop, k_prop);

        // M nu_r_dot + C nu_r + D nu_r + g = tau + tau_liftdrag + tau_crossflow
        let rhs = tau + tau_liftdrag + tau_crossflow - c_nu_r - d.component_mul(&nu_r) - g;
        let nu_dot = nu_c_dot + self.m_inv * rhs;
        let eta_dot = eta_dot_trig(&trig, &nu)?;
        let mut xdot = Remus100State::zeros();
        xdot.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        xdot.fixed_rows_mut::<6>(6).copy_from(&eta_dot);
        check_finite(Self::NAME, Self::STATE_NAMES, xdot)
    }
}

impl crate::Actuated for Remus100 {
    const INPUT_NAMES: &'static [&'static str] = &["delta_r", "delta_s"];

    fn thrust_max(&self) -> f64 {
        self.params.n_max_rpm
    }

    fn operating_point(&self, u0: f64, depth: f64, n_rpm: f64) -> (Remus100State, Remus100Command) {
        let mut x = Remus100State::zeros();
        x[0] = u0;
        x[8] = depth;
        (x, Remus100Command::new(0.0, 0.0, n_rpm))
    }

    fn set_thrust(&self, _x: &mut Remus100State, u: &mut Remus100Command, n_rpm: f64) {
        u[2] = n_rpm;
    }

    fn set_input(&self, _x: &mut Remus100State, u: &mut Remus100Command, fin: usize, delta: f64) {
        u[fin] = delta;
    }

    fn input(&self, _x: &Remus100State, u: &Remus100Command, fin: usize) -> f64 {
        sat(u[fin], self.params.delta_max)
    }

    fn thrust(&self, _x: &Remus100State, u: &Remus100Command) -> f64 {
        u[2]
    }
}

impl crate::BuiltIn for Remus100 {
    type Params = Remus100Params;
    const DESCRIPTION: &'static str = "REMUS 100, MSS remus100.m: 12 states, 3 commands";
    const CORRECTIONS: &'static [&'static str] = &[
        "speed_over_ground_squared",
        "current_frame",
        "uniform_density",
    ];
    // The density of its spheroid (MSS spheroid.m) scales mass and inertia together.
    const MASS_PARAMETERS: &'static [&'static str] = &["rho_mass"];
    const INERTIA_PARAMETERS: &'static [&'static str] = &[];
    const ACTUATOR_NAMES: &'static [&'static str] = &["delta_r", "delta_s", "n_rpm"];

    /// Rudder and stern plane as they act (saturated commands; no actuator states) and the
    /// propeller (rpm).
    fn actuators(&self, x: &Remus100State, u: &Remus100Command, out: &mut [f64]) {
        use crate::Actuated;
        out[0] = self.input(x, u, 0);
        out[1] = self.input(x, u, 1);
        out[2] = Actuated::thrust(self, x, u);
    }

    /// `uniform_density`: one water density, 1026 kg/m^3 (MSS mixes 1025 and 1026).
    fn build(params: Remus100Params, physics: &crate::Physics) -> Result<Self, ModelError> {
        physics.check::<Self>()?;
        let mut c = Remus100Corrections::default();
        if physics.wants::<Self>("speed_over_ground_squared") {
            c.speed_over_ground_squared = true;
        }
        if physics.wants::<Self>("current_frame") {
            c.current_frame = Remus100Corrections::all().current_frame;
        }
        let params = if physics.wants::<Self>("uniform_density") {
            params.with_uniform_density(1026.0)
        } else {
            params
        };
        Self::new(params, c)
    }
    fn params(&self) -> &Remus100Params {
        &self.params
    }
    fn hull(&self) -> crate::hull::Hull {
        crate::hull::Hull::Revolution(crate::hull::HullProfile::myring_remus(
            self.params.length,
            self.params.diameter,
        ))
    }
    fn mass_properties(&self) -> crate::MassProperties {
        let m = self.params.mass();
        let i = self.params.i_g();
        crate::MassProperties {
            rho: self.params.rho,
            g: self.weight() / m,
            mass: m,
            buoyancy: self.weight(),
            inertia: [i[(0, 0)], i[(1, 1)], i[(2, 2)]],
            waterline: None,
        }
    }
}
