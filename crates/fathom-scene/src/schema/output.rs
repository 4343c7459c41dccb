//! `[output]`: the files written and the logging rate.

use super::*;

fn default_log_rate() -> f64 {
    20.0
}
fn default_settle() -> f64 {
    60.0
}

/// Output files.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Rerun recording (.rrd).
    pub recording: Option<PathBuf>,
    /// CSV of the logged signals.
    pub csv: Option<PathBuf>,
    /// Metrics (JSON).
    pub metrics: Option<PathBuf>,
    /// Logging rate (Hz).
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Time after each reference change excluded from the tracking-error metrics (s).
    #[serde(default = "default_settle")]
    pub settle: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            recording: None,
            csv: None,
            metrics: None,
            log_rate: default_log_rate(),
            settle: default_settle(),
        }
    }
}

impl OutputSpec {
    /// The logging rate and the settling time in range.
    pub(super) fn check(&self) -> Check {
        positive("output.log_rate", self.log_rate, "the logging rate (Hz)")?;
        if !(self.settle.is_finite() && self.settle >= 0.0) {
            return Err(("output.settle".into(), "must be >= 0 s".into()));
        }
        Ok(())
    }
}
