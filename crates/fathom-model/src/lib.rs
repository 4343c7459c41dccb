//! Nonlinear 6-DOF models of underwater vehicles in Fossen's matrix-vector form.
//!
//! The crate is math and physics only: kinematics (`eta_dot = J(eta) nu`), the Fossen
//! building blocks (rigid-body and added mass, Coriolis, damping, cross-flow drag,
//! restoring forces), the vehicles behind one [`Vehicle`] trait, and the integrators that
//! step them. It does no I/O and never prints.
//!
//! Conventions (SNAME 1950, \[Fossen2021\]): NED earth frame, body frame x forward,
//! y starboard, z down; `nu = [u v w p q r]`, `eta = [x y z phi theta psi]`; SI units and
//! radians everywhere. Propeller speeds carry their unit in the name (`n_rpm`).
//!
//! References used throughout the docs:
//! - `[Fossen2021]`: T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
//!   Control*, 2nd ed., Wiley, 2021.
//! - `[HealeyLienard1993]`: A. J. Healey and D. Lienard, "Multivariable sliding mode control
//!   for autonomous diving and steering of unmanned underwater vehicles", IEEE J. Oceanic
//!   Eng. 18(3):327-339, 1993.
//! - `MSS`: Fossen's Marine Systems Simulator (MIT licence), the reference implementation;
//!   file names such as `npsauv.m` refer to it. Where a formula follows MSS the doc says so.
//!
//! ```
//! use fathom_model::{Current, NpsAuv2, Vehicle};
//! let auv = NpsAuv2::default();
//! let x = auv.state_at_speed(1.5, 10.0);
//! let xdot = auv.xdot(&x, &NpsAuv2::command_hold(&x), &Current::NONE)?;
//! // Surge speed 1.5 m/s, straight and level: the vehicle moves north at 1.5 m/s.
//! assert!((xdot[6] - 1.5).abs() < 1e-12);
//! # Ok::<(), fathom_model::ModelError>(())
//! ```

pub mod actuated;
pub mod actuator;
pub mod added_mass;
pub mod allocation;
pub mod angle;
pub mod coriolis;
pub mod crossflow;
pub mod current;
pub mod damping;
mod error;
pub mod exact;
pub mod fidelity;
pub mod hull;
pub mod integrators;
pub mod kinematics;
pub mod lift_drag;
pub mod linearize;
pub mod plane;
pub mod restoring;
pub mod rigid_body;
pub mod state;
pub mod vehicle;
pub mod vehicles;
pub mod waves;

pub use actuated::Actuated;
pub use current::{Current, GaussMarkov};
pub use error::ModelError;
pub use integrators::{Dopri5, Integrator, Rk4, StepStats};
pub use plane::{PerPlane, Plane};
pub use state::{Eta, Nu, StateVector};
pub use vehicle::Vehicle;
pub use vehicles::nps_auv2::{NpsAuv2, NpsAuv2Corrections, NpsAuv2Params};
pub use vehicles::otter::{Otter, OtterCorrections, OtterParams};
pub use vehicles::remus100::{Remus100, Remus100Corrections, Remus100Params};
pub use vehicles::{
    AnyVehicle, BuiltIn, IntoSlot, MassProperties, Parameters, Physics, Slot, VehicleKind,
};
