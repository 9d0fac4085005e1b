//! The `diaco` command line: one file per subcommand, exit codes shared by all of them.
//!
//! Exit codes: 0 success, 2 bad input or usage (one line `error: FILE:LINE: reason` on
//! stderr; a file named on the command line that cannot be read or written is one), 3 no path
//! exists, 4 a path exists but no ant found it, 5 the simulated walk failed, 1 anything else.

mod args;
mod bench;
mod compare;
mod convert;
mod gait;
mod generate;
#[cfg(feature = "gui")]
mod gui;
mod plan;
#[cfg(feature = "render")]
mod render;
#[cfg(feature = "render")]
mod render_map;
mod robot;
mod scen;
mod simulate;

use std::io::Write as _;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::file_error::FileError;

pub use args::{CellArg, MapArgs};

/// DIACO Studio: diffusion-improved ant colony path planning for a quadruped robot.
#[derive(Debug, Parser)]
#[command(name = "diaco", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan a path on a map and print or export it.
    Plan(plan::PlanArgs),
    /// Run every scenario of a MovingAI .scen file and compare with its optimal lengths.
    Scen(scen::ScenArgs),
    /// Convert a map between formats (chosen by the file extensions).
    Convert(convert::ConvertArgs),
    /// Write a seeded maze (corridors of any width) or random-obstacle map.
    Generate(generate::GenerateArgs),
    /// Run ACO, DIACO and its ablations on many seeds and compare their convergence.
    Compare(compare::CompareArgs),
    /// Benchmark configurations over a set of MovingAI maps and their .scen files.
    Bench(bench::BenchArgs),
    /// Plan the trot and steering gait along a path (or a preset) and export its timeline.
    Gait(gait::GaitArgs),
    /// Print the robot model and export it as URDF.
    Robot(robot::RobotArgs),
    /// Walk a gait plan (a preset or a map's planned path) in the Rapier3D simulation.
    Simulate(simulate::SimulateArgs),
    /// Render the 3D scene (map, path, robot) to PNG without a window: one frame or a sequence.
    #[cfg(feature = "render")]
    Render(render::RenderArgs),
    /// Render the map with its layers (pheromone, paths, ...) to PNG without a window.
    #[cfg(feature = "render")]
    RenderMap(render_map::RenderMapArgs),
    /// Open DIACO Studio, the desktop app (also what `diaco` alone does).
    #[cfg(feature = "gui")]
    Gui(gui::GuiArgs),
}

/// A failed command, with the exit code it maps to.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input or usage, a file named on the command line that cannot be read or written
    /// included (`--out nodir/o.json`): exit code 2.
    #[error("{0}")]
    BadInput(String),
    /// No path exists (A* proves it): exit code 3.
    #[error("{0}")]
    NoPath(String),
    /// A path exists but the colony found none within its iterations: exit code 4.
    #[error("{0}")]
    NoAntArrived(String),
    /// The simulated walk failed (the robot fell, touched an obstacle or missed the goal):
    /// exit code 5, after every output was written.
    #[error("{0}")]
    WalkFailed(String),
    /// Anything else: exit code 1.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            CliError::BadInput(_) => ExitCode::from(2),
            CliError::NoPath(_) => ExitCode::from(3),
            CliError::NoAntArrived(_) => ExitCode::from(4),
            CliError::WalkFailed(_) => ExitCode::from(5),
            CliError::Failed(_) => ExitCode::from(1),
        }
    }
}

impl From<FileError> for CliError {
    fn from(error: FileError) -> Self {
        CliError::BadInput(error.to_string())
    }
}

/// Runs a parsed command line. With no subcommand it opens the app, as `diaco gui` does (a
/// build without the app says so).
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Some(Command::Plan(args)) => plan::run(&args),
        Some(Command::Scen(args)) => scen::run(&args),
        Some(Command::Convert(args)) => convert::run(&args),
        Some(Command::Generate(args)) => generate::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Gait(args)) => gait::run(&args),
        Some(Command::Robot(args)) => robot::run(&args),
        Some(Command::Simulate(args)) => simulate::run(&args),
        #[cfg(feature = "render")]
        Some(Command::Render(args)) => render::run(&args),
        #[cfg(feature = "render")]
        Some(Command::RenderMap(args)) => render_map::run_map(&args),
        #[cfg(feature = "gui")]
        Some(Command::Gui(args)) => gui::run(&args),
        #[cfg(feature = "gui")]
        None => gui::run(&gui::GuiArgs { map: None }),
        #[cfg(not(feature = "gui"))]
        None => Err(CliError::BadInput(
            "this diaco was built without the app (`--features cli`): give a subcommand, \
             e.g. `diaco plan MAP`, or `diaco --help` for the list"
                .to_owned(),
        )),
    }
}

/// Prints a JSON value on stdout, one object.
fn print_json(value: &serde_json::Value) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| CliError::Failed(e.to_string()))?;
    print_stdout(&format!("{text}\n"))
}

/// Writes `text` to standard output without the panic of `println!`. A closed pipe
/// (`diaco plan … | head -c1`) is not an error: the reader has what it wanted, and the command
/// goes on to write its files and exit quietly. Any other failure (`> /dev/full`) is a clean
/// error.
fn print_stdout(text: &str) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(error) => Err(CliError::Failed(format!(
            "cannot write to standard output: {error}"
        ))),
    }
}
