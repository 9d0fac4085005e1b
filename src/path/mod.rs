//! From a grid path to a robot path: waypoints in metres with headings.

use serde::Serialize;

use crate::map::{Cell, GridMap};

/// A corner of the robot path: a cell centre in world metres and the heading of the segment
/// that leaves it (the last waypoint keeps the heading of the segment that reaches it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

/// Merges collinear steps of a grid path: the waypoints are the start, every cell where the
/// direction changes, and the goal.
pub fn waypoints(map: &GridMap, cells: &[Cell]) -> Vec<Waypoint> {
    let mut corners: Vec<Cell> = Vec::new();
    for (index, &cell) in cells.iter().enumerate() {
        let is_end = index == 0 || index + 1 == cells.len();
        let turns = !is_end && step(cells[index - 1], cell) != step(cell, cells[index + 1]);
        if is_end || turns {
            corners.push(cell);
        }
    }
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

fn step(a: Cell, b: Cell) -> (isize, isize) {
    (
        b.col as isize - a.col as isize,
        b.row as isize - a.row as isize,
    )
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
}
