//! The integrators: RK4 is fourth order (halving h cuts the error about 16 times), and the
//! adaptive Dormand-Prince 5(4) meets its tolerance, on the NPS AUV II open-loop manoeuvre.

use fathom_model::vehicles::nps_auv2::{NpsAuv2Command, NpsAuv2State};
use fathom_model::{Current, Dopri5, Integrator, ModelError, NpsAuv2, Rk4, Vehicle};

fn run<I: Integrator>(integrator: &mut I, t_end: f64, dt: f64) -> (NpsAuv2State, usize) {
    let auv = NpsAuv2::default();
    let mut x = auv.state_at_speed(1.5, 10.0);
    let u = NpsAuv2Command::new(0.1, 0.05, 0.0, 0.0, 1000.0);
    x[12] = 0.1;
    x[13] = 0.05;
    x[16] = 1000.0;
    let n = (t_end / dt).round() as usize;
    let mut evals = 0;
    for k in 0..n {
        let f = |_t: f64, x: &NpsAuv2State| auv.xdot(x, &u, &Current::NONE);
        let (xn, stats) = integrator
            .advance::<_, ModelError, _>(f, k as f64 * dt, &x, dt)
            .expect("valid");
        x = xn;
        evals += stats.evaluations;
    }
    (x, evals)
}

fn max_err(a: &NpsAuv2State, b: &NpsAuv2State) -> f64 {
    (a - b).abs().max()
}

#[test]
fn rk4_is_fourth_order() {
    let t_end = 10.0;
    let (truth, _) = run(&mut Rk4::new(0.0025).expect("h"), t_end, 0.0025);
    let mut errors = Vec::new();
    for h in [0.2, 0.1, 0.05] {
        let (x, _) = run(&mut Rk4::new(h).expect("h"), t_end, h);
        errors.push(max_err(&x, &truth));
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (12.0..20.0).contains(&ratio),
            "halving h cut the error by {ratio:.2} (errors {errors:?}), expected about 16"
        );
    }
}

#[test]
fn rk4_advance_over_several_steps_equals_single_steps() {
    let (a, _) = run(&mut Rk4::new(0.02).expect("h"), 2.0, 0.1);
    let (b, _) = run(&mut Rk4::new(0.02).expect("h"), 2.0, 0.02);
    assert!(
        max_err(&a, &b) < 1e-12,
        "5 sub-steps of 0.02 s vs 5 steps: {:e}",
        max_err(&a, &b)
    );
}

#[test]
fn dopri5_meets_its_tolerance() {
    let t_end = 20.0;
    let (truth, _) = run(&mut Rk4::new(0.001).expect("h"), t_end, 0.001);
    for (rtol, atol) in [(1e-6, 1e-8), (1e-9, 1e-11)] {
        let mut dp = Dopri5::new(rtol, atol, 1.0).expect("tolerances");
        let (x, evals) = run(&mut dp, t_end, 0.5);
        // Global error over 40 control intervals, relative to the state's scale (~1000
        // for n_p in rpm, ~20 for positions).
        let scaled = (x - truth)
            .iter()
            .zip(truth.iter())
            .map(|(e, t)| e.abs() / (atol + rtol * t.abs()))
            .fold(0.0, f64::max);
        assert!(
            scaled < 50.0,
            "rtol {rtol:e}: error is {scaled:.1} tolerances ({evals} evaluations)"
        );
    }
}

#[test]
fn dopri5_takes_fewer_evaluations_for_looser_tolerances() {
    let (_, tight) = run(&mut Dopri5::new(1e-10, 1e-12, 1.0).expect("tol"), 10.0, 0.5);
    let (_, loose) = run(&mut Dopri5::new(1e-5, 1e-7, 1.0).expect("tol"), 10.0, 0.5);
    assert!(loose < tight, "loose {loose} vs tight {tight} evaluations");
}

#[test]
fn integrators_reject_bad_settings() {
    assert!(Rk4::new(0.0).is_err());
    assert!(Rk4::new(f64::NAN).is_err());
    assert!(Dopri5::new(-1e-6, 1e-9, 1.0).is_err());
}
