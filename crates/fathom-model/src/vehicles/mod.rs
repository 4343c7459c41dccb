//! The vehicle models and their registry.
//!
//! Adding a vehicle is a file in this folder implementing [`Vehicle`](crate::Vehicle),
//! [`Actuated`](crate::Actuated) and [`BuiltIn`], and one line in the
//! `registry!` call below. Every other layer (scene names and their suggestions, the
//! `--vehicle` values of every command, `eval` column layouts, `check-vehicle`, the hull,
//! the perturbation, trim and linearization) learns the vehicle from those traits.

pub mod file;
pub mod nps_auv2;
pub mod nps_auv2_analytic;
pub mod otter;
mod params;
mod registry;
pub mod remus100;

pub use params::{IntoSlot, Parameters, Slot};
pub use registry::{
    BuiltIn, KindVisitor, MAX_ACTUATORS, MassProperties, PaperModels, Physics, VehicleVisitor,
};

registry::registry! {
    NpsAuv2 => nps_auv2::NpsAuv2,
    Remus100 => remus100::Remus100,
    Otter => otter::Otter,
    File => file::FileVehicle,
}

/// MATLAB's `sign`: -1, 0 or +1 (Rust's `f64::signum` returns +1 for +0).
#[inline]
pub(crate) fn matlab_sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
