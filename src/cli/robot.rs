//! `diaco robot`: prints a summary of the robot model and exports it as URDF.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::file_error::FileError;
use crate::fsutil;
use crate::robot::urdf::to_urdf;
use crate::robot::{Joint, Leg, Robot, SHIPPED_ROBOTS, ShippedRobot};

use super::{CliError, print_stdout};

/// Arguments of `diaco robot`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// The robot instead of the built-in one: a model file (`format: "diaco-robot"`), a URDF
    /// (with --robot-config, or its .toml beside it) or a shipped robot (go1, a1, anymal_c).
    #[arg(long, value_name = "FILE|NAME")]
    pub robot: Option<PathBuf>,
    /// The robot config of a URDF given with --robot (docs/gait.md#robots-from-a-urdf).
    #[arg(long, value_name = "FILE", requires = "robot")]
    pub robot_config: Option<PathBuf>,
    /// Write the model as URDF to this file (for RViz, Foxglove or rerun).
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
}

/// Loads the robot model from `path`, or the built-in one.
pub(super) fn load_robot(path: Option<&Path>) -> Result<Robot, CliError> {
    load_robot_with(path, None)
}

/// Loads the robot of `--robot` and `--robot-config`: a shipped robot by name, a URDF with
/// its config (given, or the `.toml` of the same stem beside it), a model file, or the
/// built-in model.
pub(super) fn load_robot_with(
    path: Option<&Path>,
    config: Option<&Path>,
) -> Result<Robot, CliError> {
    let Some(path) = path else {
        if config.is_some() {
            return Err(CliError::BadInput(
                "--robot-config needs the URDF as --robot".to_owned(),
            ));
        }
        return Robot::builtin()
            .map_err(|e| CliError::Failed(format!("the built-in robot model is invalid: {e}")));
    };
    let is_urdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    if let Some(shipped) = path.to_str().and_then(ShippedRobot::find)
        && !path.exists()
    {
        if config.is_some() {
            return Err(CliError::BadInput(format!(
                "--robot {}: a shipped robot brings its own config",
                shipped.key
            )));
        }
        return shipped.load().map_err(|e| {
            CliError::Failed(format!("the shipped robot {} is invalid: {e}", shipped.key))
        });
    }
    if is_urdf {
        let sidecar = Robot::config_beside(path);
        let config = config.unwrap_or(&sidecar);
        return Ok(Robot::load_urdf(path, config)?);
    }
    if config.is_some() {
        return Err(CliError::BadInput(format!(
            "--robot-config: {} is not a URDF (.urdf)",
            path.display()
        )));
    }
    let robot = Robot::load(path);
    if let Err(error) = &robot
        && !path.exists()
    {
        let names: Vec<&str> = SHIPPED_ROBOTS.iter().map(|r| r.key).collect();
        return Err(CliError::BadInput(format!(
            "{error} (the shipped robots are {})",
            names.join(", ")
        )));
    }
    Ok(robot?)
}

/// Runs `diaco robot`.
pub fn run(args: &RobotArgs) -> Result<(), CliError> {
    let robot = load_robot_with(args.robot.as_deref(), args.robot_config.as_deref())?;
    let leg = Leg::RF;
    let nominal = robot
        .leg_ik(leg, robot.nominal_foot_m(leg))
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let joints: Vec<String> = Joint::ALL
        .iter()
        .map(|&joint| format!("{} {:.3}", robot.joint_name(leg, joint), nominal.get(joint)))
        .collect();
    print_stdout(&format!(
        "{}: {:.2} kg, legs of {} + {} m, body {:.3} m above the ground; nominal {leg} joints {} rad; foot spring {}\n",
        robot.title(),
        robot.total_mass_kg(),
        robot.thigh.length_m,
        robot.shank.length_m,
        robot.nominal_height_m,
        joints.join(", "),
        if robot.foot_spring.enabled {
            "on"
        } else {
            "off"
        }
    ))?;
    if let Some(out) = &args.urdf {
        // A robot read from a URDF is written back as it was read.
        fsutil::write_atomic(out, to_urdf(&robot).as_bytes())
            .map_err(|e| FileError::io(out, &e))?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
