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
        let get = |s: &fathom_sim::Sample| s.plane(plane);
        if !mem.samples.iter().any(|(_, s)| get(s).is_some()) {
            continue;
        }
        let (unit, scale) = plane.display_unit();
        let out_label = format!("{} ({unit})", plane.output_name());
        let fin = match &mem.info {
            Some(i) => format!("{} ({})", i.inputs[plane], i.input_unit),
            None => format!("{} (rad)", plane.fin_name()),
        };
        let panels: [(&str, Pick, f64); 4] = [
            (&out_label, |p| p.x[2], scale),
            (&fin, |p| p.u, 1.0),
            ("sigma", |p| p.sigma, 1.0),
            ("e (solid), e_hat (dashed) (rad)", |p| p.e, 1.0),
        ];
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 1000)).into_drawing_area();
            root.fill(&WHITE)?;
            let root = root.titled(&format!("{scene}: {plane}"), ("sans-serif", 20))?;
            let areas = root.split_evenly((4, 1));
            let colours = [
                RGBColor(230, 120, 30),
                RGBColor(40, 120, 220),
                RGBColor(60, 170, 80),
                RGBColor(200, 60, 160),
                RGBColor(120, 90, 40),
                RGBColor(20, 20, 20),
            ];
            for (area, (label, pick, sc)) in areas.iter().zip(panels) {
                let series: Vec<(String, Curve, Curve)> = runs
                    .iter()
                    .map(|run| {
                        let pts: Vec<(f64, PlaneSample)> = mem
                            .samples
                            .iter()
                            .filter(|(r, _)| r == run)
                            .filter_map(|(_, s)| get(s).map(|p| (s.t, p)))
                            .collect();
                        let every = (pts.len() / 2000).max(1);
                        let main = pts
                            .iter()
                            .step_by(every)
                            .map(|(t, p)| (*t, pick(p) * sc))
                            .filter(|(_, v)| v.is_finite())
                            .collect();
                        let second = pts
                            .iter()
                            .step_by(every)
                            .map(|(t, p)| {
                                (
                                    *t,
                                    if label.starts_with("e ") {
                                        p.e_hat
                                    } else if label == out_label {
                                        p.x_d[2] * sc
                                    } else {
                                        f64::NAN
                                    },
                                )
                            })
                            .filter(|(_, v)| v.is_finite())
                            .collect();
                        (run.clone(), main, second)
                    })
                    .collect();
                let all = series.iter().flat_map(|(_, a, b)| a.iter().chain(b.iter()));
                let (t_end, lo, hi) = all.fold(
                    (1.0f64, f64::INFINITY, f64::NEG_INFINITY),
                    |(t, lo, hi), (x, y)| (t.max(*x), lo.min(*y), hi.max(*y)),
                );
                if !lo.is_finite() {
                    continue;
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
                    .y_label_formatter(&|y| {
                        fathom::paper::fmt3(if y.abs() < 1e-12 { 0.0 } else { *y })
                    })
                    .draw()?;
                for (i, (run, main, second)) in series.iter().enumerate() {
                    let c = colours[i % colours.len()];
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
            }
            root.present()?;
        }
        let path = dir.join(format!("{scene}_{plane}.svg"));
        outputs.write(&path, svg.as_bytes())?;
    }
    Ok(())
}
