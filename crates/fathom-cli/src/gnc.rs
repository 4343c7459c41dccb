//! `fathom gnc`: replay a CSV in the layout of MSS's reference files (tests/reference/
//! README.md) through fathom's port of that MSS function, writing the same columns with
//! fathom's outputs in place of the file's, and saying on standard error how far they are
//! from the file's own: anyone can check a port against their MSS, as `fathom eval` does
//! for the vehicles.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use fathom_control::guidance::{
    Alos3d, Alos3dGains, AlosPsi, IlosPsi, LosChi, LosObserver, RefModel,
};
use fathom_model::waves::{RaoLoads, SeaSpectrum, Spectrum, Spheroid, directional};
use nalgebra::{DMatrix, DVector};

use crate::failure::{Failure, bad_input, out};

/// Replay a CSV of MSS's reference layout through fathom's port of an MSS function.
#[derive(Debug, Args)]
#[command(
    after_help = "The input's columns are those of the files in tests/reference/ \
    (tests/reference/README.md describes each): wave-spectrum (wave_spectrum*.csv), \
    wave-directional (wave_directional*.csv), loschi, ilospsi, alospsi, alos3d \
    (guidance_*.csv, with --params guidance_params*.csv), los-observer (los_observer*.csv), \
    ref-model (ref_model*.csv), alloc-pseudoinverse (alloc_pseudoinverse*.csv), \
    spheroid-rao (spheroid_rao.csv), wave-force-rao (wave_force_rao.csv, with --params \
    wave_force_rao_params.csv). The output \
    is the input with fathom's values in the function's output columns; standard error \
    gives each output column's largest difference from the input's values.\n\n\
    Example:\n  fathom gnc loschi --input tests/reference/guidance_loschi_latest.csv \
    --params tests/reference/guidance_params_latest.csv > mine.csv"
)]
pub struct GncArgs {
    /// The MSS function (its newest revision, as fathom ports it).
    #[arg(value_enum)]
    function: Function,
    /// Input CSV (a header row of column names, then numbers).
    #[arg(long)]
    input: PathBuf,
    /// The guidance laws' parameters (guidance_params*.csv, one row per law), or the wave
    /// loads' spheroids and sea components (wave_force_rao_params.csv).
    #[arg(long)]
    params: Option<PathBuf>,
}

/// The ported functions, by MSS's names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Function {
    WaveSpectrum,
    WaveDirectional,
    Loschi,
    Ilospsi,
    Alospsi,
    Alos3d,
    LosObserver,
    RefModel,
    AllocPseudoinverse,
    SpheroidRao,
    WaveForceRao,
}

/// A numeric CSV: its header and rows.
struct Table {
    label: String,
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &PathBuf) -> Result<Self, Failure> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| bad_input(format!("cannot read {label}: {e}")))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| bad_input(format!("{label}: no header row")))?
            .split(',')
            .map(|h| h.trim().to_owned())
            .collect();
        let mut rows = Vec::new();
        for (n, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let row = line
                .split(',')
                .enumerate()
                .map(|(c, v)| {
                    v.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            bad_input(format!(
                                "{label}:{}: column `{}`: expected a finite number, got `{v}`",
                                n + 2,
                                header.get(c).map_or("?", String::as_str)
                            ))
                        })
                })
                .collect::<Result<Vec<f64>, Failure>>()?;
            if row.len() != header.len() {
                return Err(bad_input(format!(
                    "{label}:{}: {} values for {} columns",
                    n + 2,
                    row.len(),
                    header.len()
                )));
            }
            rows.push(row);
        }
        Ok(Self {
            label,
            header,
            rows,
        })
    }

    fn col(&self, name: &str) -> Result<usize, Failure> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            bad_input(format!(
                "{}: no column `{name}` (it has: {})",
                self.label,
                self.header.join(", ")
            ))
        })
    }

    /// Every row's value of `name`.
    fn column(&self, name: &str) -> Result<Vec<f64>, Failure> {
        let c = self.col(name)?;
        Ok(self.rows.iter().map(|r| r[c]).collect())
    }
}

/// fathom's values of the output columns, by name.
type Outputs = BTreeMap<String, Vec<f64>>;

/// Run `fathom gnc`.
pub fn run(args: &GncArgs) -> Result<(), Failure> {
    let t = Table::read(&args.input)?;
    let params = || -> Result<Table, Failure> {
        let p = args.params.as_ref().ok_or_else(|| {
            bad_input(
                "this function needs --params (guidance_params*.csv for the guidance \
                     laws, wave_force_rao_params.csv for wave-force-rao)",
            )
        })?;
        Table::read(p)
    };
    let outputs = match args.function {
        Function::WaveSpectrum => wave_spectrum(&t)?,
        Function::WaveDirectional => wave_directional(&t)?,
        Function::LosObserver => los_observer(&t)?,
        Function::RefModel => ref_model(&t)?,
        Function::AllocPseudoinverse => alloc(&t)?,
        Function::SpheroidRao => spheroid_rao(&t)?,
        Function::WaveForceRao => wave_force_rao(&t, &params()?)?,
        law => guidance(&t, &params()?, law)?,
    };
    write(&t, &outputs)
}

/// The table with `outputs` in place, to standard output; each output column's largest
/// difference from the file's (absolute, and relative to the column's largest value) to
/// standard error.
fn write(t: &Table, outputs: &Outputs) -> Result<(), Failure> {
    let mut idx = Vec::new();
    for name in outputs.keys() {
        idx.push((t.col(name)?, &outputs[name]));
    }
    out(format_args!("{}\n", t.header.join(",")))?;
    for (i, row) in t.rows.iter().enumerate() {
        let mut row = row.clone();
        for (c, values) in &idx {
            row[*c] = values[i];
        }
        let text: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        out(format_args!("{}\n", text.join(",")))?;
    }
    for (name, values) in outputs {
        let file = t.column(name)?;
        let scale = file
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let worst = values
            .iter()
            .zip(&file)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        eprintln!(
            "{name}: largest difference {worst:e} ({:e} of the column's largest)",
            worst / scale
        );
    }
    Ok(())
}

fn wave_spectrum(t: &Table) -> Result<Outputs, Failure> {
    let (kind, p1, p2, p3, w) = (
        t.col("type")?,
        t.col("p1")?,
        t.col("p2")?,
        t.col("p3")?,
        t.col("w")?,
    );
    let mut s = Vec::new();
    for rows in t.rows.chunk_by(|a, b| {
        [kind, p1, p2, p3]
            .iter()
            .all(|&c| a[c].to_bits() == b[c].to_bits())
    }) {
        let r = &rows[0];
        let spectrum = Spectrum::from_mss(r[kind], [r[p1], r[p2], r[p3]]).ok_or_else(|| {
            bad_input(format!(
                "{}: spectrum type {}: expected 1..8",
                t.label, r[kind]
            ))
        })?;
        let ws: Vec<f64> = rows.iter().map(|r| r[w]).collect();
        s.extend(
            spectrum
                .density(&ws)
                .map_err(|e| bad_input(format!("{}: {e}", t.label)))?,
        );
    }
    Ok(Outputs::from([("S".to_owned(), s)]))
}

fn wave_directional(t: &Table) -> Result<Outputs, Failure> {
    let c = |n: &str| t.col(n);
    let (case, i_col, j_col) = (c("case")?, c("i")?, c("j")?);
    let names = ["Omega", "mu", "S", "M", "S_M", "Amp"];
    let mut outs: Outputs = names
        .iter()
        .map(|n| ((*n).to_owned(), Vec::new()))
        .collect();
    for rows in cases(&t.rows, case) {
        let r0 = &rows[0];
        let spectrum = match r0[c("spectrum")?] as u8 {
            1 => SeaSpectrum::ModifiedPm,
            2 => SeaSpectrum::Jonswap {
                gamma: Some(r0[c("gamma")?]),
            },
            _ => SeaSpectrum::Torsethaugen,
        };
        let spread = r0[c("spreadingFlag")?] > 0.5;
        let n_mu = r0[c("numDirections")?] as usize;
        let (u_mu, u_omega) = (c("u_mu")?, c("u_omega")?);
        let mut draws: Vec<f64> = Vec::new();
        if spread {
            draws.extend(rows.iter().take(n_mu).map(|r| r[u_mu]));
        }
        draws.extend(rows.iter().step_by(n_mu.max(1)).map(|r| r[u_omega]));
        let mut next = draws.into_iter();
        let sea = directional(
            spectrum,
            r0[c("Hs")?],
            r0[c("w0")?],
            r0[c("numFreqIntervals")?] as usize,
            r0[c("omegaMax")?],
            spread.then_some(n_mu),
            || next.next().unwrap_or(0.5),
        )
        .map_err(|e| bad_input(format!("{}: {e}", t.label)))?;
        for r in rows {
            let (i, j) = (r[i_col] as usize - 1, r[j_col] as usize - 1);
            let values = [
                sea.omega[i],
                sea.mu[j],
                sea.s[i],
                sea.m[j],
                sea.s_m[i][j],
                sea.amp[i][j],
            ];
            for (n, v) in names.iter().zip(values) {
                outs.get_mut(*n).expect("a column").push(v);
            }
        }
    }
    Ok(outs)
}

/// A guidance law's parameters by name, and its waypoints.
type LawParams = (BTreeMap<String, f64>, Vec<[f64; 3]>);

/// The parameters of guidance law `law` (1 LOSchi .. 4 ALOS3D), from its row.
fn law_params(p: &Table, law: usize) -> Result<LawParams, Failure> {
    let row = p
        .rows
        .iter()
        .find(|r| r[0] as usize == law)
        .ok_or_else(|| bad_input(format!("{}: no row for law {law}", p.label)))?;
    let m: BTreeMap<String, f64> = p.header.iter().cloned().zip(row.iter().copied()).collect();
    let get = |k: &str| {
        m.get(k)
            .copied()
            .ok_or_else(|| bad_input(format!("{}: no column `{k}`", p.label)))
    };
    let n = get("n_wpt")? as usize;
    let mut wpts = Vec::new();
    for i in 1..=n {
        let at = |axis: &str| get(&format!("wpt_{axis}_{i}"));
        wpts.push([at("x")?, at("y")?, at("z")?]);
    }
    Ok((m, wpts))
}

/// A 2-D law of the file's kind.
enum Law2 {
    Chi(LosChi),
    Ilos(IlosPsi),
    Alos(AlosPsi),
}

impl Law2 {
    /// The law's output columns for one position (the command first) and its active
    /// waypoint.
    fn step(&mut self, x: f64, y: f64) -> (Vec<(&'static str, f64)>, usize) {
        match self {
            Law2::Chi(l) => {
                let o = l.step(x, y);
                (vec![("chi_ref", o.angle), ("y_e", o.y_e)], l.active())
            }
            Law2::Ilos(l) => {
                let o = l.step(x, y);
                (vec![("psi_ref", o.angle), ("y_e", o.y_e)], l.active())
            }
            Law2::Alos(l) => {
                let o = l.step(x, y);
                let cols = vec![
                    ("psi_ref", o.psi_ref),
                    ("y_e", o.y_e),
                    ("beta_c_hat", o.beta_c_hat),
                ];
                (cols, l.active())
            }
        }
    }
}

/// A guidance run: the law on the logged positions from a fresh state, and the LOS
/// observer's step from each row's observer state with that row's command.
fn guidance(t: &Table, p: &Table, law: Function) -> Result<Outputs, Failure> {
    let number = match law {
        Function::Loschi => 1,
        Function::Ilospsi => 2,
        Function::Alospsi => 3,
        _ => 4,
    };
    let (m, wpts) = law_params(p, number)?;
    let obs = LosObserver {
        k_f: m["K_f"],
        h: m["h"],
    };
    if law == Function::Alos3d {
        return alos3d(t, &m, wpts, obs);
    }
    let g = |k: &str| m[k];
    let plane: Vec<[f64; 2]> = wpts.iter().map(|w| [w[0], w[1]]).collect();
    let err = |e: fathom_control::guidance::GuidanceError| bad_input(format!("{}: {e}", p.label));
    let (h, dh, rs) = (g("h"), g("Delta_h"), g("R_switch"));
    let mut l = match law {
        Function::Loschi => Law2::Chi(LosChi::new(plane, dh, rs).map_err(err)?),
        Function::Ilospsi => Law2::Ilos(IlosPsi::new(plane, dh, g("kappa"), h, rs).map_err(err)?),
        _ => Law2::Alos(AlosPsi::new(plane, dh, g("gamma_h"), h, rs).map_err(err)?),
    };
    let (angle, rate) = match law {
        Function::Loschi => ("chi_d", "omega_chi_d"),
        _ => ("psi_d", "r_d"),
    };
    let (x, y) = (t.column("x")?, t.column("y")?);
    let (a0, r0) = (t.column(angle)?, t.column(rate)?);
    let mut outs = Outputs::new();
    let mut push = |name: &str, v: f64| outs.entry(name.to_owned()).or_default().push(v);
    for i in 0..x.len() {
        let (values, k) = l.step(x[i], y[i]);
        let command = values[0].1;
        for (name, v) in values {
            push(name, v);
        }
        push("k_active", k as f64);
        let (a, r) = obs.step(a0[i], r0[i], command);
        push(&format!("{angle}_next"), a);
        push(&format!("{rate}_next"), r);
    }
    Ok(outs)
}

fn alos3d(
    t: &Table,
    m: &BTreeMap<String, f64>,
    wpts: Vec<[f64; 3]>,
    obs: LosObserver,
) -> Result<Outputs, Failure> {
    let g = |k: &str| m[k];
    let gains = Alos3dGains {
        delta_h: g("Delta_h"),
        delta_v: g("Delta_v"),
        gamma_h: g("gamma_h"),
        gamma_v: g("gamma_v"),
        m_theta: g("M_theta"),
    };
    let mut law =
        Alos3d::new(wpts, gains, g("h"), g("R_switch")).map_err(|e| bad_input(format!("{e}")))?;
    let cols = ["x", "y", "z", "psi_d", "r_d", "theta_d", "q_d"].map(|c| t.column(c));
    let [x, y, z, psi_d, r_d, theta_d, q_d] = cols;
    let (x, y, z, psi_d, r_d, theta_d, q_d) = (x?, y?, z?, psi_d?, r_d?, theta_d?, q_d?);
    let mut outs = Outputs::new();
    for i in 0..x.len() {
        let o = law.step(x[i], y[i], z[i]);
        let (pn, rn) = obs.step(psi_d[i], r_d[i], o.psi_ref);
        let (tn, qn) = obs.step(theta_d[i], q_d[i], o.theta_ref);
        for (name, v) in [
            ("psi_ref", o.psi_ref),
            ("theta_ref", o.theta_ref),
            ("y_e", o.y_e),
            ("z_e", o.z_e),
            ("alpha_c_hat", o.alpha_c_hat),
            ("beta_c_hat", o.beta_c_hat),
            ("k_active", law.active() as f64),
            ("psi_d_next", pn),
            ("r_d_next", rn),
            ("theta_d_next", tn),
            ("q_d_next", qn),
        ] {
            outs.entry(name.to_owned()).or_default().push(v);
        }
    }
    Ok(outs)
}

fn los_observer(t: &Table) -> Result<Outputs, Failure> {
    let c = |n: &str| t.col(n);
    let (kf, h, a, r, cmd) = (
        c("K_f")?,
        c("h")?,
        c("LOSangle")?,
        c("LOSrate")?,
        c("LOScommand")?,
    );
    let (mut angle, mut rate) = (Vec::new(), Vec::new());
    for row in &t.rows {
        let (na, nr) = LosObserver {
            k_f: row[kf],
            h: row[h],
        }
        .step(row[a], row[r], row[cmd]);
        angle.push(na);
        rate.push(nr);
    }
    Ok(Outputs::from([
        ("LOSangle_next".to_owned(), angle),
        ("LOSrate_next".to_owned(), rate),
    ]))
}

fn ref_model(t: &Table) -> Result<Outputs, Failure> {
    let c = |n: &str| t.col(n);
    let ids = [
        c("v_max")?,
        c("zeta_d")?,
        c("w_d")?,
        c("h")?,
        c("eulerAngle")?,
        c("x_d")?,
        c("v_d")?,
        c("a_d")?,
        c("x_ref")?,
    ];
    let mut outs = Outputs::new();
    for r in &t.rows {
        let m = RefModel {
            v_max: r[ids[0]],
            zeta: r[ids[1]],
            w: r[ids[2]],
            h: r[ids[3]],
            angle: r[ids[4]] > 0.5,
        };
        let (x, v, a) = m.step((r[ids[5]], r[ids[6]], r[ids[7]]), r[ids[8]]);
        for (name, value) in [("x_d_next", x), ("v_d_next", v), ("a_d_next", a)] {
            outs.entry(name.to_owned()).or_default().push(value);
        }
    }
    Ok(outs)
}

fn alloc(t: &Table) -> Result<Outputs, Failure> {
    let width = (1..)
        .take_while(|j| t.col(&format!("u_{j}")).is_ok())
        .count();
    let mut outs: Outputs = (1..=width)
        .map(|j| (format!("u_{j}"), Vec::new()))
        .collect();
    for row in &t.rows {
        let v = |name: String| t.col(&name).map(|c| row[c]);
        let (n, r) = (v("n".into())? as usize, v("r".into())? as usize);
        let mut tm = DMatrix::zeros(n, r);
        for i in 0..n {
            for j in 0..r {
                tm[(i, j)] = v(format!("T_{}_{}", i + 1, j + 1))?;
            }
        }
        let k = (1..=r)
            .map(|j| v(format!("k_{j}")))
            .collect::<Result<Vec<_>, _>>()?;
        let w = (1..=r)
            .map(|j| v(format!("w_{j}")))
            .collect::<Result<Vec<_>, _>>()?;
        let tau = (1..=n)
            .map(|i| v(format!("tau_{i}")))
            .collect::<Result<Vec<_>, _>>()?;
        let u = fathom_model::allocation::pseudoinverse(&k, &tm, &w, &DVector::from_vec(tau))
            .map_err(|e| bad_input(format!("{}: {e}", t.label)))?;
        for j in 0..width {
            outs.get_mut(&format!("u_{}", j + 1))
                .expect("a column")
                .push(u.get(j).copied().unwrap_or(0.0));
        }
    }
    Ok(outs)
}

/// Rows with the same value in column `c`, in file order.
fn cases(rows: &[Vec<f64>], c: usize) -> impl Iterator<Item = &[Vec<f64>]> {
    rows.chunk_by(move |a, b| a[c].to_bits() == b[c].to_bits())
}

/// A 1-based index column's value as a 0-based index below `n`.
fn index(t: &Table, row: &[f64], c: usize, n: usize) -> Result<usize, Failure> {
    let v = row[c];
    if v >= 1.0 && v <= n as f64 && v.fract() == 0.0 {
        Ok(v as usize - 1)
    } else {
        Err(bad_input(format!(
            "{}: column `{}`: expected an index 1..{n}, got {v}",
            t.label, t.header[c]
        )))
    }
}

fn spheroid_rao(t: &Table) -> Result<Outputs, Failure> {
    let c = |n: &str| t.col(n);
    let (a, b, zn, i_col, j_col) = (c("a")?, c("b")?, c("zn")?, c("i")?, c("j")?);
    let mut outs = Outputs::new();
    for rows in cases(&t.rows, c("case")?) {
        let table = Spheroid::new(rows[0][a], rows[0][b])
            .and_then(|s| s.rao_table(rows[0][zn]))
            .map_err(|e| bad_input(format!("{}: {e}", t.label)))?;
        for r in rows {
            let i = index(t, r, i_col, table.omega.len())?;
            let j = index(t, r, j_col, table.headings.len())?;
            let mut push = |name: String, v: f64| outs.entry(name).or_default().push(v);
            push("w".into(), table.omega[i]);
            push("heading".into(), table.headings[j]);
            for dof in 0..6 {
                push(format!("Re_{}", dof + 1), table.re[dof][i][j]);
            }
        }
    }
    Ok(outs)
}

/// One case's sea components through its spheroid's RAO table.
fn rao_loads(p: &Table, comps: &[Vec<f64>]) -> Result<RaoLoads, Failure> {
    let c = |n: &str| p.col(n);
    let r0 = &comps[0];
    let err = |e: fathom_model::waves::SpectrumError| bad_input(format!("{}: {e}", p.label));
    let (a, b, zn) = (r0[c("a")?], r0[c("b")?], r0[c("zn")?]);
    let table = Spheroid::new(a, b)
        .and_then(|s| s.rao_table(zn))
        .map_err(err)?;
    let cut = r0[c("maxFreq")?];
    let table = if cut > 0.0 { table.cut(cut) } else { table };
    let (i_col, j_col) = (c("i")?, c("j")?);
    let n_mu = comps.iter().map(|r| r[j_col] as usize).max().unwrap_or(1);
    let (mut omega, mut mu) = (Vec::new(), Vec::new());
    let (mut amp, mut phase) = (Vec::<Vec<f64>>::new(), Vec::<Vec<f64>>::new());
    for (n, r) in comps.iter().enumerate() {
        let (i, j) = (index(p, r, i_col, usize::MAX)?, index(p, r, j_col, n_mu)?);
        if (i, j) != (n / n_mu, n % n_mu) {
            return Err(bad_input(format!(
                "{}: case {}: expected the components by frequency then direction",
                p.label, r0[0]
            )));
        }
        if j == 0 {
            omega.push(r[c("Omega")?]);
            amp.push(Vec::new());
            phase.push(Vec::new());
        }
        if i == 0 {
            mu.push(r[c("mu")?]);
        }
        amp[i].push(r[c("Amp")?]);
        phase[i].push(r[c("phase")?]);
    }
    Ok(RaoLoads::new(&table, omega, mu, amp, phase, r0[c("g")?]))
}

fn wave_force_rao(t: &Table, p: &Table) -> Result<Outputs, Failure> {
    let c = |n: &str| t.col(n);
    let (tc, uc, psic, bc) = (c("t")?, c("U")?, c("psi")?, c("beta_wave")?);
    let case = p.col("case")?;
    let mut outs = Outputs::new();
    for rows in cases(&t.rows, c("case")?) {
        let comps = cases(&p.rows, case)
            .find(|r| r[0][case].to_bits() == rows[0][0].to_bits())
            .ok_or_else(|| bad_input(format!("{}: no case {}", p.label, rows[0][0])))?;
        let loads = rao_loads(p, comps)?;
        for r in rows {
            let (tau, eta) = loads.at(r[tc], r[uc], r[psic], r[bc]);
            for (dof, v) in tau.iter().enumerate() {
                outs.entry(format!("tau_{}", dof + 1)).or_default().push(*v);
            }
            outs.entry("waveElevation".into()).or_default().push(eta);
        }
    }
    Ok(outs)
}
