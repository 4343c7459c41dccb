//! The models reproduce MSS (`npsauv.m`, `remus100.m` under GNU Octave) to round-off: every
//! component of every reference row of `xdot`, and a 60 s open-loop RK4 trajectory.

use fathom_model::integrators::rk4_step;
use fathom_model::vehicles::nps_auv2::{NpsAuv2Command, NpsAuv2State};
use fathom_model::vehicles::remus100::{Remus100Command, Remus100State};
use fathom_model::{Current, ModelError, NpsAuv2, Remus100, Vehicle};

use crate::{Table, close};

fn current_of(t: &Table, row: &[f64]) -> Current {
    Current {
        speed: row[t.col("Vc")],
        direction: row[t.col("betaVc")],
        vertical: row[t.col("w_c")],
    }
}

#[test]
fn nps_auv2_xdot_matches_mss_on_every_reference_row() {
    let t = Table::read("npsauv_xdot.csv");
    let auv = NpsAuv2::default();
    assert!(
        t.rows.len() >= 100,
        "expected at least 100 rows, got {}",
        t.rows.len()
    );
    let mut worst = 0.0f64;
    for (i, row) in t.rows.iter().enumerate() {
        let x = NpsAuv2State::from_fn(|k, _| row[t.col(NpsAuv2::STATE_NAMES[k])]);
        let u = NpsAuv2Command::from_fn(|k, _| row[t.col(NpsAuv2::COMMAND_NAMES[k])]);
        let xdot = auv.xdot(&x, &u, &current_of(&t, row)).expect("valid row");
        for (k, name) in NpsAuv2::STATE_NAMES.iter().enumerate() {
            let want = row[t.col(&format!("xdot_{name}"))];
            let got = xdot[k];
            worst = worst.max((got - want).abs() / want.abs().max(1e-3));
            assert!(
                close(got, want),
                "row {} xdot_{name}: got {got:e}, MSS {want:e}, diff {:e}",
                i + 1,
                got - want
            );
        }
    }
    eprintln!("nps-auv2: worst scaled difference {worst:e}");
}

#[test]
fn remus100_xdot_matches_mss_on_every_reference_row() {
    let t = Table::read("remus100_xdot.csv");
    let auv = Remus100::default();
    assert!(t.rows.len() >= 100);
    for (i, row) in t.rows.iter().enumerate() {
        let x = Remus100State::from_fn(|k, _| row[t.col(Remus100::STATE_NAMES[k])]);
        let u = Remus100Command::from_fn(|k, _| row[t.col(Remus100::COMMAND_NAMES[k])]);
        let xdot = auv.xdot(&x, &u, &current_of(&t, row)).expect("valid row");
        for (k, name) in Remus100::STATE_NAMES.iter().enumerate() {
            let want = row[t.col(&format!("xdot_{name}"))];
            let got = xdot[k];
            assert!(
                close(got, want),
                "row {} xdot_{name}: got {got:e}, MSS {want:e}, diff {:e}",
                i + 1,
                got - want
            );
        }
    }
}

#[test]
fn nps_auv2_open_loop_rk4_matches_mss_within_1e_8() {
    let t = Table::read("npsauv_openloop.csv");
    let auv = NpsAuv2::default();
    let h = 0.02;
    let mut x = NpsAuv2State::from_fn(|k, _| t.rows[0][t.col(NpsAuv2::STATE_NAMES[k])]);
    let mut logged = vec![x];
    for k in 0..3000 {
        let dr = if k < 1500 { 0.1 } else { -0.1 };
        let u = NpsAuv2Command::new(dr, 0.05, 0.0, 0.0, 1000.0);
        let mut f = |_t: f64, x: &NpsAuv2State| auv.xdot(x, &u, &Current::NONE);
        x = rk4_step::<_, ModelError, _>(&mut f, k as f64 * h, &x, h).expect("valid state");
        if (k + 1) % 25 == 0 {
            logged.push(x);
        }
    }
    assert_eq!(logged.len(), t.rows.len());
    let mut worst = 0.0f64;
    for (row, x) in t.rows.iter().zip(&logged) {
        for (k, name) in NpsAuv2::STATE_NAMES.iter().enumerate() {
            let want = row[t.col(name)];
            let err = (x[k] - want).abs();
            worst = worst.max(err);
            assert!(
                err <= 1e-8,
                "t = {} s, {name}: got {}, MSS {want}, error {err:e}",
                row[0],
                x[k]
            );
        }
    }
    eprintln!("open loop: largest state error {worst:e}");
}

#[test]
fn nps_auv2_refuses_non_positive_surge_speed() {
    let auv = NpsAuv2::default();
    let mut x = auv.state_at_speed(1.0, 10.0);
    x[0] = 0.0;
    let err = auv
        .xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)
        .expect_err("u = 0 is outside the model");
    assert!(
        matches!(err, ModelError::OutsideValidity { quantity: "u", .. }),
        "{err}"
    );
    x[0] = -0.5;
    assert!(
        auv.xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)
            .is_err()
    );
}

#[test]
fn nps_auv2_refuses_strong_reverse_thrust_instead_of_complex_values() {
    let auv = NpsAuv2::default();
    let mut x = auv.state_at_speed(0.5, 10.0);
    x[16] = -1500.0;
    let err = auv
        .xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)
        .expect_err("sqrt(C_t + 1) would be imaginary");
    assert!(
        matches!(
            err,
            ModelError::OutsideValidity {
                quantity: "n_p_rpm",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn euler_singularity_is_reported_not_garbage() {
    let auv = Remus100::default();
    let mut x = Remus100State::zeros();
    x[0] = 1.5;
    x[10] = std::f64::consts::FRAC_PI_2;
    let err = auv
        .xdot(&x, &Remus100Command::new(0.0, 0.0, 1000.0), &Current::NONE)
        .expect_err("theta = 90 deg");
    assert!(matches!(err, ModelError::EulerSingularity { .. }), "{err}");
}
