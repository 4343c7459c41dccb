//! What a Rerun recording costs a run (`cargo bench -p fathom-rerun`): the paper's 2000 s
//! diving run at a 0.01 s step (200 000 RK4 steps, one UDE-SMC), without a recorder and with
//! the Rerun file recorder at 20 Hz. Figures: `docs/PERFORMANCE.md`.

#![allow(missing_docs, reason = "criterion macros")]

use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use fathom_rerun::RerunRecorder;
use fathom_sim::{Plan, Recorder};

/// `scenes/paper/diving_disturbance_40.toml` with its UDE-SMC only, logged at 20 Hz.
fn scene() -> fathom_scene::Scene {
    let mut scene = fathom_fixtures::shipped("scenes/paper/diving_disturbance_40.toml");
    scene.controllers.retain(|c| c.name == "ude-smc");
    scene.output.log_rate = 20.0;
    scene
}

fn benches(c: &mut Criterion) {
    let scene = scene();
    let sc = Plan::resolve(&scene).expect("plan");
    let stop = AtomicBool::new(false);
    let path = std::env::temp_dir().join(format!("fathom-bench-{}.rrd", std::process::id()));
    let mut g = c.benchmark_group("diving_2000s");
    g.sample_size(20);
    let none = || fathom_sim::run(&sc, &mut [], &stop, &mut |_, _| {}).expect("run");
    let file = || {
        let mut rr = RerunRecorder::to_file(&path).expect("sink");
        let mut recs: [&mut dyn Recorder; 1] = [&mut rr];
        fathom_sim::run(&sc, &mut recs, &stop, &mut |_, _| {}).expect("run")
    };
    // The two are interleaved, one timed and the other not, so that both see the same
    // machine: this VM's speed drifts by 2x within an hour, which a sequential comparison
    // mistakes for the recorder's cost.
    g.bench_function("no_recorder", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                let t = std::time::Instant::now();
                std::hint::black_box(none());
                total += t.elapsed();
                std::hint::black_box(file());
            }
            total
        });
    });
    g.bench_function("rerun_file_20hz", |b| {
        b.iter_custom(|iters| {
            let mut total = std::time::Duration::ZERO;
            for _ in 0..iters {
                std::hint::black_box(none());
                let t = std::time::Instant::now();
                std::hint::black_box(file());
                total += t.elapsed();
            }
            total
        });
    });
    g.bench_function("rerun_memory_20hz", |b| {
        b.iter(|| {
            let (mut rr, storage) = RerunRecorder::memory().expect("sink");
            let mut recs: [&mut dyn Recorder; 1] = [&mut rr];
            fathom_sim::run(&sc, &mut recs, &stop, &mut |_, _| {}).expect("run");
            storage
        });
    });
    g.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(record, benches);
criterion_main!(record);
