//! `[vehicle]`: the model, its physics and parameters, and the initial state.

use super::*;

pub use fathom_model::{Physics, VehicleKind};

/// The vehicle: model, parameter overrides, initial state.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// A built-in vehicle's name (`fathom_model::VehicleKind::NAMES`).
    pub model: VehicleKind,
    /// `mss` (default: reproduce MSS), `corrected` (every correction), or
    /// `{ only = ["name", ...] }` (the named corrections, docs/MODEL.md).
    #[serde(default)]
    pub physics: Physics,
    /// Parameter overrides by name (SNAME names such as `Z_w`, or `weight`, `z_g`, ...).
    #[serde(default)]
    pub params: BTreeMap<String, f64>,
    /// Initial state; an unset `u` is `plant.speed`, an unset propeller the trim's there.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub initial: InitialState,
    /// For `model = "file"`: the vehicle file, relative to the scene (default: the shipped
    /// `vehicles/bluerov2_heavy.toml`).
    pub file: Option<std::path::PathBuf>,
    /// The vehicle file's contents, read and checked when the scene is parsed.
    #[serde(skip)]
    pub definition: Option<fathom_model::vehicles::file::VehicleFile>,
}

/// Initial state components (SI; angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "the state names")]
pub struct InitialState {
    pub u: Option<f64>,
    pub v: Option<f64>,
    pub w: Option<f64>,
    pub p: Option<f64>,
    pub q: Option<f64>,
    pub r: Option<f64>,
    pub x: Option<f64>,
    pub y: Option<f64>,
    pub z: Option<f64>,
    pub phi_deg: Option<f64>,
    pub theta_deg: Option<f64>,
    pub psi_deg: Option<f64>,
    pub delta_r_deg: Option<f64>,
    pub delta_s_deg: Option<f64>,
    pub n_rpm: Option<f64>,
}

impl InitialState {
    /// The keys, as a scene's `[vehicle] initial` names them.
    pub const KEYS: [&'static str; 15] = [
        "u",
        "v",
        "w",
        "p",
        "q",
        "r",
        "x",
        "y",
        "z",
        "phi_deg",
        "theta_deg",
        "psi_deg",
        "delta_r_deg",
        "delta_s_deg",
        "n_rpm",
    ];

    fn slot(&mut self, key: &str) -> Option<&mut Option<f64>> {
        Some(match key {
            "u" => &mut self.u,
            "v" => &mut self.v,
            "w" => &mut self.w,
            "p" => &mut self.p,
            "q" => &mut self.q,
            "r" => &mut self.r,
            "x" => &mut self.x,
            "y" => &mut self.y,
            "z" => &mut self.z,
            "phi_deg" => &mut self.phi_deg,
            "theta_deg" => &mut self.theta_deg,
            "psi_deg" => &mut self.psi_deg,
            "delta_r_deg" => &mut self.delta_r_deg,
            "delta_s_deg" => &mut self.delta_s_deg,
            "n_rpm" => &mut self.n_rpm,
            _ => return None,
        })
    }

    /// Set the component `key` (a scene key, in its unit) to `value`; `Err` for a key the
    /// table does not have or a value that is not finite.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("initial `{key}` must be finite, got {value}"));
        }
        match self.slot(key) {
            Some(slot) => {
                *slot = Some(value);
                Ok(())
            }
            None => Err(format!(
                "no initial-state key `{key}`; the keys are: {}",
                Self::KEYS.join(", ")
            )),
        }
    }

    /// The components that are set, as `(key, value)` in the order of [`Self::KEYS`].
    pub fn given(&self) -> Vec<(&'static str, f64)> {
        let mut copy = *self;
        Self::KEYS
            .iter()
            .filter_map(|k| copy.slot(k).and_then(|v| v.map(|v| (*k, v))))
            .collect()
    }
}
