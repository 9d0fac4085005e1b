//! The numeric CSV files we write (gait timelines, simulation logs, convergence curves) and
//! read back (the first two), both through the `csv` crate: [`csv_text`] writes a header and
//! rows of numbers formatted by the caller; [`for_each_row`] reads the exact header, then rows
//! of finite numbers in time order, with `LINE: reason` errors.

use std::fmt::{Display, Write as _};

use crate::file_error::ParseError;
use crate::robot::{Joint, Leg};

/// The rows of a table that [`csv_text`] is writing: fields are appended one at a time (the
/// `csv` crate quotes any that need it) and [`CsvRows::end_row`] ends each line.
pub(crate) struct CsvRows {
    writer: csv::Writer<Vec<u8>>,
    /// The text of the field being written, kept to spare an allocation per field.
    field: String,
}

impl CsvRows {
    /// Appends a field with the text of `value` (`Display`: a number's shortest exact form).
    pub(crate) fn field(&mut self, value: impl Display) -> csv::Result<()> {
        self.field.clear();
        let _ = write!(self.field, "{value}");
        self.writer.write_field(&self.field)
    }

    /// Appends `value` with `decimals` places; a negative value that rounds to zero is
    /// written as zero, so equal data give equal files.
    pub(crate) fn fixed(&mut self, value: f64, decimals: usize) -> csv::Result<()> {
        self.field.clear();
        let _ = write!(self.field, "{value:.decimals$}");
        let negative_zero = self.field.starts_with('-')
            && self.field.bytes().all(|b| matches!(b, b'-' | b'0' | b'.'));
        self.writer
            .write_field(&self.field[usize::from(negative_zero)..])
    }

    /// Ends the line.
    pub(crate) fn end_row(&mut self) -> csv::Result<()> {
        self.writer.write_record(None::<&[u8]>)
    }
}

/// A number in its shortest exact form, or an empty field where there is none (no ant
/// arrived, no seed succeeded).
pub(crate) struct OrBlank(pub(crate) Option<f64>);

impl Display for OrBlank {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(value) => write!(f, "{value}"),
            None => Ok(()),
        }
    }
}

/// A CSV table as text, written with the `csv` crate: the comma-separated names of `header`
/// on the first line, then what `rows` appends; every line ends in `\n`.
pub(crate) fn csv_text(header: &str, rows: impl FnOnce(&mut CsvRows) -> csv::Result<()>) -> String {
    let mut table = CsvRows {
        writer: csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::new()),
        field: String::new(),
    };
    let written = table
        .writer
        .write_record(header.split(','))
        .and_then(|()| rows(&mut table))
        .map_err(|e| e.to_string())
        .and_then(|()| table.writer.into_inner().map_err(|e| e.to_string()))
        .and_then(|bytes| String::from_utf8(bytes).map_err(|e| e.to_string()));
    match written {
        Ok(text) => text,
        // The fields are Rust strings and a `Vec` takes any number of bytes, so neither the
        // writer nor the UTF-8 check can fail.
        Err(error) => unreachable!("writing CSV to memory failed: {error}"),
    }
}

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
/// names the file kind in errors. Our files quote nothing (their fields are names and
/// numbers), so a `"` is read as itself and refused where a number should be.
pub(crate) fn for_each_row(
    text: &str,
    header: &str,
    what: &str,
    mut row: impl FnMut(usize, &[f64]) -> Result<(), String>,
) -> Result<usize, ParseError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .quoting(false)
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

/// Like [`for_each_row`], but the columns are found by name: the header must hold each of
/// `names` once and nothing else, the first (time) first, the others in any order; `row` gets
/// every line's numbers in the order of `names`. So a reader takes a file whose joint columns
/// carry a URDF's joint names, or whose columns another tool reordered.
pub(crate) fn for_each_named_row(
    text: &str,
    names: &[String],
    what: &str,
    mut row: impl FnMut(usize, &[f64]) -> Result<(), String>,
) -> Result<usize, ParseError> {
    let header = text.lines().next().unwrap_or("").trim_end_matches('\r');
    if header.trim().is_empty() {
        // Empty: the plain reader says so.
        return for_each_row(text, &names.join(","), what, row);
    }
    let found: Vec<&str> = header.split(',').collect();
    if let Some(extra) = found.iter().find(|f| !names.iter().any(|n| n == *f)) {
        return Err(ParseError::at(
            1,
            format!("not {what}: unknown column {extra:?}"),
        ));
    }
    let mut order = Vec::with_capacity(names.len());
    for name in names {
        let mut at = found.iter().enumerate().filter(|(_, f)| **f == name);
        match (at.next(), at.next()) {
            (Some((index, _)), None) => order.push(index),
            (None, _) => {
                return Err(ParseError::at(1, format!("not {what}: no column {name:?}")));
            }
            (Some(_), Some(_)) => {
                return Err(ParseError::at(
                    1,
                    format!("not {what}: column {name:?} twice"),
                ));
            }
        }
    }
    if order.first() != Some(&0) {
        return Err(ParseError::at(
            1,
            format!(
                "not {what}: column 1 is {:?}, expected {:?}",
                found[0],
                names.first().map_or("", String::as_str)
            ),
        ));
    }
    let mut ordered = vec![0.0; names.len()];
    for_each_row(text, header, what, |line, values| {
        for (slot, &index) in ordered.iter_mut().zip(&order) {
            *slot = values[index];
        }
        row(line, &ordered)
    })
}

/// Our own robot's name of a joint in the gait and simulation CSVs, `<LEG>_<joint>`
/// (`RF_knee`); a robot read from a URDF has its own ([`crate::robot::Robot::joint_name`]).
pub(crate) fn our_joint_name(leg: Leg, joint: Joint) -> String {
    format!("{leg}_{joint}")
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
    fn numbers_are_written_as_asked_never_negative_zero_and_quoted_only_when_needed() {
        let text = csv_text("t,a,b", |rows| {
            rows.fixed(-1e-9, 6)?;
            rows.fixed(-0.25, 6)?;
            rows.fixed(1.0 / 3.0, 6)?;
            rows.end_row()?;
            rows.field(0.1 + 0.2)?;
            rows.field("")?;
            rows.field("x,\"y\"")?;
            rows.end_row()
        });
        assert_eq!(
            text,
            "t,a,b\n0.000000,-0.250000,0.333333\n0.30000000000000004,,\"x,\"\"y\"\"\"\n"
        );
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
        assert_eq!(
            line("t,a\n0,\"1\n"),
            "2: a: \"\\\"1\" is not a finite number"
        );
        assert!(line("t,a\n1,1\n0,1\n").starts_with("3: time 0 s comes after 1 s"));
        assert_eq!(line("t,a\n"), "a test table without rows");
        assert_eq!(flag("c", 1.0), Ok(true));
        assert!(flag("c", 0.5).is_err());
    }
}
