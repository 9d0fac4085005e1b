//! MovingAI benchmark maps (Sturtevant 2012): a header of `type`, `height`, `width` lines in
//! any order (`type` may be missing), the line `map`, then the rows. `.` and `G` are free,
//! `@`, `O` and `T` blocked; `S` (swamp) and `W` (water) are read as free with a warning.

use crate::file_error::ParseError;
use crate::map::{Cell, GridMap, check_size};

/// Parses a MovingAI `.map`; start and goal go on the first and last free cells.
pub fn parse(text: &str, name: &str, warnings: &mut Vec<String>) -> Result<GridMap, ParseError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let mut width = None;
    let mut height = None;
    let mut saw_map = false;
    for (line_no, line) in lines.by_ref() {
        let mut parts = line.split_whitespace();
        let Some(key) = parts.next() else { continue };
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
        match key.to_ascii_lowercase().as_str() {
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
                        "unexpected header line {other:?} (expected type, height, width or map)"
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
    let (width, height) = check_size(width, height)?;
    let mut blocked = Vec::with_capacity(width * height);
    let mut swamp = 0usize;
    let mut water = 0usize;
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
            let is_blocked = match ch {
                '.' | 'G' => false,
                '@' | 'O' | 'T' => true,
                'S' => {
                    swamp += 1;
                    false
                }
                'W' => {
                    water += 1;
                    false
                }
                other => {
                    return Err(ParseError::at(
                        line_no,
                        format!("unknown terrain character {other:?} at column {col}"),
                    ));
                }
            };
            blocked.push(is_blocked);
        }
        rows += 1;
    }
    if rows < height {
        return Err(ParseError::whole(format!(
            "the file ends after {rows} rows, but the height is {height}"
        )));
    }
    for (count, what) in [(swamp, "swamp 'S'"), (water, "water 'W'")] {
        if count > 0 {
            warnings.push(format!("{count} {what} cells read as free"));
        }
    }
    Ok(GridMap::from_mask(name, width, height, blocked)?)
}

/// Writes a map as MovingAI `.map` (`.` free, `@` blocked). Start, goal and cell size are not
/// part of the format.
pub fn to_string(map: &GridMap) -> String {
    let mut text = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        map.height(),
        map.width()
    );
    text.reserve(map.len() + map.height());
    for row in 0..map.height() {
        for col in 0..map.width() {
            text.push(if map.is_blocked(Cell::new(col, row)) {
                '@'
            } else {
                '.'
            });
        }
        text.push('\n');
    }
    text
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
        assert_eq!(warnings.len(), 2);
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
        let again = parse(&to_string(&map), "t", &mut warnings).unwrap();
        assert_eq!(map, again);
    }
}
