//! The 20×20 maps of the ACO path-planning literature: JSON with `width`, `height`, `start`
//! and `goal` as paper grid numbers and `obstacles` as a list of grid numbers (read only).

use serde::Deserialize;
use serde::de::IgnoredAny;

use crate::file_error::ParseError;
use crate::json_file::json_error;
use crate::map::{GridMap, check_size};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LiteratureFile {
    name: Option<String>,
    width: u64,
    height: u64,
    start: u64,
    goal: u64,
    obstacles: Vec<u64>,
    /// Notes the reference files carry for people (how the numbers run, where the map comes
    /// from, the lengths the papers report): free text and numbers, allowed and not used.
    #[serde(rename = "numbering")]
    _numbering: Option<String>,
    #[serde(rename = "source")]
    _source: Option<String>,
    #[serde(rename = "optimal_length_no_corner_cutting")]
    _optimal_no_corner_cutting: Option<f64>,
    #[serde(rename = "optimal_length_with_corner_cutting")]
    _optimal_with_corner_cutting: Option<f64>,
    #[serde(rename = "length_unit")]
    _length_unit: Option<String>,
}

/// The keys of a literature map that are notes for people, which the reader lets through.
pub const NOTE_KEYS: [&str; 5] = [
    "numbering",
    "source",
    "optimal_length_no_corner_cutting",
    "optimal_length_with_corner_cutting",
    "length_unit",
];

/// Whether a JSON text is a literature map rather than our format: it has an `obstacles`
/// list and no `format` tag.
pub fn looks_like_literature(text: &str) -> bool {
    #[derive(Deserialize)]
    struct Probe {
        format: Option<IgnoredAny>,
        obstacles: Option<IgnoredAny>,
    }
    serde_json::from_str::<Probe>(text)
        .is_ok_and(|probe| probe.format.is_none() && probe.obstacles.is_some())
}

/// Parses a literature map; `fallback_name` is used when the file has no `name`.
pub fn parse(text: &str, fallback_name: &str) -> Result<GridMap, ParseError> {
    let file: LiteratureFile = serde_json::from_str(text).map_err(|e| {
        // Every literature error names a line (the first when serde gives none).
        let mut error = json_error(&e);
        error.line.get_or_insert(1);
        error
    })?;
    let (width, height) = check_size(file.width, file.height)?;
    let mut map = GridMap::new(file.name.as_deref().unwrap_or(fallback_name), width, height)?;
    let cell = |what: &str, n: u64| {
        usize::try_from(n)
            .ok()
            .and_then(|n| map.cell_from_grid_number(n))
            .ok_or_else(|| {
                ParseError::whole(format!(
                    "{what} grid number {n} is outside 1..={}",
                    map.len()
                ))
            })
    };
    let obstacles = file
        .obstacles
        .iter()
        .map(|&n| cell("obstacle", n))
        .collect::<Result<Vec<_>, _>>()?;
    let mut listed = vec![false; map.len()];
    for (&number, &obstacle) in file.obstacles.iter().zip(&obstacles) {
        let index = map.index(obstacle);
        if std::mem::replace(&mut listed[index], true) {
            return Err(ParseError::whole(format!(
                "obstacle grid number {number} is listed twice"
            )));
        }
    }
    let start = cell("start", file.start)?;
    let goal = cell("goal", file.goal)?;
    for obstacle in obstacles {
        map.set_blocked(obstacle, true);
    }
    map.set_start(start)?;
    map.set_goal(goal)?;
    Ok(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    #[test]
    fn grid_numbers_become_cells() {
        let text = r#"{"width":3,"height":2,"start":1,"goal":6,"obstacles":[2,5]}"#;
        assert!(looks_like_literature(text));
        let map = parse(text, "lit").unwrap();
        assert!(map.is_blocked(Cell::new(1, 0)));
        assert!(map.is_blocked(Cell::new(1, 1)));
        assert_eq!(map.goal(), Cell::new(2, 1));
        assert_eq!(map.name(), "lit");
    }

    #[test]
    fn out_of_range_numbers_are_refused() {
        let text = r#"{"width":3,"height":2,"start":1,"goal":6,"obstacles":[7]}"#;
        assert!(parse(text, "lit").is_err());
        let text = r#"{"width":3,"height":2,"start":2,"goal":6,"obstacles":[2]}"#;
        assert!(parse(text, "lit").unwrap_err().reason.contains("obstacle"));
    }
}
