//! Named generalised vectors (`nu`, `eta`) and the state-vector abstraction the
//! integrators work on.

use nalgebra::{SVector, Vector3, Vector6};

/// A fixed-size state vector an integrator can step: `SVector<f64, N>` for every `N`.
///
/// The operations are the few an explicit Runge-Kutta method needs; they never allocate.
pub trait StateVector: Copy + Clone + std::fmt::Debug + PartialEq + Send + Sync + 'static {
    /// The number of components.
    const DIM: usize;
    /// All zeros.
    fn zeros() -> Self;
    /// `self + h * k`.
    fn add_scaled(&self, h: f64, k: &Self) -> Self;
    /// The components as a slice.
    fn as_slice(&self) -> &[f64];
    /// The components as a mutable slice.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// `true` when every component is finite.
    fn is_finite(&self) -> bool {
        self.as_slice().iter().all(|v| v.is_finite())
    }
}

impl<const N: usize> StateVector for SVector<f64, N> {
    const DIM: usize = N;
    fn zeros() -> Self {
        SVector::<f64, N>::zeros()
    }
    #[inline]
    fn add_scaled(&self, h: f64, k: &Self) -> Self {
        self + k * h
    }
    fn as_slice(&self) -> &[f64] {
        self.as_slice()
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// Generalised velocity `nu = [u v w p q r]` in the body frame (m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nu(pub Vector6<f64>);

impl Nu {
    /// From the six components.
    pub fn new(u: f64, v: f64, w: f64, p: f64, q: f64, r: f64) -> Self {
        Self(Vector6::new(u, v, w, p, q, r))
    }
    /// Surge velocity (m/s).
    pub fn u(&self) -> f64 {
        self.0[0]
    }
    /// Sway velocity (m/s).
    pub fn v(&self) -> f64 {
        self.0[1]
    }
    /// Heave velocity (m/s).
    pub fn w(&self) -> f64 {
        self.0[2]
    }
    /// Roll rate (rad/s).
    pub fn p(&self) -> f64 {
        self.0[3]
    }
    /// Pitch rate (rad/s).
    pub fn q(&self) -> f64 {
        self.0[4]
    }
    /// Yaw rate (rad/s).
    pub fn r(&self) -> f64 {
        self.0[5]
    }
    /// Linear velocity `nu_1 = [u v w]`.
    pub fn linear(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(0).into()
    }
    /// Angular velocity `nu_2 = [p q r]`.
    pub fn angular(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(3).into()
    }
}

/// Position and Euler attitude `eta = [x y z phi theta psi]` in NED (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eta(pub Vector6<f64>);

impl Eta {
    /// From the six components.
    pub fn new(x: f64, y: f64, z: f64, phi: f64, theta: f64, psi: f64) -> Self {
        Self(Vector6::new(x, y, z, phi, theta, psi))
    }
    /// North position (m).
    pub fn x(&self) -> f64 {
        self.0[0]
    }
    /// East position (m).
    pub fn y(&self) -> f64 {
        self.0[1]
    }
    /// Depth (m, positive down).
    pub fn z(&self) -> f64 {
        self.0[2]
    }
    /// Roll angle (rad).
    pub fn phi(&self) -> f64 {
        self.0[3]
    }
    /// Pitch angle (rad).
    pub fn theta(&self) -> f64 {
        self.0[4]
    }
    /// Yaw angle (rad).
    pub fn psi(&self) -> f64 {
        self.0[5]
    }
    /// NED position `[x y z]`.
    pub fn position(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(0).into()
    }
}
