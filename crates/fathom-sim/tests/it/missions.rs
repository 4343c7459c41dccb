//! The nonlinear missions: line-of-sight waypoint following and terrain following.

use crate::{run, scene_file};

#[test]
fn line_of_sight_guidance_takes_the_vehicle_past_every_waypoint() {
    let scene = scene_file("scenes/missions/waypoints.toml");
    let Some(fathom_scene::Reference::Waypoints(path)) = &scene.reference.steering else {
        panic!("the scene follows waypoints");
    };
    let wps = path.waypoints.clone();
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    for run_name in ["ude-smc", "pid"] {
        let track: Vec<[f64; 6]> = mem
            .samples
            .iter()
            .filter(|(r, _)| r == run_name)
            .map(|(_, s)| s.vehicle.expect("pose").eta)
            .collect();
        for (i, w) in wps.iter().enumerate().skip(1) {
            let closest = track
                .iter()
                .map(|e| (e[0] - w[0]).hypot(e[1] - w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                closest < 20.0,
                "{run_name}: waypoint {i} passed at {closest:.1} m"
            );
        }
        let ct = outcome
            .metrics
            .iter()
            .find(|m| m.controller == run_name)
            .and_then(|m| m.cross_track)
            .expect("a waypoint run reports its cross-track error");
        assert!(
            ct.rms > 0.0 && ct.rms < ct.max && ct.max < 30.0,
            "{run_name}: {ct:?}"
        );
        // The last leg runs east to west at north 150 m ... it ends on the line y = 120.
        let end = track.last().expect("samples");
        assert!(
            (end[1] - 120.0).abs() < 3.0,
            "{run_name}: ends {:.2} m off the last leg",
            end[1] - 120.0
        );
    }
}

#[test]
fn terrain_following_keeps_the_altitude_over_the_ridge() {
    let scene = scene_file("scenes/missions/terrain_following.toml");
    let (outcome, mem) = run(&scene);
    assert!(
        outcome.failures.is_empty(),
        "no collision: {:?}",
        outcome.failures
    );
    for run_name in ["ude-smc", "pid"] {
        let mut worst: f64 = 0.0;
        for (_, s) in mem
            .samples
            .iter()
            .filter(|(r, s)| r == run_name && s.t > 60.0)
        {
            let v = s.vehicle.expect("pose");
            let h = s.ranges[0] * v.eta[4].cos() * v.eta[3].cos();
            worst = worst.max((h - 10.0).abs());
        }
        // The seabed rises 15 m over the ridge, at slopes that need about the vehicle's
        // largest climb rate; reacting to an altimeter that looks straight down, the
        // altitude stays within 3 m of the 10 m wanted (measured: 2.2 m UDE-SMC, 2.5 m PID).
        assert!(
            worst < 3.0,
            "{run_name}: altitude off by up to {worst:.2} m"
        );
    }
}
