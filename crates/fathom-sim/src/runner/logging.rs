//! What recorders are told about a plan before its first sample.

use fathom_model::Plane;

use crate::SimError;
use crate::hull::HullParts;
use crate::plan::Plan;
use crate::recorder::RunInfo;
use crate::world::World;

/// Whether any controller set controls `plane`.
fn plane_used(plan: &Plan, plane: Plane) -> bool {
    plan.sets.iter().any(|c| c.planes[plane].is_some())
}

/// The run's description. `drawn`: recorders will draw it, so the hull mesh and the
/// world's geometry are built (the convex hull takes milliseconds, which a sweep of many
/// runs without recorders does not pay).
pub(crate) fn run_info(plan: &Plan, drawn: bool) -> Result<RunInfo, SimError> {
    let linear = plan.linear.is_some();
    let (hull, world) = if drawn && !linear {
        let (v, t) = plan.hull.trimesh();
        let hull = (v.iter().map(|p| [p.x, p.y, p.z]).collect(), t);
        // Built here for its geometry; each run builds its own (contact and sensor state).
        let world = match &plan.world {
            Some(w) => Some(World::new(&w.spec, plan.hull.parts())?.geometry().clone()),
            None => None,
        };
        (hull, world)
    } else {
        ((Vec::new(), Vec::new()), None)
    };
    Ok(RunInfo {
        scene: plan.name.clone(),
        vehicle: plan.vehicle.name(),
        actuators: if linear {
            &[]
        } else {
            plan.vehicle.actuator_names()
        },
        inputs: plan.vehicle.input_names(),
        input_unit: plan.vehicle.input_unit(),
        hull,
        world,
        reference_path: plan.reference_path.clone(),
        runs: plan.sets.iter().map(|c| c.name.clone()).collect(),
        steering: plane_used(plan, Plane::Steering),
        diving: plane_used(plan, Plane::Diving),
        linear,
        contact: !linear && plan.world.as_ref().is_some_and(|w| w.respond),
        contact_scale: {
            let mp = plan.vehicle.mass_properties();
            1.0 / (mp.mass * mp.g)
        },
        sea: plan.waves.as_ref().map(|w| w.sea.clone()),
        allocation: plan.sets.iter().any(|s| s.station.is_some()),
    })
}
