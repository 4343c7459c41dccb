//! Tests of the runner: the open-loop scene reproduces the MSS trajectory, runs are
//! bit-identical, every shipped scene runs, a diverging run stops with its time and state,
//! and the seed paper's claims that hold in our reproduction.

#![allow(missing_docs, reason = "tests")]

mod bad_input;
mod contact;
mod environment;
mod guidance_laws;
mod missions;
mod paper;
mod runner;
mod stepping;
mod sweep;
mod vehicles;
mod waves;
mod world;

use std::path::Path;
use std::sync::atomic::AtomicBool;

use fathom_scene::{Scene, SceneSource};
use fathom_sim::{MemoryRecorder, Plan, Recorder, RunOutcome};

pub use fathom_fixtures::repo;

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
