//! The transition weights of a large map, computed a tile at a time where the ants walk.
//!
//! With `beta_decay` β changes every iteration, so every weight `τ_j^α · η_ij^β(k)` needs a new
//! `exp`; on a large map the faithful colonies' ants die within a few dozen steps, and
//! computing the whole map each iteration was most of a run (`perf`: `exp` and the weight loop
//! 44 % of a `diaco` run on orz100d). Here a tile of 16 × 16 cells is computed, with a border
//! of one cell, the first time an ant stands in it during an iteration. Each weight is the
//! same expression of the same numbers as the whole-map computation, so a run is the same bit
//! for bit.
//!
//! The ants of an iteration walk on several threads and share the tiles: the weights are
//! atomics, a tile's stamp is set (release) after its weights and read (acquire) before them.
//! Two threads that compute the same tile, or the same border cell from two tiles, write the
//! same bits.

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use super::formulas::tau_power;
use super::setup::Colony;

/// The side of a tile, in cells.
const TILE: usize = 16;

/// Where the walk reads `τ_j^α · η_ij^β(k)` of a straight or diagonal step onto a cell.
pub(super) trait CellWeights {
    /// Makes the weights of the cells around `current` ready to read.
    fn ready(&self, current: usize);
    /// The weight of a step onto `target`: straight (`diagonal` 0) or diagonal (1).
    fn weight(&self, target: usize, diagonal: usize) -> f64;
}

/// Weights computed for every cell before the ants walk.
impl CellWeights for [[f64; 2]] {
    #[inline(always)]
    fn ready(&self, _: usize) {}

    #[inline(always)]
    fn weight(&self, target: usize, diagonal: usize) -> f64 {
        self[target][diagonal]
    }
}

/// The tiles of one run: their weights and the iteration each was computed for.
#[derive(Debug)]
pub(super) struct LazyTiles {
    values: Vec<[AtomicU64; 2]>,
    /// The iteration stamp each tile (with its border) was computed for; 0: never.
    stamps: Vec<AtomicU32>,
    /// This iteration's stamp.
    stamp: u32,
    beta: f64,
    width: usize,
    height: usize,
    tiles_across: usize,
}

impl Clone for LazyTiles {
    fn clone(&self) -> Self {
        let copy = |value: &AtomicU64| AtomicU64::new(value.load(Ordering::Relaxed));
        Self {
            values: self
                .values
                .iter()
                .map(|pair| pair.each_ref().map(copy))
                .collect(),
            stamps: self
                .stamps
                .iter()
                .map(|stamp| AtomicU32::new(stamp.load(Ordering::Relaxed)))
                .collect(),
            ..*self
        }
    }
}

impl LazyTiles {
    /// The tiles of a `width` × `height` map, none computed yet.
    pub(super) fn new(width: usize, height: usize) -> Self {
        let tiles_across = width.div_ceil(TILE);
        let tiles = tiles_across * height.div_ceil(TILE);
        Self {
            values: (0..width * height)
                .map(|_| [AtomicU64::new(0), AtomicU64::new(0)])
                .collect(),
            stamps: (0..tiles).map(|_| AtomicU32::new(0)).collect(),
            stamp: 0,
            beta: f64::NAN,
            width,
            height,
            tiles_across,
        }
    }

    /// Makes every tile stale for the next iteration, whose η exponent is `beta`.
    pub(super) fn next_iteration(&mut self, beta: f64) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            for stamp in &mut self.stamps {
                *stamp.get_mut() = 0;
            }
            self.stamp = 1;
        }
        self.beta = beta;
    }

    /// The weights of this iteration, on the run's pheromone `tau`.
    pub(super) fn view<'a>(&'a self, colony: &'a Colony, tau: &'a [f64]) -> TileWeights<'a> {
        TileWeights {
            tiles: self,
            colony,
            tau,
        }
    }
}

/// The weights of one iteration, a tile computed when an ant first stands in it.
pub(super) struct TileWeights<'a> {
    tiles: &'a LazyTiles,
    colony: &'a Colony<'a>,
    tau: &'a [f64],
}

impl TileWeights<'_> {
    /// Computes the weights of `tile` and of the cells around it.
    #[cold]
    #[inline(never)]
    fn compute(&self, tile: usize) {
        let tiles = self.tiles;
        let colony = self.colony;
        let (alpha, beta) = (colony.params.alpha, tiles.beta);
        let (tile_row, tile_col) = (tile / tiles.tiles_across, tile % tiles.tiles_across);
        let rows =
            (tile_row * TILE).saturating_sub(1)..((tile_row + 1) * TILE + 1).min(tiles.height);
        let cols =
            (tile_col * TILE).saturating_sub(1)..((tile_col + 1) * TILE + 1).min(tiles.width);
        for row in rows {
            for cell in row * tiles.width + cols.start..row * tiles.width + cols.end {
                let free = colony.free[cell];
                let tau_pow = tau_power(self.tau[cell], alpha, free);
                // As the whole-map computation: `τ^α · exp(β · ln η)`, and on a cell the ants
                // may not enter 0 · 0.
                let weights = if free {
                    colony.ln_eta[cell].map(|ln_eta| tau_pow * (beta * ln_eta).exp())
                } else {
                    [tau_pow * 0.0; 2]
                };
                for (value, weight) in tiles.values[cell].iter().zip(weights) {
                    value.store(weight.to_bits(), Ordering::Relaxed);
                }
            }
        }
        tiles.stamps[tile].store(tiles.stamp, Ordering::Release);
    }
}

impl CellWeights for TileWeights<'_> {
    #[inline(always)]
    fn ready(&self, current: usize) {
        let tiles = self.tiles;
        let (row, col) = (current / tiles.width, current % tiles.width);
        let tile = (row / TILE) * tiles.tiles_across + col / TILE;
        if tiles.stamps[tile].load(Ordering::Acquire) != tiles.stamp {
            self.compute(tile);
        }
    }

    #[inline(always)]
    fn weight(&self, target: usize, diagonal: usize) -> f64 {
        f64::from_bits(self.tiles.values[target][diagonal].load(Ordering::Relaxed))
    }
}
