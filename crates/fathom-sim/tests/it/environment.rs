//! Currents in a run: the vehicle drifts with the water, a varying current is the one the
//! scene describes, and a seeded current is reproducible.

use fathom_fixtures as fixtures;
use fathom_scene::{ControllerSpec, Scene};

use crate::run;

/// The fixed-fins scene from 20 m for 120 s, logged at 1 Hz, with `current` (a
/// `current = ...` line of `[environment]`, or nothing).
fn open_loop(current: &str) -> Scene {
    let mut scene = fixtures::nps_fixed_fins(0.0, 120.0, 1.0);
    scene.environment = fixtures::environment(current);
    scene
}

fn track(scene: &Scene) -> Vec<(f64, fathom_sim::VehicleSample)> {
    let (outcome, mem) = run(scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    mem.samples
        .iter()
        .map(|(_, s)| (s.t, s.vehicle.expect("pose")))
        .collect()
}

#[test]
fn a_constant_current_carries_the_vehicle_with_the_water() {
    // Fins fixed at zero: the motion relative to the water is the same with and without a
    // uniform current, so the tracks differ by the current times the time.
    let still = track(&open_loop(""));
    let east = track(&open_loop(
        "current = { speed = 0.5, direction_deg = 90.0 }",
    ));
    let (t, a) = still.last().expect("samples");
    let (_, b) = east.last().expect("samples");
    let drift = [b.eta[0] - a.eta[0], b.eta[1] - a.eta[1]];
    assert!(
        (drift[1] - 0.5 * t).abs() < 0.02 * 0.5 * t && drift[0].abs() < 0.02 * 0.5 * t,
        "drift {drift:?} after {t} s, expected [0, {}]",
        0.5 * t
    );
    assert!((b.current[1] - 0.5).abs() < 1e-15);
}

#[test]
fn a_sinusoidal_current_is_the_one_the_scene_describes() {
    let track = track(&open_loop(
        r#"current = { kind = "sinusoidal", speed = 0.3, amplitude = 0.1, period = 60.0, direction_deg = 0.0 }"#,
    ));
    for (t, v) in &track {
        let want = 0.3 + 0.1 * (2.0 * std::f64::consts::PI * t / 60.0).sin();
        assert!(
            (v.current[0] - want).abs() < 1e-12,
            "t = {t}: {}",
            v.current[0]
        );
    }
}

#[test]
fn a_gauss_markov_current_is_reproducible_from_its_seed() {
    let gm = |seed: u64| {
        track(&open_loop(&format!(
            r#"current = {{ kind = "gauss-markov", speed = 0.3, sigma = 0.1, time_constant = 10.0, seed = {seed} }}"#
        )))
        .iter()
        .map(|(_, v)| (v.current[0].to_bits(), v.eta[1].to_bits()))
        .collect::<Vec<_>>()
    };
    let a = gm(1);
    assert_eq!(a, gm(1), "same seed, bit-identical");
    assert_ne!(a, gm(2), "another seed, another current");
    let speeds: Vec<f64> = a.iter().map(|(c, _)| f64::from_bits(*c)).collect();
    assert!(
        speeds.windows(2).any(|w| w[0].to_bits() != w[1].to_bits()),
        "the current varies"
    );
}

#[test]
fn pid_gains_designed_by_the_scene_track_the_depth() {
    let mut pid = ControllerSpec::pid_tuned(0.3);
    if let ControllerSpec::Pid(p) = &mut pid {
        p.limits.max = Some(fathom_scene::Given::Si(0.5));
    }
    let scene = fixtures::nps_diving(pid, 10.0, 300.0);
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty());
    let z = mem
        .samples
        .last()
        .expect("samples")
        .1
        .diving
        .expect("diving")
        .x[2];
    assert!((z - 10.0).abs() < 0.05, "z = {z} after 300 s");
}
