//! Run files (SPEC §8): a colony run saved as JSON with its map, algorithm, every parameter,
//! the seed, the per-iteration statistics and paths, and pheromone snapshots at a stride.
//! Re-running a run file reproduces it exactly; unknown versions are refused by number.
//!
//! ```json
//! {"format": "diaco-run", "version": 1, "algorithm": "diaco", "seed": 1,
//!  "parameters": {…}, "map": {"format": "diaco-map", …}, "optimal_length": 30.38,
//!  "metrics": {…}, "best": {"cells": [[0, 0], …], "length": 30.38}, "ant_steps": 123,
//!  "history": {"iterations": […], "snapshots": […], "snapshot_stride": 1, "paths_dropped": 0}}
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::derived::check_agrees;
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::json_file;
use crate::map::GridMap;
use crate::map::formats::diaco_json;

use super::GridPath;
use super::colony::{Colony, ColonyError, RunResult};
use super::history::{History, PheromoneSnapshot};
use super::metrics::RunMetrics;
use super::params::Parameters;

/// The value of the `format` field.
pub const FORMAT_TAG: &str = "diaco-run";
/// The only version this build reads and writes.
pub const VERSION: u32 = 1;
/// The most pheromone values a run file keeps (about 20 MB of text); beyond it the file keeps
/// every n-th snapshot of the run's history, and always the first and the last.
pub const MAX_FILE_PHEROMONE_VALUES: usize = 2_000_000;
/// Relative tolerance when comparing a re-run with the numbers read back from a file: JSON
/// text keeps 17 significant digits, which the reader may round in the last bit.
const REPRODUCE_TOLERANCE: f64 = 1e-12;

/// A saved colony run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFile {
    /// The algorithm's name (`aco`, `diaco`, `diaco+`, an ablation, or a custom label).
    pub algorithm: String,
    /// The seed.
    pub seed: u64,
    /// Every parameter.
    pub parameters: Parameters,
    /// The map it ran on.
    pub map: GridMap,
    /// The A* optimum on that map, if there is a path.
    pub optimal_length: Option<f64>,
    /// The run's result.
    pub result: RunResult,
}

/// The file's fields; `M` is the map: a JSON value when writing (so it is indented with the
/// rest), its raw text when reading (so the map reader sees every key, duplicates included).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Stored<M> {
    format: String,
    version: u32,
    algorithm: String,
    seed: u64,
    parameters: Parameters,
    map: M,
    optimal_length: Option<f64>,
    metrics: RunMetrics,
    best: Option<GridPath>,
    ant_steps: u64,
    history: History,
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= REPRODUCE_TOLERANCE * a.abs().max(b.abs())
}

fn close_option(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => close(a, b),
        (None, None) => true,
        _ => false,
    }
}

/// Keeps at most [`MAX_FILE_PHEROMONE_VALUES`] values: every n-th snapshot, the last always.
fn thin_snapshots(snapshots: &[PheromoneSnapshot]) -> Vec<PheromoneSnapshot> {
    let values: usize = snapshots.iter().map(|s| s.values.len()).sum();
    let per_snapshot = snapshots.first().map_or(1, |s| s.values.len().max(1));
    if values <= MAX_FILE_PHEROMONE_VALUES {
        return snapshots.to_vec();
    }
    let keep = (MAX_FILE_PHEROMONE_VALUES / per_snapshot).max(2);
    let every = snapshots.len().div_ceil(keep - 1).max(1);
    let last = snapshots.len() - 1;
    snapshots
        .iter()
        .enumerate()
        .filter(|&(index, _)| index % every == 0 || index == last)
        .map(|(_, snapshot)| snapshot.clone())
        .collect()
}

impl RunFile {
    /// The metrics of the saved run against the saved optimum.
    pub fn metrics(&self) -> RunMetrics {
        RunMetrics::of(&self.result.history, self.optimal_length)
    }

    /// The run file as pretty JSON text.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let map: serde_json::Value = serde_json::from_str(&diaco_json::to_string(&self.map))?;
        let mut history = self.result.history.clone();
        history.snapshots = thin_snapshots(&history.snapshots);
        let stored = Stored {
            format: FORMAT_TAG.to_owned(),
            version: VERSION,
            algorithm: self.algorithm.clone(),
            seed: self.seed,
            parameters: self.parameters.clone(),
            map,
            optimal_length: self.optimal_length,
            metrics: self.metrics(),
            best: self.result.best.clone(),
            ant_steps: self.result.ant_steps,
            history,
        };
        json_file::pretty_text(&stored)
    }

    /// Reads a run file's text; other formats and other versions are refused with the reason.
    pub fn from_json(text: &str) -> Result<Self, ParseError> {
        let stored: Stored<Box<serde_json::value::RawValue>> =
            json_file::parse_tagged(text, FORMAT_TAG, VERSION)?;
        stored
            .parameters
            .validate()
            .map_err(|e| ParseError::whole(format!("\"parameters\": {e}")))?;
        let map = diaco_json::parse(stored.map.get())
            .map_err(|e| ParseError::whole(format!("\"map\": {e}")))?;
        // The metrics and the best path's length repeat what the history and the cells give.
        let given = serde_json::json!({ "metrics": stored.metrics, "best": stored.best });
        let run = Self {
            algorithm: stored.algorithm,
            seed: stored.seed,
            parameters: stored.parameters,
            map,
            optimal_length: stored.optimal_length,
            result: RunResult {
                seed: stored.seed,
                best: stored.best,
                history: stored.history,
                ant_steps: stored.ant_steps,
            },
        };
        let best = run.result.best.as_ref();
        let derived = serde_json::json!({
            "metrics": run.metrics(),
            "best": best.map(|best| GridPath::from_cells(best.cells.clone())),
        });
        check_agrees(&given, &derived, REPRODUCE_TOLERANCE)
            .map_err(|e| ParseError::whole(format!("{e} (was the file edited?)")))?;
        Ok(run)
    }

    /// Writes the run file atomically.
    pub fn save(&self, path: &Path) -> Result<(), FileError> {
        fsutil::write_text_file(path, self.to_json())
    }

    /// Reads a run file.
    pub fn load(path: &Path) -> Result<Self, FileError> {
        fsutil::read_parsed(path, Self::from_json)
    }

    /// Whether `text` looks like a run file (its `format` field says so).
    pub fn is_run_file(text: &str) -> bool {
        #[derive(Deserialize)]
        struct Format {
            format: Option<String>,
        }
        serde_json::from_str::<Format>(text)
            .is_ok_and(|header| header.format.as_deref() == Some(FORMAT_TAG))
    }

    /// Runs the saved map, parameters and seed again.
    pub fn rerun(&self) -> Result<RunResult, ColonyError> {
        Ok(Colony::new(&self.map, self.parameters.clone())?.run(self.seed))
    }

    /// Whether `rerun` matches the saved run: the same paths and ant steps, and the same
    /// statistics and pheromone snapshots up to the precision of the JSON text.
    pub fn reproduced_by(&self, rerun: &RunResult) -> bool {
        let saved = &self.result;
        let same_best = match (&saved.best, &rerun.best) {
            (Some(a), Some(b)) => a.cells == b.cells && close(a.length, b.length),
            (None, None) => true,
            _ => false,
        };
        let (a, b) = (&saved.history, &rerun.history);
        let same_iterations = a.iterations.len() == b.iterations.len()
            && a.iterations.iter().zip(&b.iterations).all(|(x, y)| {
                x.iteration == y.iteration
                    && x.successes == y.successes
                    && close_option(x.best, y.best)
                    && close_option(x.mean, y.mean)
                    && close_option(x.worst, y.worst)
                    && close_option(x.best_so_far, y.best_so_far)
                    && x.best_path == y.best_path
                    && x.worst_path == y.worst_path
            });
        let rerun_snapshots = thin_snapshots(&b.snapshots);
        let same_snapshots = a.snapshots.len() == rerun_snapshots.len()
            && a.snapshots.iter().zip(&rerun_snapshots).all(|(x, y)| {
                x.iteration == y.iteration
                    && x.values.len() == y.values.len()
                    && x.values
                        .iter()
                        .zip(&y.values)
                        .all(|(&p, &q)| close(f64::from(p), f64::from(q)))
            });
        same_best && saved.ant_steps == rerun.ant_steps && same_iterations && same_snapshots
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::astar::astar;

    fn saved_run() -> RunFile {
        let mut map = GridMap::new("t", 7, 5).unwrap();
        for row in 0..4 {
            map.set_blocked(crate::map::Cell::new(3, row), true);
        }
        let parameters = Parameters {
            ants: 6,
            iterations: 8,
            ..Parameters::for_algorithm("diaco+").unwrap()
        };
        let result = Colony::new(&map, parameters.clone()).unwrap().run(4);
        let optimal_length =
            astar(&map, map.start(), map.goal(), parameters.move_rule()).map(|p| p.length);
        RunFile {
            algorithm: "diaco+".to_owned(),
            seed: 4,
            parameters,
            map,
            optimal_length,
            result,
        }
    }

    #[test]
    fn save_load_rerun_reproduces() {
        let run = saved_run();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.json");
        run.save(&path).unwrap();
        let loaded = RunFile::load(&path).unwrap();
        assert_eq!(loaded.algorithm, run.algorithm);
        assert_eq!(loaded.parameters, run.parameters);
        assert!(loaded.map.same_layout(&run.map));
        assert!(loaded.reproduced_by(&run.result));
        let rerun = loaded.rerun().unwrap();
        assert_eq!(rerun, run.result);
        assert!(loaded.reproduced_by(&rerun));
        assert_eq!(loaded.metrics(), run.metrics());
    }

    #[test]
    fn a_different_seed_does_not_reproduce() {
        let run = saved_run();
        let other = Colony::new(&run.map, run.parameters.clone())
            .unwrap()
            .run(5);
        assert!(!run.reproduced_by(&other) || other == run.result);
    }

    #[test]
    fn unknown_versions_and_formats_are_refused() {
        let text = saved_run().to_json().unwrap();
        let newer = text.replacen("\"version\": 1", "\"version\": 2", 1);
        let error = RunFile::from_json(&newer).unwrap_err();
        assert!(
            error.to_string().contains("unsupported version 2"),
            "{error}"
        );
        assert!(RunFile::is_run_file(&newer));
        let map = diaco_json::to_string(&GridMap::new("t", 2, 2).unwrap());
        let error = RunFile::from_json(&map).unwrap_err();
        assert!(error.to_string().contains("diaco-run"), "{error}");
        assert!(!RunFile::is_run_file(&map));
        let bad = text.replacen("\"rho\": 0.3", "\"rho\": 7.0", 1);
        let error = RunFile::from_json(&bad).unwrap_err();
        assert!(error.to_string().contains("rho"), "{error}");
    }
}
