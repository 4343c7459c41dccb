//! Ocean currents: from NED to the body frame.

use nalgebra::{Vector3, Vector6};

use crate::kinematics::EulerTrig;

/// A constant ocean current: horizontal speed and direction in NED, plus a vertical part.
///
/// The field names follow MSS (`Vc`, `betaVc`, `w_c`) in their meaning.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Current {
    /// Horizontal current speed V_c (m/s).
    pub speed: f64,
    /// Direction the current flows towards, beta_c (rad, from north, clockwise).
    pub direction: f64,
    /// Vertical current w_c (m/s, positive down).
    pub vertical: f64,
}

/// How the current is turned into the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CurrentFrame {
    /// As MSS: `u_c = V_c cos(beta_c - psi)`, `v_c = V_c sin(beta_c - psi)` (roll and pitch
    /// ignored), `w_c` used as a body-frame value, and
    /// `nu_c_dot = [v_c r, -u_c r, 0, 0, 0, 0]`.
    #[default]
    Mss,
    /// The full rotation `nu_c = R_zyx^T v_c_n` and, for a current constant in NED,
    /// `nu_c_dot = nu_c x omega_b` (linear part), which reduces to the MSS form when
    /// phi = theta = 0 and w_c = 0.
    Full,
}

impl Current {
    /// No current.
    pub const NONE: Current = Current {
        speed: 0.0,
        direction: 0.0,
        vertical: 0.0,
    };

    /// `true` when all components are zero.
    pub fn is_none(&self) -> bool {
        self.speed == 0.0 && self.vertical == 0.0
    }

    /// Current velocity in the body frame, for the attitude whose sines and cosines are
    /// `trig` (and yaw angle `psi`, rad), `nu_c = [u_c v_c w_c 0 0 0]` and its time
    /// derivative `nu_c_dot` seen from the rotating body.
    ///
    /// # Source
    /// MSS `npsauv.m` and `remus100.m` ("Ocean currents expressed in BODY");
    /// \[Fossen2021\] Sec. 10.3 (Eq. 10.11-10.12) for the full form.
    pub fn body(
        &self,
        frame: CurrentFrame,
        trig: &EulerTrig,
        psi: f64,
        omega_b: &Vector3<f64>,
    ) -> (Vector6<f64>, Vector6<f64>) {
        if self.is_none() {
            return (Vector6::zeros(), Vector6::zeros());
        }
        match frame {
            CurrentFrame::Mss => {
                let u_c = self.speed * (self.direction - psi).cos();
                let v_c = self.speed * (self.direction - psi).sin();
                let r = omega_b.z;
                (
                    Vector6::new(u_c, v_c, self.vertical, 0.0, 0.0, 0.0),
                    Vector6::new(v_c * r, -u_c * r, 0.0, 0.0, 0.0, 0.0),
                )
            }
            CurrentFrame::Full => {
                let v_n = Vector3::new(
                    self.speed * self.direction.cos(),
                    self.speed * self.direction.sin(),
                    self.vertical,
                );
                let nu_c = trig.rotation().transpose() * v_n;
                let d = nu_c.cross(omega_b);
                (
                    Vector6::new(nu_c.x, nu_c.y, nu_c.z, 0.0, 0.0, 0.0),
                    Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0),
                )
            }
        }
    }
}

/// A first-order Gauss-Markov process for a slowly varying current speed,
/// `x_dot = -x / T + w` with `w` white noise, about a mean speed.
///
/// Stepped with the exact discretisation over `h`: `x[k+1] = a x[k] + sigma sqrt(1 - a^2) n[k]`,
/// `a = exp(-h / T)`, `n[k]` standard normal, so that the stationary standard deviation is
/// `sigma` at any step size.
///
/// # Source
/// \[Fossen2021\] Sec. 10.3 (the current speed as a first-order Gauss-Markov process,
/// `V_c_dot + mu V_c = w`, `mu = 1 / T`); the exact discretisation as in MSS
/// `INS/functions/insSignal.m` (MIT).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    /// Correlation time T (s).
    pub time_constant: f64,
    /// Stationary standard deviation sigma (of the speed, m/s).
    pub sigma: f64,
}

impl GaussMarkov {
    /// The deviation after a step of `h` from `x`, with the standard normal draw `n`.
    pub fn step(&self, x: f64, h: f64, n: f64) -> f64 {
        let a = (-h / self.time_constant).exp();
        a * x + self.sigma * (1.0 - a * a).sqrt() * n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_markov_without_noise_decays_as_exp_minus_t_over_t_at_any_step() {
        let gm = GaussMarkov {
            time_constant: 20.0,
            sigma: 0.1,
        };
        // Without noise the deviation decays as exp(-t / T), at any step size.
        for (h, n) in [(0.1, 100), (0.5, 20), (10.0, 1)] {
            let mut x = 1.0;
            for _ in 0..n {
                x = gm.step(x, h, 0.0);
            }
            assert!((x - (-10.0f64 / 20.0).exp()).abs() < 1e-12, "h = {h}");
        }
    }
}
