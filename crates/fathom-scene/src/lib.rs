//! fathom scene files: a TOML description of a run, parsed into validated, typed values.
//!
//! Unknown keys are rejected (with the nearest valid key suggested), and every error names
//! the file, the line and column, the key, and what was expected, and shows the offending
//! line. This crate does no physics; checks that need the model (a speed the vehicle cannot
//! trim at) are made by the simulator and reported through [`SceneSource::error_at`], so
//! they point at the key too. The schema is documented key by key in `docs/SCENES.md`.

mod error;
mod locate;
mod schema;
mod validate;

pub use error::{SceneError, SourceLocation};
pub use schema::*;

use std::path::{Path, PathBuf};

/// A scene file's text, kept for locating keys in error messages.
#[derive(Debug, Clone)]
pub struct SceneSource {
    /// The file name, as given.
    pub path: PathBuf,
    /// The whole text.
    pub text: String,
}

impl SceneSource {
    /// A source from a path and its text (the caller reads the file).
    pub fn new(path: impl AsRef<Path>, text: impl Into<String>) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            text: text.into(),
        }
    }

    /// Parse and validate.
    pub fn parse(&self) -> Result<Scene, SceneError> {
        let raw: Scene = toml::from_str(&self.text).map_err(|e| self.toml_error(&e))?;
        validate::validate(&raw).map_err(|(path, message)| self.error_at(&path, message))?;
        Ok(raw)
    }

    /// An error about the value at `path` (dotted, with `[i]` for array elements, such as
    /// `simulation.step` or `controller[1].diving.tau`).
    pub fn error_at(&self, path: &str, message: impl Into<String>) -> SceneError {
        let span = locate::find(&self.text, path);
        SceneError::new(
            &self.path,
            &self.text,
            span,
            Some(path.to_owned()),
            message.into(),
        )
    }

    fn toml_error(&self, e: &toml::de::Error) -> SceneError {
        let message = e.message().trim().to_owned();
        let message = match suggest(&message) {
            Some(s) => format!("{message}; did you mean `{s}`?"),
            None => message,
        };
        let key = e
            .span()
            .and_then(|s| self.text.get(s).map(|k| k.trim().to_owned()));
        SceneError::new(&self.path, &self.text, e.span(), key, message)
    }
}

/// From serde's "unknown field `x`, expected one of `a`, `b`" pick the nearest valid key.
fn suggest(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `")?;
    let (got, rest) = rest.split_once('`')?;
    let candidates: Vec<&str> = rest
        .split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s)
        .collect();
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(got, c), *c))
        .filter(|(d, c)| *d <= 3.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.to_owned())
}
