//! Exporting the Robot tab's 3D view as a PNG frame or a PNG sequence of the walk: a
//! background job with its own headless device, progress and cancel.

use std::path::PathBuf;

use crate::app::job::{Job, Reporter, Wake};
use crate::render::camera::Camera;
use crate::render::gpu::write_png;
use crate::render::offscreen::Offscreen;
use crate::render::scene3d::Scene3d;
use crate::robot::Robot;
use crate::walk::Trajectory;

/// Size of exported 3D pictures, pixels.
pub const EXPORT_SIZE_PX: [u32; 2] = [1280, 720];
/// A PNG sequence has a frame every this many simulated seconds, or more if the walk would
/// need more than [`MAX_SEQUENCE_FRAMES`].
pub const SEQUENCE_STEP_S: f64 = 0.5;
/// The most frames of a PNG sequence (the step grows to fit the walk).
pub const MAX_SEQUENCE_FRAMES: usize = 2000;

/// Where an export writes.
#[derive(Debug, Clone)]
pub enum FrameTarget {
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

/// What a frame export renders: its own copy of the scene and the trajectory, so the UI keeps
/// going while it runs.
pub struct FrameJob {
    /// The scene, without the robot.
    pub scene: Scene3d,
    /// The camera of every frame.
    pub camera: Camera,
    /// The robot drawn.
    pub robot: Robot,
    /// The walk the robot is posed from.
    pub trajectory: Trajectory<'static>,
    /// The walk times drawn, seconds.
    pub times_s: Vec<f64>,
    /// Where the pictures go.
    pub target: FrameTarget,
}

impl FrameJob {
    /// Renders every frame, reporting each one; stops early when `cancel` is set.
    fn run(mut self, reporter: &Reporter<ExportNews>) -> Result<String, String> {
        let mut offscreen = Offscreen::new().map_err(|e| e.to_string())?;
        for (k, &t_s) in self.times_s.iter().enumerate() {
            if reporter.cancelled() {
                return Err(format!("Export cancelled after {k} frames"));
            }
            self.scene.show(&self.robot, &self.trajectory, t_s);
            let image = offscreen
                .render_scene(&self.scene, &self.camera, EXPORT_SIZE_PX)
                .map_err(|e| e.to_string())?;
            let path = self.target.path(k);
            write_png(&path, &image).map_err(|e| format!("Could not write: {e}"))?;
            // The UI may have gone; the frames written stay.
            reporter.send(ExportNews::Frame(k + 1));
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
    job: Job<ExportNews>,
    /// Frames written so far.
    pub done: usize,
    /// Frames to write.
    pub total: usize,
}

impl FrameExport {
    /// Renders `job` on a thread of its own, calling `wake` when it has news. Dropping the
    /// export (closing the app, starting another) stops it after the frame it is rendering.
    pub fn start(job: FrameJob, wake: Wake) -> Result<Self, String> {
        let total = job.times_s.len();
        let job = Job::spawn("frame-export", wake, move |reporter| {
            let outcome = job.run(reporter);
            reporter.send(ExportNews::Finished(outcome));
        })?;
        Ok(Self {
            job,
            done: 0,
            total,
        })
    }

    /// Asks the thread to stop after the frame it is rendering.
    pub fn cancel(&self) {
        self.job.cancel();
    }

    /// Takes in the thread's news: `Some(outcome)` once it has ended.
    pub fn poll(&mut self) -> Option<Result<String, String>> {
        for news in self.job.drain() {
            match news {
                ExportNews::Frame(done) => self.done = done,
                ExportNews::Finished(outcome) => return Some(outcome),
            }
        }
        self.job
            .has_ended()
            .then(|| Err("The export stopped unexpectedly".to_owned()))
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
