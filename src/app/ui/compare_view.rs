//! The compare / teach view: any two configurations (presets, ablations, switch sets, the
//! MATLAB-style baseline) on the same map and seed, side by side on one colour scale with its
//! legend, one shared timeline, both convergence curves (best so far and mean) and the ants
//! that arrived on one plot, earlier comparisons kept in a list, and what each DIACO
//! improvement does.

use super::ant_view::{ant_overlay, ant_view_ui, colony_overlay};
use super::cell_probe::cell_probe_ui;
use super::compare_stats::stats_ui;
use super::legend::{colour_legend_ui, path_key_ui};
use super::map_scene::{
    Overlays, PheromoneShown, SceneCache, SceneKey, session_scene, session_scene_in_range,
};
use super::map_view::MapCanvas;
use super::paper_card::paper_card_ui;
use super::plot::{
    CONVERGENCE_MIN_HEIGHT, Curve, PlotStyle, arrivals_plot_ui, convergence_plot_ui,
};
use super::slide_parts::{SlidePart, SlideRegions};
use super::status::cell_readout;
use crate::app::commands::{Command, with_keys};
use crate::app::studio::Studio;
use crate::app::teaching::ant_replay::{AntMode, update_stage_at};
use crate::app::teaching::switch_labels::switch_label;
use crate::app::teaching::{Comparison, LowerView, PaneConfig};
use crate::map::Cell;
use crate::plan::params::{ALGORITHM_NAMES, HeuristicKind, Switch};
use crate::render::colormap::{Scale, ValueRange};
use crate::render::layers::FieldLayer;
use crate::render::raster::short_number;

/// The two map canvases of the compare view.
#[derive(Default)]
pub struct CompareCanvases {
    /// The left and the right pane's canvas.
    pub panes: [MapCanvas; 2],
    /// The cell under the pointer in either pane (both panes read it out).
    hovered: Option<Cell>,
    /// The two panes' last scenes, each on its own colour scale.
    own_scale: [SceneCache; 2],
    /// The two panes' last scenes on the shared colour scale.
    shared_scale: [SceneCache; 2],
    /// Where the maps, the plots and the statistics were drawn last (for slides).
    pub regions: SlideRegions,
    /// The part of the view the user asked to export as a slide.
    pub wanted_slide: Option<SlidePart>,
    /// A colour range both panes use instead of the shared scale of the shown iteration: the
    /// range of all iterations, while an animation is drawn, so a colour means the same τ in
    /// every frame.
    pub fixed_scale: Option<ValueRange>,
}

/// The least height of the plot of the ants that arrived, in points (axes included).
const ARRIVALS_PLOT_MIN_HEIGHT: f32 = 70.0;

/// What the panes are called in labels and tooltips.
const SIDES: [&str; 2] = ["Left", "Right"];

/// The teaching panel: each improvement with its formula and a switch (the right pane's) to
/// turn it off.
pub fn teaching_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("What DIACO changes");
    ui.label("Each switch is one improvement over classic ACO. The boxes are the right pane's switches: turn one off and press Compare to see what it buys on this map and seed.");
    for switch in Switch::ALL {
        let pane = &mut studio.compare.panes[1];
        let mut on = pane.switches.get(switch);
        ui.collapsing(switch_label(switch), |ui| {
            ui.label(switch.teaching());
        });
        if ui
            .checkbox(&mut on, format!("use {}", switch.name()))
            .changed()
        {
            pane.switches.set(switch, on);
        }
    }
}

/// The selector of what a pane runs: any preset or ablation by name, the MATLAB-style
/// baseline, and every switch and classic ACO's heuristic one by one.
fn pane_config_ui(ui: &mut egui::Ui, side: usize, config: &mut PaneConfig) {
    let label = ui.label(format!("{}:", SIDES[side]));
    egui::ComboBox::from_id_salt(("pane-config", side))
        .selected_text(config.name())
        .show_ui(ui, |ui| {
            for name in ALGORITHM_NAMES {
                if let Some(named) = PaneConfig::named(name) {
                    ui.selectable_value(config, named, name);
                }
            }
            let baseline = PaneConfig::MATLAB_BASELINE;
            ui.selectable_value(config, baseline, baseline.name())
                .on_hover_text("Classic ACO with η = 1/d_jG, the common MATLAB baseline: fairer to ACO than the paper's η = 1/d_ij");
        })
        .response
        .labelled_by(label.id);
    ui.menu_button("switches", |ui| {
        for switch in Switch::ALL {
            let mut on = config.switches.get(switch);
            if ui.checkbox(&mut on, switch_label(switch)).changed() {
                config.switches.set(switch, on);
            }
        }
        ui.separator();
        ui.label("Heuristic while `heuristic` is off:");
        for (kind, text) in [
            (HeuristicKind::Step, "η = 1/d_ij (the paper's ACO)"),
            (HeuristicKind::Goal, "η = 1/d_jG (MATLAB-style)"),
            (HeuristicKind::Weighted, "η = 1/(ω1·d_ij + ω2·d_jG)"),
        ] {
            ui.radio_value(&mut config.aco_heuristic, kind, text);
        }
    })
    .response
    .on_hover_text(format!(
        "Every switch of the {} pane",
        SIDES[side].to_lowercase()
    ));
}

/// The lesson and export menu: save or open a lesson, each part of the view as a PNG for a
/// slide, the statistics as CSV; and the presentation mode.
fn lesson_menu_ui(ui: &mut egui::Ui, studio: &mut Studio, wanted_slide: &mut Option<SlidePart>) {
    ui.menu_button("Lesson", |ui| {
        if ui
            .button("Save lesson…")
            .on_hover_text("The map, settings, seed, layers, shown iteration and both panes, as one file")
            .clicked()
        {
            studio.save_lesson();
            ui.close();
        }
        if ui
            .button("Open lesson…")
            .on_hover_text("Opens a lesson and runs its comparison again (the same frames: runs are deterministic)")
            .clicked()
        {
            studio.open_lesson_dialog();
            ui.close();
        }
        ui.separator();
        for part in SlidePart::ALL {
            if ui.button(part.label()).clicked() {
                *wanted_slide = Some(part);
                ui.close();
            }
        }
        if ui.button("Statistics as CSV…").clicked() {
            studio.export_stats_csv();
            ui.close();
        }
    });
    ui.toggle_value(&mut studio.compare.presentation, "Presentation")
        .on_hover_text(with_keys(
            ui.ctx(),
            "Large fonts, the side panel hidden and the maps refitted: for a projector",
            &[Command::Presentation],
        ));
}

/// The lesson menu, the Compare button, the colour-scale choices, the list of comparisons and
/// the two panes' selectors.
fn compare_controls_ui(
    ui: &mut egui::Ui,
    studio: &mut Studio,
    wanted_slide: &mut Option<SlidePart>,
) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("Compare")
            .on_hover_text(
                "Run the two panes' configurations with the same seed, ants and iterations",
            )
            .clicked()
        {
            studio.start_compare();
        }
        ui.checkbox(&mut studio.compare.shared_scale, "One colour scale")
            .on_hover_text(
                "Draw both heat maps on one value range, so equal colours mean equal τ (off: each pane is stretched over its own range, which makes a weak colony look as strong as a strong one)",
            );
        ui.selectable_value(&mut studio.layers.scale, Scale::Linear, "Linear");
        ui.selectable_value(&mut studio.layers.scale, Scale::Log, "Log")
            .on_hover_text("A log scale shows the faint trails next to the strong ones");
        ui.selectable_value(&mut studio.compare.tau_before_update, false, "τ after")
            .on_hover_text("The maps show τ after the shown iteration's update (evaporation and deposits)");
        ui.selectable_value(&mut studio.compare.tau_before_update, true, "τ before")
            .on_hover_text("The maps show τ before the shown iteration's update: what its ants walked on, the τ the ant-by-ant wheel uses");
        if !studio.compare.earlier.is_empty() {
            let shown = studio
                .compare
                .current
                .as_ref()
                .map_or_else(String::new, Comparison::title);
            let mut chosen = None;
            let label = ui.label("Shown:");
            egui::ComboBox::from_id_salt("comparisons")
                .selected_text(shown)
                .show_ui(ui, |ui| {
                    for (index, comparison) in studio.compare.earlier.iter().enumerate() {
                        if ui.selectable_label(false, comparison.title()).clicked() {
                            chosen = Some(index);
                        }
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text("Earlier comparisons: pick one to show it again");
            if let Some(index) = chosen {
                studio.show_earlier_comparison(index);
            }
        }
        lesson_menu_ui(ui, studio, wanted_slide);
    });
    ui.horizontal_wrapped(|ui| {
        for side in 0..2 {
            pane_config_ui(ui, side, &mut studio.compare.panes[side]);
            ui.add_space(12.0);
        }
        if studio.compare_is_stale() {
            let compare = with_keys(ui.ctx(), "Compare", &[Command::PlayIterations]);
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("The map, the settings or a pane changed since this comparison: {compare} runs anew."),
            );
        }
    });
}

/// The least height of a map in the compare view, in points: below it a class cannot read
/// the cells.
pub const MAP_MIN_HEIGHT: f32 = 180.0;
/// The rows around each map: its header, its readout, the shared legend and the path key.
const MAP_CHROME_HEIGHT: f32 = 4.0 * 24.0;

/// The compare view: the controls, then one panel for the plots, the statistics, the ant by
/// ant or the cell probe (under the maps; beside them while presenting, where the enlarged
/// text leaves too little height for both), and the two maps in the rest. Nothing floats
/// over the maps or the plots.
pub fn compare_view_ui(ui: &mut egui::Ui, studio: &mut Studio, canvases: &mut CompareCanvases) {
    if studio.compare.presentation {
        // Presentation mode has a panel of its own, beside everything else over the whole
        // height (under the maps, the enlarged text left the maps ~100 points), and the
        // controls and maps keep to the room left of it.
        let width = (ui.available_width() * 0.5).max(360.0);
        let lower = egui::Panel::right("compare-lower-presenting")
            .exact_size(width)
            .resizable(false)
            .show(ui, |ui| lower_panel_ui(ui, studio))
            .response
            .rect;
        let left = egui::Rect::from_min_max(
            ui.cursor().min,
            egui::pos2(lower.left() - 8.0, ui.max_rect().bottom()),
        );
        ui.scope_builder(egui::UiBuilder::new().max_rect(left), |ui| {
            compare_controls_ui(ui, studio, &mut canvases.wanted_slide);
            set_regions(ui, studio, canvases, lower);
            // A control wider than the room grows the Ui's width: the maps keep to the room.
            canvases.regions.maps = maps_ui(ui, studio, canvases, true, Some(left.width()));
        });
        return;
    }
    compare_controls_ui(ui, studio, &mut canvases.wanted_slide);
    let full_height = ui.available_height();
    // A fixed share of the height, so the plots and the maps keep their room as the window
    // resizes, but never so much that the maps fall under their least height.
    let height = (full_height * 0.52)
        .max(LOWER_PANEL_MIN_HEIGHT)
        .min((full_height - MAP_MIN_HEIGHT - MAP_CHROME_HEIGHT).max(LOWER_PANEL_MIN_HEIGHT));
    let lower = egui::Panel::bottom("compare-lower")
        .exact_size(height)
        .resizable(false)
        .show(ui, |ui| lower_panel_ui(ui, studio))
        .response
        .rect;
    set_regions(ui, studio, canvases, lower);
    canvases.regions.maps = maps_ui(ui, studio, canvases, true, None);
}

/// Where the slides' parts are: the panel `lower` holds the plots or the statistics.
fn set_regions(ui: &egui::Ui, studio: &Studio, canvases: &mut CompareCanvases, lower: egui::Rect) {
    canvases.regions = SlideRegions {
        plots: (studio.compare.lower == LowerView::Convergence).then_some(lower),
        statistics: (studio.compare.lower == LowerView::Statistics).then_some(lower),
        window: Some(ui.ctx().content_rect()),
        ..SlideRegions::default()
    };
}

/// The pheromone pane `side` shows and its words: the frame's after its iteration's update,
/// before it, or a stage of the played iteration of the ant-by-ant view.
fn pheromone_shown(studio: &Studio, side: usize) -> (PheromoneShown, Option<&[f64]>, String) {
    let view = &studio.compare.ant_view;
    if view.open
        && view.mode == AntMode::WholeIteration
        && view.pane == side
        && let Some(play) = view.shown_play()
    {
        let stage = view.moves_shown.min(view.steps());
        return match update_stage_at(play, stage) {
            Some(update) => (
                PheromoneShown::PlayedStage(stage),
                Some(update.pheromone(play)),
                format!("τ after {} (iteration {})", update.name(), play.iteration),
            ),
            None => (
                PheromoneShown::PlayedStage(stage),
                Some(play.before.as_slice()),
                format!(
                    "τ before iteration {}'s update: what its ants walk on",
                    play.iteration
                ),
            ),
        };
    }
    let shown = studio.timeline.current(studio.snapshots_available());
    let k = shown.unwrap_or(0);
    if studio.compare.tau_before_update {
        (
            PheromoneShown::BeforeUpdate,
            None,
            format!("τ before iteration {k}'s update"),
        )
    } else {
        (
            PheromoneShown::AfterUpdate,
            None,
            format!("τ after iteration {k}'s update"),
        )
    }
}

/// The two maps side by side with their headers, readouts, the colour legend and the key of
/// the path colours; returns where they were drawn. `interactive`: hovering reads a cell out
/// and a click probes it (off for a slide, which shows neither hint nor hover). The maps take
/// the available width, at most `max_width` when given.
pub fn maps_ui(
    ui: &mut egui::Ui,
    studio: &mut Studio,
    canvases: &mut CompareCanvases,
    interactive: bool,
    max_width: Option<f32>,
) -> Option<egui::Rect> {
    let optimal = studio.optimal_path().cloned();
    let Some(comparison) = &studio.compare.current else {
        ui.label("Press Compare (or Space) to run both panes' configurations side by side.");
        return None;
    };
    let sessions = &comparison.sessions;
    let shown = studio.timeline.current(studio.snapshots_available());
    let map = studio.doc.map();
    let optimal_cells = optimal
        .as_ref()
        .filter(|_| studio.layers.optimal)
        .map(|p| p.cells.as_slice());
    let hovered = canvases.hovered.filter(|_| interactive);
    let frames = sessions
        .each_ref()
        .map(|session| shown.and_then(|k| session.snapshots.get(k - 1)));
    let shown_pheromone = [0, 1].map(|side| pheromone_shown(studio, side));
    let overlays = |side: usize| Overlays {
        optimal: optimal_cells,
        pheromone: shown_pheromone[side].1,
        before_update: shown_pheromone[side].0 == PheromoneShown::BeforeUpdate,
        ..Overlays::default()
    };
    let mut scenes = [0, 1].map(|i| {
        let key = SceneKey::new(studio, Some(&sessions[i]), frames[i], hovered, None)
            .showing(shown_pheromone[i].0);
        canvases.own_scale[i].get(key, || {
            session_scene(
                map,
                &sessions[i],
                frames[i],
                &studio.layers,
                hovered,
                overlays(i),
            )
        })
    });
    let shared = canvases.fixed_scale.or_else(|| {
        studio
            .compare
            .shared_scale
            .then(|| shared_colour_scale(&scenes))
            .flatten()
    });
    if let Some(shared) = shared {
        scenes = [0, 1].map(|i| {
            let key = SceneKey::new(studio, Some(&sessions[i]), frames[i], hovered, Some(shared))
                .showing(shown_pheromone[i].0);
            canvases.shared_scale[i].get(key, || {
                session_scene_in_range(
                    map,
                    &sessions[i],
                    frames[i],
                    &studio.layers,
                    (hovered, overlays(i)),
                    shared,
                )
            })
        });
    }
    let ants = comparison.basis.params.ants;
    let row = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    // Room under the maps for the readout, the one legend and the path key.
    let chrome = if interactive { 4.0 } else { 3.0 } * row + 40.0;
    let room = max_width.map_or(ui.available_width(), |w| w.min(ui.available_width()));
    let width = (room / 2.0 - 8.0).max(120.0);
    let height = (ui.available_height() - chrome).max(80.0).min(width);
    let mut hovered_now = None;
    let mut probe_clicked = None;
    let maps = ui.horizontal(|ui| {
        for (side, canvas) in canvases.panes.iter_mut().enumerate() {
            let (frame, scene, name) = (frames[side], &scenes[side], &comparison.names[side]);
            ui.vertical(|ui| {
                ui.set_width(width);
                let best = frame
                    .and_then(|f| f.record.best_so_far)
                    .map_or_else(|| "—".to_owned(), short_number);
                let arrived = frame.map_or_else(String::new, |f| {
                    format!(" · arrived {}/{ants}", f.record.successes)
                });
                ui.add(
                    egui::Label::new(format!("{name}: best so far {best}{arrived}")).truncate(),
                );
                ui.add(egui::Label::new(egui::RichText::new(&shown_pheromone[side].2).small()).truncate());
                let sense = if interactive {
                    egui::Sense::click()
                } else {
                    egui::Sense::hover()
                };
                let (response, painter) = ui.allocate_painter(egui::vec2(width, height), sense);
                response.widget_info(|| {
                    egui::WidgetInfo::labeled(
                        egui::Role::Canvas,
                        true,
                        format!("{} map", SIDES[side]),
                    )
                });
                if canvas.cell_px <= 0.0 || canvas.last_rect.size() != response.rect.size() {
                    canvas.fit(response.rect.size(), map.width(), map.height());
                }
                let clipped = painter.with_clip_rect(response.rect);
                canvas.paint(ui, &clipped, response.rect, scene);
                let view = &studio.compare.ant_view;
                if view.open && view.pane == side {
                    match view.mode {
                        AntMode::OneAnt => {
                            if let Some(trace) = view.shown_trace() {
                                ant_overlay(&clipped, canvas, trace, view.moves_shown);
                            }
                        }
                        AntMode::WholeIteration => {
                            if let Some(play) = view.shown_play() {
                                colony_overlay(&clipped, canvas, play, view.moves_shown);
                            }
                        }
                    }
                }
                if interactive && let Some(pos) = response.hover_pos() {
                    hovered_now = canvas.cell_at(response.rect.min, pos, map.width(), map.height());
                }
                if interactive && response.clicked() && hovered_now.is_some() {
                    probe_clicked = hovered_now;
                }
                if let Some(cell) = studio.compare.probe {
                    let half = canvas.cell_px * 0.5;
                    clipped.rect_stroke(
                        egui::Rect::from_center_size(
                            canvas.screen_centre(cell),
                            egui::vec2(2.0 * half, 2.0 * half),
                        ),
                        0.0,
                        egui::Stroke::new(2.5, egui::Color32::WHITE),
                        egui::StrokeKind::Outside,
                    );
                }
                if interactive {
                    let readout = hovered.map_or_else(
                        || {
                            "Hover a cell for its τ in both panes; click it for τ over the iterations"
                                .to_owned()
                        },
                        |cell| {
                            cell_readout(
                                map,
                                cell,
                                Some(&sessions[side]),
                                frame.map(|f| f.record.iteration),
                            )
                        },
                    );
                    ui.add(egui::Label::new(egui::RichText::new(readout).monospace()).truncate());
                }
                if shared.is_none()
                    && let Some(legend) = &scene.legend
                {
                    colour_legend_ui(ui, legend);
                }
            });
        }
    });
    let mut maps_rect = maps.response.rect;
    if shared.is_some()
        && let Some(legend) = &scenes[0].legend
    {
        let legend = ui.scope(|ui| {
            ui.set_width(2.0 * width + 8.0);
            colour_legend_ui(ui, legend);
        });
        maps_rect = maps_rect.union(legend.response.rect);
    }
    let key = ui.scope(|ui| {
        ui.set_width(2.0 * width + 8.0);
        path_key_ui(ui, &studio.layers);
    });
    maps_rect = maps_rect.union(key.response.rect);
    if interactive {
        canvases.hovered = hovered_now;
        if let Some(cell) = probe_clicked {
            studio.compare.probe = Some(cell);
            // The probe shows in the panel under the maps; it takes the panel only from the
            // plots, never from the ant by ant or the statistics the lecture is on.
            if studio.compare.lower == LowerView::Convergence {
                studio.compare.show_below(LowerView::CellProbe);
            }
        }
    }
    Some(maps_rect)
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
    let shared = ranges[0].zip(ranges[1]).map(|(a, b)| a.union(&b))?;
    Some(log_floored(shared))
}

/// The one colour range of every iteration both runs kept the pheromone of (`None` when the
/// shared scale is off or no frame has pheromone): what an animation of the maps is drawn on.
pub fn all_iterations_scale(studio: &Studio) -> Option<ValueRange> {
    if !studio.compare.shared_scale || studio.layers.field != FieldLayer::Pheromone {
        return None;
    }
    let scale = studio.layers.scale;
    let union = studio
        .compare
        .sessions()?
        .iter()
        .flat_map(|session| &session.snapshots)
        .filter_map(|frame| ValueRange::of(frame.pheromone.iter().map(|&v| f64::from(v)), scale))
        .reduce(|a, b| a.union(&b))?;
    Some(log_floored(union))
}

/// `shared` with a log scale cut to the decades below its top.
fn log_floored(mut shared: ValueRange) -> ValueRange {
    if shared.scale == Scale::Log {
        // Evaporation leaves values dozens of decades small; over such a range every cell
        // that matters looks the same. The shared log scale spans the decades below the top.
        shared.min = shared.min.max(shared.max * SHARED_LOG_FLOOR);
    }
    shared
}

/// The least height of the panel under the maps: its choice row, the plots' legend and both
/// plots at their least heights, with the panel's margins (more would overflow the panel).
const LOWER_PANEL_MIN_HEIGHT: f32 =
    24.0 + 20.0 + CONVERGENCE_MIN_HEIGHT + ARRIVALS_PLOT_MIN_HEIGHT + 16.0;

/// The panel under the maps: its tabs (the convergence plots, the statistics, the ant by ant,
/// the cell probe) and the one chosen in the rest of the panel.
fn lower_panel_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.horizontal(|ui| {
        let compare = &mut studio.compare;
        for view in LowerView::ALL {
            let help = match view {
                LowerView::Convergence => "The two runs' best-so-far and mean lengths per iteration, and the ants that arrived",
                LowerView::Statistics => "Every preset and ablation over many seeds, as a table or as the ablation chart",
                LowerView::AntByAnt => "Follow one ant of the shown iteration move by move (its roulette wheel, where it dies), or play the whole iteration (the right arrow or Return steps, Space plays)",
                LowerView::CellProbe => "τ of the clicked cell over the iterations, in both runs",
            };
            let label = match (view, compare.probe) {
                (LowerView::CellProbe, Some(cell)) => format!("Cell probe {cell}"),
                _ => view.label().to_owned(),
            };
            if ui
                .selectable_label(compare.lower == view, label)
                .on_hover_text(help)
                .clicked()
            {
                compare.show_below(view);
            }
        }
    });
    match studio.compare.lower {
        LowerView::Convergence => convergence_ui(ui, studio),
        LowerView::Statistics => stats_ui(ui, studio, false),
        LowerView::AntByAnt => ant_view_ui(ui, studio),
        LowerView::CellProbe => cell_probe_ui(ui, studio),
    }
}

/// The convergence plot of the two runs (two thirds of the height) over the plot of the
/// ants that arrived, and the card of the paper's §5.1 figures beside them when it is on.
pub fn convergence_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let optimum = studio.optimal_cost();
    if !studio.compare.paper_card || studio.compare.current.is_none() {
        plots_ui(ui, studio, optimum);
        return;
    }
    let (width, height) = (ui.available_width(), ui.available_height());
    let card = |ui: &mut egui::Ui| {
        egui::ScrollArea::vertical()
            .id_salt("paper-card-scroll")
            .show(ui, |ui| paper_card_ui(ui, studio, optimum));
    };
    if width >= PAPER_CARD_WIDTH + 400.0 {
        // Wide: the card beside the plots, each in its own column.
        let column = egui::Layout::top_down(egui::Align::Min);
        ui.horizontal_top(|ui| {
            let plots = egui::vec2(width - PAPER_CARD_WIDTH - 24.0, height);
            ui.allocate_ui_with_layout(plots, column, |ui| {
                ui.set_min_size(plots);
                plots_ui(ui, studio, optimum);
            });
            ui.allocate_ui_with_layout(egui::vec2(PAPER_CARD_WIDTH, height), column, card);
        });
    } else {
        // Narrow (presenting): the card above the plots, a third of the height.
        ui.allocate_ui(egui::vec2(width, (height * 0.36).max(80.0)), card);
        ui.separator();
        plots_ui(ui, studio, optimum);
    }
}

/// The width of the paper's card beside the plots, in points.
const PAPER_CARD_WIDTH: f32 = 380.0;

/// The two plots of [`convergence_ui`].
fn plots_ui(ui: &mut egui::Ui, studio: &Studio, optimum: Option<f64>) {
    let Some(comparison) = &studio.compare.current else {
        let compare = with_keys(ui.ctx(), "Compare", &[Command::PlayIterations]);
        ui.label(format!(
            "{compare} runs both panes and plots their convergence here."
        ));
        return;
    };
    let curves = [0, 1].map(|i| Curve {
        name: &comparison.names[i],
        session: &comparison.sessions[i],
    });
    let shown = studio.timeline.current(studio.snapshots_available());
    let arrivals_height = (ui.available_height() * 0.34).max(ARRIVALS_PLOT_MIN_HEIGHT);
    ui.allocate_ui(
        egui::vec2(
            ui.available_width(),
            (ui.available_height() - arrivals_height).max(CONVERGENCE_MIN_HEIGHT),
        ),
        |ui| {
            convergence_plot_ui(
                ui,
                "compare-convergence",
                &curves,
                optimum,
                shown,
                PlotStyle::BestSoFarAndMean,
                studio.doc.map().has_costs(),
            );
        },
    );
    arrivals_plot_ui(ui, "compare-arrivals", &curves, shown, arrivals_height);
}
