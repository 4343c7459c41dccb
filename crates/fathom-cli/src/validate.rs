//! `fathom validate`: how far the linear steering and diving models can be trusted.
//!
//! The nonlinear vehicle and its linear models are driven from the trim with the same fin
//! input (step, doublet, sine, A/A zig-zag) at several amplitudes and speeds; each linear
//! output is scored against the nonlinear one by the NRMSE fit (100 % is perfect) and its
//! largest error, and the table says at which amplitude the fit first drops below 90 %.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use fathom_model::Actuated;
use fathom_model::fidelity::{Fit, Manoeuvre, ManoeuvreSpec, Plane, Response, fit, run_manoeuvre};
use fathom_model::linearize::{LinearModel, TrimOf, linearize, trim};
use fathom_model::vehicles::VehicleVisitor;
use fathom_model::{AnyVehicle, BuiltIn};
use serde_json::json;

use crate::failure::{Failure, bad_input};
use crate::vehicle::VehicleKind;
use fathom::output::OutputSet;

/// Compare the nonlinear vehicle with its linear models over standard manoeuvres.
#[derive(Debug, Args)]
#[command(
    after_help = "Models compared: `jacobian`, the exact sub-block of the numerical \
    linearization, and (NPS AUV II) `paper`, the seed paper's eq. 14 (steering) and eq. 19 \
    (diving); for diving also `jacobian-w` and `paper-w`, the models with heave [w q theta z] \
    (the Jacobian block and eq. 18). Manoeuvres: step (fin +A from t = 1 s), doublet (+A 10 s, -A 10 s), sine \
    (A sin(2 pi t / 20 s)), zigzag (A/A on heading, or on pitch for diving); 60 s each, \
    zigzag 120 s; RK4 at 0.02 s. The NPS AUV II tops out at 1.885 m/s (1500 rpm).\n\n\
    Examples:\n  fathom validate --vehicle nps-auv2 --speed 1.2\n  \
    fathom validate --vehicle nps-auv2 --speed 0.8,1.2,1.8 --json fit.json --plots plots/"
)]
pub struct ValidateArgs {
    /// Which vehicle model.
    #[arg(long, value_parser = crate::vehicle::parser())]
    vehicle: VehicleKind,
    /// Trim speeds (m/s), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1.2")]
    speed: Vec<f64>,
    /// Fin amplitudes (deg), comma-separated.
    #[arg(
        long = "amplitudes-deg",
        value_delimiter = ',',
        default_value = "2,5,10,15,20"
    )]
    amplitudes_deg: Vec<f64>,
    /// Trim depth (m).
    #[arg(long, default_value_t = 30.0)]
    depth: f64,
    /// Write the results as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write SVG plots (nonlinear and linear responses overlaid) into this folder.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Write a Markdown summary (fit per amplitude) to this file.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Write a Rerun recording of the overlays (entity
    /// `validate/<plane>/<input>/u<speed>/a<amplitude>deg/<model>`, psi in deg, z in m).
    #[arg(long)]
    recording: Option<PathBuf>,
}

const H: f64 = 0.02;

/// One manoeuvre at one speed and amplitude, with the fit of each linear model.
struct Case {
    plane: Plane,
    manoeuvre: Manoeuvre,
    speed: f64,
    /// Index of the speed in the arguments (compared instead of the float).
    speed_ix: usize,
    amplitude_deg: f64,
    /// Index of the amplitude in the arguments.
    amp_ix: usize,
    fits: Vec<(&'static str, Fit)>,
    response: Response,
}

fn cases_for<V: Actuated>(
    v: &V,
    args: &ValidateArgs,
    paper: impl Fn(&V, &TrimOf<V>, Plane) -> Vec<(&'static str, LinearModel)>,
) -> Result<Vec<Case>, Failure> {
    // Check every speed before running anything.
    let mut trims = Vec::new();
    for &speed in &args.speed {
        trims.push(trim(v, speed, args.depth).map_err(Failure::input)?);
    }
    let mut cases = Vec::new();
    for (speed_ix, t) in trims.iter().enumerate() {
        let lin = linearize(v, t).map_err(Failure::run)?;
        for plane in [Plane::Steering, Plane::Diving] {
            let mut owned: Vec<(&'static str, LinearModel)> = match plane {
                Plane::Steering => vec![("jacobian", lin.steering())],
                Plane::Diving => match (lin.diving(), lin.diving_with_heave()) {
                    (Some(d), Some(dw)) => vec![("jacobian", d), ("jacobian-w", dw)],
                    _ => continue, // no diving input (a surface vessel)
                },
            };
            owned.extend(paper(v, t, plane));
            let models: Vec<(&'static str, &LinearModel)> =
                owned.iter().map(|(n, m)| (*n, m)).collect();
            let refs: Vec<&LinearModel> = models.iter().map(|(_, m)| *m).collect();
            for manoeuvre in Manoeuvre::ALL {
                for (amp_ix, &amp) in args.amplitudes_deg.iter().enumerate() {
                    let spec = ManoeuvreSpec {
                        plane,
                        manoeuvre,
                        amplitude: amp.to_radians(),
                        duration: if manoeuvre == Manoeuvre::ZigZag {
                            120.0
                        } else {
                            60.0
                        },
                        h: H,
                    };
                    let response = run_manoeuvre(v, t, &refs, &spec).map_err(|e| {
                        Failure::run(anyhow::anyhow!(
                            "{} {} at {} m/s, {amp} deg: {e}",
                            plane.name(),
                            manoeuvre.name(),
                            t.speed
                        ))
                    })?;
                    let fits = models
                        .iter()
                        .enumerate()
                        .map(|(i, (name, _))| {
                            (*name, fit(&response.nonlinear, &response.linear[i]))
                        })
                        .collect();
                    cases.push(Case {
                        plane,
                        manoeuvre,
                        speed: t.speed,
                        speed_ix,
                        amplitude_deg: amp,
                        amp_ix,
                        fits,
                        response,
                    });
                }
            }
        }
    }
    Ok(cases)
}

fn unit(plane: Plane) -> (&'static str, f64) {
    match plane {
        Plane::Steering => ("psi (deg)", 180.0 / std::f64::consts::PI),
        Plane::Diving => ("z (m)", 1.0),
    }
}

/// The smallest amplitude at which the fit is below 90 %, per (plane, manoeuvre, speed, model).
type Breakdown = (Plane, Manoeuvre, usize, f64, &'static str, Option<f64>);

fn breakdown(cases: &[Case]) -> Vec<Breakdown> {
    let mut out: Vec<Breakdown> = Vec::new();
    for c in cases {
        for (model, f) in &c.fits {
            let below = f.nrmse_fit_pct.is_nan() || f.nrmse_fit_pct < 90.0;
            match out.iter_mut().find(|o| {
                o.0 == c.plane && o.1 == c.manoeuvre && o.2 == c.speed_ix && o.4 == *model
            }) {
                Some(o) => {
                    if below && o.5.is_none_or(|a| c.amplitude_deg < a) {
                        o.5 = Some(c.amplitude_deg);
                    }
                }
                None => out.push((
                    c.plane,
                    c.manoeuvre,
                    c.speed_ix,
                    c.speed,
                    model,
                    below.then_some(c.amplitude_deg),
                )),
            }
        }
    }
    out
}

fn table(cases: &[Case]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<9} {:<8} {:>6} {:>7} {:<9} {:>8} {:>12}",
        "plane", "input", "u0", "A(deg)", "model", "fit(%)", "max error"
    );
    for c in cases {
        let (label, scale) = unit(c.plane);
        for (model, f) in &c.fits {
            let _ = writeln!(
                s,
                "{:<9} {:<8} {:>6.2} {:>7.1} {:<9} {:>8.2} {:>9.4} {}",
                c.plane.name(),
                c.manoeuvre.name(),
                c.speed,
                c.amplitude_deg,
                model,
                f.nrmse_fit_pct,
                f.max_error * scale,
                label.split(' ').nth(1).unwrap_or("")
            );
        }
    }
    let _ = writeln!(s, "\nAmplitude at which the fit first drops below 90 %:");
    for (plane, m, _, speed, model, amp) in breakdown(cases) {
        let _ = writeln!(
            s,
            "  {:<9} {:<8} u0 {:>5.2} {:<9} {}",
            plane.name(),
            m.name(),
            speed,
            model,
            amp.map_or(
                "stays >= 90 % up to the largest amplitude".to_owned(),
                |a| format!("{a} deg")
            )
        );
    }
    s
}

/// Markdown: one row per (plane, input, speed, model), one column of fit (%) per amplitude,
/// and the amplitude where the fit first drops below 90 %.
fn markdown(args: &ValidateArgs, cases: &[Case]) -> String {
    let mut s = String::new();
    let amps: Vec<String> = args
        .amplitudes_deg
        .iter()
        .map(|a| format!("{a} deg"))
        .collect();
    let _ = writeln!(
        s,
        "| plane | input | u0 (m/s) | model | {} | < 90 % from |",
        amps.join(" | ")
    );
    let _ = writeln!(s, "|---|---|---|---|{}---|", "---:|".repeat(amps.len()));
    for (plane, m, speed_ix, speed, model, below) in breakdown(cases) {
        let fits: Vec<String> = (0..args.amplitudes_deg.len())
            .map(|amp_ix| {
                cases
                    .iter()
                    .find(|c| {
                        c.plane == plane
                            && c.manoeuvre == m
                            && c.speed_ix == speed_ix
                            && c.amp_ix == amp_ix
                    })
                    .and_then(|c| c.fits.iter().find(|(n, _)| *n == model))
                    .map_or("-".to_owned(), |(_, f)| format!("{:.1}", f.nrmse_fit_pct))
            })
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {speed} | {model} | {} | {} |",
            plane.name(),
            m.name(),
            fits.join(" | "),
            below.map_or("-".to_owned(), |a| format!("{a} deg"))
        );
    }
    s
}

fn to_json(args: &ValidateArgs, cases: &[Case]) -> serde_json::Value {
    json!({
        "vehicle": args.vehicle.name(),
        "depth": args.depth,
        "step_secs": H,
        "cases": cases.iter().map(|c| json!({
            "plane": c.plane.name(),
            "manoeuvre": c.manoeuvre.name(),
            "speed": c.speed,
            "amplitude_deg": c.amplitude_deg,
            "output": match c.plane { Plane::Steering => "psi (rad)", Plane::Diving => "z (m)" },
            "fits": c.fits.iter().map(|(m, f)| json!({"model": m, "nrmse_fit_pct": f.nrmse_fit_pct, "max_error": f.max_error})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "fit_below_90_from_deg": breakdown(cases).iter().map(|(p, m, _, s, model, a)| json!({
            "plane": p.name(), "manoeuvre": m.name(), "speed": s, "model": model, "amplitude_deg": a,
        })).collect::<Vec<_>>(),
    })
}

fn plot(cases: &[&Case], title: &str) -> anyhow::Result<String> {
    use plotters::prelude::*;
    let mut svg = String::new();
    {
        let n = cases.len().max(1);
        let root =
            SVGBackend::with_string(&mut svg, (900, 220 * n as u32 + 40)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 20))?;
        let panels = root.split_evenly((n, 1));
        for (panel, c) in panels.iter().zip(cases) {
            let (label, scale) = unit(c.plane);
            let r = &c.response;
            let all = r
                .nonlinear
                .iter()
                .chain(r.linear.iter().flatten())
                .map(|v| v * scale);
            let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            let pad = ((hi - lo) * 0.05).max(1e-6);
            let t_end = r.t.last().copied().unwrap_or(1.0);
            // Every 10th sample (0.2 s) is plenty for the eye and keeps the files small.
            let every = 10;
            let series = |y: &'_ [f64]| -> Vec<(f64, f64)> {
                r.t.iter()
                    .zip(y)
                    .step_by(every)
                    .map(|(t, y)| (*t, y * scale))
                    .collect()
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("{} {} deg", c.manoeuvre.name(), c.amplitude_deg),
                    ("sans-serif", 14),
                )
                .margin(8)
                .x_label_area_size(28)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .y_desc(label)
                .draw()?;
            let colours = [BLUE, RED, GREEN, MAGENTA];
            chart
                .draw_series(LineSeries::new(series(&r.nonlinear), BLACK.stroke_width(2)))?
                .label("nonlinear")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            for (i, (model, f)) in c.fits.iter().enumerate() {
                let colour = colours[i % colours.len()];
                chart
                    .draw_series(LineSeries::new(series(&r.linear[i]), colour))?
                    .label(format!("{model} (fit {:.1} %)", f.nrmse_fit_pct))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .border_style(BLACK)
                .background_style(WHITE.mix(0.8))
                .draw()?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// Run `fathom validate`.
pub fn run(args: &ValidateArgs) -> Result<(), Failure> {
    check_args(args)?;
    struct Cases<'a>(&'a ValidateArgs);
    impl VehicleVisitor for Cases<'_> {
        type Output = Result<Vec<Case>, Failure>;
        fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
            cases_for(v, self.0, |v, t, plane| {
                let Some(p) = v.paper_models(t.speed, t.n_rpm) else {
                    return Vec::new();
                };
                match plane {
                    Plane::Steering => vec![("paper", p.steering)],
                    Plane::Diving => vec![("paper", p.diving), ("paper-w", p.diving_with_heave)],
                }
            })
        }
    }
    let cases = AnyVehicle::default_of(args.vehicle).visit(Cases(args))?;
    out!("{}", table(&cases))?;
    let mut outputs = OutputSet::new();
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&to_json(args, &cases)).map_err(Failure::run)?;
        outputs.write(path, text.as_bytes()).map_err(Failure::run)?;
    }
    if let Some(path) = &args.recording {
        let tmp = outputs.add(path).map_err(Failure::run)?;
        fathom_rerun::write_series(&tmp, &recording_series(&cases)).map_err(Failure::run)?;
    }
    if let Some(path) = &args.markdown {
        outputs
            .write(path, markdown(args, &cases).as_bytes())
            .map_err(Failure::run)?;
    }
    if let Some(dir) = &args.plots {
        write_plots(&mut outputs, dir, args, &cases)?;
    }
    outputs.commit(true).map_err(Failure::run)?;
    Ok(())
}

/// At least one speed and one amplitude, each amplitude in (0, 90] deg.
fn check_args(args: &ValidateArgs) -> Result<(), Failure> {
    if args.speed.is_empty() || args.amplitudes_deg.is_empty() {
        return Err(bad_input(
            "give at least one --speed and one --amplitudes-deg",
        ));
    }
    if let Some(a) = args
        .amplitudes_deg
        .iter()
        .find(|a| !(a.is_finite() && **a > 0.0 && **a <= 90.0))
    {
        return Err(bad_input(format!(
            "--amplitudes-deg: {a} is not in (0, 90] deg"
        )));
    }
    Ok(())
}

/// Every case's responses as recording series: the nonlinear one and each linear model's,
/// under `validate/<plane>/<manoeuvre>/u<speed>/a<amplitude>deg/`, in display units.
fn recording_series(cases: &[Case]) -> Vec<fathom_rerun::Series> {
    let mut series: Vec<fathom_rerun::Series> = Vec::new();
    for c in cases {
        let (_, scale) = unit(c.plane);
        let base = format!(
            "validate/{}/{}/u{}/a{}deg",
            c.plane.name(),
            c.manoeuvre.name(),
            c.speed,
            c.amplitude_deg
        );
        let r = &c.response;
        let scaled = |y: &[f64]| y.iter().map(|v| v * scale).collect::<Vec<f64>>();
        series.push((
            format!("{base}/nonlinear"),
            r.t.clone(),
            scaled(&r.nonlinear),
        ));
        for (i, (model, _)) in c.fits.iter().enumerate() {
            series.push((format!("{base}/{model}"), r.t.clone(), scaled(&r.linear[i])));
        }
    }
    series
}

/// One SVG per speed, plane and manoeuvre, every amplitude and model overlaid.
fn write_plots(
    outputs: &mut OutputSet,
    dir: &Path,
    args: &ValidateArgs,
    cases: &[Case],
) -> Result<(), Failure> {
    for (speed_ix, &speed) in args.speed.iter().enumerate() {
        for plane in [Plane::Steering, Plane::Diving] {
            for m in Manoeuvre::ALL {
                let group: Vec<&Case> = cases
                    .iter()
                    .filter(|c| c.plane == plane && c.manoeuvre == m && c.speed_ix == speed_ix)
                    .collect();
                let title = format!(
                    "{} {}: {} at u0 = {speed} m/s",
                    cases_vehicle(args),
                    plane.name(),
                    m.name()
                );
                let svg = plot(&group, &title).map_err(Failure::run)?;
                let path = dir.join(format!("{}_{}_{speed}.svg", plane.name(), m.name()));
                outputs.write(&path, svg.as_bytes()).map_err(Failure::run)?;
            }
        }
    }
    Ok(())
}

fn cases_vehicle(args: &ValidateArgs) -> &'static str {
    args.vehicle.name()
}
