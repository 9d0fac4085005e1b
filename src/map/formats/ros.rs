//! ROS map_server maps: a YAML file (`image`, `resolution`, `origin`, `negate`,
//! `occupied_thresh`, `free_thresh`, `mode`) beside a PGM or PNG image.
//!
//! Decoding follows map_server: a pixel's occupancy probability is `p = (255 − v)/255`
//! (`p = v/255` with `negate`); `p > occupied_thresh` is occupied (100), `p < free_thresh`
//! free (0), anything between unknown (−1) in `trinary` mode. In `scale` mode the in-between
//! cells get a scaled cost, and in `raw` mode the pixel value is the occupancy itself.
//! For planning, only free cells are free: unknown and occupied cells are obstacles.

use std::path::Path;

use crate::fsutil;
use crate::map::{Cell, FileError, GridMap, ParseError};

use super::{pgm, png, read_text};

/// How map_server turns pixel values into occupancy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RosMode {
    /// Free, occupied or unknown.
    Trinary,
    /// Free, occupied, or a cost scaled between the thresholds.
    Scale,
    /// The pixel value is the occupancy (0–100, 255 unknown).
    Raw,
}

/// The fields of a map_server YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The image file, relative to the YAML file unless absolute.
    pub image: String,
    /// The YAML line that names the image, for messages about it.
    pub image_line: usize,
    /// Metres per cell.
    pub resolution: f64,
    /// Pose `[x, y, yaw]` of the lower-left pixel.
    pub origin: [f64; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Probability above which a cell is occupied.
    pub occupied_thresh: f64,
    /// Probability below which a cell is free.
    pub free_thresh: f64,
    /// The decoding mode.
    pub mode: RosMode,
}

/// The occupancy grid map_server publishes: row-major, **lower-left cell first**, values
/// 0 (free) to 100 (occupied), −1 unknown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OccupancyGrid {
    /// Width in cells.
    pub width: usize,
    /// Height in cells.
    pub height: usize,
    /// Occupancy values, bottom row first.
    pub data: Vec<i8>,
}

/// One `key: value` line of the flat YAML that map_server uses.
struct YamlEntry<'a> {
    line: usize,
    key: &'a str,
    value: &'a str,
}

/// Reads the flat `key: value` subset of YAML that map files use (comments, quoted strings and
/// one-line `[a, b, c]` lists), refusing anything else with its line.
fn yaml_entries(text: &str) -> Result<Vec<YamlEntry<'_>>, ParseError> {
    let mut entries: Vec<YamlEntry<'_>> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = strip_comment(raw).trim_end();
        if content.trim().is_empty() || content.trim() == "---" {
            continue;
        }
        if content.starts_with([' ', '\t']) {
            return Err(ParseError::at(
                line,
                "nested YAML is not part of a map_server file",
            ));
        }
        let Some((key, value)) = content.split_once(':') else {
            return Err(ParseError::at(
                line,
                format!("expected \"key: value\", found {:?}", content.trim()),
            ));
        };
        let key = key.trim();
        if entries.iter().any(|e| e.key == key) {
            return Err(ParseError::at(line, format!("\"{key}\" is given twice")));
        }
        entries.push(YamlEntry {
            line,
            key,
            value: value.trim(),
        });
    }
    Ok(entries)
}

fn strip_comment(line: &str) -> &str {
    let mut in_quote: Option<char> = None;
    for (at, ch) in line.char_indices() {
        match (ch, in_quote) {
            ('"' | '\'', None) => in_quote = Some(ch),
            (c, Some(q)) if c == q => in_quote = None,
            ('#', None) => return &line[..at],
            _ => {}
        }
    }
    line
}

fn unquote(value: &str) -> &str {
    for quote in ['"', '\''] {
        if let Some(inner) = value
            .strip_prefix(quote)
            .and_then(|v| v.strip_suffix(quote))
        {
            return inner;
        }
    }
    value
}

fn number(entry: &YamlEntry<'_>) -> Result<f64, ParseError> {
    let value = unquote(entry.value);
    let parsed: f64 = value.parse().map_err(|_| {
        ParseError::at(
            entry.line,
            format!("\"{}\" must be a number, found {value:?}", entry.key),
        )
    })?;
    if !parsed.is_finite() {
        return Err(ParseError::at(
            entry.line,
            format!("\"{}\" must be finite, found {value}", entry.key),
        ));
    }
    Ok(parsed)
}

/// Parses the YAML text of a map_server map.
pub fn parse_meta(text: &str) -> Result<RosMapMeta, ParseError> {
    let entries = yaml_entries(text)?;
    let find = |key: &str| entries.iter().find(|e| e.key == key);
    let require = |key: &str| {
        find(key).ok_or_else(|| ParseError::whole(format!("missing required field \"{key}\"")))
    };
    let image_entry = require("image")?;
    let image = unquote(image_entry.value).to_owned();
    if image.is_empty() {
        return Err(ParseError::at(image_entry.line, "\"image\" is empty"));
    }
    let resolution_entry = require("resolution")?;
    let resolution = number(resolution_entry)?;
    if resolution <= 0.0 {
        return Err(ParseError::at(
            resolution_entry.line,
            format!("\"resolution\" must be positive, found {resolution}"),
        ));
    }
    let origin_entry = require("origin")?;
    let origin_items: Vec<&str> = origin_entry
        .value
        .strip_prefix('[')
        .and_then(|v| v.strip_suffix(']'))
        .ok_or_else(|| ParseError::at(origin_entry.line, "\"origin\" must be a list [x, y, yaw]"))?
        .split(',')
        .map(str::trim)
        .collect();
    if origin_items.len() != 3 {
        return Err(ParseError::at(
            origin_entry.line,
            format!(
                "\"origin\" must have 3 numbers [x, y, yaw], found {}",
                origin_items.len()
            ),
        ));
    }
    let mut origin = [0.0; 3];
    for (slot, item) in origin.iter_mut().zip(&origin_items) {
        *slot = number(&YamlEntry {
            line: origin_entry.line,
            key: "origin",
            value: item,
        })?;
    }
    let negate = match find("negate") {
        None => false,
        Some(entry) => match unquote(entry.value) {
            "0" | "false" | "False" => false,
            "1" | "true" | "True" => true,
            other => {
                return Err(ParseError::at(
                    entry.line,
                    format!("\"negate\" must be 0 or 1, found {other:?}"),
                ));
            }
        },
    };
    let occupied_entry = require("occupied_thresh")?;
    let occupied_thresh = number(occupied_entry)?;
    let free_entry = require("free_thresh")?;
    let free_thresh = number(free_entry)?;
    if !(0.0..=1.0).contains(&occupied_thresh) || !(0.0..=1.0).contains(&free_thresh) {
        return Err(ParseError::at(
            occupied_entry.line.min(free_entry.line),
            "thresholds must lie in [0, 1]",
        ));
    }
    if free_thresh >= occupied_thresh {
        return Err(ParseError::at(
            free_entry.line,
            format!(
                "\"free_thresh\" {free_thresh} must be below \"occupied_thresh\" {occupied_thresh}"
            ),
        ));
    }
    let mode = match find("mode") {
        None => RosMode::Trinary,
        Some(entry) => match unquote(entry.value) {
            "trinary" => RosMode::Trinary,
            "scale" => RosMode::Scale,
            "raw" => RosMode::Raw,
            other => {
                return Err(ParseError::at(
                    entry.line,
                    format!("unknown \"mode\" {other:?} (expected trinary, scale or raw)"),
                ));
            }
        },
    };
    Ok(RosMapMeta {
        image,
        image_line: image_entry.line,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// Decodes a grey value (with its alpha) into map_server's occupancy.
fn occupancy(meta: &RosMapMeta, value: u8, alpha: u8) -> i8 {
    if meta.mode == RosMode::Raw {
        return if value <= 100 { value as i8 } else { -1 };
    }
    let shade = f64::from(value) / 255.0;
    let p = if meta.negate { shade } else { 1.0 - shade };
    if p > meta.occupied_thresh {
        100
    } else if p < meta.free_thresh {
        0
    } else if meta.mode == RosMode::Trinary || alpha < 255 {
        -1
    } else {
        let ratio = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        (1.0 + 98.0 * ratio).round() as i8
    }
}

/// Decodes the image named by `meta` (resolved against `yaml_path`) into map_server's grid.
pub fn decode_occupancy(yaml_path: &Path, meta: &RosMapMeta) -> Result<OccupancyGrid, FileError> {
    let image_path = yaml_path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(&meta.image);
    let bytes = fsutil::read_bounded(&image_path).map_err(|e| {
        FileError::parse(
            yaml_path,
            ParseError::at(
                meta.image_line,
                format!(
                    "image {:?} cannot be read: {}",
                    meta.image,
                    FileError::io(&image_path, &e).reason
                ),
            ),
        )
    })?;
    let parse_error = |e: ParseError| {
        FileError::parse(
            yaml_path,
            ParseError::at(
                meta.image_line,
                format!("image {:?}: {}", meta.image, e.reason),
            ),
        )
    };
    // Grey value and alpha per pixel, top row first.
    let (width, height, pixels): (usize, usize, Vec<(u8, u8)>) = if bytes.starts_with(b"\x89PNG") {
        let image = png::decode_rgba(&bytes).map_err(parse_error)?;
        let pixels = image
            .pixels()
            .map(|&p| (png::mean_rgb(p), p.0[3]))
            .collect();
        (image.width() as usize, image.height() as usize, pixels)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        let grey = pgm::decode(&bytes).map_err(parse_error)?;
        let pixels = grey.pixels.iter().map(|&v| (v, 255)).collect();
        (grey.width, grey.height, pixels)
    } else {
        return Err(parse_error(ParseError::whole("neither PNG nor PGM")));
    };
    let mut data = Vec::with_capacity(width * height);
    for row in (0..height).rev() {
        data.extend(
            pixels[row * width..(row + 1) * width]
                .iter()
                .map(|&(value, alpha)| occupancy(meta, value, alpha)),
        );
    }
    Ok(OccupancyGrid {
        width,
        height,
        data,
    })
}

/// Loads a ROS map as a [`GridMap`]: free cells (occupancy 0) are free, everything else is an
/// obstacle; `resolution` becomes the cell size and `origin` is kept.
pub fn load(yaml_path: &Path, warnings: &mut Vec<String>) -> Result<GridMap, FileError> {
    let text = read_text(yaml_path)?;
    let meta = parse_meta(&text).map_err(|e| FileError::parse(yaml_path, e))?;
    let grid = decode_occupancy(yaml_path, &meta)?;
    let unknown = grid.data.iter().filter(|&&v| v < 0).count();
    if unknown > 0 {
        warnings.push(format!("{unknown} unknown cells read as obstacles"));
    }
    let mut blocked = vec![false; grid.width * grid.height];
    for (index, &value) in grid.data.iter().enumerate() {
        let row_from_bottom = index / grid.width;
        let col = index % grid.width;
        let row = grid.height - 1 - row_from_bottom;
        blocked[row * grid.width + col] = value != 0;
    }
    let name = super::stem_name(yaml_path);
    let mut map = GridMap::from_mask(name, grid.width, grid.height, blocked)
        .map_err(|e| FileError::whole(yaml_path, e.to_string()))?;
    map.set_cell_size_m(meta.resolution)
        .map_err(|e| FileError::whole(yaml_path, e.to_string()))?;
    map.set_origin_m(Some(meta.origin));
    Ok(map)
}

/// The map as map_saver writes it: 254 free, 0 occupied, top row first.
pub fn to_pixels(map: &GridMap) -> Vec<u8> {
    (0..map.height())
        .flat_map(|row| {
            (0..map.width()).map(move |col| {
                if map.is_blocked(Cell::new(col, row)) {
                    0
                } else {
                    254
                }
            })
        })
        .collect()
}

/// The YAML of a map saved with its image `image_name`.
pub fn yaml_text(map: &GridMap, image_name: &str) -> String {
    let [x, y, yaw] = map.origin_m().unwrap_or([0.0; 3]);
    format!(
        "image: {image_name}\nmode: trinary\nresolution: {}\norigin: [{x:?}, {y:?}, {yaw:?}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
        map.cell_size_m()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "image: m.pgm # the image\nresolution: 0.05\norigin: [-1.5, 2, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn meta_parses() {
        let meta = parse_meta(YAML).unwrap();
        assert_eq!(meta.image, "m.pgm");
        assert_eq!(meta.origin, [-1.5, 2.0, 0.0]);
        assert_eq!(meta.mode, RosMode::Trinary);
    }

    #[test]
    fn meta_errors_name_the_line() {
        let bad = YAML.replace("0.05", "-0.05");
        assert_eq!(parse_meta(&bad).unwrap_err().line, Some(2));
        let bad = YAML.replace("free_thresh: 0.196", "free_thresh: 0.9");
        assert!(parse_meta(&bad).is_err());
        let bad = YAML.replace("[-1.5, 2, 0.0]", "[-1.5, 2]");
        assert_eq!(parse_meta(&bad).unwrap_err().line, Some(3));
        let bad = YAML.replace("image: m.pgm # the image\n", "");
        assert!(parse_meta(&bad).unwrap_err().reason.contains("image"));
    }

    #[test]
    fn thresholds_and_negate() {
        let mut meta = parse_meta(YAML).unwrap();
        assert_eq!(occupancy(&meta, 0, 255), 100);
        assert_eq!(occupancy(&meta, 254, 255), 0);
        assert_eq!(occupancy(&meta, 205, 255), -1);
        meta.negate = true;
        assert_eq!(occupancy(&meta, 0, 255), 0);
        assert_eq!(occupancy(&meta, 255, 255), 100);
    }
}
