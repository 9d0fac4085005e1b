//! The planners' parameters with their defaults (SPEC §2–§3, tuned as docs/planners.md says)
//! and the limits of a run; their ranges are in the descriptor table ([`super::table`]).

use serde::{Deserialize, Serialize};

use super::error::ParamError;
use super::switches::{Switch, Switches, algorithm_switches};

/// The heuristic of classic ACO, used while the `heuristic` switch is off (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeuristicKind {
    /// `η_ij = 1 / d_ij`: the paper's classic ACO, which knows only the step length.
    Step,
    /// `η_ij = 1 / d_jG`: the common MATLAB baseline. It is infinite at the goal, so an ant next
    /// to the goal always steps onto it (the limit of eq. 1).
    Goal,
    /// `η_ij = 1 / (ω1·d_ij + ω2·d_jG)`: DIACO's goal-aware heuristic (SPEC §3.2).
    Weighted,
}

/// Every parameter of ACO and DIACO with its default. Lengths are in cell units.
///
/// This struct is the one place where defaults live; the table of defaults in docs/planners.md and the
/// GUI's editor are both read from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Parameters {
    /// m, the number of ants per iteration.
    pub ants: usize,
    /// K, the number of iterations.
    pub iterations: usize,
    /// α, the weight of pheromone in the transition probability (eq. 1).
    pub alpha: f64,
    /// β0, the weight of the heuristic (eq. 1); with `beta_decay` the value at k = 0.
    pub beta: f64,
    /// ρ, the evaporation rate of eq. 3.
    pub rho: f64,
    /// Q, the deposit constant of eq. 2.
    pub q: f64,
    /// τ0, the initial pheromone.
    pub tau0: f64,
    /// The heuristic while the `heuristic` switch is off.
    pub aco_heuristic: HeuristicKind,
    /// ω1, the weight of the step length in DIACO's heuristic (must be > 0).
    pub omega1: f64,
    /// ω2, the weight of the distance to the goal in DIACO's heuristic.
    pub omega2: f64,
    /// ξ, how far β decays over the run: β(K) → β0·(1 − ξ).
    pub xi: f64,
    /// μ, how much obstacles around a cell reduce its deposit.
    pub mu: f64,
    /// λ0, the best/worst gain at the first iteration.
    pub lambda0: f64,
    /// λ1, the best/worst gain at the last iteration.
    pub lambda1: f64,
    /// τ_min / τ0, the floor of the best/worst update.
    pub tau_min_ratio: f64,
    /// δ, the diffusion trigger: diffuse from i only if `N_exit(i)/8 ≥ δ`.
    pub delta: f64,
    /// How many of the eight sectors the diffusion fan spans: 1, 3 or 5.
    pub fan: u8,
    /// γ, the diffusion constant of eq. 11.
    pub gamma: f64,
    /// r_max, the diffusion range in cells.
    pub r_max: f64,
    /// K_a, the attractive constant of the potential field.
    pub k_a: f64,
    /// K_r, the repulsive constant of the potential field.
    pub k_r: f64,
    /// d_o (`rho0`), the range of the obstacles' repulsion in cells.
    pub rho0: f64,
    /// ε, the dead-point threshold: `|F| < ε·K_a` gets a push of size K_a toward the goal.
    pub epsilon: f64,
    /// κ, the contrast of the progress heuristic (ours): `η_ij = exp(−κ·(d_ij + h_j − h_i))`.
    pub kappa: f64,
    /// s, the step budget (ours): an ant may take `s·L_SG` steps, `L_SG` the obstacle-aware
    /// S–G distance.
    pub step_factor: f64,
    /// The patience of the early stop (ours): iterations without a shorter best path.
    pub patience: usize,
    /// τ_min / τ_max of the MAX–MIN bounds (ours).
    pub mmas_ratio: f64,
    /// Allow diagonal moves past obstacle corners (the classic MATLAB rule).
    pub allow_corner_cutting: bool,
    /// The moves an ant may make: 8 (the eight neighbours) or 4 (north, east, south and west
    /// only: `--moves 4`). Left out of files at 8, so they stay as they were.
    #[serde(skip_serializing_if = "is_eight")]
    pub moves: u8,
    /// Which improvements are on.
    pub switches: Switches,
}

impl Default for Parameters {
    /// The defaults of SPEC §2–§3 as tuned on the shipped maps (see docs/planners.md), with the
    /// paper's six switches on.
    fn default() -> Self {
        Self {
            ants: 50,
            iterations: 200,
            alpha: 1.0,
            beta: 7.0,
            rho: 0.3,
            q: 1.0,
            tau0: 1.0,
            aco_heuristic: HeuristicKind::Step,
            omega1: 1.0,
            omega2: 1.0,
            xi: 0.5,
            mu: 0.5,
            lambda0: 0.5,
            lambda1: 10.0,
            tau_min_ratio: 0.01,
            delta: 0.5,
            fan: 3,
            gamma: 0.3,
            r_max: 2.0,
            k_a: 1.0,
            k_r: 4.0,
            rho0: 2.0,
            epsilon: 1e-3,
            kappa: 1.0,
            step_factor: 4.0,
            patience: 50,
            mmas_ratio: 0.01,
            allow_corner_cutting: false,
            moves: 8,
            switches: Switches::only(&Switch::PAPER),
        }
    }
}

/// Whether `moves` is the default 8, which files leave out.
fn is_eight(moves: &u8) -> bool {
    *moves == 8
}

/// The largest number of ants per iteration we accept.
pub const MAX_ANTS: usize = 10_000;
/// The largest number of iterations we accept (a run keeps one history record each).
pub const MAX_ITERATIONS: usize = 100_000;
/// The most ant walks (`ants × iterations`) one run may make: 200 times the default 50 × 200,
/// minutes of work on a large map rather than days.
pub const MAX_ANT_WALKS: usize = 2_000_000;

impl Parameters {
    /// The defaults with the switches of the algorithm called `name` (see [`ALGORITHM_NAMES`]
    /// and [`algorithm_switches`]); a name as [`super::configuration_name`] writes it with
    /// classic ACO's heuristic, `aco (aco_heuristic=goal)`, sets that heuristic too.
    pub fn for_algorithm(name: &str) -> Result<Self, ParamError> {
        let (switches_part, setting) = match name.trim().split_once(" (") {
            Some((base, rest)) => match rest.strip_suffix(')') {
                Some(setting) if setting.starts_with("aco_heuristic=") => (base, Some(setting)),
                _ => {
                    return Err(ParamError::UnknownAlgorithm {
                        name: name.to_owned(),
                        known: "a configuration name, then (aco_heuristic=goal|weighted)"
                            .to_owned(),
                    });
                }
            },
            None => (name, None),
        };
        let mut params = Self {
            switches: algorithm_switches(switches_part)?,
            ..Self::default()
        };
        if let Some(setting) = setting {
            params.set_text(setting)?;
        }
        Ok(params)
    }

    /// The move rule these parameters plan under: four neighbours with `moves = 4`, else the
    /// eight with or without corner cutting.
    pub fn move_rule(&self) -> crate::map::MoveRule {
        if self.moves == 4 {
            crate::map::MoveRule::FourNeighbour
        } else {
            crate::map::MoveRule::from_corner_cutting(self.allow_corner_cutting)
        }
    }

    /// τ_min, the pheromone floor of the best/worst update.
    pub fn tau_min(&self) -> f64 {
        self.tau_min_ratio * self.tau0
    }

    /// The heuristic in use: DIACO's weighted one when the switch is on, else `aco_heuristic`.
    pub fn heuristic_kind(&self) -> HeuristicKind {
        if self.switches.heuristic {
            HeuristicKind::Weighted
        } else {
            self.aco_heuristic
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_paper_switches_on() {
        let params = Parameters::default();
        assert!(params.validate().is_ok());
        assert_eq!(params.switches, algorithm_switches("diaco").unwrap());
        assert_eq!(params.tau_min(), 0.01);
    }

    #[test]
    fn configuration_names_with_a_heuristic_parse_back() {
        let mut params = Parameters::for_algorithm("aco").unwrap();
        params.aco_heuristic = HeuristicKind::Goal;
        let name = super::super::configuration_name(&params);
        assert_eq!(Parameters::for_algorithm(&name), Ok(params));
        assert!(Parameters::for_algorithm("aco (beta=2)").is_err());
    }
}
