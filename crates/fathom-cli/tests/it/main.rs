//! Workspace-level integration tests: the `fathom` binary as a user runs it.

#![allow(missing_docs, reason = "test helpers")]

mod eval;
mod gnc;
mod linearize;
mod paper_tables;
mod props;
mod run;
mod sweep;
mod world;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn fathom() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fathom"))
}

pub fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The reference folder (`FATHOM_REFERENCE_DIR` overrides `tests/reference`).
pub fn reference_dir() -> PathBuf {
    std::env::var_os("FATHOM_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("tests/reference"))
}

pub fn run(cmd: &mut Command) -> Output {
    cmd.output().expect("the fathom binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch directory unique to one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fathom-it-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}
