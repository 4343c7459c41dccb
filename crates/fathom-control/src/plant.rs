//! Single-input linear plants.

use nalgebra::{Matrix3, Vector3};

/// `x_dot = A x + b u`, `y = c^T x`, three states (the seed paper's steering and diving
/// models are both of this size).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// System matrix A.
    pub a: Matrix3<f64>,
    /// Input vector b.
    pub b: Vector3<f64>,
    /// Output vector c.
    pub c: Vector3<f64>,
}

impl Plant {
    /// `A x + b u`.
    #[inline]
    pub fn xdot(&self, x: &Vector3<f64>, u: f64) -> Vector3<f64> {
        self.a * x + self.b * u
    }

    /// Eigenvalues of A as `(re, im)`.
    pub fn eigenvalues(&self) -> Vec<(f64, f64)> {
        self.a
            .complex_eigenvalues()
            .iter()
            .map(|c| (c.re, c.im))
            .collect()
    }

    /// Eigenvalues of `A - b k^T` (state feedback `u = -k^T x`).
    pub fn closed_loop_eigenvalues(&self, k: &Vector3<f64>) -> Vec<(f64, f64)> {
        (self.a - self.b * k.transpose())
            .complex_eigenvalues()
            .iter()
            .map(|c| (c.re, c.im))
            .collect()
    }
}
