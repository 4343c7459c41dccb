//! The nominal plane models the controllers are designed on, at the trim.

use fathom_control::Plant;
use fathom_model::BuiltIn;
use fathom_model::linearize::{LinearModel, linearize, trim};
use fathom_scene::LinearModelKind;
use nalgebra::{Matrix3, Vector3};

use super::unsupported;
use crate::SimError;

/// The nominal steering and diving models at the trim: the paper's (eq. 14, 19) when the
/// scene asks for them or names none and the vehicle has them, else the Jacobian blocks.
pub(super) fn models<V: BuiltIn>(
    v: &V,
    speed: f64,
    kind: Option<LinearModelKind>,
) -> Result<(f64, Plant, Plant), SimError> {
    let t = trim(v, speed, 10.0).map_err(|source| SimError::Trim {
        key: "plant.speed".into(),
        source,
    })?;
    let paper = v.paper_models(speed, t.n_rpm);
    let (s, d) = match (kind, paper) {
        (Some(LinearModelKind::Paper) | None, Some(p)) => (p.steering, Some(p.diving)),
        (Some(LinearModelKind::Paper), None) => {
            return Err(unsupported(
                "plant.model",
                format!(
                    "the paper's models exist for nps-auv2 only, not {}; use model = \"jacobian\"",
                    V::NAME
                ),
            ));
        }
        (Some(LinearModelKind::Jacobian) | None, _) => {
            let lin = linearize(v, &t).map_err(|source| SimError::Linearize {
                key: "plant.speed".into(),
                source,
            })?;
            (lin.steering(), lin.diving())
        }
    };
    Ok((t.n_rpm, plant_of(&s), d.as_ref().map_or(NO_MODEL, plant_of)))
}

/// The stand-in for a nominal model a scene with only open-loop controllers does without.
pub(super) const NO_MODEL: Plant = Plant {
    a: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    b: Vector3::new(0.0, 0.0, 0.0),
    c: Vector3::new(0.0, 0.0, 0.0),
};

/// The 3-state plant of a linear model.
pub fn plant_of(m: &LinearModel) -> Plant {
    Plant {
        a: Matrix3::from_fn(|i, j| m.a[(i, j)]),
        b: Vector3::from_fn(|i, _| m.b[i]),
        c: Vector3::from_fn(|i, _| m.c[i]),
    }
}
