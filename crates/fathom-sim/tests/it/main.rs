//! Tests of the runner: the open-loop scene reproduces the MSS trajectory, runs are
//! bit-identical, every shipped scene runs, a diverging run stops with its time and state,
//! and the seed paper's claims that hold in our reproduction.

#![allow(missing_docs, reason = "tests")]

mod bad_input;
mod contact;
mod environment;
mod missions;
mod paper;
mod runner;
mod stepping;
mod sweep;
mod vehicles;
mod world;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use fathom_scene::{Scene, SceneSource};
use fathom_sim::{MemoryRecorder, Plan, Recorder, RunOutcome};

pub fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

pub fn scene_file(rel: &str) -> Scene {
    let path = repo().join(rel);
    let text = std::fs::read_to_string(&path).expect("scene file");
    SceneSource::new(&path, text)
        .parse_with_files(|p| std::fs::read_to_string(p))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn scene_text(text: &str) -> Scene {
    SceneSource::new(Path::new("test.toml"), text)
        .parse()
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn run(scene: &Scene) -> (RunOutcome, MemoryRecorder) {
    let sc = Plan::resolve(scene).expect("plan");
    let mut mem = MemoryRecorder::default();
    let outcome = {
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut mem];
        fathom_sim::run(&sc, &mut recs, &AtomicBool::new(false), &mut |_, _| {}).expect("run")
    };
    (outcome, mem)
}

/// NPS AUV II, nonlinear, from 20 m at the 1.2 m/s trim with the rudder at 0 and the stern
/// plane held at `stern_deg`, for `duration` s logged at `log_rate` Hz; `tables` is TOML
/// appended (an `[environment]`, a `[world]`).
pub fn fixed_fins(stern_deg: f64, duration: f64, log_rate: f64, tables: &str) -> String {
    format!(
        r#"
name = "fixed-fins"
[vehicle]
model = "nps-auv2"
initial = {{ z = 20.0 }}
[plant]
kind = "nonlinear"
model = "jacobian"
speed = 1.2
[simulation]
duration = {duration}
[[controller]]
name = "fixed"
steering = {{ kind = "open-loop", times = [0.0], values = [0.0] }}
diving = {{ kind = "open-loop", times = [0.0], values_deg = [{stern_deg}] }}
[output]
log_rate = {log_rate}
{tables}
"#
    )
}
