//! UDE-based sliding mode control (seed eq. 30, 31, 39).

use crate::{ControlError, Controller, ControllerSignals, Measurement, Plant, SlidingSurface};

/// UDE-SMC: `u = u_eq - e_hat` with the equivalent control of the nominal plant and the
/// uncertainty and disturbance estimate e_hat.
///
/// # Model
/// `sigma = S (x - x_d)`,
/// `u_eq = -(S b)^-1 (S A x + K sigma - S x_d_dot)` (seed eq. 30), `u = u_eq - e_hat`
/// (eq. 31), and the UDE (eq. 39, with the `- sigma(0)` term of DESIGN.md section 4):
/// `e_hat = (S b)^-1 / tau (sigma - sigma(0) + K integral(sigma))`.
///
/// # Deviation from source
/// Eq. 39 assumes the control is applied as computed; when the fin saturates the estimate
/// winds up. Here the estimator is driven by the input actually applied, `u_a`:
/// `tau e_hat_dot + e_hat = (S b)^-1 (sigma_dot - S A x - S b u_a + S x_d_dot)`, the UDE of
/// eq. 34-38 before the substitution `u_a = u`. It is integrated through
/// `xi = tau e_hat - (S b)^-1 sigma`, with
/// `xi_dot = (S b)^-1 (S x_d_dot - S A x) - u_a - e_hat` and `xi(0) = -(S b)^-1 sigma(0)`.
/// While unsaturated `u_a = u_eq - e_hat` makes `xi_dot = (S b)^-1 K sigma`, which is eq. 39
/// exactly (forward Euler over the control period: the integral is the rectangle sum).
/// [`UdeSmc::with_paper_form`] selects eq. 39 as printed, `xi_dot = (S b)^-1 K sigma`
/// whatever the fin does, which winds up while the fin saturates (`docs/PAPER.md`).
#[derive(Debug, Clone)]
pub struct UdeSmc {
    plant: Plant,
    surface: SlidingSurface,
    k: f64,
    tau: f64,
    period: f64,
    sb_inv: f64,
    xi: Option<f64>,
    sigma: f64,
    e_hat: f64,
    paper_form: bool,
}

impl UdeSmc {
    /// A UDE-SMC on the nominal `plant` with surface S, reaching gain K (1/s), filter time
    /// constant tau (s), run every `period` seconds.
    pub fn new(
        plant: Plant,
        surface: SlidingSurface,
        k: f64,
        tau: f64,
        period: f64,
    ) -> Result<Self, ControlError> {
        for (name, value) in [("k", k), ("tau", tau), ("control_period", period)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::InvalidParameter {
                    name,
                    value,
                    expected: "finite and > 0",
                });
            }
        }
        if period >= 2.0 * tau {
            return Err(ControlError::InvalidParameter {
                name: "tau",
                value: tau,
                expected: "more than half the control period (the discrete UDE is unstable otherwise)",
            });
        }
        let sb = surface.sb(&plant);
        Ok(Self {
            plant,
            surface,
            k,
            tau,
            period,
            sb_inv: 1.0 / sb,
            xi: None,
            sigma: 0.0,
            e_hat: 0.0,
            paper_form: false,
        })
    }

    /// Integrate eq. 39 as printed (`paper = true`): the estimate ignores the input actually
    /// applied, so it winds up while the fin saturates. Off by default.
    #[must_use]
    pub fn with_paper_form(mut self, paper: bool) -> Self {
        self.paper_form = paper;
        self
    }

    fn s_dot(&self, v: &nalgebra::Vector3<f64>) -> f64 {
        (self.surface.s * v)[0]
    }
}

impl Controller for UdeSmc {
    fn command(&mut self, m: &Measurement) -> f64 {
        let sigma = self.s_dot(&(m.x - m.x_d));
        let xi = *self.xi.get_or_insert(-self.sb_inv * sigma);
        self.sigma = sigma;
        self.e_hat = (xi + self.sb_inv * sigma) / self.tau;
        let u_eq = -self.sb_inv
            * (self.s_dot(&(self.plant.a * m.x)) + self.k * sigma - self.s_dot(&m.x_d_dot));
        u_eq - self.e_hat
    }

    fn applied(&mut self, m: &Measurement, u_applied: f64) {
        let xi_dot = if self.paper_form {
            // Seed eq. 39: e_hat = (S b)^-1 / tau (sigma - sigma(0) + K integral(sigma)).
            self.sb_inv * self.k * self.sigma
        } else {
            self.sb_inv * (self.s_dot(&m.x_d_dot) - self.s_dot(&(self.plant.a * m.x)))
                - u_applied
                - self.e_hat
        };
        if let Some(xi) = self.xi.as_mut() {
            *xi += self.period * xi_dot;
        }
    }

    fn signals(&self) -> ControllerSignals {
        ControllerSignals {
            sigma: Some(self.sigma),
            e_hat: Some(self.e_hat),
        }
    }
}
