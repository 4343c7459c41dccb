//! The wave spectra against MSS (`tests/reference/wave_spectrum_latest.csv`: all 8 types,
//! 26 parameter sets, 200 frequencies each): every density within 1e-9 relative, the
//! underflowed ends exactly 0; a JONSWAP gamma MSS would replace is refused instead.

use fathom_model::waves::Spectrum;

use crate::Table;

#[test]
fn every_spectrum_equals_mss() {
    let t = Table::read("wave_spectrum_latest.csv");
    let c = |n: &str| t.col(n);
    let mut sets = 0;
    let mut worst: f64 = 0.0;
    for chunk in t.rows.chunk_by(|a, b| a[..4] == b[..4]) {
        let r0 = &chunk[0];
        let kind = r0[c("type")];
        let s = Spectrum::from_mss(kind, [r0[c("p1")], r0[c("p2")], r0[c("p3")]]).expect("1..8");
        let w: Vec<f64> = chunk.iter().map(|r| r[c("w")]).collect();
        let got = s.density(&w).expect("a valid spectrum");
        for (r, g) in chunk.iter().zip(&got) {
            let want = r[c("S")];
            if want == 0.0 {
                assert_eq!(
                    g.to_bits(),
                    0f64.to_bits(),
                    "type {kind}: S underflows to 0 at w = {}",
                    r[c("w")]
                );
                continue;
            }
            let rel = ((g - want) / want).abs();
            worst = worst.max(rel);
            assert!(
                rel <= 1e-9,
                "type {kind} at w = {}: {g:e} vs MSS {want:e}",
                r[c("w")]
            );
        }
        sets += 1;
    }
    assert_eq!(sets, 26);
    assert!(worst <= 1e-9);
}

#[test]
fn a_gamma_mss_would_replace_is_refused() {
    let s = Spectrum::Jonswap {
        hs: 2.0,
        w0: 0.9,
        gamma: Some(8.0),
    };
    let err = s.density(&[0.5, 1.0]).expect_err("gamma 8");
    assert_eq!(err.name, "gamma");
    let negative = Spectrum::IttcTz { hs: -1.0, tz: 8.0 };
    assert!(negative.density(&[1.0]).is_err());
}

/// MSS's directional seas (`tests/reference/wave_directional_latest.csv`: 'Modified PM'
/// without spreading, JONSWAP over 12 directions, Torsethaugen over 16), from the uniform
/// draws MSS made: frequencies, directions, spectrum, spreading and amplitudes within 1e-9.
#[test]
fn every_directional_sea_equals_mss() {
    use fathom_model::waves::{SeaSpectrum, directional};
    let t = Table::read("wave_directional_latest.csv");
    let c = |n: &str| t.col(n);
    let mut cases = 0;
    for rows in t
        .rows
        .chunk_by(|a, b| a[c("case")].to_bits() == b[c("case")].to_bits())
    {
        let r0 = &rows[0];
        let spectrum = match r0[c("spectrum")] as u8 {
            1 => SeaSpectrum::ModifiedPm,
            2 => SeaSpectrum::Jonswap {
                gamma: Some(r0[c("gamma")]),
            },
            _ => SeaSpectrum::Torsethaugen,
        };
        let n = r0[c("numFreqIntervals")] as usize;
        let spread = r0[c("spreadingFlag")] > 0.5;
        let n_mu = r0[c("numDirections")] as usize;
        // MSS's draws: the directions' (row i = 1 of each j) first, then the frequencies'.
        let mut draws: Vec<f64> = Vec::new();
        if spread {
            draws.extend(rows[..n_mu].iter().map(|r| r[c("u_mu")]));
        }
        draws.extend(rows.iter().step_by(n_mu).map(|r| r[c("u_omega")]));
        let mut next = draws.into_iter();
        let sea = directional(
            spectrum,
            r0[c("Hs")],
            r0[c("w0")],
            n,
            r0[c("omegaMax")],
            spread.then_some(n_mu),
            || next.next().expect("a draw"),
        )
        .expect("a sea");
        for r in rows {
            let (i, j) = (r[c("i")] as usize - 1, r[c("j")] as usize - 1);
            for (name, got) in [
                ("Omega", sea.omega[i]),
                ("mu", sea.mu[j]),
                ("S", sea.s[i]),
                ("M", sea.m[j]),
                ("S_M", sea.s_m[i][j]),
                ("Amp", sea.amp[i][j]),
            ] {
                let want = r[c(name)];
                let tol = 1e-9 * want.abs().max(1e-300);
                assert!(
                    (got - want).abs() <= tol,
                    "case {cases}: {name}[{i}, {j}] = {got:e}, MSS {want:e}"
                );
            }
        }
        cases += 1;
    }
    assert_eq!(cases, 3);
}

/// A xorshift64* stream of uniform numbers in [0, 1) from `state`: any seeded source will do.
fn uniform(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A sea drawn from a JONSWAP spectrum (Hs 2 m) is that sea: the significant wave height
/// estimated from 3 h of its elevation, 4 sigma, is within 5 % of the spectrum's.
#[test]
fn the_elevation_of_a_drawn_sea_has_the_spectrums_significant_height() {
    use fathom_model::waves::{Sea, SeaSpectrum, directional};
    let mut uniform = uniform(0x9E37_79B9_7F4A_7C15);
    let hs = 2.0;
    let drawn = directional(
        SeaSpectrum::Jonswap { gamma: Some(3.3) },
        hs,
        0.8,
        200,
        3.0,
        Some(10),
        &mut uniform,
    )
    .expect("a sea");
    let sea = Sea::new(&drawn, 0.3, &mut uniform);
    assert_eq!(sea.len(), 2000);
    let record: Vec<f64> = (0..21_600)
        .map(|k| sea.elevation(10.0, -5.0, 0.5 * k as f64))
        .collect();
    let mean = record.iter().sum::<f64>() / record.len() as f64;
    let var = record.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / record.len() as f64;
    let hs_est = 4.0 * var.sqrt();
    assert!(
        (hs_est - hs).abs() / hs < 0.05,
        "Hs from 3 h of elevation: {hs_est} m, spectrum's {hs} m"
    );
}

/// MSS's spheroid RAO tables (`tests/reference/spheroid_rao.csv`, fathom's own driver
/// `gen/gen_wave_force_rao.m`: three spheroids, every 9th frequency, all 36 headings):
/// frequencies and headings bit for bit, each load within 1e-12 of its table's largest.
#[test]
fn every_spheroid_rao_equals_mss() {
    use fathom_model::waves::Spheroid;
    let t = Table::read("spheroid_rao.csv");
    let c = |n: &str| t.col(n);
    let mut cases = 0;
    for rows in t.rows.chunk_by(|a, b| a[0].to_bits() == b[0].to_bits()) {
        let r0 = &rows[0];
        let s = Spheroid::new(r0[c("a")], r0[c("b")]).expect("a spheroid");
        let table = s.rao_table(r0[c("zn")]).expect("submerged");
        for r in rows {
            let (i, j) = (r[c("i")] as usize - 1, r[c("j")] as usize - 1);
            assert_eq!(table.omega[i].to_bits(), r[c("w")].to_bits(), "w[{i}]");
            assert_eq!(table.headings[j].to_bits(), r[c("heading")].to_bits());
            for dof in 0..6 {
                let want = r[c(&format!("Re_{}", dof + 1))];
                let scale = table.re[2][0][0];
                let got = table.re[dof][i][j];
                assert!(
                    (got - want).abs() <= 1e-12 * scale,
                    "case {cases}, dof {dof}, i {i}, j {j}: {got:e} vs MSS {want:e}"
                );
            }
        }
        cases += 1;
    }
    assert_eq!(cases, 3);
    let s = Spheroid::new(1.0, 0.1).expect("a spheroid");
    assert!(
        s.rao_table(0.0).is_err(),
        "a spheroid at the surface is refused"
    );
    assert!(
        Spheroid::new(-1.0, 0.1).is_err(),
        "a negative half-length is refused"
    );
}

/// MSS's wave loads through those tables (`tests/reference/wave_force_rao.csv` with
/// `wave_force_rao_params.csv`: JONSWAP on a REMUS 100 spheroid without spreading,
/// Modified PM over 12 directions on the NPS AUV II's with the table cut at 3 rad/s, and
/// Torsethaugen over 8 on MSS's example spheroid at rest; 201 steps each, the heading
/// turning so that the relative direction sweeps the table and its extrapolated end):
/// each load and elevation within 1e-9 of its column's largest.
#[test]
fn every_wave_force_rao_equals_mss() {
    use fathom_model::waves::{RaoLoads, Spheroid};
    let p = Table::read("wave_force_rao_params.csv");
    let t = Table::read("wave_force_rao.csv");
    let (pc, tc) = (|n: &str| p.col(n), |n: &str| t.col(n));
    let cols: Vec<usize> = (1..=6)
        .map(|d| tc(&format!("tau_{d}")))
        .chain([tc("waveElevation")])
        .collect();
    let scale: Vec<f64> = cols
        .iter()
        .map(|&k| t.rows.iter().fold(1e-300f64, |a, r| a.max(r[k].abs())))
        .collect();
    let mut cases = 0;
    for comps in p.rows.chunk_by(|a, b| a[0].to_bits() == b[0].to_bits()) {
        let r0 = &comps[0];
        let table = Spheroid::new(r0[pc("a")], r0[pc("b")])
            .and_then(|s| s.rao_table(r0[pc("zn")]))
            .expect("a submerged spheroid");
        let table = match r0[pc("maxFreq")] {
            0.0 => table,
            cut => table.cut(cut),
        };
        let n_mu = comps
            .iter()
            .map(|r| r[pc("j")] as usize)
            .max()
            .expect("components");
        let by_i: Vec<&[Vec<f64>]> = comps.chunks(n_mu).collect();
        let omega = by_i.iter().map(|c| c[0][pc("Omega")]).collect();
        let mu = comps[..n_mu].iter().map(|r| r[pc("mu")]).collect();
        let amp = by_i
            .iter()
            .map(|c| c.iter().map(|r| r[pc("Amp")]).collect())
            .collect();
        let phase = by_i
            .iter()
            .map(|c| c.iter().map(|r| r[pc("phase")]).collect())
            .collect();
        let loads = RaoLoads::new(&table, omega, mu, amp, phase, r0[pc("g")]);
        let steps = t.rows.iter().filter(|r| r[0].to_bits() == r0[0].to_bits());
        for r in steps {
            let (tau, eta) = loads.at(r[tc("t")], r[tc("U")], r[tc("psi")], r[tc("beta_wave")]);
            for (k, got) in tau.iter().chain([&eta]).enumerate() {
                let want = r[cols[k]];
                assert!(
                    (got - want).abs() <= 1e-9 * scale[k],
                    "case {}, t = {}, column {k}: {got:e} vs MSS {want:e}",
                    r0[0],
                    r[tc("t")]
                );
            }
        }
        cases += 1;
    }
    assert_eq!(cases, 3);
}

/// A scene's loads ([`Sea::spheroid_loads`], the spheroid's formula at each component)
/// against MSS's table pipeline ([`RaoLoads`], the table interpolated) on the same sea, for
/// a REMUS 100 spheroid at rest at 3 m heading 20 deg into a JONSWAP sea over 8 directions:
/// the two agree to the table's interpolation error (within 0.5 % of each load's largest
/// over 200 s; measured 0.007 % in heave to 0.37 % in sway), and 2 m deeper every load is
/// smaller.
#[test]
fn a_scenes_spheroid_loads_are_mss_tables_without_the_interpolation() {
    use fathom_model::waves::{RaoLoads, Sea, SeaSpectrum, Spheroid, WaveLoadModel, directional};
    let mut uniform = uniform(0x2545_F491_4F6C_DD1D);
    let drawn = directional(
        SeaSpectrum::Jonswap { gamma: Some(3.3) },
        1.5,
        0.8,
        100,
        3.0,
        Some(8),
        &mut uniform,
    )
    .expect("a sea");
    let phases: Vec<f64> = (0..800).map(|_| uniform()).collect();
    let mut next = phases.iter().copied();
    let main = 0.6;
    let sea = Sea::new(&drawn, main, || next.next().expect("a phase"));
    let spheroid = Spheroid::new(0.8, 0.095).expect("REMUS 100");
    let table = spheroid.rao_table(3.0).expect("submerged");
    let two_pi = 2.0 * std::f64::consts::PI;
    let phase_rows = phases
        .chunks(8)
        .map(|r| r.iter().map(|u| two_pi * u).collect())
        .collect();
    let mss = RaoLoads::new(
        &table,
        drawn.omega.clone(),
        drawn.mu.clone(),
        drawn.amp.clone(),
        phase_rows,
        9.81,
    );
    let psi = 20f64.to_radians();
    let (mut worst, mut largest) = ([0.0f64; 6], [0.0f64; 6]);
    let (mut deep, mut shallow) = ([0.0f64; 6], [0.0f64; 6]);
    for k in 0..400 {
        let t = 0.5 * f64::from(k);
        let at = sea.spheroid_loads(&spheroid, WaveLoadModel::Mss, [0.0, 0.0, 3.0], psi, t);
        let ours = at.wrench;
        assert_eq!(at.elevation.to_bits(), sea.elevation(0.0, 0.0, t).to_bits());
        let (theirs, _) = mss.at(t, 0.0, psi, main);
        let lower = sea
            .spheroid_loads(&spheroid, WaveLoadModel::Mss, [0.0, 0.0, 5.0], psi, t)
            .wrench;
        for d in 0..5 {
            worst[d] = worst[d].max((ours[d] - theirs[d]).abs());
            largest[d] = largest[d].max(theirs[d].abs());
            shallow[d] += ours[d] * ours[d];
            deep[d] += lower[d] * lower[d];
        }
    }
    for d in 0..5 {
        assert!(
            worst[d] <= 0.005 * largest[d],
            "dof {d}: {:e} of {:e}",
            worst[d],
            largest[d]
        );
        assert!(deep[d] < shallow[d], "dof {d}: deeper is not smaller");
    }
}

/// fathom's own spheroid loads ([`Spheroid::incident_loads`], closed form) are the
/// incident-wave pressure integrated over the volume: against `-sum grad p dV` and
/// `-sum r x grad p dV` on a 90^3 midpoint grid, for a spheroid long against the wave
/// (`s` near 1, where the short-body limit would not do) in an oblique sea, at two phases,
/// every force and moment within 0.5 % of the largest of its kind (measured 0.3 %, the
/// grid's); roll is zero.
#[test]
fn the_incident_loads_are_the_pressure_integrated_over_the_spheroid() {
    use fathom_model::waves::Spheroid;
    let (a, b, k, zn, beta): (f64, f64, f64, f64, f64) = (2.0, 0.5, 0.5, 3.0, 0.5);
    let (in_phase, quad) =
        Spheroid::new(a, b)
            .expect("a spheroid")
            .incident_loads(k, beta.cos(), beta.sin(), zn);
    let n = 90;
    let (rho_g, (cb, sb)) = (1025.0 * 9.81, (beta.cos(), beta.sin()));
    for theta in [0.0f64, std::f64::consts::FRAC_PI_2] {
        let mut w = [0.0f64; 6];
        let (dx, dy) = (2.0 * a / n as f64, 2.0 * b / n as f64);
        for i in 0..n {
            let x = -a + (i as f64 + 0.5) * dx;
            for j in 0..n {
                let y = -b + (j as f64 + 0.5) * dy;
                for l in 0..n {
                    let z = -b + (l as f64 + 0.5) * dy;
                    if (x / a).powi(2) + (y / b).powi(2) + (z / b).powi(2) > 1.0 {
                        continue;
                    }
                    let arg = theta - k * (x * cb + y * sb);
                    let e = rho_g * (-k * (zn + z)).exp() * dx * dy * dy;
                    let grad = [
                        e * k * cb * arg.sin(),
                        e * k * sb * arg.sin(),
                        -e * k * arg.cos(),
                    ];
                    let r = [x, y, z];
                    let m = [
                        r[1] * grad[2] - r[2] * grad[1],
                        r[2] * grad[0] - r[0] * grad[2],
                        r[0] * grad[1] - r[1] * grad[0],
                    ];
                    for d in 0..3 {
                        w[d] -= grad[d];
                        w[d + 3] -= m[d];
                    }
                }
            }
        }
        let formula: Vec<f64> = (0..6)
            .map(|d| in_phase[d] * theta.cos() + quad[d] * theta.sin())
            .collect();
        let scale = |r: std::ops::Range<usize>| {
            r.map(|d| in_phase[d].abs().max(quad[d].abs()))
                .fold(0.0, f64::max)
        };
        let (force, moment) = (scale(0..3), scale(3..6));
        for d in 0..6 {
            let s = if d < 3 { force } else { moment };
            assert!(
                (w[d] - formula[d]).abs() <= 0.005 * s,
                "theta {theta}, dof {d}: integrated {:e} vs formula {:e} (scale {s:e})",
                w[d],
                formula[d]
            );
        }
        assert!(moment > 0.0 && in_phase[3] == 0.0 && quad[3] == 0.0);
    }
}

/// The surface on a grid is the elevation at each point (to round-off).
#[test]
fn the_elevation_on_a_grid_is_the_elevation_at_each_point() {
    use fathom_model::waves::{Sea, SeaSpectrum, directional};
    let mut u = 0.123_f64;
    let mut uniform = move || {
        u = (u * 997.0 + 0.311).fract();
        u
    };
    let drawn = directional(
        SeaSpectrum::Torsethaugen,
        3.0,
        0.6,
        40,
        3.0,
        Some(6),
        &mut uniform,
    )
    .expect("a sea");
    let sea = Sea::new(&drawn, -0.4, &mut uniform);
    let grid = sea.elevation_grid((-20.0, 2.5, 9), (5.0, 4.0, 7), 13.7);
    for i in 0..9 {
        for j in 0..7 {
            let want = sea.elevation(-20.0 + 2.5 * i as f64, 5.0 + 4.0 * j as f64, 13.7);
            assert!((grid[i * 7 + j] - want).abs() < 1e-9, "({i}, {j})");
        }
    }
}
