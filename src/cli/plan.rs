//! `diaco plan MAP`: plans one path and prints or exports it.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde_json::json;

use crate::export::path::{PathProvenance, write_path};
use crate::map::MoveRule;
use crate::plan::astar::astar;

use super::{CliError, MapArgs, print_json};

/// The planners the command line offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Algorithm {
    /// A* with the octile heuristic: the optimal path, the reference for every other planner.
    Astar,
}

impl Algorithm {
    /// The name used in files and JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Astar => "astar",
        }
    }
}

/// Arguments of `diaco plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The map and its start/goal flags.
    #[command(flatten)]
    pub map: MapArgs,
    /// The planner.
    #[arg(long, value_enum, default_value_t = Algorithm::Astar)]
    pub algo: Algorithm,
    /// Allow diagonal moves past obstacle corners (the classic MATLAB rule; off by default).
    #[arg(long)]
    pub corner_cutting: bool,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Write the path to this file: .json (cells, grid numbers, waypoints) or .csv.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Runs `diaco plan`.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    let map = args.map.load()?;
    let rule = MoveRule::from_corner_cutting(args.corner_cutting);
    let began = Instant::now();
    let path = match args.algo {
        Algorithm::Astar => astar(&map, map.start(), map.goal(), rule),
    };
    let elapsed_ms = began.elapsed().as_secs_f64() * 1e3;
    let provenance = PathProvenance {
        algorithm: args.algo.name().to_owned(),
        parameters: json!({ "allow_corner_cutting": args.corner_cutting }),
        seed: None,
    };
    if args.json {
        print_json(&json!({
            "algorithm": provenance.algorithm,
            "map": map.name(),
            "start": map.start(),
            "goal": map.goal(),
            "found": path.is_some(),
            "length": path.as_ref().map(|p| p.length),
            "path": path.as_ref().map(|p| p.cells.clone()).unwrap_or_default(),
            "grid_numbers": path.as_ref().map(|p| p.grid_numbers(&map)).unwrap_or_default(),
            "elapsed_ms": elapsed_ms,
        }))?;
    }
    let Some(path) = path else {
        return Err(CliError::NoPath(format!(
            "{}: no path from start {} to goal {}",
            args.map.map.display(),
            map.start(),
            map.goal()
        )));
    };
    if !args.json {
        println!(
            "{}: {} path of length {:.6} ({} cells) from {} to {} in {elapsed_ms:.3} ms",
            map.name(),
            provenance.algorithm,
            path.length,
            path.cells.len(),
            map.start(),
            map.goal()
        );
    }
    if let Some(out) = &args.out {
        write_path(out, &map, &path, &provenance)?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
