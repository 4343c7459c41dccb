//! Integration tests of fathom-model: the MSS reference values, properties of the Fossen
//! building blocks, the integrators, and the MSS corrections.

#![allow(missing_docs, reason = "test helpers")]

mod allocation;
mod corrections;
mod file_vehicle;
mod integrators;
mod linearize;
mod otter;
mod params;
mod properties;
mod reference;
mod waves;

use std::path::PathBuf;

/// The folder of the reference CSV files (`FATHOM_REFERENCE_DIR` overrides it).
pub fn reference_dir() -> PathBuf {
    match std::env::var_os("FATHOM_REFERENCE_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/reference"
        )),
    }
}

/// A CSV file of numbers with a header row.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(name: &str) -> Table {
        let path = reference_dir().join(name);
        let mut rdr = csv::Reader::from_path(&path)
            .unwrap_or_else(|e| panic!("cannot open {}: {e}", path.display()));
        let header = rdr
            .headers()
            .expect("header row")
            .iter()
            .map(str::to_owned)
            .collect();
        let rows = rdr
            .records()
            .map(|r| {
                r.expect("row")
                    .iter()
                    .map(|v| v.parse::<f64>().expect("number"))
                    .collect()
            })
            .collect();
        Table { header, rows }
    }

    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
}

/// The project's acceptance rule: 1e-9 relative, or 1e-12 absolute where the reference is
/// below 1e-3 in size.
pub fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= (1e-9 * want.abs()).max(1e-12)
}
