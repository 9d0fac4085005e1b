//! Simulating off the UI thread: a worker walks the gait in the Rapier3D world and streams the
//! records back in batches, so the plots fill while it runs; Cancel raises a flag the worker
//! reads at every record. The UI never joins or waits for the worker.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::app::job::{Job, Wake};
use crate::app::robot::channels::Channels;
use crate::app::robot::walk::PlannedGait;
use crate::sim::{Record, SimConfig, Summary, simulate_with};

/// How often the worker sends what it recorded.
const BATCH_EVERY: Duration = Duration::from_millis(50);

/// What the worker tells the UI.
enum Update {
    /// Records taken since the last batch, and the wall-clock seconds the run has taken so far.
    Records(Vec<Record>, f64),
    /// The run ended (completed, fell, stopped) with this summary, or could not run.
    Done(Result<Box<Summary>, String>),
}

/// Where a simulation stands.
#[derive(Debug, Clone, PartialEq)]
pub enum SimState {
    /// The worker is simulating.
    Running,
    /// The run ended; the summary's status says how (completed, fell, stopped by Cancel).
    Finished(Box<Summary>),
    /// A log read from a CSV file: records only, no summary.
    Loaded(PathBuf),
    /// The simulation refused to run; the message says why.
    Failed(String),
}

/// A simulated (or loaded) walk: its records as they arrive, as plot channels too, and the
/// gait it walked.
pub struct Simulation {
    /// The gait that was simulated (for a loaded log: the gait shown when it was loaded).
    pub gait: Option<Arc<PlannedGait>>,
    /// The settings of the run.
    pub config: SimConfig,
    /// How long the run will last, simulated seconds.
    pub horizon_s: f64,
    /// Every record received, in time order.
    pub records: Vec<Record>,
    /// The same records as plot columns.
    pub channels: Channels,
    /// Where the run stands.
    pub state: SimState,
    /// Wall-clock seconds the run took until its last batch of records (0 for a loaded log).
    pub wall_s: f64,
    worker: Option<Job<Update>>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("records", &self.records.len())
            .field("state", &self.state)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// Starts simulating `gait` with `config` on a worker thread; `wake` is called whenever the
    /// worker has news (the app asks egui to repaint).
    pub fn start(gait: Arc<PlannedGait>, config: SimConfig, wake: Wake) -> Self {
        let horizon_s = config.horizon_s(&gait.plan);
        let worker_gait = gait.clone();
        let job = Job::spawn("simulation", wake, move |reporter| {
            let mut batch = Vec::new();
            let started = Instant::now();
            let mut sent_at = started;
            let result = simulate_with(
                &worker_gait.plan,
                worker_gait.map.as_ref(),
                &config,
                &mut |record| {
                    batch.push(*record);
                    if sent_at.elapsed() >= BATCH_EVERY {
                        sent_at = Instant::now();
                        let records = std::mem::take(&mut batch);
                        let wall_s = started.elapsed().as_secs_f64();
                        // A dropped or cancelled run stops at its next batch.
                        if !reporter.send(Update::Records(records, wall_s)) {
                            return ControlFlow::Break(());
                        }
                    }
                    if reporter.cancelled() {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                },
            );
            reporter.send(Update::Records(batch, started.elapsed().as_secs_f64()));
            let done = result
                .map(|run| Box::new(run.summary))
                .map_err(|e| e.to_string());
            reporter.send(Update::Done(done));
        });
        let (state, worker) = match job {
            Ok(job) => (SimState::Running, Some(job)),
            Err(error) => (SimState::Failed(error), None),
        };
        Self {
            gait: Some(gait),
            config,
            horizon_s,
            records: Vec::new(),
            channels: Channels::default(),
            state,
            wall_s: 0.0,
            worker,
        }
    }

    /// A finished log read from `path`, shown with `gait` (the gait on screen when it was
    /// loaded, which may or may not be the one it walked).
    pub fn loaded(path: PathBuf, records: Vec<Record>, gait: Option<Arc<PlannedGait>>) -> Self {
        let mut channels = Channels::default();
        channels.extend_records(&records);
        Self {
            gait,
            config: SimConfig::default(),
            horizon_s: channels.end_s(),
            records,
            channels,
            state: SimState::Loaded(path),
            wall_s: 0.0,
            worker: None,
        }
    }

    /// Takes in whatever the worker sent since the last call; returns whether anything came.
    pub fn poll(&mut self) -> bool {
        let Some(worker) = &mut self.worker else {
            return false;
        };
        let news = worker.drain();
        let ended = worker.has_ended();
        let changed = !news.is_empty();
        for update in news {
            match update {
                Update::Records(records, wall_s) => {
                    self.channels.extend_records(&records);
                    self.records.extend(records);
                    self.wall_s = wall_s;
                }
                Update::Done(Ok(summary)) => self.state = SimState::Finished(summary),
                Update::Done(Err(message)) => self.state = SimState::Failed(message),
            }
        }
        if ended {
            self.worker = None;
            if self.state == SimState::Running {
                self.state = SimState::Failed("the simulation thread stopped".to_owned());
                return true;
            }
        }
        changed
    }

    /// Asks the worker to stop at its next record; the run then ends as stopped, with what it
    /// recorded so far.
    pub fn cancel(&self) {
        if let Some(worker) = &self.worker {
            worker.cancel();
        }
    }

    /// Whether the worker is still simulating.
    pub fn is_running(&self) -> bool {
        self.state == SimState::Running
    }

    /// Simulated seconds received so far.
    pub fn simulated_s(&self) -> f64 {
        self.channels.end_s()
    }

    /// The fraction of the horizon simulated so far.
    pub fn progress(&self) -> f32 {
        if self.horizon_s > 0.0 {
            (self.simulated_s() / self.horizon_s).clamp(0.0, 1.0) as f32
        } else {
            1.0
        }
    }

    /// Simulated over wall-clock seconds so far (`None` until a first batch came in).
    pub fn real_time_factor(&self) -> Option<f64> {
        let simulated_s = self.simulated_s();
        (self.wall_s > 0.0 && simulated_s > 0.0).then(|| simulated_s / self.wall_s)
    }

    /// Wall-clock seconds the rest of the run should take at the rate measured so far.
    pub fn remaining_wall_s(&self) -> Option<f64> {
        let rate = self.real_time_factor()?;
        Some((self.horizon_s - self.simulated_s()).max(0.0) / rate)
    }

    /// The summary of a finished run.
    pub fn summary(&self) -> Option<&Summary> {
        match &self.state {
            SimState::Finished(summary) => Some(summary),
            _ => None,
        }
    }

    /// Blocks until the run has ended or `timeout` passed: for tests and benchmarks.
    pub fn wait(&mut self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        while self.is_running() && Instant::now() < deadline {
            self.poll();
            std::thread::sleep(Duration::from_millis(5));
        }
        self.poll();
        !self.is_running()
    }
}
