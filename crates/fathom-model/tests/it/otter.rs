//! The Otter USV reproduces MSS `otter.m` (under GNU Octave) to round-off: every reference
//! row of `xdot` (each with its own payload and current), and a 60 s open-loop RK4 run;
//! and its physics where MSS gives no numbers: the floating equilibrium, the shaft-speed
//! limits, the corrections.

use fathom_model::Actuated;
use fathom_model::integrators::rk4_step;
use fathom_model::kinematics::EulerTrig;
use fathom_model::linearize::trim;
use fathom_model::vehicles::otter::{OtterCommand, OtterState};
use fathom_model::{BuiltIn, Current, ModelError, Otter, OtterParams, Physics, Vehicle};

use crate::{Table, close};

/// Bit patterns, to compare floats exactly.
fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn otter_with_payload(mp: f64, rp: [f64; 3], physics: &Physics) -> Otter {
    let params = OtterParams {
        mp,
        xp: rp[0],
        yp: rp[1],
        zp: rp[2],
        ..OtterParams::default()
    };
    Otter::build(params, physics).expect("a payload within 0..=45 kg")
}

#[test]
fn otter_xdot_matches_mss_on_every_reference_row() {
    let t = Table::read("otter_xdot.csv");
    assert!(t.rows.len() >= 100, "{} rows", t.rows.len());
    let mut worst = 0.0f64;
    for (i, row) in t.rows.iter().enumerate() {
        let c = |name: &str| row[t.col(name)];
        let vessel = otter_with_payload(c("mp"), [c("xp"), c("yp"), c("zp")], &Physics::Mss);
        let x = OtterState::from_fn(|k, _| c(Otter::STATE_NAMES[k]));
        let n = OtterCommand::new(c("n1"), c("n2"));
        let current = Current {
            speed: c("V_c"),
            direction: c("beta_c"),
            vertical: 0.0,
        };
        let xdot = vessel.xdot(&x, &n, &current).expect("valid row");
        for (k, name) in Otter::STATE_NAMES.iter().enumerate() {
            let (got, want) = (xdot[k], c(&format!("xdot_{name}")));
            worst = worst.max((got - want).abs() / want.abs().max(1e-3));
            assert!(
                close(got, want),
                "row {} xdot_{name}: got {got:e}, MSS {want:e}, diff {:e}",
                i + 1,
                got - want
            );
        }
    }
    eprintln!("otter: worst scaled difference {worst:e}");
}

#[test]
fn otter_open_loop_rk4_matches_mss_within_1e_8() {
    let t = Table::read("otter_openloop.csv");
    let vessel = otter_with_payload(25.0, [0.05, 0.0, -0.35], &Physics::Mss);
    let current = Current {
        speed: 0.3,
        direction: 30f64.to_radians(),
        vertical: 0.0,
    };
    let h = 0.05;
    let mut x = OtterState::from_fn(|k, _| t.rows[0][t.col(Otter::STATE_NAMES[k])]);
    let mut logged = vec![x];
    for k in 0..1200 {
        let n = if k < 600 {
            OtterCommand::new(90.0, 60.0)
        } else {
            OtterCommand::new(40.0, 110.0)
        };
        let mut f = |_t: f64, x: &OtterState| vessel.xdot(x, &n, &current);
        x = rk4_step::<_, ModelError, _>(&mut f, k as f64 * h, &x, h).expect("valid state");
        if (k + 1) % 10 == 0 {
            logged.push(x);
        }
    }
    assert_eq!(logged.len(), t.rows.len());
    let mut worst = 0.0f64;
    for (row, x) in t.rows.iter().zip(&logged) {
        for (k, name) in Otter::STATE_NAMES.iter().enumerate() {
            let err = (x[k] - row[t.col(name)]).abs();
            worst = worst.max(err);
            assert!(err <= 1e-8, "t = {} s, {name}: error {err:e}", row[0]);
        }
    }
    eprintln!("otter open loop: largest state error {worst:e}");
}

#[test]
fn otter_floats_at_rest_in_its_payload_equilibrium() {
    // At eta_0 and at rest, with the propellers stopped, nothing moves: the pontoons'
    // hydrostatics hold the hull and the payload (a surface vessel, no W - B).
    let vessel = Otter::default();
    let eta_0 = vessel.equilibrium(&EulerTrig::new(0.0, 0.0, 0.0));
    // The payload pushes the hull down by about m_p g / G33 (MSS: "z = 0.04 m" at 25 kg).
    let g33 = vessel.restoring_matrix()[(2, 2)];
    assert!(
        (eta_0[0] - 25.0 * 9.81 / g33).abs() < 0.3 * eta_0[0],
        "{eta_0}"
    );
    // The payload force turns with the hull, so the rest attitude is the fixed point.
    let (x, u) = vessel.operating_point(0.0, 0.0, 0.0);
    let rest = vessel.rest();
    assert_eq!(bits(&[x[8], x[9], x[10]]), bits(rest.as_slice()));
    assert!(
        rest[2].abs() > 1e-4,
        "the payload at x_p = 0.05 m trims the hull"
    );
    let xdot = vessel.xdot(&x, &u, &Current::NONE).expect("valid");
    assert!(xdot.iter().all(|v| v.abs() < 1e-12), "{xdot}");
    // Twice the payload: deeper.
    let heavy = otter_with_payload(45.0, [0.05, 0.0, -0.35], &Physics::Mss);
    assert!(heavy.equilibrium(&EulerTrig::new(0.0, 0.0, 0.0))[0] > eta_0[0]);
}

#[test]
fn otter_shaft_speeds_saturate_at_the_models_limits() {
    let vessel = Otter::default();
    let (n_min, n_max) = vessel.shaft_limits();
    // MSS otter.m: n_max = sqrt(0.5 * 24.4 g / k_pos), n_min = -sqrt(0.5 * 13.6 g / k_neg).
    assert!((n_max - (0.5 * 24.4 * 9.81 / (0.02216 / 2.0_f64)).sqrt()).abs() < 1e-12);
    assert!((n_min + (0.5 * 13.6 * 9.81 / (0.01289 / 2.0_f64)).sqrt()).abs() < 1e-12);
    assert_eq!(
        vessel.thrust(2.0 * n_max).to_bits(),
        vessel.thrust(n_max).to_bits()
    );
    assert_eq!(
        vessel.thrust(2.0 * n_min).to_bits(),
        vessel.thrust(n_min).to_bits()
    );
    // The bollard pull at the limits: half the total of 24.4 kgf ahead per propeller.
    assert!((vessel.thrust(n_max) - 0.5 * 24.4 * 9.81).abs() < 1e-9);
    let mut out = [0.0; 2];
    vessel.actuators(
        &OtterState::zeros(),
        &OtterCommand::new(500.0, -500.0),
        &mut out,
    );
    assert_eq!(bits(&out), bits(&[n_max, n_min]));
}

#[test]
fn otter_refuses_a_payload_outside_its_range() {
    for mp in [-1.0, 46.0, f64::NAN] {
        let params = OtterParams {
            mp,
            ..OtterParams::default()
        };
        let err = Otter::build(params, &Physics::Mss).expect_err("out of range");
        assert!(err.to_string().contains("mp"), "{err}");
    }
}

#[test]
fn otter_unshifted_kinematics_changes_only_the_position_rates() {
    let mss = Otter::default();
    let corrected = Otter::build(
        OtterParams::default(),
        &Physics::Only(vec!["unshifted_kinematics".into()]),
    )
    .expect("builds");
    let mut x = OtterState::zeros();
    x[0] = 1.5;
    x[1] = 0.1;
    x[9] = 0.05;
    x[10] = -0.03;
    let n = OtterCommand::new(80.0, 70.0);
    let a = mss.xdot(&x, &n, &Current::NONE).expect("valid");
    let b = corrected.xdot(&x, &n, &Current::NONE).expect("valid");
    for k in 0..6 {
        assert_eq!(a[k].to_bits(), b[k].to_bits(), "kinetics {k} unchanged");
    }
    // z_dot = -u sin(theta) + ... with the true theta in the corrected form.
    assert!((a[8] - b[8]).abs() > 1e-3, "{} vs {}", a[8], b[8]);
}

#[test]
fn otter_trims_for_a_straight_course_on_the_common_shaft_speed() {
    let vessel = Otter::default();
    let t = trim(&vessel, 1.5, 0.0).expect("a straight course at 1.5 m/s");
    assert!(t.residual <= 1e-8, "{}", t.residual);
    let (_, n_max) = vessel.shaft_limits();
    let n = fathom_model::Actuated::thrust(&vessel, &t.x, &t.u) * std::f64::consts::PI / 30.0;
    assert!(n > 0.0 && n < n_max, "common shaft speed {n} rad/s");
    // Symmetric payload (y_p = 0): no differential thrust, no sway.
    assert!(t.delta_r.abs() < 1e-9 && t.v.abs() < 1e-9, "{t:?}");
    // The balance: thrust of both propellers = the surge damping at 1.5 m/s (no cross-flow
    // drag in surge, no current).
    let thrust = vessel.thrust(t.u[0]) + vessel.thrust(t.u[1]);
    let x_u = vessel.linear_damping()[0];
    assert!(
        (thrust + x_u * 1.5).abs() < 1e-6 * thrust,
        "{thrust} vs {}",
        -x_u * 1.5
    );
    // Beyond the top speed, a clear error.
    let err = trim(&vessel, 10.0, 0.0).expect_err("above 6 knots");
    assert!(err.to_string().contains("cannot reach"), "{err}");
}
