//! The teaching text of the app: each DIACO improvement in a few sentences, shown as tooltips
//! and in the teaching panel (each parameter's formula and meaning is its descriptor's help,
//! `plan::params::PLANNER_PARAMETERS`).

use crate::plan::params::Switch;

/// The switch's name as the panels show it: our switches (not in the paper) marked "(ours)",
/// the variants other colonies have "(peers)", the literal eq. 2 "(eq. 2)".
pub fn switch_label(switch: Switch) -> String {
    if Switch::PAPER.contains(&switch) {
        switch.name().to_owned()
    } else if switch == Switch::LocalUpdate {
        format!("{} (eq. 2)", switch.name())
    } else if Switch::VARIANTS.contains(&switch) {
        format!("{} (peers)", switch.name())
    } else {
        format!("{} (ours)", switch.name())
    }
}

/// A few sentences on what a switch changes, with its formula.
pub fn switch_text(switch: Switch) -> &'static str {
    match switch {
        Switch::Init => {
            "Non-uniform initial pheromone (paper §3.1, eq. 4):\nτ_j(0) = τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG).\nOn Liu 2017 the distance factor d_SG/(d_Sj + d_jG) spans only 0.71–1 and the obstacle factor N_exit/8 0.125–1, so the τ(0) picture mostly shows the obstacles. On its own it does little for classic ACO (gap to A* 29.3 % against 30.0 %, 20 seeds): ACO does not wander for want of a start, it wanders because η = 1/d_ij ignores the goal — see `heuristic`."
        }
        Switch::Heuristic => {
            "Goal-aware heuristic (paper §3.1, eq. 5). The classic η = 1/d_ij only prefers short steps, and with β = 7 a diagonal step is (1/√2)^7 ≈ 0.088 times, about 11× less, likely than a straight one: classic ACO's best paths are staircases (on Liu 2017 over seeds 1–20 its best is 38.00 = 19 + 19 straight steps at the shortest, 39.49 on average; the run on screen shows its own). DIACO's η also looks at the goal:\nη_ij = 1 / (ω1·d_ij + ω2·d_jG).\nOn its own it cuts classic ACO's gap to A* from 30.0 % to 7.9 % (Liu 2017, 20 seeds)."
        }
        Switch::BetaDecay => {
            "Decreasing heuristic factor (paper §3.1, eq. 6). Early on the heuristic leads; later the pheromone the colony has learnt does:\nβ(k) = β0 · (1 − ξ·k/K)."
        }
        Switch::Deposit => {
            "Obstacle-aware deposit (paper §3.1, eq. 7). Cells with many obstacle neighbours get less pheromone, pulling paths off walls and corners:\nΔτ_j = (Q/L_k) · (1 − μ·n_obs(j)/8).\nThe paper's deposit (eq. 2) is a local update made while walking, so later ants of the same iteration already smell it; ours collects every deposit and applies it once per iteration, with eq. 3 (SPEC §2)."
        }
        Switch::BestWorst => {
            "Best/worst update with a growing gain (paper §3.1, eq. 8). After evaporation the iteration's best path is rewarded and its worst path punished, more and more as the run goes on:\nλ(k) = λ0 + (λ1 − λ0)·k/(K−1), then τ ≥ τ_min.\nOur tuned DIACO uses λ0 = 0.5 → λ1 = 10 (the SPEC's 0.1 → 1.0): close to elitist, τ on the best path reaches about 60. Of the paper's six it is the one that lets classic ACO settle: compare the stable column of aco+best-worst with aco's in the statistics table."
        }
        Switch::Diffusion => {
            "Pheromone diffusion guided by a potential field (paper §3.2, eqs. 9–18). What an ant leaves at a cell also spreads into a fan of cells toward the goal (eqs. 9–11), split along the attractive/repulsive force (eqs. 12–15; the combined rule is eq. 16, the trigger threshold eq. 18), so neighbouring good cells learn too. View ▸ Diffusion fan of the hovered cell draws it. In our reading deposits, and so diffusion, act once per iteration after every ant has walked: the paper's reason (“the next ant can quickly get the pheromone”) cannot act within an iteration. On its own it makes classic ACO worse (gap 38.7 % against 30.0 %): it spreads the deposits of bad paths too."
        }
        Switch::Straighten => {
            "Path straightening (ours, after Liu 2017; not in the paper). Before depositing, each ant's path is shortened by jumping to the furthest later cell that is a legal neighbour."
        }
        Switch::Backtrack => {
            "Backtracking (ours; not in the paper). An ant in a dead end steps back and marks the cell dead instead of dying, so fewer ants are lost in traps."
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
        Switch::LoopErase => {
            "Loop erasing (a peer's: vss2sn's grid ACO). No taboo list: an ant may step onto any legal neighbour, and when it steps back onto its own path the loop since that cell is cut out. Its ants never die in a dead end (they walk back out), but a lost one wanders until its step limit."
        }
        Switch::LocalUpdate => {
            "Local update (the paper's eq. 2 read literally). Each ant lays Δτ_j = Q/L_k as soon as it arrives, so the later ants of the same iteration already smell it; evaporation (eq. 3) still acts once per iteration on the pheromone it began with. What it costs: the ants of an iteration walk one after another, so large maps lose their parallel ants."
        }
        Switch::EdgePheromone => {
            "Edge pheromone (a peer's: ros_motion_planning's ACO). Pheromone lies on the moves i → j (eight per cell) instead of on the cells: eq. 1 reads τ_ij, the deposit goes on the moves of the path, and a cell's τ on the heat map is the most any move into it carries. Diffusion spreads onto every move into a cell it reaches."
        }
    }
}
