//! Errors of the map model and of every map reader.

use std::path::{Path, PathBuf};

/// Why a map could not be built or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    /// Width or height outside `1..=MAX_SIDE`.
    #[error("map size {width}×{height} is outside the allowed 1..={max} cells per side")]
    BadSize {
        /// Requested width.
        width: u64,
        /// Requested height.
        height: u64,
        /// The largest allowed side.
        max: usize,
    },
    /// A cell outside the map.
    #[error("{what} {col},{row} is outside the {width}×{height} map")]
    OutOfBounds {
        /// What the cell is (start, goal, …).
        what: &'static str,
        /// Column.
        col: i64,
        /// Row.
        row: i64,
        /// Map width.
        width: usize,
        /// Map height.
        height: usize,
    },
    /// Start or goal on an obstacle.
    #[error("{what} {col},{row} is on an obstacle")]
    OnObstacle {
        /// What the cell is (start, goal, …).
        what: &'static str,
        /// Column.
        col: usize,
        /// Row.
        row: usize,
    },
    /// A cell size that is not a positive number of metres up to `MAX_CELL_SIZE_M`.
    #[error("cell size {value} m is outside (0, {max}] m")]
    BadCellSize {
        /// The refused size in metres.
        value: f64,
        /// The largest allowed size in metres.
        max: f64,
    },
    /// An obstacle mask whose length is not `width × height`.
    #[error("obstacle mask has {found} cells, expected {expected}")]
    MaskLength {
        /// `width × height`.
        expected: usize,
        /// The mask's length.
        found: usize,
    },
    /// No free cell to put a start or goal on.
    #[error("the map has no free cell for a start and a goal")]
    NoFreeCell,
    /// A terrain table or a cell cost that breaks the rules of `map::terrain`.
    #[error("{reason}")]
    BadTerrain {
        /// What is wrong.
        reason: String,
    },
}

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

impl From<MapError> for ParseError {
    fn from(error: MapError) -> Self {
        Self::whole(error.to_string())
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
