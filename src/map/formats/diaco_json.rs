//! Our map format: `{"format":"diaco-map","version":1,"name","width","height","cell_size_m",
//! "start":[c,r],"goal":[c,r],"rows":["..@@..", ...]}`, rows top to bottom, `.` free,
//! `@` obstacle, and an optional `"origin_m": [x, y, yaw]` kept from ROS maps.

use std::fmt::Write as _;

use serde::Deserialize;

use crate::file_error::ParseError;
use crate::map::{Cell, GridMap, check_size};

/// The value of the `format` field.
pub const FORMAT_TAG: &str = "diaco-map";
/// The only version this build reads and writes.
pub const VERSION: u32 = 1;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    /// Checked by [`check_header`] before the whole file is read.
    #[serde(rename = "format")]
    _format: serde::de::IgnoredAny,
    /// Checked by [`check_header`] before the whole file is read.
    #[serde(rename = "version")]
    _version: serde::de::IgnoredAny,
    name: String,
    width: u64,
    height: u64,
    cell_size_m: f64,
    start: [i64; 2],
    goal: [i64; 2],
    #[serde(default)]
    origin_m: Option<[f64; 3]>,
    rows: Vec<String>,
}

/// Only the fields that decide how to read the rest, so a newer version is refused by its
/// number rather than by the first field it added.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<serde_json::Value>,
}

/// A serde_json error as a parse error on its line, without serde's " at line L column C" tail.
pub fn json_error(error: &serde_json::Error) -> ParseError {
    let reason = error.to_string();
    // serde_json appends " at line L column C"; we report the line ourselves.
    let reason = match reason.rfind(" at line ") {
        Some(at) => reason[..at].to_owned(),
        None => reason,
    };
    if error.line() == 0 {
        ParseError::whole(reason)
    } else {
        ParseError::at(error.line(), reason)
    }
}

/// Checks the `format` and `version` fields of a map or run file, so other tools' JSON and
/// newer versions get a clear message.
pub fn check_header(text: &str, tag: &str, version: u32) -> Result<(), ParseError> {
    let header: Header = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    match header.format.as_deref() {
        Some(found) if found == tag => {}
        Some(other) => {
            return Err(ParseError::whole(format!(
                "\"format\" is \"{other}\", expected \"{tag}\""
            )));
        }
        None => {
            return Err(ParseError::whole(format!(
                "missing \"format\": \"{tag}\" field"
            )));
        }
    }
    match header.version {
        Some(serde_json::Value::Number(n)) if n.as_u64() == Some(u64::from(version)) => Ok(()),
        Some(other) => Err(ParseError::whole(format!(
            "unsupported version {other} (this build reads version {version})"
        ))),
        None => Err(ParseError::whole("missing \"version\" field")),
    }
}

/// The 1-based line where `needle` first occurs in `text`, for messages about a JSON value.
fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle)
        .map(|at| text[..at].bytes().filter(|&b| b == b'\n').count() + 1)
}

fn endpoint(map: &GridMap, what: &'static str, [col, row]: [i64; 2]) -> Result<Cell, ParseError> {
    if col < 0 || row < 0 || col as u64 >= map.width() as u64 || row as u64 >= map.height() as u64 {
        return Err(ParseError::whole(format!(
            "{what} {col},{row} is outside the {}×{} map",
            map.width(),
            map.height()
        )));
    }
    Ok(Cell::new(col as usize, row as usize))
}

/// Parses our map JSON.
pub fn parse(text: &str) -> Result<GridMap, ParseError> {
    check_header(text, FORMAT_TAG, VERSION)?;
    let file: MapFile = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    let (width, height) = check_size(file.width, file.height)?;
    let mut map = GridMap::new(file.name, width, height)?;
    map.set_cell_size_m(file.cell_size_m)?;
    if let Some(origin) = file.origin_m {
        if origin.iter().any(|v| !v.is_finite()) {
            return Err(ParseError::whole("origin_m has a non-finite value"));
        }
        map.set_origin_m(Some(origin));
    }
    if file.rows.len() != height {
        return Err(ParseError::whole(format!(
            "\"rows\" has {} rows, but \"height\" is {height}",
            file.rows.len()
        )));
    }
    for (row, text_row) in file.rows.iter().enumerate() {
        // Finding the line is a search through the whole text: done only on failure.
        let fail = |reason: String| ParseError {
            line: line_of(text, &format!("\"{text_row}\"")),
            reason: format!("map row {row}: {reason}"),
        };
        if text_row.len() != width || !text_row.is_ascii() {
            let cells = text_row.chars().count();
            if cells != width {
                return Err(fail(format!("has {cells} cells, but \"width\" is {width}")));
            }
        }
        for (col, ch) in text_row.chars().enumerate() {
            let blocked = match ch {
                '.' => false,
                '@' => true,
                other => {
                    return Err(fail(format!(
                        "unknown cell character {other:?} at column {col} (use '.' free or '@' obstacle)"
                    )));
                }
            };
            map.set_blocked(Cell::new(col, row), blocked);
        }
    }
    let start = endpoint(&map, "start", file.start)?;
    let goal = endpoint(&map, "goal", file.goal)?;
    map.set_start(start)?;
    map.set_goal(goal)?;
    Ok(map)
}

/// Writes a map as our JSON: one field per line, one map row per line, so files diff well.
pub fn to_string(map: &GridMap) -> String {
    let quoted = |text: &str| serde_json::to_string(text).unwrap_or_else(|_| "\"\"".to_owned());
    let number = |value: f64| serde_json::to_string(&value).unwrap_or_else(|_| "0".to_owned());
    let mut text = String::with_capacity(map.len() + map.height() * 8 + 256);
    let _ = writeln!(text, "{{");
    let _ = writeln!(text, "  \"format\": \"{FORMAT_TAG}\",");
    let _ = writeln!(text, "  \"version\": {VERSION},");
    let _ = writeln!(text, "  \"name\": {},", quoted(map.name()));
    let _ = writeln!(text, "  \"width\": {},", map.width());
    let _ = writeln!(text, "  \"height\": {},", map.height());
    let _ = writeln!(text, "  \"cell_size_m\": {},", number(map.cell_size_m()));
    let (start, goal) = (map.start(), map.goal());
    let _ = writeln!(text, "  \"start\": [{}, {}],", start.col, start.row);
    let _ = writeln!(text, "  \"goal\": [{}, {}],", goal.col, goal.row);
    if let Some([x, y, yaw]) = map.origin_m() {
        let _ = writeln!(
            text,
            "  \"origin_m\": [{}, {}, {}],",
            number(x),
            number(y),
            number(yaw)
        );
    }
    let _ = writeln!(text, "  \"rows\": [");
    for row in 0..map.height() {
        text.push_str("    \"");
        text.extend((0..map.width()).map(|col| {
            if map.is_blocked(Cell::new(col, row)) {
                '@'
            } else {
                '.'
            }
        }));
        text.push('"');
        if row + 1 < map.height() {
            text.push(',');
        }
        text.push('\n');
    }
    let _ = writeln!(text, "  ]");
    let _ = writeln!(text, "}}");
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"{"format":"diaco-map","version":1,"name":"s","width":3,"height":2,
"cell_size_m":0.5,"start":[0,0],"goal":[2,1],"rows":["..@",
"..."]}"#;

    #[test]
    fn parses_and_round_trips() {
        let map = parse(SMALL).unwrap();
        assert_eq!(map.width(), 3);
        assert!(map.is_blocked(Cell::new(2, 0)));
        assert_eq!(map.cell_size_m(), 0.5);
        let again = parse(&to_string(&map)).unwrap();
        assert_eq!(map, again);
    }

    #[test]
    fn rejects_other_versions_by_number() {
        let text = SMALL.replace("\"version\":1", "\"version\":2");
        let error = parse(&text).unwrap_err();
        assert!(error.reason.contains("unsupported version 2"), "{error}");
    }

    #[test]
    fn names_the_line_of_a_bad_row() {
        let text = SMALL.replace("\"...\"", "\"..x\"");
        let error = parse(&text).unwrap_err();
        assert_eq!(error.line, Some(3));
        assert!(error.reason.contains("'x'"), "{error}");
    }

    #[test]
    fn refuses_start_on_obstacle() {
        let text = SMALL.replace("\"start\":[0,0]", "\"start\":[2,0]");
        let error = parse(&text).unwrap_err();
        assert!(error.reason.contains("obstacle"), "{error}");
    }
}
