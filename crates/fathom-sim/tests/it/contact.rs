//! Contact physics (`on_collision = "respond"`): resting, rebound, friction, energy and
//! convergence, on the flat and gridded seabed and on every obstacle shape. The vehicle is
//! the BlueROV2 Heavy of `vehicles/bluerov2_heavy.toml` (a box hull; its model handles zero
//! and negative surge), made heavier than its buoyancy with a lighter water where a test
//! presses it down.

use fathom_model::AnyVehicle;
use fathom_model::BuiltIn;
use fathom_sim::contact::ContactSample;
use fathom_sim::{Plan, Run, SimError};

/// The BlueROV2 from `z0` at surge `u0`, no thrust, in water of density `rho`, for
/// `duration` s at the step `h`, with `world` (TOML of the `[world]` table's content).
fn rov(rho: f64, z0: f64, u0: f64, duration: f64, h: f64, world: &str) -> Plan {
    Plan::resolve(&rov_scene(rho, z0, u0, duration, h, world)).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene of [`rov`].
fn rov_scene(
    rho: f64,
    z0: f64,
    u0: f64,
    duration: f64,
    h: f64,
    world: &str,
) -> fathom_scene::Scene {
    fathom_fixtures::rov_free(rho, z0, u0, duration, h, fathom_fixtures::world(world))
}

/// The BlueROV2 box: half length and half height (m), from the vehicle file.
const HALF_LENGTH: f64 = 0.457 / 2.0;
const HALF_HEIGHT: f64 = 0.254 / 2.0;

/// Every step's state and contact sample.
struct Trace {
    t: Vec<f64>,
    x: Vec<Vec<f64>>,
    contact: Vec<ContactSample>,
    failure: Option<String>,
}

fn trace(sc: &Plan, mut each: impl FnMut(&mut Run)) -> Trace {
    let mut run = Run::new(sc, 0).expect("run");
    let mut tr = Trace {
        t: Vec::new(),
        x: Vec::new(),
        contact: Vec::new(),
        failure: None,
    };
    while !run.is_done() {
        each(&mut run);
        run.step(&mut []).expect("step");
        tr.t.push(run.t());
        tr.x.push(run.state().to_vec());
        tr.contact
            .push(run.sample().contact.expect("a responding world"));
    }
    tr.failure = run.failure().map(|f| format!("{f}: {}", chain(f)));
    tr
}

fn chain(e: &SimError) -> String {
    let mut out = String::new();
    let mut c = std::error::Error::source(e);
    while let Some(s) = c {
        out.push_str(&s.to_string());
        c = s.source();
    }
    out
}

/// Net weight W - B (N) and the stiffness per contact point (N/m) of the default law.
fn weight_and_stiffness(sc: &Plan) -> (f64, f64) {
    let mp = sc.vehicle.mass_properties();
    (mp.mass * mp.g - mp.buoyancy, mp.mass * mp.g / 0.01)
}

fn speed(x: &[f64]) -> f64 {
    (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
}

/// Pressed onto `world` by its net weight, it settles: at rest (< 1e-4 m/s), sunk in by the
/// law's prediction for that force on the 9 contact points of its flat bottom, and never
/// more than 5 cm below the surface on the way.
fn settles_on(world: &str) {
    let sc = rov(900.0, 4.8, 0.0, 30.0, 0.01, world);
    let (net, k) = weight_and_stiffness(&sc);
    assert!(net > 10.0, "pressed down by {net} N");
    let tr = trace(&sc, |_| {});
    let bottom = |x: &[f64]| x[8] + HALF_HEIGHT - 5.0;
    let deepest = tr.x.iter().map(|x| bottom(x)).fold(f64::MIN, f64::max);
    assert!(
        deepest < 0.05,
        "sank {deepest} m into the seabed on the way"
    );
    let last = tr.x.last().expect("steps");
    assert!(speed(last) < 1e-4, "still moving at {} m/s", speed(last));
    let predicted = net / (9.0 * k);
    let sunk = bottom(last);
    assert!(
        (sunk - predicted).abs() < 0.01 * predicted,
        "resting penetration {sunk} m, the law predicts {predicted} m"
    );
    // The contact carries the net weight, straight up in body axes.
    let c = tr.contact.last().expect("contact");
    assert!((c.wrench[2] + net).abs() < 1e-6 * net, "{:?}", c.wrench);
    // No jitter: over the last 10 s the depth moves by less than a micrometre.
    let n = tr.x.len();
    let zs: Vec<f64> = tr.x[n - 1000..].iter().map(|x| x[8]).collect();
    let spread =
        zs.iter().fold(f64::MIN, |a, &b| a.max(b)) - zs.iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(spread < 1e-6, "depth wanders by {spread} m at rest");
}

#[test]
fn a_heavy_vehicle_comes_to_rest_on_the_flat_seabed() {
    settles_on("seabed = { depth = 5.0 }");
}

#[test]
fn a_heavy_vehicle_comes_to_rest_on_the_grid_seabed() {
    settles_on(FLAT_GRID);
}

/// The BlueROV2's top speed ahead (m/s): its four vectored thrusters at 40 N each give
/// 4 x 40 cos 45 deg = 113 N, balanced by X_u u + X_uu u^2 (von Benzon et al.).
fn top_speed() -> f64 {
    let thrust = 4.0 * 40.0 * std::f64::consts::FRAC_1_SQRT_2;
    let (a, b) = (141.0, 13.7);
    (-b + (b * b + 4.0 * a * thrust).sqrt()) / (2.0 * a)
}

/// An obstacle ahead whose near surface is at x = 0.2335 m, 5 mm before the nose (at
/// 0.2285), stiff (1e7 N/m per point: the contact lasts about 1.5 ms, so drag takes little
/// of the impact) with restitution `e`.
fn obstacle_ahead(shape: &str, restitution: f64) -> String {
    let near = HALF_LENGTH + 0.005;
    let (centre, keys) = match shape {
        "box" => (
            near + 0.1,
            "shape = \"box\"\nhalf_extents = [0.1, 2.0, 2.0]",
        ),
        "sphere" => (near + 0.5, "shape = \"sphere\"\nradius = 0.5"),
        "cylinder" => (
            near + 0.5,
            "shape = \"cylinder\"\nradius = 0.5\nhalf_height = 2.0",
        ),
        "capsule" => (
            near + 0.5,
            "shape = \"capsule\"\nradius = 0.5\nhalf_height = 2.0",
        ),
        other => panic!("{other}"),
    };
    format!(
        "contact = {{ stiffness = 1e7, restitution = {restitution} }}\n[[world.obstacle]]\nname = \"{shape}\"\nposition = [{centre}, 0.0, 3.0]\n{keys}\n"
    )
}

/// Surge just before the impact and just after it (the first step with the vehicle
/// moving back and no point touching), and the deepest the nose went in at a step's end.
fn rebound(shape: &str, e: f64, h: f64) -> (f64, f64, f64) {
    let neutral = 13.5 / 0.0134; // rho with B = W: no sinking during the test
    let sc = rov(neutral, 3.0, top_speed(), 0.1, h, &obstacle_ahead(shape, e));
    let tr = trace(&sc, |_| {});
    assert!(tr.failure.is_none(), "{:?}", tr.failure);
    let back =
        tr.x.iter()
            .zip(&tr.contact)
            .position(|(x, c)| x[0] < 0.0 && c.points.is_empty())
            .expect("it rebounds");
    let hit = tr.x[..back]
        .iter()
        .zip(&tr.contact)
        .rposition(|(x, c)| x[0] > 0.0 && c.points.is_empty())
        .expect("it arrives");
    let near = HALF_LENGTH + 0.005;
    let deepest = tr.x[..back]
        .iter()
        .map(|x| x[6] + HALF_LENGTH - near)
        .fold(f64::MIN, f64::max);
    (tr.x[hit][0], tr.x[back][0], deepest)
}

#[test]
fn head_on_at_top_speed_it_rebounds_at_e_v_and_never_passes_through() {
    for shape in ["box", "sphere", "cylinder", "capsule"] {
        for e in [0.5, 0.8] {
            let (v_in, v_out, deepest) = rebound(shape, e, 0.001);
            assert!(v_in > 0.95 * top_speed(), "{shape}: arrived at {v_in} m/s");
            let ratio = -v_out / v_in;
            assert!(
                (ratio - e).abs() < 0.1 * e,
                "{shape}, e = {e}: rebound {v_out} m/s from {v_in} m/s (ratio {ratio})"
            );
            // Bounded as a linear spring of one struck point would bound it:
            // v sqrt(m_eff / k), m_eff = m - X_udot, k = 1e7 N/m.
            let bound = v_in * ((13.5 + 6.36) / 1e7f64).sqrt();
            assert!(
                deepest < bound,
                "{shape}: nose {deepest} m in, bound {bound} m"
            );
        }
    }
}

#[test]
fn halving_the_step_changes_the_rebound_by_less_than_two_percent() {
    for shape in ["box", "sphere"] {
        let (_, coarse, _) = rebound(shape, 0.5, 0.002);
        let (_, fine, _) = rebound(shape, 0.5, 0.001);
        assert!(
            (coarse - fine).abs() < 0.02 * fine.abs(),
            "{shape}: {coarse} m/s at 0.002 s, {fine} m/s at 0.001 s"
        );
    }
}

/// A flat grid seabed at 5 m, wide enough for the tests' travel.
const FLAT_GRID: &str = "seabed = { depths = [[5.0, 5.0, 5.0], [5.0, 5.0, 5.0], [5.0, 5.0, 5.0]], x0 = -20.0, y0 = -20.0, dx = 20.0, dy = 20.0 }";

#[test]
fn sliding_under_thrust_friction_is_coulomb() {
    slides_with_coulomb_friction("seabed = { depth = 5.0 }");
    slides_with_coulomb_friction(FLAT_GRID);
}

fn slides_with_coulomb_friction(seabed: &str) {
    let world = format!("{seabed}\ncontact = {{ friction = 0.4 }}");
    let sc = rov(900.0, 4.85, 0.0, 20.0, 0.01, &world);
    let AnyVehicle::File(v) = &sc.vehicle else {
        panic!("a file vehicle");
    };
    // 40 N ahead through the allocation: more than mu (W - B) = 0.4 x 14 N, so it slides.
    let tau = nalgebra::Vector6::new(40.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (commands, _) = v.allocate_wrench(&tau).expect("an allocation");
    let tr = trace(&sc, |run| {
        for (i, c) in commands.iter().enumerate() {
            run.set_command(&format!("c_{}", i + 1), *c)
                .expect("a thruster channel");
        }
    });
    let mut checked = 0;
    for (x, c) in tr.x.iter().zip(&tr.contact) {
        // Sliding (well above the 0.01 m/s slip speed) and pressed (the normal force up).
        if x[0] > 0.1 && c.wrench[2] < -1.0 {
            let ratio = -c.wrench[0] / -c.wrench[2];
            assert!(
                (ratio - 0.4).abs() < 0.05 * 0.4,
                "friction/normal {ratio} at u = {}",
                x[0]
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "slid for {checked} steps");
}

/// Kinetic energy with added mass, 1/2 nu^T M nu, plus the potential of weight and
/// buoyancy: -W z_g + B z_b in NED (z down), the CB 1 cm above the CG (the vehicle file).
fn energy(sc: &Plan, x: &[f64]) -> f64 {
    let AnyVehicle::File(v) = &sc.vehicle else {
        panic!("a file vehicle");
    };
    let m = fathom_model::Vehicle::mass_matrix(v);
    let nu = nalgebra::Vector6::from_column_slice(&x[..6]);
    let kinetic = 0.5 * (nu.transpose() * m * nu)[0];
    let mp = v.mass_properties();
    let (phi, theta) = (x[9], x[10]);
    let z_b = x[8] - 0.01 * theta.cos() * phi.cos();
    -mp.mass * mp.g * x[8] + mp.buoyancy * z_b + kinetic
}

#[test]
fn without_thrust_energy_never_increases_across_a_contact() {
    // Sinking onto the seabed while moving ahead (it slides, then stops), and striking a
    // wall (neutrally buoyant): the energy at each step without a point touching is at
    // most what it was at the last such step (across a contact, and outside one where only
    // drag acts).
    let neutral = 13.5 / 0.0134;
    let mut cases = vec![
        rov(900.0, 4.8, 0.4, 10.0, 0.01, "seabed = { depth = 5.0 }"),
        rov(900.0, 4.8, 0.4, 10.0, 0.01, FLAT_GRID),
    ];
    for shape in ["box", "sphere", "cylinder", "capsule"] {
        cases.push(rov(
            neutral,
            3.0,
            top_speed(),
            0.2,
            0.001,
            &obstacle_ahead(shape, 0.8),
        ));
    }
    for sc in &cases {
        let tr = trace(sc, |_| {});
        let mut last: Option<f64> = None;
        let mut free_steps = 0;
        for (k, (x, c)) in tr.x.iter().zip(&tr.contact).enumerate() {
            if !c.points.is_empty() {
                continue;
            }
            let e = energy(sc, x);
            if let Some(before) = last {
                assert!(
                    e <= before + 1e-9 * before.abs().max(1.0),
                    "energy rose from {before} J to {e} J at t = {}",
                    tr.t[k]
                );
            }
            last = Some(e);
            free_steps += 1;
        }
        assert!(free_steps > 10);
        // And it did touch.
        let first = energy(sc, &tr.x[0]);
        assert!(last.unwrap_or(first) < first);
    }
}

#[test]
fn a_contact_that_stops_the_nps_auv_ends_the_run_at_its_surge_limit() {
    // NPS AUV II's model holds for u > 0 only (MSS npsauv.m): nose first into a wall, it
    // stops with the model's message, not a NaN.
    let mut scene = fathom_fixtures::nps_fixed_fins(0.0, 30.0, 20.0);
    scene.world = Some(fathom_fixtures::world(
        "contact = { stiffness = 1e6 }\n[[world.obstacle]]\nname = \"wall\"\nposition = [10.0, 0.0, 20.0]\nshape = \"box\"\nhalf_extents = [0.5, 10.0, 10.0]\n",
    ));
    let (outcome, mem) = crate::run(&scene);
    let failure = outcome.failures.first().expect("the run stops").to_string();
    let source = std::error::Error::source(&outcome.failures[0])
        .map(|s| s.to_string())
        .unwrap_or_default();
    assert!(failure.contains("failed at t ="), "{failure}");
    assert!(
        source.contains("outside the model's validity (u > 0"),
        "{source}"
    );
    // What was simulated is kept, with the event that says why it stopped.
    assert!(mem.samples.len() > 10);
    assert!(
        mem.events
            .iter()
            .any(|(_, _, m)| m.contains("outside the model's validity") || m.contains("failed"))
    );
}

#[test]
fn a_stiffness_too_high_for_the_step_names_the_largest() {
    // The 13.5 kg BlueROV2 at 0.01 s: 1e6 N/m per point is resolved by substeps, 1e9 is not.
    let stiff = |k: f64| {
        let world = format!("contact = {{ stiffness = {k:e} }}\nseabed = {{ depth = 30.0 }}");
        Plan::resolve(&rov_scene(1000.0, 3.0, 0.0, 1.0, 0.01, &world))
    };
    assert!(stiff(1e6).is_ok());
    let Err(SimError::Scene { key, message }) = stiff(1e9) else {
        panic!("a scene error");
    };
    assert_eq!(key, "world.contact.stiffness");
    assert!(
        message.contains("too high for the step") && message.contains("at most"),
        "{message}"
    );
}
