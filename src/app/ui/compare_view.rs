//! The compare / teach view: ACO and DIACO on the same map and seed, side by side, one shared
//! timeline, both convergence curves on one plot, and what each DIACO improvement does.

use super::map_view::MapCanvas;
use super::plot::{Curve, PlotStyle, convergence_plot_ui};
use super::scene::{SceneCache, SceneKey, session_scene, session_scene_in_range};
use crate::app::planning::teaching::switch_text;
use crate::app::studio::Studio;
use crate::plan::params::Switch;
use crate::render::colormap::{Scale, ValueRange};
use crate::render::raster::short_number;
use egui_extras::{Column, TableBuilder};

/// The two map canvases of the compare view.
#[derive(Default)]
pub struct CompareCanvases {
    /// ACO's canvas.
    pub aco: MapCanvas,
    /// DIACO's canvas.
    pub diaco: MapCanvas,
    /// The two panes' last scenes, each on its own colour scale.
    own_scale: [SceneCache; 2],
    /// The two panes' last scenes on the shared colour scale.
    shared_scale: [SceneCache; 2],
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

/// The compare view: the Compare button, then the statistics table (bottom) and the shared
/// convergence plot (above it) in resizable panels, and the two maps in the rest.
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
        ui.checkbox(&mut studio.compare.shared_scale, "One colour scale")
            .on_hover_text(
                "Draw both heat maps on one value range, so equal colours mean equal values",
            );
        if studio.compare_is_stale() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "The map or the settings changed since this comparison: Compare (Space) runs anew.",
            );
        }
    });
    // First sizes: a fifth of the height for the table, a third of the rest for the plot.
    let full_height = ui.available_height();
    egui::Panel::bottom("compare-stats")
        .resizable(true)
        .default_size((full_height * 0.2).max(80.0))
        .min_size(80.0)
        .show(ui, |ui| stats_ui(ui, studio));
    let optimum = studio.optimal_cost();
    let Some(sessions) = &studio.compare.sessions else {
        ui.label("Press Compare (or Space) to run both planners side by side.");
        return;
    };
    let shown = studio.timeline.current(studio.snapshots_available());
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
    egui::Panel::bottom("compare-plot")
        .resizable(true)
        .default_size((full_height * 0.3).max(120.0))
        .min_size(100.0)
        .show(ui, |ui| {
            convergence_plot_ui(
                ui,
                "compare-convergence",
                &curves,
                optimum,
                shown,
                PlotStyle::BestSoFar,
                studio.doc.map().has_costs(),
            );
        });
    let map = studio.doc.map();
    let frames = sessions
        .each_ref()
        .map(|session| shown.and_then(|k| session.snapshots.get(k - 1)));
    let mut scenes = [0, 1].map(|i| {
        let key = SceneKey::new(studio, Some(&sessions[i]), frames[i], None, None);
        canvases.own_scale[i].get(key, || {
            session_scene(map, &sessions[i], frames[i], &studio.layers, None, None)
        })
    });
    if studio.compare.shared_scale
        && let Some(shared) = shared_colour_scale(&scenes)
    {
        scenes = [0, 1].map(|i| {
            let key = SceneKey::new(studio, Some(&sessions[i]), frames[i], None, Some(shared));
            canvases.shared_scale[i].get(key, || {
                session_scene_in_range(map, &sessions[i], frames[i], &studio.layers, shared)
            })
        });
    }
    let height = (ui.available_height() - 24.0).max(80.0);
    let width = (ui.available_width() / 2.0 - 8.0).max(120.0);
    ui.horizontal(|ui| {
        for ((frame, canvas), (name, scene)) in frames
            .iter()
            .zip([&mut canvases.aco, &mut canvases.diaco])
            .zip(["ACO", "DIACO"].into_iter().zip(&scenes))
        {
            ui.vertical(|ui| {
                let best = frame
                    .and_then(|f| f.record.best_so_far)
                    .map_or_else(|| "—".to_owned(), short_number);
                let range = scene.legend.as_ref().map_or_else(String::new, |l| {
                    format!(
                        " · {} {} … {}",
                        l.label,
                        short_number(l.range.min),
                        short_number(l.range.max)
                    )
                });
                ui.label(format!("{name}: best so far {best}{range}"));
                let (response, painter) =
                    ui.allocate_painter(egui::vec2(width, height), egui::Sense::hover());
                response.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Canvas, true, format!("{name} map"))
                });
                if canvas.cell_px <= 0.0 || canvas.last_rect.size() != response.rect.size() {
                    canvas.fit(response.rect.size(), map.width(), map.height());
                }
                canvas.paint(
                    ui,
                    &painter.with_clip_rect(response.rect),
                    response.rect,
                    scene,
                );
            });
        }
    });
}

/// The bottom of the shared log colour scale, as a fraction of its top (four decades).
const SHARED_LOG_FLOOR: f64 = 1e-4;

/// The union of both heat maps' value ranges (on a log scale, at most the four decades below
/// the larger maximum), for drawing both on one scale.
fn shared_colour_scale(
    scenes: &[std::sync::Arc<crate::render::layers::MapScene>; 2],
) -> Option<ValueRange> {
    let ranges = scenes
        .each_ref()
        .map(|s| s.legend.as_ref().map(|l| l.range));
    let mut shared = ranges[0].zip(ranges[1]).map(|(a, b)| a.union(&b))?;
    if shared.scale == Scale::Log {
        // Evaporation leaves values dozens of decades small; over such a range every cell
        // that matters looks the same. The shared log scale spans the decades below the top.
        shared.min = shared.min.max(shared.max * SHARED_LOG_FLOOR);
    }
    Some(shared)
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
            let headers = [
                "algorithm",
                "success",
                "optimal",
                "first best (med / mean / p90)",
                "stable (med / mean / p90)",
                "best length",
                "gap %",
                "ms/run",
            ];
            let row_height = ui.text_style_height(&egui::TextStyle::Body) + 4.0;
            egui::ScrollArea::horizontal().show(ui, |ui| {
                // The header stays put while the rows scroll under it.
                let mut table = TableBuilder::new(ui)
                    .id_salt("stats-table")
                    .striped(true)
                    .auto_shrink([false, true])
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
                        for title in headers {
                            header.col(|ui| {
                                ui.strong(title);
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
