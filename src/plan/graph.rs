//! A compact table of the legal moves of a map: one byte per cell whose bit `d` says whether
//! the move in direction `d` (clockwise from north, [`Direction::ALL`]) is legal, plus the eight
//! index offsets of those moves. An ant step reads one byte and at most eight neighbours, and
//! the table takes one byte per cell even on a 4096 × 4096 map.

use crate::map::{Direction, GridMap, MoveRule};

/// The legal moves of every cell of one map under one move rule.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveGraph {
    masks: Vec<u8>,
    offsets: [isize; 8],
}

impl MoveGraph {
    /// The move table of `map` under `rule`. Blocked cells have no moves.
    pub fn new(map: &GridMap, rule: MoveRule) -> Self {
        let width = map.width() as isize;
        let offsets = Direction::ALL.map(|direction| {
            let (d_col, d_row) = direction.offset();
            d_row * width + d_col
        });
        let masks = (0..map.len())
            .map(|index| {
                let cell = map.cell_at(index);
                if map.is_blocked(cell) {
                    return 0;
                }
                Direction::ALL
                    .into_iter()
                    .enumerate()
                    .filter(|&(_, direction)| map.can_move(cell, direction, rule).is_some())
                    .fold(0u8, |mask, (bit, _)| mask | (1 << bit))
            })
            .collect();
        Self { masks, offsets }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.masks.len()
    }

    /// Whether the table has no cells (never true for a map).
    pub fn is_empty(&self) -> bool {
        self.masks.is_empty()
    }

    /// The legal-move bits of cell `index`: bit `d` for direction `Direction::ALL[d]`.
    pub fn mask(&self, index: usize) -> u8 {
        self.masks[index]
    }

    /// The cell reached from `index` by the move in direction number `direction` (0 = north,
    /// clockwise). Only meaningful when that move is legal.
    pub fn neighbour(&self, index: usize, direction: usize) -> usize {
        index.wrapping_add_signed(self.offsets[direction])
    }

    /// Whether direction number `direction` is a diagonal (√2) step: the odd ones.
    pub const fn is_diagonal(direction: usize) -> bool {
        direction % 2 == 1
    }

    /// The legal moves from cell `index`, clockwise from north: `(target, diagonal)`.
    pub fn moves(&self, index: usize) -> impl Iterator<Item = (usize, bool)> + '_ {
        let mask = self.masks[index];
        (0..8)
            .filter(move |&direction| mask & (1 << direction) != 0)
            .map(move |direction| {
                (
                    self.neighbour(index, direction),
                    Self::is_diagonal(direction),
                )
            })
    }

    /// The direction number of the legal move from `from` to `to`, if there is one.
    pub fn direction_to(&self, from: usize, to: usize) -> Option<usize> {
        let mask = self.masks[from];
        (0..8).find(|&direction| {
            mask & (1 << direction) != 0 && self.neighbour(from, direction) == to
        })
    }

    /// The moves into cell `index`, as edge numbers `8·source + direction` (the move rules
    /// are symmetric: `i → j` is legal exactly when `j → i` is, between free cells).
    pub fn in_edges(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        let mask = self.masks[index];
        (0..8)
            .filter(move |&back| mask & (1 << back) != 0)
            .map(move |back| 8 * self.neighbour(index, back) + (back + 4) % 8)
    }

    /// Whether a single legal move leads from cell `from` to cell `to`.
    pub fn is_move(&self, from: usize, to: usize) -> bool {
        self.moves(from).any(|(target, _)| target == to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_follow_the_map_rule() {
        let mask = vec![false, false, true, false];
        let map = GridMap::from_mask("t", 2, 2, mask).unwrap();
        let strict = MoveGraph::new(&map, MoveRule::NoCornerCutting);
        assert_eq!(strict.moves(0).collect::<Vec<_>>(), vec![(1, false)]);
        let cutting = MoveGraph::new(&map, MoveRule::CornerCutting);
        assert_eq!(
            cutting.moves(0).collect::<Vec<_>>(),
            vec![(1, false), (3, true)]
        );
        assert_eq!(cutting.mask(2), 0);
        assert!(cutting.is_move(3, 0) && !strict.is_move(3, 0));
    }

    #[test]
    fn in_edges_are_the_moves_that_arrive() {
        let map = crate::map::generate::random_obstacles(9, 7, 0.3, 5).unwrap();
        for rule in [
            MoveRule::NoCornerCutting,
            MoveRule::CornerCutting,
            MoveRule::FourNeighbour,
        ] {
            let graph = MoveGraph::new(&map, rule);
            for index in 0..map.len() {
                let mut arriving: Vec<usize> = (0..map.len())
                    .flat_map(|from| (0..8).map(move |d| (from, d)))
                    .filter(|&(from, d)| {
                        graph.mask(from) & (1 << d) != 0 && graph.neighbour(from, d) == index
                    })
                    .map(|(from, d)| 8 * from + d)
                    .collect();
                let mut found: Vec<usize> = graph.in_edges(index).collect();
                arriving.sort_unstable();
                found.sort_unstable();
                assert_eq!(found, arriving, "{rule:?} cell {index}");
                for edge in found {
                    assert_eq!(graph.direction_to(edge / 8, index), Some(edge % 8));
                }
            }
            if rule == MoveRule::FourNeighbour {
                assert!((0..map.len()).all(|i| graph.mask(i) & 0b1010_1010 == 0));
            }
        }
    }

    #[test]
    fn moves_agree_with_the_map_everywhere() {
        let map = crate::map::generate::random_obstacles(9, 7, 0.3, 2).unwrap();
        for rule in [MoveRule::NoCornerCutting, MoveRule::CornerCutting] {
            let graph = MoveGraph::new(&map, rule);
            for index in 0..map.len() {
                let expected: Vec<(usize, bool)> = map
                    .neighbours(map.cell_at(index), rule)
                    .map(|(cell, step)| (map.index(cell), step > 1.0))
                    .collect();
                let expected = if map.is_free(map.cell_at(index)) {
                    expected
                } else {
                    Vec::new()
                };
                assert_eq!(graph.moves(index).collect::<Vec<_>>(), expected);
            }
        }
    }
}
