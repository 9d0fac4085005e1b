//! Exports of the planner's results: the path, the run, the convergence CSV and the image.

use std::path::{Path, PathBuf};

use crate::app::dialogs::DialogPurpose;
use crate::export::convergence::write_convergence_csv;
use crate::export::path::write_path;
use crate::file_error::FileError;
use crate::path::PathProvenance;
use crate::plan::params::configuration_name;
use crate::plan::run_file::RunFile;
use crate::plan::{GridPath, Planner};

use super::*;

impl Studio {
    /// The best path of the current run (or the A* path), with its provenance: named by the
    /// planning API as `plan --out` names it (the configuration's name).
    pub fn result_path(&self) -> Option<(GridPath, PathProvenance)> {
        if self.planner.algorithm == Algorithm::Astar {
            let (_, path) = self.planner.astar_result.as_ref()?;
            let planner = Planner::Astar(self.planner.params.move_rule());
            return Some((path.clone()?, planner.provenance(self.planner.seed)));
        }
        let frame = self.planner.session.as_ref()?.snapshots.last()?;
        let planner = Planner::Colony(Box::new(self.effective_params()));
        Some((
            Some(GridPath::from_cells(frame.best_so_far.clone()))
                .filter(|p| !p.cells.is_empty())?,
            planner.provenance(self.planner.seed),
        ))
    }

    /// Exports the current path as JSON or CSV through the dialog.
    pub fn export_path(&mut self) {
        let Some((path, provenance)) = self.result_path() else {
            self.fail("No path to export yet: run a planner first");
            return;
        };
        let suggested = PathBuf::from(format!("{}-path.json", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportPath, &suggested) else {
            return;
        };
        let result = write_path(&out, self.doc.map(), &path, &provenance);
        self.report_write(&out, result);
    }

    /// Exports the finished run (map, algorithm, parameters, seed, history) as a run file.
    pub fn export_run(&mut self) {
        let Some(result) = self.planner.session.as_ref().and_then(|s| s.result.clone()) else {
            self.fail("Export run needs a finished ACO or DIACO run: press Run and let it finish");
            return;
        };
        let optimal_length = self.optimal_cost();
        let run = RunFile {
            algorithm: configuration_name(&self.effective_params()),
            seed: self.planner.seed,
            parameters: self.effective_params(),
            map: self.doc.map().clone(),
            optimal_length,
            result,
        };
        let suggested = PathBuf::from(format!("{}-run.json", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportRun, &suggested) else {
            return;
        };
        let result = run.save(&out);
        self.report_write(&out, result);
    }

    /// Exports the convergence curve (iteration, best, mean, worst, successes, best so far).
    pub fn export_convergence(&mut self) {
        if self.planner.session.is_none() {
            self.fail("No run to export yet");
            return;
        }
        let suggested = PathBuf::from(format!("{}-convergence.csv", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportConvergence, &suggested) else {
            return;
        };
        let Some(session) = &self.planner.session else {
            return;
        };
        let result =
            write_convergence_csv(&out, session.snapshots.iter().map(|frame| &frame.record));
        self.report_write(&out, result);
    }

    /// Exports a PNG of the map view with the layers switched on.
    pub fn export_image(&mut self, image: &image::RgbaImage) {
        let suggested = PathBuf::from(format!("{}.png", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportImage, &suggested) else {
            return;
        };
        self.write_png(&out, image);
    }

    /// The file for a slide of the compare view, once chosen (see [`Self::pick_save`]).
    pub fn pick_slide_file(&mut self, suggested: &Path) -> Option<PathBuf> {
        self.pick_save(DialogPurpose::ExportSlide, suggested)
    }

    /// Asks where to save an animated GIF of the compare view's maps (`None`: cancelled, or
    /// the in-app dialog will answer later).
    pub fn pick_animation_file(&mut self, suggested: &Path) -> Option<PathBuf> {
        self.pick_save(DialogPurpose::ExportAnimation, suggested)
    }

    /// Writes `image` to `out` as PNG, atomically, and says how it went.
    pub fn write_png(&mut self, out: &Path, image: &image::RgbaImage) {
        let result = crate::render::gpu::write_png(out, image);
        self.report_write(out, result);
    }

    /// Ends `gif` and writes it to `out`, atomically, and says how it went.
    pub fn write_gif(&mut self, out: &Path, gif: crate::render::animation::Gif) {
        let result = gif.finish(out);
        self.report_write(out, result);
    }

    pub(super) fn report_write(&mut self, out: &Path, result: Result<(), FileError>) {
        match result {
            Ok(()) => self.inform(format!("Wrote {}", out.display())),
            Err(error) => self.fail(format!("Could not write: {error}")),
        }
    }
}
