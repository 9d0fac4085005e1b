//! The app's state and every action on it, without drawing: the UI files call these, and the
//! tests drive them directly or through the UI.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use super::dialogs::{DialogPurpose, DialogRequest, FileDialogs};
use super::document::MapDocument;
use super::planner::{Frame, PlannerSession, SessionState};
use super::robot::RobotState;
use crate::export::path::{PathProvenance, write_path};
use crate::fsutil::write_atomic;
use crate::map::formats::diaco_json;
use crate::map::{Cell, FileError, GridMap, MoveRule};
use crate::plan::GridPath;
use crate::plan::astar::astar;
use crate::plan::batch::{BatchProgress, run_batch};
use crate::plan::metrics::Statistics;
use crate::plan::params::{ALGORITHM_NAMES, Parameters, algorithm_switches};
use crate::plan::run_file::RunFile;
use crate::render::layers::LayerSet;

/// The planners of the planner panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Algorithm {
    /// A*: the optimal path, at once.
    Astar,
    /// Classic ACO (every DIACO switch off).
    Aco,
    /// DIACO with the switches of the panel.
    Diaco,
}

impl Algorithm {
    /// Every algorithm, for the selector.
    pub const ALL: [Algorithm; 3] = [Algorithm::Astar, Algorithm::Aco, Algorithm::Diaco];

    /// The name in menus and files.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Astar => "A*",
            Algorithm::Aco => "ACO",
            Algorithm::Diaco => "DIACO",
        }
    }
}

/// A line for the status bar and the message log: information or an error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    /// The text.
    pub text: String,
    /// Whether it reports a failure.
    pub is_error: bool,
    /// When it was given.
    pub at: Instant,
}

/// How long an information line stays in the status bar (errors stay until the next action).
pub const INFO_SHOWN: Duration = Duration::from_secs(6);

/// The most messages the log (View ▸ Messages) keeps.
const MAX_LOGGED: usize = 200;

/// What waits for the user to confirm discarding unsaved changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    /// Open this file.
    Open(PathBuf),
    /// Replace the map with this one (New, recovered autosave, …).
    Replace(Box<GridMap>),
    /// Close the app.
    Quit,
}

/// The editing tools.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Tool {
    /// Paint obstacles with the brush.
    #[default]
    Paint,
    /// Erase obstacles with the brush.
    Erase,
    /// Drag a rectangle of obstacles.
    Rectangle,
    /// Fill the connected region under the cursor with obstacles (or free it).
    Fill,
    /// Click to place the start.
    Start,
    /// Click to place the goal.
    Goal,
    /// Drag a selection; Delete clears its obstacles.
    Select,
}

impl Tool {
    /// Every tool, for the toolbar.
    pub const ALL: [Tool; 7] = [
        Tool::Paint,
        Tool::Erase,
        Tool::Rectangle,
        Tool::Fill,
        Tool::Start,
        Tool::Goal,
        Tool::Select,
    ];

    /// The toolbar label.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Paint => "Paint",
            Tool::Erase => "Erase",
            Tool::Rectangle => "Rectangle",
            Tool::Fill => "Fill",
            Tool::Start => "Start",
            Tool::Goal => "Goal",
            Tool::Select => "Select",
        }
    }

    /// What the tool does, for its tooltip.
    pub fn help(self) -> &'static str {
        match self {
            Tool::Paint => "Drag to paint obstacles with the brush (B).",
            Tool::Erase => "Drag to erase obstacles with the brush (E).",
            Tool::Rectangle => "Drag a rectangle of obstacles; hold Shift to erase (R).",
            Tool::Fill => {
                "Click a free region to fill it with obstacles, or an obstacle region to free it (F)."
            }
            Tool::Start => {
                "Click a free cell to put the start there (S); or drag the green marker."
            }
            Tool::Goal => "Click a free cell to put the goal there (G); or drag the red marker.",
            Tool::Select => "Drag a selection; Delete clears its obstacles (V).",
        }
    }
}

/// What the planner panel holds.
#[derive(Debug)]
pub struct PlannerState {
    /// The chosen planner.
    pub algorithm: Algorithm,
    /// Every parameter, the DIACO switches among them.
    pub params: Parameters,
    /// The random seed.
    pub seed: u64,
    /// The current ACO/DIACO run, if any. A finished run stays (marked stale) after the map
    /// or the settings change, until the next Run.
    pub session: Option<PlannerSession>,
    /// What the session planned on, to tell whether it still matches.
    pub session_basis: Option<RunBasis>,
    /// Whether the status bar was told how the session ended.
    pub end_told: bool,
    /// The A* result of the last A* run.
    pub astar_result: Option<(u64, Option<GridPath>)>,
}

/// What a run planned on: the map (compared cell by cell, so undoing back to it makes the run
/// current again), the parameters it ran with and the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunBasis {
    /// The document revision then; the same revision is the same map, without comparing.
    pub revision: u64,
    /// The map.
    pub map: GridMap,
    /// The parameters (for ACO, with every switch off).
    pub params: Parameters,
    /// The seed.
    pub seed: u64,
}

/// Why a run no longer matches what the panel and the map show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Staleness {
    /// The map was edited since.
    MapChanged,
    /// The algorithm, a parameter, a switch or the seed changed since.
    SettingsChanged,
}

impl Staleness {
    /// What the panel says.
    pub fn text(self) -> &'static str {
        match self {
            Staleness::MapChanged => "The map changed since this run: Run (Space) plans anew.",
            Staleness::SettingsChanged => {
                "The settings changed since this run: Run (Space) plans anew."
            }
        }
    }
}

/// The iteration timeline shared by the planner views.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timeline {
    /// The shown iteration (1-based), or `None` to follow the newest.
    pub shown: Option<usize>,
    /// Whether playback advances the shown iteration on its own.
    pub playing: bool,
    /// Playback speed in iterations per second.
    pub speed: f64,
    /// Seconds accumulated toward the next playback step.
    pub accumulated_s: f64,
}

impl Default for Timeline {
    fn default() -> Self {
        Self {
            shown: None,
            playing: false,
            speed: 10.0,
            accumulated_s: 0.0,
        }
    }
}

impl Timeline {
    /// The shown iteration given `available` frames (1-based), `None` when there are none.
    pub fn current(&self, available: usize) -> Option<usize> {
        match (self.shown, available) {
            (_, 0) => None,
            (Some(k), n) => Some(k.clamp(1, n)),
            (None, n) => Some(n),
        }
    }
}

/// The compare view: ACO and DIACO on the same map and seed.
#[derive(Debug)]
pub struct CompareState {
    /// `[ACO, DIACO]` sessions.
    pub sessions: Option<[PlannerSession; 2]>,
    /// What they planned on (the DIACO side's parameters).
    pub basis: Option<RunBasis>,
    /// Whether both heat maps share one colour scale (the union of their ranges).
    pub shared_scale: bool,
    /// How many seeds the statistics table runs.
    pub stats_seeds: u64,
    /// The statistics table being computed or shown.
    pub stats: Option<StatsJob>,
}

impl Default for CompareState {
    fn default() -> Self {
        Self {
            sessions: None,
            basis: None,
            shared_scale: false,
            stats_seeds: 20,
            stats: None,
        }
    }
}

/// One row of the statistics table: an algorithm and its statistics over the seeds.
pub type StatsRow = (String, Statistics);

/// The multi-seed statistics of every preset and ablation, computed in the background.
#[derive(Debug)]
pub struct StatsJob {
    /// Runs done, runs in all, and the cancel flag.
    pub progress: Arc<BatchProgress>,
    receiver: Receiver<Result<Vec<StatsRow>, String>>,
    /// The finished table, or why it failed.
    pub result: Option<Result<Vec<StatsRow>, String>>,
}

impl StatsJob {
    /// Takes in the result if it came; returns whether it did.
    pub fn poll(&mut self) -> bool {
        match self.receiver.try_recv() {
            Ok(result) => {
                self.result = Some(result);
                true
            }
            Err(_) => false,
        }
    }
}

impl Drop for StatsJob {
    /// Closing the table cancels the runs not yet started.
    fn drop(&mut self) {
        self.progress
            .cancel
            .store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

/// The whole state of DIACO Studio.
pub struct Studio {
    /// The map being edited.
    pub doc: MapDocument,
    /// The chosen tool.
    pub tool: Tool,
    /// Brush radius in cells (0 = one cell).
    pub brush: usize,
    /// Cell where a rectangle or selection drag began.
    pub drag_anchor: Option<Cell>,
    /// The selection rectangle, inclusive corners.
    pub selection: Option<(Cell, Cell)>,
    /// The hovered cell.
    pub hovered: Option<Cell>,
    /// The layers switched on.
    pub layers: LayerSet,
    /// The planner panel.
    pub planner: PlannerState,
    /// The iteration timeline.
    pub timeline: Timeline,
    /// The compare view.
    pub compare: CompareState,
    /// The Robot tab: gait, simulation, playback.
    pub robot: RobotState,
    /// The message the status bar shows (see [`Studio::current_message`]).
    pub message: Option<Message>,
    /// Every message given, oldest first (View ▸ Messages).
    pub messages: Vec<Message>,
    /// Waiting for "discard unsaved changes?".
    pub pending: Option<Pending>,
    /// Recently opened files, newest first.
    pub recent: Vec<PathBuf>,
    /// Where autosave writes, if anywhere.
    pub autosave_path: Option<PathBuf>,
    /// The autosave found at start-up, offered for recovery.
    pub recovered: Option<Box<GridMap>>,
    /// The path typed in the file menu.
    pub typed_path: String,
    /// The native file dialogs (rfd in the app, scripted in tests).
    pub dialogs: Box<dyn FileDialogs>,
    /// Whether files are chosen in the in-app dialog instead of the native one: switched on
    /// by the user (File menu), or by the studio when a native dialog came back empty at once
    /// (no desktop portal answered).
    pub in_app_dialog: bool,
    /// The in-app dialog the app should open next.
    pub dialog_request: Option<DialogRequest>,
    /// The file the in-app dialog returned, waiting for the action that asked for it.
    pub chosen_file: Option<(DialogPurpose, PathBuf)>,
    /// The folder the in-app dialog starts in (the last one a file was chosen in).
    pub dialog_dir: Option<PathBuf>,
    /// Wakes the UI when a background worker has news.
    pub wake: Arc<dyn Fn() + Send + Sync>,
    /// Set once the user agreed to quit without saving.
    pub quit_confirmed: bool,
    /// The A* optimum, with the revision and move rule it was computed for.
    optimal: Option<(u64, MoveRule, Option<GridPath>)>,
}

/// What the status bar says when the user cancels a file dialog.
pub const NO_FILE_CHOSEN: &str = "No file chosen";

/// A native dialog that answers faster than this did not wait for a person: no desktop
/// portal answered, so the in-app dialog takes over.
const NATIVE_DIALOG_MIN: Duration = Duration::from_millis(400);

/// The most recent files remembered.
const MAX_RECENT: usize = 10;

impl Studio {
    /// A studio on `map` with the given dialogs; `wake` asks the UI to repaint.
    pub fn new(
        map: GridMap,
        dialogs: Box<dyn FileDialogs>,
        wake: Arc<dyn Fn() + Send + Sync>,
    ) -> Self {
        Self {
            doc: MapDocument::new(map),
            tool: Tool::default(),
            brush: 0,
            drag_anchor: None,
            selection: None,
            hovered: None,
            layers: LayerSet::default(),
            planner: PlannerState {
                algorithm: Algorithm::Diaco,
                params: Parameters::default(),
                seed: 1,
                session: None,
                session_basis: None,
                end_told: false,
                astar_result: None,
            },
            timeline: Timeline::default(),
            compare: CompareState::default(),
            robot: RobotState::default(),
            message: None,
            messages: Vec::new(),
            pending: None,
            recent: Vec::new(),
            autosave_path: None,
            recovered: None,
            typed_path: String::new(),
            dialogs,
            in_app_dialog: false,
            dialog_request: None,
            chosen_file: None,
            dialog_dir: None,
            wake,
            quit_confirmed: false,
            optimal: None,
        }
    }

    fn tell(&mut self, text: String, is_error: bool) {
        let message = Message {
            text,
            is_error,
            at: Instant::now(),
        };
        if self.messages.len() >= MAX_LOGGED {
            self.messages.remove(0);
        }
        self.messages.push(message.clone());
        self.message = Some(message);
    }

    /// Shows an information line for [`INFO_SHOWN`] and logs it.
    pub fn inform(&mut self, text: impl Into<String>) {
        self.tell(text.into(), false);
    }

    /// Shows an error until the next action and logs it; nothing else changes, so the current
    /// map is never lost.
    pub fn fail(&mut self, text: impl Into<String>) {
        self.tell(text.into(), true);
    }

    /// The message the status bar shows now: the newest, unless it is information older than
    /// [`INFO_SHOWN`].
    pub fn current_message(&self) -> Option<&Message> {
        self.message
            .as_ref()
            .filter(|m| m.is_error || m.at.elapsed() < INFO_SHOWN)
    }

    /// The user acted (a click or a key): the shown message has been seen, so it goes (it
    /// stays in the log). Called before the action runs, so the action's own message shows.
    pub fn acknowledge_message(&mut self) {
        self.message = None;
    }

    // ----- files -------------------------------------------------------------------------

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
            DialogPurpose::ExportImage => return false,
            DialogPurpose::ExportGaitCsv => self.export_gait(false),
            DialogPurpose::ExportGaitJson => self.export_gait(true),
            DialogPurpose::ExportSimCsv => self.export_simulation(false),
            DialogPurpose::ExportSimJson => self.export_simulation(true),
            DialogPurpose::ExportUrdf => self.export_urdf(),
            DialogPurpose::OpenSimLog => self.open_simulation_log(),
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

    /// Opens `path`, replacing the document; a bad file leaves everything as it was.
    pub fn open_now(&mut self, path: &Path) {
        match MapDocument::open(path) {
            Ok((doc, warnings)) => {
                self.doc = doc;
                self.after_map_replaced();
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
            self.doc = MapDocument::new(map);
            self.after_map_replaced();
        }
    }

    /// Carries out the pending action after the user agreed to discard changes.
    pub fn confirm_pending(&mut self) {
        match self.pending.take() {
            Some(Pending::Open(path)) => self.open_now(&path),
            Some(Pending::Replace(map)) => {
                self.doc = MapDocument::new(*map);
                self.after_map_replaced();
            }
            Some(Pending::Quit) => self.quit_confirmed = true,
            None => {}
        }
    }

    fn after_map_replaced(&mut self) {
        self.planner.session = None;
        self.planner.astar_result = None;
        self.compare.sessions = None;
        self.timeline = Timeline::default();
        self.selection = None;
        self.optimal = None;
        self.robot.map_generation += 1;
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

    // ----- edits -------------------------------------------------------------------------

    /// Cells within the brush radius of `centre`.
    pub fn brush_cells(&self, centre: Cell) -> Vec<Cell> {
        let r = self.brush as isize;
        let map = self.doc.map();
        let mut cells = Vec::new();
        for dr in -r..=r {
            for dc in -r..=r {
                if dr * dr + dc * dc > r * r + r {
                    continue;
                }
                let (Some(col), Some(row)) = (
                    centre.col.checked_add_signed(dc),
                    centre.row.checked_add_signed(dr),
                ) else {
                    continue;
                };
                let cell = Cell::new(col, row);
                if map.contains(cell) {
                    cells.push(cell);
                }
            }
        }
        cells
    }

    /// Cells of the rectangle between two corners (inclusive).
    pub fn rect_cells(a: Cell, b: Cell) -> impl Iterator<Item = Cell> {
        let (c0, c1) = (a.col.min(b.col), a.col.max(b.col));
        let (r0, r1) = (a.row.min(b.row), a.row.max(b.row));
        (r0..=r1).flat_map(move |row| (c0..=c1).map(move |col| Cell::new(col, row)))
    }

    /// Flood-fills the 4-connected region of `seed` with its opposite state.
    pub fn flood_fill(&mut self, seed: Cell) {
        let map = self.doc.map();
        if !map.contains(seed) {
            return;
        }
        let target = map.is_blocked(seed);
        let mut seen = vec![false; map.len()];
        let mut stack = vec![seed];
        let mut region = Vec::new();
        seen[map.index(seed)] = true;
        while let Some(cell) = stack.pop() {
            region.push(cell);
            for direction in [
                crate::map::Direction::North,
                crate::map::Direction::East,
                crate::map::Direction::South,
                crate::map::Direction::West,
            ] {
                if let Some(next) = map.step(cell, direction)
                    && !seen[map.index(next)]
                    && map.is_blocked(next) == target
                {
                    seen[map.index(next)] = true;
                    stack.push(next);
                }
            }
        }
        self.doc.paint(region, !target);
        self.doc.end_stroke();
    }

    /// Clears the obstacles inside the selection.
    pub fn clear_selection(&mut self) {
        if let Some((a, b)) = self.selection {
            self.doc.paint(Self::rect_cells(a, b), false);
            self.doc.end_stroke();
        }
    }

    /// Resizes the map, keeping the overlapping cells; start and goal stay where they fit.
    pub fn resize(&mut self, width: usize, height: usize) {
        let old = self.doc.map();
        let mut map = match GridMap::new(old.name(), width, height) {
            Ok(map) => map,
            Err(error) => return self.fail(error.to_string()),
        };
        let _ = map.set_cell_size_m(old.cell_size_m());
        for row in 0..height.min(old.height()) {
            for col in 0..width.min(old.width()) {
                let cell = Cell::new(col, row);
                map.set_blocked(cell, old.is_blocked(cell));
            }
        }
        let (start, goal) = (old.start(), old.goal());
        if map.set_start(start).is_err() || map.set_goal(goal).is_err() || start == goal {
            let placed = map.place_default_endpoints();
            if placed.is_err() {
                return self.fail("The resized map has no free cell for start and goal");
            }
        }
        self.doc.replace(map);
    }

    /// Removes every obstacle (one undo step).
    pub fn clear_obstacles(&mut self) {
        let mut map = self.doc.map().clone();
        for index in 0..map.len() {
            let cell = map.cell_at(index);
            map.set_blocked(cell, false);
        }
        self.doc.replace(map);
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if !self.doc.undo() {
            self.inform("Nothing to undo");
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if !self.doc.redo() {
            self.inform("Nothing to redo");
        }
    }

    /// The A* optimum on the current map under the panel's move rule, computed once per
    /// revision and rule.
    pub fn optimal_path(&mut self) -> Option<&GridPath> {
        let revision = self.doc.revision();
        let rule = self.planner.params.move_rule();
        if self
            .optimal
            .as_ref()
            .is_none_or(|(r, m, _)| (*r, *m) != (revision, rule))
        {
            let map = self.doc.map();
            let path = astar(map, map.start(), map.goal(), rule);
            self.optimal = Some((revision, rule, path));
        }
        self.optimal.as_ref().and_then(|(_, _, p)| p.as_ref())
    }

    // ----- planning ------------------------------------------------------------------------

    /// The parameters the chosen algorithm runs with (ACO forces every switch off).
    pub fn effective_params(&self) -> Parameters {
        let mut params = self.planner.params.clone();
        if self.planner.algorithm == Algorithm::Aco {
            params.switches = crate::plan::params::Switches::NONE;
        }
        params
    }

    fn new_session(&self, params: Parameters) -> PlannerSession {
        let wake = self.wake.clone();
        PlannerSession::start(
            self.doc.map().clone(),
            params,
            self.planner.seed,
            move || wake(),
        )
    }

    /// Starts (or resumes) planning: A* at once, ACO/DIACO in the background.
    pub fn run(&mut self) {
        if self.planner.algorithm == Algorithm::Astar {
            let path = self.optimal_path().cloned();
            match &path {
                Some(p) => self.inform(format!("A*: length {:.4}", p.length)),
                None => self.fail("A*: no path from start to goal"),
            }
            self.planner.astar_result = Some((self.doc.revision(), path));
            return;
        }
        if let Some(session) = self.ensure_session() {
            session.run();
        }
        self.timeline.shown = None;
    }

    /// The current run, started paused if there is none or it is stale.
    fn ensure_session(&mut self) -> Option<&mut PlannerSession> {
        if self.planner_is_stale() {
            self.reset();
        }
        if self.planner.session.is_none() {
            let params = self.effective_params();
            self.planner.session = Some(self.new_session(params.clone()));
            self.planner.end_told = false;
            self.planner.session_basis = Some(RunBasis {
                revision: self.doc.revision(),
                map: self.doc.map().clone(),
                params,
                seed: self.planner.seed,
            });
        }
        self.planner.session.as_mut()
    }

    /// Pauses the run after the current iteration.
    pub fn pause(&mut self) {
        if let Some(session) = &mut self.planner.session {
            session.pause();
        }
        self.timeline.playing = false;
    }

    /// Runs exactly one more iteration (starting a paused run if needed).
    pub fn step(&mut self) {
        if self.planner.algorithm == Algorithm::Astar {
            self.run();
            return;
        }
        if let Some(session) = self.ensure_session() {
            session.step();
        }
        self.timeline.shown = None;
    }

    /// Cancels the run and forgets its frames.
    pub fn reset(&mut self) {
        self.planner.session = None;
        self.planner.session_basis = None;
        self.planner.astar_result = None;
        self.timeline = Timeline {
            speed: self.timeline.speed,
            ..Timeline::default()
        };
    }

    /// Why the current run no longer matches the map or the panel, if it does not.
    pub fn planner_staleness(&self) -> Option<Staleness> {
        self.planner.session.as_ref()?;
        let basis = self.planner.session_basis.as_ref()?;
        if basis.revision != self.doc.revision() && &basis.map != self.doc.map() {
            Some(Staleness::MapChanged)
        } else if self.planner.algorithm == Algorithm::Astar
            || basis.params != self.effective_params()
            || basis.seed != self.planner.seed
        {
            Some(Staleness::SettingsChanged)
        } else {
            None
        }
    }

    /// Whether the current run no longer matches the map or the panel.
    pub fn planner_is_stale(&self) -> bool {
        self.planner_staleness().is_some()
    }

    /// Whether the current run's frames fit the current map's cells (same width and
    /// height), so they can be drawn on it.
    pub fn session_fits_map(&self) -> bool {
        self.planner.session_basis.as_ref().is_some_and(|b| {
            let map = self.doc.map();
            (b.map.width(), b.map.height()) == (map.width(), map.height())
        })
    }

    /// Whether the compare runs planned on another map, parameters or seed than shown now.
    pub fn compare_is_stale(&self) -> bool {
        self.compare.sessions.is_some()
            && self.compare.basis.as_ref().is_none_or(|basis| {
                (basis.revision != self.doc.revision() && &basis.map != self.doc.map())
                    || basis.params != self.planner.params
                    || basis.seed != self.planner.seed
            })
    }

    /// Starts ACO and DIACO side by side with the same seed, ants and iterations.
    pub fn start_compare(&mut self) {
        let diaco = self.planner.params.clone();
        let mut aco = diaco.clone();
        aco.switches = crate::plan::params::Switches::NONE;
        let mut sessions = [self.new_session(aco), self.new_session(diaco.clone())];
        for session in &mut sessions {
            session.run();
        }
        self.compare.sessions = Some(sessions);
        self.compare.basis = Some(RunBasis {
            revision: self.doc.revision(),
            map: self.doc.map().clone(),
            params: diaco,
            seed: self.planner.seed,
        });
        self.timeline.shown = None;
    }

    /// Starts the statistics table: every preset and ablation on seeds 1..=N with the panel's
    /// parameters, on every core, in the background.
    pub fn start_stats(&mut self) {
        let map = self.doc.map().clone();
        let seeds = self.compare.stats_seeds.max(1);
        let mut names = Vec::new();
        let mut params = Vec::new();
        for name in ALGORITHM_NAMES {
            let Ok(switches) = algorithm_switches(name) else {
                continue;
            };
            let mut p = self.planner.params.clone();
            p.switches = switches;
            names.push(name.to_owned());
            params.push(p);
        }
        let optimum = self.optimal_path().map(|p| p.length);
        let progress = Arc::new(BatchProgress::default());
        let (sender, receiver) = std::sync::mpsc::channel();
        let wake = self.wake.clone();
        let worker_progress = progress.clone();
        let iterations = self.planner.params.iterations;
        let spawned = std::thread::Builder::new()
            .name("diaco-stats".to_owned())
            .spawn(move || {
                let on_run = || wake();
                let table = run_batch(&map, &params, seeds, optimum, &worker_progress, &on_run)
                    .map_err(|e| e.to_string())
                    .map(|outcomes| {
                        outcomes.map(|outcomes| {
                            names
                                .into_iter()
                                .zip(outcomes)
                                .map(|(name, runs)| (name, Statistics::of(&runs, iterations)))
                                .collect()
                        })
                    });
                // A cancelled table sends nothing: its job is gone already.
                if let Ok(Some(rows)) = table {
                    let _ = sender.send(Ok(rows));
                } else if let Err(error) = table {
                    let _ = sender.send(Err(error));
                }
                wake();
            });
        if spawned.is_err() {
            self.fail("Could not start the statistics thread");
            return;
        }
        self.compare.stats = Some(StatsJob {
            progress,
            receiver,
            result: None,
        });
    }

    /// Takes in news from every background worker; returns whether anything changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        if let Some(session) = &mut self.planner.session {
            changed |= session.poll();
            if session.state == SessionState::Finished && !self.planner.end_told {
                self.planner.end_told = true;
                self.report_finished_run();
            }
        }
        if let Some(sessions) = &mut self.compare.sessions {
            for session in sessions {
                changed |= session.poll();
            }
        }
        if let Some(job) = &mut self.compare.stats {
            changed |= job.poll();
        }
        let simulating = self.robot.simulating();
        changed |= self.robot.poll();
        changed |= self.poll_frame_export();
        if simulating
            && let Some(summary) = self.robot.simulation.as_ref().and_then(|s| s.summary())
        {
            let text = format!(
                "Simulation ended ({:?}) after {:.1} s",
                summary.status, summary.sim_time_s
            );
            self.inform(text);
        }
        changed
    }

    /// Whether the statistics table is still being computed.
    pub fn stats_running(&self) -> bool {
        self.compare
            .stats
            .as_ref()
            .is_some_and(|job| job.result.is_none())
    }

    /// Whether a planner run (alone or in the compare view) is iterating.
    pub fn planners_running(&self) -> bool {
        self.planner
            .session
            .as_ref()
            .is_some_and(PlannerSession::is_running)
            || self
                .compare
                .sessions
                .as_ref()
                .is_some_and(|s| s.iter().any(PlannerSession::is_running))
    }

    /// Whether any background work is going on (the UI keeps repainting meanwhile).
    pub fn is_busy(&self) -> bool {
        self.planners_running()
            || self.stats_running()
            || self.robot.checking()
            || self.robot.simulating()
    }

    /// The frame the timeline shows in the planner view.
    pub fn shown_frame(&self) -> Option<&Frame> {
        if !self.session_fits_map() {
            return None;
        }
        let session = self.planner.session.as_ref()?;
        let k = self.timeline.current(session.frames.len())?;
        session.frames.get(k - 1)
    }

    /// Moves the timeline by `delta` iterations; stepping past the newest frame of a paused
    /// run asks the planner for one more iteration.
    pub fn scrub(&mut self, delta: isize) {
        let available = self.frames_available();
        let Some(current) = self.timeline.current(available) else {
            if delta > 0 {
                self.step();
            }
            return;
        };
        let target = current as isize + delta;
        if target > available as isize {
            if self.compare.sessions.is_none() {
                self.step();
            }
            return;
        }
        self.timeline.shown = Some(target.max(1) as usize);
    }

    /// How many frames the timeline can show (the shorter run in the compare view).
    pub fn frames_available(&self) -> usize {
        match (&self.compare.sessions, &self.planner.session) {
            (Some(sessions), _) => sessions.iter().map(|s| s.frames.len()).min().unwrap_or(0),
            (None, Some(session)) => session.frames.len(),
            (None, None) => 0,
        }
    }

    /// Advances playback by `dt_s` seconds.
    pub fn advance_playback(&mut self, dt_s: f64) {
        if !self.timeline.playing {
            return;
        }
        let available = self.frames_available();
        self.timeline.accumulated_s += dt_s;
        let period = 1.0 / self.timeline.speed.max(0.1);
        while self.timeline.accumulated_s >= period {
            self.timeline.accumulated_s -= period;
            let next = self.timeline.current(available).map_or(1, |k| k + 1);
            if next > available {
                self.timeline.playing = false;
                self.timeline.shown = None;
                break;
            }
            self.timeline.shown = Some(next);
        }
    }

    /// Space: pauses a running planner; runs anew when there is no run or it is stale; else
    /// plays the timeline back (from the start when it stands at the newest frame).
    /// `in_compare` says whether the compare view is shown (its runs are the ones to start).
    pub fn toggle_play(&mut self, in_compare: bool) {
        if self.planners_running() {
            self.pause();
            if let Some(sessions) = &mut self.compare.sessions {
                sessions.iter_mut().for_each(PlannerSession::pause);
            }
            return;
        }
        if self.timeline.playing {
            self.timeline.playing = false;
            return;
        }
        let available = self.frames_available();
        if in_compare && (self.compare.sessions.is_none() || self.compare_is_stale()) {
            self.start_compare();
            return;
        }
        if !in_compare && (available == 0 || self.planner_is_stale()) {
            self.run();
            return;
        }
        if self.timeline.current(available) == Some(available) {
            self.timeline.shown = Some(1);
        }
        self.timeline.playing = true;
    }

    // ----- exports ------------------------------------------------------------------------

    /// The best path of the current run (or the A* path), with its provenance.
    pub fn result_path(&self) -> Option<(GridPath, PathProvenance)> {
        if self.planner.algorithm == Algorithm::Astar {
            let (_, path) = self.planner.astar_result.as_ref()?;
            return Some((
                path.clone()?,
                PathProvenance {
                    algorithm: "astar".to_owned(),
                    parameters: serde_json::json!({ "allow_corner_cutting": self.planner.params.allow_corner_cutting }),
                    seed: None,
                },
            ));
        }
        let frame = self.planner.session.as_ref()?.frames.last()?;
        let params = self.effective_params();
        Some((
            Some(GridPath::from_cells(frame.best_so_far.clone()))
                .filter(|p| !p.cells.is_empty())?,
            PathProvenance {
                algorithm: match self.planner.algorithm {
                    Algorithm::Aco => "aco",
                    _ => "diaco",
                }
                .to_owned(),
                parameters: serde_json::to_value(&params).unwrap_or_default(),
                seed: Some(self.planner.seed),
            },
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
        let optimal_length = self.optimal_path().map(|p| p.length);
        let run = RunFile {
            algorithm: match self.planner.algorithm {
                Algorithm::Aco => "aco",
                _ => "diaco",
            }
            .to_owned(),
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
        let Some(session) = &self.planner.session else {
            self.fail("No run to export yet");
            return;
        };
        let mut csv = String::from("iteration,best,mean,worst,successes,best_so_far\n");
        let cell = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        for frame in &session.frames {
            let r = &frame.record;
            csv.push_str(&format!(
                "{},{},{},{},{},{}\n",
                r.iteration,
                cell(r.best),
                cell(r.mean),
                cell(r.worst),
                r.successes,
                cell(r.best_so_far)
            ));
        }
        let suggested = PathBuf::from(format!("{}-convergence.csv", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportConvergence, &suggested) else {
            return;
        };
        let result = write_atomic(&out, csv.as_bytes()).map_err(|e| FileError::io(&out, &e));
        self.report_write(&out, result);
    }

    /// Exports a PNG of the map view with the layers switched on.
    pub fn export_image(&mut self, image: &image::RgbaImage) {
        let suggested = PathBuf::from(format!("{}.png", self.doc.map().name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportImage, &suggested) else {
            return;
        };
        let mut bytes = Vec::new();
        let result = image
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .map_err(|e| FileError::whole(&out, e.to_string()))
            .and_then(|()| write_atomic(&out, &bytes).map_err(|e| FileError::io(&out, &e)));
        self.report_write(&out, result);
    }

    pub(super) fn report_write(&mut self, out: &Path, result: Result<(), FileError>) {
        match result {
            Ok(()) => self.inform(format!("Wrote {}", out.display())),
            Err(error) => self.fail(format!("Could not write: {error}")),
        }
    }

    /// Whether the planner session failed, and why.
    pub fn planner_failure(&self) -> Option<&str> {
        match &self.planner.session.as_ref()?.state {
            SessionState::Failed(message) => Some(message),
            _ => None,
        }
    }
}
