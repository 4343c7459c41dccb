//! Contact physics: a compliant contact at each contact point of the hull, whose wrench is
//! added to `tau` in the Fossen equation `M nu_dot = tau + ...`, so the added mass takes
//! part in every collision (docs/WORLD.md, "Contact response").
//!
//! # The law, per contact point
//! With the point's penetration `delta` along the surface's outward normal `n` and its
//! rate `delta_dot` (positive going in):
//! - normal force (Hunt and Crossley 1975, linear in `delta`):
//!   `F_n = max(0, k delta (1 + chi delta_dot / v_in))`, where `v_in` is the point's
//!   normal speed when its contact began and `chi` is chosen so that an impact rebounds
//!   with the configured coefficient of restitution `e` ([`damping_for`]). The damping
//!   grows with the penetration, so the force is continuous at first touch and the
//!   restitution does not depend on the stiffness, the mass or how many points share the
//!   impact (the dimensionless law is the same for each);
//! - friction, Coulomb's law regularised over the slip speed `v_s`:
//!   `F_t = -mu F_n tanh(|v_t| / v_s) v_t / |v_t|` against the point's tangential
//!   velocity `v_t` (Fossen's vehicles have no static friction to hold a slope: a pushed
//!   vehicle creeps at a speed far below `v_s`).
//!
//! The damping coefficient `k chi delta / v_in` is capped at the critical damping of the
//! whole vehicle on one point, `2 sqrt(k m)`, so a contact that begins at a crawl (a
//! vehicle settling) is heavily damped but not stiff for the integrator.

use fathom_scene::{
    ContactSpec, DEFAULT_FRICTION, DEFAULT_PENETRATION_SCALE, DEFAULT_RESTITUTION,
    DEFAULT_SLIP_SPEED,
};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::geometry::{Bound, Grid, ned_pose};

/// The smallest impact speed a contact's damping is scaled by (m/s): a contact that
/// begins slower (resting, sliding into touch) is damped as one of this speed.
pub const MIN_IMPACT_SPEED: f64 = 0.01;

/// A contact law with its constants resolved for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Stiffness per contact point k (N/m).
    pub stiffness: f64,
    /// The configured coefficient of restitution e.
    pub restitution: f64,
    /// Hunt-Crossley's dimensionless damping chi for `restitution`.
    pub chi: f64,
    /// Friction coefficient mu.
    pub friction: f64,
    /// Slip speed v_s (m/s).
    pub slip_speed: f64,
    /// Cap of the damping coefficient, `2 sqrt(k m)` (N s/m).
    pub max_damping: f64,
}

impl ContactLaw {
    /// The law of `spec` for a vehicle of mass `mass` (kg) under gravity `g` (m/s^2).
    pub fn new(spec: &ContactSpec, mass: f64, g: f64) -> Self {
        let stiffness = Self::stiffness_of(spec, mass, g);
        let restitution = spec.restitution.unwrap_or(DEFAULT_RESTITUTION);
        Self {
            stiffness,
            restitution,
            chi: damping_for(restitution),
            friction: spec.friction.unwrap_or(DEFAULT_FRICTION),
            slip_speed: spec.slip_speed.unwrap_or(DEFAULT_SLIP_SPEED),
            max_damping: 2.0 * (stiffness * mass).sqrt(),
        }
    }

    /// The stiffness per contact point `spec` gives (N/m): its own, or the vehicle's weight
    /// over [`DEFAULT_PENETRATION_SCALE`].
    pub fn stiffness_of(spec: &ContactSpec, mass: f64, g: f64) -> f64 {
        spec.stiffness
            .unwrap_or(mass * g / DEFAULT_PENETRATION_SCALE)
    }

    /// The normal force (N, >= 0) at penetration `delta` (m), rate `delta_dot` (m/s) of a
    /// contact that began at normal speed `v_in` (m/s).
    pub fn normal_force(&self, delta: f64, delta_dot: f64, v_in: f64) -> f64 {
        let v_in = v_in.max(MIN_IMPACT_SPEED);
        let c = (self.stiffness * self.chi * delta / v_in).min(self.max_damping);
        (self.stiffness * delta + c * delta_dot).max(0.0)
    }

    /// The friction force against the tangential velocity `v_t` (m/s) under the normal
    /// force `f_n` (N).
    pub fn friction_force(&self, f_n: f64, v_t: [f64; 3]) -> [f64; 3] {
        let s = (v_t[0] * v_t[0] + v_t[1] * v_t[1] + v_t[2] * v_t[2]).sqrt();
        if s == 0.0 || f_n == 0.0 {
            return [0.0; 3];
        }
        let f = -self.friction * f_n * (s / self.slip_speed).tanh() / s;
        v_t.map(|v| f * v)
    }
}

/// The rebound speed over the impact speed of a point mass on the law
/// `F = max(0, k delta (1 + chi delta_dot / v_in))`: in the units `delta = v_in
/// sqrt(m/k) xi`, `t = sqrt(m/k) s`, the impact is `xi'' = -max(0, xi (1 + chi xi'))`
/// from `xi = 0`, `xi' = 1`, whatever `k`, `m` and `v_in`; integrated with RK4 until the
/// point leaves (`xi` back to 0) or stops pushing.
pub fn restitution_of(chi: f64) -> f64 {
    let f = |x: f64, v: f64| -(x * (1.0 + chi * v)).max(0.0);
    let h = 1e-3;
    let (mut x, mut v) = (0.0f64, 1.0f64);
    // The contact lasts about pi in these units; 20 of them is beyond any rebound.
    for _ in 0..20_000 {
        let (k1x, k1v) = (v, f(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, f(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, f(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, f(x + h * k3x, v + h * k3v));
        let (xn, vn) = (
            x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        );
        if xn <= 0.0 {
            // Back at the surface within this step: the speed there, by linear
            // interpolation of the crossing.
            let s = x / (x - xn);
            return -(v + s * (vn - v));
        }
        // Moving out with no force left: it leaves at this speed.
        if vn < 0.0 && f(xn, vn) == 0.0 {
            return -vn;
        }
        (x, v) = (xn, vn);
    }
    0.0
}

/// Hunt-Crossley's `chi` that gives the coefficient of restitution `e` (in [0.01, 1]), by
/// bisection on [`restitution_of`] (which falls from 1 at `chi = 0` towards 0).
pub fn damping_for(e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while restitution_of(hi) > e {
        hi *= 2.0;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if restitution_of(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restitution_is_one_without_damping_and_falls_with_it() {
        // RK4 at 1e-3 of the contact time and a linear crossing: e to 1e-5.
        assert!((restitution_of(0.0) - 1.0).abs() < 1e-5);
        let mut last = 1.0;
        for chi in [0.1, 0.3, 1.0, 3.0, 10.0] {
            let e = restitution_of(chi);
            assert!(e < last, "chi {chi}: e {e} not below {last}");
            last = e;
        }
    }

    #[test]
    fn damping_for_inverts_restitution_of() {
        for e in [0.01, 0.1, 0.3, 0.5, 0.8, 0.95] {
            let chi = damping_for(e);
            assert!((restitution_of(chi) - e).abs() < 1e-6, "e {e}: chi {chi}");
        }
    }

    #[test]
    fn normal_force_is_continuous_at_touch_and_never_pulls() {
        let law = ContactLaw::new(&ContactSpec::default(), 10.0, 9.81);
        assert!((law.stiffness - 10.0 * 9.81 / 0.01).abs() < 1e-9);
        assert_eq!(law.normal_force(0.0, 1.0, 1.0).to_bits(), 0.0f64.to_bits());
        assert!(law.normal_force(1e-3, -100.0, 0.1) >= 0.0);
        let at_rest = law.normal_force(0.004, 0.0, 0.5);
        assert!((at_rest - law.stiffness * 0.004).abs() < 1e-9);
    }

    #[test]
    fn friction_opposes_sliding_and_saturates_at_mu_fn() {
        let law = ContactLaw::new(&ContactSpec::default(), 10.0, 9.81);
        let f = law.friction_force(100.0, [1.0, 0.0, 0.0]);
        assert!(f[0] < 0.0 && (f[0] + law.friction * 100.0).abs() < 1e-6);
        let slow = law.friction_force(100.0, [0.0, law.slip_speed * 0.1, 0.0]);
        assert!(slow[1] < 0.0 && slow[1].abs() < 0.11 * law.friction * 100.0);
    }
}

/// What a contact point can touch, probed at a point in NED.
#[derive(Clone)]
pub(crate) enum Surface {
    /// The flat seabed at this depth (outward normal up, -z).
    Flat(f64),
    /// The seabed grid's bilinear surface (its triangulated heightfield is within a
    /// quarter of a cell's twist of it: crate::world).
    Grid(Grid),
    /// A solid obstacle: its shape at its pose, and its box for a cheap first test.
    Solid {
        shape: SharedShape,
        pose: Pose,
        aabb: Aabb,
    },
}

impl Surface {
    /// The penetration (m, > 0) of the NED point `p` and the surface's outward unit
    /// normal there, when `p` is inside.
    fn probe(&self, p: Vector) -> Option<(f64, Vector)> {
        match self {
            Surface::Flat(depth) => (p.z > *depth).then(|| (p.z - depth, Vector::NEG_Z)),
            Surface::Grid(g) => {
                let d = g.bilinear(p.x, p.y);
                if p.z <= d {
                    return None;
                }
                // Surface z = d(x, y): outward (upward) normal along (d_x, d_y, -1); the
                // penetration along it, to first order in the slope.
                let (dx, dy) = g.gradient(p.x, p.y);
                let n = Vector::new(dx, dy, -1.0);
                let len = n.length();
                Some(((p.z - d) / len, n / len))
            }
            Surface::Solid { shape, pose, aabb } => {
                if !aabb.contains_local_point(p) {
                    return None;
                }
                let proj = shape.project_point(pose, p, false);
                if !proj.is_inside {
                    return None;
                }
                let out = proj.point - p;
                let depth = out.length();
                (depth > 0.0).then(|| (depth, out / depth))
            }
        }
    }
}

/// One object's side of the contact response: its surface, its law, and per contact
/// point the normal speed its current contact began at (NaN: not touching).
#[derive(Clone)]
pub(crate) struct Responding {
    pub surface: Surface,
    pub bound: Bound,
    pub law: ContactLaw,
    impact: Vec<f64>,
    /// Any point touching after the latest substep.
    touching: bool,
}

/// The contact wrench and where it acts, at one instant (for samples and recordings).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactSample {
    /// The wrench on the vehicle in body axes `[X Y Z K M N]` (N, N m).
    pub wrench: [f64; 6],
    /// Each pushing contact point: where (NED, m) and the force on the vehicle (NED, N).
    pub points: Vec<([f64; 3], [f64; 3])>,
}

/// The compliant contact of a vehicle with the world's objects.
#[derive(Clone)]
pub struct ContactResponse {
    /// The hull's contact points, body axes (m).
    skin: Vec<Vector>,
    /// Radius of the points' bounding sphere about the body origin (m).
    radius: f64,
    objects: Vec<Responding>,
    /// Integration substeps per step while the hull is near an object.
    pub substeps: u32,
    latest: ContactSample,
    /// Contacts that began since the world last asked: (object, NED point, penetration).
    began: Vec<(usize, [f64; 3], f64)>,
}

/// The most substeps a step is divided into while in contact.
pub const MAX_SUBSTEPS: u32 = 1000;
/// Substeps per contact time `sqrt(m / (k n))`, `n` a quarter of the contact points.
const STEPS_PER_CONTACT_TIME: f64 = 20.0;

/// The substeps a step `h` (s) needs while in contact at the stiffness `k` (N/m per point)
/// for a vehicle of mass `mass` (kg) with `points` contact points:
/// `ceil(20 h / sqrt(m / (k n)))`, `n` a quarter of the points; an error naming the largest
/// stiffness for the step beyond [`MAX_SUBSTEPS`].
pub(crate) fn substeps(k: f64, mass: f64, points: usize, h: f64) -> Result<u32, String> {
    let n = (points as f64 / 4.0).max(1.0);
    let t_c = (mass / (k * n)).sqrt();
    let need = (STEPS_PER_CONTACT_TIME * h / t_c).ceil();
    if need > f64::from(MAX_SUBSTEPS) {
        let k_max = mass * (f64::from(MAX_SUBSTEPS) / (STEPS_PER_CONTACT_TIME * h)).powi(2) / n;
        return Err(format!(
            "a stiffness of {k:.4e} N/m is too high for the step of {h} s: at most {k_max:.4e} N/m ({MAX_SUBSTEPS} substeps while in contact), or a shorter step"
        ));
    }
    Ok(need as u32)
}

/// One contact point's force, for [`ContactResponse::forces`].
struct PointForce {
    object: usize,
    point: usize,
    /// Body axes: the point and the force on the vehicle.
    r: Vector,
    f_body: Vector,
    /// NED: the point and the force.
    p: Vector,
    f: Vector,
    /// Penetration (m) and its rate into the surface (m/s).
    delta: f64,
    delta_dot: f64,
}

impl ContactResponse {
    /// The response of a hull with contact points `skin` (body axes) and mass `mass` (kg)
    /// to `objects` (surface, bound, law), stepped at `h` (s): the substeps are chosen so a
    /// contact time is resolved; a stiffness that would need more than [`MAX_SUBSTEPS`] is
    /// an error naming the largest for this step.
    pub(crate) fn new(
        skin: Vec<Vector>,
        mass: f64,
        objects: Vec<(Surface, Bound, ContactLaw)>,
        h: f64,
    ) -> Result<Self, (usize, String)> {
        let radius = skin.iter().map(|p| p.length()).fold(0.0, f64::max);
        let points = skin.len();
        let mut most = 1u32;
        for (i, (_, _, law)) in objects.iter().enumerate() {
            most = most.max(substeps(law.stiffness, mass, points, h).map_err(|m| (i, m))?);
        }
        Ok(Self {
            skin,
            radius,
            objects: objects
                .into_iter()
                .map(|(surface, bound, law)| Responding {
                    surface,
                    bound,
                    law,
                    impact: vec![f64::NAN; points],
                    touching: false,
                })
                .collect(),
            substeps: most,
            latest: ContactSample::default(),
            began: Vec::new(),
        })
    }

    /// Whether the hull, moving at most `margin` (m) further, can touch an object.
    pub fn near(&self, x: &[f64], margin: f64) -> bool {
        let c = Vector::new(x[6], x[7], x[8]);
        self.objects
            .iter()
            .any(|o| o.bound.near(c, self.radius + margin))
    }

    /// Every pushing contact point at the state `x` (`[nu, eta, ...]`).
    fn forces(&self, x: &[f64], mut out: impl FnMut(PointForce)) {
        let eta = [x[6], x[7], x[8], x[9], x[10], x[11]];
        let pose = ned_pose(&eta);
        let v = Vector::new(x[0], x[1], x[2]);
        let w = Vector::new(x[3], x[4], x[5]);
        let c = pose.translation;
        for (oi, o) in self.objects.iter().enumerate() {
            if !o.bound.near(c, self.radius) {
                continue;
            }
            for (pi, r) in self.skin.iter().enumerate() {
                let p = pose * *r;
                let Some((delta, n)) = o.surface.probe(p) else {
                    continue;
                };
                // The point's velocity in NED: R (v + w x r), Fossen's rigid-body kinematics.
                let vp = pose.rotation * (v + w.cross(*r));
                let vn = n.dot(vp);
                let delta_dot = -vn;
                let v_in = match o.impact[pi] {
                    v_in if v_in.is_nan() => delta_dot,
                    v_in => v_in,
                };
                let f_n = o.law.normal_force(delta, delta_dot, v_in);
                if f_n == 0.0 {
                    continue;
                }
                let vt = vp - n * vn;
                let ft = o.law.friction_force(f_n, vt.to_array());
                let f = n * f_n + Vector::from_array(ft);
                out(PointForce {
                    object: oi,
                    point: pi,
                    r: *r,
                    f_body: pose.rotation.inverse() * f,
                    p,
                    f,
                    delta,
                    delta_dot,
                });
            }
        }
    }

    /// The contact wrench on the vehicle at the state `x` (`[nu, eta, ...]`), body axes
    /// `[X Y Z K M N]`: what the plant adds to `tau` in every integrator stage.
    pub fn wrench(&self, x: &[f64]) -> [f64; 6] {
        let mut tau = [0.0; 6];
        self.forces(x, |pf| {
            let m = pf.r.cross(pf.f_body);
            for k in 0..3 {
                tau[k] += pf.f_body[k];
                tau[3 + k] += m[k];
            }
        });
        tau
    }

    /// After a step, at the new state `x`: remember the impact speed of each contact that
    /// began and forget those that ended; keep the wrench and its points for the sample.
    pub fn settle(&mut self, x: &[f64]) {
        let mut touching: Vec<(usize, usize, f64)> = Vec::new();
        let mut latest = ContactSample::default();
        let mut deepest: Vec<Option<([f64; 3], f64)>> = vec![None; self.objects.len()];
        self.forces(x, |pf| {
            touching.push((pf.object, pf.point, pf.delta_dot));
            let d = &mut deepest[pf.object];
            if d.is_none_or(|(_, delta)| pf.delta > delta) {
                *d = Some((pf.p.to_array(), pf.delta));
            }
            let m = pf.r.cross(pf.f_body);
            for k in 0..3 {
                latest.wrench[k] += pf.f_body[k];
                latest.wrench[3 + k] += m[k];
            }
            latest.points.push((pf.p.to_array(), pf.f.to_array()));
        });
        let mut still = vec![vec![false; self.skin.len()]; self.objects.len()];
        for (oi, pi, delta_dot) in touching {
            still[oi][pi] = true;
            let slot = &mut self.objects[oi].impact[pi];
            if slot.is_nan() {
                *slot = delta_dot.max(MIN_IMPACT_SPEED);
            }
        }
        for (oi, (o, still)) in self.objects.iter_mut().zip(still).enumerate() {
            for (slot, s) in o.impact.iter_mut().zip(still) {
                if !s {
                    *slot = f64::NAN;
                }
            }
            let now = deepest[oi];
            if let (Some((p, delta)), false) = (now, o.touching) {
                self.began.push((oi, p, delta));
            }
            o.touching = now.is_some();
        }
        self.latest = latest;
    }

    /// The contacts that began since the last call: (object index, NED point where the
    /// deepest point touched, its penetration).
    pub fn take_began(&mut self) -> Vec<(usize, [f64; 3], f64)> {
        std::mem::take(&mut self.began)
    }

    /// The wrench and its points after the latest step.
    pub fn latest(&self) -> &ContactSample {
        &self.latest
    }
}
