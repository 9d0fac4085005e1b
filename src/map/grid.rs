//! The grid map: size, cell size, start, goal, obstacles and terrain costs, with the paper's
//! grid numbers, the 8-connected move rule and `N_exit`.

use super::cell::{Cell, Direction};
use super::error::MapError;
use super::frame::Frame;
use super::terrain::{FLOOR_COST, TerrainTable, check_cost, move_cost};

/// The largest width or height a map may have, in cells.
pub const MAX_SIDE: usize = 4096;

/// The largest cell a map may have, in metres: a cell is a patch a robot walks across, and
/// larger cells only turn a small map into hours of gait and simulation.
pub const MAX_CELL_SIZE_M: f64 = 100.0;

/// Which moves are legal (SPEC §1): the eight neighbours with or without cutting obstacle
/// corners, or only the four straight ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MoveRule {
    /// A diagonal move needs both orthogonally adjacent cells free: the MovingAI rule, and
    /// what keeps a robot body off obstacle corners. The default.
    #[default]
    NoCornerCutting,
    /// A diagonal move needs only its target free (the classic MATLAB grid ACO).
    CornerCutting,
    /// No diagonal moves at all: north, east, south and west only (vss2sn's grid ACO,
    /// PathFinding.js with "allow diagonal" off; `--moves 4`).
    FourNeighbour,
}

impl MoveRule {
    /// The rule for the `allow_corner_cutting` option.
    pub const fn from_corner_cutting(allow: bool) -> Self {
        if allow {
            MoveRule::CornerCutting
        } else {
            MoveRule::NoCornerCutting
        }
    }
}

/// A rectangular occupancy grid with a start and a goal cell, and a terrain cost per cell.
#[derive(Debug, Clone, PartialEq)]
pub struct GridMap {
    name: String,
    width: usize,
    height: usize,
    cell_size_m: f64,
    start: Cell,
    goal: Cell,
    blocked: Vec<bool>,
    /// Row-major cell costs, 1–9; an obstacle's entry is always [`FLOOR_COST`].
    costs: Vec<u8>,
    /// How many entries of `costs` are above [`FLOOR_COST`], kept by every write through
    /// [`GridMap::put_cost`], so [`GridMap::has_costs`] is no scan of the map.
    costly_cells: usize,
    terrain: TerrainTable,
    origin_m: Option<[f64; 3]>,
}

/// Checks a requested size before anything is allocated for it.
pub fn check_size(width: u64, height: u64) -> Result<(usize, usize), MapError> {
    let max = MAX_SIDE as u64;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(MapError::BadSize {
            width,
            height,
            max: MAX_SIDE,
        });
    }
    Ok((width as usize, height as usize))
}

impl GridMap {
    /// An obstacle-free map of plain floor, start at the upper-left cell and goal at the
    /// lower-right one, cells of 1 m, the default terrain table.
    pub fn new(name: impl Into<String>, width: usize, height: usize) -> Result<Self, MapError> {
        let (width, height) = check_size(width as u64, height as u64)?;
        Ok(Self {
            name: name.into(),
            width,
            height,
            cell_size_m: 1.0,
            start: Cell::new(0, 0),
            goal: Cell::new(width - 1, height - 1),
            blocked: vec![false; width * height],
            costs: vec![FLOOR_COST; width * height],
            costly_cells: 0,
            terrain: TerrainTable::default(),
            origin_m: None,
        })
    }

    /// A map from a row-major obstacle mask (`true` = obstacle), start and goal placed on the
    /// first and the last free cell in reading order. Fails if the mask has the wrong length
    /// or no free cell.
    pub fn from_mask(
        name: impl Into<String>,
        width: usize,
        height: usize,
        blocked: Vec<bool>,
    ) -> Result<Self, MapError> {
        let mut map = Self::new(name, width, height)?;
        if blocked.len() != width * height {
            return Err(MapError::MaskLength {
                expected: width * height,
                found: blocked.len(),
            });
        }
        map.blocked = blocked;
        map.place_default_endpoints()?;
        Ok(map)
    }

    /// A map from a row-major obstacle mask and row-major cell costs (1–9; an obstacle's cost
    /// is ignored), start and goal placed as in [`GridMap::from_mask`].
    pub fn from_mask_and_costs(
        name: impl Into<String>,
        width: usize,
        height: usize,
        blocked: Vec<bool>,
        costs: Vec<u8>,
    ) -> Result<Self, MapError> {
        let mut map = Self::from_mask(name, width, height, blocked)?;
        if costs.len() != map.len() {
            return Err(MapError::MaskLength {
                expected: map.len(),
                found: costs.len(),
            });
        }
        for (index, cost) in costs.into_iter().enumerate() {
            if !map.blocked[index] {
                map.put_cost(index, check_cost(cost)?);
            }
        }
        Ok(map)
    }

    /// Puts start on the first free cell and goal on the last free cell, in reading order.
    pub fn place_default_endpoints(&mut self) -> Result<(), MapError> {
        let first = self.blocked.iter().position(|&b| !b);
        let last = self.blocked.iter().rposition(|&b| !b);
        let (Some(first), Some(last)) = (first, last) else {
            return Err(MapError::NoFreeCell);
        };
        self.start = self.cell_at(first);
        self.goal = self.cell_at(last);
        Ok(())
    }

    /// The map's display name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Renames the map.
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells, `width × height`.
    pub fn len(&self) -> usize {
        self.blocked.len()
    }

    /// Always false: a map has at least one cell. Present because `len` is.
    pub fn is_empty(&self) -> bool {
        self.blocked.is_empty()
    }

    /// Edge length of one cell in metres.
    pub fn cell_size_m(&self) -> f64 {
        self.cell_size_m
    }

    /// Sets the edge length of one cell in metres (positive, at most [`MAX_CELL_SIZE_M`]).
    pub fn set_cell_size_m(&mut self, cell_size_m: f64) -> Result<(), MapError> {
        if !(cell_size_m.is_finite() && cell_size_m > 0.0 && cell_size_m <= MAX_CELL_SIZE_M) {
            return Err(MapError::BadCellSize {
                value: cell_size_m,
                max: MAX_CELL_SIZE_M,
            });
        }
        self.cell_size_m = cell_size_m;
        Ok(())
    }

    /// The world pose `[x, y, yaw]` of the lower-left corner, kept from a ROS map.
    pub fn origin_m(&self) -> Option<[f64; 3]> {
        self.origin_m
    }

    /// Sets (or clears) the ROS origin.
    pub fn set_origin_m(&mut self, origin_m: Option<[f64; 3]>) {
        self.origin_m = origin_m;
    }

    /// The start cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// Moves the start to a free cell inside the map.
    pub fn set_start(&mut self, cell: Cell) -> Result<(), MapError> {
        self.check_endpoint("start", cell)?;
        self.start = cell;
        Ok(())
    }

    /// Moves the goal to a free cell inside the map.
    pub fn set_goal(&mut self, cell: Cell) -> Result<(), MapError> {
        self.check_endpoint("goal", cell)?;
        self.goal = cell;
        Ok(())
    }

    /// Checks that `cell` is inside the map and free, to serve as `what` (start or goal).
    pub fn check_endpoint(&self, what: &'static str, cell: Cell) -> Result<(), MapError> {
        if !self.contains(cell) {
            return Err(MapError::OutOfBounds {
                what,
                col: cell.col as i64,
                row: cell.row as i64,
                width: self.width,
                height: self.height,
            });
        }
        if self.is_blocked(cell) {
            return Err(MapError::OnObstacle {
                what,
                col: cell.col,
                row: cell.row,
            });
        }
        Ok(())
    }

    /// Whether start and goal are inside the map and free.
    pub fn validate(&self) -> Result<(), MapError> {
        self.check_endpoint("start", self.start)?;
        self.check_endpoint("goal", self.goal)
    }

    /// Whether `cell` lies inside the map.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.col < self.width && cell.row < self.height
    }

    /// Row-major index of a cell inside the map.
    pub fn index(&self, cell: Cell) -> usize {
        cell.row * self.width + cell.col
    }

    /// The cell at a row-major index.
    pub fn cell_at(&self, index: usize) -> Cell {
        Cell::new(index % self.width, index / self.width)
    }

    /// The paper's grid number `n = row·W + col + 1` (1 upper-left, W·H lower-right).
    pub fn grid_number(&self, cell: Cell) -> usize {
        self.index(cell) + 1
    }

    /// The cell with paper grid number `n`, if `1 ≤ n ≤ W·H`.
    pub fn cell_from_grid_number(&self, n: usize) -> Option<Cell> {
        (1..=self.len()).contains(&n).then(|| self.cell_at(n - 1))
    }

    /// Whether `cell` is an obstacle. Cells outside the map count as obstacles.
    pub fn is_blocked(&self, cell: Cell) -> bool {
        !self.contains(cell) || self.blocked[self.index(cell)]
    }

    /// Whether `cell` is inside the map and free.
    pub fn is_free(&self, cell: Cell) -> bool {
        !self.is_blocked(cell)
    }

    /// Sets or clears an obstacle; cells outside the map are ignored. An obstacle has no
    /// terrain: a cell that becomes one, or stops being one, is plain floor.
    pub fn set_blocked(&mut self, cell: Cell, blocked: bool) {
        if self.contains(cell) {
            let index = self.index(cell);
            if self.blocked[index] != blocked {
                self.put_cost(index, FLOOR_COST);
            }
            self.blocked[index] = blocked;
        }
    }

    /// The terrain cost of `cell`: 1–9 for a free cell, [`FLOOR_COST`] for an obstacle or a
    /// cell outside the map (neither is ever entered).
    pub fn cost(&self, cell: Cell) -> u8 {
        if self.contains(cell) {
            self.costs[self.index(cell)]
        } else {
            FLOOR_COST
        }
    }

    /// Sets the cost of a free cell (1–9). Obstacles and cells outside the map keep no cost:
    /// for them this does nothing and returns `Ok(false)`.
    pub fn set_cost(&mut self, cell: Cell, cost: u8) -> Result<bool, MapError> {
        let cost = check_cost(cost)?;
        if self.is_blocked(cell) {
            return Ok(false);
        }
        let index = self.index(cell);
        self.put_cost(index, cost);
        Ok(true)
    }

    /// Writes one cell's cost, keeping the count of costly cells.
    fn put_cost(&mut self, index: usize, cost: u8) {
        let was_costly = self.costs[index] != FLOOR_COST;
        let is_costly = cost != FLOOR_COST;
        self.costly_cells = self.costly_cells + usize::from(is_costly) - usize::from(was_costly);
        self.costs[index] = cost;
    }

    /// The row-major cell costs (an obstacle's entry is [`FLOOR_COST`]).
    pub fn costs(&self) -> &[u8] {
        &self.costs
    }

    /// Whether any cell costs more than plain floor: a map without costs plans, and is
    /// saved, exactly as before terrain existed.
    pub fn has_costs(&self) -> bool {
        self.costly_cells > 0
    }

    /// The same map with every cell plain floor (the terrain table kept).
    pub fn without_costs(&self) -> GridMap {
        let mut map = self.clone();
        map.costs.fill(FLOOR_COST);
        map.costly_cells = 0;
        map
    }

    /// The map's terrain classes.
    pub fn terrain(&self) -> &TerrainTable {
        &self.terrain
    }

    /// Replaces the map's terrain classes (cell costs are unchanged).
    pub fn set_terrain(&mut self, terrain: TerrainTable) {
        self.terrain = terrain;
    }

    /// The cost of a path under the one cost rule: the sum, from the first step to the last,
    /// of `d · (c_i + c_j) / 2` ([`move_cost`]). With every cost 1 it is the path's length
    /// summed step by step.
    pub fn path_cost(&self, path: &[Cell]) -> f64 {
        path.windows(2)
            .zip(step_lengths(path))
            .map(|(pair, step)| move_cost(step, self.cost(pair[0]), self.cost(pair[1])))
            .fold(0.0, |total, step| total + step)
    }

    /// The row-major obstacle mask (`true` = obstacle).
    pub fn obstacle_mask(&self) -> &[bool] {
        &self.blocked
    }

    /// Number of obstacle cells.
    pub fn obstacle_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// The neighbour of `cell` one step in `direction`, if it lies inside the map.
    pub fn step(&self, cell: Cell, direction: Direction) -> Option<Cell> {
        let (dc, dr) = direction.offset();
        let col = cell.col.checked_add_signed(dc)?;
        let row = cell.row.checked_add_signed(dr)?;
        let next = Cell::new(col, row);
        self.contains(next).then_some(next)
    }

    /// Whether the single move `from → direction` is legal under `rule`: the target is free
    /// and, without corner cutting, a diagonal also needs both orthogonal neighbours free;
    /// with four neighbours no diagonal is legal.
    pub fn can_move(&self, from: Cell, direction: Direction, rule: MoveRule) -> Option<Cell> {
        if direction.is_diagonal() && rule == MoveRule::FourNeighbour {
            return None;
        }
        let to = self.step(from, direction)?;
        if self.is_blocked(to) {
            return None;
        }
        if direction.is_diagonal() && rule == MoveRule::NoCornerCutting {
            let side_a = Cell::new(to.col, from.row);
            let side_b = Cell::new(from.col, to.row);
            if self.is_blocked(side_a) || self.is_blocked(side_b) {
                return None;
            }
        }
        Some(to)
    }

    /// The legal moves from `cell` under `rule`, clockwise from north, with their step lengths
    /// (1 straight, √2 diagonal).
    pub fn neighbours(&self, cell: Cell, rule: MoveRule) -> impl Iterator<Item = (Cell, f64)> {
        Direction::ALL.into_iter().filter_map(move |direction| {
            self.can_move(cell, direction, rule)
                .map(|to| (to, direction.step_length()))
        })
    }

    /// `N_exit(j)`: how many of the 8 neighbours of `cell` are free (off-map counts as
    /// blocked). `n_obs(j) = 8 − N_exit(j)`.
    pub fn n_exit(&self, cell: Cell) -> u8 {
        Direction::ALL
            .into_iter()
            .filter(|&direction| {
                self.step(cell, direction)
                    .is_some_and(|next| self.is_free(next))
            })
            .count() as u8
    }

    /// The world position in metres of a cell's centre: X east, Y north,
    /// `x = (col + 0.5)·s`, `y = (H − row − 0.5)·s`.
    pub fn centre_m(&self, cell: Cell) -> [f64; 2] {
        let s = self.cell_size_m;
        [
            (cell.col as f64 + 0.5) * s,
            (self.height as f64 - cell.row as f64 - 0.5) * s,
        ]
    }

    /// The cell under the world point `(x, y)` in metres (the inverse of
    /// [`GridMap::centre_m`]), if it lies on the map.
    pub fn cell_at_m(&self, x_m: f64, y_m: f64) -> Option<Cell> {
        let s = self.cell_size_m;
        let (col, up) = ((x_m / s).floor(), (y_m / s).floor());
        let height = self.height as f64;
        if !(col >= 0.0 && up >= 0.0 && col < self.width as f64 && up < height) {
            return None;
        }
        Some(Cell::new(col as usize, (height - 1.0 - up) as usize))
    }

    /// The map's own frame, ROS's `map` frame ([`Frame`]): its origin's yaw turns a point of
    /// the grid frame (metres from the map's lower-left corner, x east, y north: what
    /// [`GridMap::centre_m`] gives, and what the gait and the physics use), then its offset
    /// moves it, as map_server has it (cell (i, j) lies at origin + R(yaw)·((i + ½)·s,
    /// (H − j − ½)·s)). A map without an origin has the two frames the same. Cell centres are
    /// rounded to [`GridMap::frame_decimals`].
    pub fn frame(&self) -> Frame {
        Frame::of_origin(
            self.origin_m.unwrap_or([0.0, 0.0, 0.0]),
            Some(self.frame_decimals()),
        )
    }

    /// A cell centre (or another point of the grid frame that users read) in the map frame,
    /// rounded to the map's resolution.
    pub fn to_map_frame(&self, point: [f64; 2]) -> [f64; 2] {
        self.frame().cell_point(point)
    }

    /// How many decimals a map-frame coordinate keeps: enough for a cell centre and the
    /// origin to be exact (0.05 m cells: 3, 1 m cells: 1), at least millimetres when the
    /// origin turns the map, at most 6.
    pub fn frame_decimals(&self) -> i32 {
        let exact = |value: f64| {
            (0..=6)
                .find(|&d| {
                    let scaled = value * 10f64.powi(d);
                    (scaled - scaled.round()).abs() < 1e-6
                })
                .unwrap_or(6)
        };
        let mut decimals = exact(self.cell_size_m / 2.0);
        if let Some([x, y, yaw]) = self.origin_m {
            decimals = decimals.max(exact(x)).max(exact(y));
            if yaw != 0.0 {
                decimals = decimals.max(3);
            }
        }
        decimals
    }

    /// A grid-frame point as a user reads it: `(x, y) m` in the map frame.
    pub fn describe_point_m(&self, point: [f64; 2]) -> String {
        let [x, y] = self.to_map_frame(point);
        let decimals = self.frame_decimals() as usize;
        format!("({x:.decimals$}, {y:.decimals$}) m")
    }

    /// Whether two maps have the same cells, endpoints and cell size (names may differ).
    pub fn same_layout(&self, other: &GridMap) -> bool {
        self.width == other.width
            && self.height == other.height
            && self.start == other.start
            && self.goal == other.goal
            && self.blocked == other.blocked
            && self.costs == other.costs
            && self.cell_size_m == other.cell_size_m
    }
}

/// The length of each step of a path, first to last: 1 straight, √2 diagonal (0 for a cell
/// repeated; cells further apart count their straight distance). Summed in this order they
/// give the length exactly as a search accumulates it.
pub fn step_lengths(path: &[Cell]) -> impl Iterator<Item = f64> + '_ {
    path.windows(2).map(|pair| {
        let dc = pair[0].col.abs_diff(pair[1].col);
        let dr = pair[0].row.abs_diff(pair[1].row);
        match (dc, dr) {
            (1, 1) => std::f64::consts::SQRT_2,
            _ => (dc + dr) as f64,
        }
    })
}

/// The length of a grid path in cell units: each step 1 straight or √2 diagonal.
pub fn path_length(path: &[Cell]) -> f64 {
    let mut straight = 0u64;
    let mut diagonal = 0u64;
    for pair in path.windows(2) {
        let dc = pair[0].col.abs_diff(pair[1].col);
        let dr = pair[0].row.abs_diff(pair[1].row);
        match (dc, dr) {
            (0, 0) => {}
            (1, 1) => diagonal += 1,
            _ => straight += (dc + dr) as u64,
        }
    }
    straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::map_from_rows;

    #[test]
    fn grid_numbers_follow_the_paper() {
        let map = GridMap::new("t", 20, 20).unwrap();
        assert_eq!(map.grid_number(Cell::new(0, 0)), 1);
        assert_eq!(map.grid_number(Cell::new(19, 0)), 20);
        assert_eq!(map.grid_number(Cell::new(0, 1)), 21);
        assert_eq!(map.grid_number(Cell::new(19, 19)), 400);
        assert_eq!(map.cell_from_grid_number(400), Some(Cell::new(19, 19)));
        assert_eq!(map.cell_from_grid_number(0), None);
        assert_eq!(map.cell_from_grid_number(401), None);
    }

    #[test]
    fn sizes_are_checked_before_allocation() {
        assert!(GridMap::new("t", 0, 5).is_err());
        assert!(GridMap::new("t", 5000, 5).is_err());
        assert!(check_size(u64::MAX, u64::MAX).is_err());
        assert!(GridMap::new("t", MAX_SIDE, 1).is_ok());
    }

    #[test]
    fn corner_cutting_rule() {
        let map = map_from_rows(&["..", "@."]);
        let from = Cell::new(0, 0);
        let moves: Vec<Cell> = map
            .neighbours(from, MoveRule::NoCornerCutting)
            .map(|(c, _)| c)
            .collect();
        assert_eq!(moves, vec![Cell::new(1, 0)]);
        let moves: Vec<Cell> = map
            .neighbours(from, MoveRule::CornerCutting)
            .map(|(c, _)| c)
            .collect();
        assert_eq!(moves, vec![Cell::new(1, 0), Cell::new(1, 1)]);
    }

    #[test]
    fn n_exit_counts_off_map_as_blocked() {
        let map = map_from_rows(&["...", ".@.", "..."]);
        assert_eq!(map.n_exit(Cell::new(0, 0)), 2);
        assert_eq!(map.n_exit(Cell::new(1, 1)), 8);
        assert_eq!(map.n_exit(Cell::new(1, 0)), 4);
    }

    #[test]
    fn world_frame_is_y_north() {
        let mut map = GridMap::new("t", 4, 3).unwrap();
        map.set_cell_size_m(0.5).unwrap();
        assert_eq!(map.centre_m(Cell::new(0, 0)), [0.25, 1.25]);
        assert_eq!(map.centre_m(Cell::new(3, 2)), [1.75, 0.25]);
    }

    #[test]
    fn endpoints_must_be_free_and_inside() {
        let mut map = map_from_rows(&["..", "@."]);
        assert!(map.set_start(Cell::new(0, 1)).is_err());
        assert!(map.set_goal(Cell::new(2, 0)).is_err());
        assert!(map.set_goal(Cell::new(1, 0)).is_ok());
    }

    #[test]
    fn the_costly_cell_count_follows_every_write() {
        let mut map = GridMap::new("t", 3, 2).unwrap();
        map.set_cost(Cell::new(0, 0), 5).unwrap();
        map.set_cost(Cell::new(0, 0), 7).unwrap();
        map.set_cost(Cell::new(1, 0), 2).unwrap();
        assert!(map.has_costs());
        map.set_blocked(Cell::new(1, 0), true);
        map.set_cost(Cell::new(0, 0), 1).unwrap();
        assert!(
            !map.has_costs(),
            "blocking and resetting leave no costly cell"
        );
        map.set_cost(Cell::new(2, 1), 9).unwrap();
        assert!(!map.without_costs().has_costs());
        let again = GridMap::from_mask_and_costs(
            "t",
            3,
            2,
            map.obstacle_mask().to_vec(),
            map.costs().to_vec(),
        )
        .unwrap();
        assert!(again.has_costs());
        assert_eq!(again, map);
    }

    #[test]
    fn costs_follow_the_cost_rule() {
        let mut map = GridMap::new("t", 3, 2).unwrap();
        assert!(!map.has_costs());
        let path = [Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 1)];
        assert_eq!(map.path_cost(&path), std::f64::consts::SQRT_2 + 1.0);
        assert!(map.set_cost(Cell::new(1, 1), 5).unwrap());
        assert!(map.has_costs());
        let expected = std::f64::consts::SQRT_2 * 3.0 + 3.0;
        assert!((map.path_cost(&path) - expected).abs() < 1e-12);
        assert!(map.set_cost(Cell::new(0, 0), 10).is_err());
        map.set_blocked(Cell::new(1, 1), true);
        assert_eq!(map.cost(Cell::new(1, 1)), 1);
        assert!(!map.set_cost(Cell::new(1, 1), 3).unwrap());
        assert!(!map.has_costs());
    }

    #[test]
    fn path_length_counts_diagonals() {
        let path = [Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 1)];
        assert!((path_length(&path) - (1.0 + std::f64::consts::SQRT_2)).abs() < 1e-12);
    }
}
