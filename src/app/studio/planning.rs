//! Planning: the A* optimum, the planner session (run, pause, step, reset), the compare view,
//! the statistics table, staleness and the iteration timeline.

use std::sync::Arc;

use crate::app::planning::session::{PlannerSession, Snapshot};
use crate::app::teaching::LowerView;
use crate::app::teaching::ant_replay::{AntMode, TraceRequest};
use crate::plan::GridPath;
use crate::plan::astar::astar;
use crate::plan::batch::{BatchProgress, run_batch};
use crate::plan::colony::Colony;
use crate::plan::metrics::Statistics;
use crate::plan::params::{
    ALGORITHM_NAMES, Parameters, Switch, Switches, algorithm_switches, configuration_name,
    switches_name,
};

use super::*;
use crate::app::job::Job;
use crate::app::planning::run_report::{RunReport, run_report};

impl Studio {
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

    /// The cost of the A* optimum on the current map (its length on a map without terrain
    /// costs): what every colony result is measured against.
    pub fn optimal_cost(&mut self) -> Option<f64> {
        let cells = self.optimal_path()?.cells.clone();
        Some(self.doc.map().path_cost(&cells))
    }

    /// The parameters the chosen algorithm runs with (ACO forces every switch off).
    pub fn effective_params(&self) -> Parameters {
        let mut params = self.planner.params.clone();
        if self.planner.algorithm == Algorithm::Aco {
            params.switches = Switches::NONE;
        }
        params
    }

    fn new_session(&self, params: Parameters) -> PlannerSession {
        PlannerSession::start(
            self.doc.map().clone(),
            params,
            self.planner.seed,
            self.wake.clone(),
        )
    }

    /// Starts (or resumes) planning: A* at once, ACO/DIACO in the background.
    pub fn run(&mut self) {
        if self.planner.algorithm == Algorithm::Astar {
            let path = self.optimal_path().cloned();
            match &path {
                Some(p) if self.doc.map().has_costs() => {
                    let cost = p.cost(self.doc.map());
                    self.inform(format!("A*: length {:.4}, cost {cost:.4}", p.length));
                }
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

    /// The parameters pane `pane` (0 left, 1 right) runs: the panel's with the pane's
    /// switches and classic heuristic.
    pub fn pane_params(&self, pane: usize) -> Parameters {
        self.compare.panes[pane.min(1)].params(&self.planner.params)
    }

    /// Whether the shown comparison planned on another map, parameters or seed than the
    /// panel and the pane selectors say now.
    pub fn compare_is_stale(&self) -> bool {
        self.compare.current.as_ref().is_some_and(|comparison| {
            let basis = &comparison.basis;
            (basis.revision != self.doc.revision() && &basis.map != self.doc.map())
                || basis.params != self.pane_params(0)
                || comparison.right_params != self.pane_params(1)
                || basis.seed != self.planner.seed
        })
    }

    /// Starts the two panes' configurations side by side with the same seed, ants and
    /// iterations; the comparison shown so far goes to the list of earlier ones.
    pub fn start_compare(&mut self) {
        if self.compare.lower == LowerView::Statistics {
            self.compare.show_below(LowerView::Convergence);
        }
        let [left, right] = [0, 1].map(|pane| self.pane_params(pane));
        let names = [&left, &right].map(configuration_name);
        let mut sessions = [
            self.new_session(left.clone()),
            self.new_session(right.clone()),
        ];
        for session in &mut sessions {
            session.run();
        }
        if let Some(shown) = self.compare.sessions_mut() {
            shown.iter_mut().for_each(PlannerSession::pause);
        }
        self.compare.show_new(Comparison {
            sessions,
            names,
            basis: RunBasis {
                revision: self.doc.revision(),
                map: self.doc.map().clone(),
                params: left,
                seed: self.planner.seed,
            },
            right_params: right,
        });
        self.timeline.shown = None;
    }

    /// Keeps the ant-by-ant view's trace on the chosen pane's ant of the shown iteration:
    /// when the pane, the ant or the iteration changed, replays that run up to the iteration
    /// in the background and traces the ant (one trace at a time).
    pub fn follow_ant_trace(&mut self) {
        let view = &self.compare.ant_view;
        // One trace at a time: while a run streams in iterations, the next trace starts when
        // the last one is done, not once per new iteration.
        if !view.open || view.tracing() {
            return;
        }
        let Some(comparison) = &self.compare.current else {
            return;
        };
        let pane = view.pane.min(1);
        let available = self.snapshots_available();
        let Some(iteration) = self.timeline.current(available) else {
            return;
        };
        let whole = view.mode == AntMode::WholeIteration;
        let request = TraceRequest {
            session: comparison.sessions[pane].id,
            iteration,
            ant: if whole { 0 } else { view.ant.max(1) },
        };
        if view.request == Some(request) {
            return;
        }
        let map = comparison.basis.map.clone();
        let params = if pane == 0 {
            comparison.basis.params.clone()
        } else {
            comparison.right_params.clone()
        };
        let seed = comparison.basis.seed;
        let started = if whole {
            Job::spawn("iteration-play", self.wake.clone(), move |reporter| {
                let play = Colony::new(&map, params)
                    .map(|colony| colony.play_iteration(seed, request.iteration))
                    .map_err(|e| e.to_string());
                reporter.send(play);
            })
            .map(|job| self.compare.ant_view.begin_play(request, job))
        } else {
            Job::spawn("ant-trace", self.wake.clone(), move |reporter| {
                let trace = Colony::new(&map, params)
                    .map(|colony| colony.trace_ant(seed, request.iteration, request.ant))
                    .map_err(|e| e.to_string());
                reporter.send(trace);
            })
            .map(|job| self.compare.ant_view.begin(request, job))
        };
        if let Err(error) = started {
            self.fail(error);
        }
    }

    /// Shows the earlier comparison at `index` of the list, pausing the one shown so far.
    pub fn show_earlier_comparison(&mut self, index: usize) {
        if let Some(shown) = self.compare.sessions_mut() {
            shown.iter_mut().for_each(PlannerSession::pause);
        }
        self.compare.show_earlier(index);
        self.timeline.shown = None;
    }

    /// Starts the statistics table: every preset and ablation, and classic ACO plus each of the
    /// paper's switches, on seeds 1..=N with the panel's parameters, on every core, in the
    /// background.
    pub fn start_stats(&mut self) {
        self.compare.show_below(LowerView::Statistics);
        let map = self.doc.map().clone();
        let seeds = self.compare.stats_seeds.max(1);
        let mut names = Vec::new();
        let mut params = Vec::new();
        // Every preset and ablation ("DIACO minus one"), then classic ACO with one of the
        // paper's switches on ("ACO plus one").
        let named = ALGORITHM_NAMES
            .iter()
            .filter_map(|name| algorithm_switches(name).ok());
        let plus_one = Switch::PAPER.map(|switch| Switches::only(&[switch]));
        for switches in named.chain(plus_one) {
            let p = Parameters {
                switches,
                ..self.planner.params.clone()
            };
            names.push(switches_name(&switches));
            params.push(p);
        }
        let optimum = self.optimal_cost();
        let progress = Arc::new(BatchProgress::default());
        let worker_progress = progress.clone();
        let wake = self.wake.clone();
        let iterations = self.planner.params.iterations;
        let job = Job::spawn_with_flag(
            "stats",
            self.wake.clone(),
            progress.cancel.clone(),
            move |reporter| {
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
                match table {
                    Ok(Some(rows)) => {
                        reporter.send(Ok(rows));
                    }
                    Ok(None) => {}
                    Err(error) => {
                        reporter.send(Err(error));
                    }
                }
            },
        );
        match job {
            Ok(job) => {
                self.compare.stats = Some(StatsJob {
                    progress,
                    job: Some(job),
                    result: None,
                });
            }
            Err(error) => self.fail(error),
        }
    }

    /// The frame the timeline shows in the planner view.
    pub fn shown_snapshot(&self) -> Option<&Snapshot> {
        if !self.session_fits_map() {
            return None;
        }
        let session = self.planner.session.as_ref()?;
        let k = self.timeline.current(session.snapshots.len())?;
        session.snapshots.get(k - 1)
    }

    /// Moves the timeline by `delta` iterations; stepping past the newest frame of a paused
    /// run asks the planner for one more iteration.
    pub fn scrub(&mut self, delta: isize) {
        let available = self.snapshots_available();
        let Some(current) = self.timeline.current(available) else {
            if delta > 0 {
                self.step();
            }
            return;
        };
        let target = current as isize + delta;
        if target > available as isize {
            if !self.compare_on_screen {
                self.step();
            }
            return;
        }
        self.timeline.shown = Some(target.max(1) as usize);
    }

    /// How many frames the timeline can show: the planner's run, or in the compare view the
    /// shorter of its runs.
    pub fn snapshots_available(&self) -> usize {
        if self.compare_on_screen {
            self.compare.sessions().map_or(0, |sessions| {
                sessions
                    .iter()
                    .map(|s| s.snapshots.len())
                    .min()
                    .unwrap_or(0)
            })
        } else {
            self.planner
                .session
                .as_ref()
                .map_or(0, |s| s.snapshots.len())
        }
    }

    /// Advances playback by `dt_s` seconds.
    pub fn advance_playback(&mut self, dt_s: f64) {
        if !self.timeline.playing {
            return;
        }
        let available = self.snapshots_available();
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
    /// plays the timeline back (from the start when it stands at the newest frame). In the
    /// compare view its runs are the ones to start.
    pub fn toggle_play(&mut self) {
        let in_compare = self.compare_on_screen;
        if self.planners_running() {
            self.pause();
            if let Some(sessions) = self.compare.sessions_mut() {
                sessions.iter_mut().for_each(PlannerSession::pause);
            }
            return;
        }
        if self.timeline.playing {
            self.timeline.playing = false;
            return;
        }
        let available = self.snapshots_available();
        if in_compare && (self.compare.current.is_none() || self.compare_is_stale()) {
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

    /// The numbers and the notice of the current run, for the planner panel.
    pub fn run_report(&mut self) -> RunReport {
        let optimum = self.optimal_cost();
        run_report(
            &self.planner,
            self.doc.map(),
            self.doc.revision(),
            self.planner_staleness(),
            optimum,
        )
    }

    /// Takes in the planner panel's run; tells how it ended, once.
    pub(super) fn poll_planner_run(&mut self) -> bool {
        let Some(session) = &mut self.planner.session else {
            return false;
        };
        let changed = session.poll();
        if session.state == SessionState::Finished && !self.planner.end_told {
            self.planner.end_told = true;
            self.report_finished_run();
        }
        changed
    }

    /// Whether the planner panel's run is running.
    pub(super) fn planner_run_running(&self) -> bool {
        (self.planner.session.as_ref()).is_some_and(PlannerSession::is_running)
    }

    /// Takes in the compare view's runs, earlier ones too: they keep streaming in their
    /// frames.
    pub(super) fn poll_comparisons(&mut self) -> bool {
        let compare = &mut self.compare;
        let sessions = compare.current.iter_mut().chain(&mut compare.earlier);
        sessions
            .flat_map(|comparison| &mut comparison.sessions)
            .fold(false, |changed, session| session.poll() | changed)
    }

    /// Whether a run of the compare view is running, the shown comparison's or an earlier
    /// one's (the same runs [`Self::poll_comparisons`] takes in).
    pub(super) fn comparisons_running(&self) -> bool {
        let compare = &self.compare;
        let mut comparisons = compare.current.iter().chain(&compare.earlier);
        comparisons.any(|comparison| comparison.sessions.iter().any(PlannerSession::is_running))
    }

    /// Starts the ant-by-ant view's next trace if it wants one, and takes in the running one.
    pub(super) fn poll_ant_trace(&mut self) -> bool {
        self.follow_ant_trace();
        self.compare.ant_view.poll()
    }

    /// Tells in the status bar how the run that just finished ended.
    pub(super) fn report_finished_run(&mut self) {
        let report = self.run_report();
        let name = self.planner.algorithm.label();
        match (report.best, report.notice) {
            (Some(best), _) => {
                let gap = report
                    .gap_pct
                    .map_or_else(String::new, |g| format!(", {g:.2} % over A*"));
                let found = report
                    .found_in
                    .map_or_else(String::new, |k| format!(", found in iteration {k}"));
                let what = if self.doc.map().has_costs() {
                    "cost"
                } else {
                    "length"
                };
                self.inform(format!(
                    "{name} finished: best {what} {best:.3}{gap}{found}"
                ));
            }
            (None, Some(notice)) => self.fail(notice.text),
            (None, None) => {}
        }
    }
}
