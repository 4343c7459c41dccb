//! The whole scene: its tables, and the checks across them.

use super::*;

/// A whole scene: one file, one run (or several compared runs, one per controller set).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name, used in summaries and entity paths.
    pub name: String,
    /// One line on what the scene shows.
    #[serde(default)]
    pub description: String,
    /// The vehicle.
    #[serde(deserialize_with = "crate::table::one")]
    pub vehicle: VehicleSpec,
    /// What is simulated: the nonlinear vehicle or a linear plane model.
    #[serde(deserialize_with = "crate::table::one")]
    pub plant: PlantSpec,
    /// Duration, steps, integrator and control rate.
    #[serde(deserialize_with = "crate::table::one")]
    pub simulation: SimulationSpec,
    /// Reference trajectories per plane.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub reference: ReferenceSpec,
    /// Disturbances, parametric uncertainty and currents.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub environment: EnvironmentSpec,
    /// Controller sets; each is simulated on its own and recorded under its name.
    #[serde(rename = "controller", deserialize_with = "crate::table::many")]
    pub controllers: Vec<ControllerSet>,
    /// Output files and rates.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub output: OutputSpec,
    /// Seabed, obstacles and range sensors (nonlinear plant).
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub world: Option<WorldSpec>,
}

impl Scene {
    /// Simulate `secs` instead of the scene's duration (a command line's `--duration`, the
    /// Python package's `duration=`); refused when not a number of seconds > 0, or shorter
    /// than one step (the run would take none).
    pub fn set_duration(&mut self, secs: f64) -> Result<(), String> {
        if !(secs.is_finite() && secs > 0.0) {
            return Err(format!(
                "the duration must be a number of seconds > 0, got {secs}"
            ));
        }
        if secs < self.simulation.step {
            return Err(format!(
                "the duration {secs} s is shorter than the scene's step ({} s): the run would take no step",
                self.simulation.step
            ));
        }
        self.simulation.duration = secs;
        Ok(())
    }

    /// Give the scene's random draws this seed: the parametric uncertainty's (when the scene
    /// has one), a Gauss-Markov current's and the sea's. A scene without any is unchanged,
    /// and `false` says so.
    pub fn reseed(&mut self, seed: u64) -> bool {
        let mut drawn = false;
        if let Some(u) = self.environment.uncertainty.as_mut() {
            u.seed = seed;
            drawn = true;
        }
        if let Some(CurrentVariation::GaussMarkov { seed: s, .. }) =
            self.environment.current.as_mut().map(|c| &mut c.variation)
        {
            *s = seed;
            drawn = true;
        }
        if let Some(w) = self.environment.waves.as_mut() {
            w.seed = seed;
            drawn = true;
        }
        drawn
    }
}

impl Scene {
    /// Every key in range, and the tables consistent with each other; a failure names the
    /// key path.
    pub(crate) fn check_keys(&self) -> Check {
        let s = self;
        s.simulation.check()?;
        s.plant.check()?;
        controller_sets(s)?;
        references(s)?;
        s.environment.check()?;
        if let Some(w) = &s.world {
            if s.plant.kind.is_linear() {
                return Err((
                    "world".into(),
                    "a world needs the nonlinear plant (a linear plane model has no pose)".into(),
                ));
            }
            w.check()?;
        }
        s.output.check()
    }
}
