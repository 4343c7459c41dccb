//! Sliding surfaces `sigma = S (x - x_d)` and their design by LQR.

use nalgebra::{DMatrix, Matrix3, RowVector3, Vector3};

use crate::{ControlError, Plant, care};

/// A sliding surface `sigma = S x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlidingSurface {
    /// The row vector S.
    pub s: RowVector3<f64>,
}

impl SlidingSurface {
    /// A given S (as the seed paper's `S_y = [0.01 0.08 0.05]`), checked to be reachable:
    /// `S b != 0`.
    pub fn new(s: [f64; 3], plant: &Plant) -> Result<Self, ControlError> {
        let surface = Self {
            s: RowVector3::new(s[0], s[1], s[2]),
        };
        let sb = surface.sb(plant);
        if !(sb.abs() > 1e-12 && sb.is_finite()) {
            return Err(ControlError::SingularSurface { value: sb });
        }
        Ok(surface)
    }

    /// `S b`.
    pub fn sb(&self, plant: &Plant) -> f64 {
        (self.s * plant.b)[0]
    }

    /// Design S by LQR on the regular form (Utkin and Young 1978).
    ///
    /// # Method
    /// An orthogonal T (Householder) takes b to `[0 0 b2]`. In `z = T x` the first two
    /// states obey `z1_dot = A11 z1 + A12 z2`, where z2 acts as a virtual input. The LQR
    /// problem `min int z^T (T Q T^T) z dt` on that subsystem (cross terms removed as usual)
    /// gives `z2 = -K1 z1`, so the surface is `sigma = [K1 1] T x`. The motion on it,
    /// `z1_dot = (A11 - A12 K1) z1`, has the LQR's guaranteed stability.
    ///
    /// # Source
    /// Utkin and Young, "Methods for constructing discontinuity planes in multidimensional
    /// variable structure systems", Autom. Remote Control 39, 1978; Edwards and Spurgeon,
    /// *Sliding Mode Control: Theory and Applications*, 1998, Sec. 4.2.2.
    pub fn lqr(plant: &Plant, q_diag: [f64; 3]) -> Result<Self, ControlError> {
        if let Some(&bad) = q_diag.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(ControlError::InvalidParameter {
                name: "q",
                value: bad,
                expected: "every LQR weight finite and > 0",
            });
        }
        let t = householder_to_last(&plant.b);
        let az = t * plant.a * t.transpose();
        let q = Matrix3::from_diagonal(&Vector3::from(q_diag));
        let qz = t * q * t.transpose();
        let a11 = DMatrix::from_fn(2, 2, |i, j| az[(i, j)]);
        let a12 = DMatrix::from_fn(2, 1, |i, _| az[(i, 2)]);
        let q11 = DMatrix::from_fn(2, 2, |i, j| qz[(i, j)]);
        let q12 = DMatrix::from_fn(2, 1, |i, _| qz[(i, 2)]);
        let q22 = qz[(2, 2)];
        // Remove the cross term: v = z2 + q22^-1 q12^T z1.
        let a_hat = &a11 - &a12 * (q12.transpose() / q22);
        let q_hat = &q11 - &q12 * (q12.transpose() / q22);
        let p = care(&a_hat, &a12, &q_hat, &DMatrix::from_element(1, 1, q22))?;
        let k1 = (a12.transpose() * &p + q12.transpose()) / q22;
        let sz = RowVector3::new(k1[(0, 0)], k1[(0, 1)], 1.0);
        let s = sz * t;
        Self::new([s[0], s[1], s[2]], plant)
    }

    /// Eigenvalues of the motion on the surface, `(I - b (S b)^-1 S) A`: one is zero (the
    /// direction off the surface); the others are the sliding poles.
    pub fn sliding_poles(&self, plant: &Plant) -> Vec<(f64, f64)> {
        let sb = self.sb(plant);
        let a_eq = (Matrix3::identity() - plant.b * self.s / sb) * plant.a;
        let mut e: Vec<(f64, f64)> = a_eq
            .complex_eigenvalues()
            .iter()
            .map(|c| (c.re, c.im))
            .collect();
        // Drop the one nearest zero (the reaching direction).
        if let Some(i) = e
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.0.hypot(a.1.1)).total_cmp(&b.1.0.hypot(b.1.1)))
            .map(|(i, _)| i)
        {
            e.remove(i);
        }
        e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        e
    }
}

/// Orthogonal (Householder) T with `T b = [0, 0, +-|b|]`.
fn householder_to_last(b: &Vector3<f64>) -> Matrix3<f64> {
    let norm = b.norm();
    let sign = if b.z >= 0.0 { 1.0 } else { -1.0 };
    let target = Vector3::new(0.0, 0.0, sign * norm);
    let v = b - target;
    if v.norm() < 1e-15 * norm.max(1e-300) {
        return Matrix3::identity();
    }
    let v = v / v.norm();
    Matrix3::identity() - 2.0 * v * v.transpose()
}
