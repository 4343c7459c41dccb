//! `[environment]`: the matched disturbance, parametric uncertainty, the current and the
//! waves.

use super::*;

/// Disturbances, uncertainty and currents.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// A directional sea: its loads on the vehicle and its surface (nonlinear plant).
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub waves: Option<WavesSpec>,
    /// Sinusoidal matched disturbance `amplitude sin(omega t)` (an equivalent fin angle).
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub disturbance: Option<Disturbance>,
    /// Parametric uncertainty of the hydrodynamic parameters.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub uncertainty: Option<Uncertainty>,
    /// Constant ocean current (nonlinear plant).
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub current: Option<CurrentSpec>,
}

/// `d = amplitude sin(omega t)`, added to the fin input (seed eq. 56, Assumption 1).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// Amplitude (rad of equivalent fin angle).
    pub amplitude: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
}

/// Named perturbation patterns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UncertaintyPattern {
    /// Damping and control effectiveness reduced, couplings increased (see docs/PAPER.md).
    #[default]
    Adverse,
    /// Each entry scaled by `1 + delta`, delta uniform in [-p, p] from `seed`.
    Random,
}

/// Parametric uncertainty of `percent` on the hydrodynamic entries.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uncertainty {
    /// Size (%).
    pub percent: f64,
    /// `adverse` (default) or `random`.
    #[serde(default)]
    pub pattern: UncertaintyPattern,
    /// Seed of the `random` pattern.
    #[serde(default)]
    pub seed: u64,
    /// Nonlinear plant: also scale the mass (the weight; the buoyancy stays).
    #[serde(default)]
    pub mass: bool,
    /// Nonlinear plant: also scale the moments of inertia.
    #[serde(default)]
    pub inertia: bool,
    /// Nonlinear plant: also scale the metacentric height BG (`z_g - z_b`, z_b kept).
    #[serde(default)]
    pub bg: bool,
}

/// How the current speed varies in time: `kind` and that kind's keys.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum CurrentVariation {
    /// `speed` throughout (the default kind).
    Constant {},
    /// `speed + amplitude sin(2 pi t / period)`.
    Sinusoidal {
        /// Amplitude of the speed variation (m/s).
        amplitude: f64,
        /// Period (s).
        period: f64,
    },
    /// `speed` plus a first-order Gauss-Markov deviation of standard deviation `sigma` and
    /// correlation time `time_constant`, drawn from `seed`.
    GaussMarkov {
        /// Stationary standard deviation of the speed (m/s).
        sigma: f64,
        /// Correlation time (s).
        time_constant: f64,
        /// Seed of the noise (ChaCha8).
        #[serde(default)]
        seed: u64,
    },
}

/// An ocean current in NED: horizontal speed and direction, and a vertical part, varying in
/// time by its `kind` (`constant` by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentSpec {
    /// Horizontal speed, or its mean (m/s).
    pub speed: f64,
    /// Direction it flows towards, from north (deg).
    pub direction_deg: f64,
    /// Vertical component (m/s, down positive).
    pub vertical: f64,
    /// How the speed varies.
    pub variation: CurrentVariation,
}

impl<'de> Deserialize<'de> for CurrentSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = crate::tagged::Parts::read(d)?;
        Ok(Self {
            speed: t.take("speed", || None)?,
            direction_deg: t.take("direction_deg", || Some(0.0))?,
            vertical: t.take("vertical", || Some(0.0))?,
            variation: t.kind("kind", Some("constant"), "current")?,
        })
    }
}

/// Disturbance, uncertainty and current.
impl EnvironmentSpec {
    /// Disturbance, uncertainty and current in range.
    pub(super) fn check(&self) -> Check {
        let env = self;
        if let Some(d) = env.disturbance
            && !(d.amplitude.is_finite() && d.omega.is_finite())
        {
            return Err((
                "environment.disturbance".into(),
                "amplitude and omega must be finite".into(),
            ));
        }
        if let Some(u) = env.uncertainty
            && !(u.percent.is_finite() && (0.0..100.0).contains(&u.percent))
        {
            return Err((
                "environment.uncertainty.percent".into(),
                format!("must be in [0, 100), got {}", u.percent),
            ));
        }
        if let Some(c) = env.current {
            c.check()?;
        }
        if let Some(w) = env.waves {
            w.check()?;
        }
        Ok(())
    }
}

impl CurrentSpec {
    fn check(&self) -> Check {
        let c = self;
        let key = "environment.current";
        if !(c.speed.is_finite()
            && c.speed >= 0.0
            && c.direction_deg.is_finite()
            && c.vertical.is_finite())
        {
            return Err((
                key.into(),
                "speed >= 0 and finite direction_deg, vertical are needed".into(),
            ));
        }
        match c.variation {
            CurrentVariation::Constant {} => {}
            CurrentVariation::Sinusoidal { amplitude, period } => {
                if !(amplitude.is_finite() && amplitude >= 0.0) {
                    return Err((
                        format!("{key}.amplitude"),
                        format!("must be >= 0 m/s, got {amplitude}"),
                    ));
                }
                positive(&format!("{key}.period"), period, "the period (s)")?;
            }
            CurrentVariation::GaussMarkov {
                sigma,
                time_constant,
                ..
            } => {
                if !(sigma.is_finite() && sigma >= 0.0) {
                    return Err((
                        format!("{key}.sigma"),
                        format!("must be >= 0 m/s, got {sigma}"),
                    ));
                }
                positive(
                    &format!("{key}.time_constant"),
                    time_constant,
                    "the correlation time (s)",
                )?;
            }
        }
        Ok(())
    }
}
