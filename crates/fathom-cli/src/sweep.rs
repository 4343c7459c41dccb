//! `fathom sweep` and `fathom merge`: Monte-Carlo sweeps of a scene over controllers,
//! uncertainty levels and seeds, their results table, summary and box plots.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use fathom_sim::sweep::{self, Groups, Row, Shard, SummaryRow, SweepPlan, SweepRun};
use plotters::prelude::*;

use crate::failure::{Failure, bad_input};
use crate::figures::COLOURS;
use crate::run::load_scene;
use fathom::output::OutputSet;

mod partial;

/// Run a scene many times: every controller set x uncertainty level x seed, in parallel.
///
/// Each run is the scene with one controller set and a random parametric uncertainty of the
/// given size drawn from its seed (docs/NONLINEAR.md); the seed also draws a Gauss-Markov
/// current and the sea of `[environment.waves]`, so each seed is another sea. Writes DIR/results.csv (one row per
/// run, every metric), DIR/summary.csv (median and 95th percentile per controller and
/// level) and DIR/plots/<metric>.svg (box plots). The output is the same at any thread
/// count; `--shard I/N` runs every N-th run from I (0-based) and writes
/// DIR/results.shard-I-of-N.csv for `fathom merge`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  \
    fathom sweep scenes/missions/paper_full_vehicle.toml --seeds 20 --uncertainty 0,20,40\n  \
    fathom sweep scenes/missions/paper_full_vehicle.toml --seeds 100 --uncertainty 0,20,40 --controllers ude-smc,smc,pid --threads 2\n  \
    fathom sweep SCENE --seeds 1000 --uncertainty 20 --shard 3/8 -o out/sweep   (one of 8 machines)\n  \
    fathom sweep scenes/missions/remus100_waves_depth.toml --seeds 20 --uncertainty 0   (20 seas)\n  \
    fathom merge -o out/sweep out/sweep/results.shard-*-of-8.csv")]
pub struct SweepArgs {
    /// The scene file.
    scene: PathBuf,
    /// Seeds per controller and uncertainty level.
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// The first seed.
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Uncertainty levels in percent, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0,20,40")]
    uncertainty: Vec<f64>,
    /// Controller sets (their names in the scene), comma-separated; default all.
    #[arg(long, value_delimiter = ',')]
    controllers: Vec<String>,
    /// Simulated time of every run (s); default the scene's.
    #[arg(long)]
    duration: Option<f64>,
    /// Worker threads; default all cores.
    #[arg(long)]
    threads: Option<usize>,
    /// Run one shard `I/N` of the sweep (I = 0 .. N-1).
    #[arg(long)]
    shard: Option<String>,
    /// Output folder; default out/sweep/<scene name>.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// No progress bar and no summary.
    #[arg(long)]
    quiet: bool,
    /// Continue an interrupted sweep from the rows its partial results file holds (the same
    /// scene and settings; a cut last row is run again).
    #[arg(long)]
    resume: bool,
}

/// Join the results of shards into one sweep: results, summary and plots.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  fathom merge -o out/sweep out/sweep/results.shard-*-of-8.csv")]
pub struct MergeArgs {
    /// The shards' results files (results.shard-I-of-N.csv).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output folder.
    #[arg(short, long)]
    output: PathBuf,
}

fn parse_shard(s: &str) -> Result<Shard, Failure> {
    let bad = || bad_input(format!("--shard must be I/N with 0 <= I < N, got `{s}`"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (index, count): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if count == 0 || index >= count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

const FIXED: [&str; 5] = ["index", "controller", "uncertainty_pct", "seed", "failure"];

fn fmt(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// What a shard was run with, written as its first line (`# fathom-shard {json}`) so that
/// `fathom merge` refuses shards of another scene, other settings, another fathom or a file
/// that was cut short.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct Provenance {
    fathom: String,
    /// FNV-1a 64 of the scene file's bytes, hex.
    scene: String,
    /// The sweep settings, as given to `fathom sweep`.
    settings: serde_json::Value,
    shard: (usize, usize),
    rows: usize,
}

const PROVENANCE_PREFIX: &str = "# fathom-shard ";

/// FNV-1a, 64 bit: a fingerprint of the scene text (not a security hash).
fn fingerprint(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl Provenance {
    /// Every field but the shard index and the row count, which differ between shards.
    fn same_sweep(&self, other: &Provenance) -> bool {
        self.fathom == other.fathom
            && self.scene == other.scene
            && self.settings == other.settings
            && self.shard.1 == other.shard.1
    }
}

/// The results table as CSV text.
fn results_csv(columns: &[String], rows: &[Row]) -> anyhow::Result<Vec<u8>> {
    let mut out = header_record(columns)?;
    for r in rows {
        out.extend(row_record(r)?);
    }
    Ok(out)
}

/// The header line of a results table.
fn header_record(columns: &[String]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(
        FIXED
            .iter()
            .map(|s| s.to_string())
            .chain(columns.iter().cloned()),
    )?;
    Ok(w.into_inner()?)
}

/// One row of a results table, as a CSV line.
fn row_record(r: &Row) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut rec = vec![
        r.run.index.to_string(),
        r.run.controller.clone(),
        fmt(r.run.uncertainty),
        r.run.seed.to_string(),
        r.failure.clone(),
    ];
    rec.extend(r.values.iter().map(|v| fmt(*v)));
    w.write_record(rec)?;
    Ok(w.into_inner()?)
}

/// The values of metric column `k` of a results file per (controller, uncertainty), in the
/// order they first appear: one column at a time, so a sweep of any size is summarised
/// without holding its rows.
fn column_groups(path: &Path, k: usize) -> anyhow::Result<Groups> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)?;
    let mut out: Groups = Vec::new();
    let mut rec = csv::StringRecord::new();
    let num = |s: Option<&str>| s.filter(|s| !s.is_empty()).map_or(Ok(f64::NAN), str::parse);
    while r.read_record(&mut rec)? {
        let (c, u) = (rec.get(1).unwrap_or(""), num(rec.get(2))?);
        sweep::add_to_group(&mut out, c, u, num(rec.get(FIXED.len() + k))?);
    }
    Ok(out)
}

/// Read a results table back: its metric columns and rows.
fn read_results(path: &Path) -> Result<(Vec<String>, Vec<Row>), Failure> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .map_err(|e| bad_input(format!("cannot read {}: {e}", path.display())))?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.len() < FIXED.len() || header[..FIXED.len()] != FIXED.map(str::to_owned) {
        return Err(bad_input(format!(
            "{}: not a sweep results file (its header should start with {})",
            path.display(),
            FIXED.join(",")
        )));
    }
    let mut rows = Vec::new();
    for (line, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
        let at = |k: usize| rec.get(k).unwrap_or("");
        let num = |k: usize| -> Result<f64, Failure> {
            let s = at(k);
            if s.is_empty() {
                Ok(f64::NAN)
            } else {
                s.parse().map_err(|_| {
                    bad_input(format!(
                        "{}:{}: column `{}`: expected a number, got `{s}`",
                        path.display(),
                        line + 2,
                        header.get(k).map_or("?", String::as_str)
                    ))
                })
            }
        };
        let int = |k: usize| -> Result<u64, Failure> {
            at(k).parse().map_err(|_| {
                bad_input(format!(
                    "{}:{}: column `{}`: expected a whole number, got `{}`",
                    path.display(),
                    line + 2,
                    header[k],
                    at(k)
                ))
            })
        };
        let values = (FIXED.len()..header.len())
            .map(num)
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(Row {
            run: SweepRun {
                index: int(0)? as usize,
                controller: at(1).to_owned(),
                uncertainty: num(2)?,
                seed: int(3)?,
            },
            failure: at(4).to_owned(),
            values,
        });
    }
    Ok((header[FIXED.len()..].to_vec(), rows))
}

fn summary_csv(summary: &[SummaryRow]) -> anyhow::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "controller",
        "uncertainty_pct",
        "metric",
        "n",
        "nan",
        "median",
        "p95",
        "min",
        "max",
    ])?;
    for s in summary {
        w.write_record([
            s.controller.clone(),
            fmt(s.uncertainty),
            s.metric.clone(),
            s.n.to_string(),
            s.nan.to_string(),
            fmt(s.median),
            fmt(s.p95),
            fmt(s.min),
            fmt(s.max),
        ])?;
    }
    Ok(w.into_inner()?)
}

/// One SVG box plot per metric: a box per controller and level (quartiles, the median as a
/// line, whiskers to the smallest and largest value, the 95th percentile as a dot).
fn box_plots(
    outputs: &mut OutputSet,
    dir: &Path,
    columns: &[String],
    groups_of: &dyn Fn(usize) -> anyhow::Result<Groups>,
) -> anyhow::Result<usize> {
    let mut n = 0;
    for (k, metric) in columns.iter().enumerate() {
        let boxes = boxes(&groups_of(k)?);
        if boxes.is_empty() {
            continue;
        }
        let svg = box_plot(metric, &boxes)?;
        outputs.write(&dir.join(format!("{metric}.svg")), svg.as_bytes())?;
        n += 1;
    }
    Ok(n)
}

/// One box: its label (`controller level%`), the controller's index (its colour) and
/// `[min, q1, median, q3, max, p95]`.
struct BoxStats {
    label: String,
    controller: usize,
    values: [f64; 6],
}

/// A box for each group with a finite value (the others are left out).
fn boxes(groups: &Groups) -> Vec<BoxStats> {
    let mut controllers: Vec<&str> = Vec::new();
    for ((c, _), _) in groups {
        if !controllers.contains(&c.as_str()) {
            controllers.push(c);
        }
    }
    groups
        .iter()
        .filter_map(|((c, u), vs)| {
            let mut v: Vec<f64> = vs.iter().copied().filter(|x| x.is_finite()).collect();
            if v.is_empty() {
                return None;
            }
            v.sort_by(f64::total_cmp);
            let q = |p| sweep::quantile(&v, p);
            Some(BoxStats {
                label: format!("{c} {u}%"),
                controller: controllers.iter().position(|x| x == c).unwrap_or(0),
                values: [v[0], q(0.25), q(0.5), q(0.75), v[v.len() - 1], q(0.95)],
            })
        })
        .collect()
}

/// The SVG of `metric`'s box plot.
fn box_plot(metric: &str, boxes: &[BoxStats]) -> anyhow::Result<String> {
    let lo = boxes
        .iter()
        .map(|b| b.values[0])
        .fold(f64::INFINITY, f64::min);
    let hi = boxes
        .iter()
        .map(|b| b.values[4])
        .fold(f64::NEG_INFINITY, f64::max);
    let pad = ((hi - lo) * 0.08).max(hi.abs() * 1e-6).max(1e-12);
    let mut svg = String::new();
    {
        let width = (160 + 90 * boxes.len() as u32).max(500);
        let root = SVGBackend::with_string(&mut svg, (width, 480)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(metric, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..boxes.len() as f64, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(boxes.len() * 2 + 1)
            .x_label_formatter(&|x| {
                let i = x.floor() as usize;
                if (x - i as f64 - 0.5).abs() < 0.01 {
                    boxes.get(i).map(|b| b.label.clone()).unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(metric)
            .draw()?;
        for (i, b) in boxes.iter().enumerate() {
            let [min, q1, med, q3, max, p95] = b.values;
            let c = COLOURS[b.controller % COLOURS.len()];
            let x = i as f64 + 0.5;
            let (l, r) = (x - 0.3, x + 0.3);
            chart.draw_series([Rectangle::new([(l, q1), (r, q3)], c.mix(0.35).filled())])?;
            chart.draw_series([Rectangle::new([(l, q1), (r, q3)], c.stroke_width(2))])?;
            chart.draw_series([PathElement::new(
                vec![(l, med), (r, med)],
                BLACK.stroke_width(2),
            )])?;
            chart.draw_series([
                PathElement::new(vec![(x, q3), (x, max)], c),
                PathElement::new(vec![(x, q1), (x, min)], c),
                PathElement::new(vec![(x - 0.1, max), (x + 0.1, max)], c),
                PathElement::new(vec![(x - 0.1, min), (x + 0.1, min)], c),
            ])?;
            chart.draw_series([Circle::new((x, p95), 4, BLACK.filled())])?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// Results, summary and plots of a complete sweep into `dir`; `write_results` writes the
/// results table into the file it is given.
fn write_all(
    dir: &Path,
    columns: &[String],
    write_results: impl FnOnce(&Path) -> anyhow::Result<()>,
) -> anyhow::Result<(PathBuf, usize)> {
    let mut outputs = OutputSet::new();
    let results = outputs.add(&dir.join("results.csv"))?;
    write_results(&results)?;
    let groups_of = |k: usize| column_groups(&results, k);
    let mut summary = Vec::new();
    for (k, metric) in columns.iter().enumerate() {
        summary.extend(sweep::summary_of(metric, groups_of(k)?));
    }
    outputs.write(&dir.join("summary.csv"), &summary_csv(&summary)?)?;
    let plots = box_plots(&mut outputs, &dir.join("plots"), columns, &groups_of)?;
    outputs.commit(true)?;
    Ok((dir.to_path_buf(), plots))
}

/// The sweep's plan and shard from the arguments, each checked (bad input: exit 2).
fn plan_of(
    args: &SweepArgs,
    scene: &fathom_scene::Scene,
) -> Result<(SweepPlan, Option<Shard>), Failure> {
    if args.seeds == 0 {
        return Err(bad_input("--seeds must be at least 1"));
    }
    if let Some(u) = args
        .uncertainty
        .iter()
        .find(|u| !(u.is_finite() && (0.0..100.0).contains(*u)))
    {
        return Err(bad_input(format!(
            "--uncertainty: each level must be in [0, 100) %, got {u}"
        )));
    }
    if args.threads == Some(0) {
        return Err(bad_input("--threads must be at least 1"));
    }
    let controllers = if args.controllers.is_empty() {
        scene.controllers.iter().map(|c| c.name.clone()).collect()
    } else {
        crate::run::check_controller_names(scene, &args.controllers, &args.scene)?;
        args.controllers.clone()
    };
    let shard = match &args.shard {
        Some(s) => Some(parse_shard(s)?),
        None => None,
    };
    let plan = SweepPlan {
        controllers,
        uncertainty: args.uncertainty.clone(),
        seeds: args.seeds,
        first_seed: args.first_seed,
    };
    Ok((plan, shard))
}

/// Run `fathom sweep`: the runs stream into a partial results file as they complete (see
/// [`partial`]), which becomes the results file, summary and plots when the last is done.
pub fn run(args: &SweepArgs) -> Result<(), Failure> {
    let (source, mut scene) = load_scene(&args.scene)?;
    if let Some(d) = args.duration {
        scene
            .set_duration(d)
            .map_err(|e| bad_input(format!("--duration: {e}")))?;
    }
    let (plan, shard) = plan_of(args, &scene)?;
    let shard = shard.unwrap_or(Shard::ALL);
    let runs = plan.shard(shard);
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/sweep").join(&scene.name));
    // Check the scene builds before starting many runs (errors name the scene key).
    if let Some(first) = runs.first() {
        let s = sweep::run_scene(&scene, first).map_err(Failure::run)?;
        crate::run::build(&source, &s)?;
    }
    let columns = sweep::metric_columns(&scene);
    let target = if shard.count > 1 {
        dir.join(format!(
            "results.shard-{}-of-{}.csv",
            shard.index, shard.count
        ))
    } else {
        dir.join("results.csv")
    };
    let provenance = provenance_of(args, &plan, &scene, &source.text, shard);
    let mut part = partial::Partial::open(&target, &provenance, &columns, &runs, args.resume)?;
    let resumed = part.rows;
    let started = Instant::now();
    stream_runs(args, &scene, &runs, &mut part, &target)?;
    let wall = started.elapsed().as_secs_f64();
    let done = |what: String| {
        format!(
            "{what}{} in {wall:.1} s ({} stopped early)",
            resumed_note(resumed, runs.len() - resumed),
            part.failed
        )
    };
    let written = if shard.count > 1 {
        let done = done(format!("{} runs", runs.len()));
        finish_shard(part, &target, provenance)?;
        format!(
            "shard {}/{}: {done}; wrote {}",
            shard.index,
            shard.count,
            target.display()
        )
    } else {
        let done = done(format!(
            "{} runs of {} s",
            runs.len(),
            scene.simulation.duration
        ));
        let (dir, plots) =
            write_all(&dir, &columns, |path| part.finish(path, "")).map_err(Failure::run)?;
        format!(
            "{done}; wrote {}/results.csv, summary.csv and {plots} box plots in plots/",
            dir.display()
        )
    };
    if !args.quiet {
        outln!("{}: {written}", scene.name)?;
    }
    Ok(())
}

/// Run what `part` does not hold yet of `runs`, appending each chunk of rows to it as it
/// completes; Ctrl-C stops after the current chunk, with an error that says how to resume.
fn stream_runs(
    args: &SweepArgs,
    scene: &fathom_scene::Scene,
    runs: &[SweepRun],
    part: &mut partial::Partial,
    target: &Path,
) -> Result<(), Failure> {
    let resumed = part.rows;
    let stop = crate::run::stop_on_ctrl_c();
    let bar = progress_bar(args.quiet, runs.len(), resumed);
    let mut sink = |rows: &[Row]| {
        part.append(rows).map_err(|e| fathom_sim::SimError::Output {
            path: target.to_path_buf(),
            message: format!("{e:#}"),
        })
    };
    sweep::sweep_into(
        scene,
        &runs[resumed..],
        args.threads,
        &stop,
        &|| bar.inc(1),
        &mut sink,
    )
    .map_err(Failure::run)?;
    bar.finish_and_clear();
    if part.rows < runs.len() {
        return Err(Failure::run(anyhow::anyhow!(
            "interrupted after {} of {} runs: {} keeps them; run the same command with --resume to continue",
            part.rows,
            runs.len(),
            part.path().display()
        )));
    }
    Ok(())
}

/// What a sweep (or shard) is run with, as its partial and shard files record it (the row
/// count is left at 0 until the shard is complete).
fn provenance_of(
    args: &SweepArgs,
    plan: &SweepPlan,
    scene: &fathom_scene::Scene,
    text: &str,
    shard: Shard,
) -> Provenance {
    Provenance {
        fathom: env!("CARGO_PKG_VERSION").to_owned(),
        scene: fingerprint(text.as_bytes()),
        settings: serde_json::json!({
            "seeds": args.seeds,
            "first_seed": args.first_seed,
            "uncertainty": args.uncertainty,
            "controllers": plan.controllers,
            "duration": scene.simulation.duration,
        }),
        shard: (shard.index, shard.count),
        rows: 0,
    }
}

/// A complete shard's file: its provenance line with the row count, then its rows.
fn finish_shard(
    part: partial::Partial,
    target: &Path,
    mut provenance: Provenance,
) -> Result<(), Failure> {
    provenance.rows = part.rows;
    let line =
        serde_json::to_string(&provenance).map_err(|e| Failure::run(anyhow::Error::from(e)))?;
    let mut set = OutputSet::new();
    let tmp = set.add(target).map_err(Failure::run)?;
    part.finish(&tmp, &format!("{PROVENANCE_PREFIX}{line}\n"))
        .map_err(Failure::run)?;
    set.commit(true).map_err(Failure::run)?;
    Ok(())
}

/// ` (N now, M resumed)` after a resumed sweep's run count; nothing otherwise.
fn resumed_note(resumed: usize, done: usize) -> String {
    if resumed == 0 {
        String::new()
    } else {
        format!(" ({done} now, {resumed} resumed)")
    }
}

/// The sweep's progress bar (hidden when quiet or not on a terminal), `done` runs already.
fn progress_bar(quiet: bool, runs: usize, done: usize) -> indicatif::ProgressBar {
    if quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(runs as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} sweep [{bar:40}] {pos}/{len} runs ({eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b.set_position(done as u64);
    b
}

/// The provenance line of a shard file, checked against its rows.
fn provenance(path: &Path, rows: usize) -> Result<Provenance, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad_input(format!("cannot read {}: {e}", path.display())))?;
    let first = text.lines().next().unwrap_or("");
    let p: Provenance = first
        .strip_prefix(PROVENANCE_PREFIX)
        .and_then(|j| serde_json::from_str(j).ok())
        .ok_or_else(|| {
            bad_input(format!(
                "{}:1: not a shard of `fathom sweep --shard` (no `{PROVENANCE_PREFIX}` line)",
                path.display()
            ))
        })?;
    if p.rows != rows {
        return Err(bad_input(format!(
            "{}: the shard says it holds {} runs but {rows} are there: the file was cut short",
            path.display(),
            p.rows
        )));
    }
    Ok(p)
}

/// Refuse shards that were not run together, and a shard count that is not complete.
fn same_sweep(args: &MergeArgs, all: &[Provenance]) -> Result<(), Failure> {
    for (p, path) in all.iter().zip(&args.shards).skip(1) {
        if !p.same_sweep(&all[0]) {
            return Err(bad_input(format!(
                "{}: it was run with other settings, another scene or another fathom than {} \
                 ({:?} vs {:?})",
                path.display(),
                args.shards[0].display(),
                p,
                all[0]
            )));
        }
    }
    let count = all.first().map_or(0, |p| p.shard.1);
    let mut seen: Vec<usize> = all.iter().map(|p| p.shard.0).collect();
    seen.sort_unstable();
    seen.dedup();
    if seen.len() != all.len() || seen != (0..count).collect::<Vec<_>>() {
        return Err(bad_input(format!(
            "the shards given are {seen:?} of {count}: each of 0..{count} is needed once"
        )));
    }
    Ok(())
}

/// Run `fathom merge`.
pub fn merge(args: &MergeArgs) -> Result<(), Failure> {
    let mut columns: Option<Vec<String>> = None;
    let mut shards = Vec::new();
    let mut provenances = Vec::new();
    for p in &args.shards {
        let (cols, rows) = read_results(p)?;
        provenances.push(provenance(p, rows.len())?);
        match &columns {
            Some(c) if *c != cols => {
                return Err(bad_input(format!(
                    "{}: its metric columns differ from {}'s: the shards come from different scenes",
                    p.display(),
                    args.shards[0].display()
                )));
            }
            _ => columns = Some(cols),
        }
        shards.push(rows);
    }
    same_sweep(args, &provenances)?;
    let columns = columns.unwrap_or_default();
    let rows = sweep::merge(shards).map_err(|e| bad_input(e.to_string()))?;
    let (dir, plots) = write_all(&args.output, &columns, |path| {
        std::fs::write(path, results_csv(&columns, &rows)?)?;
        Ok(())
    })
    .with_context(|| format!("writing into {}", args.output.display()))
    .map_err(Failure::run)?;
    outln!(
        "merged {} shards, {} runs; wrote {}/results.csv, summary.csv and {plots} box plots",
        args.shards.len(),
        rows.len(),
        dir.display()
    )?;
    Ok(())
}
