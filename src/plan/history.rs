//! The record of one colony run (SPEC §4): per iteration the best, mean and worst length of the
//! ants that reached the goal, how many did, the best length so far, the iteration's best and
//! worst paths, and pheromone snapshots at a stride that keeps the whole history under
//! [`HISTORY_LIMIT_BYTES`].

use serde::{Deserialize, Serialize};

use crate::map::Cell;

/// The most memory a run's history may take: half for pheromone snapshots, half for paths.
pub const HISTORY_LIMIT_BYTES: usize = 256 * 1024 * 1024;

/// What one iteration produced. Lengths are in cell units; `None` where no ant reached the goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationRecord {
    /// The iteration number, from 1.
    pub iteration: usize,
    /// The shortest length found in this iteration.
    pub best: Option<f64>,
    /// The mean length of the ants that reached the goal.
    pub mean: Option<f64>,
    /// The longest length found in this iteration.
    pub worst: Option<f64>,
    /// How many ants reached the goal.
    pub successes: usize,
    /// The shortest length found up to and including this iteration.
    pub best_so_far: Option<f64>,
    /// The iteration's best path (empty if none, or dropped to respect the memory limit).
    #[serde(default)]
    pub best_path: Vec<Cell>,
    /// The iteration's worst path (empty if none, or dropped to respect the memory limit).
    #[serde(default)]
    pub worst_path: Vec<Cell>,
}

/// The pheromone of every cell (0 on obstacles) after an iteration, row-major, as `f32`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PheromoneSnapshot {
    /// The iteration after which it was taken; 0 is the initial pheromone.
    pub iteration: usize,
    /// One value per cell, row-major.
    pub values: Vec<f32>,
}

/// Everything a run recorded, iteration by iteration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct History {
    /// One record per iteration, in order.
    pub iterations: Vec<IterationRecord>,
    /// Pheromone snapshots: iteration 0, every `snapshot_stride`-th iteration and the last.
    pub snapshots: Vec<PheromoneSnapshot>,
    /// The distance between snapshots, in iterations.
    pub snapshot_stride: usize,
    /// How many iterations lost their paths to the memory limit.
    pub paths_dropped: usize,
    #[serde(skip)]
    path_bytes: usize,
}

/// The snapshot stride for a run of `iterations` iterations on a map of `cells` cells: every
/// iteration where half of [`HISTORY_LIMIT_BYTES`] allows, else the smallest stride that fits.
pub fn snapshot_stride(cells: usize, iterations: usize) -> usize {
    let budget = HISTORY_LIMIT_BYTES / 2;
    let snapshot_bytes = (cells * size_of::<f32>()).max(1);
    let most = (budget / snapshot_bytes).max(2);
    if iterations < most {
        1
    } else {
        // Snapshots at 0, s, 2s, … and the last: at most floor(K/s) + 2 of them.
        iterations.div_ceil((most - 2).max(1))
    }
}

impl History {
    /// An empty history for a run of `iterations` iterations on a map of `cells` cells.
    pub fn new(cells: usize, iterations: usize) -> Self {
        Self {
            iterations: Vec::with_capacity(iterations),
            snapshots: Vec::new(),
            snapshot_stride: snapshot_stride(cells, iterations),
            paths_dropped: 0,
            path_bytes: 0,
        }
    }

    /// Whether the pheromone after `iteration` (0 = initial) is to be kept, in a run of
    /// `iterations` iterations.
    pub fn wants_snapshot(&self, iteration: usize, iterations: usize) -> bool {
        iteration.is_multiple_of(self.snapshot_stride.max(1)) || iteration == iterations
    }

    /// Keeps a snapshot of `pheromone` after `iteration`.
    pub fn push_snapshot(&mut self, iteration: usize, pheromone: &[f64]) {
        self.snapshots.push(PheromoneSnapshot {
            iteration,
            values: pheromone.iter().map(|&tau| tau as f32).collect(),
        });
    }

    /// Appends an iteration's record, dropping its paths if they would break the memory limit.
    pub fn push(&mut self, mut record: IterationRecord) {
        let bytes = (record.best_path.len() + record.worst_path.len()) * size_of::<Cell>();
        if self.path_bytes + bytes > HISTORY_LIMIT_BYTES / 2 {
            record.best_path = Vec::new();
            record.worst_path = Vec::new();
            self.paths_dropped += 1;
        } else {
            self.path_bytes += bytes;
        }
        self.iterations.push(record);
    }

    /// The best length of each iteration, in order.
    pub fn bests(&self) -> impl ExactSizeIterator<Item = Option<f64>> + DoubleEndedIterator + '_ {
        self.iterations.iter().map(|record| record.best)
    }

    /// The final best length of the run (the best so far after the last iteration).
    pub fn final_best(&self) -> Option<f64> {
        self.iterations.last().and_then(|record| record.best_so_far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_maps_snapshot_every_iteration() {
        assert_eq!(snapshot_stride(400, 200), 1);
        let history = History::new(400, 200);
        assert!((0..=200).all(|k| history.wants_snapshot(k, 200)));
    }

    #[test]
    fn large_maps_stride_to_fit_the_limit() {
        for (cells, iterations) in [(256 * 256, 200), (1024 * 1024, 200), (4096 * 4096, 500)] {
            let history = History::new(cells, iterations);
            let kept = (0..=iterations)
                .filter(|&k| history.wants_snapshot(k, iterations))
                .count();
            assert!(
                kept * cells * 4 <= HISTORY_LIMIT_BYTES / 2,
                "{cells} {kept}"
            );
            assert!(kept >= 2);
        }
    }

    #[test]
    fn paths_beyond_the_limit_are_dropped() {
        let mut history = History::new(4, 1);
        let huge = vec![Cell::new(0, 0); HISTORY_LIMIT_BYTES / 2 / size_of::<Cell>() + 1];
        let record = IterationRecord {
            iteration: 1,
            best: Some(1.0),
            mean: Some(1.0),
            worst: Some(1.0),
            successes: 1,
            best_so_far: Some(1.0),
            best_path: huge,
            worst_path: Vec::new(),
        };
        history.push(record);
        assert_eq!(history.paths_dropped, 1);
        assert!(history.iterations[0].best_path.is_empty());
        assert_eq!(history.final_best(), Some(1.0));
    }
}
