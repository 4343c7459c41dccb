//! Run a shipped scene in-process and read its metrics: the demo (UDE-SMC turning to 30 deg
//! and diving from 10 to 20 m on the full nonlinear NPS AUV II), without writing files.
//!
//! Run: `cargo run --release --example run_scene`

use std::sync::atomic::AtomicBool;

use fathom::scene::SceneSource;
use fathom::sim::{MemoryRecorder, Plan, Recorder};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/demo.toml");
    let scene = SceneSource::new(path, std::fs::read_to_string(path)?).parse()?;
    let plan = Plan::resolve(&scene)?;

    // Keep the samples in memory (a CsvRecorder or the Rerun recorder go here too).
    let mut memory = MemoryRecorder::default();
    let outcome = {
        let mut recorders: Vec<&mut dyn Recorder> = vec![&mut memory];
        fathom::sim::run(
            &plan,
            &mut recorders,
            &AtomicBool::new(false),
            &mut |_, _| {},
        )?
    };
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);

    for m in &outcome.metrics {
        let depth = m.diving.as_ref().ok_or("the demo controls depth")?;
        let heading = m.steering.as_ref().ok_or("the demo controls heading")?;
        println!(
            "{}: depth RMS error {:.4} m, heading RMS error {:.4} deg, {} samples",
            m.controller,
            depth.rms_error_settled,
            heading.rms_error_settled.to_degrees(),
            memory.samples.len()
        );
        // It reaches the new depth and heading: the last sample is within 0.1 m of 20 m
        // and 0.5 deg of 30 deg.
        let last = memory
            .samples
            .last()
            .and_then(|(_, s)| s.vehicle)
            .ok_or("no pose")?;
        assert!(
            (last.eta[2] - 20.0).abs() < 0.1,
            "final depth {} m",
            last.eta[2]
        );
        let psi_deg = last.eta[5].to_degrees();
        assert!((psi_deg - 30.0).abs() < 0.5, "final heading {psi_deg} deg");
    }
    Ok(())
}
