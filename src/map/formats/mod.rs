//! Every map file format: detection by extension and content, loading with warnings, and
//! atomic saving.
//!
//! | format | read | write |
//! |---|---|---|
//! | our JSON (`diaco-map`, version 1, or 2 with terrain) | yes | yes |
//! | MovingAI `.map` | yes | yes |
//! | MovingAI `.scen` | yes ([`scen`]) | — |
//! | ROS map_server YAML + PGM/PNG | yes | yes (YAML + PGM) |
//! | PNG image (dark = obstacle) | yes | — |
//! | literature JSON (obstacles as grid numbers) | yes | — |

pub mod diaco_json;
pub mod io;
pub mod literature;
pub mod movingai;
pub mod pgm;
pub mod png;
pub mod ros;
pub mod scen;

use std::path::{Path, PathBuf};

use super::endpoints::{self, PlacedEndpoints};
use super::grid::GridMap;
use crate::file_error::{FileError, ParseError};
use crate::fsutil::{self, read_text};
use io::stem_name;

/// A map file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// Our JSON, `{"format": "diaco-map", "version": 1, …}`.
    DiacoJson,
    /// MovingAI benchmark `.map`.
    MovingAi,
    /// ROS map_server YAML with a PGM or PNG image.
    Ros,
    /// A PNG image, one pixel per cell, dark = obstacle.
    Png,
    /// The literature JSON of the ACO papers (obstacles as grid numbers).
    Literature,
}

/// A format a file's extension names: the name of its file-dialog filter and its extensions,
/// the first the one a saved file gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FormatFiles {
    /// The format.
    pub format: MapFormat,
    /// The file dialogs' name for it.
    pub filter: &'static str,
    /// Its extensions, lower case, the written one first.
    pub extensions: &'static [&'static str],
}

/// How many extensions [`MapFormat::FILES`] names in all.
const EXTENSION_COUNT: usize = 5;

impl MapFormat {
    /// Every format a file's extension names, in the order the dialogs list them: the one
    /// table the extensions and the dialogs' filters come from. (The literature JSON shares
    /// `.json` and is told apart by content when loading.)
    pub const FILES: [FormatFiles; 4] = [
        FormatFiles {
            format: MapFormat::DiacoJson,
            filter: "DIACO map",
            extensions: &["json"],
        },
        FormatFiles {
            format: MapFormat::MovingAi,
            filter: "MovingAI map",
            extensions: &["map"],
        },
        FormatFiles {
            format: MapFormat::Ros,
            filter: "ROS map",
            extensions: &["yaml", "yml"],
        },
        FormatFiles {
            format: MapFormat::Png,
            filter: "Image",
            extensions: &["png"],
        },
    ];

    /// Every extension of [`MapFormat::FILES`], in its order.
    pub const ALL_EXTENSIONS: [&'static str; EXTENSION_COUNT] = {
        let mut all = [""; EXTENSION_COUNT];
        let (mut n, mut i) = (0, 0);
        while i < Self::FILES.len() {
            let mut j = 0;
            while j < Self::FILES[i].extensions.len() {
                all[n] = Self::FILES[i].extensions[j];
                n += 1;
                j += 1;
            }
            i += 1;
        }
        assert!(n == EXTENSION_COUNT, "EXTENSION_COUNT is the table's");
        all
    };

    /// The format a path's extension names, if any (in any case). `.json` files are told
    /// apart by content when loading.
    pub fn from_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Self::FILES
            .iter()
            .find(|files| files.extensions.contains(&ext.as_str()))
            .map(|files| files.format)
    }

    /// A short human name.
    pub fn label(self) -> &'static str {
        match self {
            MapFormat::DiacoJson => "DIACO map JSON",
            MapFormat::MovingAi => "MovingAI map",
            MapFormat::Ros => "ROS map_server YAML",
            MapFormat::Png => "PNG image",
            MapFormat::Literature => "literature JSON",
        }
    }

    /// The formats a map file may be in, for a command's help: every row of
    /// [`MapFormat::FILES`] with its extensions (only those that can be written when
    /// `writable`), e.g. "DIACO map JSON (.json), MovingAI map (.map), …".
    pub fn help_list(writable: bool) -> String {
        let mut rows: Vec<String> = Self::FILES
            .iter()
            .filter(|files| !writable || files.format.is_writable())
            .map(|files| {
                let extensions: Vec<String> =
                    files.extensions.iter().map(|e| format!(".{e}")).collect();
                format!("{} ({})", files.format.label(), extensions.join("/"))
            })
            .collect();
        if !writable {
            let literature = MapFormat::Literature.label();
            rows.push(format!("{literature} (.json, told apart by content)"));
        }
        rows.join(", ")
    }

    /// Whether maps can be saved in this format.
    pub const fn is_writable(self) -> bool {
        matches!(
            self,
            MapFormat::DiacoJson | MapFormat::MovingAi | MapFormat::Ros
        )
    }
}

/// Options for readers whose format leaves a choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// PNG import: a pixel whose mean of R, G, B is below this value (0–255) is an obstacle.
    pub png_threshold: u8,
    /// PNG import: read the grey level of a free pixel as its terrain cost (white 1, the
    /// threshold's grey 9) instead of plain floor. Off by default.
    pub png_costs: bool,
    /// ROS `scale` maps: cells between the thresholds are free with a cost 2–9 that grows with
    /// their occupancy, instead of obstacles (map_server's decoding). Off by default.
    pub ros_scale_costs: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            png_threshold: 128,
            png_costs: false,
            ros_scale_costs: false,
        }
    }
}

/// A map read from a file, with the format it was in and anything worth telling the user.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedMap {
    /// The map.
    pub map: GridMap,
    /// The format it was read from.
    pub format: MapFormat,
    /// Non-fatal remarks (substituted characters, unknown cells, …).
    pub warnings: Vec<String>,
    /// Where start and goal were put when the format stores none
    /// ([`endpoints::place_far_apart`]: far apart in the largest free area).
    pub endpoints_placed: Option<PlacedEndpoints>,
}

impl LoadedMap {
    /// A sentence telling where placed endpoints were put, for formats without them; `how`
    /// says how to move them (a flag, or the app's tools).
    pub fn endpoints_note(&self, how: &str) -> Option<String> {
        let placed = self.endpoints_placed?;
        let map = &self.map;
        Some(format!(
            "the format stores no start or goal: start {} {} and goal {} {} were placed {:.1} m apart in the largest free area ({} of the map's {} free cells, where a path can join them), each with room around it; {how}",
            placed.start,
            map.describe_point_m(map.centre_m(placed.start)),
            placed.goal,
            map.describe_point_m(map.centre_m(placed.goal)),
            placed.distance_m,
            placed.area_cells,
            placed.free_cells,
        ))
    }
}

/// Loads a map from any supported file, choosing the reader by extension (and, for `.json`,
/// by content).
pub fn load_map(path: &Path, options: &LoadOptions) -> Result<LoadedMap, FileError> {
    let Some(format) = MapFormat::from_extension(path) else {
        return Err(FileError::whole(
            path,
            "unknown map format (expected .json, .map, .yaml/.yml or .png)",
        ));
    };
    let mut warnings = Vec::new();
    let (map, format) = match format {
        MapFormat::DiacoJson | MapFormat::Literature => {
            let text = read_text(path)?;
            let parse = |e: ParseError| FileError::parse(path, e);
            if literature::looks_like_literature(&text) {
                let map = literature::parse(&text, &stem_name(path)).map_err(parse)?;
                (map, MapFormat::Literature)
            } else {
                let map = diaco_json::parse_with_warnings(&text, &mut warnings).map_err(parse)?;
                (map, MapFormat::DiacoJson)
            }
        }
        MapFormat::MovingAi => {
            let text = read_text(path)?;
            let map = movingai::parse(&text, &stem_name(path), &mut warnings)
                .map_err(|e| FileError::parse(path, e))?;
            (map, format)
        }
        MapFormat::Ros => {
            let map = ros::load(path, options.ros_scale_costs, &mut warnings)?;
            (map, format)
        }
        MapFormat::Png => {
            let bytes = fsutil::read_bounded(path).map_err(|e| FileError::io(path, &e))?;
            let map = png::parse(&bytes, &stem_name(path), options)
                .map_err(|e| FileError::parse(path, e))?;
            (map, format)
        }
    };
    let mut map = map;
    let endpoints_placed = match format {
        MapFormat::MovingAi | MapFormat::Ros | MapFormat::Png => Some(
            endpoints::place_far_apart(&mut map)
                .map_err(|e| FileError::whole(path, e.to_string()))?,
        ),
        MapFormat::DiacoJson | MapFormat::Literature => None,
    };
    Ok(LoadedMap {
        map,
        format,
        warnings,
        endpoints_placed,
    })
}

/// Saves `map` in the format its extension names, atomically. Returns every file written
/// (a ROS map writes its YAML and a PGM image beside it).
pub fn save_map(map: &GridMap, path: &Path) -> Result<Vec<PathBuf>, FileError> {
    let Some(format) = MapFormat::from_extension(path) else {
        return Err(FileError::whole(
            path,
            "unknown map format to write (write .json, .map or .yaml/.yml)",
        ));
    };
    let write = |target: &Path, bytes: &[u8]| {
        fsutil::write_atomic(target, bytes).map_err(|e| FileError::io(target, &e))
    };
    match format {
        MapFormat::DiacoJson => {
            write(path, diaco_json::to_string(map).as_bytes())?;
            Ok(vec![path.to_owned()])
        }
        MapFormat::MovingAi => {
            let text = movingai::to_string(map).map_err(|(cell, cost)| {
                FileError::whole(
                    path,
                    format!(
                        "a MovingAI map holds no terrain but swamp (S) and water (W); cell {cell} costs {cost} and would be lost (write .json or .yaml/.yml)"
                    ),
                )
            })?;
            write(path, text.as_bytes())?;
            Ok(vec![path.to_owned()])
        }
        MapFormat::Ros => {
            let image_path = path.with_extension("pgm");
            let image_name = image_path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("map.pgm");
            write(&image_path, &pgm::encode(&ros::to_pixels(map), map.width()))?;
            write(path, ros::yaml_text(map, image_name).as_bytes())?;
            Ok(vec![path.to_owned(), image_path])
        }
        MapFormat::Png | MapFormat::Literature => Err(FileError::whole(
            path,
            format!(
                "{} files are import-only (write .json, .map or .yaml/.yml)",
                format.label()
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_help_lists_every_format_of_the_table() {
        let all = MapFormat::help_list(false);
        for files in MapFormat::FILES {
            assert!(all.contains(files.format.label()), "{all}");
        }
        assert!(all.contains(".yml") && all.contains("literature JSON"));
        let writable = MapFormat::help_list(true);
        assert!(
            writable.contains(".map") && !writable.contains(".png"),
            "{writable}"
        );
    }
}
