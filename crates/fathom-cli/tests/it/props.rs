//! Property tests of the command line beyond scenes (#13): `fathom eval` on mutated
//! reference CSV files, and `fathom sweep` / `fathom merge` with mutated arguments. Each case
//! must exit 0, or exit 2 naming what is wrong (the file and line for a CSV); never panic
//! (exit 101), never take more than a few seconds, never leave a file behind. Cases per run:
//! `FATHOM_CLI_CASES` (default 64; CI runs the default).

use std::time::{Duration, Instant};

use proptest::prelude::*;

use crate::{fathom, reference_dir, repo, scratch, stderr};

fn cases() -> u32 {
    std::env::var("FATHOM_CLI_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

/// What replaces one CSV cell.
const CELLS: &[&str] = &[
    "", "nan", "inf", "-inf", "1e300", "-1e300", "1e-300", "abc", "0x10", " 1.0", "1,0", "\"2\"",
];

/// The first rows of the REMUS 100 reference, its header and `rows` data lines.
fn reference(rows: usize) -> Vec<String> {
    let text =
        std::fs::read_to_string(reference_dir().join("remus100_xdot.csv")).expect("reference");
    text.lines().take(rows + 1).map(str::to_owned).collect()
}

/// One mutation of the CSV lines: a cell replaced, a cell dropped or added, a line dropped
/// or duplicated, or the text cut at a byte.
fn mutate(lines: &[String], kind: u8, a: usize, b: usize, cell: &str) -> String {
    let mut lines = lines.to_vec();
    let i = a % lines.len();
    let mut fields: Vec<String> = lines[i].split(',').map(str::to_owned).collect();
    let j = b % fields.len();
    match kind % 6 {
        0 => fields[j] = cell.to_owned(),
        1 => {
            fields.remove(j);
        }
        2 => fields.insert(j, "0.5".to_owned()),
        3 => {
            lines.remove(i);
        }
        4 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        _ => {
            let text = lines.join("\n");
            let cut = b % (text.len() + 1);
            let cut = (0..=cut)
                .rev()
                .find(|&k| text.is_char_boundary(k))
                .unwrap_or(0);
            return text[..cut].to_owned();
        }
    }
    if kind % 6 <= 2 {
        lines[i] = fields.join(",");
    }
    lines.join("\n") + "\n"
}

fn timed(cmd: &mut std::process::Command) -> (std::process::Output, Duration) {
    let start = Instant::now();
    let out = cmd.output().expect("fathom runs");
    (out, start.elapsed())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn eval_on_a_mutated_csv_answers_or_names_the_line(
        kind in 0u8..6, a in 0usize..6, b in 0usize..40, c in 0usize..CELLS.len()
    ) {
        let dir = scratch("props-eval");
        let path = dir.join(format!("m-{kind}-{a}-{b}-{c}.csv"));
        let text = mutate(&reference(5), kind, a, b, CELLS[c]);
        std::fs::write(&path, &text).expect("write");
        let (out, took) = timed(fathom().args(["eval", "--vehicle", "remus100", "--input"]).arg(&path));
        let err = stderr(&out);
        prop_assert!(took < Duration::from_secs(5), "took {took:?}");
        match out.status.code() {
            Some(0) => {}
            Some(2) => {
                prop_assert!(out.stdout.is_empty(), "partial output with an error: {err}");
                prop_assert!(err.contains(&path.display().to_string()), "names the file: {err}");
                // An error names the file and its line (`FILE line N`, the header line 1);
                // an empty file says so.
                let located = err.contains(&format!("{} line ", path.display()));
                prop_assert!(located || err.contains("empty") || err.contains("header"), "names the line: {err}\n{text}");
            }
            other => prop_assert!(false, "exit {other:?}: {err}\n{text}"),
        }
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn sweep_and_merge_with_mutated_arguments_answer_or_refuse(
        which in 0usize..8, v in 0usize..10, merge in proptest::bool::ANY
    ) {
        const VALUES: &[&str] = &["0", "-1", "1e300", "nan", "inf", "", "a,b", "3/2", "0/0", "1.5"];
        let dir = scratch(&format!("props-sweep-{which}-{v}-{merge}"));
        let _ = std::fs::remove_dir_all(&dir);
        let out_dir = dir.join("out");
        let value = VALUES[v];
        let (out, took) = if merge {
            // Shards that do not exist, or a folder, or the value as a file name.
            let arg = match which % 3 {
                0 => dir.join(value).display().to_string(),
                1 => dir.display().to_string(),
                _ => value.to_owned(),
            };
            timed(fathom().args(["merge", "-o"]).arg(&out_dir).arg(arg).current_dir(repo()))
        } else {
            let flag = ["--seeds", "--uncertainty", "--controllers", "--shard", "--threads",
                        "--duration", "--first-seed", "--seeds"][which];
            let mut cmd = fathom();
            cmd.args(["sweep", "scenes/missions/paper_full_vehicle.toml", "--quiet", "--duration", "2",
                      "--seeds", "1", "--uncertainty", "0", "-o"])
                .arg(&out_dir)
                .args([flag, value])
                .current_dir(repo());
            timed(&mut cmd)
        };
        let err = stderr(&out);
        prop_assert!(took < Duration::from_secs(20), "took {took:?}");
        match out.status.code() {
            Some(0) => {}
            Some(2) => {
                prop_assert!(!err.is_empty() && !err.contains("panicked"), "{err}");
                // Refused before anything was written: no output folder content, no temporary.
                let left: Vec<_> = std::fs::read_dir(&out_dir)
                    .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
                    .unwrap_or_default();
                prop_assert!(left.iter().all(|p| !p.to_string_lossy().ends_with(".tmp")), "temporaries left: {left:?}");
            }
            other => prop_assert!(false, "exit {other:?}: {err}"),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
