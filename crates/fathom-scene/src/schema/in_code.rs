//! Scenes built in code: constructors that take what a table requires and give every other
//! key the default a scene file gets (the same `default_*` functions), and
//! [`Scene::check`], which a built scene passes before it is used, as a parsed one does.
//!
//! ```
//! use fathom_scene::*;
//! let scene = Scene::new(
//!     "dive",
//!     VehicleSpec::new(VehicleKind::NpsAuv2),
//!     PlantSpec::linear(Plane::Diving, 1.2),
//!     SimulationSpec::new(60.0),
//! )
//! .with_reference(Plane::Diving, Reference::steps(vec![0.0], vec![10.0]))
//! .with_set(ControllerSet::new("pid").with(Plane::Diving, ControllerSpec::pid(-0.2, 0.0, -1.7)));
//! scene.check().expect("a valid scene");
//! ```

use super::*;

/// A key of a scene built in code that is out of range or inconsistent.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct InvalidKey {
    /// The key's dotted path, as a scene file would spell it.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl Scene {
    /// A scene of one vehicle, plant and clock, with no reference, no controller set yet
    /// (add them: [`Scene::with_reference`], [`Scene::with_set`]), a calm sea and no files.
    pub fn new(
        name: impl Into<String>,
        vehicle: VehicleSpec,
        plant: PlantSpec,
        simulation: SimulationSpec,
    ) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            vehicle,
            plant,
            simulation,
            reference: ReferenceSpec::default(),
            environment: EnvironmentSpec::default(),
            controllers: Vec::new(),
            output: OutputSpec::default(),
            world: None,
        }
    }

    /// `self` with the reference of `plane`.
    pub fn with_reference(mut self, plane: Plane, reference: Reference) -> Self {
        match plane {
            Plane::Steering => self.reference.steering = Some(reference),
            Plane::Diving => self.reference.diving = Some(reference),
        }
        self
    }

    /// `self` with one more controller set.
    pub fn with_set(mut self, set: ControllerSet) -> Self {
        self.controllers.push(set);
        self
    }

    /// Every key in range and the tables consistent, as parsing checks a scene file.
    pub fn check(&self) -> Result<(), InvalidKey> {
        self.check_keys()
            .map_err(|(key, message)| InvalidKey { key, message })
    }
}

impl VehicleSpec {
    /// A built-in vehicle with its default parameters and physics, starting at the trim.
    /// A file vehicle needs its definition ([`VehicleSpec::definition`]).
    pub fn new(model: VehicleKind) -> Self {
        Self {
            model,
            physics: Physics::default(),
            params: BTreeMap::new(),
            initial: InitialState::default(),
            file: None,
            definition: None,
        }
    }
}

impl PlantSpec {
    /// The nonlinear vehicle, trimmed at `speed` (m/s).
    pub fn nonlinear(speed: f64) -> Self {
        Self {
            kind: PlantKind::Nonlinear,
            model: None,
            speed: Some(speed),
            propeller_rpm: None,
        }
    }

    /// The linear model of `plane` at `speed` (m/s).
    pub fn linear(plane: Plane, speed: f64) -> Self {
        Self {
            kind: PlantKind::Linear(plane),
            ..Self::nonlinear(speed)
        }
    }
}

impl SimulationSpec {
    /// `duration` seconds with the default step, integrator and control period.
    pub fn new(duration: f64) -> Self {
        Self {
            duration,
            step: default_step(),
            integrator: IntegratorKind::default(),
            control_period: None,
            rtol: default_rtol(),
            atol: default_atol(),
        }
    }
}

impl Reference {
    /// `kind = "steps"`: `values[i]` (m or rad) from `times[i]` on.
    pub fn steps(times: Vec<f64>, values: Vec<f64>) -> Self {
        Reference::Steps(TableReference {
            times,
            values: Given::Si(values),
            prefilter_omega: None,
            ref_model: None,
        })
    }
}

impl ControllerSet {
    /// A set with no controller yet.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            steering: None,
            diving: None,
            schedule: BTreeMap::new(),
            station: None,
            guidance: None,
        }
    }

    /// `self` with the controller of `plane`.
    pub fn with(mut self, plane: Plane, spec: ControllerSpec) -> Self {
        match plane {
            Plane::Steering => self.steering = Some(spec),
            Plane::Diving => self.diving = Some(spec),
        }
        self
    }
}

impl ControllerSpec {
    /// UDE-SMC on the surface `s` with the default K, tau and limits.
    pub fn ude_smc(s: [f64; 3]) -> Self {
        ControllerSpec::UdeSmc(UdeSmcSpec {
            surface: SurfaceSpec::Given(s),
            k: default_k(),
            tau: default_tau(),
            paper_form: false,
            limits: InputLimits::default(),
        })
    }

    /// PID with the given gains and the default derivative filter and limits.
    pub fn pid(kp: f64, ki: f64, kd: f64) -> Self {
        ControllerSpec::Pid(PidSpec {
            gains: PidGainsSpec::Given { kp, ki, kd },
            derivative_filter: default_derivative_filter(),
            limits: InputLimits::default(),
        })
    }

    /// PID with gains designed by loop shaping at `crossover` (rad/s), with the default
    /// phase margin and integral ratio.
    pub fn pid_tuned(crossover: f64) -> Self {
        ControllerSpec::Pid(PidSpec {
            gains: PidGainsSpec::Tuned(PidTune::at(crossover)),
            derivative_filter: default_derivative_filter(),
            limits: InputLimits::default(),
        })
    }

    /// The input held at `value` (in the input's unit) from t = 0.
    pub fn hold(value: Given<f64>) -> Self {
        let values = match value {
            Given::Si(v) => Given::Si(vec![v]),
            Given::Deg(v) => Given::Deg(vec![v]),
        };
        ControllerSpec::OpenLoop(OpenLoopSpec {
            times: vec![0.0],
            values,
            limits: InputLimits::default(),
        })
    }

    /// `self` with the input limit `max` (in the input's unit).
    pub fn with_input_max(mut self, max: f64) -> Self {
        let limits = match &mut self {
            ControllerSpec::UdeSmc(c) => &mut c.limits,
            ControllerSpec::Smc(c) => &mut c.limits,
            ControllerSpec::Pid(c) => &mut c.limits,
            ControllerSpec::OpenLoop(c) => &mut c.limits,
        };
        limits.max = Some(Given::Si(max));
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SceneSource;

    /// A scene built in code equals the scene file that says the same.
    #[test]
    fn a_scene_built_in_code_equals_the_file_that_says_the_same() {
        let text = r#"
name = "dive"
[vehicle]
model = "nps-auv2"
[plant]
kind = "linear"
plane = "diving"
speed = 1.2
[simulation]
duration = 60.0
[reference.diving]
kind = "steps"
times = [0.0]
values = [10.0]
[[controller]]
name = "pid"
diving = { kind = "pid", kp = -0.2, ki = 0.0, kd = -1.7, input_max = 0.3 }
"#;
        let parsed = SceneSource::new("dive.toml", text).parse().expect("scene");
        let built = Scene::new(
            "dive",
            VehicleSpec::new(VehicleKind::NpsAuv2),
            PlantSpec::linear(Plane::Diving, 1.2),
            SimulationSpec::new(60.0),
        )
        .with_reference(Plane::Diving, Reference::steps(vec![0.0], vec![10.0]))
        .with_set(ControllerSet::new("pid").with(
            Plane::Diving,
            ControllerSpec::pid(-0.2, 0.0, -1.7).with_input_max(0.3),
        ));
        assert_eq!(built, parsed);
        assert_eq!(built.check(), Ok(()));
    }

    #[test]
    fn a_scene_built_in_code_is_checked_as_a_file_is() {
        let mut scene = Scene::new(
            "bad",
            VehicleSpec::new(VehicleKind::Remus100),
            PlantSpec::nonlinear(1.5),
            SimulationSpec::new(-1.0),
        )
        .with_set(ControllerSet::new("a"));
        let err = scene.check().expect_err("a negative duration");
        assert_eq!(err.key, "simulation.duration");
        scene.simulation.duration = 10.0;
        assert_eq!(scene.check(), Ok(()));
    }
}
