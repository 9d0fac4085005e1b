//! The errors every reader and writer of the crate reports: a [`ParseError`] (the line and the
//! reason) while parsing text, and a [`FileError`] that names the file too — displayed as
//! `FILE:LINE: reason`, the one line the command line prints for bad input.

use std::path::{Path, PathBuf};

/// A problem found while parsing a file's contents: the 1-based line when known and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{reason}", line.map(|l| format!("{l}: ")).unwrap_or_default())]
pub struct ParseError {
    /// 1-based line of the problem, when the format has lines.
    pub line: Option<usize>,
    /// What is wrong, in words a user understands.
    pub reason: String,
}

impl ParseError {
    /// A problem at a known line.
    pub fn at(line: usize, reason: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            reason: reason.into(),
        }
    }

    /// A problem with no particular line (a binary file, a missing field, …).
    pub fn whole(reason: impl Into<String>) -> Self {
        Self {
            line: None,
            reason: reason.into(),
        }
    }
}

/// A file that could not be read or written, with its path, the line and the reason:
/// displayed as `FILE:LINE: reason`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{}{reason}", path.display(), line.map(|l| format!("{l}: ")).unwrap_or_else(|| " ".to_owned()))]
pub struct FileError {
    /// The file concerned.
    pub path: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// What is wrong.
    pub reason: String,
}

impl FileError {
    /// Attaches a file path to a parse error.
    pub fn parse(path: &Path, error: ParseError) -> Self {
        Self {
            path: path.to_owned(),
            line: error.line,
            reason: error.reason,
        }
    }

    /// An I/O failure on `path`.
    pub fn io(path: &Path, error: &std::io::Error) -> Self {
        let reason = match error.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_owned(),
            std::io::ErrorKind::PermissionDenied => "permission denied".to_owned(),
            _ => error.to_string(),
        };
        Self {
            path: path.to_owned(),
            line: None,
            reason,
        }
    }

    /// Any other problem with the file as a whole.
    pub fn whole(path: &Path, reason: impl Into<String>) -> Self {
        Self {
            path: path.to_owned(),
            line: None,
            reason: reason.into(),
        }
    }
}
