//! Room around every cell: the distance from each cell centre to the nearest obstacle, the
//! configuration-space map a robot of a given size plans on (nav2's inflation layer: a hard
//! band, then an exponentially decaying cost), and the widest path — where a map is too narrow
//! for a robot, the place that decides it.
//!
//! Distances are measured from a cell's centre to the nearest edge of an obstacle cell, and
//! the map's border counts as an obstacle (as in [`crate::path::segment_clearance_m`]): the
//! distance is `(√q − ½)·s` for `q` the squared distance in cells to the nearest obstacle
//! centre (exact Euclidean, Felzenszwalb–Huttenlocher), exact when that obstacle lies in the
//! same row or column, at most 0.21 cells more along a diagonal.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::cell::{Cell, Direction};
use super::grid::{GridMap, MoveRule};
use super::terrain::MAX_COST;

/// How far each cell's centre is from the nearest obstacle or the border, in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceField {
    width: usize,
    metres: Vec<f32>,
}

/// A large finite stand-in for "no obstacle yet" in the distance transform (infinity would
/// turn the parabola intersections into NaN).
const FAR: f64 = 1e18;

impl ClearanceField {
    /// The field of `map`: one exact Euclidean distance transform, O(cells).
    pub fn new(map: &GridMap) -> Self {
        let (width, height) = (map.width(), map.height());
        let mut squared = vec![FAR; map.len()];
        let mut line = Line::new(width.max(height));
        // Columns first, with the border rows above and below as obstacles…
        for col in 0..width {
            for row in 0..height {
                line.input[row] = if map.is_blocked(Cell::new(col, row)) {
                    0.0
                } else {
                    FAR
                };
            }
            line.transform(height);
            for row in 0..height {
                let to_border = ((row + 1).min(height - row) as f64).powi(2);
                squared[row * width + col] = line.output[row].min(to_border);
            }
        }
        // …then rows, with the border columns left and right.
        let s = map.cell_size_m();
        let mut metres = vec![0.0_f32; map.len()];
        for row in 0..height {
            line.input[..width].copy_from_slice(&squared[row * width..(row + 1) * width]);
            line.transform(width);
            for col in 0..width {
                let to_border = ((col + 1).min(width - col) as f64).powi(2);
                let cells = line.output[col].min(to_border).sqrt();
                metres[row * width + col] = ((cells - 0.5).max(0.0) * s) as f32;
            }
        }
        Self { width, metres }
    }

    /// The distance of `cell`'s centre from the nearest obstacle edge or the border, in
    /// metres (0 on an obstacle).
    pub fn at(&self, cell: Cell) -> f64 {
        f64::from(self.metres[cell.row * self.width + cell.col])
    }
}

/// The buffers of the 1-D squared distance transform (the lower envelope of parabolas).
struct Line {
    input: Vec<f64>,
    output: Vec<f64>,
    sites: Vec<usize>,
    bounds: Vec<f64>,
}

impl Line {
    fn new(len: usize) -> Self {
        Self {
            input: vec![FAR; len],
            output: vec![FAR; len],
            sites: vec![0; len],
            bounds: vec![0.0; len + 1],
        }
    }

    /// `output[q] = min_p (q − p)² + input[p]` over the first `n` entries.
    fn transform(&mut self, n: usize) {
        let f = &self.input;
        let parabola = |p: usize| f[p] + (p * p) as f64;
        let (sites, bounds) = (&mut self.sites, &mut self.bounds);
        let mut k = 0;
        sites[0] = 0;
        bounds[0] = f64::NEG_INFINITY;
        bounds[1] = f64::INFINITY;
        for q in 1..n {
            let mut s;
            loop {
                let p = sites[k];
                s = (parabola(q) - parabola(p)) / (2.0 * (q - p) as f64);
                if s <= bounds[k] && k > 0 {
                    k -= 1;
                } else {
                    break;
                }
            }
            if s <= bounds[k] {
                // k == 0 and the new parabola is lower everywhere left of the old bound.
                sites[0] = q;
                bounds[1] = f64::INFINITY;
                continue;
            }
            k += 1;
            sites[k] = q;
            bounds[k] = s;
            bounds[k + 1] = f64::INFINITY;
        }
        k = 0;
        for q in 0..n {
            while bounds[k + 1] < q as f64 {
                k += 1;
            }
            let p = sites[k];
            self.output[q] = (q.abs_diff(p) as f64).powi(2) + f[p];
        }
    }
}

/// The room a robot needs, as nav2's inflation layer has it: cells nearer an obstacle than
/// `lethal_m` are walls for the planner; between `lethal_m` and `radius_m` a cell costs
/// `round(8 · e^(−cost_scaling · (d − lethal_m)))` more (added to its terrain, capped at 9), so
/// paths keep to the middle of aisles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflation {
    /// The distance below which a cell is blocked: the robot's inscribed radius plus the
    /// clearance it keeps, metres.
    pub lethal_m: f64,
    /// The distance up to which a cell costs more, metres (nav2's `inflation_radius`).
    pub radius_m: f64,
    /// How fast the extra cost decays beyond `lethal_m`, per metre (nav2's
    /// `cost_scaling_factor`).
    pub cost_scaling: f64,
}

/// The largest cost the inflation adds to a cell: from plain floor to the dearest terrain.
pub const MAX_INFLATION_COST: u8 = MAX_COST - 1;

/// The mark of a cell in the lethal band in [`Inflation::band`].
pub const LETHAL: u8 = u8::MAX;

impl Inflation {
    /// The extra cost of a free cell `distance_m` from the nearest obstacle, or `None` when the
    /// cell is inside the lethal band.
    pub fn extra_cost(&self, distance_m: f64) -> Option<u8> {
        if distance_m < self.lethal_m {
            return None;
        }
        if distance_m >= self.radius_m {
            return Some(0);
        }
        let decay = (-self.cost_scaling * (distance_m - self.lethal_m)).exp();
        Some((f64::from(MAX_INFLATION_COST) * decay).round() as u8)
    }

    /// Per cell of `map`, row-major: [`LETHAL`] for a free cell in the lethal band, else the
    /// extra cost 0..=8 ([`Inflation::extra_cost`]); 0 on obstacles. What the map view's
    /// footprint layer shows and what [`Inflation::apply`] plans on.
    pub fn band(&self, map: &GridMap, field: &ClearanceField) -> Vec<u8> {
        (0..map.len())
            .map(|index| {
                let cell = map.cell_at(index);
                if map.is_blocked(cell) {
                    0
                } else {
                    self.extra_cost(field.at(cell)).unwrap_or(LETHAL)
                }
            })
            .collect()
    }

    /// The map a robot plans on: `map` with the lethal band blocked and the inflation cost
    /// added to every cell within `radius_m` (start and goal are blocked too when they lie in
    /// the band: check them first). Its name, endpoints and terrain table are `map`'s.
    pub fn apply(&self, map: &GridMap, field: &ClearanceField) -> GridMap {
        let mut planning = map.clone();
        for (index, extra) in self.band(map, field).into_iter().enumerate() {
            let cell = map.cell_at(index);
            match extra {
                0 => {}
                LETHAL => planning.set_blocked(cell, true),
                extra => {
                    let cost = (map.cost(cell) + extra).min(MAX_COST);
                    // A free cell and a cost within 1..=9: this cannot fail.
                    let _ = planning.set_cost(cell, cost);
                }
            }
        }
        planning
    }
}

/// The widest path: of all paths from `start` to `goal` under `rule`, one whose narrowest
/// cell is as far from the obstacles as any path's can be, with that cell.
#[derive(Debug, Clone, PartialEq)]
pub struct WidestPath {
    /// The cells from start to goal.
    pub cells: Vec<Cell>,
    /// The cell of the path nearest an obstacle (the first such, from the start).
    pub narrowest: Cell,
    /// Its distance from the nearest obstacle, metres.
    pub clearance_m: f64,
}

/// An entry of the widest-path search: the best bottleneck to a cell so far.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Widest {
    clearance: f32,
    index: usize,
}

impl Eq for Widest {}

impl PartialOrd for Widest {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Widest {
    /// The widest bottleneck first; among equal ones the lower index, so the search is
    /// deterministic.
    fn cmp(&self, other: &Self) -> Ordering {
        self.clearance
            .total_cmp(&other.clearance)
            .then_with(|| other.index.cmp(&self.index))
    }
}

/// The widest path from `start` to `goal` under `rule` (a maximin Dijkstra over `field`), or
/// `None` when the goal cannot be reached at all.
pub fn widest_path(
    map: &GridMap,
    field: &ClearanceField,
    start: Cell,
    goal: Cell,
    rule: MoveRule,
) -> Option<WidestPath> {
    if map.is_blocked(start) || map.is_blocked(goal) {
        return None;
    }
    let mut best = vec![f32::NEG_INFINITY; map.len()];
    let mut parent = vec![usize::MAX; map.len()];
    let mut done = vec![false; map.len()];
    let mut open = BinaryHeap::new();
    let start_index = map.index(start);
    best[start_index] = field.metres[start_index];
    open.push(Widest {
        clearance: best[start_index],
        index: start_index,
    });
    let goal_index = map.index(goal);
    while let Some(Widest { clearance, index }) = open.pop() {
        if done[index] {
            continue;
        }
        done[index] = true;
        if index == goal_index {
            break;
        }
        let cell = map.cell_at(index);
        for direction in Direction::ALL {
            let Some(next) = map.can_move(cell, direction, rule) else {
                continue;
            };
            let next_index = map.index(next);
            let through = clearance.min(field.metres[next_index]);
            if !done[next_index] && through > best[next_index] {
                best[next_index] = through;
                parent[next_index] = index;
                open.push(Widest {
                    clearance: through,
                    index: next_index,
                });
            }
        }
    }
    if !done[goal_index] {
        return None;
    }
    let mut cells = vec![goal];
    let mut index = goal_index;
    while parent[index] != usize::MAX {
        index = parent[index];
        cells.push(map.cell_at(index));
    }
    cells.reverse();
    let narrowest = cells
        .iter()
        .copied()
        .min_by(|&a, &b| field.at(a).total_cmp(&field.at(b)))
        .unwrap_or(start);
    Some(WidestPath {
        clearance_m: field.at(narrowest),
        narrowest,
        cells,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows;

    /// The distance of every cell by brute force over every obstacle centre and the border.
    fn brute_force(map: &GridMap) -> Vec<f64> {
        let (w, h) = (map.width() as i64, map.height() as i64);
        (0..map.len())
            .map(|index| {
                let cell = map.cell_at(index);
                let (c, r) = (cell.col as i64, cell.row as i64);
                let mut best = [c + 1, w - c, r + 1, h - r]
                    .into_iter()
                    .map(|d| (d * d) as f64)
                    .fold(f64::INFINITY, f64::min);
                for other in 0..map.len() {
                    let o = map.cell_at(other);
                    if map.is_blocked(o) {
                        let (dc, dr) = (o.col as i64 - c, o.row as i64 - r);
                        best = best.min((dc * dc + dr * dr) as f64);
                    }
                }
                ((best.sqrt() - 0.5).max(0.0) * map.cell_size_m()) as f32 as f64
            })
            .collect()
    }

    #[test]
    fn the_field_is_the_euclidean_distance_to_the_nearest_obstacle_or_border() {
        for seed in 0..20 {
            let mut map =
                crate::map::generate::random_obstacles(17, 11, 0.08 * (seed % 5) as f64, seed)
                    .unwrap();
            map.set_cell_size_m(0.05).unwrap();
            let field = ClearanceField::new(&map);
            let expected = brute_force(&map);
            for (index, &want) in expected.iter().enumerate() {
                let got = field.at(map.cell_at(index));
                assert!(
                    (got - want).abs() < 1e-7,
                    "seed {seed} cell {index}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_corridor_centre_is_half_its_width_from_the_walls() {
        // Five free columns between two walls: the middle one is 2.5 cells from either edge.
        let map = map_from_rows(&["@.....@"; 9]);
        let field = ClearanceField::new(&map);
        assert_eq!(field.at(Cell::new(3, 4)), 2.5);
        assert_eq!(field.at(Cell::new(1, 4)), 0.5);
        assert_eq!(field.at(Cell::new(0, 4)), 0.0);
        // The border counts: row 0 is half a cell from it.
        assert_eq!(field.at(Cell::new(3, 0)), 0.5);
    }

    #[test]
    fn inflation_blocks_the_band_and_costs_decay_outwards() {
        let inflation = Inflation {
            lethal_m: 1.0,
            radius_m: 3.0,
            cost_scaling: 1.0,
        };
        assert_eq!(inflation.extra_cost(0.9), None);
        assert_eq!(inflation.extra_cost(1.0), Some(MAX_INFLATION_COST));
        assert_eq!(inflation.extra_cost(2.0), Some(3));
        assert_eq!(inflation.extra_cost(3.0), Some(0));
        let map = map_from_rows(&["@.........@"; 11]);
        let planning = inflation.apply(&map, &ClearanceField::new(&map));
        assert!(planning.is_blocked(Cell::new(1, 5)), "0.5 m from the wall");
        // 1.5 m from the wall: 8·e^(−0.5) = 4.85, rounded 5.
        assert_eq!(planning.cost(Cell::new(2, 5)), 1 + 5);
        assert_eq!(
            planning.cost(Cell::new(5, 5)),
            1,
            "4.5 cells from the walls"
        );
        assert!(planning.cost(Cell::new(3, 5)) > planning.cost(Cell::new(4, 5)));
    }

    #[test]
    fn the_widest_path_goes_through_the_wide_gap_and_names_its_narrowest_cell() {
        // A wall across the middle with a 1-cell gap at column 1 and a 3-cell gap at 7–9.
        let map = map_from_rows(&[
            ".............",
            ".............",
            ".............",
            "@.@@@@@...@@@",
            ".............",
            ".............",
            ".............",
        ]);
        let field = ClearanceField::new(&map);
        let rule = MoveRule::NoCornerCutting;
        let widest = widest_path(&map, &field, Cell::new(6, 1), Cell::new(6, 5), rule).unwrap();
        assert!(
            widest.cells.contains(&Cell::new(8, 3)),
            "{:?}",
            widest.cells
        );
        assert_eq!(widest.clearance_m, 1.5);
        let walled = map_from_rows(&["..@..", "..@..", "..@.."]);
        let field = ClearanceField::new(&walled);
        assert_eq!(
            widest_path(&walled, &field, Cell::new(0, 0), Cell::new(4, 0), rule),
            None
        );
    }
}
