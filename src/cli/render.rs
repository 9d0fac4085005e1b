//! `diaco render` (the 3D scene to PNG, one frame or a numbered sequence) and
//! `diaco render-map` (the map with its layers to PNG), both on wgpu without a window.

use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

use clap::{ArgGroup, Args, ValueEnum};
use image::RgbaImage;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::export::gait::read_gait_csv;
use crate::export::sim::read_sim_csv;
use crate::export::table::{OrBlank, csv_text};
use crate::file_error::FileError;
use crate::fsutil::write_atomic;
use crate::gait::{GaitParams, plan_along_path};
use crate::map::clearance::ClearanceField;
use crate::map::{Cell, GridMap};
use crate::plan::astar::astar;
use crate::plan::colony::{CellField, Colony, ColonyError, cell_field};
use crate::plan::history::PheromoneSnapshot;
use crate::plan::params::Parameters;
use crate::plan::run_file::RunFile;
use crate::render::animation::{
    Gif, Palette, delay_cs, palette_samples, with_progress_bar, write_frame,
};
use crate::render::camera::Camera;
use crate::render::colormap::{Scale, ValueRange};
use crate::render::gpu::{RenderError, write_png};
use crate::render::layers::{FieldLayer, LayerSet, MapScene, SceneData, compose_in_range};
use crate::render::map_shapes::{LEGEND_WIDTH_PX, fit_scale};
use crate::render::offscreen::Offscreen;
use crate::render::scene3d::Scene3d;
use crate::robot::Robot;
use crate::walk::{Footprint, Trajectory};

use super::args::{WalkArgs, parse_sides};
use super::robot::load_robot;
use super::{CliError, MapArgs, print_stdout};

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
fn open_device() -> Result<(Offscreen, f64), CliError> {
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

/// A layer of `diaco render-map --layers`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LayerName {
    /// The pheromone of the shown iteration as a heat map (τ(0) without --run).
    Pheromone,
    /// The initial pheromone τ(0) as a heat map.
    Tau0,
    /// The heuristic η as a heat map.
    Eta,
    /// Lines between cells.
    Grid,
    /// Paper grid numbers in the cells.
    Numbers,
    /// The artificial potential field's arrows.
    Apf,
    /// The iteration's best path, the best so far and the A* optimum.
    Paths,
    /// The shown iteration's best path.
    Best,
    /// The shown iteration's worst path.
    Worst,
    /// The best path found up to the shown iteration.
    BestSoFar,
    /// The A* optimal path.
    Optimal,
    /// The built-in robot's footprint band: cells too near an obstacle for it (orange), and
    /// the inflation cost beyond them (lighter).
    Footprint,
}

/// Linear or logarithmic heat map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScaleName {
    /// Linear.
    Linear,
    /// Logarithmic.
    Log,
}

/// Arguments of `diaco render-map`.
#[derive(Debug, Args)]
pub struct RenderMapArgs {
    /// The map.
    #[command(flatten)]
    pub map: MapArgs,
    /// Show this run (`diaco plan --save-run run.json`) on the map: its pheromone and paths.
    #[arg(long, value_name = "FILE")]
    pub run: Option<PathBuf>,
    /// The iteration shown, from 1 (default: the last).
    #[arg(long, value_name = "K", requires = "run")]
    pub iter: Option<usize>,
    /// The layers, comma-separated: at most one of pheromone, tau0, eta; and grid, numbers,
    /// apf, paths (= best, best-so-far, optimal), best, worst, best-so-far, optimal.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "pheromone,grid,paths"
    )]
    pub layers: Vec<LayerName>,
    /// The heat map's scale.
    #[arg(long, value_enum, default_value_t = ScaleName::Log)]
    pub scale: ScaleName,
    /// The largest picture, map and legend, in pixels (cells stay square).
    #[arg(long, value_name = "WxH", default_value = "1024x1024")]
    pub size: Size,
    /// The PNG to write (the iteration of --iter).
    #[arg(long, value_name = "FILE", required_unless_present_any = ["frames", "gif"])]
    pub out: Option<PathBuf>,
    /// Write the run's iterations into DIR as numbered PNGs (frame_00000.png, …), for
    /// `ffmpeg -framerate 10 -i DIR/frame_%05d.png run.mp4`; with frames.csv, which iteration
    /// each frame shows.
    #[arg(long, value_name = "DIR", requires = "run", conflicts_with = "iter")]
    pub frames: Option<PathBuf>,
    /// Write the run's iterations as an animated GIF (one palette for all frames; the last
    /// frame held 2 s before it loops).
    #[arg(long, value_name = "FILE", requires = "run", conflicts_with = "iter")]
    pub gif: Option<PathBuf>,
    /// Animate every n-th iteration the run file keeps (the last one always).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// Frames per second of --gif.
    #[arg(long, value_name = "FPS", default_value_t = 10.0)]
    pub fps: f64,
}

/// The layer switches of `--layers` and `--scale`.
fn layer_set(names: &[LayerName], scale: ScaleName) -> Result<LayerSet, CliError> {
    let fields: Vec<FieldLayer> = names
        .iter()
        .filter_map(|name| match name {
            LayerName::Pheromone => Some(FieldLayer::Pheromone),
            LayerName::Tau0 => Some(FieldLayer::InitialPheromone),
            LayerName::Eta => Some(FieldLayer::Heuristic),
            _ => None,
        })
        .collect();
    if fields.len() > 1 {
        return Err(CliError::BadInput(
            "--layers: at most one of pheromone, tau0, eta".to_owned(),
        ));
    }
    let has = |name: LayerName| names.contains(&name);
    Ok(LayerSet {
        field: fields.first().copied().unwrap_or(FieldLayer::None),
        scale: match scale {
            ScaleName::Linear => Scale::Linear,
            ScaleName::Log => Scale::Log,
        },
        grid_lines: has(LayerName::Grid),
        grid_numbers: has(LayerName::Numbers),
        force_arrows: has(LayerName::Apf),
        diffusion_kernel: false,
        ant_paths: false,
        iteration_best: has(LayerName::Best) || has(LayerName::Paths),
        iteration_worst: has(LayerName::Worst),
        best_so_far: has(LayerName::BestSoFar) || has(LayerName::Paths),
        optimal: has(LayerName::Optimal) || has(LayerName::Paths),
        footprint_band: has(LayerName::Footprint),
    })
}

/// What a run shows at one iteration.
struct RunView {
    pheromone: Vec<f64>,
    best: Vec<Cell>,
    worst: Vec<Cell>,
    best_so_far: Vec<Cell>,
}

/// The pheromone and paths of `run` after iteration `iter` (default: the last).
fn run_view(run: &RunFile, file: &Path, iter: Option<usize>) -> Result<RunView, CliError> {
    let history = &run.result.history;
    let last = history.iterations.len();
    let k = iter.unwrap_or(last);
    if !(1..=last).contains(&k) {
        return Err(CliError::BadInput(format!(
            "--iter {k}: {} has iterations 1..={last}",
            file.display()
        )));
    }
    view_after(run, file, k)
}

/// The pheromone and paths of `run` after iteration `k` (0: τ(0), before the first iteration,
/// with no paths yet).
fn view_after(run: &RunFile, file: &Path, k: usize) -> Result<RunView, CliError> {
    let history = &run.result.history;
    let snapshot = history
        .snapshots
        .iter()
        .rfind(|s| s.iteration <= k)
        .ok_or_else(|| CliError::BadInput(format!("{}: no pheromone snapshot", file.display())))?;
    if snapshot.iteration != k {
        eprintln!(
            "warning: {}: the file keeps every {}th pheromone snapshot; showing the pheromone after iteration {}",
            file.display(),
            history.snapshot_stride,
            snapshot.iteration
        );
    }
    let shown = &history.iterations[..k];
    let Some(record) = shown.last() else {
        return Ok(RunView {
            pheromone: snapshot.values.iter().map(|&v| f64::from(v)).collect(),
            best: Vec::new(),
            worst: Vec::new(),
            best_so_far: Vec::new(),
        });
    };
    // The best so far is the first iteration's best path among the shortest.
    let best_so_far = shown
        .iter()
        .filter_map(|r| r.best.map(|length| (length, &r.best_path)))
        .fold(
            None,
            |best: Option<(f64, &Vec<Cell>)>, (length, path)| match best {
                Some((shortest, _)) if shortest <= length => best,
                _ => Some((length, path)),
            },
        )
        .map(|(_, path)| path.clone())
        .unwrap_or_default();
    Ok(RunView {
        pheromone: snapshot.values.iter().map(|&v| f64::from(v)).collect(),
        best: record.best_path.clone(),
        worst: record.worst_path.clone(),
        best_so_far,
    })
}

/// Runs `diaco render-map`. Only what the chosen layers show is computed: the A* optimum for
/// `optimal`, one per-cell field for the heat map, the planner's potential field for `apf`.
pub fn run_map(args: &RenderMapArgs) -> Result<(), CliError> {
    let layers = layer_set(&args.layers, args.scale)?;
    let map: GridMap = args.map.load()?;
    let run = args.run.as_deref().map(RunFile::load).transpose()?;
    if let (Some(run), Some(file)) = (&run, &args.run)
        && !run.map.same_layout(&map)
    {
        return Err(CliError::BadInput(format!(
            "{}: the run was made on another map than {} (cells, start, goal or cell size differ)",
            file.display(),
            args.map.map.display()
        )));
    }
    let params = match &run {
        Some(run) => run.parameters.clone(),
        None => Parameters::for_algorithm("diaco").map_err(|e| CliError::Failed(e.to_string()))?,
    };
    let colony_error = |e: ColonyError| CliError::BadInput(format!("{}: {e}", map.name()));
    map.validate()
        .map_err(|e| colony_error(ColonyError::Map(e)))?;
    params
        .validate()
        .map_err(|e| colony_error(ColonyError::Parameters(e)))?;
    let [width, height] = args.size.0;
    let legend_px = if layers.field == FieldLayer::None {
        0
    } else {
        LEGEND_WIDTH_PX
    };
    let map_width_px = width.saturating_sub(legend_px) as usize;
    if (layers.force_arrows || layers.grid_numbers)
        && (map.width() > map_width_px || map.height() > height as usize)
    {
        return Err(CliError::BadInput(format!(
            "--layers apf and numbers draw a mark in every cell, which cannot show when the {}x{} cells of {} are smaller than the pixels of --size {width}x{height}",
            map.width(),
            map.height(),
            map.name()
        )));
    }
    // The optimum first: its search tables are gone before the per-cell field is made.
    let optimal = layers
        .optimal
        .then(|| astar(&map, map.start(), map.goal(), params.move_rule()))
        .flatten()
        .map(|p| p.cells);
    // Only the apf layer draws the potential field; without it no colony is built at all.
    let forces: Option<Vec<[f64; 2]>> = if layers.force_arrows {
        let colony = Colony::new(&map, params.clone()).map_err(colony_error)?;
        colony
            .force_field()
            .map(|field| (0..map.len()).map(|i| field.force_at_index(i)).collect())
    } else {
        None
    };
    // The heat map of every frame but a run's pheromone, which each iteration has its own of.
    let fixed_field = match (layers.field, &run) {
        (FieldLayer::None, _) | (FieldLayer::Pheromone, Some(_)) => None,
        (FieldLayer::Pheromone, None) | (FieldLayer::InitialPheromone, _) => {
            Some(cell_field(&map, &params, CellField::InitialPheromone).map_err(colony_error)?)
        }
        (FieldLayer::Heuristic, _) => {
            Some(cell_field(&map, &params, CellField::Heuristic).map_err(colony_error)?)
        }
    };
    let band = if layers.footprint_band {
        let robot = Robot::builtin().map_err(|e| CliError::Failed(e.to_string()))?;
        Footprint::Robot
            .inflation(&robot, &GaitParams::default())
            .map(|inflation| inflation.band(&map, &ClearanceField::new(&map)))
    } else {
        None
    };
    let scene_of = |view: Option<&RunView>, range: Option<ValueRange>| {
        let mut data = SceneData {
            footprint_band: band.as_deref(),
            forces: forces.as_deref(),
            iteration_best: view.map(|v| v.best.as_slice()),
            iteration_worst: view.map(|v| v.worst.as_slice()),
            best_so_far: view.map(|v| v.best_so_far.as_slice()),
            optimal: optimal.as_deref(),
            ..SceneData::default()
        };
        let shown = match view {
            Some(view) if layers.field == FieldLayer::Pheromone => Some(view.pheromone.as_slice()),
            _ => fixed_field.as_deref(),
        };
        match layers.field {
            FieldLayer::None => {}
            FieldLayer::Pheromone => data.pheromone = shown,
            FieldLayer::InitialPheromone => data.initial_pheromone = shown,
            FieldLayer::Heuristic => data.heuristic = shown,
        }
        compose_in_range(&map, &data, &layers, range)
    };
    let (offscreen, device_s) = open_device()?;
    let started = Instant::now();
    if let (Some(run), Some(file)) = (&run, &args.run)
        && (args.frames.is_some() || args.gif.is_some())
    {
        let frames = animate_run(args, &layers, run, file, &offscreen, &scene_of)?;
        print_stdout(&format!(
            "render-map: {frames} frames on {}; device {:.2} s, {:.1} ms per frame (with files)\n",
            offscreen.gpu().describe(),
            device_s,
            1000.0 * started.elapsed().as_secs_f64() / frames.max(1) as f64
        ))?;
    }
    if let Some(out) = &args.out {
        let started = Instant::now();
        let view = match (&run, &args.run) {
            (Some(run), Some(file)) => Some(run_view(run, file, args.iter)?),
            _ => None,
        };
        let scene = scene_of(view.as_ref(), None);
        drop(view);
        let image = offscreen.render_map(&scene, fit_scale(&scene, width, height))?;
        write_png(out, &image)?;
        eprintln!("wrote {}", out.display());
        print_stdout(&format!(
            "render-map: {}x{} on {}; device {:.2} s, {:.1} ms (with PNG)\n",
            image.width(),
            image.height(),
            offscreen.gpu().describe(),
            device_s,
            1000.0 * started.elapsed().as_secs_f64()
        ))?;
    }
    Ok(())
}

/// The height of the bar under each animation frame that shows how far the run is.
const PROGRESS_BAR_PX: u32 = 6;

/// Writes `--frames` and `--gif` of `run`: one frame per iteration whose pheromone the file
/// keeps (every `--every`-th, and the last), all on one colour range so the heat map's colours
/// mean the same in every frame. Returns the number of frames.
fn animate_run(
    args: &RenderMapArgs,
    layers: &LayerSet,
    run: &RunFile,
    file: &Path,
    offscreen: &Offscreen,
    scene_of: &dyn Fn(Option<&RunView>, Option<ValueRange>) -> MapScene,
) -> Result<usize, CliError> {
    if !(args.fps.is_finite() && args.fps > 0.0) {
        return Err(CliError::BadInput(format!(
            "--fps {}: not a positive number of frames per second",
            args.fps
        )));
    }
    let snapshots = &run.result.history.snapshots;
    let every = usize::try_from(args.every).unwrap_or(usize::MAX);
    let kept: Vec<&PheromoneSnapshot> = snapshots
        .iter()
        .enumerate()
        .filter(|&(i, _)| i % every == 0 || i + 1 == snapshots.len())
        .map(|(_, snapshot)| snapshot)
        .collect();
    if kept.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: no pheromone snapshot to animate",
            file.display()
        )));
    }
    let shown: Vec<usize> = kept.iter().map(|snapshot| snapshot.iteration).collect();
    // The pheromone's colours over the range of every frame; another heat map (τ(0), η) is
    // the same in every frame and keeps its own.
    let range = (layers.field == FieldLayer::Pheromone)
        .then(|| {
            kept.iter()
                .filter_map(|s| {
                    ValueRange::of(s.values.iter().map(|&v| f64::from(v)), layers.scale)
                })
                .reduce(|a, b| a.union(&b))
        })
        .flatten();
    let [width, height] = args.size.0;
    let picture_height = height.saturating_sub(PROGRESS_BAR_PX).max(1);
    let frame = |k: usize| -> Result<RgbaImage, CliError> {
        let view = view_after(run, file, shown[k])?;
        let scene = scene_of(Some(&view), range);
        let image = offscreen.render_map(&scene, fit_scale(&scene, width, picture_height))?;
        Ok(with_progress_bar(
            &image,
            k + 1,
            shown.len(),
            PROGRESS_BAR_PX,
        ))
    };
    let mut gif = match &args.gif {
        Some(_) => {
            let samples = palette_samples(shown.len())
                .into_iter()
                .map(frame)
                .collect::<Result<Vec<_>, _>>()?;
            let (w, h) = samples[0].dimensions();
            let palette = Palette::from_samples(&samples);
            Some(Gif::new(w, h, delay_cs(args.fps), palette).map_err(CliError::BadInput)?)
        }
        None => None,
    };
    if let Some(dir) = &args.frames {
        std::fs::create_dir_all(dir).map_err(|e| FileError::io(dir, &e))?;
    }
    let progress =
        ProgressBar::with_draw_target(Some(shown.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames, {elapsed} ({eta} left)")
    {
        progress.set_style(style);
    }
    for k in 0..shown.len() {
        let image = frame(k)?;
        if let Some(dir) = &args.frames {
            write_frame(dir, k, &image)?;
        }
        if let Some(gif) = &mut gif {
            gif.push(&image).map_err(CliError::Failed)?;
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    if let Some(dir) = &args.frames {
        let records = &run.result.history.iterations;
        let index = csv_text(
            "frame,iteration,iteration_best_length,best_so_far_length",
            |rows| {
                for (k, &iteration) in shown.iter().enumerate() {
                    // Iteration 0 is τ(0), before any ant: no lengths yet.
                    let record = iteration.checked_sub(1).and_then(|i| records.get(i));
                    rows.field(k)?;
                    rows.field(iteration)?;
                    rows.field(OrBlank(record.and_then(|r| r.best)))?;
                    rows.field(OrBlank(record.and_then(|r| r.best_so_far)))?;
                    rows.end_row()?;
                }
                Ok(())
            },
        );
        let path = dir.join("frames.csv");
        write_atomic(&path, index.as_bytes()).map_err(|e| FileError::io(&path, &e))?;
        eprintln!(
            "wrote {} frames and frames.csv to {}",
            shown.len(),
            dir.display()
        );
    }
    if let (Some(gif), Some(path)) = (gif, &args.gif) {
        let frames = gif.frames();
        gif.finish(path)?;
        eprintln!("wrote {} ({frames} frames)", path.display());
    }
    Ok(shown.len())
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

    #[test]
    fn one_field_layer_at_most() {
        let set = layer_set(&[LayerName::Eta, LayerName::Paths], ScaleName::Linear).unwrap();
        assert_eq!(set.field, FieldLayer::Heuristic);
        assert!(set.optimal && set.best_so_far && !set.iteration_worst && !set.grid_lines);
        assert!(layer_set(&[LayerName::Eta, LayerName::Tau0], ScaleName::Log).is_err());
    }
}
