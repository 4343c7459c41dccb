//! The vehicle models.

pub mod nps_auv2;
pub mod nps_auv2_analytic;
pub mod remus100;

/// MATLAB's `sign`: -1, 0 or +1 (Rust's `f64::signum` returns +1 for +0).
#[inline]
pub(crate) fn matlab_sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
