//! What the planner panel and the status bar say about a run: the best length, its gap to the
//! A* optimum, the iteration that found it, and a notice (running, stale, failed, or no ant
//! reached the goal — with what to try).

use super::session::SessionState;
use super::{Algorithm, PlannerState, Staleness};
use crate::map::{GridMap, path_length};
use crate::plan::metrics::gap_pct;
use crate::plan::params::Switch;

/// How a notice is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoticeKind {
    /// Plain information.
    Info,
    /// Something the user should look at (a stale run, no path found).
    Warning,
    /// The run failed.
    Error,
}

/// A line under the run's numbers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    /// The text.
    pub text: String,
    /// How it is drawn.
    pub kind: NoticeKind,
}

/// The numbers of the current run (A*'s result when A* is chosen).
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// The cost of the best path found (its length on a map without terrain costs): what the
    /// planners minimise, in cells.
    pub best: Option<f64>,
    /// The length of that path, in cells.
    pub best_length: Option<f64>,
    /// How much costlier than the A* optimum it is, in per cent.
    pub gap_pct: Option<f64>,
    /// The iteration (1-based) that first found the best length.
    pub found_in: Option<usize>,
    /// What to tell about the run.
    pub notice: Option<Notice>,
}

/// What to try after a run without a path, given the algorithm and its switches.
fn what_to_try(algorithm: Algorithm, backtrack: bool) -> &'static str {
    match (algorithm, backtrack) {
        (Algorithm::Aco, _) => {
            "Try DIACO with the diaco+ switches (the planner panel's diaco+ button: backtracking, obstacle-aware distances and the progress heuristic), or more iterations."
        }
        (_, false) => {
            "Try the diaco+ switches (the planner panel's diaco+ button), or at least backtrack (a stuck ant steps back), or more iterations."
        }
        (_, true) => {
            "Try the diaco+ switches (obstacle-aware distances and the progress heuristic guide ants on large maps), more ants or more iterations."
        }
    }
}

fn notice(kind: NoticeKind, text: impl Into<String>) -> Option<Notice> {
    Some(Notice {
        text: text.into(),
        kind,
    })
}

/// The numbers and the notice of the run of `planner` (A*'s result when A* is chosen), given
/// the current map and its revision, how the run is stale and the cost of the A* optimum.
pub fn run_report(
    planner: &PlannerState,
    map: &GridMap,
    revision: u64,
    staleness: Option<Staleness>,
    optimum: Option<f64>,
) -> RunReport {
    if planner.algorithm == Algorithm::Astar {
        let current = planner
            .astar_result
            .as_ref()
            .filter(|(computed_on, _)| *computed_on == revision);
        let path = current.and_then(|(_, p)| p.as_ref());
        let best = path.map(|p| p.cost(map));
        let text = match current {
            None => "Press Run (Space) for the shortest path.",
            Some((_, Some(_))) => "A* finds the shortest path at once.",
            Some((_, None)) => "A*: no path from start to goal.",
        };
        return RunReport {
            best,
            best_length: path.map(|p| p.length),
            gap_pct: best.map(|_| 0.0),
            found_in: None,
            notice: notice(NoticeKind::Info, text),
        };
    }
    let backtrack = planner.params.switches.get(Switch::Backtrack);
    let algorithm = planner.algorithm;
    let Some(session) = &planner.session else {
        return RunReport {
            best: None,
            best_length: None,
            gap_pct: None,
            found_in: None,
            notice: notice(
                NoticeKind::Info,
                "Press Run (Space) to plan, or Step (Right arrow key) for one iteration.",
            ),
        };
    };
    let best = session.snapshots.last().and_then(|f| f.record.best_so_far);
    let best_length = session
        .snapshots
        .last()
        .filter(|f| !f.best_so_far.is_empty())
        .map(|f| path_length(&f.best_so_far));
    let found_in = best.and_then(|best| {
        session
            .snapshots
            .iter()
            .find(|f| f.record.best_so_far == Some(best))
            .map(|f| f.record.iteration)
    });
    // The optimum is the current map's: against an edited map the gap means nothing.
    let map_changed = staleness == Some(Staleness::MapChanged);
    let gap_pct = best
        .zip(optimum.filter(|_| !map_changed))
        .and_then(|(best, optimum)| gap_pct(best, optimum));
    let done = session.snapshots.len();
    let notice = match (&session.state, staleness) {
        (SessionState::Failed(message), _) => notice(NoticeKind::Error, message.clone()),
        (_, Some(staleness)) => notice(NoticeKind::Warning, staleness.text()),
        (SessionState::Finished, None) => match (best, optimum) {
            (None, Some(optimum)) => notice(
                NoticeKind::Warning,
                format!(
                    "{} finished: {}. {}",
                    algorithm.label(),
                    crate::plan::colony::no_ant_arrived(done, optimum, map.has_costs()),
                    what_to_try(algorithm, backtrack)
                ),
            ),
            (None, None) => notice(
                NoticeKind::Warning,
                "No ant reached the goal, and A* finds no path either: the goal cannot be reached.",
            ),
            (Some(_), _) => notice(NoticeKind::Info, format!("Finished {done} iterations.")),
        },
        (SessionState::Running, None) => notice(NoticeKind::Info, "Running… (Space pauses)"),
        (SessionState::Paused, None) => notice(
            NoticeKind::Info,
            "Paused: Run (Space) goes on, Step (Right arrow key) runs one iteration.",
        ),
    };
    RunReport {
        best,
        best_length,
        gap_pct,
        found_in,
        notice,
    }
}
