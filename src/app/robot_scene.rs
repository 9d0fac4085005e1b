//! The Robot tab's 3D scene: built from the shown walk (its map, obstacles and route, or a
//! flat ground for the steering experiment), posed at the playback time, and exported as a PNG
//! frame or a PNG sequence of the walk by a background job with its own headless device.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};

use super::dialogs::DialogPurpose;
use super::robot::{RobotState, ShownWalk};
use super::studio::Studio;
use crate::gait::GaitSample;
use crate::path::Waypoint;
use crate::render::camera::Camera;
use crate::render::gpu::write_png;
use crate::render::offscreen::Offscreen;
use crate::render::scene3d::{Motion, Scene3d};
use crate::robot::Robot;
use crate::sim::Record;

/// Squares of the flat ground under a walk without a map, and their side in metres.
const FLAT_GROUND: (usize, f64) = (8, 0.5);
/// Size of exported 3D pictures, pixels.
pub const EXPORT_SIZE_PX: [u32; 2] = [1280, 720];
/// A PNG sequence has a frame every this many simulated seconds, or more if the walk would
/// need more than [`MAX_SEQUENCE_FRAMES`].
pub const SEQUENCE_STEP_S: f64 = 0.5;
/// The most frames of a PNG sequence (the step grows to fit the walk).
pub const MAX_SEQUENCE_FRAMES: usize = 2000;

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

/// Where an export writes.
#[derive(Debug, Clone)]
enum FrameTarget {
    /// One picture.
    One(PathBuf),
    /// `<stem>_00000.png`, `<stem>_00001.png`, … in a directory.
    Sequence {
        /// The directory.
        dir: PathBuf,
        /// The file names' stem.
        stem: String,
    },
}

impl FrameTarget {
    /// The file of frame `k`.
    fn path(&self, k: usize) -> PathBuf {
        match self {
            FrameTarget::One(path) => path.clone(),
            FrameTarget::Sequence { dir, stem } => dir.join(format!("{stem}_{k:05}.png")),
        }
    }
}

/// What a frame export renders: its own copy of the scene and the motion, so the UI keeps
/// going while it runs.
struct FrameJob {
    scene: Scene3d,
    camera: Camera,
    robot: Robot,
    records: Vec<Record>,
    samples: Vec<GaitSample>,
    times_s: Vec<f64>,
    target: FrameTarget,
}

impl FrameJob {
    /// Renders every frame, reporting each one; stops early when `cancel` is set.
    fn run(
        mut self,
        cancel: &AtomicBool,
        report: &mpsc::Sender<ExportNews>,
    ) -> Result<String, String> {
        let mut offscreen = Offscreen::new().map_err(|e| e.to_string())?;
        let motion = if self.records.is_empty() {
            Motion::Gait(&self.samples)
        } else {
            Motion::Sim(&self.records)
        };
        for (k, &t_s) in self.times_s.iter().enumerate() {
            if cancel.load(Ordering::Relaxed) {
                return Err(format!("Export cancelled after {k} frames"));
            }
            self.scene.show(&self.robot, motion, t_s);
            let image = offscreen
                .render_scene(&self.scene, &self.camera, EXPORT_SIZE_PX)
                .map_err(|e| e.to_string())?;
            let path = self.target.path(k);
            write_png(&path, &image).map_err(|e| format!("Could not write: {e}"))?;
            // The UI may have gone; the frames are written all the same.
            let _ = report.send(ExportNews::Frame(k + 1));
        }
        Ok(match &self.target {
            FrameTarget::One(path) => format!("Wrote {}", path.display()),
            FrameTarget::Sequence { dir, stem } => format!(
                "Wrote {} frames {stem}_00000.png ... to {}",
                self.times_s.len(),
                dir.display()
            ),
        })
    }
}

/// What the export thread says.
enum ExportNews {
    /// This many frames are written.
    Frame(usize),
    /// It ended: what was written, or why not.
    Finished(Result<String, String>),
}

/// A 3D export running in the background.
#[derive(Debug)]
pub struct FrameExport {
    receiver: Receiver<ExportNews>,
    cancel: Arc<AtomicBool>,
    /// Frames written so far.
    pub done: usize,
    /// Frames to write.
    pub total: usize,
}

impl FrameExport {
    /// Asks the thread to stop after the frame it is rendering.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Takes in the thread's news: `Some(outcome)` once it has ended.
    fn poll(&mut self) -> Option<Result<String, String>> {
        loop {
            match self.receiver.try_recv() {
                Ok(ExportNews::Frame(done)) => self.done = done,
                Ok(ExportNews::Finished(outcome)) => return Some(outcome),
                Err(TryRecvError::Empty) => return None,
                Err(TryRecvError::Disconnected) => {
                    return Some(Err("The export stopped unexpectedly".to_owned()));
                }
            }
        }
    }
}

impl Drop for FrameExport {
    /// Closing the app or starting another export stops this one.
    fn drop(&mut self) {
        self.cancel();
    }
}

/// The times of a PNG sequence over a walk of `end_s` seconds: every [`SEQUENCE_STEP_S`], or
/// evenly at most [`MAX_SEQUENCE_FRAMES`], always including both ends.
pub fn sequence_times_s(end_s: f64) -> Vec<f64> {
    let step_s = SEQUENCE_STEP_S.max(end_s / (MAX_SEQUENCE_FRAMES - 1) as f64);
    let frames = (end_s / step_s - 1e-9).ceil().max(0.0) as usize + 1;
    (0..frames)
        .map(|k| (k as f64 * step_s).min(end_s))
        .collect()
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
        let (sender, receiver) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&cancel);
        let wake = Arc::clone(&self.wake);
        std::thread::spawn(move || {
            let outcome = job.run(&flag, &sender);
            let _ = sender.send(ExportNews::Finished(outcome));
            wake();
        });
        self.robot.frame_export = Some(FrameExport {
            receiver,
            cancel,
            done: 0,
            total,
        });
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
