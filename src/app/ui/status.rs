//! The status bar: the hovered cell's grid number, column and row, its centre in the map frame,
//! τ, η, `N_exit` and potential-field force, the last message, and the frame time.

use crate::app::planning::session::PlannerSession;
use crate::app::studio::{Message, Studio};
use crate::map::{Cell, GridMap};
use crate::render::raster::{short_number, significant};

/// What the status bar says about the hovered cell, or a hint when none is.
fn hover_text(studio: &Studio, map_shown: bool) -> Option<String> {
    let Some(cell) = studio.hovered else {
        return map_shown
            .then(|| "Hover a cell for its grid number, τ, η, N_exit and force".to_owned());
    };
    let session = studio
        .planner
        .session
        .as_ref()
        .filter(|_| studio.session_fits_map());
    let frame = studio.shown_snapshot().map(|f| f.record.iteration);
    Some(cell_readout(studio.doc.map(), cell, session, frame))
}

/// The readout of `cell`: its grid number, column and row, `N_exit`, and from `session` (a
/// run on this map) τ at iteration `frame`, η and the potential-field force.
pub fn cell_readout(
    map: &GridMap,
    cell: Cell,
    session: Option<&PlannerSession>,
    frame: Option<usize>,
) -> String {
    let index = map.index(cell);
    let mut parts = vec![
        format!("n = {}", map.grid_number(cell)),
        format!("col {} row {}", cell.col, cell.row),
        map.describe_point_m(map.centre_m(cell)),
        format!("N_exit {}", map.n_exit(cell)),
    ];
    if map.is_blocked(cell) {
        parts.push("obstacle".to_owned());
    } else if map.has_costs() {
        let cost = map.cost(cell);
        parts.push(format!("{} · cost {cost}", map.terrain().name_of(cost)));
    }
    if let Some((before, after)) = frame
        .zip(session)
        .and_then(|(k, session)| tau_before_and_after(session, index, k))
    {
        parts.push(format!(
            "τ before {}, after {}",
            significant(before),
            significant(after)
        ));
    }
    if let Some(view) = session.and_then(|s| s.view.as_ref()) {
        if let Some(&eta) = view.heuristic.get(index) {
            parts.push(format!("η {}", short_number(eta)));
        }
        if let Some([fx, fy]) = view.forces.as_ref().and_then(|f| f.get(index)).copied() {
            parts.push(format!("F ({}, {})", short_number(fx), short_number(fy)));
        }
    }
    parts.join("  ·  ")
}

fn message_color(ui: &egui::Ui, message: &Message) -> egui::Color32 {
    if message.is_error {
        ui.visuals().error_fg_color
    } else {
        ui.visuals().text_color()
    }
}

/// τ of the cell at `index` before iteration `k`'s update (after `k − 1`'s, τ(0) for the
/// first: what its ants walked on) and after it, as the session kept them.
pub fn tau_before_and_after(
    session: &PlannerSession,
    index: usize,
    k: usize,
) -> Option<(f64, f64)> {
    let after = f64::from(*session.pheromone_at(k)?.get(index)?);
    let before = match session.pheromone_at(k.saturating_sub(1)) {
        Some(tau) => f64::from(*tau.get(index)?),
        None => *session.view.as_ref()?.initial_pheromone.get(index)?,
    };
    Some((before, after))
}

/// The status bar; `frame_ms` is shown when the frame-time overlay is on; `map_shown` says
/// whether there is a map to hover (not in the Robot tab). One line: the current message on
/// the right (at most 60 % of the width), the hovered cell in the rest; each is cut short
/// with "…" rather than drawn over the other.
pub fn status_bar_ui(ui: &mut egui::Ui, studio: &Studio, frame_ms: Option<f32>, map_shown: bool) {
    let width = ui.available_width();
    ui.horizontal(|ui| {
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if let Some(frame_ms) = frame_ms {
                ui.weak(format!("{frame_ms:.1} ms/frame"));
            }
            if let Some(message) = studio.current_message() {
                ui.scope(|ui| {
                    ui.set_max_width(width * 0.6);
                    let text = egui::RichText::new(&message.text).color(message_color(ui, message));
                    ui.add(egui::Label::new(text).truncate())
                        .on_hover_text(&message.text);
                });
            }
            ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
                if let Some(text) = hover_text(studio, map_shown) {
                    let text = egui::RichText::new(text).monospace();
                    ui.add(egui::Label::new(text).truncate());
                }
            });
        });
    });
}

/// The message log (View ▸ Messages): every message of the session, newest last.
pub fn messages_window_ui(ctx: &egui::Context, studio: &Studio, open: &mut bool) {
    egui::Window::new("Messages")
        .open(open)
        .default_size([520.0, 300.0])
        .show(ctx, |ui| {
            if studio.messages.is_empty() {
                ui.label("No messages yet.");
            }
            egui::ScrollArea::vertical()
                .stick_to_bottom(true)
                .show(ui, |ui| {
                    let now = std::time::Instant::now();
                    for message in &studio.messages {
                        let ago = now.duration_since(message.at).as_secs();
                        let text = format!("{ago:>4} s ago  {}", message.text);
                        ui.colored_label(message_color(ui, message), text);
                    }
                });
        });
}
