use fathom_control::ControlError;
use fathom_model::ModelError;
use fathom_model::linearize::TrimError;

use crate::recorder::RecordError;

/// Why a scenario could not be built or a run stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scene value the simulator cannot use (beyond what the integrator, the contact law
    /// or the hull can take, or missing where something needs it); `key` is the dotted path
    /// in the scene file.
    #[error("{key}: {message}")]
    Scene {
        /// Dotted key path (`plant.speed`).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The scene asks the vehicle for what it does not have: a plane input, a command
    /// channel, a thrust allocation, a parameter, a model.
    #[error("{key}: {message}")]
    Unsupported {
        /// Dotted key path of what asks.
        key: String,
        /// What the vehicle lacks, and what it has.
        message: String,
    },
    /// The vehicle's parameters do not make a vehicle (the model's own checks).
    #[error("{key}: {source}")]
    Parameters {
        /// Dotted key path (`vehicle.params`, `environment.uncertainty`).
        key: String,
        /// The model's error.
        #[source]
        source: ModelError,
    },
    /// No trim at the scene's speed.
    #[error("{key}: {source}")]
    Trim {
        /// Dotted key path (`plant.speed`).
        key: String,
        /// Why not.
        #[source]
        source: TrimError,
    },
    /// The linearization at the trim failed.
    #[error("{key}: the linearization at the trim failed: {source}")]
    Linearize {
        /// Dotted key path (`plant.speed`).
        key: String,
        /// The model's error.
        #[source]
        source: ModelError,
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
    /// A controller set by a name the scene does not have (a sweep's `--controllers`).
    #[error("no controller set named `{name}`; the scene has {sets}")]
    NoSetNamed {
        /// The name asked for.
        name: String,
        /// The scene's set names, quoted and comma-separated.
        sets: String,
    },
    /// The worker threads of a sweep could not be started.
    #[error("cannot start the sweep's threads")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// A caller's sink could not write what a run produced (a sweep's results file).
    #[error("cannot write {path}: {message}")]
    Output {
        /// The file.
        path: std::path::PathBuf,
        /// Why not.
        message: String,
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
        match self.key() {
            Some(key) => Ok(source.error_at(key, self.what())),
            None => Err(self),
        }
    }

    /// The scene key the error is about, if it is about one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SimError::Scene { key, .. }
            | SimError::Unsupported { key, .. }
            | SimError::Parameters { key, .. }
            | SimError::Trim { key, .. }
            | SimError::Linearize { key, .. }
            | SimError::Control { key, .. } => Some(key),
            _ => None,
        }
    }

    /// What is wrong, without the key: the message, or the cause's.
    pub fn what(&self) -> String {
        match self {
            SimError::Scene { message, .. } | SimError::Unsupported { message, .. } => {
                message.clone()
            }
            SimError::Parameters { source, .. } => source.to_string(),
            SimError::Trim { source, .. } => source.to_string(),
            SimError::Linearize { source, .. } => {
                format!("the linearization at the trim failed: {source}")
            }
            SimError::Control { source, .. } => source.to_string(),
            other => other.to_string(),
        }
    }
}
