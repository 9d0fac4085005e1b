//! Grid maps: cells, the move rule, `N_exit`, terrain costs, generators and every file format.

mod cell;
pub mod clearance;
pub mod endpoints;
mod error;
pub mod examples;
pub mod formats;
pub mod frame;
pub mod generate;
mod grid;
pub mod rects;
pub mod terrain;

pub use cell::{Cell, Direction};
pub use error::MapError;

use crate::file_error::ParseError;
pub use grid::{
    GridMap, MAX_CELL_SIZE_M, MAX_SIDE, MoveRule, check_size, path_length, step_lengths,
};

/// The built-in default map (Liu et al. 2017, 20×20), embedded in the binary so the app and
/// the CLI always have a map to open: [`examples::DEFAULT`].
pub fn default_map() -> Result<GridMap, ParseError> {
    examples::DEFAULT.load()
}

/// Maps drawn as text for unit tests: `.` free, `@` obstacle, one string per row.
#[cfg(test)]
pub(crate) fn map_from_rows(rows: &[&str]) -> GridMap {
    let mask = rows
        .iter()
        .flat_map(|row| row.bytes().map(|b| b == b'@'))
        .collect();
    GridMap::from_mask("t", rows[0].len(), rows.len(), mask).unwrap()
}

#[cfg(test)]
mod tests {
    #[test]
    fn default_map_parses_and_is_plannable() {
        let map = super::default_map().unwrap();
        assert_eq!((map.width(), map.height()), (20, 20));
        assert!(map.validate().is_ok());
    }
}
