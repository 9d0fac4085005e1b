//! `diaco plan MAP`: plans one path and prints or exports it. With `--algo aco|diaco|diaco+`
//! it runs the ant colony and reports its convergence; given a run file instead of a map it
//! re-runs the saved run and checks that it reproduces.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde_json::json;

use crate::export::path::write_path;
use crate::fsutil::read_text;
use crate::map::{GridMap, MoveRule};
use crate::path::PathProvenance;
use crate::plan::GridPath;
use crate::plan::astar::astar;
use crate::plan::colony::Colony;
use crate::plan::metrics::RunMetrics;
use crate::plan::params::{
    ANTS, ITERATIONS, Parameters, Switches, configuration_name, diaco_plus_help, switch_list_help,
};
use crate::plan::run_file::RunFile;
use crate::walk::route::RobotMap;

use super::args::FootprintArgs;
use super::{CliError, MapArgs, print_json, print_stdout};

/// The planners the command line offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Algorithm {
    /// A* with the octile heuristic: the optimal path, the reference for every other planner.
    Astar,
    /// Classic ant colony optimisation (every DIACO switch off).
    Aco,
    /// DIACO as in the paper: its six improvements on.
    Diaco,
    /// DIACO with our switches as well (the help lists them from the switch table).
    #[value(name = "diaco+", help = diaco_plus_help())]
    DiacoPlus,
}

impl Algorithm {
    /// The name used in files and JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Astar => "astar",
            Algorithm::Aco => "aco",
            Algorithm::Diaco => "diaco",
            Algorithm::DiacoPlus => "diaco+",
        }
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
        self.ants.is_some() || self.iters.is_some() || !self.set.is_empty()
    }

    /// The parameters of the algorithm `name` with these flags applied in order: the preset,
    /// `switches` (if given), `--ants`, `--iters`, corner cutting, then every `--set`.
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
    /// The planner (default astar).
    #[arg(long, value_enum)]
    pub algo: Option<Algorithm>,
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
    let algorithm = args.algo.unwrap_or(Algorithm::Astar);
    // The flags and parameters are checked (ants × iterations too) before the map is read.
    let params = if algorithm == Algorithm::Astar {
        let refused = args.colony_flags_given();
        if !refused.is_empty() {
            return Err(CliError::BadInput(format!(
                "{} apply only to --algo aco, diaco or diaco+",
                refused.join(", ")
            )));
        }
        None
    } else {
        let switches = args
            .switches
            .as_deref()
            .map(Switches::parse_list)
            .transpose()
            .map_err(|e| CliError::BadInput(format!("--switches: {e}")))?;
        Some(
            args.colony
                .parameters(algorithm.name(), switches, args.corner_cutting)?,
        )
    };
    let map = args.map.load()?;
    let robot_map = args.footprint.robot_map(&map)?;
    let on = Planning {
        map: &map,
        robot_map: robot_map.as_ref(),
    };
    let Some(params) = params else {
        return plan_astar(args, on);
    };
    // Named by what runs: `--algo aco --set switches.best_worst=true` is `aco+best-worst`.
    let name = configuration_name(&params);
    plan_colony(args, on, &name, &params, args.seed.unwrap_or(1), None)
}

/// The map a plan is reported on, and the robot's planning map when it is planned for the
/// robot's footprint (`None`: for a point, on the map itself).
#[derive(Clone, Copy)]
struct Planning<'a> {
    map: &'a GridMap,
    robot_map: Option<&'a RobotMap>,
}

impl Planning<'_> {
    /// The map the planner searches.
    fn searched(&self) -> &GridMap {
        self.robot_map
            .map_or(self.map, |robot_map| &robot_map.planning)
    }

    /// The error for "no path": on a robot's map, whether a point could have gone.
    fn no_path(&self, rule: MoveRule, message: String) -> CliError {
        match self.robot_map {
            Some(robot_map) => robot_map.no_path(self.map, rule, message).into(),
            None => CliError::NoPath(message),
        }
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
    let on = Planning {
        map: &saved.map,
        robot_map: None,
    };
    plan_colony(
        args,
        on,
        &saved.algorithm,
        &saved.parameters,
        saved.seed,
        Some(saved),
    )
}

fn plan_astar(args: &PlanArgs, on: Planning) -> Result<(), CliError> {
    let rule = MoveRule::from_corner_cutting(args.corner_cutting);
    let searched = on.searched();
    let began = Instant::now();
    let path = astar(searched, searched.start(), searched.goal(), rule);
    let elapsed_ms = began.elapsed().as_secs_f64() * 1e3;
    let provenance = PathProvenance {
        algorithm: Algorithm::Astar.name().to_owned(),
        parameters: json!({ "allow_corner_cutting": args.corner_cutting }),
        seed: None,
    };
    report(
        args,
        on,
        path.as_ref(),
        &provenance,
        elapsed_ms,
        serde_json::Map::new(),
        "",
    )
}

fn plan_colony(
    args: &PlanArgs,
    on: Planning,
    name: &str,
    params: &Parameters,
    seed: u64,
    saved: Option<&RunFile>,
) -> Result<(), CliError> {
    let map = on.searched();
    let colony = Colony::new(map, params.clone()).map_err(|e| CliError::BadInput(e.to_string()))?;
    let Some(optimum) = astar(map, map.start(), map.goal(), params.move_rule()) else {
        // A* proves there is no path: the ants would only exhaust their step limits.
        return Err(on.no_path(
            params.move_rule(),
            format!(
                "{}: no path from start {} to goal {} (A* finds none, so the colony does not run)",
                args.map.map.display(),
                map.start(),
                map.goal()
            ),
        ));
    };
    // The optimum the colony is measured against is a cost (the length without costs).
    let optimal_length = optimum.cost(map);
    let began = Instant::now();
    let result = colony.run(seed);
    let elapsed_ms = began.elapsed().as_secs_f64() * 1e3;
    let metrics = RunMetrics::of(&result.history, Some(optimal_length));
    let provenance = PathProvenance {
        algorithm: name.to_owned(),
        parameters: serde_json::to_value(params).map_err(|e| CliError::Failed(e.to_string()))?,
        seed: Some(seed),
    };
    let history: Vec<serde_json::Value> = result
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
    let reproduced = saved.map(|saved| saved.reproduced_by(&result));
    let mut extra = json!({
        "seed": seed,
        "ants": params.ants,
        "iterations": params.iterations,
        "switches": params.switches.names(),
        "parameters": provenance.parameters,
        "first_best_iter": metrics.first_best_iter,
        "stable_iter": metrics.stable_iter,
        "optimal": metrics.optimal,
        "optimal_length": optimal_length,
        "gap_pct": metrics.gap_pct,
        "ant_steps": result.ant_steps,
        "history": history,
    });
    if let (Some(reproduced), Some(fields)) = (reproduced, extra.as_object_mut()) {
        fields.insert("reproduced".to_owned(), json!(reproduced));
    }
    let show = |value: Option<usize>| value.map_or_else(|| "never".to_owned(), |v| v.to_string());
    let mut summary = format!(
        "; seed {seed}, {} ants × {} iterations; first best at iteration {}, stable from {}; {}",
        params.ants,
        params.iterations,
        show(metrics.first_best_iter),
        show(metrics.stable_iter),
        if metrics.optimal == Some(true) {
            "optimal".to_owned()
        } else {
            format!("A* optimum {optimal_length:.6}")
        }
    );
    if let Some(reproduced) = reproduced {
        summary.push_str(if reproduced {
            "; reproduces the run file"
        } else {
            "; DOES NOT reproduce the run file"
        });
    }
    if let Some(path) = &args.save_run {
        let file = RunFile {
            algorithm: name.to_owned(),
            seed,
            parameters: params.clone(),
            map: map.clone(),
            optimal_length: Some(optimal_length),
            result: result.clone(),
        };
        file.save(path)?;
        eprintln!("wrote {}", path.display());
    }
    let fields = match extra {
        serde_json::Value::Object(fields) => fields,
        _ => serde_json::Map::new(),
    };
    let reported = report(
        args,
        on,
        result.best.as_ref(),
        &provenance,
        elapsed_ms,
        fields,
        &summary,
    );
    if result.best.is_none() {
        eprintln!("hint: {}", crate::plan::colony::NO_ANT_ARRIVED_HINT);
        return Err(CliError::NoAntArrived(format!(
            "{}: {}",
            args.map.map.display(),
            crate::plan::colony::no_ant_arrived(
                result.history.iterations.len(),
                optimal_length,
                map.has_costs(),
            )
        )));
    }
    reported?;
    match (reproduced, saved) {
        (Some(false), Some(_)) => Err(CliError::Failed(format!(
            "{}: the re-run differs from the saved run",
            args.map.map.display()
        ))),
        _ => Ok(()),
    }
}

/// Prints the result (JSON or one line), exports the path, and maps "no path" to exit 3.
/// Lengths and costs are those of the map itself (a robot's path is planned on its inflated
/// map, but walks, and is measured, on the real one).
fn report(
    args: &PlanArgs,
    on: Planning,
    path: Option<&GridPath>,
    provenance: &PathProvenance,
    elapsed_ms: f64,
    extra: serde_json::Map<String, serde_json::Value>,
    summary: &str,
) -> Result<(), CliError> {
    let map = on.map;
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
            "elapsed_ms": elapsed_ms,
        });
        if let Some(fields) = value.as_object_mut() {
            fields.extend(extra);
        }
        print_json(&value)?;
    }
    let Some(path) = path else {
        return Err(on.no_path(
            MoveRule::from_corner_cutting(args.corner_cutting),
            format!(
                "{}: no path from start {} to goal {}",
                args.map.map.display(),
                map.start(),
                map.goal()
            ),
        ));
    };
    if !args.json {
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
        ))?;
    }
    if let Some(out) = &args.out {
        write_path(out, map, path, provenance)?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
