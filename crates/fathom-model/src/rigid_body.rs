//! Rigid-body mass and Coriolis-centripetal matrices.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::kinematics::skew;

/// System transformation matrix `H(r)`, which moves a 6-DOF quantity from the point `r`
/// to the origin CO: `M_CO = H(r)^T M_r H(r)`.
///
/// # Model
/// `H(r) = [I_3 S(r)^T; 0 I_3]`, and `H(r)^-1 = H(-r)`.
///
/// # Source
/// \[Fossen2021\] Eq. 3.29; MSS `Hmtrx.m`.
pub fn hmtrx(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&skew(r).transpose());
    h
}

/// Rigid-body mass matrix `M_RB` about the body origin CO, with the inertia given about CO.
///
/// # Model
/// `M_RB = [m I_3  -m S(r_bg); m S(r_bg)  I_b]` with m in kg, r_bg in m (CG from CO),
/// I_b in kg m^2 (inertia dyadic about CO).
///
/// # Source
/// \[Fossen2021\] Eq. 3.44; MSS `npsauv.m` (`MRB`), which passes the inertia about CO.
pub fn m_rb(m: f64, r_bg: &Vector3<f64>, i_b: &Matrix3<f64>) -> Matrix6<f64> {
    let s = skew(r_bg);
    let mut mrb = Matrix6::zeros();
    mrb.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    mrb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * s));
    mrb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * s));
    mrb.fixed_view_mut::<3, 3>(3, 3).copy_from(i_b);
    mrb
}

/// Rigid-body mass matrix `M_RB` about CO from the inertia `I_g` about the centre of gravity.
///
/// # Model
/// `M_RB = H(r_bg)^T diag(m I_3, I_g) H(r_bg)`, which equals [`m_rb`] with
/// `I_b = I_g - m S(r_bg)^2` (parallel-axes theorem).
///
/// # Source
/// \[Fossen2021\] Eq. 3.45; MSS `spheroid.m`.
pub fn m_rb_from_cg(m: f64, r_bg: &Vector3<f64>, i_g: &Matrix3<f64>) -> Matrix6<f64> {
    let h = hmtrx(r_bg);
    let mut m_cg = Matrix6::zeros();
    m_cg.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    m_cg.fixed_view_mut::<3, 3>(3, 3).copy_from(i_g);
    h.transpose() * m_cg * h
}

/// Rigid-body Coriolis-centripetal matrix `C_RB(nu_2)` about CO, from the CG form.
///
/// # Model
/// `C_RB = H(r_bg)^T [m S(nu_2) 0; 0 -S(I_g nu_2)] H(r_bg)`; it is skew-symmetric, so
/// `nu^T C_RB nu = 0` (C_RB does no work).
///
/// # Source
/// \[Fossen2021\] Eq. 3.63 (linear-velocity-independent form); MSS `spheroid.m`.
pub fn c_rb_from_cg(
    m: f64,
    r_bg: &Vector3<f64>,
    i_g: &Matrix3<f64>,
    nu_2: &Vector3<f64>,
) -> Matrix6<f64> {
    let h = hmtrx(r_bg);
    let mut c_cg = Matrix6::zeros();
    c_cg.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(m * skew(nu_2)));
    c_cg.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(-skew(&(i_g * nu_2))));
    h.transpose() * c_cg * h
}
