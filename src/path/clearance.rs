//! Clearance: the distance from a straight segment in world metres to the nearest obstacle
//! cell (a square of the cell size) or to the map's border (off-map counts as blocked), and
//! the first place where a track comes nearer than it should.

use crate::map::{Cell, GridMap};

/// The distance in metres from the segment `a`–`b` (world metres) to the nearest obstacle or
/// the map's border, or `cap_m` when nothing lies nearer. Only cells within `cap_m` of the
/// segment's bounding box are examined, so a small cap is cheap on a large map.
pub fn segment_clearance_m(map: &GridMap, a: [f64; 2], b: [f64; 2], cap_m: f64) -> f64 {
    let s = map.cell_size_m();
    let (width_m, height_m) = (map.width() as f64 * s, map.height() as f64 * s);
    // The free region is convex, so the segment is nearest its border at an endpoint.
    let to_border = |[x, y]: [f64; 2]| x.min(width_m - x).min(y).min(height_m - y).max(0.0);
    let mut nearest = cap_m.min(to_border(a)).min(to_border(b));
    let cell_range = |low: f64, high: f64, cells: usize| {
        let first = ((low - nearest) / s).floor().max(0.0) as usize;
        let last = (((high + nearest) / s).floor().max(0.0) as usize).min(cells - 1);
        first..=last
    };
    let cols = cell_range(a[0].min(b[0]), a[0].max(b[0]), map.width());
    // World y grows north while rows grow south: y in [(H-row-1)s, (H-row)s].
    let y_cells = cell_range(a[1].min(b[1]), a[1].max(b[1]), map.height());
    for y_cell in y_cells {
        let row = map.height() - 1 - y_cell;
        for col in cols.clone() {
            if !map.is_blocked(Cell::new(col, row)) {
                continue;
            }
            let low = [col as f64 * s, y_cell as f64 * s];
            let high = [low[0] + s, low[1] + s];
            nearest = nearest.min(segment_box_distance(a, b, low, high));
        }
    }
    nearest
}

/// Whether the segment `a`–`b` stays at least `clearance_m` from every obstacle and the border
/// without touching any (so a zero clearance still refuses a segment through an obstacle).
pub fn keeps_clearance(map: &GridMap, a: [f64; 2], b: [f64; 2], clearance_m: f64) -> bool {
    let cap_m = clearance_m.max(map.cell_size_m());
    let distance_m = segment_clearance_m(map, a, b, cap_m);
    distance_m >= clearance_m && distance_m > 0.0
}

/// Where a track first comes nearer an obstacle than it should.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearanceBreach {
    /// The first point of the track (grid frame, metres) nearer than the clearance.
    pub point_m: [f64; 2],
    /// The least distance of that segment from an obstacle or the border, metres.
    pub distance_m: f64,
}

/// The first place where the track through `points` (grid frame, metres, in walking order)
/// comes nearer than `clearance_m` to an obstacle or the border, or `None` when it keeps the
/// clearance everywhere. The place is found to a quarter cell along the first such segment.
pub fn first_breach(
    map: &GridMap,
    points: &[[f64; 2]],
    clearance_m: f64,
) -> Option<ClearanceBreach> {
    let cap_m = clearance_m.max(map.cell_size_m());
    let single = points.len() == 1;
    let segments = points
        .windows(2)
        .map(|pair| (pair[0], pair[1]))
        .chain(single.then(|| (points[0], points[0])));
    for (a, b) in segments {
        let distance_m = segment_clearance_m(map, a, b, cap_m);
        if distance_m >= clearance_m && distance_m > 0.0 {
            continue;
        }
        let length_m = (b[0] - a[0]).hypot(b[1] - a[1]);
        let samples = (length_m / (map.cell_size_m() / 4.0)).ceil().max(1.0) as usize;
        let point_m = (0..=samples)
            .map(|k| {
                let t = k as f64 / samples as f64;
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            })
            .find(|&p| segment_clearance_m(map, p, p, cap_m) < clearance_m)
            .unwrap_or(a);
        return Some(ClearanceBreach {
            point_m,
            distance_m,
        });
    }
    None
}

/// Distance between a segment and an axis-aligned box: zero when they meet, otherwise the
/// smallest of the endpoint-to-box and corner-to-segment distances (the nearest points of two
/// disjoint convex shapes include a vertex of one of them).
fn segment_box_distance(a: [f64; 2], b: [f64; 2], low: [f64; 2], high: [f64; 2]) -> f64 {
    if segment_meets_box(a, b, low, high) {
        return 0.0;
    }
    let point_box = |[x, y]: [f64; 2]| {
        let dx = (low[0] - x).max(x - high[0]).max(0.0);
        let dy = (low[1] - y).max(y - high[1]).max(0.0);
        dx.hypot(dy)
    };
    let corners = [low, [high[0], low[1]], high, [low[0], high[1]]];
    corners
        .into_iter()
        .map(|corner| point_segment_distance(corner, a, b))
        .fold(point_box(a).min(point_box(b)), f64::min)
}

/// Liang–Barsky clipping: whether some point of the segment lies in the closed box.
fn segment_meets_box(a: [f64; 2], b: [f64; 2], low: [f64; 2], high: [f64; 2]) -> bool {
    let (mut enter, mut leave) = (0.0_f64, 1.0_f64);
    for axis in 0..2 {
        let delta = b[axis] - a[axis];
        if delta == 0.0 {
            if a[axis] < low[axis] || a[axis] > high[axis] {
                return false;
            }
            continue;
        }
        let t_low = (low[axis] - a[axis]) / delta;
        let t_high = (high[axis] - a[axis]) / delta;
        enter = enter.max(t_low.min(t_high));
        leave = leave.min(t_low.max(t_high));
    }
    enter <= leave
}

fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length_sq = dx * dx + dy * dy;
    let t = if length_sq > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_a_box_and_the_border() {
        let mut map = GridMap::new("t", 10, 10).unwrap();
        // Obstacle cell (5, 4) covers x in [5, 6], y in [5, 6].
        map.set_blocked(Cell::new(5, 4), true);
        let d = segment_clearance_m(&map, [1.0, 5.5], [4.0, 5.5], 10.0);
        assert!((d - 1.0).abs() < 1e-12, "{d}");
        let diagonal = segment_clearance_m(&map, [3.0, 3.0], [4.0, 4.0], 10.0);
        assert!((diagonal - 2.0_f64.sqrt()).abs() < 1e-12, "{diagonal}");
        assert_eq!(segment_clearance_m(&map, [1.0, 5.5], [9.0, 5.5], 10.0), 0.0);
        let border = segment_clearance_m(&map, [0.5, 0.5], [0.5, 3.0], 10.0);
        assert!((border - 0.5).abs() < 1e-12);
        assert_eq!(segment_clearance_m(&map, [0.5, 0.5], [0.5, 3.0], 0.2), 0.2);
        assert!(!keeps_clearance(&map, [1.0, 5.5], [9.0, 5.5], 0.0));
        assert!(keeps_clearance(&map, [1.0, 5.5], [4.0, 5.5], 0.3));
    }

    #[test]
    fn the_first_breach_is_named_where_the_track_comes_too_near() {
        let mut map = GridMap::new("t", 10, 10).unwrap();
        // Obstacle cell (5, 4) covers x in [5, 6], y in [5, 6].
        map.set_blocked(Cell::new(5, 4), true);
        let clear = [[1.5, 2.5], [8.5, 2.5], [8.5, 8.5]];
        assert_eq!(first_breach(&map, &clear, 1.0), None);
        // Eastward along y = 4.5, 0.5 m below the obstacle: nearer than 0.6 m from x = 4.67 on,
        // which the quarter-cell samples find at 4.75; the segment's least distance is 0.5 m.
        let near = [[1.5, 2.5], [1.5, 4.5], [8.5, 4.5]];
        let breach = first_breach(&map, &near, 0.6).unwrap();
        assert_eq!(breach.distance_m, 0.5);
        assert!((breach.point_m[1] - 4.5).abs() < 1e-12);
        assert!((4.0..=4.75).contains(&breach.point_m[0]), "{breach:?}");
        assert!(
            first_breach(&map, &[[0.2, 0.2]], 0.3).is_some(),
            "near the border"
        );
    }
}
