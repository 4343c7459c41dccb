//! The native module of the `fathom` Python package, `fathom._fathom`.
//!
//! Thin bindings over the library: `Vehicle` (a registry vehicle, its vectorised `xdot`,
//! trim and linearization), `Sim` (one controller set of a scene, stepped from Python: the
//! same [`fathom::sim::Run`] as `fathom run`), and `run_scene` (a whole scene, its signals
//! as arrays, optionally a recording). Errors become `SceneError` (a `ValueError`, with the
//! CLI's file:line message), `ValueError` for bad arrays and arguments, and `RunError` for
//! a failed recording. The Python side (`python/fathom/`) adds the result type, pandas and
//! the Gymnasium environment; docs/PYTHON.md is the user's guide.

use pyo3::prelude::*;

mod arrays;
mod errors;
mod scene;
mod sim;
mod vehicle;

/// The module: `Vehicle`, `Sim`, `run_scene`, `vehicle_names`, `SceneError`, `RunError`.
#[pymodule]
fn _fathom(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<sim::Sim>()?;
    m.add_function(wrap_pyfunction!(sim::run_scene, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::vehicle_names, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
