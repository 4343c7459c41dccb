//! `fathom run --plots DIR`: SVG figures in the style of the seed paper's (output and
//! reference, fin, sliding surface, e and e_hat), one file per plane, all controllers of the
//! scene overlaid.

use std::path::Path;

use fathom_model::Plane;
use fathom_sim::{MemoryRecorder, PlaneSample};
use plotters::prelude::*;

use fathom::output::OutputSet;

type Pick = fn(&PlaneSample) -> f64;
/// `(t, value)` points of one line.
type Curve = Vec<(f64, f64)>;
type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The controllers' colours in every SVG (the runs of a figure, the boxes of a sweep's
/// plots), in scene order, repeating beyond six.
pub(crate) const COLOURS: [RGBColor; 6] = [
    RGBColor(230, 120, 30),
    RGBColor(40, 120, 220),
    RGBColor(60, 170, 80),
    RGBColor(200, 60, 160),
    RGBColor(120, 90, 40),
    RGBColor(20, 20, 20),
];

/// At most this many points a line (a longer run is drawn from every n-th sample).
const POINTS: usize = 2000;

/// One panel of a figure: a solid line per run and, where it has one, a dashed second line
/// (the prefiltered reference beside the output, e_hat beside e), both times `scale`.
struct Panel {
    label: String,
    main: Pick,
    second: Option<Pick>,
    scale: f64,
}

/// One run's lines in a panel: its name, the solid line and the dashed one.
type RunLines = (String, Curve, Curve);

/// Add `<dir>/<scene>_<plane>.svg` to `outputs` for each plane that was logged.
pub fn write(
    outputs: &mut OutputSet,
    dir: &Path,
    scene: &str,
    mem: &MemoryRecorder,
) -> anyhow::Result<()> {
    let runs: Vec<String> = mem
        .info
        .as_ref()
        .map(|i| i.runs.clone())
        .unwrap_or_default();
    for plane in Plane::ALL {
        if !mem.samples.iter().any(|(_, s)| s.plane(plane).is_some()) {
            continue;
        }
        let svg = figure(scene, plane, &runs, mem)?;
        outputs.write(&dir.join(format!("{scene}_{plane}.svg")), svg.as_bytes())?;
    }
    Ok(())
}

/// The seed paper's four panels for `plane`: output (in its display unit) with the
/// prefiltered reference, fin, sliding surface, e with e_hat.
fn panels(plane: Plane, mem: &MemoryRecorder) -> [Panel; 4] {
    let (unit, scale) = plane.display_unit();
    let fin = match &mem.info {
        Some(i) => format!("{} ({})", i.inputs[plane], i.input_unit),
        None => format!("{} (rad)", plane.fin_name()),
    };
    [
        Panel {
            label: format!("{} ({unit})", plane.output_name()),
            main: |p| p.x[2],
            second: Some(|p| p.x_d[2]),
            scale,
        },
        Panel {
            label: fin,
            main: |p| p.u,
            second: None,
            scale: 1.0,
        },
        Panel {
            label: "sigma".into(),
            main: |p| p.sigma,
            second: None,
            scale: 1.0,
        },
        Panel {
            label: "e (solid), e_hat (dashed) (rad)".into(),
            main: |p| p.e,
            second: Some(|p| p.e_hat),
            scale: 1.0,
        },
    ]
}

/// The SVG of `plane`'s figure, every run overlaid.
fn figure(
    scene: &str,
    plane: Plane,
    runs: &[String],
    mem: &MemoryRecorder,
) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 1000)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&format!("{scene}: {plane}"), ("sans-serif", 20))?;
        for (area, panel) in root.split_evenly((4, 1)).iter().zip(panels(plane, mem)) {
            let lines: Vec<RunLines> = runs
                .iter()
                .map(|run| run_lines(mem, run, plane, &panel))
                .collect();
            draw_panel(area, &panel.label, &lines)?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// `run`'s lines in `panel`, at most [`POINTS`] points each, without the non-finite ones
/// (e_hat of a controller without an estimate).
fn run_lines(mem: &MemoryRecorder, run: &str, plane: Plane, panel: &Panel) -> RunLines {
    let pts: Vec<(f64, PlaneSample)> = mem
        .samples
        .iter()
        .filter(|(r, _)| r == run)
        .filter_map(|(_, s)| s.plane(plane).map(|p| (s.t, p)))
        .collect();
    let every = (pts.len() / POINTS).max(1);
    let line = |pick: Pick| -> Curve {
        pts.iter()
            .step_by(every)
            .map(|(t, p)| (*t, pick(p) * panel.scale))
            .filter(|(_, v)| v.is_finite())
            .collect()
    };
    let second = panel.second.map(line).unwrap_or_default();
    (run.to_owned(), line(panel.main), second)
}

/// One panel's axes, lines and legend; nothing when no run has a finite value in it.
fn draw_panel(area: &Area, label: &str, lines: &[RunLines]) -> anyhow::Result<()> {
    let all = lines.iter().flat_map(|(_, a, b)| a.iter().chain(b.iter()));
    let (t_end, lo, hi) = all.fold(
        (1.0f64, f64::INFINITY, f64::NEG_INFINITY),
        |(t, lo, hi), (x, y)| (t.max(*x), lo.min(*y), hi.max(*y)),
    );
    if !lo.is_finite() {
        return Ok(());
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(28)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(label)
        // A tick at zero computed as 1e-16 reads as zero.
        .y_label_formatter(&|y| fathom_cli::paper::fmt3(if y.abs() < 1e-12 { 0.0 } else { *y }))
        .draw()?;
    for (i, (run, main, second)) in lines.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(main.iter().copied(), c.stroke_width(2)))?
            .label(run.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        if !second.is_empty() {
            chart.draw_series(DashedLineSeries::new(
                second.iter().copied(),
                6,
                4,
                c.mix(0.6).stroke_width(1),
            ))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;
    Ok(())
}
