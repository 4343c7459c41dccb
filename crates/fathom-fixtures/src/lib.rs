//! The scenes fathom's tests and benches share, built in code with `fathom_scene`'s
//! constructors (so their defaults are a scene file's), each checked as a parsed scene is.
//! A test states what it varies (a stern angle, a current, a world) and takes the rest
//! from here; a world under test is given as the `[world]` keys a scene file writes, since
//! those keys are what such a test is about.

use std::path::{Path, PathBuf};

use fathom_scene::{
    ControllerSet, ControllerSpec, CurrentSpec, CurrentVariation, EnvironmentSpec, Given, Plane,
    PlantSpec, Reference, Scene, SceneSource, SimulationSpec, TableReference, VehicleKind,
    VehicleSpec, WorldSpec,
};

/// The repository's root.
pub fn repo() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// `scene`, checked: a fixture that is not a valid scene is a bug in the fixture.
pub fn checked(scene: Scene) -> Scene {
    if let Err(e) = scene.check() {
        panic!("fixture `{}`: {e}", scene.name);
    }
    scene
}

/// A shipped scene (`scenes/...`, relative to the repository), with the files it names.
pub fn shipped(rel: &str) -> Scene {
    let path = repo().join(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
    SceneSource::new(&path, text)
        .parse_with_files(|p| std::fs::read_to_string(p))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The shipped BlueROV2 Heavy (`vehicles/bluerov2_heavy.toml`) as a scene's vehicle.
pub fn bluerov2() -> VehicleSpec {
    let path = repo().join("vehicles/bluerov2_heavy.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
    let definition = SceneSource::new(&path, text)
        .vehicle_file()
        .unwrap_or_else(|e| panic!("{e}"));
    VehicleSpec {
        file: Some(path),
        definition: Some(definition),
        ..VehicleSpec::new(VehicleKind::File)
    }
}

/// The table `[name]` from the keys a scene file writes in it.
fn table<T: serde::de::DeserializeOwned>(name: &str, keys: &str) -> T {
    let text = format!("[{name}]\n{keys}");
    let mut doc: toml::Table =
        toml::from_str(&text).unwrap_or_else(|e| panic!("[{name}] fixture: {e}"));
    let value = doc.remove(name).unwrap_or_else(|| panic!("[{name}]"));
    value
        .try_into()
        .unwrap_or_else(|e| panic!("[{name}] fixture: {e}"))
}

/// A world from the `[world]` keys of a scene file (`seabed = { depth = 30.0 }`, its
/// `[[world.obstacle]]` and `[[world.sensor]]` tables); it is checked with the scene it
/// goes into (`Plan::resolve` checks every scene).
pub fn world(keys: &str) -> WorldSpec {
    table("world", keys)
}

/// An environment from the `[environment]` keys of a scene file.
pub fn environment(keys: &str) -> EnvironmentSpec {
    table("environment", keys)
}

/// A constant current of `speed` (m/s) towards `direction_deg` (from north).
pub fn current(speed: f64, direction_deg: f64) -> CurrentSpec {
    CurrentSpec {
        speed,
        direction_deg,
        vertical: 0.0,
        variation: CurrentVariation::Constant {},
    }
}

/// The NPS AUV II, nonlinear, from 20 m at its 1.2 m/s trim (the Jacobian model), rudder
/// at 0 and stern plane held at `stern_deg`, for `duration` s logged at `log_rate` Hz.
pub fn nps_fixed_fins(stern_deg: f64, duration: f64, log_rate: f64) -> Scene {
    let mut vehicle = VehicleSpec::new(VehicleKind::NpsAuv2);
    vehicle.initial.z = Some(20.0);
    let mut plant = PlantSpec::nonlinear(1.2);
    plant.model = Some(fathom_scene::LinearModelKind::Jacobian);
    let mut scene = Scene::new("fixed-fins", vehicle, plant, SimulationSpec::new(duration))
        .with_set(
            ControllerSet::new("fixed")
                .with(Plane::Steering, ControllerSpec::hold(Given::Si(0.0)))
                .with(Plane::Diving, ControllerSpec::hold(Given::Deg(stern_deg))),
        );
    scene.output.log_rate = log_rate;
    checked(scene)
}

/// The NPS AUV II's linear diving model at 1.2 m/s stepping to `depth` (m) at t = 0 under
/// `controller`, for `duration` s.
pub fn nps_diving(controller: ControllerSpec, depth: f64, duration: f64) -> Scene {
    checked(
        Scene::new(
            "diving",
            VehicleSpec::new(VehicleKind::NpsAuv2),
            PlantSpec::linear(Plane::Diving, 1.2),
            SimulationSpec::new(duration),
        )
        .with_reference(Plane::Diving, Reference::steps(vec![0.0], vec![depth]))
        .with_set(ControllerSet::new(controller.kind_name()).with(Plane::Diving, controller)),
    )
}

/// The BlueROV2 with no thrust (propeller and plane inputs at zero) in water of density
/// `rho` (below its own 1000 kg/m^3 it sinks), from depth `z0` at surge `u0`, for
/// `duration` s at step `h`, in `world`.
pub fn rov_free(rho: f64, z0: f64, u0: f64, duration: f64, h: f64, world: WorldSpec) -> Scene {
    let mut vehicle = bluerov2();
    vehicle.params.insert("rho".into(), rho);
    vehicle.initial.z = Some(z0);
    vehicle.initial.u = Some(u0);
    let mut plant = PlantSpec::nonlinear(0.05);
    plant.model = Some(fathom_scene::LinearModelKind::Jacobian);
    plant.propeller_rpm = Some(0.0);
    let mut sim = SimulationSpec::new(duration);
    sim.step = h;
    let mut scene = Scene::new("rov", vehicle, plant, sim).with_set(
        ControllerSet::new("free").with(Plane::Steering, ControllerSpec::hold(Given::Si(0.0))),
    );
    scene.world = Some(world);
    checked(scene)
}

/// The NPS AUV II, nonlinear at 1.2 m/s from 10 m, turning to 10 deg and diving to 12 m
/// under two controller sets (`ude-smc` with the paper's surfaces, `pid` with its gains),
/// both limited to 20 deg, for `duration` s logged at 10 Hz.
pub fn nps_two_sets(duration: f64) -> Scene {
    let mut vehicle = VehicleSpec::new(VehicleKind::NpsAuv2);
    vehicle.initial.z = Some(10.0);
    let mut plant = PlantSpec::nonlinear(1.2);
    plant.model = Some(fathom_scene::LinearModelKind::Jacobian);
    let limit = 20f64.to_radians();
    let heading = Reference::Steps(TableReference {
        times: vec![0.0],
        values: Given::Deg(vec![10.0]),
        prefilter_omega: None,
        ref_model: None,
    });
    let mut scene = Scene::new("two-sets", vehicle, plant, SimulationSpec::new(duration))
        .with_reference(Plane::Steering, heading)
        .with_reference(Plane::Diving, Reference::steps(vec![0.0], vec![12.0]))
        .with_set(
            ControllerSet::new("ude-smc")
                .with(
                    Plane::Steering,
                    ControllerSpec::ude_smc([0.01, 0.08, 0.05]).with_input_max(limit),
                )
                .with(
                    Plane::Diving,
                    ControllerSpec::ude_smc([10.33, 30.16, -2.19]).with_input_max(limit),
                ),
        )
        .with_set(
            ControllerSet::new("pid")
                .with(
                    Plane::Steering,
                    ControllerSpec::pid(3.8389, 0.12088, 4.9543).with_input_max(limit),
                )
                .with(
                    Plane::Diving,
                    ControllerSpec::pid(-0.2149, -0.006446, -1.7727).with_input_max(limit),
                ),
        );
    scene.output.log_rate = 10.0;
    checked(scene)
}

/// One file of the bad-scene corpus (`tests/scenes/bad/expected.txt`): what its error
/// must say.
#[derive(Debug, Clone)]
pub struct BadScene {
    /// The file's path.
    pub path: PathBuf,
    /// Its name in the corpus.
    pub file: String,
    /// The 1-based line the error must point at.
    pub line: usize,
    /// Words the error must contain.
    pub words: Vec<String>,
}

/// The bad-scene corpus, as `expected.txt` lists it (`file | line | words; ...`).
pub fn bad_scenes() -> Vec<BadScene> {
    let dir = repo().join("tests/scenes/bad");
    let expected = std::fs::read_to_string(dir.join("expected.txt")).expect("expected.txt");
    expected
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let parts: Vec<&str> = l.split(" | ").collect();
            let [file, line, words] = parts[..] else {
                panic!("expected.txt: `{l}` is not `file | line | words`");
            };
            BadScene {
                path: dir.join(file),
                file: file.to_owned(),
                line: line
                    .parse()
                    .unwrap_or_else(|_| panic!("expected.txt: line of `{l}`")),
                words: words.split("; ").map(str::to_owned).collect(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each fixture is a valid scene (they check themselves on the way out) and the world
    /// fixture reads a scene file's keys.
    #[test]
    fn the_fixtures_are_valid_scenes() {
        nps_fixed_fins(10.0, 5.0, 10.0);
        nps_diving(ControllerSpec::pid(-0.2, 0.0, -1.7), 10.0, 10.0);
        rov_free(
            900.0,
            3.0,
            0.0,
            1.0,
            0.01,
            world("seabed = { depth = 5.0 }"),
        );
        nps_two_sets(5.0);
        let w = world(
            "seabed = { depth = 30.0 }\n[[world.obstacle]]\nname = \"rock\"\nshape = \"sphere\"\nposition = [1.0, 2.0, 3.0]\nradius = 1.0\n",
        );
        assert_eq!(w.obstacles.len(), 1);
    }
}
