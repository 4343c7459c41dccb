//! Guidance: references that follow from the vehicle's state rather than from time.
//!
//! - Waypoints: lookahead-based line-of-sight steering, \[Fossen2021\] Sec. 12.3.2 (Eq.
//!   12.73-12.79): on the segment from `p_k` to `p_k+1` with path angle
//!   `pi_p = atan2(dy, dx)`, the cross-track error `y_e = -(x - x_k) sin(pi_p) + (y - y_k)
//!   cos(pi_p)` gives the desired course `chi_d = pi_p - atan(y_e / Delta)`, Delta the
//!   lookahead. The segment advances when the vehicle is within the radius of acceptance
//!   of `p_k+1` or past it along the track. The heading reference is `chi_d` (no crab
//!   compensation), unwrapped to within pi of the current heading.
//! - Altitude: terrain following on the altimeter, `z_ref = z + (h - h_d)` with the
//!   measured altitude `h = range cos(theta) cos(phi)` (the altimeter looks along the body
//!   z axis); held when the altimeter has no return.

use std::f64::consts::PI;

/// Wrap an angle to [-pi, pi).
pub fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// Line-of-sight guidance along a waypoint path.
#[derive(Debug, Clone, PartialEq)]
pub struct Los {
    waypoints: Vec<[f64; 2]>,
    lookahead: f64,
    acceptance: f64,
    segment: usize,
}

impl Los {
    /// Guidance along `waypoints` (NED `[north, east]`, m).
    pub fn new(waypoints: Vec<[f64; 2]>, lookahead: f64, acceptance: f64) -> Self {
        Self {
            waypoints,
            lookahead,
            acceptance,
            segment: 0,
        }
    }

    /// The index of the segment being followed (its start waypoint).
    pub fn segment(&self) -> usize {
        self.segment
    }

    /// The cross-track error from the current segment (m, positive to the right of it).
    pub fn cross_track(&self, x: f64, y: f64) -> f64 {
        let [x0, y0] = self.waypoints[self.segment];
        let [x1, y1] = self.waypoints[self.segment + 1];
        let pi_p = (y1 - y0).atan2(x1 - x0);
        -(x - x0) * pi_p.sin() + (y - y0) * pi_p.cos()
    }

    /// The heading reference at position (x, y) for current heading `psi` (rad), after
    /// moving on to the next segment if this one is done.
    pub fn heading(&mut self, x: f64, y: f64, psi: f64) -> f64 {
        while self.segment + 2 < self.waypoints.len() {
            let [x0, y0] = self.waypoints[self.segment];
            let [x1, y1] = self.waypoints[self.segment + 1];
            let (dx, dy) = (x1 - x0, y1 - y0);
            let len = dx.hypot(dy);
            let along = ((x - x0) * dx + (y - y0) * dy) / len;
            if (x - x1).hypot(y - y1) <= self.acceptance || along >= len {
                self.segment += 1;
            } else {
                break;
            }
        }
        let [x0, y0] = self.waypoints[self.segment];
        let [x1, y1] = self.waypoints[self.segment + 1];
        let pi_p = (y1 - y0).atan2(x1 - x0);
        let y_e = -(x - x0) * pi_p.sin() + (y - y0) * pi_p.cos();
        let chi_d = pi_p - (y_e / self.lookahead).atan();
        psi + wrap(chi_d - psi)
    }
}

/// The depth reference of terrain following: `z + (h - h_d)`, `h` the altitude measured
/// along the body z axis; `None` when the altimeter has no return.
pub fn altitude_depth(z: f64, phi: f64, theta: f64, range: f64, altitude: f64) -> Option<f64> {
    range
        .is_finite()
        .then(|| z + (range * theta.cos() * phi.cos() - altitude))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn los_points_at_the_path_and_turns_at_each_waypoint() {
        let mut los = Los::new(vec![[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]], 20.0, 10.0);
        // On the first leg heading north: 10 m to the right (east) of it, steer back left by
        // atan(10 / 20).
        let psi = los.heading(50.0, 10.0, 0.0);
        assert!((psi + (0.5f64).atan()).abs() < 1e-12, "{psi}");
        assert_eq!(los.segment(), 0);
        // Within 10 m of the corner: the second leg, due east, from 5 m short of its start.
        let psi = los.heading(95.0, 0.0, 0.0);
        assert_eq!(los.segment(), 1);
        let want = std::f64::consts::FRAC_PI_2 - (5.0f64 / 20.0).atan();
        assert!((psi - want).abs() < 1e-12, "{psi} vs {want}");
        // The reference stays within pi of the heading (no jump by 2 pi).
        let psi = los.heading(100.0, 50.0, 2.0 * PI + 1.5);
        assert!((psi - (2.0 * PI + FRAC)).abs() < 1e-12, "{psi}");
    }
    const FRAC: f64 = std::f64::consts::FRAC_PI_2;

    #[test]
    fn terrain_following_holds_the_altitude() {
        // 12 m above the seabed, level, 10 m wanted: go 2 m deeper.
        assert_eq!(altitude_depth(30.0, 0.0, 0.0, 12.0, 10.0), Some(32.0));
        let th = 0.1f64;
        let z = altitude_depth(30.0, 0.0, th, 12.0 / th.cos(), 10.0).expect("return");
        assert!((z - 32.0).abs() < 1e-12);
        assert_eq!(altitude_depth(30.0, 0.0, 0.0, f64::NAN, 10.0), None);
    }
}
