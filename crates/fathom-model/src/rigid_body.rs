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

/// The product `C_RB(nu_2) v` of [`c_rb_from_cg`] with a vector, without forming the matrix.
///
/// # Model
/// With `H(r) = [I S(r)^T; 0 I]`: `H v = [v_1 + v_2 x r; v_2]`, the CG form
/// `[m S(nu_2); -S(I_g nu_2)]` applied to it gives `w = [m nu_2 x (H v)_1; -(I_g nu_2) x v_2]`,
/// and `H^T w = [w_1; r x w_1 + w_2]`: about 40 flops instead of the two 6x6 products
/// (equal to `c_rb_from_cg(..) * v` up to round-off; tested).
///
/// # Source
/// \[Fossen2021\] Eq. 3.63 and 3.29 (the transformation `H(r_bg)`); MSS `spheroid.m`.
pub fn c_rb_times_from_cg(
    m: f64,
    r_bg: &Vector3<f64>,
    i_g: &Matrix3<f64>,
    nu_2: &Vector3<f64>,
    v: &nalgebra::Vector6<f64>,
) -> nalgebra::Vector6<f64> {
    let v1 = Vector3::new(v[0], v[1], v[2]);
    let v2 = Vector3::new(v[3], v[4], v[5]);
    let hv1 = v1 + v2.cross(r_bg);
    let w1 = m * nu_2.cross(&hv1);
    let w2 = -(i_g * nu_2).cross(&v2);
    let top = w1;
    let bottom = r_bg.cross(&w1) + w2;
    nalgebra::Vector6::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_rb_times_is_the_matrix_times_the_vector() {
        let (m, r) = (31.9, Vector3::new(0.01, -0.02, 0.02));
        let i_g = Matrix3::new(0.2, 0.01, 0.0, 0.01, 3.4, 0.02, 0.0, 0.02, 3.5);
        let nu_2 = Vector3::new(0.1, -0.3, 0.25);
        let v = nalgebra::Vector6::new(1.4, -0.2, 0.1, 0.1, -0.3, 0.25);
        let full = c_rb_from_cg(m, &r, &i_g, &nu_2) * v;
        let fast = c_rb_times_from_cg(m, &r, &i_g, &nu_2, &v);
        assert!(
            (full - fast).norm() < 1e-13 * full.norm().max(1.0),
            "{full} vs {fast}"
        );
    }
}
