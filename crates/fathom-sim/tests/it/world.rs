//! The world in a run: contacts with the seabed and obstacles, and the range sensors.

use fathom_scene::{SensorKind, SensorSpec, WorldSpec};
use fathom_sim::SimError;
use fathom_sim::hull::{HullProfile, HullShape};
use fathom_sim::world::World;

use crate::run;

/// The fixed-fins scene with the stern plane at `stern_deg` (+10: a dive of about 20 deg),
/// logged every step, in the world of the `[world]` keys `world`.
fn dive(stern_deg: f64, duration: f64, world: &str) -> fathom_scene::Scene {
    let mut scene = fathom_fixtures::nps_fixed_fins(stern_deg, duration, 100.0);
    scene.world = Some(fathom_fixtures::world(world));
    scene
}

#[test]
fn a_dive_into_a_flat_seabed_touches_it_when_the_hull_reaches_it() {
    let depth = 30.0;
    let (outcome, mem) = run(&dive(
        10.0,
        200.0,
        // Recorded, not pushed back: this is the event's timing on the exact hull.
        &format!("on_collision = \"record\"\nseabed = {{ depth = {depth} }}"),
    ));
    let m = &outcome.metrics[0];
    let contact = m
        .collisions
        .first()
        .expect("the vehicle reaches the seabed");
    assert_eq!(contact.object, "seabed");
    // Independently of parry: the hull's lowest point from the logged pose (every step) and
    // the profile, max over the hull of z - x sin(theta) + r(x) cos(theta) (a section of
    // radius r at roll phi reaches r cos(theta) below its centre line).
    let nps = fathom_model::NpsAuv2::default();
    let hull = HullProfile::nps_auv2(nps.params().length, nps.params().hull_width);
    let xs: Vec<f64> = (0..=2000)
        .map(|i| -hull.length() / 2.0 + hull.length() * i as f64 / 2000.0)
        .collect();
    let lowest = |eta: &[f64; 6]| {
        let (st, ct) = eta[4].sin_cos();
        eta[2]
            + xs.iter()
                .map(|&x| -x * st + hull.radius(x) * ct)
                .fold(f64::MIN, f64::max)
    };
    let t_geo = mem
        .samples
        .iter()
        .map(|(_, s)| (s.t, s.vehicle.expect("pose")))
        .find(|(_, v)| lowest(&v.eta) >= depth)
        .map(|(t, _)| t)
        .expect("the hull reaches the seabed depth");
    assert!(
        (contact.t - t_geo).abs() <= 0.01 + 1e-9,
        "contact at {} s, the hull reaches {depth} m at {t_geo} s",
        contact.t
    );
    assert!(
        (contact.point[2] - depth).abs() < 1e-6,
        "on the seabed: {:?}",
        contact.point
    );
    assert!(
        contact.penetration < 0.01,
        "caught within a step: {}",
        contact.penetration
    );
}

#[test]
fn a_collision_can_end_the_run_and_keeps_what_was_recorded() {
    let (outcome, mem) = run(&dive(
        10.0,
        200.0,
        "on_collision = \"stop\"\nseabed = { depth = 30.0 }",
    ));
    match outcome.failures.as_slice() {
        [SimError::Collision { object, t_secs, .. }] => {
            assert_eq!(object, "seabed");
            let last = mem.samples.last().expect("samples").1.t;
            assert!((last - t_secs).abs() < 1e-9, "recorded up to the contact");
            assert!(*t_secs < 200.0);
        }
        other => panic!("expected one collision failure, got {other:?}"),
    }
}

fn altimeter(position: [f64; 3]) -> SensorSpec {
    SensorSpec {
        name: "alt".into(),
        kind: SensorKind::Altimeter {},
        position,
        attitude_deg: None,
        max_range: 200.0,
        rate: 10.0,
        noise_std: 0.0,
        seed: 0,
    }
}

fn flat_world(depth: f64, sensors: Vec<SensorSpec>) -> World {
    let spec = WorldSpec {
        seabed: Some(fathom_scene::SeabedSpec {
            shape: fathom_scene::SeabedShape::Flat { depth },
            contact: Default::default(),
        }),
        sensors,
        ..WorldSpec::default()
    };
    World::new(&spec, vec![HullProfile::myring_remus(1.6, 0.19).shape()]).expect("world")
}

#[test]
fn the_altimeter_over_a_flat_seabed_reads_the_depth_below_the_sensor() {
    let mut w = flat_world(50.0, vec![altimeter([0.3, 0.0, 0.1])]);
    for (t, eta) in [
        (0.0, [0.0, 0.0, 10.0, 0.0, 0.0, 0.0]),
        (0.1, [120.0, -40.0, 22.5, 0.0, 0.0, 2.0]),
        (0.2, [-5.0, 7.0, 49.0, 0.0, 0.0, -1.0]),
    ] {
        w.set_pose(&eta);
        w.scan(t);
        // Level: the sensor is 0.1 m below the body origin, the ray straight down.
        let want = 50.0 - (eta[2] + 0.1);
        assert!(
            (w.ranges()[0] - want).abs() < 1e-9,
            "{} vs {want}",
            w.ranges()[0]
        );
    }
    // Pitched 10 deg nose down: the sensor at body x = 0.3 m is 0.3 sin(10 deg) deeper,
    // and the tilted ray is longer by 1 / cos(10 deg).
    let th = 10f64.to_radians();
    w.set_pose(&[0.0, 0.0, 10.0, 0.0, -th, 0.0]);
    w.scan(0.3);
    let z_sensor = 10.0 + 0.3 * th.sin() + 0.1 * th.cos();
    let want = (50.0 - z_sensor) / th.cos();
    assert!(
        (w.ranges()[0] - want).abs() < 1e-9,
        "{} vs {want}",
        w.ranges()[0]
    );
}

#[test]
fn sensors_update_at_their_rate_and_their_noise_is_seeded() {
    let noisy = |seed| {
        let mut s = altimeter([0.0; 3]);
        s.noise_std = 0.5;
        s.seed = seed;
        let mut w = flat_world(50.0, vec![s]);
        w.set_pose(&[0.0, 0.0, 10.0, 0.0, 0.0, 0.0]);
        let mut readings = Vec::new();
        for k in 0..20_000 {
            if w.scan(k as f64 * 0.01) {
                readings.push(w.ranges()[0]);
            }
        }
        readings
    };
    let a = noisy(3);
    assert_eq!(a.len(), 2000, "10 Hz for 200 s");
    assert_eq!(a, noisy(3));
    assert_ne!(a, noisy(4));
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let std = (a.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
    assert!(
        (mean - 40.0).abs() < 0.05 && (std - 0.5).abs() < 0.03,
        "{mean} {std}"
    );
}

#[test]
fn a_vehicle_running_at_an_obstacle_sees_it_and_reports_hitting_it() {
    // Level at 20 m, heading north at 1.2 m/s: a wall 40 m ahead, a rock off to the side.
    let world = r#"
seabed = { depth = 100.0 }
[[world.obstacle]]
name = "wall"
shape = "box"
position = [40.0, 0.0, 20.0]
half_extents = [1.0, 20.0, 10.0]
[[world.obstacle]]
name = "rock"
shape = "sphere"
position = [20.0, 30.0, 20.0]
radius = 3.0
[[world.sensor]]
name = "sonar"
kind = "sonar"
max_range = 30.0
beams = 3
fov_deg = 20.0
rate = 5.0
"#;
    let (outcome, mem) = run(&dive(0.0, 60.0, world));
    let hits: Vec<&str> = outcome.metrics[0]
        .collisions
        .iter()
        .map(|c| c.object.as_str())
        .collect();
    assert_eq!(hits.first(), Some(&"wall"), "{hits:?}");
    let c = &outcome.metrics[0].collisions[0];
    assert!(
        (c.point[0] - 39.0).abs() < 0.05,
        "on the wall's face: {:?}",
        c.point
    );
    // The middle beam sees the wall once it is within 30 m, closer and closer.
    let ahead: Vec<(f64, f64)> = mem
        .samples
        .iter()
        .map(|(_, s)| (s.t, s.ranges[1]))
        .filter(|(_, r)| r.is_finite())
        .collect();
    assert!(!ahead.is_empty(), "the sonar sees the wall");
    let first = ahead[0];
    let x_first = mem
        .samples
        .iter()
        .find(|(_, s)| s.t >= first.0)
        .and_then(|(_, s)| s.vehicle)
        .expect("pose")
        .eta[0];
    assert!(
        (first.1 - (39.0 - x_first)).abs() < 0.5,
        "first echo {} m at x = {x_first}",
        first.1
    );
    assert!(
        ahead.windows(2).all(|w| w[1].1 <= w[0].1 + 1e-6),
        "closing in"
    );
}

#[test]
fn a_level_hull_touches_a_flat_seabed_exactly_when_its_radius_reaches_it() {
    // Regression: the contact query once applied the hull-to-halfspace pose inverted, which
    // reported contacts 0.4 m early.
    let mut w = flat_world(50.0, vec![]);
    let r = 0.19 / 2.0;
    for (z, touching) in [(50.0 - r - 0.01, false), (50.0 - r + 0.01, true)] {
        w.set_pose(&[3.0, -2.0, z, 0.0, 0.0, 0.7]);
        let c = w.contacts(0.0);
        assert_eq!(c.len(), usize::from(touching), "z = {z}: {c:?}");
        if let Some(c) = c.first() {
            assert!((c.penetration - 0.01).abs() < 1e-3, "{}", c.penetration);
            assert!((c.point[2] - 50.0).abs() < 1e-9);
        }
    }
}
