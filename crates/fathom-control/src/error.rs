use thiserror::Error;

/// Errors of controller design.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// The Riccati iteration did not converge or the Hamiltonian has imaginary-axis
    /// eigenvalues (the pair is not stabilizable/detectable).
    #[error("the algebraic Riccati equation has no stabilizing solution ({reason})")]
    NoRiccatiSolution {
        /// Why.
        reason: &'static str,
    },
    /// `S b = 0`: the surface cannot be reached by the input.
    #[error("S b = {value:e}: the sliding surface is not reachable by the input")]
    SingularSurface {
        /// The value of S b.
        value: f64,
    },
    /// A design parameter is out of range.
    #[error("invalid controller parameter {name} = {value}: {expected}")]
    InvalidParameter {
        /// Name.
        name: &'static str,
        /// Value.
        value: f64,
        /// Expected.
        expected: &'static str,
    },
}
