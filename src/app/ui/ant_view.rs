//! Ant by ant: one ant of the shown iteration, move by move, with the roulette wheel of its
//! next move — for each open neighbour the bar of `p_ij`, split into what the pheromone
//! (`τ^α`) and what the heuristic (`η^β`) say — and how its walk ended (ants that die are
//! shown too). On the pane's map: the ant's walk so far and its open neighbours.

use egui::{Color32, Stroke};

use super::map_view::MapCanvas;
use crate::app::commands::{Command, with_keys};
use crate::app::studio::Studio;
use crate::app::teaching::ant_replay::{
    AntMode, AntView, PLAY_SPEEDS, UpdateStage, update_stage_at,
};
use crate::map::Cell;
use crate::plan::colony::{AntFate, AntTrace, Choice, IterationPlay, TracedMove};
use crate::render::raster::significant;

/// The pheromone part of a wheel bar.
const TAU_COLOR: Color32 = Color32::from_rgb(230, 159, 0);
/// The heuristic part of a wheel bar.
const ETA_COLOR: Color32 = Color32::from_rgb(86, 180, 233);
/// The traced ant's walk on the map.
const WALK_COLOR: Color32 = Color32::from_rgb(255, 120, 0);
/// Where a dead ant died.
const DEATH_COLOR: Color32 = Color32::from_rgb(220, 30, 30);
/// Height of one neighbour's row of the wheel, in points.
const ROW: f32 = 20.0;
/// Width of the numbers after each neighbour's bar, in points.
const NUMBERS_WIDTH: f32 = 330.0;

/// Width of the column of the view's controls, in points (fixed, so nothing moves).
const CONTROLS_WIDTH: f32 = 430.0;

/// The ant-by-ant view in the panel under the compare view's maps: one ant move by move or
/// the whole iteration, with the controls in a column of fixed width and rows of fixed height
/// (the buttons never move between clicks), and the wheel or the update beside them.
pub fn ant_view_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let Some(comparison) = &studio.compare.current else {
        ui.label("Press Compare first: the view traces one ant of a pane's run.");
        return;
    };
    let names = comparison.names.clone();
    let ants = comparison.basis.params.ants;
    let shown_iteration = studio.timeline.current(studio.snapshots_available());
    let view = &mut studio.compare.ant_view;
    let wide = ui.available_width() >= CONTROLS_WIDTH * 2.0;
    let controls = |ui: &mut egui::Ui, view: &mut AntView| {
        ui.set_width(CONTROLS_WIDTH.min(ui.available_width()));
        ant_controls_ui(ui, view, &names, ants, shown_iteration);
    };
    if wide {
        ui.horizontal_top(|ui| {
            ui.vertical(|ui| controls(ui, view));
            ui.separator();
            ui.vertical(|ui| {
                egui::ScrollArea::vertical()
                    .id_salt("ant-view-detail")
                    .show(ui, |ui| ant_detail_ui(ui, view));
            });
        });
    } else {
        controls(ui, view);
        egui::ScrollArea::vertical()
            .id_salt("ant-view-detail")
            .show(ui, |ui| ant_detail_ui(ui, view));
    }
}

/// The controls: what is followed, the steps (buttons of fixed size in a fixed row), the
/// auto-play and its speed, and where the walk or the iteration is.
fn ant_controls_ui(
    ui: &mut egui::Ui,
    view: &mut AntView,
    names: &[String; 2],
    ants: usize,
    shown_iteration: Option<usize>,
) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut view.mode, AntMode::OneAnt, "One ant")
            .on_hover_text("One ant of the shown iteration, move by move, with the roulette wheel of each move");
        ui.selectable_value(&mut view.mode, AntMode::WholeIteration, "Whole iteration")
            .on_hover_text("Every ant of the shown iteration move by move, then the evaporation, the deposits and the diffusion as separate steps");
    });
    ui.horizontal(|ui| {
        for (pane, name) in names.iter().enumerate() {
            ui.radio_value(
                &mut view.pane,
                pane,
                format!("{} ({name})", ["Left", "Right"][pane]),
            );
        }
    });
    ui.horizontal(|ui| {
        if view.mode == AntMode::OneAnt {
            let label = ui.label("Ant");
            ui.add(egui::DragValue::new(&mut view.ant).range(1..=ants.max(1)))
                .labelled_by(label.id)
                .on_hover_text(
                    "Which of the iteration's ants to follow (the timeline picks the iteration)",
                );
            ui.label(format!("of {ants}"));
        } else {
            ui.label(format!("all {ants} ants"));
        }
        if let Some(k) = shown_iteration {
            ui.label(format!("· iteration {k}"));
        }
        if view.tracing() {
            ui.spinner();
        }
    });
    let total = view.steps();
    let button = |text: &str| egui::Button::new(text).min_size(egui::vec2(80.0, 0.0));
    ui.horizontal(|ui| {
        if ui.add(button("Back to S")).clicked() {
            view.moves_shown = 0;
        }
        if ui.add(button("Move back")).clicked() {
            view.step_by(-1);
        }
        if ui
            .add(button("Move on"))
            .on_hover_text("One step on (the right arrow or Return)")
            .clicked()
        {
            view.step_by(1);
        }
        if ui
            .add(button("To the end"))
            .on_hover_text(
                "The end of the walk (at G, or where the ant died), or of the iteration's update",
            )
            .clicked()
        {
            view.moves_shown = total;
        }
    });
    ui.horizontal(|ui| {
        if ui
            .add(button("Auto-play").selected(view.playing))
            .on_hover_text(with_keys(
                ui.ctx(),
                "Step on by itself at the speed beside",
                &[Command::AntPlay],
            ))
            .clicked()
        {
            view.toggle_play();
        }
        let label = ui.label("steps/s");
        ui.add(
            egui::Slider::new(&mut view.steps_per_second, PLAY_SPEEDS)
                .logarithmic(true)
                .max_decimals(1),
        )
        .labelled_by(label.id);
    });
    let word = match view.mode {
        AntMode::OneAnt => "move",
        AntMode::WholeIteration => "step",
    };
    ui.label(format!("{word} {} / {total}", view.moves_shown.min(total)));
}

/// The wheel of the followed ant's next move, or the played iteration's stage.
fn ant_detail_ui(ui: &mut egui::Ui, view: &AntView) {
    match view.mode {
        AntMode::OneAnt => one_ant_ui(ui, view),
        AntMode::WholeIteration => iteration_ui(ui, view),
    }
}

fn one_ant_ui(ui: &mut egui::Ui, view: &AntView) {
    let trace = match &view.trace {
        None => return,
        Some(Err(error)) => {
            ui.colored_label(ui.visuals().error_fg_color, error);
            return;
        }
        Some(Ok(None)) => {
            ui.label("The run has no such iteration or ant.");
            return;
        }
        Some(Ok(Some(trace))) => trace,
    };
    let total = trace.moves.len();
    let shown = view.moves_shown.min(total);
    if shown == total {
        ui.strong(format!(
            "Ant {} of iteration {}: {} after {total} moves",
            trace.ant,
            trace.iteration,
            trace.fate.text()
        ));
    }
    if let Some(next) = trace.moves.get(shown) {
        wheel_ui(ui, next, trace.iteration);
    }
}

/// The played iteration at its stage: the ants' moves with how many walk, arrived and died,
/// or one stage of the update with what it touched.
fn iteration_ui(ui: &mut egui::Ui, view: &AntView) {
    let play = match &view.play {
        None => return,
        Some(Err(error)) => {
            ui.colored_label(ui.visuals().error_fg_color, error);
            return;
        }
        Some(Ok(None)) => {
            ui.label("The run has no such iteration.");
            return;
        }
        Some(Ok(Some(play))) => play,
    };
    let stage = view.moves_shown.min(view.steps());
    let walking = play.longest_walk();
    let k = play.iteration;
    let sum = |tau: &[f64]| significant(tau.iter().sum::<f64>());
    for text in iteration_texts(play, stage) {
        ui.label(text);
    }
    match update_stage_at(play, stage) {
        None => {
            let step = stage.min(walking);
            let walking_now = play.ants.iter().filter(|t| t.moves.len() > step).count();
            let arrived = play
                .ants
                .iter()
                .filter(|t| t.moves.len() <= step && t.fate == AntFate::Arrived)
                .count();
            let died = play.ants.len() - walking_now - arrived;
            ui.strong(format!(
                "Iteration {k}, the ants: move {step} of {walking} — walking {walking_now} · arrived {arrived} · died {died}"
            ));
            ui.label(format!(
                "Every ant walks on τ before the update (Σ τ {}); nothing changes τ until all have walked (our reading of eq. 2, SPEC §2).",
                sum(&play.before)
            ));
        }
        Some(update) => {
            let (cells, total) = match update {
                UpdateStage::Evaporation => {
                    (play.evaporated_cells, play.evaporated.iter().sum::<f64>())
                }
                UpdateStage::Deposits => play.deposit,
                UpdateStage::Diffusion => play.diffusion,
                UpdateStage::GlobalUpdate => (play.global_cells, play.after.iter().sum::<f64>()),
            };
            let text = match update {
                UpdateStage::Evaporation => format!(
                    "Evaporation: τ × (1 − ρ) = τ × {} on all {cells} free cells: Σ τ {} becomes {}",
                    significant(1.0 - play.rho),
                    sum(&play.before),
                    significant(total)
                ),
                UpdateStage::Deposits => format!(
                    "Deposits: the {} ant(s) that reached G leave Q/L_k on the {cells} cells of their paths: + {} (Σ τ {})",
                    play.arrived(),
                    significant(total),
                    sum(&play.deposited)
                ),
                UpdateStage::Diffusion => format!(
                    "Diffusion: each deposit spreads to its neighbours along the potential field (eqs. 9–18): {cells} cells get + {} in all (Σ τ {})",
                    significant(total),
                    sum(&play.diffused)
                ),
                UpdateStage::GlobalUpdate => format!(
                    "Global update: the best/worst update, the τ_min floor and the MAX–MIN bounds change {cells} cells (Σ τ {})",
                    significant(total)
                ),
            };
            ui.strong(text);
        }
    }
}

/// The stages of the played iteration as a list, the one at `stage` marked.
fn iteration_texts(play: &IterationPlay, stage: usize) -> Vec<String> {
    let walking = play.longest_walk();
    let current = update_stage_at(play, stage);
    let mark = |on: bool| if on { "▶" } else { "  " };
    let mut lines = vec![format!(
        "{} 1. the ants walk ({} moves at most)",
        mark(current.is_none()),
        walking
    )];
    for (index, update) in UpdateStage::of(play).into_iter().enumerate() {
        lines.push(format!(
            "{} {}. {}",
            mark(current == Some(update)),
            index + 2,
            update.name()
        ));
    }
    lines
}

/// The roulette wheel of one move: the wheel as one strip (each neighbour's slice as wide
/// as `p_ij`, the draw marked), then one row per neighbour with its bar and numbers.
fn wheel_ui(ui: &mut egui::Ui, step: &TracedMove, iteration: usize) {
    ui.label(format!(
        "At {}: {} open neighbour(s). {}",
        step.from,
        step.candidates.len(),
        match step.choice {
            Choice::Roulette { .. } => "The roulette wheel chooses (eq. 1).".to_owned(),
            Choice::GoalAbsorbs =>
                "G is a neighbour and η = 1/d_jG is infinite there: the ant steps onto G."
                    .to_owned(),
            Choice::Uniform => "Every weight underflowed: a uniform choice.".to_owned(),
            Choice::Backtrack => "No open neighbour: the ant steps back (backtrack).".to_owned(),
        }
    ));
    let total_weight: f64 = step.candidates.iter().map(|c| c.weight).sum();
    let width = ui.available_width().max(200.0);
    let (strip, _) = ui.allocate_exact_size(egui::vec2(width, 16.0), egui::Sense::hover());
    let painter = ui.painter_at(strip);
    let mut left = strip.left();
    for (index, candidate) in step.candidates.iter().enumerate() {
        let w = strip.width() * candidate.probability as f32;
        let slice = egui::Rect::from_min_max(
            egui::pos2(left, strip.top()),
            egui::pos2(left + w, strip.bottom()),
        );
        let fill = if index % 2 == 0 {
            Color32::from_gray(110)
        } else {
            Color32::from_gray(70)
        };
        painter.rect_filled(slice, 0.0, fill);
        if candidate.cell == step.to {
            painter.rect_stroke(
                slice,
                0.0,
                Stroke::new(2.0, WALK_COLOR),
                egui::StrokeKind::Inside,
            );
        }
        left += w;
    }
    if let Choice::Roulette { draw } = step.choice
        && total_weight > 0.0
    {
        let x = strip.left() + strip.width() * (draw / total_weight) as f32;
        painter.line_segment(
            [
                egui::pos2(x, strip.top() - 2.0),
                egui::pos2(x, strip.bottom() + 2.0),
            ],
            Stroke::new(2.0, Color32::WHITE),
        );
    }
    // What the pheromone alone and the heuristic alone would give each neighbour: the two
    // colours of its bar split p_ij in that ratio.
    let tau_sum: f64 = step.candidates.iter().map(|c| c.tau_part).sum();
    let eta_sum: f64 = step.candidates.iter().map(|c| c.eta_part).sum();
    let font = egui::TextStyle::Body.resolve(ui.style());
    let text_color = ui.visuals().text_color();
    for candidate in &step.candidates {
        let (row, response) = ui.allocate_exact_size(egui::vec2(width, ROW), egui::Sense::hover());
        let painter = ui.painter_at(row);
        let chosen = candidate.cell == step.to;
        let mark = if chosen { "▶" } else { " " };
        painter.text(
            row.left_center(),
            egui::Align2::LEFT_CENTER,
            format!("{mark} {}", candidate.cell),
            font.clone(),
            text_color,
        );
        let bar_left = row.left() + 80.0;
        let bar_width = (row.width() - 80.0 - NUMBERS_WIDTH).max(40.0);
        let length = bar_width * candidate.probability as f32;
        let tau_share = share(candidate.tau_part, tau_sum);
        let eta_share = share(candidate.eta_part, eta_sum);
        let tau_fraction = if tau_share + eta_share > 0.0 {
            (tau_share / (tau_share + eta_share)) as f32
        } else {
            0.5
        };
        let (top, bottom) = (row.top() + 4.0, row.bottom() - 4.0);
        let split = bar_left + length * tau_fraction;
        painter.rect_filled(
            egui::Rect::from_min_max(egui::pos2(bar_left, top), egui::pos2(split, bottom)),
            0.0,
            TAU_COLOR,
        );
        painter.rect_filled(
            egui::Rect::from_min_max(
                egui::pos2(split, top),
                egui::pos2(bar_left + length, bottom),
            ),
            0.0,
            ETA_COLOR,
        );
        let numbers = format!(
            "p {} · τ^α {} · η^β {} · τ^α·η^β {}",
            significant(candidate.probability),
            significant(candidate.tau_part),
            significant(candidate.eta_part),
            significant(candidate.weight)
        );
        painter.text(
            egui::pos2(row.right() - NUMBERS_WIDTH + 4.0, row.center().y),
            egui::Align2::LEFT_CENTER,
            &numbers,
            font.clone(),
            text_color,
        );
        response.widget_info(|| {
            egui::WidgetInfo::labeled(
                egui::Role::Image,
                true,
                format!(
                    "neighbour {}: {numbers}{}",
                    candidate.cell,
                    if chosen { " (chosen)" } else { "" }
                ),
            )
        });
    }
    let sum = format!(
        "Σ τ^α·η^β = {}: p_ij = τ^α·η^β / Σ (eq. 1); Σ p = {}",
        significant(total_weight),
        significant(step.candidates.iter().map(|c| c.probability).sum())
    );
    ui.label(&sum);
    ui.small(format!(
        "τ^α uses τ before iteration {iteration}'s update: every ant of an iteration walks on it (the map's \"τ before\")."
    ));
    ui.horizontal(|ui| {
        ui.colored_label(TAU_COLOR, "■ pheromone τ^α");
        ui.colored_label(ETA_COLOR, "■ heuristic η^β");
    })
    .response
    .on_hover_text("Each bar is p_ij long; its colours split it in the ratio of the neighbour's share of Σ τ^α and of Σ η^β: what the pheromone alone and the heuristic alone would give it");
}

fn share(part: f64, sum: f64) -> f64 {
    if sum > 0.0 { part / sum } else { 0.0 }
}

/// The cells of the first `shown` moves of `trace`, from S.
fn walk_so_far(trace: &AntTrace, shown: usize) -> Vec<Cell> {
    let mut cells: Vec<Cell> = trace.moves.first().map(|m| m.from).into_iter().collect();
    cells.extend(trace.moves.iter().take(shown).map(|m| m.to));
    if cells.is_empty() {
        cells.extend(trace.walked.first());
    }
    cells
}

/// Draws the traced ant on its pane's map: its walk over the first `shown` moves, the open
/// neighbours of its next move (brighter = likelier), and where a dead ant died.
pub fn ant_overlay(painter: &egui::Painter, canvas: &MapCanvas, trace: &AntTrace, shown: usize) {
    let shown = shown.min(trace.moves.len());
    let cells = walk_so_far(trace, shown);
    let points: Vec<egui::Pos2> = cells.iter().map(|&c| canvas.screen_centre(c)).collect();
    let width = (canvas.cell_px * 0.18).clamp(1.5, 6.0);
    painter.add(egui::Shape::line(
        points.clone(),
        Stroke::new(width + 2.0, Color32::BLACK),
    ));
    painter.add(egui::Shape::line(
        points.clone(),
        Stroke::new(width, WALK_COLOR),
    ));
    if let Some(&here) = points.last() {
        painter.circle_filled(here, (canvas.cell_px * 0.3).max(3.0), WALK_COLOR);
    }
    if let Some(next) = trace.moves.get(shown) {
        for candidate in &next.candidates {
            let centre = canvas.screen_centre(candidate.cell);
            let half = canvas.cell_px * 0.45;
            let alpha = (60.0 + 195.0 * candidate.probability) as u8;
            painter.rect_stroke(
                egui::Rect::from_center_size(centre, egui::vec2(2.0 * half, 2.0 * half)),
                0.0,
                Stroke::new(2.0, Color32::from_rgba_unmultiplied(255, 255, 255, alpha)),
                egui::StrokeKind::Inside,
            );
        }
    } else if trace.fate != AntFate::Arrived
        && let Some(&here) = points.last()
    {
        let r = (canvas.cell_px * 0.4).max(4.0);
        let stroke = Stroke::new(3.0, DEATH_COLOR);
        painter.line_segment([here - egui::vec2(r, r), here + egui::vec2(r, r)], stroke);
        painter.line_segment([here + egui::vec2(-r, r), here + egui::vec2(r, -r)], stroke);
    }
}

/// Draws every ant of a played iteration on its pane's map after `stage` moves: each walk so
/// far (orange while walking, grey once arrived, red where it died).
pub fn colony_overlay(
    painter: &egui::Painter,
    canvas: &MapCanvas,
    play: &IterationPlay,
    stage: usize,
) {
    let width = (canvas.cell_px * 0.08).clamp(1.0, 3.0);
    for trace in &play.ants {
        let shown = stage.min(trace.moves.len());
        let cells = walk_so_far(trace, shown);
        let points: Vec<egui::Pos2> = cells.iter().map(|&c| canvas.screen_centre(c)).collect();
        let done = shown == trace.moves.len();
        let color = match (done, trace.fate) {
            (false, _) => WALK_COLOR,
            (true, AntFate::Arrived) => Color32::from_gray(200),
            (true, _) => DEATH_COLOR,
        };
        painter.add(egui::Shape::line(points.clone(), Stroke::new(width, color)));
        if let Some(&here) = points.last() {
            painter.circle_filled(here, (canvas.cell_px * 0.18).max(2.0), color);
        }
    }
}
