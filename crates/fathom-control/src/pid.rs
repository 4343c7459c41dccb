//! PID with a filtered derivative and anti-windup (seed eq. 54).

use crate::{ControlError, Controller, Measurement};

/// `sign(x)` with `sign(0) = 0`.
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// PID gains on the error `e = y - y_d`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PidGains {
    /// Proportional gain (rad per unit of y).
    pub kp: f64,
    /// Integral gain (rad per unit of y per s).
    pub ki: f64,
    /// Derivative gain (rad s per unit of y).
    pub kd: f64,
    /// Time constant of the derivative filter (s).
    pub derivative_filter: f64,
}

impl PidGains {
    /// The seed paper's steering gains (MATLAB PID tuner, 60 deg phase margin).
    pub const PAPER_STEERING: PidGains = PidGains {
        kp: 3.8389,
        ki: 0.12088,
        kd: 4.9543,
        derivative_filter: 0.1,
    };
    /// The seed paper's diving gains.
    pub const PAPER_DIVING: PidGains = PidGains {
        kp: -1.2826,
        ki: -0.00204,
        kd: 0.06160,
        derivative_filter: 0.1,
    };
}

/// PID on `e = y - y_d`.
///
/// # Model
/// `u = K_p e + K_i integral(e) + K_d e_dot_f`, with `e_dot_f` the derivative through a
/// first-order filter `1 / (T_f s + 1)` (backward Euler), and conditional integration as
/// anti-windup: the integral holds while the applied input is saturated and integrating
/// would push it further.
///
/// # Deviation from source
/// Seed eq. 54 does not say which way the error is taken. With the paper's gains,
/// `e = y - y_d` gives negative feedback on both planes of the NPS AUV II (`+delta_r`
/// decreases psi; `+delta_s` increases z): a test checks the closed-loop eigenvalues.
#[derive(Debug, Clone)]
pub struct Pid {
    gains: PidGains,
    period: f64,
    integral: f64,
    derivative: f64,
    previous_error: Option<f64>,
    last_u: f64,
}

impl Pid {
    /// A PID run every `period` seconds.
    pub fn new(gains: PidGains, period: f64) -> Result<Self, ControlError> {
        for (name, value) in [
            ("kp", gains.kp),
            ("ki", gains.ki),
            ("kd", gains.kd),
            ("derivative_filter", gains.derivative_filter),
            ("control_period", period),
        ] {
            if !value.is_finite() {
                return Err(ControlError::InvalidParameter {
                    name,
                    value,
                    expected: "finite",
                });
            }
        }
        if period <= 0.0 || gains.derivative_filter < 0.0 {
            return Err(ControlError::InvalidParameter {
                name: "control_period",
                value: period,
                expected: "> 0, with derivative_filter >= 0",
            });
        }
        Ok(Self {
            gains,
            period,
            integral: 0.0,
            derivative: 0.0,
            previous_error: None,
            last_u: 0.0,
        })
    }
}

impl Controller for Pid {
    fn command(&mut self, m: &Measurement) -> f64 {
        let e = m.x[m.output] - m.x_d[m.output];
        let previous = self.previous_error.replace(e).unwrap_or(e);
        let tf = self.gains.derivative_filter;
        self.derivative = (tf * self.derivative + (e - previous)) / (tf + self.period);
        self.last_u =
            self.gains.kp * e + self.gains.ki * self.integral + self.gains.kd * self.derivative;
        self.last_u
    }

    fn applied(&mut self, m: &Measurement, u_applied: f64) {
        let e = m.x[m.output] - m.x_d[m.output];
        // How far the command overshot the limit, and whether integrating would add to it.
        let excess = self.last_u - u_applied;
        let saturated = excess.abs() > 1e-12;
        // Same sign (both +1 or both -1): integrating adds to the excess.
        let pushes_further = sign(self.gains.ki * e) * sign(excess) > 0.0;
        if !(saturated && pushes_further) {
            self.integral += self.period * e;
        }
    }
}

/// PID gains by loop shaping: crossover at `omega_c` (rad/s) with the given phase margin,
/// and the integral zero a factor `integral_ratio` below the crossover.
///
/// # Method
/// With the standard loop `u = C (y_d - y)`, `C(s) = K_p + K_i/s + K_d s`, the crossover
/// conditions `|P C| = 1`, `arg(P C) = -180 deg + PM` at `omega_c` fix
/// `C(j omega_c) = e^(j phi) / |P|` with `phi = -180 deg + PM - arg P`, so
/// `K_p = cos(phi) / |P|`, `K_i = K_p omega_c / ratio`,
/// `K_d = (sin(phi) / |P| + K_i / omega_c) / omega_c`; the gains on `e = y - y_d` are the
/// negatives. This is the target MATLAB's PID tuner uses (60 deg phase margin), though not
/// its choice of crossover; check the closed loop, since a margin at one frequency does not
/// prove stability.
pub fn tune(
    plant: &crate::Plant,
    omega_c: f64,
    phase_margin_deg: f64,
    integral_ratio: f64,
    derivative_filter: f64,
) -> PidGains {
    use nalgebra::{Complex, Matrix3};
    let jw = Complex::new(0.0, omega_c);
    let m: Matrix3<Complex<f64>> =
        Matrix3::identity().map(|v: f64| jw * v) - plant.a.map(|v| Complex::new(v, 0.0));
    let x = m
        .lu()
        .solve(&plant.b.map(|v| Complex::new(v, 0.0)))
        .unwrap_or_else(nalgebra::Vector3::zeros);
    let p: Complex<f64> = plant.c.map(|v| Complex::new(v, 0.0)).dot(&x);
    let phi = -std::f64::consts::PI + phase_margin_deg.to_radians() - p.arg();
    let mag = 1.0 / p.norm();
    let kp = mag * phi.cos();
    let ki = kp * omega_c / integral_ratio;
    let kd = (mag * phi.sin() + ki / omega_c) / omega_c;
    PidGains {
        kp: -kp,
        ki: -ki,
        kd: -kd,
        derivative_filter,
    }
}
