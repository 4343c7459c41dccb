//! The scene schema. Every key is documented in `docs/SCENES.md`; units are SI and radians,
//! except keys ending in `_deg` (degrees) and `_rpm`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// A whole scene: one file, one run (or several compared runs, one per controller set).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name, used in summaries and entity paths.
    pub name: String,
    /// One line on what the scene shows.
    #[serde(default)]
    pub description: String,
    /// The vehicle.
    #[serde(deserialize_with = "crate::table::one")]
    pub vehicle: VehicleSpec,
    /// What is simulated: the nonlinear vehicle or a linear plane model.
    #[serde(deserialize_with = "crate::table::one")]
    pub plant: PlantSpec,
    /// Duration, steps, integrator and control rate.
    #[serde(deserialize_with = "crate::table::one")]
    pub simulation: SimulationSpec,
    /// Reference trajectories per plane.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub reference: ReferenceSpec,
    /// Disturbances, parametric uncertainty and currents.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub environment: EnvironmentSpec,
    /// Controller sets; each is simulated on its own and recorded under its name.
    #[serde(rename = "controller", deserialize_with = "crate::table::many")]
    pub controllers: Vec<ControllerSet>,
    /// Output files and rates.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub output: OutputSpec,
    /// Seabed, obstacles and range sensors (nonlinear plant).
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub world: Option<WorldSpec>,
}

impl Scene {
    /// Simulate `secs` instead of the scene's duration (a command line's `--duration`, the
    /// Python package's `duration=`); refused when not a number of seconds > 0, or shorter
    /// than one step (the run would take none).
    pub fn set_duration(&mut self, secs: f64) -> Result<(), String> {
        if !(secs.is_finite() && secs > 0.0) {
            return Err(format!(
                "the duration must be a number of seconds > 0, got {secs}"
            ));
        }
        if secs < self.simulation.step {
            return Err(format!(
                "the duration {secs} s is shorter than the scene's step ({} s): the run would take no step",
                self.simulation.step
            ));
        }
        self.simulation.duration = secs;
        Ok(())
    }

    /// Give the scene's random draws this seed: the parametric uncertainty's (when the scene
    /// has one) and a Gauss-Markov current's. A scene without either is unchanged, and
    /// `false` says so.
    pub fn reseed(&mut self, seed: u64) -> bool {
        let mut drawn = false;
        if let Some(u) = self.environment.uncertainty.as_mut() {
            u.seed = seed;
            drawn = true;
        }
        if let Some(CurrentVariation::GaussMarkov { seed: s, .. }) =
            self.environment.current.as_mut().map(|c| &mut c.variation)
        {
            *s = seed;
            drawn = true;
        }
        drawn
    }
}

pub use fathom_model::{Physics, VehicleKind};

/// The vehicle: model, parameter overrides, initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// A built-in vehicle's name (`fathom_model::VehicleKind::NAMES`).
    pub model: VehicleKind,
    /// `mss` (default: reproduce MSS), `corrected` (every correction), or
    /// `{ only = ["name", ...] }` (the named corrections, docs/MODEL.md).
    #[serde(default)]
    pub physics: Physics,
    /// Parameter overrides by name (SNAME names such as `Z_w`, or `weight`, `z_g`, ...).
    #[serde(default)]
    pub params: BTreeMap<String, f64>,
    /// Initial state; an unset `u` is `plant.speed`, an unset propeller the trim's there.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub initial: InitialState,
    /// For `model = "file"`: the vehicle file, relative to the scene (default: the shipped
    /// `vehicles/bluerov2_heavy.toml`).
    pub file: Option<std::path::PathBuf>,
    /// The vehicle file's contents, read and checked when the scene is parsed.
    #[serde(skip)]
    pub definition: Option<fathom_model::vehicles::file::VehicleFile>,
}

/// Initial state components (SI; angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "the state names")]
pub struct InitialState {
    pub u: Option<f64>,
    pub v: Option<f64>,
    pub w: Option<f64>,
    pub p: Option<f64>,
    pub q: Option<f64>,
    pub r: Option<f64>,
    pub x: Option<f64>,
    pub y: Option<f64>,
    pub z: Option<f64>,
    pub phi_deg: Option<f64>,
    pub theta_deg: Option<f64>,
    pub psi_deg: Option<f64>,
    pub delta_r_deg: Option<f64>,
    pub delta_s_deg: Option<f64>,
    pub n_rpm: Option<f64>,
}

impl InitialState {
    /// The keys, as a scene's `[vehicle] initial` names them.
    pub const KEYS: [&'static str; 15] = [
        "u",
        "v",
        "w",
        "p",
        "q",
        "r",
        "x",
        "y",
        "z",
        "phi_deg",
        "theta_deg",
        "psi_deg",
        "delta_r_deg",
        "delta_s_deg",
        "n_rpm",
    ];

    fn slot(&mut self, key: &str) -> Option<&mut Option<f64>> {
        Some(match key {
            "u" => &mut self.u,
            "v" => &mut self.v,
            "w" => &mut self.w,
            "p" => &mut self.p,
            "q" => &mut self.q,
            "r" => &mut self.r,
            "x" => &mut self.x,
            "y" => &mut self.y,
            "z" => &mut self.z,
            "phi_deg" => &mut self.phi_deg,
            "theta_deg" => &mut self.theta_deg,
            "psi_deg" => &mut self.psi_deg,
            "delta_r_deg" => &mut self.delta_r_deg,
            "delta_s_deg" => &mut self.delta_s_deg,
            "n_rpm" => &mut self.n_rpm,
            _ => return None,
        })
    }

    /// Set the component `key` (a scene key, in its unit) to `value`; `Err` for a key the
    /// table does not have or a value that is not finite.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("initial `{key}` must be finite, got {value}"));
        }
        match self.slot(key) {
            Some(slot) => {
                *slot = Some(value);
                Ok(())
            }
            None => Err(format!(
                "no initial-state key `{key}`; the keys are: {}",
                Self::KEYS.join(", ")
            )),
        }
    }

    /// The components that are set, as `(key, value)` in the order of [`Self::KEYS`].
    pub fn given(&self) -> Vec<(&'static str, f64)> {
        let mut copy = *self;
        Self::KEYS
            .iter()
            .filter_map(|k| copy.slot(k).and_then(|v| v.map(|v| (*k, v))))
            .collect()
    }
}

/// Linear or nonlinear plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// The full nonlinear 6-DOF vehicle.
    Nonlinear,
    /// A linear single-plane model (steering or diving) at `speed`.
    Linear,
}

pub use fathom_model::Plane;

/// Which linear model: the seed paper's (eq. 14, 19) or the Jacobian sub-block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinearModelKind {
    /// Seed eq. 14 (steering) and eq. 19 (diving), from the coefficients.
    Paper,
    /// The sub-block of the numerical linearization.
    Jacobian,
}

/// The plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// `nonlinear` or `linear`.
    pub kind: PlantKind,
    /// For a linear plant: `steering` or `diving`.
    pub plane: Option<Plane>,
    /// Linear model the controllers are designed on (and, for a linear plant, simulated);
    /// default: the paper's where the vehicle has them, else the Jacobian's.
    pub model: Option<LinearModelKind>,
    /// Trim forward speed (m/s): the linearization point and the initial speed. Needed only
    /// where a trim is used (a linear plant, a designed controller, an initial speed or
    /// propeller speed left to the trim); given, the trim is always made.
    pub speed: Option<f64>,
    /// Propeller command (rpm); default: the trim propeller speed.
    pub propeller_rpm: Option<f64>,
}

/// Time integrators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Classic fixed-step RK4.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4) over each step.
    Dopri5,
}

fn default_step() -> f64 {
    0.01
}
fn default_rtol() -> f64 {
    1e-8
}
fn default_atol() -> f64 {
    1e-10
}

/// Duration and rates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time (s).
    pub duration: f64,
    /// Integrator step (s); for `dopri5` the interval it must reach.
    #[serde(default = "default_step")]
    pub step: f64,
    /// `rk4` or `dopri5`.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Control period (s), a whole multiple of `step`; default `step`.
    pub control_period: Option<f64>,
    /// Relative tolerance of `dopri5`.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance of `dopri5`.
    #[serde(default = "default_atol")]
    pub atol: f64,
}

impl SimulationSpec {
    /// The control period (s).
    pub fn control_period(&self) -> f64 {
        self.control_period.unwrap_or(self.step)
    }
}

/// References per plane.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct ConstantReference {
    pub value: Option<f64>,
    pub value_deg: Option<f64>,
    pub prefilter_omega: Option<f64>,
}

/// `kind = "steps"` or `"piecewise"`: values at times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct TableReference {
    pub times: Vec<f64>,
    #[serde(default)]
    pub values: Vec<f64>,
    #[serde(default)]
    pub values_deg: Vec<f64>,
    pub prefilter_omega: Option<f64>,
}

impl TableReference {
    /// The values in SI units (rad or m).
    fn si_values(&self) -> Vec<f64> {
        if self.values.is_empty() {
            self.values_deg.iter().map(|v| v.to_radians()).collect()
        } else {
            self.values.clone()
        }
    }
    /// The value that holds at `t` (piecewise constant).
    fn step_at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        match self.values.get(i) {
            Some(v) => *v,
            None => self.values_deg.get(i).map_or(0.0, |v| v.to_radians()),
        }
    }
}

/// `kind = "sine"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct SineReference {
    pub amplitude: Option<f64>,
    pub amplitude_deg: Option<f64>,
    /// Period (s).
    pub period: f64,
    pub offset: Option<f64>,
    pub offset_deg: Option<f64>,
    pub prefilter_omega: Option<f64>,
}

/// `kind = "waypoints"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsReference {
    /// The path's points `[north, east]` (m).
    pub waypoints: Vec<[f64; 2]>,
    /// Lookahead distance (m); default twice the hull length.
    pub lookahead: Option<f64>,
    /// Radius of acceptance around each waypoint (m); default the lookahead.
    pub acceptance: Option<f64>,
    /// Bandwidth of the prefilter (rad/s).
    pub prefilter_omega: Option<f64>,
}

/// `kind = "altitude"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

    /// `true` for a piecewise-constant reference (each change starts a metrics segment).
    pub fn is_stepwise(&self) -> bool {
        matches!(self, Reference::Constant(_) | Reference::Steps(_))
    }

    /// Value at time t in SI units (rad or m).
    pub fn at(&self, t: f64) -> f64 {
        let deg =
            |rad: Option<f64>, deg: Option<f64>| rad.or(deg.map(f64::to_radians)).unwrap_or(0.0);
        match self {
            Reference::Constant(r) => deg(r.value, r.value_deg),
            Reference::Steps(r) => r.step_at(t),
            Reference::Piecewise(r) => piecewise_linear(&r.times, &r.si_values(), t),
            // Set from the vehicle's state by the runner's guidance, not from time.
            Reference::Waypoints(_) | Reference::Altitude(_) => f64::NAN,
            Reference::Sine(r) => {
                let a = deg(r.amplitude, r.amplitude_deg);
                let o = deg(r.offset, r.offset_deg);
                o + a * (2.0 * std::f64::consts::PI * t / r.period).sin()
            }
        }
    }
}

/// Disturbances, uncertainty and currents.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// Amplitude (rad of equivalent fin angle).
    pub amplitude: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
}

/// Named perturbation patterns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UncertaintyPattern {
    /// Damping and control effectiveness reduced, couplings increased (see docs/PAPER.md).
    #[default]
    Adverse,
    /// Each entry scaled by `1 + delta`, delta uniform in [-p, p] from `seed`.
    Random,
}

/// Parametric uncertainty of `percent` on the hydrodynamic entries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

/// One plane's controller: its `kind` and that kind's keys. A key of another kind (a `kp`
/// on a `ude-smc`) is an error at its line that lists the kind's keys. Defaults live here,
/// in the `default_*` functions, and `docs/SCENES.md` states the same (a test compares).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// Seed eq. 30 + 31 + 39.
    UdeSmc(UdeSmcSpec),
    /// Seed eq. 55.
    Smc(SmcSpec),
    /// Seed eq. 54.
    Pid(PidSpec),
    /// A fin command schedule (`times`, `values` or `values_deg`).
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
/// The default fin limit (rad), the seed paper's runs.
pub const DEFAULT_FIN_MAX: f64 = 0.5;

/// UDE-based sliding mode control (seed eq. 30, 31, 39).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct UdeSmcSpec {
    /// Sliding surface S, given.
    pub surface: Option<[f64; 3]>,
    /// Sliding surface designed by LQR with these state weights.
    pub surface_lqr: Option<[f64; 3]>,
    #[serde(default = "default_k")]
    pub k: f64,
    #[serde(default = "default_tau")]
    pub tau: f64,
    /// Integrate eq. 39 as printed (winds up while the fin saturates).
    #[serde(default)]
    pub paper_form: bool,
    /// The input's magnitude limit, in its unit (`fin_max` is the older name).
    #[serde(alias = "fin_max")]
    pub input_max: Option<f64>,
    pub fin_max_deg: Option<f64>,
    pub fin_rate_deg: Option<f64>,
}

/// Sliding mode control with a known bound (seed eq. 55).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct SmcSpec {
    pub surface: Option<[f64; 3]>,
    pub surface_lqr: Option<[f64; 3]>,
    #[serde(default = "default_k")]
    pub k: f64,
    /// The bound on the lumped uncertainty (rad): no default suits every plant.
    pub rho: f64,
    pub boundary_layer: Option<f64>,
    #[serde(default)]
    pub paper_form: bool,
    /// The input's magnitude limit, in its unit (`fin_max` is the older name).
    #[serde(alias = "fin_max")]
    pub input_max: Option<f64>,
    pub fin_max_deg: Option<f64>,
    pub fin_rate_deg: Option<f64>,
}

/// PID (seed eq. 54), with given gains or gains designed by loop shaping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct PidSpec {
    pub kp: Option<f64>,
    pub ki: Option<f64>,
    pub kd: Option<f64>,
    /// PID gains designed on the nominal linear model instead of given.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub tune: Option<PidTune>,
    #[serde(default = "default_derivative_filter")]
    pub derivative_filter: f64,
    /// The input's magnitude limit, in its unit (`fin_max` is the older name).
    #[serde(alias = "fin_max")]
    pub input_max: Option<f64>,
    pub fin_max_deg: Option<f64>,
    pub fin_rate_deg: Option<f64>,
}

/// A fin command schedule: `values[i]` (rad, or `values_deg`) from `times[i]` on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs, reason = "documented in docs/SCENES.md")]
pub struct OpenLoopSpec {
    pub times: Vec<f64>,
    #[serde(default)]
    pub values: Vec<f64>,
    #[serde(default)]
    pub values_deg: Vec<f64>,
    /// The input's magnitude limit, in its unit (`fin_max` is the older name).
    #[serde(alias = "fin_max")]
    pub input_max: Option<f64>,
    pub fin_max_deg: Option<f64>,
    pub fin_rate_deg: Option<f64>,
}

impl OpenLoopSpec {
    /// The open-loop command at time t (rad).
    pub fn schedule(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t);
        let pick = |v: &[f64]| {
            if i == 0 {
                v.first().copied()
            } else {
                v.get(i - 1).copied()
            }
        };
        pick(&self.values)
            .or(pick(&self.values_deg).map(f64::to_radians))
            .unwrap_or(0.0)
    }
}

/// The fin keys every controller kind has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinKeys {
    /// The input's magnitude limit, in its unit (rad for a fin; the key `input_max`, or
    /// its older name `fin_max`).
    pub input_max: Option<f64>,
    /// Fin limit (deg).
    pub fin_max_deg: Option<f64>,
    /// Fin rate limit (deg/s); none by default.
    pub fin_rate_deg: Option<f64>,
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

    /// The fin keys of whichever kind.
    pub fn fins(&self) -> FinKeys {
        let (input_max, fin_max_deg, fin_rate_deg) = match self {
            ControllerSpec::UdeSmc(c) => (c.input_max, c.fin_max_deg, c.fin_rate_deg),
            ControllerSpec::Smc(c) => (c.input_max, c.fin_max_deg, c.fin_rate_deg),
            ControllerSpec::Pid(c) => (c.input_max, c.fin_max_deg, c.fin_rate_deg),
            ControllerSpec::OpenLoop(c) => (c.input_max, c.fin_max_deg, c.fin_rate_deg),
        };
        FinKeys {
            input_max,
            fin_max_deg,
            fin_rate_deg,
        }
    }

    /// The fin limit (rad); default [`DEFAULT_FIN_MAX`].
    pub fn fin_max(&self) -> f64 {
        self.fin_max_or(DEFAULT_FIN_MAX)
    }

    /// The input limit as the scene gives it (`input_max`, or `fin_max_deg` in rad), else
    /// `default` (the vehicle's own, for an input that is not a fin).
    pub fn fin_max_or(&self, default: f64) -> f64 {
        let f = self.fins();
        f.input_max
            .or(f.fin_max_deg.map(f64::to_radians))
            .unwrap_or(default)
    }
}

/// One controller set: a controller per plane, simulated together.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSet {
    /// Name, the entity path segment in the recording.
    pub name: String,
    /// Steering controller.
    pub steering: Option<ControllerSpec>,
    /// Diving controller.
    pub diving: Option<ControllerSpec>,
    /// Open-loop schedules of the vehicle's other command channels, by channel name (as in
    /// `fathom eval`'s command columns, such as `n_com_rpm` or `n_rpm`), in the channel's
    /// unit (rpm, rad); a channel a plane controller drives cannot be scheduled.
    #[serde(default)]
    pub schedule: BTreeMap<String, Schedule>,
    /// Station keeping: a PID per degree of freedom on the position and heading, giving a
    /// body wrench that the vehicle's thrust allocation turns into thruster commands.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub station: Option<StationSpec>,
}

/// Hold a position, level attitude and heading (dynamic positioning): per DOF
/// `x y z phi theta psi`, a PID on the error in the body axes (the NED position error
/// turned by the heading), its output the body force X, Y, Z or moment K, M, N, through the
/// vehicle's allocation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationSpec {
    /// The NED position to hold (m).
    pub position: [f64; 3],
    /// The heading to hold (deg).
    #[serde(default)]
    pub heading_deg: f64,
    /// Proportional gains `[x y z phi theta psi]` (N/m, N m/rad), >= 0.
    pub kp: [f64; 6],
    /// Integral gains (N/(m s), N m/(rad s)), >= 0.
    #[serde(default)]
    pub ki: [f64; 6],
    /// Derivative gains on the body velocities `u v w p q r` (N s/m, N m s/rad), >= 0.
    #[serde(default)]
    pub kd: [f64; 6],
}

impl ControllerSet {
    /// The controller of `plane`, if the set has one.
    pub fn plane(&self, plane: Plane) -> Option<&ControllerSpec> {
        match plane {
            Plane::Steering => self.steering.as_ref(),
            Plane::Diving => self.diving.as_ref(),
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

/// A command held piecewise constant: `values[i]` from `times[i]` on (and `values[0]`
/// before `times[0]`), sampled at each step's start time (zero-order hold, as MSS-style RK4
/// loops do).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Schedule {
    /// Switching times (s), increasing.
    pub times: Vec<f64>,
    /// The command from each time on, in the channel's unit.
    pub values: Vec<f64>,
}

impl Schedule {
    /// The command at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        self.values.get(i).copied().unwrap_or(f64::NAN)
    }
}

/// PID design by loop shaping on the nominal plane model (`fathom_control::pid::tune`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// Linear interpolation through `(times[i], values[i])`, held outside; `times` increasing.
fn piecewise_linear(times: &[f64], values: &[f64], t: f64) -> f64 {
    let n = times.len().min(values.len());
    if n == 0 {
        return 0.0;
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

/// What a collision does to the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionAction {
    /// The default: the contact pushes back (a spring-damper with friction at each contact
    /// point of the hull, in the equations of motion; docs/WORLD.md), and is recorded.
    #[default]
    Respond,
    /// Recorded as an event; the vehicle passes through and the run goes on.
    Record,
    /// Recorded, and the run stops there (a failed run, exit code 1).
    Stop,
}

/// How a contact pushes back (`on_collision = "respond"`), world-wide in `[world.contact]`
/// or per object (`contact = { ... }` on the seabed or an obstacle, over the world's).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Normal stiffness of each contact point of the hull (N/m); default: the vehicle's
    /// weight over 1 cm (`m g / 0.01`).
    pub stiffness: Option<f64>,
    /// Coefficient of restitution of an impact, in [0.01, 1]; default 0.5.
    pub restitution: Option<f64>,
    /// Coulomb friction coefficient mu >= 0; default 0.5.
    pub friction: Option<f64>,
    /// Sliding speed over which friction reaches mu F_n (m/s, the regularisation of
    /// Coulomb's law: mu F_n tanh(v / slip_speed)); default 0.01.
    pub slip_speed: Option<f64>,
}

impl ContactSpec {
    /// `self` with the keys it leaves unset taken from `base`.
    pub fn over(&self, base: &ContactSpec) -> ContactSpec {
        ContactSpec {
            stiffness: self.stiffness.or(base.stiffness),
            restitution: self.restitution.or(base.restitution),
            friction: self.friction.or(base.friction),
            slip_speed: self.slip_speed.or(base.slip_speed),
        }
    }
}

/// The default coefficient of restitution.
pub const DEFAULT_RESTITUTION: f64 = 0.5;
/// The default friction coefficient.
pub const DEFAULT_FRICTION: f64 = 0.5;
/// The default slip speed (m/s).
pub const DEFAULT_SLIP_SPEED: f64 = 0.01;
/// The default stiffness: the vehicle's weight over this penetration (m).
pub const DEFAULT_PENETRATION_SCALE: f64 = 0.01;

/// The world around the vehicle: everything in NED (x north, y east, z down, m).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// `respond` (default: the contact pushes back), `record` or `stop`.
    #[serde(default)]
    pub on_collision: CollisionAction,
    /// How contacts push back (for `respond`): stiffness, restitution, friction.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub contact: ContactSpec,
    /// The seabed: flat, or a depth grid.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub seabed: Option<SeabedSpec>,
    /// Obstacles.
    #[serde(default, rename = "obstacle")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Range sensors on the vehicle.
    #[serde(default, rename = "sensor", deserialize_with = "crate::table::many")]
    pub sensors: Vec<SensorSpec>,
}

/// The seabed: `depth` for a flat one, or a grid of depths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeabedSpec {
    /// Flat seabed at this depth (m, down positive).
    pub depth: Option<f64>,
    /// Depth grid (m): `depths[i][j]` at north `x0 + i dx`, east `y0 + j dy`.
    #[serde(default)]
    pub depths: Vec<Vec<f64>>,
    /// The grid from a CSV file of depths (rows north, columns east, no header), relative to
    /// the scene file.
    pub csv: Option<PathBuf>,
    /// North of the grid's first row (m).
    #[serde(default)]
    pub x0: f64,
    /// East of the grid's first column (m).
    #[serde(default)]
    pub y0: f64,
    /// Row spacing, north (m).
    pub dx: Option<f64>,
    /// Column spacing, east (m).
    pub dy: Option<f64>,
    /// Each grid cell split into `subdivide` x `subdivide` cells by bilinear interpolation
    /// before it is triangulated (1: the grid as given).
    #[serde(default = "default_subdivide")]
    pub subdivide: usize,
    /// The seabed's contact, over `[world.contact]`.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub contact: ContactSpec,
}

fn default_subdivide() -> usize {
    1
}

/// An obstacle's shape by `shape`, with that shape's keys (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ObstacleShape {
    /// A box of `half_extents = [a, b, c]` along its x, y, z.
    Box {
        /// Half extents (m).
        half_extents: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along its z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half its height (m).
        half_height: f64,
    },
    /// A capsule: a segment along its z axis, swept by a sphere.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half the segment's length (m).
        half_height: f64,
    },
}

/// One obstacle with its pose in NED.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleSpec {
    /// Name, reported in collision events.
    pub name: String,
    /// Centre in NED (m).
    pub position: [f64; 3],
    /// Attitude `[roll, pitch, yaw]` (deg, zyx as the vehicle's); default level.
    pub attitude_deg: [f64; 3],
    /// The shape and its size.
    pub shape: ObstacleShape,
    /// The obstacle's contact, over `[world.contact]`.
    pub contact: ContactSpec,
}

impl<'de> Deserialize<'de> for ObstacleSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = crate::tagged::Parts::read(d)?;
        Ok(Self {
            name: t.take("name", || None)?,
            position: t.take("position", || None)?,
            attitude_deg: t.take("attitude_deg", || Some([0.0; 3]))?,
            contact: t
                .take("contact", || {
                    Some(crate::table::Table(ContactSpec::default()))
                })?
                .0,
            shape: t.kind("shape", None, "obstacle")?,
        })
    }
}

/// Default sonar beams.
pub fn default_beams() -> usize {
    5
}
/// Default sonar fan width (deg).
pub fn default_fov_deg() -> f64 {
    60.0
}
/// Default sensor update rate (Hz).
pub const DEFAULT_SENSOR_RATE: f64 = 10.0;

/// Range sensor kinds, with each kind's keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SensorKind {
    /// One ray, down by default.
    Altimeter {},
    /// A horizontal fan of `beams` rays over `fov_deg`, forward by default.
    Sonar {
        /// Number of beams (default 5).
        #[serde(default = "default_beams")]
        beams: usize,
        /// The fan's width (deg, default 60).
        #[serde(default = "default_fov_deg")]
        fov_deg: f64,
    },
}

/// A range sensor: rays from a mounting pose on the body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensorSpec {
    /// Name (unique).
    pub name: String,
    /// Mounting position in the body frame (m); default the origin.
    pub position: [f64; 3],
    /// Mounting attitude `[roll, pitch, yaw]` (deg) of the sensor frame, whose x axis is the
    /// boresight; default: pitch -90 (down) for an altimeter, 0 (forward) for a sonar.
    pub attitude_deg: Option<[f64; 3]>,
    /// Maximum range (m).
    pub max_range: f64,
    /// Update rate (Hz); default [`DEFAULT_SENSOR_RATE`].
    pub rate: f64,
    /// Standard deviation of the range noise (m), Gaussian, seeded; default 0.
    pub noise_std: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// The kind and its keys.
    pub kind: SensorKind,
}

impl SensorSpec {
    /// `true` for an altimeter.
    pub fn is_altimeter(&self) -> bool {
        matches!(self.kind, SensorKind::Altimeter {})
    }
}

impl<'de> Deserialize<'de> for SensorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = crate::tagged::Parts::read(d)?;
        Ok(Self {
            name: t.take("name", || None)?,
            position: t.take("position", || Some([0.0; 3]))?,
            attitude_deg: t.take("attitude_deg", || Some(None))?,
            max_range: t.take("max_range", || None)?,
            rate: t.take("rate", || Some(DEFAULT_SENSOR_RATE))?,
            noise_std: t.take("noise_std", || Some(0.0))?,
            seed: t.take("seed", || Some(0))?,
            kind: t.kind("kind", None, "sensor")?,
        })
    }
}

fn default_log_rate() -> f64 {
    20.0
}
fn default_settle() -> f64 {
    60.0
}

/// Output files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Rerun recording (.rrd).
    pub recording: Option<PathBuf>,
    /// CSV of the logged signals.
    pub csv: Option<PathBuf>,
    /// Metrics (JSON).
    pub metrics: Option<PathBuf>,
    /// Logging rate (Hz).
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Time after each reference change excluded from the tracking-error metrics (s).
    #[serde(default = "default_settle")]
    pub settle: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            recording: None,
            csv: None,
            metrics: None,
            log_rate: default_log_rate(),
            settle: default_settle(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_reference_interpolates_between_its_points_and_holds_outside() {
        let r = Reference::Piecewise(TableReference {
            times: vec![10.0, 20.0, 40.0],
            values: vec![5.0, 15.0, 15.0],
            values_deg: vec![],
            prefilter_omega: None,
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
