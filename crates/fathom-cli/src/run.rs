//! `fathom run` and `fathom scenes`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::Args;
use fathom_model::Plane;
use fathom_rerun::RerunRecorder;
use fathom_scene::{Scene, SceneSource};
use fathom_sim::{CsvRecorder, Plan, Recorder, RunMetrics, SimError};

use crate::failure::{Failure, bad_input};
use fathom::output::OutputSet;

/// Run a scene file: simulate, record, and summarise.
#[derive(Debug, Args)]
#[command(after_help = "The recording opens with the matching viewer: \
    pip install rerun-sdk==0.36.3, then rerun FILE.rrd. Files are written under a temporary \
    name and moved into place when complete; a run that stops early (divergence, Ctrl-C) \
    keeps what it simulated in FILE.partial.rrd (and .partial.csv) and exits 1.\n\n\
    Examples:\n  fathom run scenes/demo.toml\n  \
    fathom run scenes/paper/diving_disturbance_40.toml -o diving.rrd --metrics diving.json\n  \
    fathom run scenes/demo.toml --duration 30 --csv demo.csv --quiet\n  \
    fathom run scenes/paper/diving_disturbance_40.toml --plots docs/img\n  \
    fathom run scenes/paper/diving_nominal.toml --controllers ude-smc,ude-smc-eq39 --plots docs/img\n  \
    fathom run scenes/demo.toml --spawn --realtime        (watch it live, at wall-clock pace)\n  \
    fathom run scenes/demo.toml --connect --realtime 10   (a running viewer, ten times faster)")]
pub struct RunArgs {
    /// The scene file (TOML); `fathom scenes` lists the shipped ones.
    scene: PathBuf,
    /// Rerun recording to write (default: the scene's output.recording).
    #[arg(short = 'o', long)]
    output: Option<PathBuf>,
    /// CSV of the logged signals (default: the scene's output.csv).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Metrics JSON (default: the scene's output.metrics).
    #[arg(long)]
    metrics: Option<PathBuf>,
    /// Simulated duration (s), overriding the scene's.
    #[arg(long)]
    duration: Option<f64>,
    /// Run only these controller sets (their names in the scene), comma-separated; default
    /// all.
    #[arg(long, value_delimiter = ',')]
    controllers: Vec<String>,
    /// No progress bar and no summary.
    #[arg(long)]
    quiet: bool,
    /// Write SVG figures (output and reference, fin, sigma, e and e_hat per plane) here.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Stream the run to a running Rerun viewer at this gRPC URL (with or without a file).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = fathom_rerun::DEFAULT_URL, conflicts_with = "spawn")]
    connect: Option<String>,
    /// Start the Rerun viewer from PATH and stream the run to it.
    #[arg(long)]
    spawn: bool,
    /// Pace the simulation to the wall clock: FACTOR simulated seconds per second (1 by
    /// default; 10 runs ten times faster than real time).
    #[arg(long, value_name = "FACTOR", num_args = 0..=1, default_missing_value = "1.0")]
    realtime: Option<f64>,
}

impl RunArgs {
    /// The live viewer to stream to, if any.
    fn live(&self) -> Option<fathom_rerun::Live> {
        match (&self.connect, self.spawn) {
            (Some(url), _) => Some(fathom_rerun::Live::Connect(url.clone())),
            (None, true) => Some(fathom_rerun::Live::Spawn),
            (None, false) => None,
        }
    }
}

/// Holds each step back until the wall clock has caught up with `factor` times its
/// simulated time (each controller set starts its own clock).
struct Pace {
    factor: f64,
    set: usize,
    start: Instant,
}

impl Pace {
    fn new(factor: f64) -> Self {
        Self {
            factor,
            set: 0,
            start: Instant::now(),
        }
    }
    fn wait(&mut self, set: usize, t: f64) {
        if set != self.set {
            self.set = set;
            self.start = Instant::now();
        }
        let due = std::time::Duration::from_secs_f64(t / self.factor);
        if let Some(ahead) = due.checked_sub(self.start.elapsed()) {
            std::thread::sleep(ahead);
        }
    }
}

/// Read and validate a scene; errors point at file, line and key (exit code 2).
pub fn load_scene(path: &Path) -> Result<(SceneSource, Scene), Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        bad_input(format!(
            "cannot read the scene file {}: {e}",
            path.display()
        ))
    })?;
    let source = SceneSource::new(path, text);
    // The files a scene names (a seabed grid) are read here, relative to the scene.
    let scene = source
        .parse_with_files(|p| std::fs::read_to_string(p))
        .map_err(Failure::input)?;
    Ok((source, scene))
}

/// Build a plan, mapping errors that name a scene key back to the file.
pub fn build(source: &SceneSource, scene: &Scene) -> Result<Plan, Failure> {
    Plan::resolve(scene).map_err(|e| sim_to_failure(source, e))
}

fn sim_to_failure(source: &SceneSource, e: SimError) -> Failure {
    match e.locate_in(source) {
        Ok(scene_error) => Failure::input(scene_error),
        Err(other) => Failure::run(other),
    }
}

fn human_bytes(n: u64) -> String {
    if n >= 1 << 20 {
        format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64)
    } else {
        format!("{:.1} KiB", n as f64 / 1024.0)
    }
}

fn summary_line(m: &RunMetrics) -> String {
    let mut parts = vec![format!("{:<10}", m.controller)];
    for plane in Plane::ALL {
        if let Some(p) = m.plane(plane) {
            let (unit, scale) = plane.display_unit();
            parts.push(format!(
                "{} RMS error {:.4} {unit} (settled {:.4}), max {:.4} {unit} (settled {:.4}), fin TV {:.3} rad, saturated {:.1} s",
                plane.output_label(),
                p.rms_error_whole * scale,
                p.rms_error_settled * scale,
                p.max_error_whole * scale,
                p.max_error_settled * scale,
                p.control_total_variation,
                p.time_saturated
            ));
        }
    }
    if let Some(c) = m.cross_track {
        parts.push(format!(
            "cross-track RMS {:.2} m, max {:.2} m",
            c.rms, c.max
        ));
    }
    if let Some(s) = m.station {
        parts.push(format!(
            "station RMS {:.3} m (max {:.3} m), depth RMS {:.4} m, heading RMS {:.2} deg, \
             unmet force max {:.1} N and moment max {:.2} N m ({:.1} s short by over 1 %)",
            s.rms_horizontal,
            s.max_horizontal,
            s.rms_depth,
            s.rms_heading_deg,
            s.unmet_force_max,
            s.unmet_moment_max,
            s.unmet_secs
        ));
    }
    if let Some(c) = m.collisions.first() {
        parts.push(format!(
            "{} contact(s), the first with `{}` at t = {:.2} s",
            m.collisions.len(),
            c.object,
            c.t
        ));
    }
    parts.join("  ")
}

/// The scene of `fathom run`, with the command line's overrides.
fn scene_for_run(args: &RunArgs) -> Result<(SceneSource, Scene), Failure> {
    let (source, mut scene) = load_scene(&args.scene)?;
    if !args.controllers.is_empty() {
        check_controller_names(&scene, &args.controllers, &args.scene)?;
        scene
            .controllers
            .retain(|c| args.controllers.contains(&c.name));
    }
    Ok((source, scene))
}

/// That every name in `wanted` is a controller set of `scene` (read from `path`), for
/// `--controllers`.
pub(crate) fn check_controller_names(
    scene: &Scene,
    wanted: &[String],
    path: &Path,
) -> Result<(), Failure> {
    let names: Vec<&str> = scene.controllers.iter().map(|c| c.name.as_str()).collect();
    match wanted.iter().find(|c| !names.contains(&c.as_str())) {
        Some(c) => Err(bad_input(format!(
            "--controllers: the scene {} has no controller set `{c}`; it has {}",
            path.display(),
            names.join(", ")
        ))),
        None => Ok(()),
    }
}

/// The recorders of `fathom run`, each writing into its file of the output set.
struct Recorders {
    rerun: Option<RerunRecorder>,
    csv: Option<CsvRecorder<std::io::BufWriter<std::fs::File>>>,
    memory: Option<fathom_sim::MemoryRecorder>,
}

impl Recorders {
    /// Open the recording and the CSV at their reserved temporary paths.
    fn open(
        rrd: Option<&Path>,
        live: Option<&fathom_rerun::Live>,
        csv: Option<&Path>,
        plots: bool,
    ) -> Result<Self, Failure> {
        let rerun = match (rrd, live) {
            (None, None) => None,
            (file, live) => Some(RerunRecorder::to_sinks(file, live).map_err(Failure::input)?),
        };
        let csv = match csv {
            Some(tmp) => {
                let file = std::fs::File::create(tmp).map_err(|e| {
                    Failure::run(anyhow::anyhow!("cannot create {}: {e}", tmp.display()))
                })?;
                Some(CsvRecorder::new(std::io::BufWriter::new(file)))
            }
            None => None,
        };
        let memory = plots.then(fathom_sim::MemoryRecorder::default);
        Ok(Self { rerun, csv, memory })
    }

    fn all(&mut self) -> Vec<&mut dyn Recorder> {
        let mut recs: Vec<&mut dyn Recorder> = Vec::new();
        if let Some(m) = self.memory.as_mut() {
            recs.push(m);
        }
        if let Some(r) = self.rerun.as_mut() {
            recs.push(r);
        }
        if let Some(r) = self.csv.as_mut() {
            recs.push(r);
        }
        recs
    }
}

fn progress_bar(args: &RunArgs, scene: &Scene) -> indicatif::ProgressBar {
    if args.quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(1);
    b.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent}% ({eta})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b.set_message(scene.name.clone());
    b
}

/// Ctrl-C sets the flag; the runner (and a sweep, between chunks) polls it and stops
/// cleanly.
pub(crate) fn stop_on_ctrl_c() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    // A second Ctrl-C while finishing would be ignored; that is acceptable.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    stop
}

/// Run `fathom run`.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    let (source, scene) = scene_for_run(args)?;
    let mut plan = build(&source, &scene)?;
    if let Some(d) = args.duration {
        plan = plan.with_duration(d).map_err(|e| match e {
            SimError::Scene { message, .. } => bad_input(format!("--duration: {message}")),
            other => Failure::run(other),
        })?;
    }
    // Every output is reserved (checked) before anything is written.
    let mut outputs = OutputSet::new();
    let mut reserve = |arg: &Option<PathBuf>, scene: &Option<PathBuf>| {
        arg.as_ref()
            .or(scene.as_ref())
            .map(|p| outputs.add(p))
            .transpose()
            .map_err(Failure::input)
    };
    let rrd_tmp = reserve(&args.output, &scene.output.recording)?;
    let csv_tmp = reserve(&args.csv, &scene.output.csv)?;
    let metrics_tmp = reserve(&args.metrics, &scene.output.metrics)?;
    if let Some(f) = args.realtime
        && !(f.is_finite() && f > 0.0)
    {
        return Err(bad_input(format!(
            "--realtime must be a factor > 0, got {f}"
        )));
    }
    let live = args.live();
    let mut recorders = Recorders::open(
        rrd_tmp.as_deref(),
        live.as_ref(),
        csv_tmp.as_deref(),
        args.plots.is_some(),
    )?;
    let stop = stop_on_ctrl_c();
    let bar = progress_bar(args, &scene);
    let started = Instant::now();
    let mut pace = args.realtime.map(Pace::new);
    let outcome = fathom_sim::run_paced(
        &plan,
        &mut recorders.all(),
        &stop,
        &mut |done, total| {
            bar.set_length(total.max(1));
            bar.set_position(done);
        },
        &mut |set, t| {
            if let Some(p) = pace.as_mut() {
                p.wait(set, t);
            }
        },
    );
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let memory = recorders.memory.take();
    drop(recorders); // closes the files
    let outcome = outcome.map_err(|e| sim_to_failure(&source, e))?;
    let complete = outcome.failures.is_empty();
    if let Some(tmp) = &metrics_tmp {
        let text =
            serde_json::to_string_pretty(&outcome.document(&plan)).map_err(Failure::run)? + "\n";
        std::fs::write(tmp, text)
            .map_err(|e| Failure::run(anyhow::anyhow!("cannot write {}: {e}", tmp.display())))?;
    }
    if let (Some(dir), Some(mem)) = (&args.plots, &memory) {
        crate::figures::write(&mut outputs, dir, &scene.name, mem).map_err(Failure::run)?;
    }
    let written = outputs.commit(complete).map_err(Failure::run)?;
    if !args.quiet {
        summarise(&scene, wall, &written, &outcome.metrics);
    }
    match outcome.failures.into_iter().next() {
        None => Ok(()),
        Some(f) => Err(Failure::run(f)),
    }
}

fn summarise(scene: &Scene, wall: f64, written: &[PathBuf], metrics: &[RunMetrics]) {
    let files: Vec<String> = written
        .iter()
        .map(|p| {
            let size = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
            format!("{} ({})", p.display(), human_bytes(size))
        })
        .collect();
    eprintln!(
        "{}: {} run(s) of {} s simulated in {wall:.2} s{}",
        scene.name,
        scene.controllers.len(),
        scene.simulation.duration,
        if files.is_empty() {
            String::new()
        } else {
            format!("; wrote {}", files.join(", "))
        }
    );
    for m in metrics {
        eprintln!("  {}", summary_line(m));
    }
}

/// List the shipped scenes.
#[derive(Debug, Args)]
pub struct ScenesArgs {
    /// Folder to list (default: ./scenes, else the one shipped with the source).
    #[arg(long)]
    dir: Option<PathBuf>,
}

fn scene_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            scene_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

/// Run `fathom scenes`.
pub fn scenes(args: &ScenesArgs) -> Result<(), Failure> {
    let dir = args.dir.clone().unwrap_or_else(|| {
        let local = PathBuf::from("scenes");
        if local.is_dir() {
            local
        } else {
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"))
        }
    });
    let mut files = Vec::new();
    scene_files(&dir, &mut files);
    if files.is_empty() {
        return Err(bad_input(format!("no scene files under {}", dir.display())));
    }
    for f in files {
        let line = match load_scene(&f) {
            Ok((_, s)) => s.description,
            Err(e) => format!("(does not parse: {})", e.error),
        };
        outln!("{:<48} {line}", f.display())?;
    }
    Ok(())
}
