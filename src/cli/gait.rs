//! `diaco gait`: plans the trot and steering gait along a path — planned on a map, read from a
//! path file, or one of the paper's presets — and writes the CSV and JSON of SPEC §8.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::export::gait::{write_gait_csv, write_gait_json};
use crate::gait::preset::{self, Preset, STEERING_TURN_DEG};
use crate::gait::{GaitError, GaitParams, GaitPlan, plan_along_path};
use crate::path::read_path_file;
use crate::robot::Robot;

use super::args::{RouteAlgorithm, plan_route, split_setting, steering_turn_deg};
use super::robot::load_robot;
use super::{CellArg, CliError, MapArgs, print_stdout};

/// Arguments of `diaco gait`.
#[derive(Debug, Args)]
pub struct GaitArgs {
    /// The map to walk: a path is planned on it, or read with --path. With --preset avoidance
    /// it replaces the preset's built-in 20×20 map.
    #[arg(long, value_name = "MAP", required_unless_present = "preset")]
    pub map: Option<PathBuf>,
    /// Start cell as COL,ROW (with --map).
    #[arg(long, value_name = "C,R", requires = "map")]
    pub start: Option<CellArg>,
    /// Goal cell as COL,ROW (with --map).
    #[arg(long, value_name = "C,R", requires = "map")]
    pub goal: Option<CellArg>,
    /// The planner of the path.
    #[arg(long, value_enum, default_value_t = RouteAlgorithm::Diaco)]
    pub algo: RouteAlgorithm,
    /// The random seed of the DIACO planners.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Let the planner cut obstacle corners diagonally (off by default).
    #[arg(long)]
    pub corner_cutting: bool,
    /// Walk a path saved by `diaco plan --out path.json` instead of planning one. The file
    /// names its map only by name, so --map must give the map it was planned on.
    #[arg(long, value_name = "FILE", requires = "map", conflicts_with_all = ["start", "goal", "corner_cutting"])]
    pub path: Option<PathBuf>,
    /// One of the paper's experiments: steering (20 s, four 22.5° cycles in place) or
    /// avoidance (T_sw = T_st = 5 s along a planned path).
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// Set a gait parameter, NAME=VALUE (repeatable): swing_s, stance_s, stride_m,
    /// step_height_m, max_turn_deg, turn (in_place|blended), shortcut (true|false),
    /// clearance_m, rate_hz; with --preset steering also turn_deg (default 90).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub settings: Vec<String>,
    /// A robot model file (`format: "diaco-robot"`) instead of the built-in one.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Write the timeline as CSV to this file.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the parameters and the cycle schedule as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json_out: Option<PathBuf>,
}

fn parse_preset(name: &str) -> Result<Preset, String> {
    Preset::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|preset| preset.name()).collect();
        format!("unknown preset {name:?} (known: {})", names.join(", "))
    })
}

/// A gait that cannot be planned comes from the user's parameters, path or robot: bad input.
impl From<GaitError> for CliError {
    fn from(error: GaitError) -> Self {
        CliError::BadInput(error.to_string())
    }
}

/// Runs `diaco gait`.
pub fn run(args: &GaitArgs) -> Result<(), CliError> {
    let robot = load_robot(args.robot.as_deref())?;
    let mut params = args.preset.map_or_else(GaitParams::default, Preset::params);
    let mut turn_deg = STEERING_TURN_DEG;
    for setting in &args.settings {
        let (name, value) = split_setting(setting)?;
        if name == "turn_deg" {
            turn_deg = steering_turn_deg(value, args.preset == Some(Preset::Steering))?;
        } else {
            params.set(name, value)?;
        }
    }
    params.validate()?;
    let (plan, source) = if args.preset == Some(Preset::Steering) {
        if args.map.is_some() {
            return Err(CliError::BadInput(
                "--preset steering turns in place and takes no --map or --path".to_owned(),
            ));
        }
        let plan = preset::steering(&robot, &params, turn_deg.to_radians())?;
        (plan, json!({ "preset": "steering", "turn_deg": turn_deg }))
    } else {
        walk_a_path(args, &robot, &params)?
    };
    let timeline = plan.timeline()?;
    write_gait_csv(&args.out, &timeline)?;
    eprintln!("wrote {}", args.out.display());
    if let Some(json_out) = &args.json_out {
        write_gait_json(json_out, &plan, &source)?;
        eprintln!("wrote {}", json_out.display());
    }
    let end = plan.final_pose();
    print_stdout(&format!(
        "gait: {:.1} s, {} samples at {} Hz, {} schedule entries ({} steering cycles); body ends at ({:.3}, {:.3}) m, yaw {:.2}°\n",
        plan.duration_s(),
        timeline.len(),
        params.rate_hz,
        plan.schedule().len(),
        plan.steering_cycles(),
        end.x_m,
        end.y_m,
        end.yaw_rad.to_degrees()
    ))?;
    Ok(())
}

/// The plan along a path: read from `--path`, or planned on `--map` (or on the avoidance
/// preset's built-in map), with a JSON note of where it came from.
fn walk_a_path(
    args: &GaitArgs,
    robot: &Robot,
    params: &GaitParams,
) -> Result<(GaitPlan, serde_json::Value), CliError> {
    let map = match &args.map {
        Some(path) => MapArgs::with_endpoints(path.clone(), args.start, args.goal).load()?,
        None => preset::avoidance_map().map_err(|e| {
            CliError::Failed(format!(
                "the avoidance preset's built-in map is invalid: {e}"
            ))
        })?,
    };
    let mut source = json!({
        "preset": args.preset.map(Preset::name),
        "map": map.name(),
        "map_file": args.map.as_ref().map(|p| p.display().to_string()),
    });
    let cells = match &args.path {
        Some(path_file) => {
            let file = read_path_file(path_file, &map)?;
            if file.map != map.name() {
                eprintln!(
                    "warning: {}: planned on map {:?}, walked on map {:?}",
                    path_file.display(),
                    file.map,
                    map.name()
                );
            }
            source["path_file"] = json!(path_file.display().to_string());
            file.cells
        }
        None => {
            source["algorithm"] = json!(args.algo.name());
            source["allow_corner_cutting"] = json!(args.corner_cutting);
            source["seed"] = json!(args.seed);
            plan_route(&map, args.algo, args.seed, args.corner_cutting)?
        }
    };
    let plan = plan_along_path(robot, params, &map, &cells)?;
    Ok((plan, source))
}
