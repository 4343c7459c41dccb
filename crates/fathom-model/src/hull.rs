//! The outline of a vehicle's hull: a Myring body of revolution. The sim crate turns it
//! into the parry shape used for contacts and drawing.

/// A Myring body of revolution along the body x axis, nose forward, centred on the body
/// origin: nose length `a`, parallel middle body `b`, tail `c`, diameter `d`.
///
/// # Source
/// Myring (1976), "A theoretical study of body drag in subcritical axisymmetric flow",
/// Aeronautical Quarterly 27(3), as used for REMUS by Prestero (2001), MIT MSc thesis,
/// Eq. 2.1-2.2: nose `r = d/2 (1 - ((x - a)/a)^2)^(1/n)`, tail
/// `r = d/2 - (3d/(2c^2) - tan(theta)/c) xi^2 + (d/c^3 - tan(theta)/c^2) xi^3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullProfile {
    /// Nose length a (m).
    pub a: f64,
    /// Middle body length b (m).
    pub b: f64,
    /// Tail length c (m).
    pub c: f64,
    /// Diameter d (m).
    pub d: f64,
    /// Nose exponent n (2: elliptic).
    pub n: f64,
    /// Tail semi-angle at the end theta (rad).
    pub tail_angle: f64,
}

impl HullProfile {
    /// The REMUS 100 proportions of Prestero (2001) Table 2.1 (a = 0.191, b = 0.654,
    /// c = 0.541 m of a 1.386 m Myring body, n = 2, theta = 0.436 rad), scaled to a hull of
    /// `length` and `diameter`.
    pub fn myring_remus(length: f64, diameter: f64) -> Self {
        let total = 0.191 + 0.654 + 0.541;
        Self {
            a: length * 0.191 / total,
            b: length * 0.654 / total,
            c: length * 0.541 / total,
            d: diameter,
            n: 2.0,
            tail_angle: 0.436,
        }
    }

    /// NPS AUV II: a long parallel body with a short round nose (10 % of the length) and a
    /// 25 % tail tapering at 20 deg; Healey and Lienard (1993) give the outline, not a
    /// profile, so these proportions are ours.
    pub fn nps_auv2(length: f64, diameter: f64) -> Self {
        Self {
            a: 0.10 * length,
            b: 0.65 * length,
            c: 0.25 * length,
            d: diameter,
            n: 2.0,
            tail_angle: 20f64.to_radians(),
        }
    }

    /// The sizes a hull may have (m): from a 1 mm model to a 1 km vessel; outside them the
    /// convex hull and the contact queries are not reliable.
    pub const SIZES_M: std::ops::RangeInclusive<f64> = 1e-3..=1e3;

    /// `Err` (what is wrong) when the length or the diameter is outside [`Self::SIZES_M`].
    pub fn check(&self) -> Result<(), String> {
        for (what, v) in [("length", self.length()), ("diameter", self.d)] {
            if !Self::SIZES_M.contains(&v) {
                return Err(format!(
                    "the hull {what} is {v:e} m; a hull must be 1 mm to 1 km (check the length and width parameters)"
                ));
            }
        }
        Ok(())
    }

    /// Hull length a + b + c (m).
    pub fn length(&self) -> f64 {
        self.a + self.b + self.c
    }

    /// Radius (m) at body x (m, origin at mid-length, x forward); 0 outside the hull.
    pub fn radius(&self, x: f64) -> f64 {
        let l = self.length();
        // s: distance from the nose tip backwards.
        let s = l / 2.0 - x;
        let r0 = self.d / 2.0;
        if !(0.0..=l).contains(&s) {
            0.0
        } else if s < self.a {
            let u = (s - self.a) / self.a;
            r0 * (1.0 - u * u).max(0.0).powf(1.0 / self.n)
        } else if s <= self.a + self.b {
            r0
        } else {
            let xi = s - self.a - self.b;
            let (c, d, t) = (self.c, self.d, self.tail_angle.tan());
            (r0 - (3.0 * d / (2.0 * c * c) - t / c) * xi * xi
                + (d / (c * c * c) - t / (c * c)) * xi.powi(3))
            .max(0.0)
        }
    }
}
