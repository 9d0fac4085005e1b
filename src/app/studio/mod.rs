//! The app's state and every action on it, without drawing: the UI files call these, and the
//! tests drive them directly or through the UI.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::app::dialogs::{DialogPurpose, DialogRequest, FileDialogs};
use crate::app::editor::document::MapDocument;
use crate::app::editor::{Pending, TerrainPen, Tool};
use crate::app::job::Wake;
use crate::app::planning::session::{PlannerSession, SessionState};
use crate::app::planning::{
    Algorithm, CompareState, Comparison, PlannerState, RunBasis, Staleness, StatsJob, Timeline,
};
use crate::app::robot::RobotState;
use crate::map::{Cell, GridMap, MoveRule};
use crate::plan::GridPath;
use crate::plan::params::Parameters;
use crate::render::layers::LayerSet;
use robot::FootprintKey;

mod editing;
mod exports;
mod files;
mod planning;
mod robot;
mod teaching;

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

/// The whole state of DIACO Studio.
pub struct Studio {
    /// The map being edited.
    pub doc: MapDocument,
    /// The chosen tool.
    pub tool: Tool,
    /// Brush radius in cells (0 = one cell).
    pub brush: usize,
    /// What the Terrain tool paints.
    pub terrain_pen: TerrainPen,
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
    /// Whether the compare view is on screen: the timeline then steps and plays its runs,
    /// otherwise the planner panel's run (the window sets it each frame from the tab).
    pub compare_on_screen: bool,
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
    /// A native dialog open on a worker thread (see [`FileDialogs::for_worker`]).
    pub(super) native_dialog: Option<files::NativeDialog>,
    /// The folder the in-app dialog starts in (the last one a file was chosen in).
    pub dialog_dir: Option<PathBuf>,
    /// Wakes the UI when a background worker has news.
    pub wake: Wake,
    /// Set once the user agreed to quit without saving.
    pub quit_confirmed: bool,
    /// The A* optimum, with the revision and move rule it was computed for.
    optimal: Option<(u64, MoveRule, Option<GridPath>)>,
    /// The robot's footprint band of the map ([`Studio::footprint_band`]), with what it was
    /// computed for.
    footprint_band: Option<(FootprintKey, Arc<Vec<u8>>)>,
}

/// What the status bar says when the user cancels a file dialog.
pub const NO_FILE_CHOSEN: &str = "No file chosen";

impl Studio {
    /// A studio on `map` with the given dialogs; `wake` asks the UI to repaint.
    pub fn new(map: GridMap, dialogs: Box<dyn FileDialogs>, wake: Wake) -> Self {
        Self {
            doc: MapDocument::new(map),
            tool: Tool::default(),
            brush: 0,
            terrain_pen: TerrainPen::default(),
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
            compare_on_screen: false,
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
            native_dialog: None,
            dialog_dir: None,
            wake,
            quit_confirmed: false,
            optimal: None,
            footprint_band: None,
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
        // Earlier comparisons still running keep streaming in their frames.
        let compare = &mut self.compare;
        for comparison in compare.current.iter_mut().chain(&mut compare.earlier) {
            for session in &mut comparison.sessions {
                changed |= session.poll();
            }
        }
        if let Some(job) = &mut self.compare.stats {
            changed |= job.poll();
        }
        self.follow_ant_trace();
        changed |= self.compare.ant_view.poll();
        let simulating = self.robot.simulating();
        changed |= self.robot.poll();
        changed |= self.poll_frame_export();
        changed |= self.poll_recording_export();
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
                .sessions()
                .is_some_and(|s| s.iter().any(PlannerSession::is_running))
    }

    /// Whether any background work is going on (the UI keeps repainting meanwhile).
    pub fn is_busy(&self) -> bool {
        self.planners_running()
            || self.stats_running()
            || self.compare.ant_view.tracing()
            || self.robot.checking()
            || self.robot.simulating()
    }
}
