//! `fathom.Sim` (one controller set of a scene, stepped from Python) and `run_scene` (a
//! whole scene, as `fathom run`).

use std::sync::atomic::{AtomicBool, Ordering};

use fathom::model::Plane;
use fathom::output::OutputSet;
use fathom::sim::{Plan, Recorder, Run, SignalRecorder};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::vector;
use crate::errors::{run_error, value_error};
use crate::scene::{Loaded, error_chain, load, sim_error};

/// What a caller can drive: a controlled plane's input (through its loop: the limits
/// apply and the controller is told), or one of the plant's command channels.
#[derive(Debug, Clone, PartialEq)]
enum Channel {
    Plane(Plane),
    Command(String),
}

impl Channel {
    fn name(&self) -> &str {
        match self {
            Channel::Plane(p) => p.name(),
            Channel::Command(c) => c,
        }
    }
}

/// The signals derived from a sample beyond its [`Columns`]: each plane's tracking error,
/// output minus prefiltered reference (heading wrapped to [-pi, pi)).
const DERIVED: [(&str, Plane); 2] = [
    ("steering_error", Plane::Steering),
    ("diving_error", Plane::Diving),
];

/// `drive=`: channel names, or `{name: limit}`.
fn drive_of(drive: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, Option<f64>)>> {
    let Some(obj) = drive.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        return d
            .iter()
            .map(|(k, v)| {
                let name: String = k.extract()?;
                let limit: f64 = v
                    .extract()
                    .map_err(|_| value_error(format!("the limit of `{name}` must be a number")))?;
                Ok((name, Some(limit)))
            })
            .collect();
    }
    let names: Vec<String> = obj
        .extract()
        .map_err(|_| value_error("drive is a list of channel names or a dict {name: limit}"))?;
    Ok(names.into_iter().map(|n| (n, None)).collect())
}

/// `initial` with the keys of `d` set (a scene's `[vehicle] initial` names and units).
fn with_initial(
    mut initial: fathom::scene::InitialState,
    d: &Bound<'_, PyDict>,
) -> PyResult<fathom::scene::InitialState> {
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let x: f64 = v
            .extract()
            .map_err(|_| value_error(format!("initial `{key}` must be a number")))?;
        initial.set(&key, x).map_err(value_error)?;
    }
    Ok(initial)
}

fn wrap_pi(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// One controller set of a scene, stepped from Python.
///
/// `Sim(scene, controller=0, duration=None, seed=None, drive=None)`: `scene` is a path or
/// TOML text; `controller` the set's index or name; `drive` the channels a sequence given
/// to `step` sets, in order (`channels` lists them: `steering`/`diving` for a controlled
/// plane's input, and the plant's command names). Left alone, a `Sim` is the same run as
/// `fathom run`, sample for sample.
#[pyclass(module = "fathom._fathom", unsendable)]
pub struct Sim {
    loaded: Loaded,
    plan: Plan,
    set: usize,
    run: Run,
    signals: SignalRecorder,
    drive: Vec<Channel>,
    /// Each driven channel's magnitude limit (what `act` scales [-1, 1] by); none for a
    /// command channel without a limit given.
    drive_limits: Vec<Option<f64>>,
    row: Vec<f64>,
}

fn controller_index(sc: &Plan, controller: &Bound<'_, PyAny>) -> PyResult<usize> {
    let sets = &sc.scene.controllers;
    let names = || {
        sets.iter()
            .map(|c| format!("`{}`", c.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Ok(i) = controller.extract::<usize>() {
        return (i < sets.len()).then_some(i).ok_or_else(|| {
            value_error(format!(
                "controller {i}: the scene has {} controller sets ({})",
                sets.len(),
                names()
            ))
        });
    }
    let name: String = controller
        .extract()
        .map_err(|_| value_error("controller is an index or a controller set's name"))?;
    sets.iter().position(|c| c.name == name).ok_or_else(|| {
        value_error(format!(
            "no controller set `{name}`; the scene has {}",
            names()
        ))
    })
}

impl Sim {
    fn channels_of(&self) -> Vec<Channel> {
        let mut all: Vec<Channel> = Plane::ALL
            .into_iter()
            .filter(|p| self.run.plane(*p).is_some())
            .map(Channel::Plane)
            .collect();
        all.extend(
            self.run
                .command_names()
                .iter()
                .map(|c| Channel::Command((*c).to_owned())),
        );
        all
    }

    fn channel(&self, name: &str) -> PyResult<Channel> {
        let all = self.channels_of();
        all.iter()
            .find(|c| c.name() == name)
            .cloned()
            .ok_or_else(|| {
                let names: Vec<&str> = all.iter().map(Channel::name).collect();
                value_error(format!(
                    "no channel `{name}` to drive; this run has: {}",
                    names.join(", ")
                ))
            })
    }

    /// A new run of the plan (after a reset), its signals started afresh.
    fn start(&mut self, py: Python<'_>) -> PyResult<()> {
        let src = &self.loaded.source;
        self.run = Run::new(&self.plan, self.set).map_err(|e| sim_error(py, src, e))?;
        self.signals = SignalRecorder::default();
        fathom::sim::begin(&self.plan, &mut [&mut self.signals]).map_err(|e| sim_error(py, src, e))
    }

    /// The commands of one `step` call, resolved to channels.
    fn commands(&self, commands: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(Channel, f64)>> {
        let Some(obj) = commands.filter(|o| !o.is_none()) else {
            return Ok(Vec::new());
        };
        if let Ok(d) = obj.cast::<PyDict>() {
            let mut out = Vec::with_capacity(d.len());
            for (k, v) in d.iter() {
                let name: String = k.extract()?;
                let value: f64 = v.extract().map_err(|_| {
                    value_error(format!("the command for `{name}` must be a number"))
                })?;
                out.push((self.channel(&name)?, value));
            }
            return Ok(out);
        }
        let values: Vec<f64> = obj.extract().map_err(|_| {
            value_error("commands are a dict {channel: value} or a sequence in `drive` order")
        })?;
        if values.len() != self.drive.len() {
            return Err(value_error(format!(
                "commands must have shape ({},) (drive = {:?}), got {} values",
                self.drive.len(),
                self.drive.iter().map(Channel::name).collect::<Vec<_>>(),
                values.len()
            )));
        }
        Ok(self.drive.iter().cloned().zip(values).collect())
    }

    /// `steps` steps with `commands` held (fewer when the run ends).
    fn advance(&mut self, commands: &[(Channel, f64)], steps: u64) -> PyResult<()> {
        for _ in 0..steps {
            if self.run.is_done() {
                break;
            }
            self.step_once(commands)?;
        }
        // At the duration, the runner's closing call (the last sample, no integration)
        // belongs to this call, so `done` is true as soon as the last step is taken.
        if !self.run.is_done() && self.run.step_index() == self.run.total_steps() {
            self.step_once(commands)?;
        }
        Ok(())
    }

    fn step_once(&mut self, commands: &[(Channel, f64)]) -> PyResult<()> {
        for (c, v) in commands {
            match c {
                Channel::Plane(p) => self.run.set_plane_command(*p, *v),
                Channel::Command(name) => self.run.set_command(name, *v),
            }
            .map_err(|e| value_error(e.to_string()))?;
        }
        self.run
            .step(&mut [&mut self.signals])
            .map_err(|e| run_error(error_chain(&e)))
    }

    /// The current sample's values: the [`Columns`] then the [`DERIVED`] errors.
    fn current_values(&mut self) -> Vec<f64> {
        let sample = self.run.sample();
        self.signals.columns.values(&sample, &mut self.row);
        let mut values = self.row.clone();
        for (_, plane) in DERIVED {
            values.push(match sample.plane(plane) {
                Some(p) if plane == Plane::Steering => wrap_pi(p.x[2] - p.x_d[2]),
                Some(p) => p.x[2] - p.x_d[2],
                None => f64::NAN,
            });
        }
        values
    }
}

#[pymethods]
impl Sim {
    #[new]
    #[pyo3(signature = (scene, controller = None, duration = None, seed = None, drive = None))]
    fn new(
        py: Python<'_>,
        scene: &Bound<'_, PyAny>,
        controller: Option<&Bound<'_, PyAny>>,
        duration: Option<f64>,
        seed: Option<u64>,
        drive: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let loaded = load(py, scene, duration, seed)?;
        let plan = loaded.build(py)?;
        let set = match controller {
            Some(c) if !c.is_none() => controller_index(&plan, c)?,
            _ => 0,
        };
        let run = Run::new(&plan, set).map_err(|e| sim_error(py, &loaded.source, e))?;
        let mut sim = Self {
            loaded,
            plan,
            set,
            run,
            signals: SignalRecorder::default(),
            drive: Vec::new(),
            drive_limits: Vec::new(),
            row: Vec::new(),
        };
        sim.start(py)?;
        for (name, limit) in drive_of(drive)? {
            let c = sim.channel(&name)?;
            let limit = match limit {
                Some(l) if l.is_finite() && l > 0.0 => Some(l),
                Some(l) => {
                    return Err(value_error(format!(
                        "the limit of `{name}` must be a number > 0, got {l}"
                    )));
                }
                None => sim.limit(&name)?,
            };
            sim.drive.push(c);
            sim.drive_limits.push(limit);
        }
        Ok(sim)
    }

    /// Start over at t = 0. `seed` reseeds the scene's random draws (its uncertainty and a
    /// Gauss-Markov current; a scene without any is unchanged); `initial` overrides
    /// initial-state keys of the scene's `[vehicle] initial` (`z`, `psi_deg`, `u`, ...),
    /// for this and later resets.
    #[pyo3(signature = (seed = None, initial = None))]
    fn reset(
        &mut self,
        py: Python<'_>,
        seed: Option<u64>,
        initial: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let src = &self.loaded.source;
        if let Some(d) = initial {
            let init = with_initial(self.plan.initial(), d)?;
            self.plan = self
                .plan
                .clone()
                .with_initial(init)
                .map_err(|e| sim_error(py, src, e))?;
        }
        if let Some(s) = seed
            && self.loaded.scene.reseed(s)
        {
            let initial = self.plan.initial();
            let plan = self.loaded.build(py)?;
            self.plan = plan
                .with_initial(initial)
                .map_err(|e| sim_error(py, src, e))?;
        }
        self.start(py)
    }

    /// The scene's initial-state keys that are set, `{key: value}` (`z`, `psi_deg`, ...).
    #[getter]
    fn initial<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let set = PyDict::new(py);
        for (k, v) in self.plan.initial().given() {
            set.set_item(k, v)?;
        }
        Ok(set)
    }

    /// Advance `steps` integration steps (fewer when the run ends), holding `commands` over
    /// them: a dict `{channel: value}`, or a sequence in `drive` order; channels not given
    /// follow the scene's controllers and schedules. Values are in the channel's unit
    /// (rad for fins, rad/s for the Otter's `dn`, the command's own unit otherwise).
    #[pyo3(signature = (commands = None, steps = 1))]
    fn step(&mut self, commands: Option<&Bound<'_, PyAny>>, steps: u64) -> PyResult<()> {
        let commands = self.commands(commands)?;
        self.advance(&commands, steps)
    }

    /// The agent's step: `action` in [-1, 1] per `drive` channel (clipped), scaled by
    /// the channel's limit, held over `steps` steps as `step` holds commands; returns the
    /// signals at `indices` (into `signal_names`) afterwards. One call for what a
    /// reinforcement-learning step needs (`fathom.gym.Env` is built on it).
    fn act(
        &mut self,
        py: Python<'_>,
        action: Vec<f64>,
        steps: u64,
        indices: Vec<usize>,
    ) -> PyResult<Py<PyAny>> {
        if action.len() != self.drive.len() {
            return Err(value_error(format!(
                "action must have shape ({},), got {} values",
                self.drive.len(),
                action.len()
            )));
        }
        let mut commands = Vec::with_capacity(action.len());
        for ((c, limit), a) in self.drive.iter().zip(&self.drive_limits).zip(action) {
            let limit = limit.ok_or_else(|| {
                value_error(format!(
                    "`{}` has no limit to scale an action by: give drive as {{\"{}\": limit}}",
                    c.name(),
                    c.name()
                ))
            })?;
            let a = if a.is_nan() { 0.0 } else { a.clamp(-1.0, 1.0) };
            commands.push((c.clone(), a * limit));
        }
        self.advance(&commands, steps)?;
        self.values(py, indices)
    }

    /// The limits `act` scales by, per `drive` channel (None: not given).
    #[getter]
    fn drive_limits(&self) -> Vec<Option<f64>> {
        self.drive_limits.clone()
    }

    /// Simulated time (s).
    #[getter]
    fn t(&self) -> f64 {
        self.run.t()
    }

    /// Integration steps taken, and of the whole run.
    #[getter]
    fn step_index(&self) -> u64 {
        self.run.step_index()
    }

    /// Integration steps of the whole run.
    #[getter]
    fn total_steps(&self) -> u64 {
        self.run.total_steps()
    }

    /// Integration step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.plan.clock.h
    }

    /// Control period (s).
    #[getter]
    fn control_period(&self) -> f64 {
        self.plan.clock.control_period
    }

    /// `True` once the run reached its duration or stopped early.
    #[getter]
    fn done(&self) -> bool {
        self.run.is_done()
    }

    /// Why the run stopped early (divergence, collision, a model limit), or None.
    #[getter]
    fn failure(&self) -> Option<String> {
        self.run.failure().map(|f| error_chain(f))
    }

    /// The controller set's name.
    #[getter]
    fn controller(&self) -> String {
        self.run.name().to_owned()
    }

    /// The plant state (SI, rad), named by `state_names`.
    #[getter]
    fn state(&self, py: Python<'_>) -> Py<PyAny> {
        vector(py, self.run.state())
    }

    /// Names of the state components.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.run.state_names().to_vec()
    }

    /// Names of the plant's command channels.
    #[getter]
    fn command_names(&self) -> Vec<&'static str> {
        self.run.command_names().to_vec()
    }

    /// Every channel `step` can drive.
    #[getter]
    fn channels(&self) -> Vec<String> {
        self.channels_of()
            .iter()
            .map(|c| c.name().to_owned())
            .collect()
    }

    /// The channels a sequence given to `step` sets, in order.
    #[getter]
    fn drive(&self) -> Vec<String> {
        self.drive.iter().map(|c| c.name().to_owned()).collect()
    }

    /// The magnitude limit of a channel: a plane input's limit (`input_max`, or the
    /// vehicle's own), None for a command channel without one.
    fn limit(&self, name: &str) -> PyResult<Option<f64>> {
        Ok(match self.channel(name)? {
            Channel::Plane(p) => self.run.input_limit(p),
            Channel::Command(_) => None,
        })
    }

    /// The names `observation()` has and `values` indexes: the CSV's columns (`t`,
    /// `steering_psi`, ..., `vehicle_u`, ...), then `steering_error` and `diving_error`.
    #[getter]
    fn signal_names(&self) -> Vec<String> {
        let mut names = self.signals.columns.names().to_vec();
        names.extend(DERIVED.iter().map(|(n, _)| (*n).to_owned()));
        names
    }

    /// The signals now, as a dict `{name: value}` (see `signal_names`; NaN where a value
    /// does not exist).
    fn observation<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let values = self.current_values();
        let d = PyDict::new(py);
        for (name, v) in self.signal_names().iter().zip(values) {
            d.set_item(name, v)?;
        }
        Ok(d)
    }

    /// The signals now at `indices` (into `signal_names`), as an array: the fast path of an
    /// observation vector.
    fn values(&mut self, py: Python<'_>, indices: Vec<usize>) -> PyResult<Py<PyAny>> {
        let values = self.current_values();
        let picked = indices
            .iter()
            .map(|&i| {
                values.get(i).copied().ok_or_else(|| {
                    value_error(format!("signal index {i} out of 0..{}", values.len()))
                })
            })
            .collect::<PyResult<Vec<f64>>>()?;
        Ok(vector(py, &picked))
    }

    /// Every logged sample so far, as `{column: array}` (the CSV's columns, equal to the
    /// CSV's values).
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        columns_dict(py, &self.signals)
    }

    /// Events so far: `[(run, t, message)]` (contacts, and why the run stopped early).
    #[getter]
    fn events(&self) -> Vec<(String, f64, String)> {
        self.signals.events.clone()
    }

    /// The run's metrics so far, as `fathom run --metrics` writes them for this set.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text =
            serde_json::to_string(&self.run.metrics()).map_err(|e| run_error(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    fn __repr__(&self) -> String {
        format!(
            "fathom.Sim({:?}, controller={:?}, t={})",
            self.plan.scene.name,
            self.run.name(),
            self.run.t()
        )
    }
}

fn columns_dict<'py>(py: Python<'py>, s: &SignalRecorder) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, col) in s.columns.names().iter().zip(&s.data) {
        d.set_item(name, vector(py, col))?;
    }
    Ok(d)
}

/// Run a whole scene as `fathom run` does: every controller set, one after the other.
///
/// Returns a dict: `signals` (`{column: array}`), `controller` (the set of each row),
/// `metrics` (JSON text, the document `--metrics` writes), `events`, `failures`, and `recording` (where the
/// `.rrd` went: `recording`, or `NAME.partial.rrd` for a run that stopped early).
/// Ctrl-C stops the run, keeps the partial recording and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (scene, duration = None, recording = None, seed = None))]
pub fn run_scene<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    duration: Option<f64>,
    recording: Option<std::path::PathBuf>,
    seed: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = load(py, scene, duration, seed)?;
    let plan = loaded.build(py)?;
    let mut outputs = OutputSet::new();
    let mut rerun = match &recording {
        Some(path) => {
            let tmp = outputs.add(path).map_err(|e| run_error(format!("{e:#}")))?;
            Some(fathom::rerun::RerunRecorder::to_file(&tmp).map_err(run_error)?)
        }
        None => None,
    };
    let mut signals = SignalRecorder::default();
    let stop = AtomicBool::new(false);
    let mut interrupt = None;
    let outcome = {
        let mut recorders: Vec<&mut dyn Recorder> = vec![&mut signals];
        if let Some(r) = rerun.as_mut() {
            recorders.push(r);
        }
        // Ctrl-C reaches Python between steps: checked where the runner polls its flag.
        let mut progress = |_, _| {
            if interrupt.is_none()
                && let Err(e) = py.check_signals()
            {
                interrupt = Some(e);
                stop.store(true, Ordering::Relaxed);
            }
        };
        fathom::sim::run(&plan, &mut recorders, &stop, &mut progress)
            .map_err(|e| sim_error(py, &loaded.source, e))?
    };
    drop(rerun);
    let where_to = outputs
        .commit(outcome.failures.is_empty())
        .map_err(|e| run_error(format!("{e:#}")))?;
    if let Some(e) = interrupt {
        return Err(e);
    }
    let d = columns_dict(py, &signals)?.into_any();
    let out = PyDict::new(py);
    out.set_item("signals", d)?;
    out.set_item("controller", PyList::new(py, &signals.runs)?)?;
    let metrics =
        serde_json::to_string(&outcome.document(&plan)).map_err(|e| run_error(e.to_string()))?;
    out.set_item("metrics", metrics)?;
    out.set_item("events", signals.events.clone())?;
    let failures: Vec<String> = outcome.failures.iter().map(|f| error_chain(f)).collect();
    out.set_item("failures", failures)?;
    out.set_item(
        "recording",
        where_to.first().map(|p| p.display().to_string()),
    )?;
    Ok(out)
}
