use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file an error is: 1-based line and column, and the text of that line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceLocation {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// The line's text.
    pub text: String,
    /// Length of the marked part (characters, at least 1).
    pub width: usize,
}

/// A scene that cannot be used: where, which key, and what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct SceneError {
    /// The file.
    pub path: PathBuf,
    /// Where in it, when known.
    pub location: Option<SourceLocation>,
    /// The key (dotted path) the error is about, when known.
    pub key: Option<String>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl SceneError {
    pub(crate) fn new(
        path: &Path,
        text: &str,
        span: Option<std::ops::Range<usize>>,
        key: Option<String>,
        message: String,
    ) -> Self {
        let location = span.map(|s| {
            let start = s.start.min(text.len());
            let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
            let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
            let line = text[..start].matches('\n').count() + 1;
            let column = text[line_start..start].chars().count() + 1;
            let end = s.end.min(line_end).max(start);
            SourceLocation {
                line,
                column,
                text: text[line_start..line_end].trim_end_matches('\r').to_owned(),
                width: text[start..end].chars().count().max(1),
            }
        });
        Self {
            path: path.to_path_buf(),
            location,
            key,
            message,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.path.display();
        match &self.location {
            Some(l) => write!(f, "{file}:{}:{}: ", l.line, l.column)?,
            None => write!(f, "{file}: ")?,
        }
        match &self.key {
            Some(k) if !self.message.contains(&format!("`{k}`")) => {
                write!(f, "`{k}`: {}", self.message)?
            }
            _ => write!(f, "{}", self.message)?,
        }
        if let Some(l) = &self.location {
            let n = l.line.to_string();
            let pad = " ".repeat(n.len());
            write!(
                f,
                "\n{pad} |\n{n} | {}\n{pad} | {}{}",
                l.text,
                " ".repeat(l.column - 1),
                "^".repeat(l.width)
            )?;
        }
        Ok(())
    }
}
