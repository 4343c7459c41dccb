//! Adaptive LOS in 3-D (MSS `ALOS3D.m`, newest revision; Fossen 2021, Sec. 12.5): heading
//! and pitch commands for a path of 3-D segments, the horizontal and vertical crab angles
//! estimated by adaptation laws kept bounded by a projection.

use super::{GuidanceError, Path, parameter};

/// What ALOS3D gives for one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alos3dOutput {
    /// Heading command (rad), not wrapped.
    pub psi_ref: f64,
    /// Pitch command (rad, positive nose up).
    pub theta_ref: f64,
    /// Cross-track error (m).
    pub y_e: f64,
    /// Vertical-track error (m, down positive).
    pub z_e: f64,
    /// The vertical crab-angle estimate this command used (rad).
    pub alpha_c_hat: f64,
    /// The horizontal crab-angle estimate this command used (rad).
    pub beta_c_hat: f64,
}

/// The gains of [`Alos3d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alos3dGains {
    /// Horizontal lookahead (m).
    pub delta_h: f64,
    /// Vertical lookahead (m).
    pub delta_v: f64,
    /// Horizontal adaptation gain.
    pub gamma_h: f64,
    /// Vertical adaptation gain.
    pub gamma_v: f64,
    /// Bound of the crab-angle estimates the projection keeps (rad).
    pub m_theta: f64,
}

/// 3-D adaptive LOS: `psi_ref = pi_h - beta_hat - atan(y_e / Delta_h)`, `theta_ref = pi_v +
/// alpha_hat + atan(z_e / Delta_v)` (MSS `ALOS3D.m`).
#[derive(Debug, Clone, PartialEq)]
pub struct Alos3d {
    path: Path<3>,
    gains: Alos3dGains,
    h: f64,
    r_switch: f64,
    alpha_hat: f64,
    beta_hat: f64,
}

/// The projection that keeps an estimate within `m` (MSS `ALOS3D.m` `proj`, as its newest
/// revision fixed it): beyond `m` and growing, the step is scaled by `1 - c`, `c = min(1,
/// (theta_hat^2 - m^2) / (m_hat^2 - m^2))` with `m_hat = m + 0.001`, so it stops at `m_hat`.
fn proj(theta_hat: f64, tau: f64, m: f64) -> f64 {
    let m_hat = m + 0.001;
    if theta_hat.abs() > m && theta_hat * tau > 0.0 {
        let c = f64::min(
            1.0,
            (theta_hat.powi(2) - m.powi(2)) / (m_hat.powi(2) - m.powi(2)),
        );
        (1.0 - c) * tau
    } else {
        tau
    }
}

impl Alos3d {
    /// Follow `waypoints` (`[north, east, down]`, m) with `gains`, sampled every `h` s,
    /// switching within `r_switch` (m, 3-D distance) of the next waypoint.
    pub fn new(
        waypoints: Vec<[f64; 3]>,
        gains: Alos3dGains,
        h: f64,
        r_switch: f64,
    ) -> Result<Self, GuidanceError> {
        let path = Path::new(waypoints, r_switch)?;
        parameter("Delta_h", gains.delta_h, true)?;
        parameter("Delta_v", gains.delta_v, true)?;
        parameter("gamma_h", gains.gamma_h, false)?;
        parameter("gamma_v", gains.gamma_v, false)?;
        parameter("M_theta", gains.m_theta, true)?;
        Ok(Self {
            path,
            gains,
            h: parameter("h", h, true)?,
            r_switch,
            alpha_hat: 0.0,
            beta_hat: 0.0,
        })
    }

    /// The commands at `(x, y, z)` (m, NED), then the estimates' updates.
    pub fn step(&mut self, x: f64, y: f64, z: f64) -> Alos3dOutput {
        let next = self.path.next();
        let [xk, yk, zk] = self.path.active;
        let [xn, yn, zn] = next;
        let pi_h = (yn - yk).atan2(xn - xk);
        let pi_v = (-(zn - zk)).atan2(((xn - xk).powi(2) + (yn - yk).powi(2)).sqrt());
        // e = Ry(pi_v)' Rz(pi_h)' [x - xk, y - yk, z - zk]', as MSS evaluates it: the
        // product of the two transposes first, then times the vector.
        let (sh, ch) = (pi_h.sin(), pi_h.cos());
        let (sv, cv) = (pi_v.sin(), pi_v.cos());
        let ryt = [[cv, 0.0, -sv], [0.0, 1.0, 0.0], [sv, 0.0, cv]];
        let rzt = [[ch, sh, 0.0], [-sh, ch, 0.0], [0.0, 0.0, 1.0]];
        let m: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                ryt[i][0] * rzt[0][j] + ryt[i][1] * rzt[1][j] + ryt[i][2] * rzt[2][j]
            })
        });
        let p = [x - xk, y - yk, z - zk];
        let row = |i: usize| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2];
        let (y_e, z_e) = (row(1), row(2));
        let d = ((xn - x).powi(2) + (yn - y).powi(2) + (zn - z).powi(2)).sqrt();
        if d < self.r_switch {
            self.path.switch(next);
        }
        let g = self.gains;
        let out = Alos3dOutput {
            psi_ref: pi_h - self.beta_hat - (y_e / g.delta_h).atan(),
            theta_ref: pi_v + self.alpha_hat + (z_e / g.delta_v).atan(),
            y_e,
            z_e,
            alpha_c_hat: self.alpha_hat,
            beta_c_hat: self.beta_hat,
        };
        self.alpha_hat += self.h * g.gamma_v * g.delta_v / (g.delta_v.powi(2) + z_e.powi(2)).sqrt()
            * proj(self.alpha_hat, z_e, g.m_theta);
        self.beta_hat += self.h * g.gamma_h * g.delta_h / (g.delta_h.powi(2) + y_e.powi(2)).sqrt()
            * proj(self.beta_hat, y_e, g.m_theta);
        out
    }

    /// The active waypoint (1-based).
    pub fn active(&self) -> usize {
        self.path.k + 1
    }
}
