//! From a parsed scene to everything a run needs, resolved once: the vehicle (nominal
//! parameters plus overrides and perturbation), the clock, the trim where something uses
//! it, the linear models the controllers are designed on, every controller designed, the
//! input limits, the schedules, and the true plant of a linear run.
//!
//! A [`Plan`] is read-only: every [`crate::Run`] of it starts from the same values, and
//! [`Plan::with_initial`] and [`Plan::with_duration`] give a changed plan rather than a
//! changed scene.

mod checks;
pub(crate) mod controllers;
mod models;
mod parts;
mod perturb;
mod vehicle;
mod waves;

use std::collections::BTreeMap;

use fathom_control::Plant;
use fathom_model::PerPlane;
use fathom_model::hull::Hull;
use fathom_model::vehicles::KindVisitor;
pub use fathom_model::{AnyVehicle, BuiltIn};
use fathom_scene::{CurrentSpec, InitialState, Plane, Scene, SimulationSpec};

pub use controllers::PlaneDesign;
pub use models::plant_of;
pub use parts::{
    Initial, MssLaw, PathLaw, PlanePlan, ReferenceFilter, ReferenceSource, Schedule, SetPlan,
    Station, Stepper, TimeReference, WorldPlan,
};
pub use perturb::perturb_plant;
pub use vehicle::vehicle_of;
pub use waves::WavesPlan;

use crate::SimError;

/// A scene resolved for running.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scene it was resolved from (for callers that report on it; a run reads the
    /// parts below).
    pub scene: Scene,
    /// The scene's name.
    pub name: String,
    /// The simulated vehicle (perturbed, for a nonlinear plant with uncertainty).
    pub vehicle: AnyVehicle,
    /// The step, control and logging rates.
    pub clock: Clock,
    /// The integrator of every step.
    pub stepper: Stepper,
    /// The initial-state components the scene sets (SI, rad).
    pub initial: Initial,
    /// The plane of a linear plant; `None` for the nonlinear vehicle.
    pub linear: Option<Plane>,
    /// The ocean current.
    pub current: Option<CurrentSpec>,
    /// The sea, drawn once, and the spheroid its loads act on.
    pub waves: Option<WavesPlan>,
    /// The matched disturbance `a sin(omega t)` on every plane input, as `(a, omega)`.
    pub disturbance: Option<(f64, f64)>,
    /// The world, when the scene has one (nonlinear plant).
    pub world: Option<WorldPlan>,
    /// Metrics leave out the first `settle` seconds after each reference step (s).
    pub settle: f64,
    /// The waypoint path drawn in a recording (NED, m); empty without waypoints.
    pub reference_path: Vec<[f64; 3]>,
    /// The operating speed (m/s): `[plant] speed`, or without it the initial `u`.
    pub speed: f64,
    /// The propeller speed of the operating point (rpm): the trim's, or without a trim the
    /// plant's `propeller_rpm` (else the initial `n_rpm`).
    pub n_trim_rpm: f64,
    /// The propeller command (rpm): `[plant] propeller_rpm`, else the operating point's.
    pub propeller_rpm: f64,
    /// The nominal plane models (controllers are designed on them).
    pub nominal: PerPlane<Plant>,
    /// `false` when no trim was made (a scene that needs none, or open-loop controllers on
    /// a vehicle that cannot trim at `speed`): no nominal models, so no lumped uncertainty
    /// (NaN).
    pub has_nominal: bool,
    /// The true plant of a linear run (the nominal model with the uncertainty applied).
    pub truth: Option<Plant>,
    /// The perturbation factors applied, by parameter name (for the report).
    pub perturbation: BTreeMap<String, f64>,
    /// The hull outline (of the nominal vehicle's dimensions).
    pub hull: Hull,
    /// Every controller set, planned: its planes' loops (controllers designed on the
    /// nominal models), schedules and station keeping.
    pub sets: Vec<SetPlan>,
    /// The plane input limit a controller without `input_max` gets: the seed paper's
    /// 0.5 rad for fins, the vehicle's own limit for other inputs (the Otter's `n_max`).
    pub input_limit: PerPlane<f64>,
}

/// The step, control and logging rates of a plan, in steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Integration step (s).
    pub h: f64,
    /// Control period (s).
    pub control_period: f64,
    /// Steps per control period.
    pub every_control: u64,
    /// Steps per logging interval.
    pub every_log: u64,
    /// Steps of the whole run.
    pub n_steps: u64,
}

impl Clock {
    fn new(sim: &SimulationSpec, log_rate: f64) -> Self {
        let h = sim.step;
        let control_period = sim.control_period();
        Self {
            h,
            control_period,
            every_control: ((control_period / h).round() as u64).max(1),
            every_log: ((1.0 / (log_rate * h)).round() as u64).max(1),
            n_steps: (sim.duration / h).round() as u64,
        }
    }
    /// The time of step `k` (s).
    pub fn t(&self, k: u64) -> f64 {
        k as f64 * self.h
    }
}

/// A scene value at `key` the simulator cannot use.
pub(crate) fn scene_err(key: &str, message: impl Into<String>) -> SimError {
    SimError::Scene {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// What the scene asks at `key` that the vehicle does not have.
pub(crate) fn unsupported(key: &str, message: impl Into<String>) -> SimError {
    SimError::Unsupported {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// Resolves a plan for the vehicle type the scene names.
struct Resolve<'a>(&'a Scene);

impl KindVisitor for Resolve<'_> {
    type Output = Result<Plan, SimError>;
    fn visit<V: BuiltIn>(self) -> Self::Output {
        Plan::resolve_for::<V>(self.0)
    }
}

/// What uses a trim in `scene`, as the key that uses it and why, when the scene has no
/// `[plant] speed` to trim at (given a speed, the trim is always made). `None`: nothing.
fn trim_user(scene: &Scene) -> Option<(String, String)> {
    if scene.plant.kind.is_linear() {
        let why = "a linear plant is the linear model at the trim".to_owned();
        return Some(("plant.kind".into(), why));
    }
    for (ci, set) in scene.controllers.iter().enumerate() {
        for plane in Plane::ALL {
            if let Some(spec) = set.plane(plane).filter(|s| !s.is_open_loop()) {
                let why = format!(
                    "the {plane} controller is designed on the linear model at the trim ({})",
                    spec.kind_name()
                );
                return Some((format!("controller[{ci}].{plane}"), why));
            }
        }
    }
    let init = &scene.vehicle.initial;
    if init.u.is_none() {
        let why = "the initial speed `u` is left to the trim (give `[vehicle] initial.u`)";
        return Some(("vehicle.initial".into(), why.into()));
    }
    if scene.plant.propeller_rpm.is_none() && init.n_rpm.is_none() {
        let why = "the propeller is left at the trim's speed (give `propeller_rpm`)";
        return Some(("plant".into(), why.into()));
    }
    None
}

/// The trim's propeller speed and nominal models, when a trim is made: `None` for a scene
/// without `speed` that needs none, and for open-loop fins on the nonlinear vehicle that
/// give the propeller where the vehicle cannot trim.
fn trimmed<V: BuiltIn>(
    scene: &Scene,
    nominal: &V,
) -> Result<Option<(f64, PerPlane<Plant>)>, SimError> {
    let Some(speed) = scene.plant.speed else {
        return match trim_user(scene) {
            Some((key, why)) => Err(scene_err(
                "plant.speed",
                format!("missing field `speed` (m/s, the trim speed): {why} (at `{key}`)"),
            )),
            None => Ok(None),
        };
    };
    let nonlinear = !scene.plant.kind.is_linear();
    match models::models(nominal, speed, scene.plant.model) {
        Ok((n, steering, diving)) => Ok(Some((n, PerPlane { steering, diving }))),
        // Open-loop fins on the nonlinear vehicle need no trim when the propeller is given.
        Err(_)
            if nonlinear
                && checks::open_loop_only(scene)
                && scene.plant.propeller_rpm.is_some() =>
        {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// The operating point of `scene`: `(speed, n_trim_rpm, propeller_rpm)`. `trim_n_rpm` is the
/// trim's propeller speed when a trim was made; without one, the initial `u` stands in for
/// the speed and `propeller_rpm` (else the initial `n_rpm`) for the trim's propeller.
/// Without a trim, `trim_user` has checked that both are given; a scene that gives neither
/// is refused at `plant.speed` all the same.
fn operating_point(scene: &Scene, trim_n_rpm: Option<f64>) -> Result<(f64, f64, f64), SimError> {
    let init = &scene.vehicle.initial;
    let missing = |what: &str| {
        scene_err(
            "plant.speed",
            format!("missing field `speed` (m/s, the trim speed): no trim, and no {what}"),
        )
    };
    let n_trim = trim_n_rpm
        .or(scene.plant.propeller_rpm)
        .or(init.n_rpm)
        .ok_or_else(|| missing("propeller speed (`propeller_rpm` or `initial.n_rpm`)"))?;
    let speed = scene
        .plant
        .speed
        .or(init.u)
        .ok_or_else(|| missing("initial speed `u`"))?;
    Ok((speed, n_trim, scene.plant.propeller_rpm.unwrap_or(n_trim)))
}

impl Plan {
    /// Resolve `scene`; errors name the scene key they are about.
    ///
    /// The scene is checked first as parsing checks a file (a scene built in code gets the
    /// same refusals), then resolved for its vehicle.
    pub fn resolve(scene: &Scene) -> Result<Self, SimError> {
        scene.check().map_err(|e| scene_err(&e.key, e.message))?;
        scene.vehicle.model.visit(Resolve(scene))
    }

    fn resolve_for<V: BuiltIn>(scene: &Scene) -> Result<Self, SimError> {
        let nonlinear = !scene.plant.kind.is_linear();
        checks::check_planes::<V>(scene)?;
        let uncertainty = scene.environment.uncertainty.filter(|u| u.percent > 0.0);
        let (params, nominal) = vehicle::nominal_of::<V>(&scene.vehicle)?;
        checks::check_station(scene, &nominal)?;
        let trim = trimmed(scene, &nominal)?;
        let has_nominal = trim.is_some();
        let (speed, n_trim_rpm, propeller_rpm) = operating_point(scene, trim.map(|t| t.0))?;
        let none = models::NO_MODEL;
        let planes = trim.map_or(
            PerPlane {
                steering: none,
                diving: none,
            },
            |t| t.1,
        );
        let linear = scene.plant.kind.linear_plane();
        let mut perturbation = BTreeMap::new();
        let simulated = match (nonlinear, uncertainty) {
            (true, Some(u)) => {
                let (pp, f) = perturb::perturb::<V>(&params, &u)?;
                perturbation = f;
                V::build(pp, &scene.vehicle.physics)
                    .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?
            }
            _ => nominal.clone(),
        };
        let truth = linear.map(|plane| match uncertainty {
            Some(u) => {
                let (t, f) = perturb_plant(&planes[plane], plane, &u);
                perturbation = f;
                t
            }
            None => planes[plane],
        });
        let limit = |plane: Plane| {
            V::input_of(plane)
                .and_then(|i| nominal.input_limit(i))
                .unwrap_or(fathom_scene::DEFAULT_FIN_MAX)
        };
        let clock = Clock::new(&scene.simulation, scene.output.log_rate);
        let vehicle: AnyVehicle = simulated.into();
        let schedules = checks::schedules::<V>(scene)?;
        let hull = nominal.hull();
        check_contact(scene, &vehicle, &hull)?;
        let waves = waves::waves_of(scene, &hull)?;
        let input_limit = PerPlane {
            steering: limit(Plane::Steering),
            diving: limit(Plane::Diving),
        };
        let designs = controllers::design_all(scene, &planes, clock.control_period)?;
        let hull_length = hull.length();
        let sets = scene
            .controllers
            .iter()
            .zip(designs)
            .zip(schedules)
            .map(|((set, designs), schedules)| {
                let schedules = schedules
                    .iter()
                    .map(|(i, s)| (*i, Schedule::of(s)))
                    .collect();
                let sizes = (hull_length, clock.control_period);
                parts::set_plan(scene, set, designs, &input_limit, schedules, sizes)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            input_limit,
            sets,
            stepper: Stepper::new(&scene.simulation)?,
            initial: Initial::from(&scene.vehicle.initial),
            linear,
            current: scene.environment.current,
            waves,
            disturbance: scene
                .environment
                .disturbance
                .map(|d| (d.amplitude, d.omega)),
            world: scene.world.as_ref().map(WorldPlan::of),
            settle: scene.output.settle,
            reference_path: parts::reference_path(scene),
            name: scene.name.clone(),
            scene: scene.clone(),
            vehicle,
            clock,
            speed,
            hull,
            n_trim_rpm,
            propeller_rpm,
            nominal: planes,
            has_nominal,
            truth,
            perturbation,
        })
    }

    /// The initial state the runs start from (the scene's `[vehicle] initial`).
    pub fn initial(&self) -> InitialState {
        self.scene.vehicle.initial
    }

    /// This plan with the runs starting from `initial` instead: the trim and the designs
    /// stay (they do not depend on it); a plan without a trim is checked again, since its
    /// initial speed and propeller stand in for the trim's.
    pub fn with_initial(mut self, initial: InitialState) -> Result<Self, SimError> {
        self.scene.vehicle.initial = initial;
        self.initial = Initial::from(&initial);
        self.reference_path = parts::reference_path(&self.scene);
        if self.scene.plant.speed.is_none() {
            if let Some((key, why)) = trim_user(&self.scene) {
                return Err(scene_err(
                    &key,
                    format!("this plan has no trim (no `[plant] speed`): {why}"),
                ));
            }
            (self.speed, self.n_trim_rpm, self.propeller_rpm) = operating_point(&self.scene, None)?;
        }
        Ok(self)
    }

    /// This plan simulating `secs` instead of the scene's duration (a command line's
    /// `--duration`, the Python package's `duration=`); refused when not a number of
    /// seconds > 0, or shorter than one step (the run would take none).
    pub fn with_duration(mut self, secs: f64) -> Result<Self, SimError> {
        self.scene
            .set_duration(secs)
            .map_err(|m| scene_err("simulation.duration", m))?;
        self.clock = Clock::new(&self.scene.simulation, self.scene.output.log_rate);
        Ok(self)
    }
}

/// A responding world's contact laws, checked against the vehicle's weight and the step.
fn check_contact(scene: &Scene, vehicle: &AnyVehicle, hull: &Hull) -> Result<(), SimError> {
    use crate::hull::HullParts;
    if let Some(w) = &scene.world
        && w.on_collision == fathom_scene::CollisionAction::Respond
    {
        let mp = vehicle.mass_properties();
        let points = hull.contact_points().len();
        crate::world::check_contact(w, points, mp.mass, mp.g, scene.simulation.step)?;
    }
    Ok(())
}
