//! The Rerun recorder: a fathom run as a `.rrd` recording, viewable offline with the
//! matching viewer (`pip install rerun-sdk==0.36.3`, then `rerun out.rrd`).
//!
//! Entity tree (all on the `sim_time` timeline, in seconds):
//! - `world` (static `ViewCoordinates::FRD`: NED is x forward/north, y right/east, z down)
//! - `world/<controller>/vehicle`: `Transform3D` of the body (NED position, attitude) and,
//!   static, the hull mesh (a body of revolution of the vehicle's length and diameter)
//! - `world/<controller>/trajectory`: the path travelled (a line strip in the run's colour,
//!   logged at the end); `world/reference`: a waypoint path, when the scene follows one
//! - `plots/<plane>/<quantity>/<controller>` for plane `steering` (v, r, psi, delta_r,
//!   sigma) and `diving` (q, theta, z, delta_s, sigma; v and theta, which the paper does not
//!   plot, on every fourth sample); the output entity holds two values
//!   per row, the output and its prefiltered reference (`[psi, psi_d]`, `[z, z_d]`), the raw
//!   reference is `plots/<plane>/<psi|z>/reference`, and
//!   `plots/<plane>/uncertainty/<controller>` holds `[e, e_hat]` (the true lumped
//!   uncertainty and its estimate; e_hat NaN for controllers without one). Each quantity
//!   is one view in the default blueprint, comparing the controllers. Angles in rad, depth
//!   in m.
//! - `events/<controller>`: text log of events (a run that stopped early and why).
//!
//! This is the only library crate that names rerun; f64 becomes f32 here.
//!
//! ```
//! use std::sync::atomic::AtomicBool;
//! use fathom_rerun::RerunRecorder;
//! use fathom_sim::{Recorder, Scenario};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper/steering_nominal.toml");
//! let mut scene =
//!     fathom_scene::SceneSource::new(path, std::fs::read_to_string(path)?).parse()?;
//! scene.simulation.duration = 20.0;
//! let sc = Scenario::build(&scene)?;
//! let (mut rec, storage) = RerunRecorder::memory()?;
//! {
//!     let mut recs: Vec<&mut dyn Recorder> = vec![&mut rec];
//!     fathom_sim::run(&sc, &mut recs, &AtomicBool::new(false), &mut |_, _| {})?;
//! }
//! drop(rec); // flushes the stream
//! let rrd = storage.drain_as_bytes()?;
//! assert!(rrd.starts_with(b"RRF"), "an .rrd stream");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod decimate;

use std::path::Path;

use fathom_model::Plane;
use fathom_sim::{PlaneSample, RecordError, Recorder, RunInfo, Sample};
use rerun::RecordingStream;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Spatial3DView, Tabs,
    TimePanel, TimeSeriesView,
};

/// Rows per series (and per vehicle pose column) sent in one `send_columns` batch.
const BATCH: usize = 4096;

/// How far the drawn trajectory may pass from a pose it dropped, per axis (m).
const TRAJECTORY_TOLERANCE: f64 = 0.01;

/// v (steering) and theta (diving), which the seed paper does not plot, are kept on every
/// fourth sample (5 Hz at the default 20 Hz): both move on time scales of seconds, and
/// each row of a Rerun series costs the same whatever its value (docs/PERFORMANCE.md).
/// The CSV keeps them at the full rate.
const AUX_EVERY: u64 = 4;

/// The series of one plane, in the order [`RerunRecorder::plane`] fills them.
const PLANE_SERIES: usize = 7;

/// One entity's scalars, buffered and sent as columns: `width` values per row (a row of
/// two draws two lines in one view, as `[z, z_d]` and `[e, e_hat]` do).
///
/// The plot series pass through a swinging door ([`decimate::Door`]): a row on the
/// straight line between its neighbours, to a ten-thousandth of the series' range, is
/// dropped, so a constant run costs its two ends and a step or a fin reaching its limit is
/// kept; the line drawn differs from the full series by at most that tolerance. The range
/// sensors' series keep every row.
struct Buffer {
    path: String,
    width: usize,
    t: Vec<f64>,
    v: Vec<f64>,
    door: Option<decimate::Door>,
}

impl Buffer {
    fn new(path: String, width: usize, decimate: bool) -> Self {
        Self {
            path,
            width,
            t: Vec::new(),
            v: Vec::new(),
            door: (decimate && width <= decimate::MAX_WIDTH).then(|| decimate::Door::new(width)),
        }
    }

    /// Add a row; `v[..width]` at `t`.
    fn add(&mut self, t: f64, v: &[f64]) {
        let Buffer {
            t: ts,
            v: vs,
            width,
            door,
            ..
        } = self;
        let row = &v[..*width];
        match door {
            Some(d) => d.offer(t, row, &mut |t, v| {
                ts.push(t);
                vs.extend_from_slice(v);
            }),
            None => {
                ts.push(t);
                vs.extend_from_slice(row);
            }
        }
    }

    /// Buffer the held row (at the end of the run).
    fn release(&mut self) {
        let Buffer {
            t: ts, v: vs, door, ..
        } = self;
        if let Some(d) = door {
            d.finish(&mut |t, v| {
                ts.push(t);
                vs.extend_from_slice(v);
            });
        }
    }
}

/// Buffered vehicle poses of one run, sent as `Transform3D` columns.
#[derive(Default)]
struct Poses {
    t: Vec<f64>,
    translation: Vec<[f32; 3]>,
    quaternion: Vec<rerun::Quaternion>,
}

/// Per run: where its series start (steering, diving) and its pose buffer.
struct RunSlots {
    name: String,
    planes: [Option<usize>; 2],
    /// First series of the range sensors (one per sensor, a value per beam).
    sensors: Option<usize>,
    poses: Poses,
    /// The path's points kept so far, and the door that drops those on a straight line to
    /// within [`TRAJECTORY_TOLERANCE`].
    trajectory: Vec<[f32; 3]>,
    path_door: decimate::Door,
    /// The previous sample had contact forces drawn (so the next without clears them).
    touching: bool,
    /// The run's colour in every view.
    colour: [u8; 3],
    /// Samples recorded so far.
    samples: u64,
}

/// Records a run into a Rerun stream (a file, or memory for tests).
///
/// Every entity path is formatted once, in [`Recorder::begin`]; a sample only pushes
/// numbers into column buffers, which go out as `send_columns` batches.
pub struct RerunRecorder {
    rec: RecordingStream,
    /// Column batches go to a worker thread that builds the Arrow chunks and hands them to
    /// Rerun, so the simulation thread only pushes numbers.
    encoder: Option<Encoder>,
    series: Vec<Buffer>,
    runs: Vec<RunSlots>,
    /// The sensors' names, beam directions (body) and maximum ranges.
    sensors: Vec<fathom_sim::world::SensorGeometry>,
    /// Contact force arrows' length (m per N).
    contact_scale: f64,
}

fn backend(e: impl std::error::Error + Send + Sync + 'static) -> RecordError {
    RecordError::Backend {
        what: "Rerun recording",
        source: Box::new(e),
    }
}

/// Quantities per plane: entity names for x[0], x[1], x[2], and the plane input (the fin,
/// or the vehicle's own input: the Otter's `dn`).
fn names(plane: Plane, info: &RunInfo) -> ([&'static str; 3], &'static str) {
    (plane.state_names(), info.inputs[plane])
}

/// The entity paths of one plane and run, in the order of [`RerunRecorder::plane`], with
/// the values per row.
fn plane_paths(plane: Plane, run: &str, info: &RunInfo) -> [(String, usize); PLANE_SERIES] {
    let ([a, b, c], fin) = names(plane, info);
    [
        (format!("plots/{plane}/{a}/{run}"), 1),
        (format!("plots/{plane}/{b}/{run}"), 1),
        (format!("plots/{plane}/{c}/{run}"), 2),
        (format!("plots/{plane}/{c}/reference"), 1),
        (format!("plots/{plane}/{fin}/{run}"), 1),
        (format!("plots/{plane}/sigma/{run}"), 1),
        (format!("plots/{plane}/uncertainty/{run}"), 2),
    ]
}

/// A live Rerun viewer to stream to while the recording is made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Live {
    /// A running viewer (or `rerun --serve-grpc`) at this gRPC URL, as the Rerun SDK names
    /// it: [`DEFAULT_URL`] by default.
    Connect(String),
    /// Start the viewer from `PATH` first (one already listening on the default port is
    /// used instead), then stream to it.
    Spawn,
}

/// The gRPC URL of a viewer on this machine's default port.
pub const DEFAULT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// The message for a viewer that is not installed.
const INSTALL: &str = "no Rerun viewer on PATH: install the matching one with `pip install rerun-sdk==0.36.3` (it provides `rerun`)";

#[derive(Debug, thiserror::Error)]
enum LiveError {
    #[error("{INSTALL}")]
    NoViewer,
    #[error("`{url}` is not a Rerun gRPC proxy URL (expected the form {DEFAULT_URL})")]
    BadUrl { url: String },
    #[error("cannot start the Rerun viewer: {0}")]
    Spawn(String),
}

/// The gRPC sink of a live viewer.
fn grpc_sink(live: &Live) -> Result<rerun::sink::GrpcSink, RecordError> {
    use rerun::external::re_uri::RedapUri;
    let url = match live {
        Live::Connect(url) => url.clone(),
        Live::Spawn => {
            let info = rerun::spawn(&rerun::SpawnOptions::default()).map_err(|e| match e {
                rerun::SpawnError::ExecutableNotFoundInPath { .. } => backend(LiveError::NoViewer),
                other => backend(LiveError::Spawn(other.to_string())),
            })?;
            format!("rerun+http://127.0.0.1:{}/proxy", info.port)
        }
    };
    match url.parse::<RedapUri>() {
        Ok(RedapUri::Proxy(uri)) => Ok(rerun::sink::GrpcSink::new(uri)),
        _ => Err(backend(LiveError::BadUrl { url })),
    }
}

impl RerunRecorder {
    /// Stream into the file `file` (the caller renames it into place when the run is done),
    /// to a live viewer, or to both; the entity paths and the blueprint are the same.
    pub fn to_sinks(file: Option<&Path>, live: Option<&Live>) -> Result<Self, RecordError> {
        let mut sinks: Vec<Box<dyn rerun::sink::LogSink>> = Vec::new();
        if let Some(live) = live {
            sinks.push(Box::new(grpc_sink(live)?));
        }
        if let Some(path) = file {
            sinks.push(Box::new(rerun::sink::FileSink::new(path).map_err(backend)?));
        }
        let rec = rerun::RecordingStreamBuilder::new("fathom")
            .set_sinks(sinks)
            .map_err(backend)?;
        Self::with_stream(rec)
    }

    /// Stream into the file `path` (the caller renames it into place when the run is done).
    pub fn to_file(path: &Path) -> Result<Self, RecordError> {
        let rec = rerun::RecordingStreamBuilder::new("fathom")
            .save(path)
            .map_err(backend)?;
        Self::with_stream(rec)
    }

    /// Record into memory; `storage.drain_as_bytes()` gives the `.rrd` bytes.
    pub fn memory() -> Result<(Self, rerun::sink::MemorySinkStorage), RecordError> {
        let (rec, storage) = rerun::RecordingStreamBuilder::new("fathom")
            .memory()
            .map_err(backend)?;
        Ok((Self::with_stream(rec)?, storage))
    }

    fn with_stream(rec: RecordingStream) -> Result<Self, RecordError> {
        Ok(Self {
            encoder: Some(Encoder::spawn(rec.clone())?),
            rec,
            series: Vec::new(),
            runs: Vec::new(),
            sensors: Vec::new(),
            contact_scale: 0.0,
        })
    }

    /// One row: `v[..width]` at `t`. A row whose first value is not finite is dropped; a
    /// later one may be NaN (no estimate), which draws nothing.
    fn push(&mut self, slot: usize, t: f64, v: &[f64]) -> Result<(), RecordError> {
        if v[0].is_finite() {
            let s = &mut self.series[slot];
            s.add(t, v);
            if s.t.len() >= BATCH {
                self.flush_series(slot)?;
            }
        }
        Ok(())
    }

    /// Send the buffered scalars of one series as columns on `sim_time`.
    fn flush_series(&mut self, slot: usize) -> Result<(), RecordError> {
        let s = &mut self.series[slot];
        if s.v.is_empty() {
            return Ok(());
        }
        let batch = Batch::Scalars {
            path: s.path.clone(),
            width: s.width,
            t: std::mem::replace(&mut s.t, Vec::with_capacity(BATCH)),
            v: std::mem::replace(&mut s.v, Vec::with_capacity(BATCH * s.width)),
        };
        self.send(batch)
    }

    fn send(&mut self, batch: Batch) -> Result<(), RecordError> {
        match &self.encoder {
            Some(e) => e.send(batch),
            None => encode(&self.rec, batch),
        }
    }

    /// Send the buffered vehicle poses of run `i` as `Transform3D` columns.
    fn flush_poses(&mut self, i: usize) -> Result<(), RecordError> {
        let run = &mut self.runs[i];
        let p = &mut run.poses;
        if p.t.is_empty() {
            return Ok(());
        }
        let batch = Batch::Poses {
            path: format!("world/{}/vehicle", run.name),
            t: std::mem::take(&mut p.t),
            translation: std::mem::take(&mut p.translation),
            quaternion: std::mem::take(&mut p.quaternion),
        };
        self.send(batch)
    }

    /// One plane's rows. `aux` is the state the paper does not plot (steering: v, 0;
    /// diving: theta, 1), kept on every [`AUX_EVERY`]-th sample only.
    fn plane(
        &mut self,
        base: usize,
        first_run: bool,
        aux: (usize, bool),
        t: f64,
        p: &PlaneSample,
    ) -> Result<(), RecordError> {
        let rows = [
            [p.x[0], 0.0],
            [p.x[1], 0.0],
            [p.x[2], p.x_d[2]],
            [p.y_ref, 0.0],
            [p.u, 0.0],
            [p.sigma, 0.0],
            [p.e, p.e_hat],
        ];
        for (k, v) in rows.into_iter().enumerate() {
            // The raw reference is the same for every run: logged once.
            if (k == 3 && !first_run) || (k == aux.0 && !aux.1) {
                continue;
            }
            self.push(base + k, t, &v)?;
        }
        Ok(())
    }

    /// The range of every beam as series, and the rays drawn from the vehicle (in its body
    /// frame, under `world/<run>/vehicle/sensors/<name>`, so the vehicle's transform places
    /// them); a beam with no return is drawn to its maximum range, dimmed.
    fn sensor_rays(&mut self, i: usize, base: usize, s: &Sample) -> Result<(), RecordError> {
        // Lent out for the loop, which also needs `self` mutably.
        let sensors = std::mem::take(&mut self.sensors);
        let result = self.draw_sensors(&sensors, i, base, s);
        self.sensors = sensors;
        result
    }

    /// The contact forces as arrows at their points (NED), the vehicle's weight drawn 1 m
    /// long ([`RunInfo::contact_scale`]); cleared when the contact ends.
    fn contact_arrows(
        &mut self,
        i: usize,
        t: f64,
        c: &fathom_sim::contact::ContactSample,
    ) -> Result<(), RecordError> {
        let touching = !c.points.is_empty();
        if !touching && !self.runs[i].touching {
            return Ok(());
        }
        self.runs[i].touching = touching;
        let path = format!("world/{}/contact", self.runs[i].name);
        self.rec.set_duration_secs("sim_time", t);
        let origins: Vec<[f32; 3]> = c.points.iter().map(|(p, _)| p.map(|v| v as f32)).collect();
        let vectors: Vec<[f32; 3]> = c
            .points
            .iter()
            .map(|(_, f)| f.map(|v| (v * self.contact_scale) as f32))
            .collect();
        self.rec
            .log(
                path,
                &rerun::Arrows3D::from_vectors(vectors)
                    .with_origins(origins)
                    .with_colors([rerun::Color::from_rgb(255, 200, 40)]),
            )
            .map_err(backend)
    }

    fn draw_sensors(
        &mut self,
        sensors: &[fathom_sim::world::SensorGeometry],
        i: usize,
        base: usize,
        s: &Sample,
    ) -> Result<(), RecordError> {
        let mut k = 0;
        let run = self.runs[i].name.clone();
        self.rec.set_duration_secs("sim_time", s.t);
        for (c, sensor) in sensors.iter().enumerate() {
            let n = sensor.directions.len();
            let ranges = &s.ranges[k..(k + n).min(s.ranges.len())];
            k += n;
            let finite: Vec<f64> = ranges
                .iter()
                .map(|r| if r.is_finite() { *r } else { f64::NAN })
                .collect();
            if finite.iter().any(|r| r.is_finite()) {
                let s_ = &mut self.series[base + c];
                // NaN beams draw nothing; a row is kept if any beam returned.
                s_.t.push(s.t);
                s_.v.extend_from_slice(&finite);
                if s_.t.len() >= BATCH {
                    self.flush_series(base + c)?;
                }
            }
            let o = sensor.origin;
            let strips: Vec<Vec<[f32; 3]>> = sensor
                .directions
                .iter()
                .zip(ranges)
                .map(|(d, r)| {
                    let l = if r.is_finite() { *r } else { sensor.max_range };
                    vec![
                        o.map(|v| v as f32),
                        [
                            (o[0] + l * d[0]) as f32,
                            (o[1] + l * d[1]) as f32,
                            (o[2] + l * d[2]) as f32,
                        ],
                    ]
                })
                .collect();
            let colours: Vec<rerun::Color> = ranges
                .iter()
                .map(|r| {
                    if r.is_finite() {
                        rerun::Color::from_rgb(250, 80, 60)
                    } else {
                        rerun::Color::from_unmultiplied_rgba(200, 200, 200, 90)
                    }
                })
                .collect();
            self.rec
                .log(
                    format!("world/{run}/vehicle/sensors/{}", sensor.name),
                    &rerun::LineStrips3D::new(strips).with_colors(colours),
                )
                .map_err(backend)?;
        }
        Ok(())
    }

    /// The default layout: the 3D world beside one tab per plane, each a grid with one
    /// time-series view per quantity holding every controller (so they compare at a glance),
    /// on the `sim_time` timeline.
    fn blueprint(&self, info: &RunInfo) -> Result<(), RecordError> {
        let mut tabs: Vec<ContainerLike> = Vec::new();
        for plane in Plane::ALL.into_iter().filter(|&p| info.logs(p)) {
            let (states, fin) = names(plane, info);
            let quantities = [states[0], states[1], states[2], fin, "sigma", "uncertainty"];
            let views: Vec<ContainerLike> = quantities
                .iter()
                .map(|q| {
                    TimeSeriesView::new(*q)
                        .with_origin(format!("plots/{plane}/{q}"))
                        .into()
                })
                .collect();
            tabs.push(Grid::new(views).with_name(plane.name()).into());
        }
        if let Some(w) = info.world.as_ref().filter(|w| !w.sensors.is_empty()) {
            let views: Vec<ContainerLike> = w
                .sensors
                .iter()
                .map(|c| {
                    TimeSeriesView::new(c.name.as_str())
                        .with_origin(format!("plots/sensors/{}", c.name))
                        .into()
                })
                .collect();
            tabs.push(Grid::new(views).with_name("sensors").into());
        }
        let plots: ContainerLike = Tabs::new(tabs).into();
        let root: ContainerLike = if info.linear {
            plots
        } else {
            Horizontal::new([
                Spatial3DView::new("world").with_origin("world").into(),
                plots,
            ])
            .into()
        };
        Blueprint::new(root)
            .with_time_panel(TimePanel::new().with_timeline("sim_time"))
            .send(&self.rec, BlueprintActivation::default())
            .map_err(backend)
    }
}

impl Recorder for RerunRecorder {
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.contact_scale = info.contact_scale;
        self.blueprint(info)?;
        // A linear plane model has no pose: no 3D view for it.
        if !info.linear {
            self.rec
                .log_static("world", &rerun::ViewCoordinates::FRD())
                .map_err(backend)?;
        }
        if info.reference_path.len() >= 2 {
            let path: Vec<[f32; 3]> = info
                .reference_path
                .iter()
                .map(|p| p.map(|c| c as f32))
                .collect();
            self.rec
                .log_static(
                    "world/reference",
                    &rerun::LineStrips3D::new([path.clone()])
                        .with_colors([rerun::Color::from_rgb(200, 200, 200)]),
                )
                .map_err(backend)?;
            self.rec
                .log_static(
                    "world/reference/waypoints",
                    &rerun::Points3D::new(path)
                        .with_radii([0.8])
                        .with_colors([rerun::Color::from_rgb(230, 230, 230)]),
                )
                .map_err(backend)?;
        }
        if let Some(w) = &info.world {
            for (name, (v, t)) in &w.meshes {
                let (path, colour) = if name == "seabed" {
                    ("world/seabed".to_owned(), [150, 120, 80, 255])
                } else {
                    (format!("world/obstacles/{name}"), [120, 120, 130, 255])
                };
                let v: Vec<[f32; 3]> = v.iter().map(|p| p.map(|c| c as f32)).collect();
                self.rec
                    .log_static(
                        path,
                        &rerun::Mesh3D::new(v)
                            .with_triangle_indices(t.iter().copied())
                            .with_albedo_factor(rerun::components::AlbedoFactor::from(colour)),
                    )
                    .map_err(backend)?;
            }
            self.sensors = w.sensors.clone();
        }
        let palette: [[u8; 3]; 6] = [
            [230, 120, 30],
            [40, 120, 220],
            [60, 170, 80],
            [200, 60, 160],
            [150, 150, 40],
            [90, 90, 90],
        ];
        for (i, run) in info.runs.iter().enumerate() {
            let [r, g, b] = palette[i % palette.len()];
            let albedo = rerun::components::AlbedoFactor::from([r, g, b, 255]);
            if !info.linear {
                let (v, t) = &info.hull;
                let v: Vec<[f32; 3]> = v.iter().map(|p| p.map(|c| c as f32)).collect();
                self.rec
                    .log_static(
                        format!("world/{run}/vehicle"),
                        &rerun::Mesh3D::new(v)
                            .with_triangle_indices(t.iter().copied())
                            .with_albedo_factor(albedo),
                    )
                    .map_err(backend)?;
            }
            let mut slots = RunSlots {
                name: run.clone(),
                planes: [None, None],
                sensors: None,
                poses: Poses::default(),
                trajectory: Vec::new(),
                path_door: decimate::Door::absolute(3, TRAJECTORY_TOLERANCE),
                touching: false,
                colour: [r, g, b],
                samples: 0,
            };
            for (pi, plane) in Plane::ALL.into_iter().enumerate() {
                if !info.logs(plane) {
                    continue;
                }
                let (states, fin) = names(plane, info);
                let out = states[2];
                let light = [r / 2 + 127, g / 2 + 127, b / 2 + 127];
                let base = self.series.len();
                slots.planes[pi] = Some(base);
                let paths = plane_paths(plane, run, info);
                let labels: [Vec<String>; PLANE_SERIES] = [
                    vec![format!("{} {run}", states[0])],
                    vec![format!("{} {run}", states[1])],
                    vec![format!("{out} {run}"), format!("{out}_d {run}")],
                    vec![format!("{out} reference")],
                    vec![format!("{fin} {run}")],
                    vec![format!("sigma {run}")],
                    vec![format!("e {run}"), format!("e_hat {run}")],
                ];
                let colour = |c: [u8; 3]| rerun::Color::from_rgb(c[0], c[1], c[2]);
                let (solid, pale) = (colour([r, g, b]), colour(light));
                for (k, ((path, width), label)) in paths.into_iter().zip(labels).enumerate() {
                    let colours = match (k, width) {
                        (3, _) => vec![colour([200, 200, 200])],
                        (_, 2) => vec![solid, pale],
                        _ => vec![solid],
                    };
                    if k != 3 || i == 0 {
                        self.rec
                            .log_static(
                                path.as_str(),
                                &rerun::SeriesLines::new()
                                    .with_names(label)
                                    .with_colors(colours),
                            )
                            .map_err(backend)?;
                    }
                    self.series.push(Buffer::new(path, width, true));
                }
            }
            if !self.sensors.is_empty() {
                slots.sensors = Some(self.series.len());
                for c in &self.sensors {
                    let path = format!("plots/sensors/{}/{run}", c.name);
                    let n = c.directions.len();
                    let names: Vec<String> = (0..n)
                        .map(|k| {
                            if n == 1 {
                                run.clone()
                            } else {
                                format!("{run} beam {k}")
                            }
                        })
                        .collect();
                    self.rec
                        .log_static(
                            path.as_str(),
                            &rerun::SeriesLines::new()
                                .with_names(names)
                                .with_colors(vec![rerun::Color::from_rgb(r, g, b); n]),
                        )
                        .map_err(backend)?;
                    self.series.push(Buffer::new(path, n, false));
                }
            }
            self.runs.push(slots);
        }
        Ok(())
    }

    fn record(&mut self, run: &str, s: &Sample) -> Result<(), RecordError> {
        let Some(i) = self.runs.iter().position(|r| r.name == run) else {
            return Ok(());
        };
        let keep_aux = self.runs[i].samples.is_multiple_of(AUX_EVERY);
        self.runs[i].samples += 1;
        for (pi, p) in Plane::ALL.map(|plane| s.plane(plane)).iter().enumerate() {
            if let (Some(p), Some(base)) = (p, self.runs[i].planes[pi]) {
                self.plane(base, i == 0, (1 - pi, keep_aux), s.t, p)?;
            }
        }
        if let (Some(base), false) = (self.runs[i].sensors, s.ranges.is_empty()) {
            self.sensor_rays(i, base, s)?;
        }
        if let Some(c) = &s.contact {
            self.contact_arrows(i, s.t, c)?;
        }
        if let Some(v) = &s.vehicle {
            let [x, y, z, phi, theta, psi] = v.eta;
            // Unit quaternion of R_zyx(phi, theta, psi), [Fossen2021] Eq. 2.70 via half angles.
            let (sr, cr) = (phi / 2.0).sin_cos();
            let (sp, cp) = (theta / 2.0).sin_cos();
            let (sy, cy) = (psi / 2.0).sin_cos();
            let qw = cr * cp * cy + sr * sp * sy;
            let qx = sr * cp * cy - cr * sp * sy;
            let qy = cr * sp * cy + sr * cp * sy;
            let qz = cr * cp * sy - sr * sp * cy;
            let pos = [x as f32, y as f32, z as f32];
            let slots = &mut self.runs[i];
            slots.poses.t.push(s.t);
            slots.poses.translation.push(pos);
            slots.poses.quaternion.push(rerun::Quaternion::from_xyzw([
                qx as f32, qy as f32, qz as f32, qw as f32,
            ]));
            let path = &mut slots.trajectory;
            slots.path_door.offer(s.t, &[x, y, z], &mut |_, p| {
                path.push([p[0] as f32, p[1] as f32, p[2] as f32]);
            });
            if slots.poses.t.len() >= BATCH {
                self.flush_poses(i)?;
            }
        }
        Ok(())
    }

    fn event(&mut self, run: &str, t: f64, message: &str) -> Result<(), RecordError> {
        self.rec.set_duration_secs("sim_time", t);
        self.rec
            .log(format!("events/{run}"), &rerun::TextLog::new(message))
            .map_err(backend)
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        for slot in 0..self.series.len() {
            self.series[slot].release();
            self.flush_series(slot)?;
        }
        for i in 0..self.runs.len() {
            self.flush_poses(i)?;
            let run = &mut self.runs[i];
            let path = &mut run.trajectory;
            run.path_door.finish(&mut |_, p| {
                path.push([p[0] as f32, p[1] as f32, p[2] as f32]);
            });
            let run = &self.runs[i];
            if !run.trajectory.is_empty() {
                self.rec
                    .log_static(
                        format!("world/{}/trajectory", run.name),
                        &rerun::LineStrips3D::new([run.trajectory.clone()]).with_colors([
                            rerun::Color::from_rgb(run.colour[0], run.colour[1], run.colour[2]),
                        ]),
                    )
                    .map_err(backend)?;
            }
        }
        if let Some(e) = self.encoder.take() {
            e.finish()?;
        }
        self.rec.flush_blocking().map_err(backend)
    }
}

/// A batch of columns for the encoder thread.
enum Batch {
    Scalars {
        path: String,
        width: usize,
        t: Vec<f64>,
        v: Vec<f64>,
    },
    Poses {
        path: String,
        t: Vec<f64>,
        translation: Vec<[f32; 3]>,
        quaternion: Vec<rerun::Quaternion>,
    },
}

/// Build a batch's Arrow columns and send them on `sim_time`.
fn encode(rec: &RecordingStream, batch: Batch) -> Result<(), RecordError> {
    match batch {
        Batch::Scalars { path, width, t, v } => {
            let rows = t.len();
            let times = rerun::TimeColumn::new_duration_secs("sim_time", t);
            let columns = rerun::Scalars::new(v)
                .columns(std::iter::repeat_n(width, rows))
                .map_err(backend)?;
            rec.send_columns(path, [times], columns).map_err(backend)
        }
        Batch::Poses {
            path,
            t,
            translation,
            quaternion,
        } => {
            let times = rerun::TimeColumn::new_duration_secs("sim_time", t);
            let columns = rerun::Transform3D::update_fields()
                .with_many_translation(translation)
                .with_many_quaternion(quaternion)
                .columns_of_unit_batches()
                .map_err(backend)?;
            rec.send_columns(path, [times], columns).map_err(backend)
        }
    }
}

/// The worker thread that encodes column batches (a bounded queue, so memory stays small
/// when the simulation outruns it). The first error is kept and reported at the end.
struct Encoder {
    tx: std::sync::mpsc::SyncSender<Batch>,
    handle: std::thread::JoinHandle<Result<(), RecordError>>,
}

impl Encoder {
    fn spawn(rec: RecordingStream) -> Result<Self, RecordError> {
        let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(64);
        let handle = std::thread::Builder::new()
            .name("fathom-rerun-encoder".into())
            .spawn(move || {
                let mut first = Ok(());
                for batch in rx {
                    if let Err(e) = encode(&rec, batch)
                        && first.is_ok()
                    {
                        first = Err(e);
                    }
                }
                first
            })
            .map_err(|e| RecordError::Io {
                what: "Rerun encoder thread",
                source: e,
            })?;
        Ok(Self { tx, handle })
    }

    fn send(&self, batch: Batch) -> Result<(), RecordError> {
        self.tx.send(batch).map_err(|_| RecordError::Backend {
            what: "Rerun recording",
            source: "the encoder thread stopped".into(),
        })
    }

    fn finish(self) -> Result<(), RecordError> {
        drop(self.tx);
        self.handle.join().map_err(|_| RecordError::Backend {
            what: "Rerun recording",
            source: "the encoder thread panicked".into(),
        })?
    }
}

/// One time series for [`write_series`]: entity path, times (s) and values.
pub type Series = (String, Vec<f64>, Vec<f64>);

/// Write time series into a recording file as columns on the `sim_time` timeline (used by
/// `fathom validate` for the linear-versus-nonlinear overlays). Entity paths are given
/// whole, for example `validate/diving/step/u1.2/a10deg/nonlinear`.
pub fn write_series(path: &Path, series: &[Series]) -> Result<(), RecordError> {
    let rec = rerun::RecordingStreamBuilder::new("fathom-validate")
        .save(path)
        .map_err(backend)?;
    for (entity, t, v) in series {
        let times = rerun::TimeColumn::new_duration_secs("sim_time", t.iter().copied());
        let columns = rerun::Scalars::new(v.iter().copied())
            .columns_of_unit_batches()
            .map_err(backend)?;
        rec.send_columns(entity.as_str(), [times], columns)
            .map_err(backend)?;
    }
    rec.flush_blocking().map_err(backend)
}

#[cfg(test)]
mod tests {
    use super::Buffer;

    /// Linear interpolation of the rows `(t, v)` at `x`.
    fn interp(t: &[f64], v: &[f64], x: f64) -> f64 {
        let i = t.partition_point(|&ti| ti <= x).clamp(1, t.len() - 1);
        let (t0, t1, v0, v1) = (t[i - 1], t[i], v[i - 1], v[i]);
        if t1 <= t0 {
            v1
        } else {
            v0 + (v1 - v0) * (x - t0) / (t1 - t0)
        }
    }

    #[test]
    fn the_decimated_series_draws_the_same_line_within_its_tolerance() {
        // A step reference, a saturating fin, a sine and a slow drift at round-off level,
        // sampled at 20 Hz for 100 s.
        let signals: [fn(f64) -> f64; 4] = [
            |t| {
                if t < 30.0 {
                    10.0
                } else if t < 60.0 {
                    20.0
                } else {
                    30.0
                }
            },
            |t| (0.1 * t).sin().clamp(-0.5, 0.5),
            |t| (0.3 * t).cos(),
            |t| 20.0 + 1e-9 * (7.0 * t).sin() + if t > 10.0 { 5.0 } else { 0.0 },
        ];
        for (k, f) in signals.iter().enumerate() {
            let mut b = Buffer::new("x".into(), 1, true);
            let times: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.05).collect();
            for &t in &times {
                b.add(t, &[f(t)]);
            }
            b.release();
            let (lo, hi) = times
                .iter()
                .map(|&t| f(t))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                    (l.min(x), h.max(x))
                });
            let tol = super::decimate::Door::RELATIVE * (hi - lo);
            for &t in &times {
                let drawn = interp(&b.t, &b.v, t);
                assert!(
                    (drawn - f(t)).abs() <= tol * (1.0 + 1e-9) + 1e-12,
                    "signal {k} at t = {t}: {drawn} vs {}",
                    f(t)
                );
            }
            // The ends and every corner are kept.
            assert_eq!(b.t.first().map(|t| t.to_bits()), Some(0f64.to_bits()));
            assert_eq!(b.t.last().map(|t| t.to_bits()), Some(100f64.to_bits()));
            match k {
                0 => assert_eq!(b.t.len(), 6, "two rows per constant piece"),
                // Before the step the wobble is all the range there is, so it is kept; once
                // the series has moved by 5, a wobble of 1e-9 is dropped.
                3 => assert!(b.t.len() <= 205, "{} rows", b.t.len()),
                _ => assert!(b.t.len() < times.len() / 2, "{} rows", b.t.len()),
            }
        }
    }

    #[test]
    fn a_two_value_row_is_kept_when_either_value_bends() {
        let mut b = Buffer::new("x".into(), 2, true);
        for i in 0..=100 {
            let t = f64::from(i) * 0.1;
            // The first value is a straight line, the second bends at t = 5.
            b.add(t, &[t, if t < 5.0 { 0.0 } else { t - 5.0 }]);
        }
        b.release();
        assert_eq!(b.t.len(), 3, "{:?}", b.t);
        assert_eq!(b.t[1].to_bits(), 5f64.to_bits());
        // A component without a value throughout (no estimate) does not keep rows.
        let mut b = Buffer::new("x".into(), 2, true);
        for i in 0..=100 {
            b.add(f64::from(i), &[1.0, f64::NAN]);
        }
        b.release();
        assert_eq!(b.t.len(), 2);
    }
}
