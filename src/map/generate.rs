//! Seeded map generators: random obstacles and perfect mazes, for teaching, tests and
//! benchmarks.

use super::cell::Cell;
use super::error::MapError;
use super::grid::GridMap;
use crate::rng::Pcg32;

/// The random stream of [`random_obstacles`], so it never shares numbers with other users of a seed.
const RANDOM_MAP_STREAM: u64 = 0x6d61_7073;
/// The random stream of [`maze`].
const MAZE_STREAM: u64 = 0x6d61_7a65;
/// The random stream of [`random_terrain`].
const TERRAIN_STREAM: u64 = 0x7465_7272;

/// A map with each cell an obstacle with probability `density` (clamped to `[0, 1]`), start at
/// the upper-left and goal at the lower-right corner, both kept free.
pub fn random_obstacles(
    width: usize,
    height: usize,
    density: f64,
    seed: u64,
) -> Result<GridMap, MapError> {
    let mut map = GridMap::new(format!("random-{width}x{height}-{seed}"), width, height)?;
    let density = density.clamp(0.0, 1.0);
    let mut rng = Pcg32::new(seed, RANDOM_MAP_STREAM);
    for row in 0..height {
        for col in 0..width {
            let cell = Cell::new(col, row);
            let blocked = rng.next_f64() < density;
            map.set_blocked(cell, blocked);
        }
    }
    let (start, goal) = (map.start(), map.goal());
    map.set_blocked(start, false);
    map.set_blocked(goal, false);
    Ok(map)
}

/// A perfect maze (one corridor between any two corridor cells) carved by a seeded
/// depth-first search. Corridor cells sit at even columns and rows; start is the upper-left
/// corridor cell and goal the lower-right one, so the path between them is long.
pub fn maze(width: usize, height: usize, seed: u64) -> Result<GridMap, MapError> {
    let (width, height) = super::grid::check_size(width as u64, height as u64)?;
    let mut mask = vec![true; width * height];
    mask[0] = false;
    let mut map = GridMap::from_mask(format!("maze-{width}x{height}-{seed}"), width, height, mask)?;
    let nodes_w = width.div_ceil(2);
    let nodes_h = height.div_ceil(2);
    let mut visited = vec![false; nodes_w * nodes_h];
    let mut rng = Pcg32::new(seed, MAZE_STREAM);
    let mut stack = vec![(0usize, 0usize)];
    visited[0] = true;
    while let Some(&(nc, nr)) = stack.last() {
        let mut options = [(0usize, 0usize); 4];
        let mut count = 0;
        let candidates = [
            (nc.wrapping_sub(1), nr),
            (nc + 1, nr),
            (nc, nr.wrapping_sub(1)),
            (nc, nr + 1),
        ];
        for (c, r) in candidates {
            if c < nodes_w && r < nodes_h && !visited[r * nodes_w + c] {
                options[count] = (c, r);
                count += 1;
            }
        }
        if count == 0 {
            stack.pop();
            continue;
        }
        let (c, r) = options[rng.below(count as u32) as usize];
        visited[r * nodes_w + c] = true;
        let wall = Cell::new(nc + c, nr + r);
        map.set_blocked(wall, false);
        map.set_blocked(Cell::new(2 * c, 2 * r), false);
        stack.push((c, r));
    }
    map.place_default_endpoints()?;
    Ok(map)
}

/// A perfect maze whose corridors and walls are `corridor` cells wide: [`maze`] on a coarse
/// grid of `⌈W/corridor⌉ × ⌈H/corridor⌉` cells, each coarse cell drawn as a `corridor ×
/// corridor` block (cut off at the map's edge). Start is the upper-left free cell, goal the
/// lower-right one — the large-map benchmark of docs/planners.md ("Large maps").
pub fn wide_maze(
    width: usize,
    height: usize,
    corridor: usize,
    seed: u64,
) -> Result<GridMap, MapError> {
    let (width, height) = super::grid::check_size(width as u64, height as u64)?;
    let corridor = corridor.clamp(1, width.min(height));
    let coarse = maze(width.div_ceil(corridor), height.div_ceil(corridor), seed)?;
    let mask = (0..width * height)
        .map(|index| {
            let (col, row) = (index % width, index / width);
            coarse.is_blocked(Cell::new(col / corridor, row / corridor))
        })
        .collect();
    let name = format!("maze-{width}x{height}-c{corridor}-{seed}");
    let mut map = GridMap::from_mask(name, width, height, mask)?;
    map.place_default_endpoints()?;
    Ok(map)
}

/// Gives every free cell of `map` a seeded random cost, uniform in `1..=max_cost` (clamped to
/// 1–9): the weighted maps of the A* benchmark and tests.
pub fn random_terrain(map: &mut GridMap, max_cost: u8, seed: u64) {
    let max_cost = max_cost.clamp(1, super::terrain::MAX_COST);
    let mut rng = Pcg32::new(seed, TERRAIN_STREAM);
    for index in 0..map.len() {
        let cell = map.cell_at(index);
        let cost = 1 + rng.below(u32::from(max_cost)) as u8;
        // Obstacles take no cost; `set_cost` leaves them alone.
        let _ = map.set_cost(cell, cost);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::MoveRule;
    use crate::plan::astar::astar;

    #[test]
    fn random_maps_are_reproducible_and_keep_endpoints_free() {
        let a = random_obstacles(30, 20, 0.3, 9).unwrap();
        let b = random_obstacles(30, 20, 0.3, 9).unwrap();
        assert_eq!(a, b);
        assert!(a.validate().is_ok());
        let density = a.obstacle_count() as f64 / a.len() as f64;
        assert!((0.2..0.4).contains(&density), "density {density}");
    }

    #[test]
    fn random_terrain_is_reproducible_and_spans_the_costs() {
        let mut a = wide_maze(40, 30, 4, 1).unwrap();
        let mut b = a.clone();
        random_terrain(&mut a, 9, 7);
        random_terrain(&mut b, 9, 7);
        assert_eq!(a, b);
        let free_costs: Vec<u8> = (0..a.len())
            .filter(|&i| a.is_free(a.cell_at(i)))
            .map(|i| a.costs()[i])
            .collect();
        assert!((1..=9).all(|c| free_costs.contains(&c)));
        assert!((0..a.len()).all(|i| a.is_free(a.cell_at(i)) || a.costs()[i] == 1));
    }

    #[test]
    fn maze_connects_its_corners() {
        let map = maze(41, 31, 5).unwrap();
        assert_eq!(map.start(), Cell::new(0, 0));
        assert_eq!(map.goal(), Cell::new(40, 30));
        let path = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting);
        assert!(path.is_some());
    }

    #[test]
    fn wide_maze_scales_the_corridors() {
        let map = wide_maze(64, 48, 8, 3).unwrap();
        assert_eq!((map.width(), map.height()), (64, 48));
        assert_eq!(map.start(), Cell::new(0, 0));
        // The whole first block is one corridor cell of the coarse maze.
        assert!((0..8).all(|i| map.is_free(Cell::new(i, 7 - i))));
        let path = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting);
        assert!(path.is_some());
    }
}
