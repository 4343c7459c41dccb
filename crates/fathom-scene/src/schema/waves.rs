//! `[environment.waves]`: a seeded directional sea from one of MSS's spectra
//! (`waveDirectionalSpectrum.m`), its first-order loads on the vehicle and its surface.

use super::*;

/// The spectrum of the sea, by the names MSS's `waveDirectionalSpectrum` takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WaveSpectrumSpec {
    /// `modified-pm`: MSS's 'Modified PM' (ITTC at the zero-crossing period `0.710 Tp`).
    ModifiedPm,
    /// `jonswap` (MSS type 7).
    Jonswap {
        /// Peak enhancement in [1, 7]; left out, DNV's value from Hs and Tp.
        gamma: Option<f64>,
    },
    /// `torsethaugen`: Torsethaugen's two-peaked spectrum (wind sea and swell).
    Torsethaugen,
}

/// Which first-order loads the sea puts on the vehicle's spheroid (docs/ENVIRONMENT.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WaveLoadsSpec {
    /// The incident-wave pressure integrated over the spheroid (fathom's own, default).
    #[default]
    FroudeKrylov,
    /// MSS's `spheroidRAO` loads as MSS computes them.
    Mss,
}

/// A directional sea: `components` frequencies up to `max_frequency`, over `directions`
/// directions about `direction_deg` (none: no spreading), drawn from `seed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavesSpec {
    /// The spectrum (`jonswap` by default).
    pub spectrum: WaveSpectrumSpec,
    /// Significant wave height (m).
    pub hs: f64,
    /// Peak period `Tp` (s); the spectrum's peak frequency is `w0 = 2 pi / Tp`.
    pub peak_period: f64,
    /// The direction the waves travel towards, from north (deg).
    pub direction_deg: f64,
    /// Number of spreading directions over +-90 deg (`cos^2`); none: a long-crested sea.
    pub directions: Option<u32>,
    /// Number of frequency components.
    pub components: u32,
    /// The highest component frequency (rad/s).
    pub max_frequency: f64,
    /// Seed of the draws: frequencies, directions and phases.
    pub seed: u64,
    /// The loads' model.
    pub loads: WaveLoadsSpec,
}

/// The keys of `[environment.waves]`, for the unknown-key message.
const KEYS: &[&str] = &[
    "spectrum",
    "gamma",
    "hs",
    "peak_period",
    "direction_deg",
    "directions",
    "components",
    "max_frequency",
    "seed",
    "loads",
];

impl<'de> Deserialize<'de> for WavesSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut t = crate::tagged::Parts::read(d)?;
        t.known(KEYS)?;
        let name: String = t.take("spectrum", || Some("jonswap".to_owned()))?;
        let gamma: Option<f64> = t.opt("gamma")?;
        let spectrum = match (name.as_str(), gamma) {
            ("jonswap", gamma) => WaveSpectrumSpec::Jonswap { gamma },
            ("modified-pm" | "torsethaugen", Some(_)) => {
                return Err(D::Error::custom(format!(
                    "`gamma`: only a jonswap sea has a peak enhancement, not a {name} one"
                )));
            }
            ("modified-pm", None) => WaveSpectrumSpec::ModifiedPm,
            ("torsethaugen", None) => WaveSpectrumSpec::Torsethaugen,
            _ => {
                return Err(D::Error::custom(format!(
                    "`spectrum`: unknown variant `{name}`, expected one of `jonswap`, \
                     `modified-pm`, `torsethaugen`"
                )));
            }
        };
        let spec = Self {
            spectrum,
            hs: t.take("hs", || None)?,
            peak_period: t.take("peak_period", || None)?,
            direction_deg: t.take("direction_deg", || Some(0.0))?,
            directions: t.opt("directions")?,
            components: t.take("components", || Some(100))?,
            max_frequency: t.take("max_frequency", || Some(3.0))?,
            seed: t.take("seed", || Some(0))?,
            loads: t.take("loads", || Some(WaveLoadsSpec::default()))?,
        };
        t.finish(KEYS)?;
        Ok(spec)
    }
}

impl WavesSpec {
    /// Every key in range.
    pub(super) fn check(&self) -> Check {
        let key = |k: &str| format!("environment.waves.{k}");
        if !(self.hs.is_finite() && self.hs >= 0.0) {
            let m = format!(
                "the significant wave height must be >= 0 m, got {}",
                self.hs
            );
            return Err((key("hs"), m));
        }
        positive(&key("peak_period"), self.peak_period, "the peak period (s)")?;
        positive(
            &key("max_frequency"),
            self.max_frequency,
            "the highest frequency (rad/s)",
        )?;
        if !self.direction_deg.is_finite() {
            return Err((key("direction_deg"), "must be a finite angle".into()));
        }
        if !(1..=10_000).contains(&self.components) {
            let m = format!("must be 1 to 10000 components, got {}", self.components);
            return Err((key("components"), m));
        }
        if let Some(n) = self.directions
            && !(2..=360).contains(&n)
        {
            let m = format!("must be 2 to 360 directions (leave it out for none), got {n}");
            return Err((key("directions"), m));
        }
        if let WaveSpectrumSpec::Jonswap { gamma: Some(g) } = self.spectrum
            && !(g.is_finite() && (1.0..=7.0).contains(&g))
        {
            let m = format!(
                "JONSWAP's peak enhancement must be in [1, 7] (MSS's range; leave it out for \
                 DNV's value), got {g}"
            );
            return Err((key("gamma"), m));
        }
        Ok(())
    }
}
