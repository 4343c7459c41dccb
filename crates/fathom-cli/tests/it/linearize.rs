//! `fathom linearize` and `fathom validate` as a user runs them: JSON keys and values,
//! errors for speeds the vehicle cannot reach, the fidelity table, and the plots.

use serde_json::Value;

use crate::{fathom, run, scratch, stderr, stdout};

fn json_of(args: &[&str]) -> Value {
    let out = run(fathom().args(args));
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).expect("valid JSON")
}

#[test]
fn linearize_json_has_the_documented_keys_and_the_reference_values() {
    let j = json_of(&[
        "linearize",
        "--vehicle",
        "nps-auv2",
        "--speed",
        "1.2",
        "--json",
    ]);
    let n = j["trim"]["n_rpm"].as_f64().expect("trim.n_rpm");
    assert!((n - 954.9296586309499).abs() < 1e-7, "n_rpm {n}");
    let a = j["A"].as_array().expect("A");
    assert_eq!(a.len(), 12);
    assert!(
        a.iter()
            .all(|r| r.as_array().is_some_and(|r| r.len() == 12))
    );
    // A[0][0] and B[5][0] as in reference/npsauv_linear.txt.
    let a00 = a[0][0].as_f64().expect("number");
    assert!(
        (a00 + 2.2092404480882333e-02).abs() < 1e-5 * 2.2e-2,
        "A[0][0] {a00}"
    );
    let b = j["B"].as_array().expect("B");
    assert_eq!(b.len(), 12);
    assert_eq!(b[0].as_array().expect("row").len(), 4);
    let b50 = b[5][0].as_f64().expect("number");
    assert!(
        (b50 + 6.717530520160588e-2).abs() < 1e-5 * 6.7e-2,
        "B[5][0] {b50}"
    );
    assert_eq!(j["states"][11], "psi");
    assert_eq!(j["inputs"][1], "delta_s");
    for plane in ["steering", "diving"] {
        let m = &j[plane];
        assert_eq!(
            m["jacobian"]["A"].as_array().expect("A").len(),
            3,
            "{plane}"
        );
        assert_eq!(m["paper"]["b"].as_array().expect("b").len(), 3, "{plane}");
        assert_eq!(m["jacobian"]["controllable"], true);
        assert_eq!(
            m["jacobian"]["eigenvalues"].as_array().expect("eig").len(),
            3
        );
    }
    assert_eq!(
        j["diving_with_heave"]["states"]
            .as_array()
            .expect("states")
            .len(),
        4
    );
}

#[test]
fn linearize_text_names_the_models() {
    let out = run(fathom().args(["linearize", "--vehicle", "remus100", "--speed", "1.5"]));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for word in [
        "trimmed at u0 = 1.5",
        "Steering model",
        "Diving model",
        "eigenvalues",
        "controllable: yes",
    ] {
        assert!(text.contains(word), "missing `{word}` in\n{text}");
    }
}

#[test]
fn linearize_refuses_a_speed_beyond_the_propeller_limit() {
    let out = run(fathom().args(["linearize", "--vehicle", "nps-auv2", "--speed", "2.0"]));
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("cannot reach 2 m/s") && err.contains("1500 rpm") && err.contains("1.88"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn validate_reports_fits_and_writes_json_and_plots() {
    let dir = scratch("validate");
    let json_path = dir.join("fit.json");
    let plots = dir.join("plots");
    let out = run(fathom()
        .args([
            "validate",
            "--vehicle",
            "nps-auv2",
            "--speed",
            "1.2",
            "--amplitudes-deg",
            "2,20",
        ])
        .arg("--json")
        .arg(&json_path)
        .arg("--plots")
        .arg(&plots));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("first drops below 90 %"));
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).expect("json")).expect("parse");
    let cases = j["cases"].as_array().expect("cases");
    assert_eq!(
        cases.len(),
        2 * 4 * 2,
        "2 planes x 4 manoeuvres x 2 amplitudes"
    );
    let fit = |plane: &str, m: &str, amp: f64, model: &str| -> f64 {
        let c = cases
            .iter()
            .find(|c| {
                c["plane"] == plane
                    && c["manoeuvre"] == m
                    && c["amplitude_deg"].as_f64() == Some(amp)
            })
            .expect("case");
        c["fits"]
            .as_array()
            .expect("fits")
            .iter()
            .find(|f| f["model"] == model)
            .expect("model")["nrmse_fit_pct"]
            .as_f64()
            .expect("fit")
    };
    // docs/LINEARIZATION.md: at 2 deg the models with heave fit the nonlinear depth to
    // better than 99 %, while dropping w (eq. 19) costs more than 10 points.
    for m in ["step", "doublet", "sine", "zigzag"] {
        assert!(fit("diving", m, 2.0, "jacobian-w") > 99.0, "{m}");
        assert!(fit("diving", m, 2.0, "paper") < 90.0, "{m}");
        assert!(fit("steering", m, 2.0, "jacobian") > 94.0, "{m}");
        // Larger inputs fit worse.
        assert!(
            fit("steering", m, 20.0, "jacobian") < fit("steering", m, 2.0, "jacobian"),
            "{m}"
        );
    }
    let svgs: Vec<_> = std::fs::read_dir(&plots).expect("plots").collect();
    assert_eq!(svgs.len(), 8, "one SVG per plane and manoeuvre");
    let svg = std::fs::read_to_string(plots.join("diving_step_1.2.svg")).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("nonlinear") && svg.contains("jacobian-w"));
}

#[test]
fn validate_writes_a_rerun_recording_of_the_overlays() {
    let dir = scratch("validate-rrd");
    let rrd = dir.join("validate.rrd");
    let out = run(fathom()
        .args([
            "validate",
            "--vehicle",
            "remus100",
            "--speed",
            "1.5",
            "--amplitudes-deg",
            "5",
        ])
        .arg("--recording")
        .arg(&rrd));
    assert!(out.status.success(), "{}", stderr(&out));
    let bytes = std::fs::read(&rrd).expect("recording");
    assert!(
        bytes.starts_with(b"RRF") && bytes.len() > 1000,
        "{} bytes",
        bytes.len()
    );
    let path = "validate/diving/step/u1.5/a5deg/nonlinear";
    assert!(
        bytes.windows(path.len()).any(|w| w == path.as_bytes()),
        "entity path in the file"
    );
}

#[test]
fn validate_checks_every_speed_before_running() {
    let out = run(fathom().args(["validate", "--vehicle", "nps-auv2", "--speed", "1.2,2.0"]));
    assert_eq!(out.status.code(), Some(2));
    assert!(
        out.stdout.is_empty(),
        "nothing printed before the bad speed is reported"
    );
    assert!(stderr(&out).contains("cannot reach 2 m/s"));
}
