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

/// The most components a door takes (a plot row of two lines, a point in space).
pub(crate) const MAX_WIDTH: usize = 3;

/// A row: its time and up to [`MAX_WIDTH`] values.
#[derive(Debug, Clone, Copy)]
struct Point {
    t: f64,
    v: [f64; MAX_WIDTH],
}

impl Point {
    const NONE: Self = Self {
        t: 0.0,
        v: [0.0; MAX_WIDTH],
    };

    /// Overwrite in place (building a point and moving it cost a store-forwarding stall
    /// per row).
    fn set(&mut self, t: f64, v: &[f64]) {
        self.t = t;
        self.v[..v.len()].copy_from_slice(v);
    }
}

/// Which of the door's rows exist.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rows {
    /// None yet.
    Empty,
    /// The anchor only.
    Anchor,
    /// The anchor and a held row.
    Holding,
}

/// The door of one series of `width` (at most [`MAX_WIDTH`]) components.
#[derive(Debug, Clone)]
pub(crate) struct Door {
    width: usize,
    /// The tolerance: a fraction of each component's range (`relative`) or a length.
    tolerance: Tolerance,
    /// Per component: the smallest and largest finite value seen.
    range: [(f64, f64); MAX_WIDTH],
    rows: Rows,
    /// The last kept row.
    anchor: Point,
    /// The latest row, not yet kept.
    held: Point,
    /// Per component: the slopes from the anchor that pass within the tolerance of every
    /// row between the anchor and `held`.
    slopes: [Bounds; MAX_WIDTH],
}

/// The slopes `lo <= s <= hi` left open, each kept as a fraction `(rise, run)` with
/// `run > 0` so that comparing them needs no division (`run == 0`: unbounded).
#[derive(Debug, Clone, Copy)]
struct Bounds {
    lo: (f64, f64),
    hi: (f64, f64),
}

const OPEN: Bounds = Bounds {
    lo: (0.0, 0.0),
    hi: (0.0, 0.0),
};

impl Bounds {
    /// These bounds, narrowed to at least `lo` and at most `hi`.
    fn narrowed(self, lo: (f64, f64), hi: (f64, f64)) -> Self {
        // a/b > c/d with b, d > 0: a d > c b.
        let above = |x: (f64, f64), y: (f64, f64)| y.1 == 0.0 || x.0 * y.1 > y.0 * x.1;
        Self {
            lo: if above(lo, self.lo) { lo } else { self.lo },
            hi: if self.hi.1 == 0.0 || hi.0 * self.hi.1 < self.hi.0 * hi.1 {
                hi
            } else {
                self.hi
            },
        }
    }

    /// Whether the slope `s` lies within the bounds.
    fn contains(&self, s: (f64, f64)) -> bool {
        (self.lo.1 == 0.0 || self.lo.0 * s.1 <= s.0 * self.lo.1)
            && (self.hi.1 == 0.0 || s.0 * self.hi.1 <= self.hi.0 * s.1)
    }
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
        assert!(
            width <= MAX_WIDTH,
            "a door takes at most {MAX_WIDTH} components"
        );
        Self {
            width,
            tolerance,
            range: [(f64::INFINITY, f64::NEG_INFINITY); MAX_WIDTH],
            rows: Rows::Empty,
            anchor: Point::NONE,
            held: Point::NONE,
            slopes: [OPEN; MAX_WIDTH],
        }
    }

    /// Offer the row `v` (`width` values) at `t` (times increasing); `keep` is called with
    /// each row to keep.
    pub fn offer(&mut self, t: f64, v: &[f64], keep: &mut impl FnMut(f64, &[f64])) {
        let v = &v[..self.width];
        for (r, &x) in self.range.iter_mut().zip(v) {
            if x.is_finite() {
                *r = (r.0.min(x), r.1.max(x));
            }
        }
        match self.rows {
            Rows::Empty => {
                keep(t, v);
                self.anchor.set(t, v);
                self.rows = Rows::Anchor;
            }
            Rows::Anchor => {
                self.held.set(t, v);
                self.rows = Rows::Holding;
            }
            Rows::Holding => {
                if !self.pass(t, v) {
                    self.keep_held(keep);
                }
                self.held.set(t, v);
                self.rows = Rows::Holding;
            }
        }
    }

    /// Whether the line from the anchor to the row `v` at `t` passes within the tolerance
    /// of the held row and of every row before it; the slopes left open are narrowed in
    /// place (when it does not pass, [`Door::keep_held`] opens them again, so a partial
    /// narrowing is harmless; returning a narrowed copy cost a store-forwarding stall).
    fn pass(&mut self, t: f64, v: &[f64]) -> bool {
        let Self {
            anchor: a,
            held: p,
            slopes,
            range,
            tolerance,
            ..
        } = self;
        let (dp, dn) = (p.t - a.t, t - a.t);
        for (c, &v) in v.iter().enumerate() {
            let (a, p) = (a.v[c], p.v[c]);
            if a.is_nan() || p.is_nan() || v.is_nan() {
                // A component without a value (no estimate) passes only if it never has one.
                if !(a.is_nan() && p.is_nan() && v.is_nan()) {
                    return false;
                }
                continue;
            }
            let tol = match *tolerance {
                Tolerance::Relative(f) => f * (range[c].1 - range[c].0),
                Tolerance::Absolute(tol) => tol,
            };
            let b = slopes[c].narrowed((p - tol - a, dp), (p + tol - a, dp));
            if !b.contains((v - a, dn)) {
                return false;
            }
            slopes[c] = b;
        }
        true
    }

    /// Keep the held row: it becomes the anchor, with every slope open again.
    fn keep_held(&mut self, keep: &mut impl FnMut(f64, &[f64])) {
        keep(self.held.t, &self.held.v[..self.width]);
        self.anchor = self.held;
        self.slopes = [OPEN; MAX_WIDTH];
        self.rows = Rows::Anchor;
    }

    /// Keep the held row (the end of the series or of a batch that must be complete).
    pub fn finish(&mut self, keep: &mut impl FnMut(f64, &[f64])) {
        if self.rows == Rows::Holding {
            self.keep_held(keep);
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
