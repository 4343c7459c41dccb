//! The published numbers of docs/PAPER.md are pinned: every table cell computed from the
//! paper scenes equals tests/paper/values.csv to 1e-6 relative, and every table, rendered
//! from those values, appears verbatim in docs/PAPER.md. A change that moves a published
//! number fails here until the values and the document are updated in the same commit
//! (`cargo run --release --example paper_tables -- --values tests/paper/values.csv`).

use std::collections::BTreeMap;
use std::path::Path;

use fathom_cli::paper;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn committed() -> BTreeMap<(String, String, String), f64> {
    let path = root().join("tests/paper/values.csv");
    let mut rdr = csv::Reader::from_path(&path).expect("tests/paper/values.csv");
    rdr.records()
        .map(|r| {
            let r = r.expect("a record");
            let value: f64 = r[3].parse().expect("a number");
            ((r[0].to_owned(), r[1].to_owned(), r[2].to_owned()), value)
        })
        .collect()
}

fn same(got: f64, want: f64) -> bool {
    (got.is_nan() && want.is_nan()) || (got - want).abs() <= 1e-6 * want.abs().max(got.abs())
}

#[test]
fn the_paper_tables_equal_the_committed_values_and_the_document() {
    let tables = paper::compute(&root().join("scenes/paper")).expect("the paper scenes run");
    let want = committed();
    let mut seen = 0;
    let mut wrong = Vec::new();
    for t in &tables {
        for ((row, column), got) in paper::cells(t) {
            let key = (t.id.to_owned(), row, column.to_owned());
            match want.get(&key) {
                Some(&w) if same(got, w) => {}
                other => wrong.push(format!("{key:?}: computed {got:e}, committed {other:?}")),
            }
            seen += 1;
        }
    }
    assert!(wrong.is_empty(), "cells that moved:\n{}", wrong.join("\n"));
    assert_eq!(
        seen,
        want.len(),
        "the committed file has cells no table makes"
    );
    let doc = std::fs::read_to_string(root().join("docs/PAPER.md")).expect("docs/PAPER.md");
    for t in &tables {
        let md = paper::markdown(t);
        assert!(
            doc.contains(&md),
            "docs/PAPER.md lacks the table `{}`:\n{md}",
            t.id
        );
    }
}

#[test]
fn a_moved_number_is_caught() {
    // The comparison the test above makes fails for a change in the seventh digit.
    let x = 0.253_456_7;
    assert!(same(x, x * (1.0 + 5e-7)));
    assert!(!same(x, x * (1.0 + 2e-6)));
    assert!(same(f64::NAN, f64::NAN) && !same(0.0, f64::NAN));
}
