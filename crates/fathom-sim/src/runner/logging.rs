//! What recorders are told about a plan before its first sample.

use fathom_model::Plane;
use fathom_scene::{PlantKind, Reference, Scene};

use crate::SimError;
use crate::hull::HullParts;
use crate::plan::Plan;
use crate::recorder::RunInfo;
use crate::world::World;

/// Whether any controller set controls `plane`.
fn plane_used(scene: &Scene, plane: Plane) -> bool {
    scene.controllers.iter().any(|c| c.plane(plane).is_some())
}

/// The waypoint path in NED at the constant depth reference (or the initial depth); empty
/// when the scene follows none.
fn reference_path(scene: &Scene) -> Vec<[f64; 3]> {
    match &scene.reference.steering {
        Some(Reference::Waypoints(r)) if scene.plant.kind != PlantKind::Linear => {
            let z = scene
                .reference
                .diving
                .as_ref()
                .filter(|d| matches!(d, Reference::Constant(_)))
                .map_or(scene.vehicle.initial.z.unwrap_or(0.0), |d| d.at(0.0));
            r.waypoints.iter().map(|w| [w[0], w[1], z]).collect()
        }
        _ => Vec::new(),
    }
}

/// The run's description. `drawn`: recorders will draw it, so the hull mesh and the
/// world's geometry are built (the convex hull takes milliseconds, which a sweep of many
/// runs without recorders does not pay).
pub(crate) fn run_info(plan: &Plan, drawn: bool) -> Result<RunInfo, SimError> {
    let scene = &plan.scene;
    let linear = scene.plant.kind == PlantKind::Linear;
    let (hull, world) = if drawn && !linear {
        let (v, t) = plan.hull.trimesh();
        let hull = (v.iter().map(|p| [p.x, p.y, p.z]).collect(), t);
        // Built here for its geometry; each run builds its own (contact and sensor state).
        let world = match &scene.world {
            Some(w) => Some(World::new(w, plan.hull.parts())?.geometry().clone()),
            None => None,
        };
        (hull, world)
    } else {
        ((Vec::new(), Vec::new()), None)
    };
    Ok(RunInfo {
        scene: scene.name.clone(),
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
        reference_path: reference_path(scene),
        runs: scene.controllers.iter().map(|c| c.name.clone()).collect(),
        steering: plane_used(scene, Plane::Steering),
        diving: plane_used(scene, Plane::Diving),
        linear,
        contact: !linear
            && scene
                .world
                .as_ref()
                .is_some_and(|w| w.on_collision == fathom_scene::CollisionAction::Respond),
        contact_scale: {
            let mp = plan.vehicle.mass_properties();
            1.0 / (mp.mass * mp.g)
        },
    })
}
