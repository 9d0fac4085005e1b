//! Lesson files: everything a lecture set up in the compare view, as one JSON file — the map,
//! the panel's parameters and seed, the layers, the shown iteration, the two panes'
//! configurations, the colour scale, the statistics' seeds, the traced ant, the probed cell,
//! the panel shown under the maps and the statistics table (40 s to compute on 20 seeds, so it
//! is stored, not run again). The runs themselves are not stored: they are deterministic, so
//! opening a lesson runs the comparison again and gets the same frames.
//!
//! ```json
//! {"format": "diaco-lesson", "version": 1, "map": {"format": "diaco-map", …},
//!  "parameters": {…}, "seed": 1, "layers": {…}, "shown_iteration": 12,
//!  "panes": [{"switches": {…}, "aco_heuristic": "step"}, …], "shared_scale": true,
//!  "stats_seeds": 20, "ant": {"pane": 0, "ant": 4, "moves_shown": 3}, "probe": [5, 7],
//!  "shown_below": "statistics", "statistics": [["aco", {"runs": 20, …}], …]}
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::app::teaching::{LowerView, PaneConfig, StatsRow};
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::json_file;
use crate::map::formats::diaco_json;
use crate::map::{Cell, GridMap};
use crate::plan::batch::SEEDS;
use crate::plan::params::Parameters;
use crate::render::layers::LayerSet;

/// The value of the `format` field.
pub const FORMAT_TAG: &str = "diaco-lesson";
/// The only version this build reads and writes.
pub const VERSION: u32 = 1;

/// The ant the ant-by-ant view follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LessonAnt {
    /// The pane: 0 left, 1 right.
    pub pane: usize,
    /// The ant, from 1.
    pub ant: usize,
    /// How many of its moves are shown.
    pub moves_shown: usize,
}

/// A lesson: what the compare view shows, to open again in front of a class.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// The map.
    pub map: GridMap,
    /// The panel's parameters (ants, iterations, constants; the panes choose the switches).
    pub parameters: Parameters,
    /// The seed of both runs.
    pub seed: u64,
    /// The layers shown.
    pub layers: LayerSet,
    /// The iteration the timeline shows (`None`: the newest).
    pub shown_iteration: Option<usize>,
    /// What the left and the right pane run.
    pub panes: [PaneConfig; 2],
    /// Whether both panes share one colour scale.
    pub shared_scale: bool,
    /// How many seeds the statistics run.
    pub stats_seeds: u64,
    /// The ant followed ant by ant, if that view was open.
    pub ant: Option<LessonAnt>,
    /// The probed cell, if any.
    pub probe: Option<Cell>,
    /// What the panel under the maps shows.
    pub shown_below: LowerView,
    /// The statistics table, if it was computed: one row per configuration, run with the
    /// lesson's parameters on seeds 1..=`stats_seeds`.
    pub statistics: Option<Vec<StatsRow>>,
}

/// The file's fields; `M` is the map: a JSON value when writing, its raw text when reading
/// (so the map reader sees every key).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Stored<M> {
    format: String,
    version: u32,
    map: M,
    parameters: Parameters,
    seed: u64,
    layers: LayerSet,
    shown_iteration: Option<usize>,
    panes: [PaneConfig; 2],
    shared_scale: bool,
    stats_seeds: u64,
    ant: Option<LessonAnt>,
    probe: Option<Cell>,
    #[serde(default)]
    shown_below: LowerView,
    #[serde(default)]
    statistics: Option<Vec<StatsRow>>,
}

impl Lesson {
    /// The lesson as pretty JSON text.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let map: serde_json::Value = serde_json::from_str(&diaco_json::to_string(&self.map))?;
        let stored = Stored {
            format: FORMAT_TAG.to_owned(),
            version: VERSION,
            map,
            parameters: self.parameters.clone(),
            seed: self.seed,
            layers: self.layers,
            shown_iteration: self.shown_iteration,
            panes: self.panes,
            shared_scale: self.shared_scale,
            stats_seeds: self.stats_seeds,
            ant: self.ant,
            probe: self.probe,
            shown_below: self.shown_below,
            statistics: self.statistics.clone(),
        };
        json_file::pretty_text(&stored)
    }

    /// Reads a lesson's text; other formats, other versions, bad parameters and cells off the
    /// map are refused with the reason.
    pub fn from_json(text: &str) -> Result<Self, ParseError> {
        let stored: Stored<Box<serde_json::value::RawValue>> =
            json_file::parse_tagged(text, FORMAT_TAG, VERSION)?;
        let map = diaco_json::parse(stored.map.get())
            .map_err(|e| ParseError::whole(format!("\"map\": {e}")))?;
        for pane in &stored.panes {
            pane.params(&stored.parameters)
                .validate()
                .map_err(|e| ParseError::whole(format!("\"parameters\": {e}")))?;
        }
        if let Some(cell) = stored.probe
            && (cell.col >= map.width() || cell.row >= map.height())
        {
            return Err(ParseError::whole(format!(
                "\"probe\": {cell} is outside the {}×{} map",
                map.width(),
                map.height()
            )));
        }
        if let Some(ant) = stored.ant
            && (ant.pane > 1 || ant.ant == 0 || ant.ant > stored.parameters.ants)
        {
            return Err(ParseError::whole(format!(
                "\"ant\": pane {} ant {} is not one of the 2 panes × {} ants",
                ant.pane, ant.ant, stored.parameters.ants
            )));
        }
        if !SEEDS.allows(&stored.stats_seeds) {
            return Err(ParseError::whole(format!(
                "\"stats_seeds\" is {}: expected {}",
                stored.stats_seeds,
                SEEDS.expected()
            )));
        }
        Ok(Self {
            map,
            parameters: stored.parameters,
            seed: stored.seed,
            layers: stored.layers,
            shown_iteration: stored.shown_iteration,
            panes: stored.panes,
            shared_scale: stored.shared_scale,
            stats_seeds: stored.stats_seeds,
            ant: stored.ant,
            probe: stored.probe,
            shown_below: stored.shown_below,
            statistics: stored.statistics,
        })
    }

    /// Writes the lesson atomically.
    pub fn save(&self, path: &Path) -> Result<(), FileError> {
        fsutil::write_text_file(path, self.to_json())
    }

    /// Reads a lesson file.
    pub fn load(path: &Path) -> Result<Self, FileError> {
        fsutil::read_parsed(path, Self::from_json)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lesson() -> Lesson {
        Lesson {
            map: crate::map::default_map().unwrap(),
            parameters: Parameters::default(),
            seed: 7,
            layers: LayerSet::default(),
            shown_iteration: Some(12),
            panes: [
                PaneConfig::MATLAB_BASELINE,
                PaneConfig::named("diaco+").unwrap(),
            ],
            shared_scale: true,
            stats_seeds: 20,
            ant: Some(LessonAnt {
                pane: 0,
                ant: 4,
                moves_shown: 3,
            }),
            probe: Some(Cell::new(5, 7)),
            shown_below: LowerView::Statistics,
            statistics: Some(vec![(
                "aco".to_owned(),
                crate::plan::metrics::Statistics::of(&[], 200),
            )]),
        }
    }

    #[test]
    fn a_lesson_reads_back_as_written() {
        let lesson = lesson();
        let text = lesson.to_json().unwrap();
        assert_eq!(Lesson::from_json(&text).unwrap(), lesson);
    }

    #[test]
    fn bad_lessons_say_what_is_wrong() {
        let text = lesson().to_json().unwrap();
        // The lesson with `from` written as `to` is refused with a reason holding `reason`.
        let refused = |from: &str, to: &str, reason: &str| {
            let bad = text.replace(from, to);
            assert_ne!(bad, text, "{from} is in the lesson");
            let error = Lesson::from_json(&bad).unwrap_err();
            assert!(error.reason.contains(reason), "{}", error.reason);
        };
        refused(
            "\"diaco-lesson\"",
            "\"diaco-run\"",
            "expected \"diaco-lesson\"",
        );
        refused(
            "\"probe\": [\n    5,\n    7\n  ]",
            "\"probe\": [99, 7]",
            "outside the 20×20 map",
        );
        refused("\"ant\": 4", "\"ant\": 0", "\"ant\"");
        refused("\"alpha\": 1.0", "\"alpha\": -1.0", "\"parameters\"");
        for seeds in ["0", "10001"] {
            refused(
                "\"stats_seeds\": 20",
                &format!("\"stats_seeds\": {seeds}"),
                "expected a whole number in [1, 10000]",
            );
        }
        assert!(Lesson::from_json("{").is_err());
    }
}
