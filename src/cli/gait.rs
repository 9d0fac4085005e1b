//! `diaco gait`: plans the trot and steering gait along a path — planned on a map, read from a
//! path file, or one of the paper's presets — and writes the CSV and JSON of SPEC §8.

use std::path::PathBuf;

use clap::{ArgGroup, Args};

use crate::export::gait::{write_gait_csv_for, write_gait_json};
use crate::gait::preset::{Preset, STEERING_TURN_DEG};
use crate::gait::{GAIT_PARAMETERS, GaitError, GaitParams};
use crate::map::GridMap;
use crate::map::frame::Frame;
use crate::settings;
use crate::walk::{PlannedWalk, WalkSpec};

use super::args::{WalkArgs, parse_preset, split_setting, steering_turn_deg};
use super::robot::load_robot_with;
use super::{CliError, print_stdout};

/// Arguments of `diaco gait`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("ground").args(["map", "preset"]).required(true).multiple(true)))]
pub struct GaitArgs {
    /// The map, the endpoints and the planner of the path (with --preset avoidance, --map
    /// replaces the preset's built-in 20×20 map).
    #[command(flatten)]
    pub walk: WalkArgs,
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
    /// Set a gait parameter, NAME=VALUE (repeatable): the names of the gait's parameter table.
    #[arg(long = "set", value_name = "NAME=VALUE", help = format!(
        "Set a gait parameter, NAME=VALUE (repeatable): {}; with --preset steering also \
         turn_deg (default {STEERING_TURN_DEG})",
        settings::names(&GAIT_PARAMETERS),
    ))]
    pub settings: Vec<String>,
    /// The robot instead of the built-in one: a model file (`format: "diaco-robot"`), a URDF
    /// (with --robot-config, or its .toml beside it) or a shipped robot (go1, a1, anymal_c);
    /// the stride and step height scale with its legs (docs/gait.md#robots-from-a-urdf).
    #[arg(long, value_name = "FILE|NAME")]
    pub robot: Option<PathBuf>,
    /// The robot config of a URDF given with --robot: which chains are the legs.
    #[arg(long, value_name = "FILE", requires = "robot")]
    pub robot_config: Option<PathBuf>,
    /// Write the timeline as CSV to this file.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the parameters and the cycle schedule as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json_out: Option<PathBuf>,
}

/// A gait that cannot be planned comes from the user's parameters, path or robot: bad input.
impl From<GaitError> for CliError {
    fn from(error: GaitError) -> Self {
        CliError::BadInput(error.to_string())
    }
}

/// Runs `diaco gait`.
pub fn run(args: &GaitArgs) -> Result<(), CliError> {
    let robot = load_robot_with(args.robot.as_deref(), args.robot_config.as_deref())?;
    let mut params = args
        .preset
        .map_or_else(GaitParams::default, Preset::params)
        .scaled_for(&robot);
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
    let spec = if args.preset == Some(Preset::Steering) {
        if args.walk.map.is_some() {
            return Err(CliError::BadInput(
                "--preset steering turns in place and takes no --map or --path".to_owned(),
            ));
        }
        WalkSpec::Steering { turn_deg }
    } else {
        args.walk.on_map(
            args.preset,
            args.path.as_deref(),
            args.corner_cutting,
            (&robot, &params),
        )?
    };
    let walk = PlannedWalk::plan(&robot, &params, spec)?;
    if let Some(problem) = walk.clearance_problem(params.clearance_m) {
        eprintln!("warning: {problem}");
    }
    let plan = &walk.plan;
    let timeline = plan.timeline()?;
    let frame = walk.map.as_ref().map_or(Frame::IDENTITY, GridMap::frame);
    write_gait_csv_for(&args.out, &timeline, &frame, &robot)?;
    eprintln!("wrote {}", args.out.display());
    if let Some(json_out) = &args.json_out {
        write_gait_json(json_out, plan, &walk.provenance, &frame)?;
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
