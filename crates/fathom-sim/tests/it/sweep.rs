//! Sweeps give the same rows at any thread count and in any sharding.

use std::sync::atomic::AtomicBool;

use fathom_sim::sweep::{self, Row, Shard, SweepPlan};

use crate::scene_file;

fn bits(rows: &[Row]) -> Vec<(usize, String, u64, Vec<u64>)> {
    rows.iter()
        .map(|r| {
            (
                r.run.index,
                r.failure.clone(),
                r.run.seed,
                r.values.iter().map(|v| v.to_bits()).collect(),
            )
        })
        .collect()
}

#[test]
fn a_sweep_is_the_same_on_one_and_two_threads_and_in_shards() {
    let mut scene = scene_file("scenes/missions/paper_full_vehicle.toml");
    scene.simulation.duration = 30.0;
    let plan = SweepPlan {
        controllers: vec!["ude-smc".into(), "pid".into()],
        uncertainty: vec![0.0, 40.0],
        seeds: 3,
        first_seed: 5,
    };
    let stop = AtomicBool::new(false);
    let runs = plan.runs();
    let one = sweep::sweep(&scene, &runs, Some(1), &stop, &|| {}).expect("1 thread");
    let two = sweep::sweep(&scene, &runs, Some(2), &stop, &|| {}).expect("2 threads");
    assert_eq!(one.len(), 12);
    assert_eq!(bits(&one), bits(&two), "bit-identical at any thread count");
    let shards: Vec<Vec<Row>> = (0..3)
        .map(|i| {
            sweep::sweep(
                &scene,
                &plan.shard(Shard { index: i, count: 3 }),
                Some(2),
                &stop,
                &|| {},
            )
            .expect("shard")
        })
        .collect();
    let merged = sweep::merge(shards).expect("merge");
    assert_eq!(bits(&merged), bits(&one), "shards merge to the same sweep");
    // The seeds matter under uncertainty, not without it.
    let col = sweep::metric_columns(&scene)
        .iter()
        .position(|c| c == "diving_iae")
        .expect("column");
    let at = |u: f64, seed: u64| {
        one.iter()
            .find(|r| {
                r.run.controller == "ude-smc"
                    && r.run.uncertainty.to_bits() == u.to_bits()
                    && r.run.seed == seed
            })
            .expect("run")
            .values[col]
    };
    assert_ne!(at(40.0, 5).to_bits(), at(40.0, 6).to_bits());
    // Without uncertainty only the seeded current differs between seeds.
    assert!((at(0.0, 5) - at(0.0, 6)).abs() < 0.5 * at(0.0, 5));
}

#[test]
fn mass_inertia_and_bg_uncertainty_are_opt_in_and_drawn_after_the_coefficients() {
    use fathom_scene::{Uncertainty, UncertaintyPattern};
    let mut scene = scene_file("scenes/demo.toml");
    let u = |mass, inertia, bg| Uncertainty {
        percent: 20.0,
        pattern: UncertaintyPattern::Random,
        seed: 9,
        mass,
        inertia,
        bg,
    };
    scene.environment.uncertainty = Some(u(false, false, false));
    let base = fathom_sim::Plan::resolve(&scene)
        .expect("plan")
        .perturbation;
    assert!(!base.contains_key("weight") && !base.contains_key("BG"));
    scene.environment.uncertainty = Some(u(true, true, true));
    let all = fathom_sim::Plan::resolve(&scene)
        .expect("plan")
        .perturbation;
    for k in ["weight", "i_x", "i_y", "i_z", "BG"] {
        let f = all[k];
        assert!((0.8..=1.2).contains(&f), "{k}: {f}");
    }
    for (k, f) in &base {
        assert_eq!(
            f.to_bits(),
            all[k].to_bits(),
            "{k}: the coefficients' draws are unchanged"
        );
    }
}
