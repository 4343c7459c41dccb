//! What a scene asks of its vehicle, checked at the key that asks it: a plane input it
//! has, a thrust allocation for station keeping, command channels for the schedules.

use fathom_model::BuiltIn;
use fathom_scene::{Plane, Scene};

use super::unsupported;
use crate::SimError;

/// Each set's schedules on the vehicle's command channels, refusing a channel it does not
/// have or one a plane controller of the set drives.
pub(super) fn schedules<V: BuiltIn>(
    scene: &Scene,
) -> Result<Vec<Vec<(usize, fathom_scene::Schedule)>>, SimError> {
    let mut all = Vec::new();
    for (ci, set) in scene.controllers.iter().enumerate() {
        let mut resolved = Vec::new();
        for (name, sched) in &set.schedule {
            let key = format!("controller[{ci}].schedule.{name}");
            let Some(i) = V::COMMAND_NAMES.iter().position(|n| n == name) else {
                return Err(unsupported(
                    &key,
                    format!(
                        "{} has no command channel `{name}` (it has: {})",
                        V::NAME,
                        V::COMMAND_NAMES.join(", ")
                    ),
                ));
            };
            for (plane, spec) in [
                (Plane::Steering, &set.steering),
                (Plane::Diving, &set.diving),
            ] {
                let channel = V::input_of(plane).and_then(V::input_channel);
                if spec.is_some() && channel == Some(i) {
                    return Err(unsupported(
                        &key,
                        format!("`{name}` is driven by this set's {plane} controller"),
                    ));
                }
            }
            resolved.push((i, sched.clone()));
        }
        all.push(resolved);
    }
    Ok(all)
}

/// Refuse station keeping on a vehicle without a thrust allocation.
pub(super) fn check_station<V: BuiltIn>(scene: &Scene, v: &V) -> Result<(), SimError> {
    for (ci, set) in scene.controllers.iter().enumerate() {
        if set.station.is_some() && v.allocate_wrench(&nalgebra::Vector6::zeros()).is_none() {
            return Err(unsupported(
                &format!("controller[{ci}].station"),
                format!(
                    "{} has no thrust allocation to turn a wrench into its commands (a vehicle file with thrusters has)",
                    V::NAME
                ),
            ));
        }
    }
    Ok(())
}

/// Refuse a plane controller (or a linear plant) for a plane the vehicle has no input for,
/// and a limit in degrees for an input that is not an angle.
pub(super) fn check_planes<V: BuiltIn>(scene: &Scene) -> Result<(), SimError> {
    let missing = |plane: Plane| V::input_of(plane).is_none();
    for (ci, set) in scene.controllers.iter().enumerate() {
        for plane in Plane::ALL {
            let Some(spec) = set.plane(plane) else {
                continue;
            };
            let limits = spec.limits();
            let in_degrees = limits.max.is_some_and(|m| m.in_degrees());
            if V::INPUT_UNIT != "rad" && (in_degrees || limits.rate_deg.is_some()) {
                let key = if in_degrees {
                    "fin_max_deg"
                } else {
                    "fin_rate_deg"
                };
                return Err(unsupported(
                    &format!("controller[{ci}].{plane}.{key}"),
                    format!(
                        "{}'s {plane} input {} is in {}, not an angle: give `input_max` in {}",
                        V::NAME,
                        V::INPUT_NAMES[V::input_of(plane).unwrap_or(0)],
                        V::INPUT_UNIT,
                        V::INPUT_UNIT
                    ),
                ));
            }
            if missing(plane) {
                return Err(unsupported(
                    &format!("controller[{ci}].{plane}"),
                    format!(
                        "{} has no {plane} input (it has: {}); remove this controller",
                        V::NAME,
                        V::INPUT_NAMES.join(", ")
                    ),
                ));
            }
        }
    }
    if let Some(plane) = scene.plant.kind.linear_plane()
        && missing(plane)
    {
        return Err(unsupported(
            "plant.plane",
            format!("{} has no {plane} model (no {plane} input)", V::NAME),
        ));
    }
    Ok(())
}

/// Whether every controller of the scene is open-loop (so no model needs designing).
pub(super) fn open_loop_only(scene: &Scene) -> bool {
    scene.controllers.iter().all(|c| {
        [&c.steering, &c.diving]
            .into_iter()
            .flatten()
            .all(fathom_scene::ControllerSpec::is_open_loop)
    })
}
