//! A directional sea as MSS draws it (`LIBRARY/environment/waveDirectionalSpectrum.m`;
//! Fossen 2021, Sec. 10.2.3): random frequencies, one in each of `n` equal intervals, and
//! random directions, one in each of `n_mu` intervals over [-pi/2, pi/2] with the spreading
//! `M(mu) = (2/pi) cos^2 mu` normalised over them, and each component's amplitude
//! `sqrt(2 S(w) M(mu) dw dmu)`.

use super::{Spectrum, SpectrumError};

/// The spectrum of a directional sea, as MSS's `waveDirectionalSpectrum` names them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeaSpectrum {
    /// 'Modified PM': ITTC (type 5) at `Tz = 0.710 (2 pi / w0)`.
    ModifiedPm,
    /// 'JONSWAP' (type 7), for `w0 sqrt(Hs)` up to 1.75, with its `gamma` (none: DNV's).
    Jonswap {
        /// Peak enhancement in [1, 7], or none for DNV's.
        gamma: Option<f64>,
    },
    /// Torsethaugen (type 8).
    Torsethaugen,
}

/// The components of a directional sea.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalSea {
    /// Component frequencies (rad/s), ascending.
    pub omega: Vec<f64>,
    /// Component directions relative to the main one (rad), in [-pi/2, pi/2]; `[0]`
    /// without spreading.
    pub mu: Vec<f64>,
    /// The spectrum at each frequency (m^2 s).
    pub s: Vec<f64>,
    /// The normalised spreading at each direction (1 without spreading).
    pub m: Vec<f64>,
    /// `S(w_i) M(mu_j)`, by frequency then direction.
    pub s_m: Vec<Vec<f64>>,
    /// Each component's amplitude `sqrt(2 S M dw dmu)` (m), by frequency then direction.
    pub amp: Vec<Vec<f64>>,
}

/// The sea of `spectrum` with significant height `hs` (m) and peak frequency `w0`
/// (rad/s), `n` frequencies up to `w_max` (rad/s), and `n_mu` directions (none: no
/// spreading), drawn from `uniform` (numbers in [0, 1), taken in MSS's order: the
/// directions' first, then the frequencies').
pub fn directional(
    spectrum: SeaSpectrum,
    hs: f64,
    w0: f64,
    n: usize,
    w_max: f64,
    n_mu: Option<usize>,
    mut uniform: impl FnMut() -> f64,
) -> Result<DirectionalSea, SpectrumError> {
    let count = |name: &'static str, v: usize, least: usize| {
        if v >= least {
            Ok(v)
        } else {
            Err(SpectrumError {
                name,
                value: v as f64,
                expected: "too few",
            })
        }
    };
    count("numFreqIntervals", n, 1)?;
    let w_max = super::positive("omegaMax", w_max)?;
    let (mu, m, d_mu) = match n_mu {
        Some(k) => spreading(count("numDirections", k, 2)?, &mut uniform),
        None => (vec![0.0], vec![1.0], 1.0),
    };
    let d_w = w_max / n as f64;
    let omega: Vec<f64> = (0..n)
        .map(|i| {
            let mid = i as f64 * d_w + d_w / 2.0;
            mid + (uniform() - 0.5) * d_w
        })
        .collect();
    let t0 = 2.0 * std::f64::consts::PI / w0;
    let spec = match spectrum {
        SeaSpectrum::ModifiedPm => Spectrum::IttcTz { hs, tz: 0.710 * t0 },
        SeaSpectrum::Jonswap { gamma } => {
            let k = w0 * hs.sqrt();
            if !(0.0..=1.75).contains(&k) {
                return Err(SpectrumError {
                    name: "w0 sqrt(Hs)",
                    value: k,
                    expected: "must be at most 1.75 for JONSWAP (MSS recommends 1.25 to 1.75)",
                });
            }
            Spectrum::Jonswap { hs, w0, gamma }
        }
        SeaSpectrum::Torsethaugen => Spectrum::Torsethaugen { hs, w0 },
    };
    let s = spec.density(&omega)?;
    let s_m: Vec<Vec<f64>> = s
        .iter()
        .map(|si| m.iter().map(|mj| si * mj).collect())
        .collect();
    let amp = s_m
        .iter()
        .map(|row| row.iter().map(|v| (2.0 * v * d_w * d_mu).sqrt()).collect())
        .collect();
    Ok(DirectionalSea {
        omega,
        mu,
        s,
        m,
        s_m,
        amp,
    })
}

/// `k` random directions over [-pi/2, pi/2] (clamped), the spreading at them normalised by
/// its trapezoidal integral over them (Octave's `trapz`), and the interval.
fn spreading(k: usize, uniform: &mut impl FnMut() -> f64) -> (Vec<f64>, Vec<f64>, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    let d_mu = PI / (k - 1) as f64;
    let mu: Vec<f64> = (0..k)
        .map(|i| {
            let mid = -PI / 2.0 + i as f64 * d_mu;
            (mid + (uniform() - 0.5) * d_mu).clamp(-FRAC_PI_2, FRAC_PI_2)
        })
        .collect();
    let m: Vec<f64> = mu
        .iter()
        .map(|v| {
            let c = v.cos();
            (2.0 / PI) * (c * c)
        })
        .collect();
    let sum: f64 = (0..k - 1)
        .map(|i| (mu[i + 1] - mu[i]) * (m[i] + m[i + 1]))
        .sum();
    let integral = 0.5 * sum;
    (mu, m.iter().map(|v| v / integral).collect(), d_mu)
}
