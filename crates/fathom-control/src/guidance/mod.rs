//! Path following by line-of-sight guidance, as MSS implements it (`GNC/`; Fossen 2021,
//! Ch. 12): straight segments between waypoints, each law holding its active waypoint and
//! its integral or adaptive state, a LOS observer that smooths the command, and a
//! third-order reference model.
//!
//! Each law is a value ([`LosChi`], [`IlosPsi`], [`AlosPsi`], [`Alos3d`]) made once on its
//! waypoints and stepped once per sample; MSS keeps the same state in `persistent`
//! variables (one vehicle per law, reset by `clear`). The ports follow MSS's newest
//! revisions (`tests/reference/README.md`): the second-order LOS observer, ALOS3D's
//! projection as fixed, the reference model whose acceleration stops at the speed limit.
//! Stored and returned angles are not wrapped, as in MSS; only differences pass through
//! [`crate::angle::ssa`]. docs/GUIDANCE.md lists the ports and their agreement with MSS.
//!
//! ```
//! use fathom_control::guidance::{LosChi, LosObserver};
//! let mut law = LosChi::new(vec![[0.0, 0.0], [70.0, 0.0], [70.0, 60.0]], 10.0, 5.0)?;
//! let observer = LosObserver { k_f: 0.3, h: 0.05 };
//! let (mut chi_d, mut omega_chi_d) = (0.4, 0.0);
//! let cmd = law.step(-5.0, 8.0);
//! (chi_d, omega_chi_d) = observer.step(chi_d, omega_chi_d, cmd.angle);
//! // MSS's first row of guidance_loschi_latest.csv: the command, and the observer's step.
//! assert!((cmd.angle - -0.67474094222355274).abs() < 1e-15);
//! assert!((chi_d - 0.4).abs() < 1e-15 && (omega_chi_d - -0.038617244099265167).abs() < 1e-15);
//! # Ok::<(), fathom_control::guidance::GuidanceError>(())
//! ```

mod alos3d;
mod los;
mod observer;
mod ref_model;

pub use alos3d::{Alos3d, Alos3dGains, Alos3dOutput};
pub use los::{AlosOutput, AlosPsi, IlosPsi, LosChi, LosOutput};
pub use observer::LosObserver;
pub use ref_model::RefModel;

/// Why a law cannot follow a path (MSS's checks on its first call).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GuidanceError {
    /// Fewer than two waypoints: no segment to follow.
    #[error("a path needs at least 2 waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// A waypoint coordinate that is not a finite number.
    #[error("waypoint {index} is not finite")]
    NotFinite {
        /// 1-based, as MSS counts them.
        index: usize,
    },
    /// `R_switch` not below the shortest segment: a switch could skip a waypoint.
    #[error(
        "the switching radius {r_switch} m must be below the shortest segment ({shortest} m, between waypoints {from} and {to})"
    )]
    SwitchRadius {
        /// `R_switch` (m).
        r_switch: f64,
        /// The shortest segment's length (m).
        shortest: f64,
        /// Its first waypoint (1-based).
        from: usize,
        /// Its second waypoint (1-based).
        to: usize,
    },
    /// A parameter out of range (a negative lookahead or switching radius, a step <= 0).
    #[error("{name} = {value}: {expected}")]
    Parameter {
        /// The parameter, as MSS names it.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// `v` as a parameter that must be finite and >= 0 (> 0 with `strict`).
fn parameter(name: &'static str, value: f64, strict: bool) -> Result<f64, GuidanceError> {
    let ok = value.is_finite() && if strict { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        Err(GuidanceError::Parameter {
            name,
            value,
            expected: if strict {
                "must be a finite number > 0"
            } else {
                "must be a finite number >= 0"
            },
        })
    }
}

/// Waypoints in NED (m): `[x, y]` for the 2-D laws, `[x, y, z]` for ALOS3D, and the active
/// one, as MSS's `k, xk, yk[, zk]`.
#[derive(Debug, Clone, PartialEq)]
struct Path<const D: usize> {
    points: Vec<[f64; D]>,
    /// The active waypoint's index (0-based; MSS's `k - 1`).
    k: usize,
    /// The active waypoint as the law holds it (`xk, yk[, zk]`).
    active: [f64; D],
}

impl<const D: usize> Path<D> {
    /// The path, checked as MSS checks it on the first call: `R_switch` below the
    /// shortest segment (its length over all `D` coordinates).
    fn new(points: Vec<[f64; D]>, r_switch: f64) -> Result<Self, GuidanceError> {
        if points.len() < 2 {
            return Err(GuidanceError::TooFewWaypoints(points.len()));
        }
        if let Some(i) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
            return Err(GuidanceError::NotFinite { index: i + 1 });
        }
        let (shortest, from) = points
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let d2: f64 = (0..D).map(|j| (w[1][j] - w[0][j]).powi(2)).sum();
                (d2.sqrt(), i)
            })
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
        if r_switch.is_nan() || r_switch > shortest {
            return Err(GuidanceError::SwitchRadius {
                r_switch,
                shortest,
                from: from + 1,
                to: from + 2,
            });
        }
        parameter("R_switch", r_switch, false)?;
        let active = points[0];
        Ok(Self {
            points,
            k: 0,
            active,
        })
    }

    /// The next waypoint: the following one, or past the last a point 1e10 m on along
    /// the last segment's bearing (at the last depth), as MSS continues.
    fn next(&self) -> [f64; D] {
        let n = self.points.len();
        if self.k + 1 < n {
            return self.points[self.k + 1];
        }
        let (last, before) = (self.points[n - 1], self.points[n - 2]);
        let bearing = (last[1] - before[1]).atan2(last[0] - before[0]);
        let far = 1e10;
        let mut p = last;
        p[0] = last[0] + far * bearing.cos();
        p[1] = last[1] + far * bearing.sin();
        p
    }

    /// Make `next` the active waypoint when there is one more (MSS: `k < n`).
    fn switch(&mut self, next: [f64; D]) {
        if self.k + 1 < self.points.len() {
            self.k += 1;
            self.active = next;
        }
    }
}

/// The 2-D segment from the active waypoint: its azimuth `pi_h`, the along- and
/// cross-track errors of `(x, y)` and its length (MSS `LOSchi.m` et al.).
struct Segment {
    pi_h: f64,
    x_e: f64,
    y_e: f64,
    d: f64,
}

impl Path<2> {
    /// The active segment's errors at `(x, y)`, then the switch to the next waypoint when
    /// the along-track distance left is below `r_switch`: the errors are the old segment's,
    /// as MSS answers a call that switches.
    fn advance(&mut self, x: f64, y: f64, r_switch: f64) -> Segment {
        let next = self.next();
        let s = segment(self, next, x, y);
        if s.d - s.x_e < r_switch {
            self.switch(next);
        }
        s
    }
}

fn segment(path: &Path<2>, next: [f64; 2], x: f64, y: f64) -> Segment {
    let [xk, yk] = path.active;
    let [xn, yn] = next;
    let pi_h = (yn - yk).atan2(xn - xk);
    let (s, c) = (pi_h.sin(), pi_h.cos());
    Segment {
        pi_h,
        x_e: (x - xk) * c + (y - yk) * s,
        y_e: -(x - xk) * s + (y - yk) * c,
        d: ((xn - xk).powi(2) + (yn - yk).powi(2)).sqrt(),
    }
}
