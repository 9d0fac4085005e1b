//! The convergence plot (the paper's Figure 9): best and mean length per iteration, and the
//! A* optimum as a line.

use egui_plot::{HLine, Legend, Line, Plot, PlotPoints, VLine};

use crate::app::planner::PlannerSession;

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
    /// The best length so far: one falling staircase per run, for comparing runs.
    BestSoFar,
}

/// Plots lengths per iteration for each run, the optimum and the shown iteration.
pub fn convergence_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    curves: &[Curve<'_>],
    optimum: Option<f64>,
    shown: Option<usize>,
    style: PlotStyle,
) {
    Plot::new(id.to_owned())
        .legend(Legend::default())
        .x_axis_label("iteration")
        .y_axis_label("path length (cells)")
        .allow_scroll(false)
        .show(ui, |plot| {
            for curve in curves {
                let points = |pick: fn(&crate::plan::history::IterationRecord) -> Option<f64>| {
                    curve
                        .session
                        .frames
                        .iter()
                        .filter_map(|f| pick(&f.record).map(|v| [f.record.iteration as f64, v]))
                        .collect::<Vec<[f64; 2]>>()
                };
                match style {
                    PlotStyle::BestAndMean => {
                        plot.line(Line::new(
                            format!("{} best", curve.name),
                            PlotPoints::from(points(|r| r.best)),
                        ));
                        plot.line(Line::new(
                            format!("{} mean", curve.name),
                            PlotPoints::from(points(|r| r.mean)),
                        ));
                    }
                    PlotStyle::BestSoFar => {
                        plot.line(Line::new(
                            format!("{} best so far", curve.name),
                            PlotPoints::from(points(|r| r.best_so_far)),
                        ));
                    }
                }
            }
            if let Some(optimum) = optimum {
                plot.hline(HLine::new("A* optimum", optimum));
            }
            if let Some(k) = shown {
                plot.vline(VLine::new("shown iteration", k as f64));
            }
        });
}
