//! The Python exceptions, and the library's errors turned into them.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    fathom,
    SceneError,
    PyValueError,
    "A scene (or vehicle file) that cannot be run. The message is the CLI's: the file, the \
     line and the key, and what was expected; the attributes `path`, `line` (None when the \
     key is not in the file) and `key` say the same."
);

pyo3::create_exception!(
    fathom,
    RunError,
    PyRuntimeError,
    "A run that could not be carried out for a reason other than its scene: a recording \
     that could not be written, an output path that cannot be used."
);

/// A scene error as `fathom.SceneError`, with its location as attributes.
pub fn scene_error(py: Python<'_>, e: &fathom::scene::SceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let value = err.value(py);
    let line = e.location.as_ref().map(|l| l.line);
    // Setting attributes on a fresh exception instance cannot fail short of memory.
    let _ = value.setattr("path", e.path.display().to_string());
    let _ = value.setattr("line", line);
    let _ = value.setattr("key", e.key.clone());
    err
}

/// A message as `ValueError`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A message as `fathom.RunError`.
pub fn run_error(message: impl std::fmt::Display) -> PyErr {
    RunError::new_err(message.to_string())
}
