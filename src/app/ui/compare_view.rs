//! The compare / teach view: ACO and DIACO on the same map and seed, side by side, one shared
//! timeline, both convergence curves on one plot, and what each DIACO improvement does.

use super::map_view::MapCanvas;
use super::plot::{Curve, PlotStyle, convergence_plot_ui};
use super::scene::session_scene;
use crate::app::studio::Studio;
use crate::app::teaching::switch_text;
use crate::plan::params::Switch;
use crate::render::raster::short_number;

/// The two map canvases of the compare view.
#[derive(Default)]
pub struct CompareCanvases {
    /// ACO's canvas.
    pub aco: MapCanvas,
    /// DIACO's canvas.
    pub diaco: MapCanvas,
}

/// The teaching panel: each improvement with its formula and a switch to turn it off.
pub fn teaching_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("What DIACO changes");
    ui.label("Each switch is one improvement over classic ACO. Turn one off and press Compare to see what it buys on this map and seed.");
    for switch in Switch::ALL {
        let mut on = studio.planner.params.switches.get(switch);
        ui.collapsing(switch.name(), |ui| {
            ui.label(switch_text(switch));
        });
        if ui
            .checkbox(&mut on, format!("use {}", switch.name()))
            .changed()
        {
            studio.planner.params.switches.set(switch, on);
        }
    }
}

/// The compare view.
pub fn compare_view_ui(ui: &mut egui::Ui, studio: &mut Studio, canvases: &mut CompareCanvases) {
    ui.horizontal(|ui| {
        if ui
            .button("Compare")
            .on_hover_text(
                "Run ACO and DIACO (the panel's switches) with the same seed, ants and iterations",
            )
            .clicked()
        {
            studio.start_compare();
        }
        if studio.compare_is_stale() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "The map changed since this comparison.",
            );
        }
    });
    let optimum = studio.optimal_path().map(|p| p.length);
    let Some(sessions) = &studio.compare.sessions else {
        ui.label("Press Compare to run both planners side by side.");
        return;
    };
    let shown = studio.timeline.current(studio.frames_available());
    let height = (ui.available_height() * 0.6).max(120.0);
    let width = (ui.available_width() / 2.0 - 8.0).max(120.0);
    let map = studio.doc.map();
    ui.horizontal(|ui| {
        for (session, canvas, name) in [
            (&sessions[0], &mut canvases.aco, "ACO"),
            (&sessions[1], &mut canvases.diaco, "DIACO"),
        ] {
            ui.vertical(|ui| {
                let frame = shown.and_then(|k| session.frames.get(k - 1));
                let best = frame
                    .and_then(|f| f.record.best_so_far)
                    .map_or_else(|| "—".to_owned(), short_number);
                ui.label(format!("{name}: best so far {best}"));
                let scene = session_scene(map, session, frame, &studio.layers, None, None);
                let (response, painter) =
                    ui.allocate_painter(egui::vec2(width, height), egui::Sense::hover());
                response.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Canvas, true, format!("{name} map"))
                });
                if canvas.cell_px <= 0.0 {
                    canvas.fit(response.rect.size(), map.width(), map.height());
                }
                canvas.paint(
                    ui,
                    &painter.with_clip_rect(response.rect),
                    response.rect,
                    &scene,
                );
            });
        }
    });
    let curves = [
        Curve {
            name: "ACO",
            session: &sessions[0],
        },
        Curve {
            name: "DIACO",
            session: &sessions[1],
        },
    ];
    let plot_height = (ui.available_height() * 0.45).max(100.0);
    ui.allocate_ui(egui::vec2(ui.available_width(), plot_height), |ui| {
        convergence_plot_ui(
            ui,
            "compare-convergence",
            &curves,
            optimum,
            shown,
            PlotStyle::BestSoFar,
        );
    });
    stats_ui(ui, studio);
}

/// The multi-seed statistics table of every preset and ablation, with progress and cancel.
pub fn stats_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.horizontal(|ui| {
        let label = ui.label("Seeds");
        ui.add(egui::DragValue::new(&mut studio.compare.stats_seeds).range(1..=1000))
            .labelled_by(label.id)
            .on_hover_text("Each algorithm runs on seeds 1..=N with the panel's ants, iterations and constants");
        if studio.stats_running() {
            if ui.button("Cancel statistics").clicked() {
                studio.compare.stats = None;
            }
        } else if ui
            .button("Run statistics")
            .on_hover_text("aco, diaco, diaco+ and the six ablations, on every core")
            .clicked()
        {
            studio.start_stats();
        }
    });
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
        Some(Ok(rows)) => {
            let spread = |s: Option<crate::plan::metrics::Spread>| {
                s.map_or_else(
                    || "—".to_owned(),
                    |s| format!("{:.0} / {:.1} / {:.0}", s.median, s.mean, s.p90),
                )
            };
            egui::ScrollArea::both().show(ui, |ui| {
                egui::Grid::new("stats-table").striped(true).show(ui, |ui| {
                    for header in [
                        "algorithm",
                        "success",
                        "optimal",
                        "first best (med / mean / p90)",
                        "stable (med / mean / p90)",
                        "best length",
                        "gap %",
                        "ms/run",
                    ] {
                        ui.strong(header);
                    }
                    ui.end_row();
                    for (name, stats) in rows {
                        ui.label(name);
                        ui.label(format!("{:.0} %", 100.0 * stats.success_rate));
                        ui.label(format!("{:.0} %", 100.0 * stats.optimal_rate));
                        ui.label(spread(stats.first_best_iter));
                        ui.label(spread(stats.stable_iter));
                        ui.label(stats.best_length.map_or_else(
                            || "—".to_owned(),
                            |l| format!("{:.3} ± {:.3}", l.mean, l.std),
                        ));
                        ui.label(
                            stats
                                .gap_pct_mean
                                .map_or_else(|| "—".to_owned(), |g| format!("{g:.2}")),
                        );
                        ui.label(format!("{:.1}", stats.elapsed_ms_median));
                        ui.end_row();
                    }
                });
            });
        }
    }
}
