//! The Rerun recorder: a fathom run as a `.rrd` recording, viewable offline with the
//! matching viewer (`pip install rerun-sdk==0.36.3`, then `rerun out.rrd`).
//!
//! Entity tree (all on the `sim_time` timeline, in seconds, and `step`):
//! - `world` (static `ViewCoordinates::FRD`: NED is x forward/north, y right/east, z down)
//! - `world/<controller>/vehicle`: `Transform3D` of the body (NED position, attitude) and,
//!   static, the hull mesh (a body of revolution of the vehicle's length and diameter)
//! - `world/<controller>/trajectory`: the path travelled (a line strip, logged at the end)
//! - `plots/<plane>/<quantity>/<controller>` for plane `steering` (v, r, psi, delta_r,
//!   sigma) and `diving` (q, theta, z, delta_s, sigma); the output's prefiltered reference
//!   beside it as `plots/<plane>/<psi|z>/<controller>_desired`, the raw reference as
//!   `plots/<plane>/<psi|z>/reference`, and `plots/<plane>/uncertainty/<controller>_e` and
//!   `_e_hat`, so each view compares the controllers. Angles in rad, depth in m.
//! - `events/<controller>`: text log of events (a run that stopped early and why).
//!
//! This is the only library crate that names rerun; f64 becomes f32 here.

use std::collections::BTreeMap;
use std::path::Path;

use fathom_sim::{PlaneSample, RecordError, Recorder, RunInfo, Sample};
use rerun::RecordingStream;

/// Buffered `(sim_time, step, value)` columns of one scalar series.
type SeriesBuffer = (Vec<f64>, Vec<i64>, Vec<f64>);

/// Scalars per entity path sent in one column batch.
const BATCH: usize = 4096;

/// Records a run into a Rerun stream (a file, or memory for tests).
pub struct RerunRecorder {
    rec: RecordingStream,
    /// Scalars buffered per entity path `(sim_time, step, value)`, sent as columns: one
    /// `send_columns` per path and batch instead of one `log` per value.
    series: BTreeMap<String, SeriesBuffer>,
    now: (f64, i64),
    trajectories: BTreeMap<String, Vec<[f32; 3]>>,
    linear: bool,
    last_traj_t: BTreeMap<String, f64>,
}

fn backend(e: impl std::error::Error + Send + Sync + 'static) -> RecordError {
    RecordError::Backend {
        what: "Rerun recording",
        source: Box::new(e),
    }
}

/// Quantities per plane: entity names for x[0], x[1], x[2], and the fin.
fn names(plane: &str) -> ([&'static str; 3], &'static str) {
    if plane == "steering" {
        (["v", "r", "psi"], "delta_r")
    } else {
        (["q", "theta", "z"], "delta_s")
    }
}

impl RerunRecorder {
    /// Stream into the file `path` (the caller renames it into place when the run is done).
    pub fn to_file(path: &Path) -> Result<Self, RecordError> {
        let rec = rerun::RecordingStreamBuilder::new("fathom")
            .save(path)
            .map_err(backend)?;
        Ok(Self::with_stream(rec))
    }

    /// Record into memory; `storage.drain_as_bytes()` gives the `.rrd` bytes.
    pub fn memory() -> Result<(Self, rerun::sink::MemorySinkStorage), RecordError> {
        let (rec, storage) = rerun::RecordingStreamBuilder::new("fathom")
            .memory()
            .map_err(backend)?;
        Ok((Self::with_stream(rec), storage))
    }

    fn with_stream(rec: RecordingStream) -> Self {
        Self {
            rec,
            series: BTreeMap::new(),
            now: (0.0, 0),
            trajectories: BTreeMap::new(),
            linear: true,
            last_traj_t: BTreeMap::new(),
        }
    }

    fn scalar(&mut self, path: &str, v: f64) -> Result<(), RecordError> {
        if v.is_finite() {
            let (t, step) = self.now;
            let buf = self.series.entry(path.to_owned()).or_default();
            buf.0.push(t);
            buf.1.push(step);
            buf.2.push(v);
            if buf.2.len() >= BATCH {
                self.flush_series(Some(path))?;
            }
        }
        Ok(())
    }

    /// Send the buffered scalars of `only` (or of every path) as columns.
    fn flush_series(&mut self, only: Option<&str>) -> Result<(), RecordError> {
        for (path, (t, step, v)) in self.series.iter_mut() {
            if v.is_empty() || only.is_some_and(|o| o != path) {
                continue;
            }
            let times = rerun::TimeColumn::new_duration_secs("sim_time", t.drain(..));
            let steps = rerun::TimeColumn::new_sequence("step", step.drain(..));
            let columns = rerun::Scalars::new(v.drain(..))
                .columns_of_unit_batches()
                .map_err(backend)?;
            self.rec
                .send_columns(path.as_str(), [times, steps], columns)
                .map_err(backend)?;
        }
        Ok(())
    }

    fn plane(&mut self, plane: &str, run: &str, p: &PlaneSample) -> Result<(), RecordError> {
        let (states, fin) = names(plane);
        for (name, v) in states.iter().zip(p.x) {
            self.scalar(&format!("plots/{plane}/{name}/{run}"), v)?;
        }
        let out = states[2];
        self.scalar(&format!("plots/{plane}/{out}/{run}_desired"), p.x_d[2])?;
        self.scalar(&format!("plots/{plane}/{out}/reference"), p.y_ref)?;
        self.scalar(&format!("plots/{plane}/{fin}/{run}"), p.u)?;
        self.scalar(&format!("plots/{plane}/sigma/{run}"), p.sigma)?;
        self.scalar(&format!("plots/{plane}/uncertainty/{run}_e"), p.e)?;
        self.scalar(&format!("plots/{plane}/uncertainty/{run}_e_hat"), p.e_hat)?;
        Ok(())
    }
}

/// A body of revolution along x: elliptic nose (first 20 %), cylinder, conical tail (last
/// 30 %) down to 15 % of the radius. Vertices in body axes (x forward, y starboard, z down).
pub fn hull_mesh(length: f64, diameter: f64) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    const STATIONS: usize = 24;
    const SIDES: usize = 16;
    let r0 = diameter / 2.0;
    let radius = |s: f64| -> f64 {
        // s in [0, 1] from the tail to the nose.
        if s > 0.8 {
            let u = (s - 0.8) / 0.2;
            r0 * (1.0 - u * u).max(0.0).sqrt()
        } else if s < 0.3 {
            r0 * (0.15 + 0.85 * s / 0.3)
        } else {
            r0
        }
    };
    let mut vertices = Vec::new();
    for i in 0..=STATIONS {
        let s = i as f64 / STATIONS as f64;
        let x = (s - 0.5) * length;
        let r = radius(s);
        for j in 0..SIDES {
            let a = 2.0 * std::f64::consts::PI * j as f64 / SIDES as f64;
            vertices.push([x as f32, (r * a.cos()) as f32, (r * a.sin()) as f32]);
        }
    }
    let mut triangles = Vec::new();
    for i in 0..STATIONS {
        for j in 0..SIDES {
            let a = (i * SIDES + j) as u32;
            let b = (i * SIDES + (j + 1) % SIDES) as u32;
            let c = a + SIDES as u32;
            let d = b + SIDES as u32;
            triangles.push([a, c, b]);
            triangles.push([b, c, d]);
        }
    }
    (vertices, triangles)
}

impl Recorder for RerunRecorder {
    fn begin(&mut self, info: &RunInfo) -> Result<(), RecordError> {
        self.linear = info.linear;
        // A linear plane model has no pose: no 3D view for it.
        if !info.linear {
            self.rec
                .log_static("world", &rerun::ViewCoordinates::FRD())
                .map_err(backend)?;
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
                let (v, t) = hull_mesh(info.hull.0, info.hull.1);
                self.rec
                    .log_static(
                        format!("world/{run}/vehicle"),
                        &rerun::Mesh3D::new(v)
                            .with_triangle_indices(t)
                            .with_albedo_factor(albedo),
                    )
                    .map_err(backend)?;
            }
            for plane in ["steering", "diving"] {
                if (plane == "steering" && !info.steering) || (plane == "diving" && !info.diving) {
                    continue;
                }
                let (states, fin) = names(plane);
                let out = states[2];
                let mut series: Vec<(String, String, [u8; 3])> = states
                    .iter()
                    .chain(&[fin, "sigma"])
                    .map(|q| {
                        (
                            format!("plots/{plane}/{q}/{run}"),
                            format!("{q} {run}"),
                            [r, g, b],
                        )
                    })
                    .collect();
                let light = [r / 2 + 127, g / 2 + 127, b / 2 + 127];
                series.push((
                    format!("plots/{plane}/{out}/{run}_desired"),
                    format!("{out}_d {run}"),
                    light,
                ));
                series.push((
                    format!("plots/{plane}/uncertainty/{run}_e"),
                    format!("e {run}"),
                    [r, g, b],
                ));
                series.push((
                    format!("plots/{plane}/uncertainty/{run}_e_hat"),
                    format!("e_hat {run}"),
                    light,
                ));
                if i == 0 {
                    series.push((
                        format!("plots/{plane}/{out}/reference"),
                        format!("{out} reference"),
                        [200, 200, 200],
                    ));
                }
                for (path, label, [r, g, b]) in series {
                    self.rec
                        .log_static(
                            path,
                            &rerun::SeriesLines::new()
                                .with_names([label])
                                .with_colors([rerun::Color::from_rgb(r, g, b)]),
                        )
                        .map_err(backend)?;
                }
            }
        }
        Ok(())
    }

    fn record(&mut self, run: &str, s: &Sample) -> Result<(), RecordError> {
        self.now = (s.t, s.step as i64);
        self.rec.set_duration_secs("sim_time", s.t);
        self.rec.set_time_sequence("step", s.step as i64);
        if let Some(p) = &s.steering {
            self.plane("steering", run, p)?;
        }
        if let Some(p) = &s.diving {
            self.plane("diving", run, p)?;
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
            self.rec
                .log(
                    format!("world/{run}/vehicle"),
                    &rerun::Transform3D::from_translation_rotation(
                        pos,
                        rerun::Quaternion::from_xyzw([qx as f32, qy as f32, qz as f32, qw as f32]),
                    ),
                )
                .map_err(backend)?;
            // Keep a point every 0.5 s for the trajectory.
            let last = self
                .last_traj_t
                .entry(run.to_owned())
                .or_insert(f64::NEG_INFINITY);
            if s.t - *last >= 0.5 {
                *last = s.t;
                self.trajectories
                    .entry(run.to_owned())
                    .or_default()
                    .push(pos);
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
        self.flush_series(None)?;
        for (run, points) in &self.trajectories {
            self.rec
                .log_static(
                    format!("world/{run}/trajectory"),
                    &rerun::LineStrips3D::new([points.clone()]),
                )
                .map_err(backend)?;
        }
        self.rec.flush_blocking().map_err(backend)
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
