//! `diaco robot`: prints a summary of the robot model and exports it as URDF.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::file_error::FileError;
use crate::fsutil;
use crate::robot::urdf::to_urdf;
use crate::robot::{Joint, Leg, Robot};

use super::{CliError, print_stdout};

/// Arguments of `diaco robot`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// A robot model file (`format: "diaco-robot"`) instead of the built-in one.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Write the model as URDF to this file (for RViz, Foxglove or rerun).
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
}

/// Loads the robot model from `path`, or the built-in one.
pub(super) fn load_robot(path: Option<&Path>) -> Result<Robot, CliError> {
    match path {
        Some(path) => Ok(Robot::load(path)?),
        None => Robot::builtin()
            .map_err(|e| CliError::Failed(format!("the built-in robot model is invalid: {e}"))),
    }
}

/// Runs `diaco robot`.
pub fn run(args: &RobotArgs) -> Result<(), CliError> {
    let robot = load_robot(args.robot.as_deref())?;
    let leg = Leg::RF;
    let nominal = robot
        .leg_ik(leg, robot.nominal_foot_m(leg))
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let joints: Vec<String> = Joint::ALL
        .iter()
        .map(|&joint| format!("{joint} {:.3}", nominal.get(joint)))
        .collect();
    print_stdout(&format!(
        "{}: {:.2} kg, legs of {} + {} m, body {:.3} m above the ground; nominal {leg} joints {} rad; foot spring {}\n",
        robot.name,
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
        fsutil::write_atomic(out, to_urdf(&robot).as_bytes())
            .map_err(|e| FileError::io(out, &e))?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
