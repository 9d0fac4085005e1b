//! A* with the octile heuristic and the map's move rule: the optimality oracle. It minimises
//! the path's cost under the one cost rule of [`crate::map::terrain`] (a move costs
//! `d · (c_i + c_j) / 2`); the octile distance stays admissible and consistent because no
//! cost is below 1. On a map without costs the cost is the length, and the lengths match the
//! MovingAI `.scen` optima exactly (no corner cutting).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::map::terrain::move_cost;
use crate::map::{Cell, Direction, GridMap, MoveRule, step_lengths};

use super::GridPath;

/// The octile distance between two cells: the shortest 8-connected length on an empty grid.
pub fn octile_distance(a: Cell, b: Cell) -> f64 {
    let dx = a.col.abs_diff(b.col) as f64;
    let dy = a.row.abs_diff(b.row) as f64;
    let (low, high) = if dx < dy { (dx, dy) } else { (dy, dx) };
    high + (std::f64::consts::SQRT_2 - 1.0) * low
}

/// An entry of the open list: 16 bytes, so the heap stays compact.
#[derive(Debug, Clone, Copy)]
struct OpenNode {
    f: f64,
    /// `g` rounded to `f32`: used only to break ties between equal `f`.
    g_tie: f32,
    index: u32,
}

/// What the search knows of one cell, in one place so an expansion touches one cache line.
#[derive(Debug, Clone, Copy)]
struct CellState {
    g: f64,
    parent: u32,
    /// `2·generation` when the cell was reached in the current query, `2·generation + 1` once
    /// it is closed; anything smaller means untouched in this query.
    stamp: u32,
}

impl PartialEq for OpenNode {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for OpenNode {}

impl PartialOrd for OpenNode {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for OpenNode {
    /// The max-heap pops the lowest `f`; among equal `f`, the deepest node (largest `g`),
    /// which expands far fewer cells on open ground.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g_tie.total_cmp(&other.g_tie))
            .then_with(|| other.index.cmp(&self.index))
    }
}

/// A reusable A* search over one map: its buffers are allocated once and reset in O(1) per
/// query with a generation stamp, so running many scenarios costs no allocation.
///
/// The map is copied into a grid padded with one blocked cell on every side, so a neighbour is
/// one index offset away and no move needs a bounds check.
pub struct AStar<'map> {
    map: &'map GridMap,
    /// Width of the padded grid (`map.width() + 2`).
    stride: usize,
    /// Per padded cell, bit `d` set when the move in `Direction::ALL[d]` is legal.
    moves: Vec<u8>,
    /// Per padded cell, its terrain cost (1 for the padding, which is never entered).
    costs: Vec<u8>,
    state: Vec<CellState>,
    generation: u32,
    open: BinaryHeap<OpenNode>,
    /// Cells expanded by the last query.
    pub expanded: usize,
}

impl<'map> AStar<'map> {
    /// A search over `map` under `rule`.
    pub fn new(map: &'map GridMap, rule: MoveRule) -> Self {
        let stride = map.width() + 2;
        let padded_len = stride * (map.height() + 2);
        let mut moves = vec![0u8; padded_len];
        let mut costs = vec![1u8; padded_len];
        for row in 0..map.height() {
            for col in 0..map.width() {
                let cell = Cell::new(col, row);
                if map.is_blocked(cell) {
                    continue;
                }
                costs[(row + 1) * stride + col + 1] = map.cost(cell);
                moves[(row + 1) * stride + col + 1] = Direction::ALL
                    .iter()
                    .enumerate()
                    .filter(|&(_, &direction)| map.can_move(cell, direction, rule).is_some())
                    .fold(0u8, |mask, (bit, _)| mask | (1 << bit));
            }
        }
        let untouched = CellState {
            g: 0.0,
            parent: u32::MAX,
            stamp: 0,
        };
        Self {
            map,
            stride,
            moves,
            costs,
            state: vec![untouched; padded_len],
            generation: 0,
            open: BinaryHeap::new(),
            expanded: 0,
        }
    }

    fn padded_index(&self, cell: Cell) -> usize {
        (cell.row + 1) * self.stride + cell.col + 1
    }

    fn cell_of(&self, padded: usize) -> Cell {
        Cell::new(padded % self.stride - 1, padded / self.stride - 1)
    }

    /// The cheapest path from `start` to `goal` (the shortest on a map without costs), or
    /// `None` if there is none (or either end is outside the map or blocked). Its cost is
    /// `map.path_cost(&path.cells)`, bit for bit what the search summed.
    pub fn find(&mut self, start: Cell, goal: Cell) -> Option<GridPath> {
        if self.map.is_blocked(start) || self.map.is_blocked(goal) {
            return None;
        }
        if self.generation >= u32::MAX / 2 - 1 {
            self.state.iter_mut().for_each(|s| s.stamp = 0);
            self.generation = 0;
        }
        self.generation += 1;
        let reached = 2 * self.generation;
        let closed = reached + 1;
        self.open.clear();
        self.expanded = 0;
        let stride = self.stride as isize;
        let start_index = self.padded_index(start);
        let goal_index = self.padded_index(goal);
        self.state[start_index] = CellState {
            g: 0.0,
            parent: u32::MAX,
            stamp: reached,
        };
        self.open.push(OpenNode {
            f: octile_distance(start, goal),
            g_tie: 0.0,
            index: start_index as u32,
        });
        while let Some(node) = self.open.pop() {
            let index = node.index as usize;
            let current = self.state[index];
            if current.stamp == closed {
                continue;
            }
            self.state[index].stamp = closed;
            self.expanded += 1;
            if index == goal_index {
                return Some(self.trace(goal_index));
            }
            let cell = self.cell_of(index);
            let cost_here = self.costs[index];
            let mut legal = self.moves[index];
            while legal != 0 {
                let bit = legal.trailing_zeros() as usize;
                legal &= legal - 1;
                let direction = Direction::ALL[bit];
                let (dc, dr) = direction.offset();
                let next_index = (index as isize + dr * stride + dc) as usize;
                let step = move_cost(direction.step_length(), cost_here, self.costs[next_index]);
                let next_state = &mut self.state[next_index];
                let g = current.g + step;
                let improves =
                    next_state.stamp < reached || (next_state.stamp == reached && g < next_state.g);
                if improves {
                    *next_state = CellState {
                        g,
                        parent: index as u32,
                        stamp: reached,
                    };
                    let next = Cell::new(
                        cell.col.wrapping_add_signed(dc),
                        cell.row.wrapping_add_signed(dr),
                    );
                    self.open.push(OpenNode {
                        f: g + octile_distance(next, goal),
                        g_tie: g as f32,
                        index: next_index as u32,
                    });
                }
            }
        }
        None
    }

    fn trace(&self, goal_index: usize) -> GridPath {
        let mut cells = Vec::new();
        let mut index = goal_index;
        loop {
            cells.push(self.cell_of(index));
            let parent = self.state[index].parent;
            if parent == u32::MAX {
                break;
            }
            index = parent as usize;
        }
        cells.reverse();
        // The length summed step by step from the start, as `g` was: on a map without costs
        // it is `g` bit for bit.
        let length = step_lengths(&cells).fold(0.0, |total, step| total + step);
        GridPath { length, cells }
    }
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
