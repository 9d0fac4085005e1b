//! Path → gait plan (SPEC §6.5): straight walks along the segments of the robot path and
//! steering cycles at its corners, in place or blended into an arc. On a map with terrain
//! costs a segment is walked in pieces of equal ground, each with the stride `S / c`.

use super::params::{GaitParams, TurnMode};
use super::plan::{Builder, GaitPlan, turn_cycles};
use super::pose::BodyPose;
use super::{GaitError, Pair};
use crate::map::{Cell, GridMap};
use crate::path::{self, Waypoint, keeps_clearance, wrap_angle_rad};
use crate::robot::Robot;

/// Plans the gait along the grid path `cells` on `map`: the waypoints (after the line-of-sight
/// shortcut if `params.shortcut`), the robot standing nominally on the start facing the first
/// segment, LF-RH swinging first, and the final stance on the goal facing the last segment.
pub fn plan_along_path(
    robot: &Robot,
    params: &GaitParams,
    map: &GridMap,
    cells: &[Cell],
) -> Result<GaitPlan, GaitError> {
    params.validate()?;
    if cells.is_empty() {
        return Err(GaitError::EmptyPath);
    }
    let route = if params.shortcut {
        path::shortcut(map, cells, params.clearance_m)
    } else {
        path::waypoints(map, cells)
    };
    let metrics = path::metrics(map, &route);
    let segments: Vec<Segment> = route
        .windows(2)
        .map(|pair| Segment::between(&pair[0], &pair[1]))
        .collect();
    let start = route.first().map_or(BodyPose::default(), |first| BodyPose {
        x_m: first.x_m,
        y_m: first.y_m,
        z_m: robot.nominal_height_m,
        yaw_rad: first.yaw_rad,
    });
    let arcs = corner_arcs(map, params, &segments);
    let mut builder = Builder::new(robot, params, start, Pair::LfRh)?;
    for (index, segment) in segments.iter().enumerate() {
        if index > 0 {
            let turn_rad = wrap_angle_rad(segment.heading_rad - segments[index - 1].heading_rad);
            let radius_m = arcs[index - 1].map_or(0.0, |_| params.turn_radius_m());
            builder.turn(turn_rad, radius_m)?;
        }
        let entry_m = index.checked_sub(1).and_then(|c| arcs[c]).unwrap_or(0.0);
        let exit_m = arcs.get(index).copied().flatten().unwrap_or(0.0);
        let walked_m = segment.length_m - entry_m - exit_m;
        if params.slow_on_terrain && map.has_costs() {
            for (length_m, cost) in ground_pieces(map, segment, entry_m, walked_m) {
                builder.walk(length_m, params.stride_m / f64::from(cost))?;
            }
        } else {
            builder.walk(walked_m, params.stride_m)?;
        }
    }
    Ok(builder.finish(route, Some(metrics)))
}

/// One straight piece of the robot path.
#[derive(Debug, Clone, Copy)]
struct Segment {
    start_m: [f64; 2],
    heading_rad: f64,
    length_m: f64,
}

impl Segment {
    fn between(a: &Waypoint, b: &Waypoint) -> Self {
        let (dx, dy) = (b.x_m - a.x_m, b.y_m - a.y_m);
        Self {
            start_m: a.position_m(),
            heading_rad: dy.atan2(dx),
            length_m: dx.hypot(dy),
        }
    }

    /// The point `distance_m` along the segment.
    fn at(&self, distance_m: f64) -> [f64; 2] {
        let (sin, cos) = self.heading_rad.sin_cos();
        [
            self.start_m[0] + cos * distance_m,
            self.start_m[1] + sin * distance_m,
        ]
    }
}

/// How many points per cell [`ground_pieces`] looks at along a segment.
const GROUND_SAMPLES_PER_CELL: f64 = 8.0;

/// The stretch of `segment` from `from_m` on, `length_m` long, cut into pieces of equal
/// terrain cost: `(length, cost)` in walking order. The ground is looked at every 1/8 cell, and
/// a piece ends halfway between two samples of different cost.
fn ground_pieces(map: &GridMap, segment: &Segment, from_m: f64, length_m: f64) -> Vec<(f64, u8)> {
    let samples = ((length_m / map.cell_size_m() * GROUND_SAMPLES_PER_CELL).ceil() as usize).max(1);
    let spacing_m = length_m / samples as f64;
    let cost_at = |distance_m: f64| {
        let [x, y] = segment.at(from_m + distance_m);
        map.cell_at_m(x, y).map_or(1, |cell| map.cost(cell))
    };
    let mut pieces: Vec<(f64, u8)> = Vec::new();
    let mut begin_m = 0.0;
    let mut cost = cost_at(0.5 * spacing_m);
    for sample in 1..samples {
        let next = cost_at((sample as f64 + 0.5) * spacing_m);
        if next != cost {
            let end_m = sample as f64 * spacing_m;
            pieces.push((end_m - begin_m, cost));
            (begin_m, cost) = (end_m, next);
        }
    }
    pieces.push((length_m - begin_m, cost));
    pieces
}

/// For each corner (between segments i and i + 1), the tangent length of its blended arc —
/// how much of each neighbouring segment the arc replaces — or `None` to turn in place.
/// A corner is blended when the turn mode asks for it, both segments have room for the arc
/// (after the previous corner's share), and every chord of the arc keeps `clearance_m`.
fn corner_arcs(map: &GridMap, params: &GaitParams, segments: &[Segment]) -> Vec<Option<f64>> {
    let mut arcs: Vec<Option<f64>> = Vec::with_capacity(segments.len().saturating_sub(1));
    if params.turn == TurnMode::InPlace {
        arcs.resize(segments.len().saturating_sub(1), None);
        return arcs;
    }
    let radius_m = params.turn_radius_m();
    for (corner, pair) in segments.windows(2).enumerate() {
        let (before, after) = (pair[0], pair[1]);
        let turn_rad = wrap_angle_rad(after.heading_rad - before.heading_rad);
        let tangent_m = radius_m * (turn_rad.abs() / 2.0).tan();
        let used_m = corner.checked_sub(1).and_then(|c| arcs[c]).unwrap_or(0.0);
        let fits = tangent_m.is_finite()
            && tangent_m + used_m <= before.length_m + 1e-9
            && tangent_m <= after.length_m + 1e-9;
        let clear = fits && arc_keeps_clearance(map, params, &before, turn_rad, tangent_m);
        arcs.push(clear.then_some(tangent_m));
    }
    arcs
}

/// Whether every chord of the blended arc that starts `tangent_m` before the end of `before`
/// keeps the clearance.
fn arc_keeps_clearance(
    map: &GridMap,
    params: &GaitParams,
    before: &Segment,
    turn_rad: f64,
    tangent_m: f64,
) -> bool {
    let cycles = turn_cycles(turn_rad, params);
    let step_rad = turn_rad / cycles;
    let chord_m = 2.0 * params.turn_radius_m() * (step_rad.abs() / 2.0).sin();
    let mut point = before.at(before.length_m - tangent_m);
    let mut heading_rad = before.heading_rad;
    for _ in 0..cycles as usize {
        let (sin, cos) = (heading_rad + step_rad / 2.0).sin_cos();
        let next = [point[0] + chord_m * cos, point[1] + chord_m * sin];
        if !keeps_clearance(map, point, next, params.clearance_m) {
            return false;
        }
        point = next;
        heading_rad += step_rad;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::Motion;

    /// East along row 7 from column 0 to 6, then north up column 6 to row 1, on an 8 × 8 map.
    fn l_path() -> Vec<Cell> {
        let mut cells: Vec<Cell> = (0..=6).map(|col| Cell::new(col, 7)).collect();
        cells.extend((1..=6).rev().map(|row| Cell::new(6, row)));
        cells
    }

    fn steers(plan: &GaitPlan) -> Vec<(f64, f64)> {
        plan.schedule()
            .iter()
            .filter_map(|entry| match entry.motion {
                Motion::Steer {
                    forward_m,
                    lateral_m,
                    ..
                } => Some((forward_m, lateral_m)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn corners_turn_in_place_or_blend_where_the_arc_fits_and_keeps_clearance() {
        let robot = Robot::builtin().unwrap();
        let open = GridMap::new("open", 8, 8).unwrap();
        let mut params = GaitParams::default();
        let in_place = plan_along_path(&robot, &params, &open, &l_path()).unwrap();
        assert_eq!(steers(&in_place), vec![(0.0, 0.0); 4]);
        params.turn = TurnMode::Blended;
        let blended = plan_along_path(&robot, &params, &open, &l_path()).unwrap();
        let arcs = steers(&blended);
        assert_eq!(arcs.len(), 4);
        assert!(
            arcs.iter()
                .all(|&(forward, lateral)| forward > 0.2 && lateral > 0.0)
        );
        assert!(blended.duration_s() < in_place.duration_s());
        for plan in [&in_place, &blended] {
            plan.timeline().unwrap();
            let end = plan.final_pose();
            assert!((end.x_m - 6.5).abs() < 1e-9 && (end.y_m - 6.5).abs() < 1e-9);
            assert!((end.yaw_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        }
        // An obstacle inside the corner comes within 0.44 m of the arc (the grid path keeps
        // 0.5 m): with a 0.45 m clearance the corner turns in place again.
        let mut tight = open.clone();
        tight.set_blocked(Cell::new(5, 6), true);
        params.clearance_m = 0.45;
        let fallback = plan_along_path(&robot, &params, &tight, &l_path()).unwrap();
        assert_eq!(steers(&fallback), vec![(0.0, 0.0); 4]);
    }

    /// The walks of a plan: `(distance, stride)`.
    fn walks(plan: &GaitPlan) -> Vec<(f64, f64)> {
        plan.schedule()
            .iter()
            .filter_map(|entry| match entry.motion {
                Motion::Walk {
                    distance_m,
                    stride_m,
                } => Some((distance_m, stride_m)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn the_trot_slows_on_costly_cells_unless_told_not_to() {
        let robot = Robot::builtin().unwrap();
        let mut map = GridMap::new("mud", 8, 8).unwrap();
        // Mud (cost 5) on columns 2 and 3 of the first leg, which runs east along row 7.
        for col in [2, 3] {
            map.set_cost(Cell::new(col, 7), 5).unwrap();
        }
        let mut params = GaitParams::default();
        let slow = plan_along_path(&robot, &params, &map, &l_path()).unwrap();
        let pieces = walks(&slow);
        // Floor from the centre of column 0 to the edge of column 2, mud for two cells, then
        // floor to column 6; then the second leg north.
        assert_eq!(pieces.len(), 4, "{pieces:?}");
        assert!((pieces[0].0 - 1.5).abs() < 1e-9 && (pieces[1].0 - 2.0).abs() < 1e-9);
        assert!(pieces[1].1 <= params.stride_m / 5.0 + 1e-12, "{pieces:?}");
        assert!(pieces[0].1 > params.stride_m / 2.0, "{pieces:?}");
        let end = slow.final_pose();
        assert!((end.x_m - 6.5).abs() < 1e-9 && (end.y_m - 6.5).abs() < 1e-9);
        params.slow_on_terrain = false;
        let steady = plan_along_path(&robot, &params, &map, &l_path()).unwrap();
        let floor = plan_along_path(&robot, &params, &map.without_costs(), &l_path()).unwrap();
        // The same steps; only the route's cost differs.
        assert_eq!(steady.phases(), floor.phases());
        let cost_m = |plan: &GaitPlan| plan.route_metrics().map(|m| m.cost_m);
        assert!(cost_m(&steady) > cost_m(&floor));
        assert!(slow.duration_s() > steady.duration_s() + 10.0);
    }

    #[test]
    fn the_shortcut_removes_corners_and_keeps_the_end() {
        let robot = Robot::builtin().unwrap();
        let map = GridMap::new("open", 8, 8).unwrap();
        let mut params = GaitParams {
            shortcut: true,
            ..GaitParams::default()
        };
        let plan = plan_along_path(&robot, &params, &map, &l_path()).unwrap();
        assert_eq!(plan.route().len(), 2);
        assert_eq!(plan.route_metrics().unwrap().turns, 0);
        assert_eq!(plan.steering_cycles(), 0);
        params.shortcut = false;
        let plain = plan_along_path(&robot, &params, &map, &l_path()).unwrap();
        assert_eq!(plain.route_metrics().unwrap().turns, 1);
    }

    #[test]
    fn a_one_cell_path_stands_still_and_an_empty_one_is_refused() {
        let robot = Robot::builtin().unwrap();
        let map = GridMap::new("open", 3, 3).unwrap();
        let params = GaitParams::default();
        let plan = plan_along_path(&robot, &params, &map, &[Cell::new(1, 1)]).unwrap();
        assert_eq!(plan.duration_s(), 0.0);
        let timeline = plan.timeline().unwrap();
        assert_eq!(timeline.len(), 1);
        assert_eq!(timeline[0].contact, [true; 4]);
        assert_eq!(
            plan_along_path(&robot, &params, &map, &[]),
            Err(GaitError::EmptyPath)
        );
    }
}
