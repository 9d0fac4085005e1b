//! `diaco compare MAP`: runs several ant colony algorithms (presets and ablations) on seeds
//! 1..N in parallel and prints their convergence statistics side by side (SPEC §4).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use crate::file_error::FileError;
use crate::fsutil;
use crate::map::GridMap;
use crate::plan::astar::astar;
use crate::plan::batch::{BatchProgress, JOBS, SEEDS, run_batch, worker_threads};
use crate::plan::metrics::{RunOutcome, Statistics};
use crate::plan::params::{ALGORITHM_NAMES, Parameters, configuration_name};

use super::args::FootprintArgs;
use super::plan::ColonyArgs;
use super::{CliError, MapArgs, print_json, print_stdout};

/// Arguments of `diaco compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The map and its start/goal flags.
    #[command(flatten)]
    pub map: MapArgs,
    /// Run every algorithm on seeds 1..=N.
    #[arg(long, default_value_t = 50, value_name = "N", value_parser = seeds_value,
          help = SEEDS.flag_help("Run every algorithm on seeds 1..=N"))]
    pub seeds: u64,
    /// The ant colony's flags, applied to every algorithm.
    #[command(flatten)]
    pub colony: ColonyArgs,
    /// Comma-separated algorithms: aco, diaco, diaco+, the paper's ablations diaco-no-init,
    /// diaco-no-heuristic, diaco-no-beta-decay, diaco-no-deposit, diaco-no-best-worst,
    /// diaco-no-diffusion, and ours diaco+-no-straighten, diaco+-no-backtrack,
    /// diaco+-no-geodesic, diaco+-no-progress, diaco+-no-fill-dead-ends, diaco+-no-step-budget,
    /// diaco+-no-early-stop — or all; or any preset with -no-SWITCH and +SWITCH
    /// (aco+edge-pheromone, diaco+-no-geodesic+loop-erase).
    #[arg(long, default_value = "aco,diaco,diaco+", value_name = "LIST|all")]
    pub algos: String,
    /// Worker threads (default: every core; more than the machine's cores are cut to them).
    #[arg(long, value_name = "J", value_parser = jobs_value,
          help = JOBS.flag_help("Worker threads (default: every core; more than the machine's cores are cut to them)"))]
    pub jobs: Option<usize>,
    /// Allow diagonal moves past obstacle corners (the classic MATLAB rule; off by default).
    #[arg(long)]
    pub corner_cutting: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write one CSV line per run to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// What the paths are planned for (every configuration alike).
    #[command(flatten)]
    pub footprint: FootprintArgs,
}

/// The value of `--seeds`, within [`SEEDS`]' range.
fn seeds_value(text: &str) -> Result<u64, String> {
    SEEDS.count_value(text).map(|seeds| seeds as u64)
}

/// The value of `--jobs`, within [`JOBS`]' range.
fn jobs_value(text: &str) -> Result<usize, String> {
    JOBS.count_value(text)
}

/// The algorithm names of an `--algos` value, in order, without repeats.
fn algorithm_list(text: &str) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for name in text.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let expanded: Vec<String> = if name == "all" {
            ALGORITHM_NAMES.iter().map(|&n| n.to_owned()).collect()
        } else {
            vec![name.to_owned()]
        };
        for name in expanded {
            if !names.contains(&name) {
                names.push(name);
            }
        }
    }
    names
}

/// One algorithm's parameters and the outcome of each of its runs.
struct Entry {
    name: String,
    params: Parameters,
    outcomes: Vec<RunOutcome>,
}

/// Runs `diaco compare`.
pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let names = algorithm_list(&args.algos);
    if names.is_empty() {
        return Err(CliError::BadInput("--algos names no algorithm".to_owned()));
    }
    // Every parameter set is checked (ants × iterations too) before the map is read.
    let mut entries = Vec::with_capacity(names.len());
    for name in names {
        Parameters::for_algorithm(&name)
            .map_err(|e| CliError::BadInput(format!("--algos: {e}")))?;
        let params = args.colony.parameters(&name, None, args.corner_cutting)?;
        // Named by what runs (`--set` may change the switches); where two become the same
        // configuration, the requested name tells them apart.
        let runs = configuration_name(&params);
        let name = if entries.iter().any(|e: &Entry| e.name == runs) {
            format!("{name} = {runs}")
        } else {
            runs
        };
        entries.push(Entry {
            name,
            params,
            outcomes: Vec::new(),
        });
    }
    let loaded = args.map.load()?;
    // For the robot, every configuration plans on the same inflated map, and its optimum is
    // the A* optimum there.
    let map = match args.footprint.robot_map(&loaded)? {
        Some(robot_map) => robot_map.planning,
        None => loaded,
    };
    // Every configuration has the same move rule (`--corner-cutting`, `--moves`).
    let rule = entries[0].params.move_rule();
    let Some(optimum) = astar(&map, map.start(), map.goal(), rule) else {
        return Err(CliError::NoPath(format!(
            "{}: no path from start {} to goal {}",
            args.map.map.display(),
            map.start(),
            map.goal()
        )));
    };
    // The optimum the colonies are measured against is a cost (the length without costs).
    let optimal_length = optimum.cost(&map);
    let (threads, cores) = worker_threads(args.jobs);
    if let Some(jobs) = args.jobs.filter(|&jobs| jobs > cores) {
        eprintln!(
            "warning: --jobs {jobs}: this machine has {cores} cores, so {threads} threads run"
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start worker threads: {e}")))?;
    let runs = entries.len() as u64 * args.seeds;
    let progress = ProgressBar::with_draw_target(Some(runs), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} ({eta} left)")
    {
        progress.set_style(style);
    }
    let params: Vec<Parameters> = entries.iter().map(|e| e.params.clone()).collect();
    let began = Instant::now();
    let counter = BatchProgress::default();
    let on_run = || progress.inc(1);
    let outcomes = pool
        .install(|| {
            run_batch(
                &map,
                &params,
                args.seeds,
                Some(optimal_length),
                &counter,
                &on_run,
            )
        })
        .map_err(|e| CliError::BadInput(e.to_string()))?
        .unwrap_or_default();
    progress.finish_and_clear();
    let wall_ms = began.elapsed().as_secs_f64() * 1e3;
    for (entry, outcomes) in entries.iter_mut().zip(outcomes) {
        entry.outcomes = outcomes;
    }
    if let Some(path) = &args.csv {
        fsutil::write_atomic(path, runs_csv(&entries).as_bytes())
            .map_err(|e| CliError::from(FileError::io(path, &e)))?;
        eprintln!("wrote {}", path.display());
    }
    let comparison = Comparison {
        map: &map,
        seeds: args.seeds,
        optimal_length,
        entries: &entries,
        threads: pool.current_num_threads(),
        wall_ms,
    };
    if args.json {
        print_json(&comparison.json())
    } else {
        print_stdout(&comparison.table())
    }
}

/// A finished comparison: every algorithm's runs on one map, and how they were run.
struct Comparison<'a> {
    map: &'a GridMap,
    seeds: u64,
    optimal_length: f64,
    entries: &'a [Entry],
    threads: usize,
    wall_ms: f64,
}

fn statistics(entry: &Entry) -> Statistics {
    Statistics::of(&entry.outcomes, entry.params.iterations)
}

impl Comparison<'_> {
    /// The summary as JSON (`algorithms` keyed by name, beside `map` and `optimal_length`).
    fn json(&self) -> serde_json::Value {
        let Self {
            map,
            seeds,
            optimal_length,
            entries,
            threads,
            wall_ms,
        } = *self;
        let spread = |spread: Option<crate::plan::metrics::Spread>| {
            spread.map(
                |s| json!({ "median": s.median, "mean": s.mean, "p90": s.p90, "ci95": s.ci95 }),
            )
        };
        let algorithms: serde_json::Map<String, serde_json::Value> = entries
        .iter()
        .map(|entry| {
            let stats = statistics(entry);
            let value = json!({
                "runs": stats.runs,
                "success_rate": stats.success_rate,
                "optimal_rate": stats.optimal_rate,
                "first_best_iter": spread(stats.first_best_iter),
                "stable_iter": spread(stats.stable_iter),
                "stable_runs": stats.stable_runs,
                "best_length": stats.best_length.map(|l| json!({ "mean": l.mean, "std": l.std, "min": l.min })),
                "gap_pct": { "mean": stats.gap_pct_mean, "ci95": stats.gap_pct_ci95 },
                "elapsed_ms": { "median": stats.elapsed_ms_median },
                "switches": entry.params.switches.names(),
            });
            (entry.name.clone(), value)
        })
        .collect();
        let first = entries.first().map(|e| &e.params);
        json!({
            "map": map.name(),
            "optimal_length": optimal_length,
            "seeds": seeds,
            "ants": first.map(|p| p.ants),
            "iterations": first.map(|p| p.iterations),
            "threads": threads,
            "wall_ms": wall_ms,
            "order": entries.iter().map(|e| e.name.clone()).collect::<Vec<_>>(),
            "algorithms": algorithms,
        })
    }

    /// The summary as a table of text, one line per algorithm.
    fn table(&self) -> String {
        let Self {
            map,
            seeds,
            optimal_length,
            entries,
            threads,
            wall_ms,
        } = *self;
        let mut text = String::new();
        let first = entries.first().map(|e| &e.params);
        let _ = writeln!(
            text,
            "{}: A* optimum {optimal_length:.4}; {} seeds, {} ants × {} iterations, {threads} threads, {:.1} s",
            map.name(),
            seeds,
            first.map_or(0, |p| p.ants),
            first.map_or(0, |p| p.iterations),
            wall_ms / 1e3
        );
        let _ = writeln!(
            text,
            "{:<22} {:>7} {:>7} {:>22} {:>22} {:>20} {:>7} {:>9}",
            "algorithm",
            "success",
            "optimal",
            "first_best med/mean/p90",
            "stable med/mean/p90",
            if map.has_costs() {
                "cost mean±std (min)"
            } else {
                "length mean±std (min)"
            },
            "gap %",
            "ms/run"
        );
        let triple = |spread: Option<crate::plan::metrics::Spread>| {
            spread.map_or_else(
                || "-".to_owned(),
                |s| format!("{:.0}/{:.1}/{:.0}", s.median, s.mean, s.p90),
            )
        };
        for entry in entries {
            let stats = statistics(entry);
            let length = stats.best_length.map_or_else(
                || "-".to_owned(),
                |l| format!("{:.2}±{:.2} ({:.2})", l.mean, l.std, l.min),
            );
            let _ = writeln!(
                text,
                "{:<22} {:>6.0}% {:>6.0}% {:>22} {:>22} {:>20} {:>7} {:>9.2}",
                entry.name,
                100.0 * stats.success_rate,
                100.0 * stats.optimal_rate,
                triple(stats.first_best_iter),
                triple(stats.stable_iter),
                length,
                stats
                    .gap_pct_mean
                    .map_or_else(|| "-".to_owned(), |g| format!("{g:.2}")),
                stats.elapsed_ms_median
            );
        }
        text
    }
}

fn runs_csv(entries: &[Entry]) -> String {
    let mut text = String::from(
        "algorithm,seed,success,best_length,optimal,gap_pct,first_best_iter,stable_iter,elapsed_ms\n",
    );
    let number = |value: Option<f64>| value.map(|v| v.to_string()).unwrap_or_default();
    let count = |value: Option<usize>| value.map(|v| v.to_string()).unwrap_or_default();
    for entry in entries {
        for outcome in &entry.outcomes {
            let metrics = &outcome.metrics;
            let _ = writeln!(
                text,
                "{},{},{},{},{},{},{},{},{}",
                entry.name,
                outcome.seed,
                u8::from(metrics.best_length.is_some()),
                number(metrics.best_length),
                u8::from(metrics.optimal == Some(true)),
                number(metrics.gap_pct),
                count(metrics.first_best_iter),
                count(metrics.stable_iter),
                outcome.elapsed_ms
            );
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algorithm_lists_expand_all_and_drop_repeats() {
        assert_eq!(algorithm_list("aco, diaco,aco"), vec!["aco", "diaco"]);
        assert_eq!(algorithm_list("all").len(), ALGORITHM_NAMES.len());
        assert!(algorithm_list(" , ").is_empty());
    }
}
