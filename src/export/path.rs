//! Path export: JSON (cells, grid numbers, waypoints in metres with yaw, length, terrain cost,
//! map name, algorithm, parameters, seed) and CSV `step,col,row,grid_number,x_m,y_m`. Metres
//! are in the map's own frame (a ROS map's origin applied: what RViz and nav2 show), rounded to
//! the map's resolution.

use std::fmt::Write as _;
use std::path::Path;

use crate::file_error::FileError;
use crate::fsutil;
use crate::map::GridMap;
use crate::path::PathProvenance;
use crate::path::path_json;
use crate::plan::GridPath;

/// The path as CSV: `step,col,row,grid_number,x_m,y_m`, one line per cell, the cell centre
/// in the map frame.
pub fn path_csv(map: &GridMap, path: &GridPath) -> String {
    let mut text = String::from("step,col,row,grid_number,x_m,y_m\n");
    for (step, &cell) in path.cells.iter().enumerate() {
        let [x, y] = map.to_map_frame(map.centre_m(cell));
        let _ = writeln!(
            text,
            "{step},{},{},{},{x},{y}",
            cell.col,
            cell.row,
            map.grid_number(cell)
        );
    }
    text
}

/// Writes a path as JSON or CSV, chosen by the extension of `out`, atomically.
pub fn write_path(
    out: &Path,
    map: &GridMap,
    path: &GridPath,
    provenance: &PathProvenance,
) -> Result<(), FileError> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let text = match ext.as_deref() {
        Some("json") => path_json(map, path, provenance),
        Some("csv") => path_csv(map, path),
        _ => {
            return Err(FileError::whole(
                out,
                "path output must end in .json or .csv",
            ));
        }
    };
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    #[test]
    fn csv_has_one_line_per_cell() {
        let map = GridMap::new("t", 3, 3).unwrap();
        let path = GridPath::from_cells(vec![Cell::new(0, 0), Cell::new(1, 1)]);
        let csv = path_csv(&map, &path);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "step,col,row,grid_number,x_m,y_m");
        assert_eq!(lines[2], "1,1,1,5,1.5,1.5");
    }

    #[test]
    fn csv_metres_are_in_the_map_frame_rounded_to_its_resolution() {
        // The TurtleBot3 map's frame: 384 × 384 cells of 0.05 m, origin (−10, −10).
        let mut map = GridMap::new("tb3", 384, 384).unwrap();
        map.set_cell_size_m(0.05).unwrap();
        map.set_origin_m(Some([-10.0, -10.0, 0.0]));
        let path = GridPath::from_cells(vec![Cell::new(150, 190)]);
        let csv = path_csv(&map, &path);
        assert_eq!(csv.lines().nth(1), Some("0,150,190,73111,-2.475,-0.325"));
    }
}
