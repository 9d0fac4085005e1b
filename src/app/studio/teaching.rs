//! Teaching: saving and opening a lesson (what the compare view shows, as one file), and the
//! statistics table as CSV for slides.

use std::path::PathBuf;

use crate::app::dialogs::DialogPurpose;
use crate::app::editor::document::MapDocument;
use crate::app::teaching::lesson::{Lesson, LessonAnt};
use crate::app::teaching::{LowerView, PaneConfig, StatsJob, paper};
use crate::export::statistics::statistics_csv;
use crate::file_error::FileError;
use crate::fsutil::write_atomic;

use super::*;

impl Studio {
    /// The lesson the compare view shows now.
    pub fn lesson(&self) -> Lesson {
        let view = &self.compare.ant_view;
        Lesson {
            map: self.doc.map().clone(),
            parameters: self.planner.params.clone(),
            seed: self.planner.seed,
            layers: self.layers,
            shown_iteration: self.timeline.shown,
            panes: self.compare.panes,
            shared_scale: self.compare.shared_scale,
            stats_seeds: self.compare.stats_seeds,
            ant: view.open.then_some(LessonAnt {
                pane: view.pane,
                ant: view.ant,
                moves_shown: view.moves_shown,
            }),
            probe: self.compare.probe,
            shown_below: self.compare.lower,
            statistics: self
                .compare
                .stats
                .as_ref()
                .and_then(|job| job.result.as_ref()?.as_ref().ok().cloned()),
        }
    }

    /// Asks for a file and saves the lesson to it.
    pub fn save_lesson(&mut self) {
        let suggested = PathBuf::from(format!("{}-lesson.json", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::SaveLesson, &suggested) else {
            return;
        };
        let result = self.lesson().save(&out);
        self.report_write(&out, result);
    }

    /// Asks for a lesson file and opens it.
    pub fn open_lesson_dialog(&mut self) {
        if let Some(path) = self.pick_open(DialogPurpose::OpenLesson) {
            self.open_lesson(&path);
        }
    }

    /// Opens the lesson at `path`: its map, settings and panes, and runs its comparison again
    /// (the runs are deterministic, so the frames are the ones the lesson was saved with). A
    /// bad file, or unsaved changes to the map, leave everything as it was.
    pub fn open_lesson(&mut self, path: &std::path::Path) {
        if self.doc.dirty {
            self.fail("The map has unsaved changes: save them before opening a lesson, which replaces the map");
            return;
        }
        let lesson = match Lesson::load(path) {
            Ok(lesson) => lesson,
            Err(error) => {
                self.fail(format!("Could not open the lesson: {error}"));
                return;
            }
        };
        self.replace_document(MapDocument::new(lesson.map));
        self.planner.params = lesson.parameters;
        self.planner.seed = lesson.seed;
        self.layers = lesson.layers;
        self.compare.panes = lesson.panes;
        self.compare.shared_scale = lesson.shared_scale;
        self.compare.stats_seeds = lesson.stats_seeds;
        self.compare.probe = lesson.probe;
        self.compare.stats = lesson.statistics.map(StatsJob::finished);
        self.compare.paper_card = false;
        self.start_compare();
        self.timeline.shown = lesson.shown_iteration;
        // The ant by ant is shown when the lesson followed an ant; else the panel it showed.
        let below = if lesson.ant.is_some() {
            LowerView::AntByAnt
        } else if lesson.shown_below == LowerView::AntByAnt {
            LowerView::Convergence
        } else {
            lesson.shown_below
        };
        self.compare.show_below(below);
        let view = &mut self.compare.ant_view;
        if let Some(ant) = lesson.ant {
            view.pane = ant.pane;
            view.ant = ant.ant;
            view.resume_at = Some(ant.moves_shown);
        }
        self.inform(format!("Opened the lesson {}", path.display()));
    }

    /// Opens the paper's §5.1 experiment: Liu 2017 (the paper's own map is not in our copy),
    /// start top-left and goal bottom-right, ACO in the left pane and DIACO in the right, the
    /// default ants and K = 500, the card of the paper's figures beside the plot, and runs
    /// the comparison. Returns whether it opened (unsaved map changes keep the map).
    pub fn open_paper_example(&mut self) -> bool {
        if self.doc.dirty {
            self.fail("The map has unsaved changes: save them before opening the example, which replaces the map");
            return false;
        }
        let Some(example) = crate::map::examples::EXAMPLES
            .iter()
            .find(|e| e.label == paper::PAPER_MAP_LABEL)
        else {
            self.fail("The paper's example map is not built in");
            return false;
        };
        let mut map = match example.load() {
            Ok(map) => map,
            Err(error) => {
                self.fail(error.to_string());
                return false;
            }
        };
        let corner = Cell::new(map.width() - 1, map.height() - 1);
        if let Err(error) = map
            .set_start(Cell::new(0, 0))
            .and_then(|()| map.set_goal(corner))
        {
            self.fail(error.to_string());
            return false;
        }
        self.replace_document(MapDocument::new(map));
        self.planner.params = Parameters {
            iterations: paper::PAPER_ITERATIONS,
            ..Parameters::default()
        };
        self.planner.seed = 1;
        let [Some(aco), Some(diaco)] = ["aco", "diaco"].map(PaneConfig::named) else {
            return false;
        };
        self.compare.panes = [aco, diaco];
        self.compare.paper_card = true;
        self.start_compare();
        self.compare.show_below(LowerView::Convergence);
        self.inform("Opened the paper's §5.1: ACO vs DIACO on Liu 2017, K = 500 (the paper's own map is not in our copy)");
        true
    }

    /// The statistics table as CSV: one row per configuration, the columns of the table.
    pub fn stats_csv(&self) -> Option<String> {
        let rows = self
            .compare
            .stats
            .as_ref()?
            .result
            .as_ref()?
            .as_ref()
            .ok()?;
        Some(statistics_csv(rows))
    }

    /// Asks for a file and writes the statistics table to it as CSV.
    pub fn export_stats_csv(&mut self) {
        let Some(text) = self.stats_csv() else {
            self.fail("Run the statistics first: there is no table to export");
            return;
        };
        let suggested = PathBuf::from(format!("{}-statistics.csv", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportStatsCsv, &suggested) else {
            return;
        };
        let result = write_atomic(&out, text.as_bytes()).map_err(|e| FileError::io(&out, &e));
        self.report_write(&out, result);
    }
}
