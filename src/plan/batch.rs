//! Many runs at once: each algorithm of a comparison on seeds 1..=N, on every core (rayon),
//! with a progress counter and a cancel flag that a GUI or a progress bar can watch. The
//! outcomes come back in (algorithm, seed) order whatever the thread count, so statistics are
//! deterministic.

use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::history::History;
use super::metrics::{RunMetrics, RunOutcome};
use super::params::Parameters;
use super::request::{PlanError, Planner, Planning};
use crate::map::GridMap;
use crate::settings::{Kind, Param};

/// The most seeds a batch runs: 100 times the 100 runs a statistic of the paper's kind takes,
/// so one batch keeps at most a few megabytes of outcomes.
pub const MAX_SEEDS: usize = 10_000;

/// How many seeds a batch runs, 1..=N: `diaco compare --seeds`, the compare view's statistics
/// and the lesson files that store them.
pub const SEEDS: Param<u64> = Param {
    name: "seeds",
    label: "Seeds",
    unit: "",
    help: "Each algorithm runs on seeds 1..=N with the same ants, iterations and constants",
    kind: Kind::Count {
        get: |seeds| usize::try_from(*seeds).unwrap_or(usize::MAX),
        set: |seeds, value| *seeds = value as u64,
        min: 1,
        max: MAX_SEEDS,
    },
};

/// The most worker threads `--jobs` may ask for; a number above the machine's cores is cut to
/// them ([`worker_threads`]).
pub const MAX_JOBS: usize = 1024;

/// The worker threads of a batch (`diaco compare --jobs`).
pub const JOBS: Param<usize> = Param {
    name: "jobs",
    label: "Threads",
    unit: "",
    help: "Worker threads of a batch, at most the machine's cores",
    kind: Kind::Count {
        get: |jobs| *jobs,
        set: |jobs, value| *jobs = value,
        min: 1,
        max: MAX_JOBS,
    },
};

/// The threads a batch asked for `jobs` runs on: every core when `None`, else `jobs` cut to
/// the machine's cores (more threads than cores only share them), with the cores it has.
pub fn worker_threads(jobs: Option<usize>) -> (usize, usize) {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    (jobs.map_or(cores, |jobs| jobs.clamp(1, cores)), cores)
}

/// How far a batch got, shared with whoever shows it; setting `cancel` stops it early.
#[derive(Debug, Default)]
pub struct BatchProgress {
    /// Runs finished so far.
    pub done: AtomicUsize,
    /// Runs in the batch.
    pub total: AtomicUsize,
    /// Set to stop: runs not yet started are skipped (shared, so a job's own cancel flag can
    /// be this one).
    pub cancel: Arc<AtomicBool>,
}

impl BatchProgress {
    /// The finished share in `[0, 1]`.
    pub fn fraction(&self) -> f32 {
        let total = self.total.load(Ordering::Relaxed).max(1);
        self.done.load(Ordering::Relaxed) as f32 / total as f32
    }
}

/// Runs every parameter set on seeds `1..=seeds` through the planning API ([`Planning`]: one
/// set-up per parameter set, one run per seed), on the current rayon pool, calling `on_run`
/// after each run (from worker threads). Returns the outcomes of each parameter set in seed
/// order, or `None` if the batch was cancelled. The metrics are measured against `optimum`.
pub fn run_batch(
    map: &GridMap,
    params: &[Parameters],
    seeds: u64,
    optimum: Option<f64>,
    progress: &BatchProgress,
    on_run: &(dyn Fn() + Sync),
) -> Result<Option<Vec<Vec<RunOutcome>>>, PlanError> {
    let plannings = params
        .iter()
        .map(|p| {
            Planning::new(map, &Planner::Colony(Box::new(p.clone())))
                .map(Planning::without_snapshots)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tasks: Vec<(usize, u64)> = (0..plannings.len())
        .flat_map(|algo| (1..=seeds).map(move |seed| (algo, seed)))
        .collect();
    progress.total.store(tasks.len(), Ordering::Relaxed);
    let outcomes: Vec<Option<(usize, RunOutcome)>> = tasks
        .par_iter()
        .map(|&(algo, seed)| {
            if progress.cancel.load(Ordering::Relaxed) {
                return None;
            }
            let outcome = plannings[algo].run(seed);
            // Where A* finds no path the colony does not run: an empty history.
            let metrics = match &outcome.run {
                Some(run) => RunMetrics::of(&run.history, optimum),
                None => RunMetrics::of(&History::new(map.len(), 0), optimum),
            };
            progress.done.fetch_add(1, Ordering::Relaxed);
            on_run();
            Some((
                algo,
                RunOutcome {
                    seed,
                    metrics,
                    elapsed_ms: outcome.elapsed_ms,
                },
            ))
        })
        .collect();
    if progress.cancel.load(Ordering::Relaxed) {
        return Ok(None);
    }
    let mut grouped = vec![Vec::with_capacity(seeds as usize); plannings.len()];
    for (algo, outcome) in outcomes.into_iter().flatten() {
        grouped[algo].push(outcome);
    }
    Ok(Some(grouped))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcomes_are_in_seed_order_and_cancel_stops() {
        let map = crate::map::default_map().unwrap();
        let mut params = Parameters::for_algorithm("diaco").unwrap();
        params.iterations = 5;
        params.ants = 5;
        let progress = BatchProgress::default();
        let outcomes = run_batch(&map, &[params.clone()], 4, None, &progress, &|| {})
            .unwrap()
            .unwrap();
        assert_eq!(
            outcomes[0].iter().map(|o| o.seed).collect::<Vec<_>>(),
            [1, 2, 3, 4]
        );
        assert_eq!(progress.done.load(Ordering::Relaxed), 4);
        let cancelled = BatchProgress::default();
        cancelled.cancel.store(true, Ordering::Relaxed);
        assert!(
            run_batch(&map, &[params], 4, None, &cancelled, &|| {})
                .unwrap()
                .is_none()
        );
    }
}
