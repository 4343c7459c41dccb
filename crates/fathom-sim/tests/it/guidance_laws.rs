//! A waypoint mission chooses its guidance law: in a steady cross current the lookahead
//! LOS, which steers the course without a crab angle, settles off the path, and MSS's
//! integral and adaptive LOS bring the vehicle back onto it.

use fathom_scene::{
    ConstantReference, ControllerSet, ControllerSpec, Given, Plane, PlantSpec, Reference, Scene,
    SimulationSpec, VehicleKind, VehicleSpec, WaypointLaw, WaypointsReference,
};

use crate::run;

/// The NPS AUV II at 15 m on a 700 m leg due north, with a 0.3 m/s current to the east,
/// under UDE-SMC in both planes, following the leg by `law`, for 500 s.
fn leg(law: WaypointLaw) -> Scene {
    let mut vehicle = VehicleSpec::new(VehicleKind::NpsAuv2);
    vehicle.initial.z = Some(15.0);
    let mut plant = PlantSpec::nonlinear(1.2);
    plant.model = Some(fathom_scene::LinearModelKind::Jacobian);
    let mut sim = SimulationSpec::new(500.0);
    sim.control_period = Some(0.05);
    let limit = 20f64.to_radians();
    let path = Reference::Waypoints(WaypointsReference {
        waypoints: vec![[0.0, 0.0], [700.0, 0.0]],
        law,
        lookahead: Some(15.0),
        acceptance: Some(15.0),
        prefilter_omega: Some(0.5),
        observer_k_f: None,
    });
    let depth = Reference::Constant(ConstantReference {
        value: Given::Si(15.0),
        prefilter_omega: None,
        ref_model: None,
    });
    let mut scene = Scene::new("leg", vehicle, plant, sim)
        .with_reference(Plane::Steering, path)
        .with_reference(Plane::Diving, depth)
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
        );
    scene.environment.current = Some(fathom_fixtures::current(0.3, 90.0));
    fathom_fixtures::checked(scene)
}

/// The largest |east offset| (m) from the leg over the last 100 s.
fn final_offset(law: WaypointLaw) -> f64 {
    let (outcome, mem) = run(&leg(law));
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    assert!(
        outcome.metrics[0].cross_track.is_some(),
        "the cross-track metrics"
    );
    mem.samples
        .iter()
        .filter_map(|(_, s)| s.vehicle.map(|v| (s.t, v.eta[1])))
        .filter(|(t, _)| *t >= 400.0)
        .fold(0.0, |a: f64, (_, y)| a.max(y.abs()))
}

#[test]
fn integral_and_adaptive_los_remove_the_offset_a_cross_current_leaves() {
    let los = final_offset(WaypointLaw::Los);
    let ilos = final_offset(WaypointLaw::Ilos { kappa: 0.2 });
    let alos = final_offset(WaypointLaw::Alos { gamma_h: 0.002 });
    // LOS steers the course without a crab angle: 2.7 m off here (ILOS 6 mm, ALOS 0.4 mm).
    assert!(los > 2.0, "LOS settles off the path: {los} m");
    assert!(ilos < 0.5 && alos < 0.5, "ILOS {ilos} m, ALOS {alos} m");
}

#[test]
fn a_switching_radius_beyond_the_shortest_leg_is_refused_at_its_key() {
    let mut scene = leg(WaypointLaw::Alos { gamma_h: 0.002 });
    if let Some(Reference::Waypoints(r)) = &mut scene.reference.steering {
        r.waypoints = vec![[0.0, 0.0], [700.0, 0.0], [710.0, 0.0]];
    }
    match fathom_sim::Plan::resolve(&scene) {
        Err(e) => {
            assert_eq!(e.key(), Some("reference.steering.acceptance"));
            assert!(e.what().contains("shortest segment"), "{}", e.what());
        }
        Ok(_) => panic!("a 10 m leg under a 15 m switching radius"),
    }
}

/// A controller set chooses its own law (`[[controller]] guidance`): in the shipped survey
/// across a 0.3 m/s current, the three sets differ only in their law, and the integral and
/// adaptive LOS keep the REMUS 100 closer to its legs than the lookahead LOS.
#[test]
fn each_set_follows_the_path_by_its_own_law() {
    let scene = crate::scene_file("scenes/missions/remus100_survey_laws.toml");
    let (outcome, _) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let rms = |name: &str| {
        outcome
            .metrics
            .iter()
            .find(|m| m.controller == name)
            .and_then(|m| m.cross_track)
            .expect("cross-track metrics")
            .rms
    };
    let (los, ilos, alos) = (rms("los"), rms("ilos"), rms("alos"));
    assert!(ilos < 0.9 * los && alos < 0.9 * los, "{los} {ilos} {alos}");
}

/// With `observer_k_f` the heading reference is MSS's LOS observer on the law's command:
/// logged at every control instant, each `[r_d, psi_d]` is `LOSobserver.m`'s step from the
/// previous one and the previous command, bit for bit, and the vehicle still ends on the
/// leg.
#[test]
fn the_los_observer_filters_the_laws_command_as_mss_does() {
    let mut scene = leg(WaypointLaw::Alos { gamma_h: 0.002 });
    if let Some(Reference::Waypoints(r)) = scene.reference.steering.as_mut() {
        r.prefilter_omega = None;
        r.observer_k_f = Some(0.5);
    }
    scene.output.log_rate = 20.0;
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let obs = fathom_control::guidance::LosObserver { k_f: 0.5, h: 0.05 };
    let steering: Vec<_> = mem.samples.iter().filter_map(|(_, s)| s.steering).collect();
    assert!(steering.len() > 9000);
    for w in steering.windows(2) {
        let (psi_d, r_d) = obs.step(w[0].x_d[2], w[0].x_d[1], w[0].y_ref);
        assert_eq!(
            (psi_d.to_bits(), r_d.to_bits()),
            (w[1].x_d[2].to_bits(), w[1].x_d[1].to_bits())
        );
    }
    let last = mem
        .samples
        .last()
        .expect("samples")
        .1
        .vehicle
        .expect("pose");
    assert!(
        last.eta[1].abs() < 1.0,
        "east offset {} m at the end",
        last.eta[1]
    );
}

/// With `ref_model` a step reference is shaped by MSS's reference model instead of the
/// prefilter (heading and depth, as MSS's `SIMremus100.m` shapes its commands): logged at
/// every control instant, each plane's `x_d` is `refModel.m`'s recursion on the raw
/// reference from the vehicle's initial output, bit for bit; the yaw rate never exceeds
/// the rate limit, and both planes reach their set points.
#[test]
fn the_reference_model_shapes_step_references_as_mss_does() {
    use fathom_control::guidance::RefModel;
    let text =
        std::fs::read_to_string(crate::repo().join("scenes/missions/remus100_heading_depth.toml"))
            .expect("scene")
            .replace(
                "values_deg = [0.0, 45.0]\nprefilter_omega = 0.4",
                "values_deg = [0.0, 45.0]\nref_model = { v_max = 0.05, w = 0.3 }",
            )
            .replace(
                "values = [5.0, 15.0]\nprefilter_omega = 0.2",
                "values = [5.0, 15.0]\nref_model = { v_max = 0.3, zeta = 1.0, w = 0.2 }",
            );
    let mut scene = crate::scene_text(&text);
    scene.controllers.truncate(1);
    scene.output.log_rate = 20.0;
    let (outcome, mem) = run(&scene);
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let h = 0.05;
    let models = [
        RefModel {
            v_max: 0.05,
            zeta: 1.0,
            w: 0.3,
            h,
            angle: true,
        },
        RefModel {
            v_max: 0.3,
            zeta: 1.0,
            w: 0.2,
            h,
            angle: false,
        },
    ];
    for (plane, model) in fathom_model::Plane::ALL.into_iter().zip(models) {
        let samples: Vec<_> = mem
            .samples
            .iter()
            .filter_map(|(_, s)| s.plane(plane))
            .collect();
        assert!(samples.len() > 2000, "{plane}: {}", samples.len());
        let mut state = (samples[0].x_d[2], 0.0, 0.0);
        for w in samples.windows(2) {
            state = model.step(state, w[0].y_ref);
            assert_eq!(w[1].x_d[2].to_bits(), state.0.to_bits(), "{plane}");
        }
        let last = samples.last().expect("samples");
        assert!((last.x[2] - last.y_ref).abs() < 0.05, "{plane}: {last:?}");
    }
    let max_r_d = mem
        .samples
        .iter()
        .filter_map(|(_, s)| s.steering)
        .map(|s| s.x_d[1].abs())
        .fold(0.0, f64::max);
    assert!(max_r_d <= 0.05, "r_d {max_r_d} rad/s beyond the limit");
}
