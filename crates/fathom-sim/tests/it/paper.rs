//! The seed paper's claims (section 7) that hold in our reproduction on its linear models;
//! docs/PAPER.md has the full table and says where the paper's claims do not hold.

use fathom_sim::RunMetrics;

use crate::{run, scene_file};

fn metrics(file: &str) -> Vec<RunMetrics> {
    let (outcome, _) = run(&scene_file(file));
    assert!(
        outcome.failures.is_empty(),
        "{file}: {:?}",
        outcome.failures
    );
    outcome.metrics
}

fn by<'a>(m: &'a [RunMetrics], name: &str) -> &'a RunMetrics {
    m.iter().find(|r| r.controller == name).expect("controller")
}

#[test]
fn steering_ude_smc_beats_pid_under_current_and_uncertainty_without_chattering() {
    for file in [
        "scenes/paper/steering_disturbance_20.toml",
        "scenes/paper/steering_disturbance_40.toml",
    ] {
        let m = metrics(file);
        let (ude, smc, pid) = (
            by(&m, "ude-smc").steering.as_ref().expect("steering"),
            by(&m, "smc").steering.as_ref().expect("steering"),
            by(&m, "pid").steering.as_ref().expect("steering"),
        );
        assert!(
            ude.rms_error_settled < 0.5 * pid.rms_error_settled,
            "{file}: UDE-SMC {} vs PID {}",
            ude.rms_error_settled,
            pid.rms_error_settled
        );
        assert!(
            smc.control_total_variation > 100.0 * ude.control_total_variation,
            "{file}: SMC chatters"
        );
        // e_hat follows e.
        assert!(
            ude.rms_e_minus_e_hat < 0.2 * ude.rms_e,
            "{file}: {} vs {}",
            ude.rms_e_minus_e_hat,
            ude.rms_e
        );
    }
}

#[test]
fn diving_reaches_each_new_depth_in_about_40_s_with_the_fin_saturated() {
    let m = metrics("scenes/paper/diving_nominal.toml");
    let ude = by(&m, "ude-smc").diving.as_ref().expect("diving");
    assert_eq!(ude.settling_time.len(), 4);
    for t in &ude.settling_time {
        assert!((30.0..50.0).contains(t), "settling time {t} s");
    }
    assert!(
        ude.overshoot_pct.iter().all(|o| *o < 1.0),
        "{:?}",
        ude.overshoot_pct
    );
    assert!(
        ude.time_saturated > 20.0,
        "saturated {} s",
        ude.time_saturated
    );
    // The paper's diving PID gains do not stabilise eq. 19: the fin stays saturated.
    let pid = by(&m, "pid-paper").diving.as_ref().expect("diving");
    assert!(
        pid.time_saturated > 1000.0,
        "paper PID saturated {} s",
        pid.time_saturated
    );
    let tuned = by(&m, "pid-tuned").diving.as_ref().expect("diving");
    assert!(tuned.time_saturated < 200.0);
}

#[test]
fn diving_ude_smc_beats_pid_and_estimates_the_lumped_uncertainty() {
    for file in [
        "scenes/paper/diving_disturbance_20.toml",
        "scenes/paper/diving_disturbance_40.toml",
    ] {
        let m = metrics(file);
        let ude = by(&m, "ude-smc").diving.as_ref().expect("diving");
        let smc = by(&m, "smc").diving.as_ref().expect("diving");
        let pid = by(&m, "pid-tuned").diving.as_ref().expect("diving");
        assert!(
            ude.rms_error_settled < 0.2 * pid.rms_error_settled,
            "{file}: {} vs {}",
            ude.rms_error_settled,
            pid.rms_error_settled
        );
        assert!(smc.control_total_variation > 100.0 * ude.control_total_variation);
        assert!(
            ude.rms_e_minus_e_hat < 0.2 * ude.rms_e,
            "{file}: {} vs {}",
            ude.rms_e_minus_e_hat,
            ude.rms_e
        );
    }
}
