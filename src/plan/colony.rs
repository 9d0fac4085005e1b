//! The ant colony engine shared by classic ACO (SPEC §2) and DIACO (SPEC §3): one engine whose
//! switches add DIACO's improvements one at a time, so DIACO with every switch off *is* classic
//! ACO, bit for bit.
//!
//! Pheromone lives on cells. Within an iteration it does not change (every deposit is collected
//! and applied once, after all ants), so the transition weights `τ_j^α · η_ij^β` are computed
//! once per iteration for a straight and a diagonal step onto every cell; an ant step then reads
//! its cell's legal moves from the [`MoveGraph`], sums at most eight precomputed numbers and
//! allocates nothing. Every ant of every iteration draws from its
//! own random stream, so a run depends only on the map, the parameters and the seed.

use rayon::prelude::*;

use crate::map::{GridMap, MapError};
use crate::rng::Pcg32;

use super::GridPath;
use super::apf::ForceField;
use super::diffusion::DiffusionKernel;
use super::graph::MoveGraph;
use super::guidance::{band_factors, band_of, distance_field, fill_dead_ends, progress_ln_eta};
use super::history::{History, IterationRecord};
use super::params::{HeuristicKind, ParamError, Parameters};

/// Why a colony could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ColonyError {
    /// A parameter is out of range.
    #[error(transparent)]
    Parameters(#[from] ParamError),
    /// The map's start or goal is unusable.
    #[error(transparent)]
    Map(#[from] MapError),
}

/// The straight-line distance between the centres of two cells, in cell units.
fn euclid(width: usize, a: usize, b: usize) -> f64 {
    let (ac, ar) = ((a % width) as f64, (a / width) as f64);
    let (bc, br) = ((b % width) as f64, (b / width) as f64);
    (ac - bc).hypot(ar - br)
}

/// Initial pheromone of a free cell j. Classic ACO: `τ0`. With the `init` switch (SPEC §3.1):
/// `τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG)` — more near the straight segment S–G and away
/// from obstacles. Where `d_Sj + d_jG` is 0 (start = goal = j) the distance factor is 1; where
/// it is not finite (obstacle-aware distances on a map whose start cannot reach its goal) it
/// is 0.
pub fn initial_pheromone(
    tau0: f64,
    n_exit: u8,
    d_sj: f64,
    d_jg: f64,
    d_sg: f64,
    init: bool,
) -> f64 {
    if !init {
        return tau0;
    }
    let detour = d_sj + d_jg;
    let closeness = if detour > 0.0 { d_sg / detour } else { 1.0 };
    let closeness = if closeness.is_finite() {
        closeness
    } else {
        0.0
    };
    tau0 * (f64::from(n_exit) / 8.0) * closeness
}

/// The heuristic `η_ij` for a step of length `d_ij` onto a cell at distance `d_jg` from the
/// goal: `1/d_ij` (step), `1/d_jG` (goal; infinite at the goal) or `1/(ω1·d_ij + ω2·d_jG)`
/// (DIACO's weighted heuristic, SPEC §3.2).
pub fn heuristic(kind: HeuristicKind, d_ij: f64, d_jg: f64, omega1: f64, omega2: f64) -> f64 {
    match kind {
        HeuristicKind::Step => 1.0 / d_ij,
        HeuristicKind::Goal => 1.0 / d_jg,
        HeuristicKind::Weighted => 1.0 / (omega1 * d_ij + omega2 * d_jg),
    }
}

/// The heuristic factor at iteration `k` (from 0) of `iterations`: `β0` for classic ACO, or
/// with `beta_decay` (SPEC §3.3) `β(k) = β0 · (1 − ξ·k/K)`.
pub fn beta_at(beta0: f64, xi: f64, k: usize, iterations: usize, decay: bool) -> f64 {
    if decay {
        beta0 * (1.0 - xi * k as f64 / iterations as f64)
    } else {
        beta0
    }
}

/// What an ant whose path has length `length` leaves on a cell with `n_obs` obstacle
/// neighbours: `Q/L` (eq. 2), or with the `deposit` switch (SPEC §3.4)
/// `(Q/L) · (1 − μ·n_obs/8)`. A zero-length path (start = goal) leaves nothing.
pub fn deposit_amount(q: f64, length: f64, n_obs: u8, mu: f64, obstacle_aware: bool) -> f64 {
    if length <= 0.0 {
        return 0.0;
    }
    let share = q / length;
    if obstacle_aware {
        share * (1.0 - mu * f64::from(n_obs) / 8.0)
    } else {
        share
    }
}

/// The best/worst gain at iteration `k` (from 0): `λ(k) = λ0 + (λ1 − λ0)·k/(K − 1)`
/// (SPEC §3.5); `λ0` when the run has one iteration.
pub fn gain_at(lambda0: f64, lambda1: f64, k: usize, iterations: usize) -> f64 {
    if iterations <= 1 {
        return lambda0;
    }
    lambda0 + (lambda1 - lambda0) * k as f64 / (iterations - 1) as f64
}

/// The best/worst adjustment `λ(k)·m·Q/L` (SPEC §3.5): added on the iteration's best path,
/// subtracted on its worst path (off the best one). Zero for a zero-length path.
pub fn best_worst_amount(gain: f64, ants: usize, q: f64, length: f64) -> f64 {
    if length <= 0.0 {
        return 0.0;
    }
    gain * ants as f64 * q / length
}

/// The global update of eq. 3: `τ ← (1 − ρ)·τ + Δτ`.
pub fn evaporate(tau: f64, rho: f64, deposit: f64) -> f64 {
    (1.0 - rho) * tau + deposit
}

/// What a run that no ant finished says, the same words in the CLI (exit 4) and the app:
/// `no ant reached the goal in K iterations (A* finds a path of length L)`.
pub fn no_ant_arrived(iterations: usize, optimal_length: f64) -> String {
    format!(
        "no ant reached the goal in {iterations} iterations (A* finds a path of length {optimal_length:.6})"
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

/// A planner for one map with one parameter set: the move table, heuristic tables, initial
/// pheromone and (with `diffusion`) the potential field and diffusion kernel, all computed
/// once. Run it with as many seeds as you like, from any number of threads.
#[derive(Debug, Clone)]
pub struct Colony<'map> {
    map: &'map GridMap,
    /// The map with its dead ends filled, when `fill_dead_ends` is on: what the ants walk on.
    filled: Option<(GridMap, usize)>,
    params: Parameters,
    graph: MoveGraph,
    /// The band of each cell's goal distance, when the progress heuristic is on.
    bands: Option<Vec<u32>>,
    /// The goal distance `h` of each cell, kept for the η layer when the progress heuristic
    /// is on (its per-cell `ln η` is banded and would draw a sawtooth).
    progress_distance: Option<Vec<f64>>,
    field: Option<ForceField>,
    kernel: Option<DiffusionKernel>,
    /// `ln η` of a step onto each cell: `[straight, diagonal]`.
    ln_eta: Vec<[f64; 2]>,
    deposit_factor: Vec<f64>,
    initial_tau: Vec<f64>,
    free: Vec<bool>,
    start: usize,
    goal: usize,
    /// The goal heuristic is infinite at the goal: an ant next to it steps onto it.
    goal_absorbs: bool,
    step_limit: usize,
}

impl<'map> Colony<'map> {
    /// Sets up a colony on `map` after checking `params` and the map's endpoints.
    pub fn new(map: &'map GridMap, params: Parameters) -> Result<Self, ColonyError> {
        params.validate()?;
        map.validate()?;
        let switches = params.switches;
        let filled = switches
            .fill_dead_ends
            .then(|| fill_dead_ends(map, params.move_rule(), &[map.start(), map.goal()]));
        let walked = filled.as_ref().map_or(map, |(filled, _)| filled);
        let width = map.width();
        let start = map.index(map.start());
        let goal = map.index(map.goal());
        let graph = MoveGraph::new(walked, params.move_rule());
        let kind = params.heuristic_kind();
        let cells = 0..map.len();
        let goal_field =
            (switches.geodesic || switches.step_budget).then(|| distance_field(&graph, goal));
        let start_field =
            (switches.geodesic && switches.init).then(|| distance_field(&graph, start));
        let geodesic = |field: &Option<Vec<f64>>, from: usize, j: usize| match field {
            Some(field) if switches.geodesic => field[j],
            _ => euclid(width, from, j),
        };
        let goal_distance: Vec<f64> = cells
            .clone()
            .map(|j| geodesic(&goal_field, goal, j))
            .collect();
        // A cell from which the goal cannot be reached is a wall for the ants.
        let free: Vec<bool> = cells
            .clone()
            .map(|i| walked.is_free(walked.cell_at(i)) && goal_distance[i].is_finite())
            .collect();
        let ln_eta = cells
            .clone()
            .map(|j| {
                let d_jg = goal_distance[j];
                [1.0, std::f64::consts::SQRT_2].map(|step| {
                    if !free[j] {
                        0.0
                    } else if switches.progress {
                        progress_ln_eta(params.kappa, step, d_jg)
                    } else if kind == HeuristicKind::Goal && j == goal {
                        0.0
                    } else {
                        heuristic(kind, step, d_jg, params.omega1, params.omega2).ln()
                    }
                })
            })
            .collect();
        let bands = switches
            .progress
            .then(|| goal_distance.iter().map(|&h| band_of(h)).collect());
        let n_exit: Vec<u8> = cells
            .clone()
            .map(|i| walked.n_exit(walked.cell_at(i)))
            .collect();
        let deposit_factor = n_exit
            .iter()
            .map(|&exits| deposit_amount(1.0, 1.0, 8 - exits, params.mu, switches.deposit))
            .collect();
        let d_sg = geodesic(&goal_field, goal, start);
        let initial_tau = cells
            .clone()
            .map(|j| {
                if !free[j] {
                    return 0.0;
                }
                initial_pheromone(
                    params.tau0,
                    n_exit[j],
                    geodesic(&start_field, start, j),
                    goal_distance[j],
                    d_sg,
                    switches.init,
                )
            })
            .collect();
        let (field, kernel) = if switches.diffusion {
            let field = ForceField::new(walked, &params);
            let kernel = DiffusionKernel::new(walked, &params, &field);
            (Some(field), Some(kernel))
        } else {
            (None, None)
        };
        let shortest = goal_field
            .as_ref()
            .map_or(f64::INFINITY, |field| field[start]);
        let step_limit = if switches.step_budget && shortest.is_finite() {
            ((params.step_factor * shortest).ceil() as usize).clamp(1, map.len())
        } else {
            map.len()
        };
        Ok(Self {
            map,
            filled,
            goal_absorbs: kind == HeuristicKind::Goal && params.beta > 0.0 && !switches.progress,
            step_limit,
            params,
            graph,
            bands,
            progress_distance: switches.progress.then_some(goal_distance),
            field,
            kernel,
            ln_eta,
            deposit_factor,
            initial_tau,
            free,
            start,
            goal,
        })
    }

    /// The map this colony plans on.
    pub fn map(&self) -> &'map GridMap {
        self.map
    }

    /// The parameters of this colony.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The potential field, when diffusion is on.
    pub fn force_field(&self) -> Option<&ForceField> {
        self.field.as_ref()
    }

    /// The diffusion kernel, when diffusion is on.
    pub fn diffusion_kernel(&self) -> Option<&DiffusionKernel> {
        self.kernel.as_ref()
    }

    /// The initial pheromone of every cell, row-major (0 on obstacles).
    pub fn initial_pheromone(&self) -> &[f64] {
        &self.initial_tau
    }

    /// The most steps (moves and backtracks) one ant may take: `W·H`, or with `step_budget`
    /// `⌈s·L_SG⌉` (at most `W·H`).
    pub fn step_limit(&self) -> usize {
        self.step_limit
    }

    /// Whether the ants may enter cell `index`: free, not filled, and (with `geodesic`) one
    /// from which the goal can be reached.
    pub fn is_walkable(&self, index: usize) -> bool {
        self.free[index]
    }

    /// How many cells dead-end filling turned into walls (0 with the switch off).
    pub fn filled_cells(&self) -> usize {
        self.filled.as_ref().map_or(0, |(_, count)| *count)
    }

    /// The map the ants walk on: the map itself, or with `fill_dead_ends` the filled copy.
    pub fn walked_map(&self) -> &GridMap {
        self.filled.as_ref().map_or(self.map, |(filled, _)| filled)
    }

    /// One ant's walk from start with this iteration's `weights`: returns whether it reached
    /// the goal (its cells in `scratch.path`) and how many steps it took. The roulette wheel runs in two passes over the (at most eight) moves,
    /// clockwise from north: one sums the weights of the moves not in the taboo list, the
    /// other stops where the running sum first exceeds the random draw.
    ///
    /// With the progress heuristic each weight is also multiplied by the factor of the band
    /// difference between the target and the current cell (see [`progress_ln_eta`]).
    fn walk(&self, weights: &Weights, scratch: &mut AntScratch, rng: &mut Pcg32) -> (bool, usize) {
        match &self.bands {
            Some(bands) => self.walk_with::<true>(weights, bands, scratch, rng),
            None => self.walk_with::<false>(weights, &[], scratch, rng),
        }
    }

    /// [`Colony::walk`], with or without band factors.
    fn walk_with<const BANDED: bool>(
        &self,
        weights: &Weights,
        bands: &[u32],
        scratch: &mut AntScratch,
        rng: &mut Pcg32,
    ) -> (bool, usize) {
        let colony = self;
        let (factors, weights) = (weights.band_factors, weights.per_cell.as_slice());
        let graph = &colony.graph;
        let backtrack = colony.params.switches.backtrack;
        scratch.next_ant();
        let stamp = scratch.stamp;
        let taboo = &mut scratch.taboo;
        let path = &mut scratch.path;
        let mut current = colony.start;
        path.push(current as u32);
        taboo[current] = stamp;
        let mut steps = 0usize;
        let reached = loop {
            if current == colony.goal {
                break true;
            }
            if steps >= colony.step_limit {
                break false;
            }
            steps += 1;
            // Pass one, without branches: an illegal move looks at the current cell instead,
            // which is always in the taboo list, so it adds nothing.
            let moves = graph.mask(current);
            let mut cumulative = [0.0f64; 8];
            let mut total = 0.0;
            let mut open = 0u8;
            for (direction, running) in cumulative.iter_mut().enumerate() {
                let target = if moves & (1 << direction) != 0 {
                    graph.neighbour(current, direction)
                } else {
                    current
                };
                let allowed = taboo[target] != stamp;
                let mut weight = weights[target][direction & 1];
                if BANDED {
                    let delta = bands[target].wrapping_add(1).wrapping_sub(bands[current]);
                    weight *= factors[(delta as usize).min(2)];
                }
                total += if allowed { weight } else { 0.0 };
                *running = total;
                open |= u8::from(allowed) << direction;
            }
            let is_open = |direction: usize| open & (1 << direction) != 0;
            let next = if open == 0 {
                if !backtrack {
                    break false;
                }
                // The popped cell stays in the taboo list: it is dead for this ant.
                path.pop();
                match path.last() {
                    Some(&previous) => {
                        current = previous as usize;
                        continue;
                    }
                    None => break false,
                }
            } else if colony.goal_absorbs
                && (0..8).any(|d| is_open(d) && graph.neighbour(current, d) == colony.goal)
            {
                colony.goal
            } else if total > 0.0 && total.is_finite() {
                // Pass two: the first direction whose running sum exceeds the draw, which is
                // an open one with a positive weight; rounding can leave none, then the last
                // open direction is taken.
                let r = rng.next_f64() * total;
                let below = cumulative.iter().filter(|&&running| running <= r).count();
                let direction = if below < 8 {
                    below
                } else {
                    7 - open.leading_zeros() as usize
                };
                graph.neighbour(current, direction)
            } else {
                // Every weight underflowed to zero (or overflowed): choose uniformly.
                let pick = rng.below(open.count_ones()) as usize;
                (0..8)
                    .filter(|&d| is_open(d))
                    .nth(pick)
                    .map_or(current, |d| graph.neighbour(current, d))
            };
            taboo[next] = stamp;
            path.push(next as u32);
            current = next;
        };
        (reached, steps)
    }

    /// Appends the path of the ant in `scratch` to `out`, straightened if the switch is on.
    fn append_final_path(&self, scratch: &mut AntScratch, out: &mut Vec<u32>) {
        if self.params.switches.straighten {
            straighten(
                &self.graph,
                &scratch.path,
                &mut scratch.on_path,
                &mut scratch.position,
                scratch.stamp,
                out,
            );
        } else {
            out.extend_from_slice(&scratch.path);
        }
    }

    /// A run with `seed`, ready to be stepped one iteration at a time.
    pub fn start(&self, seed: u64) -> ColonyRun<'_, 'map> {
        ColonyRun::new(self, seed)
    }

    /// A whole run with `seed`.
    pub fn run(&self, seed: u64) -> RunResult {
        let mut run = self.start(seed);
        while run.step().is_some() {}
        run.finish()
    }
}

/// The transition weights of one iteration: `τ_j^α · η^β(k)` of a straight and a diagonal
/// step onto every cell and, for the progress heuristic, the factors of a step into the band
/// below, the same band and the band above.
#[derive(Debug, Clone)]
struct Weights {
    per_cell: Vec<[f64; 2]>,
    band_factors: [f64; 3],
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

/// The per-ant buffers, allocated once per run and reused by every ant.
#[derive(Debug, Clone)]
struct AntScratch {
    /// `taboo[j] == stamp` while cell j is in the current ant's taboo list.
    taboo: Vec<u32>,
    /// `on_path[j] == stamp` while j is on the current ant's path, at `position[j]`.
    on_path: Vec<u32>,
    position: Vec<u32>,
    stamp: u32,
    path: Vec<u32>,
}

impl AntScratch {
    fn new(cells: usize) -> Self {
        Self {
            taboo: vec![0; cells],
            on_path: vec![0; cells],
            position: vec![0; cells],
            stamp: 0,
            path: Vec::new(),
        }
    }

    /// A fresh taboo list for the next ant, in O(1).
    fn next_ant(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.taboo.fill(0);
            self.on_path.fill(0);
            self.stamp = 1;
        }
        self.path.clear();
    }
}

/// One successful ant of the current iteration: its cells in the iteration's flat buffer.
#[derive(Debug, Clone, Copy)]
struct AntPath {
    begin: usize,
    end: usize,
    length: f64,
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
    /// `η^β(k)` of a straight and a diagonal step onto each cell.
    eta_pow: Vec<[f64; 2]>,
    eta_beta: f64,
    /// This iteration's transition weights.
    weights: Weights,
    /// The last iteration whose best path was shorter than every earlier one (0: none yet).
    last_improvement: usize,
    /// Set when the early stop ended the run before K iterations.
    stopped: bool,
    scratch: AntScratch,
    /// One scratch per share of the ants walked in parallel on large maps.
    parallel_scratch: Vec<AntScratch>,
    ant_cells: Vec<u32>,
    ant_paths: Vec<AntPath>,
    best_marks: Vec<u32>,
    best: Option<(f64, Vec<u32>)>,
    history: History,
    ant_steps: u64,
}

impl<'colony, 'map> ColonyRun<'colony, 'map> {
    fn new(colony: &'colony Colony<'map>, seed: u64) -> Self {
        let cells = colony.map.len();
        let iterations = colony.params.iterations;
        let mut history = History::new(cells, iterations);
        if history.wants_snapshot(0, iterations) {
            history.push_snapshot(0, &colony.initial_tau);
        }
        Self {
            colony,
            seed,
            next_iteration: 0,
            tau: colony.initial_tau.clone(),
            deposit: vec![0.0; cells],
            eta_pow: vec![[0.0; 2]; cells],
            eta_beta: f64::NAN,
            weights: Weights {
                per_cell: vec![[0.0; 2]; cells],
                band_factors: [1.0; 3],
            },
            last_improvement: 0,
            stopped: false,
            scratch: AntScratch::new(cells),
            parallel_scratch: Vec::new(),
            ant_cells: Vec::new(),
            ant_paths: Vec::with_capacity(colony.params.ants),
            best_marks: vec![0; cells],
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

    /// How many iterations have run.
    pub fn iterations_done(&self) -> usize {
        self.next_iteration
    }

    /// Runs the next iteration and returns its record, or `None` once all K have run.
    pub fn step(&mut self) -> Option<&IterationRecord> {
        let params = &self.colony.params;
        let k = self.next_iteration;
        if k >= params.iterations || self.stopped {
            return None;
        }
        self.prepare_weights(k);
        self.ant_cells.clear();
        self.ant_paths.clear();
        let colony = self.colony;
        if colony.map.len() >= PARALLEL_ANTS_MIN_CELLS {
            self.walk_ants_in_parallel(k);
        } else {
            for ant in 0..params.ants {
                let mut rng = Pcg32::new(self.seed, ant_stream(k, ant));
                let (reached, steps) = colony.walk(&self.weights, &mut self.scratch, &mut rng);
                self.ant_steps += steps as u64;
                if reached {
                    let begin = self.ant_cells.len();
                    colony.append_final_path(&mut self.scratch, &mut self.ant_cells);
                    self.close_ant_path(begin);
                }
            }
        }
        self.update_pheromone(k);
        if params.switches.max_min {
            self.apply_max_min(k);
        }
        self.next_iteration += 1;
        let record = self.record(k + 1);
        self.history.push(record);
        self.stopped = params.switches.early_stop
            && k + 1 < params.iterations
            && k + 1 - self.last_improvement >= params.patience;
        if self.stopped || self.history.wants_snapshot(k + 1, params.iterations) {
            self.history.push_snapshot(k + 1, &self.tau);
        }
        self.history.iterations.last()
    }

    /// Whether the early stop ended the run before its K iterations.
    pub fn stopped_early(&self) -> bool {
        self.stopped
    }

    /// The finished run. Iterations not yet stepped are run first.
    pub fn finish(mut self) -> RunResult {
        while self.step().is_some() {}
        let map = self.colony.map;
        let best = self.best.map(|(length, cells)| GridPath {
            cells: cells.iter().map(|&i| map.cell_at(i as usize)).collect(),
            length,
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
        if beta.to_bits() != self.eta_beta.to_bits() {
            if colony.bands.is_some() {
                self.weights.band_factors = band_factors(beta, params.kappa);
            }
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
            let tau_pow = match (free, alpha == 1.0) {
                (false, _) => 0.0,
                (true, true) => tau,
                (true, false) => tau.powf(alpha),
            };
            *weight = eta_pow.map(|eta| tau_pow * eta);
        }
    }

    /// Records the ant path stored in `ant_cells[begin..]` for the deposit.
    fn close_ant_path(&mut self, begin: usize) {
        let length = cells_length(self.colony.map.width(), &self.ant_cells[begin..]);
        self.ant_paths.push(AntPath {
            begin,
            end: self.ant_cells.len(),
            length,
        });
    }

    /// Walks the ants of iteration `k` on every core. Each ant depends only on its own random
    /// stream and the iteration's weights, and the paths are kept in ant order, so the result
    /// is the same as walking them one by one.
    fn walk_ants_in_parallel(&mut self, k: usize) {
        let colony = self.colony;
        let (seed, ants, cells) = (self.seed, colony.params.ants, colony.map.len());
        // One share of the ants per thread, each with a scratch kept for the whole run, so no
        // iteration allocates and clears taboo lists the size of the map.
        let shares = rayon::current_num_threads().clamp(1, ants);
        if self.parallel_scratch.len() < shares {
            self.parallel_scratch
                .resize_with(shares, || AntScratch::new(cells));
        }
        let per_share = ants.div_ceil(shares);
        let weights = &self.weights;
        let walks: Vec<Vec<(Option<Vec<u32>>, usize)>> = self.parallel_scratch[..shares]
            .par_iter_mut()
            .enumerate()
            .map(|(share, scratch)| {
                let first = share * per_share;
                (first..(first + per_share).min(ants))
                    .map(|ant| {
                        let mut rng = Pcg32::new(seed, ant_stream(k, ant));
                        let (reached, steps) = colony.walk(weights, scratch, &mut rng);
                        let path = reached.then(|| {
                            let mut path = Vec::new();
                            colony.append_final_path(scratch, &mut path);
                            path
                        });
                        (path, steps)
                    })
                    .collect()
            })
            .collect();
        for (path, steps) in walks.into_iter().flatten() {
            self.ant_steps += steps as u64;
            if let Some(path) = path {
                let begin = self.ant_cells.len();
                self.ant_cells.extend_from_slice(&path);
                self.close_ant_path(begin);
            }
        }
    }

    /// Deposit (with diffusion), evaporation (eq. 3) and the best/worst update.
    fn update_pheromone(&mut self, k: usize) {
        let colony = self.colony;
        let params = &colony.params;
        self.deposit.fill(0.0);
        for ant in &self.ant_paths {
            let share = deposit_amount(params.q, ant.length, 0, 0.0, false);
            for &cell in &self.ant_cells[ant.begin..ant.end] {
                let cell = cell as usize;
                let amount = share * colony.deposit_factor[cell];
                self.deposit[cell] += amount;
                if let Some(kernel) = &colony.kernel {
                    for entry in kernel.of_index(cell) {
                        self.deposit[entry.target as usize] += amount * entry.weight;
                    }
                }
            }
        }
        for ((tau, &deposit), &free) in self.tau.iter_mut().zip(&self.deposit).zip(&colony.free) {
            if free {
                *tau = evaporate(*tau, params.rho, deposit);
            }
        }
        if !params.switches.best_worst {
            return;
        }
        if let (Some(best), Some(worst)) = (self.best_ant(), self.worst_ant()) {
            let gain = gain_at(params.lambda0, params.lambda1, k, params.iterations);
            let stamp = k as u32 + 1;
            let bonus = best_worst_amount(gain, params.ants, params.q, best.length);
            for &cell in &self.ant_cells[best.begin..best.end] {
                self.tau[cell as usize] += bonus;
                self.best_marks[cell as usize] = stamp;
            }
            let penalty = best_worst_amount(gain, params.ants, params.q, worst.length);
            for &cell in &self.ant_cells[worst.begin..worst.end] {
                if self.best_marks[cell as usize] != stamp {
                    self.tau[cell as usize] -= penalty;
                }
            }
        }
        let floor = params.tau_min();
        for (tau, &free) in self.tau.iter_mut().zip(&colony.free) {
            if free {
                *tau = tau.max(floor);
            }
        }
    }

    /// The MAX–MIN bounds (ours, after Stützle and Hoos 2000): `τ_max = (1 + λ(k))·m·Q/(ρ·L_bs)`,
    /// the level the best-so-far path would settle at if every ant took it (λ only with
    /// `best_worst`), and `τ_min = mmas_ratio·τ_max`.
    fn apply_max_min(&mut self, k: usize) {
        let colony = self.colony;
        let params = &colony.params;
        let iteration_best = self.best_ant().map(|ant| ant.length);
        let best_so_far = self.best.as_ref().map(|(length, _)| *length);
        let Some(length) = [iteration_best, best_so_far]
            .into_iter()
            .flatten()
            .reduce(f64::min)
        else {
            return;
        };
        if length <= 0.0 || params.rho <= 0.0 {
            return;
        }
        let gain = if params.switches.best_worst {
            gain_at(params.lambda0, params.lambda1, k, params.iterations)
        } else {
            0.0
        };
        let ceiling = (1.0 + gain) * params.ants as f64 * params.q / (params.rho * length);
        let floor = params.mmas_ratio * ceiling;
        for (tau, &free) in self.tau.iter_mut().zip(&colony.free) {
            if free {
                *tau = tau.clamp(floor, ceiling);
            }
        }
    }

    /// The first ant with the shortest path this iteration.
    fn best_ant(&self) -> Option<AntPath> {
        self.ant_paths
            .iter()
            .copied()
            .reduce(|best, ant| if ant.length < best.length { ant } else { best })
    }

    /// The first ant with the longest path this iteration.
    fn worst_ant(&self) -> Option<AntPath> {
        self.ant_paths.iter().copied().reduce(|worst, ant| {
            if ant.length > worst.length {
                ant
            } else {
                worst
            }
        })
    }

    /// The statistics of the iteration just run, updating the best so far.
    fn record(&mut self, iteration: usize) -> IterationRecord {
        let map = self.colony.map;
        let best = self.best_ant();
        let worst = self.worst_ant();
        if let Some(ant) = best {
            let improves = self
                .best
                .as_ref()
                .is_none_or(|(length, _)| ant.length < *length);
            if improves {
                self.best = Some((ant.length, self.ant_cells[ant.begin..ant.end].to_vec()));
                self.last_improvement = iteration;
            }
        }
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

/// The length of a legal path of row-major cell indices: straight steps count 1, diagonal √2, summed
/// as `straight + diagonal·√2` so equal paths have bit-equal lengths.
fn cells_length(width: usize, cells: &[u32]) -> f64 {
    let mut straight = 0u64;
    let mut diagonal = 0u64;
    for pair in cells.windows(2) {
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        // Neighbouring cells differ by 1 (east/west), W (north/south) or W ± 1 (diagonal);
        // only on maps two cells wide does W − 1 = 1 need the division to tell them apart.
        let is_diagonal = if width > 2 {
            let difference = a.abs_diff(b);
            difference != 1 && difference != width
        } else {
            a % width != b % width && a / width != b / width
        };
        if is_diagonal {
            diagonal += 1;
        } else {
            straight += 1;
        }
    }
    straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2
}

/// Our path straightening (SPEC §3.7, after Liu 2017's geometric optimisation): from each cell,
/// jump to the furthest later cell of the path that is a legal neighbour, cutting the detour in
/// between. Appends the shortened path to `out`. `on_path`/`position` are per-cell buffers
/// marked with `stamp`.
fn straighten(
    graph: &MoveGraph,
    path: &[u32],
    on_path: &mut [u32],
    position: &mut [u32],
    stamp: u32,
    out: &mut Vec<u32>,
) {
    for (index, &cell) in path.iter().enumerate() {
        on_path[cell as usize] = stamp;
        position[cell as usize] = index as u32;
    }
    let Some(&first) = path.first() else {
        return;
    };
    out.push(first);
    let mut at = 0usize;
    while at + 1 < path.len() {
        let mut furthest = at + 1;
        for (target, _) in graph.moves(path[at] as usize) {
            if on_path[target] == stamp {
                furthest = furthest.max(position[target] as usize);
            }
        }
        out.push(path[furthest]);
        at = furthest;
    }
}

/// What the app's layers show of a colony: fields per cell.
impl Colony<'_> {
    /// The heuristic η of a straight step onto each cell (0 on obstacles), row-major. With
    /// the progress heuristic, whose η depends on the cell a step leaves, the factor
    /// `exp(−κ·(h_j − h_S))` that a cell's goal distance gives every step onto it, relative to
    /// the start (its exponent clamped to ±700 so it stays finite).
    pub fn heuristic_field(&self) -> Vec<f64> {
        if let Some(distance) = &self.progress_distance {
            let from_start = distance[self.start];
            let kappa = self.params.kappa;
            return distance
                .iter()
                .zip(&self.free)
                .map(|(&h, &free)| {
                    if free {
                        (-kappa * (h - from_start)).clamp(-700.0, 700.0).exp()
                    } else {
                        0.0
                    }
                })
                .collect();
        }
        self.ln_eta
            .iter()
            .zip(&self.free)
            .map(|(&[straight, _], &free)| if free { straight.exp() } else { 0.0 })
            .collect()
    }
}

/// What the app's layers show of a run in progress.
impl ColonyRun<'_, '_> {
    /// The cells of the best path found so far (empty before any ant reached the goal).
    pub fn best_path_cells(&self) -> Vec<crate::map::Cell> {
        let map = self.colony.map;
        self.best
            .as_ref()
            .map(|(_, cells)| cells.iter().map(|&i| map.cell_at(i as usize)).collect())
            .unwrap_or_default()
    }

    /// The paths of the ants that reached the goal in the last iteration.
    pub fn last_ant_paths(&self) -> Vec<Vec<crate::map::Cell>> {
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
    use crate::map::{Cell, MoveRule, path_length};
    use crate::plan::params::{Switch, Switches, algorithm_switches};

    const SQRT_2: f64 = std::f64::consts::SQRT_2;

    fn small(switches: Switches) -> Parameters {
        Parameters {
            ants: 8,
            iterations: 12,
            switches,
            ..Parameters::default()
        }
    }

    #[test]
    fn initial_pheromone_formula() {
        assert_eq!(initial_pheromone(1.0, 3, 2.0, 5.0, 6.0, false), 1.0);
        // τ0 · (6/8) · 6/(2 + 5)
        let tau = initial_pheromone(2.0, 6, 2.0, 5.0, 6.0, true);
        assert!((tau - 2.0 * 0.75 * 6.0 / 7.0).abs() < 1e-15);
        // On the segment S–G with no obstacle around: τ0.
        assert_eq!(initial_pheromone(1.0, 8, 3.0, 4.0, 7.0, true), 1.0);
        assert_eq!(initial_pheromone(1.0, 8, 0.0, 0.0, 0.0, true), 1.0);
    }

    #[test]
    fn heuristic_formulas() {
        assert_eq!(heuristic(HeuristicKind::Step, 2.0, 9.0, 1.0, 1.0), 0.5);
        assert_eq!(heuristic(HeuristicKind::Goal, 2.0, 4.0, 1.0, 1.0), 0.25);
        let eta = heuristic(HeuristicKind::Weighted, SQRT_2, 3.0, 2.0, 0.5);
        assert!((eta - 1.0 / (2.0 * SQRT_2 + 1.5)).abs() < 1e-15);
        assert!(heuristic(HeuristicKind::Weighted, 1.0, 0.0, 1.0, 1.0).is_finite());
    }

    #[test]
    fn beta_decays_linearly_to_half() {
        assert_eq!(beta_at(7.0, 0.5, 0, 200, true), 7.0);
        assert_eq!(beta_at(7.0, 0.5, 100, 200, true), 5.25);
        assert!(
            (beta_at(7.0, 0.5, 199, 200, true) - 7.0 * (1.0 - 0.5 * 199.0 / 200.0)).abs() < 1e-15
        );
        assert_eq!(beta_at(7.0, 0.5, 150, 200, false), 7.0);
    }

    #[test]
    fn deposit_formulas() {
        assert_eq!(deposit_amount(1.0, 4.0, 3, 0.5, false), 0.25);
        assert_eq!(deposit_amount(1.0, 4.0, 4, 0.5, true), 0.25 * 0.75);
        assert_eq!(deposit_amount(2.0, 4.0, 0, 0.5, true), 0.5);
        assert_eq!(deposit_amount(1.0, 0.0, 0, 0.5, true), 0.0);
    }

    #[test]
    fn gain_grows_from_lambda0_to_lambda1() {
        assert_eq!(gain_at(0.1, 1.0, 0, 200), 0.1);
        assert_eq!(gain_at(0.1, 1.0, 199, 200), 1.0);
        assert!((gain_at(0.1, 1.0, 99, 199) - 0.55).abs() < 1e-15);
        assert_eq!(gain_at(0.1, 1.0, 0, 1), 0.1);
        assert_eq!(best_worst_amount(0.5, 50, 1.0, 25.0), 1.0);
    }

    #[test]
    fn evaporation_formula() {
        assert_eq!(evaporate(2.0, 0.3, 0.5), 0.7 * 2.0 + 0.5);
        assert_eq!(evaporate(2.0, 1.0, 0.0), 0.0);
    }

    #[test]
    fn heuristic_field_has_one_value_per_cell_rising_toward_the_goal() {
        let map = map_from_rows(&["......", ".@@@@.", "......"]);
        let params = Parameters {
            switches: algorithm_switches("diaco").unwrap(),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params.clone()).unwrap();
        let field = colony.heuristic_field();
        assert_eq!(field.len(), map.len());
        let goal = map.goal();
        for (i, &eta) in field.iter().enumerate() {
            let cell = map.cell_at(i);
            if !map.is_free(cell) {
                assert_eq!(eta, 0.0);
                continue;
            }
            let d_jg = (cell.col as f64 - goal.col as f64).hypot(cell.row as f64 - goal.row as f64);
            let expected = 1.0 / (params.omega1 + params.omega2 * d_jg);
            assert!(
                (eta - expected).abs() < 1e-12,
                "{cell:?}: {eta} vs {expected}"
            );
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
    fn straighten_cuts_detours_and_stays_legal() {
        let map = GridMap::new("t", 4, 4).unwrap();
        let graph = MoveGraph::new(&map, MoveRule::NoCornerCutting);
        // (0,0) → (1,0) → (1,1) → (0,1) → (0,2) → (1,2): straightens to (0,0) (0,1) (1,2).
        let cells = [
            Cell::new(0, 0),
            Cell::new(1, 0),
            Cell::new(1, 1),
            Cell::new(0, 1),
            Cell::new(0, 2),
            Cell::new(1, 2),
        ];
        let path: Vec<u32> = cells.iter().map(|&c| map.index(c) as u32).collect();
        let mut on_path = vec![0; map.len()];
        let mut position = vec![0; map.len()];
        let mut out = Vec::new();
        straighten(&graph, &path, &mut on_path, &mut position, 1, &mut out);
        let short: Vec<Cell> = out.iter().map(|&i| map.cell_at(i as usize)).collect();
        assert_eq!(
            short,
            vec![Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 2)]
        );
        assert!((cells_length(4, &out) - (SQRT_2 + 1.0)).abs() < 1e-15);
        assert!((cells_length(4, &out) - path_length(&short)).abs() < 1e-15);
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
            switch_bits in 0u16..(1 << 14),
            corner_cutting: bool,
            run_seed in 0u64..1000,
        ) {
            let map = crate::map::generate::random_obstacles(12, 10, density, map_seed).unwrap();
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
                proptest::prop_assert!(optimum.is_some_and(|o| best.length >= o.length - 1e-9));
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
    fn step_budget_scales_with_the_obstacle_aware_distance() {
        let map = crate::map::default_map().unwrap();
        let params = Parameters {
            step_factor: 2.5,
            switches: Switches::only(&[Switch::StepBudget]),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params).unwrap();
        let optimum =
            crate::plan::astar::astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting)
                .unwrap()
                .length;
        assert_eq!(colony.step_limit(), (2.5 * optimum).ceil() as usize);
        let unlimited = Colony::new(&map, Parameters::default()).unwrap();
        assert_eq!(unlimited.step_limit(), map.len());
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
        let colony = Colony::new(&map, params).unwrap();
        assert!(colony.filled_cells() > 0);
        let walked = colony.walked_map();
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

    #[test]
    fn the_progress_heuristic_field_rises_toward_the_goal_from_one_at_the_start() {
        let map = crate::map::generate::wide_maze(48, 48, 4, 3).unwrap();
        let colony = Colony::new(&map, Parameters::for_algorithm("diaco+").unwrap()).unwrap();
        let field = colony.heuristic_field();
        let (start, goal) = (map.index(map.start()), map.index(map.goal()));
        assert_eq!(field[start], 1.0);
        assert!(field[goal] > 1e6, "{}", field[goal]);
        // Along the optimal path every step gets closer to the goal: the field only rises.
        let rule = MoveRule::NoCornerCutting;
        let optimum = crate::plan::astar::astar(&map, map.start(), map.goal(), rule).unwrap();
        for pair in optimum.cells.windows(2) {
            assert!(field[map.index(pair[1])] > field[map.index(pair[0])]);
        }
    }

    #[test]
    fn invalid_parameters_are_refused() {
        let map = GridMap::new("t", 3, 3).unwrap();
        let params = Parameters {
            rho: 2.0,
            ..Parameters::default()
        };
        let error = Colony::new(&map, params).unwrap_err();
        assert!(error.to_string().contains("rho"));
    }
}
