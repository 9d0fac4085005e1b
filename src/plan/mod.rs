//! Path planners on grid maps: the A* optimality oracle, and classic ACO and DIACO (one ant
//! colony engine with switches), their run history, convergence metrics and run files.

pub mod apf;
pub mod astar;
pub mod batch;
pub mod bench;
pub mod colony;
pub mod diffusion;
pub mod graph;
pub mod guidance;
pub mod history;
pub mod metrics;
pub mod params;
pub mod request;
pub mod run_file;
pub mod scenarios;

pub use request::{PathProvenance, PlanError, PlanOutcome, PlanRequest, Planner, Planning, plan};

use serde::{Deserialize, Serialize};

use crate::map::{Cell, GridMap, path_length};

/// A path of grid cells from start to goal, each step a legal 8-connected move.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridPath {
    /// The cells from start to goal, both included.
    pub cells: Vec<Cell>,
    /// Length in cell units (straight step 1, diagonal √2); its cost on a map with terrain is
    /// [`GridPath::cost`].
    pub length: f64,
}

impl GridPath {
    /// A path through `cells`, its length computed from the steps.
    pub fn from_cells(cells: Vec<Cell>) -> Self {
        let length = path_length(&cells);
        Self { cells, length }
    }

    /// The path's cost on `map` under the cost rule of [`crate::map::terrain`]; on a map
    /// without costs, its length.
    pub fn cost(&self, map: &GridMap) -> f64 {
        map.path_cost(&self.cells)
    }

    /// The paper grid numbers of the path's cells on `map`.
    pub fn grid_numbers(&self, map: &GridMap) -> Vec<usize> {
        self.cells.iter().map(|&c| map.grid_number(c)).collect()
    }
}
