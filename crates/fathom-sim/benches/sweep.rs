//! Sweep throughput and its scaling with threads (`cargo bench -p fathom-sim --bench sweep`):
//! 8 runs of the 600 s mission `scenes/missions/paper_full_vehicle.toml` (UDE-SMC, 40 %
//! uncertainty, 60 000 RK4 steps each) on 1 and 2 threads. The 1000-run figure is measured
//! with `fathom sweep`: `docs/PERFORMANCE.md`.

#![allow(missing_docs, reason = "criterion macros")]

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use fathom_scene::SceneSource;
use fathom_sim::sweep::{self, SweepPlan};

fn benches(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/missions/paper_full_vehicle.toml"
    );
    let text = std::fs::read_to_string(path).expect("scene");
    let scene = SceneSource::new(path, text).parse().expect("scene");
    let plan = SweepPlan {
        controllers: vec!["ude-smc".into()],
        uncertainty: vec![40.0],
        seeds: 8,
        first_seed: 0,
    };
    let runs = plan.runs();
    let stop = AtomicBool::new(false);
    let mut g = c.benchmark_group("sweep_8x600s");
    g.sample_size(10);
    for threads in [1, 2] {
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| sweep::sweep(&scene, &runs, Some(threads), &stop, &|| {}).expect("sweep"));
        });
    }
    g.finish();
}

criterion_group!(sweep_bench, benches);
criterion_main!(sweep_bench);
