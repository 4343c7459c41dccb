//! Wave spectra as MSS computes them (`LIBRARY/environment/waveSpectrum.m`,
//! `torsetSpectrum.m`; Fossen 2021, Sec. 10.2): the spectral density `S(w)` (m^2 s) of the
//! eight spectra MSS offers, evaluated as MSS evaluates them (Octave's scalar `^` and
//! non-integer `.^` are C `pow`, so `powf`; `.^2` is a product).

mod torsethaugen;

/// Acceleration of gravity in MSS's spectra (m/s^2).
const G: f64 = 9.81;

/// A wave spectrum and its parameters (MSS `waveSpectrum` types 1-8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Type 1, Bretschneider: `S = A w^-5 exp(-B w^-4)` (A in m^2 s^-4, B in s^-4).
    Bretschneider {
        /// A (m^2 s^-4).
        a: f64,
        /// B (s^-4).
        b: f64,
    },
    /// Type 2, Pierson-Moskowitz: `A = 8.1e-3 g^2`, `B = 0.74 (g / V)^4`.
    PiersonMoskowitz {
        /// Wind speed 19.4 m above the sea (m/s).
        v_wind20: f64,
    },
    /// Type 3, ITTC-modified Pierson-Moskowitz from `Hs` and the modal period `T0`.
    IttcT0 {
        /// Significant wave height (m).
        hs: f64,
        /// Modal (peak) period (s).
        t0: f64,
    },
    /// Type 4, ITTC from `Hs` and the average period `T1`.
    IttcT1 {
        /// Significant wave height (m).
        hs: f64,
        /// Average period (s).
        t1: f64,
    },
    /// Type 5, ITTC from `Hs` and the zero-crossing period `Tz`.
    IttcTz {
        /// Significant wave height (m).
        hs: f64,
        /// Zero-crossing period (s).
        tz: f64,
    },
    /// Type 6, JONSWAP from the wind speed 10 m above the sea and the fetch (gamma 3.3).
    JonswapFetch {
        /// Wind speed (m/s).
        v_wind10: f64,
        /// Fetch (m).
        fetch: f64,
    },
    /// Type 7, JONSWAP from `Hs`, the peak frequency and the peak enhancement `gamma`,
    /// scaled by `1 - 0.287 ln gamma`; `gamma` none takes DNV's value from
    /// `k = 2 pi / (w0 sqrt(Hs))`.
    Jonswap {
        /// Significant wave height (m).
        hs: f64,
        /// Peak frequency (rad/s).
        w0: f64,
        /// Peak enhancement, in [1, 7]; none for DNV's.
        gamma: Option<f64>,
    },
    /// Type 8, Torsethaugen's two-peaked spectrum (wind sea and swell).
    Torsethaugen {
        /// Significant wave height (m); 0 gives a calm sea.
        hs: f64,
        /// Peak frequency (rad/s).
        w0: f64,
    },
}

/// A spectrum parameter out of the range MSS's formulas hold for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value}: {expected}")]
pub struct SpectrumError {
    /// The parameter.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

pub(super) fn positive(name: &'static str, value: f64) -> Result<f64, SpectrumError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SpectrumError {
            name,
            value,
            expected: "must be a finite number > 0",
        })
    }
}

/// `A w^-5 exp(-B / w^4)` at each `w` (MSS types 1-5, scalar powers).
fn pm_form(a: f64, b: f64, w: &[f64]) -> Vec<f64> {
    w.iter()
        .map(|&w| a * w.powf(-5.0) * (-b / w.powf(4.0)).exp())
        .collect()
}

/// JONSWAP's `alpha g^2 w^-5 exp(-5/4 (w0/w)^4) gamma^exp(-(w - w0)^2 / (2 (sigma w0)^2))`,
/// sigma 0.07 below the peak and 0.09 above it, times `factor` (MSS types 6, 7).
fn jonswap_form(alpha: f64, w0: f64, gamma: f64, factor: Option<f64>, w: &[f64]) -> Vec<f64> {
    w.iter()
        .map(|&w| {
            let sigma: f64 = if w < w0 { 0.07 } else { 0.09 };
            let s1 = alpha * G.powf(2.0) * w.powf(-5.0) * (-(5.0 / 4.0) * (w0 / w).powf(4.0)).exp();
            let dw = w - w0;
            let sw0 = sigma * w0;
            let s2 = gamma.powf((-(dw * dw) / (2.0 * (sw0 * sw0))).exp());
            match factor {
                Some(c) => c * s1 * s2,
                None => s1 * s2,
            }
        })
        .collect()
}

impl Spectrum {
    /// MSS's `spectrumType` of this spectrum.
    pub fn mss_type(&self) -> u8 {
        match self {
            Spectrum::Bretschneider { .. } => 1,
            Spectrum::PiersonMoskowitz { .. } => 2,
            Spectrum::IttcT0 { .. } => 3,
            Spectrum::IttcT1 { .. } => 4,
            Spectrum::IttcTz { .. } => 5,
            Spectrum::JonswapFetch { .. } => 6,
            Spectrum::Jonswap { .. } => 7,
            Spectrum::Torsethaugen { .. } => 8,
        }
    }

    /// The spectrum MSS's `waveSpectrum(kind, par, ..)` computes: `par` as MSS takes it
    /// (`[A, B]`, `[V]`, `[Hs, T]`, `[V, fetch]`, `[Hs, w0, gamma]`, `[Hs, w0]`; the rest
    /// unused). MSS's JONSWAP gamma 0, or one outside [1, 7] (which MSS replaces with a
    /// warning), is DNV's. `None` for a `kind` that is not 1..8.
    pub fn from_mss(kind: f64, par: [f64; 3]) -> Option<Self> {
        let [a, b, c] = par;
        Some(match kind {
            1.0 => Spectrum::Bretschneider { a, b },
            2.0 => Spectrum::PiersonMoskowitz { v_wind20: a },
            3.0 => Spectrum::IttcT0 { hs: a, t0: b },
            4.0 => Spectrum::IttcT1 { hs: a, t1: b },
            5.0 => Spectrum::IttcTz { hs: a, tz: b },
            6.0 => Spectrum::JonswapFetch {
                v_wind10: a,
                fetch: b,
            },
            7.0 => Spectrum::Jonswap {
                hs: a,
                w0: b,
                gamma: (1.0..=7.0).contains(&c).then_some(c),
            },
            8.0 => Spectrum::Torsethaugen { hs: a, w0: b },
            _ => return None,
        })
    }

    /// The spectral density `S(w)` (m^2 s) at the frequencies `w` (rad/s, ascending; a
    /// first frequency of 0 is taken as 1e-4, as MSS does). Parameters out of range are
    /// refused, never replaced: a JONSWAP gamma outside [1, 7] (MSS prints a warning and
    /// uses DNV's value; give `gamma: None` for that), a negative height.
    pub fn density(&self, w: &[f64]) -> Result<Vec<f64>, SpectrumError> {
        let mut w = w.to_vec();
        if w.first() == Some(&0.0) {
            w[0] = 1e-4;
        }
        Ok(match *self {
            Spectrum::Bretschneider { a, b } => pm_form(positive("A", a)?, positive("B", b)?, &w),
            Spectrum::PiersonMoskowitz { v_wind20 } => {
                let v = positive("Vwind20", v_wind20)?;
                pm_form(8.1e-3 * G.powf(2.0), 0.74 * (G / v).powf(4.0), &w)
            }
            Spectrum::IttcT0 { hs, t0 } => ittc(hs, t0, 487.0, 1949.0, "T0", &w)?,
            Spectrum::IttcT1 { hs, t1 } => ittc(hs, t1, 173.0, 691.0, "T1", &w)?,
            Spectrum::IttcTz { hs, tz } => ittc(hs, tz, 123.0, 495.0, "Tz", &w)?,
            Spectrum::JonswapFetch { v_wind10, fetch } => {
                let v = positive("Vwind10", v_wind10)?;
                let x = G * positive("fetch", fetch)? / v.powf(2.0);
                let f0 = 3.5 * (G / v) * x.powf(-0.33);
                let w0 = 2.0 * std::f64::consts::PI * f0;
                let alpha = 0.076 * x.powf(-0.22);
                jonswap_form(alpha, w0, 3.3, None, &w)
            }
            Spectrum::Jonswap { hs, w0, gamma } => {
                let (hs, w0) = (positive("Hs", hs)?, positive("w0", w0)?);
                let gamma = match gamma {
                    Some(g) if (1.0..=7.0).contains(&g) => g,
                    Some(g) => {
                        return Err(SpectrumError {
                            name: "gamma",
                            value: g,
                            expected: "must be in [1, 7] (leave it out for DNV's value)",
                        });
                    }
                    None => dnv_gamma(hs, w0),
                };
                let alpha = (5.0 / 16.0) * hs.powf(2.0) * w0.powf(4.0) / G.powf(2.0);
                let factor = 1.0 - 0.287 * gamma.ln();
                jonswap_form(alpha, w0, gamma, Some(factor), &w)
            }
            Spectrum::Torsethaugen { hs, w0 } => {
                if !(hs.is_finite() && hs >= 0.0) {
                    return Err(SpectrumError {
                        name: "Hs",
                        value: hs,
                        expected: "must be a finite number >= 0",
                    });
                }
                torsethaugen::density(hs, positive("w0", w0)?, &w)
            }
        })
    }
}

/// DNV's peak enhancement for JONSWAP (MSS `waveSpectrum.m`, type 7).
fn dnv_gamma(hs: f64, w0: f64) -> f64 {
    let k = 2.0 * std::f64::consts::PI / (w0 * hs.sqrt());
    if k <= 3.6 {
        5.0
    } else if k <= 5.0 {
        (5.75 - 1.15 * k).exp()
    } else {
        1.0
    }
}

/// The ITTC forms: `A = a Hs^2 / T^4`, `B = b / T^4`.
fn ittc(
    hs: f64,
    t: f64,
    a: f64,
    b: f64,
    name: &'static str,
    w: &[f64],
) -> Result<Vec<f64>, SpectrumError> {
    let (hs, t) = (positive("Hs", hs)?, positive(name, t)?);
    Ok(pm_form(a * hs.powf(2.0) / t.powf(4.0), b / t.powf(4.0), w))
}

mod directional;
pub use directional::{DirectionalSea, SeaSpectrum, directional};

mod sea;
pub use sea::{Sea, SpheroidSea, WaveLoadModel};

mod spheroid;
pub use spheroid::{RaoLoads, RaoTable, Spheroid, interp1};
