//! MovingAI benchmark maps (Sturtevant 2012): a header of `type`, `height`, `width` lines in
//! any order, each at most once and spelt in lower case as the benchmark's files are (`type`
//! may be missing: the map is read as octile, with a warning), the line `map`, then the rows. `.` and `G` are free,
//! `@`, `O` and `T` blocked; `S` (swamp) and `W` (water) are free cells of the terrain classes
//! `swamp` and `water` of the default table (costs 7 and 9). Writing turns those two classes
//! back into `S` and `W`; the format has no other costs.

use crate::file_error::ParseError;
use crate::map::terrain::{FLOOR_COST, TerrainTable};
use crate::map::{Cell, GridMap, check_size};

/// The terrain class of a MovingAI `S` cell.
pub const SWAMP_CLASS: &str = "swamp";
/// The terrain class of a MovingAI `W` cell.
pub const WATER_CLASS: &str = "water";

/// The cost of the class `name` in `table`, if it has one.
fn class_cost(table: &TerrainTable, name: &str) -> Option<u8> {
    table.by_name(name).map(|class| class.cost)
}

/// Parses a MovingAI `.map`; start and goal go on the first and last free cells.
pub fn parse(text: &str, name: &str, warnings: &mut Vec<String>) -> Result<GridMap, ParseError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let mut width = None;
    let mut height = None;
    let mut saw_map = false;
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for (line_no, line) in lines.by_ref() {
        let mut parts = line.split_whitespace();
        let Some(key) = parts.next() else { continue };
        if let Some((_, first)) = seen.iter().find(|(seen, _)| *seen == key) {
            return Err(ParseError::at(
                line_no,
                format!("a second header line \"{key}\" (the first is line {first})"),
            ));
        }
        seen.push((key, line_no));
        let value = parts.next();
        if let Some(extra) = parts.next() {
            return Err(ParseError::at(
                line_no,
                format!("unexpected {extra:?} after the header line \"{key}\""),
            ));
        }
        let number = |what: &str| -> Result<u64, ParseError> {
            let Some(value) = value else {
                return Err(ParseError::at(line_no, format!("\"{what}\" has no value")));
            };
            value.parse::<u64>().map_err(|_| {
                ParseError::at(
                    line_no,
                    format!("\"{what}\" must be a whole number of cells, found {value:?}"),
                )
            })
        };
        match key {
            "type" => {
                if value != Some("octile") {
                    warnings.push(format!(
                        "line {line_no}: map type {:?} read as octile",
                        value.unwrap_or("")
                    ));
                }
            }
            "height" => height = Some(number("height")?),
            "width" => width = Some(number("width")?),
            "map" => {
                if let Some(extra) = value {
                    return Err(ParseError::at(
                        line_no,
                        format!("unexpected {extra:?} after the header line \"map\""),
                    ));
                }
                saw_map = true;
                break;
            }
            other => {
                return Err(ParseError::at(
                    line_no,
                    format!(
                        "unexpected header line {other:?} (expected type, height, width or map, in lower case)"
                    ),
                ));
            }
        }
    }
    if !saw_map {
        return Err(ParseError::whole(
            "missing the \"map\" line that ends the header (is this a MovingAI .map file?)",
        ));
    }
    let (Some(width), Some(height)) = (width, height) else {
        let missing = if width.is_none() { "width" } else { "height" };
        return Err(ParseError::whole(format!(
            "the header has no \"{missing}\" line"
        )));
    };
    if !seen.iter().any(|(key, _)| *key == "type") {
        warnings.push("the header has no \"type\" line; read as octile".to_owned());
    }
    let (width, height) = check_size(width, height)?;
    let table = TerrainTable::default();
    let swamp = class_cost(&table, SWAMP_CLASS).unwrap_or(FLOOR_COST);
    let water = class_cost(&table, WATER_CLASS).unwrap_or(FLOOR_COST);
    let mut blocked = Vec::with_capacity(width * height);
    let mut costs = Vec::with_capacity(width * height);
    let mut rows = 0;
    for (line_no, line) in lines {
        if rows == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(ParseError::at(
                line_no,
                format!("more rows than the header's height {height}"),
            ));
        }
        let cells = line.chars().count();
        if cells != width {
            return Err(ParseError::at(
                line_no,
                format!("row {rows} has {cells} cells, but the width is {width}"),
            ));
        }
        for (col, ch) in line.chars().enumerate() {
            let (is_blocked, cost) = match ch {
                '.' | 'G' => (false, FLOOR_COST),
                '@' | 'O' | 'T' => (true, FLOOR_COST),
                'S' => (false, swamp),
                'W' => (false, water),
                other => {
                    return Err(ParseError::at(
                        line_no,
                        format!("unknown terrain character {other:?} at column {col}"),
                    ));
                }
            };
            blocked.push(is_blocked);
            costs.push(cost);
        }
        rows += 1;
    }
    if rows < height {
        return Err(ParseError::whole(format!(
            "the file ends after {rows} rows, but the height is {height}"
        )));
    }
    Ok(GridMap::from_mask_and_costs(
        name, width, height, blocked, costs,
    )?)
}

/// The map as MovingAI `.map` text (`type octile`; `.` floor, `@` blocked, `S` and `W` for cells
/// of the map's `swamp` and `water` classes). Start, goal and cell size are not part of the
/// format; nor is other terrain: the first cell that has some is returned with its cost
/// instead of being written as floor.
pub fn to_string(map: &GridMap) -> Result<String, (Cell, u8)> {
    let (swamp, water) = (
        class_cost(map.terrain(), SWAMP_CLASS).filter(|&cost| cost != FLOOR_COST),
        class_cost(map.terrain(), WATER_CLASS).filter(|&cost| cost != FLOOR_COST),
    );
    let mut text = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        map.height(),
        map.width()
    );
    text.reserve(map.len() + map.height());
    for row in 0..map.height() {
        for col in 0..map.width() {
            let cell = Cell::new(col, row);
            let cost = map.cost(cell);
            text.push(match cost {
                _ if map.is_blocked(cell) => '@',
                FLOOR_COST => '.',
                _ if Some(cost) == swamp => 'S',
                _ if Some(cost) == water => 'W',
                _ => return Err((cell, cost)),
            });
        }
        text.push('\n');
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lenient_header_and_terrain() {
        let mut warnings = Vec::new();
        let text = "width 3\nheight 2\nmap\n.T@\nGSW\n";
        let map = parse(text, "t", &mut warnings).unwrap();
        assert!(map.is_blocked(Cell::new(1, 0)));
        assert!(map.is_free(Cell::new(2, 1)));
        assert_eq!(
            warnings,
            ["the header has no \"type\" line; read as octile"]
        );
        assert_eq!(map.terrain().name_of(map.cost(Cell::new(1, 1))), "swamp");
        assert_eq!(map.terrain().name_of(map.cost(Cell::new(2, 1))), "water");
        assert_eq!(map.cost(Cell::new(0, 1)), 1);
    }

    #[test]
    fn swamp_and_water_round_trip() {
        let mut warnings = Vec::new();
        let text = "type octile\nheight 2\nwidth 4\nmap\nS.@W\nWWS.\n";
        let map = parse(text, "t", &mut warnings).unwrap();
        assert_eq!(to_string(&map), Ok(text.to_owned()));
        assert_eq!(
            parse(&to_string(&map).unwrap(), "t", &mut warnings).unwrap(),
            map
        );
    }

    #[test]
    fn wrong_row_length_names_the_line() {
        let mut warnings = Vec::new();
        let error = parse(
            "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
            "t",
            &mut warnings,
        )
        .unwrap_err();
        assert_eq!(error.line, Some(6));
    }

    #[test]
    fn giant_header_refused_before_allocation() {
        let mut warnings = Vec::new();
        let error =
            parse("height 99999999\nwidth 99999999\nmap\n", "t", &mut warnings).unwrap_err();
        assert!(error.reason.contains("outside the allowed"), "{error}");
    }

    #[test]
    fn round_trip() {
        let mut warnings = Vec::new();
        let map = parse(
            "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n",
            "t",
            &mut warnings,
        )
        .unwrap();
        let again = parse(&to_string(&map).unwrap(), "t", &mut warnings).unwrap();
        assert_eq!(map, again);
    }
}
