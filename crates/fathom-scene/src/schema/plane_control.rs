//! A plane's controller in a `[[controller]]` set (`steering = { kind = ... }`): its kind,
//! that kind's keys, and the input limits every kind has.
//!
//! Each kind's table is read key by key (`tagged::Parts`): the keys given one way or another
//! (a surface given or by LQR, PID gains given or tuned, a limit in the input's unit or in
//! degrees) are read once into an enum, and a table that gives both, or neither, is refused
//! at the key.

use serde::de::Error;

use super::*;
use crate::tagged::Parts;

/// One plane's controller: its `kind` and that kind's keys. A key of another kind (a `kp`
/// on a `ude-smc`) is an error at its line that lists the kind's keys. Defaults live here,
/// in the `default_*` functions, and `docs/SCENES.md` states the same (a test compares).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// Seed eq. 30 + 31 + 39.
    UdeSmc(UdeSmcSpec),
    /// Seed eq. 55.
    Smc(SmcSpec),
    /// Seed eq. 54.
    Pid(PidSpec),
    /// An input command schedule (`times`, `values` or `values_deg`).
    OpenLoop(OpenLoopSpec),
}

/// The default reaching gain K (1/s), seed Sec. 7.
pub fn default_k() -> f64 {
    1.0
}
/// The default UDE filter time constant tau (s), docs/PAPER.md.
pub fn default_tau() -> f64 {
    0.1
}
/// The default PID derivative filter time constant (s).
pub fn default_derivative_filter() -> f64 {
    0.1
}
/// The default input limit of a fin (rad), the seed paper's runs.
pub const DEFAULT_FIN_MAX: f64 = 0.5;

/// A sliding surface `S = [s1 s2 s3]` on the plane's state (seed eq. 22, 23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SurfaceSpec {
    /// `surface = [s1, s2, s3]`.
    Given([f64; 3]),
    /// `surface_lqr = [q1, q2, q3]`: designed by LQR with these state weights.
    Lqr([f64; 3]),
}

impl SurfaceSpec {
    fn take<E: Error>(t: &mut Parts) -> Result<Self, E> {
        match (t.opt("surface")?, t.opt("surface_lqr")?) {
            (Some(s), None) => Ok(Self::Given(s)),
            (None, Some(q)) => Ok(Self::Lqr(q)),
            (Some(_), Some(_)) => Err(E::custom(
                "`surface_lqr`: give surface or surface_lqr, not both",
            )),
            (None, None) => Err(E::custom(
                "`kind`: a sliding-mode controller needs `surface = [..]` or `surface_lqr = [q1, q2, q3]`",
            )),
        }
    }

    /// Entries finite; LQR weights > 0.
    fn check(&self, path: &str) -> Check {
        match self {
            Self::Given(s) if s.iter().any(|v| !v.is_finite()) => {
                Err((format!("{path}.surface"), "entries must be finite".into()))
            }
            Self::Lqr(q) if q.iter().any(|v| !(v.is_finite() && *v > 0.0)) => Err((
                format!("{path}.surface_lqr"),
                "LQR weights must be finite and > 0".into(),
            )),
            _ => Ok(()),
        }
    }
}

/// The limits on a plane's input that every kind has.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputLimits {
    /// The input's magnitude limit: in the input's unit (`input_max`, or its older name
    /// `fin_max`) or, for a fin, in degrees (`fin_max_deg`); default the vehicle's.
    pub max: Option<Given<f64>>,
    /// The fin's rate limit (deg/s, `fin_rate_deg`); none by default.
    pub rate_deg: Option<f64>,
}

impl InputLimits {
    /// The keys, in the order the error messages list them.
    const KEYS: [&str; 3] = ["input_max", "fin_max_deg", "fin_rate_deg"];

    fn take<E: Error>(t: &mut Parts) -> Result<Self, E> {
        t.alias("fin_max", "input_max")?;
        let max = t.given("input_max", "fin_max_deg")?;
        Ok(Self {
            max,
            rate_deg: t.opt("fin_rate_deg")?,
        })
    }

    /// The limit (in the input's unit), else `default` (the vehicle's own).
    pub fn max_or(&self, default: f64) -> f64 {
        self.max.map_or(default, |m| m.si())
    }

    fn check(&self, path: &str) -> Check {
        positive(
            &format!("{path}.input_max"),
            self.max_or(DEFAULT_FIN_MAX),
            "the fin limit (saturation)",
        )?;
        if let Some(r) = self.rate_deg {
            positive(
                &format!("{path}.fin_rate_deg"),
                r,
                "the fin rate limit (deg/s)",
            )?;
        }
        Ok(())
    }
}

/// The keys of a kind, then the limits' keys.
fn keys_with_limits<'a>(own: &[&'a str]) -> Vec<&'a str> {
    own.iter().copied().chain(InputLimits::KEYS).collect()
}

/// UDE-based sliding mode control (seed eq. 30, 31, 39).
#[derive(Debug, Clone, PartialEq)]
pub struct UdeSmcSpec {
    /// The sliding surface.
    pub surface: SurfaceSpec,
    /// Reaching gain K (1/s).
    pub k: f64,
    /// UDE filter time constant (s).
    pub tau: f64,
    /// Integrate eq. 39 as printed (winds up while the fin saturates).
    pub paper_form: bool,
    /// The input's limits.
    pub limits: InputLimits,
}

impl<'de> Deserialize<'de> for UdeSmcSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let spec = Self {
            surface: SurfaceSpec::take(&mut t)?,
            k: t.take("k", || Some(default_k()))?,
            tau: t.take("tau", || Some(default_tau()))?,
            paper_form: t.take("paper_form", || Some(false))?,
            limits: InputLimits::take(&mut t)?,
        };
        t.finish(&keys_with_limits(&[
            "surface",
            "surface_lqr",
            "k",
            "tau",
            "paper_form",
        ]))?;
        Ok(spec)
    }
}

/// Sliding mode control with a known bound (seed eq. 55).
#[derive(Debug, Clone, PartialEq)]
pub struct SmcSpec {
    /// The sliding surface.
    pub surface: SurfaceSpec,
    /// Reaching gain K (1/s).
    pub k: f64,
    /// The bound on the lumped uncertainty (rad): no default suits every plant.
    pub rho: f64,
    /// Boundary layer of the switching term (none: `sign`).
    pub boundary_layer: Option<f64>,
    /// The switching term as printed.
    pub paper_form: bool,
    /// The input's limits.
    pub limits: InputLimits,
}

impl<'de> Deserialize<'de> for SmcSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let spec = Self {
            surface: SurfaceSpec::take(&mut t)?,
            k: t.take("k", || Some(default_k()))?,
            rho: t.take("rho", || None)?,
            boundary_layer: t.opt("boundary_layer")?,
            paper_form: t.take("paper_form", || Some(false))?,
            limits: InputLimits::take(&mut t)?,
        };
        t.finish(&keys_with_limits(&[
            "surface",
            "surface_lqr",
            "k",
            "rho",
            "boundary_layer",
            "paper_form",
        ]))?;
        Ok(spec)
    }
}

/// PID gains: given, or designed by loop shaping on the nominal linear model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PidGainsSpec {
    /// `kp`, `ki`, `kd`.
    Given {
        /// Proportional gain.
        kp: f64,
        /// Integral gain.
        ki: f64,
        /// Derivative gain.
        kd: f64,
    },
    /// `tune = { crossover = ... }`.
    Tuned(PidTune),
}

impl PidGainsSpec {
    fn take<E: Error>(t: &mut Parts) -> Result<Self, E> {
        let given: [Option<f64>; 3] = [t.opt("kp")?, t.opt("ki")?, t.opt("kd")?];
        let tune: Option<crate::table::Table<PidTune>> = t.opt("tune")?;
        match (given, tune) {
            ([None, None, None], Some(tune)) => Ok(Self::Tuned(tune.0)),
            (_, Some(_)) => Err(E::custom(
                "`tune`: give the gains `kp`, `ki`, `kd` or `tune`, not both",
            )),
            ([Some(kp), Some(ki), Some(kd)], None) => Ok(Self::Given { kp, ki, kd }),
            (g, None) => {
                let name = ["kp", "ki", "kd"][g.iter().position(Option::is_none).unwrap_or(0)];
                Err(E::custom(format!(
                    "`kind`: PID needs `{name}` (or `tune` to design the gains)"
                )))
            }
        }
    }

    fn check(&self, path: &str) -> Check {
        match self {
            Self::Given { kp, ki, kd } => {
                for (name, v) in [("kp", kp), ("ki", ki), ("kd", kd)] {
                    if !v.is_finite() {
                        return Err((format!("{path}.{name}"), format!("must be finite, got {v}")));
                    }
                }
                Ok(())
            }
            Self::Tuned(t) => t.check(&format!("{path}.tune")),
        }
    }
}

/// PID (seed eq. 54), with given gains or gains designed by loop shaping.
#[derive(Debug, Clone, PartialEq)]
pub struct PidSpec {
    /// The gains, given or tuned.
    pub gains: PidGainsSpec,
    /// Time constant of the derivative's first-order filter (s).
    pub derivative_filter: f64,
    /// The input's limits.
    pub limits: InputLimits,
}

impl<'de> Deserialize<'de> for PidSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let spec = Self {
            gains: PidGainsSpec::take(&mut t)?,
            derivative_filter: t.take("derivative_filter", || Some(default_derivative_filter()))?,
            limits: InputLimits::take(&mut t)?,
        };
        t.finish(&keys_with_limits(&[
            "kp",
            "ki",
            "kd",
            "tune",
            "derivative_filter",
        ]))?;
        Ok(spec)
    }
}

/// PID design by loop shaping on the nominal plane model (`fathom_control::pid::tune`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidTune {
    /// Crossover frequency (rad/s).
    pub crossover: f64,
    /// Phase margin at the crossover (deg); default 60, MATLAB's PID tuner target.
    #[serde(default = "default_phase_margin")]
    pub phase_margin_deg: f64,
    /// The integral zero sits this factor below the crossover; default 10.
    #[serde(default = "default_integral_ratio")]
    pub integral_ratio: f64,
}

fn default_phase_margin() -> f64 {
    60.0
}
fn default_integral_ratio() -> f64 {
    10.0
}

impl PidTune {
    /// A design at `crossover` (rad/s) with the default phase margin and integral ratio.
    pub fn at(crossover: f64) -> Self {
        Self {
            crossover,
            phase_margin_deg: default_phase_margin(),
            integral_ratio: default_integral_ratio(),
        }
    }

    fn check(&self, path: &str) -> Check {
        positive(
            &format!("{path}.crossover"),
            self.crossover,
            "the crossover (rad/s)",
        )?;
        positive(
            &format!("{path}.integral_ratio"),
            self.integral_ratio,
            "the integral ratio",
        )?;
        if !(self.phase_margin_deg > 0.0 && self.phase_margin_deg < 90.0) {
            return Err((
                format!("{path}.phase_margin_deg"),
                format!("must be in (0, 90) deg, got {}", self.phase_margin_deg),
            ));
        }
        Ok(())
    }
}

/// An input command schedule: `values[i]` (in the input's unit, or `values_deg`) from
/// `times[i]` on.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopSpec {
    /// Switching times (s), increasing.
    pub times: Vec<f64>,
    /// The command from each time on.
    pub values: Given<Vec<f64>>,
    /// The input's limits.
    pub limits: InputLimits,
}

impl<'de> Deserialize<'de> for OpenLoopSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let spec = Self {
            times: t.take("times", || None)?,
            values: take_values(&mut t, "an open-loop schedule needs")?,
            limits: InputLimits::take(&mut t)?,
        };
        t.finish(&keys_with_limits(&["times", "values", "values_deg"]))?;
        Ok(spec)
    }
}

/// `values` or `values_deg`, exactly one (`what` starts the message when neither is given).
pub(crate) fn take_values<E: Error>(t: &mut Parts, what: &str) -> Result<Given<Vec<f64>>, E> {
    t.given("values", "values_deg")?
        .ok_or_else(|| E::custom(format!("`times`: {what} `values` or `values_deg`")))
}

impl OpenLoopSpec {
    /// The open-loop command at time t (in the input's unit; rad for `values_deg`).
    pub fn schedule(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        let value = |v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN);
        match &self.values {
            Given::Si(v) => value(v),
            Given::Deg(v) => value(v).to_radians(),
        }
    }

    fn check(&self, path: &str) -> Check {
        let n = self.values.len();
        if n == 0 || self.times.len() != n {
            return Err((
                format!("{path}.times"),
                format!(
                    "{} times for {n} values (one time per value, at least one)",
                    self.times.len()
                ),
            ));
        }
        times(&format!("{path}.times"), &self.times)
    }
}

impl ControllerSpec {
    /// The kind's name, as in scene files.
    pub fn kind_name(&self) -> &'static str {
        match self {
            ControllerSpec::UdeSmc(_) => "ude-smc",
            ControllerSpec::Smc(_) => "smc",
            ControllerSpec::Pid(_) => "pid",
            ControllerSpec::OpenLoop(_) => "open-loop",
        }
    }

    /// `true` for an open-loop schedule.
    pub fn is_open_loop(&self) -> bool {
        matches!(self, ControllerSpec::OpenLoop(_))
    }

    /// The input limits of whichever kind.
    pub fn limits(&self) -> InputLimits {
        match self {
            ControllerSpec::UdeSmc(c) => c.limits,
            ControllerSpec::Smc(c) => c.limits,
            ControllerSpec::Pid(c) => c.limits,
            ControllerSpec::OpenLoop(c) => c.limits,
        }
    }

    /// The input limit of a fin (rad); default [`DEFAULT_FIN_MAX`].
    pub fn input_max(&self) -> f64 {
        self.limits().max_or(DEFAULT_FIN_MAX)
    }

    /// Every key in range (the one-of keys were read at parsing).
    pub(super) fn check(&self, path: &str) -> Check {
        self.limits().check(path)?;
        let k = |k: f64| positive(&format!("{path}.k"), k, "the reaching gain K (1/s)");
        match self {
            ControllerSpec::UdeSmc(u) => {
                u.surface.check(path)?;
                k(u.k)?;
                positive(
                    &format!("{path}.tau"),
                    u.tau,
                    "the UDE filter time constant tau (s)",
                )
            }
            ControllerSpec::Smc(m) => {
                m.surface.check(path)?;
                k(m.k)?;
                if !(m.rho.is_finite() && m.rho >= 0.0) {
                    return Err((
                        format!("{path}.rho"),
                        format!("must be >= 0, got {}", m.rho),
                    ));
                }
                match m.boundary_layer {
                    Some(b) => positive(&format!("{path}.boundary_layer"), b, "the boundary layer"),
                    None => Ok(()),
                }
            }
            ControllerSpec::Pid(p) => {
                p.gains.check(path)?;
                positive(
                    &format!("{path}.derivative_filter"),
                    p.derivative_filter,
                    "the derivative filter time constant (s)",
                )
            }
            ControllerSpec::OpenLoop(o) => o.check(path),
        }
    }
}
