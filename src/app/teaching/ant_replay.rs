//! The ant-by-ant view's data: which pane's ant of the shown iteration is traced (or the whole
//! iteration played), how far it is shown, the auto-play, and the trace or the played
//! iteration, computed in the background (the run is replayed up to the iteration, which
//! takes a while on a large map). Imports no studio.

use crate::app::job::Job;
use crate::plan::colony::{AntTrace, IterationPlay};

/// What a trace was asked for: the pane's run, the iteration and the ant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceRequest {
    /// The traced run's session id.
    pub session: u64,
    /// The iteration, from 1.
    pub iteration: usize,
    /// The ant, from 1.
    pub ant: usize,
}

/// What the view follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AntMode {
    /// One ant, move by move, with its roulette wheel.
    #[default]
    OneAnt,
    /// Every ant of the iteration move by move, then the update step by step.
    WholeIteration,
}

/// The stages of a played iteration after the ants' moves, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpdateStage {
    /// `(1 − ρ)·τ` on every free cell.
    Evaporation,
    /// The ants that arrived deposit on their paths.
    Deposits,
    /// The deposits spread to the neighbours (DIACO's diffusion).
    Diffusion,
    /// The best/worst update, the τ_min floor and the MAX–MIN bounds.
    GlobalUpdate,
}

impl UpdateStage {
    /// The stages a played iteration shows: those that change something (evaporation and
    /// deposits always).
    pub fn of(play: &IterationPlay) -> Vec<UpdateStage> {
        let mut stages = vec![UpdateStage::Evaporation, UpdateStage::Deposits];
        if play.diffusion.0 > 0 {
            stages.push(UpdateStage::Diffusion);
        }
        if play.global_cells > 0 {
            stages.push(UpdateStage::GlobalUpdate);
        }
        stages
    }

    /// What the stage is called on the map and in the list of stages.
    pub fn name(self) -> &'static str {
        match self {
            UpdateStage::Evaporation => "evaporation",
            UpdateStage::Deposits => "the deposits",
            UpdateStage::Diffusion => "the diffusion",
            UpdateStage::GlobalUpdate => "the global update",
        }
    }

    /// τ after this stage.
    pub fn pheromone(self, play: &IterationPlay) -> &[f64] {
        match self {
            UpdateStage::Evaporation => &play.evaporated,
            UpdateStage::Deposits => &play.deposited,
            UpdateStage::Diffusion => &play.diffused,
            UpdateStage::GlobalUpdate => &play.after,
        }
    }
}

/// Where a played iteration is: `stage` counts the ants' moves, then the update's stages.
/// Stage `s ≤ longest walk` shows every ant after `s` moves; later stages the update.
pub fn update_stage_at(play: &IterationPlay, stage: usize) -> Option<UpdateStage> {
    let walking = play.longest_walk();
    stage
        .checked_sub(walking + 1)
        .and_then(|i| UpdateStage::of(play).get(i).copied())
}

/// The slowest and fastest auto-play, in steps per second.
pub const PLAY_SPEEDS: std::ops::RangeInclusive<f64> = 0.5..=20.0;

/// A trace as the worker sends it.
pub type TraceResult = Result<Option<AntTrace>, String>;
/// A played iteration as the worker sends it.
pub type PlayResult = Result<Option<IterationPlay>, String>;

/// Moves what `job` sent into `slot` (or, when the job stopped without sending, that `what`
/// stopped) and ends the job; returns whether the slot changed.
fn take_news<T>(
    job: &mut Option<Job<Result<T, String>>>,
    slot: &mut Option<Result<T, String>>,
    what: &str,
) -> bool {
    let Some(running) = job else {
        return false;
    };
    let news = match running.drain().pop() {
        Some(news) => news,
        None if running.has_ended() => Err(format!("{what} stopped without a result")),
        None => return false,
    };
    *slot = Some(news);
    *job = None;
    true
}

/// The ant-by-ant view.
#[derive(Debug)]
pub struct AntView {
    /// Whether the view is shown (in the panel under the maps).
    pub open: bool,
    /// One ant or the whole iteration.
    pub mode: AntMode,
    /// The pane whose ant is traced: 0 left, 1 right.
    pub pane: usize,
    /// The ant, from 1.
    pub ant: usize,
    /// How many of its moves are shown (0: the ant stands on S); in the whole-iteration
    /// mode, the stage (see [`update_stage_at`]).
    pub moves_shown: usize,
    /// How many moves to show once the next trace comes (an opened lesson's), instead of 0.
    pub resume_at: Option<usize>,
    /// Whether the moves advance on their own.
    pub playing: bool,
    /// Auto-play speed, steps per second.
    pub steps_per_second: f64,
    /// Seconds accumulated toward the next auto-play step.
    accumulated_s: f64,
    /// What the trace shown (or being computed) was asked for (`ant` 0: the whole iteration).
    pub request: Option<TraceRequest>,
    /// The worker computing the trace; it sends it once (or why it could not).
    job: Option<Job<TraceResult>>,
    /// The worker playing the iteration.
    play_job: Option<Job<PlayResult>>,
    /// The trace, once it came (`None` inside: the run has no such iteration or ant).
    pub trace: Option<TraceResult>,
    /// The played iteration, once it came.
    pub play: Option<PlayResult>,
}

impl Default for AntView {
    fn default() -> Self {
        Self {
            open: false,
            mode: AntMode::OneAnt,
            pane: 0,
            ant: 1,
            moves_shown: 0,
            resume_at: None,
            playing: false,
            steps_per_second: 2.0,
            accumulated_s: 0.0,
            request: None,
            job: None,
            play_job: None,
            trace: None,
            play: None,
        }
    }
}

impl AntView {
    /// Starts tracing `request` with `job`; the trace shown so far stays until the new one
    /// comes.
    pub fn begin(&mut self, request: TraceRequest, job: Job<TraceResult>) {
        self.request = Some(request);
        self.job = Some(job);
    }

    /// Starts playing the iteration of `request` (its ant is 0) with `job`.
    pub fn begin_play(&mut self, request: TraceRequest, job: Job<PlayResult>) {
        self.request = Some(request);
        self.play_job = Some(job);
    }

    /// Takes in the trace or the played iteration if it came; returns whether one did.
    pub fn poll(&mut self) -> bool {
        let traced = take_news(&mut self.job, &mut self.trace, "the trace");
        let played = take_news(&mut self.play_job, &mut self.play, "the iteration");
        if traced || played {
            self.moves_shown = self.resume_at.take().unwrap_or(0);
        }
        traced || played
    }

    /// Whether a trace or a played iteration is being computed.
    pub fn tracing(&self) -> bool {
        self.job.is_some() || self.play_job.is_some()
    }

    /// The trace shown, if it came and the run has the ant.
    pub fn shown_trace(&self) -> Option<&AntTrace> {
        self.trace.as_ref()?.as_ref().ok()?.as_ref()
    }

    /// The played iteration shown, if it came.
    pub fn shown_play(&self) -> Option<&IterationPlay> {
        self.play.as_ref()?.as_ref().ok()?.as_ref()
    }

    /// How many steps the shown mode has: the ant's moves, or the longest walk and the
    /// update's stages.
    pub fn steps(&self) -> usize {
        match self.mode {
            AntMode::OneAnt => self.shown_trace().map_or(0, |t| t.moves.len()),
            AntMode::WholeIteration => self
                .shown_play()
                .map_or(0, |p| p.longest_walk() + UpdateStage::of(p).len()),
        }
    }

    /// One step on (`+1`) or back (`-1`), within the steps there are; stepping stops the
    /// auto-play only at the end.
    pub fn step_by(&mut self, steps: isize) {
        let total = self.steps();
        self.moves_shown = self
            .moves_shown
            .min(total)
            .saturating_add_signed(steps)
            .min(total);
    }

    /// Starts or stops the auto-play; from the end it starts again at the beginning.
    pub fn toggle_play(&mut self) {
        if !self.playing && self.moves_shown >= self.steps() {
            self.moves_shown = 0;
        }
        self.playing = !self.playing;
        self.accumulated_s = 0.0;
    }

    /// Advances the auto-play by `dt_s` seconds; it stops at the last step. Returns whether
    /// the shown step changed.
    pub fn advance(&mut self, dt_s: f64) -> bool {
        if !self.playing || !self.open {
            return false;
        }
        let total = self.steps();
        if total == 0 {
            // Nothing to play yet: the trace is on its way.
            return false;
        }
        self.accumulated_s += dt_s;
        let period = 1.0
            / self
                .steps_per_second
                .clamp(*PLAY_SPEEDS.start(), *PLAY_SPEEDS.end());
        let before = self.moves_shown;
        while self.accumulated_s >= period && self.moves_shown < total {
            self.accumulated_s -= period;
            self.moves_shown += 1;
        }
        if self.moves_shown >= total {
            self.playing = false;
        }
        self.moves_shown != before
    }
}
