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

pub use crate::actuated::{SUBMERGED_TRIM, TrimLayout, TrimUnknown};
use crate::{Actuated, Current, ModelError, Plane, StateVector, Vehicle};

/// Names of the 12 rigid-body states, the rows and columns of `A`.
pub const RIGID_BODY_STATES: [&str; 12] = [
    "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi",
];

/// Why a trim could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrimError {
    /// The speed needs more propeller than the vehicle has.
    #[error(
        "{vehicle} cannot reach {speed} m/s: at the thrust limit of {thrust_max} {unit} it settles at {top_speed:.4} m/s"
    )]
    SpeedUnreachable {
        /// Vehicle name.
        vehicle: &'static str,
        /// Requested speed (m/s).
        speed: f64,
        /// The thrust channel's limit, in `unit`.
        thrust_max: f64,
        /// The thrust channel's unit ([`crate::Actuated::THRUST_UNIT`]).
        unit: &'static str,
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
    /// Newton stalled: no trim at this speed.
    #[error(
        "{vehicle} has no steady straight-ahead trim at {speed} m/s: the damped Newton iteration stalled after {iterations} iterations with {equation}_dot = {residual:e} unbalanced (a fin at its limit, or a vehicle too heavy or too light for its fins at this speed)"
    )]
    NoConvergence {
        /// Vehicle name.
        vehicle: &'static str,
        /// Requested speed (m/s).
        speed: f64,
        /// Largest |x_dot| left.
        residual: f64,
        /// The state whose derivative it is.
        equation: &'static str,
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
    /// Stern-plane angle (rad); 0 for a vehicle without a diving input.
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
    /// Largest |x_dot| over the trim equations (m/s^2, rad/s^2, m/s).
    pub residual: f64,
    /// Newton iterations taken (after the bracketing of the propeller speed).
    pub iterations: usize,
}

/// The trim of a vehicle type.
pub type TrimOf<V> = Trim<<V as Vehicle>::State, <V as Vehicle>::Command>;

/// The state and command of the trim unknowns `z` (in [`Actuated::TRIM`] order).
fn trim_state<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &DVector<f64>,
) -> (V::State, V::Command) {
    let (mut x, mut u) = v.operating_point(speed, depth, z[0]);
    for (k, unknown) in V::TRIM.unknowns.iter().enumerate() {
        match *unknown {
            TrimUnknown::Thrust => v.set_thrust(&mut x, &mut u, z[k]),
            TrimUnknown::State(i) => x.as_mut_slice()[i] = z[k],
            TrimUnknown::Input(f) => v.set_input(&mut x, &mut u, f, z[k]),
        }
    }
    (x, u)
}

/// The unknowns as the operating point at propeller speed `n_rpm` has them: the first
/// guess of the trim.
fn initial_unknowns<V: Actuated>(v: &V, speed: f64, depth: f64, n_rpm: f64) -> DVector<f64> {
    let (x, u) = v.operating_point(speed, depth, n_rpm);
    DVector::from_iterator(
        V::TRIM.unknowns.len(),
        V::TRIM.unknowns.iter().map(|unknown| match *unknown {
            TrimUnknown::Thrust => n_rpm,
            TrimUnknown::State(i) => x.as_slice()[i],
            TrimUnknown::Input(f) => v.input(&x, &u, f),
        }),
    )
}

/// The trim equations at `z`: the components [`TrimLayout::equations`] of `x_dot`.
fn trim_residual<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &DVector<f64>,
) -> Result<DVector<f64>, ModelError> {
    let (x, u) = trim_state(v, speed, depth, z);
    let f = v.xdot(&x, &u, &Current::NONE)?;
    let f = f.as_slice();
    Ok(DVector::from_iterator(
        V::TRIM.equations.len(),
        V::TRIM.equations.iter().map(|&i| f[i]),
    ))
}

/// The propeller speed that balances the surge at the first guess of the other unknowns,
/// by Illinois-style regula falsi on `(0, n_max]`; `SpeedUnreachable` when even `n_max`
/// does not.
fn bracket_propeller<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
) -> Result<DVector<f64>, TrimError> {
    let n_max = v.thrust_max();
    let at = |n: f64| -> Result<(DVector<f64>, f64), ModelError> {
        let mut z = initial_unknowns(v, speed, depth, n);
        z[0] = n;
        let r = trim_residual(v, speed, depth, &z)?[0];
        Ok((z, r))
    };
    let (z_hi, f_hi) = at(n_max)?;
    if f_hi < 0.0 {
        return Err(unreachable_speed(v, speed, depth));
    }
    let mut a = n_max * 1e-6;
    let mut fa = at(a)?.1;
    if fa > 0.0 {
        a = 0.0;
        fa = at(a).map_or(-1.0, |(_, f)| f);
    }
    Ok(illinois(at, (a, fa), (n_max, f_hi), z_hi, 200)?)
}

/// Illinois-style regula falsi for a root of `f` between `a` and `b` (`f(a)`, `f(b)` of
/// opposite signs), `at(n) = (payload, f(n))`: the secant point, or the midpoint where the
/// secant is not finite or leaves the bracket, and the retained end's value halved. Stops at
/// an exact zero or a bracket of 1e-14 relative; returns the payload of the last point
/// evaluated (`first` when none was).
fn illinois<T, E>(
    mut at: impl FnMut(f64) -> Result<(T, f64), E>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    first: T,
    iterations: usize,
) -> Result<T, E> {
    let mut last = first;
    for _ in 0..iterations {
        let secant = b - fb * (b - a) / (fb - fa);
        let n = if secant.is_finite() && secant > a.min(b) && secant < a.max(b) {
            secant
        } else {
            0.5 * (a + b)
        };
        let (payload, f) = at(n)?;
        last = payload;
        if f == 0.0 || (b - a).abs() <= 1e-14 * n.abs() {
            break;
        }
        if (f > 0.0) == (fb > 0.0) {
            (b, fb) = (n, f);
            fa *= 0.5;
        } else {
            (a, fa) = (n, f);
            fb *= 0.5;
        }
    }
    Ok(last)
}

/// The speed the thrust limit reaches (bisection on `u_dot` at `n_max`), for the error.
fn unreachable_speed<V: Actuated>(v: &V, speed: f64, depth: f64) -> TrimError {
    let n_max = v.thrust_max();
    let (mut lo, mut hi) = (1e-3, speed);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let z = initial_unknowns(v, mid, depth, n_max);
        let ahead = trim_residual(v, mid, depth, &z).is_ok_and(|r| r[0] > 0.0);
        if ahead {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    TrimError::SpeedUnreachable {
        vehicle: V::NAME,
        speed,
        thrust_max: n_max,
        unit: V::THRUST_UNIT,
        top_speed: 0.5 * (lo + hi),
    }
}

/// Central-difference Jacobian of the trim equations at `z`.
fn trim_jacobian<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &DVector<f64>,
) -> Result<DMatrix<f64>, ModelError> {
    let n = z.len();
    let mut jac = DMatrix::zeros(V::TRIM.equations.len(), n);
    let scale = |k: usize| match V::TRIM.unknowns[k] {
        TrimUnknown::Thrust => v.thrust_max(),
        TrimUnknown::State(i) if i < 3 => speed,
        _ => 1.0,
    };
    for j in 0..n {
        let h = 1e-6 * scale(j).max(z[j].abs());
        let (mut zp, mut zm) = (z.clone(), z.clone());
        zp[j] += h;
        zm[j] -= h;
        let col = (trim_residual(v, speed, depth, &zp)? - trim_residual(v, speed, depth, &zm)?)
            / (2.0 * h);
        jac.set_column(j, &col);
    }
    Ok(jac)
}

/// Newton on the unknowns and equations from index `first` on (the others held),
/// `damped`: each step halved until the merit `|r|^2` falls (the Newton direction descends
/// it; least squares where the Jacobian is singular); undamped: full steps while the largest
/// residual falls. Stops at round-off. Returns `(z, iterations)`.
fn newton<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    mut z: DVector<f64>,
    first: usize,
    damped: bool,
) -> Result<(DVector<f64>, usize), ModelError> {
    let sub = |r: &DVector<f64>| r.rows(first, r.len() - first).into_owned();
    let mut r = trim_residual(v, speed, depth, &z)?;
    let mut iterations = 0;
    while sub(&r).amax() > 1e-15 && iterations < if damped { 100 } else { 50 } {
        let jac = trim_jacobian(v, speed, depth, &z)?;
        let n = z.len() - first;
        let jac = jac.view((first, first), (n, n)).into_owned();
        let step = match jac.clone().lu().solve(&sub(&r)) {
            Some(s) if s.iter().all(|x| x.is_finite()) => s,
            _ if damped => match jac.svd(true, true).solve(&sub(&r), 1e-12) {
                Ok(s) => s,
                Err(_) => break,
            },
            _ => break,
        };
        iterations += 1;
        let better = |new: &DVector<f64>, old: &DVector<f64>| {
            if damped {
                sub(new).norm_squared() < sub(old).norm_squared()
            } else {
                sub(new).amax() < sub(old).amax()
            }
        };
        let mut lambda = 1.0;
        let mut accepted = None;
        while lambda > 1e-10 {
            let mut z_new = z.clone();
            z_new.rows_mut(first, n).axpy(-lambda, &step, 1.0);
            // A step the model refuses (outside its validity) is shortened like any other.
            if let Ok(r_new) = trim_residual(v, speed, depth, &z_new)
                && better(&r_new, &r)
            {
                accepted = Some((z_new, r_new));
                break;
            }
            if !damped {
                break;
            }
            lambda *= 0.5;
        }
        let Some((z_new, r_new)) = accepted else {
            break; // at round-off, or stalled: the caller judges the residual
        };
        z = z_new;
        r = r_new;
    }
    Ok((z, iterations))
}

/// The robust route: for a propeller speed `n`, the other unknowns by damped Newton at that
/// `n` (a problem the propeller's saturation cannot flatten); `n` itself by regula falsi on
/// the surge balance between `n0` (the level-flight speed) and the limit; then the whole
/// system polished by damped Newton. Returns `(z, iterations)`.
fn nested_trim<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    z0: DVector<f64>,
) -> Result<(DVector<f64>, usize), TrimError> {
    let n_max = v.thrust_max();
    let mut warm = z0.clone();
    let total = std::cell::Cell::new(0);
    let mut at = |n: f64| -> Result<(DVector<f64>, f64), ModelError> {
        warm[0] = n;
        let (z, it) = newton(v, speed, depth, warm.clone(), 1, true)?;
        total.set(total.get() + it);
        warm = z.clone();
        Ok((z.clone(), trim_residual(v, speed, depth, &z)?[0]))
    };
    let (z_hi, f_hi) = at(n_max)?;
    let rest_balanced = |z: &DVector<f64>| -> Result<bool, ModelError> {
        let r = trim_residual(v, speed, depth, z)?;
        Ok(r.rows(1, r.len() - 1).amax() <= 1e-8)
    };
    if !rest_balanced(&z_hi)? {
        // Not even the attitude balances at full power: no trim (the caller names the
        // equation left over).
        return Ok((z_hi, total.get()));
    }
    if f_hi < 0.0 {
        return Err(unreachable_speed(v, speed, depth));
    }
    let (mut a, mut b) = (z0[0].min(n_max), n_max);
    let (mut za, mut fa) = at(a)?;
    let (mut zb, mut fb) = (z_hi, f_hi);
    if fa > 0.0 {
        // Lighter than level flight needs: bracket below.
        (b, zb, fb) = (a, za.clone(), fa);
        a = 1e-6 * n_max;
        (za, fa) = at(a)?;
    }
    let z = if fa.abs() < fb.abs() { za } else { zb };
    let z = illinois(at, (a, fa), (b, fb), z, 100)?;
    let (z, it) = newton(v, speed, depth, z, 0, true)?;
    Ok((z, total.get() + it))
}

/// The trim equation with the largest |x_dot| at `z`: (state index, |x_dot|).
fn worst_equation<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    z: &DVector<f64>,
) -> Result<(usize, f64), ModelError> {
    let (x, u) = trim_state(v, speed, depth, z);
    let f = v.xdot(&x, &u, &Current::NONE)?;
    let fs = f.as_slice();
    Ok(V::TRIM
        .equations
        .iter()
        .map(|&i| (i, fs[i].abs()))
        .fold((0, 0.0f64), |m, e| if e.1 > m.1 { e } else { m }))
}

/// Trim a vehicle for steady straight-ahead motion at `speed` (m/s) and `depth` (m).
///
/// # Method
/// First the propeller speed that gives `u_dot = 0` with the rest of the operating point
/// as a first guess, by regula falsi on `(0, n_max]` (a speed the limit cannot reach is
/// [`TrimError::SpeedUnreachable`]); then a damped Newton iteration on the unknowns of the
/// vehicle's [`Actuated::TRIM`] (central-difference Jacobians; each step halved until the
/// largest residual falls). A submerged vehicle solves [`SUBMERGED_TRIM`]: `(n, w, theta,
/// delta_s, v, phi, delta_r)` with `p = q = r = 0` and `psi = 0`; for the NPS AUV II
/// (neutral, symmetric, no propeller torque) all but n stay at zero to round-off, the REMUS
/// 100 rolls slightly against its propeller torque, and a vehicle heavier than its
/// buoyancy flies nose up with the stern plane holding it. When the iteration stalls with
/// a residual above 1e-8 there is no trim: [`TrimError::NoConvergence`] names the
/// equation left unbalanced.
pub fn trim<V: Actuated>(v: &V, speed: f64, depth: f64) -> Result<TrimOf<V>, TrimError> {
    if speed.is_nan() || speed <= 0.0 {
        return Err(TrimError::NonPositiveSpeed {
            vehicle: V::NAME,
            speed,
        });
    }
    let level = bracket_propeller(v, speed, depth)?;
    // First the plain Newton iteration from level flight (what every trim before the robust
    // route gave, to the bit); when it stalls, the nested route.
    let (mut z, mut iterations) = newton(v, speed, depth, level.clone(), 0, false)?;
    if worst_equation(v, speed, depth, &z)?.1 > 1e-8 {
        (z, iterations) = nested_trim(v, speed, depth, level)?;
    }
    let (worst, residual) = worst_equation(v, speed, depth, &z)?;
    let (x, u) = trim_state(v, speed, depth, &z);
    if residual > 1e-8 {
        return Err(TrimError::NoConvergence {
            vehicle: V::NAME,
            speed,
            residual,
            equation: V::STATE_NAMES[worst],
            iterations,
        });
    }
    let xs = x.as_slice();
    Ok(Trim {
        speed,
        depth,
        n_rpm: v.thrust(&x, &u),
        w: xs[2],
        theta: xs[10],
        delta_s: V::DIVING.map_or(0.0, |f| v.input(&x, &u, f)),
        v: xs[1],
        phi: xs[9],
        delta_r: v.input(&x, &u, V::RUDDER),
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
    /// `B = d x_dot / d delta`, 12 x (number of fins), columns `input_names`.
    pub b: DMatrix<f64>,
    /// `d x_dot / d n` (per rpm).
    pub bn: SVector<f64, 12>,
    /// Names of the columns of `B`.
    pub input_names: &'static [&'static str],
    /// The column of `B` that steers.
    pub rudder: usize,
    /// The column of `B` that dives; none for a surface vessel.
    pub stern_plane: Option<usize>,
}

/// Relative central-difference step: `h_j = REL_STEP max(1, |x_j|)`, as the reference.
pub const REL_STEP: f64 = 1e-6;

/// Central-difference Jacobians at the trim, with steps `h_j = 1e-6 max(1, |x_j|)`.
///
/// # Method
/// `df/dx_j = (f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j)`, the current zero; the fin columns
/// perturb the actual fin deflection with the command moved along, so the actuator lag
/// plays no part (as `reference/npsauv_linear.txt`).
pub fn linearize<V: Actuated>(v: &V, trim: &TrimOf<V>) -> Result<Linearization, ModelError> {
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
    let mut b = DMatrix::zeros(12, V::INPUT_NAMES.len());
    for k in 0..V::INPUT_NAMES.len() {
        let d0 = v.input(&x0, &u0, k);
        let h = REL_STEP * d0.abs().max(1.0);
        let (mut xp, mut up, mut xm, mut um) = (x0, u0, x0, u0);
        v.set_input(&mut xp, &mut up, k, d0 + h);
        v.set_input(&mut xm, &mut um, k, d0 - h);
        let col = (f(&xp, &up)? - f(&xm, &um)?) / (2.0 * h);
        b.set_column(k, &DVector::from_column_slice(col.as_slice()));
    }
    let n0 = v.thrust(&x0, &u0);
    let h = REL_STEP * n0.abs().max(1.0);
    let (mut xp, mut up, mut xm, mut um) = (x0, u0, x0, u0);
    v.set_thrust(&mut xp, &mut up, n0 + h);
    v.set_thrust(&mut xm, &mut um, n0 - h);
    let bn = (f(&xp, &up)? - f(&xm, &um)?) / (2.0 * h);
    Ok(Linearization {
        vehicle: V::NAME,
        speed: trim.speed,
        a,
        b,
        bn,
        input_names: V::INPUT_NAMES,
        rudder: V::RUDDER,
        stern_plane: V::DIVING,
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
            input: self.input_names[fin],
            output: RIGID_BODY_STATES[states[output]],
            a,
            b,
            c,
        }
    }

    /// Steering model: states `[v r psi]`, rudder, output psi (the seed paper's eq. 14 form).
    pub fn steering(&self) -> LinearModel {
        self.sub_model(&[1, 5, 11], self.rudder, 2)
    }

    /// Diving model: states `[q theta z]`, stern plane, output z (the seed paper's eq. 19
    /// form); none for a vehicle without a diving input.
    pub fn diving(&self) -> Option<LinearModel> {
        Some(self.sub_model(&[4, 10, 8], self.stern_plane?, 2))
    }

    /// Diving model with heave: states `[w q theta z]`, stern plane, output z (seed eq. 18).
    pub fn diving_with_heave(&self) -> Option<LinearModel> {
        Some(self.sub_model(&[2, 4, 10, 8], self.stern_plane?, 3))
    }

    /// The model of `plane`, if the vehicle has an input for it.
    pub fn plane(&self, plane: Plane) -> Option<LinearModel> {
        match plane {
            Plane::Steering => Some(self.steering()),
            Plane::Diving => self.diving(),
        }
    }
}
