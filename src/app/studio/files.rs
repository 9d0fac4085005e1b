//! Opening, saving, autosave and recovery, and the file dialogs: the studio's file actions.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::app::dialogs::{DialogPurpose, DialogRequest};
use crate::app::editor::document::MapDocument;
use crate::app::job::Job;
use crate::fsutil::write_atomic;
use crate::map::GridMap;
use crate::map::formats::diaco_json;
use crate::plan::run_file::RunFile;

use super::*;

/// A native dialog that answers faster than this did not wait for a person: no desktop
/// portal answered, so the in-app dialog takes over.
const NATIVE_DIALOG_MIN: Duration = Duration::from_millis(400);

/// Whether `path` holds a saved run: a JSON file whose `format` is `diaco-run` (read no further
/// than its first kilobytes).
fn is_run_file(path: &Path) -> bool {
    use std::io::Read as _;
    let mut head = [0u8; 4096];
    let read = std::fs::File::open(path).and_then(|mut file| file.read(&mut head));
    read.is_ok_and(|n| {
        String::from_utf8_lossy(&head[..n]).contains(&format!(
            "\"format\": \"{}\"",
            crate::plan::run_file::FORMAT_TAG
        ))
    })
}

/// The most recent files remembered.
const MAX_RECENT: usize = 10;

impl Studio {
    /// Opens the saved run at `path` in the planner view: its map (as a new document), its
    /// parameters, seed and every iteration, finished and current.
    fn open_run(&mut self, path: &Path) {
        let opened = RunFile::load(path)
            .map_err(|e| e.to_string())
            .and_then(|run| PlannerSession::from_run(&run).map(|session| (run, session)));
        let (run, session) = match opened {
            Ok(opened) => opened,
            Err(error) => {
                self.fail(format!("Could not open the run: {error}"));
                return;
            }
        };
        self.replace_document(MapDocument::new(run.map.clone()));
        self.remember(path);
        self.planner.algorithm = if run.parameters.switches == crate::plan::params::Switches::NONE {
            Algorithm::Aco
        } else {
            Algorithm::Diaco
        };
        self.planner.params = run.parameters.clone();
        self.planner.seed = run.seed;
        self.planner.session = Some(session);
        self.planner.end_told = true;
        self.planner.session_basis = Some(RunBasis {
            revision: self.doc.revision(),
            map: run.map,
            params: self.effective_params(),
            seed: run.seed,
        });
        self.inform(format!(
            "Opened the run {} ({}, seed {}, {} iterations)",
            path.display(),
            run.algorithm,
            run.seed,
            run.result.history.iterations.len()
        ));
    }

    /// Asks for a file to read. The in-app dialog answers over later frames: then this returns
    /// `None`, and once the user chose, the app calls the action again ([`Self::resume_file_action`])
    /// and this returns the chosen file.
    pub(super) fn pick_open(&mut self, purpose: DialogPurpose) -> Option<PathBuf> {
        self.pick(purpose, None)
    }

    /// Asks for a file to write, starting from `suggested`; like [`Self::pick_open`].
    pub(super) fn pick_save(
        &mut self,
        purpose: DialogPurpose,
        suggested: &Path,
    ) -> Option<PathBuf> {
        self.pick(purpose, Some(suggested))
    }

    fn pick(&mut self, purpose: DialogPurpose, suggested: Option<&Path>) -> Option<PathBuf> {
        if let Some((chosen_for, path)) = self.chosen_file.take()
            && chosen_for == purpose
        {
            return Some(path);
        }
        if !self.in_app_dialog
            && let Some(mut dialogs) = self.dialogs.for_worker()
        {
            // One dialog at a time; its answer comes through `native_dialog_answer`.
            if self.native_dialog.is_none() {
                let wanted = suggested.map(Path::to_owned);
                let asked = wanted.clone();
                let job = Job::spawn("file-dialog", self.wake.clone(), move |reporter| {
                    let picked = match &asked {
                        Some(suggested) => dialogs.pick_save(purpose, suggested),
                        None => dialogs.pick_open(purpose),
                    };
                    reporter.send(picked);
                });
                match job {
                    Ok(job) => {
                        self.native_dialog = Some(NativeDialog {
                            purpose,
                            suggested: wanted,
                            asked: Instant::now(),
                            job,
                        });
                    }
                    Err(error) => self.fail(error),
                }
            }
            return None;
        }
        if !self.in_app_dialog {
            let asked = Instant::now();
            let picked = match suggested {
                Some(suggested) => self.dialogs.pick_save(purpose, suggested),
                None => self.dialogs.pick_open(purpose),
            };
            if picked.is_some() {
                return picked;
            }
            if asked.elapsed() >= NATIVE_DIALOG_MIN {
                self.inform(NO_FILE_CHOSEN);
                return None;
            }
            // No dialog was shown at all: choose files in the app from now on.
            self.in_app_dialog = true;
        }
        self.dialog_request = Some(DialogRequest {
            purpose,
            suggested: suggested.map(Path::to_owned),
        });
        None
    }

    /// The answer of the native dialog open on a worker thread, once the user gave it: the
    /// file goes into [`Self::chosen_file`] and its purpose is returned, so the app runs the
    /// action that asked again, as after the in-app dialog. A dialog that came back empty at
    /// once showed nothing (no desktop portal): the in-app dialog asks instead.
    pub fn native_dialog_answer(&mut self) -> Option<DialogPurpose> {
        let dialog = self.native_dialog.as_mut()?;
        let answer = dialog.job.drain().pop();
        if answer.is_none() && !dialog.job.has_ended() {
            return None;
        }
        let dialog = self.native_dialog.take()?;
        match answer.flatten() {
            Some(path) => {
                self.chosen_file = Some((dialog.purpose, path));
                Some(dialog.purpose)
            }
            None if dialog.asked.elapsed() >= NATIVE_DIALOG_MIN => {
                self.inform(NO_FILE_CHOSEN);
                None
            }
            None => {
                self.in_app_dialog = true;
                self.dialog_request = Some(DialogRequest {
                    purpose: dialog.purpose,
                    suggested: dialog.suggested,
                });
                None
            }
        }
    }

    /// Runs again the action that asked the in-app dialog for a file of `purpose`, now that
    /// [`Self::chosen_file`] holds the answer. The map image is the app's: it returns `false`
    /// for it and the app exports the image itself.
    pub fn resume_file_action(&mut self, purpose: DialogPurpose) -> bool {
        match purpose {
            DialogPurpose::OpenMap => self.open_dialog(),
            DialogPurpose::SaveMap => self.save_as(),
            DialogPurpose::ExportPath => self.export_path(),
            DialogPurpose::ExportRun => self.export_run(),
            DialogPurpose::ExportConvergence => self.export_convergence(),
            DialogPurpose::ExportImage
            | DialogPurpose::ExportSlide
            | DialogPurpose::ExportAnimation => return false,
            DialogPurpose::SaveLesson => self.save_lesson(),
            DialogPurpose::OpenLesson => self.open_lesson_dialog(),
            DialogPurpose::ExportStatsCsv => self.export_stats_csv(),
            DialogPurpose::ExportGaitCsv => self.export_gait(false),
            DialogPurpose::ExportGaitJson => self.export_gait(true),
            DialogPurpose::ExportSimCsv => self.export_simulation(false),
            DialogPurpose::ExportSimJson => self.export_simulation(true),
            DialogPurpose::ExportUrdf => self.export_urdf(),
            DialogPurpose::ExportMcap => self.export_walk_mcap(),
            DialogPurpose::OpenSimLog => self.open_simulation_log(),
            DialogPurpose::OpenUrdf => self.open_urdf_robot(),
            DialogPurpose::ExportFrame => self.export_frame_png(),
            DialogPurpose::ExportFrameSequence => self.export_walk_pngs(),
        }
        true
    }

    /// Opens a file now, or asks first when there are unsaved changes.
    pub fn request_open(&mut self, path: PathBuf) {
        if self.doc.dirty {
            self.pending = Some(Pending::Open(path));
        } else {
            self.open_now(&path);
        }
    }

    /// Asks the dialog for a file to open.
    pub fn open_dialog(&mut self) {
        if let Some(path) = self.pick_open(DialogPurpose::OpenMap) {
            self.request_open(path);
        }
    }

    /// Opens `path`, replacing the document; a bad file leaves everything as it was. A saved
    /// run (`diaco-run`, File ▸ Export run or `diaco plan --save-run`) opens with its map,
    /// parameters and seed, its iterations on the timeline.
    pub fn open_now(&mut self, path: &Path) {
        if is_run_file(path) {
            self.open_run(path);
            return;
        }
        match MapDocument::open(path) {
            Ok((doc, warnings)) => {
                self.replace_document(doc);
                self.remember(path);
                let mut text = format!("Opened {}", path.display());
                if !warnings.is_empty() {
                    text.push_str(" — ");
                    text.push_str(&warnings.join("; "));
                }
                self.inform(text);
            }
            Err(error) => self.fail(format!("Could not open: {error}")),
        }
    }

    fn remember(&mut self, path: &Path) {
        let path = path.to_owned();
        self.recent.retain(|p| p != &path);
        self.recent.insert(0, path);
        self.recent.truncate(MAX_RECENT);
    }

    /// Replaces the map (New, recovery) now, or asks first when there are unsaved changes.
    pub fn request_replace(&mut self, map: GridMap) {
        if self.doc.dirty {
            self.pending = Some(Pending::Replace(Box::new(map)));
        } else {
            self.replace_document(MapDocument::new(map));
        }
    }

    /// Carries out the pending action after the user agreed to discard changes.
    pub fn confirm_pending(&mut self) {
        match self.pending.take() {
            Some(Pending::Open(path)) => self.open_now(&path),
            Some(Pending::Replace(map)) => {
                self.replace_document(MapDocument::new(*map));
            }
            Some(Pending::Quit) => self.quit_confirmed = true,
            None => {}
        }
    }

    /// Puts `doc` in place of the map being edited and forgets everything computed on the old
    /// one: runs, the A* optimum, the timeline, the selection. Every way a map is replaced
    /// (open, new, recover, a run or a lesson) comes through here.
    pub fn replace_document(&mut self, doc: MapDocument) {
        self.doc = doc;
        self.planner.session = None;
        self.planner.astar_result = None;
        self.compare.forget_runs();
        self.timeline = Timeline::default();
        self.selection = None;
        self.optimal = None;
        self.robot.map_replaced();
    }

    /// Saves to the document's file, or asks for one.
    pub fn save(&mut self) {
        match self.doc.path.clone() {
            Some(path) => self.save_to(&path),
            None => self.save_as(),
        }
    }

    /// Asks for a file and saves there.
    pub fn save_as(&mut self) {
        let suggested = PathBuf::from(format!("{}.json", self.doc.map().name()));
        if let Some(path) = self.pick_save(DialogPurpose::SaveMap, &suggested) {
            self.save_to(&path);
        }
    }

    /// Saves the map to `path` (format by extension).
    pub fn save_to(&mut self, path: &Path) {
        match self.doc.save_as(path) {
            Ok(()) => {
                self.remember(path);
                self.inform(format!("Saved {}", path.display()));
                self.remove_autosave();
            }
            Err(error) => self.fail(format!("Could not save: {error}")),
        }
    }

    /// Writes the map to the autosave file if it has unsaved changes.
    pub fn autosave(&mut self) {
        let Some(path) = self.autosave_path.clone().filter(|_| self.doc.dirty) else {
            return;
        };
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Err(error) = write_atomic(&path, diaco_json::to_string(self.doc.map()).as_bytes()) {
            self.fail(format!("Autosave failed: {}: {error}", path.display()));
        }
    }

    /// Deletes the autosave (after a save, or on a clean exit).
    pub fn remove_autosave(&mut self) {
        if let Some(path) = &self.autosave_path {
            let _ = std::fs::remove_file(path);
        }
    }

    /// Looks for an autosave left by a crash and keeps it for the recovery prompt.
    pub fn check_recovery(&mut self) {
        let Some(path) = &self.autosave_path else {
            return;
        };
        let Ok(text) = std::fs::read_to_string(path) else {
            return;
        };
        match diaco_json::parse(&text) {
            Ok(map) => self.recovered = Some(Box::new(map)),
            Err(_) => {
                let _ = std::fs::remove_file(path);
            }
        }
    }
}

/// A native file dialog open on a worker thread, and what it was asked.
#[derive(Debug)]
pub(in crate::app) struct NativeDialog {
    purpose: DialogPurpose,
    suggested: Option<PathBuf>,
    asked: Instant,
    job: Job<Option<PathBuf>>,
}
