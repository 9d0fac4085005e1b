//! The teaching text of the app: every planner parameter with its formula and meaning, and
//! each DIACO improvement in a few sentences. Shown as tooltips and in the teaching panel.

use crate::plan::params::Switch;

/// What a parameter is: its symbol, the formula it appears in and what it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamDoc {
    /// The field name (as in `--set NAME=VALUE`).
    pub name: &'static str,
    /// The symbol in the formulas.
    pub symbol: &'static str,
    /// Formula and meaning, for the tooltip.
    pub text: &'static str,
}

/// Every numeric parameter of the planners, in the order the panel shows them.
pub const PARAMS: [ParamDoc; 26] = [
    ParamDoc {
        name: "ants",
        symbol: "m",
        text: "Ants per iteration. Each ant walks from S until it reaches G, dies in a dead end, or runs out of W·H steps.",
    },
    ParamDoc {
        name: "iterations",
        symbol: "K",
        text: "Iterations of the colony. After all m ants walked, the pheromone is updated once (eq. 3).",
    },
    ParamDoc {
        name: "alpha",
        symbol: "α",
        text: "Weight of pheromone in the transition probability (eq. 1):\np_ij = τ_j^α · η_ij^β / Σ_s τ_s^α · η_is^β.\nLarger α: ants follow trails more closely.",
    },
    ParamDoc {
        name: "beta",
        symbol: "β0",
        text: "Weight of the heuristic η in eq. 1. With β decay (§3.3) this is the value at the first iteration:\nβ(k) = β0 · (1 − ξ·k/K).",
    },
    ParamDoc {
        name: "rho",
        symbol: "ρ",
        text: "Evaporation rate of the global update (eq. 3):\nτ_j ← (1 − ρ)·τ_j + Σ_k Δτ_j^k.",
    },
    ParamDoc {
        name: "q",
        symbol: "Q",
        text: "Deposit constant (eq. 2): every ant that reached G puts Δτ = Q / L_k on each cell of its path; shorter paths leave more.",
    },
    ParamDoc {
        name: "tau0",
        symbol: "τ0",
        text: "Initial pheromone on free cells. With `init` (§3.1):\nτ_j(0) = τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG).",
    },
    ParamDoc {
        name: "omega1",
        symbol: "ω1",
        text: "Weight of the step length in DIACO's heuristic (§3.2):\nη_ij = 1 / (ω1·d_ij + ω2·d_jG). Must be > 0.",
    },
    ParamDoc {
        name: "omega2",
        symbol: "ω2",
        text: "Weight of the remaining distance to the goal in DIACO's heuristic (§3.2):\nη_ij = 1 / (ω1·d_ij + ω2·d_jG).",
    },
    ParamDoc {
        name: "xi",
        symbol: "ξ",
        text: "How far β falls over the run (§3.3): β(k) = β0 · (1 − ξ·k/K), ξ ∈ [0, 1). Later iterations trust the pheromone more.",
    },
    ParamDoc {
        name: "mu",
        symbol: "μ",
        text: "Obstacle-aware deposit (§3.4): Δτ_j = (Q / L_k) · (1 − μ · n_obs(j)/8), μ ∈ [0, 1]. Cells hugging obstacles get less pheromone.",
    },
    ParamDoc {
        name: "lambda0",
        symbol: "λ0",
        text: "Best/worst gain at the first iteration (§3.5): λ(k) = λ0 + (λ1 − λ0)·k/(K−1).\nBest path: τ += λ·m·Q/L_best; worst path: τ −= λ·m·Q/L_worst.",
    },
    ParamDoc {
        name: "lambda1",
        symbol: "λ1",
        text: "Best/worst gain at the last iteration (§3.5); the reward of the best path grows over the run.",
    },
    ParamDoc {
        name: "tau_min_ratio",
        symbol: "τ_min/τ0",
        text: "Floor of the best/worst update (§3.5): τ_j ← max(τ_j, τ_min) so no free cell is ever ruled out.",
    },
    ParamDoc {
        name: "delta",
        symbol: "δ",
        text: "Diffusion trigger (§3.6): pheromone spreads from cell i only if N_exit(i)/8 ≥ δ. In corridors diffusion changes nothing.",
    },
    ParamDoc {
        name: "gamma",
        symbol: "γ",
        text: "Diffusion strength (eq. 11): a fan cell c at distance d ≤ r_max receives γ·φ·(r_max − d)/r_max · w_F(i, c).",
    },
    ParamDoc {
        name: "r_max",
        symbol: "r_max",
        text: "Diffusion range in cells (eq. 11): the deposit reaches cells up to r_max away, decaying linearly.",
    },
    ParamDoc {
        name: "k_a",
        symbol: "K_a",
        text: "Attraction of the goal in the potential field (eq. 12): F_att = K_a · (p_G − p_i).",
    },
    ParamDoc {
        name: "k_r",
        symbol: "K_r",
        text: "Repulsion of the nearest obstacle (eq. 13): F_rep = K_r · (1/ρ − 1/ρ0) · (1/ρ²) · (p_i − p_o)/ρ for ρ ≤ ρ0.",
    },
    ParamDoc {
        name: "rho0",
        symbol: "ρ0",
        text: "Range of obstacle repulsion in cells (eq. 13); the paper uses twice the step length.",
    },
    ParamDoc {
        name: "epsilon",
        symbol: "ε",
        text: "Dead point (eq. 17): where |F| < ε·K_a, a unit push toward the goal is added so every cell has a direction.",
    },
    ParamDoc {
        name: "fan",
        symbol: "fan",
        text: "Sectors in the diffusion fan (eqs. 9–10): 1, 3 or 5 of the eight 45° areas, centred on the direction of the food vector p_G − p_i.",
    },
    ParamDoc {
        name: "kappa",
        symbol: "κ",
        text: "Contrast of the progress heuristic (ours): η_ij = exp(−κ·(d_ij + h_j − h_i)), h the distance to the goal. A step that makes no progress is e^(−κβ) times less likely than one straight toward the goal, near the goal and 500 cells away alike.",
    },
    ParamDoc {
        name: "step_factor",
        symbol: "s",
        text: "Step budget (ours): with step_budget an ant may take ⌈s·L_SG⌉ steps (moves and backtracks), L_SG the obstacle-aware S–G distance, instead of W·H.",
    },
    ParamDoc {
        name: "patience",
        symbol: "N",
        text: "Early stop (ours): with early_stop the run ends once the best path has not become shorter for N iterations.",
    },
    ParamDoc {
        name: "mmas_ratio",
        symbol: "τ_min/τ_max",
        text: "MAX–MIN bounds (ours, after Stützle & Hoos 2000): with max_min every free cell's τ is kept in [τ_min, τ_max], τ_max = (1 + λ(k))·m·Q/(ρ·L_best), τ_min = this ratio · τ_max.",
    },
];

/// The tooltip of the parameter `name`, if it has one.
pub fn param_doc(name: &str) -> Option<&'static ParamDoc> {
    PARAMS.iter().find(|doc| doc.name == name)
}

/// A few sentences on what a switch changes, with its formula.
pub fn switch_text(switch: Switch) -> &'static str {
    match switch {
        Switch::Init => {
            "Non-uniform initial pheromone (§3.1). Classic ACO starts with τ0 everywhere, so the first ants wander. DIACO starts with more pheromone near the straight line S–G and away from obstacles:\nτ_j(0) = τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG)."
        }
        Switch::Heuristic => {
            "Goal-aware heuristic (§3.2). The classic η = 1/d_ij only prefers short steps; DIACO's η also looks at the goal:\nη_ij = 1 / (ω1·d_ij + ω2·d_jG)."
        }
        Switch::BetaDecay => {
            "Decreasing heuristic factor (§3.3). Early on the heuristic leads; later the pheromone the colony has learnt does:\nβ(k) = β0 · (1 − ξ·k/K)."
        }
        Switch::Deposit => {
            "Obstacle-aware deposit (§3.4). Cells with many obstacle neighbours get less pheromone, pulling paths off walls and corners:\nΔτ_j = (Q/L_k) · (1 − μ·n_obs(j)/8)."
        }
        Switch::BestWorst => {
            "Best/worst update with a growing gain (§3.5). After evaporation the iteration's best path is rewarded and its worst path punished, more and more as the run goes on:\nλ(k) = λ0 + (λ1 − λ0)·k/(K−1), then τ ≥ τ_min."
        }
        Switch::Diffusion => {
            "Pheromone diffusion guided by a potential field (§3.6). What an ant leaves at a cell also spreads into a fan of cells toward the goal, split along the attractive/repulsive force, so neighbouring good cells learn too. Draw the fan of the hovered cell with the kernel layer."
        }
        Switch::Straighten => {
            "Path straightening (ours, after Liu 2017). Before depositing, each ant's path is shortened by jumping to the furthest later cell that is a legal neighbour."
        }
        Switch::Backtrack => {
            "Backtracking (ours). An ant in a dead end steps back and marks the cell dead instead of dying, so fewer ants are lost in traps."
        }
        Switch::Geodesic => {
            "Obstacle-aware distances (ours, as in A*-guided ant colonies). d_jG, d_Sj and d_SG in the heuristic and in τ(0) are the lengths of the shortest legal paths (one Dijkstra from G, one from S), not straight lines, so walls no longer hide the way round them. Cells that cannot reach G are never entered."
        }
        Switch::Progress => {
            "Progress heuristic (ours). η_ij = exp(−κ·(d_ij + h_j − h_i)) scores a step by what it costs beyond the progress it makes toward G (h: distance to G). DIACO's 1/(ω1·d_ij + ω2·d_jG) differs by well under 1 % between neighbours 200 cells from G; this one keeps the same contrast everywhere."
        }
        Switch::FillDeadEnds => {
            "Dead-end filling (ours, after the maze-solving method). Before the ants start, every cell whose neighbours stay one move apart without it is made a wall, again and again: pockets and dead-end corridors fill up, and no shortest path gets longer."
        }
        Switch::MaxMin => {
            "MAX–MIN bounds (ours, after Stützle & Hoos 2000). τ stays between τ_min = ratio·τ_max and τ_max = (1 + λ)·m·Q/(ρ·L_best), so no cell is ruled out and none runs away."
        }
        Switch::StepBudget => {
            "Step budget (ours). An ant may take s·L_SG steps (L_SG the obstacle-aware S–G distance) instead of W·H, so lost ants stop early on large maps."
        }
        Switch::EarlyStop => {
            "Early stop (ours). The run ends once the best path has not become shorter for `patience` iterations."
        }
    }
}
