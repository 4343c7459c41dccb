//! What the world costs per integration step (`cargo bench -p fathom-sim --bench world`):
//! pose sync, the contact check and three rays (an altimeter and a two-beam sonar, all due
//! every step); and a step in contact: the BlueROV2 resting on the seabed, its contact
//! wrench alone and whole runner steps (each divided into substeps while in contact).
//! Figures: `docs/PERFORMANCE.md`.

#![allow(missing_docs, reason = "criterion macros")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fathom_sim::hull::{HullProfile, HullShape};
use fathom_sim::world::World;

/// The world around the NPS AUV II: `SEABED`, a wall ahead, a rock off to the side, an
/// altimeter and a two-beam sonar due every step.
const WORLD: &str = r#"
SEABED
[[world.obstacle]]
name = "wall"
shape = "box"
position = [200.0, 0.0, 20.0]
half_extents = [1.0, 20.0, 10.0]
[[world.obstacle]]
name = "rock"
shape = "sphere"
position = [60.0, 40.0, 30.0]
radius = 4.0
[[world.sensor]]
name = "altimeter"
kind = "altimeter"
max_range = 100.0
rate = 100.0
[[world.sensor]]
name = "sonar"
kind = "sonar"
beams = 2
fov_deg = 30.0
max_range = 50.0
rate = 100.0
"#;

fn world(seabed: &str) -> World {
    let spec = fathom_fixtures::world(&WORLD.replace("SEABED", seabed));
    World::new(&spec, vec![HullProfile::nps_auv2(5.3, 0.53).shape()]).expect("world")
}

fn step(w: &mut World, k: &mut u64, depth: f64) {
    let t = *k as f64 * 0.01;
    *k += 1;
    // Cruising north at 1.2 m/s, slightly pitched and rolling.
    let eta = [1.2 * t % 100.0, 0.3, depth, 0.02, -0.05, 0.01];
    w.set_pose(black_box(&eta));
    black_box(w.contacts(t));
    black_box(w.scan(t));
}

fn benches(c: &mut Criterion) {
    let grid = {
        let rows: Vec<String> = (0..41)
            .map(|i| {
                let row: Vec<String> = (0..41)
                    .map(|j| {
                        format!(
                            "{:.2}",
                            60.0 + 5.0 * ((i as f64) * 0.3).sin() * ((j as f64) * 0.2).cos()
                        )
                    })
                    .collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        format!(
            "seabed = {{ x0 = -100.0, y0 = -100.0, dx = 5.0, dy = 5.0, depths = [{}] }}",
            rows.join(", ")
        )
    };
    let mut g = c.benchmark_group("world_step");
    for (name, seabed, depth) in [
        (
            "flat_seabed_far",
            "seabed = { depth = 100.0 }".to_owned(),
            20.0,
        ),
        ("grid_seabed_far", grid.clone(), 20.0),
        ("grid_seabed_close", grid, 53.0),
    ] {
        let mut w = world(&seabed);
        let mut k = 0;
        g.bench_function(name, |b| b.iter(|| step(&mut w, &mut k, depth)));
    }
    g.finish();
}

/// The BlueROV2 (vehicle file) resting on a flat seabed, pressed by its net weight.
fn resting() -> fathom_scene::Scene {
    let seabed = fathom_fixtures::world("seabed = { depth = 5.0 }");
    fathom_fixtures::rov_free(900.0, 4.8731, 0.0, 1000.0, 0.01, seabed)
}

fn contact_benches(c: &mut Criterion) {
    use fathom_sim::hull::HullParts;
    let scene = resting();
    let sc = fathom_sim::Plan::resolve(&scene).expect("plan");
    let mut run = fathom_sim::Run::new(&sc, 0).expect("run");
    // Settle first, so every step below is in resting contact.
    while run.t() < 20.0 {
        run.step(&mut []).expect("step");
    }
    let mut world =
        World::new(scene.world.as_ref().expect("world"), sc.hull.parts()).expect("world");
    let mp = sc.vehicle.mass_properties();
    world
        .respond(sc.hull.contact_points(), mp.mass, mp.g, 0.01)
        .expect("respond");
    let response = world.response().expect("response");
    let x = run.state().to_vec();
    println!(
        "contact: {} points, {} substeps per 0.01 s step in contact; wrench at rest {:?}",
        sc.hull.contact_points().len(),
        response.substeps,
        response.wrench(&x)
    );
    let mut g = c.benchmark_group("contact");
    g.bench_function("wrench_resting", |b| {
        b.iter(|| black_box(response.wrench(black_box(&x))))
    });
    g.bench_function("run_step_resting", |b| {
        b.iter(|| run.step(&mut []).expect("step"))
    });
    g.finish();
}

criterion_group!(world_bench, benches, contact_benches);
criterion_main!(world_bench);
