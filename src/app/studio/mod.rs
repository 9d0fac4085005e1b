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
use crate::app::planning::{Algorithm, PlannerState, RunBasis, Staleness, Timeline};
use crate::app::robot::RobotState;
use crate::app::teaching::{CompareState, Comparison, StatsJob};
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

/// One kind of background work of the studio: how a frame takes in its news (returning
/// whether anything shown changed) and whether it is running. Each feature's module of the
/// studio starts its jobs and owns these two functions.
struct StudioJob {
    poll: fn(&mut Studio) -> bool,
    running: fn(&Studio) -> bool,
}

/// Every background job of the studio, in the order a frame polls them: [`Studio::poll`] and
/// [`Studio::is_busy`] go through this list, so a new job is a row here.
const JOBS: [StudioJob; 7] = [
    // The planner panel's run, with its message when it ends (planning.rs).
    StudioJob {
        poll: Studio::poll_planner_run,
        running: Studio::planner_run_running,
    },
    // The compare view's runs; earlier ones still running keep streaming in their frames.
    StudioJob {
        poll: Studio::poll_comparisons,
        running: Studio::comparisons_running,
    },
    // The statistics table.
    StudioJob {
        poll: |s| s.compare.stats.as_mut().is_some_and(StatsJob::poll),
        running: Studio::stats_running,
    },
    // The ant-by-ant view's trace, started when the view shows another ant (planning.rs).
    StudioJob {
        poll: Studio::poll_ant_trace,
        running: |s| s.compare.ant_view.tracing(),
    },
    // The gait check and the simulation, with a message when it ends (robot.rs).
    StudioJob {
        poll: Studio::poll_walk,
        running: |s| s.robot.checking() || s.robot.simulating(),
    },
    // The Robot tab's PNG frames (robot.rs).
    StudioJob {
        poll: Studio::poll_frame_export,
        running: |s| s.robot.frame_export.is_some(),
    },
    // The MCAP recording (robot.rs).
    StudioJob {
        poll: Studio::poll_recording_export,
        running: |s| s.robot.recording_export.is_some(),
    },
];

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

    /// Takes in what every background job of [`JOBS`] sent since the last frame; returns
    /// whether anything shown changed.
    pub fn poll(&mut self) -> bool {
        JOBS.iter()
            .fold(false, |changed, job| (job.poll)(self) | changed)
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
        self.planner_run_running() || self.comparisons_running()
    }

    /// Whether any background job of [`JOBS`] is running (the UI keeps repainting meanwhile).
    pub fn is_busy(&self) -> bool {
        JOBS.iter().any(|job| (job.running)(self))
    }
}
