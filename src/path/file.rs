//! What produced a path ([`PathProvenance`]), and writing and reading a path file of
//! `diaco plan --out path.json` (`format: "diaco-path"`, version 1). The file names its map
//! only by name, so the caller supplies the map; the cells are checked against it, and every
//! value the file repeats from them (length, cost, grid numbers, waypoints) against what they
//! give.

use std::path::Path;

use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};

use crate::derived::check_agrees;
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::json_file::{json_error, parse_tagged, pretty_text};
use crate::map::{Cell, GridMap};
use crate::path::{Waypoint, waypoints};
use crate::plan::GridPath;

/// What produced a path (defined beside the planning API, which makes it).
pub use crate::plan::PathProvenance;

/// The value of the `format` field of a path file.
pub const FORMAT_TAG: &str = "diaco-path";
/// The only version this build reads.
pub const VERSION: u32 = 1;

/// What a path file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFile {
    /// The name of the map the path was planned on.
    pub map: String,
    /// The cells from start to goal.
    pub cells: Vec<Cell>,
    /// What produced the path, as far as the file says (a hand-written file may say nothing).
    pub provenance: PathProvenance,
}

/// A path file as `diaco plan --out` writes it.
#[derive(Serialize)]
struct WrittenPath<'a> {
    format: &'static str,
    version: u32,
    map: &'a str,
    algorithm: &'a str,
    parameters: &'a serde_json::Value,
    seed: Option<u64>,
    length: f64,
    length_m: f64,
    /// The cost under the terrain cost rule (the length on a map without costs).
    cost: f64,
    cells: &'a [Cell],
    grid_numbers: Vec<usize>,
    waypoints: Vec<Waypoint>,
}

/// The path as our JSON (`format: "diaco-path"`, version 1): cells, grid numbers, waypoints
/// in metres with yaw, length, terrain cost, map name, algorithm, parameters and seed.
pub fn path_json(map: &GridMap, path: &GridPath, provenance: &PathProvenance) -> String {
    let file = WrittenPath {
        format: FORMAT_TAG,
        version: VERSION,
        map: map.name(),
        algorithm: &provenance.algorithm,
        parameters: &provenance.parameters,
        seed: provenance.seed,
        length: path.length,
        length_m: path.length * map.cell_size_m(),
        cost: path.cost(map),
        cells: &path.cells,
        grid_numbers: path.grid_numbers(map),
        waypoints: waypoints(map, &path.cells)
            .into_iter()
            .map(|waypoint| waypoint.in_map_frame(map))
            .collect(),
    };
    pretty_text(&file).unwrap_or_default()
}

/// Values the file repeats from its cells agree with them to this (relative beyond 1).
const DERIVED_TOLERANCE: f64 = 1e-9;

/// Every key `diaco plan --out` writes, and no other. Only `map` and `cells` must be there;
/// the rest may be left out of a hand-written file, and what is given is checked: the
/// provenance by its type, the values that follow from the cells against them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredPath {
    #[serde(rename = "format")]
    _format: Option<IgnoredAny>,
    #[serde(rename = "version")]
    _version: Option<IgnoredAny>,
    map: String,
    algorithm: Option<String>,
    parameters: Option<serde_json::Map<String, serde_json::Value>>,
    seed: Option<u64>,
    #[serde(rename = "length")]
    _length: Option<IgnoredAny>,
    #[serde(rename = "length_m")]
    _length_m: Option<IgnoredAny>,
    #[serde(rename = "cost")]
    _cost: Option<IgnoredAny>,
    cells: Vec<Cell>,
    #[serde(rename = "grid_numbers")]
    _grid_numbers: Option<IgnoredAny>,
    #[serde(rename = "waypoints")]
    _waypoints: Option<IgnoredAny>,
}

/// Reads a path file and checks that its cells form a walk of free, neighbouring cells on
/// `map`.
pub fn read_path_file(path: &Path, map: &GridMap) -> Result<PathFile, FileError> {
    fsutil::read_parsed(path, |text| parse_path_file(text, map))
}

/// Parses a path file's text and checks its cells against `map` like [`read_path_file`].
pub fn parse_path_file(text: &str, map: &GridMap) -> Result<PathFile, ParseError> {
    let stored: StoredPath = parse_tagged(text, FORMAT_TAG, VERSION)?;
    check_cells(&stored.cells, map).map_err(ParseError::whole)?;
    let provenance = PathProvenance {
        algorithm: stored.algorithm.unwrap_or_default(),
        parameters: stored
            .parameters
            .map_or(serde_json::Value::Null, serde_json::Value::Object),
        seed: stored.seed,
    };
    let path = GridPath::from_cells(stored.cells);
    let given: serde_json::Value = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    // The map's own name is not checked: the caller may walk the path on a renamed copy.
    let mut derived: serde_json::Value =
        serde_json::from_str(&path_json(map, &path, &provenance)).map_err(|e| json_error(&e))?;
    derived["map"] = serde_json::Value::String(stored.map.clone());
    check_agrees(&given, &derived, DERIVED_TOLERANCE)
        .map_err(|e| ParseError::whole(format!("{e} (was the file edited?)")))?;
    Ok(PathFile {
        map: stored.map,
        cells: path.cells,
        provenance,
    })
}

fn check_cells(cells: &[Cell], map: &GridMap) -> Result<(), String> {
    if cells.is_empty() {
        return Err("the path has no cells".to_owned());
    }
    for (index, &cell) in cells.iter().enumerate() {
        if !map.contains(cell) {
            return Err(format!(
                "cell {index} {cell} is outside the {}×{} map {:?}",
                map.width(),
                map.height(),
                map.name()
            ));
        }
        if map.is_blocked(cell) {
            return Err(format!(
                "cell {index} {cell} is an obstacle on map {:?}",
                map.name()
            ));
        }
    }
    for (index, pair) in cells.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        if a.col.abs_diff(b.col).max(a.row.abs_diff(b.row)) != 1 {
            return Err(format!(
                "step {} from {a} to {b} is not a move to a neighbouring cell",
                index + 1
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_must_be_free_neighbours_on_the_map() {
        let mut map = GridMap::new("t", 4, 4).unwrap();
        map.set_blocked(Cell::new(2, 2), true);
        let ok = [Cell::new(0, 0), Cell::new(1, 1), Cell::new(1, 2)];
        assert_eq!(check_cells(&ok, &map), Ok(()));
        assert!(check_cells(&[], &map).is_err());
        let jump = [Cell::new(0, 0), Cell::new(2, 0)];
        assert!(check_cells(&jump, &map).unwrap_err().contains("step 1"));
        let repeat = [Cell::new(0, 0), Cell::new(0, 0)];
        assert!(check_cells(&repeat, &map).is_err());
        let blocked = [Cell::new(1, 1), Cell::new(2, 2)];
        assert!(
            check_cells(&blocked, &map)
                .unwrap_err()
                .contains("obstacle")
        );
        let outside = [Cell::new(9, 0)];
        assert!(check_cells(&outside, &map).unwrap_err().contains("outside"));
    }
}
