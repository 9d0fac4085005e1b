//! The colour legend of a heat map: the viridis bar with the values at five ticks (what a
//! colour means in τ, η or whatever the field is), the field's name and the scale.

use crate::render::colormap::{Scale, viridis};
use crate::render::layers::Legend;
use crate::render::raster::short_number;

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
    let values: Vec<String> = (0..TICKS)
        .map(|i| short_number(legend.range.value_at(i as f64 / (TICKS - 1) as f64)))
        .collect();
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Image,
            true,
            format!("{} legend {}", legend.label, values.join(" … ")),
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
