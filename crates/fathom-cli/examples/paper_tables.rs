//! The tables of `docs/PAPER.md`: every paper scene and study run in-process, each table
//! printed as Markdown (three significant digits).
//!
//! Run: `cargo run --release --example paper_tables` (Markdown on stdout), or with
//! `-- --values tests/paper/values.csv` to also write every cell in full precision: the
//! file the test `paper_tables` compares the runs with.

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let tables = fathom_cli::paper::compute(&root.join("scenes/paper"))?;
    for t in &tables {
        println!("{}", fathom_cli::paper::markdown(t));
    }
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, path] = args.as_slice()
        && flag == "--values"
    {
        // Written whole, then renamed: an interrupted run keeps the old file.
        let tmp = format!("{path}.tmp");
        std::fs::write(&tmp, fathom_cli::paper::to_csv(&tables)?)?;
        std::fs::rename(&tmp, path)?;
        eprintln!("wrote {path}");
    }
    // What it shows holds: UDE-SMC tracks the steering sine with the smallest whole-run error
    // of the nominal runs.
    let steering = &tables[0];
    let rms = |set: &str| {
        steering
            .rows
            .iter()
            .find(|(l, _)| l[0] == "nominal" && l[1] == set)
            .map(|(_, v)| v[0])
            .ok_or("no row")
    };
    assert!(
        rms("ude-smc")? < rms("pid")?,
        "UDE-SMC beats PID on the nominal sine"
    );
    Ok(())
}
