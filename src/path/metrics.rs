//! Metrics of a robot path: length, terrain cost, turns, turning angles and clearance.

use serde::{Deserialize, Serialize};

use super::Waypoint;
use super::clearance::segment_clearance_m;
use crate::map::GridMap;

/// What a robot path asks of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, from = "StoredMetrics")]
pub struct PathMetrics {
    /// Number of waypoints (start, corners, goal).
    pub waypoints: usize,
    /// Length of the polyline in metres.
    pub length_m: f64,
    /// The length weighted by the terrain under it, `∫ c ds`, in metres: `length_m` on a map
    /// without costs, and the grid path's cost times the cell size when the polyline follows
    /// grid moves (half of each move lies in either cell).
    pub cost_m: f64,
    /// Corners where the heading changes.
    pub turns: usize,
    /// Sum of the absolute heading changes, in radians.
    pub total_turn_rad: f64,
    /// Largest absolute heading change, in radians.
    pub max_turn_rad: f64,
    /// Smallest distance from the polyline to an obstacle or the map's border, in metres.
    pub min_clearance_m: f64,
}

/// [`PathMetrics`] as files hold them: files written before terrain costs have no `cost_m`,
/// and their maps had none, so it is their length.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredMetrics {
    waypoints: usize,
    length_m: f64,
    cost_m: Option<f64>,
    turns: usize,
    total_turn_rad: f64,
    max_turn_rad: f64,
    min_clearance_m: f64,
}

impl From<StoredMetrics> for PathMetrics {
    fn from(stored: StoredMetrics) -> Self {
        Self {
            waypoints: stored.waypoints,
            length_m: stored.length_m,
            cost_m: stored.cost_m.unwrap_or(stored.length_m),
            turns: stored.turns,
            total_turn_rad: stored.total_turn_rad,
            max_turn_rad: stored.max_turn_rad,
            min_clearance_m: stored.min_clearance_m,
        }
    }
}

/// `∫ c ds` along the segment from `a` to `b` (metres) on `map`: the segment is cut where it
/// crosses a cell border, and each piece counts with the cost of the cell its middle lies in
/// (1 off the map and on obstacles).
fn segment_cost_m(map: &GridMap, a: [f64; 2], b: [f64; 2]) -> f64 {
    let s = map.cell_size_m();
    let mut cuts = vec![0.0, 1.0];
    for axis in 0..2 {
        let (from, to) = (a[axis], b[axis]);
        if from == to {
            continue;
        }
        let (low, high) = (from.min(to), from.max(to));
        let mut line = (low / s).floor() + 1.0;
        while line * s < high {
            cuts.push((line * s - from) / (to - from));
            line += 1.0;
        }
    }
    cuts.sort_by(f64::total_cmp);
    let length_m = (b[0] - a[0]).hypot(b[1] - a[1]);
    cuts.windows(2)
        .map(|pair| {
            let middle = 0.5 * (pair[0] + pair[1]);
            let x = a[0] + (b[0] - a[0]) * middle;
            let y = a[1] + (b[1] - a[1]) * middle;
            let cost = map.cell_at_m(x, y).map_or(1, |cell| map.cost(cell));
            f64::from(cost) * length_m * (pair[1] - pair[0])
        })
        .sum()
}

/// An angle wrapped into `(-π, π]`.
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let wrapped = angle_rad - tau * (angle_rad / tau).round();
    if wrapped <= -std::f64::consts::PI {
        wrapped + tau
    } else {
        wrapped
    }
}

/// The metrics of the polyline through `points` on `map`.
pub fn metrics(map: &GridMap, points: &[Waypoint]) -> PathMetrics {
    let positions: Vec<[f64; 2]> = points.iter().map(Waypoint::position_m).collect();
    let headings: Vec<f64> = positions
        .windows(2)
        .map(|pair| (pair[1][1] - pair[0][1]).atan2(pair[1][0] - pair[0][0]))
        .collect();
    let turns: Vec<f64> = headings
        .windows(2)
        .map(|pair| wrap_angle_rad(pair[1] - pair[0]).abs())
        .filter(|&turn| turn > 1e-9)
        .collect();
    let length_m = positions
        .windows(2)
        .map(|pair| (pair[1][0] - pair[0][0]).hypot(pair[1][1] - pair[0][1]))
        .sum();
    let cost_m = if map.has_costs() {
        positions
            .windows(2)
            .map(|pair| segment_cost_m(map, pair[0], pair[1]))
            .sum()
    } else {
        length_m
    };
    let segments: Vec<([f64; 2], [f64; 2])> = match positions.as_slice() {
        [] => Vec::new(),
        [only] => vec![(*only, *only)],
        _ => positions
            .windows(2)
            .map(|pair| (pair[0], pair[1]))
            .collect(),
    };
    let min_clearance_m = segments
        .iter()
        .map(|&(a, b)| clearance_of(map, a, b))
        .fold(f64::INFINITY, f64::min);
    PathMetrics {
        waypoints: points.len(),
        length_m,
        cost_m,
        turns: turns.len(),
        total_turn_rad: turns.iter().sum(),
        max_turn_rad: turns.iter().copied().fold(0.0, f64::max),
        min_clearance_m,
    }
}

/// The exact clearance of one segment: the search radius doubles from one cell until
/// something lies within it (the border does once the radius spans the map).
fn clearance_of(map: &GridMap, a: [f64; 2], b: [f64; 2]) -> f64 {
    let s = map.cell_size_m();
    let span_m = (map.width() + map.height()) as f64 * s;
    let mut cap_m = s;
    loop {
        let distance_m = segment_clearance_m(map, a, b, cap_m);
        if distance_m < cap_m || cap_m > span_m {
            return distance_m;
        }
        cap_m *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    use super::*;
    use crate::map::Cell;
    use crate::path::waypoints;

    #[test]
    fn wraps_into_the_half_open_interval() {
        assert!((wrap_angle_rad(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle_rad(-FRAC_PI_2 - 2.0 * PI) + FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn turns_angles_and_clearance() {
        let mut map = GridMap::new("t", 6, 6).unwrap();
        map.set_blocked(Cell::new(3, 3), true);
        // East two cells, then north-east.
        let cells = [
            Cell::new(0, 5),
            Cell::new(1, 5),
            Cell::new(2, 5),
            Cell::new(3, 4),
        ];
        let points = waypoints(&map, &cells);
        let m = metrics(&map, &points);
        assert_eq!(m.turns, 1);
        assert!((m.total_turn_rad - FRAC_PI_4).abs() < 1e-12);
        assert!((m.max_turn_rad - FRAC_PI_4).abs() < 1e-12);
        assert!((m.length_m - (2.0 + 2.0_f64.sqrt())).abs() < 1e-12);
        // The last cell (3, 4) sits right under the obstacle (3, 3): half a cell away.
        assert!((m.min_clearance_m - 0.5).abs() < 1e-12, "{m:?}");
        assert_eq!(m.cost_m, m.length_m);
    }

    #[test]
    fn the_cost_of_a_grid_polyline_is_the_cost_rule_times_the_cell_size() {
        let mut map = GridMap::new("t", 6, 6).unwrap();
        map.set_cell_size_m(0.5).unwrap();
        for (cell, cost) in [
            (Cell::new(1, 5), 5),
            (Cell::new(2, 5), 3),
            (Cell::new(3, 4), 9),
        ] {
            map.set_cost(cell, cost).unwrap();
        }
        let cells = [
            Cell::new(0, 5),
            Cell::new(1, 5),
            Cell::new(2, 5),
            Cell::new(3, 4),
            Cell::new(4, 3),
        ];
        let m = metrics(&map, &waypoints(&map, &cells));
        let expected = map.path_cost(&cells) * 0.5;
        assert!(
            (m.cost_m - expected).abs() < 1e-9,
            "{} vs {expected}",
            m.cost_m
        );
        let old: PathMetrics = serde_json::from_str(
            r#"{"waypoints": 2, "length_m": 3.0, "turns": 0, "total_turn_rad": 0.0,
                "max_turn_rad": 0.0, "min_clearance_m": 1.0}"#,
        )
        .unwrap();
        assert_eq!(old.cost_m, 3.0, "a file without cost_m had no terrain");
    }
}
