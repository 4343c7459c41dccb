//! `fathom eval` reproduces the MSS reference through the CLI, and bad CSV files get a clear
//! error naming the line and column, exit code 2, and no output.

use crate::{fathom, reference_dir, run, scratch, stderr, stdout};

fn parse(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header = rdr
        .headers()
        .expect("header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = rdr
        .records()
        .map(|r| {
            r.expect("row")
                .iter()
                .map(|v| v.parse().expect("f64"))
                .collect()
        })
        .collect();
    (header, rows)
}

fn check_against_reference(vehicle: &str, file: &str) {
    let path = reference_dir().join(file);
    let out = run(fathom()
        .args(["eval", "--vehicle", vehicle, "--input"])
        .arg(&path));
    assert!(out.status.success(), "{}", stderr(&out));
    let (got_header, got) = parse(&stdout(&out));
    let (ref_header, want) = parse(&std::fs::read_to_string(&path).expect("reference"));
    let xdot_cols: Vec<usize> = ref_header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.starts_with("xdot_"))
        .map(|(i, _)| i)
        .collect();
    let names: Vec<&String> = xdot_cols.iter().map(|&i| &ref_header[i]).collect();
    assert_eq!(
        got_header.iter().collect::<Vec<_>>(),
        names,
        "same xdot columns, same order"
    );
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        for (k, &col) in xdot_cols.iter().enumerate() {
            let (gv, wv) = (g[k], w[col]);
            assert!(
                (gv - wv).abs() <= (1e-9 * wv.abs()).max(1e-12),
                "{vehicle} row {} {}: got {gv:e}, MSS {wv:e}",
                i + 1,
                ref_header[col]
            );
        }
    }
}

#[test]
fn eval_reproduces_npsauv_reference() {
    check_against_reference("nps-auv2", "npsauv_xdot.csv");
}

#[test]
fn eval_reproduces_remus100_reference() {
    check_against_reference("remus100", "remus100_xdot.csv");
}

#[test]
fn eval_output_reads_back_as_the_same_f64() {
    let path = reference_dir().join("npsauv_xdot.csv");
    let a = stdout(&run(fathom()
        .args(["eval", "--vehicle", "nps-auv2", "--input"])
        .arg(&path)));
    // Every printed number has the fewest significant digits that parse back to the same
    // f64 (the digits of Rust's shortest `{:e}`), whichever notation it is written in.
    let digits = |s: &str| -> String {
        let mantissa = s.split(['e', 'E']).next().unwrap_or("");
        let d: String = mantissa.chars().filter(char::is_ascii_digit).collect();
        d.trim_start_matches('0').trim_end_matches('0').to_owned()
    };
    for line in a.lines().skip(1) {
        for field in line.split(',') {
            let v: f64 = field.parse().expect("a number");
            assert_eq!(
                digits(field),
                digits(&format!("{v:e}")),
                "`{field}` for {v:e}"
            );
        }
    }
    assert_eq!(a.lines().count(), 101);
}

/// One bad input: what the file holds, and the words the error must contain.
fn bad(name: &str, contents: &str, expect: &[&str]) {
    let dir = scratch(name);
    let path = dir.join(format!("{name}.csv"));
    std::fs::write(&path, contents).expect("write");
    let out = run(fathom()
        .args(["eval", "--vehicle", "remus100", "--input"])
        .arg(&path));
    let err = stderr(&out);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{name}: exit code, stderr: {err}"
    );
    assert!(
        out.stdout.is_empty(),
        "{name}: no partial output, got {}",
        stdout(&out)
    );
    for word in expect {
        assert!(
            err.contains(word),
            "{name}: error should mention `{word}`: {err}"
        );
    }
    assert!(
        err.contains(&path.display().to_string()),
        "{name}: names the file: {err}"
    );
}

const HEADER: &str = "u,v,w,p,q,r,x,y,z,phi,theta,psi,delta_r,delta_s,n_rpm";
const ROW: &str = "1.5,0,0,0,0,0,0,0,10,0,0,0,0.1,0,1200";

#[test]
fn eval_rejects_a_missing_column() {
    let header = HEADER.replace(",n_rpm", "");
    let row = ROW.rsplit_once(',').expect("comma").0;
    bad(
        "missing",
        &format!("{header}\n{row}\n"),
        &["line 1", "missing column `n_rpm`"],
    );
}

#[test]
fn eval_rejects_an_extra_unnamed_column() {
    bad(
        "unnamed",
        &format!("{HEADER},\n{ROW},7\n"),
        &["line 1", "column 16", "no name"],
    );
    bad(
        "extra",
        &format!("{HEADER}\n{ROW}\n{ROW},7\n"),
        &["line 3", "16 fields", "15 columns"],
    );
}

#[test]
fn eval_rejects_a_non_number() {
    let row = ROW.replacen("1.5", "fast", 1);
    bad(
        "nan",
        &format!("{HEADER}\n{ROW}\n{row}\n"),
        &["line 3", "column `u`", "`fast`"],
    );
}

#[test]
fn eval_rejects_an_empty_file() {
    bad("empty", "", &["empty"]);
    bad("header-only", &format!("{HEADER}\n"), &["no data rows"]);
}

#[test]
fn eval_rejects_a_state_outside_the_model() {
    let dir = scratch("outside");
    let path = dir.join("outside.csv");
    let header = "u,v,w,p,q,r,x,y,z,phi,theta,psi,delta_r,delta_s,delta_bp,delta_bs,n_p_rpm,\
                  delta_r_com,delta_s_com,delta_bp_com,delta_bs_com,n_com_rpm";
    std::fs::write(
        &path,
        format!("{header}\n-1,0,0,0,0,0,0,0,10,0,0,0,0,0,0,0,500,0,0,0,0,500\n"),
    )
    .expect("write");
    let out = run(fathom()
        .args(["eval", "--vehicle", "nps-auv2", "--input"])
        .arg(&path));
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("line 2") && stderr(&out).contains("u = -1"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_large_file_is_evaluated_in_parts_with_the_same_rows_and_lines() {
    // 4000 rows (about 2 MB, so several parts on every core): the reference rows 40 times.
    let path = reference_dir().join("npsauv_xdot.csv");
    let text = std::fs::read_to_string(&path).expect("reference");
    let (header, body) = text.split_once('\n').expect("header");
    let big = format!("{header}\n{}", body.repeat(40));
    let dir = scratch("eval-large");
    let file = dir.join("large.csv");
    std::fs::write(&file, &big).expect("write");
    let one = stdout(&run(fathom()
        .args(["eval", "--vehicle", "nps-auv2", "--input"])
        .arg(&path)));
    let many = stdout(&run(fathom()
        .args(["eval", "--vehicle", "nps-auv2", "--input"])
        .arg(&file)));
    let (head, rows) = one.split_once('\n').expect("output");
    assert_eq!(
        many,
        format!("{head}\n{}", rows.repeat(40)),
        "the parts join in order"
    );
    // A bad cell deep in the file is reported at its own line.
    let mut lines: Vec<&str> = big.lines().collect();
    let mut fields: Vec<&str> = lines[2345].split(',').collect();
    fields[1] = "oops"; // column v
    let bad_line = fields.join(",");
    lines[2345] = &bad_line;
    std::fs::write(&file, lines.join("\n")).expect("write");
    let out = run(fathom()
        .args(["eval", "--vehicle", "nps-auv2", "--input"])
        .arg(&file));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line 2346, column `v`"), "{err}");
}
