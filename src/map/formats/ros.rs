//! ROS map_server maps: a YAML file (`image`, `resolution`, `origin`, `negate`,
//! `occupied_thresh`, `free_thresh`, `mode`) beside a PGM or PNG image.
//!
//! Decoding follows map_server: a pixel's occupancy probability is `p = (255 − v)/255`
//! (`p = v/255` with `negate`); `p > occupied_thresh` is occupied (100), `p < free_thresh`
//! free (0), anything between unknown (−1) in `trinary` mode. In `scale` mode the in-between
//! cells get a scaled cost, and in `raw` mode the pixel value is the occupancy itself.
//! For planning, only free cells are free: unknown and occupied cells are obstacles — unless
//! the `ros_scale_costs` load option reads a `scale` map's in-between cells as free terrain
//! whose cost grows with the occupancy ([`scale_cost`]). A map with costs is saved in `scale`
//! mode with grey levels that read back as the same costs.

use std::path::Path;

use serde::Deserialize;

use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::map::terrain::{FLOOR_COST, MAX_COST};
use crate::map::{Cell, GridMap};

use super::io::stem_name;
use super::{pgm, png};
use crate::fsutil::read_text;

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

/// The most bytes a map_server YAML may have: the file holds seven short keys, so anything
/// larger is not a map description (and is refused before it is parsed).
pub const MAX_YAML_BYTES: usize = 64 * 1024;

/// A map_server YAML file as written: every key map_server knows, no other. All are required
/// but `mode` (trinary when missing), as map_server and nav2's map_io require them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct YamlFile {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    negate: serde_yaml_ng::Value,
    occupied_thresh: f64,
    free_thresh: f64,
    mode: Option<String>,
}

/// The 1-based line of the top-level `key:` in `text`, for messages about its value.
fn key_line(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|line| {
            line.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with(':'))
        })
        .map(|index| index + 1)
}

/// Parses the YAML text of a map_server map (with `serde_yaml_ng`); every error names its line.
pub fn parse_meta(text: &str) -> Result<RosMapMeta, ParseError> {
    if text.len() > MAX_YAML_BYTES {
        return Err(ParseError::whole(format!(
            "{} bytes is too long for a map_server YAML (at most {MAX_YAML_BYTES})",
            text.len()
        )));
    }
    let file: YamlFile = serde_yaml_ng::from_str(text).map_err(|e| {
        let reason = e.to_string();
        let reason = reason
            .rsplit_once(" at line ")
            .map_or(reason.as_str(), |(reason, _)| reason)
            .to_owned();
        match e.location() {
            Some(location) => ParseError::at(location.line(), reason),
            None => ParseError::whole(reason),
        }
    })?;
    let line = |key: &str| key_line(text, key).unwrap_or(1);
    let finite = |key: &str, value: f64| {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(ParseError::at(
                line(key),
                format!("\"{key}\" must be finite, found {value}"),
            ))
        }
    };
    if file.image.is_empty() {
        return Err(ParseError::at(line("image"), "\"image\" is empty"));
    }
    let resolution = finite("resolution", file.resolution)?;
    if resolution <= 0.0 {
        return Err(ParseError::at(
            line("resolution"),
            format!("\"resolution\" must be positive, found {resolution}"),
        ));
    }
    let origin: [f64; 3] = file.origin.as_slice().try_into().map_err(|_| {
        ParseError::at(
            line("origin"),
            format!(
                "\"origin\" must have 3 numbers [x, y, yaw], found {}",
                file.origin.len()
            ),
        )
    })?;
    for value in origin {
        finite("origin", value)?;
    }
    let negate = match &file.negate {
        serde_yaml_ng::Value::Bool(negate) => *negate,
        serde_yaml_ng::Value::Number(n) if n.as_u64() == Some(0) => false,
        serde_yaml_ng::Value::Number(n) if n.as_u64() == Some(1) => true,
        serde_yaml_ng::Value::Null => {
            return Err(ParseError::at(
                line("negate"),
                "\"negate\" has no value (expected 0 or 1)",
            ));
        }
        other => {
            return Err(ParseError::at(
                line("negate"),
                format!("\"negate\" must be 0 or 1, found {other:?}"),
            ));
        }
    };
    let occupied_thresh = finite("occupied_thresh", file.occupied_thresh)?;
    let free_thresh = finite("free_thresh", file.free_thresh)?;
    if !(0.0..=1.0).contains(&occupied_thresh) || !(0.0..=1.0).contains(&free_thresh) {
        return Err(ParseError::at(
            line("occupied_thresh").min(line("free_thresh")),
            "thresholds must lie in [0, 1]",
        ));
    }
    if free_thresh >= occupied_thresh {
        return Err(ParseError::at(
            line("free_thresh"),
            format!(
                "\"free_thresh\" {free_thresh} must be below \"occupied_thresh\" {occupied_thresh}"
            ),
        ));
    }
    if file.mode.is_none() && key_line(text, "mode").is_some() {
        return Err(ParseError::at(
            line("mode"),
            "\"mode\" has no value (expected trinary, scale or raw)",
        ));
    }
    let mode = match file.mode.as_deref() {
        None | Some("trinary") => RosMode::Trinary,
        Some("scale") => RosMode::Scale,
        Some("raw") => RosMode::Raw,
        Some(other) => {
            return Err(ParseError::at(
                line("mode"),
                format!("unknown \"mode\" {other:?} (expected trinary, scale or raw)"),
            ));
        }
    };
    Ok(RosMapMeta {
        image: file.image,
        image_line: line("image"),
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

/// The terrain cost of a `scale`-mode occupancy between the thresholds (1–99): the eight
/// costs 2–9 split the range evenly, 1 → 2 and 99 → 9.
pub fn scale_cost(occupancy: i8) -> u8 {
    let above_free = u32::from(occupancy.clamp(1, 99) as u8 - 1);
    FLOOR_COST + 1 + (above_free * u32::from(MAX_COST - FLOOR_COST) / 99) as u8
}

/// The occupancy (1–99) a map with costs shows a cell of terrain cost `cost` (2–9) with: the
/// middle one of the occupancies that [`scale_cost`] reads back as that cost.
pub fn cost_occupancy(cost: u8) -> i8 {
    let matching: Vec<i8> = (1..=99).filter(|&o| scale_cost(o) == cost).collect();
    matching.get(matching.len() / 2).copied().unwrap_or(99)
}

/// Loads a ROS map as a [`GridMap`]: free cells (occupancy 0) are free, everything else is an
/// obstacle; with `scale_costs` a `scale` map's in-between cells are free with their
/// [`scale_cost`]. `resolution` becomes the cell size and `origin` is kept.
pub fn load(
    yaml_path: &Path,
    scale_costs: bool,
    warnings: &mut Vec<String>,
) -> Result<GridMap, FileError> {
    let text = read_text(yaml_path)?;
    let meta = parse_meta(&text).map_err(|e| FileError::parse(yaml_path, e))?;
    let grid = decode_occupancy(yaml_path, &meta)?;
    let unknown = grid.data.iter().filter(|&&v| v < 0).count();
    if unknown > 0 {
        warnings.push(format!("{unknown} unknown cells read as obstacles"));
    }
    let costed = scale_costs && meta.mode == RosMode::Scale;
    let mut blocked = vec![false; grid.width * grid.height];
    let mut costs = vec![FLOOR_COST; grid.width * grid.height];
    for (index, &value) in grid.data.iter().enumerate() {
        let row_from_bottom = index / grid.width;
        let col = index % grid.width;
        let row = grid.height - 1 - row_from_bottom;
        let target = row * grid.width + col;
        if costed && (1..=99).contains(&value) {
            costs[target] = scale_cost(value);
        } else {
            blocked[target] = value != 0;
        }
    }
    let name = stem_name(yaml_path);
    let mut map = GridMap::from_mask_and_costs(name, grid.width, grid.height, blocked, costs)
        .map_err(|e| FileError::whole(yaml_path, e.to_string()))?;
    map.set_cell_size_m(meta.resolution)
        .map_err(|e| FileError::whole(yaml_path, e.to_string()))?;
    map.set_origin_m(Some(meta.origin));
    Ok(map)
}

/// The decoding of the maps we write: map_saver's thresholds, `scale` mode.
fn written_meta() -> RosMapMeta {
    RosMapMeta {
        image: String::new(),
        image_line: 1,
        resolution: 1.0,
        origin: [0.0; 3],
        negate: false,
        occupied_thresh: 0.65,
        free_thresh: 0.25,
        mode: RosMode::Scale,
    }
}

/// The grey level we write for a cell of cost `cost` (2–9): the middle one of the greys that
/// [`written_meta`] decodes to that cost, so the file reads back exactly.
fn cost_grey(meta: &RosMapMeta, cost: u8) -> u8 {
    let greys: Vec<u8> = (0..=255u8)
        .filter(|&grey| {
            let occupancy = occupancy(meta, grey, 255);
            (1..=99).contains(&occupancy) && scale_cost(occupancy) == cost
        })
        .collect();
    greys.get(greys.len() / 2).copied().unwrap_or(254)
}

/// The map as map_saver writes it: 254 free, 0 occupied, top row first; a cell with a cost
/// above 1 gets the `scale`-mode grey that reads back as that cost.
pub fn to_pixels(map: &GridMap) -> Vec<u8> {
    let meta = written_meta();
    let greys: Vec<u8> = (0..=MAX_COST)
        .map(|cost| match cost {
            0 | FLOOR_COST => 254,
            _ => cost_grey(&meta, cost),
        })
        .collect();
    (0..map.height())
        .flat_map(|row| {
            let greys = &greys;
            (0..map.width()).map(move |col| {
                let cell = Cell::new(col, row);
                if map.is_blocked(cell) {
                    0
                } else {
                    greys[usize::from(map.cost(cell))]
                }
            })
        })
        .collect()
}

/// The YAML of a map saved with its image `image_name`: `trinary` mode, or `scale` for a map
/// with costs.
pub fn yaml_text(map: &GridMap, image_name: &str) -> String {
    let [x, y, yaw] = map.origin_m().unwrap_or([0.0; 3]);
    let meta = written_meta();
    let mode = if map.has_costs() { "scale" } else { "trinary" };
    format!(
        "image: {image_name}\nmode: {mode}\nresolution: {}\norigin: [{x:?}, {y:?}, {yaw:?}]\nnegate: 0\noccupied_thresh: {}\nfree_thresh: {}\n",
        map.cell_size_m(),
        meta.occupied_thresh,
        meta.free_thresh
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_cost_has_an_occupancy_that_reads_back_as_it() {
        use super::{FLOOR_COST, MAX_COST, cost_occupancy, scale_cost};
        for cost in FLOOR_COST + 1..=MAX_COST {
            let occupancy = cost_occupancy(cost);
            assert!((1..=99).contains(&occupancy));
            assert_eq!(scale_cost(occupancy), cost);
        }
    }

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
        let bad = format!("{YAML}image: other.pgm\n");
        assert!(parse_meta(&bad).unwrap_err().reason.contains("duplicate"));
        let bad = format!("{YAML}extra:\n  key: 1\n");
        assert!(
            parse_meta(&bad)
                .unwrap_err()
                .reason
                .contains("unknown field `extra`")
        );
    }

    #[test]
    fn every_cost_has_a_grey_that_reads_back() {
        let meta = written_meta();
        for cost in 2..=MAX_COST {
            let grey = cost_grey(&meta, cost);
            assert_eq!(scale_cost(occupancy(&meta, grey, 255)), cost, "grey {grey}");
        }
        assert_eq!((scale_cost(1), scale_cost(99)), (2, 9));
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
