//! One ant's walk: the roulette wheel over at most eight precomputed weights (of the cells
//! entered, or with edge pheromone of the moves), the taboo list and backtracking or loop
//! erasing, and our path straightening, all on per-ant buffers allocated once per run.

use crate::map::terrain::{FLOOR_COST, move_cost};
use crate::rng::Pcg32;

use super::lazy_weights::{CellWeights, LazyTiles};
use super::setup::Colony;
use crate::plan::graph::MoveGraph;

/// How many ants one thread walks at once. An ant's next move waits on its last (the weights
/// of the cells around it, summed in order, then the draw), so one ant leaves much of a core
/// idle; two ants, interleaved move by move, fill more of it. Each keeps its own random stream
/// and buffers, so an ant walks the same path whether another walks beside it or not.
pub(super) const ANTS_AT_ONCE: usize = 2;

/// Calls `$method::<BANDED, EDGES, LOOP>` of `$colony` for its switches: one monomorphic walk
/// per combination, so a switch that is off costs the loop nothing.
macro_rules! for_switches {
    ($colony:expr, $method:ident($($argument:expr),*)) => {{
        let colony = $colony;
        let switches = &colony.params.switches;
        match (colony.bands.is_some(), switches.edge_pheromone, switches.loop_erase) {
            (true, false, false) => colony.$method::<true, false, false>($($argument),*),
            (true, false, true) => colony.$method::<true, false, true>($($argument),*),
            (true, true, false) => colony.$method::<true, true, false>($($argument),*),
            (true, true, true) => colony.$method::<true, true, true>($($argument),*),
            (false, false, false) => colony.$method::<false, false, false>($($argument),*),
            (false, false, true) => colony.$method::<false, false, true>($($argument),*),
            (false, true, false) => colony.$method::<false, true, false>($($argument),*),
            (false, true, true) => colony.$method::<false, true, true>($($argument),*),
        }
    }};
}

/// Where an ant stands and how many steps it took.
#[derive(Debug, Clone, Copy)]
struct Stride {
    current: usize,
    steps: usize,
}

impl Colony<'_> {
    /// One ant's walk from start with this iteration's `weights`: returns whether it reached
    /// the goal (its cells in `scratch.path`) and how many steps it took (see
    /// [`Colony::step`] for one move).
    ///
    /// `observer` sees every move (see [`MoveObserver`]); the untraced walk passes `&mut ()`,
    /// whose calls compile to nothing, so tracing one ant costs the others no time and a
    /// traced ant walks exactly as it would untraced.
    pub(super) fn walk(
        &self,
        weights: &Weights,
        tau: &[f64],
        scratch: &mut AntScratch,
        rng: &mut Pcg32,
        observer: &mut impl MoveObserver,
    ) -> (bool, usize) {
        match &weights.tiles {
            None => {
                let cells = weights.per_cell.as_slice();
                for_switches!(self, walk_with(weights, cells, scratch, rng, observer))
            }
            Some(tiles) => {
                let cells = &tiles.view(self, tau);
                for_switches!(self, walk_with(weights, cells, scratch, rng, observer))
            }
        }
    }

    /// [`Colony::walk`] for one combination of the switches.
    fn walk_with<const BANDED: bool, const EDGES: bool, const LOOP: bool>(
        &self,
        weights: &Weights,
        cells: &(impl CellWeights + ?Sized),
        scratch: &mut AntScratch,
        rng: &mut Pcg32,
        observer: &mut impl MoveObserver,
    ) -> (bool, usize) {
        let mut stride = self.begin_walk::<LOOP>(scratch);
        let reached = self.walk_on::<BANDED, EDGES, LOOP>(
            weights,
            cells,
            scratch,
            rng,
            &mut stride,
            observer,
        );
        (reached, stride.steps)
    }

    /// Steps an ant standing at `stride` until it stops; returns whether it reached the goal.
    #[inline]
    fn walk_on<const BANDED: bool, const EDGES: bool, const LOOP: bool>(
        &self,
        weights: &Weights,
        cells: &(impl CellWeights + ?Sized),
        scratch: &mut AntScratch,
        rng: &mut Pcg32,
        stride: &mut Stride,
        observer: &mut impl MoveObserver,
    ) -> bool {
        loop {
            if let Some(reached) =
                self.step::<BANDED, EDGES, LOOP>(weights, cells, scratch, rng, stride, observer)
            {
                return reached;
            }
        }
    }

    /// Walks the ants `ants` with this iteration's `weights` (on the run's pheromone `tau`),
    /// [`ANTS_AT_ONCE`] at a time, each with
    /// the random stream `rng_of(ant)`; `finished(reached, steps, scratch)` sees each ant
    /// in ant order, its cells in `scratch.path`.
    pub(super) fn walk_ants(
        &self,
        (weights, tau): (&Weights, &[f64]),
        scratches: &mut [AntScratch; ANTS_AT_ONCE],
        ants: std::ops::Range<usize>,
        rng_of: impl Fn(usize) -> Pcg32,
        finished: impl FnMut(bool, usize, &mut AntScratch),
    ) {
        let on = (weights, ants, rng_of, finished);
        match &weights.tiles {
            None => {
                let cells = weights.per_cell.as_slice();
                for_switches!(self, walk_ants_with(cells, scratches, on));
            }
            Some(tiles) => {
                let cells = &tiles.view(self, tau);
                for_switches!(self, walk_ants_with(cells, scratches, on));
            }
        }
    }

    /// [`Colony::walk_ants`] for one combination of the switches.
    fn walk_ants_with<const BANDED: bool, const EDGES: bool, const LOOP: bool>(
        &self,
        cells: &(impl CellWeights + ?Sized),
        scratches: &mut [AntScratch; ANTS_AT_ONCE],
        (weights, ants, rng_of, mut finished): (
            &Weights,
            std::ops::Range<usize>,
            impl Fn(usize) -> Pcg32,
            impl FnMut(bool, usize, &mut AntScratch),
        ),
    ) {
        let [first_scratch, second_scratch] = scratches;
        let mut waiting = ants;
        while let Some(first) = waiting.next() {
            let mut first_rng = rng_of(first);
            let Some(second) = waiting.next() else {
                let (reached, steps) = self.walk_with::<BANDED, EDGES, LOOP>(
                    weights,
                    cells,
                    first_scratch,
                    &mut first_rng,
                    &mut (),
                );
                finished(reached, steps, first_scratch);
                break;
            };
            let mut second_rng = rng_of(second);
            let mut first_at = self.begin_walk::<LOOP>(first_scratch);
            let mut second_at = self.begin_walk::<LOOP>(second_scratch);
            // Both ants a move at a time until one stops; the other walks on alone (its
            // `step` returns `None` until it stops).
            let (first_stop, second_stop) = loop {
                let one = self.step::<BANDED, EDGES, LOOP>(
                    weights,
                    cells,
                    first_scratch,
                    &mut first_rng,
                    &mut first_at,
                    &mut (),
                );
                let two = self.step::<BANDED, EDGES, LOOP>(
                    weights,
                    cells,
                    second_scratch,
                    &mut second_rng,
                    &mut second_at,
                    &mut (),
                );
                if one.is_some() || two.is_some() {
                    break (one, two);
                }
            };
            // The ant that has not stopped walks on alone.
            let walk_on = |stop: Option<bool>,
                           scratch: &mut AntScratch,
                           rng: &mut Pcg32,
                           at: &mut Stride| {
                stop.unwrap_or_else(|| {
                    self.walk_on::<BANDED, EDGES, LOOP>(weights, cells, scratch, rng, at, &mut ())
                })
            };
            let reached = walk_on(first_stop, first_scratch, &mut first_rng, &mut first_at);
            finished(reached, first_at.steps, first_scratch);
            let reached = walk_on(second_stop, second_scratch, &mut second_rng, &mut second_at);
            finished(reached, second_at.steps, second_scratch);
        }
    }

    /// Puts a new ant on the start: a fresh taboo list holding only the start.
    fn begin_walk<const LOOP: bool>(&self, scratch: &mut AntScratch) -> Stride {
        scratch.next_ant();
        let start = self.start;
        scratch.path.push(start as u32);
        scratch.taboo[start] = scratch.stamp;
        if LOOP {
            scratch.position[start] = 0;
        }
        Stride {
            current: start,
            steps: 0,
        }
    }

    /// One move of the ant at `stride`: `None` while it walks on, `Some(reached)` when it
    /// stops (at the goal, out of steps, or stuck). The roulette wheel runs in two passes over
    /// the (at most eight) moves, clockwise from north: one sums the weights of the moves not
    /// in the taboo list, the other stops where the running sum first exceeds the random draw.
    ///
    /// With the progress heuristic (`BANDED`) each weight is also multiplied by the factor of
    /// the band difference between the target and the current cell (see
    /// [`progress_ln_eta`]); with edge pheromone (`EDGES`) the weights are those of the moves,
    /// otherwise of the cells they enter; with loop erasing (`LOOP`) every legal move is open,
    /// and `taboo[j] == stamp` marks the cells on the ant's path (at `position[j]`): stepping
    /// onto one cuts the loop back to it.
    ///
    /// [`progress_ln_eta`]: crate::plan::guidance::progress_ln_eta
    #[inline(always)]
    fn step<const BANDED: bool, const EDGES: bool, const LOOP: bool>(
        &self,
        weights: &Weights,
        cells: &(impl CellWeights + ?Sized),
        scratch: &mut AntScratch,
        rng: &mut Pcg32,
        stride: &mut Stride,
        observer: &mut impl MoveObserver,
    ) -> Option<bool> {
        let colony = self;
        let (factors, edge_weights) = (weights.band_factors, weights.per_edge.as_slice());
        let bands = colony.bands.as_deref().unwrap_or(&[]);
        let graph = &colony.graph;
        let stamp = scratch.stamp;
        let taboo = &mut scratch.taboo;
        let path = &mut scratch.path;
        let position = &mut scratch.position;
        let current = stride.current;
        if current == colony.goal {
            return Some(true);
        }
        if stride.steps >= colony.step_limit {
            return Some(false);
        }
        stride.steps += 1;
        // Pass one, without branches: an illegal move looks at the current cell instead,
        // which is always in the taboo list, so it adds nothing.
        cells.ready(current);
        let moves = graph.mask(current);
        let mut cumulative = [0.0f64; 8];
        let mut total = 0.0;
        let mut open = 0u8;
        for (direction, running) in cumulative.iter_mut().enumerate() {
            let legal = moves & (1 << direction) != 0;
            let target = if legal {
                graph.neighbour(current, direction)
            } else {
                current
            };
            let allowed = if LOOP { legal } else { taboo[target] != stamp };
            let mut weight = if EDGES {
                edge_weights[current * 8 + direction]
            } else {
                cells.weight(target, direction & 1)
            };
            if BANDED {
                let delta = bands[target].wrapping_add(1).wrapping_sub(bands[current]);
                weight *= factors[(delta as usize).min(2)];
            }
            // A closed move's weight masked to +0.0, without a branch: adding it leaves the
            // sum as it is, bit for bit.
            let keep = 0u64.wrapping_sub(u64::from(allowed));
            total += f64::from_bits(weight.to_bits() & keep);
            *running = total;
            open |= u8::from(allowed) << direction;
        }
        let is_open = |direction: usize| open & (1 << direction) != 0;
        let next = if open == 0 {
            if !colony.params.switches.backtrack {
                return Some(false);
            }
            // The popped cell stays in the taboo list: it is dead for this ant.
            path.pop();
            let Some(&previous) = path.last() else {
                return Some(false);
            };
            observer.observe(
                current,
                &cumulative,
                open,
                previous as usize,
                Choice::Backtrack,
            );
            stride.current = previous as usize;
            return None;
        } else if colony.goal_absorbs
            && current.abs_diff(colony.goal) <= colony.map.width() + 1
            && (0..8).any(|d| is_open(d) && graph.neighbour(current, d) == colony.goal)
        {
            observer.observe(current, &cumulative, open, colony.goal, Choice::GoalAbsorbs);
            colony.goal
        } else if total > 0.0 && total < f64::INFINITY {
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
            let next = graph.neighbour(current, direction);
            observer.observe(
                current,
                &cumulative,
                open,
                next,
                Choice::Roulette { draw: r },
            );
            next
        } else {
            // Every weight underflowed to zero (or overflowed): choose uniformly.
            let pick = rng.below(open.count_ones()) as usize;
            let next = (0..8)
                .filter(|&d| is_open(d))
                .nth(pick)
                .map_or(current, |d| graph.neighbour(current, d));
            observer.observe(current, &cumulative, open, next, Choice::Uniform);
            next
        };
        stride.current = next;
        if LOOP && taboo[next] == stamp {
            // Back onto its own path: the loop since that cell is cut out.
            let keep = position[next] as usize + 1;
            for &cell in &path[keep..] {
                taboo[cell as usize] = stamp.wrapping_sub(1);
            }
            path.truncate(keep);
            return None;
        }
        taboo[next] = stamp;
        if LOOP {
            position[next] = path.len() as u32;
        }
        path.push(next as u32);
        None
    }

    /// The cost of a path of this map's cells (see [`cells_cost`]).
    pub(super) fn path_cost(&self, cells: &[u32]) -> f64 {
        let map = self.map;
        cells_cost(map.width(), map.has_costs().then(|| map.costs()), cells)
    }

    /// Appends the path of the ant in `scratch` to `out`, straightened if the switch is on.
    pub(super) fn append_final_path(&self, scratch: &mut AntScratch, out: &mut Vec<u32>) {
        if self.params.switches.straighten {
            let costs = self.map.has_costs().then(|| self.map.costs());
            straighten(
                &self.graph,
                costs,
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
}

/// How a traced ant chose its move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Choice {
    /// The roulette wheel: the draw `r` in `[0, Σ weights)` fell into the chosen move's slice.
    Roulette {
        /// Where the draw fell, in the units of the weights (the wheel's total is their sum).
        draw: f64,
    },
    /// The goal was a legal neighbour under an infinite heuristic (`η = 1/d_jG`): the ant
    /// stepped onto it.
    GoalAbsorbs,
    /// Every weight underflowed to zero (or overflowed): a uniform choice among the open moves.
    Uniform,
    /// No open move: the ant stepped back to the previous cell of its path (`backtrack`).
    Backtrack,
}

/// Sees each move of one ant's walk: the cell it stood on, the running sums of its eight
/// moves' weights (clockwise from north; a closed move adds nothing), which moves were open
/// (bit d for direction d), the cell it went to and how it chose.
pub(super) trait MoveObserver {
    /// One move.
    fn observe(
        &mut self,
        current: usize,
        cumulative: &[f64; 8],
        open: u8,
        next: usize,
        choice: Choice,
    );
}

/// The untraced walk: sees nothing.
impl MoveObserver for () {
    #[inline(always)]
    fn observe(&mut self, _: usize, _: &[f64; 8], _: u8, _: usize, _: Choice) {}
}

/// The transition weights of one iteration: `τ_j^α · η^β(k)` of a straight and a diagonal
/// step onto every cell and, for the progress heuristic, the factors of a step into the band
/// below, the same band and the band above.
#[derive(Debug, Clone)]
pub(super) struct Weights {
    /// Empty when the weights are computed a tile at a time (`tiles`).
    pub(super) per_cell: Vec<[f64; 2]>,
    /// On a large map with `beta_decay`: the weights computed where the ants walk.
    pub(super) tiles: Option<LazyTiles>,
    /// With edge pheromone: `τ_ij^α · η_ij^β(k)` of each move, eight per cell (0 for an
    /// illegal one); empty otherwise.
    pub(super) per_edge: Vec<f64>,
    pub(super) band_factors: [f64; 3],
}

/// The per-ant buffers, allocated once per run and reused by every ant.
#[derive(Debug, Clone)]
pub(super) struct AntScratch {
    /// `taboo[j] == stamp` while cell j is in the current ant's taboo list.
    pub(super) taboo: Vec<u32>,
    /// `on_path[j] == stamp` while j is on the current ant's path, at `position[j]`.
    pub(super) on_path: Vec<u32>,
    pub(super) position: Vec<u32>,
    pub(super) stamp: u32,
    pub(super) path: Vec<u32>,
}

impl AntScratch {
    pub(super) fn new(cells: usize) -> Self {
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
pub(super) struct AntPath {
    pub(super) begin: usize,
    pub(super) end: usize,
    /// Its cost `L_k` (its length on a map without costs).
    pub(super) length: f64,
}

/// The cost of a legal path of row-major cell indices on cells of row-major `costs` (`None`:
/// every cell [`FLOOR_COST`], a map without terrain): a
/// straight step costs `(c_i + c_j)/2`, a diagonal one `√2·(c_i + c_j)/2`, summed as
/// `S/2 + (D/2)·√2` with the integer sums S and D of `c_i + c_j` over the straight and the
/// diagonal steps, so equal paths have bit-equal costs; with every cost 1 it is the length
/// `straight + diagonal·√2`, bit for bit.
pub(super) fn cells_cost(width: usize, costs: Option<&[u8]>, cells: &[u32]) -> f64 {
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
        let both = match costs {
            Some(costs) => u64::from(costs[a]) + u64::from(costs[b]),
            None => 2 * u64::from(FLOOR_COST),
        };
        if is_diagonal {
            diagonal += both;
        } else {
            straight += both;
        }
    }
    straight as f64 * 0.5 + diagonal as f64 * 0.5 * std::f64::consts::SQRT_2
}

/// Our path straightening (SPEC §3.7, after Liu 2017's geometric optimisation): from each cell,
/// jump to the furthest later cell of the path that is a legal neighbour, cutting the detour in
/// between. On a map with `costs`, only a jump that costs no more than the detour it cuts (a
/// diagonal over costly cells can cost more than two floor steps round a corner). Appends the
/// shortened path to `out`. `on_path`/`position` are per-cell buffers marked with `stamp`.
fn straighten(
    graph: &MoveGraph,
    costs: Option<&[u8]>,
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
    // The cost of the path up to each of its cells, when the map has costs.
    let cost_to: Vec<f64> = costs.map_or_else(Vec::new, |costs| {
        let mut total = 0.0;
        let mut cost_to = vec![0.0];
        for pair in path.windows(2) {
            let (a, b) = (pair[0] as usize, pair[1] as usize);
            let diagonal = graph
                .moves(a)
                .any(|(target, diagonal)| target == b && diagonal);
            let step = if diagonal {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            total += move_cost(step, costs[a], costs[b]);
            cost_to.push(total);
        }
        cost_to
    });
    out.push(first);
    let mut at = 0usize;
    while at + 1 < path.len() {
        let mut furthest = at + 1;
        let from = path[at] as usize;
        for (target, diagonal) in graph.moves(from) {
            if on_path[target] != stamp {
                continue;
            }
            let later = position[target] as usize;
            let cheaper = costs.is_none_or(|costs| {
                let step = if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                move_cost(step, costs[from], costs[target]) <= cost_to[later] - cost_to[at]
            });
            if cheaper {
                furthest = furthest.max(later);
            }
        }
        out.push(path[furthest]);
        at = furthest;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Cell, GridMap, MoveRule, path_length};

    const SQRT_2: f64 = std::f64::consts::SQRT_2;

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
        straighten(
            &graph,
            None,
            &path,
            &mut on_path,
            &mut position,
            1,
            &mut out,
        );
        let short: Vec<Cell> = out.iter().map(|&i| map.cell_at(i as usize)).collect();
        assert_eq!(
            short,
            vec![Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 2)]
        );
        assert_eq!(cells_cost(4, Some(map.costs()), &out), SQRT_2 + 1.0);
        assert_eq!(cells_cost(4, Some(map.costs()), &out), path_length(&short));
    }

    #[test]
    fn straighten_keeps_a_cheaper_corner_and_costs_are_summed_exactly() {
        let mut map = GridMap::new("t", 3, 3).unwrap();
        // (0,1) and (1,0) are mud; the corner (0,0) between them is floor.
        map.set_cost(Cell::new(0, 1), 9).unwrap();
        map.set_cost(Cell::new(1, 0), 9).unwrap();
        let graph = MoveGraph::new(&map, MoveRule::NoCornerCutting);
        let cells = [Cell::new(0, 1), Cell::new(0, 0), Cell::new(1, 0)];
        let path: Vec<u32> = cells.iter().map(|&c| map.index(c) as u32).collect();
        let (mut on_path, mut position) = (vec![0; map.len()], vec![0; map.len()]);
        let mut out = Vec::new();
        let costs = Some(map.costs());
        straighten(
            &graph,
            costs,
            &path,
            &mut on_path,
            &mut position,
            1,
            &mut out,
        );
        // Round the corner costs 10, the diagonal 9·√2 ≈ 12.7: the corner stays.
        assert_eq!(out, path);
        assert_eq!(cells_cost(3, Some(map.costs()), &out), 10.0);
        let diagonal = [path[0], path[2]];
        assert_eq!(cells_cost(3, Some(map.costs()), &diagonal), 9.0 * SQRT_2);
        let mut out = Vec::new();
        straighten(
            &graph,
            None,
            &path,
            &mut on_path,
            &mut position,
            2,
            &mut out,
        );
        assert_eq!(
            out,
            diagonal.to_vec(),
            "without costs the diagonal is shorter"
        );
    }
}
