//! What the colony may know about a map beyond its straight lines — our extensions for large
//! maps (SPEC §3.7, docs/planners.md, "Large maps"): the obstacle-aware distance of every cell to a cell
//! (one Dijkstra over the legal moves, as A*-guided ant colonies use it), dead-end filling (cells
//! that no shortest path can use become walls for the ants before they start), and the banded
//! logarithm that lets the progress heuristic keep its contrast hundreds of cells from the goal.
//!
//! All of it is cost-aware (SPEC §9): a distance is the cost of the cheapest path under the
//! terrain cost rule `d · (c_i + c_j) / 2`, which on a map without costs is its length.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::map::terrain::move_cost;
use crate::map::{Cell, Direction, GridMap, MoveRule};

use super::graph::MoveGraph;

/// An entry of the Dijkstra queue: the smallest distance first, then the smallest index.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Queued {
    distance: f64,
    index: usize,
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .distance
            .total_cmp(&self.distance)
            .then_with(|| other.index.cmp(&self.index))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The cost of the cheapest legal path from every cell to `source` (moves and their costs are
/// symmetric, so also from `source` to every cell) on cells of row-major `costs`, in cell
/// units; its length on a map without costs; infinite where no path exists. One Dijkstra over
/// `graph`, O(n log n).
pub fn distance_field(graph: &MoveGraph, costs: &[u8], source: usize) -> Vec<f64> {
    let mut distance = vec![f64::INFINITY; graph.len()];
    let mut queue = BinaryHeap::new();
    distance[source] = 0.0;
    queue.push(Queued {
        distance: 0.0,
        index: source,
    });
    while let Some(Queued { distance: d, index }) = queue.pop() {
        if d > distance[index] {
            continue;
        }
        let moves = graph.mask(index);
        for direction in (0..8).filter(|&direction| moves & (1 << direction) != 0) {
            let next = graph.neighbour(index, direction);
            let through = d + move_cost(
                Direction::ALL[direction].step_length(),
                costs[index],
                costs[next],
            );
            if through < distance[next] {
                distance[next] = through;
                queue.push(Queued {
                    distance: through,
                    index: next,
                });
            }
        }
    }
    distance
}

/// Whether blocking `cell` keeps every pair of its legal neighbours one legal move apart, that
/// move costing no more than the two through `cell`. Then a path through `cell` always has a
/// shortcut at most as costly (without costs: one move of at most √2 against two of at least
/// 2), so no cheapest path needs it, and no diagonal move past its corner is lost either (the
/// two ends of such a move are both its neighbours and would have to stay one move apart).
fn is_dead_end(map: &mut GridMap, cell: Cell, rule: MoveRule) -> bool {
    let neighbours: Vec<(Cell, f64)> = map.neighbours(cell, rule).collect();
    let cost = map.cost(cell);
    let via = |(to, step): (Cell, f64)| move_cost(step, cost, map.cost(to));
    let through: Vec<f64> = neighbours.iter().map(|&n| via(n)).collect();
    map.set_blocked(cell, true);
    let mut neighbours_adjacent = true;
    'pairs: for (position, &(a, _)) in neighbours.iter().enumerate() {
        for (offset, &(b, _)) in neighbours[position + 1..].iter().enumerate() {
            let detour = through[position] + through[position + 1 + offset];
            let one_move = Direction::ALL.into_iter().any(|direction| {
                map.can_move(a, direction, rule) == Some(b)
                    && move_cost(direction.step_length(), map.cost(a), map.cost(b)) <= detour
            });
            if !one_move {
                neighbours_adjacent = false;
                break 'pairs;
            }
        }
    }
    map.set_blocked(cell, false);
    // Blocking and freeing a cell leaves it plain floor: give it back its terrain.
    let _ = map.set_cost(cell, cost);
    neighbours_adjacent
}

/// Dead-end filling (ours, after the maze-solving method of that name, extended to 8-connected
/// moves): blocks, again and again until none is left, every free cell other than `keep` whose
/// legal neighbours stay pairwise one move apart without it — the tips of one-cell pockets and
/// corridors, then the cells behind them. The length of every shortest path between the cells
/// that remain is unchanged (and, on a map with costs, the cost of every cheapest path).
/// Returns the filled map and how many cells it blocked.
pub fn fill_dead_ends(map: &GridMap, rule: MoveRule, keep: &[Cell]) -> (GridMap, usize) {
    let mut filled = map.clone();
    let mut pending: Vec<Cell> = (0..map.len()).rev().map(|i| map.cell_at(i)).collect();
    let mut queued = vec![true; map.len()];
    let mut count = 0;
    while let Some(cell) = pending.pop() {
        queued[map.index(cell)] = false;
        if filled.is_blocked(cell) || keep.contains(&cell) || !is_dead_end(&mut filled, cell, rule)
        {
            continue;
        }
        let neighbours: Vec<Cell> = filled.neighbours(cell, rule).map(|(to, _)| to).collect();
        filled.set_blocked(cell, true);
        count += 1;
        for neighbour in neighbours {
            let index = map.index(neighbour);
            if !queued[index] {
                queued[index] = true;
                pending.push(neighbour);
            }
        }
    }
    (filled, count)
}

/// The width of a band of goal distance on a map without costs, in cells: at least the
/// longest step (√2), so two neighbours always lie in the same or adjacent bands.
pub const BAND_WIDTH: f64 = 2.0;

/// The band width on a map whose costliest cell costs `max_cost`: `BAND_WIDTH · max_cost`, at
/// least the costliest step (`√2 · max_cost`), so neighbours stay in the same or adjacent bands.
pub fn band_width(max_cost: u8) -> f64 {
    BAND_WIDTH * f64::from(max_cost)
}

/// The band of a goal distance: `⌊h / B⌋` for band width `B` (0 where the goal cannot be
/// reached; such cells are never next to one that can, so their band is never compared).
pub fn band_of(distance: f64, width: f64) -> u32 {
    if distance.is_finite() {
        (distance / width) as u32
    } else {
        0
    }
}

/// The progress heuristic's logarithm for a step costing `d_ij` onto a cell at goal distance
/// `h_j`, bands `width` wide (ours): `ln η = −κ·(d_ij + h_j − B·band(h_j))`. The true heuristic is
/// `η_ij = exp(−κ·(d_ij + h_j − h_i))` — it depends only on how much the step costs beyond the
/// progress it makes, so its contrast between neighbours is the same next to the goal and 500
/// cells away. `exp(κ·h_i)` is common to every move from i and cancels in eq. 1; what is left
/// is split into this per-cell part, which never underflows, and a factor per band difference
/// ([`band_factors`]).
pub fn progress_ln_eta(kappa: f64, d_ij: f64, h_j: f64, width: f64) -> f64 {
    if !h_j.is_finite() {
        return f64::NEG_INFINITY;
    }
    -kappa * (d_ij + h_j - width * f64::from(band_of(h_j, width)))
}

/// `η^β` of a step that enters band `b_i − 1`, `b_i` or `b_i + 1` from band `b_i`, relative to
/// a step within the band: `exp(−β·κ·B·Δb)` for Δb = −1, 0, 1, bands `width` wide.
pub fn band_factors(beta: f64, kappa: f64, width: f64) -> [f64; 3] {
    [-1.0, 0.0, 1.0].map(|delta: f64| (-beta * kappa * width * delta).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows as text_map;
    use crate::plan::astar::astar;

    #[test]
    fn distance_field_matches_astar_everywhere() {
        let map = text_map(&[
            "..........",
            ".@@@@@@@..",
            ".......@..",
            "@@@@@..@..",
            "....@..@..",
            "..@.@.....",
        ]);
        let rule = MoveRule::NoCornerCutting;
        let graph = MoveGraph::new(&map, rule);
        let goal = map.index(map.goal());
        let field = distance_field(&graph, map.costs(), goal);
        for (index, &distance) in field.iter().enumerate() {
            let cell = map.cell_at(index);
            match astar(&map, cell, map.goal(), rule) {
                Some(path) => assert!((distance - path.length).abs() < 1e-9, "{cell}"),
                None => assert!(distance.is_infinite(), "{cell}"),
            }
        }
    }

    #[test]
    fn filling_blocks_pockets_and_keeps_every_shortest_length() {
        let map = text_map(&[
            "..........",
            ".@@@@@@@..",
            ".@.@.@.@..",
            ".@.@.@.@..",
            "..........",
        ]);
        let rule = MoveRule::NoCornerCutting;
        let (filled, count) = fill_dead_ends(&map, rule, &[map.start(), map.goal()]);
        // The three two-cell pockets open to the bottom row fill up, the rest stays.
        assert_eq!(count, 6);
        for col in [2, 4, 6] {
            assert!(filled.is_blocked(Cell::new(col, 2)) && filled.is_blocked(Cell::new(col, 3)));
        }
        assert!(filled.is_free(Cell::new(0, 4)));
        for index in 0..map.len() {
            let cell = map.cell_at(index);
            if filled.is_blocked(cell) {
                continue;
            }
            let before = astar(&map, cell, map.goal(), rule).map(|p| p.length);
            let after = astar(&filled, cell, map.goal(), rule).map(|p| p.length);
            match (before, after) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{cell}: {a} vs {b}"),
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "{cell}"),
            }
        }
    }

    #[test]
    fn cost_aware_fields_and_filling_keep_every_cheapest_cost() {
        let rule = MoveRule::NoCornerCutting;
        for seed in 0..6 {
            let mut map = crate::map::generate::random_obstacles(12, 9, 0.3, seed).unwrap();
            crate::map::generate::random_terrain(&mut map, 9, seed);
            let graph = MoveGraph::new(&map, rule);
            let field = distance_field(&graph, map.costs(), map.index(map.goal()));
            let (filled, _) = fill_dead_ends(&map, rule, &[map.start(), map.goal()]);
            for (index, &distance) in field.iter().enumerate() {
                let cell = map.cell_at(index);
                let optimum = astar(&map, cell, map.goal(), rule).map(|p| p.cost(&map));
                match optimum {
                    Some(cost) => assert!((distance - cost).abs() < 1e-9, "{seed} {cell}"),
                    None => assert!(distance.is_infinite(), "{seed} {cell}"),
                }
                if filled.is_free(cell) {
                    assert_eq!(filled.cost(cell), map.cost(cell));
                    let after = astar(&filled, cell, map.goal(), rule).map(|p| p.cost(&filled));
                    match (optimum, after) {
                        (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{seed} {cell}"),
                        (a, b) => assert_eq!(a.is_some(), b.is_some(), "{seed} {cell}"),
                    }
                }
            }
        }
    }

    #[test]
    fn open_rooms_are_not_filled() {
        let map = text_map(&["......", "......", "......"]);
        let (_, count) = fill_dead_ends(&map, MoveRule::NoCornerCutting, &[]);
        assert_eq!(
            count, 0,
            "a room corner is needed by the diagonals around it"
        );
    }

    #[test]
    fn progress_heuristic_keeps_its_contrast_far_from_the_goal() {
        let (kappa, beta) = (0.5, 7.0);
        // Moving straight toward the goal against a sideways step, near and far.
        for h_i in [3.0, 503.0] {
            let ratio = |d_ij: f64, h_j: f64| {
                let ln = progress_ln_eta(kappa, d_ij, h_j, BAND_WIDTH);
                let delta = band_of(h_j, BAND_WIDTH) as i64 - band_of(h_i, BAND_WIDTH) as i64;
                (beta * ln).exp() * band_factors(beta, kappa, BAND_WIDTH)[(delta + 1) as usize]
            };
            let toward = ratio(1.0, h_i - 1.0);
            let sideways = ratio(1.0, h_i);
            let expected = (-beta * kappa).exp();
            assert!((sideways / toward - expected).abs() < 1e-12, "h_i = {h_i}");
        }
    }
}
