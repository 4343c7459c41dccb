//! Parametric uncertainty: the perturbed vehicle parameters of a nonlinear run and the
//! perturbed rows of a linear plane model, drawn from one seeded ChaCha8 stream each.

use std::collections::BTreeMap;

use fathom_control::Plant;
use fathom_model::{BuiltIn, Parameters, Slot};
use fathom_scene::{Plane, Uncertainty, UncertaintyPattern};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

use super::unsupported;
use crate::SimError;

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
pub(super) fn perturb<V: BuiltIn>(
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
        return Err(unsupported(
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
        return Err(unsupported(
            "environment.uncertainty.mass",
            format!(
                "{} has no mass parameter the uncertainty can scale",
                V::NAME
            ),
        ));
    }
    if u.inertia && V::INERTIA_PARAMETERS.is_empty() {
        return Err(unsupported(
            "environment.uncertainty.inertia",
            format!("{}'s inertia follows from its mass: use `mass`", V::NAME),
        ));
    }
    if u.bg && !(names.contains(&"z_g") && names.contains(&"z_b")) {
        return Err(unsupported(
            "environment.uncertainty.bg",
            format!("{} has no z_g, z_b", V::NAME),
        ));
    }
    Ok(())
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
