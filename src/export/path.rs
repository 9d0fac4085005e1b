//! Path export: JSON (cells, grid numbers, waypoints in metres with yaw, length, terrain cost,
//! map name, algorithm, parameters, seed), CSV `step,col,row,grid_number,x_m,y_m`, and YAML:
//! a `nav_msgs/msg/Path` as `ros2 topic echo` prints it and `ros2 topic pub` takes it (frame
//! `map`, a pose at every cell centre headed to the next, for nav2). Metres are in the map's
//! own frame (a ROS map's origin applied: what RViz and nav2 show), rounded to
//! the map's resolution.

use std::fmt::Write as _;
use std::path::Path;

use super::recording::waypoint_path;
use super::ros2::msg::Time;
use crate::file_error::FileError;
use crate::fsutil;
use crate::map::GridMap;
use crate::path::PathProvenance;
use crate::path::{cell_waypoints, path_json};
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

/// The path as the YAML of a `nav_msgs/msg/Path` in the map frame, stamped 0 (tf's "latest"):
/// every cell centre, headed to the next cell (the last one keeps the heading that reaches it).
pub fn path_yaml(map: &GridMap, path: &GridPath) -> Result<String, String> {
    let poses: Vec<_> = cell_waypoints(map, &path.cells)
        .into_iter()
        .map(|w| w.in_map_frame(map))
        .collect();
    serde_yaml_ng::to_string(&waypoint_path(&poses, Time::default())).map_err(|e| e.to_string())
}

/// Writes a path as JSON, CSV or nav_msgs YAML, chosen by the extension of `out`, atomically.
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
        Some("yaml" | "yml") => path_yaml(map, path).map_err(|e| FileError::whole(out, e))?,
        _ => {
            return Err(FileError::whole(
                out,
                "path output must end in .json, .csv or .yaml",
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
    fn yaml_is_a_nav_msgs_path_in_the_map_frame() {
        let mut map = GridMap::new("tb3", 384, 384).unwrap();
        map.set_cell_size_m(0.05).unwrap();
        map.set_origin_m(Some([-10.0, -10.0, 0.0]));
        let path = GridPath::from_cells(vec![Cell::new(150, 190), Cell::new(151, 190)]);
        let yaml = path_yaml(&map, &path).unwrap();
        let value: serde_yaml_ng::Value = serde_yaml_ng::from_str(&yaml).unwrap();
        assert_eq!(value["header"]["frame_id"].as_str(), Some("map"));
        assert_eq!(value["header"]["stamp"]["nanosec"].as_u64(), Some(0));
        let poses = value["poses"].as_sequence().unwrap();
        assert_eq!(poses.len(), 2);
        let first = &poses[0]["pose"];
        assert_eq!(first["position"]["x"].as_f64(), Some(-2.475));
        assert_eq!(first["position"]["y"].as_f64(), Some(-0.325));
        assert_eq!(first["position"]["z"].as_f64(), Some(0.0));
        // Headed east, to the next cell: no turn.
        assert_eq!(first["orientation"]["w"].as_f64(), Some(1.0));
        assert_eq!(poses[1]["header"]["frame_id"].as_str(), Some("map"));
        assert!(!yaml.contains("---"));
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
