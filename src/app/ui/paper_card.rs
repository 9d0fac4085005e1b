//! The card of the paper's §5.1 experiment beside the compare view's convergence plot: the
//! paper's figures (ACO's first best at iteration 211 and full convergence at 428, DIACO's
//! at 40; the steering gait's 22.5° per cycle and Adams' 83.8° of 90°) next to ours for the
//! seed shown, and which map we use, since the paper's own map is not in our copy of it.

use crate::app::studio::Studio;
use crate::app::teaching::paper::{self, PAPER_ITERATIONS};
use crate::gait::GaitParams;
use crate::plan::metrics::RunMetrics;

/// An iteration metric as the card writes it: the iteration, or why there is none yet.
fn iteration_text(value: Option<usize>, iterations: usize, finished: bool) -> String {
    match (value, finished) {
        (Some(k), true) => k.to_string(),
        (None, true) => format!("none in {iterations}"),
        (_, false) => "running…".to_owned(),
    }
}

/// Draws the card: the paper's figures beside ours (the shown comparison's seed, against the
/// A* `optimum`), the steering figures, and the map and settings we use.
pub fn paper_card_ui(ui: &mut egui::Ui, studio: &Studio, optimum: Option<f64>) {
    let Some(comparison) = &studio.compare.current else {
        return;
    };
    let params = &comparison.basis.params;
    ui.strong("The paper's §5.1, beside ours");
    let ours: Vec<(String, Option<RunMetrics>)> = comparison
        .names
        .iter()
        .zip(&comparison.sessions)
        .map(|(name, session)| {
            let metrics = session
                .result
                .as_ref()
                .map(|result| RunMetrics::of(&result.history, optimum));
            (name.clone(), metrics)
        })
        .collect();
    let k = params.iterations;
    egui::Grid::new("paper-card-grid")
        .striped(true)
        .num_columns(3)
        .show(ui, |ui| {
            ui.label("");
            ui.strong("paper");
            ui.strong(format!("ours, seed {}", comparison.basis.seed));
            ui.end_row();
            let figures = [
                ("aco", paper::ACO_FIRST_BEST, paper::ACO_STABLE),
                ("diaco", paper::DIACO_FIRST_BEST, paper::DIACO_FIRST_BEST),
            ];
            for (name, first, stable) in figures {
                let metrics = ours.iter().find(|(n, _)| n == name);
                let finished = metrics.is_some_and(|(_, m)| m.is_some());
                let metrics = metrics.and_then(|(_, m)| *m);
                ui.label(format!("{name} first best"));
                ui.label(first.to_string());
                ui.label(iteration_text(
                    metrics.and_then(|m| m.first_best_iter),
                    k,
                    finished,
                ));
                ui.end_row();
                ui.label(format!("{name} converged"));
                ui.label(stable.to_string());
                ui.label(iteration_text(
                    metrics.and_then(|m| m.stable_iter),
                    k,
                    finished,
                ));
                ui.end_row();
            }
            let per_cycle = GaitParams::default().max_turn_deg;
            ui.label("steering per cycle");
            ui.label(format!("{}°", paper::STEERING_PER_CYCLE_DEG));
            ui.label(format!("{per_cycle}° (θ_max)"));
            ui.end_row();
            ui.label("four cycles");
            ui.label(format!("{}° of 90° (Adams)", paper::ADAMS_TURN_DEG));
            ui.label("Robot tab: Simulate");
            ui.end_row();
        });
    ui.add_space(4.0);
    ui.label(format!(
        "The paper's own map is not in our copy of it (its size is missing), nor its ants: we use {} ({}×{}), the map of its reference [25], start top-left {} and goal bottom-right {}, m = {} ants, K = {k} iterations (at least {PAPER_ITERATIONS}, so ACO's 428 can be reached).",
        comparison.basis.map.name(),
        comparison.basis.map.width(),
        comparison.basis.map.height(),
        comparison.basis.map.start(),
        comparison.basis.map.goal(),
        params.ants,
    ));
    ui.label("A run that never settled has no \"converged\" iteration. The ablation chart (Statistics) shows the same metrics over many seeds, with confidence intervals.");
}
