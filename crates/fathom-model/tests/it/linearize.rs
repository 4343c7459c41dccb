//! Trim and linearization of the NPS AUV II against `reference/npsauv_linear.txt` (MSS
//! under Octave, central differences), the analytic linearization from the coefficients
//! against the Jacobians at speeds the reference does not have, and the paper's models.

use fathom_model::linearize::{Linearization, TrimError, linearize, trim};
use fathom_model::{Current, NpsAuv2, NpsAuv2Corrections, NpsAuv2Params, Remus100, Vehicle};
use nalgebra::DMatrix;

use crate::reference_dir;

struct RefBlock {
    u0: f64,
    n_rpm: f64,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    bn: Vec<f64>,
}

fn reference_blocks() -> Vec<RefBlock> {
    let text = std::fs::read_to_string(reference_dir().join("npsauv_linear.txt"))
        .expect("npsauv_linear.txt");
    let mut blocks = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    let numbers = |line: &str| -> Vec<f64> {
        line.split_whitespace()
            .skip(1)
            .map(|t| t.parse().expect("number"))
            .collect()
    };
    while i < lines.len() {
        if let Some(rest) = lines[i].strip_prefix("u0 = ") {
            let u0: f64 = rest
                .split_whitespace()
                .next()
                .expect("u0")
                .parse()
                .expect("u0");
            let n_rpm: f64 = lines[i + 1]
                .strip_prefix("trim n_p = ")
                .and_then(|s| s.split_whitespace().next())
                .expect("trim line")
                .parse()
                .expect("n");
            let a_at = (i..lines.len())
                .find(|&k| lines[k].starts_with("A (12x12)"))
                .expect("A");
            let a_rows: Vec<Vec<f64>> = (1..=12).map(|k| numbers(lines[a_at + k])).collect();
            let b_at = (a_at..lines.len())
                .find(|&k| lines[k].starts_with("B (12x4)"))
                .expect("B");
            let b_rows: Vec<Vec<f64>> = (1..=12).map(|k| numbers(lines[b_at + k])).collect();
            let bn_at = (b_at..lines.len())
                .find(|&k| lines[k].starts_with("bn (12x1)"))
                .expect("bn");
            let bn: Vec<f64> = (1..=12).map(|k| numbers(lines[bn_at + k])[0]).collect();
            blocks.push(RefBlock {
                u0,
                n_rpm,
                a: DMatrix::from_fn(12, 12, |r, c| a_rows[r][c]),
                b: DMatrix::from_fn(12, 4, |r, c| b_rows[r][c]),
                bn,
            });
            i = bn_at;
        }
        i += 1;
    }
    assert_eq!(blocks.len(), 2, "two speeds in the reference");
    blocks
}

/// The acceptance rule of the linearization: 1e-5 relative for entries above 1e-3 in size,
/// 1e-8 absolute below.
fn check(what: &str, got: f64, want: f64) {
    let ok = if want.abs() > 1e-3 {
        (got - want).abs() <= 1e-5 * want.abs()
    } else {
        (got - want).abs() <= 1e-8
    };
    assert!(
        ok,
        "{what}: got {got:e}, want {want:e}, diff {:e}",
        got - want
    );
}

fn check_matrices(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>) {
    assert_eq!(got.shape(), want.shape());
    for r in 0..got.nrows() {
        for c in 0..got.ncols() {
            check(&format!("{what}[{r},{c}]"), got[(r, c)], want[(r, c)]);
        }
    }
}

fn a_dyn(l: &Linearization) -> DMatrix<f64> {
    DMatrix::from_fn(12, 12, |r, c| l.a[(r, c)])
}

#[test]
fn jacobians_match_the_mss_reference_at_both_speeds() {
    let auv = NpsAuv2::default();
    for block in reference_blocks() {
        let t = trim(&auv, block.u0, 10.0).expect("trim");
        assert!(
            (t.n_rpm - block.n_rpm).abs() <= 1e-10 * block.n_rpm,
            "u0 {}: trim {} rpm, MSS fzero {} rpm",
            block.u0,
            t.n_rpm,
            block.n_rpm
        );
        assert!(t.residual < 1e-14, "residual {:e}", t.residual);
        assert!(t.theta.abs() < 1e-12 && t.w.abs() < 1e-12 && t.delta_s.abs() < 1e-12);
        let lin = linearize(&auv, &t).expect("linearize");
        check_matrices(&format!("A at {}", block.u0), &a_dyn(&lin), &block.a);
        check_matrices(&format!("B at {}", block.u0), &lin.b, &block.b);
        for (k, &want) in block.bn.iter().enumerate() {
            check(&format!("bn[{k}] at {}", block.u0), lin.bn[k], want);
        }
    }
}

#[test]
fn analytic_linearization_matches_the_jacobians_at_unseen_speeds() {
    let auv = NpsAuv2::default();
    for u0 in [0.6, 0.9, 1.2, 1.5, 1.83] {
        let t = trim(&auv, u0, 25.0).expect("trim");
        let n_analytic = 60.0 * (u0 + 1e-10) / (2.0 * std::f64::consts::PI * 0.012);
        assert!(
            (t.n_rpm - n_analytic).abs() < 1e-9 * n_analytic,
            "u0 {u0}: n {}",
            t.n_rpm
        );
        let jac = linearize(&auv, &t).expect("linearize");
        let ana = auv.analytic_linearization(u0, t.n_rpm);
        check_matrices(&format!("A at {u0}"), &a_dyn(&ana), &a_dyn(&jac));
        check_matrices(&format!("B at {u0}"), &ana.b, &jac.b);
    }
}

#[test]
fn paper_models_keep_the_structure_and_differ_only_by_their_simplifications() {
    let auv = NpsAuv2::default();
    let t = trim(&auv, 1.2, 10.0).expect("trim");
    let jac = linearize(&auv, &t).expect("linearize");
    let steer = auv.paper_steering(1.2, t.n_rpm);
    let dive = auv.paper_diving(1.2, t.n_rpm);
    // Kinematic rows are exact in both routes.
    assert_eq!(
        steer.a.row(2).iter().copied().collect::<Vec<_>>(),
        [0.0, 1.0, 0.0]
    );
    assert_eq!(
        dive.a.row(2).iter().copied().collect::<Vec<_>>(),
        [0.0, -1.2, 0.0]
    );
    let js = jac.steering();
    let jd = jac.diving().expect("nps-auv2 dives");
    assert!((js.a[(2, 1)] - 1.0).abs() < 1e-9 && (jd.a[(2, 1)] + 1.2).abs() < 1e-9);
    // The paper's eq. 18 keeps the heave-pitch mass coupling: it is the Jacobian's
    // [w q theta z] block up to the products of inertia and roll/yaw coupling it drops.
    let dive4 = auv.paper_diving_with_heave(1.2, t.n_rpm);
    let jd4 = jac.diving_with_heave().expect("nps-auv2 dives");
    for r in 0..2 {
        for c in 0..3 {
            let (p, j) = (dive4.a[(r, c)], jd4.a[(r, c)]);
            assert!(
                (p - j).abs() < 2e-3 * j.abs().max(1e-2),
                "eq. 18 A[{r},{c}] {p} vs {j}"
            );
        }
    }
    // Same signs everywhere in the dynamic rows of the 3-state models.
    for (p, j) in [(&steer, &js), (&dive, &jd)] {
        for r in 0..2 {
            for c in 0..2 {
                assert!(
                    p.a[(r, c)] * j.a[(r, c)] >= 0.0,
                    "sign of A[{r},{c}]: {} vs {}",
                    p.a[(r, c)],
                    j.a[(r, c)]
                );
            }
            assert!(p.b[r] * j.b[r] >= 0.0);
        }
    }
    assert!(steer.is_controllable() && dive.is_controllable());
    assert!(js.is_controllable() && jd.is_controllable());
}

#[test]
fn trim_refuses_a_speed_beyond_the_propeller_limit() {
    let auv = NpsAuv2::default();
    match trim(&auv, 2.0, 10.0) {
        Err(TrimError::SpeedUnreachable {
            top_speed,
            thrust_max,
            unit,
            ..
        }) => {
            // prop = 1 at 1500 rpm: u = 0.012 * 1500 * 2 pi / 60 = 1.885 m/s.
            assert!((top_speed - 1.884956).abs() < 1e-3, "top speed {top_speed}");
            assert!((thrust_max - 1500.0).abs() < 1e-12);
            assert_eq!(unit, "rpm");
        }
        other => panic!("expected SpeedUnreachable, got {other:?}"),
    }
    assert!(matches!(
        trim(&auv, 0.0, 10.0),
        Err(TrimError::NonPositiveSpeed { .. })
    ));
    assert!(matches!(
        trim(&auv, -1.0, 10.0),
        Err(TrimError::NonPositiveSpeed { .. })
    ));
}

#[test]
fn remus100_trims_and_linearizes() {
    let auv = Remus100::default();
    let t = trim(&auv, 1.5, 10.0).expect("trim");
    assert!(t.residual < 1e-10, "residual {:e}", t.residual);
    assert!(t.n_rpm > 0.0 && t.n_rpm < 1525.0, "n {}", t.n_rpm);
    let lin = linearize(&auv, &t).expect("linearize");
    assert!(lin.a.iter().all(|v| v.is_finite()));
    let s = lin.steering();
    let d = lin.diving().expect("the vehicle dives");
    assert!(s.is_controllable() && d.is_controllable());
    // remus100.m: Y_r = -1/2 rho U^2 A C_L delta_r at x_r = -a, so +delta_r gives -Y and
    // +N: the REMUS turns to starboard (the opposite of the NPS AUV II's convention).
    assert!(
        s.b[0] < 0.0 && s.b[1] > 0.0,
        "v_dot, r_dot per rudder {}, {}",
        s.b[0],
        s.b[1]
    );
    // It rolls a little to balance the propeller torque (K_prop / 10).
    assert!(t.phi.abs() > 1e-4 && t.phi.abs() < 0.1, "phi {}", t.phi);
    assert!(
        trim(&auv, 3.0, 10.0).is_err(),
        "REMUS 100 tops out near 2.5 m/s"
    );
}

#[test]
fn a_heavy_nps_auv2_trims_nose_up_with_its_stern_plane() {
    // 2 % heavier than its buoyancy (W = 54468 N, B = 53400 N): it flies level with an
    // angle of attack and the stern plane holding it (the case, which the undamped
    // Newton iteration could not solve).
    let params = NpsAuv2Params {
        weight: 54468.0,
        ..NpsAuv2Params::default()
    };
    let auv = NpsAuv2::new(params, NpsAuv2Corrections::default()).expect("builds");
    let t = trim(&auv, 1.2, 10.0).expect("a trim exists");
    assert!(t.residual <= 1e-8, "{}", t.residual);
    // Every trim equation balanced at the returned state.
    let f = auv.xdot(&t.x, &t.u, &Current::NONE).expect("valid");
    for i in [0, 1, 2, 3, 4, 5, 8] {
        assert!(f[i].abs() <= 1e-8, "x_dot[{i}] = {}", f[i]);
    }
    // The excess weight is carried by lift: a nonzero angle of attack and stern plane,
    // within the fin limit.
    assert!(t.theta.abs() > 1e-3 && t.delta_s.abs() > 1e-3, "{t:?}");
    assert!(
        t.delta_s.abs() < 0.4,
        "stern plane within its limit: {}",
        t.delta_s
    );
    assert!(t.n_rpm < 1500.0, "propeller within its limit: {}", t.n_rpm);
}

#[test]
fn no_trim_is_a_clear_error_naming_the_unbalanced_equation() {
    // Far too heavy for its fins at a slow speed: no level flight exists.
    let params = NpsAuv2Params {
        weight: 53400.0 * 1.5,
        ..NpsAuv2Params::default()
    };
    let auv = NpsAuv2::new(params, NpsAuv2Corrections::default()).expect("builds");
    let err = trim(&auv, 0.5, 10.0).expect_err("no trim");
    let text = err.to_string();
    assert!(text.contains("no steady straight-ahead trim"), "{text}");
    assert!(text.contains("_dot"), "{text}");
}
