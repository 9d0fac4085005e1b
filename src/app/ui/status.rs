//! The status bar: the hovered cell's grid number, column and row, τ, η, `N_exit` and
//! potential-field force, the last message, and the frame time.

use crate::app::studio::Studio;
use crate::render::raster::short_number;

/// The status bar; `frame_ms` is shown when the frame-time overlay is on; `map_shown` says
/// whether there is a map to hover (not in the Robot tab).
pub fn status_bar_ui(ui: &mut egui::Ui, studio: &Studio, frame_ms: Option<f32>, map_shown: bool) {
    ui.horizontal(|ui| {
        if let Some(cell) = studio.hovered {
            let map = studio.doc.map();
            let index = map.index(cell);
            let mut parts = vec![
                format!("n = {}", map.grid_number(cell)),
                format!("col {} row {}", cell.col, cell.row),
                format!("N_exit {}", map.n_exit(cell)),
            ];
            if map.is_blocked(cell) {
                parts.push("obstacle".to_owned());
            }
            let shown_tau = studio.shown_frame().and_then(|frame| {
                let session = studio.planner.session.as_ref()?;
                session
                    .pheromone_at(frame.record.iteration)?
                    .get(index)
                    .copied()
            });
            if let Some(tau) = shown_tau {
                parts.push(format!("τ {}", short_number(f64::from(tau))));
            }
            if let Some(view) = studio
                .planner
                .session
                .as_ref()
                .and_then(|s| s.view.as_ref())
            {
                if let Some(&eta) = view.heuristic.get(index) {
                    parts.push(format!("η {}", short_number(eta)));
                }
                if let Some([fx, fy]) = view.forces.as_ref().and_then(|f| f.get(index)).copied() {
                    parts.push(format!("F ({}, {})", short_number(fx), short_number(fy)));
                }
            }
            ui.monospace(parts.join("  ·  "));
        } else if map_shown {
            ui.label("Hover a cell for its grid number, τ, η, N_exit and force");
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            if let Some(frame_ms) = frame_ms {
                ui.weak(format!("{frame_ms:.1} ms/frame"));
            }
            if let Some(message) = &studio.message {
                let color = if message.is_error {
                    ui.visuals().error_fg_color
                } else {
                    ui.visuals().text_color()
                };
                ui.colored_label(color, &message.text);
            }
        });
    });
}
