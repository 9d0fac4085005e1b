//! One share of an iteration's ants, walked on one thread.

use super::ant_stream;
use crate::plan::colony::ant::{ANTS_AT_ONCE, AntPath, AntScratch, Weights};
use crate::plan::colony::setup::Colony;
use crate::rng::Pcg32;

/// One share of an iteration's ants, walked on one thread: the buffers of the ants it walks at
/// once, and what its ants left, in ant order.
#[derive(Debug, Clone)]
pub(super) struct Share {
    pub(super) scratches: [AntScratch; ANTS_AT_ONCE],
    /// The cells of the ants that arrived, one range each in `arrived`.
    pub(super) cells: Vec<u32>,
    pub(super) arrived: Vec<AntPath>,
    /// When kept, the cells the ants that died walked, one range each in `died`.
    pub(super) dead_cells: Vec<u32>,
    pub(super) died: Vec<std::ops::Range<usize>>,
    pub(super) steps: u64,
}

impl Share {
    pub(super) fn new(cells: usize) -> Self {
        Self {
            scratches: std::array::from_fn(|_| AntScratch::new(cells)),
            cells: Vec::new(),
            arrived: Vec::new(),
            dead_cells: Vec::new(),
            died: Vec::new(),
            steps: 0,
        }
    }

    /// Walks `ants` of iteration `k` of the run with `seed` and keeps what they left.
    pub(super) fn walk(
        &mut self,
        colony: &Colony,
        (weights, tau): (&Weights, &[f64]),
        (seed, k): (u64, usize),
        ants: std::ops::Range<usize>,
        keep_dead: bool,
    ) {
        let Self {
            scratches,
            cells,
            arrived,
            dead_cells,
            died,
            steps,
        } = self;
        cells.clear();
        arrived.clear();
        dead_cells.clear();
        died.clear();
        *steps = 0;
        let rng_of = |ant| Pcg32::new(seed, ant_stream(k, ant));
        let on = (weights, tau);
        colony.walk_ants(on, scratches, ants, rng_of, |reached, walked, scratch| {
            *steps += walked as u64;
            if reached {
                let begin = cells.len();
                colony.append_final_path(scratch, cells);
                let length = colony.path_cost(&cells[begin..]);
                let end = cells.len();
                arrived.push(AntPath { begin, end, length });
            } else if keep_dead {
                let begin = dead_cells.len();
                dead_cells.extend_from_slice(&scratch.path);
                died.push(begin..dead_cells.len());
            }
        });
    }
}
