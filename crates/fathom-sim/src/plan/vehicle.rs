//! The nominal vehicle of a scene: its base parameters (the defaults or the vehicle file),
//! the overrides by name through the typed slots, its physics, and its hull checked.

use std::collections::BTreeMap;

use fathom_model::vehicles::KindVisitor;
use fathom_model::{AnyVehicle, BuiltIn, Parameters, Slot};
use fathom_scene::VehicleSpec;

use super::{scene_err, unsupported};
use crate::SimError;

/// The largest whole-number parameter (a count of strips, ...) a scene may set.
const MAX_COUNT: f64 = 100_000.0;

/// Apply `overrides` by parameter name to a copy of `defaults`, through its typed slots.
fn with_params<P: Parameters + Clone>(
    defaults: &P,
    overrides: &BTreeMap<String, f64>,
    vehicle: &str,
) -> Result<P, SimError> {
    let mut params = defaults.clone();
    for (k, v) in overrides {
        let key = format!("vehicle.params.{k}");
        match params.slot(k) {
            Some(Slot::Count(slot)) => {
                // A count: cast from the float only inside a range a model can loop over.
                if !(v.fract() == 0.0 && (1.0..=MAX_COUNT).contains(v)) {
                    return Err(scene_err(
                        &key,
                        format!("expected a whole number in 1..={MAX_COUNT}, got {v}"),
                    ));
                }
                *slot = *v as usize;
            }
            Some(Slot::Real(slot)) => {
                if !v.is_finite() {
                    return Err(scene_err(&key, "expected a finite number"));
                }
                *slot = *v;
            }
            None => {
                let names = params.names();
                let near = names
                    .iter()
                    .min_by_key(|n| levenshtein(n, k))
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                return Err(unsupported(
                    &key,
                    format!("{vehicle} has no parameter `{k}`{near}"),
                ));
            }
        }
    }
    Ok(params)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push(
                (prev[j] + usize::from(ca != *cb))
                    .min(prev[j + 1] + 1)
                    .min(cur[j] + 1),
            );
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The nominal vehicle of a scene's `[vehicle]` table: its base parameters (the defaults,
/// or the vehicle file), the overrides by name, its physics; the hull checked.
pub(super) fn nominal_of<V: BuiltIn>(spec: &VehicleSpec) -> Result<(V::Params, V), SimError> {
    let base = V::base_params(spec.definition.as_ref());
    let params = with_params(&base, &spec.params, V::NAME)?;
    let nominal =
        V::build(params.clone(), &spec.physics).map_err(|source| SimError::Parameters {
            key: "vehicle.params".into(),
            source,
        })?;
    nominal
        .hull()
        .check()
        .map_err(|m| scene_err("vehicle.params", m))?;
    Ok((params, nominal))
}

/// The vehicle a scene's `[vehicle]` table describes (as [`crate::Plan::resolve`] makes it,
/// before any uncertainty): for callers that want the model alone (the Python package's
/// `Vehicle`). Errors name the key (`vehicle.params.<name>`).
pub fn vehicle_of(spec: &VehicleSpec) -> Result<AnyVehicle, SimError> {
    struct Of<'a>(&'a VehicleSpec);
    impl KindVisitor for Of<'_> {
        type Output = Result<AnyVehicle, SimError>;
        fn visit<V: BuiltIn>(self) -> Self::Output {
            nominal_of::<V>(self.0).map(|(_, v)| v.into())
        }
    }
    spec.model.visit(Of(spec))
}
