//! The fathom simulator: builds a scenario from a validated scene, runs it closed-loop, and
//! streams samples to recorders.
//!
//! Per step: sensors (the plane states) -> controllers (once per control period, zero-order
//! hold) -> fin limits -> plant (the nonlinear vehicle or a linear plane model, integrated
//! over the step) -> recorders (at the logging rate). A run is single-threaded and
//! deterministic: the same scene gives bit-identical samples. [`Run`] steps one
//! controller set from outside; [`run`] steps every set of a scenario.
//!
//! ```
//! use fathom_sim::{Plan, Run};
//! let text = r#"
//! name = "doc"
//! [vehicle]
//! model = "remus100"
//! [plant]
//! kind = "nonlinear"
//! speed = 1.5
//! [simulation]
//! duration = 10.0
//! [reference.diving]
//! kind = "constant"
//! value = 5.0
//! [[controller]]
//! name = "pid"
//! diving = { kind = "pid", tune = { crossover = 0.3 } }
//! "#;
//! let scene = fathom_scene::SceneSource::new("doc.toml", text).parse()?;
//! let plan = Plan::resolve(&scene)?;
//! let mut run = Run::new(&plan, 0)?;
//! while !run.is_done() {
//!     run.step(&mut [])?;
//! }
//! let depth = run.plane(fathom_model::Plane::Diving).expect("diving").x[2];
//! // After 10 s the PID is taking the vehicle down from the surface towards 5 m.
//! assert!(depth > 0.1 && depth < 5.0, "z = {depth} m");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A plane's input driven from outside instead of its controller, between steps:
//!
//! ```
//! # use fathom_sim::{Run, Plan};
//! # let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/demo.toml")).unwrap();
//! # let scene = fathom_scene::SceneSource::new("demo.toml", text).parse().unwrap();
//! let plan = Plan::resolve(&scene)?;
//! let mut run = Run::new(&plan, 0)?;
//! while run.t() < 5.0 {
//!     run.set_plane_command(fathom_model::Plane::Steering, 0.1)?; // hard over to port
//!     run.step(&mut [])?;
//! }
//! // The rudder turned the vehicle to port (psi decreases, MSS sign convention).
//! assert!(run.plane_state(fathom_model::Plane::Steering).unwrap()[2] < 0.0);
//! # Ok::<(), fathom_sim::SimError>(())
//! ```

pub mod contact;
pub mod environment;
mod error;
mod geometry;
pub mod guidance;
pub mod hull;
pub mod metrics;
pub mod plan;
mod plane_metric;
pub mod recorder;
pub mod runner;
pub mod sweep;
pub mod world;

pub use error::SimError;
pub use metrics::{PlaneMetrics, RunMetrics};
pub use plan::{Clock, Plan};
pub use plane_metric::PlaneMetric;
pub use recorder::{
    Columns, CsvRecorder, MemoryRecorder, PlaneSample, RecordError, Recorder, RunInfo, Sample,
    SignalRecorder, VehicleSample,
};
pub use runner::{Run, RunOutcome, SetOutcome, begin, run, run_info, run_paced};
