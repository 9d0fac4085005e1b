//! What each switch buys, as a chart: the mean gap to the A* optimum over the seeds with its
//! 95 % confidence interval, for "DIACO minus one" (`diaco` and each ablation) and "ACO plus
//! one" (`aco` and classic ACO with one of the paper's switches on).

use crate::app::planning::StatsRow;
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

/// Height of one bar's row, in points.
const ROW: f32 = 18.0;
/// Width of the names' column, in points.
const NAME_WIDTH: f32 = 170.0;
/// Width of the numbers after the bars, in points.
const VALUE_WIDTH: f32 = 190.0;
const BAR: egui::Color32 = egui::Color32::from_rgb(31, 119, 180);

/// Draws the chart of `rows` (the statistics table's): one horizontal bar per configuration,
/// its length the mean gap in percent, a whisker over the 95 % confidence interval, and the
/// numbers and the success rate after it. Every bar shares one axis.
pub fn ablation_chart_ui(ui: &mut egui::Ui, rows: &[StatsRow]) {
    let groups = chart_groups();
    let find = |name: &str| rows.iter().find(|(n, _)| n == name).map(|(_, s)| s);
    let top = groups
        .iter()
        .flat_map(|(_, names)| names.iter())
        .filter_map(|name| find(name))
        .filter_map(|s| Some(s.gap_pct_mean? + s.gap_pct_ci95.unwrap_or(0.0)))
        .fold(0.0_f64, f64::max)
        .max(1e-9);
    let text_color = ui.visuals().text_color();
    let font = egui::TextStyle::Body.resolve(ui.style());
    ui.label("Mean gap to the A* optimum in % over the seeds (shorter is better); the whisker is the 95 % confidence interval of the mean (Student's t over the seeds that reached G).");
    for (heading, names) in &groups {
        ui.strong(*heading);
        for name in names {
            let Some(stats) = find(name) else {
                continue;
            };
            let width = ui.available_width().max(NAME_WIDTH + VALUE_WIDTH + 80.0);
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
            let bar_left = rect.left() + NAME_WIDTH;
            let bar_width = (rect.width() - NAME_WIDTH - VALUE_WIDTH).max(40.0);
            let x_of = |gap: f64| bar_left + bar_width * (gap.max(0.0) / top) as f32;
            let success = format!("success {:.0} %", 100.0 * stats.success_rate);
            let text = match (stats.gap_pct_mean, stats.gap_pct_ci95) {
                (Some(gap), ci) => {
                    let bar = egui::Rect::from_min_max(
                        egui::pos2(bar_left, rect.top() + 3.0),
                        egui::pos2(x_of(gap).max(bar_left + 1.0), rect.bottom() - 3.0),
                    );
                    painter.rect_filled(bar, 0.0, BAR);
                    if let Some(ci) = ci {
                        let (lo, hi) = (x_of(gap - ci), x_of(gap + ci));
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
                    let ci = ci.map_or_else(String::new, |ci| format!(" ± {ci:.1}"));
                    format!("{gap:.1} %{ci} · {success}")
                }
                (None, _) => format!("no run reached G · {success}"),
            };
            painter.text(
                egui::pos2(rect.right() - VALUE_WIDTH + 8.0, rect.center().y),
                egui::Align2::LEFT_CENTER,
                &text,
                font.clone(),
                text_color,
            );
            response.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::Image, true, format!("{name}: gap {text}"))
            });
        }
    }
}
