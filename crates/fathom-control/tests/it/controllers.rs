//! The controllers on the NPS AUV II's linear models: the LQR surface, UDE-SMC equal to
//! eq. 39 while unsaturated and free of windup while saturated, the UDE's estimate of a
//! matched disturbance, and the stability of the paper's gain sets.

use fathom_control::{
    Controller, DivingPrefilter, InputLimits, Measurement, Pid, PidGains, Plant, SlidingSurface,
    Smc, UdeSmc,
};
use nalgebra::{DMatrix, Vector3};

use crate::{diving, steering};

const T: f64 = 0.01;

/// Closed loop of a plane: plant `x_dot = A x + b (u + d)`, RK4 at T with the command held,
/// diving prefilter on a depth step. Returns per step (sigma, e_hat, u_applied).
fn run_diving(
    truth: &Plant,
    ctrl: &mut dyn Controller,
    z_step: f64,
    d: f64,
    limit: f64,
    secs: f64,
) -> (Vec<(f64, f64, f64)>, Vector3<f64>) {
    let mut x = Vector3::zeros();
    let mut pre = DivingPrefilter::new(0.25, 0.0, 1.2);
    let limits = InputLimits {
        max: limit,
        rate: f64::INFINITY,
    };
    let mut log = Vec::new();
    let mut u_prev = 0.0;
    for k in 0..(secs / T) as usize {
        let (x_d, x_d_dot) = pre.reference();
        let m = Measurement {
            t: k as f64 * T,
            x,
            x_d,
            x_d_dot,
            output: 2,
        };
        let u_c = ctrl.command(&m);
        let u = limits.apply(u_c, u_prev, T);
        ctrl.applied(&m, u);
        u_prev = u;
        let s = ctrl.signals();
        log.push((s.sigma.unwrap_or(0.0), s.e_hat.unwrap_or(0.0), u));
        let f = |x: &Vector3<f64>| truth.xdot(x, u + d);
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (T / 2.0)));
        let k3 = f(&(x + k2 * (T / 2.0)));
        let k4 = f(&(x + k3 * T));
        x += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (T / 6.0);
        pre.step(z_step, T);
    }
    (log, x)
}

fn paper_s_z(p: &Plant) -> SlidingSurface {
    SlidingSurface::new([10.33, 30.16, -2.19], p).expect("reachable")
}

#[test]
fn lqr_surfaces_give_stable_sliding_motion() {
    for (name, plant, q) in [
        ("steering", steering(), [4.0, 100.0, 25.0]),
        ("diving", diving(), [100.0, 25.0, 0.25]),
    ] {
        let s = SlidingSurface::lqr(&plant, q).expect("design");
        let poles = s.sliding_poles(&plant);
        assert_eq!(poles.len(), 2);
        assert!(
            poles.iter().all(|p| p.0 < 0.0),
            "{name}: sliding poles {poles:?}"
        );
    }
    // The paper's surfaces give stable sliding motion on our models too.
    for (name, plant, s) in [
        ("steering", steering(), [0.01, 0.08, 0.05]),
        ("diving", diving(), [10.33, 30.16, -2.19]),
    ] {
        let poles = SlidingSurface::new(s, &plant)
            .expect("reachable")
            .sliding_poles(&plant);
        assert!(
            poles.iter().all(|p| p.0 < 0.0),
            "paper {name}: sliding poles {poles:?}"
        );
    }
}

#[test]
fn ude_equals_eq_39_while_unsaturated() {
    let p = diving();
    let (tau, k) = (0.1, 1.0);
    let mut ude = UdeSmc::new(p, paper_s_z(&p), k, tau, T).expect("params");
    // A 1 m step keeps the stern plane far from its 0.5 rad limit.
    let (log, _) = run_diving(&p, &mut ude, 1.0, 0.0, 10.0, 60.0);
    assert_eq_39(&log, 1.0 / paper_s_z(&p).sb(&p), tau, k, |_| 1e-12);
}

/// Every logged `e_hat` equals eq. 39, `(S b)^-1 / tau (sigma - sigma(0) + K int sigma)`
/// (the integral as the rectangle sum), within `tol(eq39)`.
fn assert_eq_39(log: &[(f64, f64, f64)], sb_inv: f64, tau: f64, k: f64, tol: impl Fn(f64) -> f64) {
    let sigma0 = log[0].0;
    let mut integral = 0.0;
    for (i, &(sigma, e_hat, _)) in log.iter().enumerate() {
        let eq39 = sb_inv / tau * (sigma - sigma0 + k * integral);
        assert!(
            (e_hat - eq39).abs() <= tol(eq39),
            "step {i}: e_hat {e_hat:e} vs eq. 39 {eq39:e}"
        );
        integral += T * sigma;
    }
}

#[test]
fn regress_ude_does_not_wind_up_during_long_saturation() {
    let p = diving();
    let mut ude = UdeSmc::new(p, paper_s_z(&p), 1.0, 0.1, T).expect("params");
    // A 10 m step: the stern plane saturates at 0.5 rad for tens of seconds.
    let (log, x) = run_diving(&p, &mut ude, 10.0, 0.0, 0.5, 200.0);
    let saturated = log
        .iter()
        .filter(|l| (l.2.abs() - 0.5).abs() < 1e-12)
        .count() as f64
        * T;
    assert!(saturated > 5.0, "saturated for {saturated} s only");
    // No uncertainty: the estimate stays small, and the depth is reached.
    let worst = log.iter().map(|l| l.1.abs()).fold(0.0, f64::max);
    assert!(
        worst < 0.05,
        "e_hat reached {worst} rad on the nominal plant"
    );
    assert!((x[2] - 10.0).abs() < 0.01, "depth {} after 200 s", x[2]);
}

#[test]
fn ude_paper_form_is_eq_39_through_saturation_and_winds_up() {
    let p = diving();
    let (tau, k) = (0.1, 1.0);
    let mut literal = UdeSmc::new(p, paper_s_z(&p), k, tau, T)
        .expect("params")
        .with_paper_form(true);
    // The 10 m step of the windup regression: the stern plane saturates.
    let (log, _) = run_diving(&p, &mut literal, 10.0, 0.0, 0.5, 200.0);
    assert_eq_39(&log, 1.0 / paper_s_z(&p).sb(&p), tau, k, |eq39| {
        1e-9 * eq39.abs().max(1.0)
    });
    // On the nominal plant there is nothing to estimate: the default form keeps e_hat
    // below 0.05 rad (the regression above); the literal one winds up past it.
    let worst = log.iter().map(|l| l.1.abs()).fold(0.0, f64::max);
    assert!(worst > 0.05, "the literal eq. 39 reached only {worst} rad");
}

#[test]
fn ude_estimates_a_matched_disturbance() {
    let p = diving();
    let mut ude = UdeSmc::new(p, paper_s_z(&p), 1.0, 0.1, T).expect("params");
    let d = 0.05;
    let (log, x) = run_diving(&p, &mut ude, 2.0, d, 0.5, 120.0);
    let e_hat = log.last().expect("log").1;
    assert!(
        (e_hat - d).abs() < 1e-3 * d.max(1.0),
        "e_hat {e_hat} vs d {d}"
    );
    assert!((x[2] - 2.0).abs() < 1e-3, "depth {}", x[2]);
}

#[test]
fn smc_chatters_without_a_boundary_layer_and_not_with_one() {
    let p = diving();
    let tv = |ctrl: &mut dyn Controller| {
        let (log, _) = run_diving(&p, ctrl, 1.0, 0.02, 0.5, 100.0);
        log.windows(2).map(|w| (w[1].2 - w[0].2).abs()).sum::<f64>()
    };
    let mut hard = Smc::new(p, paper_s_z(&p), 1.0, 0.05, None).expect("params");
    let mut soft = Smc::new(p, paper_s_z(&p), 1.0, 0.05, Some(0.05)).expect("params");
    let (a, b) = (tv(&mut hard), tv(&mut soft));
    assert!(
        a > 10.0 * b,
        "total variation: sign {a}, boundary layer {b}"
    );
}

/// Closed-loop matrix of a continuous PID with filtered derivative on a 3-state plant, state
/// `[x, integral(e), w]` with `e = c^T x`, `w' = (e - w)/T_f`, `u = kp e + ki int e + kd (e - w)/T_f`.
fn pid_closed_loop(p: &Plant, g: &PidGains) -> DMatrix<f64> {
    let tf = g.derivative_filter;
    let mut m = DMatrix::zeros(5, 5);
    let kx = p.c * (g.kp + g.kd / tf);
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = p.a[(i, j)] + p.b[i] * kx[j];
        }
        m[(i, 3)] = p.b[i] * g.ki;
        m[(i, 4)] = -p.b[i] * g.kd / tf;
    }
    for j in 0..3 {
        m[(3, j)] = p.c[j];
        m[(4, j)] = p.c[j] / tf;
    }
    m[(4, 4)] = -1.0 / tf;
    m
}

fn max_real(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|e| e.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn paper_steering_pid_is_stable_with_e_equal_y_minus_y_d() {
    let (p, g) = (steering(), PidGains::PAPER_STEERING);
    let worst = max_real(&pid_closed_loop(&p, &g));
    assert!(worst < 0.0, "steering PID: largest real part {worst}");
    // The other sign convention is positive feedback.
    let flipped = PidGains {
        kp: -g.kp,
        ki: -g.ki,
        kd: -g.kd,
        ..g
    };
    assert!(max_real(&pid_closed_loop(&p, &flipped)) > 0.0);
    assert!(Pid::new(g, T).is_ok());
}

/// docs/PAPER.md: the paper's diving gains (Kp -1.2826, Ki -0.00204, Kd 0.0616) leave a
/// growing oscillation on the eq. 19 model at 1.2 m/s, with either sign convention; the
/// baseline tuned for a 60 deg phase margin is stable.
#[test]
fn paper_diving_pid_is_unstable_on_eq_19_and_the_tuned_baseline_is_not() {
    let p = diving();
    let g = PidGains::PAPER_DIVING;
    let worst = max_real(&pid_closed_loop(&p, &g));
    assert!(worst > 0.0, "paper diving PID: largest real part {worst}");
    let flipped = PidGains {
        kp: -g.kp,
        ki: -g.ki,
        kd: -g.kd,
        ..g
    };
    assert!(max_real(&pid_closed_loop(&p, &flipped)) > 0.0);
    let tuned = fathom_control::pid::tune(&p, 0.3, 60.0, 10.0, 0.1);
    let worst = max_real(&pid_closed_loop(&p, &tuned));
    assert!(
        worst < 0.0,
        "tuned diving PID {tuned:?}: largest real part {worst}"
    );
}

#[test]
#[ignore = "prints the tuner's gains for docs/PAPER.md"]
fn print_tuned_gains() {
    for wc in [0.05, 0.1, 0.2, 0.3, 0.5] {
        let g = fathom_control::pid::tune(&diving(), wc, 60.0, 10.0, 0.1);
        let s = fathom_control::pid::tune(&steering(), wc, 60.0, 10.0, 0.1);
        eprintln!(
            "wc {wc}: diving {g:?} max re {:.4}; steering {s:?} max re {:.4}",
            max_real(&pid_closed_loop(&diving(), &g)),
            max_real(&pid_closed_loop(&steering(), &s))
        );
    }
    for (name, p, q) in [
        ("steering", steering(), [4.0, 100.0, 25.0]),
        ("diving", diving(), [100.0, 25.0, 0.25]),
    ] {
        let s = SlidingSurface::lqr(&p, q).expect("lqr");
        eprintln!("{name}: S_lqr {} poles {:?}", s.s, s.sliding_poles(&p));
    }
    for (name, p, s) in [
        ("steering", steering(), [0.01, 0.08, 0.05]),
        ("diving", diving(), [10.33, 30.16, -2.19]),
    ] {
        let s = SlidingSurface::new(s, &p).expect("paper");
        eprintln!("{name}: paper S poles {:?}", s.sliding_poles(&p));
    }
}
