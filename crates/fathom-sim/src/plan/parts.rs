//! The resolved parts a run is built from: every default decided, angles in radians. The
//! runner reads these, never the scene's tables.

use fathom_control::InputLimits;
use fathom_model::integrators::{Dopri5, Rk4};
use fathom_model::{Integrator, ModelError, PerPlane, Plane, StateVector};
use fathom_scene::{
    CollisionAction, ControllerSet, InitialState, IntegratorKind, PrefilterStart, Reference, Scene,
    SimulationSpec, WaypointLaw, WorldSpec,
};

use super::controllers::PlaneDesign;
use super::scene_err;
use crate::SimError;

/// Default prefilter bandwidths (rad/s): steering 0.5, diving 0.25 (docs/PAPER.md).
const OMEGA_STEERING: f64 = 0.5;
const OMEGA_DIVING: f64 = 0.25;

/// The integrator of every step, built (its step and tolerances checked); each run
/// advances its own copy.
#[derive(Debug, Clone, Copy)]
pub enum Stepper {
    /// Classic fixed-step RK4.
    Rk4(Rk4),
    /// Adaptive Dormand-Prince 5(4) over each step.
    Dopri5(Dopri5),
}

impl Stepper {
    pub(super) fn new(sim: &SimulationSpec) -> Result<Self, SimError> {
        Ok(match sim.integrator {
            IntegratorKind::Rk4 => Stepper::Rk4(
                Rk4::new(sim.step).map_err(|e| scene_err("simulation.step", e.to_string()))?,
            ),
            IntegratorKind::Dopri5 => Stepper::Dopri5(
                Dopri5::new(sim.rtol, sim.atol, sim.step)
                    .map_err(|e| scene_err("simulation.rtol", e.to_string()))?,
            ),
        })
    }

    /// `x` advanced from `t` over `h` (s) by the state derivative `f`.
    pub(crate) fn advance<S: StateVector>(
        &mut self,
        f: impl FnMut(f64, &S) -> Result<S, ModelError>,
        t: f64,
        x: &S,
        h: f64,
    ) -> Result<S, ModelError> {
        Ok(match self {
            Stepper::Rk4(s) => s.advance(f, t, x, h)?.0,
            Stepper::Dopri5(s) => s.advance(f, t, x, h)?.0,
        })
    }
}

/// A command channel's open-loop schedule: `values[i]` from `times[i]` on (`values[0]`
/// before `times[0]`), a zero-order hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    times: Vec<f64>,
    values: Vec<f64>,
}

impl Schedule {
    pub(super) fn of(s: &fathom_scene::Schedule) -> Self {
        Self {
            times: s.times.clone(),
            values: s.values.clone(),
        }
    }
    /// The command at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        self.values.get(i).copied().unwrap_or(f64::NAN)
    }
}

/// Station keeping: the pose held and the PID gains per degree of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// The NED position held (m).
    pub position: [f64; 3],
    /// The heading held (rad).
    pub heading: f64,
    /// Proportional gains `[x y z phi theta psi]`.
    pub kp: [f64; 6],
    /// Integral gains.
    pub ki: [f64; 6],
    /// Derivative gains on `u v w p q r`.
    pub kd: [f64; 6],
}

/// The initial-state components a scene sets (SI, rad); the others come from the
/// operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(missing_docs, reason = "the state names")]
pub struct Initial {
    pub u: Option<f64>,
    pub v: Option<f64>,
    pub w: Option<f64>,
    pub p: Option<f64>,
    pub q: Option<f64>,
    pub r: Option<f64>,
    pub x: Option<f64>,
    pub y: Option<f64>,
    pub z: Option<f64>,
    pub phi: Option<f64>,
    pub theta: Option<f64>,
    pub psi: Option<f64>,
    pub delta_r: Option<f64>,
    pub delta_s: Option<f64>,
    pub n_rpm: Option<f64>,
}

impl From<&InitialState> for Initial {
    fn from(i: &InitialState) -> Self {
        let rad = |deg: Option<f64>| deg.map(f64::to_radians);
        Self {
            u: i.u,
            v: i.v,
            w: i.w,
            p: i.p,
            q: i.q,
            r: i.r,
            x: i.x,
            y: i.y,
            z: i.z,
            phi: rad(i.phi_deg),
            theta: rad(i.theta_deg),
            psi: rad(i.psi_deg),
            delta_r: rad(i.delta_r_deg),
            delta_s: rad(i.delta_s_deg),
            n_rpm: i.n_rpm,
        }
    }
}

/// A reference of time (constant, steps, sine, piecewise), in SI units.
#[derive(Debug, Clone)]
pub struct TimeReference(Reference);

impl TimeReference {
    /// The value at `t` (rad or m).
    pub fn at(&self, t: f64) -> f64 {
        self.0.at(t)
    }
}

/// How a waypoint path is followed: fathom's lookahead LOS, or one of MSS's laws made on
/// the path at the control period, in its initial state.
#[derive(Debug, Clone)]
pub enum PathLaw {
    /// Lookahead LOS with a radius of acceptance (`crate::guidance::Los`).
    Los,
    /// One of MSS's heading laws.
    Mss(MssLaw),
}

/// MSS's heading laws a mission may follow.
#[derive(Debug, Clone)]
pub enum MssLaw {
    /// Integral LOS (`ILOSpsi.m`).
    Ilos(fathom_control::guidance::IlosPsi),
    /// Adaptive LOS (`ALOSpsi.m`).
    Alos(fathom_control::guidance::AlosPsi),
}

impl MssLaw {
    /// The heading command (rad, not wrapped) and the cross-track error (m) at `(x, y)`.
    pub fn step(&mut self, x: f64, y: f64) -> (f64, f64) {
        match self {
            MssLaw::Ilos(l) => {
                let o = l.step(x, y);
                (o.angle, o.y_e)
            }
            MssLaw::Alos(l) => {
                let o = l.step(x, y);
                (o.psi_ref, o.y_e)
            }
        }
    }
}

/// Where a plane's raw reference comes from.
#[derive(Debug, Clone)]
pub enum ReferenceSource {
    /// None: the plane holds its initial output.
    Hold,
    /// A function of time.
    Time(TimeReference),
    /// Line-of-sight steering along `waypoints` (`[north, east]`, m).
    Waypoints {
        /// The path's points.
        waypoints: Vec<[f64; 2]>,
        /// Lookahead distance (m).
        lookahead: f64,
        /// Radius of acceptance (m).
        acceptance: f64,
        /// The law, made on the path (a run steps its own copy).
        law: PathLaw,
    },
    /// Terrain following: hold `altitude` (m) on the altimeter `sensor` (default the first).
    Altitude {
        /// Altitude above the seabed (m).
        altitude: f64,
        /// The altimeter's name.
        sensor: Option<String>,
    },
}

/// One plane's loop as planned.
#[derive(Debug, Clone)]
pub struct PlanePlan {
    /// The controller, designed.
    pub design: PlaneDesign,
    /// The input's magnitude and rate limits (its unit, per second).
    pub limits: InputLimits,
    /// Where the raw reference comes from.
    pub reference: ReferenceSource,
    /// What turns the raw reference into the controller's `x_d`.
    pub filter: ReferenceFilter,
    /// Each change of the reference starts a metrics segment (piecewise constant).
    pub stepwise: bool,
    /// The prefilter starts at the reference's value at t = 0 (else at the vehicle's).
    pub start_at_reference: bool,
    /// Steering: the prefilter feeds the induced sway `v_d` forward.
    pub sway: bool,
}

/// What shapes a plane's raw reference into `x_d` (the scene allows one per reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceFilter {
    /// fathom's fourth-order prefilter of this bandwidth (rad/s).
    Prefilter {
        /// Bandwidth (rad/s).
        omega: f64,
    },
    /// MSS's LOS observer of gain `K_f` (1/s), on a waypoint path's heading.
    LosObserver {
        /// `K_f` (1/s).
        k_f: f64,
    },
    /// MSS's reference model, on a step reference.
    RefModel(fathom_scene::RefModelSpec),
}

impl ReferenceFilter {
    /// The filter `reference` asks for in `plane`: its reference model or LOS observer,
    /// else the prefilter at its bandwidth or the plane's default.
    fn of(reference: Option<&Reference>, plane: Plane) -> Self {
        if let Some(Reference::Waypoints(r)) = reference
            && let Some(k_f) = r.observer_k_f
        {
            return Self::LosObserver { k_f };
        }
        if let Some(m) = reference.and_then(Reference::ref_model) {
            return Self::RefModel(m);
        }
        let default_omega = match plane {
            Plane::Steering => OMEGA_STEERING,
            Plane::Diving => OMEGA_DIVING,
        };
        Self::Prefilter {
            omega: reference
                .and_then(Reference::prefilter_omega)
                .unwrap_or(default_omega),
        }
    }
}

/// One controller set as planned.
#[derive(Debug, Clone)]
pub struct SetPlan {
    /// Its name (the recordings' run name).
    pub name: String,
    /// Each plane's loop, where the set controls it.
    pub planes: PerPlane<Option<PlanePlan>>,
    /// Open-loop schedules as (command channel index, schedule).
    pub schedules: Vec<(usize, Schedule)>,
    /// Station keeping, when the set holds a position.
    pub station: Option<Station>,
}

/// The world of a plan: its scene table (the world module builds from it) and how
/// contacts act.
#[derive(Debug, Clone)]
pub struct WorldPlan {
    /// The `[world]` table.
    pub spec: WorldSpec,
    /// Contacts push back (the contact response is in the equations of motion).
    pub respond: bool,
}

impl WorldPlan {
    pub(super) fn of(spec: &WorldSpec) -> Self {
        Self {
            spec: spec.clone(),
            respond: spec.on_collision == CollisionAction::Respond,
        }
    }
}

/// The reference source of `plane`: the lookahead's default twice the hull length; an
/// MSS law made on the path at the control period `period` (s); a set's own `law` in place
/// of the reference's.
fn reference_source(
    reference: Option<&Reference>,
    law: Option<WaypointLaw>,
    hull_length: f64,
    period: f64,
) -> Result<ReferenceSource, SimError> {
    use fathom_control::guidance::{AlosPsi, IlosPsi};
    Ok(match reference {
        None => ReferenceSource::Hold,
        Some(Reference::Waypoints(r)) => {
            let lookahead = r.lookahead.unwrap_or(2.0 * hull_length);
            let acceptance = r.acceptance.unwrap_or(lookahead);
            let path = r.waypoints.clone();
            let key = if r.acceptance.is_some() {
                "reference.steering.acceptance"
            } else {
                "reference.steering.waypoints"
            };
            let err = |e: fathom_control::guidance::GuidanceError| scene_err(key, e.to_string());
            let law = match law.unwrap_or(r.law) {
                WaypointLaw::Los => PathLaw::Los,
                WaypointLaw::Ilos { kappa } => PathLaw::Mss(MssLaw::Ilos(
                    IlosPsi::new(path, lookahead, kappa, period, acceptance).map_err(err)?,
                )),
                WaypointLaw::Alos { gamma_h } => PathLaw::Mss(MssLaw::Alos(
                    AlosPsi::new(path, lookahead, gamma_h, period, acceptance).map_err(err)?,
                )),
            };
            ReferenceSource::Waypoints {
                waypoints: r.waypoints.clone(),
                lookahead,
                acceptance,
                law,
            }
        }
        Some(Reference::Altitude(r)) => ReferenceSource::Altitude {
            altitude: r.value,
            sensor: r.sensor.clone(),
        },
        Some(other) => ReferenceSource::Time(TimeReference(other.clone())),
    })
}

/// Controller set `ci` of `scene` with its designs, the default input limits
/// `input_limit` and the channel-resolved `schedules`, its guidance at the control
/// period `period` (s).
pub(super) fn set_plan(
    scene: &Scene,
    set: &ControllerSet,
    mut designs: PerPlane<Option<PlaneDesign>>,
    input_limit: &PerPlane<f64>,
    schedules: Vec<(usize, Schedule)>,
    (hull_length, period): (f64, f64),
) -> Result<SetPlan, SimError> {
    let mut planes = PerPlane::default();
    for plane in Plane::ALL {
        let (Some(spec), Some(design)) = (set.plane(plane), designs[plane].take()) else {
            continue;
        };
        let reference = scene.reference.plane(plane);
        let prefilter = scene.reference.prefilter;
        planes[plane] = Some(PlanePlan {
            design,
            limits: InputLimits {
                max: spec.limits().max_or(input_limit[plane]),
                rate: spec
                    .limits()
                    .rate_deg
                    .map_or(f64::INFINITY, f64::to_radians),
            },
            reference: reference_source(
                reference,
                set.guidance.map(|g| g.law),
                hull_length,
                period,
            )?,
            filter: ReferenceFilter::of(reference, plane),
            stepwise: reference.is_none_or(Reference::is_stepwise),
            start_at_reference: prefilter.start == PrefilterStart::Reference,
            sway: prefilter.sway,
        });
    }
    Ok(SetPlan {
        name: set.name.clone(),
        planes,
        schedules,
        station: set.station.as_ref().map(|st| Station {
            position: st.position,
            heading: st.heading_deg.to_radians(),
            kp: st.kp,
            ki: st.ki,
            kd: st.kd,
        }),
    })
}

/// The waypoint path in NED at the constant depth reference (or the initial depth); empty
/// when the scene follows none (what a recording draws).
pub(super) fn reference_path(scene: &Scene) -> Vec<[f64; 3]> {
    match &scene.reference.steering {
        Some(Reference::Waypoints(r)) if !scene.plant.kind.is_linear() => {
            let z = scene
                .reference
                .diving
                .as_ref()
                .filter(|d| matches!(d, Reference::Constant(_)))
                .map_or(scene.vehicle.initial.z.unwrap_or(0.0), |d| d.at(0.0));
            r.waypoints.iter().map(|w| [w[0], w[1], z]).collect()
        }
        _ => Vec::new(),
    }
}
