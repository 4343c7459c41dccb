//! One plane's closed loop: where its raw reference comes from (time, waypoints, altitude),
//! the prefilter that turns it into `x_d`, the controller, the fin limits, the lumped
//! uncertainty it faces, and its metrics.

use fathom_control::{
    Controller, DivingPrefilter, InputLimits, Measurement, Plant, SteeringPrefilter,
};
use fathom_model::Plane;
use nalgebra::{RowVector3, Vector3};

use crate::SimError;
use crate::guidance::{Los, altitude_depth, wrap};
use crate::metrics::{CrossTrackAccumulator, PlaneAccumulator};
use crate::plan::{
    MssLaw, PathLaw, Plan, PlanePlan, ReferenceFilter, ReferenceSource, TimeReference,
};
use crate::recorder::{PlaneSample, VehicleSample};
use crate::world::World;

/// Where a plane's raw reference comes from, at run time.
enum Guidance {
    /// A function of time, or hold the initial output when there is no reference.
    Time(Option<TimeReference>),
    /// Line-of-sight steering along waypoints.
    Los(Los),
    /// One of MSS's heading laws along waypoints.
    Mss(MssLaw),
    /// Terrain following: altitude (m) on the ray `ray` of the world's ranges.
    Altitude { altitude: f64, ray: usize },
}

impl Guidance {
    fn new(source: &ReferenceSource, key: &str, world: Option<&World>) -> Result<Self, SimError> {
        Ok(match source {
            ReferenceSource::Hold => Guidance::Time(None),
            ReferenceSource::Time(r) => Guidance::Time(Some(r.clone())),
            ReferenceSource::Waypoints {
                waypoints,
                lookahead,
                acceptance,
                law,
            } => match law {
                PathLaw::Los => Guidance::Los(Los::new(waypoints.clone(), *lookahead, *acceptance)),
                PathLaw::Mss(l) => Guidance::Mss(l.clone()),
            },
            ReferenceSource::Altitude { altitude, sensor } => Guidance::Altitude {
                altitude: *altitude,
                ray: world
                    .and_then(|w| w.altimeter_ray(sensor.as_deref()))
                    .ok_or_else(|| SimError::Scene {
                        key: format!("{key}.sensor"),
                        message: "no altimeter".into(),
                    })?,
            },
        })
    }
}

/// What turns the plane's raw reference into `x_d`: the fourth-order prefilter, or on a
/// waypoint path MSS's LOS observer.
enum Prefilter {
    Steering(SteeringPrefilter),
    Diving(DivingPrefilter),
    /// `LOSobserver.m` on the heading command: `x_d = [0, r_d, psi_d]`, stepped at the
    /// control period (MSS's `SIMremus100.m` ALOS loop); `command` the latest.
    Observer {
        k_f: f64,
        psi_d: f64,
        r_d: f64,
        command: f64,
    },
    /// `refModel.m` towards the set point: `(x_d, v_d, a_d)` of the heading (rad) or the
    /// depth (m), stepped at the control period, as MSS's `SIMremus100.m` shapes its
    /// commands; the diving `x_d` from the depth's derivatives at the speed `u0`, as
    /// [`DivingPrefilter`] makes it; `set_point` the latest.
    RefModel {
        model: fathom_control::guidance::RefModel,
        state: (f64, f64, f64),
        set_point: f64,
        diving_u0: Option<f64>,
    },
}

impl Prefilter {
    fn reference(&self) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Prefilter::Steering(p) => p.reference(),
            Prefilter::Diving(p) => p.reference(),
            &Prefilter::Observer {
                k_f,
                psi_d,
                r_d,
                command,
            } => {
                // The observer's own rate equation gives r_d_dot.
                let w_n = k_f + k_f.sqrt();
                let r_d_dot =
                    w_n.powi(2) * fathom_control::angle::ssa(command - psi_d) - 2.0 * w_n * r_d;
                (
                    Vector3::new(0.0, r_d, psi_d),
                    Vector3::new(0.0, r_d_dot, r_d),
                )
            }
            Prefilter::RefModel {
                model,
                state: (x, v, a),
                set_point,
                diving_u0,
            } => match diving_u0 {
                None => (Vector3::new(0.0, *v, *x), Vector3::new(0.0, *a, *v)),
                Some(u0) => {
                    let jerk = model.jerk((*x, *v, *a), *set_point);
                    (
                        Vector3::new(-a / u0, -v / u0, *x),
                        Vector3::new(-jerk / u0, -a / u0, *v),
                    )
                }
            },
        }
    }
    fn step(&mut self, r: f64, dt: f64) {
        match self {
            Prefilter::Steering(p) => p.step(r, dt),
            Prefilter::Diving(p) => p.step(r, dt),
            Prefilter::Observer {
                k_f,
                psi_d,
                r_d,
                command,
            } => {
                let obs = fathom_control::guidance::LosObserver { k_f: *k_f, h: dt };
                (*psi_d, *r_d) = obs.step(*psi_d, *r_d, r);
                *command = r;
            }
            Prefilter::RefModel {
                model,
                state,
                set_point,
                ..
            } => {
                model.h = dt;
                *state = model.step(*state, r);
                *set_point = r;
            }
        }
    }
}

/// What a plane loop reads of the rest of the run at a control instant.
pub(crate) struct Surroundings<'a> {
    pub vehicle: Option<VehicleSample>,
    pub world: Option<&'a World>,
    pub cross_track: &'a mut CrossTrackAccumulator,
}

/// A plane's closed loop.
pub(crate) struct PlaneLoop {
    pub plane: Plane,
    ctrl: Box<dyn Controller>,
    limits: InputLimits,
    /// The nominal plane model; none when the scene needs no model (open-loop only, and the
    /// vehicle does not trim): the lumped uncertainty is then NaN.
    nominal: Option<Plant>,
    surface: Option<RowVector3<f64>>,
    prefilter: Prefilter,
    guidance: Guidance,
    period: f64,
    /// The raw reference of the latest control step.
    y_ref: f64,
    /// The fin command held over the steps (rad), after limits.
    pub u: f64,
    u_cmd: f64,
    e: f64,
    /// A command set from outside for the next step (rad, before limits).
    pub command_override: Option<f64>,
    /// The prefiltered reference the controller was given at the latest control instant,
    /// held until the next (as the command is): what the metrics and the log pair with x.
    x_d: Vector3<f64>,
    pub acc: PlaneAccumulator,
}

impl PlaneLoop {
    /// The loop of `plane` as planned, starting from the plane state `x0`.
    pub fn new(
        plan: &Plan,
        plane: Plane,
        planned: &PlanePlan,
        x0: Vector3<f64>,
        world: Option<&World>,
    ) -> Result<Self, SimError> {
        let period = plan.clock.control_period;
        let guidance = Guidance::new(&planned.reference, &format!("reference.{plane}"), world)?;
        let y0 = match (planned.start_at_reference, &guidance) {
            (true, Guidance::Time(Some(r))) => r.at(0.0),
            _ => x0[2],
        };
        let prefilter = match (planned.filter, plane) {
            (ReferenceFilter::RefModel(m), _) => Prefilter::RefModel {
                model: fathom_control::guidance::RefModel {
                    v_max: m.v_max,
                    zeta: m.zeta,
                    w: m.w,
                    h: period,
                    angle: plane == Plane::Steering,
                },
                state: (y0, 0.0, 0.0),
                set_point: y0,
                diving_u0: (plane == Plane::Diving).then_some(plan.speed),
            },
            // (The scene gives an observer only on a waypoint path, a steering reference.)
            (ReferenceFilter::LosObserver { k_f }, _) => Prefilter::Observer {
                k_f,
                psi_d: y0,
                r_d: 0.0,
                command: y0,
            },
            (ReferenceFilter::Prefilter { omega }, Plane::Steering) => Prefilter::Steering(
                SteeringPrefilter::new(omega, y0, plan.nominal[plane]).with_sway(planned.sway),
            ),
            (ReferenceFilter::Prefilter { omega }, Plane::Diving) => {
                Prefilter::Diving(DivingPrefilter::new(omega, y0, plan.speed))
            }
        };
        let limits = planned.limits;
        Ok(Self {
            plane,
            ctrl: planned.design.controller(),
            limits,
            nominal: plan.has_nominal.then_some(plan.nominal[plane]),
            surface: planned.design.surface,
            prefilter,
            guidance,
            period,
            y_ref: x0[2],
            u: 0.0,
            u_cmd: 0.0,
            e: 0.0,
            command_override: None,
            x_d: Vector3::new(0.0, 0.0, y0),
            acc: PlaneAccumulator::new(plan.settle, period, limits.max, planned.stepwise),
        })
    }

    /// The control instant `t`: the controller's command, the fin limits, and the
    /// controller told what was applied (an override replaces the command).
    pub fn command(&mut self, t: f64, x: Vector3<f64>) {
        let (x_d, x_d_dot) = self.prefilter.reference();
        self.x_d = x_d;
        let m = Measurement {
            t,
            x,
            x_d,
            x_d_dot,
            output: Plane::OUTPUT,
        };
        self.u_cmd = self.ctrl.command(&m);
        let wanted = self.command_override.take().unwrap_or(self.u_cmd);
        self.u = self.limits.apply(wanted, self.u, self.period);
        self.ctrl.applied(&m, self.u);
    }

    /// The input's magnitude limit (its unit).
    pub fn input_limit(&self) -> f64 {
        self.limits.max
    }

    /// Between control instants: an override is held, within the fin's magnitude limit.
    pub fn hold_override(&mut self) {
        if let Some(u) = self.command_override.take() {
            self.u = u.clamp(-self.limits.max, self.limits.max);
        }
    }

    /// After every plane has its command: the true lumped uncertainty (what the nominal
    /// model does not explain of the true plane rate `rate`; zero when the model failed),
    /// the raw reference, the metrics, and the prefilter stepped over the control period.
    pub fn observe(
        &mut self,
        t: f64,
        x: Vector3<f64>,
        rate: Option<Vector3<f64>>,
        around: Surroundings,
    ) {
        self.e = match self.nominal {
            Some(nominal) => {
                let residual = rate.map_or_else(Vector3::zeros, |r| r - nominal.xdot(&x, self.u));
                // Projected through S (or onto b for controllers without a surface).
                match self.surface {
                    Some(s) => (s * residual)[0] / (s * nominal.b)[0],
                    None => nominal.b.dot(&residual) / nominal.b.norm_squared(),
                }
            }
            None => f64::NAN,
        };
        self.y_ref = self.raw_reference(t, x, around);
        let sample = self.sample(x);
        self.acc.add(t, &sample);
        self.prefilter.step(self.y_ref, self.period);
    }

    /// Whether the raw reference follows the vehicle's pose (waypoints, altitude).
    pub fn follows_vehicle(&self) -> bool {
        !matches!(self.guidance, Guidance::Time(_))
    }

    fn raw_reference(&mut self, t: f64, x: Vector3<f64>, around: Surroundings) -> f64 {
        match &mut self.guidance {
            Guidance::Time(r) => r.as_ref().map_or(x[2], |r| r.at(t)),
            Guidance::Los(los) => match around.vehicle {
                Some(v) => {
                    let psi_d = los.heading(v.eta[0], v.eta[1], v.eta[5]);
                    around.cross_track.add(los.cross_track(v.eta[0], v.eta[1]));
                    psi_d
                }
                None => self.y_ref,
            },
            // MSS's laws give an unwrapped heading; it is taken within pi of the vehicle's.
            Guidance::Mss(law) => match around.vehicle {
                Some(v) => {
                    let (psi_d, y_e) = law.step(v.eta[0], v.eta[1]);
                    around.cross_track.add(y_e);
                    v.eta[5] + wrap(psi_d - v.eta[5])
                }
                None => self.y_ref,
            },
            Guidance::Altitude { altitude, ray } => {
                let range = around
                    .world
                    .and_then(|w| w.ranges().get(*ray).copied())
                    .unwrap_or(f64::NAN);
                match around.vehicle {
                    Some(v) => altitude_depth(v.eta[2], v.eta[3], v.eta[4], range, *altitude)
                        .unwrap_or(self.y_ref),
                    None => self.y_ref,
                }
            }
        }
    }

    /// The plane's signals for the plane state `x`, against the reference `x_d` of the
    /// latest control instant (not the prefilter's state after it stepped: that is
    /// `x_d(t + T)`).
    pub fn sample(&self, x: Vector3<f64>) -> PlaneSample {
        let x_d = self.x_d;
        let sig = self.ctrl.signals();
        PlaneSample {
            x: [x[0], x[1], x[2]],
            x_d: [x_d[0], x_d[1], x_d[2]],
            y_ref: self.y_ref,
            u_cmd: self.u_cmd,
            u: self.u,
            sigma: sig.sigma.unwrap_or(f64::NAN),
            e: self.e,
            e_hat: sig.e_hat.unwrap_or(f64::NAN),
        }
    }
}
