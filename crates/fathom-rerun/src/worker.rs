//! The recorder's worker thread. Everything Rerun does for a run happens here: the static
//! entities and the blueprint, the swinging doors that drop what a plot would not show,
//! the attitude quaternions, the sensor rays and the Arrow columns. The simulation thread
//! only copies each sample's numbers into a row buffer ([`Rows`]) and hands full buffers
//! over, so its own work grows by little more than that copy; the rest shares the second
//! core (`docs/PERFORMANCE.md`, "Recording overhead").
//!
//! A run's numbers travel as *streams* ([`Stream`]): one per plane of each run (nine
//! values per row, [`PLANE_ROW`]), one for the vehicle's pose, one for the range sensors.
//! The worker splits each row into the entities the viewer draws. When a live viewer
//! watches, the recorder sends [`Message::Flush`] often enough that it never falls far
//! behind.

use std::sync::mpsc;

use fathom_sim::RecordError;
use fathom_sim::world::SensorGeometry;
use rerun::RecordingStream;

use crate::backend;
use crate::decimate::Door;
use crate::layout::{PLANE_SERIES, REFERENCE};

/// Rows per `send_columns` chunk, at most.
pub(crate) const BATCH: usize = 4096;

/// Rows the simulation thread buffers before it hands them over: small, so that at the
/// end of a run the worker has little left to do while the simulation waits for it.
const HAND_OVER: usize = 1024;

/// How far the drawn trajectory may pass from a pose it dropped, per axis (m).
const TRAJECTORY_TOLERANCE: f64 = 0.01;

/// v (steering) and theta (diving), which the seed paper does not plot, are kept on every
/// fourth sample (5 Hz at the default 20 Hz): both move on time scales of seconds, and
/// each row of a Rerun series costs the same whatever its value (docs/PERFORMANCE.md).
/// The CSV keeps them at the full rate.
const AUX_EVERY: u64 = 4;

/// The values of a plane row: `[x0 x1 x2 x_d2 y_ref u sigma e e_hat]`.
pub(crate) const PLANE_ROW: usize = 9;

/// Something to log on the worker, in order with the streams' rows (the statics at the
/// start, an event, contact arrows).
pub(crate) type Job = Box<dyn FnOnce(&RecordingStream) -> Result<(), RecordError> + Send>;

/// What the simulation thread sends the worker.
pub(crate) enum Message {
    /// A new stream; streams are numbered in the order they are declared.
    Declare(Box<dyn Stream>),
    /// Rows of one stream: their times and the values, row after row.
    Rows {
        stream: usize,
        t: Vec<f64>,
        v: Vec<f64>,
    },
    /// Log this.
    Job(Job),
    /// Send everything buffered now, the rows each door holds included (live viewing).
    Flush,
}

/// The simulation thread's side of a stream: rows of `width` values, handed to the worker
/// [`HAND_OVER`] at a time.
pub(crate) struct Rows {
    stream: usize,
    width: usize,
    t: Vec<f64>,
    v: Vec<f64>,
}

impl Rows {
    /// The values per row.
    pub(crate) fn width(&self) -> usize {
        self.width
    }

    /// Add the row `v` (`width` values) at `t`.
    pub(crate) fn push(&mut self, worker: &Worker, t: f64, v: &[f64]) -> Result<(), RecordError> {
        debug_assert_eq!(v.len(), self.width);
        self.t.push(t);
        self.v.extend_from_slice(v);
        if self.t.len() >= HAND_OVER {
            self.hand_over(worker)?;
        }
        Ok(())
    }

    /// Send the buffered rows to the worker.
    pub(crate) fn hand_over(&mut self, worker: &Worker) -> Result<(), RecordError> {
        if self.t.is_empty() {
            return Ok(());
        }
        worker.send(Message::Rows {
            stream: self.stream,
            t: std::mem::replace(&mut self.t, Vec::with_capacity(HAND_OVER)),
            v: std::mem::replace(&mut self.v, Vec::with_capacity(HAND_OVER * self.width)),
        })
    }
}

/// The worker thread (a bounded queue, so memory stays small when the simulation outruns
/// it). The first error is kept and reported by [`Worker::finish`].
pub(crate) struct Worker {
    tx: mpsc::SyncSender<Message>,
    handle: std::thread::JoinHandle<Result<(), RecordError>>,
    /// Streams declared so far.
    streams: usize,
}

impl Worker {
    pub(crate) fn spawn(rec: RecordingStream) -> Result<Self, RecordError> {
        let (tx, rx) = mpsc::sync_channel::<Message>(64);
        let handle = std::thread::Builder::new()
            .name("fathom-rerun".into())
            .spawn(move || work(&rec, rx))
            .map_err(|e| RecordError::Io {
                what: "Rerun recorder thread",
                source: e,
            })?;
        Ok(Self {
            tx,
            handle,
            streams: 0,
        })
    }

    pub(crate) fn send(&self, message: Message) -> Result<(), RecordError> {
        self.tx.send(message).map_err(|_| RecordError::Backend {
            what: "Rerun recording",
            source: "the recorder thread stopped".into(),
        })
    }

    /// Log `job` on the worker, after everything sent before it.
    pub(crate) fn job(
        &self,
        job: impl FnOnce(&RecordingStream) -> Result<(), RecordError> + Send + 'static,
    ) -> Result<(), RecordError> {
        self.send(Message::Job(Box::new(job)))
    }

    /// Declare `stream` to the worker; its rows are buffered in what this returns.
    pub(crate) fn declare(&mut self, stream: Box<dyn Stream>) -> Result<Rows, RecordError> {
        let width = stream.width();
        self.send(Message::Declare(stream))?;
        self.streams += 1;
        Ok(Rows {
            stream: self.streams - 1,
            width,
            t: Vec::with_capacity(HAND_OVER),
            v: Vec::with_capacity(HAND_OVER * width),
        })
    }

    /// Finish every stream (each door's held row, the trajectories) and wait for the worker.
    pub(crate) fn finish(self) -> Result<(), RecordError> {
        drop(self.tx);
        self.handle.join().map_err(|_| RecordError::Backend {
            what: "Rerun recording",
            source: "the recorder thread panicked".into(),
        })?
    }
}

/// The worker's loop: until the simulation side hangs up, then every stream is finished.
fn work(rec: &RecordingStream, rx: mpsc::Receiver<Message>) -> Result<(), RecordError> {
    let mut streams: Vec<Box<dyn Stream>> = Vec::new();
    let mut first = Ok(());
    let mut keep = |r: Result<(), RecordError>| {
        if let (Err(e), true) = (r, first.is_ok()) {
            first = Err(e);
        }
    };
    for message in rx {
        match message {
            Message::Declare(s) => streams.push(s),
            Message::Rows { stream, t, v } => keep(rows(streams[stream].as_mut(), rec, &t, &v)),
            Message::Job(job) => keep(job(rec)),
            Message::Flush => {
                for s in &mut streams {
                    keep(s.flush(rec));
                }
            }
        }
    }
    for s in &mut streams {
        keep(s.finish(rec));
    }
    first
}

/// One entity's scalars, sent as columns: `width` values per row (a row of two draws two
/// lines in one view, as `[z, z_d]` and `[e, e_hat]` do).
///
/// A plot series passes through a swinging door ([`Door`]): a row on the straight line
/// between its neighbours, to a ten-thousandth of the series' range, is dropped, so a
/// constant run costs its two ends and a step or a fin reaching its limit is kept; the
/// line drawn differs from the full series by at most that tolerance. The range sensors'
/// series keep every row.
pub(crate) struct Series {
    path: String,
    width: usize,
    pub(crate) t: Vec<f64>,
    pub(crate) v: Vec<f64>,
    door: Option<Door>,
}

impl Series {
    pub(crate) fn new(path: String, width: usize, decimate: bool) -> Self {
        Self {
            path,
            width,
            t: Vec::new(),
            v: Vec::new(),
            door: (decimate && width <= crate::decimate::MAX_WIDTH).then(|| Door::new(width)),
        }
    }

    /// Add a row, `v[..width]` at `t`: through the door when there is one.
    pub(crate) fn add(&mut self, t: f64, v: &[f64]) {
        let Self {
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

    /// Keep the row the door holds (the end of the series, or a live flush).
    pub(crate) fn release(&mut self) {
        let Self {
            t: ts, v: vs, door, ..
        } = self;
        if let Some(d) = door {
            d.finish(&mut |t, v| {
                ts.push(t);
                vs.extend_from_slice(v);
            });
        }
    }

    /// Send the rows kept once there are [`BATCH`] of them: each chunk has a fixed cost in
    /// Rerun's file writer (sending every series each 4096 rows offered doubled the
    /// writer's share of a recorded run's profile), so fewer and fuller is cheaper.
    pub(crate) fn send_full(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        if self.t.len() >= BATCH {
            self.send(rec)?;
        }
        Ok(())
    }

    /// Send the rows kept as columns on `sim_time`.
    fn send(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        if self.t.is_empty() {
            return Ok(());
        }
        let rows = self.t.len();
        let times = rerun::TimeColumn::new_duration_secs("sim_time", self.t.drain(..));
        let columns = rerun::Scalars::new(self.v.drain(..))
            .columns(std::iter::repeat_n(self.width, rows))
            .map_err(backend)?;
        rec.send_columns(self.path.as_str(), [times], columns)
            .map_err(backend)
    }

    /// Keep the held row and send what is buffered.
    pub(crate) fn finish(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.release();
        self.send(rec)
    }
}

/// A stream of rows and the entities it feeds.
pub(crate) trait Stream: Send {
    /// The values per row.
    fn width(&self) -> usize;

    /// One row at `t`.
    fn row(&mut self, rec: &RecordingStream, t: f64, v: &[f64]) -> Result<(), RecordError>;

    /// Send what is buffered, each door's held row included.
    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError>;

    /// The end of the run.
    fn finish(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.flush(rec)
    }
}

/// Rows `t` and `v` (row after row) of `stream`.
fn rows(
    stream: &mut dyn Stream,
    rec: &RecordingStream,
    t: &[f64],
    v: &[f64],
) -> Result<(), RecordError> {
    let width = stream.width();
    t.iter()
        .zip(v.chunks_exact(width))
        .try_for_each(|(&t, row)| stream.row(rec, t, row))
}

/// One plane of one run: each row `[x0 x1 x2 x_d2 y_ref u sigma e e_hat]` feeds seven
/// series (`plane_paths`): x0, x1, `[x2, x2_d]`, the raw reference (for the first run only:
/// it is the same for all), u, sigma, `[e, e_hat]`.
pub(crate) struct PlaneStream {
    /// The series, `None` where this run does not log one (the raw reference).
    series: [Option<Series>; PLANE_SERIES],
    /// The series the paper does not plot (v, theta), kept every [`AUX_EVERY`] rows.
    aux: usize,
    rows: u64,
}

impl PlaneStream {
    /// The stream of the series at `paths` (path and values per row); `aux` is the state
    /// kept at a quarter of the rate, `reference` whether this run logs the raw reference.
    pub(crate) fn new(paths: [(String, usize); PLANE_SERIES], aux: usize, reference: bool) -> Self {
        let mut series: [Option<Series>; PLANE_SERIES] = Default::default();
        for (k, (path, width)) in paths.into_iter().enumerate() {
            if k != REFERENCE || reference {
                series[k] = Some(Series::new(path, width, true));
            }
        }
        Self {
            series,
            aux,
            rows: 0,
        }
    }
}

impl Stream for PlaneStream {
    fn width(&self) -> usize {
        PLANE_ROW
    }

    fn row(&mut self, rec: &RecordingStream, t: f64, r: &[f64]) -> Result<(), RecordError> {
        let keep_aux = self.rows.is_multiple_of(AUX_EVERY);
        self.rows += 1;
        let values: [[f64; 2]; PLANE_SERIES] = [
            [r[0], 0.0],
            [r[1], 0.0],
            [r[2], r[3]],
            [r[4], 0.0],
            [r[5], 0.0],
            [r[6], 0.0],
            [r[7], r[8]],
        ];
        for (k, (s, v)) in self.series.iter_mut().zip(values).enumerate() {
            // A row whose first value is not finite (no sigma under PID) is not drawn; a
            // later one may be NaN (no estimate), which draws nothing.
            if let Some(s) = s
                && (k != self.aux || keep_aux)
                && v[0].is_finite()
            {
                s.add(t, &v);
                s.send_full(rec)?;
            }
        }
        Ok(())
    }

    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.series
            .iter_mut()
            .flatten()
            .try_for_each(|s| s.finish(rec))
    }
}

/// The vehicle's pose: rows `[x y z phi theta psi]` become `Transform3D` columns of
/// `world/<run>/vehicle`, and the path travelled, through a door of
/// [`TRAJECTORY_TOLERANCE`], a line strip logged at the end.
pub(crate) struct PoseStream {
    run: String,
    colour: [u8; 3],
    t: Vec<f64>,
    translation: Vec<[f32; 3]>,
    quaternion: Vec<rerun::Quaternion>,
    door: Door,
    trajectory: Vec<[f32; 3]>,
}

impl PoseStream {
    pub(crate) fn new(run: String, colour: [u8; 3]) -> Self {
        Self {
            run,
            colour,
            t: Vec::new(),
            translation: Vec::new(),
            quaternion: Vec::new(),
            door: Door::absolute(3, TRAJECTORY_TOLERANCE),
            trajectory: Vec::new(),
        }
    }

    /// Send the buffered poses as `Transform3D` columns.
    fn send(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        if self.t.is_empty() {
            return Ok(());
        }
        let times = rerun::TimeColumn::new_duration_secs("sim_time", std::mem::take(&mut self.t));
        let columns = rerun::Transform3D::update_fields()
            .with_many_translation(std::mem::take(&mut self.translation))
            .with_many_quaternion(std::mem::take(&mut self.quaternion))
            .columns_of_unit_batches()
            .map_err(backend)?;
        rec.send_columns(format!("world/{}/vehicle", self.run), [times], columns)
            .map_err(backend)
    }

    /// The path travelled, as one line strip.
    fn trajectory(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        let path = &mut self.trajectory;
        self.door.finish(&mut |_, p| {
            path.push([p[0] as f32, p[1] as f32, p[2] as f32]);
        });
        if self.trajectory.is_empty() {
            return Ok(());
        }
        let [r, g, b] = self.colour;
        rec.log_static(
            format!("world/{}/trajectory", self.run),
            &rerun::LineStrips3D::new([std::mem::take(&mut self.trajectory)])
                .with_colors([rerun::Color::from_rgb(r, g, b)]),
        )
        .map_err(backend)
    }
}

impl Stream for PoseStream {
    fn width(&self) -> usize {
        6
    }

    fn row(&mut self, rec: &RecordingStream, t: f64, eta: &[f64]) -> Result<(), RecordError> {
        let &[x, y, z, phi, theta, psi] = eta else {
            unreachable!("a pose row has six values")
        };
        // Scalar first: [eta eps1 eps2 eps3].
        let q = fathom_model::kinematics::quaternion::from_euler(phi, theta, psi);
        self.t.push(t);
        self.translation.push([x as f32, y as f32, z as f32]);
        self.quaternion.push(rerun::Quaternion::from_xyzw([
            q[1] as f32,
            q[2] as f32,
            q[3] as f32,
            q[0] as f32,
        ]));
        let path = &mut self.trajectory;
        self.door.offer(t, &[x, y, z], &mut |_, p| {
            path.push([p[0] as f32, p[1] as f32, p[2] as f32]);
        });
        if self.t.len() >= BATCH {
            self.send(rec)?;
        }
        Ok(())
    }

    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.send(rec)
    }

    fn finish(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.send(rec)?;
        self.trajectory(rec)
    }
}

/// The range sensors of one run: each row holds the range of every beam, sensors in
/// scene order (NaN or infinite: no return). Each sensor is a series of its beams (a row is
/// kept if any beam returned) and rays under `world/<run>/vehicle/sensors/<name>`, in the
/// body frame so the vehicle's transform places them; a beam with no return is drawn to
/// its maximum range, dimmed.
pub(crate) struct RangeStream {
    run: String,
    sensors: Vec<SensorGeometry>,
    series: Vec<Series>,
}

impl RangeStream {
    pub(crate) fn new(run: String, sensors: Vec<SensorGeometry>) -> Self {
        let series = sensors
            .iter()
            .map(|c| {
                let path = format!("plots/sensors/{}/{run}", c.name);
                Series::new(path, c.directions.len(), false)
            })
            .collect();
        Self {
            run,
            sensors,
            series,
        }
    }
}

impl Stream for RangeStream {
    fn width(&self) -> usize {
        self.sensors.iter().map(|s| s.directions.len()).sum()
    }

    fn row(&mut self, rec: &RecordingStream, t: f64, ranges: &[f64]) -> Result<(), RecordError> {
        rec.set_duration_secs("sim_time", t);
        let mut k = 0;
        for (sensor, series) in self.sensors.iter().zip(&mut self.series) {
            let n = sensor.directions.len();
            let ranges = &ranges[k..k + n];
            k += n;
            let finite: Vec<f64> = ranges
                .iter()
                .map(|r| if r.is_finite() { *r } else { f64::NAN })
                .collect();
            if finite.iter().any(|r| r.is_finite()) {
                series.add(t, &finite);
                series.send_full(rec)?;
            }
            rec.log(
                format!("world/{}/vehicle/sensors/{}", self.run, sensor.name),
                &rays(sensor, ranges),
            )
            .map_err(backend)?;
        }
        Ok(())
    }

    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.series.iter_mut().try_for_each(|s| s.send(rec))
    }
}

/// A sensor's beams drawn from its origin to their ranges.
fn rays(sensor: &SensorGeometry, ranges: &[f64]) -> rerun::LineStrips3D {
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
    rerun::LineStrips3D::new(strips).with_colors(colours)
}
