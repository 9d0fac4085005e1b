//! The compare view's statistics: every preset and ablation over many seeds against the A*
//! optimum, as a table or as the ablation chart, with the seeds, progress and cancel.

use super::ablation_chart::ablation_chart_ui;
use crate::app::studio::Studio;
use crate::plan::batch::SEEDS;
use egui_extras::{Column, TableBuilder};

/// The multi-seed statistics of every preset and ablation, as a table or as the ablation
/// chart, with progress and cancel; `complete` (a slide) draws every row without scrolling
/// and without the controls.
pub fn stats_ui(ui: &mut egui::Ui, studio: &mut Studio, complete: bool) {
    if !complete {
        stats_controls_ui(ui, studio);
    }
    stats_body_ui(ui, studio, complete);
}

/// The seeds, Run / Cancel and Table / Chart of the statistics.
fn stats_controls_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.horizontal(|ui| {
        let label = ui.label(SEEDS.label);
        let range = SEEDS.drag_range().unwrap_or(1.0..=1.0);
        ui.add(egui::DragValue::new(&mut studio.compare.stats_seeds).range(range))
            .labelled_by(label.id)
            .on_hover_text(SEEDS.tooltip());
        if studio.stats_running() {
            if ui.button("Cancel statistics").clicked() {
                studio.compare.stats = None;
            }
        } else if ui
            .button("Run statistics")
            .on_hover_text("aco, diaco, diaco+, every ablation (DIACO minus one) and classic ACO plus each of the paper's switches, on every core")
            .clicked()
        {
            studio.start_stats();
        }
        ui.selectable_value(&mut studio.compare.stats_as_chart, false, "Table");
        ui.selectable_value(&mut studio.compare.stats_as_chart, true, "Chart")
            .on_hover_text("What each switch buys: the gap to A* and the first-best and stable iterations, with their confidence intervals, DIACO minus one and ACO plus one");
    });
}

/// The table, the chart, the progress or the error of the statistics.
fn stats_body_ui(ui: &mut egui::Ui, studio: &Studio, complete: bool) {
    let iterations = studio.planner.params.iterations;
    let Some(job) = &studio.compare.stats else {
        return;
    };
    match &job.result {
        None => {
            let done = job.progress.done.load(std::sync::atomic::Ordering::Relaxed);
            let total = job
                .progress
                .total
                .load(std::sync::atomic::Ordering::Relaxed);
            ui.add(
                egui::ProgressBar::new(job.progress.fraction())
                    .text(format!("{done} / {total} runs")),
            );
        }
        Some(Err(error)) => {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        Some(Ok(rows)) if studio.compare.stats_as_chart => {
            if complete {
                ablation_chart_ui(ui, rows, iterations);
            } else {
                egui::ScrollArea::both()
                    .id_salt("ablation-chart")
                    .show(ui, |ui| ablation_chart_ui(ui, rows, iterations));
            }
        }
        Some(Ok(rows)) => {
            let spread = |s: Option<crate::plan::metrics::Spread>| {
                s.map_or_else(
                    || "—".to_owned(),
                    |s| format!("{:.0} / {:.1} / {:.0}", s.median, s.mean, s.p90),
                )
            };
            let never = iterations + 1;
            let headers: [(&str, String); 8] = [
                ("algorithm", "The preset or ablation; every row runs the panel's ants, iterations and constants on seeds 1..=N".to_owned()),
                ("success", "The share of seeds whose run found any path: at least one ant reached G in some iteration".to_owned()),
                ("optimal", "The share of seeds whose final best length equals the A* optimum".to_owned()),
                ("first best (med / mean / p90)", format!("The first iteration whose best equals the run's final best. A run that never reached G counts as {never} (K + 1), so failures are not left out")),
                ("stable (med / mean / p90)", format!("The first iteration from which every later iteration's best equals the final best: when the colony settled. {never} (K + 1) means it never settled (the last iteration missed the best) or never reached G")),
                ("best length", "The final best length over the successful seeds, mean ± standard deviation (cells; a diagonal step is √2)".to_owned()),
                ("gap %", "How much longer than the A* optimum the final best is, 100·(L − L*)/L*, mean over the successful seeds".to_owned()),
                ("ms/run", "Median wall-clock time of one run, in milliseconds".to_owned()),
            ];
            let row_height = ui.text_style_height(&egui::TextStyle::Body) + 4.0;
            egui::ScrollArea::horizontal().show(ui, |ui| {
                // The header stays put while the rows scroll under it.
                // The rows scroll within the panel's height rather than growing it over the
                // maps.
                let height = if complete {
                    f32::INFINITY
                } else {
                    (ui.available_height() - row_height).max(row_height)
                };
                let mut table = TableBuilder::new(ui)
                    .id_salt("stats-table")
                    .striped(true)
                    .auto_shrink([false, true])
                    .min_scrolled_height(0.0)
                    .max_scroll_height(height)
                    .cell_layout(egui::Layout::left_to_right(egui::Align::Center));
                for (i, _) in headers.iter().enumerate() {
                    table = table.column(if i == 0 {
                        Column::auto().at_least(140.0)
                    } else {
                        Column::auto().at_least(60.0)
                    });
                }
                table
                    .header(row_height, |mut header| {
                        for (title, help) in &headers {
                            header.col(|ui| {
                                ui.strong(*title).on_hover_text(help);
                            });
                        }
                    })
                    .body(|mut body| {
                        for (name, stats) in rows {
                            let cells = [
                                name.clone(),
                                format!("{:.0} %", 100.0 * stats.success_rate),
                                format!("{:.0} %", 100.0 * stats.optimal_rate),
                                spread(stats.first_best_iter),
                                spread(stats.stable_iter),
                                stats.best_length.map_or_else(
                                    || "—".to_owned(),
                                    |l| format!("{:.3} ± {:.3}", l.mean, l.std),
                                ),
                                stats
                                    .gap_pct_mean
                                    .map_or_else(|| "—".to_owned(), |g| format!("{g:.2}")),
                                format!("{:.1}", stats.elapsed_ms_median),
                            ];
                            body.row(row_height, |mut row| {
                                for text in cells {
                                    row.col(|ui| {
                                        ui.label(text);
                                    });
                                }
                            });
                        }
                    });
            });
        }
    }
}
