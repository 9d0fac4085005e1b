//! What each switch buys, as a chart: for "DIACO minus one" (`diaco` and each ablation) and
//! "ACO plus one" (`aco` and classic ACO with one of the paper's switches on), side by side
//! the mean gap to the A* optimum (quality) and the mean first-best and stable iterations
//! (speed: the paper's claim), each with its 95 % confidence interval over the seeds.

use crate::app::teaching::StatsRow;
use crate::plan::metrics::Statistics;
use crate::plan::params::{Switch, Switches, algorithm_switches, switches_name};

/// The two groups of the chart: their heading and the names of their rows, in order.
pub fn chart_groups() -> [(&'static str, Vec<String>); 2] {
    let minus_one = std::iter::once("diaco".to_owned())
        .chain(
            Switch::PAPER
                .iter()
                .map(|s| format!("diaco-no-{}", s.name().replace('_', "-"))),
        )
        .filter(|name| algorithm_switches(name).is_ok())
        .collect();
    let plus_one = std::iter::once("aco".to_owned())
        .chain(
            Switch::PAPER
                .iter()
                .map(|&s| switches_name(&Switches::only(&[s]))),
        )
        .collect();
    [("DIACO minus one", minus_one), ("ACO plus one", plus_one)]
}

/// One column of the chart: a mean over the seeds with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartMetric {
    /// The gap of the final best to the A* optimum, in percent (over the seeds that reached G).
    Gap,
    /// The first iteration whose best equals the run's final best (K + 1 for a failed run).
    FirstBest,
    /// The iteration from which the best never changed again (K + 1: never settled).
    Stable,
}

impl ChartMetric {
    /// The three columns, left to right.
    pub const ALL: [ChartMetric; 3] = [
        ChartMetric::Gap,
        ChartMetric::FirstBest,
        ChartMetric::Stable,
    ];

    /// The column's title; `compact`, one that fits the narrow columns of presentation mode.
    pub fn title(self, compact: bool) -> &'static str {
        match (self, compact) {
            (ChartMetric::Gap, false) => "gap to A* (%)",
            (ChartMetric::Gap, true) => "gap (%)",
            (ChartMetric::FirstBest, false) => "first best (iteration)",
            (ChartMetric::FirstBest, true) => "first best",
            (ChartMetric::Stable, false) => "stable (iteration)",
            (ChartMetric::Stable, true) => "stable",
        }
    }

    /// The short name in a bar's accessible label.
    fn short(self) -> &'static str {
        match self {
            ChartMetric::Gap => "gap",
            ChartMetric::FirstBest => "first best",
            ChartMetric::Stable => "stable",
        }
    }

    /// The mean and the half width of its 95 % confidence interval, if any run gave a value.
    pub fn of(self, stats: &Statistics) -> Option<(f64, Option<f64>)> {
        match self {
            ChartMetric::Gap => stats.gap_pct_mean.map(|mean| (mean, stats.gap_pct_ci95)),
            ChartMetric::FirstBest => stats.first_best_iter.map(|s| (s.mean, s.ci95)),
            ChartMetric::Stable => stats.stable_iter.map(|s| (s.mean, s.ci95)),
        }
    }

    /// The bars' colour.
    fn color(self) -> egui::Color32 {
        match self {
            ChartMetric::Gap => egui::Color32::from_rgb(31, 119, 180),
            ChartMetric::FirstBest => egui::Color32::from_rgb(230, 159, 0),
            ChartMetric::Stable => egui::Color32::from_rgb(0, 158, 115),
        }
    }

    /// The value as the chart writes it: `mean ± ci`.
    pub fn text(self, stats: &Statistics) -> String {
        self.text_with(stats, true)
    }

    /// The mean, with its interval (`mean ± half width`) when `with_interval`; "—" where no
    /// run gave a value.
    fn text_with(self, stats: &Statistics, with_interval: bool) -> String {
        match self.of(stats) {
            None => "—".to_owned(),
            Some((mean, ci)) => {
                let ci = ci
                    .filter(|_| with_interval)
                    .map_or_else(String::new, |ci| format!(" ± {ci:.1}"));
                format!("{mean:.1}{ci}")
            }
        }
    }
}

/// Height of one bar's row, in points.
const ROW: f32 = 18.0;
/// Width of the names' column, in points.
const NAME_WIDTH: f32 = 170.0;
/// Width of the numbers after each bar, in points.
const VALUE_WIDTH: f32 = 96.0;
/// Width of the numbers after each bar where the panel is too narrow for their intervals
/// (presentation mode): the mean alone, the interval in the row's tooltip.
const COMPACT_VALUE_WIDTH: f32 = 56.0;
/// Width of the success rate at the end of a row, in points.
const SUCCESS_WIDTH: f32 = 56.0;

/// Draws the chart of `rows` (the statistics table's) for runs of `iterations` iterations:
/// one row per configuration with three bars — the mean gap in percent, the mean first-best
/// iteration and the mean stable iteration — each with a whisker over its 95 % confidence
/// interval and its numbers, and the success rate at the end. Each column has one axis for
/// all its bars.
pub fn ablation_chart_ui(ui: &mut egui::Ui, rows: &[StatsRow], iterations: usize) {
    let groups = chart_groups();
    let find = |name: &str| rows.iter().find(|(n, _)| n == name).map(|(_, s)| s);
    let shown: Vec<&Statistics> = groups
        .iter()
        .flat_map(|(_, names)| names.iter())
        .filter_map(|name| find(name))
        .collect();
    let tops = ChartMetric::ALL.map(|metric| {
        shown
            .iter()
            .filter_map(|s| metric.of(s))
            .map(|(mean, ci)| mean + ci.unwrap_or(0.0))
            .fold(0.0_f64, f64::max)
            .max(1e-9)
    });
    let text_color = ui.visuals().text_color();
    let font = egui::TextStyle::Body.resolve(ui.style());
    ui.label(format!(
        "Means over the seeds with their 95 % confidence intervals (Student's t). Gap: over the seeds that reached G, shorter is better. First best and stable: the speed the paper claims (its ACO 211 and 428, DIACO 40); a run that never reached G or never settled counts as K + 1 = {}.",
        iterations + 1
    ));
    // The least width that shows every number; a narrower panel shows the means alone (the
    // intervals in each row's tooltip), and one narrower still scrolls sideways.
    let least = |value_width: f32| NAME_WIDTH + SUCCESS_WIDTH + 3.0 * (value_width + 40.0);
    let compact = ui.available_width() < least(VALUE_WIDTH);
    let value_width = if compact {
        COMPACT_VALUE_WIDTH
    } else {
        VALUE_WIDTH
    };
    let width = ui.available_width().max(least(value_width));
    let column = (width - NAME_WIDTH - SUCCESS_WIDTH) / 3.0;
    let (header, _) = ui.allocate_exact_size(egui::vec2(width, ROW), egui::Sense::hover());
    for (index, metric) in ChartMetric::ALL.into_iter().enumerate() {
        ui.painter_at(header).text(
            egui::pos2(
                header.left() + NAME_WIDTH + column * index as f32,
                header.center().y,
            ),
            egui::Align2::LEFT_CENTER,
            metric.title(compact),
            font.clone(),
            text_color,
        );
    }
    ui.painter_at(header).text(
        egui::pos2(header.right() - SUCCESS_WIDTH + 4.0, header.center().y),
        egui::Align2::LEFT_CENTER,
        "success",
        font.clone(),
        text_color,
    );
    for (heading, names) in &groups {
        ui.strong(*heading);
        for name in names {
            let Some(stats) = find(name) else {
                continue;
            };
            let (rect, response) =
                ui.allocate_exact_size(egui::vec2(width, ROW), egui::Sense::hover());
            let painter = ui.painter_at(rect);
            painter.text(
                rect.left_center(),
                egui::Align2::LEFT_CENTER,
                name,
                font.clone(),
                text_color,
            );
            for (index, metric) in ChartMetric::ALL.into_iter().enumerate() {
                let left = rect.left() + NAME_WIDTH + column * index as f32;
                let bar_width = (column - value_width - 8.0).max(20.0);
                let x_of = |value: f64| left + bar_width * (value.max(0.0) / tops[index]) as f32;
                if let Some((mean, ci)) = metric.of(stats) {
                    let bar = egui::Rect::from_min_max(
                        egui::pos2(left, rect.top() + 3.0),
                        egui::pos2(x_of(mean).max(left + 1.0), rect.bottom() - 3.0),
                    );
                    painter.rect_filled(bar, 0.0, metric.color());
                    if let Some(ci) = ci {
                        let (lo, hi) = (x_of(mean - ci), x_of(mean + ci));
                        let y = rect.center().y;
                        let stroke = egui::Stroke::new(1.5, text_color);
                        painter.line_segment([egui::pos2(lo, y), egui::pos2(hi, y)], stroke);
                        for x in [lo, hi] {
                            painter.line_segment(
                                [egui::pos2(x, y - 4.0), egui::pos2(x, y + 4.0)],
                                stroke,
                            );
                        }
                    }
                }
                painter.text(
                    egui::pos2(left + bar_width + 6.0, rect.center().y),
                    egui::Align2::LEFT_CENTER,
                    metric.text_with(stats, !compact),
                    font.clone(),
                    text_color,
                );
            }
            let success = format!("{:.0} %", 100.0 * stats.success_rate);
            painter.text(
                egui::pos2(rect.right() - SUCCESS_WIDTH + 4.0, rect.center().y),
                egui::Align2::LEFT_CENTER,
                &success,
                font.clone(),
                text_color,
            );
            let label = ChartMetric::ALL
                .map(|metric| format!("{} {}", metric.short(), metric.text(stats)))
                .join(" · ");
            let full = format!("{name}: {label} · success {success}");
            response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, &full));
            if compact {
                response.on_hover_text(full);
            }
        }
    }
}
