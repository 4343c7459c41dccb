//! `fathom run` and `fathom scenes`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::Args;
use fathom_rerun::RerunRecorder;
use fathom_scene::{Scene, SceneSource};
use fathom_sim::{CsvRecorder, Recorder, RunMetrics, Scenario, SimError};

use crate::failure::{Failure, bad_input};
use crate::output::{temp_path, write_atomic};

/// Run a scene file: simulate, record, and summarise.
#[derive(Debug, Args)]
#[command(after_help = "The recording opens with the matching viewer: \
    pip install rerun-sdk==0.36.3, then rerun FILE.rrd. Files are written under a temporary \
    name and moved into place when complete; a run that stops early (divergence, Ctrl-C) \
    keeps what it simulated in FILE.partial.rrd (and .partial.csv) and exits 1.\n\n\
    Examples:\n  fathom run scenes/demo.toml\n  \
    fathom run scenes/paper/diving_current_40.toml -o diving.rrd --metrics diving.json\n  \
    fathom run scenes/demo.toml --duration 30 --csv demo.csv --quiet\n  \
    fathom run scenes/paper/diving_current_40.toml --plots docs/img")]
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
    /// No progress bar and no summary.
    #[arg(long)]
    quiet: bool,
    /// Write SVG figures (output and reference, fin, sigma, e and e_hat per plane) here.
    #[arg(long)]
    plots: Option<PathBuf>,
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

/// Build a scenario, mapping errors that name a scene key back to the file.
pub fn build(source: &SceneSource, scene: &Scene) -> Result<Scenario, Failure> {
    Scenario::build(scene).map_err(|e| sim_to_failure(source, e))
}

fn sim_to_failure(source: &SceneSource, e: SimError) -> Failure {
    match e {
        SimError::Scene { key, message } => Failure::input(source.error_at(&key, message)),
        SimError::Control { key, source: err } => {
            Failure::input(source.error_at(&key, err.to_string()))
        }
        other => Failure::run(other),
    }
}

fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.partial.{ext}"))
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
    for (name, p, unit, scale) in [
        ("heading", &m.steering, "deg", 180.0 / std::f64::consts::PI),
        ("depth", &m.diving, "m", 1.0),
    ] {
        if let Some(p) = p {
            parts.push(format!(
                "{name} RMS error {:.4} {unit}, max {:.4} {unit}, fin TV {:.3} rad, saturated {:.1} s",
                p.rms_error * scale,
                p.max_error * scale,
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

/// Run `fathom run`.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    let (source, mut scene) = load_scene(&args.scene)?;
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(bad_input(format!(
                "--duration must be a number of seconds > 0, got {d}"
            )));
        }
        scene.simulation.duration = d;
    }
    let scenario = build(&source, &scene)?;
    let rrd = args.output.clone().or(scene.output.recording.clone());
    let csv = args.csv.clone().or(scene.output.csv.clone());
    let metrics_path = args.metrics.clone().or(scene.output.metrics.clone());

    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while finishing would be ignored; that is acceptable.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }

    for p in [&rrd, &csv].into_iter().flatten() {
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| {
                Failure::run(anyhow::anyhow!("cannot create {}: {e}", dir.display()))
            })?;
        }
    }
    let rrd_tmp = rrd.as_ref().map(|p| temp_path(p));
    let csv_tmp = csv.as_ref().map(|p| temp_path(p));
    let mut rerun_rec = match &rrd_tmp {
        Some(p) => Some(RerunRecorder::to_file(p).map_err(Failure::run)?),
        None => None,
    };
    let mut csv_rec = match &csv_tmp {
        Some(p) => Some(CsvRecorder::new(std::io::BufWriter::new(
            std::fs::File::create(p)
                .map_err(|e| Failure::run(anyhow::anyhow!("cannot create {}: {e}", p.display())))?,
        ))),
        None => None,
    };
    let bar = if args.quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(1);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {msg} [{bar:40}] {percent}% ({eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(scene.name.clone());
        b
    };
    let started = Instant::now();
    let mut mem = args
        .plots
        .as_ref()
        .map(|_| fathom_sim::MemoryRecorder::default());
    let outcome = {
        let mut recs: Vec<&mut dyn Recorder> = Vec::new();
        if let Some(m) = mem.as_mut() {
            recs.push(m);
        }
        if let Some(r) = rerun_rec.as_mut() {
            recs.push(r);
        }
        if let Some(r) = csv_rec.as_mut() {
            recs.push(r);
        }
        let mut progress = |done: u64, total: u64| {
            bar.set_length(total.max(1));
            bar.set_position(done);
        };
        fathom_sim::run(&scenario, &mut recs, &stop, &mut progress)
    };
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    drop(rerun_rec); // closes the file
    drop(csv_rec);
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            for p in [&rrd_tmp, &csv_tmp].into_iter().flatten() {
                let _ = std::fs::remove_file(p);
            }
            return Err(sim_to_failure(&source, e));
        }
    };
    let complete = outcome.failures.is_empty();
    let mut written = Vec::new();
    for (tmp, target) in [(&rrd_tmp, &rrd), (&csv_tmp, &csv)] {
        if let (Some(tmp), Some(target)) = (tmp, target) {
            let dest = if complete {
                target.clone()
            } else {
                partial_path(target)
            };
            std::fs::rename(tmp, &dest).map_err(|e| {
                Failure::run(anyhow::anyhow!(
                    "cannot move {} to {}: {e}",
                    tmp.display(),
                    dest.display()
                ))
            })?;
            let size = std::fs::metadata(&dest).map(|m| m.len()).unwrap_or(0);
            written.push(format!("{} ({})", dest.display(), human_bytes(size)));
        }
    }
    if let Some(path) = &metrics_path {
        let json = serde_json::json!({
            "scene": scene.name,
            "complete": complete,
            "perturbation": scenario.perturbation,
            "runs": outcome.metrics,
        });
        let dest = if complete {
            path.clone()
        } else {
            partial_path(path)
        };
        write_atomic(
            &dest,
            (serde_json::to_string_pretty(&json).map_err(Failure::run)? + "\n").as_bytes(),
        )
        .map_err(Failure::run)?;
        written.push(dest.display().to_string());
    }
    if let (Some(dir), Some(mem)) = (&args.plots, &mem) {
        written.extend(crate::figures::write(dir, &scene.name, mem).map_err(Failure::run)?);
    }
    if !args.quiet {
        let simulated = scene.simulation.duration;
        eprintln!(
            "{}: {} run(s) of {simulated} s simulated in {wall:.2} s{}",
            scene.name,
            scene.controllers.len(),
            if written.is_empty() {
                String::new()
            } else {
                format!("; wrote {}", written.join(", "))
            }
        );
        for m in &outcome.metrics {
            eprintln!("  {}", summary_line(m));
        }
    }
    match outcome.failures.into_iter().next() {
        None => Ok(()),
        Some(f) => Err(Failure::run(f)),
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
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes"))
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
        println!("{:<48} {line}", f.display());
    }
    Ok(())
}
