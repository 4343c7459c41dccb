//! Time integration with zero-order-hold inputs.
//!
//! The model computes `x_dot = f(t, x)`; the command is captured by the closure and so held
//! over each call (zero-order hold). Two methods:
//! - [`Rk4`]: classic fixed-step fourth-order Runge-Kutta, exactly the scheme of
//!   `reference/npsauv_openloop.csv` (`k1 = f(x)`, `k2 = f(x + h/2 k1)`, ...,
//!   `x + h/6 (k1 + 2 k2 + 2 k3 + k4)`).
//! - [`Dopri5`]: adaptive Dormand-Prince 5(4) with absolute and relative tolerances, local
//!   extrapolation and the first-same-as-last property.

use crate::{ModelError, StateVector};

/// Work done by one [`Integrator::advance`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive methods only).
    pub rejected: usize,
    /// Evaluations of f.
    pub evaluations: usize,
}

/// A time integrator that advances a state over an interval with the input held.
pub trait Integrator {
    /// Advance `x` from `t` to `t + dt`. `f(t, x)` returns the derivative.
    fn advance<S, E, F>(&mut self, f: F, t: f64, x: &S, dt: f64) -> Result<(S, StepStats), E>
    where
        S: StateVector,
        E: From<ModelError>,
        F: FnMut(f64, &S) -> Result<S, E>;
}

/// One classic RK4 step of size `h`.
///
/// # Model
/// `k1 = f(t, x)`, `k2 = f(t + h/2, x + h/2 k1)`, `k3 = f(t + h/2, x + h/2 k2)`,
/// `k4 = f(t + h, x + h k3)`, `x_next = x + h/6 (k1 + 2 k2 + 2 k3 + k4)`.
///
/// # Source
/// Hairer, Norsett and Wanner, *Solving ODEs I*, Sec. II.1; the scheme of
/// `reference/gen/gen_npsauv_openloop.m`.
#[inline]
pub fn rk4_step<S, E, F>(f: &mut F, t: f64, x: &S, h: f64) -> Result<S, E>
where
    S: StateVector,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let k1 = f(t, x)?;
    let k2 = f(t + h / 2.0, &x.add_scaled(h / 2.0, &k1))?;
    let k3 = f(t + h / 2.0, &x.add_scaled(h / 2.0, &k2))?;
    let k4 = f(t + h, &x.add_scaled(h, &k3))?;
    // x + (h/6)*(k1 + 2*k2 + 2*k3 + k4), summed in that order as the reference does.
    let mut out = *x;
    let (o, a, b, c, d) = (
        out.as_mut_slice(),
        k1.as_slice(),
        k2.as_slice(),
        k3.as_slice(),
        k4.as_slice(),
    );
    for i in 0..o.len() {
        o[i] += (h / 6.0) * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
    }
    Ok(out)
}

/// Fixed-step classic RK4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    /// Largest step (s); an `advance` over `dt` takes `ceil(dt / h)` equal steps.
    pub h: f64,
}

impl Rk4 {
    /// RK4 with step `h` (s); `h` must be positive and finite.
    pub fn new(h: f64) -> Result<Self, ModelError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(ModelError::InvalidIntegrator {
                name: "h",
                value: h,
                expected: "a finite step > 0 s",
            });
        }
        Ok(Self { h })
    }
}

impl Integrator for Rk4 {
    fn advance<S, E, F>(&mut self, mut f: F, t: f64, x: &S, dt: f64) -> Result<(S, StepStats), E>
    where
        S: StateVector,
        E: From<ModelError>,
        F: FnMut(f64, &S) -> Result<S, E>,
    {
        // The relative slack keeps dt = k h (up to round-off) at k steps.
        let n = ((dt / self.h) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let mut xk = *x;
        for k in 0..n {
            xk = rk4_step(&mut f, t + k as f64 * h, &xk, h)?;
        }
        Ok((
            xk,
            StepStats {
                steps: n,
                rejected: 0,
                evaluations: 4 * n,
            },
        ))
    }
}

/// Adaptive Dormand-Prince 5(4).
///
/// The error of each step is measured as
/// `err = sqrt(mean_i (e_i / (atol + rtol max(|x_i|, |x_next,i|)))^2)`; a step is accepted
/// when `err <= 1`, and the next step is `h 0.9 err^(-1/5)`, limited to a factor in
/// [0.2, 5]. The last accepted step size carries over to the next `advance`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance (-).
    pub rtol: f64,
    /// Absolute tolerance (unit of each state).
    pub atol: f64,
    /// Largest step (s).
    pub h_max: f64,
    /// Smallest step before giving up (s).
    pub h_min: f64,
    h_next: Option<f64>,
}

impl Dopri5 {
    /// Dormand-Prince with the given tolerances and largest step.
    pub fn new(rtol: f64, atol: f64, h_max: f64) -> Result<Self, ModelError> {
        for (name, value) in [("rtol", rtol), ("atol", atol), ("h_max", h_max)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(ModelError::InvalidIntegrator {
                    name,
                    value,
                    expected: "a finite value > 0",
                });
            }
        }
        Ok(Self {
            rtol,
            atol,
            h_max,
            h_min: 1e-12,
            h_next: None,
        })
    }
}

// Dormand and Prince (1980) tableau; Hairer, Norsett and Wanner, Table II.5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// e = b(5th) - b*(4th)
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

fn lin<S: StateVector>(x: &S, h: f64, terms: &[(f64, &S)]) -> S {
    let mut out = *x;
    let o = out.as_mut_slice();
    for (c, k) in terms {
        for (oi, ki) in o.iter_mut().zip(k.as_slice()) {
            *oi += h * c * ki;
        }
    }
    out
}

/// One Dormand-Prince trial step of `hs` from `(t, x)`, `k1 = f(t, x)`: the fifth-order
/// solution, its derivative `k7` (the next step's `k1`: first same as last) and the
/// embedded error estimate; six evaluations.
fn dopri_trial<S, E, F>(f: &mut F, t: f64, x: &S, k1: &S, hs: f64) -> Result<(S, S, S), E>
where
    S: StateVector,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let (x, k1) = (*x, k1);
    let k2 = f(t + C2 * hs, &lin(&x, hs, &[(A21, k1)]))?;
    let k3 = f(t + C3 * hs, &lin(&x, hs, &[(A31, k1), (A32, &k2)]))?;
    let k4 = f(
        t + C4 * hs,
        &lin(&x, hs, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    )?;
    let k5 = f(
        t + C5 * hs,
        &lin(&x, hs, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    )?;
    let k6 = f(
        t + hs,
        &lin(
            &x,
            hs,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
    )?;
    let x_new = lin(
        &x,
        hs,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = f(t + hs, &x_new)?;
    let err = lin(
        &S::zeros(),
        hs,
        &[
            (E1, k1),
            (E3, &k3),
            (E4, &k4),
            (E5, &k5),
            (E6, &k6),
            (E7, &k7),
        ],
    );
    Ok((x_new, k7, err))
}

impl Dopri5 {
    /// The RMS of the error estimate over the mixed tolerance
    /// `atol + rtol max(|x|, |x_new|)`, component by component (Hairer, Norsett and Wanner,
    /// Solving ODEs I, Sec. II.4): a step is accepted at or below 1.
    fn error_norm<S: StateVector>(&self, err: &S, x: &S, x_new: &S) -> f64 {
        let mut sum = 0.0;
        for ((e, a), b) in err
            .as_slice()
            .iter()
            .zip(x.as_slice())
            .zip(x_new.as_slice())
        {
            let sc = self.atol + self.rtol * a.abs().max(b.abs());
            sum += (e / sc).powi(2);
        }
        (sum / S::DIM as f64).sqrt()
    }
}

impl Integrator for Dopri5 {
    fn advance<S, E, F>(&mut self, mut f: F, t0: f64, x0: &S, dt: f64) -> Result<(S, StepStats), E>
    where
        S: StateVector,
        E: From<ModelError>,
        F: FnMut(f64, &S) -> Result<S, E>,
    {
        let t_end = t0 + dt;
        let mut stats = StepStats::default();
        let mut t = t0;
        let mut x = *x0;
        let mut k1 = f(t, &x)?;
        stats.evaluations += 1;
        let mut h = self
            .h_next
            .unwrap_or_else(|| (dt.abs() * 0.1).min(self.h_max))
            .min(self.h_max);
        let mut last_accepted_h = h;
        while t < t_end {
            let remaining = t_end - t;
            let final_step = h >= remaining * (1.0 - 1e-12);
            let hs = if final_step { remaining } else { h };
            let (x_new, k7, err_vec) = dopri_trial(&mut f, t, &x, &k1, hs)?;
            stats.evaluations += 6;
            let err = self.error_norm(&err_vec, &x, &x_new);
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 && err.is_finite() {
                t = if final_step { t_end } else { t + hs };
                x = x_new;
                k1 = k7; // first same as last
                stats.steps += 1;
                last_accepted_h = hs;
                h = (hs * factor).min(self.h_max);
            } else {
                stats.rejected += 1;
                h = hs
                    * if err.is_finite() {
                        factor.min(1.0)
                    } else {
                        0.2
                    };
                if h < self.h_min {
                    return Err(ModelError::StepSizeUnderflow {
                        t_secs: t,
                        h_secs: h,
                    }
                    .into());
                }
            }
        }
        // Carry the step size the controller wanted; a short final step says nothing.
        self.h_next = Some(h.max(last_accepted_h));
        Ok((x, stats))
    }
}
