//! `diaco scen MAP SCEN`: runs every scenario of a MovingAI `.scen` file.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::file_error::FileError;
use crate::fsutil::read_text;
use crate::map::formats::scen::parse;
use crate::plan::scenarios::run_scenarios;

use super::plan::Algorithm;
use super::{CliError, MapArgs, print_json, print_stdout};

/// Arguments of `diaco scen`.
#[derive(Debug, Args)]
pub struct ScenArgs {
    /// The map the scenarios are for.
    #[command(flatten)]
    pub map: MapArgs,
    /// The MovingAI .scen file.
    pub scen: PathBuf,
    /// The planner to check against the optimal lengths.
    #[arg(long, value_enum, default_value_t = Algorithm::Astar)]
    pub algo: Algorithm,
    /// Run only the first N scenarios.
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `diaco scen`. Exits 1 when any scenario's length differs from its optimum.
pub fn run(args: &ScenArgs) -> Result<(), CliError> {
    let map = args.map.load_without_endpoints()?;
    let text = read_text(&args.scen)?;
    let mut scenarios = parse(&text).map_err(|e| FileError::parse(&args.scen, e))?;
    if let Some(limit) = args.limit {
        scenarios.truncate(limit);
    }
    let report = match args.algo {
        Algorithm::Astar => run_scenarios(&map, &scenarios),
        other => {
            return Err(CliError::BadInput(format!(
                "scen checks optimal lengths, so it runs astar only, not {}",
                other.name()
            )));
        }
    }
    .map_err(|e| FileError::parse(&args.scen, e))?;
    if args.json {
        print_json(&json!({
            "algorithm": args.algo.name(),
            "map": map.name(),
            "scenarios": report.scenarios,
            "mismatched": report.mismatched.len(),
            "mismatched_lines": report.mismatched,
            "max_abs_error": report.max_abs_error,
            "elapsed_ms": report.elapsed_ms,
        }))?;
    } else {
        print_stdout(&format!(
            "{}: {} scenarios, {} mismatched, max |error| {:.3e}, {:.3} ms\n",
            map.name(),
            report.scenarios,
            report.mismatched.len(),
            report.max_abs_error,
            report.elapsed_ms
        ))?;
    }
    if report.mismatched.is_empty() {
        Ok(())
    } else {
        Err(CliError::Failed(format!(
            "{}: {} scenarios differ from their optimum (lines {:?})",
            args.scen.display(),
            report.mismatched.len(),
            report.mismatched
        )))
    }
}
