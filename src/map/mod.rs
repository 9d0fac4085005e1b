//! Grid maps: cells, the move rule, `N_exit`, generators and every file format.

mod cell;
mod error;
pub mod formats;
pub mod generate;
mod grid;

pub use cell::{Cell, Direction};
pub use error::{FileError, MapError, ParseError};
pub use grid::{GridMap, MAX_SIDE, MoveRule, check_size, path_length};
