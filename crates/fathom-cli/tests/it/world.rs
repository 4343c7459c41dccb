//! The world as a user meets it: `fathom check-vehicle`, and the shipped terrain scene with
//! its seabed CSV, obstacles and sensors.

use crate::{fathom, repo, run, scratch, stderr, stdout};

#[test]
fn check_vehicle_compares_the_hull_with_the_model_and_warns_past_the_margins() {
    let out = run(fathom().args(["check-vehicle", "--vehicle", "remus100", "--json"]));
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("json");
    let c = &v["check"];
    let (vol, b) = (
        c["volume"].as_f64().expect("V"),
        c["model_buoyancy"].as_f64().expect("B"),
    );
    // A 1.6 m x 0.19 m Myring hull lies between the inscribed spheroid and the cylinder.
    let spheroid = 4.0 / 3.0 * std::f64::consts::PI * 0.8 * 0.095 * 0.095;
    let cylinder = std::f64::consts::PI * 0.095 * 0.095 * 1.6;
    assert!(vol > spheroid && vol < cylinder, "V = {vol}");
    assert!(b > 0.0);
    // NPS AUV II: 5.3 m x 0.53 m displaces far less than its 53.4 kN of buoyancy needs.
    let out = run(fathom().args(["check-vehicle", "--vehicle", "nps-auv2"]));
    assert!(out.status.success());
    assert!(
        stderr(&out).contains("warning: buoyancy"),
        "{}",
        stderr(&out)
    );
    assert!(
        stdout(&out).contains("model B =    53400.0 N"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn the_terrain_scene_runs_and_reports_the_mast_it_hits() {
    let dir = scratch("terrain");
    let out = run(fathom()
        .args([
            "run",
            "scenes/missions/terrain_obstacles.toml",
            "--quiet",
            "-o",
        ])
        .arg(dir.join("t.rrd"))
        .arg("--csv")
        .arg(dir.join("t.csv"))
        .arg("--metrics")
        .arg(dir.join("t.json"))
        .current_dir(repo()));
    assert!(out.status.success(), "{}", stderr(&out));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("t.json")).expect("metrics"))
            .expect("json");
    assert_eq!(m["runs"][0]["collisions"][0]["object"], "mast");
    let csv = std::fs::read_to_string(dir.join("t.csv")).expect("csv");
    let header = csv.lines().next().expect("header");
    assert!(
        header.contains("range_altimeter") && header.contains("range_sonar_6"),
        "{header}"
    );
}
