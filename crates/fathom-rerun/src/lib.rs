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
//! - with waves: `world/sea`, the surface around the first run's vehicle (a mesh, every
//!   simulated second), and `plots/waves/<elevation|surge|heave|pitch>/<controller>`, the
//!   elevation above the vehicle (m) and the wave loads X, Z (N) and M (N m)
//! - with station keeping: `plots/station/<force|moment>/<controller>`, the norms of the
//!   commanded force (N) or moment (N m) and of the part the thrusters could not give
//! - `events/<controller>`: text log of events (a run that stopped early and why).
//!
//! This is the only library crate that names rerun; f64 becomes f32 here.
//!
//! ```
//! use std::sync::atomic::AtomicBool;
//! use fathom_rerun::RerunRecorder;
//! use fathom_sim::{Recorder, Plan};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper/steering_nominal.toml");
//! let mut scene =
//!     fathom_scene::SceneSource::new(path, std::fs::read_to_string(path)?).parse()?;
//! scene.simulation.duration = 20.0;
//! let sc = Plan::resolve(&scene)?;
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
mod layout;
mod sea;
mod station;
mod worker;

use std::path::Path;
use std::time::{Duration, Instant};

use fathom_model::Plane;
use fathom_sim::{RecordError, Recorder, RunInfo, Sample};
use rerun::RecordingStream;

use worker::{PlaneStream, PoseStream, RangeStream, Rows, Worker};

/// Records a run into a Rerun stream (a file, a live viewer, or memory for tests).
///
/// The simulation thread only copies each sample's numbers into row buffers; a worker
/// thread (`worker`) logs the static entities and the blueprint, decimates, forms the
/// Arrow columns and hands them to Rerun.
pub struct RerunRecorder {
    rec: RecordingStream,
    /// `None` once finished.
    worker: Option<Worker>,
    runs: Vec<RunRows>,
    /// Contact force arrows' length (m per N).
    contact_scale: f64,
    /// Streaming to a live viewer: what is buffered is sent this often.
    live: Option<LiveFlush>,
}

/// The row buffers of one run.
struct RunRows {
    name: String,
    /// Steering, diving.
    planes: [Option<Rows>; 2],
    pose: Option<Rows>,
    ranges: Option<Rows>,
    /// The sea at the vehicle, with waves.
    waves: Option<Rows>,
    /// Station keeping's allocation.
    allocation: Option<Rows>,
    /// The previous sample had contact forces drawn (so the next without clears them).
    touching: bool,
}

/// When a live viewer is next sent what the recorder holds.
struct LiveFlush {
    every: Duration,
    last: Instant,
}

/// How often (wall clock) a live viewer is sent what the recorder holds: at the first sample
/// this long after the last send, so the viewer follows the run within about this much.
const LIVE_LAG: Duration = Duration::from_millis(100);

fn backend(e: impl std::error::Error + Send + Sync + 'static) -> RecordError {
    RecordError::Backend {
        what: "Rerun recording",
        source: Box::new(e),
    }
}

fn finished() -> RecordError {
    RecordError::Backend {
        what: "Rerun recording",
        source: "the recording was already finished".into(),
    }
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
        let mut recorder = Self::with_stream(rec)?;
        recorder.live = live.map(|_| LiveFlush {
            every: LIVE_LAG,
            last: Instant::now(),
        });
        Ok(recorder)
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
            worker: Some(Worker::spawn(rec.clone())?),
            rec,
            runs: Vec::new(),
            contact_scale: 0.0,
            live: None,
        })
    }

    fn worker(&self) -> Result<&Worker, RecordError> {
        self.worker.as_ref().ok_or_else(finished)
    }

    /// Hand every buffered row to the worker.
    fn hand_over(&mut self) -> Result<(), RecordError> {
        let worker = self.worker.as_ref().ok_or_else(finished)?;
        for run in &mut self.runs {
            // Every buffer by name, so a new one cannot be left out.
            let RunRows {
                name: _,
                planes,
                pose,
                ranges,
                waves,
                allocation,
                touching: _,
            } = run;
            for rows in planes
                .iter_mut()
                .chain([pose, ranges, waves, allocation])
                .flatten()
            {
                rows.hand_over(worker)?;
            }
        }
        Ok(())
    }

    /// Live viewing: send what is buffered when the viewer would otherwise fall more than
    /// [`LIVE_LAG`] behind.
    fn keep_live(&mut self) -> Result<(), RecordError> {
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let now = Instant::now();
        if now.duration_since(live.last) < live.every {
            return Ok(());
        }
        live.last = now;
        self.hand_over()?;
        self.worker()?.send(worker::Message::Flush)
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
        let origins: Vec<[f32; 3]> = c.points.iter().map(|(p, _)| p.map(|v| v as f32)).collect();
        let vectors: Vec<[f32; 3]> = c
            .points
            .iter()
            .map(|(_, f)| f.map(|v| (v * self.contact_scale) as f32))
            .collect();
        self.worker()?.job(move |rec| {
            rec.set_duration_secs("sim_time", t);
            rec.log(
                path,
                &rerun::Arrows3D::from_vectors(vectors)
                    .with_origins(origins)
                    .with_colors([rerun::Color::from_rgb(255, 200, 40)]),
            )
            .map_err(backend)
        })
    }

    /// Declare run `i`'s streams: one per plane logged, the pose, the range sensors.
    fn declare_run(&mut self, info: &RunInfo, i: usize) -> Result<RunRows, RecordError> {
        let worker = self.worker.as_mut().ok_or_else(finished)?;
        let run = &info.runs[i];
        let mut rows = RunRows {
            name: run.clone(),
            planes: [None, None],
            pose: None,
            ranges: None,
            waves: None,
            allocation: None,
            touching: false,
        };
        for (slot, plane) in rows.planes.iter_mut().zip(Plane::ALL) {
            if info.logs(plane) {
                let paths = layout::plane_paths(plane, run, info);
                let stream = PlaneStream::new(paths, layout::aux_state(plane), i == 0);
                *slot = Some(worker.declare(Box::new(stream))?);
            }
        }
        if !info.linear {
            let stream = PoseStream::new(run.clone(), layout::colour(i));
            rows.pose = Some(worker.declare(Box::new(stream))?);
        }
        if let Some(w) = info.world.as_ref().filter(|w| !w.sensors.is_empty()) {
            let stream = RangeStream::new(run.clone(), w.sensors.clone());
            rows.ranges = Some(worker.declare(Box::new(stream))?);
        }
        if let Some(sea) = &info.sea {
            let stream = sea::WaveStream::new(run, (i == 0).then(|| sea.clone()));
            rows.waves = Some(worker.declare(Box::new(stream))?);
        }
        if info.allocation {
            let stream = station::AllocationStream::new(run);
            rows.allocation = Some(worker.declare(Box::new(stream))?);
        }
        Ok(rows)
    }
}

impl Recorder for RerunRecorder {
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.contact_scale = info.contact_scale;
        let statics = info.clone();
        self.worker()?.job(move |rec| {
            layout::log_statics(rec, &statics)?;
            rec.flush_async().map_err(backend)
        })?;
        for i in 0..info.runs.len() {
            let rows = self.declare_run(info, i)?;
            self.runs.push(rows);
        }
        Ok(())
    }

    fn record(&mut self, run: &str, s: &Sample) -> Result<(), RecordError> {
        let Some(i) = self.runs.iter().position(|r| r.name == run) else {
            return Ok(());
        };
        let worker = self.worker.as_ref().ok_or_else(finished)?;
        let rows = &mut self.runs[i];
        for (slot, plane) in rows.planes.iter_mut().zip(Plane::ALL) {
            if let (Some(buffer), Some(p)) = (slot, s.plane(plane)) {
                let row = [
                    p.x[0], p.x[1], p.x[2], p.x_d[2], p.y_ref, p.u, p.sigma, p.e, p.e_hat,
                ];
                buffer.push(worker, s.t, &row)?;
            }
        }
        if let (Some(buffer), Some(v)) = (&mut rows.pose, &s.vehicle) {
            buffer.push(worker, s.t, &v.eta)?;
        }
        if let Some(buffer) = rows.ranges.as_mut().filter(|b| b.width() == s.ranges.len()) {
            buffer.push(worker, s.t, &s.ranges)?;
        }
        if let (Some(buffer), Some(v), Some(w)) = (&mut rows.waves, &s.vehicle, &s.waves) {
            let [x, y] = [v.eta[0], v.eta[1]];
            let row = [x, y, w.elevation];
            let row: Vec<f64> = row.into_iter().chain(w.wrench).collect();
            buffer.push(worker, s.t, &row)?;
        }
        if let (Some(buffer), Some(a)) = (&mut rows.allocation, &s.allocation) {
            let row: Vec<f64> = a.wrench.iter().chain(&a.unmet).copied().collect();
            buffer.push(worker, s.t, &row)?;
        }
        if let Some(c) = &s.contact {
            self.contact_arrows(i, s.t, c)?;
        }
        self.keep_live()
    }

    fn event(&mut self, run: &str, t: f64, message: &str) -> Result<(), RecordError> {
        let (path, text) = (format!("events/{run}"), message.to_owned());
        self.worker()?.job(move |rec| {
            rec.set_duration_secs("sim_time", t);
            rec.log(path, &rerun::TextLog::new(text)).map_err(backend)
        })
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.hand_over()?;
        self.worker.take().ok_or_else(finished)?.finish()?;
        self.rec.flush_blocking().map_err(backend)
    }
}

/// A recorder dropped without [`Recorder::finish`] (a caller's early return) still keeps
/// what it was given: its thread finishes every stream before the stream is closed.
impl Drop for RerunRecorder {
    fn drop(&mut self) {
        if self.worker.is_some() {
            let _ = self.finish();
        }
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
    use super::worker::Series;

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
            let mut b = Series::new("x".into(), 1, true);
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
        let mut b = Series::new("x".into(), 2, true);
        for i in 0..=100 {
            let t = f64::from(i) * 0.1;
            // The first value is a straight line, the second bends at t = 5.
            b.add(t, &[t, if t < 5.0 { 0.0 } else { t - 5.0 }]);
        }
        b.release();
        assert_eq!(b.t.len(), 3, "{:?}", b.t);
        assert_eq!(b.t[1].to_bits(), 5f64.to_bits());
        // A component without a value throughout (no estimate) does not keep rows.
        let mut b = Series::new("x".into(), 2, true);
        for i in 0..=100 {
            b.add(f64::from(i), &[1.0, f64::NAN]);
        }
        b.release();
        assert_eq!(b.t.len(), 2);
    }

    /// A recording's chunks in stream order (decoded with rerun's own decoder), each with
    /// whether it belongs to the recording's store (not the blueprint's).
    fn chunks(rrd: &[u8]) -> Vec<(bool, re_chunk::Chunk)> {
        re_log_encoding::DecoderApp::decode_lazy(rrd)
            .filter_map(|msg| match msg.expect("decodes") {
                re_log_types::LogMsg::ArrowMsg(store, arrow) => Some((
                    store.is_recording(),
                    re_chunk::Chunk::from_arrow_msg(&arrow).expect("chunk"),
                )),
                _ => None,
            })
            .collect()
    }

    /// Rows per entity path in a recording's bytes.
    fn rows_by_entity(rrd: &[u8]) -> std::collections::BTreeMap<String, usize> {
        let mut rows = std::collections::BTreeMap::new();
        for (_, chunk) in chunks(rrd) {
            *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
        }
        rows
    }

    /// The samples of a shipped scene's first `secs` seconds.
    fn scene_samples(rel: &str, secs: f64) -> fathom_sim::MemoryRecorder {
        let path = format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("scene");
        let mut scene = fathom_scene::SceneSource::new(&path, text)
            .parse_with_files(|p| std::fs::read_to_string(p))
            .expect("scene");
        scene.simulation.duration = secs;
        let sc = fathom_sim::Plan::resolve(&scene).expect("plan");
        let mut mem = fathom_sim::MemoryRecorder::default();
        let stop = std::sync::atomic::AtomicBool::new(false);
        fathom_sim::run(&sc, &mut [&mut mem], &stop, &mut |_, _| {}).expect("run");
        mem
    }

    /// The samples of `scenes/demo.toml`'s first 3 s.
    fn demo_samples() -> fathom_sim::MemoryRecorder {
        scene_samples("scenes/demo.toml", 3.0)
    }

    /// The recording of `mem`'s samples, finished, as bytes.
    fn recorded(mem: &fathom_sim::MemoryRecorder) -> Vec<u8> {
        use fathom_sim::Recorder;
        let (mut rec, storage) = super::RerunRecorder::memory().expect("sink");
        rec.begin(mem.info.as_ref().expect("info")).expect("begin");
        for (r, s) in &mem.samples {
            rec.record(r, s).expect("record");
        }
        rec.finish().expect("finish");
        drop(rec);
        storage.drain_as_bytes().expect("bytes")
    }

    #[test]
    fn the_statics_are_sent_before_any_series() {
        // So that Rerun encodes them while the run goes on, not in the tail the run waits
        // for (docs/PERFORMANCE.md, "Recording overhead"). The trajectories are static but
        // drawn at the end.
        let bytes = recorded(&demo_samples());
        // The blueprint is its own store, sent at once.
        let order: Vec<(String, bool)> = chunks(&bytes)
            .into_iter()
            .filter(|(recording, _)| *recording)
            .map(|(_, c)| (c.entity_path().to_string(), c.is_static()))
            .filter(|(path, _)| !path.ends_with("/trajectory"))
            .collect();
        let first_series = order.iter().position(|(_, st)| !st).expect("series");
        assert!(
            order[..first_series]
                .iter()
                .any(|(p, _)| p.starts_with("/plots")),
            "{order:?}"
        );
        let late: Vec<&String> = order[first_series..]
            .iter()
            .filter(|(_, st)| *st)
            .map(|(p, _)| p)
            .collect();
        assert!(
            late.is_empty(),
            "static chunks after the first series: {late:?}"
        );
    }

    /// Every stream's last rows reach the file, the waves' and the allocation's too: a run
    /// shorter than one batch has all its rows in the tail that `finish` hands over.
    #[test]
    fn the_wave_and_allocation_series_keep_their_last_rows() {
        for (scene, entity, secs) in [
            (
                "scenes/missions/remus100_waves_depth.toml",
                "/plots/waves/elevation/pid",
                5.0,
            ),
            (
                "scenes/missions/bluerov2_station_current.toml",
                "/plots/station/force/dp",
                5.0,
            ),
        ] {
            let rows = rows_by_entity(&recorded(&scene_samples(scene, secs)));
            let n = rows.get(entity).copied().unwrap_or(0);
            assert!(n >= 2, "{scene}: {entity} has {n} rows: {rows:?}");
            if entity.contains("waves") {
                assert!(
                    rows.get("/world/sea").copied().unwrap_or(0) >= 5,
                    "{rows:?}"
                );
            }
        }
    }

    #[test]
    fn a_recorder_dropped_without_finish_keeps_what_it_was_given() {
        use fathom_sim::Recorder;
        let mem = demo_samples();
        let info = mem.info.clone().expect("info");
        let mut rows = Vec::new();
        for finish in [true, false] {
            let (mut rec, storage) = super::RerunRecorder::memory().expect("sink");
            rec.begin(&info).expect("begin");
            for (r, s) in &mem.samples {
                rec.record(r, s).expect("record");
            }
            if finish {
                rec.finish().expect("finish");
            }
            drop(rec);
            let mut got = rows_by_entity(&storage.drain_as_bytes().expect("bytes"));
            // The blueprint's entities are named afresh by each recording.
            got.retain(|k, _| k.starts_with("/plots") || k.starts_with("/world"));
            rows.push(got);
        }
        let n = mem.samples.len();
        let pose = format!("/world/{}/vehicle", info.runs[0]);
        assert_eq!(
            rows[0].get(&pose),
            Some(&(n + 1)),
            "the hull and every pose"
        );
        assert_eq!(rows[0], rows[1]);
    }

    #[test]
    fn a_live_viewer_gets_every_sample_before_the_run_ends() {
        use fathom_sim::Recorder;
        let mem = demo_samples();
        let info = mem.info.clone().expect("info");
        let run = info.runs[0].clone();
        let n = mem.samples.iter().filter(|(r, _)| *r == run).count();
        let z = format!("/plots/diving/z/{run}");
        let pose = format!("/world/{run}/vehicle");
        for live in [false, true] {
            let (mut rec, storage) = super::RerunRecorder::memory().expect("sink");
            if live {
                rec.live = Some(super::LiveFlush {
                    every: std::time::Duration::ZERO,
                    last: std::time::Instant::now(),
                });
            }
            rec.begin(&info).expect("begin");
            for (r, s) in &mem.samples {
                rec.record(r, s).expect("record");
            }
            // Not finished: what has reached the stream so far (the worker runs behind, so
            // wait for it; the entity's first row is its static style).
            let mut got = std::collections::BTreeMap::new();
            for _ in 0..if live { 300 } else { 30 } {
                std::thread::sleep(std::time::Duration::from_millis(10));
                let bytes = storage.drain_as_bytes().expect("bytes");
                for (k, v) in rows_by_entity(&bytes) {
                    *got.entry(k).or_insert(0) += v;
                }
                if got.get(&z) == Some(&(n + 1)) {
                    break;
                }
            }
            if live {
                // Each flush keeps the row its door holds, so every sample is drawn.
                assert_eq!(got.get(&z), Some(&(n + 1)), "{got:?}");
                assert_eq!(got.get(&pose), Some(&(n + 1)), "the hull and every pose");
            } else {
                assert_eq!(got.get(&z), Some(&1), "a file recording sends in batches");
            }
            rec.finish().expect("finish");
        }
    }
}
