//! `fathom sweep` and `fathom merge` as a batch engine uses them: shards merged give the
//! same files as the sweep run whole.

use crate::{fathom, repo, run, scratch, stderr};

const SCENE: &str = "scenes/missions/paper_full_vehicle.toml";

fn sweep(dir: &std::path::Path, extra: &[&str]) {
    let out = run(fathom()
        .args([
            "sweep",
            SCENE,
            "--seeds",
            "2",
            "--uncertainty",
            "0,40",
            "--duration",
            "30",
        ])
        .args(["--controllers", "ude-smc,pid", "--quiet", "-o"])
        .arg(dir)
        .args(extra)
        .current_dir(repo()));
    assert!(out.status.success(), "{}", stderr(&out));
}

/// `results.csv`, `summary.csv` and the box plot `plot` are byte for byte the same in the
/// whole sweep's directory and in `other`'s (`what` names it in the message).
fn same_files(whole: &std::path::Path, other: &std::path::Path, plot: &str, what: &str) {
    for f in ["results.csv", "summary.csv", plot] {
        let a = std::fs::read(whole.join(f)).expect("whole");
        let b = std::fs::read(other.join(f)).expect(what);
        assert!(a == b, "{f} differs between the whole sweep and {what}");
    }
}

#[test]
fn shards_merge_into_the_files_of_the_whole_sweep() {
    let dir = scratch("sweep");
    let whole = dir.join("whole");
    sweep(&whole, &["--threads", "1"]);
    let parts = dir.join("parts");
    for i in 0..3 {
        sweep(&parts, &["--shard", &format!("{i}/3"), "--threads", "2"]);
    }
    let merged = dir.join("merged");
    let out = run(fathom()
        .args(["merge", "-o"])
        .arg(&merged)
        .args((0..3).map(|i| parts.join(format!("results.shard-{i}-of-3.csv")))));
    assert!(out.status.success(), "{}", stderr(&out));
    same_files(&whole, &merged, "plots/diving_iae.svg", "the merged shards");
    let results = std::fs::read_to_string(whole.join("results.csv")).expect("results");
    assert_eq!(
        results.lines().count(),
        1 + 2 * 2 * 2,
        "a header and one row per run"
    );
    // A missing shard is reported, not merged.
    let out = run(fathom()
        .args(["merge", "-o"])
        .arg(dir.join("bad"))
        .arg(parts.join("results.shard-0-of-3.csv"))
        .arg(parts.join("results.shard-2-of-3.csv")));
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("[0, 2] of 3: each of 0..3 is needed once"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("bad").exists(), "nothing written");
}

/// `regress::merge_accepted_shards_of_another_sweep_or_cut_short`: each shard now carries
/// what it was run with (scene fingerprint, settings, shard, fathom version, row count).
#[test]
fn merge_refuses_shards_of_other_settings_and_a_shard_cut_short() {
    let dir = scratch("merge-bad");
    let a = dir.join("a");
    let b = dir.join("b");
    sweep(&a, &["--shard", "0/2"]);
    sweep(&a, &["--shard", "1/2"]);
    sweep(&b, &["--shard", "1/2", "--first-seed", "7"]);
    let merge = |files: &[std::path::PathBuf]| {
        run(fathom()
            .args(["merge", "-o"])
            .arg(dir.join("out"))
            .args(files))
    };
    let out = merge(&[
        a.join("results.shard-0-of-2.csv"),
        b.join("results.shard-1-of-2.csv"),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("other settings"), "{}", stderr(&out));
    // Cut the last row off a shard.
    let cut = a.join("results.shard-1-of-2.csv");
    let text = std::fs::read_to_string(&cut).expect("shard");
    let keep = text.trim_end().rfind('\n').expect("rows");
    std::fs::write(&cut, &text[..keep + 1]).expect("write");
    let out = merge(&[a.join("results.shard-0-of-2.csv"), cut.clone()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("cut short"), "{}", stderr(&out));
    assert!(!dir.join("out").exists(), "nothing written");
}

#[test]
fn a_bad_shard_or_controller_is_bad_input() {
    for args in [
        vec!["--shard", "3/3"],
        vec!["--controllers", "lqr"],
        vec!["--uncertainty", "120"],
    ] {
        let out = run(fathom()
            .args(["sweep", SCENE, "--seeds", "1", "--quiet"])
            .args(&args)
            .current_dir(repo()));
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

/// `regress::sweep_and_run_disagree_on_a_controller_that_cannot_be_built`: the sweep exited 1
/// without the line and printed the cause twice; now every command gives the same error.
#[test]
fn sweep_and_run_report_a_controller_that_cannot_be_designed_alike() {
    let scene = repo().join("tests/scenes/bad/unreachable_surface.toml");
    let dir = scratch("unreachable");
    let run_out = run(fathom().arg("run").arg(&scene).arg("--quiet"));
    let sweep_out = run(fathom()
        .arg("sweep")
        .arg(&scene)
        .args(["--seeds", "1", "--uncertainty", "0", "--quiet", "-o"])
        .arg(&dir));
    for out in [&run_out, &sweep_out] {
        assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
    }
    assert_eq!(stderr(&run_out), stderr(&sweep_out));
    assert_eq!(
        stderr(&run_out).matches("not reachable").count(),
        1,
        "{}",
        stderr(&run_out)
    );
}

/// A sweep of 120 short runs on one thread: its partial file grows 32 rows at a time.
fn long_sweep(dir: &std::path::Path) -> std::process::Command {
    let mut cmd = fathom();
    cmd.args([
        "sweep",
        SCENE,
        "--seeds",
        "60",
        "--uncertainty",
        "0,40",
        "--duration",
        "60",
        "--controllers",
        "pid",
        "--threads",
        "1",
        "--quiet",
        "-o",
    ])
    .arg(dir)
    .current_dir(repo());
    cmd
}

#[test]
fn a_killed_sweep_resumes_to_the_files_of_an_uninterrupted_one() {
    let dir = scratch("resume");
    let whole = dir.join("whole");
    let out = run(&mut long_sweep(&whole));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        !whole.join("results.partial.csv").exists(),
        "removed when done"
    );

    // Kill a second sweep once its partial file holds some rows.
    let cut = dir.join("cut");
    let partial = cut.join("results.partial.csv");
    let mut child = long_sweep(&cut).spawn().expect("spawn");
    let start = std::time::Instant::now();
    loop {
        let lines = std::fs::read_to_string(&partial).map_or(0, |t| t.lines().count());
        if lines > 2 || start.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let mut text = std::fs::read_to_string(&partial).expect("a partial file is left");
    assert!(text.starts_with("# fathom-partial "), "{}", &text[..40]);
    let kept = text.lines().count() - 2;
    assert!(kept < 120, "killed before the end ({kept} rows)");
    // A row cut in the middle by the kill is dropped on resume.
    text.push_str("999,pid,4");
    std::fs::write(&partial, &text).expect("write");
    assert!(
        !cut.join("results.csv").exists(),
        "no results file for a cut sweep"
    );

    // Without --resume the partial file is not overwritten.
    let out = run(&mut long_sweep(&cut));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--resume"), "{}", stderr(&out));
    // Another sweep cannot resume it.
    let out = run(long_sweep(&cut).args(["--first-seed", "5", "--resume"]));
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("results.partial.csv:1"),
        "{}",
        stderr(&out)
    );

    // Ctrl-C (SIGINT) stops the resumed sweep after some more rows: exit 1, and no row of
    // a run the interrupt cut short is kept.
    let mut child = long_sweep(&cut).arg("--resume").spawn().expect("spawn");
    loop {
        let lines = std::fs::read_to_string(&partial).map_or(0, |t| t.lines().count());
        if lines > kept + 3 || start.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let status = child.wait().expect("wait");
    if partial.exists() {
        assert_eq!(status.code(), Some(1), "an interrupted sweep exits 1");
        let text = std::fs::read_to_string(&partial).expect("partial");
        assert!(!text.contains("interrupted"), "a cut run was kept:\n{text}");
    }

    let out = run(long_sweep(&cut).arg("--resume"));
    assert!(out.status.success(), "{}", stderr(&out));
    same_files(&whole, &cut, "plots/steering_iae.svg", "the resumed one");
    assert!(!partial.exists());
}
