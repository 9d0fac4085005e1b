//! One ant's walk, move by move, for teaching: at each move every open neighbour with the
//! pheromone part `τ_j^α` and the heuristic part `η_ij^β` of its weight and its probability
//! `p_ij` (eq. 1), where the roulette draw fell, and how the walk ended. The traced ant walks
//! through the same code and the same random stream as the untraced one (see
//! [`MoveObserver`]), so its path is the path the run used.

use crate::map::Cell;

use super::ant::{Choice, MoveObserver};
use super::setup::Colony;

/// One open neighbour of a traced move.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The neighbour.
    pub cell: Cell,
    /// `τ_j^α` (with edge pheromone `τ_ij^α`): what the pheromone contributes.
    pub tau_part: f64,
    /// `η_ij^β(k)` (with the progress heuristic's band factor): what the heuristic contributes.
    pub eta_part: f64,
    /// The weight `τ_j^α · η_ij^β` the roulette wheel used.
    pub weight: f64,
    /// `p_ij`: the weight over the sum of the open neighbours' weights (eq. 1).
    pub probability: f64,
}

/// One move of a traced ant.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedMove {
    /// Where the ant stood.
    pub from: Cell,
    /// Every open neighbour (legal and not in the taboo list), clockwise from north.
    pub candidates: Vec<Candidate>,
    /// How it chose; for the roulette wheel, where the draw fell.
    pub choice: Choice,
    /// Where it went.
    pub to: Cell,
}

/// How a traced ant's walk ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AntFate {
    /// It reached the goal; its path is deposited on.
    Arrived,
    /// It stood where every neighbour was an obstacle or already visited: it died (classic
    /// ACO's dead end; with `backtrack` it would have stepped back).
    DeadEnd,
    /// It used up its step limit.
    OutOfSteps,
}

impl AntFate {
    /// In words.
    pub fn text(self) -> &'static str {
        match self {
            AntFate::Arrived => "arrived at G",
            AntFate::DeadEnd => "died in a dead end (every neighbour blocked or visited)",
            AntFate::OutOfSteps => "died: out of steps",
        }
    }
}

/// One ant's walk in one iteration, move by move.
#[derive(Debug, Clone, PartialEq)]
pub struct AntTrace {
    /// The iteration (from 1).
    pub iteration: usize,
    /// The ant (from 1).
    pub ant: usize,
    /// Every move, in order.
    pub moves: Vec<TracedMove>,
    /// How it ended.
    pub fate: AntFate,
    /// The cells it walked (after backtracking, the path it kept), from S.
    pub walked: Vec<Cell>,
    /// What it deposits on: `walked`, straightened when `straighten` is on; empty unless it
    /// arrived.
    pub deposited: Vec<Cell>,
}

/// The observer of a traced walk: records each move with its candidates.
pub(super) struct Tracer<'a> {
    pub(super) colony: &'a Colony<'a>,
    /// `τ_j^α` per cell, as this iteration's weights used it (with edge pheromone `τ_ij^α`
    /// per move, eight per cell).
    pub(super) tau_pow: &'a [f64],
    /// Whether `tau_pow` is per move (edge pheromone).
    pub(super) edges: bool,
    pub(super) moves: Vec<TracedMove>,
}

impl MoveObserver for Tracer<'_> {
    fn observe(
        &mut self,
        current: usize,
        cumulative: &[f64; 8],
        open: u8,
        next: usize,
        choice: Choice,
    ) {
        let map = self.colony.map;
        let total = cumulative[7];
        let mut before = 0.0;
        let mut candidates = Vec::new();
        for (direction, &running) in cumulative.iter().enumerate() {
            let weight = running - before;
            before = running;
            if open & (1 << direction) == 0 {
                continue;
            }
            let target = self.colony.graph.neighbour(current, direction);
            let tau_part = if self.edges {
                self.tau_pow[current * 8 + direction]
            } else {
                self.tau_pow[target]
            };
            candidates.push(Candidate {
                cell: map.cell_at(target),
                tau_part,
                eta_part: if tau_part > 0.0 {
                    weight / tau_part
                } else {
                    0.0
                },
                weight,
                probability: if total > 0.0 { weight / total } else { 0.0 },
            });
        }
        self.moves.push(TracedMove {
            from: map.cell_at(current),
            candidates,
            choice,
            to: map.cell_at(next),
        });
    }
}
