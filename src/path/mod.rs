//! From a grid path to a robot path (SPEC §5): waypoints in metres with headings, turn and
//! clearance metrics, the optional line-of-sight shortcut, and reading a saved path file.

mod clearance;
mod file;
mod metrics;

use serde::{Deserialize, Serialize};

use crate::map::{Cell, GridMap};

pub use clearance::{ClearanceBreach, first_breach, keeps_clearance, segment_clearance_m};
pub use file::{PathFile, PathProvenance, parse_path_file, path_json, read_path_file};
pub use metrics::{PathMetrics, metrics, wrap_angle_rad};

/// A corner of the robot path: a cell centre in world metres and the heading of the segment
/// that leaves it (the last waypoint keeps the heading of the segment that reaches it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// The grid cell of the waypoint.
    pub cell: Cell,
    /// World X (east) in metres.
    pub x_m: f64,
    /// World Y (north) in metres.
    pub y_m: f64,
    /// Heading in radians, counter-clockwise from east (ROS REP-103).
    pub yaw_rad: f64,
}

impl Waypoint {
    /// The world position `[x, y]` in metres.
    pub const fn position_m(&self) -> [f64; 2] {
        [self.x_m, self.y_m]
    }

    /// The waypoint (given in the grid frame, as planned) in `map`'s own frame: what files
    /// and the user see ([`GridMap::to_map_frame`]).
    pub fn in_map_frame(self, map: &GridMap) -> Self {
        let frame = map.frame();
        let [x_m, y_m] = frame.cell_point(self.position_m());
        // A heading turned by the origin's yaw, wrapped again (untouched without one).
        let yaw_rad = if frame.is_identity() {
            self.yaw_rad
        } else {
            wrap_angle_rad(frame.yaw(self.yaw_rad))
        };
        Self {
            x_m,
            y_m,
            yaw_rad,
            ..self
        }
    }
}

/// Merges collinear steps of a grid path: the waypoints are the start, every cell where the
/// direction changes, and the goal.
pub fn waypoints(map: &GridMap, cells: &[Cell]) -> Vec<Waypoint> {
    with_headings(map, &merge_collinear(cells))
}

/// Every cell of a grid path as a waypoint, with the heading of the step that leaves it (the
/// dense poses a ROS path gives a controller).
pub fn cell_waypoints(map: &GridMap, cells: &[Cell]) -> Vec<Waypoint> {
    with_headings(map, cells)
}

/// The line-of-sight shortcut *(ours)*: from each kept cell, the path jumps ahead along its
/// cells as long as the straight segment keeps at least `clearance_m` from every obstacle
/// and the map's border, then continues from where the view ended. A step the grid path
/// itself takes is always kept, so the result never fails where the grid path succeeds.
pub fn shortcut(map: &GridMap, cells: &[Cell], clearance_m: f64) -> Vec<Waypoint> {
    let Some(&first) = cells.first() else {
        return Vec::new();
    };
    let mut kept = vec![first];
    let mut from = 0;
    while from + 1 < cells.len() {
        let origin = map.centre_m(cells[from]);
        let mut to = from + 1;
        while to + 1 < cells.len()
            && keeps_clearance(map, origin, map.centre_m(cells[to + 1]), clearance_m)
        {
            to += 1;
        }
        kept.push(cells[to]);
        from = to;
    }
    with_headings(map, &merge_collinear(&kept))
}

/// The cells where the direction between consecutive cells changes, plus both ends.
fn merge_collinear(cells: &[Cell]) -> Vec<Cell> {
    let mut corners: Vec<Cell> = Vec::new();
    for (index, &cell) in cells.iter().enumerate() {
        let is_end = index == 0 || index + 1 == cells.len();
        if is_end
            || !same_direction(
                offset(cells[index - 1], cell),
                offset(cell, cells[index + 1]),
            )
        {
            corners.push(cell);
        }
    }
    corners
}

/// Waypoints at `corners`, each with the heading of the segment that leaves it.
fn with_headings(map: &GridMap, corners: &[Cell]) -> Vec<Waypoint> {
    let yaw_between = |a: Cell, b: Cell| {
        let [ax, ay] = map.centre_m(a);
        let [bx, by] = map.centre_m(b);
        (by - ay).atan2(bx - ax)
    };
    let mut result = Vec::with_capacity(corners.len());
    for (index, &cell) in corners.iter().enumerate() {
        let yaw_rad = match (corners.get(index + 1), index.checked_sub(1)) {
            (Some(&next), _) => yaw_between(cell, next),
            (None, Some(previous)) => yaw_between(corners[previous], cell),
            (None, None) => 0.0,
        };
        let [x_m, y_m] = map.centre_m(cell);
        result.push(Waypoint {
            cell,
            x_m,
            y_m,
            yaw_rad,
        });
    }
    result
}

fn offset(a: Cell, b: Cell) -> (i64, i64) {
    (b.col as i64 - a.col as i64, b.row as i64 - a.row as i64)
}

/// Whether two non-zero grid offsets point the same way.
fn same_direction((ax, ay): (i64, i64), (bx, by): (i64, i64)) -> bool {
    ax * by == ay * bx && ax * bx + ay * by > 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_steps_merge() {
        let map = GridMap::new("t", 5, 5).unwrap();
        let cells = [
            Cell::new(0, 4),
            Cell::new(1, 4),
            Cell::new(2, 4),
            Cell::new(3, 3),
            Cell::new(4, 2),
        ];
        let points = waypoints(&map, &cells);
        assert_eq!(
            points.iter().map(|w| w.cell).collect::<Vec<_>>(),
            vec![Cell::new(0, 4), Cell::new(2, 4), Cell::new(4, 2)]
        );
        assert!(points[0].yaw_rad.abs() < 1e-12);
        assert!((points[1].yaw_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert!((points[2].yaw_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }

    #[test]
    fn shortcut_cuts_a_staircase_on_open_ground_but_not_through_an_obstacle() {
        let mut map = GridMap::new("t", 8, 8).unwrap();
        // A staircase from (0,7) to (6,1): seven waypoints on the grid.
        let mut cells = vec![Cell::new(0, 7)];
        for k in 0..6 {
            cells.push(Cell::new(k + 1, 7 - k));
            cells.push(Cell::new(k + 1, 6 - k));
        }
        assert!(waypoints(&map, &cells).len() > 3);
        let open = shortcut(&map, &cells, 0.3);
        assert_eq!(open.len(), 2, "{open:?}");
        map.set_blocked(Cell::new(2, 4), true);
        let blocked = shortcut(&map, &cells, 0.3);
        assert!(blocked.len() > 2);
        for pair in blocked.windows(2) {
            let d = segment_clearance_m(&map, pair[0].position_m(), pair[1].position_m(), 1.0);
            assert!(d > 0.0, "{pair:?}");
        }
    }
}
