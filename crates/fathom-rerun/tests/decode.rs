//! A recording decoded back with rerun's own decoder holds the documented entity paths,
//! one row per logged sample.

#![allow(missing_docs, reason = "tests")]

use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

use fathom_rerun::RerunRecorder;
use fathom_scene::SceneSource;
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

const SCENE: &str = r#"
name = "decode"
[vehicle]
model = "nps-auv2"
initial = { z = 10.0 }
[plant]
kind = "nonlinear"
model = "jacobian"
speed = 1.2
[simulation]
duration = 5.0
[reference.steering]
kind = "steps"
times = [0.0]
values_deg = [10.0]
[reference.diving]
kind = "steps"
times = [0.0]
values = [12.0]
[[controller]]
name = "ude-smc"
steering = { kind = "ude-smc", surface = [0.01, 0.08, 0.05], fin_max_deg = 20.0 }
diving = { kind = "ude-smc", surface = [10.33, 30.16, -2.19], fin_max_deg = 20.0 }
[[controller]]
name = "pid"
steering = { kind = "pid", kp = 3.8389, ki = 0.12088, kd = 4.9543, fin_max_deg = 20.0 }
diving = { kind = "pid", kp = -0.2149, ki = -0.006446, kd = -1.7727, fin_max_deg = 20.0 }
[output]
log_rate = 10.0
"#;

#[test]
fn recording_decodes_with_the_expected_entities_and_rows() {
    let scene = SceneSource::new("decode.toml", SCENE)
        .parse()
        .expect("scene");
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

const WORLD_SCENE: &str = r#"
name = "decode-world"
[vehicle]
model = "nps-auv2"
initial = { z = 10.0 }
[plant]
kind = "nonlinear"
model = "jacobian"
speed = 1.2
[simulation]
duration = 5.0
[reference.steering]
kind = "waypoints"
waypoints = [[0.0, 0.0], [100.0, 0.0], [100.0, 50.0]]
[reference.diving]
kind = "constant"
value = 10.0
[[controller]]
name = "ude-smc"
steering = { kind = "ude-smc", surface = [0.01, 0.08, 0.05], fin_max_deg = 20.0 }
diving = { kind = "ude-smc", surface = [10.33, 30.16, -2.19], fin_max_deg = 20.0 }
[world]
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
[output]
log_rate = 10.0
"#;

#[test]
fn a_world_recording_holds_the_seabed_obstacles_rays_and_path() {
    let scene = SceneSource::new("world.toml", WORLD_SCENE)
        .parse()
        .expect("scene");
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
