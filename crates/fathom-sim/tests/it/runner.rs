use fathom_sim::SimError;

use crate::{repo, run, scene_file};

#[test]
fn open_loop_scene_reproduces_the_mss_trajectory() {
    let (outcome, mem) = run(&scene_file("scenes/missions/npsauv_openloop.toml"));
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let text = std::fs::read_to_string(repo().join("tests/reference/npsauv_openloop.csv"))
        .expect("reference");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("f64")).collect())
        .collect();
    assert_eq!(
        mem.samples.len(),
        rows.len(),
        "one sample per reference row (0.5 s)"
    );
    let mut worst = 0.0f64;
    for ((_, s), row) in mem.samples.iter().zip(&rows) {
        let v = s.vehicle.expect("pose");
        assert!((s.t - row[0]).abs() < 1e-9);
        let got: Vec<f64> =
            v.nu.iter()
                .chain(&v.eta)
                .chain(&v.actuators[..5])
                .copied()
                .collect();
        for (k, (g, w)) in got.iter().zip(&row[1..]).enumerate() {
            worst = worst.max((g - w).abs());
            assert!(
                (g - w).abs() < 1e-8,
                "t = {}: state {k}: {g} vs MSS {w}",
                s.t
            );
        }
    }
    eprintln!("open-loop scene: largest difference {worst:e}");
}

#[test]
fn runs_are_bit_identical() {
    let mut scene = scene_file("scenes/demo.toml");
    scene.simulation.duration = 20.0;
    let (_, a) = run(&scene);
    let (_, b) = run(&scene);
    assert_eq!(a.samples.len(), b.samples.len());
    for ((_, x), (_, y)) in a.samples.iter().zip(&b.samples) {
        let bits = |s: &fathom_sim::Sample| {
            let mut v = vec![s.t.to_bits()];
            for p in [s.steering, s.diving].into_iter().flatten() {
                v.extend(
                    p.x.iter()
                        .chain(&p.x_d)
                        .chain(&[p.u, p.sigma, p.e, p.e_hat])
                        .map(|f| f.to_bits()),
                );
            }
            if let Some(veh) = s.vehicle {
                v.extend(veh.eta.iter().chain(&veh.nu).map(|f| f.to_bits()));
            }
            v
        };
        assert_eq!(bits(x), bits(y));
    }
}

#[test]
fn every_shipped_scene_parses_and_runs() {
    let mut files = Vec::new();
    for dir in ["scenes", "scenes/paper", "scenes/missions"] {
        for e in std::fs::read_dir(repo().join(dir)).expect("scenes dir") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 10, "{} scenes", files.len());
    for f in files {
        let rel = f
            .strip_prefix(repo())
            .expect("inside repo")
            .to_string_lossy()
            .into_owned();
        let mut scene = scene_file(&rel);
        scene.simulation.duration = scene.simulation.duration.min(20.0);
        let (outcome, mem) = run(&scene);
        assert!(outcome.failures.is_empty(), "{rel}: {:?}", outcome.failures);
        assert!(!mem.samples.is_empty(), "{rel}: no samples");
    }
}

/// The linear diving plane under a PID of the wrong sign: it diverges.
fn unstable() -> fathom_scene::Scene {
    let pid = fathom_scene::ControllerSpec::pid(5.0, 0.0, 0.0).with_input_max(1e9);
    fathom_fixtures::nps_diving(pid, 5.0, 400.0)
}

#[test]
fn a_diverging_run_stops_with_its_time_and_state_and_keeps_its_samples() {
    let (outcome, mem) = run(&unstable());
    let f = outcome.failures.first().expect("it diverges");
    match f {
        SimError::Diverged {
            t_secs,
            reason,
            state,
            ..
        } => {
            assert!(*t_secs > 0.0 && *t_secs < 400.0, "t = {t_secs}");
            assert!(
                reason.contains("1e6") && state.contains("x = ["),
                "{reason} / {state}"
            );
        }
        other => panic!("expected Diverged, got {other}"),
    }
    assert!(
        mem.samples.len() > 10,
        "samples up to the divergence are kept"
    );
    assert!(outcome.metrics[0].simulated_secs < 400.0);
}

#[test]
fn a_speed_the_vehicle_cannot_trim_at_names_the_key() {
    let mut scene = unstable();
    scene.plant.speed = Some(2.5);
    let err = fathom_sim::Plan::resolve(&scene).expect_err("2.5 m/s is beyond the propeller");
    match err {
        SimError::Trim { key, source } => {
            assert_eq!(key, "plant.speed");
            assert!(source.to_string().contains("cannot reach"), "{source}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_scene_picks_its_physics_and_the_linear_model_defaults_to_what_the_vehicle_has() {
    use fathom_scene::Physics;
    let mut scene = crate::scene_file("scenes/missions/remus100_heading_depth.toml");
    // No plant.model: REMUS 100 has no paper models, so the Jacobian's are used.
    scene.plant.model = None;
    scene.simulation.duration = 20.0;
    let (mss, _) = run(&scene);
    scene.vehicle.physics = Physics::Corrected;
    let (corrected, _) = run(&scene);
    let z = |o: &fathom_sim::RunOutcome| o.metrics[0].diving.as_ref().expect("diving").iae;
    assert!(
        (z(&mss) - z(&corrected)).abs() > 1e-9,
        "corrected physics changes the run: {} vs {}",
        z(&mss),
        z(&corrected)
    );
    scene.vehicle.physics = Physics::Only(vec!["no_such_fix".into()]);
    let err = fathom_sim::Plan::resolve(&scene).expect_err("unknown correction");
    assert!(
        err.to_string().contains("no correction `no_such_fix`"),
        "{err}"
    );
}
