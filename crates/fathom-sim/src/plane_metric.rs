//! The plane metrics as one table: each summary figure of a plane's [`PlaneMetrics`] with
//! its name (the metrics JSON's key for a figure kept whole, `<key>_max` or `_mean` for one
//! summarising the per-step lists) and its value. The sweep's columns and the paper tables
//! read it; nothing else names or computes a plane metric's summary.

use crate::metrics::PlaneMetrics;

/// One summary figure of a plane's metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlaneMetric {
    /// RMS of `y - y_d` over the whole run (rad or m).
    RmsErrorWhole,
    /// Largest `|y - y_d|` over the whole run.
    MaxErrorWhole,
    /// RMS of `y - y_d` outside the settling windows.
    RmsErrorSettled,
    /// Largest `|y - y_d|` outside the settling windows.
    MaxErrorSettled,
    /// Integral of `|y - y_d|` (rad s or m s).
    Iae,
    /// Largest overshoot of the steps (% of the step).
    OvershootPctMax,
    /// Longest settling time of the steps (s); NaN when one never settled.
    SettlingTimeMax,
    /// Mean settling time of the steps that settled (s).
    SettlingTimeMean,
    /// Largest steady-state error of the segments (rad or m).
    SteadyStateErrorMax,
    /// Integral of `u^2` (input unit squared times s).
    ControlEnergy,
    /// Total variation of the input command (input unit): the chattering measure.
    ControlTotalVariation,
    /// Time at the input limit, whole run (s).
    TimeSaturated,
    /// Longest time at the input limit in one segment (s).
    TimeSaturatedPerStepMax,
    /// RMS of the true lumped uncertainty e.
    RmsE,
    /// Largest `|e|`.
    MaxAbsE,
    /// RMS of `e - e_hat`; NaN without an estimate.
    RmsEMinusEHat,
    /// Largest `|sigma|`; NaN without a surface.
    MaxAbsSigma,
    /// Reaching time of the surface from `sigma(0)` (s).
    SigmaReachTime,
}

/// The largest of `v`, NaN when empty or when any is NaN (a step that never settled is the
/// worst case).
fn max_of(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().copied().fold(f64::NEG_INFINITY, |a, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    })
}

/// The mean of the finite values of `v`; NaN when none is.
fn finite_mean(v: &[f64]) -> f64 {
    let ok: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if ok.is_empty() {
        f64::NAN
    } else {
        ok.iter().sum::<f64>() / ok.len() as f64
    }
}

impl PlaneMetric {
    /// The columns of a sweep's results, per plane, in their order.
    pub const SWEEP: [PlaneMetric; 15] = [
        Self::RmsErrorWhole,
        Self::MaxErrorWhole,
        Self::RmsErrorSettled,
        Self::MaxErrorSettled,
        Self::Iae,
        Self::OvershootPctMax,
        Self::SettlingTimeMax,
        Self::SteadyStateErrorMax,
        Self::ControlEnergy,
        Self::ControlTotalVariation,
        Self::TimeSaturated,
        Self::RmsE,
        Self::MaxAbsE,
        Self::RmsEMinusEHat,
        Self::MaxAbsSigma,
    ];

    /// Every metric.
    pub const ALL: [PlaneMetric; 18] = [
        Self::RmsErrorWhole,
        Self::MaxErrorWhole,
        Self::RmsErrorSettled,
        Self::MaxErrorSettled,
        Self::Iae,
        Self::OvershootPctMax,
        Self::SettlingTimeMax,
        Self::SettlingTimeMean,
        Self::SteadyStateErrorMax,
        Self::ControlEnergy,
        Self::ControlTotalVariation,
        Self::TimeSaturated,
        Self::TimeSaturatedPerStepMax,
        Self::RmsE,
        Self::MaxAbsE,
        Self::RmsEMinusEHat,
        Self::MaxAbsSigma,
        Self::SigmaReachTime,
    ];

    /// Its name: the metrics JSON's key, with `_max` or `_mean` for a summary of a list.
    pub fn name(self) -> &'static str {
        match self {
            Self::RmsErrorWhole => "rms_error_whole",
            Self::MaxErrorWhole => "max_error_whole",
            Self::RmsErrorSettled => "rms_error_settled",
            Self::MaxErrorSettled => "max_error_settled",
            Self::Iae => "iae",
            Self::OvershootPctMax => "overshoot_pct_max",
            Self::SettlingTimeMax => "settling_time_max",
            Self::SettlingTimeMean => "settling_time_mean",
            Self::SteadyStateErrorMax => "steady_state_error_max",
            Self::ControlEnergy => "control_energy",
            Self::ControlTotalVariation => "control_total_variation",
            Self::TimeSaturated => "time_saturated",
            Self::TimeSaturatedPerStepMax => "time_saturated_per_step_max",
            Self::RmsE => "rms_e",
            Self::MaxAbsE => "max_abs_e",
            Self::RmsEMinusEHat => "rms_e_minus_e_hat",
            Self::MaxAbsSigma => "max_abs_sigma",
            Self::SigmaReachTime => "sigma_reach_time",
        }
    }

    /// Its value in SI units (rad for the steering plane's errors).
    pub fn of(self, m: &PlaneMetrics) -> f64 {
        match self {
            Self::RmsErrorWhole => m.rms_error_whole,
            Self::MaxErrorWhole => m.max_error_whole,
            Self::RmsErrorSettled => m.rms_error_settled,
            Self::MaxErrorSettled => m.max_error_settled,
            Self::Iae => m.iae,
            Self::OvershootPctMax => max_of(&m.overshoot_pct),
            Self::SettlingTimeMax => max_of(&m.settling_time),
            Self::SettlingTimeMean => finite_mean(&m.settling_time),
            Self::SteadyStateErrorMax => max_of(&m.steady_state_error),
            Self::ControlEnergy => m.control_energy,
            Self::ControlTotalVariation => m.control_total_variation,
            Self::TimeSaturated => m.time_saturated,
            Self::TimeSaturatedPerStepMax => max_of(&m.time_saturated_per_step),
            Self::RmsE => m.rms_e,
            Self::MaxAbsE => m.max_abs_e,
            Self::RmsEMinusEHat => m.rms_e_minus_e_hat,
            Self::MaxAbsSigma => m.max_abs_sigma,
            Self::SigmaReachTime => m.sigma_reach_time,
        }
    }

    /// `true` for a figure in the plane output's unit (rad or m; rad s or m s for the IAE),
    /// which a table may show in degrees for the steering plane.
    pub fn in_output_unit(self) -> bool {
        matches!(
            self,
            Self::RmsErrorWhole
                | Self::MaxErrorWhole
                | Self::RmsErrorSettled
                | Self::MaxErrorSettled
                | Self::Iae
                | Self::SteadyStateErrorMax
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics() -> PlaneMetrics {
        PlaneMetrics {
            rms_error_whole: 1.0,
            max_error_whole: 2.0,
            rms_error_settled: 3.0,
            max_error_settled: 4.0,
            iae: 5.0,
            overshoot_pct: vec![6.0, 6.5],
            settling_time: vec![7.0, 7.5],
            steady_state_error: vec![8.0, 8.5],
            control_energy: 9.0,
            control_total_variation: 10.0,
            time_saturated: 11.0,
            time_saturated_per_step: vec![12.0, 12.5],
            rms_e: 13.0,
            max_abs_e: 14.0,
            max_abs_sigma: 15.0,
            sigma_reach_time: 16.0,
            rms_e_minus_e_hat: 17.0,
        }
    }

    /// A figure kept whole is the JSON's value at its name; a summary of a list is the
    /// largest (or the mean) of the JSON's list at its name less the suffix.
    #[test]
    fn every_metric_is_named_as_the_json_names_its_data() {
        let m = metrics();
        let json = serde_json::to_value(&m).expect("json");
        for metric in PlaneMetric::ALL {
            let name = metric.name();
            let value = metric.of(&m);
            if let Some(v) = json.get(name) {
                assert_eq!(v.as_f64(), Some(value), "{name}");
                continue;
            }
            let (list, how) = name
                .strip_suffix("_max")
                .map(|l| (l, "max"))
                .or_else(|| name.strip_suffix("_mean").map(|l| (l, "mean")))
                .unwrap_or_else(|| panic!("{name} is neither a JSON key nor a summary"));
            let items: Vec<f64> = json[list]
                .as_array()
                .unwrap_or_else(|| panic!("{list} is a list"))
                .iter()
                .filter_map(|v| v.as_f64())
                .collect();
            let want = match how {
                "max" => items.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                _ => items.iter().sum::<f64>() / items.len() as f64,
            };
            assert_eq!(value.to_bits(), want.to_bits(), "{name}: {value} vs {want}");
        }
    }

    #[test]
    fn a_step_that_never_settled_is_the_largest_settling_time_and_left_out_of_the_mean() {
        let mut m = metrics();
        m.settling_time = vec![7.0, f64::NAN];
        assert!(PlaneMetric::SettlingTimeMax.of(&m).is_nan());
        assert_eq!(
            PlaneMetric::SettlingTimeMean.of(&m).to_bits(),
            7.0f64.to_bits()
        );
        m.settling_time.clear();
        assert!(PlaneMetric::SettlingTimeMax.of(&m).is_nan());
        assert!(PlaneMetric::SettlingTimeMean.of(&m).is_nan());
    }

    #[test]
    fn names_are_unique_and_the_sweep_columns_are_among_them() {
        let names: std::collections::BTreeSet<_> =
            PlaneMetric::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(names.len(), PlaneMetric::ALL.len());
        assert!(
            PlaneMetric::SWEEP
                .iter()
                .all(|m| PlaneMetric::ALL.contains(m))
        );
    }
}
