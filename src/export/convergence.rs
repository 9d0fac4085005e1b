//! The convergence curve of one run as CSV: a line per iteration with the best, mean and worst
//! length of its ants that reached the goal, how many did, and the best length so far (empty
//! where no ant arrived).

use std::path::Path;

use super::table::{OrBlank, csv_text};
use crate::file_error::FileError;
use crate::fsutil;
use crate::plan::history::IterationRecord;

/// The CSV header.
pub const HEADER: &str = "iteration,best,mean,worst,successes,best_so_far";

/// The curve of `records` as CSV text, header first.
pub fn convergence_csv<'a>(records: impl IntoIterator<Item = &'a IterationRecord>) -> String {
    csv_text(HEADER, |rows| {
        for r in records {
            rows.field(r.iteration)?;
            for length in [r.best, r.mean, r.worst] {
                rows.field(OrBlank(length))?;
            }
            rows.field(r.successes)?;
            rows.field(OrBlank(r.best_so_far))?;
            rows.end_row()?;
        }
        Ok(())
    })
}

/// Writes the curve of `records` to `out`, atomically.
pub fn write_convergence_csv<'a>(
    out: &Path,
    records: impl IntoIterator<Item = &'a IterationRecord>,
) -> Result<(), FileError> {
    fsutil::write_atomic(out, convergence_csv(records).as_bytes())
        .map_err(|e| FileError::io(out, &e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::formats::diaco_json;
    use crate::plan::colony::Colony;
    use crate::plan::params::Parameters;

    #[test]
    fn a_line_per_iteration_with_empty_cells_where_no_ant_arrived() {
        let map = diaco_json::parse(include_str!("../../maps/liu2017-20x20.json"))
            .unwrap_or_else(|e| panic!("{e}"));
        let params = Parameters {
            iterations: 5,
            ..Parameters::for_algorithm("aco").unwrap_or_else(|e| panic!("{e}"))
        };
        let run = Colony::new(&map, params)
            .unwrap_or_else(|e| panic!("{e}"))
            .run(1);
        let csv = convergence_csv(&run.history.iterations);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], HEADER);
        assert_eq!(lines.len(), 6);
        for (k, line) in lines[1..].iter().enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 6);
            assert_eq!(fields[0], (k + 1).to_string());
            let record = &run.history.iterations[k];
            assert_eq!(fields[4], record.successes.to_string());
            assert_eq!(fields[1].is_empty(), record.best.is_none());
        }
    }
}
