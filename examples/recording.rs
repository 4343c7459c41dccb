//! Write a Rerun recording of a scene from your own program (feature `rerun`): the REMUS
//! 100 heading and depth mission, 30 s of it, into `out/example.rrd`. Open it with the
//! matching viewer: `pip install rerun-sdk==0.36.3`, then `rerun out/example.rrd`.
//!
//! Run: `cargo run --release --example recording`

use std::sync::atomic::AtomicBool;

use fathom::rerun::RerunRecorder;
use fathom::scene::SceneSource;
use fathom::sim::{Plan, Recorder};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/missions/remus100_heading_depth.toml"
    );
    let mut scene = SceneSource::new(path, std::fs::read_to_string(path)?).parse()?;
    scene.simulation.duration = 30.0;
    let plan = Plan::resolve(&scene)?;

    let out = std::path::Path::new("out/example.rrd");
    std::fs::create_dir_all("out")?;
    let mut rec = RerunRecorder::to_file(out)?;
    let outcome = {
        let mut recorders: Vec<&mut dyn Recorder> = vec![&mut rec];
        fathom::sim::run(
            &plan,
            &mut recorders,
            &AtomicBool::new(false),
            &mut |_, _| {},
        )?
    };
    drop(rec); // flushes and closes the file
    assert!(outcome.failures.is_empty(), "{:?}", outcome.failures);
    let size = std::fs::metadata(out)?.len();
    println!("wrote {} ({size} bytes)", out.display());
    assert!(
        size > 10_000,
        "a recording of 30 s holds the hull, the track and the plots"
    );
    Ok(())
}
