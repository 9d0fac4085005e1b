//! The multi-seed statistics table as CSV: one row per configuration, with its success and
//! optimal rates, the first-best and stable iterations (median, mean, 90th percentile), the
//! final best length or cost, the gap to A* with its confidence interval and the time per run.

use super::table::{OrBlank, csv_text};
use crate::plan::metrics::{Spread, Statistics};

/// The CSV header.
pub const HEADER: &str = "algorithm,runs,success_rate,optimal_rate,first_best_median,first_best_mean,first_best_p90,stable_median,stable_mean,stable_p90,best_length_mean,best_length_std,gap_pct_mean,gap_pct_ci95,ms_per_run";

/// The table of `rows` (a configuration's name and its statistics) as CSV text, header first.
pub fn statistics_csv(rows: &[(String, Statistics)]) -> String {
    csv_text(HEADER, |csv| {
        for (name, stats) in rows {
            let spread =
                |s: Option<Spread>| [s.map(|s| s.median), s.map(|s| s.mean), s.map(|s| s.p90)];
            csv.field(name)?;
            csv.field(stats.runs)?;
            csv.field(stats.success_rate)?;
            csv.field(stats.optimal_rate)?;
            for value in spread(stats.first_best_iter)
                .into_iter()
                .chain(spread(stats.stable_iter))
                .chain([
                    stats.best_length.map(|l| l.mean),
                    stats.best_length.map(|l| l.std),
                    stats.gap_pct_mean,
                    stats.gap_pct_ci95,
                ])
            {
                csv.field(OrBlank(value))?;
            }
            csv.field(stats.elapsed_ms_median)?;
            csv.end_row()?;
        }
        Ok(())
    })
}
