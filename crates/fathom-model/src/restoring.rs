//! Restoring (gravity and buoyancy) forces of a submerged vehicle.

use nalgebra::{Vector3, Vector6};

/// Restoring forces and moments `g(eta)` (they enter as `M nu_dot + ... + g(eta) = tau`).
///
/// # Model
/// For weight W and buoyancy B (N), CG `r_bg` and CB `r_bb` (m, from CO):
/// ```text
/// g = [ (W-B) sth
///      -(W-B) cth sphi
///      -(W-B) cth cphi
///      -(y_g W - y_b B) cth cphi + (z_g W - z_b B) cth sphi
///       (z_g W - z_b B) sth      + (x_g W - x_b B) cth cphi
///      -(x_g W - x_b B) cth sphi - (y_g W - y_b B) sth ]
/// ```
///
/// # Source
/// \[Fossen2021\] Eq. 4.6; MSS `gvect.m` (and `gRvect.m`, which is the same through R_zyx).
pub fn g_eta(
    w_weight: f64,
    b_buoyancy: f64,
    phi: f64,
    theta: f64,
    r_bg: &Vector3<f64>,
    r_bb: &Vector3<f64>,
) -> Vector6<f64> {
    let (sth, cth) = theta.sin_cos();
    let (sphi, cphi) = phi.sin_cos();
    g_eta_trig(w_weight, b_buoyancy, sphi, cphi, sth, cth, r_bg, r_bb)
}

/// [`g_eta`] with the sines and cosines of phi and theta already computed.
#[expect(clippy::too_many_arguments, reason = "the symbols of Eq. 4.6")]
#[inline]
pub fn g_eta_trig(
    w_weight: f64,
    b_buoyancy: f64,
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
    r_bg: &Vector3<f64>,
    r_bb: &Vector3<f64>,
) -> Vector6<f64> {
    let (w, b) = (w_weight, b_buoyancy);
    let xw = r_bg.x * w - r_bb.x * b;
    let yw = r_bg.y * w - r_bb.y * b;
    let zw = r_bg.z * w - r_bb.z * b;
    Vector6::new(
        (w - b) * sth,
        -(w - b) * cth * sphi,
        -(w - b) * cth * cphi,
        -yw * cth * cphi + zw * cth * sphi,
        zw * sth + xw * cth * cphi,
        -xw * cth * sphi - yw * sth,
    )
}

/// Acceleration of gravity at latitude `mu` (rad) on the WGS-84 ellipsoid (m/s^2).
///
/// # Model
/// `g = 9.7803253359 (1 + 0.001931850400 sin^2 mu) / sqrt(1 - 0.006694384442 sin^2 mu)`
/// (Somigliana's formula).
///
/// # Source
/// MSS `INS/functions/gravity.m`; \[Fossen2021\] Sec. 14.
pub fn gravity_wgs84(mu: f64) -> f64 {
    let s2 = mu.sin().powi(2);
    9.7803253359 * (1.0 + 0.001931850400 * s2) / (1.0 - 0.006694384442 * s2).sqrt()
}
