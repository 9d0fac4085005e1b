//! The descriptor of every planner parameter ([`PLANNER_PARAMETERS`]), and what reads it:
//! [`Parameters::validate`], `NAME=VALUE` editing for `--set` and the app, and the list of names.

use crate::settings::{
    self, Bounds, End, Kind, Param, choice_param, count_param, real_param, switch_param,
};

use super::error::ParamError;
use super::parameters::{HeuristicKind, MAX_ANT_WALKS, MAX_ANTS, MAX_ITERATIONS, Parameters};
use super::switches::Switch;

/// How many rows at the start of [`PLANNER_PARAMETERS`] are classic ACO's (m, K, α, β, ρ, Q,
/// τ0): the ones the planner panel always shows.
pub const CLASSIC_PARAMETERS: usize = 7;

/// How many rows after those are the constants of DIACO's improvements and ours (the planner
/// panel's folded "DIACO constants").
pub const COLONY_CONSTANTS: usize = 19;

/// The ACO heuristic used while the `heuristic` switch is off.
pub const ACO_HEURISTIC: Param<Parameters> = choice_param!(
    aco_heuristic,
    label: "η (ACO)",
    help: "The heuristic while the `heuristic` switch is off: step η = 1/d_ij (the paper's classic ACO), goal η = 1/d_jG (the common MATLAB baseline, infinite at the goal) or weighted, DIACO's 1/(ω1·d_ij + ω2·d_jG).",
    choices: [
        HeuristicKind::Step => "step",
        HeuristicKind::Goal => "goal",
        HeuristicKind::Weighted => "weighted",
    ],
);

/// Diagonal moves past obstacle corners.
pub const ALLOW_CORNER_CUTTING: Param<Parameters> = switch_param!(
    allow_corner_cutting,
    label: "Allow corner cutting",
    help: "Diagonal moves past obstacle corners (the classic MATLAB rule). Off: a diagonal needs both orthogonal neighbours free.",
);

/// The moves an ant may make (`--moves 4|8`).
pub const MOVES: Param<Parameters> = Param {
    name: "moves",
    label: "Moves",
    unit: "neighbours",
    help: "The moves an ant (and A*) may make: 8 neighbours, or 4 (north, east, south and west only, as vss2sn's grid ACO and PathFinding.js without diagonals).",
    kind: Kind::Choice {
        names: &["8", "4"],
        get: |p| p.moves.to_string(),
        set: |p, index| p.moves = [8, 4][index],
    },
};

/// Ants per iteration, m (`--ants`).
pub const ANTS: Param<Parameters> = count_param!(
    ants,
    label: "m",
    unit: "",
    min: 1,
    max: MAX_ANTS,
    help: "Ants per iteration. Each ant walks from S until it reaches G, dies in a dead end, or runs out of W·H steps.",
);

/// Iterations of the colony, K (`--iters`).
pub const ITERATIONS: Param<Parameters> = count_param!(
    iterations,
    label: "K",
    unit: "",
    min: 1,
    max: MAX_ITERATIONS,
    help: "Iterations of the colony. After all m ants walked, the pheromone is updated once (eq. 3).",
);

/// Every planner parameter but the switches, in the order the planner panel shows them: classic
/// ACO's, the constants of the improvements, then the ACO heuristic and the move rule. The one
/// place their names, ranges, help texts and drag steps are written down.
pub const PLANNER_PARAMETERS: [Param<Parameters>; 29] = [
    ANTS,
    ITERATIONS,
    real_param!(
        alpha,
        label: "α",
        unit: "",
        bounds: Bounds::closed(0.0, 20.0),
        step: 0.05,
        help: "Weight of pheromone in the transition probability (eq. 1):\np_ij = τ_j^α · η_ij^β / Σ_s τ_s^α · η_is^β.\nLarger α: ants follow trails more closely.",
    ),
    real_param!(
        beta,
        label: "β0",
        unit: "",
        bounds: Bounds::closed(0.0, 20.0),
        step: 0.1,
        help: "Weight of the heuristic η in eq. 1. With β decay (paper §3.1, eq. 6) this is the value at the first iteration:\nβ(k) = β0 · (1 − ξ·k/K).",
    ),
    real_param!(
        rho,
        label: "ρ",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.01,
        help: "Evaporation rate of the global update (eq. 3):\nτ_j ← (1 − ρ)·τ_j + Σ_k Δτ_j^k.",
    ),
    real_param!(
        q,
        label: "Q",
        unit: "",
        bounds: Bounds::above(0.0),
        step: 0.1,
        help: "Deposit constant (eq. 2): every ant that reached G puts Δτ = Q / L_k on each cell of its path; shorter paths leave more. The paper's eq. 2 is a local update made while walking; ours collects the deposits and applies them once per iteration, with eq. 3.",
    ),
    real_param!(
        tau0,
        label: "τ0",
        unit: "",
        bounds: Bounds::above(0.0),
        step: 0.1,
        help: "Initial pheromone on free cells. With `init` (paper §3.1, eq. 4):\nτ_j(0) = τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG).",
    ),
    real_param!(
        omega1,
        label: "ω1",
        unit: "",
        bounds: Bounds::above(0.0),
        step: 0.05,
        help: "Weight of the step length in DIACO's heuristic (paper §3.1, eq. 5):\nη_ij = 1 / (ω1·d_ij + ω2·d_jG). Must be > 0.",
    ),
    real_param!(
        omega2,
        label: "ω2",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.05,
        help: "Weight of the remaining distance to the goal in DIACO's heuristic (paper §3.1, eq. 5):\nη_ij = 1 / (ω1·d_ij + ω2·d_jG).",
    ),
    real_param!(
        xi,
        label: "ξ",
        unit: "",
        bounds: Bounds {
            low: End::Closed(0.0),
            high: End::Open(1.0),
        },
        step: 0.01,
        help: "How far β falls over the run (paper §3.1, eq. 6): β(k) = β0 · (1 − ξ·k/K), ξ ∈ [0, 1). Later iterations trust the pheromone more.",
    ),
    real_param!(
        mu,
        label: "μ",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.01,
        help: "Obstacle-aware deposit (paper §3.1, eq. 7): Δτ_j = (Q / L_k) · (1 − μ · n_obs(j)/8), μ ∈ [0, 1]. Cells hugging obstacles get less pheromone.",
    ),
    real_param!(
        lambda0,
        label: "λ0",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.01,
        help: "Best/worst gain at the first iteration (paper §3.1, eq. 8): λ(k) = λ0 + (λ1 − λ0)·k/(K−1).\nBest path: τ += λ·m·Q/L_best; worst path: τ −= λ·m·Q/L_worst.\nOur tuned DIACO: 0.5 (the SPEC's 0.1).",
    ),
    real_param!(
        lambda1,
        label: "λ1",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.01,
        help: "Best/worst gain at the last iteration (paper §3.1, eq. 8); the reward of the best path grows over the run. Our tuned DIACO: 10 (the SPEC's 1.0), close to elitist: τ on the best path reaches about 60.",
    ),
    real_param!(
        tau_min_ratio,
        label: "τ_min/τ0",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.001,
        help: "Floor of the best/worst update (paper §3.1, eq. 8): τ_j ← max(τ_j, τ_min) so no free cell is ever ruled out.",
    ),
    real_param!(
        delta,
        label: "δ",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.01,
        help: "Diffusion trigger (paper §3.2): pheromone spreads from cell i only if N_exit(i)/8 ≥ δ. In corridors diffusion changes nothing.",
    ),
    real_param!(
        gamma,
        label: "γ",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.01,
        help: "Diffusion strength (paper §3.2, eq. 11): a fan cell c at distance d ≤ r_max receives γ·φ·(r_max − d)/r_max · w_F(i, c) — the paper's eq. 16, \"combining (11) and (15)\".",
    ),
    real_param!(
        r_max,
        label: "r_max",
        unit: "cells",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(8.0),
        },
        step: 0.05,
        help: "Diffusion range in cells (eq. 11): the deposit reaches cells up to r_max away, decaying linearly.",
    ),
    real_param!(
        k_a,
        label: "K_a",
        unit: "",
        bounds: Bounds::above(0.0),
        step: 0.05,
        help: "Attraction of the goal in the potential field (eq. 12): F_att = K_a · (p_G − p_i).",
    ),
    real_param!(
        k_r,
        label: "K_r",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.05,
        help: "Repulsion of the nearest obstacle (eq. 13): F_rep = K_r · (1/d − 1/d_o) · (1/d²) · (p_i − p_o)/d for d ≤ d_o, d the distance to the obstacle cell o.",
    ),
    real_param!(
        rho0,
        label: "d_o",
        unit: "cells",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(16.0),
        },
        step: 0.05,
        help: "Range d_o of obstacle repulsion in cells (eq. 13; the SPEC and --set call it rho0, not to be read as an evaporation rate like ρ); the paper uses twice the step length.",
    ),
    real_param!(
        epsilon,
        label: "ε",
        unit: "",
        bounds: Bounds::at_least(0.0),
        step: 0.0001,
        help: "Dead point (eq. 17): where |F| < ε·K_a, a push of size K_a toward the goal is added so every cell has a direction.",
    ),
    real_param!(
        kappa,
        label: "κ",
        unit: "",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Closed(5.0),
        },
        step: 0.01,
        help: "Contrast of the progress heuristic (ours): η_ij = exp(−κ·(d_ij + h_j − h_i)), h the distance to the goal. A step that makes no progress is e^(−κβ) times less likely than one straight toward the goal, near the goal and 500 cells away alike.",
    ),
    real_param!(
        step_factor,
        label: "s",
        unit: "",
        bounds: Bounds::closed(1.0, 1000.0),
        step: 0.1,
        help: "Step budget (ours): with step_budget an ant may take ⌈s·L_SG⌉ steps (moves and backtracks), L_SG the obstacle-aware S–G distance, instead of W·H.",
    ),
    real_param!(
        mmas_ratio,
        label: "τ_min/τ_max",
        unit: "",
        bounds: Bounds {
            low: End::Open(0.0),
            high: End::Open(1.0),
        },
        step: 0.001,
        help: "MAX–MIN bounds (ours, after Stützle & Hoos 2000): with max_min every free cell's τ is kept in [τ_min, τ_max], τ_max = (1 + λ(k))·m·Q/(ρ·L_best), τ_min = this ratio · τ_max.",
    ),
    Param {
        name: "fan",
        label: "fan",
        unit: "sectors",
        help: "Sectors in the diffusion fan (eqs. 9–10): 1, 3 or 5 of the eight 45° areas, centred on the direction of the food vector p_G − p_i.",
        kind: Kind::Choice {
            names: &["1", "3", "5"],
            get: |p| p.fan.to_string(),
            set: |p, index| p.fan = [1, 3, 5][index],
        },
    },
    count_param!(
        patience,
        label: "N",
        unit: "",
        min: 1,
        max: MAX_ITERATIONS,
        help: "Early stop (ours): with early_stop the run ends once the best path has not become shorter for N iterations.",
    ),
    ACO_HEURISTIC,
    ALLOW_CORNER_CUTTING,
    MOVES,
];

/// What a refused value of `param` should have been, for [`ParamError::OutOfRange`].
fn expected(param: &Param<Parameters>) -> String {
    match param.kind {
        Kind::Real { .. } => format!("{} in {}", param.label, param.allowed()),
        _ => param.expected(),
    }
}

impl Parameters {
    /// Checks every value against its range in [`PLANNER_PARAMETERS`], then the number of ant
    /// walks; the first problem is reported by name.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(param) = settings::first_refused(&PLANNER_PARAMETERS, self) {
            return Err(ParamError::OutOfRange {
                name: param.name,
                value: param.value_text(self),
                expected: expected(param),
            });
        }
        if self.ants * self.iterations > MAX_ANT_WALKS {
            return Err(ParamError::OutOfRange {
                name: "ants × iterations",
                value: (self.ants * self.iterations).to_string(),
                expected: format!("at most {MAX_ANT_WALKS} ant walks per run"),
            });
        }
        Ok(())
    }

    /// Every name [`Parameters::set`] accepts, in [`PLANNER_PARAMETERS`] order, then the
    /// switches as `switches.NAME`.
    pub fn names() -> Vec<String> {
        let parameters = PLANNER_PARAMETERS.iter().map(|param| param.name.to_owned());
        let switches = Switch::ALL.map(|switch| format!("switches.{}", switch.name()));
        parameters.chain(switches).collect()
    }

    /// Sets one parameter from `NAME=VALUE` text (a switch as `switches.NAME` or just `NAME`),
    /// then validates the whole set.
    pub fn set_text(&mut self, assignment: &str) -> Result<(), ParamError> {
        let Some((name, value)) = assignment.split_once('=') else {
            return Err(ParamError::MissingEquals(assignment.to_owned()));
        };
        self.set(name.trim(), value.trim())
    }

    /// Sets the parameter `name` to the value written as `value`, then validates the whole set;
    /// a refused setting changes nothing. Numbers, `true`/`false` (also `on`/`off`, `1`/`0`) and
    /// the names of choices are accepted according to the parameter's kind.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), ParamError> {
        let mut updated = self.clone();
        let bad_value = |expected: String| ParamError::BadValue {
            name: name.to_owned(),
            value: value.to_owned(),
            expected,
        };
        if let Some(param) = settings::find(&PLANNER_PARAMETERS, name) {
            param
                .set_text(&mut updated, value)
                .map_err(|_| bad_value(param.value_words()))?;
        } else {
            let switch = Switch::from_name(name.strip_prefix("switches.").unwrap_or(name))
                .map_err(|_| ParamError::UnknownName {
                    name: name.to_owned(),
                    known: Self::names().join(", "),
                })?;
            let on = settings::switch(value).map_err(|_| bad_value("on or off".to_owned()))?;
            updated.switches.set(switch, on);
        }
        updated.validate()?;
        *self = updated;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_is_allowed_and_every_real_refuses_below_its_range() {
        let defaults = Parameters::default();
        for param in &PLANNER_PARAMETERS {
            assert!(param.allows(&defaults), "{} default", param.name);
            if let Kind::Real { set, bounds, .. } = param.kind {
                let mut params = defaults.clone();
                let below = match bounds.low {
                    End::Open(low) => low,
                    _ => -1.0,
                };
                set(&mut params, below);
                assert!(params.validate().is_err(), "{} below its range", param.name);
            }
        }
    }

    #[test]
    fn set_parses_by_type_and_validates() {
        let mut params = Parameters::default();
        params.set_text("beta=5.5").unwrap();
        assert_eq!(params.beta, 5.5);
        params.set_text("ants=12").unwrap();
        assert_eq!(params.ants, 12);
        params.set_text("switches.straighten=on").unwrap();
        assert!(params.switches.straighten);
        params.set_text("init=false").unwrap();
        assert!(!params.switches.init);
        params.set_text("aco_heuristic=goal").unwrap();
        assert_eq!(params.aco_heuristic, HeuristicKind::Goal);
        let before = params.clone();
        for bad in [
            "beta",
            "warp=1",
            "ants=-3",
            "ants=0",
            "rho=1.5",
            "xi=1",
            "fan=2",
            "alpha=abc",
            "aco_heuristic=smell",
            "switches.init=maybe",
            "omega1=0",
            "gamma=NaN",
        ] {
            let error = params.set_text(bad).unwrap_err();
            assert!(!error.to_string().is_empty(), "{bad}");
        }
        assert_eq!(params, before, "a refused setting changes nothing");
        let error = params.set_text("rho=1.5").unwrap_err();
        assert!(error.to_string().contains("rho"), "{error}");
    }

    #[test]
    fn names_cover_switches() {
        let names = Parameters::names();
        assert!(names.contains(&"beta".to_owned()));
        assert!(names.contains(&"switches.diffusion".to_owned()));
    }
}
