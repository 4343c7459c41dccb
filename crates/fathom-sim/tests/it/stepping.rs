//! A run stepped from outside: left alone it is exactly the run `fathom run` makes (every
//! logged sample and the metrics, bit for bit); a plane command set between steps changes
//! the trajectory, and a vehicle command channel (the propeller) can be driven too.

use fathom_model::Plane;
use fathom_sim::{MemoryRecorder, Plan, Recorder, Run};

use crate::{run, scene_file};

fn bits(mem: &MemoryRecorder) -> Vec<u64> {
    let mut v = Vec::new();
    for (_, s) in &mem.samples {
        v.push(s.t.to_bits());
        for p in [s.steering, s.diving].into_iter().flatten() {
            v.extend(
                p.x.iter()
                    .chain(&p.x_d)
                    .chain(&[p.u, p.e])
                    .map(|f| f.to_bits()),
            );
        }
        if let Some(vs) = s.vehicle {
            v.extend(vs.eta.iter().chain(&vs.nu).map(|f| f.to_bits()));
        }
    }
    v
}

fn demo(duration: f64) -> Plan {
    let mut scene = scene_file("scenes/demo.toml");
    scene.simulation.duration = duration;
    Plan::resolve(&scene).expect("plan")
}

#[test]
fn stepping_without_overrides_is_the_run_bit_for_bit() {
    let sc = demo(30.0);
    let (outcome, reference) = run(&sc.scene);
    let mut mem = MemoryRecorder::default();
    let mut stepped = Run::new(&sc, 0).expect("run");
    let mut steps = 0;
    while !stepped.is_done() {
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut mem];
        stepped.step(&mut recs).expect("step");
        steps += 1;
    }
    assert_eq!(
        steps,
        stepped.total_steps() + 1,
        "one call per step plus the final sample"
    );
    assert_eq!(
        bits(&mem),
        bits(&reference),
        "samples differ from fathom_sim::run"
    );
    let got = serde_json::to_string(&stepped.finish().metrics).expect("json");
    let want = serde_json::to_string(&outcome.metrics[0]).expect("json");
    assert_eq!(got, want);
}

#[test]
fn overriding_a_plane_command_changes_the_trajectory() {
    let sc = demo(20.0);
    let mut free = Run::new(&sc, 0).expect("run");
    let mut driven = Run::new(&sc, 0).expect("run");
    while !free.is_done() {
        free.step(&mut []).expect("step");
        // Rudder held at +0.2 rad: the NPS AUV II turns to port (psi decreases).
        driven
            .set_plane_command(Plane::Steering, 0.2)
            .expect("a steering loop");
        driven.step(&mut []).expect("step");
    }
    let psi = |r: &Run| r.plane_state(Plane::Steering).expect("steering")[2];
    let applied = driven.plane(Plane::Steering).expect("steering").u;
    assert!((applied - 0.2).abs() < 1e-15, "applied rudder {applied}");
    assert!(
        psi(&driven) < psi(&free) - 0.5,
        "driven psi {} vs free {}",
        psi(&driven),
        psi(&free)
    );
    // The command is held only for the step it was set for: the same state and time.
    assert_eq!(free.step_index(), driven.step_index());
}

#[test]
fn a_vehicle_command_channel_can_be_driven_between_steps() {
    let sc = demo(20.0);
    let mut run = Run::new(&sc, 0).expect("run");
    assert_eq!(run.state_names()[16], "n_p_rpm");
    let err = run
        .set_command("no_such_channel", 0.0)
        .expect_err("no such channel");
    assert!(
        err.to_string().contains("n_com_rpm"),
        "the error lists the channels: {err}"
    );
    let n0 = run.state()[16];
    while !run.is_done() {
        run.set_command("n_com_rpm", 0.5 * n0).expect("a channel");
        run.step(&mut []).expect("step");
    }
    let n = run.state()[16];
    assert!(
        (n - 0.5 * n0).abs() < 1.0,
        "propeller {n} rpm, commanded {}",
        0.5 * n0
    );
    assert!(
        run.state()[0] < 1.0,
        "the vehicle slows down: u = {}",
        run.state()[0]
    );
}

#[test]
fn a_scene_schedules_the_propeller_and_refuses_a_channel_a_controller_drives() {
    use fathom_scene::Schedule;
    let mut scene = scene_file("scenes/missions/npsauv_openloop.toml");
    let (free, free_mem) = run(&scene);
    // Propeller command from 1000 rpm down to 500 rpm at t = 30 s (zero-order hold).
    scene.controllers[0].schedule.insert(
        "n_com_rpm".into(),
        Schedule {
            times: vec![0.0, 30.0],
            values: vec![1000.0, 500.0],
        },
    );
    let (slowed, slowed_mem) = run(&scene);
    assert!(free.failures.is_empty() && slowed.failures.is_empty());
    let u_at = |mem: &MemoryRecorder, t: f64| {
        let (_, s) = mem
            .samples
            .iter()
            .find(|(_, s)| (s.t - t).abs() < 1e-9)
            .expect("a sample at t");
        s.vehicle.expect("pose").nu[0]
    };
    assert_eq!(
        u_at(&free_mem, 30.0).to_bits(),
        u_at(&slowed_mem, 30.0).to_bits()
    );
    let (u_free, u_slow) = (u_at(&free_mem, 60.0), u_at(&slowed_mem, 60.0));
    assert!(
        u_slow < u_free - 0.2,
        "u = {u_slow} m/s with the propeller at 500 rpm, {u_free} without"
    );

    scene.controllers[0].schedule.insert(
        "delta_r_com".into(),
        Schedule {
            times: vec![0.0],
            values: vec![0.1],
        },
    );
    let err = Plan::resolve(&scene).expect_err("the rudder is the steering controller's");
    assert!(
        err.to_string()
            .contains("controller[0].schedule.delta_r_com"),
        "{err}"
    );
    scene.controllers[0].schedule.remove("delta_r_com");
    scene.controllers[0].schedule.insert(
        "n_rpm".into(),
        Schedule {
            times: vec![0.0],
            values: vec![1.0],
        },
    );
    let err = Plan::resolve(&scene).expect_err("no such channel");
    assert!(
        err.to_string().contains("no command channel `n_rpm`"),
        "{err}"
    );
}

/// `regress::x_d_logged_one_control_period_ahead`: the CSV paired `x_d(t + T)` with `x(t)`
/// (the prefilter's state after it stepped), so a tracking error computed from the CSV was
/// not the one in the metrics. Now the RMS of `z - z_d` and `psi - psi_d` over the CSV rows
/// is the metrics' `rms_error_settled` (settling window 0, logging at the control rate).
#[test]
fn the_tracking_error_recomputed_from_the_csv_is_the_metrics_one() {
    let mut scene = scene_file("scenes/demo.toml");
    scene.simulation.duration = 60.0;
    scene.output.settle = 0.0;
    let sc = Plan::resolve(&scene).expect("plan");
    assert!(
        (sc.scene.simulation.control_period() * sc.scene.output.log_rate - 1.0).abs() < 1e-12,
        "this test logs every control instant"
    );
    let mut csv = fathom_sim::CsvRecorder::new(Vec::new());
    let outcome = {
        let mut recs: Vec<&mut dyn Recorder> = vec![&mut csv];
        fathom_sim::run(
            &sc,
            &mut recs,
            &std::sync::atomic::AtomicBool::new(false),
            &mut |_, _| {},
        )
        .expect("run")
    };
    let text = String::from_utf8(csv.into_inner()).expect("utf8");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .skip(1)
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name) - 1;
    for (plane, y, y_d) in [
        (Plane::Diving, "diving_z", "diving_z_d"),
        (Plane::Steering, "steering_psi", "steering_psi_d"),
    ] {
        let (i, j) = (col(y), col(y_d));
        let sum: f64 = rows.iter().map(|r| (r[i] - r[j]).powi(2)).sum();
        let from_csv = (sum / rows.len() as f64).sqrt();
        let metric = outcome.metrics[0]
            .plane(plane)
            .expect("plane")
            .rms_error_settled;
        assert!(
            (from_csv - metric).abs() <= 1e-12 * metric.abs(),
            "{plane}: RMS from the CSV {from_csv}, metrics {metric}"
        );
    }
}
