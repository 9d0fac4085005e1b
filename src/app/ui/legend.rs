//! The colour legend of a heat map: the viridis bar with the values at five ticks (what a
//! colour means in τ, η or whatever the field is), the field's name and the scale.

use crate::render::colormap::{Scale, viridis};
use crate::render::layers::{LayerSet, Legend, PathStyle};

/// How many values the legend writes under its bar.
const TICKS: usize = 5;

/// Draws `legend` in one band: its label and scale on the left, the colour bar over the rest
/// of the width and the value at each of [`TICKS`] evenly spaced positions under it.
pub fn colour_legend_ui(ui: &mut egui::Ui, legend: &Legend) {
    let scale = match legend.range.scale {
        Scale::Linear => "linear",
        Scale::Log => "log",
    };
    ui.horizontal(|ui| {
        ui.label(format!("{} ({scale})", legend.label));
        ui.vertical(|ui| colour_bar_ui(ui, legend));
    });
}

/// The colour bar of `legend` with its tick values under it.
fn colour_bar_ui(ui: &mut egui::Ui, legend: &Legend) {
    let width = ui.available_width().max(80.0);
    let (rect, response) = ui.allocate_exact_size(egui::vec2(width, 10.0), egui::Sense::hover());
    let steps = 64;
    for step in 0..steps {
        let t = step as f64 / (steps - 1) as f64;
        let [r, g, b, _] = viridis(t);
        let x0 = rect.left() + rect.width() * step as f32 / steps as f32;
        let x1 = rect.left() + rect.width() * (step + 1) as f32 / steps as f32;
        ui.painter().rect_filled(
            egui::Rect::from_x_y_ranges(x0..=x1, rect.y_range()),
            0.0,
            egui::Color32::from_rgb(r, g, b),
        );
    }
    let values = tick_labels(
        &(0..TICKS)
            .map(|i| legend.range.value_at(i as f64 / (TICKS - 1) as f64))
            .collect::<Vec<f64>>(),
    );
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Image,
            true,
            format!(
                "{} legend {}",
                legend.label,
                values
                    .iter()
                    .filter(|label| !label.is_empty())
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(" … ")
            ),
        )
    });
    let font = egui::TextStyle::Small.resolve(ui.style());
    let color = ui.visuals().text_color();
    let (ticks_rect, _) =
        ui.allocate_exact_size(egui::vec2(width, font.size + 4.0), egui::Sense::hover());
    for (i, text) in values.into_iter().enumerate() {
        let t = i as f32 / (TICKS - 1) as f32;
        let x = ticks_rect.left() + ticks_rect.width() * t;
        let align = match i {
            0 => egui::Align2::LEFT_TOP,
            i if i == TICKS - 1 => egui::Align2::RIGHT_TOP,
            _ => egui::Align2::CENTER_TOP,
        };
        ui.painter().text(
            egui::pos2(x, ticks_rect.top()),
            align,
            text,
            font.clone(),
            color,
        );
    }
}

/// The fewest significant digits (2 to 6) that tell each tick from its neighbours: a narrow
/// range such as 0.0100 … 0.0104 read "1.0e-2" five times at two. A field of one value (τ(0)
/// before any deposit) gets one label, at the left, saying so.
fn tick_labels(values: &[f64]) -> Vec<String> {
    if let Some(&first) = values.first()
        && values.iter().all(|&v| v == first)
    {
        let mut labels = vec![String::new(); values.len()];
        labels[0] = format!("{} in every cell", with_significant_digits(first, 2));
        return labels;
    }
    let at = |digits| -> Vec<String> {
        values
            .iter()
            .map(|&v| with_significant_digits(v, digits))
            .collect()
    };
    // Equal values (a field not yet changed) may read alike; different ones may not.
    let tells_apart = |labels: &Vec<String>| {
        labels
            .windows(2)
            .zip(values.windows(2))
            .all(|(text, value)| value[0] == value[1] || text[0] != text[1])
    };
    (2..=6).map(at).find(tells_apart).unwrap_or_else(|| at(6))
}

/// `value` with `digits` significant digits: fixed-point from 0.01 to 9999, else scientific.
fn with_significant_digits(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    if (-2..4).contains(&magnitude) {
        let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.*e}", digits - 1)
    }
}

/// The key of the path colours on the maps: one sample line per path layer that is on, in
/// the colour and width the layer draws with (`PathStyle::stroke`).
pub fn path_key_ui(ui: &mut egui::Ui, layers: &LayerSet) {
    let entries = [
        (layers.best_so_far, PathStyle::BestSoFar, "best so far"),
        (
            layers.iteration_best,
            PathStyle::IterationBest,
            "iteration best",
        ),
        (
            layers.iteration_worst,
            PathStyle::IterationWorst,
            "iteration worst",
        ),
        (layers.optimal, PathStyle::Optimal, "A* optimum"),
        (layers.ant_paths, PathStyle::Ant, "ants that arrived"),
        (layers.ant_paths, PathStyle::DeadAnt, "ants that died"),
    ];
    let shown: Vec<(PathStyle, &str)> = entries
        .into_iter()
        .filter(|(on, _, _)| *on)
        .map(|(_, style, name)| (style, name))
        .collect();
    if shown.is_empty() {
        return;
    }
    let response = ui
        .horizontal_wrapped(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            ui.small("Paths:");
            for (style, name) in &shown {
                let ([r, g, b, a], width_cells) = style.stroke();
                let size = egui::vec2(22.0, ui.text_style_height(&egui::TextStyle::Small));
                let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
                // A thin layer's translucent stroke would vanish in a key: at least 2 points,
                // at least half opaque.
                let stroke = egui::Stroke::new(
                    (width_cells as f32 * 16.0).max(2.0),
                    egui::Color32::from_rgba_unmultiplied(r, g, b, a.max(160)),
                );
                ui.painter()
                    .line_segment([rect.left_center(), rect.right_center()], stroke);
                ui.small(*name);
                ui.add_space(6.0);
            }
        })
        .response;
    let names: Vec<&str> = shown.iter().map(|(_, name)| *name).collect();
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Image,
            true,
            format!("path key: {}", names.join(", ")),
        )
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_of_a_narrow_range_differ_and_a_wide_one_stays_short() {
        let narrow = [0.0100, 0.0101, 0.0102, 0.0103, 0.0104];
        assert_eq!(
            tick_labels(&narrow),
            ["0.0100", "0.0101", "0.0102", "0.0103", "0.0104"]
        );
        assert_eq!(
            tick_labels(&[0.006, 0.06, 0.6, 6.0, 59.98]),
            ["6.0e-3", "0.060", "0.60", "6.0", "60"]
        );
        assert_eq!(tick_labels(&[1.0, 1.5, 2.0]), ["1.0", "1.5", "2.0"]);
        assert_eq!(
            tick_labels(&[0.01; 3]),
            ["0.010 in every cell", "", ""],
            "a flat field reads once, short"
        );
        assert_eq!(with_significant_digits(0.0, 3), "0");
    }
}
