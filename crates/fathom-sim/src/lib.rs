//! The fathom simulator: builds a scenario from a validated scene, runs it closed-loop, and
//! streams samples to recorders.
//!
//! Per step: sensors (the plane states) -> controllers (once per control period, zero-order
//! hold) -> fin limits -> plant (the nonlinear vehicle or a linear plane model, integrated
//! over the step) -> recorders (at the logging rate). A run is single-threaded and
//! deterministic: the same scene gives bit-identical samples.

pub mod environment;
mod error;
pub mod guidance;
pub mod hull;
pub mod metrics;
pub mod recorder;
pub mod runner;
pub mod scenario;
pub mod sweep;
pub mod world;

pub use error::SimError;
pub use metrics::{PlaneMetrics, RunMetrics};
pub use recorder::{
    CsvRecorder, MemoryRecorder, PlaneSample, RecordError, Recorder, RunInfo, Sample, VehicleSample,
};
pub use runner::{Run, RunOutcome, SetOutcome, run};
pub use scenario::Scenario;
