//! Convergence metrics (SPEC §4, paper §5.1 and Figure 9): per run `first_best_iter`,
//! `stable_iter` and `optimal` against the A* optimum; over many seeds the success and optimal
//! rates, median / mean / p90 of both iteration metrics, the final length's mean ± std and
//! minimum, the gap to the optimum and the time per run.

use serde::{Deserialize, Serialize};

use super::history::History;

/// Two lengths closer than this are equal (SPEC §4).
pub const LENGTH_TOLERANCE: f64 = 1e-6;

/// How much longer (or costlier) than `optimum` `best` is, in per cent; `None` for a zero
/// optimum (start and goal in one cell). An optimal result's gap is exactly 0, not the last
/// bits of two summation orders ([`LENGTH_TOLERANCE`]). The statistics and the app's planner
/// panel both use it.
pub fn gap_pct(best: f64, optimum: f64) -> Option<f64> {
    if optimum <= 0.0 {
        None
    } else if (best - optimum).abs() <= LENGTH_TOLERANCE {
        Some(0.0)
    } else {
        Some(100.0 * (best - optimum) / optimum)
    }
}

/// The convergence metrics of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunMetrics {
    /// The run's final best length, if any ant ever reached the goal.
    pub best_length: Option<f64>,
    /// The first iteration (from 1) whose best equals the final best.
    pub first_best_iter: Option<usize>,
    /// The first iteration from which every later iteration's best equals the final best;
    /// `None` when the last iteration's best differs from it.
    pub stable_iter: Option<usize>,
    /// Whether the final best equals the A* optimum (`None` without an optimum).
    pub optimal: Option<bool>,
    /// The gap to the optimum in percent, `100·(L − L*)/L*`.
    pub gap_pct: Option<f64>,
}

fn same_length(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() <= LENGTH_TOLERANCE)
}

impl RunMetrics {
    /// The metrics of a run's history, against the A* optimum `optimum` when there is one.
    pub fn of(history: &History, optimum: Option<f64>) -> Self {
        let best_length = history.final_best();
        let Some(best) = best_length else {
            return Self {
                best_length: None,
                first_best_iter: None,
                stable_iter: None,
                optimal: optimum.map(|_| false),
                gap_pct: None,
            };
        };
        let first_best_iter = history
            .bests()
            .position(|length| same_length(length, best))
            .map(|index| index + 1);
        let unstable_after = history
            .bests()
            .rposition(|length| !same_length(length, best));
        let stable_iter = match unstable_after {
            None => Some(1),
            Some(index) if index + 1 < history.iterations.len() => Some(index + 2),
            Some(_) => None,
        };
        let optimal = optimum.map(|optimum| (best - optimum).abs() <= LENGTH_TOLERANCE);
        Self {
            best_length,
            first_best_iter,
            stable_iter,
            optimal,
            gap_pct: optimum.and_then(|optimum| gap_pct(best, optimum)),
        }
    }
}

/// Median, mean and 90th percentile of a sample, and the 95 % confidence interval of the mean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    /// The median (the 50th percentile).
    pub median: f64,
    /// The arithmetic mean.
    pub mean: f64,
    /// The 90th percentile.
    pub p90: f64,
    /// The half width of the 95 % confidence interval of the mean (see [`ci95_half_width`]);
    /// `None` for fewer than two values.
    pub ci95: Option<f64>,
}

/// Mean, sample standard deviation and minimum of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthSummary {
    /// The arithmetic mean.
    pub mean: f64,
    /// The sample standard deviation (n − 1 in the denominator; 0 for one value).
    pub std: f64,
    /// The smallest value.
    pub min: f64,
}

/// The `q`-quantile (0 ≤ q ≤ 1) of sorted values, interpolating linearly between ranks.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let rank = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let low = rank.floor() as usize;
            let high = rank.ceil() as usize;
            sorted[low] + (sorted[high] - sorted[low]) * (rank - low as f64)
        }
    }
}

fn sorted(values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut values: Vec<f64> = values.into_iter().collect();
    values.sort_by(f64::total_cmp);
    values
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

impl Spread {
    /// The spread of a sample; `None` when it is empty.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        let values = sorted(values);
        (!values.is_empty()).then(|| Self {
            median: quantile(&values, 0.5),
            mean: mean(&values),
            p90: quantile(&values, 0.9),
            ci95: ci95_half_width(&values),
        })
    }
}

impl LengthSummary {
    /// The summary of a sample; `None` when it is empty.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        let values = sorted(values);
        let first = *values.first()?;
        let average = mean(&values);
        let variance = if values.len() > 1 {
            values.iter().map(|v| (v - average).powi(2)).sum::<f64>() / (values.len() - 1) as f64
        } else {
            0.0
        };
        Some(Self {
            mean: average,
            std: variance.sqrt(),
            min: first,
        })
    }
}

/// One run as the statistics see it: its metrics and how long it took.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunOutcome {
    /// The seed.
    pub seed: u64,
    /// Its convergence metrics.
    pub metrics: RunMetrics,
    /// Wall-clock time of the run in milliseconds.
    pub elapsed_ms: f64,
}

/// Statistics of one algorithm over many seeds (SPEC §4).
///
/// A run that never reached the goal has no `first_best_iter`, and a run whose last iteration
/// missed its best has no `stable_iter`; both count as K + 1 in the spreads (ours), so an
/// algorithm is never flattered by leaving out the runs where it failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Statistics {
    /// How many runs.
    pub runs: usize,
    /// The share of runs in which some ant reached the goal.
    pub success_rate: f64,
    /// The share of runs whose final best equals the A* optimum.
    pub optimal_rate: f64,
    /// `first_best_iter` over the runs.
    pub first_best_iter: Option<Spread>,
    /// `stable_iter` over the runs.
    pub stable_iter: Option<Spread>,
    /// How many runs had a `stable_iter` at all.
    pub stable_runs: usize,
    /// The final best length over the successful runs.
    pub best_length: Option<LengthSummary>,
    /// The mean gap to the optimum in percent, over the successful runs.
    pub gap_pct_mean: Option<f64>,
    /// The half width of the 95 % confidence interval of that mean (Student's t over the
    /// successful runs); `None` for fewer than two.
    pub gap_pct_ci95: Option<f64>,
    /// The median time per run in milliseconds.
    pub elapsed_ms_median: f64,
}

impl Statistics {
    /// The statistics of `outcomes`, runs of `iterations` iterations each.
    pub fn of(outcomes: &[RunOutcome], iterations: usize) -> Self {
        let runs = outcomes.len();
        let share = |count: usize| {
            if runs == 0 {
                0.0
            } else {
                count as f64 / runs as f64
            }
        };
        let censored = |value: Option<usize>| value.unwrap_or(iterations + 1) as f64;
        let successes = outcomes
            .iter()
            .filter(|o| o.metrics.best_length.is_some())
            .count();
        let optimal = outcomes
            .iter()
            .filter(|o| o.metrics.optimal == Some(true))
            .count();
        let gaps: Vec<f64> = outcomes.iter().filter_map(|o| o.metrics.gap_pct).collect();
        Self {
            runs,
            success_rate: share(successes),
            optimal_rate: share(optimal),
            first_best_iter: Spread::of(
                outcomes.iter().map(|o| censored(o.metrics.first_best_iter)),
            ),
            stable_iter: Spread::of(outcomes.iter().map(|o| censored(o.metrics.stable_iter))),
            stable_runs: outcomes
                .iter()
                .filter(|o| o.metrics.stable_iter.is_some())
                .count(),
            best_length: LengthSummary::of(outcomes.iter().filter_map(|o| o.metrics.best_length)),
            gap_pct_mean: (!gaps.is_empty()).then(|| mean(&gaps)),
            gap_pct_ci95: ci95_half_width(&gaps),
            elapsed_ms_median: Spread::of(outcomes.iter().map(|o| o.elapsed_ms))
                .map_or(0.0, |spread| spread.median),
        }
    }
}

/// Student's t at 97.5 % for 1 to 30 degrees of freedom (two-sided 95 %).
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// The half width of the 95 % confidence interval of the mean of `values`: `t·s/√n` with
/// Student's t of n − 1 degrees of freedom (its expansion beyond 30); `None` for n < 2.
pub fn ci95_half_width(values: &[f64]) -> Option<f64> {
    let n = values.len();
    if n < 2 {
        return None;
    }
    let summary = LengthSummary::of(values.iter().copied())?;
    // Past the table, the first two terms of the Cornish–Fisher expansion of t about the
    // normal quantile z = 1.96: z + (z³ + z)/(4·df) + (5z⁵ + 16z³ + 3z)/(96·df²), within 0.001
    // of t from 31 degrees of freedom on (a flat 1.96 made the interval up to 4 % too narrow).
    let df = n - 1;
    let t = T_975.get(df - 1).copied().unwrap_or_else(|| {
        let (z, df) = (1.96_f64, df as f64);
        z + (z.powi(3) + z) / (4.0 * df)
            + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * df * df)
    });
    Some(t * summary.std / (n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_t_quantile_past_the_table_stays_close_to_students() {
        // Student's t, 97.5 % quantile (standard tables): df 31 → 2.0395, 60 → 2.0003,
        // 120 → 1.9799.
        for (df, quantile) in [(31_usize, 2.0395), (60, 2.0003), (120, 1.9799)] {
            let values: Vec<f64> = (0..=df).map(|i| (i % 2) as f64).collect();
            let summary =
                LengthSummary::of(values.iter().copied()).unwrap_or_else(|| panic!("values"));
            let half = ci95_half_width(&values).unwrap_or_else(|| panic!("an interval"));
            let t = half * ((df + 1) as f64).sqrt() / summary.std;
            assert!((t - quantile).abs() < 0.001, "df {df}: t {t}");
        }
    }
    use crate::plan::history::IterationRecord;

    fn history_of(bests: &[Option<f64>]) -> History {
        let mut history = History::new(1, bests.len());
        let mut so_far: Option<f64> = None;
        for (index, &best) in bests.iter().enumerate() {
            if let Some(b) = best {
                so_far = Some(so_far.map_or(b, |s| s.min(b)));
            }
            history.push(IterationRecord {
                iteration: index + 1,
                best,
                mean: best,
                worst: best,
                successes: usize::from(best.is_some()),
                best_so_far: so_far,
                best_path: Vec::new(),
                worst_path: Vec::new(),
            });
        }
        history
    }

    #[test]
    fn first_best_and_stable_iterations() {
        let history = history_of(&[
            None,
            Some(40.0),
            Some(31.0),
            Some(35.0),
            Some(31.0),
            Some(31.0),
        ]);
        let metrics = RunMetrics::of(&history, Some(31.0));
        assert_eq!(metrics.first_best_iter, Some(3));
        assert_eq!(metrics.stable_iter, Some(5));
        assert_eq!(metrics.optimal, Some(true));
        assert_eq!(metrics.gap_pct, Some(0.0));
    }

    #[test]
    fn a_run_that_never_settles_has_no_stable_iteration() {
        let history = history_of(&[Some(31.0), Some(33.0)]);
        let metrics = RunMetrics::of(&history, Some(30.0));
        assert_eq!(metrics.first_best_iter, Some(1));
        assert_eq!(metrics.stable_iter, None);
        assert_eq!(metrics.optimal, Some(false));
        assert!((metrics.gap_pct.unwrap() - 100.0 / 30.0).abs() < 1e-12);
        let settled = RunMetrics::of(&history_of(&[Some(5.0), Some(5.0)]), None);
        assert_eq!(settled.stable_iter, Some(1));
        assert_eq!(settled.optimal, None);
    }

    #[test]
    fn quantiles_interpolate() {
        let values = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&values, 0.5), 3.0);
        assert!((quantile(&values, 0.9) - 4.6).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.9), 7.0);
        let summary = LengthSummary::of([2.0, 4.0]).unwrap();
        assert_eq!(summary.mean, 3.0);
        assert!((summary.std - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(summary.min, 2.0);
        // n = 2: t(1) = 12.706, s = √2, so the half width is 12.706·√2/√2.
        assert!((ci95_half_width(&[2.0, 4.0]).unwrap() - 12.706).abs() < 1e-9);
        assert_eq!(ci95_half_width(&[2.0]), None);
    }

    #[test]
    fn failed_runs_count_as_k_plus_one() {
        let success = RunMetrics::of(&history_of(&[Some(3.0), Some(3.0)]), Some(3.0));
        let failure = RunMetrics::of(&history_of(&[None, None]), Some(3.0));
        let outcomes = [
            RunOutcome {
                seed: 1,
                metrics: success,
                elapsed_ms: 1.0,
            },
            RunOutcome {
                seed: 2,
                metrics: failure,
                elapsed_ms: 3.0,
            },
        ];
        let stats = Statistics::of(&outcomes, 2);
        assert_eq!(stats.runs, 2);
        assert_eq!(stats.success_rate, 0.5);
        assert_eq!(stats.optimal_rate, 0.5);
        assert_eq!(stats.first_best_iter.unwrap().mean, 2.0);
        assert_eq!(stats.stable_runs, 1);
        assert_eq!(stats.elapsed_ms_median, 2.0);
        assert_eq!(stats.gap_pct_mean, Some(0.0));
        assert_eq!(
            stats.gap_pct_ci95, None,
            "one successful run gives no interval"
        );
    }
}
