//! Setting up a colony: the tables one map and one parameter set give (moves, heuristic,
//! deposit factors, initial pheromone, the potential field and diffusion kernel), computed once
//! and shared by every run.

use rayon::prelude::*;

use crate::map::terrain::FLOOR_COST;
use crate::map::{GridMap, MapError};

use super::formulas::{deposit_amount, heuristic, initial_pheromone};
use crate::plan::apf::ForceField;
use crate::plan::diffusion::DiffusionKernel;
use crate::plan::graph::MoveGraph;
use crate::plan::guidance::{band_of, band_width, distance_field, fill_dead_ends, progress_ln_eta};
use crate::plan::params::{HeuristicKind, ParamError, Parameters};

/// Why a colony could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ColonyError {
    /// A parameter is out of range.
    #[error(transparent)]
    Parameters(#[from] ParamError),
    /// The map's start or goal is unusable.
    #[error(transparent)]
    Map(#[from] MapError),
}

/// The straight-line distance between the centres of two cells, in cell units.
fn euclid(width: usize, a: usize, b: usize) -> f64 {
    let (ac, ar) = ((a % width) as f64, (a / width) as f64);
    let (bc, br) = ((b % width) as f64, (b / width) as f64);
    (ac - bc).hypot(ar - br)
}

/// A planner for one map with one parameter set: the move table, heuristic tables, initial
/// pheromone and (with `diffusion`) the potential field and diffusion kernel, all computed
/// once. Run it with as many seeds as you like, from any number of threads.
#[derive(Debug, Clone)]
pub struct Colony<'map> {
    pub(super) map: &'map GridMap,
    pub(super) params: Parameters,
    pub(super) graph: MoveGraph,
    /// The band of each cell's goal distance, when the progress heuristic is on.
    pub(super) bands: Option<Vec<u32>>,
    /// The width of a progress band, cost units.
    pub(super) band_width: f64,
    /// The goal distance `h` of each cell, kept for the η layer when the progress heuristic
    /// is on (its per-cell `ln η` is banded and would draw a sawtooth).
    pub(super) progress_distance: Option<Vec<f64>>,
    pub(super) field: Option<ForceField>,
    pub(super) kernel: Option<DiffusionKernel>,
    /// `ln η` of a step onto each cell: `[straight, diagonal]`.
    pub(super) ln_eta: Vec<[f64; 2]>,
    pub(super) deposit_factor: Vec<f64>,
    pub(super) initial_tau: Vec<f64>,
    pub(super) free: Vec<bool>,
    pub(super) start: usize,
    pub(super) goal: usize,
    /// The goal heuristic is infinite at the goal: an ant next to it steps onto it.
    pub(super) goal_absorbs: bool,
    pub(super) step_limit: usize,
}

/// What the per-cell tables of a colony (η, τ(0), the walls) are computed from: the map the
/// ants walk on, the parameters, and the goal and start distance fields where a switch needs
/// them. [`Colony::new`] builds every table from it; [`cell_field`] only the one a picture
/// shows.
struct CellBasis<'a> {
    walked: &'a GridMap,
    params: &'a Parameters,
    /// The terrain cost of each cell (all 1 on a map without terrain).
    costs: &'a [u8],
    goal_field: Option<Vec<f64>>,
    start_field: Option<Vec<f64>>,
    /// On a map with costs and without the geodesic switch: the cheapest terrain costs to the
    /// goal and (with `init`) from the start, with the obstacles ignored.
    terrain_fields: Option<(Vec<f64>, Option<Vec<f64>>)>,
    /// The width of a progress band: twice the costliest step's cost.
    band_width: f64,
    start: usize,
    goal: usize,
    /// The start's goal distance `d_SG`.
    d_sg: f64,
}

impl<'a> CellBasis<'a> {
    /// The basis on `walked` (`map` or its filled copy). The distance fields the switches ask
    /// for are walked on `graph`, the move table of `walked`; without one, every distance is
    /// the straight line.
    fn new(
        map: &'a GridMap,
        walked: &'a GridMap,
        params: &'a Parameters,
        graph: Option<&MoveGraph>,
    ) -> Result<Self, ColonyError> {
        let switches = params.switches;
        let start = map.index(map.start());
        let goal = map.index(map.goal());
        let costs = map.costs();
        let graph = |wanted: bool| graph.filter(|_| wanted);
        let goal_field = graph(switches.geodesic || switches.step_budget)
            .map(|graph| distance_field(graph, costs, goal));
        let start_field = graph(switches.geodesic && switches.init)
            .map(|graph| distance_field(graph, costs, start));
        // On a map with costs a straight line knows nothing of the terrain: without the
        // geodesic switch the distances are the costs of the cheapest paths over the terrain
        // with the obstacles ignored (as the straight line ignores them).
        let terrain_fields = if map.has_costs() && !switches.geodesic {
            let open = vec![false; map.len()];
            let open_map =
                GridMap::from_mask_and_costs("", map.width(), map.height(), open, costs.to_vec())?;
            let open_graph = MoveGraph::new(&open_map, params.move_rule());
            let from_start = switches
                .init
                .then(|| distance_field(&open_graph, costs, start));
            Some((distance_field(&open_graph, costs, goal), from_start))
        } else {
            None
        };
        let max_cost = (0..map.len())
            .filter(|&i| map.is_free(map.cell_at(i)))
            .map(|i| costs[i])
            .max()
            .unwrap_or(FLOOR_COST);
        let mut basis = Self {
            walked,
            params,
            costs,
            goal_field,
            start_field,
            terrain_fields,
            band_width: band_width(max_cost),
            start,
            goal,
            d_sg: 0.0,
        };
        basis.d_sg = basis.goal_distance(start);
        Ok(basis)
    }

    /// The distance from cell `from` (the start or the goal) to cell `j`: in `field` with
    /// `geodesic` on; on a map with costs the cheapest terrain cost; else the straight line
    /// between their centres.
    fn geodesic(&self, field: Option<&Vec<f64>>, from: usize, j: usize) -> f64 {
        match field {
            Some(field) if self.params.switches.geodesic => field[j],
            _ => match &self.terrain_fields {
                Some((to_goal, _)) if from == self.goal => to_goal[j],
                Some((_, Some(to_start))) if from == self.start => to_start[j],
                _ => euclid(self.walked.width(), from, j),
            },
        }
    }

    /// The goal distance `h_j` of cell `j`.
    fn goal_distance(&self, j: usize) -> f64 {
        self.geodesic(self.goal_field.as_ref(), self.goal, j)
    }

    /// Whether the ants may enter cell `j`: free, and the goal can be reached from it (a
    /// cell from which it cannot is a wall for the ants).
    fn is_free(&self, j: usize, goal_distance: f64) -> bool {
        self.walked.is_free(self.walked.cell_at(j)) && goal_distance.is_finite()
    }

    /// `ln η` of a straight and a diagonal step onto cell `j`. The step term of a heuristic is
    /// the cost of entering j, `d_ij · c_j` (the table has one entry per target cell; along a
    /// path it differs from the cost rule only by half the costs of its two ends).
    fn ln_eta(&self, j: usize, free: bool, d_jg: f64) -> [f64; 2] {
        let params = self.params;
        let kind = params.heuristic_kind();
        [1.0, std::f64::consts::SQRT_2].map(|length| {
            let step = length * f64::from(self.costs[j]);
            if !free {
                0.0
            } else if params.switches.progress {
                progress_ln_eta(params.kappa, step, d_jg, self.band_width)
            } else if kind == HeuristicKind::Goal && j == self.goal {
                0.0
            } else {
                heuristic(kind, step, d_jg, params.omega1, params.omega2).ln()
            }
        })
    }

    /// τ(0) of cell `j` with `n_exit` free neighbours (0 on a wall).
    fn initial_tau(&self, j: usize, free: bool, n_exit: u8, d_jg: f64) -> f64 {
        if !free {
            return 0.0;
        }
        initial_pheromone(
            self.params.tau0,
            n_exit,
            self.geodesic(self.start_field.as_ref(), self.start, j),
            d_jg,
            self.d_sg,
            self.params.switches.init,
        )
    }

    /// The free neighbours of cell `j` on the walked map.
    fn n_exit(&self, j: usize) -> u8 {
        self.walked.n_exit(self.walked.cell_at(j))
    }
}

/// The η layer's value of a cell: the heuristic of a straight step onto it (0 on a wall), or
/// with the progress heuristic the factor `exp(−κ·(h_j − h_S))` (exponent clamped to ±700).
fn eta_shown(params: &Parameters, free: bool, ln_eta_straight: f64, h_j: f64, h_s: f64) -> f64 {
    match (free, params.switches.progress) {
        (false, _) => 0.0,
        (true, true) => (-params.kappa * (h_j - h_s)).clamp(-700.0, 700.0).exp(),
        (true, false) => ln_eta_straight.exp(),
    }
}

/// A per-cell field of a colony that a map picture shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellField {
    /// [`Colony::initial_pheromone`].
    InitialPheromone,
    /// [`Colony::heuristic_field`].
    Heuristic,
}

/// The `field` of the colony that `map` and `params` set up, the very numbers of
/// [`Colony::initial_pheromone`] or [`Colony::heuristic_field`], computed without the rest of
/// the colony: on a 4096 × 4096 map that is one table of 134 MB instead of a colony of
/// 700 MB and more (the move table, both η tables, the deposit factors, τ(0)).
pub fn cell_field(
    map: &GridMap,
    params: &Parameters,
    field: CellField,
) -> Result<Vec<f64>, ColonyError> {
    params.validate()?;
    map.validate()?;
    let filled = params
        .switches
        .fill_dead_ends
        .then(|| fill_dead_ends(map, params.move_rule(), &[map.start(), map.goal()]));
    let walked = filled.as_ref().map_or(map, |(filled, _)| filled);
    // The fields need the move table only for obstacle-aware distances.
    let graph = params
        .switches
        .geodesic
        .then(|| MoveGraph::new(walked, params.move_rule()));
    let basis = CellBasis::new(map, walked, params, graph.as_ref())?;
    let h_s = basis.d_sg;
    // One cell at a time on every core: the same numbers in the same order.
    Ok((0..map.len())
        .into_par_iter()
        .map(|j| {
            let d_jg = basis.goal_distance(j);
            let free = basis.is_free(j, d_jg);
            match field {
                CellField::InitialPheromone => basis.initial_tau(j, free, basis.n_exit(j), d_jg),
                CellField::Heuristic => {
                    let [straight, _] = basis.ln_eta(j, free, d_jg);
                    eta_shown(params, free, straight, d_jg, h_s)
                }
            }
        })
        .collect())
}

impl<'map> Colony<'map> {
    /// Sets up a colony on `map` after checking `params` and the map's endpoints.
    pub fn new(map: &'map GridMap, params: Parameters) -> Result<Self, ColonyError> {
        params.validate()?;
        map.validate()?;
        let switches = params.switches;
        let filled = switches
            .fill_dead_ends
            .then(|| fill_dead_ends(map, params.move_rule(), &[map.start(), map.goal()]));
        let walked = filled.as_ref().map_or(map, |(filled, _)| filled);
        let graph = MoveGraph::new(walked, params.move_rule());
        let basis = CellBasis::new(map, walked, &params, Some(&graph))?;
        let cells = 0..map.len();
        let goal_distance: Vec<f64> = cells.clone().map(|j| basis.goal_distance(j)).collect();
        let free: Vec<bool> = cells
            .clone()
            .map(|j| basis.is_free(j, goal_distance[j]))
            .collect();
        let ln_eta = cells
            .clone()
            .map(|j| basis.ln_eta(j, free[j], goal_distance[j]))
            .collect();
        let band_width = basis.band_width;
        let bands = switches.progress.then(|| {
            goal_distance
                .iter()
                .map(|&h| band_of(h, band_width))
                .collect()
        });
        let n_exit: Vec<u8> = cells.clone().map(|j| basis.n_exit(j)).collect();
        let deposit_factor = n_exit
            .iter()
            .map(|&exits| deposit_amount(1.0, 1.0, 8 - exits, params.mu, switches.deposit))
            .collect();
        let initial_tau = cells
            .clone()
            .map(|j| basis.initial_tau(j, free[j], n_exit[j], goal_distance[j]))
            .collect();
        let shortest = basis
            .goal_field
            .as_ref()
            .map_or(f64::INFINITY, |field| field[basis.start]);
        let step_limit = if switches.step_budget && shortest.is_finite() {
            ((params.step_factor * shortest).ceil() as usize).clamp(1, map.len())
        } else {
            map.len()
        };
        let CellBasis { start, goal, .. } = basis;
        let (field, kernel) = if switches.diffusion {
            let field = ForceField::new(walked, &params);
            let kernel = DiffusionKernel::new(walked, &params, &field);
            (Some(field), Some(kernel))
        } else {
            (None, None)
        };
        let kind = params.heuristic_kind();
        Ok(Self {
            map,
            goal_absorbs: kind == HeuristicKind::Goal && params.beta > 0.0 && !switches.progress,
            step_limit,
            params,
            graph,
            bands,
            band_width,
            progress_distance: switches.progress.then_some(goal_distance),
            field,
            kernel,
            ln_eta,
            deposit_factor,
            initial_tau,
            free,
            start,
            goal,
        })
    }

    /// The map this colony plans on.
    pub fn map(&self) -> &'map GridMap {
        self.map
    }

    /// The parameters of this colony.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The potential field, when diffusion is on.
    pub fn force_field(&self) -> Option<&ForceField> {
        self.field.as_ref()
    }

    /// The diffusion kernel, when diffusion is on.
    pub fn diffusion_kernel(&self) -> Option<&DiffusionKernel> {
        self.kernel.as_ref()
    }

    /// The initial pheromone of every cell, row-major (0 on obstacles).
    pub fn initial_pheromone(&self) -> &[f64] {
        &self.initial_tau
    }

    /// The most steps (moves and backtracks) one ant may take: `W·H`, or with `step_budget`
    /// `⌈s·L_SG⌉` (at most `W·H`).
    pub fn step_limit(&self) -> usize {
        self.step_limit
    }

    /// Whether the ants may enter cell `index`: free, not filled, and (with `geodesic`) one
    /// from which the goal can be reached.
    pub fn is_walkable(&self, index: usize) -> bool {
        self.free[index]
    }
}

/// What the app's layers show of a colony: fields per cell.
impl Colony<'_> {
    /// The heuristic η of a straight step onto each cell (0 on obstacles), row-major. With
    /// the progress heuristic, whose η depends on the cell a step leaves, the factor
    /// `exp(−κ·(h_j − h_S))` that a cell's goal distance gives every step onto it, relative to
    /// the start (its exponent clamped to ±700 so it stays finite).
    pub fn heuristic_field(&self) -> Vec<f64> {
        let h_s = self
            .progress_distance
            .as_ref()
            .map_or(0.0, |distance| distance[self.start]);
        (0..self.free.len())
            .map(|j| {
                let h_j = self.progress_distance.as_ref().map_or(0.0, |h| h[j]);
                eta_shown(&self.params, self.free[j], self.ln_eta[j][0], h_j, h_s)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::MoveRule;
    use crate::map::map_from_rows;
    use crate::plan::params::algorithm_switches;
    use crate::plan::params::{Switch, Switches};

    #[test]
    fn heuristic_field_has_one_value_per_cell_rising_toward_the_goal() {
        let map = map_from_rows(&["......", ".@@@@.", "......"]);
        let params = Parameters {
            switches: algorithm_switches("diaco").unwrap(),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params.clone()).unwrap();
        let field = colony.heuristic_field();
        assert_eq!(field.len(), map.len());
        let goal = map.goal();
        for (i, &eta) in field.iter().enumerate() {
            let cell = map.cell_at(i);
            if !map.is_free(cell) {
                assert_eq!(eta, 0.0);
                continue;
            }
            let d_jg = (cell.col as f64 - goal.col as f64).hypot(cell.row as f64 - goal.row as f64);
            let expected = 1.0 / (params.omega1 + params.omega2 * d_jg);
            assert!(
                (eta - expected).abs() < 1e-12,
                "{cell:?}: {eta} vs {expected}"
            );
        }
    }

    #[test]
    fn step_budget_scales_with_the_obstacle_aware_distance() {
        let map = crate::map::default_map().unwrap();
        let params = Parameters {
            step_factor: 2.5,
            switches: Switches::only(&[Switch::StepBudget]),
            ..Parameters::default()
        };
        let colony = Colony::new(&map, params).unwrap();
        let optimum =
            crate::plan::astar::astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting)
                .unwrap()
                .length;
        assert_eq!(colony.step_limit(), (2.5 * optimum).ceil() as usize);
        let unlimited = Colony::new(&map, Parameters::default()).unwrap();
        assert_eq!(unlimited.step_limit(), map.len());
    }

    #[test]
    fn the_progress_heuristic_field_rises_toward_the_goal_from_one_at_the_start() {
        let map = crate::map::generate::wide_maze(48, 48, 4, 3).unwrap();
        let colony = Colony::new(&map, Parameters::for_algorithm("diaco+").unwrap()).unwrap();
        let field = colony.heuristic_field();
        let (start, goal) = (map.index(map.start()), map.index(map.goal()));
        assert_eq!(field[start], 1.0);
        assert!(field[goal] > 1e6, "{}", field[goal]);
        // Along the optimal path every step gets closer to the goal: the field only rises.
        let rule = MoveRule::NoCornerCutting;
        let optimum = crate::plan::astar::astar(&map, map.start(), map.goal(), rule).unwrap();
        for pair in optimum.cells.windows(2) {
            assert!(field[map.index(pair[1])] > field[map.index(pair[0])]);
        }
    }

    #[test]
    fn a_cell_field_alone_is_the_colony_s_field_bit_for_bit() {
        let map = crate::map::generate::wide_maze(24, 24, 3, 5).unwrap();
        for name in [
            "aco",
            "diaco",
            "diaco+",
            "diaco+-no-progress",
            "diaco-no-init",
        ] {
            let params = Parameters::for_algorithm(name).unwrap();
            let colony = Colony::new(&map, params.clone()).unwrap();
            let tau0 = cell_field(&map, &params, CellField::InitialPheromone).unwrap();
            let eta = cell_field(&map, &params, CellField::Heuristic).unwrap();
            let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&tau0),
                bits(colony.initial_pheromone()),
                "{name}: τ(0)"
            );
            assert_eq!(bits(&eta), bits(&colony.heuristic_field()), "{name}: η");
        }
        let bad = Parameters {
            rho: 2.0,
            ..Parameters::default()
        };
        assert!(cell_field(&map, &bad, CellField::Heuristic).is_err());
    }

    #[test]
    fn invalid_parameters_are_refused() {
        let map = GridMap::new("t", 3, 3).unwrap();
        let params = Parameters {
            rho: 2.0,
            ..Parameters::default()
        };
        let error = Colony::new(&map, params).unwrap_err();
        assert!(error.to_string().contains("rho"));
    }
}
