//! MovingAI scenario files: `version 1`, then one tab-separated line per problem:
//! `bucket map width height start_x start_y goal_x goal_y optimal_length` (x = column,
//! y = row from the top).

use crate::file_error::ParseError;
use crate::map::{Cell, GridMap};

/// The tightest tolerance on a scenario's optimum: generators sum steps in floating point
/// and print values off by about 1e-8 in the last decimals.
pub const MIN_LENGTH_TOLERANCE: f64 = 1e-6;

/// One shortest-path problem of a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// 1-based line in the file.
    pub line: usize,
    /// Difficulty bucket.
    pub bucket: u32,
    /// The map file the scenario names.
    pub map_name: String,
    /// Map width the scenario expects.
    pub width: usize,
    /// Map height the scenario expects.
    pub height: usize,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// Optimal octile length without corner cutting.
    pub optimal_length: f64,
    /// Half a unit of the last decimal the file prints for the optimum (`3.41421` → 5e-6;
    /// the value is rounded to what is printed), and never less than [`MIN_LENGTH_TOLERANCE`]:
    /// a found length within this of the optimum is equal to it.
    pub length_tolerance: f64,
}

/// Parses a scenario file.
pub fn parse(text: &str) -> Result<Vec<Scenario>, ParseError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let Some((first_no, first)) = lines.by_ref().find(|(_, l)| !l.trim().is_empty()) else {
        return Err(ParseError::whole("the scenario file is empty"));
    };
    let words: Vec<&str> = first.split_whitespace().collect();
    match words.as_slice() {
        ["version", "1" | "1.0"] => {}
        ["version", other] => {
            return Err(ParseError::at(
                first_no,
                format!("unsupported scenario version {other:?} (expected 1)"),
            ));
        }
        _ => {
            return Err(ParseError::at(
                first_no,
                format!(
                    "expected the header \"version 1\", found {first:?} (is this a MovingAI .scen file?)"
                ),
            ));
        }
    }
    let mut scenarios = Vec::new();
    for (line_no, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split('\t').collect();
        if fields.len() != 9 {
            return Err(ParseError::at(
                line_no,
                format!("expected 9 tab-separated fields, found {}", fields.len()),
            ));
        }
        let int = |index: usize, what: &str| -> Result<usize, ParseError> {
            fields[index].trim().parse::<usize>().map_err(|_| {
                ParseError::at(
                    line_no,
                    format!(
                        "{what} must be a non-negative whole number, found {:?}",
                        fields[index]
                    ),
                )
            })
        };
        let optimal_length: f64 = fields[8].trim().parse().map_err(|_| {
            ParseError::at(
                line_no,
                format!("optimal length must be a number, found {:?}", fields[8]),
            )
        })?;
        if !(optimal_length.is_finite() && optimal_length >= 0.0) {
            return Err(ParseError::at(
                line_no,
                format!("optimal length {optimal_length} is not a finite non-negative number"),
            ));
        }
        let decimals = fields[8]
            .trim()
            .split_once('.')
            .map_or(0, |(_, fraction)| fraction.len().min(15));
        let length_tolerance = (0.5 * 10f64.powi(-(decimals as i32))).max(MIN_LENGTH_TOLERANCE);
        scenarios.push(Scenario {
            line: line_no,
            bucket: int(0, "bucket")? as u32,
            map_name: fields[1].to_owned(),
            width: int(2, "width")?,
            height: int(3, "height")?,
            start: Cell::new(int(4, "start x")?, int(5, "start y")?),
            goal: Cell::new(int(6, "goal x")?, int(7, "goal y")?),
            optimal_length,
            length_tolerance,
        });
    }
    Ok(scenarios)
}

/// Checks that a scenario fits `map`: same size, start and goal inside and free.
pub fn check_against(scenario: &Scenario, map: &GridMap) -> Result<(), ParseError> {
    if scenario.width != map.width() || scenario.height != map.height() {
        return Err(ParseError::at(
            scenario.line,
            format!(
                "scenario is for a {}×{} map, but the map is {}×{}",
                scenario.width,
                scenario.height,
                map.width(),
                map.height()
            ),
        ));
    }
    map.check_endpoint("start", scenario.start)
        .and_then(|()| map.check_endpoint("goal", scenario.goal))
        .map_err(|e| ParseError::at(scenario.line, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_lines() {
        let text = "version 1\n0\tm.map\t4\t3\t1\t2\t3\t0\t3.5\n";
        let scenarios = parse(text).unwrap();
        assert_eq!(scenarios.len(), 1);
        assert_eq!(scenarios[0].start, Cell::new(1, 2));
        assert_eq!(scenarios[0].line, 2);
        assert!((scenarios[0].length_tolerance - 0.05).abs() < 1e-9);
    }

    #[test]
    fn rejects_bad_fields() {
        let error = parse("version 1\n0\tm.map\t4\t3\t-1\t2\t3\t0\t3.5\n").unwrap_err();
        assert_eq!(error.line, Some(2));
        assert!(parse("version 2\n").is_err());
        let error = parse("\nversion1\n").unwrap_err();
        assert_eq!(error.line, Some(2));
        assert!(
            error.reason.contains("expected the header \"version 1\""),
            "{error}"
        );
        assert!(parse("version 1 2\n").is_err());
        assert!(parse("").is_err());
        assert!(parse("version 1\n0\tm.map\t4\t3\t1\t2\t3\t0\tNaN\n").is_err());
    }
}
