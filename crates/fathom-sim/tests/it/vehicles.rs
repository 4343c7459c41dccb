//! Vehicles beyond the paper's in scenes. The Otter USV: its open-loop run is the model's RK4
//! trajectory, its heading autopilots on differential thrust track the reference, and what
//! it cannot do (dive, take a fin limit in degrees) is refused at the scene key. The file
//! vehicle (BlueROV2 Heavy): depth and heading hold through its allocation, and errors in its
//! file named at that file's line.

use fathom_model::integrators::rk4_step;
use fathom_model::vehicles::otter::{OtterCommand, OtterState};
use fathom_model::{BuiltIn, Current, ModelError, Otter, OtterParams, Physics, Plane, Vehicle};
use fathom_sim::{Plan, SimError};

use fathom_scene::{
    ControllerSet, PlantSpec, Scene, Schedule, SimulationSpec, VehicleKind, VehicleSpec,
};

use crate::{run, scene_file, scene_text};

/// The Otter with a payload on a shaft-speed schedule (rad/s) from 1 m/s, in a current of
/// 0.2 m/s towards north-east, for 20 s at a 0.05 s step, logged at 20 Hz.
fn open_loop() -> Scene {
    let mut vehicle = VehicleSpec::new(VehicleKind::Otter);
    for (k, v) in [("mp", 10.0), ("xp", 0.1), ("yp", 0.05), ("zp", -0.3)] {
        vehicle.params.insert(k.into(), v);
    }
    vehicle.initial.u = Some(1.0);
    let mut plant = PlantSpec::nonlinear(1.5);
    plant.propeller_rpm = Some(700.0);
    let mut sim = SimulationSpec::new(20.0);
    sim.step = 0.05;
    sim.control_period = Some(0.05);
    let mut set = ControllerSet::new("open-loop");
    for (name, values) in [("n1", [80.0, 40.0]), ("n2", [60.0, 110.0])] {
        let times = vec![0.0, 10.0];
        let values = values.to_vec();
        set.schedule.insert(name.into(), Schedule { times, values });
    }
    let mut scene = Scene::new("otter-test", vehicle, plant, sim).with_set(set);
    scene.environment.current = Some(fathom_fixtures::current(0.2, 45.0));
    scene.output.log_rate = 20.0;
    fathom_fixtures::checked(scene)
}

#[test]
fn an_open_loop_otter_scene_is_the_models_rk4_trajectory() {
    let (outcome, mem) = run(&open_loop());
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    // The same motion integrated here, from the floating rest attitude the runner starts
    // the vessel in, moving with the current in sway (the components the scene does not set).
    let params = OtterParams {
        mp: 10.0,
        xp: 0.1,
        yp: 0.05,
        zp: -0.3,
        ..OtterParams::default()
    };
    let vessel = Otter::build(params, &Physics::Mss).expect("builds");
    let current = Current {
        speed: 0.2,
        direction: 45f64.to_radians(),
        vertical: 0.0,
    };
    let first = mem.samples[0].1.vehicle.expect("a vehicle sample");
    let mut x = OtterState::zeros();
    for k in 0..6 {
        x[k] = first.nu[k];
        x[6 + k] = first.eta[k];
    }
    let rest = vessel.rest();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(
        bits(&[x[8], x[9], x[10]]),
        bits(rest.as_slice()),
        "starts at rest attitude"
    );
    assert_eq!(x[0].to_bits(), 1.0f64.to_bits());
    let h = 0.05;
    for (k, (_, s)) in mem.samples.iter().enumerate().skip(1) {
        let n = if k <= 200 {
            OtterCommand::new(80.0, 60.0)
        } else {
            OtterCommand::new(40.0, 110.0)
        };
        let mut f = |_t: f64, x: &OtterState| vessel.xdot(x, &n, &current);
        x = rk4_step::<_, ModelError, _>(&mut f, (k - 1) as f64 * h, &x, h).expect("valid");
        let v = s.vehicle.expect("vehicle");
        for i in 0..6 {
            assert_eq!(v.nu[i].to_bits(), x[i].to_bits(), "step {k}, nu[{i}]");
            assert_eq!(v.eta[i].to_bits(), x[6 + i].to_bits(), "step {k}, eta[{i}]");
        }
        // The shaft speeds as they act: 110 rad/s is beyond n_max and saturates.
        // (A sample shows the command held from its time on.)
        let (_, n_max) = vessel.shaft_limits();
        let held = if k < 200 { 60.0 } else { 110.0_f64 };
        assert_eq!(
            v.actuators[1].to_bits(),
            held.min(n_max).to_bits(),
            "step {k}"
        );
    }
}

#[test]
fn the_otter_heading_autopilots_track_their_turns() {
    let (outcome, mem) = run(&scene_file("scenes/missions/otter_heading.toml"));
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    for m in &outcome.metrics {
        let s = m.plane(Plane::Steering).expect("steering metrics");
        // 45 and 75 deg turns on differential thrust in a current.
        // (the SMC without integral action carries a steady error in the current).
        let bound = if m.controller == "smc" { 10.0 } else { 3.0 };
        let rms_deg = s.rms_error_settled.to_degrees();
        assert!(rms_deg < bound, "{}: RMS {rms_deg} deg", m.controller);
    }
    // The input is the differential shaft speed, within the vessel's own limit.
    let info = mem.info.as_ref().expect("run info");
    assert_eq!(info.inputs.steering, "dn");
    assert_eq!(info.input_unit, "rad/s");
    assert!(
        mem.samples
            .iter()
            .filter_map(|(_, s)| s.steering)
            .all(|p| p.u.abs() <= 30.0)
    );
}

/// An open-loop run needs no trim: the Otter on its shaft schedule, its initial speed and
/// propeller given, runs without `[plant] speed`, sample for sample as with one (the trim
/// only fills what the scene leaves out).
#[test]
fn an_open_loop_scene_needs_no_trim_speed() {
    let mut without = open_loop();
    without.plant.speed = None;
    let plan = Plan::resolve(&without).expect("runs without a speed");
    assert!(!plan.has_nominal, "no trim is made");
    let (outcome, mem) = run(&without);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let (_, with) = run(&open_loop());
    let vehicle = |m: &fathom_sim::MemoryRecorder| -> Vec<_> {
        m.samples.iter().map(|(_, s)| s.vehicle).collect()
    };
    assert_eq!(mem.samples.len(), with.samples.len());
    assert!(
        vehicle(&mem) == vehicle(&with),
        "the same motion with and without a speed"
    );
    // Its propeller from the initial `n_rpm` instead of `propeller_rpm`: the same run.
    let mut n_rpm = without.clone();
    n_rpm.plant.propeller_rpm = None;
    n_rpm.vehicle.initial.n_rpm = Some(700.0);
    let (_, by_state) = run(&n_rpm);
    assert!(
        vehicle(&by_state) == vehicle(&with),
        "n_rpm stands in for propeller_rpm"
    );
}

/// What a trim would fill is asked for at `[plant]`, saying what uses it.
#[test]
fn a_scene_that_uses_a_trim_is_refused_without_a_speed() {
    let mut without = open_loop();
    without.plant.speed = None;
    let mut no_u = without.clone();
    no_u.vehicle.initial.u = None;
    let mut no_propeller = without.clone();
    no_propeller.plant.propeller_rpm = None;
    for (scene, uses) in [
        (no_u, "the initial speed `u`"),
        (no_propeller, "the propeller"),
    ] {
        let (key, message) = refused_scene(&scene);
        assert_eq!(key, "plant.speed");
        assert!(message.contains(uses), "{message}");
    }
    let heading = std::fs::read_to_string(crate::repo().join("scenes/missions/otter_heading.toml"))
        .expect("scene");
    let (key, message) = refused(&heading.replace("speed = 1.5", "propeller_rpm = 800.0"));
    assert_eq!(key, "plant.speed");
    assert!(
        message.contains("steering controller is designed on the linear model at the trim (pid)"),
        "{message}"
    );
}

/// The key and message of a scene file the plan refuses at a key.
fn refused(text: &str) -> (String, String) {
    refused_scene(&scene_text(text))
}

/// The key and message of a scene the plan refuses at a key.
fn refused_scene(scene: &Scene) -> (String, String) {
    match Plan::resolve(scene) {
        Err(e) if e.key().is_some() => (e.key().unwrap_or_default().to_owned(), e.what()),
        other => panic!("expected an error at a scene key, got {other:?}"),
    }
}

#[test]
fn the_otter_cannot_dive_nor_take_degrees_for_its_shaft_speeds() {
    let heading = std::fs::read_to_string(crate::repo().join("scenes/missions/otter_heading.toml"))
        .expect("scene");
    let diving = heading.replace(
        "steering = { kind = \"pid\", tune = { crossover = 0.6 }, input_max = 30.0 }",
        "steering = { kind = \"pid\", tune = { crossover = 0.6 }, input_max = 30.0 }\ndiving = { kind = \"open-loop\", times = [0.0], values = [0.0] }",
    );
    assert!(matches!(
        Plan::resolve(&scene_text(&diving)),
        Err(SimError::Unsupported { .. })
    ));
    let (key, message) = refused(&diving);
    assert_eq!(key, "controller[0].diving");
    assert!(message.contains("no diving input"), "{message}");
    let degrees = heading.replace(
        "input_max = 30.0 }\n\n[[controller]]\nname = \"smc\"",
        "fin_max_deg = 30.0 }\n\n[[controller]]\nname = \"smc\"",
    );
    assert_ne!(degrees, heading);
    let (key, message) = refused(&degrees);
    assert_eq!(key, "controller[0].steering.fin_max_deg");
    assert!(message.contains("rad/s"), "{message}");
}

/// A scene naming a vehicle file whose text is `vehicle`.
fn scene_with_vehicle_file(vehicle: &str) -> Result<fathom_scene::Scene, fathom_scene::SceneError> {
    let scene = r#"
name = "rov"
[vehicle]
model = "file"
file = "rov.toml"
[plant]
kind = "nonlinear"
speed = 0.05
propeller_rpm = 0.0
[simulation]
duration = 1.0
step = 0.01
control_period = 0.01
[[controller]]
name = "drift"
"#;
    let vehicle = vehicle.to_owned();
    fathom_scene::SceneSource::new("scenes/rov_scene.toml", scene).parse_with_files(move |p| {
        assert!(p.ends_with("rov.toml"), "{}", p.display());
        Ok(vehicle.clone())
    })
}

#[test]
fn a_vehicle_file_error_names_the_vehicle_file_its_line_and_key() {
    let good = fathom_model::vehicles::file::BLUEROV2_HEAVY;
    assert!(scene_with_vehicle_file(good).is_ok());
    // A typo in a key, a mass that is not positive, a zero thruster direction.
    for (bad, line_has, key) in [
        (
            good.replace("X_udot = -6.36", "X_udto = -6.36"),
            "X_udto",
            "X_udto",
        ),
        (
            good.replace("mass = 13.5 ", "mass = -13.5 "),
            "mass = -13.5",
            "rigid_body.mass",
        ),
        (
            good.replacen(
                "direction = [0.0, 0.0, -1.0]",
                "direction = [0.0, 0.0, 0.0]",
                1,
            ),
            "direction = [0.0, 0.0, 0.0]",
            "thruster[4].direction",
        ),
    ] {
        let err = scene_with_vehicle_file(&bad).expect_err("a bad vehicle file");
        let text = err.to_string();
        assert!(text.contains("rov.toml"), "names the vehicle file: {text}");
        let loc = err.location.as_ref().expect("a location");
        let line = bad.lines().nth(loc.line - 1).expect("the line");
        assert!(
            line.contains(line_has),
            "line {} is `{line}`: {text}",
            loc.line
        );
        assert!(text.contains(key), "names `{key}`: {text}");
    }
}

#[test]
fn the_bluerov2_heavy_holds_depth_and_heading_through_its_allocation() {
    let (outcome, mem) = run(&scene_file("scenes/missions/bluerov2_depth_heading.toml"));
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let m = &outcome.metrics[0];
    let heading = m
        .plane(Plane::Steering)
        .expect("steering")
        .rms_error_settled
        .to_degrees();
    let depth = m.plane(Plane::Diving).expect("diving").rms_error_settled;
    assert!(
        heading < 2.0 && depth < 0.05,
        "heading {heading} deg, depth {depth} m"
    );
    let info = mem.info.as_ref().expect("info");
    assert_eq!((info.inputs.steering, info.inputs.diving), ("N", "Z"));
    // It stays upright: the allocation's vertical thrusters add no pitch moment.
    let max_pitch = mem
        .samples
        .iter()
        .filter_map(|(_, s)| s.vehicle)
        .map(|v| v.eta[4].abs())
        .fold(0.0, f64::max);
    assert!(max_pitch < 10f64.to_radians(), "{max_pitch}");
}

#[test]
fn the_bluerov2_heavy_keeps_station_in_a_current() {
    let scene = scene_file("scenes/missions/bluerov2_station_keeping.toml");
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let s = outcome.metrics[0].station.expect("station metrics");
    // Back on station within the 20 s settling window, then held against 0.2 m/s.
    assert!(s.rms_horizontal < 0.1 && s.max_horizontal < 0.2, "{s:?}");
    assert!(s.rms_depth < 0.02 && s.rms_heading_deg < 1.0, "{s:?}");
    // Its thrusters give every wrench the loop asks: nothing unmet.
    assert!(s.unmet_force_max < 1e-9 && s.unmet_secs == 0.0, "{s:?}");
    // It started 1.4 m off station and 1 m high: it had to move.
    let first = mem.samples[0].1.vehicle.expect("vehicle");
    assert!(first.eta[0].hypot(first.eta[1]) > 1.0);
    // Without the integral terms the current pushes it off: the steady offset of a P-D
    // loop, kp e = drag.
    let text = std::fs::read_to_string(
        crate::repo().join("scenes/missions/bluerov2_station_keeping.toml"),
    )
    .expect("scene")
    .replace(
        "ki = [4.0, 4.0, 20.0, 0.5, 0.5, 0.4]",
        "ki = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    )
    .replace("../../vehicles/", "vehicles/");
    let scene = fathom_scene::SceneSource::new(crate::repo().join("x.toml"), text)
        .parse_with_files(|p| std::fs::read_to_string(p))
        .expect("scene");
    let (outcome, _) = run(&scene);
    let pd = outcome.metrics[0].station.expect("station metrics");
    assert!(
        pd.rms_horizontal > 3.0 * s.rms_horizontal,
        "PD {pd:?} vs PID {s:?}"
    );
}

/// In 0.7 m/s the thrusters saturate: the allocation reports the wrench they could not
/// give, in the metrics and each sample, and it is what the commanded wrench less the
/// thrusters' own wrench says; the vehicle is pushed off station.
#[test]
fn a_current_beyond_the_thrusters_leaves_a_wrench_unmet_and_says_so() {
    let scene = scene_file("scenes/missions/bluerov2_station_current.toml");
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let s = outcome.metrics[0].station.expect("station metrics");
    assert!(s.unmet_force_max > 10.0 && s.unmet_secs > 5.0, "{s:?}");
    assert!(s.max_horizontal > 0.5, "pushed off station: {s:?}");
    let info = mem.info.as_ref().expect("info");
    assert!(info.allocation);
    let worst = mem
        .samples
        .iter()
        .filter_map(|(_, x)| x.allocation)
        .map(|a| a.unmet[..3].iter().map(|v| v * v).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    assert!(
        (worst - s.unmet_force_max).abs() <= 1e-9 * worst.max(1.0),
        "{worst} vs {s:?}"
    );
}

#[test]
fn station_keeping_needs_a_thrust_allocation() {
    let text = std::fs::read_to_string(crate::repo().join("scenes/missions/otter_openloop.toml"))
        .expect("scene")
        .replace(
            "[controller.schedule]",
            "station = { position = [0.0, 0.0, 0.0], kp = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0] }\n[controller.schedule]",
        );
    match Plan::resolve(&scene_text(&text)) {
        Err(SimError::Unsupported { key, message }) => {
            assert_eq!(key, "controller[0].station");
            assert!(message.contains("no thrust allocation"), "{message}");
        }
        other => panic!("expected a scene error, got {other:?}"),
    }
}
