//! The cell probe: click a cell of a compare pane to see its τ over the iterations in both
//! runs — evaporation (the fall by the factor 1 − ρ each iteration) against reinforcement
//! (the jumps where ants deposited).

use egui_plot::{Line, Plot, PlotPoints, VLine};

use super::plot::{LegendEntry, RUN_COLORS, SHOWN, legend_row, with_readable_ticks};
use crate::app::planning::session::PlannerSession;
use crate::app::studio::Studio;
use crate::map::Cell;

/// τ of the cell at `index` in `session`: τ(0), then after each iteration whose frame kept
/// its pheromone (every iteration on small maps).
pub fn tau_over_iterations(session: &PlannerSession, index: usize) -> Vec<[f64; 2]> {
    let initial = session
        .view
        .as_ref()
        .and_then(|v| v.initial_pheromone.get(index))
        .map(|&tau| [0.0, tau]);
    let later = session.snapshots.iter().filter_map(|frame| {
        let tau = frame.pheromone.get(index)?;
        Some([frame.record.iteration as f64, f64::from(*tau)])
    });
    initial.into_iter().chain(later).collect()
}

/// The probe's window, while a cell is probed.
pub fn cell_probe_ui(ctx: &egui::Context, studio: &mut Studio) {
    let Some(cell) = studio.compare.probe else {
        return;
    };
    let mut open = true;
    let screen = ctx.content_rect();
    egui::Window::new(format!("Cell probe {cell}"))
        .id(egui::Id::unique("cell-probe"))
        .open(&mut open)
        .pivot(egui::Align2::RIGHT_BOTTOM)
        .default_pos(egui::pos2(screen.right() - 8.0, screen.bottom() - 60.0))
        .default_size([380.0, 240.0])
        .show(ctx, |ui| probe_contents(ui, studio, cell));
    if !open {
        studio.compare.probe = None;
    }
}

fn probe_contents(ui: &mut egui::Ui, studio: &Studio, cell: Cell) {
    let Some(comparison) = &studio.compare.current else {
        return;
    };
    let map = studio.doc.map();
    if cell.col >= map.width() || cell.row >= map.height() {
        return;
    }
    let index = map.index(cell);
    ui.label(format!(
        "τ of n = {} over the iterations: it falls by (1 − ρ) each iteration and jumps where ants deposit on it",
        map.grid_number(cell)
    ));
    let entries: Vec<LegendEntry> = comparison
        .names
        .iter()
        .zip(RUN_COLORS)
        .map(|(name, color)| LegendEntry {
            name: name.clone(),
            color,
            dashed: false,
        })
        .collect();
    legend_row(ui, &entries);
    let shown = studio.timeline.current(studio.snapshots_available());
    with_readable_ticks(Plot::new("cell-probe-plot"))
        .x_axis_label("iteration")
        .y_axis_label("τ")
        .allow_scroll(false)
        .include_y(0.0)
        .show(ui, |plot| {
            for ((session, name), color) in comparison
                .sessions
                .iter()
                .zip(&comparison.names)
                .zip(RUN_COLORS)
            {
                let points = tau_over_iterations(session, index);
                plot.line(Line::new(name.clone(), PlotPoints::from(points)).color(color));
            }
            if let Some(k) = shown {
                plot.vline(VLine::new("shown iteration", k as f64).color(SHOWN));
            }
        });
}
