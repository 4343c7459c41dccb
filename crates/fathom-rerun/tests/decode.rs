//! A recording decoded back with rerun's own decoder holds the documented entity paths,
//! one row per logged sample.

#![allow(missing_docs, reason = "tests")]

use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

use fathom_rerun::RerunRecorder;
use fathom_sim::{MemoryRecorder, Plan, Recorder};

/// Decode a recording with rerun's own decoder (then delete it): rows per entity path.
fn rows_by_entity(path: &std::path::Path) -> BTreeMap<String, u64> {
    let file = std::io::BufReader::new(std::fs::File::open(path).expect("rrd"));
    let mut rows: BTreeMap<String, u64> = BTreeMap::new();
    for msg in re_log_encoding::DecoderApp::decode_lazy(file) {
        if let re_log_types::LogMsg::ArrowMsg(_, arrow) = msg.expect("decodes") {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).expect("chunk");
            *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows() as u64;
        }
    }
    let _ = std::fs::remove_file(path);
    rows
}

#[test]
fn recording_decodes_with_the_expected_entities_and_rows() {
    let scene = fathom_fixtures::nps_two_sets(5.0);
    let sc = Plan::resolve(&scene).expect("plan");
    let path = std::env::temp_dir().join(format!("fathom-decode-{}.rrd", std::process::id()));
    let mut mem = MemoryRecorder::default();
    {
        let mut rr = RerunRecorder::to_file(&path).expect("file sink");
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut rr, &mut mem];
        let outcome =
            fathom_sim::run(&sc, &mut recs, &AtomicBool::new(false), &mut |_, _| {}).expect("run");
        assert!(outcome.failures.is_empty());
    }
    let samples_per_run = mem.samples.iter().filter(|(r, _)| r == "pid").count() as u64;
    assert_eq!(samples_per_run, 51, "5 s at 10 Hz, both ends");

    let rows = rows_by_entity(&path);
    for run in ["ude-smc", "pid"] {
        for p in [
            format!("/plots/steering/psi/{run}"),
            format!("/plots/diving/z/{run}"),
            format!("/plots/diving/delta_s/{run}"),
            format!("/world/{run}/vehicle"),
            format!("/world/{run}/trajectory"),
        ] {
            assert!(
                rows.contains_key(&p),
                "missing {p}; have {:?}",
                rows.keys().collect::<Vec<_>>()
            );
        }
        // At most one row per sample (the swinging door drops what lies on the line), plus
        // the static styling row; the held depth of 5 s is a few rows.
        let z = rows[&format!("/plots/diving/z/{run}")];
        assert!((3..=samples_per_run + 1).contains(&z), "{z} rows");
    }
    assert!(
        rows.contains_key("/plots/diving/sigma/ude-smc")
            && rows.contains_key("/plots/diving/uncertainty/ude-smc")
    );
    assert!(rows.contains_key("/world"), "view coordinates");
}

/// The two-set scene's UDE-SMC following a waypoint path at 10 m over a seabed at 40 m, by
/// a rock, with an altimeter.
fn world_scene() -> fathom_scene::Scene {
    let mut scene = fathom_fixtures::nps_two_sets(5.0);
    scene.name = "decode-world".into();
    scene.controllers.truncate(1);
    scene.reference.steering = Some(fathom_scene::Reference::Waypoints(
        fathom_scene::WaypointsReference {
            waypoints: vec![[0.0, 0.0], [100.0, 0.0], [100.0, 50.0]],
            law: fathom_scene::WaypointLaw::Los,
            lookahead: None,
            acceptance: None,
            prefilter_omega: None,
            observer_k_f: None,
        },
    ));
    scene.reference.diving = Some(fathom_scene::Reference::Constant(
        fathom_scene::ConstantReference {
            value: fathom_scene::Given::Si(10.0),
            prefilter_omega: None,
            ref_model: None,
        },
    ));
    scene.world = Some(fathom_fixtures::world(WORLD));
    scene
}

/// The world of [`world_scene`], as its `[world]` keys.
const WORLD: &str = r#"
seabed = { depth = 40.0 }
[[world.obstacle]]
name = "rock"
shape = "sphere"
position = [30.0, 20.0, 35.0]
radius = 4.0
[[world.sensor]]
name = "alt"
kind = "altimeter"
max_range = 60.0
rate = 5.0
"#;

#[test]
fn a_world_recording_holds_the_seabed_obstacles_rays_and_path() {
    let scene = world_scene();
    let sc = Plan::resolve(&scene).expect("plan");
    let path = std::env::temp_dir().join(format!("fathom-decode-world-{}.rrd", std::process::id()));
    {
        let mut rr = RerunRecorder::to_file(&path).expect("file sink");
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut rr];
        fathom_sim::run(&sc, &mut recs, &AtomicBool::new(false), &mut |_, _| {}).expect("run");
    }
    let rows = rows_by_entity(&path);
    for p in [
        "/world/seabed",
        "/world/obstacles/rock",
        "/world/reference",
        "/world/ude-smc/vehicle",
        "/world/ude-smc/vehicle/sensors/alt",
        "/plots/sensors/alt/ude-smc",
    ] {
        assert!(
            rows.contains_key(p),
            "missing {p}; have {:?}",
            rows.keys().collect::<Vec<_>>()
        );
    }
    // The altimeter returns on every logged sample (5 s at 10 Hz, both ends): one row each,
    // plus the static styling row.
    assert_eq!(rows["/plots/sensors/alt/ude-smc"], 51 + 1);
}
