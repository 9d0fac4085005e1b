//! A colony run: one iteration at a time, the ants walked (on every core on large maps), then
//! the deposit with diffusion, evaporation, the best/worst update and the MAX–MIN bounds, and
//! the record of each iteration.

mod edges;
mod share;
mod update;

use rayon::prelude::*;

use crate::rng::Pcg32;

use super::ant::{AntPath, AntScratch, Weights};
use super::formulas::{beta_at, tau_power};
use super::lazy_weights::LazyTiles;
use super::setup::Colony;
use super::trace::{AntFate, AntTrace, Tracer};
use crate::map::Cell;
use crate::plan::GridPath;
use crate::plan::guidance::band_factors;
use crate::plan::history::{History, IterationRecord};
use edges::{EdgeState, edge_weight};
use share::Share;

/// What a run that no ant finished says, the same words in the CLI (exit 4) and the app:
/// `no ant reached the goal in K iterations (A* finds a path of length L)`; on a map with
/// terrain (`costed`) the optimum is a cost and the words say so.
pub fn no_ant_arrived(iterations: usize, optimum: f64, costed: bool) -> String {
    let what = if costed { "cost" } else { "length" };
    format!(
        "no ant reached the goal in {iterations} iterations (A* finds a path of {what} {optimum:.6})"
    )
}

/// What to try when no ant reached the goal.
pub const NO_ANT_ARRIVED_HINT: &str = "the faithful colonies lose their ants in dead ends and on large maps; try the diaco+ preset \
(backtracking, obstacle-aware distances, the progress heuristic), or turn on `backtrack` and `geodesic`, or give more iterations";

/// Maps with at least this many cells walk the ants of an iteration on every core; smaller
/// maps walk them on one, where a run is too short to gain from threads.
pub const PARALLEL_ANTS_MIN_CELLS: usize = 64 * 64;

/// The random stream of ant `ant` in iteration `k`: one stream per ant per iteration.
fn ant_stream(k: usize, ant: usize) -> u64 {
    ((k as u64) << 32) | ant as u64
}

impl<'map> Colony<'map> {
    /// A run with `seed`, ready to be stepped one iteration at a time.
    pub fn start(&self, seed: u64) -> ColonyRun<'_, 'map> {
        ColonyRun::new(self, seed)
    }

    /// A whole run with `seed`.
    pub fn run(&self, seed: u64) -> RunResult {
        self.start(seed).finish()
    }

    /// [`Colony::run`] without pheromone snapshots in its history: the same run, for
    /// statistics, without copying the map's pheromone at every iteration.
    pub fn run_without_snapshots(&self, seed: u64) -> RunResult {
        let mut run = self.start(seed);
        run.keep_snapshots(false);
        run.finish()
    }

    /// Ant `ant` (from 1) of iteration `iteration` (from 1) of the run with `seed`, move by
    /// move: the run is replayed up to that iteration and the ant traced (see
    /// [`ColonyRun::trace_next_ant`]); `None` for an iteration or ant the run does not have.
    pub fn trace_ant(&self, seed: u64, iteration: usize, ant: usize) -> Option<AntTrace> {
        let mut run = self.start(seed);
        for _ in 1..iteration {
            run.step()?;
        }
        run.trace_next_ant(ant)
    }
}

/// What the deposit loop of one iteration's update left, split by where it came from.
#[derive(Debug, Clone)]
pub(super) struct UpdatePhases {
    /// What each cell got from the ants whose path crossed it (eq. 2, with `deposit`).
    pub(super) own: Vec<f64>,
    /// What each cell got from the diffusion of its neighbours' deposits (eqs. 9–18).
    pub(super) diffused: Vec<f64>,
}

/// What a finished run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The seed it ran with.
    pub seed: u64,
    /// The shortest path found, if any ant ever reached the goal.
    pub best: Option<GridPath>,
    /// The iteration-by-iteration record.
    pub history: History,
    /// How many ant steps (moves and backtracks) the run took.
    pub ant_steps: u64,
}

/// A run in progress: the pheromone and everything one iteration needs, stepped by
/// [`ColonyRun::step`] so a GUI can draw each iteration.
#[derive(Debug, Clone)]
pub struct ColonyRun<'colony, 'map> {
    colony: &'colony Colony<'map>,
    seed: u64,
    next_iteration: usize,
    tau: Vec<f64>,
    deposit: Vec<f64>,
    /// `η^β(k)` of a straight and a diagonal step onto each cell (empty when the weights are
    /// computed a tile at a time).
    eta_pow: Vec<[f64; 2]>,
    eta_beta: f64,
    /// This iteration's transition weights.
    weights: Weights,
    /// The last iteration whose best path was shorter than every earlier one (0: none yet).
    last_improvement: usize,
    /// Set when the early stop ended the run before K iterations.
    stopped: bool,
    /// The buffers of the one ant walking at a time with the local update.
    scratch: AntScratch,
    /// One per share of the ants: one on small maps, one per thread on large ones.
    shares: Vec<Share>,
    ant_cells: Vec<u32>,
    ant_paths: Vec<AntPath>,
    /// Whether the walks of the ants that died are kept (for the app's ant-path layer).
    keep_dead: bool,
    /// Whether the history keeps pheromone snapshots (the app's scrubbing and run files do;
    /// statistics need only the iteration records).
    keep_snapshots: bool,
    /// The cells the ants that died this iteration walked, one range of `dead_cells` each.
    dead_cells: Vec<u32>,
    dead_paths: Vec<std::ops::Range<usize>>,
    best_marks: Vec<u32>,
    /// With edge pheromone: τ of every move, its deposit and its best-path marks.
    edges: Option<EdgeState>,
    best: Option<(f64, Vec<u32>)>,
    history: History,
    ant_steps: u64,
}

impl<'colony, 'map> ColonyRun<'colony, 'map> {
    fn new(colony: &'colony Colony<'map>, seed: u64) -> Self {
        let cells = colony.map.len();
        let iterations = colony.params.iterations;
        let mut history = History::new(cells, iterations);
        let switches = &colony.params.switches;
        // A tile at a time where β changes every iteration, on a map large enough that its
        // ants leave most of it unvisited; never with the weights that change while the ants
        // walk (the local update) or live on the moves (edge pheromone).
        let tiled = cells >= PARALLEL_ANTS_MIN_CELLS
            && switches.beta_decay
            && !switches.local_update
            && !switches.edge_pheromone;
        if history.wants_snapshot(0, iterations) {
            history.push_snapshot(0, &colony.initial_tau);
        }
        Self {
            colony,
            seed,
            next_iteration: 0,
            tau: colony.initial_tau.clone(),
            deposit: vec![0.0; cells],
            // A tiled run computes η^β inside its tiles and keeps no copy of it.
            eta_pow: if tiled {
                Vec::new()
            } else {
                vec![[0.0; 2]; cells]
            },
            eta_beta: f64::NAN,
            weights: Weights {
                per_cell: if tiled {
                    Vec::new()
                } else {
                    vec![[0.0; 2]; cells]
                },
                tiles: tiled.then(|| LazyTiles::new(colony.map.width(), colony.map.height())),
                per_edge: if colony.params.switches.edge_pheromone {
                    vec![0.0; 8 * cells]
                } else {
                    Vec::new()
                },
                band_factors: [1.0; 3],
            },
            last_improvement: 0,
            stopped: false,
            scratch: AntScratch::new(cells),
            shares: Vec::new(),
            ant_cells: Vec::new(),
            ant_paths: Vec::with_capacity(colony.params.ants),
            keep_dead: false,
            keep_snapshots: true,
            dead_cells: Vec::new(),
            dead_paths: Vec::new(),
            best_marks: vec![0; cells],
            edges: colony
                .params
                .switches
                .edge_pheromone
                .then(|| EdgeState::new(colony)),
            best: None,
            history,
            ant_steps: 0,
        }
    }

    /// The current pheromone of every cell, row-major.
    pub fn pheromone(&self) -> &[f64] {
        &self.tau
    }

    /// The record so far.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Keeps (or not) the walks of the ants that die from the next iteration on, for
    /// [`ColonyRun::last_dead_ant_paths`]; the run itself does not change.
    pub fn keep_dead_ant_paths(&mut self, keep: bool) {
        self.keep_dead = keep;
    }

    /// How many iterations have run.
    pub fn iterations_done(&self) -> usize {
        self.next_iteration
    }

    /// The colony this run belongs to.
    pub(super) fn colony(&self) -> &'colony Colony<'map> {
        self.colony
    }

    /// Runs the next iteration and returns its record, or `None` once all K have run.
    pub fn step(&mut self) -> Option<&IterationRecord> {
        self.step_recording(None)
    }

    /// [`ColonyRun::step`], recording the deposits of its update in `phases` when given (not
    /// with the local update, whose ants deposit while they walk).
    pub(super) fn step_recording(
        &mut self,
        phases: Option<&mut UpdatePhases>,
    ) -> Option<&IterationRecord> {
        let params = &self.colony.params;
        let k = self.next_iteration;
        if k >= params.iterations || self.stopped {
            return None;
        }
        self.prepare_weights(k);
        self.ant_cells.clear();
        self.ant_paths.clear();
        self.dead_cells.clear();
        self.dead_paths.clear();
        let colony = self.colony;
        let local = params.switches.local_update;
        if local {
            // Eq. 2 while walking: the deposits of this iteration gather as the ants arrive.
            self.clear_deposits();
        }
        if local {
            for ant in 0..params.ants {
                self.walk_one(k, ant);
            }
        } else {
            self.walk_ants(k);
        }
        // Before the update: the elitist deposit and the MAX–MIN bounds read the best so far,
        // this iteration's ants included.
        self.keep_best(k + 1);
        self.update_pheromone(k, phases);
        if params.switches.max_min {
            self.apply_max_min(k);
        }
        if let Some(edges) = &self.edges {
            edges.project(colony, &mut self.tau);
        }
        self.next_iteration += 1;
        let record = self.record(k + 1);
        self.history.push(record);
        self.stopped = params.switches.early_stop
            && k + 1 < params.iterations
            && k + 1 - self.last_improvement >= params.patience;
        if self.keep_snapshots
            && (self.stopped || self.history.wants_snapshot(k + 1, params.iterations))
        {
            self.history.push_snapshot(k + 1, &self.tau);
        }
        self.history.iterations.last()
    }

    /// Walks ant `ant` of iteration `k` on this thread and keeps its path; with the local
    /// update (eq. 2 while walking), an ant that arrives deposits at once, and the weights of
    /// what it touched are brought up to date for the ants after it.
    fn walk_one(&mut self, k: usize, ant: usize) {
        let colony = self.colony;
        let mut rng = Pcg32::new(self.seed, ant_stream(k, ant));
        let (weights, tau) = (&self.weights, &self.tau);
        let (reached, steps) = colony.walk(weights, tau, &mut self.scratch, &mut rng, &mut ());
        self.ant_steps += steps as u64;
        if reached {
            let begin = self.ant_cells.len();
            colony.append_final_path(&mut self.scratch, &mut self.ant_cells);
            self.close_ant_path(begin);
            if colony.params.switches.local_update
                && let Some(&arrived) = self.ant_paths.last()
            {
                self.deposit_ant(arrived, None);
                self.refresh_weights(arrived);
            }
        } else if self.keep_dead {
            let begin = self.dead_cells.len();
            self.dead_cells.extend_from_slice(&self.scratch.path);
            self.dead_paths.push(begin..self.dead_cells.len());
        }
    }

    /// Whether the history keeps pheromone snapshots (by default it does); turning them off
    /// drops those already kept.
    pub fn keep_snapshots(&mut self, keep: bool) {
        self.keep_snapshots = keep;
        if !keep {
            self.history.snapshots.clear();
        }
    }

    /// Whether the early stop ended the run before its K iterations.
    pub fn stopped_early(&self) -> bool {
        self.stopped
    }

    /// The finished run. Iterations not yet stepped are run first.
    pub fn finish(mut self) -> RunResult {
        while self.step().is_some() {}
        let map = self.colony.map;
        // The best is the cheapest path; its length is summed as its cost is (straight
        // steps, then diagonals), so on a map without costs the two are equal bit for bit.
        let best = self.best.map(|(_, cells)| {
            GridPath::from_cells(cells.iter().map(|&i| map.cell_at(i as usize)).collect())
        });
        RunResult {
            seed: self.seed,
            best,
            history: self.history,
            ant_steps: self.ant_steps,
        }
    }

    /// Computes `τ_j^α · η_ij^β(k)` for a straight and a diagonal step onto every cell.
    fn prepare_weights(&mut self, k: usize) {
        let colony = self.colony;
        let params = &colony.params;
        let beta = beta_at(
            params.beta,
            params.xi,
            k,
            params.iterations,
            params.switches.beta_decay,
        );
        let changed = beta.to_bits() != self.eta_beta.to_bits();
        if changed && colony.bands.is_some() {
            self.weights.band_factors = band_factors(beta, params.kappa, colony.band_width);
        }
        if let Some(tiles) = &mut self.weights.tiles {
            tiles.next_iteration(beta);
            self.eta_beta = beta;
            return;
        }
        if changed {
            for ((power, logs), &free) in self
                .eta_pow
                .iter_mut()
                .zip(&colony.ln_eta)
                .zip(&colony.free)
            {
                if free {
                    *power = logs.map(|ln_eta| (beta * ln_eta).exp());
                }
            }
            self.eta_beta = beta;
        }
        let alpha = params.alpha;
        let cells = self
            .weights
            .per_cell
            .iter_mut()
            .zip(&self.eta_pow)
            .zip(&self.tau)
            .zip(&colony.free);
        for (((weight, eta_pow), &tau), &free) in cells {
            let tau_pow = tau_power(tau, alpha, free);
            *weight = eta_pow.map(|eta| tau_pow * eta);
        }
        if let Some(edges) = &self.edges {
            for (edge, weight) in self.weights.per_edge.iter_mut().enumerate() {
                let target = if edges.live[edge] {
                    colony.graph.neighbour(edge / 8, edge % 8)
                } else {
                    0
                };
                *weight = edge_weight(
                    edges.tau[edge],
                    alpha,
                    edges.live[edge],
                    &self.eta_pow[target],
                    edge,
                );
            }
        }
    }

    /// Traces ant `ant` (from 1) of the next iteration move by move, without running the
    /// iteration; `None` once every iteration ran or for an ant the colony does not have. The
    /// ant walks with the iteration's weights and its own random stream through the same walk
    /// as every other ant, so its trace is the walk [`ColonyRun::step`] then makes.
    pub fn trace_next_ant(&mut self, ant: usize) -> Option<AntTrace> {
        let colony = self.colony;
        let params = &colony.params;
        let k = self.next_iteration;
        if k >= params.iterations || self.stopped || ant == 0 || ant > params.ants {
            return None;
        }
        self.prepare_weights(k);
        let local = params.switches.local_update;
        // With the local update the ants before it deposit first, as in the iteration itself:
        // on a copy of the run, which the trace leaves as it was.
        let mut replay;
        let state: &ColonyRun = if local {
            replay = self.clone();
            replay.ant_cells.clear();
            replay.ant_paths.clear();
            replay.keep_dead = false;
            replay.clear_deposits();
            for earlier in 0..ant - 1 {
                replay.walk_one(k, earlier);
            }
            &replay
        } else {
            &*self
        };
        let tau_pow: Vec<f64> = match &state.edges {
            None => (0..state.tau.len())
                .map(|cell| {
                    let deposited = if local { state.deposit[cell] } else { 0.0 };
                    tau_power(state.tau[cell] + deposited, params.alpha, colony.free[cell])
                })
                .collect(),
            Some(edges) => (0..edges.tau.len())
                .map(|edge| {
                    let deposited = if local { edges.deposit[edge] } else { 0.0 };
                    tau_power(edges.tau[edge] + deposited, params.alpha, edges.live[edge])
                })
                .collect(),
        };
        let mut scratch = AntScratch::new(colony.map.len());
        let mut rng = Pcg32::new(self.seed, ant_stream(k, ant - 1));
        let mut tracer = Tracer {
            colony,
            tau_pow: &tau_pow,
            edges: state.edges.is_some(),
            moves: Vec::new(),
        };
        let (weights, tau) = (&state.weights, &state.tau);
        let (reached, _) = colony.walk(weights, tau, &mut scratch, &mut rng, &mut tracer);
        let map = colony.map;
        let cells = |indices: &[u32]| -> Vec<Cell> {
            indices.iter().map(|&i| map.cell_at(i as usize)).collect()
        };
        let walked = cells(&scratch.path);
        let stuck = scratch.path.last().is_none_or(|&last| {
            colony
                .graph
                .moves(last as usize)
                .all(|(target, _)| scratch.taboo[target] == scratch.stamp)
        });
        let (fate, deposited) = if reached {
            let mut out = Vec::new();
            colony.append_final_path(&mut scratch, &mut out);
            (AntFate::Arrived, cells(&out))
        } else if stuck {
            (AntFate::DeadEnd, Vec::new())
        } else {
            (AntFate::OutOfSteps, Vec::new())
        };
        Some(AntTrace {
            iteration: k + 1,
            ant,
            moves: tracer.moves,
            fate,
            walked,
            deposited,
        })
    }

    /// Records the ant path stored in `ant_cells[begin..]` for the deposit.
    fn close_ant_path(&mut self, begin: usize) {
        let length = self.colony.path_cost(&self.ant_cells[begin..]);
        self.ant_paths.push(AntPath {
            begin,
            end: self.ant_cells.len(),
            length,
        });
    }

    /// Walks the ants of iteration `k`, on every core on a large map. Each ant depends only on
    /// its own random stream and the iteration's weights, and the paths are kept in ant order,
    /// so the result is the same as walking them one by one.
    fn walk_ants(&mut self, k: usize) {
        let colony = self.colony;
        let (ants, cells) = (colony.params.ants, colony.map.len());
        // One share of the ants per thread, each with buffers kept for the whole run, so no
        // iteration allocates and clears taboo lists the size of the map.
        let threads = if cells >= PARALLEL_ANTS_MIN_CELLS {
            rayon::current_num_threads()
        } else {
            1
        };
        let shares = threads.clamp(1, ants);
        if self.shares.len() < shares {
            self.shares.resize_with(shares, || Share::new(cells));
        }
        let per_share = ants.div_ceil(shares);
        let (weights, run) = ((&self.weights, self.tau.as_slice()), (self.seed, k));
        let keep_dead = self.keep_dead;
        let walk = |(index, share): (usize, &mut Share)| {
            let first = index * per_share;
            let ants = first..(first + per_share).min(ants);
            share.walk(colony, weights, run, ants, keep_dead);
        };
        if shares == 1 {
            walk((0, &mut self.shares[0]));
        } else {
            self.shares[..shares]
                .par_iter_mut()
                .enumerate()
                .for_each(walk);
        }
        for share in &self.shares[..shares] {
            self.ant_steps += share.steps;
            let offset = self.ant_cells.len();
            self.ant_cells.extend_from_slice(&share.cells);
            self.ant_paths
                .extend(share.arrived.iter().map(|&path| AntPath {
                    begin: path.begin + offset,
                    end: path.end + offset,
                    ..path
                }));
            let offset = self.dead_cells.len();
            self.dead_cells.extend_from_slice(&share.dead_cells);
            self.dead_paths.extend(
                share
                    .died
                    .iter()
                    .map(|range| range.start + offset..range.end + offset),
            );
        }
    }

    /// Takes the best path of the iteration (number `iteration`, from 1) just walked as the best
    /// so far if it is shorter (on a tie the earlier path stays).
    fn keep_best(&mut self, iteration: usize) {
        let Some(ant) = self.best_ant() else {
            return;
        };
        let improves = (self.best.as_ref()).is_none_or(|(length, _)| ant.length < *length);
        if improves {
            self.best = Some((ant.length, self.ant_cells[ant.begin..ant.end].to_vec()));
            self.last_improvement = iteration;
        }
    }

    /// The statistics of the iteration just run.
    fn record(&mut self, iteration: usize) -> IterationRecord {
        let map = self.colony.map;
        let best = self.best_ant();
        let worst = self.worst_ant();
        let cells_of = |ant: Option<AntPath>| {
            ant.map(|ant| {
                self.ant_cells[ant.begin..ant.end]
                    .iter()
                    .map(|&i| map.cell_at(i as usize))
                    .collect()
            })
            .unwrap_or_default()
        };
        let successes = self.ant_paths.len();
        let total: f64 = self.ant_paths.iter().map(|ant| ant.length).sum();
        IterationRecord {
            iteration,
            best: best.map(|ant| ant.length),
            mean: (successes > 0).then(|| total / successes as f64),
            worst: worst.map(|ant| ant.length),
            successes,
            best_so_far: self.best.as_ref().map(|(length, _)| *length),
            best_path: cells_of(best),
            worst_path: cells_of(worst),
        }
    }
}

/// What the app's layers show of a run in progress.
impl ColonyRun<'_, '_> {
    /// The cells of the best path found so far (empty before any ant reached the goal).
    pub fn best_path_cells(&self) -> Vec<Cell> {
        let map = self.colony.map;
        self.best
            .as_ref()
            .map(|(_, cells)| cells.iter().map(|&i| map.cell_at(i as usize)).collect())
            .unwrap_or_default()
    }

    /// The cells each ant that died in the last iteration walked, in ant order (empty unless
    /// [`ColonyRun::keep_dead_ant_paths`] is on).
    pub fn last_dead_ant_paths(&self) -> Vec<Vec<Cell>> {
        let map = self.colony.map;
        self.dead_paths
            .iter()
            .map(|range| {
                self.dead_cells[range.clone()]
                    .iter()
                    .map(|&i| map.cell_at(i as usize))
                    .collect()
            })
            .collect()
    }

    /// The paths of the ants that reached the goal in the last iteration.
    pub fn last_ant_paths(&self) -> Vec<Vec<Cell>> {
        let map = self.colony.map;
        self.ant_paths
            .iter()
            .map(|ant| {
                self.ant_cells[ant.begin..ant.end]
                    .iter()
                    .map(|&i| map.cell_at(i as usize))
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows;
    use crate::map::{GridMap, MoveRule, path_length};
    use crate::plan::colony::Choice;
    use crate::plan::colony::formulas::best_worst_amount;
    use crate::plan::params::{HeuristicKind, Parameters, Switch, Switches, algorithm_switches};

    fn small(switches: Switches) -> Parameters {
        Parameters {
            ants: 8,
            iterations: 12,
            switches,
            ..Parameters::default()
        }
    }
    #[test]
    fn best_worst_update_and_floor() {
        // Two corridors of different length from S to G: the best path is raised by
        // λ·m·Q/L_best, the worst (off the best) lowered by λ·m·Q/L_worst, and nothing falls
        // below τ_min.
        let map = map_from_rows(&["......", ".@@@@.", "......"]);
        let params = Parameters {
            ants: 4,
            iterations: 1,
            switches: Switches::only(&[Switch::BestWorst]),
            lambda0: 1.0,
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params.clone()).unwrap();
        let mut run = colony.start(3);
        run.step();
        let record = &run.history().iterations[0];
        let (best, worst) = (record.best.unwrap(), record.worst.unwrap());
        assert!(record.successes >= 1);
        for (index, &tau) in run.pheromone().iter().enumerate() {
            if map.is_free(map.cell_at(index)) {
                assert!(tau >= params.tau_min(), "{tau}");
            }
        }
        let on_best = |cell: Cell| record.best_path.contains(&cell);
        let bonus = best_worst_amount(1.0, 4, 1.0, best);
        let start = run.pheromone()[map.index(map.start())];
        // Start is on every path: it got its deposits, evaporation and the bonus.
        assert!(on_best(map.start()));
        assert!(start >= 0.7 + bonus);
        if worst > best {
            let only_worst = record
                .worst_path
                .iter()
                .find(|&&cell| !on_best(cell))
                .copied()
                .unwrap();
            assert!(run.pheromone()[map.index(only_worst)] < 0.7 + 4.0 / worst);
        }
    }

    #[test]
    fn the_local_update_with_one_ant_an_iteration_changes_nothing() {
        // Eq. 2 while walking reaches only the ants after the one that deposits: with one ant
        // an iteration there is none, so the run is the run without it, bit for bit.
        let map = map_from_rows(&["........", ".@@@@@..", "......@.", ".@@@..@.", "...@...."]);
        for name in ["aco", "diaco", "aco+edge-pheromone"] {
            let mut params = small(algorithm_switches(name).unwrap());
            params.ants = 1;
            params.iterations = 30;
            let without = Colony::new(&map, params.clone()).unwrap().run(3);
            params.switches.local_update = true;
            let with = Colony::new(&map, params.clone()).unwrap().run(3);
            assert_eq!(with, without, "{name}");
        }
        // With more ants the later ones smell the deposits: classic ACO's runs part (on this
        // map DIACO's do not within 30 iterations: its larger τ and steeper η leave every
        // draw on the same side of the wheel).
        let mut params = small(Switches::NONE);
        params.ants = 10;
        params.iterations = 30;
        let global = Colony::new(&map, params.clone()).unwrap().run(3);
        params.switches.local_update = true;
        let local = Colony::new(&map, params).unwrap().run(3);
        assert_ne!(local.history, global.history);
    }

    #[test]
    fn erased_loops_leave_paths_without_repeats_and_no_ant_dies_in_a_dead_end() {
        // The cul-de-sac of `dead_ends_discard_or_backtrack`: a loop-erasing ant walks out.
        let mut map = map_from_rows(&["..@@@", ".@...", ".@.@.", "...@."]);
        map.set_goal(Cell::new(4, 3)).unwrap();
        let params = small(Switches::only(&[Switch::LoopErase]));
        let colony = Colony::new(&map, params.clone()).unwrap();
        let mut run = colony.start(4);
        for _ in 0..params.iterations {
            for ant in 1..=params.ants {
                let trace = run.trace_next_ant(ant).unwrap();
                assert_ne!(trace.fate, AntFate::DeadEnd);
                let mut seen = trace.walked.clone();
                seen.sort_by_key(|cell| (cell.row, cell.col));
                seen.dedup();
                assert_eq!(seen.len(), trace.walked.len(), "a cell twice on the path");
            }
            run.step();
        }
        assert!(run.finish().best.is_some());
    }

    #[test]
    fn a_traced_ant_walks_the_path_the_untraced_walk_gives() {
        let map = map_from_rows(&["........", ".@@@@@..", "......@.", ".@@@..@.", "...@...."]);
        // The peers' variants too: with the local update the trace replays the ants before.
        for name in [
            "aco",
            "diaco",
            "diaco+",
            "aco+local-update",
            "aco+edge-pheromone",
            "aco+loop-erase",
            "diaco+local-update+edge-pheromone",
        ] {
            let mut params = small(algorithm_switches(name).unwrap());
            params.alpha = 1.3;
            let colony = Colony::new(&map, params.clone()).unwrap();
            let mut run = colony.start(5);
            // The same seed never traced: tracing must leave the run exactly as it was.
            let mut untraced = colony.start(5);
            for iteration in 1..=4 {
                let traces: Vec<AntTrace> = (1..=params.ants)
                    .map(|ant| run.trace_next_ant(ant).unwrap())
                    .collect();
                let record = run.step().cloned();
                let untouched = untraced.step().cloned();
                assert_eq!(record, untouched, "{name}: tracing changes nothing");
                assert_eq!(run.pheromone(), untraced.pheromone(), "{name}");
                let arrived: Vec<Vec<Cell>> = traces
                    .iter()
                    .filter(|t| t.fate == AntFate::Arrived)
                    .map(|t| t.deposited.clone())
                    .collect();
                assert_eq!(
                    arrived,
                    run.last_ant_paths(),
                    "{name}, iteration {iteration}"
                );
                assert_eq!(Some(arrived.len()), record.map(|r| r.successes));
                for trace in &traces {
                    assert_eq!(trace.iteration, iteration);
                    assert_eq!(trace.walked.first(), Some(&map.start()));
                    for step in &trace.moves {
                        let sum: f64 = step.candidates.iter().map(|c| c.probability).sum();
                        assert!((sum - 1.0).abs() < 1e-9, "{sum}");
                        for c in &step.candidates {
                            let product = c.tau_part * c.eta_part;
                            assert!((product - c.weight).abs() <= 1e-12 * c.weight.max(1.0));
                        }
                        if let Choice::Roulette { draw } = step.choice {
                            // The draw falls into the chosen move's slice of the wheel.
                            let mut below = 0.0;
                            let slice = step.candidates.iter().find_map(|c| {
                                below += c.weight;
                                (c.cell == step.to).then_some((below - c.weight, below))
                            });
                            let (lo, hi) = slice.unwrap();
                            assert!(lo <= draw && draw < hi + 1e-12, "{lo} {draw} {hi}");
                        }
                    }
                }
            }
            assert!(run.trace_next_ant(0).is_none());
            assert!(run.trace_next_ant(params.ants + 1).is_none());
            let again = colony.trace_ant(5, 2, 3).unwrap();
            let mut replay = colony.start(5);
            replay.step();
            assert_eq!(Some(again), replay.trace_next_ant(3));
        }
    }

    #[test]
    fn the_walks_of_dead_ants_are_kept_on_request_and_change_nothing() {
        // A small map (ants walked one by one) and one of 64 × 64 cells (on every core), both
        // with a dead-end pocket next to the start.
        let small_map = map_from_rows(&[
            "..@......",
            "..@.@@@@.",
            "..@.@..@.",
            "....@.@@.",
            "@@@@@@@@.",
        ]);
        let mut large_map = GridMap::new("t", 64, 64).unwrap();
        for row in 0..60 {
            large_map.set_blocked(Cell::new(2, row), true);
        }
        assert!(large_map.len() >= PARALLEL_ANTS_MIN_CELLS);
        for (map, iterations) in [(&small_map, 4), (&large_map, 2)] {
            let params = Parameters {
                ants: 8,
                iterations,
                switches: Switches::NONE,
                ..Parameters::default()
            };
            let colony = Colony::new(map, params).unwrap();
            let (mut plain, mut keeping) = (colony.start(2), colony.start(2));
            keeping.keep_dead_ant_paths(true);
            let mut died = 0;
            for iteration in 1..=iterations {
                let record = plain.step().cloned().unwrap();
                assert_eq!(
                    keeping.step(),
                    Some(&record),
                    "keeping the dead changes nothing"
                );
                assert!(plain.last_dead_ant_paths().is_empty());
                let dead = keeping.last_dead_ant_paths();
                assert_eq!(dead.len() + record.successes, 8, "iteration {iteration}");
                let traces: Vec<Vec<Cell>> = (1..=8)
                    .filter_map(|ant| colony.trace_ant(2, iteration, ant))
                    .filter(|t| t.fate != AntFate::Arrived)
                    .map(|t| t.walked)
                    .collect();
                assert_eq!(dead, traces, "the dead ants' walks, in ant order");
                died += dead.len();
            }
            assert!(died > 0, "{}×{}", map.width(), map.height());
        }
    }

    #[test]
    fn classic_aco_ants_die_in_dead_ends_and_the_trace_says_so() {
        // A dead-end pocket next to the start: without backtracking some ants enter and die.
        let map = map_from_rows(&[
            "..@......",
            "..@.@@@@.",
            "..@.@..@.",
            "....@.@@.",
            "@@@@@@@@.",
        ]);
        let colony = Colony::new(&map, small(Switches::NONE)).unwrap();
        let fates: Vec<AntFate> = (1..=8)
            .filter_map(|ant| colony.trace_ant(1, 1, ant))
            .map(|t| t.fate)
            .collect();
        assert_eq!(fates.len(), 8);
        assert!(fates.contains(&AntFate::DeadEnd), "{fates:?}");
    }

    #[test]
    fn all_switches_off_is_classic_aco() {
        let map = GridMap::new("t", 8, 8).unwrap();
        let aco = Parameters::for_algorithm("aco").unwrap();
        let mut diaco = Parameters::for_algorithm("diaco").unwrap();
        for switch in Switch::ALL {
            diaco.switches.set(switch, false);
        }
        assert_eq!(aco, diaco);
        let small = |params: Parameters| Parameters {
            ants: 10,
            iterations: 10,
            ..params
        };
        let a = Colony::new(&map, small(aco)).unwrap().run(7);
        let b = Colony::new(&map, small(diaco)).unwrap().run(7);
        assert_eq!(a, b);
    }

    #[test]
    fn same_seed_same_run_and_seeds_differ() {
        let map = map_from_rows(&["........", ".@@@@@..", "......@.", ".@@@..@.", "...@...."]);
        let colony = Colony::new(&map, small(algorithm_switches("diaco").unwrap())).unwrap();
        let first = colony.run(11);
        assert_eq!(first, colony.run(11));
        let parallel: Vec<RunResult> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..2).map(|_| scope.spawn(|| colony.run(11))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert!(parallel.iter().all(|run| *run == first));
        assert!(first.best.is_some());
        assert_eq!(first.history.iterations.len(), 12);
        assert_eq!(first.history.snapshots.len(), 13);
    }

    #[test]
    fn weights_computed_a_tile_at_a_time_give_the_run_the_whole_map_gives() {
        let map = crate::map::generate::random_obstacles(80, 70, 0.15, 9).unwrap();
        for name in ["diaco", "diaco+"] {
            let params = Parameters {
                ants: 12,
                iterations: 12,
                ..Parameters::for_algorithm(name).unwrap()
            };
            let colony = Colony::new(&map, params).unwrap();
            let tiled = colony.run(5);
            let mut whole = colony.start(5);
            assert!(
                whole.weights.tiles.is_some(),
                "{name}: a large map with beta_decay"
            );
            whole.weights.tiles = None;
            whole.weights.per_cell = vec![[0.0; 2]; map.len()];
            whole.eta_pow = vec![[0.0; 2]; map.len()];
            let whole = whole.finish();
            assert!(tiled.ant_steps > 0, "{name}");
            assert_eq!(tiled, whole, "{name}");
            let pheromone = |run: &RunResult| -> Vec<u32> {
                let last = run.history.snapshots.last().unwrap();
                last.values.iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(pheromone(&tiled), pheromone(&whole), "{name}");
        }
    }

    #[test]
    fn large_maps_give_the_same_run_on_any_number_of_threads() {
        let map = crate::map::generate::random_obstacles(64, 64, 0.1, 4).unwrap();
        assert!(map.len() >= PARALLEL_ANTS_MIN_CELLS);
        let params = Parameters {
            ants: 6,
            iterations: 3,
            ..Parameters::for_algorithm("diaco+").unwrap()
        };
        let colony = Colony::new(&map, params).unwrap();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| colony.run(8))
        };
        let single = on(1);
        assert!(single.best.is_some());
        assert_eq!(single, on(3));
    }

    #[test]
    fn dead_ends_discard_or_backtrack() {
        // A cul-de-sac to the right of the start: discarded ants die in it, backtracking
        // ants come back out.
        let map = map_from_rows(&["..@@@", ".@...", ".@.@.", "...@."]);
        let mut map = map;
        map.set_goal(Cell::new(4, 3)).unwrap();
        for switches in [Switches::NONE, Switches::only(&[Switch::Backtrack])] {
            let colony = Colony::new(&map, small(switches)).unwrap();
            let run = colony.run(5);
            let best = run.best.expect("the goal is reachable");
            assert_eq!(best.cells.first(), Some(&map.start()));
            assert_eq!(best.cells.last(), Some(&map.goal()));
        }
    }

    #[test]
    fn start_equal_to_goal_is_a_zero_length_path() {
        let mut map = GridMap::new("t", 3, 3).unwrap();
        map.set_goal(map.start()).unwrap();
        let colony = Colony::new(&map, small(Switches::only(&Switch::ALL))).unwrap();
        let run = colony.run(1);
        assert_eq!(run.best.map(|p| p.length), Some(0.0));
        assert!(
            run.history
                .snapshots
                .iter()
                .all(|s| s.values.iter().all(|v| v.is_finite()))
        );
    }

    #[test]
    fn goal_heuristic_steps_onto_the_goal() {
        let map = GridMap::new("t", 6, 1).unwrap();
        let params = Parameters {
            aco_heuristic: HeuristicKind::Goal,
            ..small(Switches::NONE)
        };
        let run = Colony::new(&map, params).unwrap().run(2);
        assert_eq!(run.best.map(|p| p.length), Some(5.0));
    }

    /// Whether every step of `cells` is a legal move under `rule`.
    fn is_legal_path(map: &GridMap, cells: &[Cell], rule: MoveRule) -> bool {
        cells.windows(2).all(|pair| {
            crate::map::Direction::ALL
                .into_iter()
                .any(|direction| map.can_move(pair[0], direction, rule) == Some(pair[1]))
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(40))]

        /// On random maps with random switches, pheromone stays finite (and at least τ_min on
        /// free cells once the best/worst floor is on), and every returned path is legal and
        /// runs from start to goal.
        #[test]
        fn pheromone_stays_sane_and_paths_stay_legal(
            map_seed in 0u64..1000,
            density in 0.0f64..0.35,
            switch_bits in 0u32..(1 << 17),
            corner_cutting: bool,
            four_neighbours: bool,
            run_seed in 0u64..1000,
            max_cost in 1u8..=9,
        ) {
            let mut map = crate::map::generate::random_obstacles(12, 10, density, map_seed).unwrap();
            crate::map::generate::random_terrain(&mut map, max_cost, map_seed);
            let switches = Switches::only(
                &Switch::ALL
                    .into_iter()
                    .enumerate()
                    .filter(|&(bit, _)| switch_bits & (1 << bit) != 0)
                    .map(|(_, switch)| switch)
                    .collect::<Vec<_>>(),
            );
            let params = Parameters {
                ants: 6,
                iterations: 6,
                allow_corner_cutting: corner_cutting,
                moves: if four_neighbours { 4 } else { 8 },
                switches,
                ..Parameters::default()
            };
            let rule = params.move_rule();
            let colony = Colony::new(&map, params.clone()).unwrap();
            let mut run = colony.start(run_seed);
            while run.step().is_some() {
                for (index, &tau) in run.pheromone().iter().enumerate() {
                    proptest::prop_assert!(tau.is_finite() && tau >= 0.0);
                    if switches.best_worst && colony.is_walkable(index) {
                        proptest::prop_assert!(tau >= params.tau_min());
                    }
                }
            }
            let result = run.finish();
            let paths = result.history.iterations.iter().flat_map(|r| [&r.best_path, &r.worst_path]);
            for path in paths.filter(|p| !p.is_empty()).chain(result.best.as_ref().map(|b| &b.cells)) {
                proptest::prop_assert_eq!(path.first(), Some(&map.start()));
                proptest::prop_assert_eq!(path.last(), Some(&map.goal()));
                proptest::prop_assert!(is_legal_path(&map, path, rule));
            }
            if let Some(best) = &result.best {
                proptest::prop_assert!((best.length - path_length(&best.cells)).abs() < 1e-9);
                let optimum = crate::plan::astar::astar(&map, map.start(), map.goal(), rule);
                let cost = best.cost(&map);
                proptest::prop_assert!(optimum.is_some_and(|o| cost >= o.cost(&map) - 1e-9));
                // L_k is the path's cost: the best so far is the best path's cost.
                let best_so_far = result.history.iterations.last().and_then(|r| r.best_so_far);
                proptest::prop_assert!(best_so_far.is_some_and(|b| (b - cost).abs() < 1e-9));
            }
        }
    }

    /// On both terrain teaching maps `diaco` and `diaco+` take the cheaper route, as A* does:
    /// their best path costs less than the shortest path does, over a longer way.
    #[test]
    fn colonies_prefer_the_cheaper_route_on_the_terrain_maps() {
        let rule = MoveRule::NoCornerCutting;
        for example in crate::map::examples::EXAMPLES
            .iter()
            .filter(|e| e.label.contains("terrain"))
        {
            let map = example.load().unwrap();
            let unweighted = map.without_costs();
            let shortest_path =
                crate::plan::astar::astar(&unweighted, map.start(), map.goal(), rule).unwrap();
            let shortest = shortest_path.cost(&map);
            let optimum = crate::plan::astar::astar(&map, map.start(), map.goal(), rule)
                .unwrap()
                .cost(&map);
            for algorithm in ["diaco", "diaco+"] {
                let params = Parameters::for_algorithm(algorithm).unwrap();
                let best = Colony::new(&map, params).unwrap().run(1).best.unwrap();
                let cost = best.cost(&map);
                let label = format!("{} {algorithm}", example.label);
                assert!(cost >= optimum - 1e-9, "{label}: {cost} < {optimum}");
                assert!(
                    cost < (optimum + shortest) / 2.0,
                    "{label}: {cost}, shortest {shortest}"
                );
                assert!(best.length > shortest_path.length, "{label}");
            }
        }
    }

    /// `diaco+` on a maze far larger than the 20×20 maps, where the faithful colonies lose
    /// their ants: the obstacle-aware progress heuristic leads them along the corridors.
    #[test]
    fn diaco_plus_finds_the_optimum_in_a_wide_maze_where_diaco_fails() {
        let map = crate::map::generate::wide_maze(96, 96, 6, 2).unwrap();
        let rule = MoveRule::NoCornerCutting;
        let optimum = crate::plan::astar::astar(&map, map.start(), map.goal(), rule).unwrap();
        let plus = Parameters {
            ants: 10,
            iterations: 20,
            ..Parameters::for_algorithm("diaco+").unwrap()
        };
        let result = Colony::new(&map, plus).unwrap().run(1);
        let best = result.best.unwrap();
        assert!(
            best.length <= optimum.length * 1.01,
            "{} vs {}",
            best.length,
            optimum.length
        );
        let faithful = Parameters {
            ants: 10,
            iterations: 5,
            ..Parameters::for_algorithm("diaco").unwrap()
        };
        assert!(Colony::new(&map, faithful).unwrap().run(1).best.is_none());
    }

    #[test]
    fn early_stop_ends_the_run_after_patience_iterations_without_progress() {
        let map = crate::map::default_map().unwrap();
        let params = Parameters {
            ants: 10,
            iterations: 200,
            patience: 5,
            switches: Switches::only(&[Switch::Heuristic, Switch::Backtrack, Switch::EarlyStop]),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params).unwrap();
        let mut run = colony.start(4);
        while run.step().is_some() {}
        assert!(run.stopped_early());
        let history = run.history();
        let last = history.iterations.len();
        assert!(last < 200);
        let mut previous = None;
        let mut last_gain = 0;
        for record in &history.iterations {
            if record.best_so_far != previous {
                last_gain = record.iteration;
            }
            previous = record.best_so_far;
        }
        assert_eq!(
            last,
            last_gain + 5,
            "stops 5 iterations after the last gain"
        );
        assert_eq!(history.snapshots.last().unwrap().iteration, last);
        let again = colony.run(4);
        assert_eq!(again.history, *history, "an early stop is deterministic");
    }

    #[test]
    fn max_min_keeps_pheromone_within_its_bounds() {
        let map = crate::map::default_map().unwrap();
        let params = Parameters {
            ants: 10,
            iterations: 15,
            switches: Switches::only(&[Switch::Heuristic, Switch::MaxMin, Switch::Backtrack]),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params.clone()).unwrap();
        let mut run = colony.start(2);
        while let Some(record) = run.step() {
            let Some(best) = record.best_so_far else {
                continue;
            };
            let ceiling = params.ants as f64 * params.q / (params.rho * best);
            let floor = params.mmas_ratio * ceiling;
            for (index, &tau) in run.pheromone().iter().enumerate() {
                if map.is_free(map.cell_at(index)) {
                    assert!(
                        tau >= floor * (1.0 - 1e-12) && tau <= ceiling * (1.0 + 1e-12),
                        "{tau}"
                    );
                }
            }
        }
    }

    #[test]
    fn filled_cells_are_never_entered_and_geodesic_init_favours_the_route() {
        let map = map_from_rows(&["..........", ".@@@@@@@..", ".@.@.@.@..", ".........."]);
        let params = Parameters {
            ants: 10,
            iterations: 5,
            ..Parameters::for_algorithm("diaco+").unwrap()
        };
        let (walked, filled) = crate::plan::guidance::fill_dead_ends(
            &map,
            params.move_rule(),
            &[map.start(), map.goal()],
        );
        assert!(filled > 0);
        let colony = Colony::new(&map, params).unwrap();
        for index in 0..map.len() {
            assert_eq!(
                colony.is_walkable(index),
                walked.is_free(walked.cell_at(index)),
                "the ants walk the filled map"
            );
        }
        let result = colony.run(3);
        for record in &result.history.iterations {
            for cell in record.best_path.iter().chain(&record.worst_path) {
                assert!(walked.is_free(*cell), "{cell} was filled");
            }
        }
        for (index, &tau) in colony.initial_pheromone().iter().enumerate() {
            if walked.is_blocked(walked.cell_at(index)) {
                assert_eq!(tau, 0.0);
            }
        }
    }
}
