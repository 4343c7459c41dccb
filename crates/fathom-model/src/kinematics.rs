//! Kinematics: the skew matrix `S`, the rotation `R_zyx`, the Euler-rate transform `T_zyx`,
//! `J(eta)`, and a unit-quaternion alternative that has no singularity.

use nalgebra::{
    Matrix3, Matrix4x3, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector4, Vector6,
};

use crate::{Eta, ModelError, Nu};

/// `|cos(theta)|` below which the Euler-angle form is refused (theta within about
/// 5.7e-5 deg of +-90 deg). MSS `Tzyx.m` refuses only `cos(theta) == 0`; there, 1/cos already
/// amplifies round-off by more than 1e6, so fathom stops earlier and says why.
pub const EULER_SINGULARITY_COS_THETA: f64 = 1e-6;

/// Skew-symmetric matrix `S(a)` with `S(a) b = a x b`.
///
/// # Model
/// `S(a) = [0 -a3 a2; a3 0 -a1; -a2 a1 0]`
///
/// # Source
/// \[Fossen2021\] Eq. 2.10; MSS `Smtrx.m`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The sines and cosines of the Euler angles, computed once and shared by `R_zyx`,
/// `T_zyx` and the restoring forces in a model evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// Pitch angle theta (rad), kept for the singularity message.
    pub theta: f64,
    /// sin(phi)
    pub sphi: f64,
    /// cos(phi)
    pub cphi: f64,
    /// sin(theta)
    pub sth: f64,
    /// cos(theta)
    pub cth: f64,
    /// sin(psi)
    pub spsi: f64,
    /// cos(psi)
    pub cpsi: f64,
}

impl EulerTrig {
    /// Sines and cosines of `(phi, theta, psi)` (rad).
    #[inline]
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (spsi, cpsi) = psi.sin_cos();
        Self {
            theta,
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        }
    }

    /// `R_zyx`, see [`rzyx`].
    #[inline]
    pub fn rotation(&self) -> Matrix3<f64> {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
            ..
        } = *self;
        Matrix3::new(
            cpsi * cth,
            -spsi * cphi + cpsi * sth * sphi,
            spsi * sphi + cpsi * cphi * sth,
            spsi * cth,
            cpsi * cphi + sphi * sth * spsi,
            -cpsi * sphi + sth * spsi * cphi,
            -sth,
            cth * sphi,
            cth * cphi,
        )
    }

    /// `T_zyx`, see [`tzyx`].
    #[inline]
    pub fn rate_transform(&self) -> Result<Matrix3<f64>, ModelError> {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            ..
        } = *self;
        check_euler(self.theta, cth)?;
        // One division: the entries differ from MSS's `x / cth` by at most 1 ulp.
        let inv_cth = 1.0 / cth;
        let tth = sth * inv_cth;
        Ok(Matrix3::new(
            1.0,
            sphi * tth,
            cphi * tth,
            0.0,
            cphi,
            -sphi,
            0.0,
            sphi * inv_cth,
            cphi * inv_cth,
        ))
    }
}

/// Rotation matrix `R_zyx(phi, theta, psi)` from body to NED (the seed paper's `J1`).
///
/// # Model
/// `R = R_z(psi) R_y(theta) R_x(phi)`, entries as in seed eq. 6.
///
/// # Source
/// \[Fossen2021\] Eq. 2.18; seed eq. 6; MSS `Rzyx.m`.
#[inline]
pub fn rzyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    EulerTrig::new(phi, theta, psi).rotation()
}

/// Euler-angle rate transform `T_zyx(phi, theta)` with `[phi_dot theta_dot psi_dot] = T nu_2`
/// (the seed paper's `J2`).
///
/// # Model
/// `T = [1 sphi tth  cphi tth; 0 cphi -sphi; 0 sphi/cth cphi/cth]`
///
/// # Source
/// \[Fossen2021\] Eq. 2.28; MSS `Tzyx.m`.
///
/// # Deviation from source
/// Seed eq. 6 prints the (2,3) entry as `-sin(psi)`; that is a typo for `-sin(phi)`, used here.
/// MSS refuses only `cos(theta) == 0`; this returns [`ModelError::EulerSingularity`] once
/// `|cos(theta)| < EULER_SINGULARITY_COS_THETA`.
pub fn tzyx(phi: f64, theta: f64) -> Result<Matrix3<f64>, ModelError> {
    EulerTrig::new(phi, theta, 0.0).rate_transform()
}

fn check_euler(theta: f64, cth: f64) -> Result<(), ModelError> {
    if cth.abs() < EULER_SINGULARITY_COS_THETA || !cth.is_finite() {
        return Err(ModelError::EulerSingularity {
            theta_deg: theta.to_degrees(),
            cos_theta: cth.abs(),
            limit: EULER_SINGULARITY_COS_THETA,
        });
    }
    Ok(())
}

/// `J(eta) = diag(R_zyx, T_zyx)`, the 6x6 kinematic transform of seed eq. 5-6.
///
/// # Source
/// \[Fossen2021\] Eq. 2.40; seed eq. 5-6; MSS `eulerang.m`.
pub fn j_matrix(eta: &Eta) -> Result<Matrix6<f64>, ModelError> {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rzyx(eta.phi(), eta.theta(), eta.psi()));
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&tzyx(eta.phi(), eta.theta())?);
    Ok(j)
}

/// `eta_dot = J(eta) nu`, computed without forming the 6x6 matrix.
///
/// # Model
/// `p_dot_n = R_zyx(Theta) nu_1`, `Theta_dot = T_zyx(Theta) nu_2`
///
/// # Source
/// \[Fossen2021\] Eq. 2.40; seed eq. 5; MSS `eulerang.m` times `x(1:6)`.
#[inline]
pub fn eta_dot(eta: &Eta, nu: &Nu) -> Result<Vector6<f64>, ModelError> {
    eta_dot_trig(&EulerTrig::new(eta.phi(), eta.theta(), eta.psi()), nu)
}

/// [`eta_dot`] with the sines and cosines already computed.
#[inline]
pub fn eta_dot_trig(trig: &EulerTrig, nu: &Nu) -> Result<Vector6<f64>, ModelError> {
    let p = trig.rotation() * nu.linear();
    let th = trig.rate_transform()? * nu.angular();
    Ok(Vector6::new(p.x, p.y, p.z, th.x, th.y, th.z))
}

/// Unit-quaternion kinematics, free of the Euler singularity.
pub mod quaternion {
    use super::*;

    /// Rotation matrix `R(q)` of a unit quaternion `q = [eta eps1 eps2 eps3]` (scalar first).
    ///
    /// # Source
    /// \[Fossen2021\] Eq. 2.72.
    pub fn rquat(q: &Vector4<f64>) -> Matrix3<f64> {
        let uq = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        *uq.to_rotation_matrix().matrix()
    }

    /// `T(q)`, the 4x3 matrix with `q_dot = T(q) omega_b`.
    ///
    /// # Model
    /// `T(q) = 1/2 [-eps^T; eta I_3 + S(eps)]`
    ///
    /// # Source
    /// \[Fossen2021\] Eq. 2.78.
    pub fn tquat(q: &Vector4<f64>) -> Matrix4x3<f64> {
        let (eta, e1, e2, e3) = (q[0], q[1], q[2], q[3]);
        0.5 * Matrix4x3::new(-e1, -e2, -e3, eta, -e3, e2, e3, eta, -e1, -e2, e1, eta)
    }

    /// `q_dot = T(q) omega_b` (rad/s in, 1/s out).
    pub fn q_dot(q: &Vector4<f64>, omega_b: &Vector3<f64>) -> Vector4<f64> {
        tquat(q) * omega_b
    }

    /// Unit quaternion (scalar first) of the zyx Euler angles.
    pub fn from_euler(phi: f64, theta: f64, psi: f64) -> Vector4<f64> {
        let uq = UnitQuaternion::from_euler_angles(phi, theta, psi);
        Vector4::new(uq.w, uq.i, uq.j, uq.k)
    }

    /// zyx Euler angles `(phi, theta, psi)` of a quaternion, normalised first.
    pub fn to_euler(q: &Vector4<f64>) -> (f64, f64, f64) {
        let uq = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        uq.euler_angles()
    }

    /// The quaternion scaled back to unit length; integrators call this after each step,
    /// since explicit Runge-Kutta methods do not preserve `|q| = 1`.
    pub fn normalize(q: &Vector4<f64>) -> Vector4<f64> {
        q / q.norm()
    }
}
