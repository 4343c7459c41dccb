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
//! sea, say) does not survive into the time series; the ports here keep that.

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
        let k = w * w / G;
        let f3 = RHO * G * std::f64::consts::PI * self.b.powi(2) * (-k * zn).exp();
        let r_pitch = (self.a.powi(2) - self.b.powi(2)) / (5.0 * self.a);
        let f5 = r_pitch * k * f3;
        let (s, c) = (beta.sin(), beta.cos());
        [f3 * c, f3 * s, f3, f5 * s, f5 * c, 0.0]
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
