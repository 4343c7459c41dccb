//! The scene schema, one module per TOML table. Every key is documented in
//! `docs/SCENES.md`; units are SI and radians, except keys ending in `_deg` (degrees) and
//! `_rpm`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Deserialize;

mod controller;
mod environment;
mod in_code;
mod output;
mod plane_control;
mod plant;
mod reference;
mod scene;
mod simulation;
mod vehicle;
mod waves;
mod world;

pub use controller::*;
pub use environment::*;
pub use in_code::InvalidKey;
pub use output::*;
pub use plane_control::*;
pub use plant::*;
pub use reference::*;
pub use scene::*;
pub use simulation::*;
pub use vehicle::*;
pub use waves::*;
pub use world::*;

/// A quantity a scene gives in SI units (the key `x`: m, rad, or the input's own unit) or,
/// for an angle, in degrees (the key `x_deg`): which one is kept, so an error can name the
/// key as the file spells it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Given<T> {
    /// In SI units.
    Si(T),
    /// In degrees.
    Deg(T),
}

impl Given<f64> {
    /// The value in SI units (degrees turned to radians).
    pub fn si(self) -> f64 {
        match self {
            Given::Si(v) => v,
            Given::Deg(v) => v.to_radians(),
        }
    }
}

impl Given<Vec<f64>> {
    /// The values in SI units (degrees turned to radians).
    pub fn si(&self) -> Vec<f64> {
        match self {
            Given::Si(v) => v.clone(),
            Given::Deg(v) => v.iter().map(|d| d.to_radians()).collect(),
        }
    }

    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Given::Si(v) | Given::Deg(v) => v.len(),
        }
    }

    /// `true` when there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl<T> Given<T> {
    /// `true` when given in degrees.
    pub fn in_degrees(&self) -> bool {
        matches!(self, Given::Deg(_))
    }
}

/// A check's failure: the key path and what is wrong.
pub(crate) type Check = Result<(), (String, String)>;

pub(crate) fn positive(path: &str, v: f64, what: &str) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((
            path.to_owned(),
            format!("{what} must be a finite number > 0, got {v}"),
        ))
    }
}

pub(crate) fn times(path: &str, t: &[f64]) -> Check {
    if t.iter().any(|v| !v.is_finite()) || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err((
            path.to_owned(),
            "times must be finite and increasing".into(),
        ));
    }
    Ok(())
}
