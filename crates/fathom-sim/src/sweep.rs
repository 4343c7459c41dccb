//! Monte-Carlo sweeps: one scene run for every controller set x uncertainty level x seed,
//! in parallel with rayon, with results that do not depend on the thread count.
//!
//! Every run is the scene with one controller set, the parametric uncertainty
//! `{ percent, pattern = "random", seed }` (the scene's `mass`, `inertia`, `bg` switches
//! kept), and the seed also given to a Gauss-Markov current and to the sea
//! (`[environment.waves]`, each seed another sea), if the scene has them. Runs are
//! numbered in the order uncertainty level, controller, seed; a shard `i/N` takes the runs
//! whose index is `i` modulo `N`, so shards are disjoint and [`merge`] puts them back in
//! order. Each run is single-threaded and deterministic and the rows are collected by index,
//! so the same plan gives the same rows on any number of threads and shards.

use std::sync::atomic::AtomicBool;

use fathom_scene::{Scene, Uncertainty, UncertaintyPattern};
use rayon::prelude::*;

use crate::metrics::{PlaneMetrics, RunMetrics};
use crate::{Plan, PlaneMetric, SimError};

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlan {
    /// Controller set names, from the scene's `[[controller]]`s.
    pub controllers: Vec<String>,
    /// Uncertainty levels (%).
    pub uncertainty: Vec<f64>,
    /// Number of seeds per controller and level (seeds `first_seed ..`).
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
}

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Position in the plan (the row order of the results).
    pub index: usize,
    /// Controller set name.
    pub controller: String,
    /// Uncertainty (%).
    pub uncertainty: f64,
    /// Seed of the uncertainty draw (and of a Gauss-Markov current).
    pub seed: u64,
}

/// A shard `index/count` (0-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0 ..= count - 1`.
    pub index: usize,
    /// Number of shards, >= 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };
}

impl SweepPlan {
    /// Every run of the plan, in index order.
    pub fn runs(&self) -> Vec<SweepRun> {
        let mut runs = Vec::new();
        for &u in &self.uncertainty {
            for c in &self.controllers {
                for s in 0..self.seeds {
                    runs.push(SweepRun {
                        index: runs.len(),
                        controller: c.clone(),
                        uncertainty: u,
                        seed: self.first_seed + s,
                    });
                }
            }
        }
        runs
    }

    /// The runs of one shard.
    pub fn shard(&self, shard: Shard) -> Vec<SweepRun> {
        self.runs()
            .into_iter()
            .filter(|r| r.index % shard.count == shard.index)
            .collect()
    }
}

/// One result row: the run and its metrics, as named columns ([`metric_columns`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The run.
    pub run: SweepRun,
    /// Why the run stopped early (empty when it completed).
    pub failure: String,
    /// Metric values, in the order of the sweep's metric columns.
    pub values: Vec<f64>,
}

/// The metric columns of a scene's runs: `simulated_secs`, `collisions`, per plane
/// controlled `<plane>_<metric>` (for per-step metrics, the largest over the steps), and
/// `cross_track_rms`, `cross_track_max` for a waypoint path.
pub fn metric_columns(scene: &Scene) -> Vec<String> {
    let mut cols = vec!["simulated_secs".to_owned(), "collisions".to_owned()];
    for plane in planes(scene) {
        for m in PlaneMetric::SWEEP {
            cols.push(format!("{plane}_{}", m.name()));
        }
    }
    if follows_waypoints(scene) {
        cols.push("cross_track_rms".to_owned());
        cols.push("cross_track_max".to_owned());
    }
    cols
}

fn follows_waypoints(scene: &Scene) -> bool {
    scene
        .reference
        .steering
        .as_ref()
        .is_some_and(|r| matches!(r, fathom_scene::Reference::Waypoints(_)))
}

fn planes(scene: &Scene) -> Vec<fathom_model::Plane> {
    fathom_model::Plane::ALL
        .into_iter()
        .filter(|&p| scene.controllers.iter().any(|c| c.plane(p).is_some()))
        .collect()
}

/// A plane's sweep columns; NaN for a run without that plane.
fn plane_values(m: Option<&PlaneMetrics>) -> [f64; PlaneMetric::SWEEP.len()] {
    PlaneMetric::SWEEP.map(|metric| m.map_or(f64::NAN, |m| metric.of(m)))
}

/// The scene of one run.
pub fn run_scene(base: &Scene, r: &SweepRun) -> Result<Scene, SimError> {
    let mut scene = base.clone();
    let set = base
        .controllers
        .iter()
        .find(|c| c.name == r.controller)
        .cloned()
        .ok_or_else(|| SimError::NoSetNamed {
            name: r.controller.clone(),
            sets: base
                .controllers
                .iter()
                .map(|c| format!("`{}`", c.name))
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    scene.controllers = vec![set];
    // Seeded draws: the sweep's uncertainty is always the `random` pattern; which
    // parameters it reaches (mass, inertia, BG) comes from the scene.
    let mut u = base.environment.uncertainty.unwrap_or(Uncertainty {
        percent: 0.0,
        pattern: UncertaintyPattern::Random,
        seed: 0,
        mass: false,
        inertia: false,
        bg: false,
    });
    u.percent = r.uncertainty;
    u.pattern = UncertaintyPattern::Random;
    scene.environment.uncertainty = Some(u);
    scene.reseed(r.seed);
    scene.output.recording = None;
    scene.output.csv = None;
    scene.output.metrics = None;
    Ok(scene)
}

/// Run one sweep run.
pub fn run_one(base: &Scene, r: &SweepRun, stop: &AtomicBool) -> Result<Row, SimError> {
    let scene = run_scene(base, r)?;
    let plan = Plan::resolve(&scene)?;
    let outcome = crate::run(&plan, &mut [], stop, &mut |_, _| {})?;
    let failure = outcome
        .failures
        .first()
        .map(|f| f.to_string())
        .unwrap_or_default();
    // A plan of one set runs one set: its metrics are the first.
    let m: &RunMetrics = outcome
        .metrics
        .first()
        .ok_or(SimError::NoSet { set: 0, sets: 0 })?;
    let mut values = vec![m.simulated_secs, m.collisions.len() as f64];
    for plane in planes(base) {
        values.extend(plane_values(m.plane(plane)));
    }
    if follows_waypoints(base) {
        let c = m.cross_track;
        values.push(c.map_or(f64::NAN, |c| c.rms));
        values.push(c.map_or(f64::NAN, |c| c.max));
    }
    Ok(Row {
        run: r.clone(),
        failure,
        values,
    })
}

/// Run `runs` of the scene on `threads` threads (all cores when `None`), calling
/// `progress` after each run. Rows come back in the order of `runs`.
pub fn sweep(
    base: &Scene,
    runs: &[SweepRun],
    threads: Option<usize>,
    stop: &AtomicBool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, SimError> {
    let mut rows = Vec::with_capacity(runs.len());
    sweep_into(base, runs, threads, stop, progress, &mut |chunk| {
        rows.extend_from_slice(chunk);
        Ok(())
    })?;
    Ok(rows)
}

/// As [`sweep`], handing the rows to `sink` as they complete, in order, a chunk at a time
/// (a few dozen runs per thread), so a sweep of any size holds only one chunk: the caller
/// can stream them to disk. Stops when `stop` is set (the chunk it interrupted is not
/// handed on) or `sink` fails.
pub fn sweep_into(
    base: &Scene,
    runs: &[SweepRun],
    threads: Option<usize>,
    stop: &AtomicBool,
    progress: &(dyn Fn() + Sync),
    sink: &mut dyn FnMut(&[Row]) -> Result<(), SimError>,
) -> Result<(), SimError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build()?;
    let chunk = 32 * pool.current_num_threads();
    for part in runs.chunks(chunk) {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            break;
        }
        let rows = pool.install(|| {
            part.par_iter()
                .map(|r| {
                    let row = run_one(base, r, stop);
                    progress();
                    row
                })
                .collect::<Result<Vec<Row>, SimError>>()
        })?;
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            // Some of the chunk's runs may have been cut short by the stop: none is kept,
            // so a resumed sweep runs them whole.
            break;
        }
        sink(&rows)?;
    }
    Ok(())
}

/// One line of the summary: a metric's median and 95th percentile over the seeds of one
/// controller and uncertainty level (NaN values, such as a step that never settled, are
/// counted in `nan` and left out of the statistics).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// Controller set.
    pub controller: String,
    /// Uncertainty (%).
    pub uncertainty: f64,
    /// Metric column.
    pub metric: String,
    /// Runs with a value.
    pub n: usize,
    /// Runs with NaN.
    pub nan: usize,
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Smallest and largest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// The `q`-quantile (0..=1) of sorted values by linear interpolation between order
/// statistics (Hyndman and Fan type 7, as R's and numpy's default).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q;
            let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// A metric's values per (controller, uncertainty), in the order they first appear.
pub type Groups = Vec<((String, f64), Vec<f64>)>;

/// The values of `metric` (column `k`) per (controller, uncertainty), in the order they
/// first appear in `rows`.
pub fn groups(rows: &[Row], k: usize) -> Groups {
    let mut out: Groups = Vec::new();
    for r in rows {
        let v = r.values.get(k).copied().unwrap_or(f64::NAN);
        add_to_group(&mut out, &r.run.controller, r.run.uncertainty, v);
    }
    out
}

/// Add the value `v` of a run of `controller` at `uncertainty` to its group (a new group
/// at the end for the first such run).
pub fn add_to_group(groups: &mut Groups, controller: &str, uncertainty: f64, v: f64) {
    match groups
        .iter_mut()
        .find(|(g, _)| g.0 == controller && g.1.to_bits() == uncertainty.to_bits())
    {
        Some((_, vs)) => vs.push(v),
        None => groups.push(((controller.to_owned(), uncertainty), vec![v])),
    }
}

/// The summary of every metric column.
pub fn summary(rows: &[Row], columns: &[String]) -> Vec<SummaryRow> {
    columns
        .iter()
        .enumerate()
        .flat_map(|(k, metric)| summary_of(metric, groups(rows, k)))
        .collect()
}

/// The summary lines of one metric from its values per (controller, uncertainty).
pub fn summary_of(metric: &str, groups: Groups) -> Vec<SummaryRow> {
    groups
        .into_iter()
        .map(|((controller, uncertainty), vs)| {
            let mut finite: Vec<f64> = vs.iter().copied().filter(|v| !v.is_nan()).collect();
            finite.sort_by(f64::total_cmp);
            SummaryRow {
                controller,
                uncertainty,
                metric: metric.to_owned(),
                n: finite.len(),
                nan: vs.len() - finite.len(),
                median: quantile(&finite, 0.5),
                p95: quantile(&finite, 0.95),
                min: finite.first().copied().unwrap_or(f64::NAN),
                max: finite.last().copied().unwrap_or(f64::NAN),
            }
        })
        .collect()
}

/// Why shards do not merge.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// Two shards hold the same run.
    #[error("run {0} appears in two shards")]
    Duplicate(usize),
    /// A run of `0..n` is in no shard.
    #[error("run {0} is missing (of {1}): a shard was not merged, or did not finish")]
    Missing(usize, usize),
}

/// Join the rows of shards into one sweep, in index order; every index `0..n` must appear
/// once.
pub fn merge(shards: Vec<Vec<Row>>) -> Result<Vec<Row>, MergeError> {
    let mut rows: Vec<Row> = shards.into_iter().flatten().collect();
    rows.sort_by_key(|r| r.run.index);
    for w in rows.windows(2) {
        if w[0].run.index == w[1].run.index {
            return Err(MergeError::Duplicate(w[0].run.index));
        }
    }
    let n = rows.last().map_or(0, |r| r.run.index + 1);
    for (i, r) in rows.iter().enumerate() {
        if r.run.index != i {
            return Err(MergeError::Missing(i, n));
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5).to_bits(), 3.0f64.to_bits());
        // h = 4 * 0.95 = 3.8: 4 + 0.8 * (5 - 4).
        assert!((quantile(&v, 0.95) - 4.8).abs() < 1e-12);
        assert!((quantile(&[1.0, 3.0], 0.5) - 2.0).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn shards_partition_the_plan_and_merge_back_in_order() {
        let plan = SweepPlan {
            controllers: vec!["a".into(), "b".into()],
            uncertainty: vec![0.0, 20.0, 40.0],
            seeds: 5,
            first_seed: 10,
        };
        let all = plan.runs();
        assert_eq!(all.len(), 30);
        let row = |r: SweepRun| Row {
            values: vec![r.index as f64],
            run: r,
            failure: String::new(),
        };
        let shards: Vec<Vec<Row>> = (0..4)
            .map(|i| {
                plan.shard(Shard { index: i, count: 4 })
                    .into_iter()
                    .map(row)
                    .collect()
            })
            .collect();
        assert_eq!(shards.iter().map(Vec::len).sum::<usize>(), 30);
        let merged = merge(shards.clone()).expect("merge");
        assert_eq!(
            merged.iter().map(|r| r.run.clone()).collect::<Vec<_>>(),
            all,
            "the same runs in the same order"
        );
        let mut dup = shards.clone();
        let first = dup[0][0].clone();
        dup[1].push(first);
        assert_eq!(merge(dup), Err(MergeError::Duplicate(0)));
        let mut missing = shards;
        missing.remove(2);
        assert!(matches!(merge(missing), Err(MergeError::Missing(2, _))));
    }
}
