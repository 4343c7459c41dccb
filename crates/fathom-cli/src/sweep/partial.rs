//! A sweep's results while it runs: rows appended as they complete to `NAME.partial.csv`
//! beside the final file, under a first line saying what sweep they belong to
//! (`# fathom-partial {provenance}`), flushed after every chunk. A killed sweep leaves a
//! valid prefix that `fathom sweep --resume` continues from (a cut last line is dropped);
//! a finished one copies its rows into the final file and removes the partial one.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use fathom::output::partial_path;
use fathom_sim::sweep::{Row, SweepRun};

use super::{Provenance, header_record, row_record};
use crate::failure::{Failure, bad_input};

const PREFIX: &str = "# fathom-partial ";

/// The partial results file of one sweep (or shard), open for appending.
pub(super) struct Partial {
    path: PathBuf,
    out: BufWriter<File>,
    /// Rows in the file.
    pub rows: usize,
    /// Of them, the runs that stopped early.
    pub failed: usize,
}

fn io(path: &Path, e: impl std::fmt::Display) -> Failure {
    Failure::run(anyhow::anyhow!("{}: {e}", path.display()))
}

impl Partial {
    /// The partial file of `target`: a new one, or (`resume`) the rows an interrupted run of
    /// the same sweep left, checked against `provenance` and the plan's `runs`.
    pub fn open(
        target: &Path,
        provenance: &Provenance,
        columns: &[String],
        runs: &[SweepRun],
        resume: bool,
    ) -> Result<Self, Failure> {
        let path = partial_path(target);
        if path.exists() && !resume {
            return Err(bad_input(format!(
                "{} holds the rows of an interrupted sweep: add --resume to continue it, or \
                 delete it to start again",
                path.display()
            )));
        }
        if resume && path.exists() {
            let (rows, failed, valid) = read_prefix(&path, provenance, columns, runs)?;
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .open(&path)
                .map_err(|e| io(&path, e))?;
            file.set_len(valid).map_err(|e| io(&path, e))?;
            file.seek(std::io::SeekFrom::End(0))
                .map_err(|e| io(&path, e))?;
            return Ok(Self {
                out: BufWriter::new(file),
                path,
                rows,
                failed,
            });
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        }
        let file = File::create(&path).map_err(|e| io(&path, e))?;
        let mut p = Self {
            out: BufWriter::new(file),
            path,
            rows: 0,
            failed: 0,
        };
        let line = serde_json::to_string(provenance).map_err(|e| io(&p.path, e))?;
        let mut first = format!("{PREFIX}{line}\n").into_bytes();
        first.extend(header_record(columns).map_err(|e| io(&p.path, e))?);
        p.out.write_all(&first).map_err(|e| io(&p.path, e))?;
        p.out.flush().map_err(|e| io(&p.path, e))?;
        Ok(p)
    }

    /// Append rows and flush them to the file.
    pub fn append(&mut self, rows: &[Row]) -> anyhow::Result<()> {
        for r in rows {
            self.out.write_all(&row_record(r)?)?;
        }
        self.out.flush()?;
        self.rows += rows.len();
        self.failed += rows.iter().filter(|r| !r.failure.is_empty()).count();
        Ok(())
    }

    /// Copy the results table (header and rows) into `dest` after `first_line`, then remove
    /// the partial file.
    pub fn finish(mut self, dest: &Path, first_line: &str) -> anyhow::Result<()> {
        self.out.flush()?;
        let mut src = BufReader::new(File::open(&self.path)?);
        let mut skip = String::new();
        src.read_line(&mut skip)?;
        let mut out = BufWriter::new(File::create(dest)?);
        out.write_all(first_line.as_bytes())?;
        std::io::copy(&mut src, &mut out)?;
        out.flush()?;
        drop(self.out);
        std::fs::remove_file(&self.path)?;
        Ok(())
    }

    /// Where the rows are.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The rows of an interrupted sweep's partial file that belong to this plan, in order, how
/// many of them stopped early, and the byte length of that valid prefix (a last line cut by
/// the kill is not part of it).
fn read_prefix(
    path: &Path,
    provenance: &Provenance,
    columns: &[String],
    runs: &[SweepRun],
) -> Result<(usize, usize, u64), Failure> {
    let mut r = BufReader::new(File::open(path).map_err(|e| io(path, e))?);
    let mut line = String::new();
    r.read_line(&mut line).map_err(|e| io(path, e))?;
    let theirs: Option<Provenance> = line
        .trim_end()
        .strip_prefix(PREFIX)
        .and_then(|j| serde_json::from_str(j).ok());
    match theirs {
        Some(p) if p == *provenance => {}
        Some(p) => {
            return Err(bad_input(format!(
                "{}:1: it is a sweep of another scene, other settings or another fathom \
                 ({p:?}; this one is {provenance:?}): --resume continues only the same sweep",
                path.display()
            )));
        }
        None => {
            return Err(bad_input(format!(
                "{}:1: not a partial sweep file (no `{}` line)",
                path.display(),
                PREFIX.trim_end()
            )));
        }
    }
    let mut valid = line.len() as u64;
    let header = String::from_utf8(header_record(columns).map_err(|e| io(path, e))?)
        .map_err(|e| io(path, e))?;
    line.clear();
    r.read_line(&mut line).map_err(|e| io(path, e))?;
    if line != header {
        return Err(bad_input(format!(
            "{}:2: its columns are not this sweep's",
            path.display()
        )));
    }
    valid += line.len() as u64;
    let (mut rows, mut failed) = (0, 0);
    loop {
        line.clear();
        let n = r.read_line(&mut line).map_err(|e| io(path, e))?;
        let complete = n > 0 && line.ends_with('\n');
        let Some(row_failed) = runs
            .get(rows)
            .filter(|_| complete)
            .and_then(|run| row_of(&line, run))
        else {
            break;
        };
        valid += n as u64;
        rows += 1;
        failed += usize::from(row_failed);
    }
    Ok((rows, failed, valid))
}

/// If a results line is the row of `run` (its index, controller and seed): whether that run
/// stopped early.
fn row_of(line: &str, run: &SweepRun) -> Option<bool> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    let mut rec = csv::StringRecord::new();
    let ours = matches!(rdr.read_record(&mut rec), Ok(true))
        && rec.get(0) == Some(run.index.to_string().as_str())
        && rec.get(1) == Some(run.controller.as_str())
        && rec.get(3) == Some(run.seed.to_string().as_str());
    ours.then(|| !rec.get(4).unwrap_or("").is_empty())
}
