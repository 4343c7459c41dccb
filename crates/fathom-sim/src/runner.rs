//! The closed-loop runner.

use std::sync::atomic::{AtomicBool, Ordering};

use fathom_control::{
    Controller, DivingPrefilter, FinLimits, Measurement, Pid, PidGains, Plant, SlidingSurface, Smc,
    SteeringPrefilter, UdeSmc,
};
use fathom_model::linearize::Trimmable;
use fathom_model::{Current, Dopri5, Integrator, ModelError, Rk4, StateVector};
use fathom_scene::{
    CollisionAction, ControllerKind, ControllerSpec, IntegratorKind, Plane, PlantKind, Reference,
};
use nalgebra::{RowVector3, Vector3};

use crate::SimError;
use crate::environment::CurrentProcess;
use crate::guidance::{Los, altitude_depth};
use crate::metrics::{CrossTrack, PlaneAccumulator, RunMetrics};
use crate::recorder::{PlaneSample, Recorder, RunInfo, Sample, VehicleSample};
use crate::scenario::{AnyVehicle, Scenario};
use crate::world::World;

/// What a run of a scenario gives: per controller set its metrics, and the failures.
#[derive(Debug)]
pub struct RunOutcome {
    /// Metrics per controller set (also for a run that stopped early: up to that time).
    pub metrics: Vec<RunMetrics>,
    /// Runs that stopped early, and why.
    pub failures: Vec<SimError>,
    /// Integration steps taken, all runs together.
    pub steps: u64,
}

/// Default prefilter bandwidths (rad/s): steering 0.5, diving 0.25 (docs/PAPER.md).
const OMEGA_STEERING: f64 = 0.5;
const OMEGA_DIVING: f64 = 0.25;

/// Where a plane's raw reference comes from.
enum Guidance {
    /// `Reference::at(t)` (or hold the initial output when there is no reference).
    Time,
    /// Line-of-sight steering along waypoints.
    Los(Los),
    /// Terrain following: altitude (m) on the ray `ray` of the world's ranges.
    Altitude { altitude: f64, ray: usize },
}

/// A fin schedule as a controller.
struct OpenLoop(ControllerSpec);

impl Controller for OpenLoop {
    fn command(&mut self, m: &Measurement) -> f64 {
        self.0.schedule(m.t)
    }
    fn applied(&mut self, _m: &Measurement, _u: f64) {}
}

enum Prefilter {
    Steering(SteeringPrefilter),
    Diving(DivingPrefilter),
}

impl Prefilter {
    fn reference(&self) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Prefilter::Steering(p) => p.reference(),
            Prefilter::Diving(p) => p.reference(),
        }
    }
    fn step(&mut self, r: f64, dt: f64) {
        match self {
            Prefilter::Steering(p) => p.step(r, dt),
            Prefilter::Diving(p) => p.step(r, dt),
        }
    }
}

struct PlaneLoop {
    plane: Plane,
    ctrl: Box<dyn Controller>,
    limits: FinLimits,
    nominal: Plant,
    surface: Option<RowVector3<f64>>,
    prefilter: Prefilter,
    reference: Option<Reference>,
    /// Guidance that sets the reference from the state (waypoints, altitude).
    guidance: Guidance,
    /// The raw reference of the latest control step.
    y_ref: f64,
    u: f64,
    u_cmd: f64,
    e: f64,
    acc: PlaneAccumulator,
}

fn ctrl_err(key: &str, e: fathom_control::ControlError) -> SimError {
    SimError::Control {
        key: key.to_owned(),
        source: e,
    }
}

/// A controller and its sliding surface, if it has one.
type Built = (Box<dyn Controller>, Option<RowVector3<f64>>);

fn build_controller(
    key: &str,
    spec: &ControllerSpec,
    nominal: &Plant,
    period: f64,
) -> Result<Built, SimError> {
    let surface = || -> Result<SlidingSurface, SimError> {
        match (spec.surface, spec.surface_lqr) {
            (Some(s), _) => {
                SlidingSurface::new(s, nominal).map_err(|e| ctrl_err(&format!("{key}.surface"), e))
            }
            (None, Some(q)) => SlidingSurface::lqr(nominal, q)
                .map_err(|e| ctrl_err(&format!("{key}.surface_lqr"), e)),
            (None, None) => Err(SimError::Scene {
                key: format!("{key}.kind"),
                message: "needs surface or surface_lqr".into(),
            }),
        }
    };
    Ok(match spec.kind {
        ControllerKind::UdeSmc => {
            let s = surface()?;
            let c = UdeSmc::new(
                *nominal,
                s,
                spec.k.unwrap_or(1.0),
                spec.tau.unwrap_or(0.1),
                period,
            )
            .map_err(|e| ctrl_err(key, e))?;
            (Box::new(c), Some(s.s))
        }
        ControllerKind::Smc => {
            let s = surface()?;
            let c = Smc::new(
                *nominal,
                s,
                spec.k.unwrap_or(1.0),
                spec.rho.unwrap_or(0.0),
                spec.boundary_layer,
            )
            .map_err(|e| ctrl_err(key, e))?
            .with_paper_form(spec.paper_form);
            (Box::new(c), Some(s.s))
        }
        ControllerKind::Pid => {
            let derivative_filter = spec.derivative_filter.unwrap_or(0.1);
            let gains = match spec.tune {
                // Loop shaping on the nominal model the other controllers are designed on.
                Some(t) => fathom_control::pid::tune(
                    nominal,
                    t.crossover,
                    t.phase_margin_deg,
                    t.integral_ratio,
                    derivative_filter,
                ),
                None => PidGains {
                    kp: spec.kp.unwrap_or(0.0),
                    ki: spec.ki.unwrap_or(0.0),
                    kd: spec.kd.unwrap_or(0.0),
                    derivative_filter,
                },
            };
            (
                Box::new(Pid::new(gains, period).map_err(|e| ctrl_err(key, e))?),
                None,
            )
        }
        ControllerKind::OpenLoop => (Box::new(OpenLoop(spec.clone())), None),
    })
}

/// The plant side of a run: the linear plane model or the nonlinear vehicle.
trait PlantSim {
    /// The plane state `[v r psi]` or `[q theta z]`.
    fn plane_state(&self, plane: Plane) -> Vector3<f64>;
    /// The true plane state derivative for fin inputs `(rudder, stern)` (rad).
    fn plane_rate(
        &self,
        plane: Plane,
        fins: (f64, f64),
        t: f64,
    ) -> Result<Vector3<f64>, ModelError>;
    /// Advance by `h` with the fins held.
    fn step(&mut self, t: f64, h: f64, fins: (f64, f64)) -> Result<(), ModelError>;
    /// The vehicle pose, if there is one.
    fn vehicle(&self) -> Option<VehicleSample>;
    /// `Err((reason, state))` when the state left sane bounds.
    fn check(&self) -> Result<(), (String, String)>;
}

struct LinearSim {
    plane: Plane,
    truth: Plant,
    x: Vector3<f64>,
    disturbance: Option<(f64, f64)>,
}

impl LinearSim {
    fn d(&self, t: f64) -> f64 {
        self.disturbance.map_or(0.0, |(a, w)| a * (w * t).sin())
    }
    fn fin(&self, fins: (f64, f64)) -> f64 {
        match self.plane {
            Plane::Steering => fins.0,
            Plane::Diving => fins.1,
        }
    }
}

impl PlantSim for LinearSim {
    fn plane_state(&self, _plane: Plane) -> Vector3<f64> {
        self.x
    }
    fn plane_rate(
        &self,
        _plane: Plane,
        fins: (f64, f64),
        t: f64,
    ) -> Result<Vector3<f64>, ModelError> {
        Ok(self.truth.xdot(&self.x, self.fin(fins) + self.d(t)))
    }
    fn step(&mut self, t: f64, h: f64, fins: (f64, f64)) -> Result<(), ModelError> {
        let u = self.fin(fins);
        let f = |t: f64, x: &Vector3<f64>| self.truth.xdot(x, u + self.d(t));
        let k1 = f(t, &self.x);
        let k2 = f(t + h / 2.0, &(self.x + k1 * (h / 2.0)));
        let k3 = f(t + h / 2.0, &(self.x + k2 * (h / 2.0)));
        let k4 = f(t + h, &(self.x + k3 * h));
        self.x += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        Ok(())
    }
    fn vehicle(&self) -> Option<VehicleSample> {
        None
    }
    fn check(&self) -> Result<(), (String, String)> {
        if self.x.iter().all(|v| v.is_finite() && v.abs() < 1e6) {
            Ok(())
        } else {
            Err((
                "the linear plant state left |x| < 1e6".into(),
                format!("x = [{}, {}, {}]", self.x[0], self.x[1], self.x[2]),
            ))
        }
    }
}

enum Stepper {
    Rk4(Rk4),
    Dopri5(Dopri5),
}

struct NonlinearSim<'v, V: Trimmable> {
    vehicle: &'v V,
    x: V::State,
    base: V::Command,
    /// The current over the step being taken (from `currents`).
    current: Current,
    currents: CurrentProcess,
    disturbance: Option<(f64, f64)>,
    stepper: Stepper,
}

impl<V: Trimmable> NonlinearSim<'_, V> {
    fn command(&self, fins: (f64, f64), t: f64) -> V::Command {
        let d = self.disturbance.map_or(0.0, |(a, w)| a * (w * t).sin());
        let mut u = self.base;
        self.vehicle.set_fin_command(&mut u, V::RUDDER, fins.0 + d);
        self.vehicle
            .set_fin_command(&mut u, V::STERN_PLANE, fins.1 + d);
        u
    }
}

fn plane_of<S: StateVector>(x: &S, plane: Plane) -> Vector3<f64> {
    let s = x.as_slice();
    match plane {
        Plane::Steering => Vector3::new(s[1], s[5], s[11]),
        Plane::Diving => Vector3::new(s[4], s[10], s[8]),
    }
}

impl<V: Trimmable> PlantSim for NonlinearSim<'_, V> {
    fn plane_state(&self, plane: Plane) -> Vector3<f64> {
        plane_of(&self.x, plane)
    }
    fn plane_rate(
        &self,
        plane: Plane,
        fins: (f64, f64),
        t: f64,
    ) -> Result<Vector3<f64>, ModelError> {
        let xd = self
            .vehicle
            .xdot(&self.x, &self.command(fins, t), &self.current)?;
        Ok(plane_of(&xd, plane))
    }
    fn step(&mut self, t: f64, h: f64, fins: (f64, f64)) -> Result<(), ModelError> {
        let u = self.command(fins, t);
        let (vehicle, current) = (self.vehicle, self.current);
        let f = |_t: f64, x: &V::State| vehicle.xdot(x, &u, &current);
        self.x = match &mut self.stepper {
            Stepper::Rk4(s) => s.advance::<_, ModelError, _>(f, t, &self.x, h)?.0,
            Stepper::Dopri5(s) => s.advance::<_, ModelError, _>(f, t, &self.x, h)?.0,
        };
        if self.currents.varies() {
            self.currents.advance(h);
            self.current = self.currents.at(t + h);
        }
        Ok(())
    }
    fn vehicle(&self) -> Option<VehicleSample> {
        let s = self.x.as_slice();
        let u = self.base;
        let mut fins = [0.0; 4];
        for (k, f) in fins.iter_mut().enumerate().take(V::FIN_NAMES.len()) {
            *f = self.vehicle.fin(&self.x, &u, k);
        }
        Some(VehicleSample {
            eta: [s[6], s[7], s[8], s[9], s[10], s[11]],
            nu: [s[0], s[1], s[2], s[3], s[4], s[5]],
            fins,
            n_rpm: self.vehicle.propeller(&self.x, &u),
            current: [
                self.current.speed * self.current.direction.cos(),
                self.current.speed * self.current.direction.sin(),
                self.current.vertical,
            ],
        })
    }
    fn check(&self) -> Result<(), (String, String)> {
        let s = self.x.as_slice();
        let state = || {
            V::STATE_NAMES
                .iter()
                .zip(s)
                .map(|(n, v)| format!("{n} = {v:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if !self.x.is_finite() {
            return Err(("the state is not finite".into(), state()));
        }
        let limit = 80f64.to_radians();
        if s[10].abs() > limit || s[9].abs() > limit {
            return Err((
                "roll or pitch beyond 80 deg (the Euler form is singular at 90)".into(),
                state(),
            ));
        }
        let speed = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
        if speed > 20.0 {
            return Err((format!("speed {speed:.2} m/s beyond 20 m/s"), state()));
        }
        Ok(())
    }
}

/// Run every controller set of the scenario, streaming samples to the recorders.
///
/// A run that diverges stops there (its samples up to that time are kept, and an event
/// says why); the other runs go on. `stop` is polled every 1000 steps (Ctrl-C).
pub fn run(
    sc: &Scenario,
    recorders: &mut [&mut dyn Recorder],
    stop: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome, SimError> {
    let scene = &sc.scene;
    let linear = scene.plant.kind == PlantKind::Linear;
    let planes_used = |p: Plane| {
        scene.controllers.iter().any(|c| match p {
            Plane::Steering => c.steering.is_some(),
            Plane::Diving => c.diving.is_some(),
        })
    };
    let name = match &sc.vehicle {
        AnyVehicle::NpsAuv2(_) => "nps-auv2",
        AnyVehicle::Remus100(_) => "remus100",
    };
    // The hull mesh and the world's geometry are for recorders only (the convex hull takes
    // milliseconds, which a sweep of many runs without recorders does not pay).
    let drawn = !linear && !recorders.is_empty();
    let (hull, world) = if drawn {
        let hull_shape = sc.hull.shape();
        let (v, t) = hull_shape.to_trimesh();
        let hull = (v.iter().map(|p| [p.x, p.y, p.z]).collect(), t);
        // Built here for its geometry; each run builds its own (contact and sensor state).
        let world = match &scene.world {
            Some(w) => Some(World::new(w, hull_shape)?.geometry().clone()),
            None => None,
        };
        (hull, world)
    } else {
        ((Vec::new(), Vec::new()), None)
    };
    let reference_path = match &scene.reference.steering {
        Some(r) if r.kind == fathom_scene::ReferenceKind::Waypoints && !linear => {
            let z = scene
                .reference
                .diving
                .as_ref()
                .filter(|d| d.kind == fathom_scene::ReferenceKind::Constant)
                .map_or(scene.vehicle.initial.z.unwrap_or(0.0), |d| d.at(0.0));
            r.waypoints.iter().map(|w| [w[0], w[1], z]).collect()
        }
        _ => Vec::new(),
    };
    let info = RunInfo {
        scene: scene.name.clone(),
        vehicle: name,
        hull,
        world,
        reference_path,
        runs: scene.controllers.iter().map(|c| c.name.clone()).collect(),
        steering: planes_used(Plane::Steering),
        diving: planes_used(Plane::Diving),
        linear,
    };
    for r in recorders.iter_mut() {
        r.begin(&info)?;
    }
    let h = scene.simulation.step;
    let n_steps = (scene.simulation.duration / h).round() as u64;
    let total = n_steps * scene.controllers.len() as u64;
    let mut outcome = RunOutcome {
        metrics: Vec::new(),
        failures: Vec::new(),
        steps: 0,
    };
    for (ci, set) in scene.controllers.iter().enumerate() {
        let result = match &sc.vehicle {
            AnyVehicle::NpsAuv2(v) => run_set(sc, v, ci, recorders, stop, &mut |k| {
                progress(ci as u64 * n_steps + k, total)
            }),
            AnyVehicle::Remus100(v) => run_set(sc, v, ci, recorders, stop, &mut |k| {
                progress(ci as u64 * n_steps + k, total)
            }),
        };
        let (metrics, failure, steps) = result?;
        outcome.steps += steps;
        outcome.metrics.push(metrics);
        if let Some(f) = failure {
            for r in recorders.iter_mut() {
                r.event(&set.name, steps as f64 * h, &f.to_string())?;
            }
            let interrupted = matches!(f, SimError::Interrupted { .. });
            outcome.failures.push(f);
            if interrupted {
                break;
            }
        }
    }
    for r in recorders.iter_mut() {
        r.finish()?;
    }
    Ok(outcome)
}

type SetResult = Result<(RunMetrics, Option<SimError>, u64), SimError>;

fn run_set<V: Trimmable>(
    sc: &Scenario,
    vehicle: &V,
    ci: usize,
    recorders: &mut [&mut dyn Recorder],
    stop: &AtomicBool,
    progress: &mut dyn FnMut(u64),
) -> SetResult {
    let scene = &sc.scene;
    let set = &scene.controllers[ci];
    let sim = &scene.simulation;
    let h = sim.step;
    let period = sim.control_period();
    let every_control = ((period / h).round() as u64).max(1);
    let every_log = ((1.0 / (scene.output.log_rate * h)).round() as u64).max(1);
    let n_steps = (sim.duration / h).round() as u64;
    let disturbance = scene
        .environment
        .disturbance
        .map(|d| (d.amplitude, d.omega));
    let init = scene.vehicle.initial;
    let speed = scene.plant.speed;

    // The plant.
    let mut plant: Box<dyn PlantSim + '_> = if let Some(truth) = sc.truth {
        let plane = scene.plant.plane.unwrap_or(Plane::Diving);
        let x0 = match plane {
            Plane::Steering => Vector3::new(
                init.v.unwrap_or(0.0),
                init.r.unwrap_or(0.0),
                init.psi_deg.unwrap_or(0.0).to_radians(),
            ),
            Plane::Diving => Vector3::new(
                init.q.unwrap_or(0.0),
                init.theta_deg.unwrap_or(0.0).to_radians(),
                init.z.unwrap_or(0.0),
            ),
        };
        Box::new(LinearSim {
            plane,
            truth,
            x: x0,
            disturbance,
        })
    } else {
        let n = scene.plant.propeller_rpm.unwrap_or(sc.n_trim_rpm);
        let z0 = init.z.unwrap_or(0.0);
        let (mut x, mut u) = vehicle.operating_point(init.u.unwrap_or(speed), z0, sc.n_trim_rpm);
        vehicle.set_propeller(&mut x, &mut u, n);
        if let Some(n0) = init.n_rpm {
            let mut scratch = u;
            vehicle.set_propeller(&mut x, &mut scratch, n0);
        }
        {
            let s = x.as_mut_slice();
            for (i, v) in [
                (1, init.v),
                (2, init.w),
                (3, init.p),
                (4, init.q),
                (5, init.r),
                (6, init.x),
                (7, init.y),
                (9, init.phi_deg.map(f64::to_radians)),
                (10, init.theta_deg.map(f64::to_radians)),
                (11, init.psi_deg.map(f64::to_radians)),
            ] {
                if let Some(v) = v {
                    s[i] = v;
                }
            }
        }
        for (fin, v) in [
            (V::RUDDER, init.delta_r_deg),
            (V::STERN_PLANE, init.delta_s_deg),
        ] {
            if let Some(d) = v {
                let mut scratch = u;
                vehicle.set_fin(&mut x, &mut scratch, fin, d.to_radians());
            }
        }
        let stepper = match sim.integrator {
            IntegratorKind::Rk4 => Stepper::Rk4(Rk4::new(h).map_err(|e| SimError::Scene {
                key: "simulation.step".into(),
                message: e.to_string(),
            })?),
            IntegratorKind::Dopri5 => {
                Stepper::Dopri5(Dopri5::new(sim.rtol, sim.atol, h).map_err(|e| {
                    SimError::Scene {
                        key: "simulation.rtol".into(),
                        message: e.to_string(),
                    }
                })?)
            }
        };
        let currents = CurrentProcess::new(scene.environment.current);
        // The vehicle starts in its trimmed motion through the water: the velocity components
        // the scene does not set are the trim's plus the current's (MSS body form,
        // fathom_model::Current::body); those it sets are over the ground, as the state is.
        {
            let s = x.as_mut_slice();
            let trig = fathom_model::kinematics::EulerTrig::new(s[9], s[10], s[11]);
            let (nu_c, _) = currents.at(0.0).body(
                fathom_model::current::CurrentFrame::Mss,
                &trig,
                s[11],
                &Vector3::zeros(),
            );
            for (i, set) in [init.u, init.v, init.w].into_iter().enumerate() {
                if set.is_none() {
                    s[i] += nu_c[i];
                }
            }
        }
        Box::new(NonlinearSim {
            vehicle,
            x,
            base: u,
            current: currents.at(0.0),
            currents,
            disturbance,
            stepper,
        })
    };

    // The world, moved to the initial pose.
    let mut world = match (&scene.world, plant.vehicle()) {
        (Some(w), Some(v)) => {
            let mut world = World::new(w, sc.hull.shape())?;
            world.set_pose(&v.eta);
            world.scan(0.0);
            Some(world)
        }
        _ => None,
    };
    let mut collisions = Vec::new();
    // Line-of-sight runs: sum of squares, largest magnitude and count of the cross-track
    // error (m), once per control period.
    let mut cross_track = (0.0, 0.0f64, 0u64);

    // The plane loops.
    let mut loops: Vec<PlaneLoop> = Vec::new();
    for (plane, spec, pname) in [
        (Plane::Steering, &set.steering, "steering"),
        (Plane::Diving, &set.diving, "diving"),
    ] {
        let Some(spec) = spec else { continue };
        let key = format!("controller[{ci}].{pname}");
        let nominal = match plane {
            Plane::Steering => sc.steering,
            Plane::Diving => sc.diving,
        };
        let (ctrl, surface) = build_controller(&key, spec, &nominal, period)?;
        let x0 = plant.plane_state(plane);
        let reference = match plane {
            Plane::Steering => scene.reference.steering.clone(),
            Plane::Diving => scene.reference.diving.clone(),
        };
        let omega = reference.as_ref().and_then(|r| r.prefilter_omega);
        let stepwise = reference.as_ref().is_none_or(|r| {
            matches!(
                r.kind,
                fathom_scene::ReferenceKind::Constant | fathom_scene::ReferenceKind::Steps
            )
        });
        let prefilter = match plane {
            Plane::Steering => Prefilter::Steering(SteeringPrefilter::new(
                omega.unwrap_or(OMEGA_STEERING),
                x0[2],
                nominal,
            )),
            Plane::Diving => Prefilter::Diving(DivingPrefilter::new(
                omega.unwrap_or(OMEGA_DIVING),
                x0[2],
                speed,
            )),
        };
        let guidance = match reference.as_ref().map(|r| (r.kind, r)) {
            Some((fathom_scene::ReferenceKind::Waypoints, r)) => {
                let lookahead = r.lookahead.unwrap_or(2.0 * sc.hull.length());
                Guidance::Los(Los::new(
                    r.waypoints.clone(),
                    lookahead,
                    r.acceptance.unwrap_or(lookahead),
                ))
            }
            Some((fathom_scene::ReferenceKind::Altitude, r)) => Guidance::Altitude {
                altitude: r.value.unwrap_or(0.0),
                ray: world
                    .as_ref()
                    .and_then(|w| w.altimeter_ray(r.sensor.as_deref()))
                    .ok_or_else(|| SimError::Scene {
                        key: format!("reference.{pname}.sensor"),
                        message: "no altimeter".into(),
                    })?,
            },
            _ => Guidance::Time,
        };
        let limits = FinLimits {
            max: spec.fin_max(),
            rate: spec.fin_rate_deg.map_or(f64::INFINITY, f64::to_radians),
        };
        loops.push(PlaneLoop {
            plane,
            ctrl,
            limits,
            nominal,
            surface,
            prefilter,
            reference,
            guidance,
            y_ref: x0[2],
            u: 0.0,
            u_cmd: 0.0,
            e: 0.0,
            acc: PlaneAccumulator::new(scene.output.settle, period, limits.max, stepwise),
        });
    }

    let fins_of = |loops: &[PlaneLoop]| {
        let mut f = (0.0, 0.0);
        for l in loops {
            match l.plane {
                Plane::Steering => f.0 = l.u,
                Plane::Diving => f.1 = l.u,
            }
        }
        f
    };
    let mut failure = None;
    let mut k: u64 = 0;
    loop {
        let t = k as f64 * h;
        if k.is_multiple_of(every_control) {
            for l in loops.iter_mut() {
                let x = plant.plane_state(l.plane);
                let (x_d, x_d_dot) = l.prefilter.reference();
                let m = Measurement {
                    t,
                    x,
                    x_d,
                    x_d_dot,
                    output: 2,
                };
                l.u_cmd = l.ctrl.command(&m);
                l.u = l.limits.apply(l.u_cmd, l.u, period);
                l.ctrl.applied(&m, l.u);
            }
            let fins = fins_of(&loops);
            for l in loops.iter_mut() {
                let x = plant.plane_state(l.plane);
                // The true lumped uncertainty: what the nominal model does not explain,
                // projected through S (or onto b for controllers without a surface).
                let residual = match plant.plane_rate(l.plane, fins, t) {
                    Ok(rate) => rate - l.nominal.xdot(&x, l.u),
                    Err(e) => {
                        failure = Some(SimError::Model {
                            run: set.name.clone(),
                            t_secs: t,
                            source: e,
                        });
                        Vector3::zeros()
                    }
                };
                l.e = match l.surface {
                    Some(s) => (s * residual)[0] / (s * l.nominal.b)[0],
                    None => l.nominal.b.dot(&residual) / l.nominal.b.norm_squared(),
                };
                let y_ref = match &mut l.guidance {
                    Guidance::Time => l.reference.as_ref().map_or(x[2], |r| r.at(t)),
                    Guidance::Los(los) => match plant.vehicle() {
                        Some(v) => {
                            let psi_d = los.heading(v.eta[0], v.eta[1], v.eta[5]);
                            let e = los.cross_track(v.eta[0], v.eta[1]);
                            cross_track.0 += e * e;
                            cross_track.1 = cross_track.1.max(e.abs());
                            cross_track.2 += 1;
                            psi_d
                        }
                        None => l.y_ref,
                    },
                    Guidance::Altitude { altitude, ray } => {
                        let range = world
                            .as_ref()
                            .and_then(|w| w.ranges().get(*ray).copied())
                            .unwrap_or(f64::NAN);
                        match plant.vehicle() {
                            Some(v) => {
                                altitude_depth(v.eta[2], v.eta[3], v.eta[4], range, *altitude)
                                    .unwrap_or(l.y_ref)
                            }
                            None => l.y_ref,
                        }
                    }
                };
                l.y_ref = y_ref;
                let e_hat = l.ctrl.signals().e_hat.unwrap_or(f64::NAN);
                let (x_d, _) = l.prefilter.reference();
                l.acc.add(t, x[2], y_ref, x_d[2], l.u, l.e, e_hat);
                l.prefilter.step(y_ref, period);
            }
        }
        if k.is_multiple_of(every_log) || k == n_steps {
            let mut sample = Sample {
                t,
                step: k,
                steering: None,
                diving: None,
                vehicle: plant.vehicle(),
                ranges: world
                    .as_ref()
                    .map_or_else(Vec::new, |w| w.ranges().to_vec()),
            };
            for l in &loops {
                let x = plant.plane_state(l.plane);
                let (x_d, _) = l.prefilter.reference();
                let sig = l.ctrl.signals();
                let ps = PlaneSample {
                    x: [x[0], x[1], x[2]],
                    x_d: [x_d[0], x_d[1], x_d[2]],
                    y_ref: l.y_ref,
                    u_cmd: l.u_cmd,
                    u: l.u,
                    sigma: sig.sigma.unwrap_or(f64::NAN),
                    e: l.e,
                    e_hat: sig.e_hat.unwrap_or(f64::NAN),
                };
                match l.plane {
                    Plane::Steering => sample.steering = Some(ps),
                    Plane::Diving => sample.diving = Some(ps),
                }
            }
            for r in recorders.iter_mut() {
                r.record(&set.name, &sample)?;
            }
        }
        if failure.is_some() || k == n_steps {
            break;
        }
        if k.is_multiple_of(1000) {
            progress(k);
            if stop.load(Ordering::Relaxed) {
                failure = Some(SimError::Interrupted { t_secs: t });
                break;
            }
        }
        let fins = fins_of(&loops);
        if let Err(e) = plant.step(t, h, fins) {
            failure = Some(SimError::Model {
                run: set.name.clone(),
                t_secs: t,
                source: e,
            });
            break;
        }
        k += 1;
        if let Err((reason, state)) = plant.check() {
            failure = Some(SimError::Diverged {
                run: set.name.clone(),
                t_secs: k as f64 * h,
                reason,
                state,
            });
            // Record the state where it blew up, then stop.
            let sample = Sample {
                t: k as f64 * h,
                step: k,
                steering: None,
                diving: None,
                vehicle: plant.vehicle(),
                ranges: Vec::new(),
            };
            for r in recorders.iter_mut() {
                r.record(&set.name, &sample)?;
            }
            break;
        }
        // The world follows the integrated pose: contacts, then the sensors.
        if let (Some(w), Some(v)) = (world.as_mut(), plant.vehicle()) {
            let t = k as f64 * h;
            w.set_pose(&v.eta);
            for c in w.contacts(t) {
                let message = format!(
                    "contact with `{}` at N {:.2}, E {:.2}, D {:.2} m, penetration {:.3} m",
                    c.object, c.point[0], c.point[1], c.point[2], c.penetration
                );
                for r in recorders.iter_mut() {
                    r.event(&set.name, t, &message)?;
                }
                if w.on_collision == CollisionAction::Stop && failure.is_none() {
                    failure = Some(SimError::Collision {
                        run: set.name.clone(),
                        t_secs: t,
                        object: c.object.clone(),
                        point: c.point,
                        penetration: c.penetration,
                    });
                }
                collisions.push(c);
            }
            w.scan(t);
            if failure.is_some() {
                // Record the pose where it hit, then stop.
                let sample = Sample {
                    t,
                    step: k,
                    steering: None,
                    diving: None,
                    vehicle: plant.vehicle(),
                    ranges: w.ranges().to_vec(),
                };
                for r in recorders.iter_mut() {
                    r.record(&set.name, &sample)?;
                }
                break;
            }
        }
    }
    progress(k);
    let t_end = k as f64 * h;
    let mut metrics = RunMetrics {
        controller: set.name.clone(),
        steering: None,
        diving: None,
        simulated_secs: t_end,
        collisions,
        cross_track: (cross_track.2 > 0).then(|| CrossTrack {
            rms: (cross_track.0 / cross_track.2 as f64).sqrt(),
            max: cross_track.1,
        }),
    };
    for l in &loops {
        let m = Some(l.acc.finish(t_end));
        match l.plane {
            Plane::Steering => metrics.steering = m,
            Plane::Diving => metrics.diving = m,
        }
    }
    Ok((metrics, failure, k))
}
