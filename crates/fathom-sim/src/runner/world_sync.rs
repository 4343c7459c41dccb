//! The world follows the integrated pose: contacts become events (and may end the run),
//! then the range sensors scan.

use crate::SimError;
use crate::recorder::{Recorder, VehicleSample};
use crate::world::{Contact, World};

/// Move the world to the vehicle's pose at `t`, report new contacts to the recorders and
/// into `collisions`, and scan. Returns the failure when a contact ends the run.
pub(crate) fn follow(
    world: &mut World,
    vehicle: &VehicleSample,
    t: f64,
    run: &str,
    recorders: &mut [&mut dyn Recorder],
    collisions: &mut Vec<Contact>,
) -> Result<Option<SimError>, SimError> {
    world.set_pose(&vehicle.eta);
    let mut failure = None;
    for c in world.contacts(t) {
        let message = format!(
            "contact with `{}` at N {:.2}, E {:.2}, D {:.2} m, penetration {:.3} m",
            c.object, c.point[0], c.point[1], c.point[2], c.penetration
        );
        for r in recorders.iter_mut() {
            r.event(run, t, &message)?;
        }
        if world.stops_on_contact() && failure.is_none() {
            failure = Some(SimError::Collision {
                run: run.to_owned(),
                t_secs: t,
                object: c.object.clone(),
                point: c.point,
                penetration: c.penetration,
            });
        }
        collisions.push(c);
    }
    world.scan(t);
    Ok(failure)
}
