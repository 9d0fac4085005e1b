//! `diaco plan MAP`: plans one path and prints or exports it. With `--algo NAME` (any
//! configuration `compare` knows: a preset or an ablation) it runs the ant colony and reports
//! its convergence; given a run file instead of a map it re-runs the saved run and checks that
//! it reproduces. It plans through the planning API ([`crate::plan::plan`]).

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::export::path::write_path;
use crate::fsutil::read_text;
use crate::map::{GridMap, MoveRule};
use crate::plan::params::{
    ANTS, ITERATIONS, MOVES, Parameters, Switches, diaco_plus_help, switch_list_help,
};
use crate::plan::request::planner_names;
use crate::plan::run_file::RunFile;
use crate::plan::{GridPath, PathProvenance, PlanError, PlanOutcome, PlanRequest, Planner, plan};

use super::args::FootprintArgs;
use super::{CliError, MapArgs, print_json, print_stdout};

/// The value of `--algo`: `astar` or any configuration name of `compare` (a preset or an
/// ablation).
pub fn algorithm_value(text: &str) -> Result<String, String> {
    Planner::named(text)
        .map(|_| text.to_owned())
        .map_err(|e| e.to_string())
}

/// The help of `--algo`, with what `diaco+` turns on from the switch table.
fn algo_help() -> String {
    format!(
        "The planner (default astar): astar, aco, diaco, diaco+ ({}), or any ablation `compare` knows (diaco-no-init, …, diaco+-no-geodesic, …)",
        diaco_plus_help()
    )
}

/// The value of `--moves`: 4 or 8 neighbours.
fn moves_value(text: &str) -> Result<u8, String> {
    match text.trim() {
        "4" => Ok(4),
        "8" => Ok(8),
        other => Err(format!("{other:?} is not 4 or 8")),
    }
}

/// The ant colony flags shared by `plan` and `compare`.
#[derive(Debug, Clone, Default, Args)]
pub struct ColonyArgs {
    /// Ants per iteration (m; default 50).
    #[arg(long, value_name = "N", value_parser = ants_value,
          help = ANTS.flag_help("Ants per iteration (m; default 50)"))]
    pub ants: Option<usize>,
    /// Iterations (K; default 200).
    #[arg(long, value_name = "K", value_parser = iterations_value,
          help = ITERATIONS.flag_help("Iterations (K; default 200)"))]
    pub iters: Option<usize>,
    /// Set any planner parameter, e.g. `--set beta=5 --set switches.straighten=true`
    /// (repeatable; applied last).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The moves an ant (and A*) may make: 8 neighbours (the default) or 4 (no diagonals).
    #[arg(long, value_name = "4|8", value_parser = moves_value, help = MOVES.help)]
    pub moves: Option<u8>,
}

/// The value of `--ants`, within [`ANTS`]' range.
fn ants_value(text: &str) -> Result<usize, String> {
    ANTS.count_value(text)
}

/// The value of `--iters`, within [`ITERATIONS`]' range.
fn iterations_value(text: &str) -> Result<usize, String> {
    ITERATIONS.count_value(text)
}

impl ColonyArgs {
    /// Whether any flag was given.
    pub fn is_given(&self) -> bool {
        self.ants.is_some() || self.iters.is_some() || !self.set.is_empty() || self.moves.is_some()
    }

    /// The parameters of the algorithm `name` with these flags applied in order: the preset,
    /// `switches` (if given), `--ants`, `--iters`, corner cutting, `--moves`, then every
    /// `--set`.
    pub fn parameters(
        &self,
        name: &str,
        switches: Option<Switches>,
        corner_cutting: bool,
    ) -> Result<Parameters, CliError> {
        let bad = |flag: &str, error: &dyn std::fmt::Display| {
            CliError::BadInput(format!("{flag}: {error}"))
        };
        let mut params = Parameters::for_algorithm(name).map_err(|e| bad("--algo", &e))?;
        if let Some(switches) = switches {
            params.switches = switches;
        }
        if let Some(ants) = self.ants {
            params.ants = ants;
        }
        if let Some(iterations) = self.iters {
            params.iterations = iterations;
        }
        params.allow_corner_cutting |= corner_cutting;
        if let Some(moves) = self.moves {
            params.moves = moves;
        }
        params.validate().map_err(|e| {
            let flag = if self.ants.is_some() || self.iters.is_some() {
                "--ants/--iters"
            } else {
                "parameters"
            };
            bad(flag, &e)
        })?;
        for assignment in &self.set {
            params
                .set_text(assignment)
                .map_err(|e| bad(&format!("--set {assignment}"), &e))?;
        }
        Ok(params)
    }
}

/// Arguments of `diaco plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The map and its start/goal flags. A run file (`diaco-run` JSON) instead re-runs it.
    #[command(flatten)]
    pub map: MapArgs,
    /// The planner (default astar): astar, aco, diaco, diaco+, or any ablation `compare`
    /// knows (diaco-no-init, …, diaco+-no-geodesic, …).
    #[arg(long, value_name = "NAME", value_parser = algorithm_value, help = algo_help())]
    pub algo: Option<String>,
    /// Allow diagonal moves past obstacle corners (the classic MATLAB rule; off by default).
    #[arg(long)]
    pub corner_cutting: bool,
    /// The ant colony's flags.
    #[command(flatten)]
    pub colony: ColonyArgs,
    /// The random seed of the ant colony (default 1).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Which switches are on (the help lists every switch of the switch table).
    #[arg(long, value_name = "LIST|all|none", help = switch_list_help())]
    pub switches: Option<String>,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Write the path to this file: .json (cells, grid numbers, waypoints), .csv, or .yaml (a
    /// nav_msgs/msg/Path in the map frame, as `ros2 topic pub` takes it, for nav2).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Save the whole ant colony run (map, parameters, seed, history) to this JSON file.
    #[arg(long, value_name = "FILE")]
    pub save_run: Option<PathBuf>,
    /// What the path is planned for.
    #[command(flatten)]
    pub footprint: FootprintArgs,
}

impl PlanArgs {
    /// The colony-only flags that were given, for messages that refuse them.
    fn colony_flags_given(&self) -> Vec<&'static str> {
        let flags = [
            ("--ants", self.colony.ants.is_some()),
            ("--iters", self.colony.iters.is_some()),
            ("--set", !self.colony.set.is_empty()),
            ("--seed", self.seed.is_some()),
            ("--switches", self.switches.is_some()),
            ("--save-run", self.save_run.is_some()),
        ];
        flags
            .into_iter()
            .filter(|&(_, given)| given)
            .map(|(flag, _)| flag)
            .collect()
    }

    /// The saved run, when the map argument is a run file.
    fn run_file(&self) -> Result<Option<RunFile>, CliError> {
        let path = &self.map.map;
        let is_json = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if !is_json || !path.is_file() {
            return Ok(None);
        }
        let text = read_text(path)?;
        if !RunFile::is_run_file(&text) {
            return Ok(None);
        }
        Ok(Some(RunFile::load(path)?))
    }
}

/// Runs `diaco plan`.
pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    if let Some(saved) = args.run_file()? {
        return replay(args, &saved);
    }
    let name = args.algo.as_deref().unwrap_or("astar");
    // The flags and parameters are checked (ants × iterations too) before the map is read.
    let planner = if name == "astar" {
        let refused = args.colony_flags_given();
        if !refused.is_empty() {
            return Err(CliError::BadInput(format!(
                "{} apply only to the ant colonies (--algo {}, …), not astar",
                refused.join(", "),
                planner_names()[1..4].join(", ")
            )));
        }
        Planner::Astar(match args.colony.moves {
            Some(4) => MoveRule::FourNeighbour,
            _ => MoveRule::from_corner_cutting(args.corner_cutting),
        })
    } else {
        let switches = args
            .switches
            .as_deref()
            .map(Switches::parse_list)
            .transpose()
            .map_err(|e| CliError::BadInput(format!("--switches: {e}")))?;
        let params = args
            .colony
            .parameters(name, switches, args.corner_cutting)?;
        Planner::Colony(Box::new(params))
    };
    let map = args.map.load()?;
    let request = PlanRequest {
        map: &map,
        planner,
        seed: args.seed.unwrap_or(1),
        footprint: args.footprint.inflation()?,
    };
    let outcome = plan(&request).map_err(|e| cli_error(args, &map, e))?;
    report(args, &map, &request, &outcome, None)
}

/// The command line's error for `error`, its message led by the map file rather than the
/// map's name.
fn cli_error(args: &PlanArgs, map: &GridMap, error: PlanError) -> CliError {
    let file = args.map.map.display().to_string();
    let relabel = |message: String| match message.strip_prefix(&format!("{}: ", map.name())) {
        Some(rest) => format!("{file}: {rest}"),
        None => message,
    };
    match error {
        PlanError::NoPath(message) => CliError::NoPath(relabel(message)),
        PlanError::NoAntArrived(message) => CliError::NoAntArrived(relabel(message)),
        other => other.into(),
    }
}

/// Re-runs a saved run and reports whether it reproduced (exit 1 if not).
fn replay(args: &PlanArgs, saved: &RunFile) -> Result<(), CliError> {
    let mut refused = args.colony_flags_given();
    refused.retain(|&flag| flag != "--save-run");
    let fixed = [
        ("--algo", args.algo.is_some()),
        ("--start", args.map.start.is_some()),
        ("--goal", args.map.goal.is_some()),
        ("--corner-cutting", args.corner_cutting),
        ("--footprint", args.footprint.footprint.is_some()),
    ];
    refused.extend(fixed.into_iter().filter(|&(_, g)| g).map(|(flag, _)| flag));
    if !refused.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: a run file fixes the map, algorithm, parameters and seed; drop {}",
            args.map.map.display(),
            refused.join(", ")
        )));
    }
    let request = PlanRequest {
        map: &saved.map,
        planner: Planner::Colony(Box::new(saved.parameters.clone())),
        seed: saved.seed,
        footprint: None,
    };
    let outcome = plan(&request).map_err(|e| cli_error(args, &saved.map, e))?;
    report(args, &saved.map, &request, &outcome, Some(saved))
}

/// Prints the result (JSON or one line), saves the run and exports the path; "no path" is
/// exit 3, "no ant arrived" exit 4, a run file that does not reproduce exit 1. Lengths and
/// costs are those of the map itself (a robot's path is planned on its inflated map, but
/// walks, and is measured, on the real one).
fn report(
    args: &PlanArgs,
    map: &GridMap,
    request: &PlanRequest,
    outcome: &PlanOutcome,
    saved: Option<&RunFile>,
) -> Result<(), CliError> {
    let provenance = &outcome.provenance;
    let path = outcome.path.as_ref();
    let reproduced = saved
        .zip(outcome.run.as_ref())
        .map(|(s, r)| s.reproduced_by(r));
    let (extra, summary) = match (&request.planner, &outcome.run) {
        (Planner::Colony(params), Some(_)) => colony_report(outcome, params, reproduced),
        _ => (serde_json::Map::new(), String::new()),
    };
    if let (Some(out), Some(run), Planner::Colony(params)) =
        (&args.save_run, &outcome.run, &request.planner)
    {
        let file = RunFile {
            algorithm: provenance.algorithm.clone(),
            seed: request.seed,
            parameters: params.as_ref().clone(),
            map: outcome.searched(map).clone(),
            optimal_length: outcome.optimal_cost,
            result: run.clone(),
        };
        file.save(out)?;
        eprintln!("wrote {}", out.display());
    }
    if outcome.run.is_none() && !matches!(request.planner, Planner::Astar(_)) {
        // A* proved there is no path: the colony did not run, and nothing is printed.
        return Err(cli_error(
            args,
            map,
            outcome
                .path_or_error()
                .err()
                .unwrap_or_else(|| PlanError::NoPath(format!("{}: no path", map.name()))),
        ));
    }
    if args.json {
        let mut value = json!({
            "algorithm": provenance.algorithm,
            "map": map.name(),
            "start": map.start(),
            "goal": map.goal(),
            "found": path.is_some(),
            "length": path.map(|p| p.length),
            "length_m": path.map(|p| p.length * map.cell_size_m()),
            "cost": path.map(|p| p.cost(map)),
            "path": path.map(|p| p.cells.clone()).unwrap_or_default(),
            "grid_numbers": path.map(|p| p.grid_numbers(map)).unwrap_or_default(),
            "elapsed_ms": outcome.elapsed_ms,
        });
        if let Some(fields) = value.as_object_mut() {
            fields.extend(extra);
        }
        print_json(&value)?;
    }
    let path = match outcome.path_or_error() {
        Ok(path) => path,
        Err(error) => {
            if matches!(error, PlanError::NoAntArrived(_)) {
                eprintln!("hint: {}", crate::plan::colony::NO_ANT_ARRIVED_HINT);
            }
            return Err(cli_error(args, map, error));
        }
    };
    if !args.json {
        print_summary(map, path, provenance, outcome.elapsed_ms, &summary)?;
    }
    if let Some(out) = &args.out {
        write_path(out, map, path, provenance)?;
        eprintln!("wrote {}", out.display());
    }
    match reproduced {
        Some(false) => Err(CliError::Failed(format!(
            "{}: the re-run differs from the saved run",
            args.map.map.display()
        ))),
        _ => Ok(()),
    }
}

/// The one-line summary of a path.
fn print_summary(
    map: &GridMap,
    path: &GridPath,
    provenance: &PathProvenance,
    elapsed_ms: f64,
    summary: &str,
) -> Result<(), CliError> {
    let cost = if map.has_costs() {
        format!(" and cost {:.6}", path.cost(map))
    } else {
        String::new()
    };
    print_stdout(&format!(
        "{}: {} path of length {:.6}{cost} ({} cells) from {} to {} in {elapsed_ms:.3} ms{summary}\n",
        map.name(),
        provenance.algorithm,
        path.length,
        path.cells.len(),
        map.start(),
        map.goal()
    ))
}

/// The JSON fields and the summary's tail of a colony's run.
fn colony_report(
    outcome: &PlanOutcome,
    params: &Parameters,
    reproduced: Option<bool>,
) -> (serde_json::Map<String, serde_json::Value>, String) {
    let (Some(run), Some(metrics)) = (&outcome.run, &outcome.metrics) else {
        return (serde_json::Map::new(), String::new());
    };
    let optimal_length = outcome.optimal_cost;
    let history: Vec<serde_json::Value> = run
        .history
        .iterations
        .iter()
        .map(|record| {
            json!({
                "iteration": record.iteration,
                "best": record.best,
                "mean": record.mean,
                "worst": record.worst,
                "successes": record.successes,
                "best_so_far": record.best_so_far,
            })
        })
        .collect();
    let mut extra = json!({
        "seed": run.seed,
        "ants": params.ants,
        "iterations": params.iterations,
        "switches": params.switches.names(),
        "parameters": outcome.provenance.parameters,
        "first_best_iter": metrics.first_best_iter,
        "stable_iter": metrics.stable_iter,
        "optimal": metrics.optimal,
        "optimal_length": optimal_length,
        "gap_pct": metrics.gap_pct,
        "ant_steps": run.ant_steps,
        "history": history,
    });
    if let (Some(reproduced), Some(fields)) = (reproduced, extra.as_object_mut()) {
        fields.insert("reproduced".to_owned(), json!(reproduced));
    }
    let show = |value: Option<usize>| value.map_or_else(|| "never".to_owned(), |v| v.to_string());
    let mut summary = format!(
        "; seed {}, {} ants × {} iterations; first best at iteration {}, stable from {}; {}",
        run.seed,
        params.ants,
        params.iterations,
        show(metrics.first_best_iter),
        show(metrics.stable_iter),
        if metrics.optimal == Some(true) {
            "optimal".to_owned()
        } else {
            format!("A* optimum {:.6}", optimal_length.unwrap_or(f64::NAN))
        }
    );
    if let Some(reproduced) = reproduced {
        summary.push_str(if reproduced {
            "; reproduces the run file"
        } else {
            "; DOES NOT reproduce the run file"
        });
    }
    let fields = match extra {
        serde_json::Value::Object(fields) => fields,
        _ => serde_json::Map::new(),
    };
    (fields, summary)
}
