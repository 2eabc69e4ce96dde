//! Why a command failed, and the exit status that says so.

use std::fmt::Display;
use std::path::Path;

/// The exit statuses of `setback` (0 is success).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// `setback check`: some seam does not meet its claim.
    CheckFailed = 1,
    /// Bad usage or unreadable input: a flag, a missing or malformed file,
    /// an unknown example.
    BadInput = 2,
    /// The input is well formed but the vertex cannot be blended (a setback
    /// too small, parallel edges, faces too sharp, ...).
    Infeasible = 3,
    /// An output file could not be written.
    WriteFailed = 4,
    /// Something that should not happen (a bug).
    Internal = 5,
}

/// A failed command: the exit status and a one-line message saying what and
/// where (printed as `setback: error: MESSAGE`).
#[derive(Debug)]
pub struct Failure {
    /// The exit status.
    pub exit: Exit,
    /// What went wrong, and where.
    pub message: String,
}

impl Failure {
    /// A failure with `exit`.
    pub fn new(exit: Exit, message: impl Display) -> Self {
        Failure {
            exit,
            message: message.to_string(),
        }
    }

    /// Bad input.
    pub fn input(message: impl Display) -> Self {
        Failure::new(Exit::BadInput, message)
    }

    /// An input file that cannot be read.
    pub fn unreadable(path: &Path, error: std::io::Error) -> Self {
        Failure::input(format!(
            "cannot read {}: {}",
            path.display(),
            io_text(&error)
        ))
    }

    /// An output file that cannot be written.
    pub fn unwritable(path: &Path, error: std::io::Error) -> Self {
        Failure::new(
            Exit::WriteFailed,
            format!("cannot write {}: {}", path.display(), io_text(&error)),
        )
    }
}

/// An I/O error as a person reads it: "No such file or directory", without
/// the "(os error 2)".
fn io_text(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}

/// What commands return.
pub type Outcome = Result<(), Failure>;
