//! `[plant]`: the nonlinear vehicle or a linear plane model, at a trim speed.

use super::*;

/// Linear or nonlinear plant: `kind = "nonlinear"`, or `kind = "linear"` with its `plane`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantKind {
    /// The full nonlinear 6-DOF vehicle.
    Nonlinear,
    /// A linear single-plane model (steering or diving) at `speed`.
    Linear(Plane),
}

impl PlantKind {
    /// The plane of a linear plant.
    pub fn linear_plane(self) -> Option<Plane> {
        match self {
            PlantKind::Linear(p) => Some(p),
            PlantKind::Nonlinear => None,
        }
    }

    /// `true` for a linear plane model.
    pub fn is_linear(self) -> bool {
        matches!(self, PlantKind::Linear(_))
    }
}

/// The names `kind` takes.
#[derive(Deserialize)]
#[serde(rename_all = "kebab-case")]
enum KindName {
    Nonlinear,
    Linear,
}

pub use fathom_model::Plane;

/// Which linear model: the seed paper's (eq. 14, 19) or the Jacobian sub-block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinearModelKind {
    /// Seed eq. 14 (steering) and eq. 19 (diving), from the coefficients.
    Paper,
    /// The sub-block of the numerical linearization.
    Jacobian,
}

/// The plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantSpec {
    /// `nonlinear`, or `linear` in a plane.
    pub kind: PlantKind,
    /// Linear model the controllers are designed on (and, for a linear plant, simulated);
    /// default: the paper's where the vehicle has them, else the Jacobian's.
    pub model: Option<LinearModelKind>,
    /// Trim forward speed (m/s): the linearization point and the initial speed. Needed only
    /// where a trim is used (a linear plant, a designed controller, an initial speed or
    /// propeller speed left to the trim); given, the trim is always made.
    pub speed: Option<f64>,
    /// Propeller command (rpm); default: the trim propeller speed.
    pub propeller_rpm: Option<f64>,
}

impl<'de> Deserialize<'de> for PlantSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut t = crate::tagged::Parts::read(d)?;
        let kind = match (t.take("kind", || None)?, t.opt("plane")?) {
            (KindName::Nonlinear, None) => PlantKind::Nonlinear,
            (KindName::Linear, Some(p)) => PlantKind::Linear(p),
            (KindName::Linear, None) => {
                return Err(D::Error::custom(
                    "`kind`: a linear plant needs `plane = \"steering\"` or `\"diving\"`",
                ));
            }
            (KindName::Nonlinear, Some(_)) => {
                return Err(D::Error::custom(
                    "`plane`: only a linear plant has a plane (the nonlinear vehicle has both)",
                ));
            }
        };
        let spec = Self {
            kind,
            model: t.opt("model")?,
            speed: t.opt("speed")?,
            propeller_rpm: t.opt("propeller_rpm")?,
        };
        t.finish(&["kind", "plane", "model", "speed", "propeller_rpm"])?;
        Ok(spec)
    }
}

impl PlantSpec {
    /// Speed and propeller in range.
    pub(super) fn check(&self) -> Check {
        if let Some(speed) = self.speed {
            positive("plant.speed", speed, "the trim speed (m/s)")?;
        }
        if let Some(n) = self.propeller_rpm
            && !n.is_finite()
        {
            return Err((
                "plant.propeller_rpm".into(),
                "must be a finite number (rpm)".into(),
            ));
        }
        Ok(())
    }
}
