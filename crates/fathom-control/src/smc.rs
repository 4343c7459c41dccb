//! Conventional sliding mode control (seed eq. 55).

use crate::{ControlError, Controller, ControllerSignals, Measurement, Plant, SlidingSurface};

/// SMC with a known bound rho on the lumped uncertainty.
///
/// # Model
/// `u = -(S b)^-1 (S A x + K sigma - S x_d_dot) - rho sgn(sigma S b)` with
/// `sigma = S (x - x_d)`; with a boundary layer phi, `sgn` becomes `sat(sigma / phi)`.
///
/// # Deviation from source
/// Seed eq. 55 has no `S x_d_dot` term (eq. 30 has it); with a moving reference that leaves
/// a tracking error. It is included by default; `with_paper_form(true)` drops it.
#[derive(Debug, Clone)]
pub struct Smc {
    plant: Plant,
    surface: SlidingSurface,
    k: f64,
    rho: f64,
    boundary_layer: Option<f64>,
    reference_derivative: bool,
    sb_inv: f64,
    sigma: f64,
}

impl Smc {
    /// SMC on the nominal plant with surface S, reaching gain K (1/s), switching gain rho
    /// (rad) and an optional boundary layer phi (unit of sigma).
    pub fn new(
        plant: Plant,
        surface: SlidingSurface,
        k: f64,
        rho: f64,
        boundary_layer: Option<f64>,
    ) -> Result<Self, ControlError> {
        for (name, value) in [("k", k), ("rho", rho)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidParameter {
                    name,
                    value,
                    expected: "finite and >= 0",
                });
            }
        }
        if let Some(phi) = boundary_layer.filter(|p| !(p.is_finite() && *p > 0.0)) {
            return Err(ControlError::InvalidParameter {
                name: "boundary_layer",
                value: phi,
                expected: "finite and > 0",
            });
        }
        Ok(Self {
            sb_inv: 1.0 / surface.sb(&plant),
            plant,
            surface,
            k,
            rho,
            boundary_layer,
            reference_derivative: true,
            sigma: 0.0,
        })
    }

    /// Use eq. 55 exactly as printed (no `S x_d_dot` term).
    pub fn with_paper_form(mut self, paper: bool) -> Self {
        self.reference_derivative = !paper;
        self
    }
}

impl Controller for Smc {
    fn command(&mut self, m: &Measurement) -> f64 {
        let s = self.surface.s;
        let sigma = (s * (m.x - m.x_d))[0];
        self.sigma = sigma;
        let xd_term = if self.reference_derivative {
            (s * m.x_d_dot)[0]
        } else {
            0.0
        };
        let u_eq = -self.sb_inv * ((s * (self.plant.a * m.x))[0] + self.k * sigma - xd_term);
        let switch = match self.boundary_layer {
            Some(phi) => (sigma / phi).clamp(-1.0, 1.0),
            None => crate::pid::sign(sigma),
        };
        u_eq - self.rho * switch * crate::pid::sign(self.sb_inv)
    }

    fn applied(&mut self, _m: &Measurement, _u_applied: f64) {}

    fn signals(&self) -> ControllerSignals {
        ControllerSignals {
            sigma: Some(self.sigma),
            e_hat: None,
        }
    }
}
