//! Linear and quadratic damping.

use nalgebra::{Matrix6, Vector3, Vector6};

/// Time constants and damping ratios that set a diagonal linear damping matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingTimeConstants {
    /// Surge time constant T1 (s).
    pub t_surge: f64,
    /// Sway time constant T2 (s); heave uses the same (T3 = T2, as MSS assumes for AUVs).
    pub t_sway: f64,
    /// Yaw time constant T6 (s).
    pub t_yaw: f64,
    /// Relative damping ratio in roll, zeta4.
    pub zeta_roll: f64,
    /// Relative damping ratio in pitch, zeta5.
    pub zeta_pitch: f64,
}

/// Diagonal linear damping matrix `D` of a submerged vehicle from time constants and
/// damping ratios.
///
/// # Model
/// `D = diag(M11/T1, M22/T2, M33/T2, 2 zeta4 w4 M44, 2 zeta5 w5 M55, M66/T6)` with
/// `w4 = sqrt(W (z_g - z_b)/M44)`, `w5 = sqrt(W (z_g - z_b)/M55)` (rad/s), `M = M_RB + M_A`,
/// W in N, z in m.
///
/// # Source
/// \[Fossen2021\] Sec. 6.4 (Eq. 6.73-6.74); MSS `Dmtrx.m`.
pub fn linear_damping(
    tc: &DampingTimeConstants,
    m: &Matrix6<f64>,
    w_weight: f64,
    r_bg: &Vector3<f64>,
    r_bb: &Vector3<f64>,
) -> Matrix6<f64> {
    let bg_z = r_bg.z - r_bb.z;
    let w4 = (w_weight * bg_z / m[(3, 3)]).sqrt();
    let w5 = (w_weight * bg_z / m[(4, 4)]).sqrt();
    Matrix6::from_diagonal(&Vector6::new(
        m[(0, 0)] / tc.t_surge,
        m[(1, 1)] / tc.t_sway,
        m[(2, 2)] / tc.t_sway,
        m[(3, 3)] * 2.0 * tc.zeta_roll * w4,
        m[(4, 4)] * 2.0 * tc.zeta_pitch * w5,
        m[(5, 5)] / tc.t_yaw,
    ))
}

/// Quadratic (drag-like) damping force `D_n(nu_r) nu_r` for a diagonal coefficient vector.
///
/// # Model
/// `(D_n(nu_r) nu_r)_i = d_i |nu_r,i| nu_r,i` with `d_i >= 0` (N s^2/m^2 or N m s^2), so the
/// force is dissipative: `nu_r^T D_n nu_r >= 0`.
///
/// # Source
/// \[Fossen2021\] Eq. 6.66 (diagonal form).
pub fn quadratic_damping(d: &Vector6<f64>, nu_r: &Vector6<f64>) -> Vector6<f64> {
    d.component_mul(&nu_r.map(|x| x.abs()).component_mul(nu_r))
}
