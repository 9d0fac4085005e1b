//! The convergence plot (the paper's Figure 9): best and mean length per iteration, and the
//! A* optimum as a line; and the legend row every plot of the app draws above its frame, so
//! no legend covers the data.

use egui::Color32;
use egui_plot::{GridInput, HLine, Line, LineStyle, Plot, PlotPoints, VLine, uniform_grid_spacer};

/// How many labelled ticks the x axis aims at, whatever its length in points.
const AXIS_TICKS: f64 = 4.0;
/// How many the y axis aims at: lengths are read off it, so it gets more.
const Y_AXIS_TICKS: f64 = 6.0;

/// Grid steps of 1, 2 or 5 × 10ᵏ with about [`AXIS_TICKS`] labelled lines across the visible
/// range, and finer lines at a half (a fifth of a 5) and a tenth of the step. egui_plot's own spacing goes by
/// points per step, which left a narrow 51-iteration plot with the one label "0".
fn readable_steps(bounds: (f64, f64)) -> [f64; 3] {
    readable_steps_for(bounds, AXIS_TICKS)
}

/// [`readable_steps`] aiming at `ticks` labelled lines.
fn readable_steps_for((low, high): (f64, f64), ticks: f64) -> [f64; 3] {
    let wanted = ((high - low) / ticks).abs().max(f64::MIN_POSITIVE);
    let decade = 10f64.powf(wanted.log10().floor());
    let (leading, step) = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| (m, m * decade))
        .find(|&(_, step)| step >= wanted)
        .unwrap_or((10.0, 10.0 * decade));
    // The finer lines split a step of 5 in fifths: halves (2.5) would be labelled "2".
    let medium = if leading == 5.0 {
        step / 5.0
    } else {
        step / 2.0
    };
    [step / 10.0, medium, step]
}

/// `plot` with readable ticks on both axes (see [`readable_steps`]), more of them on y.
pub fn with_readable_ticks(plot: Plot<'_>) -> Plot<'_> {
    let x_steps = |input: GridInput| readable_steps(input.bounds);
    let y_steps = |input: GridInput| readable_steps_for(input.bounds, Y_AXIS_TICKS);
    plot.x_grid_spacer(uniform_grid_spacer(x_steps))
        .y_grid_spacer(uniform_grid_spacer(y_steps))
}

/// One entry of a legend row: a line's name, colour and style.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The line's name.
    pub name: String,
    /// Its colour.
    pub color: Color32,
    /// Whether it is drawn dashed.
    pub dashed: bool,
}

/// A legend above a plot (outside its data): a short sample of each line and its name,
/// wrapping onto more rows when narrow.
pub fn legend_row(ui: &mut egui::Ui, entries: &[LegendEntry]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for entry in entries {
            let size = egui::vec2(18.0, ui.text_style_height(&egui::TextStyle::Small));
            let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
            let stroke = egui::Stroke::new(2.0, entry.color);
            let (a, b) = (rect.left_center(), rect.right_center());
            if entry.dashed {
                ui.painter()
                    .extend(egui::Shape::dashed_line(&[a, b], stroke, 4.0, 3.0));
            } else {
                ui.painter().line_segment([a, b], stroke);
            }
            ui.small(&entry.name);
            ui.add_space(8.0);
        }
    });
}

/// Colours of the convergence curves, one per run (Tableau 10).
pub const RUN_COLORS: [Color32; 2] = [
    Color32::from_rgb(31, 119, 180),
    Color32::from_rgb(214, 39, 40),
];
/// The A* optimum line.
const OPTIMUM: Color32 = Color32::from_rgb(44, 160, 44);
/// The least height of a convergence plot, in points.
pub const CONVERGENCE_MIN_HEIGHT: f32 = 120.0;
/// The shown-iteration line.
pub const SHOWN: Color32 = Color32::from_gray(150);

use crate::app::planning::session::PlannerSession;
use crate::plan::history::IterationRecord;

/// One curve set: a run's name and its session.
pub struct Curve<'a> {
    /// Name in the legend.
    pub name: &'a str,
    /// The run.
    pub session: &'a PlannerSession,
}

/// Which lengths a convergence plot draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotStyle {
    /// Each iteration's best and mean length (Figure 9 of the paper).
    BestAndMean,
    /// The best length so far (one falling staircase per run) and each iteration's mean
    /// length (dashed, the paper's stability claim), for comparing runs.
    BestSoFarAndMean,
}

/// Plots lengths per iteration for each run, the optimum and the shown iteration; on a map
/// with terrain (`costed`) the values are path costs, and the axis says so.
pub fn convergence_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    curves: &[Curve<'_>],
    optimum: Option<f64>,
    shown: Option<usize>,
    style: PlotStyle,
    costed: bool,
) {
    let mut legend = Vec::new();
    for (curve, &color) in curves.iter().zip(RUN_COLORS.iter().cycle()) {
        let names: &[(&str, bool)] = match style {
            PlotStyle::BestAndMean => &[("best", false), ("mean", true)],
            PlotStyle::BestSoFarAndMean => &[("best so far", false), ("mean", true)],
        };
        for &(what, dashed) in names {
            legend.push(LegendEntry {
                name: format!("{} {what}", curve.name),
                color,
                dashed,
            });
        }
    }
    if optimum.is_some() {
        legend.push(LegendEntry {
            name: "A* optimum".to_owned(),
            color: OPTIMUM,
            dashed: false,
        });
    }
    legend_row(ui, &legend);
    with_readable_ticks(Plot::new(id.to_owned()))
        .x_axis_label("iteration")
        .include_x(0.0)
        .y_axis_label(if costed {
            "path cost (cells)"
        } else {
            "path length (cells)"
        })
        // Never squeezed to a strip: a panel holding the plot grows to this.
        .min_size(egui::vec2(64.0, CONVERGENCE_MIN_HEIGHT))
        .allow_scroll(false)
        .show(ui, |plot| {
            for (curve, &color) in curves.iter().zip(RUN_COLORS.iter().cycle()) {
                let points = |pick: fn(&IterationRecord) -> Option<f64>| {
                    curve
                        .session
                        .snapshots
                        .iter()
                        .filter_map(|f| pick(&f.record).map(|v| [f.record.iteration as f64, v]))
                        .collect::<Vec<[f64; 2]>>()
                };
                let (first, first_name): (fn(&IterationRecord) -> Option<f64>, _) = match style {
                    PlotStyle::BestAndMean => (|r| r.best, "best"),
                    PlotStyle::BestSoFarAndMean => (|r| r.best_so_far, "best so far"),
                };
                plot.line(
                    Line::new(
                        format!("{} {first_name}", curve.name),
                        PlotPoints::from(points(first)),
                    )
                    .color(color),
                );
                plot.line(
                    Line::new(
                        format!("{} mean", curve.name),
                        PlotPoints::from(points(|r| r.mean)),
                    )
                    .color(color)
                    .style(LineStyle::dashed_dense()),
                );
            }
            if let Some(optimum) = optimum {
                plot.hline(HLine::new("A* optimum", optimum).color(OPTIMUM));
            }
            if let Some(k) = shown {
                plot.vline(VLine::new("shown iteration", k as f64).color(SHOWN));
            }
        })
        .response
        // Named for screen readers (and the layout tests).
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "convergence plot"));
}

/// Plots, `height` points high, how many ants of each iteration reached the goal, per run
/// ("arrived m/M"): where classic ACO loses its ants and DIACO does not.
pub fn arrivals_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    curves: &[Curve<'_>],
    shown: Option<usize>,
    height: f32,
) {
    with_readable_ticks(Plot::new(id.to_owned()))
        .height(height)
        .include_x(0.0)
        .x_axis_label("iteration")
        .y_axis_label("ants arrived")
        .allow_scroll(false)
        .include_y(0.0)
        .show(ui, |plot| {
            for (curve, &color) in curves.iter().zip(RUN_COLORS.iter().cycle()) {
                let points: Vec<[f64; 2]> = curve
                    .session
                    .snapshots
                    .iter()
                    .map(|f| [f.record.iteration as f64, f.record.successes as f64])
                    .collect();
                plot.line(
                    Line::new(format!("{} arrived", curve.name), PlotPoints::from(points))
                        .color(color),
                );
            }
            if let Some(k) = shown {
                plot.vline(VLine::new("shown iteration", k as f64).color(SHOWN));
            }
        })
        .response
        // Named for screen readers (and the layout tests).
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "ants arrived plot"));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(low: f64, high: f64) -> [f64; 3] {
        readable_steps((low, high))
    }

    #[test]
    fn an_axis_gets_about_four_labels_at_round_steps() {
        assert_eq!(steps(0.0, 51.0), [2.0, 10.0, 20.0]);
        assert_eq!(steps(0.0, 200.0), [5.0, 10.0, 50.0]);
        let close = |got: [f64; 3], want: [f64; 3]| {
            got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12 * w)
        };
        assert!(close(steps(30.38, 30.44), [0.002, 0.01, 0.02]));
        assert!(close(steps(0.0, 1.0), [0.05, 0.1, 0.5]));
    }

    #[test]
    fn the_y_axis_of_a_convergence_plot_gets_a_label_every_ten_cells() {
        // Lengths from 30 to 70: 40, 50, 60, 70 rather than 40 and 60.
        assert_eq!(readable_steps_for((30.0, 70.0), Y_AXIS_TICKS)[2], 10.0);
    }
}
