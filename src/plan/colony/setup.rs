//! Setting up a colony: the tables one map and one parameter set give (moves, heuristic,
//! deposit factors, initial pheromone, the potential field and diffusion kernel), computed once
//! and shared by every run.

use crate::map::{GridMap, MapError};

use super::formulas::{deposit_amount, heuristic, initial_pheromone};
use crate::plan::apf::ForceField;
use crate::plan::diffusion::DiffusionKernel;
use crate::plan::graph::MoveGraph;
use crate::plan::guidance::{band_of, distance_field, fill_dead_ends, progress_ln_eta};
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
    /// The map with its dead ends filled, when `fill_dead_ends` is on: what the ants walk on.
    pub(super) filled: Option<(GridMap, usize)>,
    pub(super) params: Parameters,
    pub(super) graph: MoveGraph,
    /// The band of each cell's goal distance, when the progress heuristic is on.
    pub(super) bands: Option<Vec<u32>>,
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
        let width = map.width();
        let start = map.index(map.start());
        let goal = map.index(map.goal());
        let graph = MoveGraph::new(walked, params.move_rule());
        let kind = params.heuristic_kind();
        let cells = 0..map.len();
        let goal_field =
            (switches.geodesic || switches.step_budget).then(|| distance_field(&graph, goal));
        let start_field =
            (switches.geodesic && switches.init).then(|| distance_field(&graph, start));
        let geodesic = |field: &Option<Vec<f64>>, from: usize, j: usize| match field {
            Some(field) if switches.geodesic => field[j],
            _ => euclid(width, from, j),
        };
        let goal_distance: Vec<f64> = cells
            .clone()
            .map(|j| geodesic(&goal_field, goal, j))
            .collect();
        // A cell from which the goal cannot be reached is a wall for the ants.
        let free: Vec<bool> = cells
            .clone()
            .map(|i| walked.is_free(walked.cell_at(i)) && goal_distance[i].is_finite())
            .collect();
        let ln_eta = cells
            .clone()
            .map(|j| {
                let d_jg = goal_distance[j];
                [1.0, std::f64::consts::SQRT_2].map(|step| {
                    if !free[j] {
                        0.0
                    } else if switches.progress {
                        progress_ln_eta(params.kappa, step, d_jg)
                    } else if kind == HeuristicKind::Goal && j == goal {
                        0.0
                    } else {
                        heuristic(kind, step, d_jg, params.omega1, params.omega2).ln()
                    }
                })
            })
            .collect();
        let bands = switches
            .progress
            .then(|| goal_distance.iter().map(|&h| band_of(h)).collect());
        let n_exit: Vec<u8> = cells
            .clone()
            .map(|i| walked.n_exit(walked.cell_at(i)))
            .collect();
        let deposit_factor = n_exit
            .iter()
            .map(|&exits| deposit_amount(1.0, 1.0, 8 - exits, params.mu, switches.deposit))
            .collect();
        let d_sg = geodesic(&goal_field, goal, start);
        let initial_tau = cells
            .clone()
            .map(|j| {
                if !free[j] {
                    return 0.0;
                }
                initial_pheromone(
                    params.tau0,
                    n_exit[j],
                    geodesic(&start_field, start, j),
                    goal_distance[j],
                    d_sg,
                    switches.init,
                )
            })
            .collect();
        let (field, kernel) = if switches.diffusion {
            let field = ForceField::new(walked, &params);
            let kernel = DiffusionKernel::new(walked, &params, &field);
            (Some(field), Some(kernel))
        } else {
            (None, None)
        };
        let shortest = goal_field
            .as_ref()
            .map_or(f64::INFINITY, |field| field[start]);
        let step_limit = if switches.step_budget && shortest.is_finite() {
            ((params.step_factor * shortest).ceil() as usize).clamp(1, map.len())
        } else {
            map.len()
        };
        Ok(Self {
            map,
            filled,
            goal_absorbs: kind == HeuristicKind::Goal && params.beta > 0.0 && !switches.progress,
            step_limit,
            params,
            graph,
            bands,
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

    /// How many cells dead-end filling turned into walls (0 with the switch off).
    pub fn filled_cells(&self) -> usize {
        self.filled.as_ref().map_or(0, |(_, count)| *count)
    }

    /// The map the ants walk on: the map itself, or with `fill_dead_ends` the filled copy.
    pub fn walked_map(&self) -> &GridMap {
        self.filled.as_ref().map_or(self.map, |(filled, _)| filled)
    }
}

/// What the app's layers show of a colony: fields per cell.
impl Colony<'_> {
    /// The heuristic η of a straight step onto each cell (0 on obstacles), row-major. With
    /// the progress heuristic, whose η depends on the cell a step leaves, the factor
    /// `exp(−κ·(h_j − h_S))` that a cell's goal distance gives every step onto it, relative to
    /// the start (its exponent clamped to ±700 so it stays finite).
    pub fn heuristic_field(&self) -> Vec<f64> {
        if let Some(distance) = &self.progress_distance {
            let from_start = distance[self.start];
            let kappa = self.params.kappa;
            return distance
                .iter()
                .zip(&self.free)
                .map(|(&h, &free)| {
                    if free {
                        (-kappa * (h - from_start)).clamp(-700.0, 700.0).exp()
                    } else {
                        0.0
                    }
                })
                .collect();
        }
        self.ln_eta
            .iter()
            .zip(&self.free)
            .map(|(&[straight, _], &free)| if free { straight.exp() } else { 0.0 })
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
