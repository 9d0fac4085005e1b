//! Where start and goal go on a map whose file stores none (MovingAI, ROS, images): far apart
//! in the largest free area, on cells with room around them — never on an isolated speck of a
//! SLAM map, from which nothing can be reached.

use std::collections::VecDeque;

use super::cell::{Cell, Direction};
use super::clearance::ClearanceField;
use super::error::MapError;
use super::grid::{GridMap, MoveRule};

/// The room an endpoint gets where the area has it, metres: enough for a robot about a metre
/// across to stand and turn (the built-in quadruped needs 0.52 m with its clearance).
pub const ENDPOINT_ROOM_M: f64 = 0.6;

/// The share of an area's widest room that its endpoints get where it has less than
/// [`ENDPOINT_ROOM_M`]: most of what there is, with a choice of cells left.
pub const ROOM_SHARE: f64 = 0.75;

/// Where the endpoints were put, for the message that says so.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedEndpoints {
    /// The start cell.
    pub start: Cell,
    /// The goal cell.
    pub goal: Cell,
    /// Free cells in the area both lie in (the largest, 8-connected without corner cutting).
    pub area_cells: usize,
    /// Free cells on the whole map.
    pub free_cells: usize,
    /// The straight distance between them, metres.
    pub distance_m: f64,
}

/// Puts start and goal far apart in `map`'s largest free area: on cells at least
/// [`ENDPOINT_ROOM_M`] (or [`ROOM_SHARE`] of the area's widest room, if that is less) from any
/// obstacle,
/// the pair found by two breadth-first sweeps (the cell farthest from the area's first cell,
/// then the cell farthest from that one, in steps). Deterministic; O(cells).
pub fn place_far_apart(map: &mut GridMap) -> Result<PlacedEndpoints, MapError> {
    let (area, free_cells) = largest_area(map).ok_or(MapError::NoFreeCell)?;
    let field = ClearanceField::new(map);
    let widest = area
        .iter()
        .map(|&index| field.at(map.cell_at(index)))
        .fold(0.0, f64::max);
    let room_m = ENDPOINT_ROOM_M.min(ROOM_SHARE * widest);
    let roomy = |index: usize| field.at(map.cell_at(index)) >= room_m;
    let first = area.iter().copied().find(|&i| roomy(i)).unwrap_or(area[0]);
    let one_end = farthest(map, first, &roomy);
    let other_end = farthest(map, one_end, &roomy);
    let (start, goal) = (map.cell_at(one_end), map.cell_at(other_end));
    map.set_start(start)?;
    map.set_goal(goal)?;
    let ([x0, y0], [x1, y1]) = (map.centre_m(start), map.centre_m(goal));
    Ok(PlacedEndpoints {
        start,
        goal,
        area_cells: area.len(),
        free_cells,
        distance_m: (x1 - x0).hypot(y1 - y0),
    })
}

/// The cells reachable in one move from `index` (the MovingAI rule: no corner cutting).
fn moves(map: &GridMap, index: usize) -> impl Iterator<Item = usize> + '_ {
    let cell = map.cell_at(index);
    Direction::ALL.into_iter().filter_map(move |direction| {
        map.can_move(cell, direction, MoveRule::NoCornerCutting)
            .map(|next| map.index(next))
    })
}

/// The cells of the largest free area (the first of equal ones in reading order), in the
/// order a sweep from its first cell meets them, and the number of free cells in all.
fn largest_area(map: &GridMap) -> Option<(Vec<usize>, usize)> {
    let mut seen = vec![false; map.len()];
    let mut best: Vec<usize> = Vec::new();
    let mut free_cells = 0;
    let mut queue = VecDeque::new();
    for first in 0..map.len() {
        if seen[first] || map.is_blocked(map.cell_at(first)) {
            continue;
        }
        let mut area = vec![first];
        seen[first] = true;
        queue.push_back(first);
        while let Some(index) = queue.pop_front() {
            for next in moves(map, index) {
                if !seen[next] {
                    seen[next] = true;
                    area.push(next);
                    queue.push_back(next);
                }
            }
        }
        free_cells += area.len();
        if area.len() > best.len() {
            best = area;
        }
    }
    (!best.is_empty()).then_some((best, free_cells))
}

/// The cell that `accept` takes, farthest in steps from `from` (the last such a breadth-first
/// sweep meets), or `from` when it takes none.
fn farthest(map: &GridMap, from: usize, accept: &dyn Fn(usize) -> bool) -> usize {
    let mut seen = vec![false; map.len()];
    let mut queue = VecDeque::from([from]);
    seen[from] = true;
    let mut last = from;
    while let Some(index) = queue.pop_front() {
        if accept(index) {
            last = index;
        }
        for next in moves(map, index) {
            if !seen[next] {
                seen[next] = true;
                queue.push_back(next);
            }
        }
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows;

    #[test]
    fn endpoints_go_far_apart_in_the_largest_area_not_on_a_speck() {
        // A free speck at the top left, walled off; the large area below.
        let mut map = map_from_rows(&[
            ".@..........",
            "@@@@@@@@@@@@",
            "............",
            "............",
            "............",
            "............",
        ]);
        let placed = place_far_apart(&mut map).unwrap();
        assert_eq!(placed.area_cells, 48);
        assert_eq!(placed.free_cells, 59);
        for end in [placed.start, placed.goal] {
            assert!(end.row >= 2, "{end}");
        }
        assert!(
            placed.start.col.abs_diff(placed.goal.col) >= 9,
            "{placed:?}"
        );
        assert_eq!((map.start(), map.goal()), (placed.start, placed.goal));
    }

    #[test]
    fn a_map_without_free_cells_is_refused() {
        let mut map = GridMap::new("walls", 2, 2).unwrap();
        for index in 0..4 {
            map.set_blocked(map.cell_at(index), true);
        }
        assert_eq!(place_far_apart(&mut map), Err(MapError::NoFreeCell));
    }
}
