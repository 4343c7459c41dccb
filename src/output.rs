//! Every command writes its files as one [`OutputSet`]: each file is written under a
//! temporary name beside its target, and the set is committed together at the end (renamed
//! into place, or to `NAME.partial.EXT` for a run that stopped early). A set dropped
//! without a commit (an error on the way) removes its temporaries, so an interrupted or
//! failed command never leaves a half-written file in place of a good one, and never a
//! temporary behind.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

/// One file of the set.
#[derive(Debug)]
struct Entry {
    target: PathBuf,
    tmp: PathBuf,
}

/// Output files written under temporary names and committed together.
#[derive(Debug, Default)]
pub struct OutputSet {
    entries: Vec<Entry>,
}

/// The temporary name used while `path` is being written.
fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".{}.tmp", std::process::id()));
    path.with_file_name(name)
}

/// `NAME.partial.EXT` beside `path`: where the output of a run that stopped early goes.
pub fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    match path.extension() {
        Some(ext) => path.with_file_name(format!("{stem}.partial.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!("{stem}.partial")),
    }
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Reserve `path` and return the temporary path to write it to. Checked before anything
    /// is written: the path is not a folder and not already in the set; its folder is
    /// created.
    pub fn add(&mut self, path: &Path) -> anyhow::Result<PathBuf> {
        if path.is_dir() || path.as_os_str().is_empty() {
            bail!("the output {} is a folder, not a file", path.display());
        }
        if self.entries.iter().any(|e| same_file(&e.target, path)) {
            bail!("{} is given for two outputs", path.display());
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create the folder {}", dir.display()))?;
        }
        let tmp = temp_path(path);
        self.entries.push(Entry {
            target: path.to_path_buf(),
            tmp: tmp.clone(),
        });
        Ok(tmp)
    }

    /// Reserve `path` and write `bytes` to its temporary file.
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
        let tmp = self.add(path)?;
        std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))
    }

    /// Move every file into place (`complete`), or to its `.partial` name; returns where
    /// each went, in the order they were added.
    pub fn commit(mut self, complete: bool) -> anyhow::Result<Vec<PathBuf>> {
        let mut done = Vec::new();
        for e in std::mem::take(&mut self.entries) {
            let dest = if complete {
                e.target.clone()
            } else {
                partial_path(&e.target)
            };
            if let Err(err) = std::fs::rename(&e.tmp, &dest) {
                let _ = std::fs::remove_file(&e.tmp);
                return Err(err).with_context(|| {
                    format!(
                        "cannot move {} into place as {}",
                        e.tmp.display(),
                        dest.display()
                    )
                });
            }
            done.push(dest);
        }
        Ok(done)
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        for e in &self.entries {
            let _ = std::fs::remove_file(&e.tmp);
        }
    }
}

/// Two paths naming the same file (as written, or once both exist or their folders do).
fn same_file(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| -> Option<PathBuf> {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        Some(dir.canonicalize().ok()?.join(p.file_name()?))
    };
    a == b || matches!((canon(a), canon(b)), (Some(x), Some(y)) if x == y)
}

/// Write one file as a set of one (for commands with a single output).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut set = OutputSet::new();
    set.write(path, bytes)?;
    set.commit(true).map(|_| ())
}
