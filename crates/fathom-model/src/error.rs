use thiserror::Error;

/// Everything that can go wrong when a model is evaluated or integrated.
///
/// A model never returns NaN silently: an input outside the model's validity, a
/// kinematic singularity or a non-finite result is one of these variants.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The Euler-angle kinematics `T(phi, theta)` is singular at `theta = +-90 deg`.
    #[error(
        "Euler-angle kinematics is singular: theta = {theta_deg:.6} deg (|cos theta| = {cos_theta:.3e} < {limit:.1e}); use the quaternion form for such attitudes"
    )]
    EulerSingularity {
        /// The pitch angle in degrees (for the message only).
        theta_deg: f64,
        /// `|cos(theta)|` at the call.
        cos_theta: f64,
        /// The threshold below which the form is refused.
        limit: f64,
    },
    /// The state is outside the range where the model is valid.
    #[error("{vehicle}: {quantity} = {value} is outside the model's validity ({valid})")]
    OutsideValidity {
        /// Vehicle name.
        vehicle: &'static str,
        /// Which quantity (for example `u`).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The valid range, in words.
        valid: &'static str,
    },
    /// A state derivative came out NaN or infinite.
    #[error("{vehicle}: xdot[{index}] ({name}) is not finite ({value})")]
    NonFinite {
        /// Vehicle name.
        vehicle: &'static str,
        /// Index in the state vector.
        index: usize,
        /// Name of that state.
        name: &'static str,
        /// The value (NaN or +-inf).
        value: f64,
    },
    /// The mass matrix could not be factored.
    #[error("{vehicle}: the mass matrix M = M_RB + M_A is singular")]
    SingularMassMatrix {
        /// Vehicle name.
        vehicle: &'static str,
    },
    /// A correction name the vehicle does not have.
    #[error("{vehicle} has no correction `{name}` (it has: {known})")]
    UnknownCorrection {
        /// Vehicle name.
        vehicle: &'static str,
        /// The name asked for.
        name: String,
        /// The vehicle's correction names.
        known: String,
    },
    /// A parameter has a value the model cannot use.
    #[error("{vehicle}: parameter {name} = {value} is invalid: {expected}")]
    InvalidParameter {
        /// Vehicle name.
        vehicle: &'static str,
        /// Parameter name as in the parameter struct (and scene files).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// A vehicle file has a value the model cannot use.
    #[error("vehicle file `{key}`: {message}")]
    InvalidFile {
        /// The key, dotted (`rigid_body.mass`, `thruster[2].direction`).
        key: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The vehicle has no input for a plane (a surface vessel does not dive).
    #[error("{vehicle} has no {plane} input (it cannot be driven in that plane)")]
    NoPlaneInput {
        /// Vehicle name.
        vehicle: &'static str,
        /// The plane.
        plane: &'static str,
    },
    /// An adaptive integrator needed a step smaller than it allows.
    #[error("integrator step size underflow at t = {t_secs} s (h = {h_secs:.3e} s)")]
    StepSizeUnderflow {
        /// Time at which it happened.
        t_secs: f64,
        /// The step size the controller asked for.
        h_secs: f64,
    },
    /// An integrator setting is unusable.
    #[error("invalid integrator setting {name} = {value}: {expected}")]
    InvalidIntegrator {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}
