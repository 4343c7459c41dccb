//! The design numbers of `docs/PAPER.md` on both linear models of the NPS AUV II at
//! 1.2 m/s: the seed paper's eq. 14/19 (what the paper scenes run) and the sub-block of the
//! numerical Jacobian. For each: the paper's sliding surfaces' poles, the closed-loop poles
//! of the paper's PID gains, the loop-shaping tuner's gains; for the paper's diving PID, the
//! range of derivative gains that would make it stable.
//!
//! Run: `cargo run --release --example paper_design`

use fathom::control::{Plant, SlidingSurface, pid};
use fathom::model::Plane;
use fathom::scene::SceneSource;
use fathom::sim::Plan;
use nalgebra::{Complex, DMatrix};

const PAPER_S: [(Plane, [f64; 3]); 2] = [
    (Plane::Steering, [0.01, 0.08, 0.05]),
    (Plane::Diving, [10.33, 30.16, -2.19]),
];
/// The paper's PID gains (Kp, Ki, Kd), Sec. 7.
const PAPER_PID: [(Plane, [f64; 3]); 2] = [
    (Plane::Steering, [3.8389, 0.12088, 4.9543]),
    (Plane::Diving, [-1.2826, -0.00204, 0.06160]),
];
/// The tuner's crossover (rad/s) per plane, as the paper scenes use it (docs/PAPER.md).
const CROSSOVER: [(Plane, f64); 2] = [(Plane::Steering, 0.5), (Plane::Diving, 0.3)];
const DERIVATIVE_FILTER: f64 = 0.1;

/// The nominal plane models a scene with `plant.model = model` designs on.
fn models(model: &str) -> Result<fathom::model::PerPlane<Plant>, Box<dyn std::error::Error>> {
    let text = format!(
        "name = \"models\"\n[vehicle]\nmodel = \"nps-auv2\"\n[plant]\nkind = \"linear\"\nplane = \"diving\"\n\
         model = \"{model}\"\nspeed = 1.2\n[simulation]\nduration = 1.0\n\
         [reference.diving]\nkind = \"constant\"\nvalue = 0.0\n[[controller]]\nname = \"c\"\ndiving = {{ kind = \"pid\", kp = 0.0, ki = 0.0, kd = 0.0 }}\n"
    );
    let scene = SceneSource::new("models.toml", text).parse()?;
    Ok(Plan::resolve(&scene)?.nominal)
}

/// The closed loop of plant `p` under PID (Kp, Ki, Kd) on `e = y - y_d` with the derivative
/// filtered by `tf`: states `[x, integral(e), filtered derivative state]` (the runner's PID).
fn pid_closed_loop(p: &Plant, [kp, ki, kd]: [f64; 3], tf: f64) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(5, 5);
    let kx = p.c * (kp + kd / tf);
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = p.a[(i, j)] + p.b[i] * kx[j];
        }
        m[(i, 3)] = p.b[i] * ki;
        m[(i, 4)] = -p.b[i] * kd / tf;
    }
    for j in 0..3 {
        m[(3, j)] = p.c[j];
        m[(4, j)] = p.c[j] / tf;
    }
    m[(4, 4)] = -1.0 / tf;
    m
}

fn poles(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut p: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    p.sort_by(|a, b| b.re.total_cmp(&a.re));
    p
}

fn show(p: &[Complex<f64>]) -> String {
    let each: Vec<String> = p
        .iter()
        .map(|z| {
            if z.im.abs() < 1e-12 {
                format!("{:.4}", z.re)
            } else {
                format!("{:.4}{:+.4}i", z.re, z.im)
            }
        })
        .collect();
    each.join(", ")
}

fn stable(p: &Plant, gains: [f64; 3]) -> bool {
    poles(&pid_closed_loop(p, gains, DERIVATIVE_FILTER))
        .first()
        .is_some_and(|z| z.re < 0.0)
}

/// The interval of Kd (with the paper's Kp, Ki) over which the diving loop is stable,
/// scanned from -100 to 20 in steps of 1e-2 and refined by bisection at each end.
fn stable_kd(p: &Plant, [kp, ki, _]: [f64; 3]) -> Option<(f64, f64)> {
    let ok = |kd: f64| stable(p, [kp, ki, kd]);
    let grid: Vec<f64> = (-10_000..=2_000).map(|i| f64::from(i) * 1e-2).collect();
    let first = grid.iter().position(|&kd| ok(kd))?;
    let last = grid.iter().rposition(|&kd| ok(kd))?;
    let edge = |mut inside: f64, mut outside: f64| {
        for _ in 0..60 {
            let mid = 0.5 * (inside + outside);
            if ok(mid) { inside = mid } else { outside = mid }
        }
        inside
    };
    let lo = if first == 0 {
        grid[0]
    } else {
        edge(grid[first], grid[first - 1])
    };
    let hi = if last + 1 == grid.len() {
        grid[last]
    } else {
        edge(grid[last], grid[last + 1])
    };
    Some((lo, hi))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let paper = models("paper")?;
    let jacobian = models("jacobian")?;
    for (name, m) in [
        ("eq. 14/19 (the scenes' model)", &paper),
        ("Jacobian sub-block", &jacobian),
    ] {
        println!("== {name}");
        for ((plane, s), (_, gains)) in PAPER_S.iter().zip(PAPER_PID) {
            let p = &m[*plane];
            let surface = SlidingSurface::new(*s, p)?;
            let sliding: Vec<String> = surface
                .sliding_poles(p)
                .iter()
                .map(|(re, im)| format!("{re:.4}{im:+.4}i"))
                .collect();
            let rows: Vec<String> = (0..3)
                .map(|i| format!("[{:.5} {:.5} {:.5}]", p.a[(i, 0)], p.a[(i, 1)], p.a[(i, 2)]))
                .collect();
            println!(
                "{plane}: A = [{}], b = [{:.5} {:.5} {:.5}]",
                rows.join(" "),
                p.b[0],
                p.b[1],
                p.b[2]
            );
            println!("{plane}: paper S sliding poles: {}", sliding.join(", "));
            let cl = poles(&pid_closed_loop(p, gains, DERIVATIVE_FILTER));
            println!(
                "{plane}: paper PID {gains:?} closed-loop poles: {} ({})",
                show(&cl),
                if stable(p, gains) {
                    "stable"
                } else {
                    "unstable"
                }
            );
            let wc = CROSSOVER
                .iter()
                .find(|(q, _)| q == plane)
                .map_or(0.3, |c| c.1);
            let tuned = pid::tune(p, wc, 60.0, 10.0, DERIVATIVE_FILTER);
            let t = [tuned.kp, tuned.ki, tuned.kd];
            println!(
                "{plane}: tuner at {wc} rad/s, 60 deg: Kp {:.4}, Ki {:.6}, Kd {:.4} ({})",
                t[0],
                t[1],
                t[2],
                if stable(p, t) { "stable" } else { "unstable" }
            );
        }
        let d = &m[Plane::Diving];
        let g = PAPER_PID[1].1;
        match stable_kd(d, g) {
            Some((lo, hi)) => println!(
                "diving: with the paper's Kp {} and Ki {}, stable for Kd in [{lo:.4}, {hi:.4}] (the paper's Kd {})",
                g[0], g[1], g[2]
            ),
            None => println!("diving: no Kd in [-100, 20] stabilises the paper's Kp and Ki"),
        }
    }
    // What it shows holds: the paper's diving PID is unstable on the scenes' eq. 19 model and
    // the paper's steering PID is stable there.
    assert!(!stable(&paper[Plane::Diving], PAPER_PID[1].1));
    assert!(stable(&paper[Plane::Steering], PAPER_PID[0].1));
    Ok(())
}
