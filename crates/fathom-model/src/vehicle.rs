//! The interface every vehicle model implements.

use nalgebra::Matrix6;

use crate::{Current, Eta, ModelError, Nu, StateVector};

/// A vehicle model: the layout of its state and commands, and `x_dot = f(x, u_c, current)`.
///
/// The model computes derivatives only; the integrators in [`crate::integrators`] step it,
/// with the command held over each step (zero-order hold).
pub trait Vehicle: Send + Sync {
    /// Full state (rigid-body states first: `[nu, eta, ...]`).
    type State: StateVector;
    /// Command vector.
    type Command: StateVector;

    /// Short name, as used by the CLI (`nps-auv2`, `remus100`).
    const NAME: &'static str;
    /// Names of the state components, in order (as in the reference CSV headers).
    const STATE_NAMES: &'static [&'static str];
    /// Names of the command components, in order.
    const COMMAND_NAMES: &'static [&'static str];

    /// The state derivative `x_dot = f(x, u_c)` for a given current.
    fn xdot(
        &self,
        x: &Self::State,
        command: &Self::Command,
        current: &Current,
    ) -> Result<Self::State, ModelError>;

    /// The (constant) 6x6 mass matrix `M = M_RB + M_A` (kg, kg m, kg m^2).
    fn mass_matrix(&self) -> Matrix6<f64>;

    /// The generalised velocity part of a state.
    fn nu(x: &Self::State) -> Nu {
        let s = x.as_slice();
        Nu::new(s[0], s[1], s[2], s[3], s[4], s[5])
    }

    /// The position and attitude part of a state.
    fn eta(x: &Self::State) -> Eta {
        let s = x.as_slice();
        Eta::new(s[6], s[7], s[8], s[9], s[10], s[11])
    }
}

/// Check a computed derivative for NaN or infinity; names the first bad component.
pub(crate) fn check_finite<S: StateVector>(
    vehicle: &'static str,
    names: &'static [&'static str],
    xdot: S,
) -> Result<S, ModelError> {
    if let Some((index, &value)) = xdot
        .as_slice()
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(ModelError::NonFinite {
            vehicle,
            index,
            name: names[index],
            value,
        });
    }
    Ok(xdot)
}

/// Refuse any parameter that is not finite and positive, naming the first.
pub(crate) fn require_positive(
    vehicle: &'static str,
    values: &[(&'static str, f64)],
) -> Result<(), ModelError> {
    match values.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
        Some(&(name, value)) => Err(ModelError::InvalidParameter {
            vehicle,
            name,
            value,
            expected: "a finite value > 0",
        }),
        None => Ok(()),
    }
}
