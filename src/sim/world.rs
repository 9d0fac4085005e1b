//! The physics world: Z up, gravity, a flat ground and the map's obstacle cells merged into a
//! few boxes (SPEC §7).

use rapier3d::prelude::*;

use crate::map::GridMap;
use crate::map::rects::merge_obstacles;

/// Height of an obstacle box, in metres.
pub const OBSTACLE_HEIGHT_M: f64 = 0.5;
/// Thickness of the ground slab under z = 0, in metres.
const GROUND_THICKNESS_M: f32 = 0.1;
/// How far the ground reaches beyond the map (or, without a map, from the origin), in metres.
const GROUND_MARGIN_M: f64 = 20.0;

/// The scene's colliders meet only the robot's.
const SCENE_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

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
        merge_obstacles(map)
            .into_iter()
            .map(|rect| {
                let [[x0, y0], [x1, y1]] = rect.extent_m(map);
                let (hx, hy) = ((x1 - x0) / 2.0, (y1 - y0) / 2.0);
                world.colliders.insert(
                    ColliderBuilder::cuboid(hx as f32, hy as f32, (OBSTACLE_HEIGHT_M / 2.0) as f32)
                        .translation(Vector::new(
                            (x0 + hx) as f32,
                            (y0 + hy) as f32,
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
