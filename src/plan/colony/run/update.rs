//! The pheromone update of an iteration: the deposits (eq. 2, the obstacle-aware factor and
//! the diffusion kernel), evaporation (eq. 3), the best/worst update, the MAX–MIN bounds, and
//! with the local update the weights its deposits reach.

use super::edges::{edge_weight, path_edges};
use super::{ColonyRun, UpdatePhases};
use crate::plan::colony::ant::AntPath;
use crate::plan::colony::formulas::{
    best_worst_amount, deposit_amount, elitist_amount, evaporate, gain_at, tau_power,
};

impl ColonyRun<'_, '_> {
    /// Sets every deposit of the iteration to zero.
    pub(super) fn clear_deposits(&mut self) {
        self.deposit.fill(0.0);
        if let Some(edges) = &mut self.edges {
            edges.deposit.fill(0.0);
        }
    }

    /// Adds the deposit of `ant` (eq. 2, with the obstacle-aware factor and the diffusion
    /// kernel): on the cells of its path, or with edge pheromone on the moves of its path
    /// (a cell's share on the move into it) and, for diffusion, on every move into a cell the
    /// kernel reaches.
    pub(super) fn deposit_ant(&mut self, ant: AntPath, mut phases: Option<&mut UpdatePhases>) {
        let colony = self.colony;
        let params = &colony.params;
        let share = deposit_amount(params.q, ant.length, 0, 0.0, false);
        let cells = &self.ant_cells[ant.begin..ant.end];
        let Some(edges) = &mut self.edges else {
            for &cell in cells {
                let cell = cell as usize;
                let amount = share * colony.deposit_factor[cell];
                self.deposit[cell] += amount;
                if let Some(phases) = phases.as_deref_mut() {
                    phases.own[cell] += amount;
                }
                if let Some(kernel) = &colony.kernel {
                    for entry in kernel.of_index(cell) {
                        let target = entry.target as usize;
                        self.deposit[target] += amount * entry.weight;
                        if let Some(phases) = phases.as_deref_mut() {
                            phases.diffused[target] += amount * entry.weight;
                        }
                    }
                }
            }
            return;
        };
        for pair in cells.windows(2) {
            let (from, to) = (pair[0] as usize, pair[1] as usize);
            let amount = share * colony.deposit_factor[to];
            if let Some(direction) = colony.graph.direction_to(from, to) {
                edges.deposit[8 * from + direction] += amount;
            }
            if let Some(phases) = phases.as_deref_mut() {
                phases.own[to] += amount;
            }
            if let Some(kernel) = &colony.kernel {
                for entry in kernel.of_index(to) {
                    for edge in colony.graph.in_edges(entry.target as usize) {
                        edges.deposit[edge] += amount * entry.weight;
                    }
                    if let Some(phases) = phases.as_deref_mut() {
                        phases.diffused[entry.target as usize] += amount * entry.weight;
                    }
                }
            }
        }
    }

    /// With the local update: the transition weights of everything `ant`'s deposit reached,
    /// from the pheromone plus this iteration's deposits so far.
    pub(super) fn refresh_weights(&mut self, ant: AntPath) {
        let colony = self.colony;
        let alpha = colony.params.alpha;
        let mut touched: Vec<usize> = Vec::new();
        for &cell in &self.ant_cells[ant.begin..ant.end] {
            touched.push(cell as usize);
            if let Some(kernel) = &colony.kernel {
                touched.extend(
                    kernel
                        .of_index(cell as usize)
                        .iter()
                        .map(|e| e.target as usize),
                );
            }
        }
        for cell in touched {
            match &self.edges {
                None => {
                    let tau_pow = tau_power(
                        self.tau[cell] + self.deposit[cell],
                        alpha,
                        colony.free[cell],
                    );
                    self.weights.per_cell[cell] = self.eta_pow[cell].map(|eta| tau_pow * eta);
                }
                Some(edges) => {
                    for edge in colony.graph.in_edges(cell) {
                        let tau = edges.tau[edge] + edges.deposit[edge];
                        self.weights.per_edge[edge] =
                            edge_weight(tau, alpha, edges.live[edge], &self.eta_pow[cell], edge);
                    }
                }
            }
        }
    }

    /// Deposit (with diffusion), evaporation (eq. 3) and the best/worst update; with edge
    /// pheromone all three on the moves. With `phases`, each cell's own deposits and
    /// diffused shares are also kept apart there.
    pub(super) fn update_pheromone(&mut self, k: usize, mut phases: Option<&mut UpdatePhases>) {
        let colony = self.colony;
        let params = &colony.params;
        if !params.switches.local_update {
            self.clear_deposits();
            for index in 0..self.ant_paths.len() {
                let ant = self.ant_paths[index];
                self.deposit_ant(ant, phases.as_deref_mut());
            }
        }
        if params.switches.elitist {
            self.deposit_elitist();
        }
        if let Some(edges) = &mut self.edges {
            for ((tau, &deposit), &live) in
                edges.tau.iter_mut().zip(&edges.deposit).zip(&edges.live)
            {
                if live {
                    *tau = evaporate(*tau, params.rho, deposit);
                }
            }
        } else {
            for ((tau, &deposit), &free) in self.tau.iter_mut().zip(&self.deposit).zip(&colony.free)
            {
                if free {
                    *tau = evaporate(*tau, params.rho, deposit);
                }
            }
        }
        if !params.switches.best_worst {
            return;
        }
        if let (Some(best), Some(worst)) = (self.best_ant(), self.worst_ant()) {
            let gain = gain_at(params.lambda0, params.lambda1, k, params.iterations);
            let stamp = k as u32 + 1;
            let bonus = best_worst_amount(gain, params.ants, params.q, best.length);
            let penalty = best_worst_amount(gain, params.ants, params.q, worst.length);
            match &mut self.edges {
                None => {
                    for &cell in &self.ant_cells[best.begin..best.end] {
                        self.tau[cell as usize] += bonus;
                        self.best_marks[cell as usize] = stamp;
                    }
                    for &cell in &self.ant_cells[worst.begin..worst.end] {
                        if self.best_marks[cell as usize] != stamp {
                            self.tau[cell as usize] -= penalty;
                        }
                    }
                }
                Some(edges) => {
                    let graph = &colony.graph;
                    let ant_cells = &self.ant_cells;
                    for edge in path_edges(graph, &ant_cells[best.begin..best.end]) {
                        edges.tau[edge] += bonus;
                        edges.best_marks[edge] = stamp;
                    }
                    for edge in path_edges(graph, &ant_cells[worst.begin..worst.end]) {
                        if edges.best_marks[edge] != stamp {
                            edges.tau[edge] -= penalty;
                        }
                    }
                }
            }
        }
        let floor = params.tau_min();
        self.update_live_pheromone(|tau| tau.max(floor));
    }

    /// The elitist ants' deposit, `e·Q/L_bs` on every cell (or with edge pheromone every move)
    /// of the best path so far, this iteration's ants included.
    fn deposit_elitist(&mut self) {
        let params = &self.colony.params;
        let Some((length, cells)) = &self.best else {
            return;
        };
        let amount = elitist_amount(params.q, *length);
        match &mut self.edges {
            None => {
                for &cell in cells {
                    self.deposit[cell as usize] += amount;
                }
            }
            Some(edges) => {
                for edge in path_edges(&self.colony.graph, cells) {
                    edges.deposit[edge] += amount;
                }
            }
        }
    }

    /// Sets the pheromone of every cell the ants may enter to `update` of it, and with edge
    /// pheromone that of every move into one too (the cells' own values then matter only
    /// where no move enters: the projection overwrites the others).
    pub(super) fn update_live_pheromone(&mut self, update: impl Fn(f64) -> f64) {
        for (tau, &free) in self.tau.iter_mut().zip(&self.colony.free) {
            if free {
                *tau = update(*tau);
            }
        }
        if let Some(edges) = &mut self.edges {
            for (tau, &live) in edges.tau.iter_mut().zip(&edges.live) {
                if live {
                    *tau = update(*tau);
                }
            }
        }
    }

    /// The MAX–MIN bounds (ours, after Stützle and Hoos 2000): `τ_max = (1 + λ(k))·m·Q/(ρ·L_bs)`,
    /// the level the best-so-far path would settle at if every ant took it (λ only with
    /// `best_worst`), and `τ_min = mmas_ratio·τ_max`.
    pub(super) fn apply_max_min(&mut self, k: usize) {
        let colony = self.colony;
        let params = &colony.params;
        // The best so far, this iteration's ants included.
        let Some((length, _)) = self.best else {
            return;
        };
        if length <= 0.0 || params.rho <= 0.0 {
            return;
        }
        let gain = if params.switches.best_worst {
            gain_at(params.lambda0, params.lambda1, k, params.iterations)
        } else {
            0.0
        };
        let ceiling = (1.0 + gain) * params.ants as f64 * params.q / (params.rho * length);
        let floor = params.mmas_ratio * ceiling;
        self.update_live_pheromone(|tau| tau.clamp(floor, ceiling));
    }

    /// The first ant with the shortest path this iteration.
    pub(super) fn best_ant(&self) -> Option<AntPath> {
        self.ant_paths
            .iter()
            .copied()
            .reduce(|best, ant| if ant.length < best.length { ant } else { best })
    }

    /// The first ant with the longest path this iteration.
    pub(super) fn worst_ant(&self) -> Option<AntPath> {
        self.ant_paths.iter().copied().reduce(|worst, ant| {
            if ant.length > worst.length {
                ant
            } else {
                worst
            }
        })
    }
}
