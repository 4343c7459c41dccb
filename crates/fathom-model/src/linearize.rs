//! Trim and linearization of a vehicle about steady straight-and-level flight.
//!
//! - [`trim`]: solves for the propeller speed (and the pitch angle, heave velocity and
//!   stern-plane angle) of steady straight-and-level flight at a forward speed and depth,
//!   with a Newton iteration on the nonlinear model.
//! - [`linearize`]: central-difference Jacobians of the rigid-body part of `x_dot` at the
//!   trim: `A = d x_dot / d x` (12x12, states `u v w p q r x y z phi theta psi`),
//!   `B = d x_dot / d delta` (the actual fin deflections, actuator lag left out), and
//!   `b_n = d x_dot / d n` (per rpm).
//! - [`Linearization::sub_model`]: the reduced steering (`v r psi`; rudder) and diving
//!   (`q theta z`, or `w q theta z`; stern plane) models, plain sub-blocks.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// The trim unknowns `[n_rpm, w, theta, delta_s, v, phi, delta_r]`.
type TrimVector = SVector<f64, 7>;

use crate::{Current, ModelError, StateVector, Vehicle};

/// Names of the 12 rigid-body states, the rows and columns of `A`.
pub const RIGID_BODY_STATES: [&str; 12] = [
    "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi",
];

/// A vehicle that can be trimmed and linearized: how its propeller and fins are set.
pub trait Trimmable: Vehicle {
    /// Names of the fin deflections that make the columns of `B`.
    const FIN_NAMES: &'static [&'static str];
    /// Index (into [`Self::FIN_NAMES`]) of the rudder.
    const RUDDER: usize = 0;
    /// Index of the stern plane.
    const STERN_PLANE: usize = 1;

    /// Largest propeller speed (rpm).
    fn n_max_rpm(&self) -> f64;
    /// Straight-ahead state at surge speed `u0` (m/s) and depth (m), level, fins at zero,
    /// propeller at `n_rpm`, with commands that hold it there.
    fn operating_point(&self, u0: f64, depth: f64, n_rpm: f64) -> (Self::State, Self::Command);
    /// Set the propeller speed (rpm) in state and command alike.
    fn set_propeller(&self, x: &mut Self::State, u: &mut Self::Command, n_rpm: f64);
    /// Set fin `fin` to `delta` (rad) in state and command alike, so actuators are at rest.
    fn set_fin(&self, x: &mut Self::State, u: &mut Self::Command, fin: usize, delta: f64);
    /// Command fin `fin` to `delta` (rad), leaving the actuator state to follow.
    fn set_fin_command(&self, u: &mut Self::Command, fin: usize, delta: f64) {
        u.as_mut_slice()[fin] = delta;
    }
    /// The fin deflection (rad) that acts on the vehicle.
    fn fin(&self, x: &Self::State, u: &Self::Command, fin: usize) -> f64;
    /// The propeller speed (rpm).
    fn propeller(&self, x: &Self::State, u: &Self::Command) -> f64;
}

/// Why a trim could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// The speed needs more propeller than the vehicle has.
    #[error(
        "{vehicle} cannot reach {speed} m/s: at the propeller limit of {n_max_rpm} rpm it settles at {top_speed:.4} m/s"
    )]
    SpeedUnreachable {
        /// Vehicle name.
        vehicle: &'static str,
        /// Requested speed (m/s).
        speed: f64,
        /// Propeller limit (rpm).
        n_max_rpm: f64,
        /// The speed at which the limit propeller balances the drag (m/s).
        top_speed: f64,
    },
    /// The speed is not positive.
    #[error("{vehicle}: trim speed must be > 0 m/s, got {speed}")]
    NonPositiveSpeed {
        /// Vehicle name.
        vehicle: &'static str,
        /// Requested speed (m/s).
        speed: f64,
    },
    /// Newton did not converge.
    #[error(
        "{vehicle}: trim at {speed} m/s did not converge (residual {residual:e} after {iterations} iterations)"
    )]
    NoConvergence {
        /// Vehicle name.
        vehicle: &'static str,
        /// Requested speed (m/s).
        speed: f64,
        /// Largest |x_dot| left.
        residual: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// The model failed on the way.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Steady straight-and-level flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Trim<S, C> {
    /// Forward speed u0 (m/s).
    pub speed: f64,
    /// Depth (m).
    pub depth: f64,
    /// Propeller speed (rpm).
    pub n_rpm: f64,
    /// Heave velocity w (m/s).
    pub w: f64,
    /// Pitch angle theta (rad).
    pub theta: f64,
    /// Stern-plane angle (rad).
    pub delta_s: f64,
    /// Sway velocity v (m/s): nonzero only for an asymmetric vehicle.
    pub v: f64,
    /// Roll angle phi (rad): balances a propeller torque, if the vehicle has one.
    pub phi: f64,
    /// Rudder angle (rad).
    pub delta_r: f64,
    /// The full trim state.
    pub x: S,
    /// The commands that hold it.
    pub u: C,
    /// Largest |x_dot| over u, v, w, p, q, r and z at the trim (m/s^2, rad/s^2, m/s).
    pub residual: f64,
    /// Newton iterations taken (after the bracketing of the propeller speed).
    pub iterations: usize,
}

/// The trim of a vehicle type.
pub type TrimOf<V> = Trim<<V as Vehicle>::State, <V as Vehicle>::Command>;

fn trim_state<V: Trimmable>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &TrimVector,
) -> (V::State, V::Command) {
    let (mut x, mut u) = v.operating_point(speed, depth, z[0]);
    x.as_mut_slice()[2] = z[1];
    x.as_mut_slice()[10] = z[2];
    v.set_fin(&mut x, &mut u, V::STERN_PLANE, z[3]);
    x.as_mut_slice()[1] = z[4];
    x.as_mut_slice()[9] = z[5];
    v.set_fin(&mut x, &mut u, V::RUDDER, z[6]);
    (x, u)
}

/// Residuals of straight-and-level flight: `[u_dot, w_dot, q_dot, z_dot, v_dot, p_dot, r_dot]`.
fn trim_residual<V: Trimmable>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &TrimVector,
) -> Result<TrimVector, ModelError> {
    let (x, u) = trim_state(v, speed, depth, z);
    let f = v.xdot(&x, &u, &Current::NONE)?;
    let f = f.as_slice();
    Ok(TrimVector::from_column_slice(&[
        f[0], f[2], f[4], f[8], f[1], f[3], f[5],
    ]))
}

fn with_n(n: f64) -> TrimVector {
    let mut z = TrimVector::zeros();
    z[0] = n;
    z
}

/// Trim a vehicle for straight-and-level flight at `speed` (m/s) and `depth` (m).
///
/// # Method
/// First the propeller speed that gives `u_dot = 0` with level attitude, by regula falsi
/// on `(0, n_max]` (a speed the limit cannot reach is [`TrimError::SpeedUnreachable`]);
/// then Newton on the unknowns `(n, w, theta, delta_s, v, phi, delta_r)` for
/// `u_dot = w_dot = q_dot = z_dot = v_dot = p_dot = r_dot = 0` (with `p = q = r = 0` and
/// `psi = 0`), central-difference Jacobians. For the NPS AUV II (neutral, symmetric, no
/// propeller torque) the Newton step leaves all but n at zero to round-off; the REMUS 100
/// rolls slightly to balance its propeller torque.
pub fn trim<V: Trimmable>(v: &V, speed: f64, depth: f64) -> Result<TrimOf<V>, TrimError> {
    if speed.is_nan() || speed <= 0.0 {
        return Err(TrimError::NonPositiveSpeed {
            vehicle: V::NAME,
            speed,
        });
    }
    let n_max = v.n_max_rpm();
    let udot =
        |n: f64| -> Result<f64, ModelError> { Ok(trim_residual(v, speed, depth, &with_n(n))?[0]) };
    let f_hi = udot(n_max)?;
    if f_hi < 0.0 {
        // Report the speed the limit reaches, so the user knows what to ask for.
        let mut lo = 1e-3;
        let mut hi = speed;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let (x, u) = trim_state(v, mid, depth, &with_n(n_max));
            if v.xdot(&x, &u, &Current::NONE)?.as_slice()[0] > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return Err(TrimError::SpeedUnreachable {
            vehicle: V::NAME,
            speed,
            n_max_rpm: n_max,
            top_speed: 0.5 * (lo + hi),
        });
    }
    // Bracket: u_dot(0+) < 0 (drag), u_dot(n_max) >= 0. Illinois-style regula falsi.
    let (mut a, mut b) = (n_max * 1e-6, n_max);
    let (mut fa, mut fb) = (udot(a)?, f_hi);
    if fa > 0.0 {
        a = 0.0;
        fa = udot(a).unwrap_or(-1.0);
    }
    let mut n = b;
    for _ in 0..200 {
        // The secant point; non-finite when fa == fb, then bisect.
        let secant = b - fb * (b - a) / (fb - fa);
        n = if secant.is_finite() {
            secant
        } else {
            0.5 * (a + b)
        };
        if !(n > a.min(b) && n < a.max(b)) {
            n = 0.5 * (a + b);
        }
        let fn_ = udot(n)?;
        if fn_ == 0.0 || (b - a).abs() <= 1e-14 * n.abs() {
            break;
        }
        if (fn_ > 0.0) == (fb > 0.0) {
            b = n;
            fb = fn_;
            fa *= 0.5;
        } else {
            a = n;
            fa = fn_;
            fb *= 0.5;
        }
    }

    // Newton on (n, w, theta, delta_s, v, phi, delta_r).
    let mut z = with_n(n);
    let mut r = trim_residual(v, speed, depth, &z)?;
    let mut iterations = 0;
    let scale = [n_max, speed, 1.0, 1.0, speed, 1.0, 1.0];
    while r.abs().max() > 1e-15 && iterations < 50 {
        let mut jac = SMatrix::<f64, 7, 7>::zeros();
        for j in 0..7 {
            let h = 1e-6 * scale[j].max(z[j].abs());
            let mut zp = z;
            let mut zm = z;
            zp[j] += h;
            zm[j] -= h;
            let col = (trim_residual(v, speed, depth, &zp)? - trim_residual(v, speed, depth, &zm)?)
                / (2.0 * h);
            jac.set_column(j, &col);
        }
        let Some(step) = jac.lu().solve(&r) else {
            break;
        };
        let z_new = z - step;
        let r_new = trim_residual(v, speed, depth, &z_new)?;
        iterations += 1;
        if r_new.abs().max() >= r.abs().max() {
            break; // at round-off: no further progress
        }
        z = z_new;
        r = r_new;
    }
    let (x, u) = trim_state(v, speed, depth, &z);
    let f = v.xdot(&x, &u, &Current::NONE)?;
    let fs = f.as_slice();
    let residual = fs[..6]
        .iter()
        .chain([&fs[8]])
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if residual > 1e-8 {
        return Err(TrimError::NoConvergence {
            vehicle: V::NAME,
            speed,
            residual,
            iterations,
        });
    }
    Ok(Trim {
        speed,
        depth,
        n_rpm: z[0],
        w: z[1],
        theta: z[2],
        delta_s: z[3],
        v: z[4],
        phi: z[5],
        delta_r: z[6],
        x,
        u,
        residual,
        iterations,
    })
}

/// The Jacobians of the rigid-body part of `x_dot` at a trim.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// Vehicle name.
    pub vehicle: &'static str,
    /// Trim speed (m/s).
    pub speed: f64,
    /// `A = d x_dot / d x`, 12x12, order [`RIGID_BODY_STATES`].
    pub a: SMatrix<f64, 12, 12>,
    /// `B = d x_dot / d delta`, 12 x (number of fins), columns `fin_names`.
    pub b: DMatrix<f64>,
    /// `d x_dot / d n` (per rpm).
    pub bn: SVector<f64, 12>,
    /// Names of the columns of `B`.
    pub fin_names: &'static [&'static str],
}

/// Relative central-difference step: `h_j = REL_STEP max(1, |x_j|)`, as the reference.
pub const REL_STEP: f64 = 1e-6;

/// Central-difference Jacobians at the trim, with steps `h_j = 1e-6 max(1, |x_j|)`.
///
/// # Method
/// `df/dx_j = (f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j)`, the current zero; the fin columns
/// perturb the actual fin deflection with the command moved along, so the actuator lag
/// plays no part (as `reference/npsauv_linear.txt`).
pub fn linearize<V: Trimmable>(v: &V, trim: &TrimOf<V>) -> Result<Linearization, ModelError> {
    let f = |x: &V::State, u: &V::Command| -> Result<SVector<f64, 12>, ModelError> {
        let xd = v.xdot(x, u, &Current::NONE)?;
        Ok(SVector::<f64, 12>::from_column_slice(&xd.as_slice()[..12]))
    };
    let (x0, u0) = (trim.x, trim.u);
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    for j in 0..12 {
        let xj = x0.as_slice()[j];
        let h = REL_STEP * xj.abs().max(1.0);
        let (mut xp, mut xm) = (x0, x0);
        xp.as_mut_slice()[j] = xj + h;
        xm.as_mut_slice()[j] = xj - h;
        a.set_column(j, &((f(&xp, &u0)? - f(&xm, &u0)?) / (2.0 * h)));
    }
    let mut b = DMatrix::zeros(12, V::FIN_NAMES.len());
    for k in 0..V::FIN_NAMES.len() {
        let d0 = v.fin(&x0, &u0, k);
        let h = REL_STEP * d0.abs().max(1.0);
        let (mut xp, mut up, mut xm, mut um) = (x0, u0, x0, u0);
        v.set_fin(&mut xp, &mut up, k, d0 + h);
        v.set_fin(&mut xm, &mut um, k, d0 - h);
        let col = (f(&xp, &up)? - f(&xm, &um)?) / (2.0 * h);
        b.set_column(k, &DVector::from_column_slice(col.as_slice()));
    }
    let n0 = v.propeller(&x0, &u0);
    let h = REL_STEP * n0.abs().max(1.0);
    let (mut xp, mut up, mut xm, mut um) = (x0, u0, x0, u0);
    v.set_propeller(&mut xp, &mut up, n0 + h);
    v.set_propeller(&mut xm, &mut um, n0 - h);
    let bn = (f(&xp, &up)? - f(&xm, &um)?) / (2.0 * h);
    Ok(Linearization {
        vehicle: V::NAME,
        speed: trim.speed,
        a,
        b,
        bn,
        fin_names: V::FIN_NAMES,
    })
}

/// A single-input linear model `x_dot = A x + b delta`, `y = c^T x`, in deviation variables.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// State names, in order.
    pub states: Vec<&'static str>,
    /// Input name.
    pub input: &'static str,
    /// Output name (one of the states).
    pub output: &'static str,
    /// System matrix.
    pub a: DMatrix<f64>,
    /// Input vector.
    pub b: DVector<f64>,
    /// Output vector (selects `output`).
    pub c: DVector<f64>,
}

impl LinearModel {
    /// `A x + b delta`.
    pub fn xdot(&self, x: &DVector<f64>, delta: f64) -> DVector<f64> {
        &self.a * x + &self.b * delta
    }

    /// Eigenvalues of A as `(re, im)` pairs, sorted by real part then imaginary part.
    pub fn eigenvalues(&self) -> Vec<(f64, f64)> {
        let mut e: Vec<(f64, f64)> = self
            .a
            .complex_eigenvalues()
            .iter()
            .map(|c| (c.re, c.im))
            .collect();
        e.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
        e
    }

    /// Singular values of the controllability matrix `[b, A b, ..., A^(n-1) b]`, largest
    /// first; the model is controllable when the smallest is well above round-off.
    pub fn controllability_singular_values(&self) -> Vec<f64> {
        let n = self.a.nrows();
        let mut c = DMatrix::zeros(n, n);
        let mut col = self.b.clone();
        for k in 0..n {
            c.set_column(k, &col);
            col = &self.a * col;
        }
        let mut s: Vec<f64> = c.singular_values().iter().copied().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        s
    }

    /// `true` when the controllability matrix has full rank (smallest singular value above
    /// `1e-10` times the largest).
    pub fn is_controllable(&self) -> bool {
        let s = self.controllability_singular_values();
        s.last().is_some_and(|&min| min > 1e-10 * s[0])
    }
}

impl Linearization {
    /// The sub-block model on `states` (indices into [`RIGID_BODY_STATES`]) driven by fin
    /// `fin`, with output `states[output]`. No residualisation: the other states are frozen.
    pub fn sub_model(&self, states: &[usize], fin: usize, output: usize) -> LinearModel {
        let n = states.len();
        let a = DMatrix::from_fn(n, n, |i, j| self.a[(states[i], states[j])]);
        let b = DVector::from_fn(n, |i, _| self.b[(states[i], fin)]);
        let c = DVector::from_fn(n, |i, _| if i == output { 1.0 } else { 0.0 });
        LinearModel {
            states: states.iter().map(|&i| RIGID_BODY_STATES[i]).collect(),
            input: self.fin_names[fin],
            output: RIGID_BODY_STATES[states[output]],
            a,
            b,
            c,
        }
    }

    /// Steering model: states `[v r psi]`, rudder, output psi (the seed paper's eq. 14 form).
    pub fn steering(&self) -> LinearModel {
        self.sub_model(&[1, 5, 11], 0, 2)
    }

    /// Diving model: states `[q theta z]`, stern plane, output z (the seed paper's eq. 19 form).
    pub fn diving(&self) -> LinearModel {
        self.sub_model(&[4, 10, 8], 1, 2)
    }

    /// Diving model with heave: states `[w q theta z]`, stern plane, output z (seed eq. 18).
    pub fn diving_with_heave(&self) -> LinearModel {
        self.sub_model(&[2, 4, 10, 8], 1, 3)
    }
}
