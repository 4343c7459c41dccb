//! The sea's first-order loads on the vehicle, held over each step.

use std::sync::Arc;

use fathom_model::waves::{Sea, Spheroid, WaveLoadModel};
use nalgebra::{Matrix6, Vector6};

use crate::plan::WavesPlan;
use crate::recorder::WaveSample;

/// The loads are evaluated this often at most (s): 20 Hz, 40 samples in the shortest
/// period a 3 rad/s sea has (MSS's `exWaveForceRAO.m` evaluates its at 10 Hz).
const PERIOD: f64 = 0.05;

/// The loads of a sea on the vehicle's spheroid: evaluated at the start of a step (its
/// time, position, depth and heading) every [`PERIOD`] (every step when the step is
/// longer) and held until the next, as the current is held over a step, and added to
/// `tau` (Fossen 2021, eq. 6.1 with `tau_wave` on the right).
pub(crate) struct WaveLoads {
    sea: Arc<Sea>,
    spheroid: Spheroid,
    model: WaveLoadModel,
    /// The loads and the elevation over the step, and `M^-1` of the loads.
    at: WaveSample,
    accel: Vector6<f64>,
    /// Steps between evaluations, and steps until the next.
    every: u64,
    due: u64,
}

impl WaveLoads {
    /// The loads of `plan`'s sea, on a run of step `h` (s).
    pub fn new(plan: &WavesPlan, h: f64) -> Self {
        Self {
            sea: plan.sea.clone(),
            spheroid: plan.spheroid,
            model: plan.loads,
            at: WaveSample {
                wrench: [0.0; 6],
                elevation: 0.0,
            },
            accel: Vector6::zeros(),
            every: ((PERIOD / h).floor() as u64).max(1),
            due: 0,
        }
    }

    /// At the step from `t` at the state `x` (`[nu, eta, ..]`): the loads, when due.
    pub fn update(&mut self, t: f64, x: &[f64], m_inv: &Matrix6<f64>) {
        if self.due > 0 {
            self.due -= 1;
            return;
        }
        self.due = self.every - 1;
        let (position, psi) = ([x[6], x[7], x[8]], x[11]);
        self.at = self
            .sea
            .spheroid_loads(&self.spheroid, self.model, position, psi, t);
        self.accel = m_inv * Vector6::from(self.at.wrench);
    }

    /// `nu_dot` from the loads (m/s^2, rad/s^2).
    pub fn accel(&self) -> Vector6<f64> {
        self.accel
    }

    /// The sea at the vehicle over the step.
    pub fn sample(&self) -> WaveSample {
        self.at
    }
}
