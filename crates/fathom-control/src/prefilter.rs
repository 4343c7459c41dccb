//! Reference prefilters that give the controllers a whole, plant-consistent `x_d` and
//! `x_d_dot`.

use nalgebra::{Vector3, Vector4};

use crate::Plant;

/// Critically damped fourth-order low-pass `y = (w / (s + w))^4 r`, with its derivatives.
///
/// # Model
/// `y'''' = w^4 (r - y) - 4 w^3 y' - 6 w^2 y'' - 4 w y'''` (from `(s + w)^4`), state
/// `[y y' y'' y''']`, integrated by RK4 with the reference held over each step. Four
/// derivatives are needed for diving: `theta_d = -z_d'/u0`, `q_d = -z_d''/u0`,
/// `q_d_dot = -z_d'''/u0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prefilter4 {
    /// Bandwidth w (rad/s).
    pub omega: f64,
    /// `[y y' y'' y''']`.
    pub state: Vector4<f64>,
}

impl Prefilter4 {
    /// A filter at rest at `y0`.
    pub fn new(omega: f64, y0: f64) -> Self {
        Self {
            omega,
            state: Vector4::new(y0, 0.0, 0.0, 0.0),
        }
    }

    fn rate(&self, s: &Vector4<f64>, r: f64) -> Vector4<f64> {
        let w = self.omega;
        let y4 =
            w.powi(4) * (r - s[0]) - 4.0 * w.powi(3) * s[1] - 6.0 * w * w * s[2] - 4.0 * w * s[3];
        Vector4::new(s[1], s[2], s[3], y4)
    }

    /// Advance by `dt` (s) with reference `r` held.
    pub fn step(&mut self, r: f64, dt: f64) {
        let s = self.state;
        let k1 = self.rate(&s, r);
        let k2 = self.rate(&(s + k1 * (dt / 2.0)), r);
        let k3 = self.rate(&(s + k2 * (dt / 2.0)), r);
        let k4 = self.rate(&(s + k3 * dt), r);
        self.state = s + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (dt / 6.0);
    }

    /// The fourth derivative at the current state for reference `r`.
    pub fn fourth(&self, r: f64) -> f64 {
        self.rate(&self.state, r)[3]
    }
}

/// Steering reference `x_d = [v_d r_d psi_d]` from a heading reference.
///
/// # Model
/// psi_d and its derivatives from [`Prefilter4`]; `r_d = psi_d'`, `r_d_dot = psi_d''`; the
/// sway `v_d` that this turn induces on the plant (not `v_d = 0`, which would leave an error
/// floor no controller removes): the feedforward fin `delta_d` keeps the r-row on the
/// reference, `delta_d = (r_d_dot - a21 v_d - a22 r_d) / b2`, and v_d follows the v-row,
/// `v_d_dot = a11 v_d + a12 r_d + b1 delta_d` (the plant's zero dynamics, stable for the NPS
/// AUV II: `a11 - b1 a21 / b2 = -0.21` at 1.2 m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringPrefilter {
    /// The heading filter.
    pub filter: Prefilter4,
    plant: Plant,
    v_d: f64,
    sway: bool,
}

impl SteeringPrefilter {
    /// At rest at heading `psi0` (rad), for the nominal `plant`.
    pub fn new(omega: f64, psi0: f64, plant: Plant) -> Self {
        Self {
            filter: Prefilter4::new(omega, psi0),
            plant,
            v_d: 0.0,
            sway: true,
        }
    }

    /// With `sway = false`, `v_d = 0` throughout (a heading-only reference): the error floor
    /// the model section describes.
    #[must_use]
    pub fn with_sway(mut self, sway: bool) -> Self {
        self.sway = sway;
        self
    }

    fn v_rate(&self, v_d: f64, r_d: f64, r_d_dot: f64) -> f64 {
        let (a, b) = (&self.plant.a, &self.plant.b);
        let delta_d = (r_d_dot - a[(1, 0)] * v_d - a[(1, 1)] * r_d) / b[1];
        a[(0, 0)] * v_d + a[(0, 1)] * r_d + b[0] * delta_d
    }

    /// `(x_d, x_d_dot)` now.
    pub fn reference(&self) -> (Vector3<f64>, Vector3<f64>) {
        let s = self.filter.state;
        let x_d = Vector3::new(self.v_d, s[1], s[0]);
        let v_d_dot = if self.sway {
            self.v_rate(self.v_d, s[1], s[2])
        } else {
            0.0
        };
        (x_d, Vector3::new(v_d_dot, s[2], s[1]))
    }

    /// Advance by `dt` with heading reference `psi_ref` held.
    pub fn step(&mut self, psi_ref: f64, dt: f64) {
        // Heun on v_d with the filter's start and end values (the filter moves smoothly).
        let s0 = self.filter.state;
        self.filter.step(psi_ref, dt);
        let s1 = self.filter.state;
        if !self.sway {
            return;
        }
        let k1 = self.v_rate(self.v_d, s0[1], s0[2]);
        let k2 = self.v_rate(self.v_d + dt * k1, s1[1], s1[2]);
        self.v_d += 0.5 * dt * (k1 + k2);
    }
}

/// Diving reference `x_d = [q_d theta_d z_d]` from a depth reference, through
/// `z_dot = -u0 theta`: `theta_d = -z_d'/u0`, `q_d = -z_d''/u0`, `q_d_dot = -z_d'''/u0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivingPrefilter {
    /// The depth filter.
    pub filter: Prefilter4,
    /// Forward speed u0 (m/s).
    pub u0: f64,
}

impl DivingPrefilter {
    /// At rest at depth `z0` (m), forward speed `u0` (m/s).
    pub fn new(omega: f64, z0: f64, u0: f64) -> Self {
        Self {
            filter: Prefilter4::new(omega, z0),
            u0,
        }
    }

    /// `(x_d, x_d_dot)` now.
    pub fn reference(&self) -> (Vector3<f64>, Vector3<f64>) {
        let s = self.filter.state;
        let u0 = self.u0;
        let x_d = Vector3::new(-s[2] / u0, -s[1] / u0, s[0]);
        let x_d_dot = Vector3::new(-s[3] / u0, -s[2] / u0, s[1]);
        (x_d, x_d_dot)
    }

    /// Advance by `dt` with depth reference `z_ref` held.
    pub fn step(&mut self, z_ref: f64, dt: f64) {
        self.filter.step(z_ref, dt);
    }
}
