//! Grid cells and the eight moves between them.

use serde::{Deserialize, Serialize};

/// A grid cell `(col, row)`, row 0 at the top. Serialised as `[col, row]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(from = "[usize; 2]", into = "[usize; 2]")]
pub struct Cell {
    /// Column, 0 at the left.
    pub col: usize,
    /// Row, 0 at the top.
    pub row: usize,
}

impl Cell {
    /// The cell at column `col`, row `row`.
    pub const fn new(col: usize, row: usize) -> Self {
        Self { col, row }
    }
}

impl From<[usize; 2]> for Cell {
    fn from([col, row]: [usize; 2]) -> Self {
        Self { col, row }
    }
}

impl From<Cell> for [usize; 2] {
    fn from(cell: Cell) -> Self {
        [cell.col, cell.row]
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.col, self.row)
    }
}

/// The eight moves, clockwise from north — the order of the paper's eight diffusion areas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Up (row − 1).
    North,
    /// Up and right.
    NorthEast,
    /// Right (col + 1).
    East,
    /// Down and right.
    SouthEast,
    /// Down (row + 1).
    South,
    /// Down and left.
    SouthWest,
    /// Left (col − 1).
    West,
    /// Up and left.
    NorthWest,
}

impl Direction {
    /// All eight directions, clockwise from north.
    pub const ALL: [Direction; 8] = [
        Direction::North,
        Direction::NorthEast,
        Direction::East,
        Direction::SouthEast,
        Direction::South,
        Direction::SouthWest,
        Direction::West,
        Direction::NorthWest,
    ];

    /// The `(d_col, d_row)` offset of one step in this direction (row grows downward).
    pub const fn offset(self) -> (isize, isize) {
        match self {
            Direction::North => (0, -1),
            Direction::NorthEast => (1, -1),
            Direction::East => (1, 0),
            Direction::SouthEast => (1, 1),
            Direction::South => (0, 1),
            Direction::SouthWest => (-1, 1),
            Direction::West => (-1, 0),
            Direction::NorthWest => (-1, -1),
        }
    }

    /// Whether this is a diagonal move (length √2).
    pub const fn is_diagonal(self) -> bool {
        let (dc, dr) = self.offset();
        dc != 0 && dr != 0
    }

    /// The length of one step in cell units: 1 straight, √2 diagonal.
    pub const fn step_length(self) -> f64 {
        if self.is_diagonal() {
            std::f64::consts::SQRT_2
        } else {
            1.0
        }
    }
}
