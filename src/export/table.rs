//! Reading back the numeric CSV files our writers make (gait timelines, simulation logs)
//! with the `csv` crate: the exact header, then rows of finite numbers in time order, with
//! `LINE: reason` errors.

use crate::file_error::ParseError;

/// A CSV error of the `csv` crate as a parse error at its line.
fn csv_error(error: &csv::Error) -> ParseError {
    let reason = match error.kind() {
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_owned(),
        _ => error.to_string(),
    };
    match error.position() {
        Some(position) => ParseError::at(line_of(position), reason),
        None => ParseError::whole(reason),
    }
}

fn line_of(position: &csv::Position) -> usize {
    usize::try_from(position.line()).unwrap_or(usize::MAX)
}

/// Calls `row` with the 1-based line number and the numbers of every data line of `text`
/// (read with the `csv` crate), which must start with `header` (the writer's header line) and
/// have that many columns in every line, the first column (time) never decreasing. `what`
/// names the file kind in errors.
pub(crate) fn for_each_row(
    text: &str,
    header: &str,
    what: &str,
    mut row: impl FnMut(usize, &[f64]) -> Result<(), String>,
) -> Result<usize, ParseError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let expected: Vec<&str> = header.split(',').collect();
    let Some(first) = records.next() else {
        return Err(ParseError::whole(format!("empty file, expected {what}")));
    };
    let first = first.map_err(|e| csv_error(&e))?;
    let found: Vec<&str> = first.iter().collect();
    if let Some((index, (want, got))) = expected
        .iter()
        .zip(found.iter().chain(std::iter::repeat(&"")))
        .enumerate()
        .find(|(_, (want, got))| want != got)
    {
        return Err(ParseError::at(
            1,
            format!(
                "not {what}: column {} is {got:?}, expected {want:?}",
                index + 1
            ),
        ));
    }
    if found.len() != expected.len() {
        return Err(ParseError::at(
            1,
            format!(
                "not {what}: {} columns, expected {}",
                found.len(),
                expected.len()
            ),
        ));
    }
    let mut values = Vec::with_capacity(expected.len());
    let mut previous_t = f64::NEG_INFINITY;
    let mut rows = 0;
    for record in records {
        let record = record.map_err(|e| csv_error(&e))?;
        let line_no = record.position().map_or(0, line_of);
        if record.len() == 1 && record[0].trim().is_empty() {
            continue;
        }
        values.clear();
        for (column, field) in record.iter().enumerate() {
            let name = expected.get(column).copied().unwrap_or("?");
            match field.trim().parse::<f64>() {
                Ok(value) if value.is_finite() => values.push(value),
                _ => {
                    return Err(ParseError::at(
                        line_no,
                        format!("{name}: {field:?} is not a finite number"),
                    ));
                }
            }
        }
        if values.len() != expected.len() {
            return Err(ParseError::at(
                line_no,
                format!("{} columns, expected {}", values.len(), expected.len()),
            ));
        }
        if values[0] < previous_t {
            return Err(ParseError::at(
                line_no,
                format!(
                    "time {} s comes after {previous_t} s: rows must be in time order",
                    values[0]
                ),
            ));
        }
        previous_t = values[0];
        row(line_no, &values).map_err(|reason| ParseError::at(line_no, reason))?;
        rows += 1;
    }
    if rows == 0 {
        return Err(ParseError::whole(format!("{what} without rows")));
    }
    Ok(rows)
}

/// A 0/1 column as a flag.
pub(crate) fn flag(name: &str, value: f64) -> Result<bool, String> {
    match value {
        0.0 => Ok(false),
        1.0 => Ok(true),
        _ => Err(format!("{name}: {value} is not 0 or 1")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vec<Vec<f64>>, ParseError> {
        let mut rows = Vec::new();
        for_each_row(text, "t,a", "a test table", |_, values| {
            rows.push(values.to_vec());
            Ok(())
        })?;
        Ok(rows)
    }

    #[test]
    fn rows_are_read_and_errors_name_their_line() {
        assert_eq!(
            read("t,a\n0,1\r\n0.5,2\n").unwrap(),
            [[0.0, 1.0], [0.5, 2.0]]
        );
        let line = |text: &str| read(text).unwrap_err().to_string();
        assert_eq!(
            line("t,b\n"),
            "1: not a test table: column 2 is \"b\", expected \"a\""
        );
        assert_eq!(
            line("t,a,c\n"),
            "1: not a test table: 3 columns, expected 2"
        );
        assert_eq!(
            line("t,a\n0,1\n1,x\n"),
            "3: a: \"x\" is not a finite number"
        );
        assert_eq!(line("t,a\n0,1\n1\n"), "3: 1 columns, expected 2");
        assert_eq!(line("t,a\n0,NaN\n"), "2: a: \"NaN\" is not a finite number");
        assert!(line("t,a\n1,1\n0,1\n").starts_with("3: time 0 s comes after 1 s"));
        assert_eq!(line("t,a\n"), "a test table without rows");
        assert_eq!(flag("c", 1.0), Ok(true));
        assert!(flag("c", 0.5).is_err());
    }
}
