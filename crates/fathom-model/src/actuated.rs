//! How a vehicle is actuated, beside [`Vehicle`] (what it is): its plane inputs and its
//! thrust channel, and the layout of the trim's unknowns and equations.

use crate::{Plane, StateVector, Vehicle};

/// One unknown of a trim: the thrust channel, a state component, or a plane input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrimUnknown {
    /// The thrust channel ([`Actuated::THRUST_UNIT`]): a propeller or common shaft speed,
    /// or a file vehicle's surge force.
    Thrust,
    /// The state component of this index.
    State(usize),
    /// The plane input of this index into [`Actuated::INPUT_NAMES`].
    Input(usize),
}

/// What a vehicle's trim solves for: as many unknowns as equations, each equation an index
/// of `x_dot` that must vanish.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrimLayout {
    /// The unknowns, the propeller first.
    pub unknowns: &'static [TrimUnknown],
    /// The components of `x_dot` that vanish at the trim.
    pub equations: &'static [usize],
}

/// A submerged vehicle: `(n, w, theta, delta_s, v, phi, delta_r)` for
/// `u_dot = w_dot = q_dot = z_dot = v_dot = p_dot = r_dot = 0`.
pub const SUBMERGED_TRIM: TrimLayout = TrimLayout {
    unknowns: &[
        TrimUnknown::Thrust,
        TrimUnknown::State(2),
        TrimUnknown::State(10),
        TrimUnknown::Input(1),
        TrimUnknown::State(1),
        TrimUnknown::State(9),
        TrimUnknown::Input(0),
    ],
    equations: &[0, 2, 4, 8, 1, 3, 5],
};

/// How a vehicle is actuated: its propeller and plane inputs, how they are set and read,
/// their limits, and what its trim solves for. The runner, the trim and the linearization
/// all go through it.
///
/// A plane input is what a plane's controller drives: a fin deflection (rad) for the
/// AUVs, the differential shaft speed (rad/s) for a vessel steered by its propellers, a
/// wrench component (N, N m) through the allocation for a file vehicle.
pub trait Actuated: Vehicle {
    /// Names of the plane inputs that make the columns of `B`.
    const INPUT_NAMES: &'static [&'static str];
    /// Index (into [`Self::INPUT_NAMES`]) of the steering input (the rudder).
    const RUDDER: usize = 0;
    /// Index of the diving input (the stern plane); none for a surface vessel.
    const DIVING: Option<usize> = Some(1);
    /// What the trim solves for.
    const TRIM: TrimLayout = SUBMERGED_TRIM;

    /// The input index that drives `plane`, if the vehicle has one.
    fn input_of(plane: Plane) -> Option<usize> {
        match plane {
            Plane::Steering => Some(Self::RUDDER),
            Plane::Diving => Self::DIVING,
        }
    }

    /// The command channel that input `i` sets outright (a fin's own command), or
    /// none when the input is a combination of channels (a differential shaft speed), so a
    /// schedule of those channels sets the rest of the combination.
    fn input_channel(i: usize) -> Option<usize> {
        Some(i)
    }

    /// The unit of the plane inputs: `rad` for fins (scenes may give their limits in
    /// degrees), otherwise the SI unit (`rad/s` for a differential shaft speed).
    const INPUT_UNIT: &'static str = "rad";

    /// The limit of input `i` a plane controller defaults to, where the vehicle's own
    /// range is the natural one (a shaft speed); none for fins (scenes default to the seed
    /// paper's 0.5 rad).
    fn input_limit(&self, i: usize) -> Option<f64> {
        let _ = i;
        None
    }

    /// The unit of the thrust channel, what drives the vehicle ahead and what its trim
    /// solves for: `rpm` for a propeller (or the common speed of two shafts), `N` for a
    /// vehicle that commands its surge force through a thrust allocation.
    const THRUST_UNIT: &'static str = "rpm";

    /// The thrust channel's largest value ([`Self::THRUST_UNIT`]).
    fn thrust_max(&self) -> f64;
    /// Straight-ahead state at surge speed `u0` (m/s) and depth (m), level, plane inputs
    /// at zero, thrust at `thrust` ([`Self::THRUST_UNIT`]), with commands that hold it
    /// there.
    fn operating_point(&self, u0: f64, depth: f64, thrust: f64) -> (Self::State, Self::Command);
    /// Set the thrust channel ([`Self::THRUST_UNIT`]) in state and command alike.
    fn set_thrust(&self, x: &mut Self::State, u: &mut Self::Command, thrust: f64);
    /// Set plane input `i` to `value` in state and command alike, so actuators are at
    /// rest.
    fn set_input(&self, x: &mut Self::State, u: &mut Self::Command, i: usize, value: f64);
    /// Command plane input `i` to `value`, leaving the actuator state to follow and the
    /// other inputs as they are.
    fn set_input_command(&self, u: &mut Self::Command, i: usize, value: f64) {
        u.as_mut_slice()[i] = value;
    }
    /// Plane input `i` as it acts on the vehicle (rad for a fin).
    fn input(&self, x: &Self::State, u: &Self::Command, i: usize) -> f64;
    /// The thrust channel as it acts ([`Self::THRUST_UNIT`]).
    fn thrust(&self, x: &Self::State, u: &Self::Command) -> f64;
}
