//! An error together with the exit code it should give.

use std::fmt::Display;

/// A failed command: what went wrong and the exit code (2 bad input, 1 failed run).
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub error: anyhow::Error,
}

impl Failure {
    /// Bad input: arguments, files or values the user gave (exit code 2).
    pub fn input(error: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 2,
            error: error.into(),
        }
    }

    /// A run that failed for another reason (exit code 1).
    #[allow(dead_code, reason = "used by the run commands")]
    pub fn run(error: impl Into<anyhow::Error>) -> Self {
        Self {
            code: 1,
            error: error.into(),
        }
    }
}

/// Shorthand: a bad-input failure from a message.
pub fn bad_input(msg: impl Display) -> Failure {
    Failure::input(anyhow::anyhow!("{msg}"))
}

/// Write to standard output. A reader that stopped reading (`fathom scenes | head`) ends the
/// output quietly, as command-line tools do, instead of a panic; any other write error is a
/// failed command.
pub fn out(text: std::fmt::Arguments) -> Result<(), Failure> {
    use std::io::Write;
    match std::io::stdout().lock().write_fmt(text) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Failure::run(e)),
        _ => Ok(()),
    }
}
