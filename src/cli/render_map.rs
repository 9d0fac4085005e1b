//! `diaco render-map`: the map with its layers (or a run's pheromone at an iteration, or the
//! whole run as an animation) to PNG or GIF, on wgpu without a window.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, ValueEnum};
use image::RgbaImage;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::export::table::{OrBlank, csv_text};
use crate::file_error::FileError;
use crate::fsutil::write_atomic;
use crate::gait::GaitParams;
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
use crate::render::colormap::{Scale, ValueRange};
use crate::render::gpu::write_png;
use crate::render::layers::{FieldLayer, LayerSet, MapScene, SceneData, compose_in_range};
use crate::render::map_shapes::{LEGEND_WIDTH_PX, fit_scale};
use crate::render::offscreen::Offscreen;
use crate::robot::Robot;
use crate::walk::Footprint;

use super::{CliError, MapArgs, print_stdout};

use super::render::{Size, open_device};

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
    fn one_field_layer_at_most() {
        let set = layer_set(&[LayerName::Eta, LayerName::Paths], ScaleName::Linear).unwrap();
        assert_eq!(set.field, FieldLayer::Heuristic);
        assert!(set.optimal && set.best_so_far && !set.iteration_worst && !set.grid_lines);
        assert!(layer_set(&[LayerName::Eta, LayerName::Tau0], ScaleName::Log).is_err());
    }
}
