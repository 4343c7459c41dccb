//! The vehicle file: what a user writes to describe a vehicle without Rust (docs/VEHICLES.md,
//! "A vehicle defined in a file"). Parsed by serde from TOML; every number in SI units with
//! SNAME names. The scene crate reads the file and reports its errors at their line.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// Short name (recordings, reports).
    pub name: String,
    /// One line on the vehicle and its source.
    #[serde(default)]
    pub description: String,
    /// Water density (kg/m^3).
    #[serde(default = "default_rho")]
    pub rho: f64,
    /// Acceleration of gravity (m/s^2).
    #[serde(default = "default_g")]
    pub g: f64,
    /// Mass, inertia, CG and CB.
    pub rigid_body: RigidBodySpec,
    /// Added mass: SNAME diagonal derivatives, or the whole matrix.
    #[serde(default)]
    pub added_mass: AddedMassSpec,
    /// Linear and quadratic damping.
    #[serde(default)]
    pub damping: DampingSpec,
    /// The frame as a box (contacts and drawing).
    pub hull: BoxSpec,
    /// The thrusters, in command order.
    #[serde(default, rename = "thruster")]
    pub thrusters: Vec<ThrusterSpec>,
    /// The control surfaces, in command order after the thrusters.
    #[serde(default, rename = "fin")]
    pub fins: Vec<FinSpec>,
    /// Named thrust curves `[[command, thrust N], ...]`, increasing in the command.
    #[serde(default)]
    pub tables: BTreeMap<String, Vec<[f64; 2]>>,
}

fn default_rho() -> f64 {
    1025.0
}
fn default_g() -> f64 {
    9.81
}

/// Mass, inertia about the CG, CG and CB from the CO; the buoyancy as a force or a volume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodySpec {
    /// Mass m (kg).
    pub mass: f64,
    /// `[I_x, I_y, I_z]` about the CG, or the whole 3x3 dyadic row by row (kg m^2).
    pub inertia: Inertia,
    /// CG from the CO (m).
    #[serde(default, deserialize_with = "crate::exact::array")]
    pub cg: [f64; 3],
    /// CB from the CO (m).
    #[serde(default, deserialize_with = "crate::exact::array")]
    pub cb: [f64; 3],
    /// Buoyancy B (N); or give `volume`.
    pub buoyancy: Option<f64>,
    /// Displaced volume (m^3): B = rho g V.
    pub volume: Option<f64>,
}

/// Principal moments, or the whole inertia dyadic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Inertia {
    /// `[I_x, I_y, I_z]`.
    Principal([f64; 3]),
    /// Row by row.
    Full([[f64; 3]; 3]),
}

/// Added mass (kg, kg m^2): the SNAME derivatives on the diagonal (each <= 0), or `matrix`,
/// the whole M_A (symmetric, positive semi-definite).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[expect(non_snake_case, reason = "SNAME notation")]
#[allow(missing_docs, reason = "the SNAME names say it; docs/VEHICLES.md")]
pub struct AddedMassSpec {
    #[serde(default)]
    pub X_udot: f64,
    #[serde(default)]
    pub Y_vdot: f64,
    #[serde(default)]
    pub Z_wdot: f64,
    #[serde(default)]
    pub K_pdot: f64,
    #[serde(default)]
    pub M_qdot: f64,
    #[serde(default)]
    pub N_rdot: f64,
    /// The whole M_A, row by row, instead of the diagonal.
    pub matrix: Option<[[f64; 6]; 6]>,
}

/// Damping: `tau_damp = D_l nu_r + D_q (|nu_r| nu_r)`, SNAME signs (coefficients <= 0).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// `X_u Y_v Z_w K_p M_q N_r` (N s/m, N m s).
    #[serde(default)]
    pub linear: LinearDamping,
    /// `X_uu` (X_{u|u|}) ... `N_rr` (N s^2/m^2, N m s^2).
    #[serde(default)]
    pub quadratic: QuadraticDamping,
}

/// Linear damping derivatives, or `matrix`, the whole `-D_l` in SNAME signs.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[expect(non_snake_case, reason = "SNAME notation")]
#[allow(missing_docs, reason = "the SNAME names say it; docs/VEHICLES.md")]
pub struct LinearDamping {
    #[serde(default)]
    pub X_u: f64,
    #[serde(default)]
    pub Y_v: f64,
    #[serde(default)]
    pub Z_w: f64,
    #[serde(default)]
    pub K_p: f64,
    #[serde(default)]
    pub M_q: f64,
    #[serde(default)]
    pub N_r: f64,
    /// The whole linear damping matrix in SNAME signs (`tau = matrix nu_r`).
    pub matrix: Option<[[f64; 6]; 6]>,
}

/// Quadratic damping derivatives `X_{u|u|}` ... (written `X_uu` ...), or `matrix`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[expect(non_snake_case, reason = "SNAME notation")]
#[allow(missing_docs, reason = "the SNAME names say it; docs/VEHICLES.md")]
pub struct QuadraticDamping {
    #[serde(default)]
    pub X_uu: f64,
    #[serde(default)]
    pub Y_vv: f64,
    #[serde(default)]
    pub Z_ww: f64,
    #[serde(default)]
    pub K_pp: f64,
    #[serde(default)]
    pub M_qq: f64,
    #[serde(default)]
    pub N_rr: f64,
    /// The whole quadratic damping matrix in SNAME signs instead of the diagonal
    /// (`tau = matrix (|nu_r| nu_r)`, negative semi-definite).
    pub matrix: Option<[[f64; 6]; 6]>,
}

/// A box centred on the CO (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Along x (m).
    pub length: f64,
    /// Along y (m).
    pub width: f64,
    /// Along z (m).
    pub height: f64,
}

/// One thruster: where it is, which way it pushes, its thrust curve, limits and lag.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrusterSpec {
    /// Name (recording columns).
    pub name: String,
    /// Position from the CO (m).
    #[serde(deserialize_with = "crate::exact::array")]
    pub position: [f64; 3],
    /// Direction of positive thrust (normalised when built; not zero).
    #[serde(deserialize_with = "crate::exact::array")]
    pub direction: [f64; 3],
    /// The command range `[min, max]` (the command's own unit).
    #[serde(deserialize_with = "crate::exact::array")]
    pub limits: [f64; 2],
    /// First-order lag of the thruster's command (s); 0: none.
    #[serde(default)]
    pub time_constant: f64,
    /// Thrust as a function of the command.
    pub thrust: ThrustCurve,
    /// The allocation's weight of this thruster (> 0; MSS `allocPseudoinverse`'s `W`): of
    /// the thrusts that give a wrench, the allocation takes the least `sum w_i T_i^2`, so a
    /// heavier thruster works less. 1 by default.
    #[serde(default = "default_weight")]
    pub weight: f64,
}

fn default_weight() -> f64 {
    1.0
}

/// A control surface: lift `1/2 rho A C_L_delta delta u_r |u_r|` along `lift` at `position`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinSpec {
    /// Name.
    pub name: String,
    /// Centre of pressure from the CO (m).
    #[serde(deserialize_with = "crate::exact::array")]
    pub position: [f64; 3],
    /// Direction of the lift at a positive deflection and forward flow (normalised; not
    /// zero).
    #[serde(deserialize_with = "crate::exact::array")]
    pub lift: [f64; 3],
    /// Planform area A (m^2).
    pub area: f64,
    /// Lift slope C_L_delta (1/rad).
    pub cl_delta: f64,
    /// Deflection limit (rad).
    pub limit: f64,
    /// First-order lag of the deflection (s); 0: none.
    #[serde(default)]
    pub time_constant: f64,
}

/// `T = k n |n|` (with `k_astern` for n < 0, default k), or a named table of `[tables]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrustCurve {
    /// `T = k n |n|` ahead (N per unit^2).
    pub k: Option<f64>,
    /// Astern coefficient (default `k`).
    pub k_astern: Option<f64>,
    /// The name of a `[tables]` curve.
    pub table: Option<String>,
}

/// A vehicle file's scalar parameters a scene may override: the water density and gravity
/// (the rest of the file is tables, thrusters and fins).
impl crate::Parameters for VehicleFile {
    fn slots(&mut self) -> Vec<(&'static str, crate::Slot<'_>)> {
        vec![
            ("rho", crate::Slot::Real(&mut self.rho)),
            ("g", crate::Slot::Real(&mut self.g)),
        ]
    }

    fn names(&self) -> Vec<&'static str> {
        vec!["rho", "g"]
    }
}
