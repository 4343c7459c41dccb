//! `fathom run` as a user runs it: the README's first command writes a recording, the
//! corpus of bad scenes under tests/scenes/bad gives each its expected message, line and
//! exit code 2, and `fathom scenes` lists the shipped scenes.

use crate::{fathom, repo, run, scratch, stderr, stdout};

#[test]
fn readme_first_command_writes_a_recording() {
    let dir = scratch("demo");
    let out = run(fathom()
        .args([
            "run",
            "scenes/demo.toml",
            "--duration",
            "10",
            "--quiet",
            "-o",
        ])
        .arg(dir.join("demo.rrd"))
        .arg("--metrics")
        .arg(dir.join("demo.json"))
        .current_dir(repo()));
    assert!(out.status.success(), "{}", stderr(&out));
    let rrd = std::fs::read(dir.join("demo.rrd")).expect("recording written");
    assert!(
        rrd.len() > 1000 && rrd.starts_with(b"RRF"),
        "an .rrd file ({} bytes)",
        rrd.len()
    );
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("demo.json")).expect("metrics"))
            .expect("json");
    assert_eq!(m["complete"], true);
    assert!(m["runs"][0]["diving"]["iae"].is_number());
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn bad_scenes_give_their_expected_errors() {
    let corpus = fathom_fixtures::bad_scenes();
    for bad in &corpus {
        let (file, path, line_no) = (&bad.file, &bad.path, bad.line);
        let out = run(fathom().arg("run").arg(path).arg("--quiet"));
        let err = stderr(&out);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{file}: exit code; stderr:\n{err}"
        );
        assert!(
            err.contains(&format!("{}:{line_no}:", path.display())),
            "{file}: names file and line {line_no}:\n{err}"
        );
        for w in &bad.words {
            assert!(err.contains(w.as_str()), "{file}: should say `{w}`:\n{err}");
        }
        assert!(
            err.contains(" | ") && err.contains('^'),
            "{file}: shows the line:\n{err}"
        );
    }
    let n = corpus.len();
    assert!(n >= 27, "the corpus has {n} files");
}

#[test]
fn a_missing_scene_file_is_bad_input() {
    let out = run(fathom().args(["run", "no/such/scene.toml"]));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot read the scene file no/such/scene.toml"));
}

#[test]
fn scenes_lists_the_shipped_scenes() {
    let out = run(fathom().arg("scenes").current_dir(repo()));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("scenes/demo.toml")
            && text.contains("scenes/paper/diving_disturbance_40.toml"),
        "{text}"
    );
    assert!(!text.contains("does not parse"), "{text}");
}

/// `fathom scenes | head`: a reader that stops reading ends the output quietly (exit 0),
/// never a panic on the closed pipe (regression: it panicked "failed printing to stdout").
#[test]
fn a_closed_stdout_ends_the_output_without_a_panic() {
    use std::process::Stdio;
    let mut child = fathom()
        .arg("scenes")
        .current_dir(repo())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take()); // the reader is gone before the first line
    let out = child.wait_with_output().expect("wait");
    let err = stderr(&out);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

#[test]
fn a_diverging_run_exits_1_and_keeps_a_partial_recording() {
    let dir = scratch("diverge");
    let scene = dir.join("unstable.toml");
    std::fs::write(
        &scene,
        "name = \"unstable\"\n[vehicle]\nmodel = \"nps-auv2\"\n[plant]\nkind = \"linear\"\nplane = \"diving\"\nspeed = 1.2\n\
         [simulation]\nduration = 400.0\n[reference.diving]\nkind = \"steps\"\ntimes = [0.0]\nvalues = [5.0]\n\
         [[controller]]\nname = \"wrong-sign\"\ndiving = { kind = \"pid\", kp = 5.0, ki = 0.0, kd = 0.0, fin_max = 1e9 }\n",
    )
    .expect("write");
    let good = dir.join("out.rrd");
    std::fs::write(&good, b"previous good file").expect("write");
    let out = run(fathom()
        .arg("run")
        .arg(&scene)
        .arg("--quiet")
        .arg("-o")
        .arg(&good));
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("diverged at t ="), "{}", stderr(&out));
    assert_eq!(
        std::fs::read(&good).expect("still there"),
        b"previous good file",
        "a good file is never replaced by a failed run"
    );
    assert!(
        dir.join("out.partial.rrd").exists(),
        "what was simulated is kept"
    );
}

#[test]
fn outputs_are_one_set_checked_before_the_run_and_never_left_half_written() {
    let dir = scratch("outputs");
    let same = dir.join("same.out");
    // The same path for two outputs: refused before anything is written (exit 2).
    let out = run(fathom()
        .args([
            "run",
            "scenes/demo.toml",
            "--duration",
            "2",
            "--quiet",
            "-o",
        ])
        .arg(&same)
        .arg("--csv")
        .arg(&same)
        .current_dir(repo()));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("given for two outputs"),
        "{}",
        stderr(&out)
    );
    assert!(!same.exists());
    // A folder as an output path: refused, and no temporary is left in it.
    let out = run(fathom()
        .args([
            "run",
            "scenes/demo.toml",
            "--duration",
            "2",
            "--quiet",
            "-o",
        ])
        .arg(dir.join("r.rrd"))
        .arg("--csv")
        .arg(&dir)
        .current_dir(repo()));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is a folder"), "{}", stderr(&out));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .expect("scratch")
        .filter_map(|e| e.ok().map(|e| e.file_name()))
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}

#[test]
fn live_viewing_without_a_viewer_or_with_a_bad_url_is_a_clear_error() {
    let dir = scratch("live");
    let empty = dir.join("bin");
    std::fs::create_dir_all(&empty).expect("empty PATH dir");
    let out = run(fathom()
        .args([
            "run",
            "scenes/demo.toml",
            "--duration",
            "1",
            "--quiet",
            "--spawn",
            "-o",
        ])
        .arg(dir.join("x.rrd"))
        .env("PATH", &empty)
        .current_dir(repo()));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("pip install rerun-sdk==0.36.3"),
        "{}",
        stderr(&out)
    );
    let out = run(fathom()
        .args(["run", "scenes/demo.toml", "--duration", "1", "--quiet"])
        .args(["--connect", "http://nowhere", "--realtime"])
        .current_dir(repo()));
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("not a Rerun gRPC proxy URL"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("x.rrd").exists());
}

#[test]
fn controllers_selects_sets_and_names_the_ones_there_are() {
    let dir = scratch("controllers");
    let out = run(fathom()
        .args([
            "run",
            "scenes/paper/diving_nominal.toml",
            "--duration",
            "20",
            "--quiet",
            "--controllers",
            "smc,ude-smc",
            "-o",
        ])
        .arg(dir.join("d.rrd"))
        .arg("--metrics")
        .arg(dir.join("d.json"))
        .current_dir(repo()));
    assert!(out.status.success(), "{}", stderr(&out));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("d.json")).expect("metrics"))
            .expect("json");
    let sets: Vec<&str> = m["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .filter_map(|r| r["controller"].as_str())
        .collect();
    assert_eq!(
        sets,
        ["ude-smc", "smc"],
        "the scene's order, only those named"
    );
    let out = run(fathom()
        .args(["run", "scenes/paper/diving_nominal.toml", "--quiet"])
        .args(["--controllers", "ude"])
        .current_dir(repo()));
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("no controller set `ude`") && err.contains("ude-smc, ude-smc-eq39, smc"),
        "{err}"
    );
}
