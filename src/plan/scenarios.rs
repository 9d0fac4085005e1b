//! Running MovingAI scenarios against a planner and comparing with their optima: A* over a
//! whole file at once (the oracle check of `diaco scen`), or any configuration on one scenario
//! through the planning API ([`plan_scenario`], for `scen --algo` and `bench`).

use std::time::Instant;

use crate::file_error::ParseError;
use crate::map::formats::scen::{Scenario, check_against};
use crate::map::{GridMap, MoveRule};

use super::astar::AStar;
use super::request::{PlanError, Planner, Planning};

/// The outcome of a scenario run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioReport {
    /// How many scenarios ran.
    pub scenarios: usize,
    /// File lines of the scenarios whose length differs from the optimum by more than the
    /// file's printed precision (or that found no path).
    pub mismatched: Vec<usize>,
    /// The largest |found − optimal| over scenarios with a path.
    pub max_abs_error: f64,
    /// Planning time for all scenarios, in milliseconds.
    pub elapsed_ms: f64,
}

/// Runs A* (no corner cutting, the `.scen` rule) on every scenario. Fails on the first
/// scenario that does not fit the map. The `.scen` optima are unweighted lengths, so the
/// search ignores terrain costs (a MovingAI map's swamp and water cells are plain floor here).
pub fn run_scenarios(map: &GridMap, scenarios: &[Scenario]) -> Result<ScenarioReport, ParseError> {
    for scenario in scenarios {
        check_against(scenario, map)?;
    }
    let began = Instant::now();
    let unweighted;
    let map = if map.has_costs() {
        unweighted = map.without_costs();
        &unweighted
    } else {
        map
    };
    let mut search = AStar::new(map, MoveRule::NoCornerCutting);
    let mut mismatched = Vec::new();
    let mut max_abs_error: f64 = 0.0;
    for scenario in scenarios {
        match search.find(scenario.start, scenario.goal) {
            Some(path) => {
                let error = (path.length - scenario.optimal_length).abs();
                max_abs_error = max_abs_error.max(error);
                if error > scenario.length_tolerance {
                    mismatched.push(scenario.line);
                }
            }
            None => mismatched.push(scenario.line),
        }
    }
    Ok(ScenarioReport {
        scenarios: scenarios.len(),
        mismatched,
        max_abs_error,
        elapsed_ms: began.elapsed().as_secs_f64() * 1e3,
    })
}

/// One scenario planned by one configuration with one seed, measured against the optimum the
/// scenario file gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ScenarioRun {
    /// The scenario's 1-based line in its file.
    pub line: usize,
    /// Its difficulty bucket.
    pub bucket: u32,
    /// The seed (0 for A*, which takes none).
    pub seed: u64,
    /// The optimum the file gives.
    pub optimal_length: f64,
    /// The length found, if any.
    pub length: Option<f64>,
    /// `100·(length − optimum)/optimum` against A*'s exact optimum, if a path was found.
    pub gap_pct: Option<f64>,
    /// Whether the length found is the optimum (within the file's printed precision).
    pub optimal: bool,
    /// The first iteration that found the run's best path (colonies only).
    pub first_best_iter: Option<usize>,
    /// The iterations the colony ran (0 for A*).
    pub iterations: usize,
    /// The ant steps the colony took (0 for A*).
    pub ant_steps: u64,
    /// The planner's time, in milliseconds (measured: the one field that differs between
    /// two runs).
    pub elapsed_ms: f64,
}

/// `100·(length − optimum)/optimum`, 0 where the two agree to 1e-9 of the optimum (a colony's
/// length and A*'s cost are summed in other orders, and differ in the last bits).
fn gap_pct(length: f64, optimum: f64) -> f64 {
    let difference = length - optimum;
    if difference.abs() <= 1e-9 * optimum.max(1.0) {
        0.0
    } else {
        100.0 * difference / optimum.max(f64::MIN_POSITIVE)
    }
}

/// Plans `scenario` on `map` (the scenario's start and goal set on a copy; terrain costs
/// ignored, as the `.scen` optima are lengths) with `planner`, once per seed of `seeds` (one
/// seed for A*, which takes none), set up once through the planning API ([`Planning`]).
pub fn plan_scenario(
    map: &GridMap,
    scenario: &Scenario,
    planner: &Planner,
    seeds: &[u64],
) -> Result<Vec<ScenarioRun>, PlanError> {
    check_against(scenario, map).map_err(|e| PlanError::Refused(e.to_string()))?;
    let mut posed = if map.has_costs() {
        map.without_costs()
    } else {
        map.clone()
    };
    posed
        .set_start(scenario.start)
        .and_then(|()| posed.set_goal(scenario.goal))
        .map_err(|e| PlanError::Refused(format!("line {}: {e}", scenario.line)))?;
    let planning = Planning::new(&posed, planner)?.without_snapshots();
    let seeds = match planner {
        Planner::Astar(_) => &[0][..],
        Planner::Colony(_) => seeds,
    };
    Ok(seeds
        .iter()
        .map(|&seed| {
            let outcome = planning.run(seed);
            let length = outcome.path.as_ref().map(|path| path.length);
            // The gap is measured against A*'s exact optimum (the file's is rounded to the
            // decimals it prints), whether the optimum was found against the file's.
            let optimum = outcome.optimal_cost.unwrap_or(scenario.optimal_length);
            ScenarioRun {
                line: scenario.line,
                bucket: scenario.bucket,
                seed,
                optimal_length: scenario.optimal_length,
                length,
                gap_pct: length.map(|length| gap_pct(length, optimum)),
                optimal: length.is_some_and(|length| {
                    (length - scenario.optimal_length).abs() <= scenario.length_tolerance
                }),
                first_best_iter: outcome.metrics.as_ref().and_then(|m| m.first_best_iter),
                iterations: outcome
                    .run
                    .as_ref()
                    .map_or(0, |run| run.history.iterations.len()),
                ant_steps: outcome.run.as_ref().map_or(0, |run| run.ant_steps),
                elapsed_ms: outcome.elapsed_ms,
            }
        })
        .collect())
}
