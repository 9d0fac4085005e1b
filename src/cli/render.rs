//! `diaco render`: the 3D scene to PNG, one frame or a numbered sequence, on wgpu without a
//! window (`diaco render-map` is [`super::render_map`]).

use std::path::PathBuf;
use std::str::FromStr;
use std::time::Instant;

use clap::{ArgGroup, Args};

use crate::export::gait::read_gait_csv;
use crate::export::sim::read_sim_csv;
use crate::file_error::FileError;
use crate::gait::{GaitParams, plan_along_path};
use crate::render::animation::{Gif, Palette, delay_cs, palette_samples, write_frame};
use crate::render::camera::Camera;
use crate::render::gpu::{RenderError, write_png};
use crate::render::offscreen::Offscreen;
use crate::render::scene3d::Scene3d;
use crate::walk::Trajectory;

use super::args::{WalkArgs, parse_sides};
use super::robot::load_robot;
use super::{CliError, print_stdout};

/// The most frames one `--frames` sequence may write.
pub const MAX_FRAMES: usize = 100_000;

/// The largest side `--size` takes, pixels: at 8192 px a 3D frame's multisampled target and
/// readback pass wgpu's default 256 MiB buffer limit, so such a request is refused here, before
/// the GPU sees it.
pub const MAX_SIZE_SIDE_PX: u32 = 4096;

/// A picture size given as `WIDTHxHEIGHT`, each side within `1..=4096` pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size(pub [u32; 2]);

impl FromStr for Size {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        parse_sides(text, MAX_SIZE_SIDE_PX, "pixels").map(Size)
    }
}

/// Times `START:END:STEP` in seconds: START, START + STEP, … up to END.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frames {
    /// The first time.
    pub start_s: f64,
    /// The last time (included when a step lands on it).
    pub end_s: f64,
    /// The step.
    pub step_s: f64,
}

impl Frames {
    /// The number of frames.
    pub fn count(&self) -> usize {
        ((self.end_s - self.start_s) / self.step_s + 1e-9).floor() as usize + 1
    }

    /// The time of frame `k`.
    pub fn time_s(&self, k: usize) -> f64 {
        self.start_s + k as f64 * self.step_s
    }
}

impl FromStr for Frames {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = text.split(':').collect();
        let [start, end, step] = parts[..] else {
            return Err(format!(
                "expected START:END:STEP in seconds, found {text:?}"
            ));
        };
        let number = |part: &str| {
            crate::settings::number(part)
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{part:?} is not a finite number of seconds"))
        };
        let frames = Frames {
            start_s: number(start)?,
            end_s: number(end)?,
            step_s: number(step)?,
        };
        if frames.step_s <= 0.0 {
            return Err(format!("STEP must be positive, found {step}"));
        }
        if frames.end_s < frames.start_s {
            return Err(format!("END {end} comes before START {start}"));
        }
        if (frames.end_s - frames.start_s) / frames.step_s >= MAX_FRAMES as f64 {
            return Err(format!("more than {MAX_FRAMES} frames"));
        }
        Ok(frames)
    }
}

/// Arguments of `diaco render`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("ground").arg("map").required(true)))]
#[command(group(ArgGroup::new("sequence").multiple(true)))]
pub struct RenderArgs {
    /// The map to show (its ground, grid and obstacle boxes), its endpoints, and the planner
    /// of the drawn path (use the one the log was made with).
    #[command(flatten)]
    pub walk: WalkArgs,
    /// Pose the robot from this simulation log (`diaco simulate --out`): measured joints, body
    /// roll and pitch, the CoM trail.
    #[arg(long, value_name = "FILE", conflicts_with = "gait")]
    pub sim: Option<PathBuf>,
    /// Pose the robot from this gait timeline (`diaco gait --out`). Without --sim or --gait
    /// the gait is planned along the path with the default parameters.
    #[arg(long, value_name = "FILE")]
    pub gait: Option<PathBuf>,
    /// Draw this saved path (`diaco plan --out path.json`) instead of planning one.
    #[arg(long, value_name = "FILE")]
    pub path: Option<PathBuf>,
    /// The robot instead of the built-in one: a model file (`format: "diaco-robot"`) or a
    /// shipped robot (go1, a1, anymal_c), drawn as its URDF's links; a --sim or --gait file of
    /// a URDF robot is read by that robot's joint names.
    #[arg(long, value_name = "FILE|NAME")]
    pub robot: Option<PathBuf>,
    /// The time shown, seconds (clamped to the log).
    #[arg(
        long,
        value_name = "T",
        default_value_t = 0.0,
        conflicts_with = "frames"
    )]
    pub time: f64,
    /// Picture size in pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x720")]
    pub size: Size,
    /// orbit:AZ,EL[,DIST] (degrees counter-clockwise from east, degrees above the ground,
    /// metres from the map centre; DIST fits the map when left out), orbit (orbit:-65,40) or
    /// follow (behind the body). Default: as the app opens, follow on maps longer than 20 m
    /// (over the whole of one the robot is a speck), orbit on smaller ones.
    #[arg(long, value_name = "CAMERA")]
    pub camera: Option<String>,
    /// Render a sequence at START:END:STEP seconds into --out-dir (frame_00000.png, …)
    /// and/or --gif.
    #[arg(long, value_name = "START:END:STEP", requires = "sequence")]
    pub frames: Option<Frames>,
    /// The PNG of one frame.
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "frames",
        conflicts_with = "frames"
    )]
    pub out: Option<PathBuf>,
    /// The directory of a --frames sequence (created if missing).
    #[arg(long, value_name = "DIR", requires = "frames", group = "sequence")]
    pub out_dir: Option<PathBuf>,
    /// The --frames sequence as an animated GIF, in real time (each frame shown STEP
    /// seconds; one palette for all frames).
    #[arg(long, value_name = "FILE", requires = "frames", group = "sequence")]
    pub gif: Option<PathBuf>,
}

/// A render failure is the machine's (no adapter, a GPU error), except a bad size.
impl From<RenderError> for CliError {
    fn from(error: RenderError) -> Self {
        match error {
            RenderError::Size { .. } => CliError::BadInput(error.to_string()),
            _ => CliError::Failed(error.to_string()),
        }
    }
}

/// Opens the device, timing it.
pub(super) fn open_device() -> Result<(Offscreen, f64), CliError> {
    let started = Instant::now();
    let offscreen = Offscreen::new()?;
    Ok((offscreen, started.elapsed().as_secs_f64()))
}

/// Runs `diaco render`.
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    if !args.time.is_finite() {
        return Err(CliError::BadInput(format!(
            "--time {}: not a finite number of seconds",
            args.time
        )));
    }
    let robot = load_robot(args.robot.as_deref())?;
    let map = args.walk.map_or_avoidance()?;
    let params = GaitParams::default();
    let footprint = args
        .walk
        .footprint(None, &map, &robot)
        .inflation(&robot, &params);
    let cells = args
        .walk
        .route(&map, args.path.as_deref(), false, footprint)?
        .cells(&map)?;
    let trajectory = match (&args.sim, &args.gait) {
        (Some(sim), _) => Trajectory::Recorded(read_sim_csv(sim, &map.frame(), &robot)?.into()),
        (None, Some(gait)) => {
            Trajectory::Planned(read_gait_csv(gait, &map.frame(), &robot)?.into())
        }
        (None, None) => Trajectory::Planned(
            plan_along_path(&robot, &params, &map, &cells)?
                .timeline()?
                .into(),
        ),
    };
    let mut scene = Scene3d::new(&map, &cells);
    let camera = match &args.camera {
        Some(spec) => {
            Camera::parse(spec, &scene).map_err(|e| CliError::BadInput(format!("--camera: {e}")))?
        }
        None => Camera::opening(&scene),
    };
    let (mut offscreen, device_s) = open_device()?;
    let size = args.size.0;
    let started = Instant::now();
    let frames = match (&args.frames, &args.out_dir, &args.out) {
        (Some(frames), _, _) if args.out_dir.is_some() || args.gif.is_some() => {
            let mut frame = |k: usize| {
                scene.show(&robot, &trajectory, frames.time_s(k));
                offscreen.render_scene(&scene, &camera, size)
            };
            let mut gif = match &args.gif {
                Some(_) => {
                    let samples = palette_samples(frames.count())
                        .into_iter()
                        .map(&mut frame)
                        .collect::<Result<Vec<_>, _>>()?;
                    let palette = Palette::from_samples(&samples);
                    let delay = delay_cs(1.0 / frames.step_s);
                    Some(Gif::new(size[0], size[1], delay, palette).map_err(CliError::BadInput)?)
                }
                None => None,
            };
            if let Some(dir) = &args.out_dir {
                std::fs::create_dir_all(dir).map_err(|e| FileError::io(dir, &e))?;
            }
            for k in 0..frames.count() {
                let image = frame(k)?;
                if let Some(dir) = &args.out_dir {
                    write_frame(dir, k, &image)?;
                }
                if let Some(gif) = &mut gif {
                    gif.push(&image).map_err(CliError::Failed)?;
                }
            }
            if let Some(dir) = &args.out_dir {
                eprintln!("wrote {} frames to {}", frames.count(), dir.display());
            }
            if let (Some(gif), Some(path)) = (gif, &args.gif) {
                gif.finish(path)?;
                eprintln!("wrote {} ({} frames)", path.display(), frames.count());
            }
            frames.count()
        }
        (_, _, Some(out)) => {
            scene.show(&robot, &trajectory, args.time);
            let image = offscreen.render_scene(&scene, &camera, size)?;
            write_png(out, &image)?;
            eprintln!("wrote {}", out.display());
            1
        }
        _ => {
            return Err(CliError::BadInput(
                "give --out FILE, or --frames START:END:STEP with --out-dir DIR or --gif FILE"
                    .to_owned(),
            ));
        }
    };
    let total_s = started.elapsed().as_secs_f64();
    print_stdout(&format!(
        "render: {frames} frame(s) of {}x{} on {}; device {:.2} s, {:.1} ms per frame (with PNG)\n",
        size[0],
        size[1],
        offscreen.gpu().describe(),
        device_s,
        1000.0 * total_s / frames as f64
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_frame_ranges_parse() {
        assert_eq!("640x360".parse::<Size>(), Ok(Size([640, 360])));
        assert!("0x10".parse::<Size>().is_err());
        assert!("9000x10".parse::<Size>().is_err());
        assert!("640".parse::<Size>().is_err());
        let frames: Frames = "0:9.9:0.1".parse().unwrap();
        assert_eq!(frames.count(), 100);
        assert!((frames.time_s(99) - 9.9).abs() < 1e-9);
        assert_eq!("2:2:1".parse::<Frames>().unwrap().count(), 1);
        for bad in ["1:0:1", "0:1:0", "0:1", "0:x:1", "0:1e9:1e-9"] {
            assert!(bad.parse::<Frames>().is_err(), "{bad}");
        }
    }
}
