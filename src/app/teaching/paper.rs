//! The paper's experiment of §5.1 as the app opens it (File ▸ Examples ▸ "Paper §5.1"), and
//! the figures its text gives (Figure 9, §5.2), for the card beside the convergence plot.

/// ACO's first iteration with the shortest path (§5.1).
pub const ACO_FIRST_BEST: usize = 211;
/// The iteration where ACO "entirely converges" (§5.1).
pub const ACO_STABLE: usize = 428;
/// DIACO's first best, where it also fully converges (§5.1).
pub const DIACO_FIRST_BEST: usize = 40;
/// The body's turn of one steering cycle, in degrees (§5.2).
pub const STEERING_PER_CYCLE_DEG: f64 = 22.5;
/// The turn of four cycles in the paper's Adams simulation, in degrees of 90 (§5.2).
pub const ADAMS_TURN_DEG: f64 = 83.8;
/// The iterations of the example: enough for ACO to reach the paper's 428.
pub const PAPER_ITERATIONS: usize = 500;
/// The menu label of the example.
pub const PAPER_EXAMPLE_LABEL: &str = "Paper §5.1 (ACO vs DIACO, K = 500)";
/// The shipped map the example uses: the paper's own map is not in our copy of it (its size
/// is missing), so the map of its reference [25], Liu 2017, with start and goal in its
/// corners as in the paper.
pub const PAPER_MAP_LABEL: &str = "Liu 2017 (20×20)";
