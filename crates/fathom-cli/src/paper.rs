//! The tables of `docs/PAPER.md`, made from in-process runs of the scenes under
//! `scenes/paper/`: which scene, controller set, plane and metric each cell is.
//!
//! `cargo run --release --example paper_tables` prints them as Markdown; the test
//! `paper_tables` runs the scenes, compares every cell with `tests/paper/values.csv` (1e-6
//! relative) and checks that each table appears verbatim in `docs/PAPER.md`, so a change
//! that moves a published number fails until the document says the new one.
//!
//! ```no_run
//! let tables = fathom_cli::paper::compute(std::path::Path::new("scenes/paper"))?;
//! println!("{}", fathom_cli::paper::markdown(&tables[0]));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use fathom_model::Plane;
use fathom_scene::SceneSource;
use fathom_sim::{Plan, PlaneMetric, PlaneMetrics, RunMetrics};

/// A cell's value: the plane metric, the steering plane's errors in degrees.
fn shown(metric: PlaneMetric, m: &PlaneMetrics, plane: Plane) -> f64 {
    let v = metric.of(m);
    match (plane, metric.in_output_unit()) {
        (Plane::Steering, true) => v.to_degrees(),
        _ => v,
    }
}

/// One cell: the scene (file stem under `scenes/paper/`), the controller set, the plane and
/// the metric.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Scene file relative to `scenes/paper/`, without `.toml`.
    pub scene: String,
    /// Controller set name.
    pub controller: String,
    /// Plane.
    pub plane: Plane,
    /// Metric.
    pub metric: PlaneMetric,
}

/// A table: its identifier (the first cell of the header), column headers, and rows of a
/// label and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Identifier, the header's first cell.
    pub id: &'static str,
    /// The label columns' headers and then the value columns' headers.
    pub header: Vec<String>,
    /// Rows: labels, then values.
    pub rows: Vec<(Vec<String>, Vec<f64>)>,
}

/// A table's definition: its rows (labels and cells).
struct Spec {
    id: &'static str,
    labels: &'static [&'static str],
    columns: &'static [&'static str],
    rows: Vec<(Vec<String>, Vec<Cell>)>,
}

const CONDITIONS: [&str; 4] = [
    "nominal",
    "disturbance_20",
    "disturbance_40",
    "fast_disturbance_40",
];
const STEERING_SETS: [&str; 4] = ["ude-smc", "ude-smc-eq39", "smc", "pid"];
const DIVING_SETS: [&str; 5] = ["ude-smc", "ude-smc-eq39", "smc", "pid-paper", "pid-tuned"];
const TAUS: [&str; 5] = ["0.05", "0.1", "0.25", "0.5", "1.0"];

fn cell(scene: &str, controller: &str, plane: Plane, metric: PlaneMetric) -> Cell {
    Cell {
        scene: scene.to_owned(),
        controller: controller.to_owned(),
        plane,
        metric,
    }
}

/// The paper-condition tables of one plane: every condition times every set.
fn condition_spec(
    id: &'static str,
    plane: Plane,
    sets: &'static [&'static str],
    columns: &'static [&'static str],
    metrics: &[PlaneMetric],
) -> Spec {
    let mut rows = Vec::new();
    for cond in CONDITIONS {
        let scene = format!("{plane}_{cond}");
        for set in sets {
            let cells = metrics
                .iter()
                .map(|&m| cell(&scene, set, plane, m))
                .collect();
            rows.push((vec![cond.to_owned(), (*set).to_owned()], cells));
        }
    }
    Spec {
        id,
        labels: &["controller"],
        columns,
        rows,
    }
}

fn specs() -> Vec<Spec> {
    use PlaneMetric::*;
    let s = Plane::Steering;
    let d = Plane::Diving;
    let mut all = vec![
        condition_spec(
            "steering",
            s,
            &STEERING_SETS,
            &[
                "RMS err, whole (deg)",
                "max err, whole (deg)",
                "RMS err, settled (deg)",
                "max err, settled (deg)",
                "IAE (deg s)",
                "ss error (deg)",
            ],
            &[
                RmsErrorWhole,
                MaxErrorWhole,
                RmsErrorSettled,
                MaxErrorSettled,
                Iae,
                SteadyStateErrorMax,
            ],
        ),
        condition_spec(
            "steering control",
            s,
            &STEERING_SETS,
            &[
                "energy (rad^2 s)",
                "TV (rad)",
                "saturated (s)",
                "RMS e (rad)",
                "max abs e (rad)",
                "RMS(e - e_hat) (rad)",
                "max abs sigma",
            ],
            &[
                ControlEnergy,
                ControlTotalVariation,
                TimeSaturated,
                RmsE,
                MaxAbsE,
                RmsEMinusEHat,
                MaxAbsSigma,
            ],
        ),
        condition_spec(
            "diving",
            d,
            &DIVING_SETS,
            &[
                "RMS err, whole (m)",
                "max err, whole (m)",
                "RMS err, settled (m)",
                "max err, settled (m)",
                "IAE (m s)",
                "overshoot (%)",
                "settling (s)",
                "ss error (m)",
            ],
            &[
                RmsErrorWhole,
                MaxErrorWhole,
                RmsErrorSettled,
                MaxErrorSettled,
                Iae,
                OvershootPctMax,
                SettlingTimeMean,
                SteadyStateErrorMax,
            ],
        ),
        condition_spec(
            "diving control",
            d,
            &DIVING_SETS,
            &[
                "energy (rad^2 s)",
                "TV (rad)",
                "saturated (s)",
                "saturated per step, max (s)",
                "RMS e (rad)",
                "max abs e (rad)",
                "RMS(e - e_hat) (rad)",
                "max abs sigma",
            ],
            &[
                ControlEnergy,
                ControlTotalVariation,
                TimeSaturated,
                TimeSaturatedPerStepMax,
                RmsE,
                MaxAbsE,
                RmsEMinusEHat,
                MaxAbsSigma,
            ],
        ),
    ];
    all.extend(study_specs());
    all
}

fn study_specs() -> Vec<Spec> {
    vec![tau_spec(), eq55_spec(), sway_spec(), offset_spec()]
}

/// `studies/tau_*`: UDE-SMC's tau on the 40 % disturbed conditions.
fn tau_spec() -> Spec {
    use PlaneMetric::*;
    let (s, d) = (Plane::Steering, Plane::Diving);
    let rows = TAUS
        .iter()
        .map(|tau| {
            let set = format!("tau-{tau}");
            let cells = vec![
                cell("studies/tau_steering", &set, s, RmsErrorWhole),
                cell("studies/tau_steering", &set, s, RmsErrorSettled),
                cell("studies/tau_steering", &set, s, RmsEMinusEHat),
                cell("studies/tau_diving", &set, d, RmsErrorWhole),
                cell("studies/tau_diving", &set, d, RmsErrorSettled),
                cell("studies/tau_diving", &set, d, RmsEMinusEHat),
                cell("studies/tau_diving", &set, d, ControlTotalVariation),
            ];
            (vec![(*tau).to_owned()], cells)
        })
        .collect();
    Spec {
        id: "tau (s)",
        labels: &[],
        columns: &[
            "steering RMS err, whole (deg)",
            "steering RMS err, settled (deg)",
            "steering RMS(e - e_hat) (rad)",
            "diving RMS err, whole (m)",
            "diving RMS err, settled (m)",
            "diving RMS(e - e_hat) (rad)",
            "diving TV (rad)",
        ],
        rows,
    }
}

/// `studies/eq55_*`: SMC with and without the `S x_d_dot` term, nominal.
fn eq55_spec() -> Spec {
    use PlaneMetric::*;
    let planes = [
        (Plane::Steering, "studies/eq55_steering"),
        (Plane::Diving, "studies/eq55_diving"),
    ];
    let rows = planes
        .into_iter()
        .flat_map(|(plane, scene)| {
            ["smc", "smc-eq55"].map(|set| {
                let cells = [
                    RmsErrorWhole,
                    MaxErrorWhole,
                    RmsErrorSettled,
                    SteadyStateErrorMax,
                    ControlTotalVariation,
                ]
                .map(|m| cell(scene, set, plane, m))
                .to_vec();
                (vec![plane.to_string(), set.to_owned()], cells)
            })
        })
        .collect();
    Spec {
        id: "eq. 55 plane",
        labels: &["controller"],
        columns: &[
            "RMS err, whole (deg or m)",
            "max err, whole",
            "RMS err, settled",
            "ss error",
            "TV (rad)",
        ],
        rows,
    }
}

/// `studies/no_sway` against `steering_nominal`: the steering reference with `v_d = 0`.
fn sway_spec() -> Spec {
    use PlaneMetric::*;
    let rows = [
        ("steering_nominal", "computed"),
        ("studies/no_sway", "zero"),
    ]
    .into_iter()
    .flat_map(|(scene, vd)| {
        ["ude-smc", "smc", "pid"].map(|set| {
            let cells = [
                RmsErrorWhole,
                MaxErrorWhole,
                RmsErrorSettled,
                SteadyStateErrorMax,
            ]
            .map(|m| cell(scene, set, Plane::Steering, m))
            .to_vec();
            (vec![vd.to_owned(), set.to_owned()], cells)
        })
    })
    .collect();
    Spec {
        id: "v_d",
        labels: &["controller"],
        columns: &[
            "RMS err, whole (deg)",
            "max err, whole (deg)",
            "RMS err, settled (deg)",
            "ss error (deg)",
        ],
        rows,
    }
}

/// `studies/heading_offset`: reaching the surface from a 10 deg initial heading error.
fn offset_spec() -> Spec {
    use PlaneMetric::*;
    let rows = ["ude-smc", "smc"]
        .map(|set| {
            let cells = [
                SigmaReachTime,
                MaxAbsSigma,
                RmsErrorWhole,
                MaxErrorWhole,
                RmsErrorSettled,
                ControlTotalVariation,
            ]
            .map(|m| cell("studies/heading_offset", set, Plane::Steering, m))
            .to_vec();
            (vec![set.to_owned()], cells)
        })
        .to_vec();
    Spec {
        id: "heading offset",
        labels: &[],
        columns: &[
            "sigma reach time (s)",
            "max abs sigma",
            "RMS err, whole (deg)",
            "max err, whole (deg)",
            "RMS err, settled (deg)",
            "TV (rad)",
        ],
        rows,
    }
}

/// Run every scene the tables name (each once, in-process, no files written) and fill the
/// tables. `dir` is `scenes/paper`.
pub fn compute(dir: &Path) -> Result<Vec<Table>, Box<dyn std::error::Error>> {
    let specs = specs();
    let mut runs: BTreeMap<String, Vec<RunMetrics>> = BTreeMap::new();
    for spec in &specs {
        for (_, cells) in &spec.rows {
            for c in cells {
                if !runs.contains_key(c.scene.as_str()) {
                    let metrics = run_scene(&dir.join(format!("{}.toml", c.scene)))?;
                    runs.insert(c.scene.clone(), metrics);
                }
            }
        }
    }
    specs
        .into_iter()
        .map(|spec| {
            let rows = spec
                .rows
                .iter()
                .map(|(labels, cells)| {
                    let values = cells
                        .iter()
                        .map(|c| value(&runs, c))
                        .collect::<Result<Vec<f64>, String>>()?;
                    Ok((labels.clone(), values))
                })
                .collect::<Result<Vec<_>, String>>()?;
            let header = std::iter::once(spec.id)
                .chain(spec.labels.iter().copied())
                .chain(spec.columns.iter().copied())
                .map(str::to_owned)
                .collect();
            Ok(Table {
                id: spec.id,
                header,
                rows,
            })
        })
        .collect()
}

fn value(runs: &BTreeMap<String, Vec<RunMetrics>>, c: &Cell) -> Result<f64, String> {
    let metrics = runs
        .get(c.scene.as_str())
        .and_then(|r| r.iter().find(|m| m.controller == c.controller))
        .and_then(|m| m.plane(c.plane))
        .ok_or_else(|| format!("{}: no {} set on {}", c.scene, c.controller, c.plane))?;
    Ok(shown(c.metric, metrics, c.plane))
}

fn run_scene(path: &Path) -> Result<Vec<RunMetrics>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let scene = SceneSource::new(path, text).parse()?;
    let plan = Plan::resolve(&scene)?;
    let outcome = fathom_sim::run(&plan, &mut [], &AtomicBool::new(false), &mut |_, _| {})?;
    if let Some(f) = outcome.failures.first() {
        return Err(format!("{}: {f}", path.display()).into());
    }
    Ok(outcome.metrics)
}

/// A number with three significant digits, as the tables print it; "-" for NaN.
pub fn fmt3(x: f64) -> String {
    if x.is_nan() {
        return "-".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let exp = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&exp) {
        let s = format!("{x:.2e}");
        return s;
    }
    let decimals = (2 - exp).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The table as GitHub Markdown.
pub fn markdown(t: &Table) -> String {
    let labels = t.header.len() - t.rows.first().map_or(0, |r| r.1.len());
    let mut out = format!("| {} |\n|", t.header.join(" | "));
    for i in 0..t.header.len() {
        out.push_str(if i < labels { "---|" } else { "---:|" });
    }
    out.push('\n');
    for (l, v) in &t.rows {
        let cells: Vec<String> = l
            .iter()
            .cloned()
            .chain(v.iter().map(|&x| fmt3(x)))
            .collect();
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out
}

/// Every cell as CSV `table,row,column,value` (value in the shortest round-trip form).
pub fn to_csv(tables: &[Table]) -> Result<String, Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["table", "row", "column", "value"])?;
    for t in tables {
        for ((row, column), x) in cells(t) {
            w.write_record([t.id, &row, column, &format!("{x:e}")])?;
        }
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}

/// A table's cells: (row labels joined by a space, column header) and value.
pub fn cells(t: &Table) -> impl Iterator<Item = ((String, &str), f64)> + '_ {
    let labels = t.header.len() - t.rows.first().map_or(0, |r| r.1.len());
    t.rows.iter().flat_map(move |(l, v)| {
        t.header[labels..]
            .iter()
            .zip(v)
            .map(move |(c, &x)| ((l.join(" "), c.as_str()), x))
    })
}
