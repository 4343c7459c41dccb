//! fathom: a 6-DOF underwater-vehicle simulator. This facade re-exports the layers.
pub use fathom_model as model;
