//! Running MovingAI scenarios against a planner and comparing with their optima.

use std::time::Instant;

use crate::file_error::ParseError;
use crate::map::formats::scen::{Scenario, check_against};
use crate::map::{GridMap, MoveRule};

use super::astar::AStar;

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
