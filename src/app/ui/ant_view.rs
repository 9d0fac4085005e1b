//! Ant by ant: one ant of the shown iteration, move by move, with the roulette wheel of its
//! next move — for each open neighbour the bar of `p_ij`, split into what the pheromone
//! (`τ^α`) and what the heuristic (`η^β`) say — and how its walk ended (ants that die are
//! shown too). On the pane's map: the ant's walk so far and its open neighbours.

use egui::{Color32, Stroke};

use super::map_view::MapCanvas;
use crate::app::studio::Studio;
use crate::map::Cell;
use crate::plan::colony::{AntFate, AntTrace, Choice, TracedMove};
use crate::render::raster::short_number;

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

/// The ant-by-ant window of the compare view, while it is open.
pub fn ant_view_ui(ctx: &egui::Context, studio: &mut Studio) {
    let mut open = studio.compare.ant_view.open;
    // First placed low on the left, over the teaching panel and the plots, not over the maps.
    let screen = ctx.content_rect();
    egui::Window::new("Ant by ant")
        .open(&mut open)
        .pivot(egui::Align2::LEFT_BOTTOM)
        .default_pos(egui::pos2(screen.left() + 8.0, screen.bottom() - 60.0))
        .default_width(460.0)
        .show(ctx, |ui| ant_view_contents(ui, studio));
    studio.compare.ant_view.open = open;
}

fn ant_view_contents(ui: &mut egui::Ui, studio: &mut Studio) {
    let Some(comparison) = &studio.compare.current else {
        ui.label("Press Compare first: the view traces one ant of a pane's run.");
        return;
    };
    let names = comparison.names.clone();
    let ants = comparison.basis.params.ants;
    let view = &mut studio.compare.ant_view;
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
        let label = ui.label("Ant");
        ui.add(egui::DragValue::new(&mut view.ant).range(1..=ants.max(1)))
            .labelled_by(label.id)
            .on_hover_text(
                "Which of the iteration's ants to follow (the timeline picks the iteration)",
            );
        if let Some(trace) = view.shown_trace() {
            ui.label(format!("of {ants}, iteration {}", trace.iteration));
        }
        if view.tracing() {
            ui.spinner();
        }
    });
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
    ui.horizontal(|ui| {
        let shown = &mut view.moves_shown;
        if ui.button("Back to S").clicked() {
            *shown = 0;
        }
        if ui.button("Move back").clicked() {
            *shown = shown.saturating_sub(1);
        }
        if ui.button("Move on").clicked() {
            *shown = (*shown + 1).min(total);
        }
        if ui
            .button("To the end")
            .on_hover_text("The end of the walk: at G, or where the ant died")
            .clicked()
        {
            *shown = total;
        }
        ui.label(format!("move {} / {total}", (*shown).min(total)));
    });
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
        wheel_ui(ui, next);
    }
}

/// The roulette wheel of one move: the wheel as one strip (each neighbour's slice as wide
/// as `p_ij`, the draw marked), then one row per neighbour with its bar and numbers.
fn wheel_ui(ui: &mut egui::Ui, step: &TracedMove) {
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
        let bar_left = row.left() + 90.0;
        let bar_width = (row.width() - 90.0 - 230.0).max(40.0);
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
            "p {:.3} · τ^α {} · η^β {}",
            candidate.probability,
            short_number(candidate.tau_part),
            short_number(candidate.eta_part)
        );
        painter.text(
            egui::pos2(row.right() - 226.0, row.center().y),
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
