//! The third-order reference model (MSS `GNC/refModel.m`, newest revision; Fossen 2021,
//! Sec. 12.1): a smooth position, velocity and acceleration towards a set point, the
//! velocity saturated.

use crate::angle::ssa;

/// `x_d''' = -w^3 e - (2 zeta + 1) w^2 v_d - (2 zeta + 1) w a_d`, `e = x_d - x_ref` (its
/// smallest signed angle for an angle), integrated by forward Euler from the old values;
/// then `|v_d| <= v_max`, and at the limit an acceleration that would push past it is set
/// to 0 (the newest MSS revision: it no longer winds up). `x_d` is not wrapped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefModel {
    /// Velocity limit (m/s or rad/s).
    pub v_max: f64,
    /// Relative damping.
    pub zeta: f64,
    /// Natural frequency (rad/s).
    pub w: f64,
    /// Sample time (s).
    pub h: f64,
    /// `x` is an angle: the error is its smallest signed angle.
    pub angle: bool,
}

impl RefModel {
    /// `x_d'''` at `(x_d, v_d, a_d)` towards `x_ref`.
    pub fn jerk(&self, (x_d, v_d, a_d): (f64, f64, f64), x_ref: f64) -> f64 {
        let e = if self.angle {
            ssa(x_d - x_ref)
        } else {
            x_d - x_ref
        };
        let (w, z2) = (self.w, 2.0 * self.zeta + 1.0);
        // Octave's scalar `^` is C `pow`, so `powf` (not `powi`) agrees to the bit.
        -w.powf(3.0) * e - z2 * w.powf(2.0) * v_d - z2 * w * a_d
    }

    /// `(x_d, v_d, a_d)` at the next sample towards `x_ref`.
    pub fn step(&self, (x_d, v_d, a_d): (f64, f64, f64), x_ref: f64) -> (f64, f64, f64) {
        let jerk = self.jerk((x_d, v_d, a_d), x_ref);
        let x = x_d + self.h * v_d;
        let mut v = v_d + self.h * a_d;
        let mut a = a_d + self.h * jerk;
        if v.abs() > self.v_max {
            v = v.signum() * self.v_max;
            if a * v > 0.0 {
                a = 0.0;
            }
        }
        (x, v, a)
    }
}
