//! Waves in a run: they move the vehicle, less at depth; the sea is the seed's, at any
//! thread count and shard, and another seed is another sea.

use std::sync::atomic::AtomicBool;

use fathom_scene::{Scene, WaveLoadsSpec};
use fathom_sim::sweep::{self, Shard, SweepPlan};

use crate::{run, scene_file};

/// The shipped REMUS 100 waves scene, shortened to `secs`.
fn waves_scene(secs: f64) -> Scene {
    let mut scene = scene_file("scenes/missions/remus100_waves_depth.toml");
    scene.simulation.duration = secs;
    scene
}

/// The standard deviation of the heave velocity `w` of the first run, the largest wave
/// heave load logged, and whether every run got to the end.
fn heave(scene: &Scene) -> (f64, f64, bool) {
    let (outcome, mem) = run(scene);
    let first = &mem.samples[0].0;
    let ws: Vec<f64> = mem
        .samples
        .iter()
        .filter(|(r, _)| r == first)
        .map(|(_, s)| s.vehicle.expect("pose").nu[2])
        .collect();
    let mean = ws.iter().sum::<f64>() / ws.len() as f64;
    let sd = (ws.iter().map(|w| (w - mean).powi(2)).sum::<f64>() / ws.len() as f64).sqrt();
    let z = mem
        .samples
        .iter()
        .filter_map(|(_, s)| s.waves.map(|w| w.wrench[2].abs()))
        .fold(0.0, f64::max);
    (sd, z, outcome.failures.is_empty())
}

#[test]
fn waves_heave_the_vehicle_and_less_at_depth() {
    let mut calm = waves_scene(60.0);
    calm.environment.waves = None;
    let (calm_sd, calm_z, ok) = heave(&calm);
    assert!(
        ok && calm_z.abs() < f64::MIN_POSITIVE,
        "no wave loads in a calm sea"
    );
    let (sd3, z3, ok3) = heave(&waves_scene(60.0));
    let mut deep = waves_scene(60.0);
    deep.vehicle.initial.z = Some(15.0);
    deep.reference.diving = Some(fathom_scene::Reference::steps(vec![0.0], vec![15.0]));
    let (sd15, z15, ok15) = heave(&deep);
    assert!(ok3 && ok15);
    assert!(
        sd3 > 3.0 * calm_sd,
        "heave velocity sd {sd3} at 3 m, calm {calm_sd}"
    );
    assert!(
        z15 < 0.5 * z3,
        "heave load {z15} N at 15 m vs {z3} N at 3 m"
    );
    assert!(
        sd15 < sd3,
        "heave velocity sd {sd15} at 15 m vs {sd3} at 3 m"
    );
    // MSS's spheroid loads are many times the pressure's integral (docs/ENVIRONMENT.md):
    // in this sea they push the REMUS 100 backwards (u < 0, outside its model) within 60 s.
    let mut mss = waves_scene(60.0);
    if let Some(w) = mss.environment.waves.as_mut() {
        w.loads = WaveLoadsSpec::Mss;
    }
    let (_, z_mss, ok_mss) = heave(&mss);
    assert!(z_mss > 5.0 * z3, "MSS's heave load {z_mss} N vs {z3} N");
    assert!(!ok_mss, "MSS's loads stop the run");
}

#[test]
fn the_sea_is_the_seeds_at_any_thread_count_and_shard() {
    let scene = waves_scene(20.0);
    let plan = SweepPlan {
        controllers: vec!["ude-smc".into(), "pid".into()],
        uncertainty: vec![0.0],
        seeds: 3,
        first_seed: 1,
    };
    let stop = AtomicBool::new(false);
    let runs = plan.runs();
    let bits = |rows: &[sweep::Row]| -> Vec<Vec<u64>> {
        rows.iter()
            .map(|r| r.values.iter().map(|v| v.to_bits()).collect())
            .collect()
    };
    let one = sweep::sweep(&scene, &runs, Some(1), &stop, &|| {}).expect("1 thread");
    let two = sweep::sweep(&scene, &runs, Some(2), &stop, &|| {}).expect("2 threads");
    assert_eq!(bits(&one), bits(&two));
    let shards = (0..2)
        .map(|i| {
            let part = plan.shard(Shard { index: i, count: 2 });
            sweep::sweep(&scene, &part, Some(2), &stop, &|| {}).expect("shard")
        })
        .collect();
    assert_eq!(bits(&sweep::merge(shards).expect("merge")), bits(&one));
    // Each seed is its own sea: the depth error differs between seeds.
    let col = sweep::metric_columns(&scene)
        .iter()
        .position(|c| c == "diving_iae")
        .expect("column");
    let iae: Vec<f64> = one
        .iter()
        .filter(|r| r.run.controller == "pid")
        .map(|r| r.values[col])
        .collect();
    let apart = |a: f64, b: f64| (a - b).abs() > 1e-6 * a.abs();
    assert!(apart(iae[0], iae[1]) && apart(iae[1], iae[2]), "{iae:?}");
}
