//! `fathom eval`: evaluate a vehicle model's `xdot` on every row of a CSV file.
//!
//! The input header names the columns as `reference/npsauv_xdot.csv` (or
//! `remus100_xdot.csv`, `otter_xdot.csv`) does: the state, the commands, optionally the
//! current (`Vc,betaVc,w_c`; the Otter's `V_c,beta_c`; zero when absent), and for a vehicle
//! with per-row parameters (the Otter's payload `mp,xp,yp,zp`) those, all or none (the
//! defaults when absent). Other named columns are ignored. The output is the
//! `xdot_*` columns, every value printed so that it parses back to the same f64. Nothing is
//! written unless every row evaluated, so a partial output is never mistaken for a result.

use std::io::{Read, Write};
use std::path::PathBuf;

use clap::Args;
use fathom_model::vehicles::KindVisitor;
use fathom_model::{BuiltIn, Current, Physics, StateVector};
use rayon::prelude::*;

use crate::failure::{Failure, bad_input};
use crate::vehicle::VehicleKind;

/// Evaluate the model's state derivative on every row of a CSV file.
#[derive(Debug, Args)]
#[command(
    after_help = "The input columns are named as in tests/reference/npsauv_xdot.csv \
    (nps-auv2: u,v,w,p,q,r,x,y,z,phi,theta,psi,delta_r,delta_s,delta_bp,delta_bs,n_p_rpm,\
    delta_r_com,delta_s_com,delta_bp_com,delta_bs_com,n_com_rpm) or remus100_xdot.csv \
    (remus100: u..psi,delta_r,delta_s,n_rpm), plus the optional current Vc,betaVc,w_c \
    (m/s, rad, m/s), or otter_xdot.csv (otter: u..psi,n1,n2 in rad/s, the optional payload \
    mp,xp,yp,zp in kg and m, the optional current V_c,beta_c). Units: SI and radians; \
    the AUVs' propeller speeds in rpm.\n\n\
    Example:\n  fathom eval --vehicle nps-auv2 --input tests/reference/npsauv_xdot.csv"
)]
pub struct EvalArgs {
    /// Which vehicle model.
    #[arg(long, value_parser = crate::vehicle::parser())]
    vehicle: VehicleKind,
    /// Input CSV file, or `-` for standard input.
    #[arg(long)]
    input: PathBuf,
    /// Use the corrected physics instead of reproducing MSS (see docs/MODEL.md).
    #[arg(long)]
    corrected: bool,
}

/// Evaluates the CSV with the vehicle type of the kind.
struct Eval<'a> {
    physics: Physics,
    label: &'a str,
    text: &'a str,
}

impl KindVisitor for Eval<'_> {
    type Output = Result<Vec<Vec<u8>>, Failure>;
    fn visit<V: BuiltIn>(self) -> Self::Output {
        let v = V::build(V::Params::default(), &self.physics).map_err(Failure::input)?;
        eval_csv(&v, &self.physics, self.label, self.text)
    }
}

/// Run `fathom eval`.
pub fn run(args: &EvalArgs) -> Result<(), Failure> {
    let (label, text) = read_input(&args.input)?;
    let physics = if args.corrected {
        Physics::Corrected
    } else {
        Physics::Mss
    };
    let out = args.vehicle.visit(Eval {
        physics,
        label: &label,
        text: &text,
    })?;
    let mut stdout = std::io::stdout().lock();
    out.iter()
        .try_for_each(|part| stdout.write_all(part))
        .and_then(|()| stdout.flush())
        .map_err(|e| Failure::run(anyhow::anyhow!("cannot write to standard output: {e}")))
}

fn read_input(path: &PathBuf) -> Result<(String, String), Failure> {
    if path.as_os_str() == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|e| bad_input(format!("cannot read standard input: {e}")))?;
        Ok(("<stdin>".to_owned(), text))
    } else {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| bad_input(format!("cannot read {label}: {e}")))?;
        Ok((label, text))
    }
}

/// The vehicle of each row: `base`, rebuilt with the row's values of the vehicle's
/// [`BuiltIn::ROW_PARAMETERS`] when the file has their columns and they change.
struct RowVehicle<V: BuiltIn> {
    vehicle: V,
    values: Vec<f64>,
}

impl<V: BuiltIn> RowVehicle<V> {
    fn at(
        &mut self,
        values: Vec<f64>,
        physics: &Physics,
        at: impl Fn() -> String,
    ) -> Result<&V, Failure> {
        if values != self.values {
            let mut params = self.vehicle.params().clone();
            for (i, &v) in values.iter().enumerate() {
                V::set_row_parameter(&mut params, i, v);
            }
            self.vehicle =
                V::build(params, physics).map_err(|e| bad_input(format!("{}: {e}", at())))?;
            self.values = values;
        }
        Ok(&self.vehicle)
    }
}

/// Where each input of `V` is in the file's columns.
struct Layout {
    state: Vec<usize>,
    command: Vec<usize>,
    current: [Option<usize>; 3],
    /// The row parameters' columns: all of them, or none (the defaults hold).
    row_parameters: Vec<usize>,
}

impl Layout {
    fn of<V: BuiltIn>(header: &[String], label: &str) -> Result<Self, Failure> {
        let find = |name: &str| header.iter().position(|h| h == name);
        let required = |names: &[&str]| -> Result<Vec<usize>, Failure> {
            names
                .iter()
                .map(|name| {
                    find(name).ok_or_else(|| {
                        bad_input(format!(
                            "{label} line 1: missing column `{name}`; {} needs the columns {} and {}",
                            V::NAME,
                            V::STATE_NAMES.join(","),
                            V::COMMAND_NAMES.join(",")
                        ))
                    })
                })
                .collect()
        };
        let row_cols: Vec<Option<usize>> = V::ROW_PARAMETERS.iter().map(|n| find(n)).collect();
        let row_parameters: Vec<usize> = row_cols.iter().flatten().copied().collect();
        if !row_parameters.is_empty() && row_parameters.len() < row_cols.len() {
            return Err(bad_input(format!(
                "{label} line 1: {} takes its parameters {} per row together; some of those columns are missing",
                V::NAME,
                V::ROW_PARAMETERS.join(",")
            )));
        }
        Ok(Self {
            state: required(V::STATE_NAMES)?,
            command: required(V::COMMAND_NAMES)?,
            current: V::CURRENT_COLUMNS.map(find),
            row_parameters,
        })
    }
}

/// The header row: every column named, none twice.
fn read_header(rdr: &mut csv::Reader<&[u8]>, label: &str) -> Result<Vec<String>, Failure> {
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| bad_input(format!("{label}: cannot read the header row: {e}")))?
        .iter()
        .map(str::to_owned)
        .collect();
    for (i, name) in header.iter().enumerate() {
        if name.is_empty() {
            return Err(bad_input(format!(
                "{label} line 1: column {} of the header has no name (an extra comma?)",
                i + 1
            )));
        }
        if header[..i].contains(name) {
            return Err(bad_input(format!(
                "{label} line 1: column `{name}` appears twice in the header"
            )));
        }
    }
    Ok(header)
}

/// Evaluate every row, in parts on every core; returns the output (its parts in order) or
/// the first error in the file (naming line and column).
pub fn eval_csv<V: BuiltIn>(
    vehicle: &V,
    physics: &Physics,
    label: &str,
    text: &str,
) -> Result<Vec<Vec<u8>>, Failure> {
    if text.trim().is_empty() {
        return Err(bad_input(format!(
            "{label}: the file is empty; expected a header row naming the columns {}",
            V::STATE_NAMES.join(",")
        )));
    }
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::Headers)
        .from_reader(text.as_bytes());
    let header = read_header(&mut rdr, label)?;
    let layout = Layout::of::<V>(&header, label)?;
    let file = File {
        header: &header,
        layout: &layout,
        label,
        physics,
    };
    let names: Vec<String> = V::STATE_NAMES.iter().map(|n| format!("xdot_{n}")).collect();
    let mut out = vec![format!("{}\n", names.join(",")).into_bytes()];
    let mut rows = 0;
    for part in body_parts(text)
        .par_iter()
        .map(|&(start_line, body)| file.eval_part(vehicle, start_line, body))
        .collect::<Vec<_>>()
    {
        let (bytes, n) = part?;
        out.push(bytes);
        rows += n;
    }
    if rows == 0 {
        return Err(bad_input(format!(
            "{label}: the header is there but no data rows follow"
        )));
    }
    Ok(out)
}

/// The data rows after the header, as `(line number of the first, text)` parts for the
/// threads: cut at line ends into about 8 parts per core when the file is large and has
/// no quoted field (which could hold a line end); else one part.
fn body_parts(text: &str) -> Vec<(usize, &str)> {
    let simple = !text.contains('"') && !text.lines().next().is_some_and(|l| l.trim().is_empty());
    let Some(header_end) = text.find('\n').filter(|_| simple) else {
        return vec![(0, text)];
    };
    let body = &text[header_end + 1..];
    let parts = if body.len() < 1 << 18 {
        1
    } else {
        8 * rayon::current_num_threads()
    };
    let mut cuts = Vec::with_capacity(parts);
    let mut from = 0;
    while from < body.len() {
        let to = (from + body.len().div_ceil(parts)).min(body.len());
        let to = body[to..].find('\n').map_or(body.len(), |i| to + i + 1);
        cuts.push(&body[from..to]);
        from = to;
    }
    // Each part's first line number: the line ends before it, counted in parallel.
    let ends: Vec<usize> = cuts
        .par_iter()
        .map(|c| c.bytes().filter(|&b| b == b'\n').count())
        .collect();
    let mut line = 2;
    cuts.into_iter()
        .zip(ends)
        .map(|(c, n)| {
            let part = (line, c);
            line += n;
            part
        })
        .collect()
}

/// What every part of one file shares.
struct File<'a> {
    header: &'a [String],
    layout: &'a Layout,
    label: &'a str,
    physics: &'a Physics,
}

impl File<'_> {
    /// Evaluate the rows of `body`, whose first line is line `start_line` of the file (0:
    /// `body` is the whole file, header included): the output text and the number of rows,
    /// or the first error (naming line and column).
    fn eval_part<V: BuiltIn>(
        &self,
        vehicle: &V,
        start_line: usize,
        body: &str,
    ) -> Result<(Vec<u8>, usize), Failure> {
        let label = self.label;
        let mut rdr = csv::ReaderBuilder::new()
            .flexible(true)
            .has_headers(start_line == 0)
            .trim(csv::Trim::Headers)
            .from_reader(body.as_bytes());
        let first = if start_line == 0 { 1 } else { start_line };
        let mut rows_vehicle = RowVehicle {
            vehicle: vehicle.clone(),
            values: Vec::new(),
        };
        // About 24 bytes per output number; the input's size is a fair first guess.
        let mut out: Vec<u8> = Vec::with_capacity(body.len());
        let mut number = zmij::Buffer::new();
        let mut record = csv::ByteRecord::new();
        let mut rows = 0usize;
        while rdr
            .read_byte_record(&mut record)
            .map_err(|e| bad_input(format!("{label}: {e}")))?
        {
            let line = record
                .position()
                .map_or(first + rows, |p| first + p.line() as usize - 1);
            if record.len() == 1 && record.get(0).is_some_and(|f| f.trim_ascii().is_empty()) {
                continue; // a blank line
            }
            let row = Row {
                record: &record,
                header: self.header,
                label,
                line,
            };
            let xdot = row.eval(vehicle, self.layout, &mut rows_vehicle, self.physics)?;
            // The shortest text that parses back to the same f64 (zmij, Schubfach).
            for (i, v) in xdot.as_slice().iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                out.extend_from_slice(number.format(*v).as_bytes());
            }
            out.push(b'\n');
            rows += 1;
        }
        Ok((out, rows))
    }
}

/// One data row of the file.
struct Row<'a> {
    record: &'a csv::ByteRecord,
    header: &'a [String],
    label: &'a str,
    line: usize,
}

impl Row<'_> {
    /// The number in column `col`, or an error naming the line and the column.
    fn value(&self, col: usize) -> Result<f64, Failure> {
        let raw = self.record.get(col).unwrap_or(b"").trim_ascii();
        // lexical-core parses the bytes as Rust's `str::parse` would (correctly rounded),
        // without the UTF-8 check and faster.
        match lexical_core::parse::<f64>(raw) {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad_input(format!(
                "{} line {}, column `{}`: `{}` is not a finite number",
                self.label,
                self.line,
                self.header[col],
                String::from_utf8_lossy(raw)
            ))),
        }
    }

    fn fill(&self, slots: &mut [f64], cols: &[usize]) -> Result<(), Failure> {
        for (slot, &col) in slots.iter_mut().zip(cols) {
            *slot = self.value(col)?;
        }
        Ok(())
    }

    /// `x_dot` of the row: its state, commands, current and row parameters.
    fn eval<V: BuiltIn>(
        &self,
        vehicle: &V,
        layout: &Layout,
        rows_vehicle: &mut RowVehicle<V>,
        physics: &Physics,
    ) -> Result<V::State, Failure> {
        let (label, line) = (self.label, self.line);
        if self.record.len() != self.header.len() {
            return Err(bad_input(format!(
                "{label} line {line}: {} fields, but the header names {} columns{}",
                self.record.len(),
                self.header.len(),
                if self.record.len() > self.header.len() {
                    " (an extra unnamed column?)"
                } else {
                    ""
                }
            )));
        }
        let mut x = V::State::zeros();
        self.fill(x.as_mut_slice(), &layout.state)?;
        let mut u = V::Command::zeros();
        self.fill(u.as_mut_slice(), &layout.command)?;
        let mut c = [0.0; 3];
        for (slot, col) in c.iter_mut().zip(layout.current) {
            if let Some(col) = col {
                *slot = self.value(col)?;
            }
        }
        let current = Current {
            speed: c[0],
            direction: c[1],
            vertical: c[2],
        };
        let vehicle = if layout.row_parameters.is_empty() {
            vehicle
        } else {
            let mut values = vec![0.0; layout.row_parameters.len()];
            self.fill(&mut values, &layout.row_parameters)?;
            rows_vehicle.at(values, physics, || format!("{label} line {line}"))?
        };
        vehicle
            .xdot(&x, &u, &current)
            .map_err(|e| bad_input(format!("{label} line {line}: {e}")))
    }
}
