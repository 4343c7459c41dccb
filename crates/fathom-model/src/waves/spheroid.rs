//! First-order Froude-Krylov wave loads on a submerged prolate spheroid, as MSS computes
//! them (`LIBRARY/environment/spheroidRAO.m`, 2025-11-12, and `waveForceRAO.m`; Fossen
//! 2021, Sec. 10.2.1 and 10.2.4, eqs. 10.83 and 10.96). MIT-licensed MSS; the code is ours.
//!
//! Per unit wave amplitude, at frequency `w`, wave direction `beta` relative to the body
//! (0 following, pi head sea) and centre depth `zn` (`k = w^2 / g`, deep water):
//!
//! ```text
//! F3 = rho g pi b^2 exp(-k zn)           heave
//! F1 = F3 cos beta,  F2 = F3 sin beta    surge, sway
//! F5 = (a^2 - b^2) / (5 a) k F3          pitch (times cos beta), roll (times sin beta)
//! F6 = 0
//! ```
//!
//! MSS stores the table as amplitude `|F|` with phase 0, so a load's sign (surge in a head
//! sea, say) does not survive into the time series; the ports here keep that. MSS's `F3`
//! is `rho g pi b^2`, a force per metre of length and per unit wave number: the pressure
//! integrated over the volume gives `rho g k V` (`V = 4/3 pi a b^2`), `4/3 a k` times MSS's
//! (0.067 for the REMUS 100 at a 8 s wave), and horizontal loads a quarter period from the
//! heave. [`Spheroid::incident_loads`] is that integral, fathom's own.

use super::SpectrumError;
use crate::angle::octave_mod;

/// MSS spheroidRAO's constants: gravity (m/s^2) and sea-water density (kg/m^3).
const G: f64 = 9.81;
const RHO: f64 = 1025.0;

/// A prolate spheroid of semi-axes `a` (half-length) and `b` (radius), in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spheroid {
    a: f64,
    b: f64,
}

/// MSS's force RAO table of a spheroid: `re[dof][i][j]` (N or N m per m of amplitude) at
/// frequency `omega[i]` (rad/s) and heading `headings[j]` (rad, 0 to 350 deg by 10).
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable {
    /// Frequencies (rad/s): `linspace(0.05, 4, 100)`, or fewer after [`RaoTable::cut`].
    pub omega: Vec<f64>,
    /// Headings (rad).
    pub headings: Vec<f64>,
    /// The signed loads (MSS `Re`); MSS's `amp` is their magnitude, its phase 0.
    pub re: [Vec<Vec<f64>>; 6],
}

/// Octave's `linspace(x1, x2, n)` (n even, liboctave since Octave 7): built from both ends,
/// `x1 + i delta` in the first half and `x2 - i delta` in the second.
fn linspace(x1: f64, x2: f64, n: usize) -> Vec<f64> {
    let delta = (x2 - x1) / (n - 1) as f64;
    let mut v = vec![x1; n];
    v[n - 1] = x2;
    for i in 1..n / 2 {
        v[i] = x1 + i as f64 * delta;
        v[n - 1 - i] = x2 - i as f64 * delta;
    }
    v
}

/// `deg2rad` as Octave computes it: `deg * (pi / 180)`.
fn deg2rad(deg: f64) -> f64 {
    deg * (std::f64::consts::PI / 180.0)
}

impl Spheroid {
    /// The spheroid of half-length `a` and radius `b` (m), both finite and > 0.
    pub fn new(a: f64, b: f64) -> Result<Self, SpectrumError> {
        Ok(Self {
            a: super::positive("a", a)?,
            b: super::positive("b", b)?,
        })
    }

    /// The signed loads `[F1 .. F6]` per m of wave amplitude at `w` (rad/s), relative
    /// direction `beta` (rad) and centre depth `zn` (m, down positive).
    pub fn froude_krylov(&self, w: f64, beta: f64, zn: f64) -> [f64; 6] {
        self.loads(w * w / G, beta.cos(), beta.sin(), zn)
    }

    /// [`Spheroid::froude_krylov`] at wave number `k = w^2 / g` (1/m) and the relative
    /// direction's cosine and sine.
    pub fn loads(&self, k: f64, cos_beta: f64, sin_beta: f64, zn: f64) -> [f64; 6] {
        let f3 = RHO * G * std::f64::consts::PI * self.b.powi(2) * (-k * zn).exp();
        let r_pitch = (self.a.powi(2) - self.b.powi(2)) / (5.0 * self.a);
        let f5 = r_pitch * k * f3;
        let (c, s) = (cos_beta, sin_beta);
        [f3 * c, f3 * s, f3, f5 * s, f5 * c, 0.0]
    }

    /// fathom's own first-order Froude-Krylov loads, per m of wave amplitude: the
    /// incident-wave pressure `p = rho g A exp(-k z) cos(theta)` (deep water, `z` down,
    /// `theta = w t - k xi + phase` at the centre) integrated over the spheroid,
    /// `F = -int_V grad p dV`, `M = -int_V r x grad p dV` (Gauss), in closed form. For a
    /// wave vector `q = (-k cos beta, -k sin beta, i k)` in body axes the ellipsoid's
    /// transform is `int_V exp(i q.r) dV = V Phi(s)`, `Phi(s) = 3 (sin s - s cos s) / s^3`,
    /// `s = k sqrt(a^2 - b^2) |cos beta|`, `V = 4/3 pi a b^2`; its gradient in `q` gives
    /// the moments. With `K = rho g k V Phi(s) exp(-k zn)` and `G = Phi'(s) / s`:
    ///
    /// ```text
    /// X = -K cos beta sin theta     Y = -K sin beta sin theta     Z = K cos theta
    /// K_roll = 0   M = rho g V G (a^2 - b^2) k^2 exp(-k zn) cos beta sin theta
    ///              N = -rho g V G (a^2 - b^2) k^2 exp(-k zn) cos beta sin beta cos theta
    /// ```
    ///
    /// For a body short against the wave (`s -> 0`) these are `rho V` times the fluid's
    /// acceleration at the centre (Fossen 2021, Sec. 10.2.1; Newman, Marine Hydrodynamics,
    /// 1977, Sec. 6.18). Returned as the coefficients of `cos theta` and of `sin theta`.
    pub fn incident_loads(
        &self,
        k: f64,
        cos_beta: f64,
        sin_beta: f64,
        zn: f64,
    ) -> ([f64; 6], [f64; 6]) {
        use std::f64::consts::PI;
        let (a, b) = (self.a, self.b);
        let volume = 4.0 / 3.0 * PI * a * b * b;
        let ecc = a * a - b * b;
        let s = k * ecc.max(0.0).sqrt() * cos_beta.abs();
        let (phi, g) = if s < 1e-3 {
            // Series: Phi = 1 - s^2/10 + s^4/280, Phi'/s = -1/5 + s^2/70.
            let s2 = s * s;
            (1.0 - s2 / 10.0 + s2 * s2 / 280.0, -0.2 + s2 / 70.0)
        } else {
            let (sn, cs) = (s.sin(), s.cos());
            let phi = 3.0 * (sn - s * cs) / s.powi(3);
            let g = 3.0 * (s * s * sn - 3.0 * sn + 3.0 * s * cs) / s.powi(5);
            (phi, g)
        };
        let decay = RHO * G * (-k * zn).exp();
        let force = decay * k * volume * phi;
        let moment = decay * volume * g * ecc * k * k * cos_beta;
        let (c, sb) = (cos_beta, sin_beta);
        let in_phase = [0.0, 0.0, force, 0.0, 0.0, -moment * sb];
        let quadrature = [-force * c, -force * sb, 0.0, 0.0, moment, 0.0];
        (in_phase, quadrature)
    }

    /// MSS `spheroidRAO(vessel, a, b, zn)`: the loads at 100 frequencies and 36 headings,
    /// the headings past 180 deg mirrored from 170..10 deg with the body-axis parity
    /// `[1 -1 1 -1 1 -1]`. `zn` must be > 0 (submerged), as MSS requires.
    pub fn rao_table(&self, zn: f64) -> Result<RaoTable, SpectrumError> {
        let zn = super::positive("zn", zn)?;
        let omega = linspace(0.05, 4.0, 100);
        let half: Vec<Vec<[f64; 6]>> = omega
            .iter()
            .map(|&w| {
                (0..19)
                    .map(|j| self.froude_krylov(w, deg2rad(10.0 * j as f64), zn))
                    .collect()
            })
            .collect();
        let parity = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        let re = std::array::from_fn(|dof| {
            half.iter()
                .map(|row| {
                    (0..36)
                        .map(|j| match j {
                            0..=18 => row[j][dof],
                            _ => parity[dof] * row[36 - j][dof],
                        })
                        .collect()
                })
                .collect()
        });
        Ok(RaoTable {
            omega,
            headings: (0..36).map(|j| deg2rad(10.0 * j as f64)).collect(),
            re,
        })
    }
}

impl RaoTable {
    /// The table up to the last frequency not above `max_freq` (rad/s), as MSS's
    /// `exWaveForceRAO.m` trims it.
    pub fn cut(mut self, max_freq: f64) -> Self {
        let keep = self.omega.iter().take_while(|&&w| w <= max_freq).count();
        self.omega.truncate(keep);
        for dof in &mut self.re {
            dof.truncate(keep);
        }
        self
    }
}

/// Octave's `interp1(x, y, xi, 'linear', 'extrap')` on ascending `x`: the piece of the
/// interval holding `xi` (the end pieces outside), `(dy / dx) (xi - x_k) + y_k` as
/// Octave's `ppval` evaluates it.
pub fn interp1(x: &[f64], y: &[f64], xi: f64) -> f64 {
    let last = x.len() - 2;
    let k = x[1..=last].partition_point(|&v| v <= xi);
    (y[k + 1] - y[k]) / (x[k + 1] - x[k]) * (xi - x[k]) + y[k]
}

/// MSS `waveForceRAO`: a sea's components (frequency `omega[i]`, direction `mu[j]`,
/// amplitude `amp[i][j]`, random phase `phase[i][j]`) through a force RAO table, with the
/// table interpolated in frequency once (MSS's persistent tables) and in heading at every
/// call.
#[derive(Debug, Clone, PartialEq)]
pub struct RaoLoads {
    headings: Vec<f64>,
    /// `|RAO|` at each component frequency and table heading: `[dof][i][heading]`.
    at_omega: [Vec<Vec<f64>>; 6],
    omega: Vec<f64>,
    mu: Vec<f64>,
    amp: Vec<Vec<f64>>,
    phase: Vec<Vec<f64>>,
    g: f64,
}

impl RaoLoads {
    /// The loads of `table` on the components; `g` is MSS's `vessel.main.g`.
    pub fn new(
        table: &RaoTable,
        omega: Vec<f64>,
        mu: Vec<f64>,
        amp: Vec<Vec<f64>>,
        phase: Vec<Vec<f64>>,
        g: f64,
    ) -> Self {
        // RAO_re = amp cos(phase) with MSS's amp = |Re| and phase 0; RAO_im = 0.
        let at_omega = std::array::from_fn(|dof| {
            let columns: Vec<Vec<f64>> = (0..table.headings.len())
                .map(|j| table.re[dof].iter().map(|row| row[j].abs()).collect())
                .collect();
            omega
                .iter()
                .map(|&w| {
                    columns
                        .iter()
                        .map(|c| interp1(&table.omega, c, w))
                        .collect()
                })
                .collect()
        });
        Self {
            headings: table.headings.clone(),
            at_omega,
            omega,
            mu,
            amp,
            phase,
            g,
        }
    }

    /// `[tau_wave1, waveElevation]` at time `t` (s) for speed `u` (m/s), heading `psi` and
    /// wave direction `beta_wave` (rad, 0 following sea).
    pub fn at(&self, t: f64, u: f64, psi: f64, beta_wave: f64) -> ([f64; 6], f64) {
        let beta_rao: Vec<f64> = self
            .mu
            .iter()
            .map(|&m| octave_mod(beta_wave - psi + m, 2.0 * std::f64::consts::PI))
            .collect();
        let mut tau = [0.0; 6];
        let mut eta = 0.0;
        for (i, &w) in self.omega.iter().enumerate() {
            let mut row_eta = 0.0;
            let mut row_tau = [0.0; 6];
            for (j, &b) in beta_rao.iter().enumerate() {
                // Encounter frequency (MSS): |w - w^2 / g U cos(beta)|.
                let w_e = (w - (w * w / self.g) * u * b.cos()).abs();
                let (a, phase) = (self.amp[i][j], self.phase[i][j]);
                row_eta += a * (w_e * t + phase).cos();
                for (dof, acc) in row_tau.iter_mut().enumerate() {
                    let re = interp1(&self.headings, &self.at_omega[dof][i], b);
                    // |RAO| and angle(RAO) of a real RAO: its sign is a phase of pi.
                    let angle = if re < 0.0 { std::f64::consts::PI } else { 0.0 };
                    *acc += re.abs() * a * (w_e * t + angle + phase).cos();
                }
            }
            eta += row_eta;
            for (acc, v) in tau.iter_mut().zip(row_tau) {
                *acc += v;
            }
        }
        (tau, eta)
    }
}
