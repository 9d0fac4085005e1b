//! The Compare & teach tab's data: what each pane runs, the comparisons (the current one and
//! those kept), the panel under the maps, the statistics table, the ant-by-ant view
//! ([`ant_replay`]), lesson files ([`lesson`]), the paper's example ([`paper`]) and how a switch
//! is labelled ([`switch_labels`]). Imports no studio.

pub mod ant_replay;
pub mod lesson;
pub mod paper;
pub mod switch_labels;

use std::sync::Arc;

use crate::app::planning::RunBasis;

use crate::app::job::Job;
use crate::app::planning::session::PlannerSession;
use crate::map::Cell;
use crate::plan::batch::BatchProgress;
use crate::plan::metrics::Statistics;
use crate::plan::params::{
    HeuristicKind, Parameters, Switches, algorithm_switches, configuration_name,
};
use ant_replay::AntView;

/// What one compare pane runs, beside the panel's ants, iterations and constants: a switch set
/// and the heuristic classic ACO uses while the `heuristic` switch is off.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaneConfig {
    /// Which improvements are on.
    pub switches: Switches,
    /// The heuristic while `heuristic` is off (`goal` is the MATLAB-style baseline).
    pub aco_heuristic: HeuristicKind,
}

impl PaneConfig {
    /// The configuration of the named preset or ablation, with the paper's `η = 1/d_ij`.
    pub fn named(name: &str) -> Option<Self> {
        Some(Self {
            switches: algorithm_switches(name).ok()?,
            aco_heuristic: HeuristicKind::Step,
        })
    }

    /// The MATLAB-style baseline: classic ACO with `η = 1/d_jG`.
    pub const MATLAB_BASELINE: Self = Self {
        switches: Switches::NONE,
        aco_heuristic: HeuristicKind::Goal,
    };

    /// `base` (the panel's parameters) running this configuration.
    pub fn params(&self, base: &Parameters) -> Parameters {
        Parameters {
            switches: self.switches,
            aco_heuristic: self.aco_heuristic,
            ..base.clone()
        }
    }

    /// The name of what this pane runs (see [`configuration_name`]).
    pub fn name(&self) -> String {
        configuration_name(&self.params(&Parameters::default()))
    }
}

/// What the panel under the compare view's maps shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LowerView {
    /// The convergence plots (and the paper's card).
    #[default]
    Convergence,
    /// The statistics table or the ablation chart.
    Statistics,
    /// One ant move by move, or the whole iteration played.
    AntByAnt,
    /// The probed cell's τ over the iterations.
    CellProbe,
}

impl LowerView {
    /// Every view, in the panel's tab order.
    pub const ALL: [LowerView; 4] = [
        LowerView::Convergence,
        LowerView::Statistics,
        LowerView::AntByAnt,
        LowerView::CellProbe,
    ];

    /// The tab's label.
    pub fn label(self) -> &'static str {
        match self {
            LowerView::Convergence => "Convergence",
            LowerView::Statistics => "Statistics",
            LowerView::AntByAnt => "Ant by ant",
            LowerView::CellProbe => "Cell probe",
        }
    }
}

/// One comparison: two configurations on the same map and seed, run side by side.
#[derive(Debug)]
pub struct Comparison {
    /// The two panes' runs, left and right.
    pub sessions: [PlannerSession; 2],
    /// What each pane runs, by name.
    pub names: [String; 2],
    /// The map, revision and seed they planned on (`params` is the left pane's).
    pub basis: RunBasis,
    /// The right pane's parameters.
    pub right_params: Parameters,
}

impl Comparison {
    /// `left vs right, seed S`: how the list of comparisons names it.
    pub fn title(&self) -> String {
        format!(
            "{} vs {} · seed {}",
            self.names[0], self.names[1], self.basis.seed
        )
    }
}

/// At most this many earlier comparisons are kept (each holds two runs' frames).
pub const EARLIER_COMPARISONS: usize = 8;

/// The compare view: any two configurations on the same map and seed.
#[derive(Debug)]
pub struct CompareState {
    /// What the next Compare runs in the left and the right pane.
    pub panes: [PaneConfig; 2],
    /// The comparison shown.
    pub current: Option<Comparison>,
    /// Earlier comparisons, newest first, kept so a lecture can go back to them.
    pub earlier: Vec<Comparison>,
    /// Whether both heat maps share one colour scale (the union of their ranges).
    pub shared_scale: bool,
    /// How many seeds the statistics table runs.
    pub stats_seeds: u64,
    /// The statistics table being computed or shown.
    pub stats: Option<StatsJob>,
    /// Whether the statistics show as the ablation chart rather than the table.
    pub stats_as_chart: bool,
    /// What the panel under the maps (beside them while presenting) shows: one view in the
    /// whole panel, so nothing floats over the maps. Compare shows the plots, Run statistics
    /// the statistics.
    pub lower: LowerView,
    /// Whether the maps show τ before the shown iteration's update (what its ants walked on)
    /// rather than after it.
    pub tau_before_update: bool,
    /// Whether the card of the paper's §5.1 figures shows beside the convergence plot.
    pub paper_card: bool,
    /// Whether the cell probe plots τ on a log axis.
    pub probe_log_scale: bool,
    /// One ant of the shown iteration, move by move.
    pub ant_view: AntView,
    /// The cell whose τ over the iterations the cell probe plots.
    pub probe: Option<Cell>,
    /// Presentation mode: large fonts, the side panel hidden, the maps refitted.
    pub presentation: bool,
}

impl Default for CompareState {
    fn default() -> Self {
        Self {
            panes: [
                PaneConfig::named("aco").unwrap_or(PaneConfig::MATLAB_BASELINE),
                PaneConfig {
                    switches: Parameters::default().switches,
                    aco_heuristic: HeuristicKind::Step,
                },
            ],
            current: None,
            earlier: Vec::new(),
            shared_scale: true,
            stats_seeds: 20,
            stats: None,
            stats_as_chart: false,
            lower: LowerView::Convergence,
            tau_before_update: false,
            paper_card: false,
            probe_log_scale: false,
            ant_view: AntView::default(),
            probe: None,
            presentation: false,
        }
    }
}

impl CompareState {
    /// Shows `view` in the panel under the maps (the ant-by-ant view traces while shown).
    pub fn show_below(&mut self, view: LowerView) {
        self.lower = view;
        self.ant_view.open = view == LowerView::AntByAnt;
        if view != LowerView::AntByAnt {
            self.ant_view.playing = false;
        }
    }

    /// The shown comparison's two runs.
    pub fn sessions(&self) -> Option<&[PlannerSession; 2]> {
        self.current.as_ref().map(|c| &c.sessions)
    }

    /// The shown comparison's two runs, to poll or pause.
    pub fn sessions_mut(&mut self) -> Option<&mut [PlannerSession; 2]> {
        self.current.as_mut().map(|c| &mut c.sessions)
    }

    /// Shows `comparison`, keeping the one shown so far at the head of the earlier ones.
    pub fn show_new(&mut self, comparison: Comparison) {
        if let Some(previous) = self.current.replace(comparison) {
            self.earlier.insert(0, previous);
            self.earlier.truncate(EARLIER_COMPARISONS);
        }
    }

    /// Shows the earlier comparison at `index` (in [`CompareState::earlier`]); the one shown
    /// so far takes its place in the list.
    pub fn show_earlier(&mut self, index: usize) {
        if index >= self.earlier.len() {
            return;
        }
        let chosen = self.earlier.remove(index);
        if let Some(previous) = self.current.replace(chosen) {
            self.earlier.insert(index, previous);
        }
    }

    /// Forgets every comparison (a new map was opened).
    pub fn forget_runs(&mut self) {
        self.current = None;
        self.earlier.clear();
    }
}

/// One row of the statistics table: an algorithm and its statistics over the seeds.
pub type StatsRow = (String, Statistics);

/// The multi-seed statistics of every preset and ablation, computed in the background.
#[derive(Debug)]
pub struct StatsJob {
    /// Runs done, runs in all, and the cancel flag (the job's own: dropping the job skips the
    /// runs not yet started).
    pub progress: Arc<BatchProgress>,
    /// The worker; it sends the table once, or nothing when cancelled (`None`: a table read
    /// from a lesson).
    pub job: Option<Job<Result<Vec<StatsRow>, String>>>,
    /// The finished table, or why it failed.
    pub result: Option<Result<Vec<StatsRow>, String>>,
}

impl StatsJob {
    /// A finished table (a lesson's), with no worker.
    pub fn finished(rows: Vec<StatsRow>) -> Self {
        Self {
            progress: Arc::new(BatchProgress::default()),
            job: None,
            result: Some(Ok(rows)),
        }
    }

    /// Takes in the result if it came, or says the worker stopped without one (it panicked):
    /// a table never stays "running" for ever. Returns whether anything changed.
    pub fn poll(&mut self) -> bool {
        let Some(job) = &mut self.job else {
            return false;
        };
        match job.drain().pop() {
            Some(result) => {
                self.result = Some(result);
                true
            }
            None if job.has_ended() && self.result.is_none() => {
                self.result = Some(Err("the statistics thread stopped".to_owned()));
                true
            }
            None => false,
        }
    }
}
