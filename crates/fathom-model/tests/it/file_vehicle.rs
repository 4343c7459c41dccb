//! A vehicle defined in a file: physics a user can check by hand (steady speed, roll
//! frequency, allocation), and the Otter written as a file equal to its Rust port.

use fathom_model::integrators::rk4_step;
use fathom_model::vehicles::file::{
    AddedMassSpec, BoxSpec, DampingSpec, FileCommand, FileState, FileVehicle, Inertia,
    LinearDamping, QuadraticDamping, RigidBodySpec, VehicleFile,
};
use fathom_model::{Current, ModelError, Otter, Vehicle};
use nalgebra::{Vector3, Vector6};

/// The shipped BlueROV2 Heavy with its buoyancy set equal to its weight.
fn neutral_bluerov() -> VehicleFile {
    let mut spec = VehicleFile::default();
    spec.rigid_body.volume = None;
    spec.rigid_body.buoyancy = Some(spec.rigid_body.mass * spec.g);
    spec
}

fn simulate(v: &FileVehicle, u: &FileCommand, x0: FileState, secs: f64, h: f64) -> Vec<FileState> {
    let mut x = x0;
    let mut out = vec![x];
    let steps = (secs / h).round() as usize;
    for k in 0..steps {
        let mut f = |_t: f64, x: &FileState| v.xdot(x, u, &Current::NONE);
        x = rk4_step::<_, ModelError, _>(&mut f, k as f64 * h, &x, h).expect("valid");
        out.push(x);
    }
    out
}

#[test]
fn steady_surge_speed_is_the_root_of_the_damping_under_a_constant_thrust() {
    let v = FileVehicle::new(neutral_bluerov()).expect("builds");
    let spec = v.spec();
    let (x_u, x_uu) = (spec.damping.linear.X_u, spec.damping.quadratic.X_uu);
    let thrust = 20.0;
    let u = v.commands_for(&Vector6::new(thrust, 0.0, 0.0, 0.0, 0.0, 0.0));
    // X_u u + X_uu u|u| + T = 0 for u > 0.
    let root = (x_u + (x_u * x_u - 4.0 * x_uu * thrust).sqrt()) / (-2.0 * x_uu);
    // The surge time constant at the root, (m - X_udot) / (-X_u - 2 X_uu u): about 0.2 s.
    let tau = (spec.rigid_body.mass - spec.added_mass.X_udot) / (-x_u - 2.0 * x_uu * root);
    let secs = 75.0 * tau; // well past 10 time constants: e^-75 of the start error
    let x = *simulate(&v, &u, FileState::zeros(), secs, 0.005)
        .last()
        .expect("ran");
    assert!(
        (x[0] - root).abs() <= 1e-6 * root,
        "u = {} vs root {root}",
        x[0]
    );
    for k in [1, 2, 3, 4, 5] {
        assert!(x[k].abs() < 1e-9, "pure surge: nu[{k}] = {}", x[k]);
    }
}

#[test]
fn roll_oscillates_at_the_natural_frequency_of_its_metacentric_stiffness() {
    // W = B, CB 1 cm above the CG; linear roll damping only, a small offset.
    let mut spec = neutral_bluerov();
    spec.damping.quadratic.K_pp = 0.0;
    spec.damping.linear.K_p = -0.05;
    let v = FileVehicle::new(spec.clone()).expect("builds");
    let m44 = 0.26 - spec.added_mass.K_pdot;
    let bg_w = 0.01 * spec.rigid_body.mass * spec.g;
    let omega_n = (bg_w / m44).sqrt();
    let zeta = -spec.damping.linear.K_p / (2.0 * (m44 * bg_w).sqrt());
    let omega_d = omega_n * (1.0 - zeta * zeta).sqrt();
    let mut x0 = FileState::zeros();
    x0[9] = 2f64.to_radians();
    let h = 0.001;
    let xs = simulate(&v, &FileCommand::zeros(), x0, 30.0, h);
    // Downward zero crossings of phi, interpolated.
    let mut crossings = Vec::new();
    for (k, w) in xs.windows(2).enumerate() {
        if w[0][9] > 0.0 && w[1][9] <= 0.0 {
            crossings.push((k as f64 + w[0][9] / (w[0][9] - w[1][9])) * h);
        }
    }
    assert!(crossings.len() >= 5, "it oscillates: {crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let measured = 2.0 * std::f64::consts::PI / period;
    assert!(
        (measured - omega_d).abs() <= 0.02 * omega_d,
        "measured {measured} rad/s, natural {omega_d} rad/s"
    );
    // And it decays.
    let last: f64 = xs[xs.len() - 3000..]
        .iter()
        .map(|x| x[9].abs())
        .fold(0.0, f64::max);
    assert!(last < 0.5 * 2f64.to_radians(), "{last}");
}

#[test]
fn a_pure_yaw_moment_turns_the_vehicle_without_surge_or_sway() {
    let v = FileVehicle::new(neutral_bluerov()).expect("builds");
    let n = 2.0;
    let tau = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, n);
    let u = v.commands_for(&tau);
    let x = *simulate(&v, &u, FileState::zeros(), 20.0, 0.005)
        .last()
        .expect("ran");
    assert!(
        x[0].abs() < 1e-9 && x[1].abs() < 1e-9,
        "u = {}, v = {}",
        x[0],
        x[1]
    );
    // Steady yaw rate: N_r r + N_rr r|r| + N = 0.
    let d = &v.spec().damping;
    let (n_r, n_rr) = (d.linear.N_r, d.quadratic.N_rr);
    let root = if n_r == 0.0 {
        (n / -n_rr).sqrt()
    } else {
        (n_r + (n_r * n_r - 4.0 * n_rr * n).sqrt()) / (-2.0 * n_rr)
    };
    assert!((x[5] - root).abs() < 1e-6 * root, "r = {} vs {root}", x[5]);
}

#[test]
fn the_allocation_pseudo_inverse_reproduces_a_wrench_inside_the_limits() {
    let v = FileVehicle::new(VehicleFile::default()).expect("builds");
    assert_eq!(v.allocation().shape(), (6, 8));
    for k in 0..50 {
        let t = k as f64;
        let tau = Vector6::new(
            10.0 * (0.3 * t).sin(),
            8.0 * (0.7 * t).cos(),
            12.0 * (1.1 * t).sin(),
            0.8 * (1.3 * t).cos(),
            0.6 * (0.5 * t).sin(),
            1.5 * (0.9 * t).cos(),
        );
        let u = v.commands_for(&tau);
        assert!(u.iter().all(|c| c.abs() < 1.0), "inside the limits: {u}");
        let got = v.wrench(u.as_slice());
        assert!((got - tau).amax() < 1e-9, "{got} vs {tau}");
    }
}

#[test]
fn the_otter_written_as_a_vehicle_file_has_the_same_mass_and_coriolis_matrices() {
    let otter = Otter::default();
    let (mass, r_g, i_g) = otter.rigid_body();
    let m_a = otter.m_a();
    let d = otter.linear_damping();
    let spec = VehicleFile {
        name: "otter-as-file".into(),
        description: String::new(),
        rho: 1025.0,
        g: 9.81,
        rigid_body: RigidBodySpec {
            mass,
            inertia: Inertia::Full([
                [i_g[(0, 0)], i_g[(0, 1)], i_g[(0, 2)]],
                [i_g[(1, 0)], i_g[(1, 1)], i_g[(1, 2)]],
                [i_g[(2, 0)], i_g[(2, 1)], i_g[(2, 2)]],
            ]),
            cg: [r_g.x, r_g.y, r_g.z],
            cb: [r_g.x, r_g.y, r_g.z],
            buoyancy: Some(mass * 9.81),
            volume: None,
        },
        added_mass: AddedMassSpec {
            X_udot: -m_a[(0, 0)],
            Y_vdot: -m_a[(1, 1)],
            Z_wdot: -m_a[(2, 2)],
            K_pdot: -m_a[(3, 3)],
            M_qdot: -m_a[(4, 4)],
            N_rdot: -m_a[(5, 5)],
            matrix: None,
        },
        damping: DampingSpec {
            linear: LinearDamping {
                X_u: d[0],
                Y_v: d[1],
                Z_w: d[2],
                K_p: d[3],
                M_q: d[4],
                N_r: d[5],
                matrix: None,
            },
            quadratic: QuadraticDamping::default(),
        },
        hull: BoxSpec {
            length: 2.0,
            width: 1.08,
            height: 0.4,
        },
        thrusters: Vec::new(),
        fins: Vec::new(),
        tables: Default::default(),
    };
    let file = FileVehicle::new(spec).expect("builds");
    let scale = otter.mass_matrix().amax();
    assert!((file.mass_matrix() - otter.mass_matrix()).amax() <= 1e-13 * scale);
    for k in 0..20 {
        let t = k as f64;
        let nu = Vector6::new(
            1.5 * t.sin(),
            0.3 * t.cos(),
            0.1,
            0.2 * t.sin(),
            -0.1,
            0.3 * t.cos(),
        );
        let omega = Vector3::new(nu[3], nu[4], nu[5]);
        let a = file.coriolis(&omega, &nu);
        let b = otter.coriolis(&omega, &nu);
        assert!((a - b).amax() <= 1e-13 * scale.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn a_non_finite_wrench_gives_non_finite_commands_not_a_panic() {
    // Found by the scene property test: a NaN wrench reached the table inversion.
    let v = FileVehicle::new(VehicleFile::default()).expect("builds");
    let u = v.commands_for(&Vector6::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, f64::INFINITY));
    assert!(u.iter().take(8).any(|c| !c.is_finite()));
    let x = FileState::zeros();
    assert!(
        v.xdot(&x, &u, &Current::NONE).is_err(),
        "the model names the bad value"
    );
}

#[test]
fn a_fin_lifts_in_proportion_to_its_deflection_and_the_square_of_the_speed() {
    // The BlueROV2 file with a rudder behind the CO: lift along +y at x = -0.5 m.
    let mut text = fathom_model::vehicles::file::BLUEROV2_HEAVY.to_owned();
    text.push_str(
        "\n[[fin]]\nname = \"rudder\"\nposition = [-0.5, 0.0, 0.0]\nlift = [0.0, 2.0, 0.0]\narea = 0.02\ncl_delta = 3.0\nlimit = 0.4\n",
    );
    let spec: VehicleFile = toml::from_str(&text).expect("parses");
    let v = FileVehicle::new(spec).expect("builds");
    assert_eq!(v.actuator_count(), 9);
    let mut x = FileState::zeros();
    x[0] = 1.5;
    let (delta, u_r) = (0.1, 1.5);
    let mut a = [0.0; 12];
    a[8] = delta;
    let tau = v.fin_wrench(&a, u_r);
    let lift = 0.5 * 1000.0 * 0.02 * 3.0 * delta * u_r * u_r;
    assert!((tau[1] - lift).abs() < 1e-12 * lift, "{tau}");
    assert!(
        (tau[5] + 0.5 * lift).abs() < 1e-12 * lift,
        "N = x F_y: {tau}"
    );
    assert!(tau[0].abs() + tau[2].abs() + tau[3].abs() + tau[4].abs() < 1e-15);
    // In xdot: the fin command (slot 9, no lag) changes nu_dot by M^-1 tau.
    let mut u0 = FileCommand::zeros();
    let f0 = v.xdot(&x, &u0, &Current::NONE).expect("valid");
    u0[8] = delta;
    let f1 = v.xdot(&x, &u0, &Current::NONE).expect("valid");
    let dnu = Vector6::from_iterator((0..6).map(|k| f1[k] - f0[k]));
    let m_dnu = v.mass_matrix() * dnu;
    assert!((m_dnu - tau).amax() < 1e-9 * lift, "{m_dnu} vs {tau}");
    // Beyond its limit the fin acts at the limit.
    u0[8] = 1.0;
    let mut out = [0.0; 16];
    fathom_model::BuiltIn::actuators(&v, &x, &u0, &mut out);
    assert!((out[8] - 0.4).abs() < 1e-15, "{}", out[8]);
}

#[test]
fn a_full_quadratic_damping_matrix_equals_its_diagonal_form_when_diagonal() {
    let mut text = fathom_model::vehicles::file::BLUEROV2_HEAVY.to_owned();
    let diag = [-141.0, -217.0, -190.0, -1.19, -0.47, -1.5];
    let rows: Vec<String> = (0..6)
        .map(|r| {
            let row: Vec<String> = (0..6)
                .map(|c| format!("{:?}", if r == c { diag[r] } else { 0.0 }))
                .collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    for line in [
        "X_uu = -141.0",
        "Y_vv = -217.0",
        "Z_ww = -190.0",
        "K_pp = -1.19",
        "M_qq = -0.47",
        "N_rr = -1.5",
    ] {
        assert!(text.contains(line), "{line}");
        text = text.replacen(line, "", 1);
    }
    let both = text.replace(
        "[damping.quadratic]",
        &format!(
            "[damping.quadratic]\nX_uu = -1.0\nmatrix = [{}]",
            rows.join(", ")
        ),
    );
    text = text.replace(
        "[damping.quadratic]",
        &format!("[damping.quadratic]\nmatrix = [{}]", rows.join(", ")),
    );
    let spec: VehicleFile = toml::from_str(&both).expect("parses");
    let err = FileVehicle::new(spec).expect_err("both forms");
    assert!(err.to_string().contains("not both"), "{err}");
    let full: VehicleFile = toml::from_str(&text).expect("parses");
    let a = FileVehicle::new(full).expect("builds");
    let b = FileVehicle::new(VehicleFile::default()).expect("builds");
    let mut x = FileState::zeros();
    x.as_mut_slice()[..6].copy_from_slice(&[0.4, -0.2, 0.1, 0.3, -0.1, 0.2]);
    let u = FileCommand::zeros();
    let (fa, fb) = (
        a.xdot(&x, &u, &Current::NONE).expect("valid"),
        b.xdot(&x, &u, &Current::NONE).expect("valid"),
    );
    assert!((fa - fb).amax() < 1e-12, "{fa} vs {fb}");
    // A matrix that damps in one axis and drives in another is refused at its key.
    let bad = text.replacen("[-141.0,", "[141.0,", 1);
    let spec: VehicleFile = toml::from_str(&bad).expect("parses");
    let err = FileVehicle::new(spec).expect_err("not negative semi-definite");
    assert!(
        err.to_string().contains("damping.quadratic.matrix"),
        "{err}"
    );
}

/// With unequal weights the allocation is MSS's weighted pseudo-inverse
/// (`allocPseudoinverse`, ported as `fathom_model::allocation::pseudoinverse`, with the
/// thrusters' thrust per unit command as `K` = 1 and K's columns as the configuration):
/// the same thrusts within 1e-12 N, the wrench given exactly, at a lower weighted cost than
/// the unweighted allocation's; a weight that is not > 0 is refused at its key.
#[test]
fn weighted_allocation_is_mss_allocpseudoinverse() {
    use nalgebra::DVector;
    let mut spec = VehicleFile::default();
    let weights = [1.0, 4.0, 1.0, 4.0, 2.0, 0.5, 2.0, 0.5];
    for (t, w) in spec.thrusters.iter_mut().zip(weights) {
        t.weight = w;
    }
    let v = FileVehicle::new(spec.clone()).expect("builds");
    let plain = FileVehicle::new(VehicleFile::default()).expect("builds");
    let tau = Vector6::new(12.0, -5.0, 8.0, 0.4, -0.3, 1.2);
    let ours = v.allocate(&tau);
    let mss = fathom_model::allocation::pseudoinverse(
        &[1.0; 8],
        v.allocation(),
        &weights,
        &DVector::from_column_slice(tau.as_slice()),
    )
    .expect("full rank");
    assert!((&ours - &mss).amax() < 1e-12, "{ours} vs MSS {mss}");
    let k = DVector::from_column_slice(tau.as_slice());
    assert!((v.allocation() * &ours - k).amax() < 1e-12);
    // Of the thrusts that give tau, ours cost the least sum w T^2: less than the plain
    // pseudo-inverse's, which give tau as well.
    let cost = |t: &DVector<f64>| t.iter().zip(weights).map(|(t, w)| w * t * t).sum::<f64>();
    let light = plain.allocate(&tau);
    assert!(
        cost(&ours) < cost(&light),
        "{} vs {}",
        cost(&ours),
        cost(&light)
    );
    spec.thrusters[2].weight = 0.0;
    let err = FileVehicle::new(spec).expect_err("a zero weight");
    assert!(err.to_string().contains("thruster[2].weight"), "{err}");
}

/// The allocation says what it cannot give: nothing within the thrusters' limits; beyond
/// them, the wrench asked less `K T` of the saturated commands, and the commands at their
/// limits.
#[test]
fn the_allocation_reports_the_wrench_its_saturated_thrusters_cannot_give() {
    let v = FileVehicle::new(VehicleFile::default()).expect("builds");
    let small = Vector6::new(10.0, -4.0, 6.0, 0.2, -0.1, 1.0);
    let a = v.allocation_for(&small);
    assert!(a.unmet.amax() < 1e-9, "{}", a.unmet);
    let big = Vector6::new(400.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let a = v.allocation_for(&big);
    assert!(
        a.commands
            .iter()
            .take(4)
            .all(|c| (c.abs() - 1.0).abs() < 1e-15),
        "{}",
        a.commands
    );
    assert_eq!(a.unmet, big - v.wrench(a.commands.as_slice()));
    assert!(
        a.unmet[0] > 200.0,
        "most of 400 N is not given: {}",
        a.unmet
    );
}

/// A list of the wrong length in a vehicle file is refused, not cut short (a thruster
/// `position` of four numbers), and two thrusters of one name are refused at the second.
#[test]
fn a_wrong_length_list_or_a_repeated_thruster_name_is_refused() {
    use fathom_model::vehicles::file::BLUEROV2_HEAVY;
    let text = BLUEROV2_HEAVY.replacen("position = [", "position = [0.5, ", 1);
    let err = toml::from_str::<VehicleFile>(&text).expect_err("four numbers");
    assert!(
        err.to_string()
            .contains("expected a list of 3 numbers, got 4"),
        "{err}"
    );
    let mut spec = VehicleFile::default();
    spec.thrusters[3].name = spec.thrusters[1].name.clone();
    let err = FileVehicle::new(spec)
        .expect_err("a repeated name")
        .to_string();
    assert!(
        err.contains("thruster[3].name") && err.contains("thruster[1]"),
        "{err}"
    );
}
