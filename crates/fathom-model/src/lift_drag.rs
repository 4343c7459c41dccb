//! Hull lift and drag as functions of the angle of attack.

use nalgebra::Vector6;

/// Lift and drag coefficients `(C_L, C_D)` of a hull as a low-aspect-ratio wing.
///
/// # Model
/// `AR = b^2/S`, `C_L_alpha = pi AR / (1 + sqrt(1 + (AR/2)^2))`, `C_L = C_L_alpha alpha`,
/// `C_D = C_D0 + C_L^2 / (pi e AR)` with Oswald efficiency `e = 0.3` (b and S in m, m^2,
/// alpha in rad).
///
/// # Source
/// \[Fossen2021\] Sec. 8.4.4 (Beard and McLain 2012); MSS `coeffLiftDrag.m` with `sigma = 0`
/// (no stall blending).
pub fn coeff_lift_drag(span: f64, area: f64, cd_0: f64, alpha: f64) -> (f64, f64) {
    let e = 0.3;
    let ar = span * span / area;
    let cl_alpha = std::f64::consts::PI * ar / (1.0 + (1.0 + (ar / 2.0).powi(2)).sqrt());
    let cl = cl_alpha * alpha;
    let cd = cd_0 + cl * cl / (std::f64::consts::PI * e * ar);
    (cl, cd)
}

/// Lift and drag forces on the hull, rotated from the flow axes into the body frame.
///
/// # Model
/// `F_D = 1/2 rho U_r^2 S C_D`, `F_L = 1/2 rho U_r^2 S C_L` (N);
/// `tau = [cos(alpha)(-F_D) - sin(alpha)(-F_L), 0, sin(alpha)(-F_D) + cos(alpha)(-F_L), 0, 0, 0]`.
///
/// # Source
/// \[Fossen2021\] Eq. 8.60-8.61; MSS `forceLiftDrag.m`.
pub fn force_lift_drag(
    span: f64,
    area: f64,
    cd_0: f64,
    alpha: f64,
    u_r: f64,
    rho: f64,
) -> Vector6<f64> {
    let (cl, cd) = coeff_lift_drag(span, area, cd_0, alpha);
    let f_drag = 0.5 * rho * u_r * u_r * area * cd;
    let f_lift = 0.5 * rho * u_r * u_r * area * cl;
    let (sa, ca) = alpha.sin_cos();
    Vector6::new(
        ca * (-f_drag) - sa * (-f_lift),
        0.0,
        sa * (-f_drag) + ca * (-f_lift),
        0.0,
        0.0,
        0.0,
    )
}
