//! From a validated scene to everything a run needs: the vehicle (nominal parameters plus
//! overrides and perturbation), the trim, the linear models the controllers are designed
//! on, and the true plant of a linear run.

use std::collections::BTreeMap;

use fathom_control::Plant;
use fathom_model::PerPlane;
use fathom_model::hull::Hull;
use fathom_model::linearize::{LinearModel, linearize, trim};
use fathom_model::vehicles::KindVisitor;
pub use fathom_model::{AnyVehicle, BuiltIn};
use fathom_model::{Parameters, Slot};
use fathom_scene::{
    LinearModelKind, Plane, PlantKind, Scene, Uncertainty, UncertaintyPattern, VehicleSpec,
};
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

use crate::SimError;

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scene it was built from.
    pub scene: Scene,
    /// The simulated vehicle (perturbed, for a nonlinear plant with uncertainty).
    pub vehicle: AnyVehicle,
    /// Trim propeller speed of the nominal vehicle (rpm); for a scene with only open-loop
    /// controllers that cannot trim, the plant's `propeller_rpm`.
    pub n_trim_rpm: f64,
    /// The nominal plane models (controllers are designed on them).
    pub nominal: PerPlane<Plant>,
    /// `false` when the scene has only open-loop controllers and the vehicle could not be
    /// trimmed at `plant.speed`: no nominal models, so no lumped uncertainty (NaN).
    pub has_nominal: bool,
    /// The true plant of a linear run (the nominal model with the uncertainty applied).
    pub truth: Option<Plant>,
    /// The perturbation factors applied, by parameter name (for the report).
    pub perturbation: BTreeMap<String, f64>,
    /// The hull outline (of the nominal vehicle's dimensions).
    pub hull: Hull,
    /// Per controller set, its open-loop schedules as (command channel index, schedule).
    pub schedules: Vec<Vec<(usize, fathom_scene::Schedule)>>,
    /// The plane input limit a controller without `fin_max` gets: the seed paper's
    /// 0.5 rad for fins, the vehicle's own limit for other inputs (the Otter's `n_max`).
    pub input_limit: PerPlane<f64>,
}

/// Each set's schedules on the vehicle's command channels, refusing a channel it does not
/// have or one a plane controller of the set drives.
fn schedules<V: BuiltIn>(
    scene: &Scene,
) -> Result<Vec<Vec<(usize, fathom_scene::Schedule)>>, SimError> {
    let mut all = Vec::new();
    for (ci, set) in scene.controllers.iter().enumerate() {
        let mut resolved = Vec::new();
        for (name, sched) in &set.schedule {
            let key = format!("controller[{ci}].schedule.{name}");
            let Some(i) = V::COMMAND_NAMES.iter().position(|n| n == name) else {
                return Err(scene_err(
                    &key,
                    format!(
                        "{} has no command channel `{name}` (it has: {})",
                        V::NAME,
                        V::COMMAND_NAMES.join(", ")
                    ),
                ));
            };
            for (plane, spec) in [
                (Plane::Steering, &set.steering),
                (Plane::Diving, &set.diving),
            ] {
                let channel = V::input_of(plane).and_then(V::input_channel);
                if spec.is_some() && channel == Some(i) {
                    return Err(scene_err(
                        &key,
                        format!("`{name}` is driven by this set's {plane} controller"),
                    ));
                }
            }
            resolved.push((i, sched.clone()));
        }
        all.push(resolved);
    }
    Ok(all)
}

fn scene_err(key: &str, message: impl Into<String>) -> SimError {
    SimError::Scene {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// The largest whole-number parameter (a count of strips, ...) a scene may set.
const MAX_COUNT: f64 = 100_000.0;

/// Apply `overrides` by parameter name to a copy of `defaults`, through its typed slots.
fn with_params<P: Parameters + Clone>(
    defaults: &P,
    overrides: &BTreeMap<String, f64>,
    vehicle: &str,
) -> Result<P, SimError> {
    let mut params = defaults.clone();
    for (k, v) in overrides {
        let key = format!("vehicle.params.{k}");
        match params.slot(k) {
            Some(Slot::Count(slot)) => {
                // A count: cast from the float only inside a range a model can loop over.
                if !(v.fract() == 0.0 && (1.0..=MAX_COUNT).contains(v)) {
                    return Err(scene_err(
                        &key,
                        format!("expected a whole number in 1..={MAX_COUNT}, got {v}"),
                    ));
                }
                *slot = *v as usize;
            }
            Some(Slot::Real(slot)) => {
                if !v.is_finite() {
                    return Err(scene_err(&key, "expected a finite number"));
                }
                *slot = *v;
            }
            None => {
                let names = params.names();
                let near = names
                    .iter()
                    .min_by_key(|n| levenshtein(n, k))
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                return Err(scene_err(
                    &key,
                    format!("{vehicle} has no parameter `{k}`{near}"),
                ));
            }
        }
    }
    Ok(params)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push(
                (prev[j] + usize::from(ca != *cb))
                    .min(prev[j + 1] + 1)
                    .min(cur[j] + 1),
            );
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Uniform in [-1, 1) from a ChaCha8 stream (53 bits).
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// One perturbation factor: `1 - p` (adverse) or `1 + p delta`, delta uniform in [-1, 1).
fn factor(u: &Uncertainty, rng: &mut ChaCha8Rng) -> f64 {
    let p = u.percent / 100.0;
    match u.pattern {
        UncertaintyPattern::Adverse => 1.0 - p,
        UncertaintyPattern::Random => 1.0 + p * uniform(rng),
    }
}

/// Scale every SNAME coefficient (the real parameters whose name starts with a capital) by
/// `1 + delta`, then the options: the vehicle's mass and inertia parameters, and BG.
///
/// `adverse`: every coefficient scaled by `1 - p` (weaker damping, restoring and fin
/// forces alike); `random`: delta uniform in [-p, p], drawn per coefficient in the byte
/// order of the names from ChaCha8 seeded with `seed`; the options are drawn after the
/// coefficients (so switching one on does not change the coefficients' draws), in the
/// order mass, inertia, BG.
fn perturb<V: BuiltIn>(
    params: &V::Params,
    u: &Uncertainty,
) -> Result<(V::Params, BTreeMap<String, f64>), SimError> {
    check_uncertainty::<V>(params, u)?;
    let mut out = params.clone();
    let mut factors = BTreeMap::new();
    let mut rng = ChaCha8Rng::seed_from_u64(u.seed);
    let mut slots: BTreeMap<&'static str, &mut f64> = out
        .slots()
        .into_iter()
        .filter_map(|(n, s)| match s {
            Slot::Real(x) => Some((n, x)),
            Slot::Count(_) => None,
        })
        .collect();
    let mut scale = |name: &'static str, slots: &mut BTreeMap<&'static str, &mut f64>| {
        if let Some(x) = slots.get_mut(name) {
            let f = factor(u, &mut rng);
            **x *= f;
            factors.insert(name.to_owned(), f);
        }
    };
    let coefficients: Vec<&'static str> = slots
        .keys()
        .copied()
        .filter(|n| is_coefficient(n))
        .collect();
    for n in coefficients {
        scale(n, &mut slots);
    }
    let options = [
        (u.mass, V::MASS_PARAMETERS),
        (u.inertia, V::INERTIA_PARAMETERS),
    ];
    for n in options.iter().filter(|(on, _)| *on).flat_map(|(_, ns)| *ns) {
        scale(n, &mut slots);
    }
    if u.bg {
        let z_b = slots.get("z_b").map(|x| **x);
        if let (Some(z_g), Some(z_b)) = (slots.get_mut("z_g"), z_b) {
            let f = factor(u, &mut rng);
            **z_g = z_b + f * (**z_g - z_b);
            factors.insert("BG".into(), f);
        }
    }
    Ok((out, factors))
}

/// An SNAME hydrodynamic coefficient (`X_uu`, `Y_v`, `N_r`, ...): its name starts with a
/// capital.
fn is_coefficient(name: &str) -> bool {
    name.chars().next().is_some_and(|c| c.is_ascii_uppercase())
}

/// That the uncertainty's options exist for vehicle `V`, each refused at its key.
fn check_uncertainty<V: BuiltIn>(params: &V::Params, u: &Uncertainty) -> Result<(), SimError> {
    let names = params.names();
    if !(names.iter().any(|n| is_coefficient(n)) || u.mass || u.inertia || u.bg) {
        return Err(scene_err(
            "environment.uncertainty",
            format!(
                "{} has no SNAME coefficient parameters for the uncertainty to scale (docs/VEHICLES.md): choose `mass`{}",
                V::NAME,
                if V::INERTIA_PARAMETERS.is_empty() {
                    ""
                } else {
                    " or `inertia`"
                }
            ),
        ));
    }
    if u.mass && V::MASS_PARAMETERS.is_empty() {
        return Err(scene_err(
            "environment.uncertainty.mass",
            format!(
                "{} has no mass parameter the uncertainty can scale",
                V::NAME
            ),
        ));
    }
    if u.inertia && V::INERTIA_PARAMETERS.is_empty() {
        return Err(scene_err(
            "environment.uncertainty.inertia",
            format!("{}'s inertia follows from its mass: use `mass`", V::NAME),
        ));
    }
    if u.bg && !(names.contains(&"z_g") && names.contains(&"z_b")) {
        return Err(scene_err(
            "environment.uncertainty.bg",
            format!("{} has no z_g, z_b", V::NAME),
        ));
    }
    Ok(())
}

/// The 3-state plant of a linear model.
pub fn plant_of(m: &LinearModel) -> Plant {
    Plant {
        a: Matrix3::from_fn(|i, j| m.a[(i, j)]),
        b: Vector3::from_fn(|i, _| m.b[i]),
        c: Vector3::from_fn(|i, _| m.c[i]),
    }
}

/// Apply the uncertainty to the hydrodynamic rows of a linear plane model.
///
/// Steering `[v r psi]`: rows v and r (a11, a12, a21, a22, b1, b2); diving `[q theta z]`:
/// row q (a11, a12, b1). The kinematic rows stay exact. `adverse`: the diagonal damping
/// terms and the input gains scaled by `1 - p`, the couplings by `1 + p`; `random`: every
/// entry by `1 + delta`, delta uniform in [-p, p] from ChaCha8 seeded with `seed`.
pub fn perturb_plant(
    nominal: &Plant,
    plane: Plane,
    u: &Uncertainty,
) -> (Plant, BTreeMap<String, f64>) {
    let p = u.percent / 100.0;
    let mut rng = ChaCha8Rng::seed_from_u64(u.seed);
    let mut t = *nominal;
    let mut factors = BTreeMap::new();
    let rows = match plane {
        Plane::Steering => 2,
        Plane::Diving => 1,
    };
    for i in 0..rows {
        for j in 0..rows.max(2) {
            let f = match u.pattern {
                UncertaintyPattern::Adverse => {
                    if i == j {
                        1.0 - p
                    } else {
                        1.0 + p
                    }
                }
                UncertaintyPattern::Random => 1.0 + p * uniform(&mut rng),
            };
            t.a[(i, j)] *= f;
            factors.insert(format!("a{}{}", i + 1, j + 1), f);
        }
        let f = match u.pattern {
            UncertaintyPattern::Adverse => 1.0 - p,
            UncertaintyPattern::Random => 1.0 + p * uniform(&mut rng),
        };
        t.b[i] *= f;
        factors.insert(format!("b{}", i + 1), f);
    }
    (t, factors)
}

/// The nominal steering and diving models at the trim: the paper's (eq. 14, 19) when the
/// scene asks for them or names none and the vehicle has them, else the Jacobian blocks.
fn models<V: BuiltIn>(
    v: &V,
    speed: f64,
    kind: Option<LinearModelKind>,
) -> Result<(f64, Plant, Plant), SimError> {
    let t = trim(v, speed, 10.0).map_err(|e| scene_err("plant.speed", e.to_string()))?;
    let paper = v.paper_models(speed, t.n_rpm);
    let (s, d) = match (kind, paper) {
        (Some(LinearModelKind::Paper) | None, Some(p)) => (p.steering, Some(p.diving)),
        (Some(LinearModelKind::Paper), None) => {
            return Err(scene_err(
                "plant.model",
                format!(
                    "the paper's models exist for nps-auv2 only, not {}; use model = \"jacobian\"",
                    V::NAME
                ),
            ));
        }
        (Some(LinearModelKind::Jacobian) | None, _) => {
            let lin = linearize(v, &t).map_err(|e| scene_err("plant.speed", e.to_string()))?;
            (lin.steering(), lin.diving())
        }
    };
    Ok((t.n_rpm, plant_of(&s), d.as_ref().map_or(NO_MODEL, plant_of)))
}

/// The stand-in for a nominal model a scene with only open-loop controllers does without.
const NO_MODEL: Plant = Plant {
    a: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    b: Vector3::new(0.0, 0.0, 0.0),
    c: Vector3::new(0.0, 0.0, 0.0),
};

/// Builds a scenario for the vehicle type the scene names.
struct Build<'a>(&'a Scene);

impl KindVisitor for Build<'_> {
    type Output = Result<Scenario, SimError>;
    fn visit<V: BuiltIn>(self) -> Self::Output {
        Scenario::build_for::<V>(self.0)
    }
}

/// Refuse station keeping on a vehicle without a thrust allocation.
fn check_station<V: BuiltIn>(scene: &Scene, v: &V) -> Result<(), SimError> {
    for (ci, set) in scene.controllers.iter().enumerate() {
        if set.station.is_some() && v.commands_for_wrench(&nalgebra::Vector6::zeros()).is_none() {
            return Err(scene_err(
                &format!("controller[{ci}].station"),
                format!(
                    "{} has no thrust allocation to turn a wrench into its commands (a vehicle file with thrusters has)",
                    V::NAME
                ),
            ));
        }
    }
    Ok(())
}

/// Refuse a plane controller (or a linear plant) for a plane the vehicle has no input for,
/// and a limit in degrees for an input that is not an angle.
fn check_planes<V: BuiltIn>(scene: &Scene) -> Result<(), SimError> {
    let missing = |plane: Plane| V::input_of(plane).is_none();
    for (ci, set) in scene.controllers.iter().enumerate() {
        for plane in Plane::ALL {
            let Some(spec) = set.plane(plane) else {
                continue;
            };
            let fins = spec.fins();
            if V::INPUT_UNIT != "rad" && (fins.fin_max_deg.is_some() || fins.fin_rate_deg.is_some())
            {
                let key = if fins.fin_max_deg.is_some() {
                    "fin_max_deg"
                } else {
                    "fin_rate_deg"
                };
                return Err(scene_err(
                    &format!("controller[{ci}].{plane}.{key}"),
                    format!(
                        "{}'s {plane} input {} is in {}, not an angle: give `fin_max` in {}",
                        V::NAME,
                        V::FIN_NAMES[V::input_of(plane).unwrap_or(0)],
                        V::INPUT_UNIT,
                        V::INPUT_UNIT
                    ),
                ));
            }
            if missing(plane) {
                return Err(scene_err(
                    &format!("controller[{ci}].{plane}"),
                    format!(
                        "{} has no {plane} input (it has: {}); remove this controller",
                        V::NAME,
                        V::FIN_NAMES.join(", ")
                    ),
                ));
            }
        }
    }
    let linear_plane = scene.plant.plane.unwrap_or(Plane::Diving);
    if scene.plant.kind == PlantKind::Linear && missing(linear_plane) {
        let plane = linear_plane;
        return Err(scene_err(
            "plant.plane",
            format!("{} has no {plane} model (no {plane} input)", V::NAME),
        ));
    }
    Ok(())
}

/// Whether every controller of the scene is open-loop (so no model needs designing).
fn open_loop_only(scene: &Scene) -> bool {
    scene.controllers.iter().all(|c| {
        [&c.steering, &c.diving]
            .into_iter()
            .flatten()
            .all(fathom_scene::ControllerSpec::is_open_loop)
    })
}

/// The nominal vehicle of a scene's `[vehicle]` table: its base parameters (the defaults,
/// or the vehicle file), the overrides by name, its physics; the hull checked.
fn nominal_of<V: BuiltIn>(spec: &VehicleSpec) -> Result<(V::Params, V), SimError> {
    let base = V::base_params(spec.definition.as_ref());
    let params = with_params(&base, &spec.params, V::NAME)?;
    let nominal = V::build(params.clone(), &spec.physics)
        .map_err(|e| scene_err("vehicle.params", e.to_string()))?;
    nominal
        .hull()
        .check()
        .map_err(|m| scene_err("vehicle.params", m))?;
    Ok((params, nominal))
}

/// The vehicle a scene's `[vehicle]` table describes (as [`Scenario::build`] makes it,
/// before any uncertainty): for callers that want the model alone (the Python package's
/// `Vehicle`). Errors name the key (`vehicle.params.<name>`).
pub fn vehicle_of(spec: &VehicleSpec) -> Result<AnyVehicle, SimError> {
    struct Of<'a>(&'a VehicleSpec);
    impl KindVisitor for Of<'_> {
        type Output = Result<AnyVehicle, SimError>;
        fn visit<V: BuiltIn>(self) -> Self::Output {
            nominal_of::<V>(self.0).map(|(_, v)| v.into())
        }
    }
    spec.model.visit(Of(spec))
}

impl Scenario {
    /// Build the scenario; errors name the scene key they are about.
    pub fn build(scene: &Scene) -> Result<Self, SimError> {
        scene.vehicle.model.visit(Build(scene))
    }

    fn build_for<V: BuiltIn>(scene: &Scene) -> Result<Self, SimError> {
        let nonlinear = scene.plant.kind == PlantKind::Nonlinear;
        check_planes::<V>(scene)?;
        let uncertainty = scene.environment.uncertainty.filter(|u| u.percent > 0.0);
        let (params, nominal) = nominal_of::<V>(&scene.vehicle)?;
        let physics = &scene.vehicle.physics;
        check_station(scene, &nominal)?;
        let models = models(&nominal, scene.plant.speed, scene.plant.model);
        let (n_trim, steering, diving, has_nominal) = match (models, scene.plant.propeller_rpm) {
            (Ok((n, s, d)), _) => (n, s, d, true),
            // Open-loop fins on the nonlinear vehicle need no trim when the propeller is given.
            (Err(_), Some(n)) if nonlinear && open_loop_only(scene) => {
                (n, NO_MODEL, NO_MODEL, false)
            }
            (Err(e), _) => return Err(e),
        };
        let mut perturbation = BTreeMap::new();
        let simulated = match (nonlinear, uncertainty) {
            (true, Some(u)) => {
                let (pp, f) = perturb::<V>(&params, &u)?;
                perturbation = f;
                V::build(pp, physics)
                    .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?
            }
            _ => nominal.clone(),
        };
        let planes = PerPlane { steering, diving };
        let truth = (!nonlinear).then(|| {
            let plane = scene.plant.plane.unwrap_or(Plane::Diving);
            let nominal = planes[plane];
            match uncertainty {
                Some(u) => {
                    let (t, f) = perturb_plant(&nominal, plane, &u);
                    perturbation = f;
                    t
                }
                None => nominal,
            }
        });
        let limit = |plane: Plane| {
            V::input_of(plane)
                .and_then(|i| nominal.input_limit(i))
                .unwrap_or(fathom_scene::DEFAULT_FIN_MAX)
        };
        let input_limit = PerPlane {
            steering: limit(Plane::Steering),
            diving: limit(Plane::Diving),
        };
        let sc = Self {
            input_limit,
            scene: scene.clone(),
            vehicle: simulated.into(),
            hull: nominal.hull(),
            n_trim_rpm: n_trim,
            nominal: planes,
            has_nominal,
            truth,
            perturbation,
            schedules: schedules::<V>(scene)?,
        };
        crate::runner::check_designs(&sc)?;
        Ok(sc)
    }
}
