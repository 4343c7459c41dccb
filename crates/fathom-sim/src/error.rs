use fathom_control::ControlError;
use fathom_model::ModelError;

use crate::recorder::RecordError;

/// Why a scenario could not be built or a run stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scene value the simulator cannot use; `key` is the dotted path in the scene file.
    #[error("{key}: {message}")]
    Scene {
        /// Dotted key path (`plant.speed`).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The simulation diverged: time and state where it blew up.
    #[error("the run `{run}` diverged at t = {t_secs:.3} s: {reason}; state: {state}")]
    Diverged {
        /// The controller set.
        run: String,
        /// Time (s).
        t_secs: f64,
        /// What went out of bounds.
        reason: String,
        /// The state, as `name = value` pairs.
        state: String,
    },
    /// The model failed during the run.
    #[error("the run `{run}` failed at t = {t_secs:.3} s")]
    Model {
        /// The controller set.
        run: String,
        /// Time (s).
        t_secs: f64,
        /// The model's error.
        #[source]
        source: ModelError,
    },
    /// A controller could not be designed (the cause follows as the error's source).
    #[error("the controller at `{key}` cannot be designed")]
    Control {
        /// Dotted key path of the controller.
        key: String,
        /// The design error.
        #[source]
        source: ControlError,
    },
    /// The vehicle hit something and the scene says a collision ends the run.
    #[error(
        "the run `{run}` collided with `{object}` at t = {t_secs:.3} s (contact at N {:.2}, E {:.2}, D {:.2} m, penetration {penetration:.3} m)",
        point[0], point[1], point[2]
    )]
    Collision {
        /// The controller set.
        run: String,
        /// Time (s).
        t_secs: f64,
        /// What it hit.
        object: String,
        /// Contact point, NED (m).
        point: [f64; 3],
        /// Penetration (m).
        penetration: f64,
    },
    /// A recorder failed.
    #[error("recording failed")]
    Record(#[from] RecordError),
    /// A command for a channel the run does not have (an override from outside).
    #[error("no channel `{name}` to drive; this run has: {available}")]
    NoChannel {
        /// The channel asked for.
        name: String,
        /// The channels the run has, comma-separated.
        available: String,
    },
    /// A run of a controller set the plan does not have.
    #[error("no controller set {set}: the plan has {sets}")]
    NoSet {
        /// The index asked for.
        set: usize,
        /// How many sets the plan has.
        sets: usize,
    },
    /// The run was interrupted (Ctrl-C) at this time.
    #[error("interrupted at t = {t_secs:.3} s")]
    Interrupted {
        /// Time (s).
        t_secs: f64,
    },
}

impl SimError {
    /// An error about a scene key as the scene file's error (file, line, key), for every
    /// caller alike (the CLI's commands, the Python package); any other error back as it is.
    pub fn locate_in(
        self,
        source: &fathom_scene::SceneSource,
    ) -> Result<fathom_scene::SceneError, Self> {
        match self {
            SimError::Scene { key, message } => Ok(source.error_at(&key, message)),
            SimError::Control { key, source: err } => Ok(source.error_at(&key, err.to_string())),
            other => Err(other),
        }
    }
}
