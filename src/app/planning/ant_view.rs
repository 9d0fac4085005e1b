//! The ant-by-ant view's data: which pane's ant of the shown iteration is traced, how many of
//! its moves are shown, and the trace, computed in the background (the run is replayed up to
//! the iteration, which takes a while on a large map). Imports no studio.

use crate::app::job::Job;
use crate::plan::colony::AntTrace;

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

/// The ant-by-ant view.
#[derive(Debug)]
pub struct AntView {
    /// Whether the view is open.
    pub open: bool,
    /// The pane whose ant is traced: 0 left, 1 right.
    pub pane: usize,
    /// The ant, from 1.
    pub ant: usize,
    /// How many of its moves are shown (0: the ant stands on S).
    pub moves_shown: usize,
    /// How many moves to show once the next trace comes (an opened lesson's), instead of 0.
    pub resume_at: Option<usize>,
    /// What the trace shown (or being computed) was asked for.
    pub request: Option<TraceRequest>,
    /// The worker computing the trace; it sends it once (or why it could not).
    job: Option<Job<Result<Option<AntTrace>, String>>>,
    /// The trace, once it came (`None` inside: the run has no such iteration or ant).
    pub trace: Option<Result<Option<AntTrace>, String>>,
}

impl Default for AntView {
    fn default() -> Self {
        Self {
            open: false,
            pane: 0,
            ant: 1,
            moves_shown: 0,
            resume_at: None,
            request: None,
            job: None,
            trace: None,
        }
    }
}

impl AntView {
    /// Starts tracing `request` with `job`; the trace shown so far stays until the new one
    /// comes.
    pub fn begin(&mut self, request: TraceRequest, job: Job<Result<Option<AntTrace>, String>>) {
        self.request = Some(request);
        self.job = Some(job);
    }

    /// Takes in the trace if it came; returns whether it did.
    pub fn poll(&mut self) -> bool {
        let Some(job) = &mut self.job else {
            return false;
        };
        match job.drain().pop() {
            Some(trace) => {
                self.trace = Some(trace);
                self.job = None;
                self.moves_shown = self.resume_at.take().unwrap_or(0);
                true
            }
            None if job.has_ended() => {
                self.trace = Some(Err("the trace stopped without a result".to_owned()));
                self.job = None;
                true
            }
            None => false,
        }
    }

    /// Whether a trace is being computed.
    pub fn tracing(&self) -> bool {
        self.job.is_some()
    }

    /// The trace shown, if it came and the run has the ant.
    pub fn shown_trace(&self) -> Option<&AntTrace> {
        self.trace.as_ref()?.as_ref().ok()?.as_ref()
    }
}
