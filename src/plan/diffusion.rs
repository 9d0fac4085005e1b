//! DIACO's pheromone diffusion (SPEC §3.6, paper eqs. 9–11 and 15–18): what an ant deposits at
//! cell i also spreads into a fan of nearby free cells toward the goal, fading linearly with
//! distance and split by the potential field's force components.
//!
//! Everything depends only on the map and the parameters, so it is precomputed once per map as
//! a sparse kernel `K_i = [(c, w_ic)]`; at run time diffusion is `Δτ_c += φ · w_ic` for each
//! deposit φ at i. The kernel is public so the GUI can draw it for any cell.

use std::f64::consts::{PI, TAU};

use crate::map::{Cell, GridMap};

use super::apf::{ForceField, Vector2, cell_position};
use super::params::Parameters;

/// The clockwise angle in `[0, 2π)` from north to the vector `(east, north)`.
pub fn bearing_from_north(east: f64, north: f64) -> f64 {
    let angle = east.atan2(north);
    if angle < 0.0 { angle + TAU } else { angle }
}

/// The paper's sector of a bearing (eqs. 9–10): `s = (floor((θ + 22.5°)/45°) mod 8) + 1`, so
/// 1 = N, 2 = NE, 3 = E, … 8 = NW.
pub fn sector(bearing: f64) -> u8 {
    let eighth = PI / 4.0;
    (((bearing + eighth / 2.0) / eighth).floor() as i64).rem_euclid(8) as u8 + 1
}

/// Whether `candidate` lies in the fan of `fan` sectors centred on `centre` (wrapping: the
/// fan of 3 around sector 1 is {8, 1, 2}).
pub fn fan_contains(centre: u8, fan: u8, candidate: u8) -> bool {
    let half = i16::from(fan / 2);
    let offset = (i16::from(candidate) - i16::from(centre)).rem_euclid(8);
    offset <= half || offset >= 8 - half
}

/// The trigger (paper eq. 18): diffuse from a cell only if `N_exit/8 ≥ δ`; corridor cells,
/// where diffusion changes nothing, do not.
pub fn triggers(n_exit: u8, delta: f64) -> bool {
    f64::from(n_exit) / 8.0 >= delta
}

/// The linear decay of eq. 11: `(r_max − d)/r_max` for `0 < d ≤ r_max`, else 0.
pub fn linear_decay(distance: f64, r_max: f64) -> f64 {
    if distance > 0.0 && distance <= r_max {
        (r_max - distance) / r_max
    } else {
        0.0
    }
}

/// The force split of eqs. 15–16 for the unit offset `u` toward a receiving cell:
/// `w_F = (max(0, F_x·u_x) + max(0, F_y·u_y)) / (|F_x| + |F_y|)`, in `[0, 1]`. The horizontal
/// share follows F_x, the vertical share F_y, and nothing flows against the force.
pub fn force_split(force: Vector2, unit_offset: Vector2) -> f64 {
    let total = force[0].abs() + force[1].abs();
    if total == 0.0 {
        return 0.0;
    }
    ((force[0] * unit_offset[0]).max(0.0) + (force[1] * unit_offset[1]).max(0.0)) / total
}

/// One receiving cell of a diffusion kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelEntry {
    /// The receiving cell's row-major index.
    pub target: u32,
    /// `w_ic = γ · (r_max − d_ic)/r_max · w_F(i, c)`: the share of a deposit φ at i that c gets.
    pub weight: f64,
}

/// The diffusion kernel of every cell of one map, as one compressed sparse row table.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffusionKernel {
    width: usize,
    food_sector: Vec<u8>,
    row_start: Vec<u32>,
    entries: Vec<KernelEntry>,
}

impl DiffusionKernel {
    /// The kernel of `map` with the diffusion parameters of `params` and its force field.
    pub fn new(map: &GridMap, params: &Parameters, field: &ForceField) -> Self {
        let reach = params.r_max.floor() as isize;
        let goal = cell_position(map, map.goal());
        let mut food_sector = vec![0; map.len()];
        let mut row_start = Vec::with_capacity(map.len() + 1);
        let mut entries = Vec::new();
        row_start.push(0);
        for (index, sector_slot) in food_sector.iter_mut().enumerate() {
            let cell = map.cell_at(index);
            let position = cell_position(map, cell);
            let diffuses =
                map.is_free(cell) && cell != map.goal() && triggers(map.n_exit(cell), params.delta);
            if diffuses {
                let centre = sector(bearing_from_north(
                    goal[0] - position[0],
                    goal[1] - position[1],
                ));
                *sector_slot = centre;
                let force = field.force_at_index(index);
                for d_row in -reach..=reach {
                    for d_col in -reach..=reach {
                        let (Some(col), Some(row)) = (
                            cell.col.checked_add_signed(d_col),
                            cell.row.checked_add_signed(d_row),
                        ) else {
                            continue;
                        };
                        let target = Cell::new(col, row);
                        if !map.is_free(target) {
                            continue;
                        }
                        // Offsets in the world frame: X east, Y north (rows grow southward).
                        let (east, north) = (d_col as f64, -(d_row as f64));
                        let distance = east.hypot(north);
                        let decay = linear_decay(distance, params.r_max);
                        if decay == 0.0
                            || !fan_contains(
                                centre,
                                params.fan,
                                sector(bearing_from_north(east, north)),
                            )
                        {
                            continue;
                        }
                        let weight = params.gamma
                            * decay
                            * force_split(force, [east / distance, north / distance]);
                        if weight > 0.0 {
                            entries.push(KernelEntry {
                                target: map.index(target) as u32,
                                weight,
                            });
                        }
                    }
                }
            }
            row_start.push(entries.len() as u32);
        }
        Self {
            width: map.width(),
            food_sector,
            row_start,
            entries,
        }
    }

    /// The receiving cells of a deposit at row-major index `index`.
    pub fn of_index(&self, index: usize) -> &[KernelEntry] {
        &self.entries[self.row_start[index] as usize..self.row_start[index + 1] as usize]
    }

    /// The receiving cells and weights of a deposit at `cell`, for drawing.
    pub fn of_cell(&self, cell: Cell) -> Vec<(Cell, f64)> {
        self.of_index(cell.row * self.width + cell.col)
            .iter()
            .map(|entry| {
                let target = entry.target as usize;
                (
                    Cell::new(target % self.width, target / self.width),
                    entry.weight,
                )
            })
            .collect()
    }

    /// The sector (1 = N … 8 = NW) of the food vector at `cell`, or `None` where the cell does
    /// not diffuse (an obstacle, the goal, or below the trigger).
    pub fn food_sector(&self, cell: Cell) -> Option<u8> {
        let sector = self.food_sector[cell.row * self.width + cell.col];
        (sector != 0).then_some(sector)
    }

    /// Number of (cell, receiver) pairs in the kernel.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no cell diffuses at all.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn degrees(value: f64) -> f64 {
        value.to_radians()
    }

    #[test]
    fn bearings_are_clockwise_from_north() {
        assert!((bearing_from_north(0.0, 1.0) - 0.0).abs() < 1e-12);
        assert!((bearing_from_north(1.0, 0.0) - degrees(90.0)).abs() < 1e-12);
        assert!((bearing_from_north(0.0, -1.0) - degrees(180.0)).abs() < 1e-12);
        assert!((bearing_from_north(-1.0, 0.0) - degrees(270.0)).abs() < 1e-12);
    }

    #[test]
    fn sectors_of_all_eight_directions_and_the_wrap_at_north() {
        let offsets = [
            (0.0, 1.0),
            (1.0, 1.0),
            (1.0, 0.0),
            (1.0, -1.0),
            (0.0, -1.0),
            (-1.0, -1.0),
            (-1.0, 0.0),
            (-1.0, 1.0),
        ];
        for (expected, (east, north)) in (1..=8).zip(offsets) {
            assert_eq!(sector(bearing_from_north(east, north)), expected);
        }
        assert_eq!(sector(degrees(22.4)), 1);
        assert_eq!(sector(degrees(22.6)), 2);
        assert_eq!(sector(degrees(337.4)), 8);
        assert_eq!(sector(degrees(337.6)), 1);
        assert_eq!(sector(degrees(359.9)), 1);
    }

    #[test]
    fn fans_wrap_around_north() {
        let members: Vec<u8> = (1..=8).filter(|&s| fan_contains(1, 3, s)).collect();
        assert_eq!(members, vec![1, 2, 8]);
        let members: Vec<u8> = (1..=8).filter(|&s| fan_contains(8, 3, s)).collect();
        assert_eq!(members, vec![1, 7, 8]);
        let members: Vec<u8> = (1..=8).filter(|&s| fan_contains(3, 1, s)).collect();
        assert_eq!(members, vec![3]);
        let members: Vec<u8> = (1..=8).filter(|&s| fan_contains(2, 5, s)).collect();
        assert_eq!(members, vec![1, 2, 3, 4, 8]);
    }

    #[test]
    fn trigger_threshold() {
        assert!(triggers(4, 0.5));
        assert!(!triggers(3, 0.5));
        assert!(triggers(0, 0.0));
    }

    #[test]
    fn decay_is_linear_to_the_range() {
        assert_eq!(linear_decay(1.0, 2.0), 0.5);
        assert_eq!(linear_decay(2.0, 2.0), 0.0);
        assert_eq!(linear_decay(0.0, 2.0), 0.0);
        assert_eq!(linear_decay(3.0, 2.0), 0.0);
        assert!((linear_decay(2f64.sqrt(), 2.0) - (1.0 - 2f64.sqrt() / 2.0)).abs() < 1e-15);
    }

    #[test]
    fn force_split_follows_components() {
        let force = [3.0, -1.0];
        assert_eq!(force_split(force, [1.0, 0.0]), 0.75);
        assert_eq!(force_split(force, [0.0, -1.0]), 0.25);
        assert_eq!(force_split(force, [-1.0, 0.0]), 0.0);
        let diagonal = std::f64::consts::FRAC_1_SQRT_2;
        let both = force_split(force, [diagonal, -diagonal]);
        assert!((both - diagonal).abs() < 1e-15);
        assert_eq!(force_split([0.0, 0.0], [1.0, 0.0]), 0.0);
    }

    #[test]
    fn kernel_spreads_toward_the_goal_only() {
        let map = GridMap::new("t", 9, 9).unwrap();
        let params = Parameters::default();
        let field = ForceField::new(&map, &params);
        let kernel = DiffusionKernel::new(&map, &params, &field);
        // From the centre the goal (8, 8) lies south-east: sector 4, fan {3, 4, 5}.
        let centre = Cell::new(4, 4);
        assert_eq!(kernel.food_sector(centre), Some(4));
        let receivers = kernel.of_cell(centre);
        let cells: Vec<Cell> = receivers.iter().map(|&(c, _)| c).collect();
        assert_eq!(
            cells,
            vec![Cell::new(5, 4), Cell::new(4, 5), Cell::new(5, 5)]
        );
        // East neighbour: γ · 0.5 · |F_x|/(|F_x|+|F_y|) = 0.3 · 0.5 · 0.5.
        assert!((receivers[0].1 - 0.075).abs() < 1e-12);
        assert!(kernel.food_sector(map.goal()).is_none());
        assert!(kernel.of_cell(map.goal()).is_empty());
    }
}
