//! The LOS observer (MSS `GNC/LOSobserver.m`, newest revision): a critically damped
//! second-order filter that turns a LOS law's command, which steps at waypoint switches,
//! into a smooth desired angle and rate for the autopilot.

use crate::angle::ssa;

/// A critically damped second-order observer of natural frequency `w_n = K_f + sqrt(K_f)`:
/// `rate_dot = w_n^2 ssa(command - angle) - 2 w_n rate`, integrated by forward Euler from
/// the old values (MSS `LOSobserver.m`). Only the error is wrapped: the estimate goes the
/// short way across +-pi and keeps going.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LosObserver {
    /// The observer gain `K_f` (1/s; MSS: typically 0.1-0.5).
    pub k_f: f64,
    /// The sample time (s).
    pub h: f64,
}

impl LosObserver {
    /// The angle and rate at the next sample from those at this one and the command.
    pub fn step(&self, angle: f64, rate: f64, command: f64) -> (f64, f64) {
        let w_n = self.k_f + self.k_f.sqrt();
        let rate_dot = w_n.powi(2) * ssa(command - angle) - 2.0 * w_n * rate;
        (angle + self.h * rate, rate + self.h * rate_dot)
    }
}
