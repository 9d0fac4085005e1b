//! Our map format: `{"format":"diaco-map","version":1,"name","width","height","cell_size_m",
//! "start":[c,r],"goal":[c,r],"rows":["..@@..", ...]}`, rows top to bottom, `.` free,
//! `@` obstacle, and an optional `"origin_m": [x, y, yaw]` kept from ROS maps.
//!
//! Version 2 adds terrain: an optional `"terrain": [{"name": "floor", "cost": 1}, …]` (the
//! map's class table; the default table when absent) and an optional `"costs": ["1123", …]`,
//! H strings of W digits 1–9 in the order of `rows` (an obstacle's digit is ignored, with a
//! warning naming the first obstacle whose digit is not 1; all 1 when absent). A version-1
//! file carries neither field, and neither field may be `null`. A map with plain floor
//! everywhere and the default table is written as version 1, byte for byte as before terrain
//! existed.

use std::fmt::Write as _;

use serde::Deserialize;

use crate::file_error::ParseError;
use crate::json_file::{check_header_versions, json_error};
use crate::map::terrain::{FLOOR_COST, MAX_COST, TerrainTable};
use crate::map::{Cell, GridMap, check_size};

/// The value of the `format` field.
pub const FORMAT_TAG: &str = "diaco-map";
/// The version of a map without terrain (what every file before terrain costs was).
pub const VERSION: u32 = 1;
/// The version that adds `terrain` and `costs`.
pub const VERSION_TERRAIN: u32 = 2;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    /// Checked by [`check_header_versions`] before the whole file is read.
    #[serde(rename = "format")]
    _format: serde::de::IgnoredAny,
    /// Checked by [`check_header_versions`] before the whole file is read.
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
    /// `None` when the key is absent, `Some(None)` when it is `null`.
    #[serde(default, deserialize_with = "present")]
    terrain: Option<Option<TerrainTable>>,
    /// `None` when the key is absent, `Some(None)` when it is `null`.
    #[serde(default, deserialize_with = "present")]
    costs: Option<Option<Vec<String>>>,
}

/// A key that is there, its value or `null` (serde calls this only for a key it finds, so
/// an absent key stays `None`, its default).
fn present<'de, D, T>(deserializer: D) -> Result<Option<Option<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<T>::deserialize(deserializer).map(Some)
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

/// Parses a map that our own writer wrote: the built-in maps and the map inside a run file,
/// a lesson or an autosave. Such a map reads without a warning, so a warning
/// ([`parse_with_warnings`]) is refused as the error.
pub fn parse(text: &str) -> Result<GridMap, ParseError> {
    let mut warnings = Vec::new();
    let map = parse_with_warnings(text, &mut warnings)?;
    match warnings.into_iter().next() {
        Some(warning) => Err(ParseError::whole(warning)),
        None => Ok(map),
    }
}

/// Parses our map JSON, version 1 or 2, a map file as the format allows it: what it reads
/// but ignores (an obstacle's cost digit) goes to `warnings`.
pub fn parse_with_warnings(text: &str, warnings: &mut Vec<String>) -> Result<GridMap, ParseError> {
    let version = check_header_versions(text, FORMAT_TAG, &[VERSION, VERSION_TERRAIN])?;
    let file: MapFile = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    for (field, value) in [
        ("terrain", file.terrain.as_ref().map(Option::is_some)),
        ("costs", file.costs.as_ref().map(Option::is_some)),
    ] {
        let reason = match value {
            Some(_) if version == VERSION => {
                format!("\"{field}\" needs \"version\": {VERSION_TERRAIN}")
            }
            Some(false) => format!("\"{field}\" is null: give its value or leave the key out"),
            Some(true) | None => continue,
        };
        return Err(ParseError {
            line: line_of(text, &format!("\"{field}\"")),
            reason,
        });
    }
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
    if let Some(terrain) = file.terrain.flatten() {
        map.set_terrain(terrain);
    }
    if let Some(costs) = file.costs.flatten()
        && let Some(warning) = read_costs(text, &mut map, &costs)?
    {
        warnings.push(warning);
    }
    let start = endpoint(&map, "start", file.start)?;
    let goal = endpoint(&map, "goal", file.goal)?;
    map.set_start(start)?;
    map.set_goal(goal)?;
    Ok(map)
}

/// Reads the `costs` rows into `map`, whose obstacles are already set. An obstacle's digit is
/// ignored; the warning names the first obstacle whose digit is not 1, and how many there are.
fn read_costs(
    text: &str,
    map: &mut GridMap,
    costs: &[String],
) -> Result<Option<String>, ParseError> {
    let (width, height) = (map.width(), map.height());
    if costs.len() != height {
        return Err(ParseError {
            line: line_of(text, "\"costs\""),
            reason: format!(
                "\"costs\" has {} rows, but \"height\" is {height}",
                costs.len()
            ),
        });
    }
    // The first obstacle with a cost other than 1 (its line, cell and digit), and how many.
    let mut ignored: Option<(Option<usize>, Cell, u8)> = None;
    let mut ignored_count = 0_usize;
    for (row, digits) in costs.iter().enumerate() {
        let fail = |reason: String| ParseError {
            line: line_of(text, &format!("\"{digits}\"")),
            reason: format!("costs row {row}: {reason}"),
        };
        let cells = digits.chars().count();
        if cells != width {
            return Err(fail(format!("has {cells} cells, but \"width\" is {width}")));
        }
        for (col, ch) in digits.chars().enumerate() {
            let cost = match ch.to_digit(10) {
                Some(digit @ 1..) => digit as u8,
                _ => {
                    return Err(fail(format!(
                        "unknown cost {ch:?} at column {col} (use the digits 1 to {MAX_COST})"
                    )));
                }
            };
            let cell = Cell::new(col, row);
            if map.is_blocked(cell) {
                if cost != FLOOR_COST {
                    ignored_count += 1;
                    if ignored.is_none() {
                        ignored = Some((line_of(text, &format!("\"{digits}\"")), cell, cost));
                    }
                }
                continue;
            }
            map.set_cost(cell, cost)?;
        }
    }
    Ok(ignored.map(|(line, cell, cost)| {
        let at = line.map_or_else(String::new, |line| format!("line {line}: "));
        let others = match ignored_count - 1 {
            0 => String::new(),
            1 => " (and 1 more obstacle)".to_owned(),
            more => format!(" (and {more} more obstacles)"),
        };
        format!(
            "{at}\"costs\" gives the obstacle {cell} cost {cost}{others}: an obstacle's digit is ignored (obstacles carry no cost)"
        )
    }))
}

/// Writes a map as our JSON: one field per line, one map row per line, so files diff well.
/// A map with costs or its own terrain table is written as version 2, any other as version 1.
pub fn to_string(map: &GridMap) -> String {
    let quoted = |text: &str| serde_json::to_string(text).unwrap_or_else(|_| "\"\"".to_owned());
    let number = |value: f64| serde_json::to_string(&value).unwrap_or_else(|_| "0".to_owned());
    let custom_terrain = *map.terrain() != TerrainTable::default();
    let version = if map.has_costs() || custom_terrain {
        VERSION_TERRAIN
    } else {
        VERSION
    };
    let mut text = String::with_capacity(2 * (map.len() + map.height() * 8) + 512);
    let _ = writeln!(text, "{{");
    let _ = writeln!(text, "  \"format\": \"{FORMAT_TAG}\",");
    let _ = writeln!(text, "  \"version\": {version},");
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
    if custom_terrain {
        let _ = writeln!(text, "  \"terrain\": [");
        let classes = map.terrain().classes();
        for (index, class) in classes.iter().enumerate() {
            let comma = if index + 1 < classes.len() { "," } else { "" };
            let _ = writeln!(
                text,
                "    {{\"name\": {}, \"cost\": {}}}{comma}",
                quoted(&class.name),
                class.cost
            );
        }
        let _ = writeln!(text, "  ],");
    }
    let blocked = map.obstacle_mask();
    let end = if map.has_costs() { "," } else { "" };
    write_rows(&mut text, "rows", map, end, |index| {
        if blocked[index] { '@' } else { '.' }
    });
    if map.has_costs() {
        let costs = map.costs();
        write_rows(&mut text, "costs", map, "", |index| {
            char::from(b'0' + costs[index])
        });
    }
    let _ = writeln!(text, "}}");
    text
}

/// Writes `"key": [` then one quoted string per map row, each cell the character `cell`
/// gives its row-major index, then `]` and `end`.
fn write_rows(
    text: &mut String,
    key: &str,
    map: &GridMap,
    end: &str,
    cell: impl Fn(usize) -> char,
) {
    let _ = writeln!(text, "  \"{key}\": [");
    for row in 0..map.height() {
        text.push_str("    \"");
        text.extend((row * map.width()..(row + 1) * map.width()).map(&cell));
        text.push('"');
        if row + 1 < map.height() {
            text.push(',');
        }
        text.push('\n');
    }
    let _ = writeln!(text, "  ]{end}");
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
        let text = SMALL.replace("\"version\":1", "\"version\":3");
        let error = parse(&text).unwrap_err();
        assert!(
            error.reason.contains("unsupported version 3") && error.reason.contains("1 and 2"),
            "{error}"
        );
    }

    #[test]
    fn version_2_costs_and_terrain_round_trip_exactly() {
        let text = SMALL.replace("\"version\":1", "\"version\":2").replace(
            "\"...\"]",
            "\"...\"], \"costs\": [\"151\", \"321\"], \"terrain\": [{\"name\": \"floor\", \"cost\": 1}, {\"name\": \"ice\", \"cost\": 5}]",
        );
        let map = parse(&text).unwrap();
        assert_eq!(map.cost(Cell::new(1, 0)), 5);
        // An obstacle's digit is 1: obstacles carry no cost.
        assert_eq!(map.cost(Cell::new(2, 0)), 1);
        assert_eq!(map.cost(Cell::new(0, 1)), 3);
        assert_eq!(map.terrain().name_of(5), "ice");
        let written = to_string(&map);
        assert!(written.contains("\"version\": 2"), "{written}");
        assert_eq!(parse(&written).unwrap(), map);
        assert_eq!(to_string(&parse(&written).unwrap()), written);
    }

    #[test]
    fn a_map_without_costs_is_written_as_version_1() {
        let map = parse(SMALL).unwrap();
        let written = to_string(&map);
        assert!(written.contains("\"version\": 1,"), "{written}");
        assert!(!written.contains("costs") && !written.contains("terrain"));
        let mut costly = map.clone();
        costly.set_cost(Cell::new(0, 0), 4).unwrap();
        let costly_text = to_string(&costly);
        assert!(costly_text.contains("\"version\": 2,") && !costly_text.contains("terrain"));
        assert_eq!(parse(&costly_text).unwrap(), costly);
    }

    #[test]
    fn bad_costs_are_refused_with_their_line() {
        let v2 = SMALL.replace("\"version\":1", "\"version\":2");
        let with_costs =
            |costs: &str| v2.replace("\"...\"]", &format!("\"...\"],\n\"costs\": {costs}"));
        let error = parse(&with_costs("[\"110\", \"111\"]")).unwrap_err();
        assert!(
            error.reason.contains("costs row 0") && error.reason.contains("'0'"),
            "{error}"
        );
        assert_eq!(error.line, Some(4));
        let error = parse(&with_costs("[\"113\", \"111\"]")).unwrap_err();
        assert!(
            error.reason.contains("the obstacle (2, 0) cost 3"),
            "our own files carry 1 under an obstacle: {error}"
        );
        let error = parse(&with_costs("[\"11\", \"111\"]")).unwrap_err();
        assert!(error.reason.contains("has 2 cells"), "{error}");
        let error = parse(&with_costs("[\"111\"]")).unwrap_err();
        assert!(error.reason.contains("1 rows"), "{error}");
        let in_v1 = SMALL.replace("\"...\"]", "\"...\"], \"costs\": [\"111\", \"111\"]");
        let error = parse(&in_v1).unwrap_err();
        assert!(error.reason.contains("needs \"version\": 2"), "{error}");
        let twin = v2.replace(
            "\"...\"]",
            "\"...\"], \"terrain\": [{\"name\": \"a\", \"cost\": 2}, {\"name\": \"b\", \"cost\": 2}]",
        );
        let error = parse(&twin).unwrap_err();
        assert!(error.reason.contains("both have cost 2"), "{error}");
    }

    /// The terrain spec: "an obstacle cell's digit is ignored" — read, with a warning that
    /// names the first such cell.
    #[test]
    fn an_obstacle_cost_is_ignored_with_a_warning() {
        let text = SMALL
            .replace("\"version\":1", "\"version\":2")
            .replace("\"...\"]", "\"...\"],\n\"costs\": [\"127\", \"111\"]");
        let mut warnings = Vec::new();
        let map = parse_with_warnings(&text, &mut warnings).unwrap();
        assert!(map.is_blocked(Cell::new(2, 0)));
        assert_eq!(map.cost(Cell::new(1, 0)), 2);
        assert_eq!(
            warnings,
            [
                "line 4: \"costs\" gives the obstacle (2, 0) cost 7: an obstacle's digit is ignored (obstacles carry no cost)"
            ]
        );
        let mut one = Vec::new();
        let plain = text.replace("\"127\"", "\"121\"");
        assert_eq!(parse_with_warnings(&plain, &mut one).unwrap(), map);
        assert!(one.is_empty());
    }

    /// A version-1 file carries neither `terrain` nor `costs`, `null` included; in version 2
    /// a key that is there has a value.
    #[test]
    fn null_terrain_and_costs_are_refused() {
        for field in ["terrain", "costs"] {
            for (version, expected) in [(1, "needs \"version\": 2"), (2, "is null")] {
                let text = SMALL
                    .replace("\"version\":1", &format!("\"version\":{version}"))
                    .replace("\"...\"]", &format!("\"...\"],\n\"{field}\": null"));
                let error = parse(&text).unwrap_err();
                assert!(
                    error.reason.contains(expected),
                    "{field} v{version}: {error}"
                );
                assert_eq!(error.line, Some(4), "{error}");
            }
        }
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
