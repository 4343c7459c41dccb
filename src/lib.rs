//! fathom: a 6-DOF underwater-vehicle simulator that agrees with Fossen's MSS to round-off.
//!
//! This facade re-exports the layers, lowest first; each has its own crate docs:
//! - [`model`]: kinematics, the Fossen building blocks, the vehicles, integrators, trim and
//!   linearization (no I/O);
//! - [`control`]: LQR, sliding surfaces, UDE-SMC, SMC, PID and prefilters;
//! - [`scene`]: scene files parsed into typed values, errors with file and line;
//! - [`sim`]: the steppable closed-loop [`sim::Run`], the world, metrics, sweeps, recorders;
//! - [`output`]: files written as one set under temporary names and committed together,
//!   so a failed or interrupted writer never leaves a half-written file in place;
//! - [`rerun`] (feature `rerun`, off by default; the `fathom` binary and the Python package
//!   turn it on): Rerun recordings. Without it, using fathom as a library does not build the
//!   Rerun SDK.
//!
//! The `fathom` command line is its own crate (`crates/fathom-cli`): depending on this
//! library builds none of its crates (clap, plotters, indicatif, ctrlc, csv).
//!
//! ```
//! use fathom::model::{Current, NpsAuv2, Vehicle};
//! let auv = NpsAuv2::default();
//! let x = auv.state_at_speed(1.2, 10.0);
//! let xdot = auv.xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)?;
//! assert!((xdot[6] - 1.2).abs() < 1e-12, "straight and level at 1.2 m/s: x_dot = u");
//! # Ok::<(), fathom::model::ModelError>(())
//! ```
pub use fathom_control as control;
pub use fathom_model as model;
#[cfg(feature = "rerun")]
pub use fathom_rerun as rerun;
pub use fathom_scene as scene;
pub use fathom_sim as sim;

pub mod output;
