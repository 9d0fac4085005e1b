//! `diaco simulate`: walks a gait plan — one of the paper's presets, or the DIACO (or A*) path
//! on a map — in the Rapier3D simulation, prints a summary and writes the recorded channels.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::export::gait::read_gait_json;
use crate::export::recording::{WalkRecording, write_walk_mcap};
use crate::export::sim::{summary_json, write_sim_csv_for, write_sim_json};
use crate::gait::preset::{Preset, STEERING_TURN_DEG};
use crate::gait::{GAIT_PARAMETERS, GaitParams};
use crate::map::GridMap;
use crate::map::frame::Frame;
use crate::settings;
use crate::sim::{SIM_PARAMETERS, SimConfig, SimError, Summary, simulate};
use crate::walk::{PlannedWalk, WalkProvenance, WalkSpec};

use super::args::{WalkArgs, parse_preset, split_setting, steering_turn_deg};
use super::robot::load_robot_with;
use super::{CliError, print_json, print_stdout};

/// Simulated seconds above which a progress bar is shown.
const PROGRESS_ABOVE_S: f64 = 30.0;

/// Arguments of `diaco simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// One of the paper's experiments: steering (four 22.5° cycles in place, no feedback) or
    /// avoidance (T_sw = T_st = 5 s along the DIACO path on the built-in map, feedback on).
    #[arg(
        long,
        value_name = "NAME",
        value_parser = parse_preset,
        required_unless_present_any = ["map", "gait"],
        conflicts_with = "gait"
    )]
    pub preset: Option<Preset>,
    /// Walk this gait file (`diaco gait --json-out`) as it is; with --map its obstacles stand
    /// on the ground and the goal is checked, without it the ground is flat.
    #[arg(long, value_name = "FILE", conflicts_with = "start")]
    pub gait: Option<PathBuf>,
    /// The map, the endpoints and the planner of the path (with --preset avoidance, --map
    /// replaces the built-in map; with --gait it only places the obstacles and the goal).
    #[command(flatten)]
    pub walk: WalkArgs,
    /// Set a gait or simulation parameter, NAME=VALUE (repeatable): the names of the gait's
    /// and the simulation's parameter tables.
    #[arg(long = "set", value_name = "NAME=VALUE", help = format!(
        "Set a gait or simulation parameter, NAME=VALUE (repeatable). Gait: {}, and with \
         --preset steering turn_deg. Simulation: {}. Substeps × solver_iterations are 1 × 8 \
         unless set, or 4 × 2 with foot springs; duration_s 0 is the whole plan. The settings \
         before 1 substep of 8 iterations was the default: substeps=8, solver_iterations=1, \
         contact_recycling=on",
        settings::names(&GAIT_PARAMETERS),
        settings::names(&SIM_PARAMETERS),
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
    /// Write the recorded channels as CSV to this file.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the summary as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json_out: Option<PathBuf>,
    /// Write the walk as an MCAP recording of ROS 2 messages to this file (.mcap), for
    /// Foxglove or `ros2 bag play`: the map, the plan, tf of every link, joint states, the
    /// URDF, the CoM track and foot contacts (docs/ros.md).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Print the summary as JSON on stdout instead of a line of text.
    #[arg(long)]
    pub json: bool,
}

/// A bad setting or an unsampleable plan comes from the user's input: bad input.
impl From<SimError> for CliError {
    fn from(error: SimError) -> Self {
        match error {
            SimError::Build => CliError::Failed(error.to_string()),
            _ => CliError::BadInput(error.to_string()),
        }
    }
}

/// Runs `diaco simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let robot = load_robot_with(args.robot.as_deref(), args.robot_config.as_deref())?;
    let steering = args.preset == Some(Preset::Steering);
    let gait_file = match &args.gait {
        Some(path) => Some((path, read_gait_json(path, &robot)?)),
        None => None,
    };
    let mut params = args
        .preset
        .map_or_else(GaitParams::default, Preset::params)
        .scaled_for(&robot);
    let mut config = SimConfig {
        // Feedback follows a route: the avoidance walk, a map's path, a gait file with one.
        feedback: gait_file
            .as_ref()
            .map_or(!steering, |(_, file)| !file.plan.route().is_empty()),
        foot_spring: robot.foot_spring.enabled,
        ..SimConfig::default()
    };
    let mut turn_deg = STEERING_TURN_DEG;
    for setting in &args.settings {
        let (name, value) = split_setting(setting)?;
        let gait_setting = GaitParams::NAMES.contains(&name) || name == "turn_deg";
        if let Some((path, _)) = &gait_file
            && gait_setting
        {
            return Err(CliError::BadInput(format!(
                "--set {name}: the gait comes from {} as it is; change it with diaco gait --set",
                path.display()
            )));
        }
        if name == "turn_deg" {
            turn_deg = steering_turn_deg(value, steering)?;
        } else if !config.set(name, value)? {
            if !GaitParams::NAMES.contains(&name) {
                return Err(CliError::BadInput(format!(
                    "--set {name}: unknown parameter (gait: {}, turn_deg; simulation: {})",
                    GaitParams::NAMES.join(", "),
                    SimConfig::NAMES.join(", ")
                )));
            }
            params.set(name, value)?;
        }
    }
    params.validate()?;
    config.validate()?;
    let walk = if let Some((path, file)) = gait_file {
        let map = args.walk.load_map()?;
        let walked_origin = map.as_ref().and_then(GridMap::origin_m);
        if file.origin_m.is_some() && file.origin_m != walked_origin {
            eprintln!(
                "warning: {}: its poses are given from the map origin {:?}, but the map walked on has {:?}",
                path.display(),
                file.origin_m.unwrap_or_default(),
                walked_origin.unwrap_or_default()
            );
        }
        let plan = file.plan;
        let provenance = WalkProvenance::gait_file(path, map.as_ref(), args.walk.map.as_deref());
        PlannedWalk {
            plan,
            map,
            provenance,
        }
    } else if steering {
        if args.walk.map.is_some() {
            return Err(CliError::BadInput(
                "--preset steering turns in place and takes no --map".to_owned(),
            ));
        }
        PlannedWalk::plan(&robot, &params, WalkSpec::Steering { turn_deg })?
    } else {
        let spec = args
            .walk
            .on_map(args.preset, None, false, (&robot, &params))?;
        PlannedWalk::plan(&robot, &params, spec)?
    };
    let clearance_m = if args.gait.is_some() {
        walk.plan.params().clearance_m
    } else {
        params.clearance_m
    };
    if let Some(problem) = walk.clearance_problem(clearance_m) {
        eprintln!("warning: {problem}");
    }
    let PlannedWalk {
        plan,
        map,
        provenance: source,
    } = walk;
    let horizon_s = config.horizon_s(&plan);
    let target = if horizon_s > PROGRESS_ABOVE_S {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(horizon_s.ceil() as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} s simulated, {elapsed} ({eta} left)")
    {
        bar.set_style(style);
    }
    let frame = map.as_ref().map_or(Frame::IDENTITY, GridMap::frame);
    let run = simulate(&plan, map.as_ref(), &config, &mut |t_s| {
        bar.set_position(t_s as u64);
    })?;
    bar.finish_and_clear();
    if let Some(out) = &args.out {
        write_sim_csv_for(out, &run.records, &frame, plan.robot())?;
        eprintln!("wrote {}", out.display());
    }
    if let Some(out) = &args.json_out {
        write_sim_json(out, &run.summary, &config, &source, &frame)?;
        eprintln!("wrote {}", out.display());
    }
    if let Some(out) = &args.mcap {
        let clock = Instant::now();
        let recording = WalkRecording {
            robot: plan.robot(),
            map: map.as_ref(),
            route: plan.route(),
            records: &run.records,
        };
        let size = write_walk_mcap(out, &recording)?;
        eprintln!(
            "wrote {}: {} messages, {} bytes in {:.2} s",
            out.display(),
            size.messages,
            size.bytes,
            clock.elapsed().as_secs_f64()
        );
    }
    if args.json {
        print_json(&summary_json(&run.summary, &config, &source, &frame))?;
    } else {
        print_stdout(&format!("{}\n", one_line(&run.summary)))?;
    }
    eprintln!("{}", speed_line(&run.summary));
    let failures = run.summary.failures();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(CliError::WalkFailed(format!(
            "the walk failed: {}",
            failures.join(", ")
        )))
    }
}

/// How fast the run went, for the end of the output (on stderr, so `--json` stays JSON).
fn speed_line(s: &Summary) -> String {
    format!(
        "simulate: {:.1} s simulated in {:.1} s: {:.1}× real time ({} steps of {:.5} s, {} substep(s) × {} solver iterations)",
        s.sim_time_s,
        s.wall_time_s,
        s.real_time_factor,
        s.steps,
        s.step_s,
        s.substeps,
        s.solver_iterations
    )
}

/// The summary in one line of text.
fn one_line(s: &Summary) -> String {
    let failures = s.failures();
    let verdict = if failures.is_empty() {
        match s.reached_goal {
            Some(true) => "walked to the goal".to_owned(),
            _ => "walked the plan".to_owned(),
        }
    } else {
        format!("FAILED: {}", failures.join(", "))
    };
    let yaw = match s.yaw_ratio_percent {
        Some(percent) => format!(
            "yaw {:.1}° of {:.1}° commanded ({percent:.1} %)",
            s.achieved_yaw_deg, s.commanded_yaw_deg
        ),
        None => format!("yaw {:.1}°", s.achieved_yaw_deg),
    };
    // Time per terrain class, when the robot walked on more than plain floor.
    let terrain = if s.time_per_terrain.iter().any(|t| t.cost > 1) {
        let times: Vec<String> = s
            .time_per_terrain
            .iter()
            .map(|t| format!("{} {:.1} s", t.class, t.time_s))
            .collect();
        format!("; time on {}", times.join(", "))
    } else {
        String::new()
    };
    format!(
        "simulate: {verdict}; {:?} after {:.1} s; {yaw}; max tilt {:.1}°, body height {:.3}–{:.3} m; {}; path deviation max {:.3} m, mean {:.3} m{terrain}",
        s.status,
        s.sim_time_s,
        s.max_tilt_deg,
        s.min_body_height_m,
        s.max_body_height_m,
        s.obstacle_contacts_text(),
        s.max_path_deviation_m,
        s.mean_path_deviation_m,
    )
}
