//! `fathom gnc` replays MSS's reference files through fathom's ports: the output has the
//! input's columns and rows, and each output column's difference from MSS's values (the
//! summary on standard error) is within the port's tolerance: 1e-9 of the column's
//! largest value, the allocation within its conditioning's round-off (1e-10 here).

use crate::{fathom, repo, run, stderr, stdout};

/// The largest relative difference `fathom gnc` reports for each output column.
fn replay(function: &str, file: &str, params: &str) -> Vec<(String, f64)> {
    let dir = repo().join("tests/reference");
    let out = run(fathom()
        .args(["gnc", function, "--input"])
        .arg(dir.join(file))
        .arg("--params")
        .arg(dir.join(params)));
    assert!(out.status.success(), "{function}: {}", stderr(&out));
    let input = std::fs::read_to_string(dir.join(file)).expect("input");
    let text = stdout(&out);
    assert_eq!(
        text.lines().next(),
        input.lines().next(),
        "{function}: the input's header"
    );
    assert_eq!(
        text.lines().count(),
        input.lines().count(),
        "{function}: every row"
    );
    stderr(&out)
        .lines()
        .filter_map(|l| {
            let (name, rest) = l.split_once(": largest difference ")?;
            let rel = rest.split_once(" (")?.1.split_once(' ')?.0.parse().ok()?;
            Some((name.to_owned(), rel))
        })
        .collect()
}

#[test]
fn every_port_replays_its_mss_reference_within_tolerance() {
    for (function, file, columns, tol) in [
        ("wave-spectrum", "wave_spectrum_latest.csv", 1, 1e-9),
        ("wave-directional", "wave_directional_latest.csv", 6, 1e-9),
        ("loschi", "guidance_loschi_latest.csv", 5, 1e-9),
        ("ilospsi", "guidance_ilospsi_latest.csv", 5, 1e-9),
        ("alospsi", "guidance_alospsi_latest.csv", 6, 1e-9),
        ("alos3d", "guidance_alos3d_latest.csv", 11, 1e-9),
        ("los-observer", "los_observer_latest.csv", 2, 1e-9),
        ("ref-model", "ref_model_latest.csv", 3, 1e-9),
        (
            "alloc-pseudoinverse",
            "alloc_pseudoinverse_latest.csv",
            8,
            1e-10,
        ),
        ("spheroid-rao", "spheroid_rao.csv", 8, 1e-12),
        ("wave-force-rao", "wave_force_rao.csv", 7, 1e-9),
    ] {
        let params = match function {
            "wave-force-rao" => "wave_force_rao_params.csv",
            _ => "guidance_params_latest.csv",
        };
        let diffs = replay(function, file, params);
        assert_eq!(diffs.len(), columns, "{function}: {diffs:?}");
        for (name, rel) in diffs {
            assert!(
                rel <= tol,
                "{function}: {name} differs by {rel:e} of its largest"
            );
        }
    }
}

#[test]
fn a_file_without_the_functions_columns_is_bad_input_naming_the_column() {
    let dir = repo().join("tests/reference");
    let out = run(fathom()
        .args(["gnc", "ref-model", "--input"])
        .arg(dir.join("los_observer_latest.csv")));
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("no column `v_max`"),
        "{}",
        stderr(&out)
    );
    let out = run(fathom()
        .args(["gnc", "loschi", "--input"])
        .arg(dir.join("guidance_loschi_latest.csv")));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--params"), "{}", stderr(&out));
}
