//! `[simulation]`: duration, step, integrator and control rate.

use super::*;

/// Time integrators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Classic fixed-step RK4.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4) over each step.
    Dopri5,
}

pub(super) fn default_step() -> f64 {
    0.01
}
pub(super) fn default_rtol() -> f64 {
    1e-8
}
pub(super) fn default_atol() -> f64 {
    1e-10
}

/// Duration and rates.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time (s).
    pub duration: f64,
    /// Integrator step (s); for `dopri5` the interval it must reach.
    #[serde(default = "default_step")]
    pub step: f64,
    /// `rk4` or `dopri5`.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Control period (s), a whole multiple of `step`; default `step`.
    pub control_period: Option<f64>,
    /// Relative tolerance of `dopri5`.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance of `dopri5`.
    #[serde(default = "default_atol")]
    pub atol: f64,
}

impl SimulationSpec {
    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.control_period.unwrap_or(self.step)
    }
}

/// The most integration steps a run may take (a 24 h mission at 0.01 s is 8.6e6).
const MAX_STEPS: f64 = 1e9;

/// The smallest tolerances of `dopri5` (relative, absolute).
const MIN_RTOL: f64 = 1e-13;

const MIN_ATOL: f64 = 1e-15;

/// Duration, step, control period and tolerances.
impl SimulationSpec {
    /// Duration, step, control period and tolerances in range.
    pub(super) fn check(&self) -> Check {
        let sim = self;
        positive("simulation.duration", sim.duration, "the duration (s)")?;
        positive("simulation.step", sim.step, "the step (s)")?;
        let steps = sim.duration / sim.step;
        if steps > MAX_STEPS {
            return Err((
                "simulation.step".into(),
                format!(
                    "the run would take {steps:.3e} steps of {:e} s, more than {MAX_STEPS:e}",
                    sim.step
                ),
            ));
        }
        if sim.step > sim.duration {
            return Err((
                "simulation.step".into(),
                format!(
                    "the step ({} s) is longer than the duration ({} s): the run would take no step",
                    sim.step, sim.duration
                ),
            ));
        }
        if let Some(cp) = sim.control_period {
            positive("simulation.control_period", cp, "the control period (s)")?;
            if cp < sim.step * (1.0 - 1e-9) {
                return Err((
                    "simulation.control_period".into(),
                    format!(
                        "the control period ({cp} s) is shorter than the step ({} s)",
                        sim.step
                    ),
                ));
            }
            let ratio = cp / sim.step;
            if (ratio - ratio.round()).abs() > 1e-6 {
                return Err((
                    "simulation.control_period".into(),
                    format!(
                        "the control period ({cp} s) must be a whole multiple of the step ({} s)",
                        sim.step
                    ),
                ));
            }
        }
        for (key, v, least) in [
            ("simulation.rtol", sim.rtol, MIN_RTOL),
            ("simulation.atol", sim.atol, MIN_ATOL),
        ] {
            if !(v.is_finite() && (least..1.0).contains(&v)) {
                return Err((
                    key.into(),
                    format!(
                        "must be in [{least:e}, 1): a smaller tolerance is below round-off and the step would never be accepted, got {v:e}"
                    ),
                ));
            }
        }
        Ok(())
    }
}
