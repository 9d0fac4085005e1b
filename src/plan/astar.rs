//! A* with the octile heuristic and the map's move rule: the optimality oracle. It minimises
//! the path's cost under the one cost rule of [`crate::map::terrain`] (a move costs
//! `d · (c_i + c_j) / 2`); the octile distance stays admissible and consistent because no
//! cost is below 1. On a map without costs the cost is the length, and the lengths match the
//! MovingAI `.scen` optima exactly (no corner cutting).
//!
//! The search compares costs exactly ([`Cost`]): with `f64` sums, the many equally short paths
//! of open ground got `f` values a rounding apart, no tie rule could fire, and the search
//! flooded all of them. With exact ties, the node pushed last among equal `f` comes first
//! ([`OpenList`]), so it runs along one of them. Its setup reads nothing per cell: legal moves
//! come from the map's obstacle mask as each cell is expanded, and the per-cell state (one
//! word: the exact `g`, the move that reached the cell, whether it is expanded) lives in 16×16
//! tiles allocated when the search first touches them.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::map::{Cell, Direction, GridMap, MAX_SIDE, MoveRule, step_lengths};

use super::GridPath;

/// The octile distance between two cells: the shortest 8-connected length on an empty grid.
pub fn octile_distance(a: Cell, b: Cell) -> f64 {
    let dx = a.col.abs_diff(b.col) as f64;
    let dy = a.row.abs_diff(b.row) as f64;
    let (low, high) = if dx < dy { (dx, dy) } else { (dy, dx) };
    high + (std::f64::consts::SQRT_2 - 1.0) * low
}

/// An exact cost `(a + b·√2) / 2`: every move costs `d·(c_i + c_j)/2` with `d` 1 or √2 and
/// integer costs, so a straight move adds `c_i + c_j` to `a` and a diagonal one adds it to `b`;
/// the octile distance is `(2·(high − low) + 2·low·√2) / 2`.
///
/// Bounds: a search path visits each of at most `MAX_SIDE²` = 2²⁴ cells once, and a move adds
/// at most 18 (two costs of 9), so `a, b < 18·2²⁴ < 2²⁹` for `g`; the heuristic adds at most
/// `2·MAX_SIDE` = 2¹³, so `f`'s `a, b < 2³⁰` fit `u32`, and the comparison's `x² < 2⁶⁰` and
/// `2·y² < 2⁶¹` fit `i64` (checked at compile time below).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Cost {
    a: u32,
    b: u32,
}

const _: () = {
    let steps = (MAX_SIDE * MAX_SIDE) as u64;
    let largest = steps * 18 + 2 * MAX_SIDE as u64;
    assert!(largest < 1 << 30);
};

impl Cost {
    /// The octile distance from `(col, row)` to `goal`, exactly.
    fn octile(col: usize, row: usize, goal: Cell) -> Cost {
        let dx = col.abs_diff(goal.col) as u32;
        let dy = row.abs_diff(goal.row) as u32;
        let (low, high) = if dx < dy { (dx, dy) } else { (dy, dx) };
        Cost {
            a: 2 * (high - low),
            b: 2 * low,
        }
    }

    fn plus(self, other: Cost) -> Cost {
        Cost {
            a: self.a + other.a,
            b: self.b + other.b,
        }
    }
}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    /// The sign of `x + y·√2` with `x = a − a'`, `y = b − b'`: by the signs of `x` and `y`,
    /// and where they differ by `x²` against `2·y²` (never equal unless both are 0: √2 is
    /// irrational).
    fn cmp(&self, other: &Self) -> Ordering {
        let x = i64::from(self.a) - i64::from(other.a);
        let y = i64::from(self.b) - i64::from(other.b);
        match (x >= 0, y >= 0) {
            (true, true) => (x | y).cmp(&0),
            (false, false) => Ordering::Less,
            (true, false) => (x * x).cmp(&(2 * y * y)),
            (false, true) => (2 * y * y).cmp(&(x * x)),
        }
    }
}

/// `√2·2⁶³`, rounded down.
const SQRT2_Q63: u64 = 0xb504_f333_f9de_6484;

impl Cost {
    /// A key that orders costs exactly as [`Cost`]'s `Ord`: `⌊(a + b·√2)·2³²⌋` or one less
    /// (`b·√2·2³²` is computed as `b·SQRT2_Q63 / 2³¹`, short by less than ½). Two
    /// different costs differ by more than 2⁻³¹ (for `|x|, |y| < 2³⁰` not both 0,
    /// `|x + y·√2| = |x² − 2y²| / |x − y·√2| ≥ 1 / (2·|x| + 1) > 2⁻³¹` where it is below 1), so
    /// more than two units of the key: the error of one never swaps two keys. It fits `u64`
    /// as `a + b·√2 < 2³⁰·(1 + √2) < 2³²`.
    fn key(self) -> u64 {
        let diagonal = (u128::from(self.b) * u128::from(SQRT2_Q63)) >> 31;
        (u64::from(self.a) << 32) + diagonal as u64
    }
}

/// An entry of the open list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct OpenNode {
    /// [`Cost::key`] of the cell's `f`.
    key: u64,
    /// `row << 16 | col`.
    cell: u32,
    /// Where the cell's state is in [`AStar`]'s `states` this query (in the padding of
    /// `key` and `cell`: the node stays 16 bytes), so a pop needs no tile lookup.
    state: u32,
}

impl PartialOrd for OpenNode {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for OpenNode {
    /// The max-heap pops the lowest key, then the first cell in reading order.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .key
            .cmp(&self.key)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

/// A band of the open list is `key >> BAND_BITS`: `2·f` in sixteenths, `⌊32·f⌋` or one less.
const BAND_BITS: u32 = 28;
/// Bands in the open list's ring, more than a band can grow in one move: a move costs at
/// most `9·√2` and raises the heuristic by at most `√2`, so `2·f` grows by at most
/// `20·√2 < 28.3`, the band by at most `16·28.3 + 1 < 454`.
const RING: usize = 512;

/// The open list. The heuristic is consistent, exactly so as costs are exact, so no node is
/// pushed with a key below the last one popped; the list uses that three ways:
///
/// - a node with the key last popped goes on a stack and comes out next, last in first out:
///   on open ground, where many paths are equally short, it is a child of the node just
///   expanded, so the search runs along one of those paths instead of flooding them all;
/// - a node of a later band (`f` in thirty-seconds) waits, unordered, in a ring of bands; when
///   its band is reached, the nodes of cells expanded meanwhile (reached again more cheaply)
///   are dropped, those of its lowest key go on the stack (on open ground it is often one key
///   for tens of thousands of nodes) and the others are sorted once;
/// - a node of the band being taken, above the key last popped, goes on a binary heap (on a
///   map without costs none does: a move changes `f` by 0 or by more than a half).
///
/// Sorted band and heap give up their nodes by one order, the lowest key and then the first
/// cell in reading order.
struct OpenList {
    /// The key of the last node popped.
    last: u64,
    /// The band in `sorted` and `heap`.
    current: u64,
    stack: Vec<OpenNode>,
    /// The rest of the current band as it was reached, the next node last.
    sorted: Vec<OpenNode>,
    heap: BinaryHeap<OpenNode>,
    /// Band `k > current` at `ring[k % RING]`.
    ring: [Vec<OpenNode>; RING],
    /// How many nodes the ring holds.
    waiting: usize,
}

impl OpenList {
    fn new() -> Self {
        Self {
            last: 0,
            current: 0,
            stack: Vec::new(),
            sorted: Vec::new(),
            heap: BinaryHeap::new(),
            ring: std::array::from_fn(|_| Vec::new()),
            waiting: 0,
        }
    }

    /// Empties the list, keeping its buffers, for a search whose start has `key`.
    fn reset(&mut self, key: u64) {
        self.last = key;
        self.current = key >> BAND_BITS;
        self.stack.clear();
        self.sorted.clear();
        self.heap.clear();
        self.ring.iter_mut().for_each(Vec::clear);
        self.waiting = 0;
    }

    #[inline(always)]
    fn push(&mut self, node: OpenNode) {
        debug_assert!(node.key >= self.last, "the heuristic is consistent");
        let band = node.key >> BAND_BITS;
        debug_assert!(band < self.current + RING as u64);
        if node.key == self.last {
            self.stack.push(node);
        } else if band == self.current {
            self.heap.push(node);
        } else {
            self.ring[band as usize % RING].push(node);
            self.waiting += 1;
        }
    }

    /// A node of the lowest `f`; `closed` tells, from a node's state index, the cells
    /// expanded since they were pushed, whose nodes a band drops when it is reached.
    fn pop(&mut self, closed: impl Fn(u32) -> bool) -> Option<OpenNode> {
        loop {
            if let Some(node) = self.stack.pop() {
                return Some(node);
            }
            let node = match (self.sorted.last(), self.heap.peek()) {
                (Some(sorted), Some(heap)) if heap > sorted => self.heap.pop(),
                (Some(_), _) => self.sorted.pop(),
                (None, Some(_)) => self.heap.pop(),
                (None, None) => {
                    if !self.next_band(&closed) {
                        return None;
                    }
                    continue;
                }
            };
            if let Some(node) = node {
                self.last = node.key;
                return Some(node);
            }
        }
    }

    /// Moves on to the next band that holds open nodes: those of its lowest key go on the
    /// stack, the others into `sorted`. False when the ring is empty.
    fn next_band(&mut self, closed: impl Fn(u32) -> bool) -> bool {
        while self.waiting > 0 {
            let mut band = loop {
                self.current += 1;
                let slot = &mut self.ring[self.current as usize % RING];
                if !slot.is_empty() {
                    // The emptied buffer becomes the slot's, so no query allocates twice.
                    break std::mem::replace(slot, std::mem::take(&mut self.sorted));
                }
            };
            self.waiting -= band.len();
            band.retain(|node| !closed(node.state));
            let Some(last) = band.iter().map(|node| node.key).min() else {
                self.sorted = band;
                continue;
            };
            self.last = last;
            self.stack
                .extend(band.iter().filter(|node| node.key == last));
            band.retain(|node| node.key != last);
            band.sort_unstable();
            self.sorted = band;
            return true;
        }
        false
    }
}

/// What the search knows of one cell, in one word: `g`'s `b` in bits 0–28, the move that
/// reached the cell in bits 29–31 (an index of [`Direction::ALL`]), `g`'s `a` in bits 32–60,
/// and [`CLOSED`]. `g`'s parts stay below `2²⁹ − 1` (a path of at most `MAX_SIDE²` moves of at
/// most 18 each, checked below), so [`UNREACHED`], both parts all ones, is above every `g`.
type CellState = u64;

/// Bits of each part of a `g` in a [`CellState`].
const G_BITS: u32 = 29;
/// One part of `g`.
const G_PART: u64 = (1 << G_BITS) - 1;
/// The bits of `g` in a [`CellState`]: `a << 32 | b`, so a move adds with one addition.
const G: u64 = G_PART << 32 | G_PART;
/// Where the direction of the move that reached a cell sits in its [`CellState`].
const DIRECTION_SHIFT: u32 = G_BITS;
/// A [`CellState`] bit: the cell is expanded.
const CLOSED: u64 = 1 << 61;
/// The state of a cell not reached in this query: a `g` above every path's.
const UNREACHED: CellState = G;

const _: () = assert!(((MAX_SIDE * MAX_SIDE) as u64) * 18 < G_PART);
// A state index (at most MAX_SIDE² cells plus the unused first tile) fits an open node's u32.
const _: () = assert!(((MAX_SIDE * MAX_SIDE + TILE_CELLS) as u64) < 1 << 32);

/// The exact [`Cost`] of the `g` in `state`.
fn g_cost(state: CellState) -> Cost {
    Cost {
        a: ((state >> 32) & G_PART) as u32,
        b: (state & G_PART) as u32,
    }
}

/// The `(d_col, d_row)` of each move, in [`Direction::ALL`] order.
const OFFSETS: [(isize, isize); 8] = {
    let mut offsets = [(0, 0); 8];
    let mut d = 0;
    while d < 8 {
        offsets[d] = Direction::ALL[d].offset();
        d += 1;
    }
    offsets
};

/// Cells per side of a state tile.
const TILE_SIDE: usize = 16;
/// `log2(TILE_SIDE)`.
const TILE_BITS: u32 = TILE_SIDE.trailing_zeros();
/// Cells per state tile.
const TILE_CELLS: usize = TILE_SIDE * TILE_SIDE;

/// Where a tile's states are and the query that last set them, in one word: the query's
/// generation in the high half (states of an earlier one read as [`UNREACHED`]), where its
/// states begin in `states` in the low half (0 while it has none: the first tile of `states`
/// is never handed out). A zeroed word is a tile no query has reached.
type Tile = u64;

/// The [`Tile`] of states at `offset` set by query `generation`.
fn tile_word(offset: usize, generation: u32) -> Tile {
    // At most MAX_SIDE² cells plus the unused first tile: `offset` fits u32.
    u64::from(generation) << 32 | offset as u64
}

/// A reusable A* search over one map. Setting it up costs no pass over the map: the legal
/// moves come from the obstacle mask as cells are expanded, and the state of each cell lives in
/// a 16×16 tile allocated when the search first reaches it, so a query pays for the cells it
/// touches only. Tiles stay between queries, and a generation stamp per tile resets them when
/// a query first reaches them, so running many scenarios costs no allocation after the first.
pub struct AStar<'map> {
    map: &'map GridMap,
    rule: MoveRule,
    /// Tiles per row of tiles.
    tiles_wide: usize,
    tiles: Vec<Tile>,
    states: Vec<CellState>,
    generation: u32,
    open: OpenList,
    /// Cells expanded by the last query.
    pub expanded: usize,
}

impl<'map> AStar<'map> {
    /// A search over `map` under `rule`.
    pub fn new(map: &'map GridMap, rule: MoveRule) -> Self {
        let tiles_wide = map.width().div_ceil(TILE_SIDE);
        let tiles_high = map.height().div_ceil(TILE_SIDE);
        Self {
            map,
            rule,
            tiles_wide,
            tiles: vec![0; tiles_wide * tiles_high],
            states: vec![UNREACHED; TILE_CELLS],
            generation: 0,
            open: OpenList::new(),
            expanded: 0,
        }
    }

    /// The index in `states` of the cell `(col, row)`, its tile allocated if it has none and
    /// reset if an earlier query set it.
    #[inline]
    fn state_index(&mut self, col: usize, row: usize) -> usize {
        let tile = tile_of(self.tiles_wide, col, row);
        let word = self.tiles[tile];
        let offset = if (word >> 32) as u32 == self.generation {
            word as u32 as usize
        } else {
            self.claim(tile)
        };
        offset + in_tile(col, row)
    }

    /// Makes `tile`'s states this query's, all unreached, and returns where they begin.
    #[cold]
    fn claim(&mut self, tile: usize) -> usize {
        let mut offset = self.tiles[tile] as u32 as usize;
        if offset == 0 {
            offset = self.states.len();
            self.states.resize(offset + TILE_CELLS, UNREACHED);
        } else {
            self.states[offset..offset + TILE_CELLS].fill(UNREACHED);
        }
        self.tiles[tile] = tile_word(offset, self.generation);
        offset
    }

    /// The cheapest path from `start` to `goal` (the shortest on a map without costs), or
    /// `None` if there is none (or either end is outside the map or blocked). Its cost is
    /// `map.path_cost(&path.cells)`.
    pub fn find(&mut self, start: Cell, goal: Cell) -> Option<GridPath> {
        let map = self.map;
        if map.is_blocked(start) || map.is_blocked(goal) {
            return None;
        }
        if self.generation == u32::MAX {
            self.tiles
                .iter_mut()
                .for_each(|tile| *tile = tile_word(*tile as u32 as usize, 0));
            self.generation = 0;
        }
        self.generation += 1;
        self.expanded = 0;
        let width = map.width();
        let blocked = map.obstacle_mask();
        // Without terrain every cost is 1: no cost to read.
        let costs = map.has_costs().then(|| map.costs());
        let cutting = self.rule == MoveRule::CornerCutting;
        // With four neighbours the octile heuristic still never overestimates.
        let diagonals = self.rule != MoveRule::FourNeighbour;
        // Whether the cell at `index` is free: an index off the mask's ends (a row above the
        // first or below the last, wrapped round) is blocked.
        let free = |index: usize| blocked.get(index).is_some_and(|&blocked| !blocked);
        let start_state = self.state_index(start.col, start.row);
        self.states[start_state] = 0;
        let key = Cost::octile(start.col, start.row, goal).key();
        self.open.reset(key);
        self.open.push(OpenNode {
            key,
            cell: pack(start),
            state: start_state as u32,
        });
        let goal_cell = pack(goal);
        while let Some(node) = self
            .open
            .pop(|state| self.states[state as usize] & CLOSED != 0)
        {
            let (col, row) = unpack(node.cell);
            let here = node.state as usize;
            let current = self.states[here];
            if current & CLOSED != 0 {
                continue;
            }
            self.states[here] = current | CLOSED;
            self.expanded += 1;
            if node.cell == goal_cell {
                return Some(self.trace(start, goal));
            }
            let g_here = current & G;
            // Which of the eight neighbours are free, in `Direction::ALL` order (off the map
            // is blocked: beside the first or last column by the column's bound, above or below
            // the rows by the mask's).
            let index = row * width + col;
            let (above, below) = (index.wrapping_sub(width), index + width);
            let (has_left, has_right) = (col > 0, col + 1 < width);
            let n = free(above);
            let e = has_right && free(index + 1);
            let s = free(below);
            let w = has_left && free(index - 1);
            let open = [
                n,
                diagonals && has_right && free(above.wrapping_add(1)) && (cutting || (n && e)),
                e,
                diagonals && has_right && free(below + 1) && (cutting || (s && e)),
                s,
                diagonals && has_left && free(below - 1) && (cutting || (s && w)),
                w,
                diagonals && has_left && free(above.wrapping_sub(1)) && (cutting || (n && w)),
            ];
            let cost_here = costs.map_or(1, |costs| u64::from(costs[index]));
            // Inside its tile, a cell's neighbours are in the same tile, a fixed offset away.
            let inner = 1..TILE_SIDE - 1;
            let in_tile = inner.contains(&(col % TILE_SIDE)) && inner.contains(&(row % TILE_SIDE));
            let from = Expansion {
                here,
                col,
                row,
                g: g_here,
                cost: cost_here,
                in_tile,
            };
            // One call per direction, so each move's offset and kind are constants.
            if open[0] {
                self.relax::<0>(&from, costs, goal);
            }
            if open[1] {
                self.relax::<1>(&from, costs, goal);
            }
            if open[2] {
                self.relax::<2>(&from, costs, goal);
            }
            if open[3] {
                self.relax::<3>(&from, costs, goal);
            }
            if open[4] {
                self.relax::<4>(&from, costs, goal);
            }
            if open[5] {
                self.relax::<5>(&from, costs, goal);
            }
            if open[6] {
                self.relax::<6>(&from, costs, goal);
            }
            if open[7] {
                self.relax::<7>(&from, costs, goal);
            }
        }
        None
    }

    /// Reaches the neighbour of `from` in direction `D` (an index of [`Direction::ALL`], a
    /// legal move): a cheaper `g` than it had is kept, with the move, and the cell pushed.
    #[inline(always)]
    fn relax<const D: usize>(&mut self, from: &Expansion, costs: Option<&[u8]>, goal: Cell) {
        let (dc, dr) = OFFSETS[D];
        let width = self.map.width();
        let (next_col, next_row) = (
            from.col.wrapping_add_signed(dc),
            from.row.wrapping_add_signed(dr),
        );
        let half_units = match costs {
            Some(costs) => from.cost + u64::from(costs[next_row * width + next_col]),
            None => 2,
        };
        // A diagonal move adds to `b`, a straight one to `a`.
        let g = from.g
            + if dc != 0 && dr != 0 {
                half_units
            } else {
                half_units << 32
            };
        let next = if from.in_tile {
            from.here.wrapping_add_signed(dr * TILE_SIDE as isize + dc)
        } else {
            self.state_index(next_col, next_row)
        };
        let state = &mut self.states[next];
        // A closed cell's `g` is its least (the heuristic is consistent): no `g` found later
        // is below it, so it is not compared.
        if *state & CLOSED != 0 {
            return;
        }
        let g_cost = g_cost(g);
        if g_cost < self::g_cost(*state) {
            *state = g | (D as u64) << DIRECTION_SHIFT;
            self.open.push(OpenNode {
                key: g_cost.plus(Cost::octile(next_col, next_row, goal)).key(),
                cell: pack(Cell::new(next_col, next_row)),
                // At most MAX_SIDE² cells plus the unused first tile: fits u32.
                state: next as u32,
            });
        }
    }

    /// The path to `goal`, back along the moves that reached each cell.
    fn trace(&mut self, start: Cell, goal: Cell) -> GridPath {
        let mut cells = vec![goal];
        let mut cell = goal;
        while cell != start {
            let index = self.state_index(cell.col, cell.row);
            let direction = (self.states[index] >> DIRECTION_SHIFT) & 7;
            let (dc, dr) = OFFSETS[direction as usize];
            cell = Cell::new(
                cell.col.wrapping_add_signed(-dc),
                cell.row.wrapping_add_signed(-dr),
            );
            cells.push(cell);
        }
        cells.reverse();
        // The length summed step by step from the start, as the cost is summed by
        // `GridMap::path_cost`: on a map without costs the two agree bit for bit.
        let length = step_lengths(&cells).fold(0.0, |total, step| total + step);
        GridPath { length, cells }
    }
}

/// The cell being expanded, as [`AStar::relax`] reads it.
struct Expansion {
    /// Its index in `states`.
    here: usize,
    col: usize,
    row: usize,
    /// Its `g`, as the bits of a [`CellState`].
    g: u64,
    /// Its terrain cost (1 on a map without costs).
    cost: u64,
    /// Whether all eight neighbours are in its tile.
    in_tile: bool,
}

/// The tile of the cell `(col, row)` on a map `tiles_wide` tiles wide.
fn tile_of(tiles_wide: usize, col: usize, row: usize) -> usize {
    (row >> TILE_BITS) * tiles_wide + (col >> TILE_BITS)
}

/// Where the cell `(col, row)` is in its tile's states.
fn in_tile(col: usize, row: usize) -> usize {
    ((row % TILE_SIDE) << TILE_BITS) + col % TILE_SIDE
}

/// A cell as `row << 16 | col` (both below `MAX_SIDE` = 2¹²).
fn pack(cell: Cell) -> u32 {
    (cell.row as u32) << 16 | cell.col as u32
}

/// The `(col, row)` of a packed cell.
fn unpack(cell: u32) -> (usize, usize) {
    ((cell & 0xffff) as usize, (cell >> 16) as usize)
}

/// One A* query: the cheapest path from `start` to `goal` under `rule`.
pub fn astar(map: &GridMap, start: Cell, goal: Cell, rule: MoveRule) -> Option<GridPath> {
    AStar::new(map, rule).find(start, goal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows;
    use crate::map::path_length;
    use crate::map::terrain::move_cost;

    /// Pairs of Pell numbers, `x² − 2·y² = ±1`: the closest an integer comes to `y·√2`, the
    /// largest near the bound of [`Cost`], where `f64` sees no difference at all.
    #[test]
    fn costs_compare_exactly() {
        let straight = |a| Cost { a, b: 0 };
        let diagonal = |b| Cost { a: 0, b };
        assert!(straight(3) > diagonal(2));
        assert!(straight(1393) < diagonal(985));
        assert!(straight(665_857) > diagonal(470_832));
        assert!(straight(131_836_323) > diagonal(93_222_358));
        assert!(straight(318_281_039) < diagonal(225_058_681));
        assert!(Cost { a: 5, b: 7 } == Cost { a: 5, b: 7 });
        assert!(Cost { a: 6, b: 7 } > Cost { a: 5, b: 7 });
        assert!(Cost { a: 5, b: 6 } < Cost { a: 5, b: 7 });
        assert!(Cost { a: 1, b: 1 } < Cost { a: 3, b: 0 });
        for (a, b) in [
            (3, 2),
            (1393, 985),
            (131_836_323, 93_222_358),
            (318_281_039, 225_058_681),
        ] {
            let order = straight(a).cmp(&diagonal(b));
            assert_eq!(
                straight(a).key().cmp(&diagonal(b).key()),
                order,
                "{a} against {b}·√2"
            );
            let (high, low) = (
                Cost {
                    a: a + (1 << 29),
                    b: 1 << 29,
                },
                Cost {
                    a: 1 << 29,
                    b: b + (1 << 29),
                },
            );
            assert_eq!(high.key().cmp(&low.key()), order);
        }
    }

    proptest::proptest! {
        /// The open list's keys order costs as the exact comparison does, on pairs as close as
        /// integers come to a multiple of √2 and on any pair within the bounds.
        #[test]
        fn keys_order_costs_exactly(
            b in 1u32..1 << 28,
            shift in -3i64..=3,
            extra in 0u32..1 << 29,
            other in (0u32..1 << 30, 0u32..1 << 30),
        ) {
            let root = (2 * u64::from(b) * u64::from(b)).isqrt() as i64;
            let a = u32::try_from(root + shift).unwrap_or(0);
            let pairs = [
                (Cost { a: a + extra, b: extra }, Cost { a: extra, b: b + extra }),
                (Cost { a: extra, b }, Cost { a: other.0, b: other.1 }),
            ];
            for (left, right) in pairs {
                proptest::prop_assert_eq!(left.key().cmp(&right.key()), left.cmp(&right));
            }
        }
    }

    #[test]
    fn open_ground_runs_along_one_shortest_path() {
        // Many paths are equally short here; the exact ties let the search follow one of them,
        // so it expands about the cells of one path rather than the parallelogram of all.
        let map = GridMap::new("t", 300, 120).unwrap();
        let mut search = AStar::new(&map, MoveRule::default());
        let path = search.find(Cell::new(0, 0), Cell::new(299, 100)).unwrap();
        assert_eq!(path.cells.len(), 300);
        assert!(
            search.expanded < 2 * path.cells.len(),
            "{}",
            search.expanded
        );
    }

    #[test]
    fn the_generation_wraps_round() {
        let map = map_from_rows(&["....", ".@@.", "...."]);
        let mut search = AStar::new(&map, MoveRule::default());
        let first = search.find(Cell::new(0, 0), Cell::new(3, 2));
        search.generation = u32::MAX;
        assert_eq!(search.find(Cell::new(0, 0), Cell::new(3, 2)), first);
        assert_eq!(search.generation, 1);
        assert_eq!(
            search
                .find(Cell::new(3, 2), Cell::new(0, 0))
                .map(|p| p.length),
            first.map(|p| p.length)
        );
    }

    #[test]
    fn open_grid_is_octile() {
        let map = GridMap::new("t", 10, 7).unwrap();
        let path = astar(&map, Cell::new(0, 0), Cell::new(9, 6), MoveRule::default()).unwrap();
        assert!((path.length - octile_distance(Cell::new(0, 0), Cell::new(9, 6))).abs() < 1e-12);
        assert!((path.length - path_length(&path.cells)).abs() < 1e-9);
    }

    #[test]
    fn corner_cutting_changes_the_optimum() {
        let map = map_from_rows(&[".@", ".."]);
        let strict = astar(
            &map,
            Cell::new(0, 0),
            Cell::new(1, 1),
            MoveRule::NoCornerCutting,
        );
        let cutting = astar(
            &map,
            Cell::new(0, 0),
            Cell::new(1, 1),
            MoveRule::CornerCutting,
        );
        assert_eq!(strict.map(|p| p.length), Some(2.0));
        assert_eq!(cutting.map(|p| p.length), Some(std::f64::consts::SQRT_2));
    }

    #[test]
    fn walled_goal_has_no_path() {
        let map = map_from_rows(&["..@.", "..@.", "..@."]);
        assert!(astar(&map, Cell::new(0, 0), Cell::new(3, 0), MoveRule::default()).is_none());
    }

    /// Plain Dijkstra over `GridMap::neighbours` and the cost rule: the reference for A*.
    fn dijkstra_cost(map: &GridMap, start: Cell, goal: Cell, rule: MoveRule) -> Option<f64> {
        let mut best = vec![f64::INFINITY; map.len()];
        let mut done = vec![false; map.len()];
        best[map.index(start)] = 0.0;
        loop {
            let current = (0..map.len())
                .filter(|&i| !done[i] && best[i].is_finite())
                .min_by(|&a, &b| best[a].total_cmp(&best[b]))?;
            if current == map.index(goal) {
                return Some(best[current]);
            }
            done[current] = true;
            let cell = map.cell_at(current);
            for (next, step) in map.neighbours(cell, rule) {
                let g = best[current] + move_cost(step, map.cost(cell), map.cost(next));
                let slot = &mut best[map.index(next)];
                if g < *slot {
                    *slot = g;
                }
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
        /// On random weighted maps A* finds a legal path whose cost (summed the way the search
        /// sums it) is Dijkstra's optimum, and finds one exactly when Dijkstra does.
        #[test]
        fn astar_matches_dijkstra_on_weighted_maps(
            width in 1usize..12,
            height in 1usize..12,
            density in 0.0f64..0.4,
            max_cost in 1u8..=9,
            seed in 0u64..1_000_000,
            corner_cutting: bool,
        ) {
            let mut map = crate::map::generate::random_obstacles(width, height, density, seed).unwrap();
            crate::map::generate::random_terrain(&mut map, max_cost, seed);
            let rule = MoveRule::from_corner_cutting(corner_cutting);
            let (start, goal) = (map.start(), map.goal());
            let found = astar(&map, start, goal, rule);
            let reference = dijkstra_cost(&map, start, goal, rule);
            proptest::prop_assert_eq!(found.is_some(), reference.is_some());
            if let (Some(path), Some(optimum)) = (found, reference) {
                proptest::prop_assert_eq!(path.cells.first(), Some(&start));
                proptest::prop_assert_eq!(path.cells.last(), Some(&goal));
                for pair in path.cells.windows(2) {
                    let legal = map.neighbours(pair[0], rule).any(|(next, _)| next == pair[1]);
                    proptest::prop_assert!(legal, "illegal step {} → {}", pair[0], pair[1]);
                }
                let cost = map.path_cost(&path.cells);
                proptest::prop_assert!((cost - optimum).abs() < 1e-9, "A* {cost}, Dijkstra {optimum}");
                proptest::prop_assert!((path.length - path_length(&path.cells)).abs() < 1e-9);
            }
        }

        /// One search reused for many queries answers each as a fresh one does: the tiles an
        /// earlier query set read as unreached, whichever cells the next one touches first.
        #[test]
        fn a_reused_search_answers_as_a_fresh_one(
            width in 1usize..70,
            height in 1usize..70,
            density in 0.0f64..0.35,
            seed in 0u64..1_000_000,
            ends in proptest::collection::vec((0usize..70, 0usize..70, 0usize..70, 0usize..70), 1..6),
        ) {
            let map = crate::map::generate::random_obstacles(width, height, density, seed).unwrap();
            let mut reused = AStar::new(&map, MoveRule::default());
            for (c0, r0, c1, r1) in ends {
                let start = Cell::new(c0 % width, r0 % height);
                let goal = Cell::new(c1 % width, r1 % height);
                let fresh = astar(&map, start, goal, MoveRule::default());
                proptest::prop_assert_eq!(reused.find(start, goal), fresh);
            }
        }
    }

    #[test]
    fn the_cheaper_detour_beats_the_straight_line() {
        // A mud band across the middle row, with a floor gap at the right end.
        let mut map = GridMap::new("t", 4, 3).unwrap();
        for col in 0..3 {
            map.set_cost(Cell::new(col, 1), 9).unwrap();
        }
        let (start, goal) = (Cell::new(0, 0), Cell::new(0, 2));
        let path = astar(&map, start, goal, MoveRule::default()).unwrap();
        assert!(path.cells.contains(&Cell::new(3, 1)), "{:?}", path.cells);
        let detour = 4.0 + 2.0 * std::f64::consts::SQRT_2;
        assert!((map.path_cost(&path.cells) - detour).abs() < 1e-12);
        assert!(path.length > 2.0);
    }

    #[test]
    fn unit_costs_keep_the_length_bit_for_bit() {
        let map = crate::map::generate::random_obstacles(40, 30, 0.25, 3).unwrap();
        let path = astar(&map, map.start(), map.goal(), MoveRule::default()).unwrap();
        assert_eq!(map.path_cost(&path.cells).to_bits(), path.length.to_bits());
    }

    #[test]
    fn reused_search_gives_the_same_answers() {
        let map = map_from_rows(&["....", ".@@.", "...."]);
        let mut search = AStar::new(&map, MoveRule::default());
        let first = search.find(Cell::new(0, 0), Cell::new(3, 2));
        let second = search.find(Cell::new(0, 0), Cell::new(3, 2));
        assert_eq!(first, second);
        assert_eq!(
            search
                .find(Cell::new(0, 0), Cell::new(0, 0))
                .map(|p| p.length),
            Some(0.0)
        );
    }
}
