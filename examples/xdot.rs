//! Evaluate a vehicle's state derivative `x_dot = f(x, u, current)`, the way MSS's
//! `npsauv.m` is called: the NPS AUV II cruising at 1.5 m/s at 10 m depth, then with the
//! rudder commanded to 0.1 rad.
//!
//! Run: `cargo run --release --example xdot`

use fathom::model::{Current, NpsAuv2, Vehicle};

fn main() -> Result<(), fathom::model::ModelError> {
    let auv = NpsAuv2::default();
    // 17 states [nu, eta, 4 fins, propeller rpm], as in MSS npsauv.m.
    let x = auv.state_at_speed(1.5, 10.0);
    // The commands that hold the actuators where they are.
    let mut u = NpsAuv2::command_hold(&x);
    let xdot = auv.xdot(&x, &u, &Current::NONE)?;
    for (name, v) in NpsAuv2::STATE_NAMES.iter().zip(xdot.iter()) {
        println!("xdot_{name:<9} {v:+.6e}");
    }
    // Straight and level: it moves north at its surge speed.
    assert!((xdot[6] - 1.5).abs() < 1e-12, "x_dot = {}", xdot[6]);

    // Command the rudder: the actuator state starts moving towards it (first-order lag).
    u[0] = 0.1;
    let xdot = auv.xdot(&x, &u, &Current::NONE)?;
    println!(
        "rudder commanded to 0.1 rad: delta_r_dot = {:.3} rad/s",
        xdot[12]
    );
    assert!(xdot[12] > 0.0);
    Ok(())
}
