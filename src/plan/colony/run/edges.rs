//! Edge pheromone: τ on the moves instead of the cells, eight per cell.

use crate::plan::colony::formulas::tau_power;
use crate::plan::colony::setup::Colony;
use crate::plan::graph::MoveGraph;

/// The pheromone on the moves (edge pheromone), eight per cell: edge `8·i + d` is the move
/// from cell i in direction d. An illegal move, or one into a cell the ants may not enter,
/// keeps 0.
#[derive(Debug, Clone)]
pub(super) struct EdgeState {
    pub(super) tau: Vec<f64>,
    pub(super) deposit: Vec<f64>,
    pub(super) best_marks: Vec<u32>,
    /// Whether each edge can carry pheromone.
    pub(super) live: Vec<bool>,
}

/// `τ_ij^α · η_ij^β(k)` of edge `edge` (move direction `edge % 8`) into a cell whose
/// `η^β` of a straight and a diagonal step is `eta_pow`; 0 for an edge that cannot carry
/// pheromone.
pub(super) fn edge_weight(
    tau: f64,
    alpha: f64,
    live: bool,
    eta_pow: &[f64; 2],
    edge: usize,
) -> f64 {
    if live {
        tau_power(tau, alpha, true) * eta_pow[(edge % 8) & 1]
    } else {
        0.0
    }
}

/// The edges `8·i + d` of the moves along a path of cells.
pub(super) fn path_edges<'a>(
    graph: &'a MoveGraph,
    cells: &'a [u32],
) -> impl Iterator<Item = usize> + 'a {
    cells.windows(2).filter_map(move |pair| {
        let from = pair[0] as usize;
        graph
            .direction_to(from, pair[1] as usize)
            .map(|direction| 8 * from + direction)
    })
}

impl EdgeState {
    /// τ(0) of every move: that of the cell it enters.
    pub(super) fn new(colony: &Colony) -> Self {
        let edges = 8 * colony.map.len();
        let graph = &colony.graph;
        let live: Vec<bool> = (0..edges)
            .map(|edge| {
                let (from, direction) = (edge / 8, edge % 8);
                graph.mask(from) & (1 << direction) != 0
                    && colony.free[graph.neighbour(from, direction)]
            })
            .collect();
        let tau = (0..edges)
            .map(|edge| {
                if live[edge] {
                    colony.initial_tau[graph.neighbour(edge / 8, edge % 8)]
                } else {
                    0.0
                }
            })
            .collect();
        Self {
            tau,
            deposit: vec![0.0; edges],
            best_marks: vec![0; edges],
            live,
        }
    }

    /// The per-cell picture of the moves' pheromone that the history and the heat map show:
    /// a cell's τ is the most any move into it carries (a cell no move enters keeps its τ(0),
    /// within the same floor and bounds).
    pub(super) fn project(&self, colony: &Colony, cells: &mut [f64]) {
        for (cell, tau) in cells.iter_mut().enumerate() {
            if let Some(most) = colony
                .graph
                .in_edges(cell)
                .filter(|&edge| self.live[edge])
                .map(|edge| self.tau[edge])
                .reduce(f64::max)
            {
                *tau = most;
            }
        }
    }
}
