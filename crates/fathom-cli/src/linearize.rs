//! `fathom linearize`: trim, the full Jacobians, and the reduced steering and diving models.

use clap::Args;
use fathom_model::Actuated;
use fathom_model::linearize::{
    LinearModel, Linearization, RIGID_BODY_STATES, TrimOf, linearize, trim,
};
use fathom_model::vehicles::VehicleVisitor;
use fathom_model::{AnyVehicle, BuiltIn};
use serde_json::{Value, json};

use crate::failure::{Failure, bad_input};
use crate::vehicle::VehicleKind;

/// Trim the vehicle at a speed and print its linearization.
#[derive(Debug, Args)]
#[command(
    after_help = "Prints the trim (propeller speed and attitude of straight-and-level \
    flight), the 12x12 A (states u v w p q r x y z phi theta psi) and B (fin deflections, \
    actuator lag left out), and the reduced steering [v r psi] and diving [q theta z] \
    models, each as the Jacobian sub-block and (NPS AUV II) the seed paper's eq. 14 and 19, \
    with eigenvalues and controllability. --json prints the same as JSON (keys in \
    docs/LINEARIZATION.md).\n\nExamples:\n  fathom linearize --vehicle nps-auv2 --speed 1.2\n  \
    fathom linearize --vehicle nps-auv2 --speed 1.83 --json > lin.json"
)]
pub struct LinearizeArgs {
    /// Which vehicle model.
    #[arg(long, value_parser = crate::vehicle::parser())]
    vehicle: VehicleKind,
    /// Trim forward speed u0 (m/s).
    #[arg(long)]
    speed: f64,
    /// Trim depth (m); it does not enter the dynamics.
    #[arg(long, default_value_t = 10.0)]
    depth: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The models a report shows for one plane.
pub struct PlaneModels {
    pub jacobian: LinearModel,
    pub paper: Option<LinearModel>,
}

/// Everything `linearize` reports, for either vehicle.
pub struct Report {
    pub vehicle: &'static str,
    pub speed: f64,
    pub depth: f64,
    pub trim_json: Value,
    pub trim_text: String,
    pub lin: Linearization,
    pub steering: PlaneModels,
    /// None for a vehicle without a diving input (a surface vessel).
    pub diving: Option<PlaneModels>,
    pub diving_with_heave: Option<PlaneModels>,
}

fn trim_summary<V: Actuated>(t: &TrimOf<V>) -> (Value, String) {
    let j = json!({
        "n_rpm": t.n_rpm,
        "w": t.w,
        "theta": t.theta,
        "delta_s": t.delta_s,
        "v": t.v,
        "phi": t.phi,
        "delta_r": t.delta_r,
        "residual": t.residual,
        "iterations": t.iterations,
    });
    let s = format!(
        "n = {:.9} rpm, theta = {:.3e} deg, w = {:.3e} m/s, delta_s = {:.3e} deg, \
         phi = {:.3e} deg, v = {:.3e} m/s, delta_r = {:.3e} deg\n  residual max|x_dot| = {:.3e} \
         ({} Newton iterations)",
        t.n_rpm,
        t.theta.to_degrees(),
        t.w,
        t.delta_s.to_degrees(),
        t.phi.to_degrees(),
        t.v,
        t.delta_r.to_degrees(),
        t.residual,
        t.iterations
    );
    (j, s)
}

fn report_for<V: Actuated>(
    v: &V,
    speed: f64,
    depth: f64,
    paper: impl Fn(&V, &TrimOf<V>) -> Option<[LinearModel; 3]>,
) -> Result<Report, Failure> {
    let t = trim(v, speed, depth).map_err(Failure::input)?;
    let lin = linearize(v, &t).map_err(Failure::run)?;
    let (trim_json, trim_text) = trim_summary::<V>(&t);
    let [ps, pd, pd4] = match paper(v, &t) {
        Some([a, b, c]) => [Some(a), Some(b), Some(c)],
        None => [None, None, None],
    };
    Ok(Report {
        vehicle: V::NAME,
        speed,
        depth,
        trim_json,
        trim_text,
        steering: PlaneModels {
            jacobian: lin.steering(),
            paper: ps,
        },
        diving: lin.diving().map(|jacobian| PlaneModels {
            jacobian,
            paper: pd,
        }),
        diving_with_heave: lin.diving_with_heave().map(|jacobian| PlaneModels {
            jacobian,
            paper: pd4,
        }),
        lin,
    })
}

/// Trim and linearize a vehicle (shared with `validate`).
pub fn report(kind: VehicleKind, speed: f64, depth: f64) -> Result<Report, Failure> {
    if !speed.is_finite() || !depth.is_finite() {
        return Err(bad_input(format!(
            "--speed and --depth must be finite numbers (got {speed}, {depth})"
        )));
    }
    struct Reporter(f64, f64);
    impl VehicleVisitor for Reporter {
        type Output = Result<Report, Failure>;
        fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
            report_for(v, self.0, self.1, |v, t| {
                v.paper_models(t.speed, t.n_rpm)
                    .map(|p| [p.steering, p.diving, p.diving_with_heave])
            })
        }
    }
    AnyVehicle::default_of(kind).visit(Reporter(speed, depth))
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| json!(m.row(r).iter().copied().collect::<Vec<f64>>()))
            .collect(),
    )
}

fn model_json(m: &LinearModel) -> Value {
    json!({
        "A": rows(&m.a),
        "b": m.b.iter().copied().collect::<Vec<f64>>(),
        "eigenvalues": m.eigenvalues().iter().map(|(re, im)| json!([re, im])).collect::<Vec<_>>(),
        "controllable": m.is_controllable(),
        "controllability_singular_values": m.controllability_singular_values(),
    })
}

fn plane_json(p: &PlaneModels) -> Value {
    json!({
        "states": p.jacobian.states,
        "input": p.jacobian.input,
        "output": p.jacobian.output,
        "jacobian": model_json(&p.jacobian),
        "paper": p.paper.as_ref().map(model_json),
    })
}

impl Report {
    /// The JSON document (keys documented in docs/LINEARIZATION.md).
    pub fn to_json(&self) -> Value {
        let a = nalgebra::DMatrix::from_fn(12, 12, |r, c| self.lin.a[(r, c)]);
        json!({
            "vehicle": self.vehicle,
            "speed": self.speed,
            "depth": self.depth,
            "trim": self.trim_json,
            "states": RIGID_BODY_STATES,
            "inputs": self.lin.input_names,
            "A": rows(&a),
            "B": rows(&self.lin.b),
            "bn": self.lin.bn.iter().copied().collect::<Vec<f64>>(),
            "steering": plane_json(&self.steering),
            "diving": self.diving.as_ref().map(plane_json),
            "diving_with_heave": self.diving_with_heave.as_ref().map(plane_json),
        })
    }

    /// The text report.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        self.matrices_text(&mut s);
        for (title, plane, paper_eq) in [
            ("Steering", Some(&self.steering), "seed eq. 14"),
            ("Diving", self.diving.as_ref(), "seed eq. 19"),
            (
                "Diving with heave",
                self.diving_with_heave.as_ref(),
                "seed eq. 18",
            ),
        ] {
            line(&mut s, String::new());
            match plane {
                Some(plane) => plane_text(&mut s, title, plane, paper_eq),
                None => line(
                    &mut s,
                    format!("{title} model: none ({} has no diving input)", self.vehicle),
                ),
            }
        }
        s
    }

    /// The trim and the full 12-state `A`, `B` and `bn`.
    fn matrices_text(&self, s: &mut String) {
        line(
            s,
            format!(
                "{} trimmed at u0 = {} m/s, depth {} m",
                self.vehicle, self.speed, self.depth
            ),
        );
        line(s, format!("  {}", self.trim_text));
        line(s, String::new());
        line(
            s,
            format!(
                "A (12x12): rows x_dot of, columns d/d of {}",
                RIGID_BODY_STATES.join(" ")
            ),
        );
        for (r, name) in RIGID_BODY_STATES.iter().enumerate() {
            let cells: Vec<String> = (0..12)
                .map(|c| format!("{:11.3e}", self.lin.a[(r, c)]))
                .collect();
            line(s, format!("  {name:<6}{}", cells.join("")));
        }
        line(s, String::new());
        line(
            s,
            format!(
                "B (12x{}): columns {}",
                self.lin.input_names.len(),
                self.lin.input_names.join(" ")
            ),
        );
        for (r, name) in RIGID_BODY_STATES.iter().enumerate() {
            let cells: Vec<String> = (0..self.lin.b.ncols())
                .map(|c| format!("{:11.3e}", self.lin.b[(r, c)]))
                .collect();
            line(
                s,
                format!(
                    "  {name:<6}{}   bn {:10.3e} /rpm",
                    cells.join(""),
                    self.lin.bn[r]
                ),
            );
        }
    }
}

/// Append `text` and a line end.
fn line(s: &mut String, text: String) {
    s.push_str(&text);
    s.push('\n');
}

/// A plane's models: the Jacobian sub-block and, when the vehicle has one, the seed
/// paper's model (`paper_eq`).
fn plane_text(s: &mut String, title: &str, plane: &PlaneModels, paper_eq: &str) {
    line(
        s,
        format!(
            "{title} model: states [{}], input {}, output {}",
            plane.jacobian.states.join(" "),
            plane.jacobian.input,
            plane.jacobian.output
        ),
    );
    model_text(s, "Jacobian sub-block", &plane.jacobian);
    if let Some(p) = &plane.paper {
        model_text(s, paper_eq, p);
    }
}

/// One linear model: `[A | b]`, its eigenvalues and its controllability.
fn model_text(s: &mut String, label: &str, m: &LinearModel) {
    line(s, format!("  {label}:"));
    for r in 0..m.a.nrows() {
        let cells: Vec<String> = (0..m.a.ncols())
            .map(|c| format!("{:12.4e}", m.a[(r, c)]))
            .collect();
        line(
            s,
            format!(
                "    {:<6}{}  | {:12.4e}",
                m.states[r],
                cells.join(""),
                m.b[r]
            ),
        );
    }
    let eig: Vec<String> = m
        .eigenvalues()
        .iter()
        .map(|(re, im)| {
            if *im == 0.0 {
                format!("{re:.6}")
            } else {
                format!("{re:.6}{im:+.6}i")
            }
        })
        .collect();
    line(s, format!("    eigenvalues: {}", eig.join(", ")));
    let sv = m.controllability_singular_values();
    line(
        s,
        format!(
            "    controllable: {} (controllability singular values {:.3e} .. {:.3e})",
            if m.is_controllable() { "yes" } else { "no" },
            sv.first().copied().unwrap_or(0.0),
            sv.last().copied().unwrap_or(0.0)
        ),
    );
}

/// Run `fathom linearize`.
pub fn run(args: &LinearizeArgs) -> Result<(), Failure> {
    let r = report(args.vehicle, args.speed, args.depth)?;
    let out = if args.json {
        serde_json::to_string_pretty(&r.to_json()).map_err(Failure::run)? + "\n"
    } else {
        r.to_text()
    };
    out!("{out}")?;
    Ok(())
}
