//! Coriolis-centripetal matrices from a mass matrix (Kirchhoff's form).

use nalgebra::{Matrix6, Vector6};

use crate::kinematics::skew;

/// Coriolis-centripetal matrix `C(nu)` of a 6x6 mass matrix, skew-symmetric by construction.
///
/// # Model
/// With `M` symmetrised, `M = [M11 M12; M21 M22]`:
/// `C(nu) = [0  -S(M11 nu_1 + M12 nu_2); -S(M11 nu_1 + M12 nu_2)  -S(M21 nu_1 + M22 nu_2)]`.
/// Used for both `C_RB(nu)` (from `M_RB`) and `C_A(nu_r)` (from `M_A`).
///
/// # Source
/// \[Fossen2021\] Thm. 3.2, Eq. 3.46; MSS `m2c.m`.
pub fn m2c(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let ms = 0.5 * (m + m.transpose());
    let m11 = ms.fixed_view::<3, 3>(0, 0);
    let m12 = ms.fixed_view::<3, 3>(0, 3);
    let m21 = m12.transpose();
    let m22 = ms.fixed_view::<3, 3>(3, 3);
    let nu1 = nu.fixed_rows::<3>(0);
    let nu2 = nu.fixed_rows::<3>(3);
    let a = m11 * nu1 + m12 * nu2;
    let b = m21 * nu1 + m22 * nu2;
    let sa = skew(&a);
    let sb = skew(&b);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sa));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-sb));
    c
}
