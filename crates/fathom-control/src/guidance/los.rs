//! The 2-D laws: LOS for the course (MSS `LOSchi.m`), integral LOS (`ILOSpsi.m`) and
//! adaptive LOS (`ALOSpsi.m`) for the heading (Fossen 2021, Sec. 12.4). Each call computes
//! the errors on the active segment, then switches to the next waypoint when the
//! along-track distance left is below `R_switch` (the call's outputs still use the old
//! segment), then applies its law.

use super::{GuidanceError, Path, parameter};

/// What a 2-D law gives for one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LosOutput {
    /// The course (LOSchi) or heading (ILOSpsi) command (rad), not wrapped.
    pub angle: f64,
    /// Cross-track error `y_e` (m), positive to the right of the path.
    pub y_e: f64,
}

/// What ALOSpsi gives for one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlosOutput {
    /// The heading command (rad), not wrapped.
    pub psi_ref: f64,
    /// Cross-track error `y_e` (m).
    pub y_e: f64,
    /// The crab-angle estimate this command used (rad): the value before this call's
    /// update.
    pub beta_c_hat: f64,
}

/// LOS course guidance, `chi_ref = pi_h - atan(y_e / Delta_h)` (MSS `LOSchi.m`; Fossen
/// 2021, eq. 12.79).
#[derive(Debug, Clone, PartialEq)]
pub struct LosChi {
    path: Path<2>,
    delta_h: f64,
    r_switch: f64,
}

impl LosChi {
    /// Follow `waypoints` (`[north, east]`, m) with lookahead `delta_h` (m), switching
    /// within `r_switch` (m) of a segment's end.
    pub fn new(
        waypoints: Vec<[f64; 2]>,
        delta_h: f64,
        r_switch: f64,
    ) -> Result<Self, GuidanceError> {
        let path = Path::new(waypoints, r_switch)?;
        Ok(Self {
            path,
            delta_h: parameter("Delta_h", delta_h, true)?,
            r_switch,
        })
    }

    /// The command at the position `(x, y)` (m, NED).
    pub fn step(&mut self, x: f64, y: f64) -> LosOutput {
        let s = self.path.advance(x, y, self.r_switch);
        LosOutput {
            angle: s.pi_h - (s.y_e / self.delta_h).atan(),
            y_e: s.y_e,
        }
    }

    /// The active waypoint (1-based, as MSS prints it).
    pub fn active(&self) -> usize {
        self.path.k + 1
    }
}

/// Integral LOS heading guidance, `psi_ref = pi_h - atan(Kp (y_e + kappa y_int))`, `Kp =
/// 1 / Delta_h`, with `y_int` integrated by `Delta_h y_e / (Delta_h^2 + (y_e + kappa
/// y_int)^2)` (MSS `ILOSpsi.m`; Fossen 2021, eq. 12.108-12.110).
#[derive(Debug, Clone, PartialEq)]
pub struct IlosPsi {
    path: Path<2>,
    delta_h: f64,
    kappa: f64,
    h: f64,
    r_switch: f64,
    y_int: f64,
}

impl IlosPsi {
    /// Follow `waypoints` with lookahead `delta_h` (m), integral gain `kappa`, sampled
    /// every `h` s, switching within `r_switch` (m).
    pub fn new(
        waypoints: Vec<[f64; 2]>,
        delta_h: f64,
        kappa: f64,
        h: f64,
        r_switch: f64,
    ) -> Result<Self, GuidanceError> {
        let path = Path::new(waypoints, r_switch)?;
        Ok(Self {
            path,
            delta_h: parameter("Delta_h", delta_h, true)?,
            kappa: parameter("kappa", kappa, false)?,
            h: parameter("h", h, true)?,
            r_switch,
            y_int: 0.0,
        })
    }

    /// The command at `(x, y)`, then the integral's update.
    pub fn step(&mut self, x: f64, y: f64) -> LosOutput {
        let s = self.path.advance(x, y, self.r_switch);
        let (dh, kappa) = (self.delta_h, self.kappa);
        let kp = 1.0 / dh;
        let angle = s.pi_h - (kp * (s.y_e + kappa * self.y_int)).atan();
        let lifted = s.y_e + kappa * self.y_int;
        self.y_int += self.h * dh * s.y_e / (dh.powi(2) + lifted.powi(2));
        LosOutput { angle, y_e: s.y_e }
    }

    /// The integral state `y_int` (m s).
    pub fn y_int(&self) -> f64 {
        self.y_int
    }

    /// The active waypoint (1-based).
    pub fn active(&self) -> usize {
        self.path.k + 1
    }
}

/// Adaptive LOS heading guidance, `psi_ref = pi_h - beta_hat - atan(y_e / Delta_h)`, the
/// crab angle estimated by `beta_hat' = gamma_h Delta_h y_e / sqrt(Delta_h^2 + y_e^2)`
/// (MSS `ALOSpsi.m`; Fossen 2021, eq. 12.111-12.112).
#[derive(Debug, Clone, PartialEq)]
pub struct AlosPsi {
    path: Path<2>,
    delta_h: f64,
    gamma_h: f64,
    h: f64,
    r_switch: f64,
    beta_hat: f64,
}

impl AlosPsi {
    /// Follow `waypoints` with lookahead `delta_h` (m), adaptation gain `gamma_h`, sampled
    /// every `h` s, switching within `r_switch` (m).
    pub fn new(
        waypoints: Vec<[f64; 2]>,
        delta_h: f64,
        gamma_h: f64,
        h: f64,
        r_switch: f64,
    ) -> Result<Self, GuidanceError> {
        let path = Path::new(waypoints, r_switch)?;
        Ok(Self {
            path,
            delta_h: parameter("Delta_h", delta_h, true)?,
            gamma_h: parameter("gamma_h", gamma_h, false)?,
            h: parameter("h", h, true)?,
            r_switch,
            beta_hat: 0.0,
        })
    }

    /// The command at `(x, y)`, then the estimate's update.
    pub fn step(&mut self, x: f64, y: f64) -> AlosOutput {
        let s = self.path.advance(x, y, self.r_switch);
        let dh = self.delta_h;
        let out = AlosOutput {
            psi_ref: s.pi_h - self.beta_hat - (s.y_e / dh).atan(),
            y_e: s.y_e,
            beta_c_hat: self.beta_hat,
        };
        self.beta_hat += self.h * self.gamma_h * dh * s.y_e / (dh.powi(2) + s.y_e.powi(2)).sqrt();
        out
    }

    /// The active waypoint (1-based).
    pub fn active(&self) -> usize {
        self.path.k + 1
    }
}
