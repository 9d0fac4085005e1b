//! Planning off the UI thread: a worker runs the colony iteration by iteration and sends each
//! iteration back; the UI keeps every frame so the timeline can scrub back. Run, pause, step
//! and cancel are messages, so the UI never waits for the planner.

use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};

use crate::app::job::{Job, Reporter, Wake};
use crate::map::{Cell, GridMap};
use crate::plan::colony::{Colony, RunResult};
use crate::plan::history::IterationRecord;
use crate::plan::params::Parameters;
use crate::plan::run_file::RunFile;

/// What the UI tells the worker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Command {
    /// Run iterations until paused or done.
    Run,
    /// Stop after the current iteration.
    Pause,
    /// Run exactly one iteration.
    Step,
}

/// One iteration as the UI shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The iteration's statistics and best/worst paths.
    pub record: IterationRecord,
    /// The pheromone after the iteration, per cell (`f32` halves the memory of long runs);
    /// empty where a large map keeps only every few frames' (see
    /// [`PlannerSession::pheromone_at`]).
    pub pheromone: Vec<f32>,
    /// The best path found so far.
    pub best_so_far: Vec<Cell>,
    /// The paths of every ant that reached the goal (kept for recent frames only on large
    /// maps, see [`ANT_PATH_HISTORY_CELLS`]).
    pub ant_paths: Vec<Vec<Cell>>,
    /// The cells every ant that died walked (kept like `ant_paths`).
    pub dead_ant_paths: Vec<Vec<Cell>>,
}

/// On maps with more cells than this, only the newest frame keeps its ants' paths.
pub const ANT_PATH_HISTORY_CELLS: usize = 10_000;

/// The frames keep their pheromone every this many iterations (and the newest always), so a
/// long run on a 1024 × 1024 map stays within the history's memory budget; the timeline shows
/// the nearest earlier kept pheromone in between.
fn pheromone_stride(cells: usize, iterations: usize) -> usize {
    crate::plan::history::snapshot_stride(cells, iterations).max(1)
}

/// What the worker tells the UI.
#[derive(Debug)]
enum Update {
    /// The colony is set up: initial pheromone, heuristic, forces and diffusion kernel.
    Ready(Box<ColonyView>),
    /// One more iteration.
    Iteration(Box<Snapshot>),
    /// All iterations ran; the whole run, for saving.
    Finished(Box<RunResult>),
    /// The parameters or the map were refused.
    Failed(String),
}

/// The parts of a colony that depend only on the map and the parameters, for the layers.
#[derive(Debug, Clone, PartialEq)]
pub struct ColonyView {
    /// τ(0) per cell.
    pub initial_pheromone: Vec<f64>,
    /// η of a straight step onto each cell.
    pub heuristic: Vec<f64>,
    /// The potential-field force per cell, if the diffusion switch is on.
    pub forces: Option<Vec<[f64; 2]>>,
    /// Each cell's diffusion fan as `(target, weight)`, if the diffusion switch is on.
    pub kernels: Option<Vec<Vec<(Cell, f64)>>>,
}

/// Where a session stands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SessionState {
    /// Waiting for Run or Step.
    Paused,
    /// Iterating.
    Running,
    /// Every iteration ran.
    Finished,
    /// The worker refused the run; the message says why.
    Failed(String),
}

/// A planner run in the background, with every frame it sent so far.
pub struct PlannerSession {
    /// Unique among the sessions of this process (what a cached scene was drawn from).
    pub id: u64,
    commands: Sender<Command>,
    worker: Option<Job<Update>>,
    /// What the colony looks like before the first iteration.
    pub view: Option<ColonyView>,
    /// Every iteration received, in order.
    pub snapshots: Vec<Snapshot>,
    /// The iteration count the run will reach (fewer when the early stop ends it).
    pub iterations: usize,
    /// Frames keep their pheromone at multiples of this iteration stride.
    pheromone_stride: usize,
    /// Where the run stands.
    pub state: SessionState,
    /// The finished run (best path, full history), once every iteration ran.
    pub result: Option<RunResult>,
}

impl std::fmt::Debug for PlannerSession {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannerSession")
            .field("snapshots", &self.snapshots.len())
            .field("state", &self.state)
            .finish_non_exhaustive()
    }
}

impl PlannerSession {
    /// Starts a paused session for `map` with `params` and `seed`; `wake` is called whenever
    /// the worker has something new (the app asks egui to repaint).
    pub fn start(map: GridMap, params: Parameters, seed: u64, wake: Wake) -> Self {
        let (command_tx, command_rx) = mpsc::channel();
        let iterations = params.iterations;
        let pheromone_stride = pheromone_stride(map.len(), iterations);
        let job = Job::spawn("planner", wake, move |reporter| {
            work(&map, params, seed, &command_rx, reporter);
        });
        let (state, worker) = match job {
            Ok(job) => (SessionState::Paused, Some(job)),
            Err(error) => (SessionState::Failed(error), None),
        };
        Self {
            id: crate::app::next_id(),
            commands: command_tx,
            worker,
            view: None,
            snapshots: Vec::new(),
            iterations,
            pheromone_stride,
            state,
            result: None,
        }
    }

    /// A finished session from a saved run (an exported `diaco-run` file), for the timeline:
    /// each iteration's record; the pheromone of the iterations the file kept a snapshot of
    /// (the frames in between show the nearest earlier one); the best path so far from the
    /// iterations' best paths; no ant paths (run files do not keep them). The colony's view
    /// (τ(0), η, forces, diffusion fans) is computed from the map and the parameters.
    pub fn from_run(run: &RunFile) -> Result<Self, String> {
        let colony = Colony::new(&run.map, run.parameters.clone()).map_err(|e| e.to_string())?;
        let view = view_of(&colony, &run.map);
        let history = &run.result.history;
        let mut best: Option<(f64, &[Cell])> = None;
        let mut snapshots = Vec::with_capacity(history.iterations.len());
        for record in &history.iterations {
            if let Some(length) = record.best
                && !record.best_path.is_empty()
                && best.is_none_or(|(shortest, _)| length < shortest)
            {
                best = Some((length, &record.best_path));
            }
            let pheromone = history
                .snapshots
                .iter()
                .find(|snapshot| snapshot.iteration == record.iteration)
                .map(|snapshot| snapshot.values.clone())
                .unwrap_or_default();
            snapshots.push(Snapshot {
                record: record.clone(),
                pheromone,
                best_so_far: best.map(|(_, cells)| cells.to_vec()).unwrap_or_default(),
                ant_paths: Vec::new(),
                dead_ant_paths: Vec::new(),
            });
        }
        // No worker: the commands go nowhere, and the session is finished.
        let (commands, _) = mpsc::channel();
        Ok(Self {
            id: crate::app::next_id(),
            commands,
            worker: None,
            view: Some(view),
            iterations: snapshots.len(),
            snapshots,
            pheromone_stride: history.snapshot_stride.max(1),
            state: SessionState::Finished,
            result: Some(run.result.clone()),
        })
    }

    /// Takes in whatever the worker sent since the last call; returns whether anything came.
    pub fn poll(&mut self) -> bool {
        let Some(worker) = &mut self.worker else {
            return false;
        };
        let news = worker.drain();
        let changed = !news.is_empty();
        for update in news {
            match update {
                Update::Ready(view) => self.view = Some(*view),
                Update::Iteration(frame) => {
                    if let Some(previous) = self.snapshots.last_mut() {
                        if frame.pheromone.len() > ANT_PATH_HISTORY_CELLS {
                            previous.ant_paths = Vec::new();
                            previous.dead_ant_paths = Vec::new();
                        }
                        if !previous
                            .record
                            .iteration
                            .is_multiple_of(self.pheromone_stride)
                        {
                            previous.pheromone = Vec::new();
                        }
                    }
                    self.snapshots.push(*frame);
                }
                Update::Finished(result) => {
                    self.state = SessionState::Finished;
                    self.iterations = result.history.iterations.len();
                    self.result = Some(*result);
                }
                Update::Failed(message) => self.state = SessionState::Failed(message),
            }
        }
        changed
    }

    fn send(&mut self, command: Command, state: SessionState) {
        if matches!(self.state, SessionState::Finished | SessionState::Failed(_)) {
            return;
        }
        if self.commands.send(command).is_ok() {
            self.state = state;
        }
    }

    /// Runs until paused or finished.
    pub fn run(&mut self) {
        self.send(Command::Run, SessionState::Running);
    }

    /// Pauses after the current iteration.
    pub fn pause(&mut self) {
        self.send(Command::Pause, SessionState::Paused);
    }

    /// Runs one iteration.
    pub fn step(&mut self) {
        self.send(Command::Step, SessionState::Paused);
    }

    /// The pheromone to show at `frame` (from 1): its own, or on a large map the newest
    /// earlier frame's that was kept; `None` before the first frame.
    pub fn pheromone_at(&self, frame: usize) -> Option<&[f32]> {
        self.snapshots
            .get(..frame.min(self.snapshots.len()))?
            .iter()
            .rev()
            .find(|frame| !frame.pheromone.is_empty())
            .map(|frame| frame.pheromone.as_slice())
    }

    /// Whether the worker is iterating.
    pub fn is_running(&self) -> bool {
        self.state == SessionState::Running
    }

    /// Blocks until the worker has sent `frames` frames or stopped: for tests and the CLI.
    pub fn wait_for_snapshots(&mut self, frames: usize, timeout: std::time::Duration) -> bool {
        let deadline = std::time::Instant::now() + timeout;
        while self.snapshots.len() < frames && std::time::Instant::now() < deadline {
            self.poll();
            if matches!(self.state, SessionState::Finished | SessionState::Failed(_)) {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        self.poll();
        self.snapshots.len() >= frames
    }
}

fn view_of(colony: &Colony<'_>, map: &GridMap) -> ColonyView {
    let forces = colony.force_field().map(|field| {
        (0..map.len())
            .map(|index| field.force_at_index(index))
            .collect()
    });
    let kernels = colony.diffusion_kernel().map(|kernel| {
        (0..map.len())
            .map(|index| kernel.of_cell(map.cell_at(index)))
            .collect()
    });
    ColonyView {
        initial_pheromone: colony.initial_pheromone().to_vec(),
        heuristic: colony.heuristic_field(),
        forces,
        kernels,
    }
}

/// The worker: sets the colony up, then iterates on command. It ends after the last
/// iteration, or when the UI drops the session: the job is cancelled and the command channel
/// closed, so a paused worker wakes from its wait and a running one stops at its next send.
fn work(
    map: &GridMap,
    params: Parameters,
    seed: u64,
    commands: &Receiver<Command>,
    reporter: &Reporter<Update>,
) {
    let send = |update: Update| reporter.send(update);
    let colony = match Colony::new(map, params) {
        Ok(colony) => colony,
        Err(error) => {
            send(Update::Failed(error.to_string()));
            return;
        }
    };
    if !send(Update::Ready(Box::new(view_of(&colony, map)))) {
        return;
    }
    let mut run = colony.start(seed);
    // The ant-path layer draws the ants that died too.
    run.keep_dead_ant_paths(true);
    let mut running = false;
    loop {
        let command = if running {
            match commands.try_recv() {
                Ok(command) => Some(command),
                Err(TryRecvError::Empty) => None,
                Err(TryRecvError::Disconnected) => return,
            }
        } else {
            match commands.recv() {
                Ok(command) => Some(command),
                Err(_) => return,
            }
        };
        let step_once = match command {
            Some(Command::Run) => {
                running = true;
                true
            }
            Some(Command::Pause) => {
                running = false;
                false
            }
            Some(Command::Step) => {
                running = false;
                true
            }
            None => true,
        };
        if !step_once {
            continue;
        }
        let Some(record) = run.step().cloned() else {
            send(Update::Finished(Box::new(run.finish())));
            return;
        };
        let snapshot = Snapshot {
            pheromone: run.pheromone().iter().map(|&v| v as f32).collect(),
            best_so_far: run.best_path_cells(),
            ant_paths: run.last_ant_paths(),
            dead_ant_paths: run.last_dead_ant_paths(),
            record,
        };
        if !send(Update::Iteration(Box::new(snapshot))) {
            return;
        }
        if run.iterations_done() >= colony.params().iterations || run.stopped_early() {
            send(Update::Finished(Box::new(run.finish())));
            return;
        }
    }
}
