//! Step a run from outside and fly one plane with your own controller: the demo scene's
//! UDE-SMC keeps the depth, while a proportional-derivative heading law written here drives
//! the rudder, `delta_r = kp (psi - psi_d) + kd r` (the NPS AUV II turns to port for a
//! positive rudder, MSS sign convention, so the gains are positive).
//!
//! Run: `cargo run --release --example own_controller`

use fathom::model::Plane;
use fathom::scene::SceneSource;
use fathom::sim::{Plan, Run};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/demo.toml");
    let mut scene = SceneSource::new(path, std::fs::read_to_string(path)?).parse()?;
    scene.simulation.duration = 60.0;
    let plan = Plan::resolve(&scene)?;

    let psi_d = 45f64.to_radians();
    let (kp, kd) = (0.8, 3.0);
    let mut run = Run::new(&plan, 0)?;
    while !run.is_done() {
        let [_, r, psi] = run
            .plane_state(Plane::Steering)
            .ok_or("no steering")?
            .into();
        run.set_plane_command(Plane::Steering, kp * (psi - psi_d) + kd * r)?;
        run.step(&mut [])?;
    }
    let psi = run.plane_state(Plane::Steering).ok_or("no steering")?[2];
    let depth = run.plane(Plane::Diving).ok_or("no diving")?.x[2];
    println!(
        "after {:.0} s: heading {:.2} deg (wanted 45), depth {depth:.2} m",
        run.t(),
        psi.to_degrees()
    );
    assert!(run.failure().is_none(), "{:?}", run.failure());
    assert!(
        (psi - psi_d).abs() < 2f64.to_radians(),
        "heading {}",
        psi.to_degrees()
    );
    let outcome = run.finish();
    println!("{} steps", outcome.steps);
    Ok(())
}
