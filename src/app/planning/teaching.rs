//! The teaching text of the app: each DIACO improvement in a few sentences, shown as tooltips
//! and in the teaching panel (each parameter's formula and meaning is its descriptor's help,
//! `plan::params::PLANNER_PARAMETERS`).

use crate::plan::params::Switch;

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
