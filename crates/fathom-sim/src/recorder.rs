//! What a run produces, sample by sample, and the recorders that store it.

use std::io::Write;

use fathom_model::Plane;

/// One plane's signals at a logging instant (SI, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSample {
    /// Plane state: `[v r psi]` or `[q theta z]`.
    pub x: [f64; 3],
    /// Prefiltered reference state `x_d`.
    pub x_d: [f64; 3],
    /// The raw reference of the output (before the prefilter).
    pub y_ref: f64,
    /// Controller command before limits (rad).
    pub u_cmd: f64,
    /// Fin command after limits (rad).
    pub u: f64,
    /// Sliding surface (NaN when the controller has none).
    pub sigma: f64,
    /// True lumped uncertainty e (rad), see `docs/PAPER.md`.
    pub e: f64,
    /// Its estimate e_hat (NaN when the controller has none).
    pub e_hat: f64,
}

/// The vehicle's pose and actuators (nonlinear plant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSample {
    /// `[x y z phi theta psi]` (m, rad).
    pub eta: [f64; 6],
    /// `[u v w p q r]` (m/s, rad/s).
    pub nu: [f64; 6],
    /// The vehicle's actuators as they act, named by [`RunInfo::actuators`] (the first
    /// `actuators.len()` entries; fins in rad, propellers in the unit their name says).
    pub actuators: [f64; fathom_model::vehicles::MAX_ACTUATORS],
    /// The ocean current's velocity in NED `[north east down]` (m/s) over this step.
    pub current: [f64; 3],
}

/// The sea at the vehicle: the elevation above it and the wave loads, over the step from a
/// sample.
pub use fathom_model::waves::SpheroidSea as WaveSample;

/// Station keeping's allocation at the last control instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AllocationSample {
    /// The body wrench commanded `[X Y Z K M N]` (N, N m).
    pub wrench: [f64; 6],
    /// The part of it the thrusters could not give (saturated, or a direction the
    /// allocation does not span).
    pub unmet: [f64; 6],
}

/// Everything logged at one instant of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Integration step index.
    pub step: u64,
    /// Steering plane, when controlled or simulated.
    pub steering: Option<PlaneSample>,
    /// Diving plane.
    pub diving: Option<PlaneSample>,
    /// The vehicle (nonlinear plant only).
    pub vehicle: Option<VehicleSample>,
    /// The latest range of every sensor ray, sensors in scene order (m; NaN: no return).
    pub ranges: Vec<f64>,
    /// The contact wrench and its points, when contacts push back (`respond`).
    pub contact: Option<crate::contact::ContactSample>,
    /// The sea at the vehicle, when the scene has waves.
    pub waves: Option<WaveSample>,
    /// Station keeping's wrench and what the allocation could not give of it.
    pub allocation: Option<AllocationSample>,
}

impl Sample {
    /// The signals of `plane`, when it is controlled or simulated.
    pub fn plane(&self, plane: Plane) -> Option<PlaneSample> {
        match plane {
            Plane::Steering => self.steering,
            Plane::Diving => self.diving,
        }
    }
    /// The slot of `plane`'s signals.
    pub fn plane_mut(&mut self, plane: Plane) -> &mut Option<PlaneSample> {
        match plane {
            Plane::Steering => &mut self.steering,
            Plane::Diving => &mut self.diving,
        }
    }
}

/// What a recorder is told before the first sample.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// Scene name.
    pub scene: String,
    /// Vehicle name (`nps-auv2`, `remus100`).
    pub vehicle: &'static str,
    /// Names of the vehicle's actuators, in the order of [`VehicleSample::actuators`].
    pub actuators: &'static [&'static str],
    /// The name of each plane's input, what [`PlaneSample::u`] is (`delta_r`, `delta_s`;
    /// the Otter's `dn`).
    pub inputs: fathom_model::PerPlane<&'static str>,
    /// The unit of the plane inputs (`rad`; the Otter's `rad/s`).
    pub input_unit: &'static str,
    /// The hull as a triangle mesh in body axes: the parry shape used for contacts (empty
    /// for a linear plant).
    pub hull: crate::world::Mesh,
    /// The world's static geometry and sensors, when the scene has a world.
    pub world: Option<crate::world::WorldGeometry>,
    /// The reference path in NED (m): the steering waypoints at the depth reference (or
    /// the initial depth); empty when the scene follows none.
    pub reference_path: Vec<[f64; 3]>,
    /// The controller sets, in order.
    pub runs: Vec<String>,
    /// Which planes are logged.
    pub steering: bool,
    /// Which planes are logged.
    pub diving: bool,
    /// `true` when the plant is a linear plane model (no 3D pose).
    pub linear: bool,
    /// `true` when contacts push back: samples carry the contact wrench.
    pub contact: bool,
    /// The length to draw a contact force at (m per N): the vehicle's weight is 1 m.
    pub contact_scale: f64,
    /// The sea, when the scene has waves: samples carry [`WaveSample`]s, and a recorder
    /// that draws can draw its surface.
    pub sea: Option<std::sync::Arc<fathom_model::waves::Sea>>,
    /// `true` when a controller set keeps station: its samples carry
    /// [`AllocationSample`]s.
    pub allocation: bool,
}

impl RunInfo {
    /// Whether `plane` is logged.
    pub fn logs(&self, plane: Plane) -> bool {
        match plane {
            Plane::Steering => self.steering,
            Plane::Diving => self.diving,
        }
    }
}

/// A recorder failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// Writing failed.
    #[error("cannot write the {what}")]
    Io {
        /// Which output.
        what: &'static str,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// A recording backend failed.
    #[error("the {what} failed")]
    Backend {
        /// Which backend.
        what: &'static str,
        /// Cause.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// A sink for samples. Called from the single simulation thread, in time order per run.
pub trait Recorder {
    /// Before the first sample.
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError>;
    /// Whether this recorder draws the run: only then does its [`RunInfo`] carry the hull
    /// mesh and the world's geometry (they take milliseconds to build). `true` unless the
    /// recorder says otherwise.
    fn draws(&self) -> bool {
        true
    }
    /// One sample of the run `run`.
    fn record(&mut self, run: &str, sample: &Sample) -> Result<(), RecordError>;
    /// A discrete event (a collision, the run stopping early).
    fn event(&mut self, run: &str, t: f64, message: &str) -> Result<(), RecordError> {
        let _ = (run, t, message);
        Ok(())
    }
    /// After the last sample (also after a failed run, with what was simulated).
    fn finish(&mut self) -> Result<(), RecordError>;
}

/// Keeps every sample in memory (tests, metrics, plots).
#[derive(Debug, Default, Clone)]
pub struct MemoryRecorder {
    /// The run info.
    pub info: Option<RunInfo>,
    /// `(run, sample)` in order.
    pub samples: Vec<(String, Sample)>,
    /// `(run, t, message)`.
    pub events: Vec<(String, f64, String)>,
}

impl Recorder for MemoryRecorder {
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.info = Some(info.clone());
        Ok(())
    }
    fn record(&mut self, run: &str, sample: &Sample) -> Result<(), RecordError> {
        self.samples.push((run.to_owned(), sample.clone()));
        Ok(())
    }
    fn event(&mut self, run: &str, t: f64, message: &str) -> Result<(), RecordError> {
        self.events.push((run.to_owned(), t, message.to_owned()));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        Ok(())
    }
}

const PLANE_COLUMNS: [&str; 12] = [
    "x1", "x2", "x3", "x1_d", "x2_d", "x3_d", "y_ref", "u_cmd", "u", "sigma", "e", "e_hat",
];

/// The signal columns of a run's samples: their names and each sample's values in that
/// order (NaN where a value does not exist, such as sigma under PID). One layout for every
/// recorder of columns (the CSV, the Python package's arrays): per plane
/// `<plane>_<state>` ..., the vehicle's pose, actuators and current, and the range of
/// each sensor ray (`range_<sensor>` or `range_<sensor>_<beam>`); with contacts that push
/// back, the contact wrench `contact_X` ... `contact_N` (body axes); with waves, the
/// elevation above the vehicle and the wave loads `wave_elevation`, `wave_X` ... `wave_N`;
/// with station keeping, the commanded wrench `station_X` ... `station_N` and the part the
/// allocation could not give `unmet_X` ... `unmet_N` (NaN in a run that does not keep
/// station); then the ranges.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    names: Vec<String>,
    steering: bool,
    diving: bool,
    vehicle: bool,
    actuators: usize,
    contact: bool,
    waves: bool,
    allocation: bool,
    rays: usize,
}

/// The allocation's columns: the commanded wrench and its unmet part (N, N m).
const ALLOCATION_COLUMNS: [&str; 12] = [
    "station_X",
    "station_Y",
    "station_Z",
    "station_K",
    "station_M",
    "station_N",
    "unmet_X",
    "unmet_Y",
    "unmet_Z",
    "unmet_K",
    "unmet_M",
    "unmet_N",
];

/// The sea's columns: the elevation (m, up) and the loads (body axes, N and N m).
const WAVE_COLUMNS: [&str; 7] = [
    "wave_elevation",
    "wave_X",
    "wave_Y",
    "wave_Z",
    "wave_K",
    "wave_M",
    "wave_N",
];

/// The contact wrench's columns: body axes, N and N m (a world that responds).
const CONTACT_COLUMNS: [&str; 6] = [
    "contact_X",
    "contact_Y",
    "contact_Z",
    "contact_K",
    "contact_M",
    "contact_N",
];

impl Columns {
    /// The layout of a run described by `info`.
    pub fn new(info: &RunInfo) -> Self {
        let mut names = vec!["t".to_owned()];
        for plane in Plane::ALL {
            if info.logs(plane) {
                let state = plane.state_names();
                for c in PLANE_COLUMNS {
                    let c = match c.as_bytes() {
                        [b'x', i @ b'1'..=b'3'] => state[usize::from(i - b'1')].to_owned(),
                        [b'x', i @ b'1'..=b'3', b'_', b'd'] => {
                            format!("{}_d", state[usize::from(i - b'1')])
                        }
                        _ => c.to_owned(),
                    };
                    names.push(format!("{plane}_{c}"));
                }
            }
        }
        let vehicle = !info.linear;
        if vehicle {
            let pose = [
                "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
            ];
            let current = ["current_n", "current_e", "current_d"];
            for c in pose.iter().chain(info.actuators).chain(&current) {
                names.push(format!("vehicle_{c}"));
            }
        }
        if info.contact {
            names.extend(CONTACT_COLUMNS.iter().map(|c| (*c).to_owned()));
        }
        let waves = info.sea.is_some();
        if waves {
            names.extend(WAVE_COLUMNS.iter().map(|c| (*c).to_owned()));
        }
        if info.allocation {
            names.extend(ALLOCATION_COLUMNS.iter().map(|c| (*c).to_owned()));
        }
        let mut rays = 0;
        for sensor in info.world.iter().flat_map(|w| &w.sensors) {
            for k in 0..sensor.directions.len() {
                names.push(if sensor.directions.len() == 1 {
                    format!("range_{}", sensor.name)
                } else {
                    format!("range_{}_{k}", sensor.name)
                });
                rays += 1;
            }
        }
        Self {
            names,
            steering: info.steering,
            diving: info.diving,
            vehicle,
            actuators: info.actuators.len(),
            contact: info.contact,
            waves,
            allocation: info.allocation,
            rays,
        }
    }

    /// The column names, `t` first.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The values of sample `s`, one per [`Columns::names`], into `out` (cleared first).
    pub fn values(&self, s: &Sample, out: &mut Vec<f64>) {
        out.clear();
        out.push(s.t);
        for (on, p) in [(self.steering, &s.steering), (self.diving, &s.diving)] {
            if on {
                match p {
                    Some(p) => {
                        out.extend(p.x.iter().chain(&p.x_d));
                        out.extend([p.y_ref, p.u_cmd, p.u, p.sigma, p.e, p.e_hat]);
                    }
                    None => out.extend([f64::NAN; PLANE_COLUMNS.len()]),
                }
            }
        }
        if self.vehicle {
            match &s.vehicle {
                Some(v) => {
                    out.extend(v.eta.iter().chain(&v.nu));
                    out.extend(&v.actuators[..self.actuators]);
                    out.extend(v.current);
                }
                None => out.extend(std::iter::repeat_n(f64::NAN, 15 + self.actuators)),
            }
        }
        if self.contact {
            out.extend(s.contact.as_ref().map_or([0.0; 6], |c| c.wrench));
        }
        if self.waves {
            match &s.waves {
                Some(w) => {
                    out.push(w.elevation);
                    out.extend(w.wrench);
                }
                None => out.extend([f64::NAN; WAVE_COLUMNS.len()]),
            }
        }
        if self.allocation {
            match &s.allocation {
                Some(a) => out.extend(a.wrench.iter().chain(&a.unmet)),
                None => out.extend([f64::NAN; ALLOCATION_COLUMNS.len()]),
            }
        }
        out.extend((0..self.rays).map(|k| s.ranges.get(k).copied().unwrap_or(f64::NAN)));
    }
}

/// Keeps every sample as columns of numbers ([`Columns`]): what a caller that analyses a
/// run in memory (the Python package) reads, equal value for value to the CSV.
#[derive(Debug, Clone, Default)]
pub struct SignalRecorder {
    /// The layout, once the run began.
    pub columns: Columns,
    /// Per column (in [`Columns::names`] order), its values.
    pub data: Vec<Vec<f64>>,
    /// The controller set of each row.
    pub runs: Vec<String>,
    /// `(run, t, message)`.
    pub events: Vec<(String, f64, String)>,
    row: Vec<f64>,
}

impl Recorder for SignalRecorder {
    fn draws(&self) -> bool {
        false
    }
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.columns = Columns::new(info);
        self.data = vec![Vec::new(); self.columns.names().len()];
        self.runs.clear();
        self.events.clear();
        Ok(())
    }
    fn record(&mut self, run: &str, sample: &Sample) -> Result<(), RecordError> {
        self.columns.values(sample, &mut self.row);
        for (col, v) in self.data.iter_mut().zip(&self.row) {
            col.push(*v);
        }
        self.runs.push(run.to_owned());
        Ok(())
    }
    fn event(&mut self, run: &str, t: f64, message: &str) -> Result<(), RecordError> {
        self.events.push((run.to_owned(), t, message.to_owned()));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        Ok(())
    }
}

/// CSV of the logged signals: one row per sample, a `controller` column, then the
/// [`Columns`]. Angles in rad, SI units; empty where a value does not exist (no sigma for
/// PID).
pub struct CsvRecorder<W: Write> {
    out: W,
    columns: Columns,
    row: Vec<f64>,
}

impl<W: Write> CsvRecorder<W> {
    /// A recorder writing to `out` (the caller chooses the file and renames it when done).
    pub fn new(out: W) -> Self {
        Self {
            out,
            columns: Columns::default(),
            row: Vec::new(),
        }
    }

    /// The writer back, after `finish`.
    pub fn into_inner(self) -> W {
        self.out
    }

    fn io(e: std::io::Error) -> RecordError {
        RecordError::Io {
            what: "CSV file",
            source: e,
        }
    }
}

fn fmt_value(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

impl<W: Write> Recorder for CsvRecorder<W> {
    fn draws(&self) -> bool {
        false
    }
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.columns = Columns::new(info);
        writeln!(self.out, "controller,{}", self.columns.names().join(",")).map_err(Self::io)
    }

    fn record(&mut self, run: &str, s: &Sample) -> Result<(), RecordError> {
        self.columns.values(s, &mut self.row);
        let mut line = String::with_capacity(16 * self.row.len());
        line.push_str(run);
        for v in &self.row {
            line.push(',');
            line.push_str(&fmt_value(*v));
        }
        writeln!(self.out, "{line}").map_err(Self::io)
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.out.flush().map_err(Self::io)
    }
}
