//! The Robot tab's 3D scene: built from the shown walk (its map, obstacles and route, or a
//! flat ground for the steering experiment) and posed at the playback time.

use crate::app::robot::{RobotState, ShownWalk};
use crate::path::Waypoint;
use crate::render::camera::Camera;
use crate::render::scene3d::Scene3d;

/// Squares of the flat ground under a walk without a map, and their side in metres.
const FLAT_GROUND: (usize, f64) = (8, 0.5);
/// The still part of the scene of `shown`: the map's obstacles with the route the gait walks,
/// or a flat ground around the start of a walk without a map.
fn still_scene(shown: &ShownWalk<'_>) -> Option<Scene3d> {
    let gait = shown.gait?;
    let mut scene = match &gait.map {
        Some(map) => Scene3d::new(map, &[]),
        None => {
            let start = gait.plan.initial_pose();
            let (cells, side_m) = FLAT_GROUND;
            Scene3d::flat([start.x_m, start.y_m], cells, side_m)
        }
    };
    scene.path_m = gait.plan.route().iter().map(Waypoint::position_m).collect();
    Some(scene)
}

impl RobotState {
    /// The 3D scene of the shown walk at the playback time, with the view's camera (the first
    /// time: [`Camera::opening`] for a walk on a map — over the whole map, or following the
    /// robot on a large one — and close on the robot for a walk on the spot); `None` before
    /// there is a walk or a robot.
    pub fn scene_and_camera(&mut self) -> Option<(&Scene3d, &mut Camera)> {
        let revision = self.walk_revision;
        let previous = self.scene.take();
        let (key, mut scene) = match previous {
            Some((key, scene)) if key == revision => (key, scene),
            previous => {
                let scene = still_scene(&self.shown())?;
                // Another ground (a new map, or the steering experiment) is framed anew.
                let same_ground = previous.is_some_and(|(_, old)| {
                    old.origin_m == scene.origin_m && old.size_m == scene.size_m
                });
                if !same_ground {
                    self.camera = None;
                }
                (revision, scene)
            }
        };
        let robot = self.robot.as_ref().ok()?;
        let shown = self.shown();
        scene.show(robot, &shown.trajectory()?, self.playback.t_s);
        let on_a_map = shown.gait.is_some_and(|gait| gait.map.is_some());
        let camera = self.camera.get_or_insert_with(|| {
            if on_a_map {
                Camera::opening(&scene)
            } else {
                Camera::close_up(&scene)
            }
        });
        let (_, scene) = self.scene.insert((key, scene));
        Some((scene, camera))
    }

    /// Switches the 3D view's follow camera on or off (F); nothing before the view is shown.
    pub fn toggle_follow(&mut self) {
        if let (Some(camera), Some((_, scene))) = (&mut self.camera, &self.scene) {
            camera.set_follow(scene, !camera.follow);
        }
    }
}
