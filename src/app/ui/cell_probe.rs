//! The cell probe: click a cell of a compare pane to see its τ over the iterations in both
//! runs, on a linear or a log axis — evaporation (the fall to (1 − ρ)·τ each iteration) against reinforcement
//! (the jumps where ants deposited).

use egui_plot::{Line, Plot, PlotPoints, VLine};

use super::plot::{LegendEntry, RUN_COLORS, SHOWN, legend_row, with_readable_ticks};
use crate::app::planning::session::PlannerSession;
use crate::app::studio::Studio;
use crate::map::Cell;
use crate::render::raster::significant;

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

/// The cell probe in the panel under the compare view's maps: τ of the probed cell over the
/// iterations in both runs, on a linear or a log axis.
pub fn cell_probe_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let Some(cell) = studio.compare.probe else {
        ui.label("Click a cell of either map to plot its τ over the iterations here.");
        return;
    };
    ui.horizontal(|ui| {
        let log = &mut studio.compare.probe_log_scale;
        ui.selectable_value(log, false, "Linear τ");
        ui.selectable_value(log, true, "Log τ")
            .on_hover_text("A log axis shows classic ACO's small τ beside DIACO's large one");
        if ui.button("Clear probe").clicked() {
            studio.compare.probe = None;
        }
    });
    probe_contents(ui, studio, cell);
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
        "τ of n = {} {cell} over the iterations: each iteration it falls to (1 − ρ)·τ, i.e. by ρ = {:.0} %, and jumps where ants deposit on it",
        map.grid_number(cell),
        100.0 * studio.planner.params.rho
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
    let log = studio.compare.probe_log_scale;
    let mut plot = with_readable_ticks(Plot::new("cell-probe-plot"))
        .x_axis_label("iteration")
        .y_axis_label(if log { "τ (log axis)" } else { "τ" })
        .allow_scroll(false);
    if log {
        plot = plot.y_axis_formatter(|mark, _| significant(10f64.powf(mark.value)));
    } else {
        plot = plot.include_y(0.0);
    }
    plot.show(ui, |plot| {
        for ((session, name), color) in comparison
            .sessions
            .iter()
            .zip(&comparison.names)
            .zip(RUN_COLORS)
        {
            let mut points = tau_over_iterations(session, index);
            if log {
                points.retain(|p| p[1] > 0.0);
                points.iter_mut().for_each(|p| p[1] = p[1].log10());
            }
            plot.line(Line::new(name.clone(), PlotPoints::from(points)).color(color));
        }
        if let Some(k) = shown {
            plot.vline(VLine::new("shown iteration", k as f64).color(SHOWN));
        }
    })
    .response
    .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "cell probe plot"));
}
