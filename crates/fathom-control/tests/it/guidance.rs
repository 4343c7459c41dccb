//! The guidance ports against MSS's newest revisions (`tests/reference/*_latest.csv`,
//! computed under Octave; `tests/reference/README.md`): each law fed the logged positions
//! row by row from a fresh state gives the logged commands, errors, estimates and active
//! waypoint; the LOS observer and the reference model give the logged next states.

use fathom_control::guidance::{
    Alos3d, AlosPsi, GuidanceError, IlosPsi, LosChi, LosObserver, RefModel,
};

/// A reference CSV: its header and rows of numbers.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(name: &str) -> Self {
        let path = format!(
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/reference/{}"),
            name
        );
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let mut lines = text.lines();
        let header = lines
            .next()
            .expect("a header")
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
            .collect();
        Self { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    /// The values of `name` on every row.
    fn column(&self, name: &str) -> Vec<f64> {
        let c = self.col(name);
        self.rows.iter().map(|r| r[c]).collect()
    }
}

/// The parameters and waypoints of law `law` (1 LOSchi .. 4 ALOS3D).
struct Params {
    p: std::collections::BTreeMap<String, f64>,
    waypoints: Vec<[f64; 3]>,
}

fn params(law: usize) -> Params {
    let t = Table::read("guidance_params_latest.csv");
    let row = &t.rows[law - 1];
    let p: std::collections::BTreeMap<String, f64> =
        t.header.iter().cloned().zip(row.iter().copied()).collect();
    let n = p["n_wpt"] as usize;
    let waypoints = (1..=n)
        .map(|i| {
            let at = |axis: &str| p[&format!("wpt_{axis}_{i}")];
            [at("x"), at("y"), at("z")]
        })
        .collect();
    Params { p, waypoints }
}

impl Params {
    fn plane(&self) -> Vec<[f64; 2]> {
        self.waypoints.iter().map(|w| [w[0], w[1]]).collect()
    }
}

/// `got` equals `want` to a few ulps (relative), or both are within 1e-12 of zero.
fn close(got: f64, want: f64, what: &str, row: usize) {
    let tol = 1e-12 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol,
        "{what}, row {row}: {got:e} vs MSS {want:e} (diff {:e})",
        got - want
    );
}

#[test]
fn los_chi_equals_mss() {
    let p = params(1);
    let t = Table::read("guidance_loschi_latest.csv");
    let mut law = LosChi::new(p.plane(), p.p["Delta_h"], p.p["R_switch"]).expect("law");
    let (x, y) = (t.column("x"), t.column("y"));
    let (chi, y_e, k) = (t.column("chi_ref"), t.column("y_e"), t.column("k_active"));
    for i in 0..t.rows.len() {
        let out = law.step(x[i], y[i]);
        close(out.angle, chi[i], "chi_ref", i);
        close(out.y_e, y_e[i], "y_e", i);
        assert_eq!(law.active(), k[i] as usize, "k_active, row {i}");
    }
}

#[test]
fn ilos_psi_equals_mss() {
    let p = params(2);
    let t = Table::read("guidance_ilospsi_latest.csv");
    let mut law = IlosPsi::new(
        p.plane(),
        p.p["Delta_h"],
        p.p["kappa"],
        p.p["h"],
        p.p["R_switch"],
    )
    .expect("law");
    let (x, y) = (t.column("x"), t.column("y"));
    let (psi, y_e, k) = (t.column("psi_ref"), t.column("y_e"), t.column("k_active"));
    for i in 0..t.rows.len() {
        let out = law.step(x[i], y[i]);
        close(out.angle, psi[i], "psi_ref", i);
        close(out.y_e, y_e[i], "y_e", i);
        assert_eq!(law.active(), k[i] as usize, "k_active, row {i}");
    }
    // Unwrapped, as MSS leaves it: the due-south leg's command is above pi.
    assert!(psi.iter().any(|v| *v > std::f64::consts::PI));
}

#[test]
fn alos_psi_equals_mss() {
    let p = params(3);
    let t = Table::read("guidance_alospsi_latest.csv");
    let mut law = AlosPsi::new(
        p.plane(),
        p.p["Delta_h"],
        p.p["gamma_h"],
        p.p["h"],
        p.p["R_switch"],
    )
    .expect("law");
    let (x, y) = (t.column("x"), t.column("y"));
    let (psi, y_e, beta) = (t.column("psi_ref"), t.column("y_e"), t.column("beta_c_hat"));
    let k = t.column("k_active");
    for i in 0..t.rows.len() {
        let out = law.step(x[i], y[i]);
        close(out.psi_ref, psi[i], "psi_ref", i);
        close(out.y_e, y_e[i], "y_e", i);
        close(out.beta_c_hat, beta[i], "beta_c_hat", i);
        assert_eq!(law.active(), k[i] as usize, "k_active, row {i}");
    }
}

#[test]
fn alos_3d_equals_mss_with_its_projection_fixed() {
    let p = params(4);
    let t = Table::read("guidance_alos3d_latest.csv");
    let gains = fathom_control::guidance::Alos3dGains {
        delta_h: p.p["Delta_h"],
        delta_v: p.p["Delta_v"],
        gamma_h: p.p["gamma_h"],
        gamma_v: p.p["gamma_v"],
        m_theta: p.p["M_theta"],
    };
    let mut law = Alos3d::new(p.waypoints.clone(), gains, p.p["h"], p.p["R_switch"]).expect("law");
    let (x, y, z) = (t.column("x"), t.column("y"), t.column("z"));
    let want: Vec<(&str, Vec<f64>)> = [
        "psi_ref",
        "theta_ref",
        "y_e",
        "z_e",
        "alpha_c_hat",
        "beta_c_hat",
    ]
    .into_iter()
    .map(|c| (c, t.column(c)))
    .collect();
    let k = t.column("k_active");
    let mut beyond = 0;
    for i in 0..t.rows.len() {
        let o = law.step(x[i], y[i], z[i]);
        let got = [
            o.psi_ref,
            o.theta_ref,
            o.y_e,
            o.z_e,
            o.alpha_c_hat,
            o.beta_c_hat,
        ];
        for ((name, col), g) in want.iter().zip(got) {
            close(g, col[i], name, i);
        }
        assert_eq!(law.active(), k[i] as usize, "k_active, row {i}");
        beyond += usize::from(o.beta_c_hat.abs() > gains.m_theta);
    }
    // The README's count: the estimate passes M_theta at 926 steps.
    assert_eq!(beyond, 926);
}

#[test]
fn the_los_observer_equals_mss() {
    let t = Table::read("los_observer_latest.csv");
    let c = |n: &str| t.col(n);
    for (i, r) in t.rows.iter().enumerate() {
        let obs = LosObserver {
            k_f: r[c("K_f")],
            h: r[c("h")],
        };
        let (angle, rate) = obs.step(r[c("LOSangle")], r[c("LOSrate")], r[c("LOScommand")]);
        close(angle, r[c("LOSangle_next")], "angle", i);
        close(rate, r[c("LOSrate_next")], "rate", i);
    }
}

#[test]
fn the_reference_model_equals_mss_and_stops_accelerating_at_its_limit() {
    let t = Table::read("ref_model_latest.csv");
    let c = |n: &str| t.col(n);
    for (i, r) in t.rows.iter().enumerate() {
        let m = RefModel {
            v_max: r[c("v_max")],
            zeta: r[c("zeta_d")],
            w: r[c("w_d")],
            h: r[c("h")],
            angle: r[c("eulerAngle")] > 0.5,
        };
        let (x, v, a) = m.step((r[c("x_d")], r[c("v_d")], r[c("a_d")]), r[c("x_ref")]);
        close(x, r[c("x_d_next")], "x_d", i);
        close(v, r[c("v_d_next")], "v_d", i);
        close(a, r[c("a_d_next")], "a_d", i);
        assert!(v.abs() <= m.v_max);
    }
}

#[test]
fn a_switching_radius_beyond_the_shortest_segment_is_refused() {
    let path = vec![[0.0, 0.0], [100.0, 0.0], [103.0, 0.0]];
    match LosChi::new(path.clone(), 10.0, 5.0) {
        Err(GuidanceError::SwitchRadius {
            shortest, from, to, ..
        }) => {
            assert!((shortest - 3.0).abs() < 1e-12);
            assert_eq!((from, to), (2, 3));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        LosChi::new(path, -1.0, 1.0).is_err(),
        "a negative lookahead"
    );
    assert!(matches!(
        LosChi::new(vec![[0.0, 0.0]], 10.0, 1.0),
        Err(GuidanceError::TooFewWaypoints(1))
    ));
}
