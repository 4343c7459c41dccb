//! A scene from Python: a path, or the TOML text itself.

use std::path::PathBuf;

use fathom::scene::{Scene, SceneSource};
use fathom::sim::{Plan, SimError};
use pyo3::prelude::*;

use crate::errors::{run_error, scene_error, value_error};

/// A scene as parsed, with the source its errors point into.
pub struct Loaded {
    pub source: SceneSource,
    pub scene: Scene,
    /// The duration the plan simulates instead of the scene's.
    pub duration: Option<f64>,
}

/// A path (`str` or `os.PathLike`) or TOML text: a `str` holding a newline or `=` is the
/// text (its files, a seabed CSV or a vehicle file, are relative to the working folder);
/// any other is a path.
fn source_of(obj: &Bound<'_, PyAny>) -> PyResult<SceneSource> {
    if let Ok(s) = obj.extract::<String>()
        && (s.contains('\n') || s.contains('='))
    {
        return Ok(SceneSource::new("<scene text>", s));
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        value_error("a scene is a path (str or os.PathLike) or the TOML text of one (str)")
    })?;
    let text = std::fs::read_to_string(&path).map_err(|e| {
        crate::errors::SceneError::new_err(format!(
            "cannot read the scene file {}: {e}",
            path.display()
        ))
    })?;
    Ok(SceneSource::new(path, text))
}

/// Read and validate a scene (errors: `fathom.SceneError` at file:line), with the seed
/// override applied; the duration applies to the plan ([`Loaded::build`]).
pub fn load(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    duration: Option<f64>,
    seed: Option<u64>,
) -> PyResult<Loaded> {
    let source = source_of(obj)?;
    let mut scene = source
        .parse_with_files(|p| std::fs::read_to_string(p))
        .map_err(|e| scene_error(py, &e))?;
    if let Some(s) = seed {
        scene.reseed(s);
    }
    Ok(Loaded {
        source,
        scene,
        duration,
    })
}

impl Loaded {
    /// The plan, its errors located in the scene file as the CLI locates them.
    pub fn build(&self, py: Python<'_>) -> PyResult<Plan> {
        let plan = Plan::resolve(&self.scene).map_err(|e| sim_error(py, &self.source, e))?;
        match self.duration {
            Some(d) => plan.with_duration(d).map_err(|e| match e {
                SimError::Scene { message, .. } => value_error(format!("duration: {message}")),
                other => run_error(error_chain(&other)),
            }),
            None => Ok(plan),
        }
    }
}

/// A simulator error: a scene key's as `fathom.SceneError`, any other as `RunError`.
pub fn sim_error(py: Python<'_>, source: &SceneSource, e: SimError) -> PyErr {
    match e.locate_in(source) {
        Ok(located) => scene_error(py, &located),
        Err(other) => run_error(error_chain(&other)),
    }
}

/// An error and its sources, `: `-separated (as the CLI prints them).
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}
