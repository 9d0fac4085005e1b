//! The Robot tab's 3D scene: built from the shown walk (its map, obstacles and route, or a
//! flat ground for the steering experiment), posed at the playback time, and the studio's
//! commands that export it as a PNG frame or a PNG sequence (the job is
//! [`super::frame_export`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::dialogs::DialogPurpose;
use super::frame_export::{FrameExport, FrameJob, FrameTarget, sequence_times_s};
use super::robot::{RobotState, ShownWalk};
use super::studio::Studio;
use crate::path::Waypoint;
use crate::render::camera::Camera;
use crate::render::scene3d::{Motion, Scene3d};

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

/// The motion of `shown`: the recorded log once there is one, else the planned timeline.
fn motion<'a>(shown: &ShownWalk<'a>) -> Option<Motion<'a>> {
    match (shown.simulation, shown.gait) {
        (Some(sim), _) if !sim.records.is_empty() => Some(Motion::Sim(&sim.records)),
        (_, Some(gait)) => Some(Motion::Gait(&gait.timeline)),
        _ => None,
    }
}

impl RobotState {
    /// The 3D scene of the shown walk at the playback time, with the view's camera (the first
    /// time: over the whole map for a walk on a map, close on the robot for a walk on the
    /// spot); `None` before there is a walk or a robot.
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
        scene.show(robot, motion(&shown)?, self.playback.t_s);
        let on_a_map = shown.gait.is_some_and(|gait| gait.map.is_some());
        let camera = self.camera.get_or_insert_with(|| {
            if on_a_map {
                Camera::overview(&scene)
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

impl Studio {
    /// Exports the 3D view at the playback time as a PNG (1280 × 720, the view's camera).
    pub fn export_frame_png(&mut self) {
        let suggested = PathBuf::from(format!("{}-3d.png", self.walk_name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportFrame, &suggested) else {
            return;
        };
        let t_s = self.robot.playback.t_s;
        self.start_frame_export(vec![t_s], FrameTarget::One(out));
    }

    /// Exports the shown walk as a numbered PNG sequence next to the chosen file, one frame
    /// every [`SEQUENCE_STEP_S`] of the walk (at most [`MAX_SEQUENCE_FRAMES`]).
    pub fn export_walk_pngs(&mut self) {
        let suggested = PathBuf::from(format!("{}-frames.png", self.walk_name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportFrameSequence, &suggested) else {
            return;
        };
        let dir = out
            .parent()
            .filter(|dir| !dir.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        let stem = out
            .file_stem()
            .map_or_else(|| "frame".to_owned(), |s| s.to_string_lossy().into_owned());
        let times_s = sequence_times_s(self.robot.shown().end_s());
        self.start_frame_export(times_s, FrameTarget::Sequence { dir, stem });
    }

    /// Starts rendering `times_s` of the shown walk to `target` in the background.
    fn start_frame_export(&mut self, times_s: Vec<f64>, target: FrameTarget) {
        if self.robot.simulating() {
            self.fail("The simulation is still running: wait for it or cancel it first");
            return;
        }
        let Some(robot) = self.robot_model() else {
            return;
        };
        let Some((scene, camera)) = self.robot.scene_and_camera() else {
            self.fail("No walk to draw yet: plan a path or choose the steering experiment");
            return;
        };
        let (scene, camera) = (scene.clone(), *camera);
        let shown = self.robot.shown();
        let (records, samples) = match motion(&shown) {
            Some(Motion::Sim(records)) => (records.to_vec(), Vec::new()),
            Some(Motion::Gait(samples)) => (Vec::new(), samples.to_vec()),
            None => return,
        };
        let job = FrameJob {
            scene,
            camera,
            robot,
            records,
            samples,
            times_s,
            target,
        };
        let total = job.times_s.len();
        self.robot.frame_export = Some(FrameExport::start(job, Arc::clone(&self.wake)));
        self.inform(format!(
            "Rendering {total} frame(s) in the background (Esc cancels)"
        ));
    }

    /// Takes in the export's news; reports its end. Returns whether anything changed.
    pub(super) fn poll_frame_export(&mut self) -> bool {
        let Some(export) = &mut self.robot.frame_export else {
            return false;
        };
        let before = export.done;
        match export.poll() {
            Some(outcome) => {
                self.robot.frame_export = None;
                match outcome {
                    Ok(text) => self.inform(text),
                    Err(text) => self.fail(text),
                }
                true
            }
            None => export.done != before,
        }
    }
}
