//! Errors of the map model and of every map reader.

use crate::file_error::ParseError;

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

impl From<MapError> for ParseError {
    fn from(error: MapError) -> Self {
        Self::whole(error.to_string())
    }
}
