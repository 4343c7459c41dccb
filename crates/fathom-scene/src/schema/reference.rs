//! `[reference]`: the reference of each plane and its prefilter.

use serde::de::Error;

use super::*;
use crate::tagged::Parts;

/// References per plane.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Heading reference (psi, rad or `_deg`).
    pub steering: Option<Reference>,
    /// Depth reference (z, m).
    pub diving: Option<Reference>,
    /// How the planes' prefilters start and what the steering one feeds forward.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub prefilter: PrefilterSpec,
}

/// `[reference.prefilter]`: the prefilters' start and the steering sway reference.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrefilterSpec {
    /// Where each prefilter starts at rest.
    #[serde(default)]
    pub start: PrefilterStart,
    /// Steering: feed forward the sway `v_d` the turn induces on the plant (true), or
    /// `v_d = 0` as a heading-only reference would (false).
    #[serde(default = "default_true")]
    pub sway: bool,
}

impl Default for PrefilterSpec {
    fn default() -> Self {
        Self {
            start: PrefilterStart::default(),
            sway: true,
        }
    }
}

fn default_true() -> bool {
    true
}

/// Where a prefilter starts at rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PrefilterStart {
    /// At the vehicle's initial output: an initial offset from the reference is filtered
    /// like a step, and the sliding surface starts at zero.
    #[default]
    Vehicle,
    /// At the reference's value at t = 0: an initial offset is an error the controller
    /// sees at once (the surface starts off zero).
    Reference,
}

/// A reference signal by `kind`, with that kind's keys, passed through the plane's
/// prefilter (`prefilter_omega`, rad/s, in every kind).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Reference {
    /// A constant `value` (or `value_deg`).
    Constant(ConstantReference),
    /// Piecewise constant: `values[i]` from `times[i]` on.
    Steps(TableReference),
    /// `offset + amplitude sin(2 pi t / period)`.
    Sine(SineReference),
    /// Piecewise linear through `(times[i], values[i])`, held before the first and after
    /// the last point.
    Piecewise(TableReference),
    /// Steering: the heading to follow the path through `waypoints` by lookahead-based
    /// line-of-sight guidance.
    Waypoints(WaypointsReference),
    /// Diving: hold the altitude `value` (m) above the seabed measured by the altimeter
    /// `sensor` (terrain following).
    Altitude(AltitudeReference),
}

/// `kind = "constant"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantReference {
    /// The value: m, or rad (`value`) or deg (`value_deg`) for a heading.
    pub value: Given<f64>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
    /// MSS's reference model in place of the prefilter.
    pub ref_model: Option<RefModelSpec>,
}

/// `ref_model = { v_max, zeta, w }`: MSS's third-order reference model (`refModel.m`)
/// towards the set point, in place of the prefilter, as MSS's `SIMremus100.m` shapes its
/// heading and depth commands.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefModelSpec {
    /// The rate limit: rad/s for a heading (`v_max_deg` is not offered), m/s for a depth.
    pub v_max: f64,
    /// Relative damping.
    #[serde(default = "one")]
    pub zeta: f64,
    /// Natural frequency (rad/s).
    pub w: f64,
}

fn one() -> f64 {
    1.0
}

impl RefModelSpec {
    fn check(&self, path: &str) -> Check {
        positive(&format!("{path}.v_max"), self.v_max, "the rate limit")?;
        positive(&format!("{path}.zeta"), self.zeta, "the relative damping")?;
        positive(
            &format!("{path}.w"),
            self.w,
            "the natural frequency (rad/s)",
        )
    }
}

/// The prefilter's bandwidth or the reference model, at most one.
fn filter<E: Error>(t: &mut Parts) -> Result<(Option<f64>, Option<RefModelSpec>), E> {
    let (omega, model) = (t.opt("prefilter_omega")?, t.opt("ref_model")?);
    if omega.is_some() && model.is_some() {
        return Err(E::custom(
            "`ref_model`: the reference model replaces the prefilter: give `prefilter_omega` \
             or `ref_model`, not both",
        ));
    }
    Ok((omega, model))
}

impl<'de> Deserialize<'de> for ConstantReference {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let (prefilter_omega, ref_model) = filter(&mut t)?;
        let spec = Self {
            value: t.given("value", "value_deg")?.ok_or_else(|| {
                D::Error::custom("`kind`: a constant reference needs `value` or `value_deg`")
            })?,
            prefilter_omega,
            ref_model,
        };
        t.finish(&["value", "value_deg", "prefilter_omega", "ref_model"])?;
        Ok(spec)
    }
}

/// `kind = "steps"` or `"piecewise"`: values at times.
#[derive(Debug, Clone, PartialEq)]
pub struct TableReference {
    /// The times (s), increasing.
    pub times: Vec<f64>,
    /// The value at each time (`values` in m or rad, `values_deg` in deg).
    pub values: Given<Vec<f64>>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
    /// MSS's reference model in place of the prefilter.
    pub ref_model: Option<RefModelSpec>,
}

impl<'de> Deserialize<'de> for TableReference {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let (prefilter_omega, ref_model) = filter(&mut t)?;
        let spec = Self {
            times: t.take("times", || None)?,
            values: take_values(&mut t, "a table reference needs")?,
            prefilter_omega,
            ref_model,
        };
        t.finish(&[
            "times",
            "values",
            "values_deg",
            "prefilter_omega",
            "ref_model",
        ])?;
        Ok(spec)
    }
}

impl TableReference {
    /// The value that holds at `t` (piecewise constant).
    fn step_at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        let value = |v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN);
        match &self.values {
            Given::Si(v) => value(v),
            Given::Deg(v) => value(v).to_radians(),
        }
    }

    /// One time per value, at least one, increasing.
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

/// `kind = "sine"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineReference {
    /// Amplitude (`amplitude` in m or rad, `amplitude_deg`).
    pub amplitude: Given<f64>,
    /// Period (s).
    pub period: f64,
    /// Offset (`offset` in m or rad, `offset_deg`); default 0.
    pub offset: Given<f64>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
}

impl<'de> Deserialize<'de> for SineReference {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = Parts::read(d)?;
        let spec = Self {
            amplitude: t.given("amplitude", "amplitude_deg")?.ok_or_else(|| {
                D::Error::custom("`kind`: a sine needs `amplitude` or `amplitude_deg`")
            })?,
            period: t.take("period", || None)?,
            offset: t.given("offset", "offset_deg")?.unwrap_or(Given::Si(0.0)),
            prefilter_omega: t.opt("prefilter_omega")?,
        };
        t.finish(&[
            "amplitude",
            "amplitude_deg",
            "period",
            "offset",
            "offset_deg",
            "prefilter_omega",
        ])?;
        Ok(spec)
    }
}

/// `kind = "waypoints"`.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointsReference {
    /// The path's points `[north, east]` (m).
    pub waypoints: Vec<[f64; 2]>,
    /// The guidance law and its gain.
    pub law: WaypointLaw,
    /// Lookahead distance (m); default twice the hull length.
    pub lookahead: Option<f64>,
    /// `los`: radius of acceptance around each waypoint (m); `ilos`, `alos`: the
    /// along-track distance left at which the next segment starts (MSS's `R_switch`).
    /// Default the lookahead.
    pub acceptance: Option<f64>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
    /// MSS's LOS observer (`LOSobserver.m`) of gain `K_f` (1/s) in place of the
    /// prefilter: the desired heading and yaw rate from the law's command, as MSS's
    /// `SIMremus100.m` filters its ALOS command.
    pub observer_k_f: Option<f64>,
}

/// How a waypoint path is followed (`law`, with that law's gain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WaypointLaw {
    /// `los` (default): lookahead LOS on the course, `chi_d = pi_p - atan(y_e / Delta)`
    /// (Fossen 2021, eq. 12.79), switching within `acceptance` of a waypoint or past it.
    Los,
    /// `ilos`: MSS's integral LOS (`ILOSpsi.m`) with integral gain `kappa`.
    Ilos {
        /// Integral gain (>= 0).
        kappa: f64,
    },
    /// `alos`: MSS's adaptive LOS (`ALOSpsi.m`) with adaptation gain `gamma_h`.
    Alos {
        /// Adaptation gain (>= 0).
        gamma_h: f64,
    },
}

/// The names `law` takes.
#[derive(Deserialize)]
#[serde(rename_all = "kebab-case")]
enum LawName {
    Los,
    Ilos,
    Alos,
}

impl WaypointLaw {
    /// `law` and its gain (`kappa`, `gamma_h`), taken out of a table being read.
    fn take<E: serde::de::Error>(t: &mut Parts) -> Result<Self, E> {
        let name: LawName = t.take("law", || Some(LawName::Los))?;
        let (kappa, gamma_h): (Option<f64>, Option<f64>) = (t.opt("kappa")?, t.opt("gamma_h")?);
        Ok(match (name, kappa, gamma_h) {
            (LawName::Los, None, None) => WaypointLaw::Los,
            (LawName::Ilos, Some(kappa), None) => WaypointLaw::Ilos { kappa },
            (LawName::Alos, None, Some(gamma_h)) => WaypointLaw::Alos { gamma_h },
            (LawName::Ilos, None, _) => {
                return Err(E::custom(
                    "`law`: law = \"ilos\" needs its integral gain `kappa`",
                ));
            }
            (LawName::Alos, _, None) => {
                return Err(E::custom(
                    "`law`: law = \"alos\" needs its adaptation gain `gamma_h`",
                ));
            }
            (_, Some(_), _) => {
                return Err(E::custom("`kappa`: only law = \"ilos\" has `kappa`"));
            }
            (_, _, Some(_)) => {
                return Err(E::custom("`gamma_h`: only law = \"alos\" has `gamma_h`"));
            }
        })
    }

    /// The law's gain, by key, when it has one.
    fn gain(self) -> Option<(&'static str, f64)> {
        match self {
            WaypointLaw::Los => None,
            WaypointLaw::Ilos { kappa } => Some(("kappa", kappa)),
            WaypointLaw::Alos { gamma_h } => Some(("gamma_h", gamma_h)),
        }
    }

    /// The gain finite and >= 0; a failure names `path.<gain>`.
    pub(super) fn check(self, path: &str) -> Check {
        if let Some((k, v)) = self.gain()
            && !(v.is_finite() && v >= 0.0)
        {
            return Err((
                format!("{path}.{k}"),
                format!("must be a finite number >= 0, got {v}"),
            ));
        }
        Ok(())
    }
}

/// `[[controller]] guidance = { law, kappa | gamma_h }`: the law this controller set
/// follows the scene's waypoints with, in place of `[reference.steering]`'s (the path,
/// lookahead and acceptance stay the scene's), so one scene compares laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceSpec {
    /// The law and its gain.
    pub law: WaypointLaw,
}

impl<'de> Deserialize<'de> for GuidanceSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const KEYS: &[&str] = &["law", "kappa", "gamma_h"];
        let mut t = Parts::read(d)?;
        t.known(KEYS)?;
        let law = WaypointLaw::take(&mut t)?;
        t.finish(KEYS)?;
        Ok(Self { law })
    }
}

impl<'de> Deserialize<'de> for WaypointsReference {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const KEYS: &[&str] = &[
            "waypoints",
            "law",
            "kappa",
            "gamma_h",
            "lookahead",
            "acceptance",
            "prefilter_omega",
            "observer_k_f",
        ];
        let mut t = Parts::read(d)?;
        t.known(KEYS)?;
        if t.0.contains_key("prefilter_omega") && t.0.contains_key("observer_k_f") {
            return Err(D::Error::custom(
                "`observer_k_f`: the LOS observer replaces the prefilter: give \
                 `prefilter_omega` or `observer_k_f`, not both",
            ));
        }
        let law = WaypointLaw::take(&mut t)?;
        let spec = Self {
            waypoints: t.take("waypoints", || None)?,
            law,
            lookahead: t.opt("lookahead")?,
            acceptance: t.opt("acceptance")?,
            prefilter_omega: t.opt("prefilter_omega")?,
            observer_k_f: t.opt("observer_k_f")?,
        };
        t.finish(KEYS)?;
        Ok(spec)
    }
}

/// `kind = "altitude"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AltitudeReference {
    /// Altitude above the seabed (m).
    pub value: f64,
    /// The altimeter's name; default the first altimeter of the world.
    pub sensor: Option<String>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
}

impl Reference {
    /// The kind's name, as in scene files.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Reference::Constant(_) => "constant",
            Reference::Steps(_) => "steps",
            Reference::Sine(_) => "sine",
            Reference::Piecewise(_) => "piecewise",
            Reference::Waypoints(_) => "waypoints",
            Reference::Altitude(_) => "altitude",
        }
    }

    /// The prefilter bandwidth (rad/s), when the scene sets it.
    pub fn prefilter_omega(&self) -> Option<f64> {
        match self {
            Reference::Constant(r) => r.prefilter_omega,
            Reference::Steps(r) | Reference::Piecewise(r) => r.prefilter_omega,
            Reference::Sine(r) => r.prefilter_omega,
            Reference::Waypoints(r) => r.prefilter_omega,
            Reference::Altitude(r) => r.prefilter_omega,
        }
    }

    /// MSS's reference model in place of the prefilter, where the reference gives one.
    pub fn ref_model(&self) -> Option<RefModelSpec> {
        match self {
            Reference::Constant(r) => r.ref_model,
            Reference::Steps(r) | Reference::Piecewise(r) => r.ref_model,
            _ => None,
        }
    }

    /// `true` for a piecewise-constant reference (each change starts a metrics segment).
    pub fn is_stepwise(&self) -> bool {
        matches!(self, Reference::Constant(_) | Reference::Steps(_))
    }

    /// Value at time t in SI units (rad or m).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Reference::Constant(r) => r.value.si(),
            Reference::Steps(r) => r.step_at(t),
            Reference::Piecewise(r) => piecewise_linear(&r.times, &r.values.si(), t),
            // Set from the vehicle's state by the runner's guidance, not from time.
            Reference::Waypoints(_) | Reference::Altitude(_) => f64::NAN,
            Reference::Sine(r) => {
                let (a, o) = (r.amplitude.si(), r.offset.si());
                o + a * (2.0 * std::f64::consts::PI * t / r.period).sin()
            }
        }
    }
}

impl ReferenceSpec {
    /// The reference of `plane`, if the scene has one.
    pub fn plane(&self, plane: Plane) -> Option<&Reference> {
        match plane {
            Plane::Steering => self.steering.as_ref(),
            Plane::Diving => self.diving.as_ref(),
        }
    }
}

/// Linear interpolation through `(times[i], values[i])`, held outside; `times` increasing.
fn piecewise_linear(times: &[f64], values: &[f64], t: f64) -> f64 {
    let n = times.len().min(values.len());
    if n == 0 {
        return f64::NAN;
    }
    let i = times[..n].partition_point(|&ti| ti <= t);
    if i == 0 {
        return values[0];
    }
    if i == n {
        return values[n - 1];
    }
    let (t0, t1) = (times[i - 1], times[i]);
    values[i - 1] + (values[i] - values[i - 1]) * (t - t0) / (t1 - t0)
}

/// The references: their keys, and the planes and plants each kind is for.
pub(super) fn references(s: &Scene) -> Check {
    for (name, r) in [
        ("steering", &s.reference.steering),
        ("diving", &s.reference.diving),
    ] {
        if let Some(r) = r {
            let key = format!("reference.{name}");
            reference(&key, r)?;
            let (needs, plane) = match r {
                Reference::Waypoints(_) => ("a waypoint path", "steering"),
                Reference::Altitude(_) => ("an altitude reference", "diving"),
                _ => continue,
            };
            if name != plane {
                return Err((
                    format!("{key}.kind"),
                    format!("{needs} is for {plane} only"),
                ));
            }
            if s.plant.kind.is_linear() {
                return Err((
                    format!("{key}.kind"),
                    format!("{needs} needs the nonlinear plant (a position and a seabed)"),
                ));
            }
            if let Reference::Altitude(r) = r {
                let altimeters: Vec<&str> = s
                    .world
                    .iter()
                    .flat_map(|w| &w.sensors)
                    .filter(|c| c.is_altimeter())
                    .map(|c| c.name.as_str())
                    .collect();
                let found = match &r.sensor {
                    Some(n) => altimeters.contains(&n.as_str()),
                    None => !altimeters.is_empty(),
                };
                if !found {
                    return Err((
                        format!("{key}.sensor"),
                        match &r.sensor {
                            Some(n) => format!("no altimeter named `{n}` in [[world.sensor]]"),
                            None => {
                                "terrain following needs an altimeter in [[world.sensor]]".into()
                            }
                        },
                    ));
                }
            }
        }
    }
    Ok(())
}

fn waypoints(path: &str, r: &WaypointsReference) -> Check {
    if r.waypoints.len() < 2 {
        return Err((
            format!("{path}.waypoints"),
            format!(
                "a path needs at least 2 waypoints, got {}",
                r.waypoints.len()
            ),
        ));
    }
    if r.waypoints.iter().flatten().any(|v| !v.is_finite()) {
        return Err((
            format!("{path}.waypoints"),
            "every waypoint must be finite".into(),
        ));
    }
    if let Some(i) = r
        .waypoints
        .windows(2)
        .position(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 0.0)
    {
        return Err((
            format!("{path}.waypoints"),
            format!("waypoints {} and {} are the same point", i + 1, i + 2),
        ));
    }
    for (k, v) in [
        ("lookahead", r.lookahead),
        ("acceptance", r.acceptance),
        ("observer_k_f", r.observer_k_f),
    ] {
        if let Some(v) = v {
            positive(&format!("{path}.{k}"), v, k)?;
        }
    }
    r.law.check(path)
}

fn reference(path: &str, r: &Reference) -> Check {
    if let Some(m) = r.ref_model() {
        m.check(&format!("{path}.ref_model"))?;
    }
    if let Some(w) = r.prefilter_omega() {
        positive(
            &format!("{path}.prefilter_omega"),
            w,
            "the prefilter bandwidth (rad/s)",
        )?;
    }
    match r {
        Reference::Constant(_) => Ok(()),
        Reference::Steps(t) | Reference::Piecewise(t) => t.check(path),
        Reference::Waypoints(w) => waypoints(path, w),
        Reference::Altitude(a) => positive(&format!("{path}.value"), a.value, "the altitude (m)"),
        Reference::Sine(sine) => positive(&format!("{path}.period"), sine.period, "the period (s)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_reference_interpolates_between_its_points_and_holds_outside() {
        let r = Reference::Piecewise(TableReference {
            times: vec![10.0, 20.0, 40.0],
            values: Given::Si(vec![5.0, 15.0, 15.0]),
            prefilter_omega: None,
            ref_model: None,
        });
        for (t, want) in [
            (0.0, 5.0),
            (10.0, 5.0),
            (12.5, 7.5),
            (20.0, 15.0),
            (30.0, 15.0),
            (99.0, 15.0),
        ] {
            assert!((r.at(t) - want).abs() < 1e-12, "t = {t}: {}", r.at(t));
        }
    }
}
