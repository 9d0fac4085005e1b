//! The planner panel's data: the chosen planner and its parameters, a run in the background
//! ([`session`]), what a run planned on and whether it is stale, its report, and the iteration
//! timeline. Imports no studio.

pub mod run_report;
pub mod session;

use crate::app::planning::session::PlannerSession;
use crate::map::GridMap;
use crate::plan::GridPath;
use crate::plan::params::Parameters;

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
