//! The ant colony engine shared by classic ACO (SPEC §2) and DIACO (SPEC §3): one engine whose
//! switches add DIACO's improvements one at a time, so DIACO with every switch off *is* classic
//! ACO, bit for bit.
//!
//! Pheromone lives on cells. Within an iteration it does not change (every deposit is collected
//! and applied once, after all ants), so the transition weights `τ_j^α · η_ij^β` are fixed for
//! the iteration: computed once for a straight and a diagonal step onto every cell, or on a
//! large map with `beta_decay` a tile at a time where the ants walk (`lazy_weights.rs`, the
//! same numbers); an ant step then reads its cell's legal moves from the
//! [`MoveGraph`](crate::plan::graph::MoveGraph), sums at most eight precomputed numbers and
//! allocates nothing. Only the local update (eq. 2 while walking) changes weights within an
//! iteration, so with it the ants walk one after another. Every ant of every iteration draws
//! from its own random stream, so a run depends only on the map, the parameters and the seed,
//! and the ants may walk in any order, on any number of threads, two at a time per thread.

mod ant;
pub mod formulas;
mod lazy_weights;
mod play;
mod run;
mod setup;
mod trace;

pub use ant::Choice;
pub use play::IterationPlay;
pub use run::{ColonyRun, NO_ANT_ARRIVED_HINT, PARALLEL_ANTS_MIN_CELLS, RunResult, no_ant_arrived};
pub use setup::{CellField, Colony, ColonyError, cell_field};
pub use trace::{AntFate, AntTrace, Candidate, TracedMove};
