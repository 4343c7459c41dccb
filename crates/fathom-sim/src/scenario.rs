//! From a validated scene to everything a run needs: the vehicle (nominal parameters plus
//! overrides and perturbation), the trim, the linear models the controllers are designed
//! on, and the true plant of a linear run.

use std::collections::BTreeMap;

use fathom_control::Plant;
use fathom_model::linearize::{LinearModel, TrimOf, Trimmable, linearize, trim};
use fathom_model::{
    NpsAuv2, NpsAuv2Corrections, NpsAuv2Params, Remus100, Remus100Corrections, Remus100Params,
};
use fathom_scene::{
    LinearModelKind, Plane, PlantKind, Scene, Uncertainty, UncertaintyPattern, VehicleModel,
};
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::SimError;
use crate::hull::{HullCheck, HullProfile};

/// The vehicle of a scenario.
#[derive(Debug, Clone)]
pub enum AnyVehicle {
    /// NPS AUV II.
    NpsAuv2(NpsAuv2),
    /// REMUS 100.
    Remus100(Remus100),
}

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scene it was built from.
    pub scene: Scene,
    /// The simulated vehicle (perturbed, for a nonlinear plant with uncertainty).
    pub vehicle: AnyVehicle,
    /// Trim propeller speed of the nominal vehicle (rpm).
    pub n_trim_rpm: f64,
    /// Nominal steering model (controllers are designed on it).
    pub steering: Plant,
    /// Nominal diving model.
    pub diving: Plant,
    /// The true plant of a linear run (the nominal model with the uncertainty applied).
    pub truth: Option<Plant>,
    /// The perturbation factors applied, by parameter name (for the report).
    pub perturbation: BTreeMap<String, f64>,
    /// The hull outline (of the nominal vehicle's dimensions).
    pub hull: HullProfile,
}

fn scene_err(key: &str, message: impl Into<String>) -> SimError {
    SimError::Scene {
        key: key.to_owned(),
        message: message.into(),
    }
}

/// Apply `overrides` by field name to a parameter struct through its serde form.
fn with_params<P: Serialize + DeserializeOwned>(
    defaults: &P,
    overrides: &BTreeMap<String, f64>,
    vehicle: &str,
) -> Result<P, SimError> {
    let mut value =
        serde_json::to_value(defaults).map_err(|e| scene_err("vehicle.params", e.to_string()))?;
    let obj = value
        .as_object_mut()
        .ok_or_else(|| scene_err("vehicle.params", "parameters are not a table"))?;
    for (k, v) in overrides {
        let key = format!("vehicle.params.{k}");
        match obj.get_mut(k) {
            Some(slot) if slot.is_u64() => {
                if !(v.fract() == 0.0 && *v >= 1.0) {
                    return Err(scene_err(
                        &key,
                        format!("expected a whole number >= 1, got {v}"),
                    ));
                }
                *slot = serde_json::json!(*v as u64);
            }
            Some(slot) if slot.is_number() => {
                if !v.is_finite() {
                    return Err(scene_err(&key, "expected a finite number"));
                }
                *slot = serde_json::json!(v);
            }
            _ => {
                let names: Vec<&String> = obj.keys().collect();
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
    serde_json::from_value(value).map_err(|e| scene_err("vehicle.params", e.to_string()))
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

/// Scale every SNAME coefficient (the fields whose name starts with a capital) by `1 + delta`.
///
/// `adverse`: every coefficient scaled by `1 - p` (weaker damping, restoring and fin
/// forces alike); `random`: delta uniform in [-p, p], drawn per coefficient in name order
/// from ChaCha8 seeded with `seed`.
fn perturb<P: Serialize + DeserializeOwned>(
    params: &P,
    u: &Uncertainty,
) -> Result<(P, BTreeMap<String, f64>), SimError> {
    let p = u.percent / 100.0;
    let mut value = serde_json::to_value(params)
        .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?;
    let mut factors = BTreeMap::new();
    let mut rng = ChaCha8Rng::seed_from_u64(u.seed);
    if let Some(obj) = value.as_object_mut() {
        for (k, v) in obj.iter_mut() {
            if k.chars().next().is_some_and(|c| c.is_ascii_uppercase())
                && let Some(x) = v.as_f64()
            {
                let f = match u.pattern {
                    UncertaintyPattern::Adverse => 1.0 - p,
                    UncertaintyPattern::Random => 1.0 + p * uniform(&mut rng),
                };
                factors.insert(k.clone(), f);
                *v = serde_json::json!(x * f);
            }
        }
    }
    // The options, drawn after the coefficients (so switching one on does not change the
    // coefficients' draws), in the order mass, inertia, BG.
    let draw = |rng: &mut ChaCha8Rng| match u.pattern {
        UncertaintyPattern::Adverse => 1.0 - p,
        UncertaintyPattern::Random => 1.0 + p * uniform(rng),
    };
    if let Some(obj) = value.as_object_mut() {
        let has_weight = obj.contains_key("weight");
        let has_inertia = obj.contains_key("i_x");
        let mut scale = |names: &[&str], key: &str, rng: &mut ChaCha8Rng| -> Result<(), SimError> {
            for n in names {
                let slot = obj.get_mut(*n).ok_or_else(|| {
                    scene_err(
                        &format!("environment.uncertainty.{key}"),
                        format!("this vehicle has no `{n}` to scale"),
                    )
                })?;
                let f = draw(rng);
                let x = slot.as_f64().unwrap_or(0.0);
                *slot = serde_json::json!(x * f);
                factors.insert((*n).to_owned(), f);
            }
            Ok(())
        };
        if u.mass {
            // NPS AUV II: the weight W (m = W / g); REMUS 100: the density of its spheroid
            // (MSS spheroid.m), which scales mass and inertia together.
            let names: &[&str] = if has_weight {
                &["weight"]
            } else {
                &["rho_mass"]
            };
            scale(names, "mass", &mut rng)?;
        }
        if u.inertia {
            if !has_inertia {
                return Err(scene_err(
                    "environment.uncertainty.inertia",
                    "remus100's inertia follows from its mass (MSS spheroid.m): use `mass`",
                ));
            }
            scale(&["i_x", "i_y", "i_z"], "inertia", &mut rng)?;
        }
    }
    if u.bg
        && let Some(obj) = value.as_object_mut()
    {
        let get = |k: &str| obj.get(k).and_then(serde_json::Value::as_f64);
        let (Some(z_g), Some(z_b)) = (get("z_g"), get("z_b")) else {
            return Err(scene_err(
                "environment.uncertainty.bg",
                "this vehicle has no z_g, z_b",
            ));
        };
        let f = draw(&mut rng);
        obj.insert("z_g".into(), serde_json::json!(z_b + f * (z_g - z_b)));
        factors.insert("BG".into(), f);
    }
    let out = serde_json::from_value(value)
        .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?;
    Ok((out, factors))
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

fn models<V: Trimmable>(
    v: &V,
    speed: f64,
    paper: impl FnOnce(&TrimOf<V>) -> Option<(LinearModel, LinearModel)>,
    kind: LinearModelKind,
) -> Result<(f64, Plant, Plant), SimError> {
    let t = trim(v, speed, 10.0).map_err(|e| scene_err("plant.speed", e.to_string()))?;
    let (s, d) = match (kind, paper(&t)) {
        (LinearModelKind::Paper, Some((s, d))) => (s, d),
        (LinearModelKind::Paper, None) => {
            return Err(scene_err(
                "plant.model",
                "the paper's models exist for nps-auv2 only; use model = \"jacobian\"",
            ));
        }
        (LinearModelKind::Jacobian, _) => {
            let lin = linearize(v, &t).map_err(|e| scene_err("plant.speed", e.to_string()))?;
            (lin.steering(), lin.diving())
        }
    };
    Ok((t.n_rpm, plant_of(&s), plant_of(&d)))
}

impl Scenario {
    /// Build the scenario; errors name the scene key they are about.
    pub fn build(scene: &Scene) -> Result<Self, SimError> {
        let speed = scene.plant.speed;
        let kind = scene.plant.model;
        let nonlinear = scene.plant.kind == PlantKind::Nonlinear;
        let uncertainty = scene.environment.uncertainty.filter(|u| u.percent > 0.0);
        let mut perturbation = BTreeMap::new();
        let (vehicle, n_trim, steering, diving) = match scene.vehicle.model {
            VehicleModel::NpsAuv2 => {
                let params =
                    with_params(&NpsAuv2Params::default(), &scene.vehicle.params, "nps-auv2")?;
                let nominal = NpsAuv2::new(params.clone(), NpsAuv2Corrections::default())
                    .map_err(|e| scene_err("vehicle.params", e.to_string()))?;
                let paper = |t: &TrimOf<NpsAuv2>| {
                    Some((
                        nominal.paper_steering(speed, t.n_rpm),
                        nominal.paper_diving(speed, t.n_rpm),
                    ))
                };
                let (n, s, d) = models(&nominal, speed, paper, kind)?;
                let simulated = match (nonlinear, uncertainty) {
                    (true, Some(u)) => {
                        let (pp, f) = perturb(&params, &u)?;
                        perturbation = f;
                        NpsAuv2::new(pp, NpsAuv2Corrections::default())
                            .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?
                    }
                    _ => nominal,
                };
                (AnyVehicle::NpsAuv2(simulated), n, s, d)
            }
            VehicleModel::Remus100 => {
                let params = with_params(
                    &Remus100Params::default(),
                    &scene.vehicle.params,
                    "remus100",
                )?;
                let nominal = Remus100::new(params.clone(), Remus100Corrections::default())
                    .map_err(|e| scene_err("vehicle.params", e.to_string()))?;
                let (n, s, d) = models(&nominal, speed, |_| None, kind)?;
                let simulated = match (nonlinear, uncertainty) {
                    (true, Some(u)) => {
                        let (pp, f) = perturb(&params, &u)?;
                        perturbation = f;
                        Remus100::new(pp, Remus100Corrections::default())
                            .map_err(|e| scene_err("environment.uncertainty", e.to_string()))?
                    }
                    _ => nominal,
                };
                (AnyVehicle::Remus100(simulated), n, s, d)
            }
        };
        let truth = if nonlinear {
            None
        } else {
            let plane = scene.plant.plane.unwrap_or(Plane::Diving);
            let nominal = match plane {
                Plane::Steering => steering,
                Plane::Diving => diving,
            };
            Some(match uncertainty {
                Some(u) => {
                    let (t, f) = perturb_plant(&nominal, plane, &u);
                    perturbation = f;
                    t
                }
                None => nominal,
            })
        };
        let hull = match &vehicle {
            AnyVehicle::NpsAuv2(v) => {
                HullProfile::nps_auv2(v.params().length, v.params().hull_width)
            }
            AnyVehicle::Remus100(v) => {
                HullProfile::myring_remus(v.params().length, v.params().diameter)
            }
        };
        Ok(Self {
            scene: scene.clone(),
            vehicle,
            hull,
            n_trim_rpm: n_trim,
            steering,
            diving,
            truth,
            perturbation,
        })
    }
}

impl AnyVehicle {
    /// The hull of `profile` compared with this vehicle's mass, buoyancy and inertia.
    pub fn hull_check(&self, profile: &HullProfile) -> HullCheck {
        let shape = profile.shape();
        match self {
            AnyVehicle::NpsAuv2(v) => {
                let p = v.params();
                HullCheck::new(
                    &shape,
                    p.rho,
                    p.g,
                    p.mass(),
                    p.buoyancy,
                    [p.i_x, p.i_y, p.i_z],
                )
            }
            AnyVehicle::Remus100(v) => {
                let p = v.params();
                let m = p.mass();
                let i = p.i_g();
                HullCheck::new(
                    &shape,
                    p.rho,
                    v.weight() / m,
                    m,
                    v.weight(),
                    [i[(0, 0)], i[(1, 1)], i[(2, 2)]],
                )
            }
        }
    }
}
