//! The artificial potential field that steers DIACO's pheromone diffusion (SPEC §3.6 items 4–5,
//! paper eqs. 12–14 and 17): the goal attracts, the nearest obstacle repels within d_o (`rho0`), and a
//! dead point (no net force) gets a push of size K_a toward the goal.
//!
//! Positions are cell centres in cell units with X east and Y north: `x = col + 0.5`,
//! `y = H − row − 0.5`. The field depends only on the map, so it is computed once per map and
//! exposed for the GUI to draw.

use crate::map::{Cell, GridMap};

use super::params::Parameters;

/// A 2-D vector `[x, y]`, X east, Y north.
pub type Vector2 = [f64; 2];

/// The centre of `cell` in cell units, X east, Y north.
pub fn cell_position(map: &GridMap, cell: Cell) -> Vector2 {
    [
        cell.col as f64 + 0.5,
        map.height() as f64 - cell.row as f64 - 0.5,
    ]
}

/// The length of a vector.
pub fn norm(v: Vector2) -> f64 {
    v[0].hypot(v[1])
}

/// `F_att = K_a · (p_G − p_i)` (paper eq. 12).
pub fn attractive_force(k_a: f64, position: Vector2, goal: Vector2) -> Vector2 {
    [k_a * (goal[0] - position[0]), k_a * (goal[1] - position[1])]
}

/// `F_rep = K_r · (1/d − 1/d_o) · (1/d²) · (p_i − p_o)/d` for an obstacle at distance
/// `0 < d ≤ d_o`, else zero (paper eq. 13).
pub fn repulsive_force(k_r: f64, rho0: f64, position: Vector2, obstacle: Vector2) -> Vector2 {
    let away = [position[0] - obstacle[0], position[1] - obstacle[1]];
    let rho = norm(away);
    if rho <= 0.0 || rho > rho0 {
        return [0.0, 0.0];
    }
    let scale = k_r * (1.0 / rho - 1.0 / rho0) / (rho * rho * rho);
    [scale * away[0], scale * away[1]]
}

/// The dead-point fix (paper eq. 17): where `|F| < ε·K_a` and the cell is not the goal, add
/// `K_a · (p_G − p_i)/|p_G − p_i|` so every cell has a direction toward the food.
pub fn dead_point_fix(
    force: Vector2,
    k_a: f64,
    epsilon: f64,
    position: Vector2,
    goal: Vector2,
) -> Vector2 {
    let to_goal = [goal[0] - position[0], goal[1] - position[1]];
    let distance = norm(to_goal);
    if norm(force) >= epsilon * k_a || distance == 0.0 {
        return force;
    }
    [
        force[0] + k_a * to_goal[0] / distance,
        force[1] + k_a * to_goal[1] / distance,
    ]
}

/// The obstacle cells nearest to `cell` within `rho0` (off-map cells count as obstacles): their
/// distance and their centres. All cells tied for nearest are returned, in reading order.
pub fn nearest_obstacles(map: &GridMap, cell: Cell, rho0: f64) -> Option<(f64, Vec<Vector2>)> {
    let reach = rho0.floor() as isize;
    let position = cell_position(map, cell);
    let mut best: Option<(f64, Vec<Vector2>)> = None;
    for d_row in -reach..=reach {
        for d_col in -reach..=reach {
            let distance = (d_col as f64).hypot(d_row as f64);
            if distance == 0.0 || distance > rho0 {
                continue;
            }
            let col = cell.col as isize + d_col;
            let row = cell.row as isize + d_row;
            let inside = col >= 0
                && row >= 0
                && (col as usize) < map.width()
                && (row as usize) < map.height();
            if inside && map.is_free(Cell::new(col as usize, row as usize)) {
                continue;
            }
            let centre = [position[0] + d_col as f64, position[1] - d_row as f64];
            match &mut best {
                Some((nearest, list)) if (distance - *nearest).abs() < 1e-12 => list.push(centre),
                Some((nearest, _)) if distance > *nearest => {}
                _ => best = Some((distance, vec![centre])),
            }
        }
    }
    best
}

/// The resultant force `F(i) = F_att + F_rep` at a cell, with the dead-point fix. The
/// repulsion is the mean of the repulsions of every obstacle cell tied for nearest (ours: the
/// paper names one nearest obstacle and does not say how to break ties; the mean keeps the
/// field symmetric, so a corridor's two walls cancel).
pub fn force_at(map: &GridMap, cell: Cell, params: &Parameters) -> Vector2 {
    let position = cell_position(map, cell);
    let goal = cell_position(map, map.goal());
    let mut force = attractive_force(params.k_a, position, goal);
    if let Some((_, obstacles)) = nearest_obstacles(map, cell, params.rho0) {
        let share = 1.0 / obstacles.len() as f64;
        for obstacle in obstacles {
            let repulsion = repulsive_force(params.k_r, params.rho0, position, obstacle);
            force[0] += share * repulsion[0];
            force[1] += share * repulsion[1];
        }
    }
    dead_point_fix(force, params.k_a, params.epsilon, position, goal)
}

/// The force at every free cell of a map (zero on obstacles), row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceField {
    width: usize,
    forces: Vec<Vector2>,
}

impl ForceField {
    /// The field of `map` with the potential-field parameters of `params`.
    pub fn new(map: &GridMap, params: &Parameters) -> Self {
        let forces = (0..map.len())
            .map(|index| {
                let cell = map.cell_at(index);
                if map.is_free(cell) {
                    force_at(map, cell, params)
                } else {
                    [0.0, 0.0]
                }
            })
            .collect();
        Self {
            width: map.width(),
            forces,
        }
    }

    /// The force at `cell` (`[F_x, F_y]`, X east, Y north).
    pub fn force(&self, cell: Cell) -> Vector2 {
        self.forces[cell.row * self.width + cell.col]
    }

    /// The force at a row-major cell index.
    pub fn force_at_index(&self, index: usize) -> Vector2 {
        self.forces[index]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vector2, b: Vector2) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn attraction_points_at_the_goal() {
        assert!(close(
            attractive_force(2.0, [1.0, 1.0], [4.0, 5.0]),
            [6.0, 8.0]
        ));
    }

    #[test]
    fn repulsion_pushes_away_within_range_only() {
        // One cell east of the obstacle: ρ = 1, (1/1 − 1/2) · 1 · (1, 0) · K_r.
        let force = repulsive_force(4.0, 2.0, [1.5, 0.5], [0.5, 0.5]);
        assert!(close(force, [2.0, 0.0]), "{force:?}");
        assert!(close(
            repulsive_force(4.0, 2.0, [3.5, 0.5], [0.5, 0.5]),
            [0.0, 0.0]
        ));
        assert!(close(
            repulsive_force(4.0, 2.0, [2.5, 0.5], [0.5, 0.5]),
            [0.0, 0.0]
        ));
    }

    #[test]
    fn dead_point_gets_a_unit_push_to_the_goal() {
        let fixed = dead_point_fix([0.0, 0.0], 1.0, 1e-3, [0.0, 0.0], [3.0, 4.0]);
        assert!(close(fixed, [0.6, 0.8]), "{fixed:?}");
        let strong = dead_point_fix([1.0, 0.0], 1.0, 1e-3, [0.0, 0.0], [3.0, 4.0]);
        assert!(close(strong, [1.0, 0.0]));
        let at_goal = dead_point_fix([0.0, 0.0], 1.0, 1e-3, [3.0, 4.0], [3.0, 4.0]);
        assert!(close(at_goal, [0.0, 0.0]));
    }

    #[test]
    fn a_balanced_cell_is_fixed_by_the_field() {
        // Goal two cells east, an obstacle in between: F_att = (2, 0) and
        // F_rep = 4 · (1/1 − 1/2) · (−1, 0) = (−2, 0) cancel, so the fix adds (1, 0).
        let mut map = GridMap::new("t", 5, 3).unwrap();
        map.set_blocked(Cell::new(2, 1), true);
        map.set_start(Cell::new(1, 1)).unwrap();
        map.set_goal(Cell::new(3, 1)).unwrap();
        let params = Parameters::default();
        let field = ForceField::new(&map, &params);
        assert!(close(field.force(Cell::new(1, 1)), [1.0, 0.0]));
        assert_eq!(field.force(Cell::new(2, 1)), [0.0, 0.0]);
    }

    #[test]
    fn off_map_cells_repel_and_ties_average() {
        let map = GridMap::new("t", 3, 3).unwrap();
        // The corner cell (0, 0) has off-map cells north and west, tied at distance 1.
        let (distance, tied) = nearest_obstacles(&map, Cell::new(0, 0), 2.0).unwrap();
        assert_eq!(distance, 1.0);
        assert_eq!(tied.len(), 2);
        // The centre of a 3×3 map has none within d_o = 1.
        assert!(nearest_obstacles(&map, Cell::new(1, 1), 1.0).is_none());
    }
}
