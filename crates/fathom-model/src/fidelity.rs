//! How far the linear models can be trusted: the nonlinear vehicle and its linear models
//! driven with the same fin inputs, compared by the normalised-RMS fit.

use nalgebra::DVector;

use crate::Actuated;
pub use crate::Plane;
use crate::linearize::{LinearModel, TrimOf};
use crate::{Current, ModelError, StateVector};

/// Index of the angle a zig-zag switches on (psi, or theta for diving) in the rigid-body state.
fn switch_index(plane: Plane) -> usize {
    match plane {
        Plane::Steering => 11,
        Plane::Diving => 10,
    }
}

/// The fin input of a manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Manoeuvre {
    /// Fin to `+A` at t = 1 s and held.
    Step,
    /// `+A` for 10 s from t = 1 s, then `-A` for 10 s, then zero.
    Doublet,
    /// `A sin(2 pi t / 20 s)`.
    Sine,
    /// A/A zig-zag: fin to `+A`; when the switching angle (heading, or pitch for diving) has
    /// moved A away from its start in the direction the fin drives it, the fin reverses.
    ZigZag,
}

impl Manoeuvre {
    /// All four.
    pub const ALL: [Manoeuvre; 4] = [Self::Step, Self::Doublet, Self::Sine, Self::ZigZag];
    /// Name, as in tables.
    pub fn name(self) -> &'static str {
        match self {
            Manoeuvre::Step => "step",
            Manoeuvre::Doublet => "doublet",
            Manoeuvre::Sine => "sine",
            Manoeuvre::ZigZag => "zigzag",
        }
    }
    fn open_loop(self, t: f64, amplitude: f64) -> f64 {
        match self {
            Manoeuvre::Step => {
                if t >= 1.0 {
                    amplitude
                } else {
                    0.0
                }
            }
            Manoeuvre::Doublet => {
                if (1.0..11.0).contains(&t) {
                    amplitude
                } else if (11.0..21.0).contains(&t) {
                    -amplitude
                } else {
                    0.0
                }
            }
            Manoeuvre::Sine => amplitude * (2.0 * std::f64::consts::PI * t / 20.0).sin(),
            Manoeuvre::ZigZag => amplitude,
        }
    }
}

/// Time histories of one manoeuvre: the nonlinear output and each linear model's output, in
/// deviation from the trim (rad for psi, m for z).
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Time (s).
    pub t: Vec<f64>,
    /// The fin deflection that acted (rad).
    pub fin: Vec<f64>,
    /// Nonlinear output.
    pub nonlinear: Vec<f64>,
    /// One output history per linear model, in the order given.
    pub linear: Vec<Vec<f64>>,
}

/// Fit of a linear model's output to the nonlinear one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fit {
    /// `100 (1 - |y - y_lin| / |y - mean(y)|)` (%), as MATLAB's `compare`; 100 is perfect.
    pub nrmse_fit_pct: f64,
    /// Largest `|y - y_lin|` (rad or m).
    pub max_error: f64,
}

/// The normalised-RMS fit of `model` to `truth`.
pub fn fit(truth: &[f64], model: &[f64]) -> Fit {
    let n = truth.len().max(1) as f64;
    let mean = truth.iter().sum::<f64>() / n;
    let err: f64 = truth
        .iter()
        .zip(model)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let spread: f64 = truth.iter().map(|a| (a - mean).powi(2)).sum::<f64>().sqrt();
    let max_error = truth
        .iter()
        .zip(model)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    Fit {
        nrmse_fit_pct: if spread > 0.0 {
            100.0 * (1.0 - err / spread)
        } else {
            f64::NAN
        },
        max_error,
    }
}

/// One manoeuvre to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManoeuvreSpec {
    /// Plane.
    pub plane: Plane,
    /// Input shape.
    pub manoeuvre: Manoeuvre,
    /// Fin amplitude (rad).
    pub amplitude: f64,
    /// Length of the run (s).
    pub duration: f64,
    /// RK4 step (s) for all models.
    pub h: f64,
}

/// Run a manoeuvre on the nonlinear vehicle from its trim, and feed the fin deflection
/// that acted (after the actuator lag, sampled at each step start) to each linear model.
///
/// # Method
/// Nonlinear: RK4 with the command held over each step. Linear: RK4 on `A x + b delta` with
/// the same step and the same held deflection, from `x = 0`.
pub fn run_manoeuvre<V: Actuated>(
    vehicle: &V,
    trim: &TrimOf<V>,
    models: &[&LinearModel],
    spec: &ManoeuvreSpec,
) -> Result<Response, ModelError> {
    let fin_index = V::input_of(spec.plane).ok_or(ModelError::NoPlaneInput {
        vehicle: V::NAME,
        plane: spec.plane.name(),
    })?;
    let out = spec.plane.output_index();
    let sw = switch_index(spec.plane);
    let steps = (spec.duration / spec.h).round() as usize;
    let mut x = trim.x;
    let base = x.as_slice()[out];
    let switch0 = x.as_slice()[sw];
    let mut xl: Vec<DVector<f64>> = models.iter().map(|m| DVector::zeros(m.a.nrows())).collect();
    let mut resp = Response {
        t: Vec::with_capacity(steps + 1),
        fin: Vec::with_capacity(steps + 1),
        nonlinear: Vec::with_capacity(steps + 1),
        linear: vec![Vec::with_capacity(steps + 1); models.len()],
    };
    let drive = fin_drive(models);
    let mut zigzag = spec.amplitude;
    let mut command = trim.u;
    for k in 0..=steps {
        let t = k as f64 * spec.h;
        let delta_c = match spec.manoeuvre {
            Manoeuvre::ZigZag => {
                let moved = (x.as_slice()[sw] - switch0) * drive * zigzag.signum();
                if moved >= spec.amplitude {
                    zigzag = -zigzag;
                }
                zigzag
            }
            m => m.open_loop(t, spec.amplitude),
        };
        vehicle.set_input_command(&mut command, fin_index, delta_c);
        let delta = vehicle.input(&x, &command, fin_index);
        resp.t.push(t);
        resp.fin.push(delta);
        resp.nonlinear.push(x.as_slice()[out] - base);
        for (i, m) in models.iter().enumerate() {
            resp.linear[i].push(m.c.dot(&xl[i]));
        }
        if k == steps {
            break;
        }
        let mut f = |_t: f64, x: &V::State| vehicle.xdot(x, &command, &Current::NONE);
        x = crate::integrators::rk4_step(&mut f, t, &x, spec.h)?;
        for (xi, m) in xl.iter_mut().zip(models) {
            *xi = linear_rk4_step(m, xi, delta, spec.h);
        }
        if !x.is_finite() {
            return Err(ModelError::NonFinite {
                vehicle: V::NAME,
                index: out,
                name: V::STATE_NAMES[out],
                value: f64::NAN,
            });
        }
    }
    Ok(resp)
}

/// Which way +fin drives the switching angle of a zig-zag: the sign of the first linear
/// model's input gain on the rate that integrates into it (r for psi, q for theta).
fn fin_drive(models: &[&LinearModel]) -> f64 {
    models
        .first()
        .map(|m| {
            let rate = m
                .states
                .iter()
                .position(|s| *s == "r" || *s == "q")
                .unwrap_or(0);
            m.b[rate].signum()
        })
        .unwrap_or(1.0)
}

/// One classic RK4 step of `x_dot = A x + b delta` over `h`, `delta` held.
fn linear_rk4_step(m: &LinearModel, xi: &DVector<f64>, delta: f64, h: f64) -> DVector<f64> {
    let k1 = m.xdot(xi, delta);
    let k2 = m.xdot(&(xi + &k1 * (h / 2.0)), delta);
    let k3 = m.xdot(&(xi + &k2 * (h / 2.0)), delta);
    let k4 = m.xdot(&(xi + &k3 * h), delta);
    xi + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}
