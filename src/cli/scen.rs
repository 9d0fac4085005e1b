//! `diaco scen MAP SCEN`: runs every scenario of a MovingAI `.scen` file, with A* (the
//! oracle check) or any colony configuration through the planning API.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::file_error::FileError;
use crate::fsutil::read_text;
use crate::map::formats::scen::parse;
use crate::plan::Planner;
use crate::plan::scenarios::{ScenarioReport, plan_scenario, run_scenarios};

use super::plan::{ColonyArgs, algorithm_value};
use super::{CliError, MapArgs, print_json, print_stdout};

/// Arguments of `diaco scen`.
#[derive(Debug, Args)]
pub struct ScenArgs {
    /// The map the scenarios are for.
    #[command(flatten)]
    pub map: MapArgs,
    /// The MovingAI .scen file.
    pub scen: PathBuf,
    /// The planner to check against the optimal lengths: astar (default), or any
    /// configuration `plan --algo` takes (aco, diaco, diaco+, the ablations).
    #[arg(long, value_name = "NAME", default_value = "astar", value_parser = algorithm_value)]
    pub algo: String,
    /// The colony's random seed (default 1).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// The ant colony's flags (colonies only).
    #[command(flatten)]
    pub colony: ColonyArgs,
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
    let report = if args.algo == "astar" {
        if args.colony.is_given() {
            return Err(CliError::BadInput(
                "--ants, --iters, --set and --moves apply only to the ant colonies".to_owned(),
            ));
        }
        run_scenarios(&map, &scenarios).map_err(|e| FileError::parse(&args.scen, e))?
    } else {
        let params = args.colony.parameters(&args.algo, None, false)?;
        colony_report(
            &map,
            &scenarios,
            &Planner::Colony(Box::new(params)),
            args.seed,
        )?
    };
    if args.json {
        print_json(&json!({
            "algorithm": args.algo,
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

/// The report of a colony configuration over `scenarios`: a scenario mismatches when its run
/// does not find the optimum.
fn colony_report(
    map: &crate::map::GridMap,
    scenarios: &[crate::map::formats::scen::Scenario],
    planner: &Planner,
    seed: u64,
) -> Result<ScenarioReport, CliError> {
    let mut report = ScenarioReport {
        scenarios: scenarios.len(),
        mismatched: Vec::new(),
        max_abs_error: 0.0,
        elapsed_ms: 0.0,
    };
    for scenario in scenarios {
        for run in plan_scenario(map, scenario, planner, &[seed])? {
            report.elapsed_ms += run.elapsed_ms;
            if let Some(length) = run.length {
                report.max_abs_error = report
                    .max_abs_error
                    .max((length - run.optimal_length).abs());
            }
            if !run.optimal {
                report.mismatched.push(run.line);
            }
        }
    }
    Ok(report)
}
