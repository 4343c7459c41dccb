//! The closed-loop runner.
//!
//! A [`Run`] is one controller set of a [`Plan`], stepped one integration step at a
//! time; [`run`] steps every set of a plan to its end and streams the samples to the
//! recorders. Between steps a caller (an example, the Python package, a learning agent) can
//! read the time, the plant state and every plane's signals, and override a command for the
//! next step.
//!
//! One [`Run::step`] at step index k (t = k h):
//! 1. at a control instant: each plane's controller (or its override) -> fin limits; then
//!    the lumped uncertainty, the raw reference (time, waypoints or altitude), the metrics,
//!    and the prefilter stepped over the control period;
//! 2. at a logging instant (and at the end): a [`Sample`] to every recorder;
//! 3. the plant advanced over `[t, t + h)` with the commands held (zero-order hold at the
//!    step's start time, as MSS-style RK4 loops do), its state checked, and the world moved
//!    to the new pose (contacts, then the sensors).

mod initial;
mod logging;
mod plane_loop;
mod plant;
mod station;
mod waves;
mod world_sync;

use std::sync::atomic::{AtomicBool, Ordering};

use fathom_model::{PerPlane, Plane};
use nalgebra::Vector3;

use crate::SimError;
use crate::hull::HullParts;
use crate::metrics::{CrossTrackAccumulator, RunMetrics};
use crate::plan::{Clock, Plan, Schedule};
use crate::recorder::{PlaneSample, Recorder, Sample};
use crate::world::{Contact, World};
use plane_loop::{PlaneLoop, Surroundings};
use plant::PlantSim;

/// What a run of a plan gives: per controller set its metrics, and the failures.
#[derive(Debug)]
pub struct RunOutcome {
    /// Metrics per controller set (also for a run that stopped early: up to that time).
    pub metrics: Vec<RunMetrics>,
    /// Runs that stopped early, and why.
    pub failures: Vec<SimError>,
    /// Integration steps taken, all runs together.
    pub steps: u64,
}

impl RunOutcome {
    /// The metrics document of a run of `plan` (what `fathom run --metrics` writes and the
    /// Python package's `Result.metrics` is): the scene's name, whether every set ran to
    /// its end, the perturbation factors applied, and each set's metrics.
    pub fn document(&self, plan: &Plan) -> serde_json::Value {
        serde_json::json!({
            "scene": plan.name,
            "complete": self.failures.is_empty(),
            "perturbation": plan.perturbation,
            "runs": self.metrics,
        })
    }
}

/// How one controller set's run ended.
#[derive(Debug)]
pub struct SetOutcome {
    /// Its metrics up to where it ended.
    pub metrics: RunMetrics,
    /// Why it stopped early, if it did.
    pub failure: Option<SimError>,
    /// Integration steps taken.
    pub steps: u64,
}

/// The world of a run at the vehicle's initial pose, responding to contacts when the
/// scene says so (a stiffness too high for the step is an error at its key).
fn world_of(plan: &Plan, plant: &dyn PlantSim) -> Result<Option<World>, SimError> {
    let (Some(w), Some(v)) = (&plan.world, plant.vehicle()) else {
        return Ok(None);
    };
    let mut world = World::new(&w.spec, plan.hull.parts())?;
    if w.respond {
        let mp = plan.vehicle.mass_properties();
        world.respond(plan.hull.contact_points(), mp.mass, mp.g, plan.clock.h)?;
    }
    world.set_pose(&v.eta);
    if let Some(r) = world.response_mut() {
        r.settle(plant.state());
    }
    world.scan(0.0);
    Ok(Some(world))
}

/// One controller set of a plan, stepped from outside (the crate's docs show one driven
/// from a program).
pub struct Run {
    name: String,
    plant: Box<dyn PlantSim>,
    loops: Vec<PlaneLoop>,
    world: Option<World>,
    clock: Clock,
    k: u64,
    collisions: Vec<Contact>,
    cross_track: CrossTrackAccumulator,
    failure: Option<SimError>,
    done: bool,
    /// The set's open-loop schedules: (command channel, schedule).
    schedules: Vec<(usize, Schedule)>,
    /// Station keeping, when the set holds a position.
    station: Option<station::StationLoop>,
}

impl Run {
    /// The run of controller set `set` (index into the scene's `[[controller]]`), at t = 0.
    pub fn new(plan: &Plan, set: usize) -> Result<Self, SimError> {
        let spec = plan.sets.get(set).ok_or(SimError::NoSet {
            set,
            sets: plan.sets.len(),
        })?;
        let plant = initial::plant(plan);
        let world = world_of(plan, plant.as_ref())?;
        let mut loops = Vec::new();
        for plane in Plane::ALL {
            if let Some(p) = &spec.planes[plane] {
                let x0 = plant.plane_state(plane);
                loops.push(PlaneLoop::new(plan, plane, p, x0, world.as_ref())?);
            }
        }
        Ok(Self {
            name: spec.name.clone(),
            plant,
            loops,
            world,
            clock: plan.clock,
            k: 0,
            collisions: Vec::new(),
            cross_track: CrossTrackAccumulator::default(),
            failure: None,
            done: false,
            schedules: spec.schedules.clone(),
            station: spec
                .station
                .as_ref()
                .map(|st| station::StationLoop::new(st, plan.clock.control_period, plan.settle)),
        })
    }

    /// The controller set's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Simulated time (s).
    pub fn t(&self) -> f64 {
        self.clock.t(self.k)
    }
    /// Integration steps taken.
    pub fn step_index(&self) -> u64 {
        self.k
    }
    /// Integration steps of the whole run.
    pub fn total_steps(&self) -> u64 {
        self.clock.n_steps
    }
    /// `true` once the run reached its duration or stopped early.
    pub fn is_done(&self) -> bool {
        self.done
    }
    /// Why the run stopped early, once it has.
    pub fn failure(&self) -> Option<&SimError> {
        self.failure.as_ref()
    }
    /// The whole plant state (the vehicle's, or the linear plane state), SI units.
    pub fn state(&self) -> &[f64] {
        self.plant.state()
    }
    /// Names of the state components.
    pub fn state_names(&self) -> &'static [&'static str] {
        self.plant.state_names()
    }
    /// Names of the plant's command channels (as [`Run::set_command`] takes them).
    pub fn command_names(&self) -> &'static [&'static str] {
        self.plant.command_names()
    }
    /// The plane state `[v r psi]` or `[q theta z]`, when the plant has that plane.
    pub fn plane_state(&self, plane: Plane) -> Option<Vector3<f64>> {
        let linear_other =
            self.plant.vehicle().is_none() && !self.loops.iter().any(|l| l.plane == plane);
        (!linear_other).then(|| self.plant.plane_state(plane))
    }
    /// A controlled plane's signals now (state, reference, commands, sigma, e, e_hat).
    pub fn plane(&self, plane: Plane) -> Option<PlaneSample> {
        let l = self.loops.iter().find(|l| l.plane == plane)?;
        Some(l.sample(self.plant.plane_state(plane)))
    }
    /// The vehicle's pose, velocities and actuators (nonlinear plant).
    pub fn vehicle(&self) -> Option<crate::VehicleSample> {
        self.plant.vehicle()
    }

    /// Command the input of a controlled `plane` to `value` (its unit: rad for a fin) for
    /// the next step instead of its controller. The input limits still apply; at a control
    /// instant the controller is told the applied value (so its integrators and estimates
    /// follow it). `Err` when the run has no controller on that plane.
    pub fn set_plane_command(&mut self, plane: Plane, value: f64) -> Result<(), SimError> {
        match self.loops.iter_mut().find(|l| l.plane == plane) {
            Some(l) => {
                l.command_override = Some(value);
                Ok(())
            }
            None => Err(SimError::NoChannel {
                name: plane.name().to_owned(),
                available: self.channel_names(),
            }),
        }
    }

    /// The magnitude limit of a controlled plane's input (its unit), as the plan resolved
    /// it (`input_max`, or the vehicle's default); `None` for a plane without a controller.
    pub fn input_limit(&self, plane: Plane) -> Option<f64> {
        self.loops
            .iter()
            .find(|l| l.plane == plane)
            .map(PlaneLoop::input_limit)
    }

    /// What can be driven, for an error: the controlled planes, then the command channels.
    fn channel_names(&self) -> String {
        let planes = self.loops.iter().map(|l| l.plane.name());
        let commands = self.command_names().iter().copied();
        planes.chain(commands).collect::<Vec<_>>().join(", ")
    }

    /// Hold `value` on the plant's command channel `name` (one of
    /// [`Run::command_names`], in its unit) over the next step, over whatever the planes
    /// and the scene set. `Err` for an unknown channel.
    pub fn set_command(&mut self, name: &str, value: f64) -> Result<(), SimError> {
        match self.command_names().iter().position(|n| *n == name) {
            Some(i) => {
                self.plant.override_command(i, value);
                Ok(())
            }
            None => Err(SimError::NoChannel {
                name: name.to_owned(),
                available: self.channel_names(),
            }),
        }
    }

    /// Stop the run here (Ctrl-C): it ends as interrupted at the current time, and the
    /// recorders are told so.
    pub fn interrupt(&mut self, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
        if self.done {
            return Ok(());
        }
        let failure = SimError::Interrupted { t_secs: self.t() };
        self.end(failure, recorders)
    }

    /// The run ends early with `failure`: the recorders get its event, once, at the time
    /// it happened (what every caller of a run records alike).
    fn end(
        &mut self,
        failure: SimError,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<(), SimError> {
        let message = failure.to_string();
        self.failure = Some(failure);
        self.done = true;
        let t = self.t();
        for r in recorders.iter_mut() {
            r.event(&self.name, t, &message)?;
        }
        Ok(())
    }

    /// One integration step (see the module docs); samples and events go to `recorders`.
    /// A run that diverges or hits something stops (see [`Run::failure`]); `Err` is for a
    /// recorder that failed.
    pub fn step(&mut self, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
        if self.done {
            return Ok(());
        }
        let t = self.t();
        for (i, s) in &self.schedules {
            self.plant.schedule_command(*i, s.at(t));
        }
        if self.k.is_multiple_of(self.clock.every_control) {
            self.control(t);
            self.keep_station(t);
        } else {
            self.loops.iter_mut().for_each(PlaneLoop::hold_override);
        }
        if self.k.is_multiple_of(self.clock.every_log) || self.k == self.clock.n_steps {
            self.log(t, recorders)?;
        }
        if let Some(failure) = self.failure.take() {
            return self.end(failure, recorders);
        }
        if self.k == self.clock.n_steps {
            self.done = true;
            return Ok(());
        }
        self.advance(t, recorders)
    }

    /// The plane inputs held over the step: each loop's; none for a plane without one
    /// (its command channel keeps the schedule's or the operating point's value).
    fn inputs(&self) -> PerPlane<Option<f64>> {
        let mut inputs = PerPlane::default();
        for l in &self.loops {
            inputs[l.plane] = Some(l.u);
        }
        inputs
    }

    /// A control instant of station keeping: the wrench, through the allocation, held on
    /// the thrusters' command channels.
    fn keep_station(&mut self, t: f64) {
        let Some(st) = self.station.as_mut() else {
            return;
        };
        if let Some(v) = self.plant.vehicle() {
            let tau = st.wrench(t, &v);
            if let Some(unmet) = self.plant.hold_wrench(tau) {
                st.allocated(tau, unmet);
            }
        }
    }

    /// A control instant: every plane's command first, then what each plane observes.
    fn control(&mut self, t: f64) {
        for l in self.loops.iter_mut() {
            l.command(t, self.plant.plane_state(l.plane));
        }
        let inputs = self.inputs();
        self.plant.hold(inputs, t);
        // The pose, only for guidance that follows it (building it is not free).
        let vehicle = self
            .loops
            .iter()
            .any(PlaneLoop::follows_vehicle)
            .then(|| self.plant.vehicle())
            .flatten();
        for l in self.loops.iter_mut() {
            let x = self.plant.plane_state(l.plane);
            let rate = match self.plant.plane_rate(l.plane, inputs, t) {
                Ok(rate) => Some(rate),
                Err(e) => {
                    self.failure = Some(SimError::Model {
                        run: self.name.clone(),
                        t_secs: t,
                        source: e,
                    });
                    None
                }
            };
            let around = Surroundings {
                vehicle,
                world: self.world.as_ref(),
                cross_track: &mut self.cross_track,
            };
            l.observe(t, x, rate, around);
        }
    }

    fn log(&self, t: f64, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
        if recorders.is_empty() {
            return Ok(()); // a sweep's run: nothing to build the sample for
        }
        let sample = self.sample_at(t);
        self.record(&sample, recorders)
    }

    /// What a recorder would be given now: the vehicle, the sensors, and every controlled
    /// plane's signals (as of the latest control instant).
    pub fn sample(&self) -> Sample {
        self.sample_at(self.t())
    }

    fn sample_at(&self, t: f64) -> Sample {
        let mut sample = self.bare_sample(t);
        for l in &self.loops {
            let s = Some(l.sample(self.plant.plane_state(l.plane)));
            *sample.plane_mut(l.plane) = s;
        }
        sample
    }

    /// The sample without plane signals: the vehicle and the sensors' latest ranges.
    fn bare_sample(&self, t: f64) -> Sample {
        Sample {
            t,
            step: self.k,
            steering: None,
            diving: None,
            vehicle: self.plant.vehicle(),
            ranges: self
                .world
                .as_ref()
                .map_or_else(Vec::new, |w| w.ranges().to_vec()),
            contact: self
                .world
                .as_ref()
                .and_then(World::response)
                .map(|r| r.latest().clone()),
            waves: self.plant.waves(),
            allocation: self.station.as_ref().map(|s| s.latest),
        }
    }

    fn record(&self, sample: &Sample, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
        for r in recorders.iter_mut() {
            r.record(&self.name, sample)?;
        }
        Ok(())
    }

    /// Stop with `failure`, recording the state where it happened (without the plane
    /// signals, which belong to control instants).
    fn stop_at(
        &mut self,
        failure: SimError,
        ranges: bool,
        recorders: &mut [&mut dyn Recorder],
    ) -> Result<(), SimError> {
        let mut sample = self.bare_sample(self.t());
        if !ranges {
            sample.ranges.clear();
        }
        self.record(&sample, recorders)?;
        self.end(failure, recorders)
    }

    /// The plant over `[t, t + h)`, the state check, and the world at the new pose.
    fn advance(&mut self, t: f64, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
        let (h, inputs) = (self.clock.h, self.inputs());
        let stepped = match self.world.as_mut().and_then(World::response_mut) {
            Some(response) => {
                let x = self.plant.state();
                // Near an object (within what the step can travel), the step is
                // subdivided and the contact wrench joins the equations of motion.
                let speed = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                let n = if response.near(x, 2.0 * speed * h + 0.01) {
                    response.substeps
                } else {
                    1
                };
                self.plant.step_pushed(t, h, inputs, n, response)
            }
            None => self.plant.step(t, h, inputs),
        };
        if let Err(e) = stepped {
            let failure = SimError::Model {
                run: self.name.clone(),
                t_secs: t,
                source: e,
            };
            return self.end(failure, recorders);
        }
        self.k += 1;
        let t = self.t();
        if let Err((reason, state)) = self.plant.check() {
            let run = self.name.clone();
            let failure = SimError::Diverged {
                run,
                t_secs: t,
                reason,
                state,
            };
            return self.stop_at(failure, false, recorders);
        }
        // The pose is built only for a world to follow (it is not free).
        if let Some(w) = self.world.as_mut()
            && let Some(v) = self.plant.vehicle()
        {
            let hit = world_sync::follow(w, &v, t, &self.name, recorders, &mut self.collisions)?;
            if let Some(failure) = hit {
                return self.stop_at(failure, true, recorders);
            }
        }
        Ok(())
    }

    /// The run's metrics up to now.
    pub fn metrics(&self) -> RunMetrics {
        let t_end = self.t();
        let mut metrics = RunMetrics {
            controller: self.name.clone(),
            steering: None,
            diving: None,
            simulated_secs: t_end,
            collisions: self.collisions.clone(),
            cross_track: self.cross_track.finish(),
            station: self.station.as_ref().and_then(|s| s.acc.finish()),
        };
        for l in &self.loops {
            *metrics.plane_mut(l.plane) = Some(l.acc.finish(t_end));
        }
        metrics
    }

    /// The run's metrics and how it ended.
    pub fn finish(self) -> SetOutcome {
        SetOutcome {
            metrics: self.metrics(),
            failure: self.failure,
            steps: self.k,
        }
    }
}

/// What recorders are told before a plan's first sample ([`Recorder::begin`]).
/// `drawn`: a recorder will draw the run (the hull mesh and the world's geometry are built).
pub fn run_info(plan: &Plan, drawn: bool) -> Result<crate::RunInfo, SimError> {
    logging::run_info(plan, drawn)
}

/// Tell `recorders` what the plan's runs will record ([`Recorder::begin`]; drawn when one
/// of them [`Recorder::draws`]), before the first [`Run`] steps: what [`run`] does first,
/// and a caller stepping runs itself too.
pub fn begin(plan: &Plan, recorders: &mut [&mut dyn Recorder]) -> Result<(), SimError> {
    let drawn = recorders.iter().any(|r| r.draws());
    let info = logging::run_info(plan, drawn)?;
    for r in recorders.iter_mut() {
        r.begin(&info)?;
    }
    Ok(())
}

/// Run every controller set of the plan, streaming samples to the recorders.
///
/// A run that diverges stops there (its samples up to that time are kept, and an event
/// says why); the other runs go on. `stop` is polled every 1000 steps (Ctrl-C).
pub fn run(
    plan: &Plan,
    recorders: &mut [&mut dyn Recorder],
    stop: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome, SimError> {
    run_paced(plan, recorders, stop, progress, &mut |_, _| {})
}

/// As [`run`], and `each_step(set, t)` is called after every step of controller set `set`
/// with its simulated time `t` (s): a live run paces itself to the wall clock with it.
pub fn run_paced(
    plan: &Plan,
    recorders: &mut [&mut dyn Recorder],
    stop: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
    each_step: &mut dyn FnMut(usize, f64),
) -> Result<RunOutcome, SimError> {
    begin(plan, recorders)?;
    let clock = plan.clock;
    let total = clock.n_steps * plan.sets.len() as u64;
    let mut outcome = RunOutcome {
        metrics: Vec::new(),
        failures: Vec::new(),
        steps: 0,
    };
    for ci in 0..plan.sets.len() {
        let offset = ci as u64 * clock.n_steps;
        let mut run = Run::new(plan, ci)?;
        while !run.is_done() {
            if run.step_index().is_multiple_of(1000) {
                progress(offset + run.step_index(), total);
                if stop.load(Ordering::Relaxed) {
                    run.interrupt(recorders)?;
                    break;
                }
            }
            run.step(recorders)?;
            each_step(ci, run.t());
        }
        progress(offset + run.step_index(), total);
        let SetOutcome {
            metrics,
            failure,
            steps,
        } = run.finish();
        outcome.steps += steps;
        outcome.metrics.push(metrics);
        if let Some(f) = failure {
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
