//! One iteration played, for teaching: every ant's walk move by move, then the pheromone
//! update as separate steps — evaporation, the ants' deposits, the diffusion of those
//! deposits and (with `best_worst` or `max_min`) the global update — each with the pheromone
//! after it and how much it touched. The iteration is the run's own: the ants are traced
//! through the same walk and random streams, and the update is the run's step, recorded.

use super::run::{ColonyRun, UpdatePhases};
use super::setup::Colony;
use super::trace::AntTrace;

/// One iteration of a run, played step by step.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationPlay {
    /// The iteration (from 1).
    pub iteration: usize,
    /// Every ant's walk, in ant order.
    pub ants: Vec<AntTrace>,
    /// τ of every cell before the update: what the ants walked on.
    pub before: Vec<f64>,
    /// τ after evaporation alone: `(1 − ρ)·τ` on every free cell.
    pub evaporated: Vec<f64>,
    /// τ after evaporation and the ants' own deposits.
    pub deposited: Vec<f64>,
    /// τ after evaporation, the deposits and their diffusion (eq. 3 with every deposit).
    pub diffused: Vec<f64>,
    /// τ after the whole update, the global update and the bounds included: the run's τ.
    pub after: Vec<f64>,
    /// The evaporation rate ρ.
    pub rho: f64,
    /// How many free cells evaporated.
    pub evaporated_cells: usize,
    /// How many cells the ants deposited on, and the sum of those deposits.
    pub deposit: (usize, f64),
    /// How many cells got a diffused share, and the sum of those shares.
    pub diffusion: (usize, f64),
    /// How many cells the global update (best/worst, τ_min floor, MAX–MIN bounds) changed.
    pub global_cells: usize,
}

impl IterationPlay {
    /// How many ants arrived at G.
    pub fn arrived(&self) -> usize {
        self.ants
            .iter()
            .filter(|t| t.fate == super::trace::AntFate::Arrived)
            .count()
    }

    /// The most moves any ant made: the length of the walking part.
    pub fn longest_walk(&self) -> usize {
        self.ants.iter().map(|t| t.moves.len()).max().unwrap_or(0)
    }
}

impl<'map> Colony<'map> {
    /// Iteration `iteration` (from 1) of the run with `seed`, played: the run is replayed up
    /// to it, then every ant traced and the update recorded step by step (see
    /// [`ColonyRun::play_next_iteration`]); `None` for an iteration the run does not have.
    pub fn play_iteration(&self, seed: u64, iteration: usize) -> Option<IterationPlay> {
        let mut run = self.start(seed);
        for _ in 1..iteration {
            run.step()?;
        }
        run.play_next_iteration()
    }
}

impl ColonyRun<'_, '_> {
    /// Plays the next iteration: traces every ant (the walks the iteration then makes), runs
    /// the iteration recording its update step by step, and returns both; `None` once every
    /// iteration ran.
    pub fn play_next_iteration(&mut self) -> Option<IterationPlay> {
        let ants_count = self.colony().params.ants;
        let ants: Vec<AntTrace> = (1..=ants_count)
            .map(|ant| self.trace_next_ant(ant))
            .collect::<Option<_>>()?;
        let before = self.pheromone().to_vec();
        let cells = before.len();
        let mut phases = UpdatePhases {
            own: vec![0.0; cells],
            diffused: vec![0.0; cells],
        };
        let iteration = self.step_recording(Some(&mut phases))?.iteration;
        let colony = self.colony();
        let rho = colony.params.rho;
        let free = &colony.free;
        let evaporated: Vec<f64> = before
            .iter()
            .zip(free)
            .map(|(&tau, &free)| if free { (1.0 - rho) * tau } else { tau })
            .collect();
        let add = |base: &[f64], part: &[f64]| -> Vec<f64> {
            base.iter().zip(part).map(|(a, b)| a + b).collect()
        };
        let deposited = add(&evaporated, &phases.own);
        let diffused = add(&deposited, &phases.diffused);
        let after = self.pheromone().to_vec();
        let touched = |part: &[f64]| {
            (
                part.iter().filter(|&&v| v > 0.0).count(),
                part.iter().sum::<f64>(),
            )
        };
        let global_cells = diffused
            .iter()
            .zip(&after)
            .filter(|&(a, b)| (a - b).abs() > 1e-12 * a.abs().max(b.abs()))
            .count();
        Some(IterationPlay {
            iteration,
            ants,
            evaporated_cells: free.iter().filter(|&&f| f).count(),
            deposit: touched(&phases.own),
            diffusion: touched(&phases.diffused),
            global_cells,
            before,
            evaporated,
            deposited,
            diffused,
            after,
            rho,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::default_map;
    use crate::plan::params::{Parameters, Switches, algorithm_switches};

    fn params(switches: Switches) -> Parameters {
        Parameters {
            switches,
            ants: 12,
            iterations: 6,
            ..Parameters::default()
        }
    }

    /// The played iteration is the run's: the same τ after it, the arrived ants' deposits are
    /// the frame's, and without the global update the steps add up to the update (eq. 3).
    #[test]
    fn a_played_iteration_is_the_run_s_iteration_step_by_step() {
        let map = default_map().unwrap();
        for name in ["aco", "diaco"] {
            let p = params(algorithm_switches(name).unwrap());
            let colony = Colony::new(&map, p.clone()).unwrap();
            let mut run = colony.start(3);
            for _ in 0..3 {
                run.step().unwrap();
            }
            let tau_before = run.pheromone().to_vec();
            let mut reference = run.clone();
            reference.step().unwrap();
            let play = run.play_next_iteration().unwrap();
            assert_eq!(play.iteration, 4, "{name}");
            assert_eq!(play.before, tau_before, "{name}");
            assert_eq!(play.after, reference.pheromone(), "{name}: the run's τ");
            assert_eq!(run.pheromone(), reference.pheromone(), "{name}");
            assert_eq!(play.ants.len(), 12, "{name}");
            let deposited: Vec<_> = play
                .ants
                .iter()
                .filter(|t| !t.deposited.is_empty())
                .map(|t| t.deposited.clone())
                .collect();
            assert_eq!(deposited, reference.last_ant_paths(), "{name}");
            assert_eq!(play.arrived(), deposited.len(), "{name}");
            for (cell, &tau) in play.before.iter().enumerate() {
                if colony.free[cell] {
                    assert_eq!(play.evaporated[cell], (1.0 - p.rho) * tau);
                }
            }
            if name == "aco" {
                // Classic ACO: no diffusion, no global update — the steps are the update.
                assert_eq!(play.diffusion.0, 0);
                assert_eq!(play.global_cells, 0);
                for (a, b) in play.diffused.iter().zip(&play.after) {
                    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
                }
            } else {
                assert!(play.diffusion.0 > 0, "DIACO diffuses its deposits");
                assert!(
                    play.global_cells > 0,
                    "best/worst changes the best and worst paths"
                );
            }
            if play.arrived() > 0 {
                assert!(play.deposit.0 > 0 && play.deposit.1 > 0.0, "{name}");
            }
        }
    }

    #[test]
    fn playing_an_iteration_the_run_does_not_have_gives_none() {
        let map = default_map().unwrap();
        let colony = Colony::new(&map, params(Switches::NONE)).unwrap();
        assert!(colony.play_iteration(1, 7).is_none());
        let play = colony.play_iteration(1, 6).unwrap();
        assert_eq!(play.iteration, 6);
    }
}
