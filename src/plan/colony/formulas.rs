//! The formulas of classic ACO (SPEC §2) and DIACO (SPEC §3), one pure function each: what the
//! colony computes per cell and per iteration, written so each can be tested against the paper.

use crate::plan::params::HeuristicKind;

/// Initial pheromone of a free cell j. Classic ACO: `τ0`. With the `init` switch (SPEC §3.1):
/// `τ0 · (N_exit(j)/8) · d_SG / (d_Sj + d_jG)` — more near the straight segment S–G and away
/// from obstacles. Where `d_Sj + d_jG` is 0 (start = goal = j) the distance factor is 1; where
/// it is not finite (obstacle-aware distances on a map whose start cannot reach its goal) it
/// is 0.
pub fn initial_pheromone(
    tau0: f64,
    n_exit: u8,
    d_sj: f64,
    d_jg: f64,
    d_sg: f64,
    init: bool,
) -> f64 {
    if !init {
        return tau0;
    }
    let detour = d_sj + d_jg;
    let closeness = if detour > 0.0 { d_sg / detour } else { 1.0 };
    let closeness = if closeness.is_finite() {
        closeness
    } else {
        0.0
    };
    tau0 * (f64::from(n_exit) / 8.0) * closeness
}

/// The heuristic `η_ij` for a step of length `d_ij` onto a cell at distance `d_jg` from the
/// goal: `1/d_ij` (step), `1/d_jG` (goal; infinite at the goal) or `1/(ω1·d_ij + ω2·d_jG)`
/// (DIACO's weighted heuristic, SPEC §3.2).
pub fn heuristic(kind: HeuristicKind, d_ij: f64, d_jg: f64, omega1: f64, omega2: f64) -> f64 {
    match kind {
        HeuristicKind::Step => 1.0 / d_ij,
        HeuristicKind::Goal => 1.0 / d_jg,
        HeuristicKind::Weighted => 1.0 / (omega1 * d_ij + omega2 * d_jg),
    }
}

/// The heuristic factor at iteration `k` (from 0) of `iterations`: `β0` for classic ACO, or
/// with `beta_decay` (SPEC §3.3) `β(k) = β0 · (1 − ξ·k/K)`.
pub fn beta_at(beta0: f64, xi: f64, k: usize, iterations: usize, decay: bool) -> f64 {
    if decay {
        beta0 * (1.0 - xi * k as f64 / iterations as f64)
    } else {
        beta0
    }
}

/// What an ant whose path has length `length` leaves on a cell with `n_obs` obstacle
/// neighbours: `Q/L` (eq. 2), or with the `deposit` switch (SPEC §3.4)
/// `(Q/L) · (1 − μ·n_obs/8)`. A zero-length path (start = goal) leaves nothing.
pub fn deposit_amount(q: f64, length: f64, n_obs: u8, mu: f64, obstacle_aware: bool) -> f64 {
    if length <= 0.0 {
        return 0.0;
    }
    let share = q / length;
    if obstacle_aware {
        share * (1.0 - mu * f64::from(n_obs) / 8.0)
    } else {
        share
    }
}

/// The best/worst gain at iteration `k` (from 0): `λ(k) = λ0 + (λ1 − λ0)·k/(K − 1)`
/// (SPEC §3.5); `λ0` when the run has one iteration.
pub fn gain_at(lambda0: f64, lambda1: f64, k: usize, iterations: usize) -> f64 {
    if iterations <= 1 {
        return lambda0;
    }
    lambda0 + (lambda1 - lambda0) * k as f64 / (iterations - 1) as f64
}

/// The best/worst adjustment `λ(k)·m·Q/L` (SPEC §3.5): added on the iteration's best path,
/// subtracted on its worst path (off the best one). Zero for a zero-length path.
pub fn best_worst_amount(gain: f64, ants: usize, q: f64, length: f64) -> f64 {
    if length <= 0.0 {
        return 0.0;
    }
    gain * ants as f64 * q / length
}

/// How many elitist ants walk the best path so far with the `elitist` switch: Dorigo,
/// Maniezzo & Colorni (1996) used e = 5 on their 30-city problem.
pub const ELITIST_ANTS: f64 = 5.0;

/// What the elitist ants leave on each cell (or move) of the best path so far, of length
/// `best_length`: `e·Q/L_bs`. Zero for a zero-length path.
pub fn elitist_amount(q: f64, best_length: f64) -> f64 {
    if best_length <= 0.0 {
        return 0.0;
    }
    ELITIST_ANTS * q / best_length
}

/// The global update of eq. 3: `τ ← (1 − ρ)·τ + Δτ`.
pub fn evaporate(tau: f64, rho: f64, deposit: f64) -> f64 {
    (1.0 - rho) * tau + deposit
}

/// `τ^α` of a cell as the transition weights use it: 0 on a cell the ants may not enter
/// (`free` false), `τ` itself at α = 1 (no `powf`, the same bits).
pub fn tau_power(tau: f64, alpha: f64, free: bool) -> f64 {
    match (free, alpha == 1.0) {
        (false, _) => 0.0,
        (true, true) => tau,
        (true, false) => tau.powf(alpha),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQRT_2: f64 = std::f64::consts::SQRT_2;

    #[test]
    fn initial_pheromone_formula() {
        assert_eq!(initial_pheromone(1.0, 3, 2.0, 5.0, 6.0, false), 1.0);
        // τ0 · (6/8) · 6/(2 + 5)
        let tau = initial_pheromone(2.0, 6, 2.0, 5.0, 6.0, true);
        assert!((tau - 2.0 * 0.75 * 6.0 / 7.0).abs() < 1e-15);
        // On the segment S–G with no obstacle around: τ0.
        assert_eq!(initial_pheromone(1.0, 8, 3.0, 4.0, 7.0, true), 1.0);
        assert_eq!(initial_pheromone(1.0, 8, 0.0, 0.0, 0.0, true), 1.0);
    }

    #[test]
    fn elitist_ants_leave_e_times_an_ants_share_on_the_best_path() {
        assert_eq!(elitist_amount(2.0, 40.0), 5.0 * 2.0 / 40.0);
        assert_eq!(
            elitist_amount(1.0, 30.0),
            ELITIST_ANTS * deposit_amount(1.0, 30.0, 0, 0.0, false)
        );
        assert_eq!(elitist_amount(1.0, 0.0), 0.0);
    }

    #[test]
    fn heuristic_formulas() {
        assert_eq!(heuristic(HeuristicKind::Step, 2.0, 9.0, 1.0, 1.0), 0.5);
        assert_eq!(heuristic(HeuristicKind::Goal, 2.0, 4.0, 1.0, 1.0), 0.25);
        let eta = heuristic(HeuristicKind::Weighted, SQRT_2, 3.0, 2.0, 0.5);
        assert!((eta - 1.0 / (2.0 * SQRT_2 + 1.5)).abs() < 1e-15);
        assert!(heuristic(HeuristicKind::Weighted, 1.0, 0.0, 1.0, 1.0).is_finite());
    }

    #[test]
    fn beta_decays_linearly_to_half() {
        assert_eq!(beta_at(7.0, 0.5, 0, 200, true), 7.0);
        assert_eq!(beta_at(7.0, 0.5, 100, 200, true), 5.25);
        assert!(
            (beta_at(7.0, 0.5, 199, 200, true) - 7.0 * (1.0 - 0.5 * 199.0 / 200.0)).abs() < 1e-15
        );
        assert_eq!(beta_at(7.0, 0.5, 150, 200, false), 7.0);
    }

    #[test]
    fn deposit_formulas() {
        assert_eq!(deposit_amount(1.0, 4.0, 3, 0.5, false), 0.25);
        assert_eq!(deposit_amount(1.0, 4.0, 4, 0.5, true), 0.25 * 0.75);
        assert_eq!(deposit_amount(2.0, 4.0, 0, 0.5, true), 0.5);
        assert_eq!(deposit_amount(1.0, 0.0, 0, 0.5, true), 0.0);
    }

    #[test]
    fn gain_grows_from_lambda0_to_lambda1() {
        assert_eq!(gain_at(0.1, 1.0, 0, 200), 0.1);
        assert_eq!(gain_at(0.1, 1.0, 199, 200), 1.0);
        assert!((gain_at(0.1, 1.0, 99, 199) - 0.55).abs() < 1e-15);
        assert_eq!(gain_at(0.1, 1.0, 0, 1), 0.1);
        assert_eq!(best_worst_amount(0.5, 50, 1.0, 25.0), 1.0);
    }

    #[test]
    fn evaporation_formula() {
        assert_eq!(evaporate(2.0, 0.3, 0.5), 0.7 * 2.0 + 0.5);
        assert_eq!(evaporate(2.0, 1.0, 0.0), 0.0);
    }
}
