//! Streaming line simplification of a time series: the swinging door (Bristol 1990, the
//! compression process historians use), so a recording keeps what a plot shows and drops
//! what does not move.
//!
//! A row is dropped when the straight line from the last kept row to the next one passes
//! within a tolerance of it, in every component; the viewer draws exactly those straight
//! lines, so what it shows differs from the full series by at most the tolerance. Corners
//! (a step, a fin reaching its limit) are kept, and a constant run costs its two ends.
//! The tolerance of a plot series is [`Door::RELATIVE`] of the range each component has
//! spanned so far, so a series that has not moved yet is kept exactly; a path in space
//! (the trajectory) takes an absolute one.

/// The door of one series of `width` components.
#[derive(Debug, Clone)]
pub(crate) struct Door {
    /// The tolerance: a fraction of each component's range (`relative`) or a length.
    tolerance: Tolerance,
    /// Per component: the smallest and largest finite value seen.
    range: Vec<(f64, f64)>,
    /// The last kept row.
    anchor: Option<(f64, Vec<f64>)>,
    /// The latest row, not yet kept.
    held: Option<(f64, Vec<f64>)>,
    /// Per component: the slopes from the anchor that pass within the tolerance of every
    /// row between the anchor and `held`.
    slopes: Vec<(f64, f64)>,
    /// Scratch for the slopes a new row would leave.
    next: Vec<(f64, f64)>,
}

impl Door {
    /// The tolerance as a fraction of each component's range so far (1e-4: a tenth of a
    /// pixel on a plot 1000 pixels high).
    pub const RELATIVE: f64 = 1e-4;

    /// A door with [`Door::RELATIVE`] of each component's range as the tolerance.
    pub fn new(width: usize) -> Self {
        Self::with(width, Tolerance::Relative(Self::RELATIVE))
    }

    /// A door with the tolerance `tol` in the components' unit.
    pub fn absolute(width: usize, tol: f64) -> Self {
        Self::with(width, Tolerance::Absolute(tol))
    }

    fn with(width: usize, tolerance: Tolerance) -> Self {
        Self {
            tolerance,
            range: vec![(f64::INFINITY, f64::NEG_INFINITY); width],
            anchor: None,
            held: None,
            slopes: vec![(f64::NEG_INFINITY, f64::INFINITY); width],
            next: vec![(0.0, 0.0); width],
        }
    }

    /// Offer the row `v` at `t` (times increasing); `keep` is called with each row to keep.
    pub fn offer(&mut self, t: f64, v: &[f64], keep: &mut impl FnMut(f64, &[f64])) {
        for (r, &x) in self.range.iter_mut().zip(v) {
            if x.is_finite() {
                *r = (r.0.min(x), r.1.max(x));
            }
        }
        let Some((ta, a)) = &self.anchor else {
            keep(t, v);
            self.anchor = Some((t, v.to_vec()));
            return;
        };
        let Some((tp, p)) = &self.held else {
            self.held = Some((t, v.to_vec()));
            return;
        };
        let door = Slopes {
            tolerance: self.tolerance,
            range: &self.range,
            slopes: &self.slopes,
            next: &mut self.next,
        };
        if door.pass((*ta, a), (*tp, p), (t, v)) {
            std::mem::swap(&mut self.slopes, &mut self.next);
            let held = self.held.as_mut().expect("held is set");
            held.0 = t;
            held.1.copy_from_slice(v);
        } else {
            let (tp, p) = self.held.take().expect("held is set");
            keep(tp, &p);
            self.anchor = Some((tp, p));
            self.slopes.fill((f64::NEG_INFINITY, f64::INFINITY));
            self.held = Some((t, v.to_vec()));
        }
    }

    /// Keep the held row (the end of the series or of a batch that must be complete).
    pub fn finish(&mut self, keep: &mut impl FnMut(f64, &[f64])) {
        if let Some((tp, p)) = self.held.take() {
            keep(tp, &p);
            self.anchor = Some((tp, p));
            self.slopes.fill((f64::NEG_INFINITY, f64::INFINITY));
        }
    }
}

/// How far a dropped row may lie from the line drawn.
#[derive(Debug, Clone, Copy)]
enum Tolerance {
    /// This fraction of the range a component has spanned so far.
    Relative(f64),
    /// This much, in the components' unit.
    Absolute(f64),
}

/// The door's state a new row is tested against.
struct Slopes<'a> {
    tolerance: Tolerance,
    range: &'a [(f64, f64)],
    slopes: &'a [(f64, f64)],
    next: &'a mut [(f64, f64)],
}

impl Slopes<'_> {
    /// Whether the line from the anchor `(ta, a)` to `(t, v)` passes within the tolerance
    /// of the held row `(tp, p)` and of every row before it; the slopes that leave are put
    /// in `next`.
    fn pass(self, (ta, a): (f64, &[f64]), (tp, p): (f64, &[f64]), (t, v): (f64, &[f64])) -> bool {
        // One division per row and time, not per component and bound.
        let (to_p, to_v) = (1.0 / (tp - ta), 1.0 / (t - ta));
        for c in 0..a.len() {
            let (a, p, v) = (a[c], p[c], v[c]);
            if a.is_nan() || p.is_nan() || v.is_nan() {
                // A component without a value (no estimate) passes only if it never has one.
                if !(a.is_nan() && p.is_nan() && v.is_nan()) {
                    return false;
                }
                self.next[c] = self.slopes[c];
                continue;
            }
            let tol = match self.tolerance {
                Tolerance::Relative(f) => f * (self.range[c].1 - self.range[c].0),
                Tolerance::Absolute(tol) => tol,
            };
            let (lo, hi) = self.slopes[c];
            let lo = lo.max((p - tol - a) * to_p);
            let hi = hi.min((p + tol - a) * to_p);
            let slope = (v - a) * to_v;
            if !(lo <= slope && slope <= hi) {
                return false;
            }
            self.next[c] = (lo, hi);
        }
        true
    }
}
