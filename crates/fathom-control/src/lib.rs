//! Control of single-input linear plants: LQR (a continuous-time algebraic Riccati solver),
//! sliding surfaces designed from it, and the seed paper's controllers: UDE-SMC (eq. 30,
//! 31, 39), SMC (eq. 55) and PID (eq. 54), plus the reference prefilter that gives a
//! trajectory `x_d`, `x_d_dot` consistent with the plant.
//!
//! The crate knows nothing of vehicles: a [`Plant`] is `x_dot = A x + b u`, `y = c^T x`.
//! Controllers run at a fixed control period `T` with zero-order hold: each [`Controller`]
//! is asked once per period for a command, then told the command that was actually applied
//! after the fin limits ([`InputLimits`]).
//!
//! ```
//! use fathom_control::{Plant, SlidingSurface};
//! use nalgebra::{Matrix3, Vector3};
//! // A double integrator with an output: x = [v, y_dot, y].
//! let plant = Plant {
//!     a: Matrix3::new(-1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
//!     b: Vector3::new(1.0, 0.0, 0.0),
//!     c: Vector3::new(0.0, 0.0, 1.0),
//! };
//! // An LQR-designed sliding surface: under the equivalent control
//! // u_eq = -(S b)^-1 S A x (seed eq. 30) the motion on sigma = 0 is stable.
//! let s = SlidingSurface::lqr(&plant, [1.0, 1.0, 1.0])?;
//! let a_eq = plant.a - plant.b * (s.s * plant.a) / s.sb(&plant);
//! let eig = a_eq.complex_eigenvalues();
//! assert!(eig.iter().all(|e| e.re <= 1e-9), "{eig:?}");
//! # Ok::<(), fathom_control::ControlError>(())
//! ```

/// Angles as MSS computes them (`ssa` on Octave's `mod`), kept beside the kinematics.
pub use fathom_model::angle;
mod error;
pub mod guidance;
pub mod pid;
pub mod plant;
pub mod prefilter;
pub mod riccati;
pub mod smc;
pub mod surface;
pub mod ude_smc;

pub use error::ControlError;
pub use pid::{Pid, PidGains};
pub use plant::Plant;
pub use prefilter::{DivingPrefilter, Prefilter4, SteeringPrefilter};
pub use riccati::care;
pub use smc::Smc;
pub use surface::SlidingSurface;
pub use ude_smc::UdeSmc;

use nalgebra::Vector3;

/// What a controller sees at a control instant: the plant state, the reference state and
/// its derivative, all in the plant's state order (rad, m, m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Time (s).
    pub t: f64,
    /// Plant state x.
    pub x: Vector3<f64>,
    /// Reference state x_d.
    pub x_d: Vector3<f64>,
    /// Reference derivative x_d_dot.
    pub x_d_dot: Vector3<f64>,
    /// Index of the output y in x (psi for steering, z for diving).
    pub output: usize,
}

/// A controller for a 3-state single-input plane, run once per control period.
pub trait Controller: Send {
    /// The command for this period (rad), before fin limits.
    fn command(&mut self, m: &Measurement) -> f64;
    /// The command that was applied after the limits (rad); estimators and integrators use
    /// it, so they do not wind up during saturation.
    fn applied(&mut self, m: &Measurement, u_applied: f64);
    /// Internal signals for logging: sliding surface sigma and the lumped-uncertainty
    /// estimate e_hat, where the controller has them.
    fn signals(&self) -> ControllerSignals {
        ControllerSignals::default()
    }
}

/// Signals a controller exposes for plots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerSignals {
    /// Sliding surface sigma = S (x - x_d).
    pub sigma: Option<f64>,
    /// Estimated lumped uncertainty e_hat (rad, an equivalent fin angle).
    pub e_hat: Option<f64>,
}

/// Magnitude and rate limits of a fin, applied to every controller's output.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InputLimits {
    /// Largest deflection (rad); the paper's runs use 0.5.
    pub max: f64,
    /// Largest rate (rad/s); infinite for none.
    pub rate: f64,
}

impl InputLimits {
    /// Limit a command given the previously applied deflection over one period `dt` (s).
    pub fn apply(&self, command: f64, previous: f64, dt: f64) -> f64 {
        let step = self.rate * dt;
        let rated = if step.is_finite() {
            command.clamp(previous - step, previous + step)
        } else {
            command
        };
        rated.clamp(-self.max, self.max)
    }
}
