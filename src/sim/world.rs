//! The physics world: Z up, gravity, a flat ground and the map's obstacle cells merged into a
//! few boxes (SPEC §7).

use rapier3d::prelude::*;

use crate::map::{Cell, GridMap};

/// Height of an obstacle box, in metres.
pub const OBSTACLE_HEIGHT_M: f64 = 0.5;
/// Thickness of the ground slab under z = 0, in metres.
const GROUND_THICKNESS_M: f32 = 0.1;
/// How far the ground reaches beyond the map (or, without a map, from the origin), in metres.
const GROUND_MARGIN_M: f64 = 20.0;

/// The scene's colliders meet only the robot's.
const SCENE_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

/// A rectangle of obstacle cells: `cols` × `rows` cells with `top_left` as its first cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellRect {
    /// The rectangle's top-left cell.
    pub top_left: Cell,
    /// Width in cells.
    pub cols: usize,
    /// Height in cells.
    pub rows: usize,
}

/// Covers the blocked cells of `map` with disjoint rectangles, greedily: the longest run along
/// a row, then as many rows below as repeat that run exactly.
pub fn merge_obstacles(map: &GridMap) -> Vec<CellRect> {
    let (width, height) = (map.width(), map.height());
    let mut covered = vec![false; width * height];
    let free = |covered: &[bool], col: usize, row: usize| {
        !map.is_blocked(Cell { col, row }) || covered[row * width + col]
    };
    let mut rects = Vec::new();
    for row in 0..height {
        for col in 0..width {
            if free(&covered, col, row) {
                continue;
            }
            let cols = (col..width)
                .take_while(|&c| !free(&covered, c, row))
                .count();
            let rows = (row..height)
                .take_while(|&r| (col..col + cols).all(|c| !free(&covered, c, r)))
                .count();
            for r in row..row + rows {
                for c in col..col + cols {
                    covered[r * width + c] = true;
                }
            }
            rects.push(CellRect {
                top_left: Cell { col, row },
                cols,
                rows,
            });
        }
    }
    rects
}

/// The static scene in a fresh world: the ground (returned) and the obstacle boxes.
pub(super) struct Scene {
    /// The ground collider.
    pub ground: ColliderHandle,
    /// The obstacle colliders.
    pub obstacles: Vec<ColliderHandle>,
}

/// Adds the ground (friction `friction`) and the obstacle boxes of `map` to `world`.
pub(super) fn build_scene(world: &mut PhysicsWorld, map: Option<&GridMap>, friction: f64) -> Scene {
    let (centre, half) = match map {
        Some(map) => {
            let s = map.cell_size_m();
            let (w, h) = (map.width() as f64 * s, map.height() as f64 * s);
            (
                [w / 2.0, h / 2.0],
                [w / 2.0 + GROUND_MARGIN_M, h / 2.0 + GROUND_MARGIN_M],
            )
        }
        None => ([0.0, 0.0], [GROUND_MARGIN_M, GROUND_MARGIN_M]),
    };
    let ground = world.colliders.insert(
        ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, GROUND_THICKNESS_M / 2.0)
            .translation(Vector::new(
                centre[0] as f32,
                centre[1] as f32,
                -GROUND_THICKNESS_M / 2.0,
            ))
            .friction(friction as f32)
            .collision_groups(SCENE_GROUPS),
    );
    let obstacles = map.map_or_else(Vec::new, |map| {
        let s = map.cell_size_m();
        merge_obstacles(map)
            .into_iter()
            .map(|rect| {
                let [x0, y_top] = [
                    rect.top_left.col as f64 * s,
                    (map.height() - rect.top_left.row) as f64 * s,
                ];
                let (hx, hy) = (rect.cols as f64 * s / 2.0, rect.rows as f64 * s / 2.0);
                world.colliders.insert(
                    ColliderBuilder::cuboid(hx as f32, hy as f32, (OBSTACLE_HEIGHT_M / 2.0) as f32)
                        .translation(Vector::new(
                            (x0 + hx) as f32,
                            (y_top - hy) as f32,
                            (OBSTACLE_HEIGHT_M / 2.0) as f32,
                        ))
                        .friction(friction as f32)
                        .collision_groups(SCENE_GROUPS),
                )
            })
            .collect()
    });
    Scene { ground, obstacles }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::formats::diaco_json;

    #[test]
    fn merged_rectangles_cover_every_blocked_cell_once_with_few_boxes() {
        let text = std::fs::read_to_string("maps/liu2017-20x20.json").unwrap();
        let map = diaco_json::parse(&text).unwrap();
        let rects = merge_obstacles(&map);
        let mut count = vec![0u8; map.width() * map.height()];
        for rect in &rects {
            for r in rect.top_left.row..rect.top_left.row + rect.rows {
                for c in rect.top_left.col..rect.top_left.col + rect.cols {
                    assert!(map.is_blocked(Cell { col: c, row: r }));
                    count[r * map.width() + c] += 1;
                }
            }
        }
        let blocked = (0..map.width() * map.height())
            .filter(|&i| map.is_blocked(map.cell_at(i)))
            .count();
        assert_eq!(
            count.iter().map(|&n| usize::from(n)).sum::<usize>(),
            blocked
        );
        assert!(count.iter().all(|&n| n <= 1));
        assert!(
            rects.len() < blocked,
            "{} boxes for {blocked} cells",
            rects.len()
        );
    }
}
