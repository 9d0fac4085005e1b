//! The editing toolbar: tools, brush size and selection actions.

use crate::app::commands::{Command, with_keys};
use crate::app::editor::{TerrainShape, Tool};
use crate::app::studio::Studio;

/// The Terrain tool's shape and class (the number keys pick the class too).
fn terrain_pen_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.separator();
    for shape in TerrainShape::ALL {
        ui.selectable_value(&mut studio.terrain_pen.shape, shape, shape.label());
    }
    ui.separator();
    let classes = studio.doc.map().terrain().classes().to_vec();
    for (index, class) in classes.iter().enumerate() {
        ui.selectable_value(
            &mut studio.terrain_pen.cost,
            class.cost,
            format!("{} {}", index + 1, class.name),
        )
        .on_hover_text(format!(
            "paint {} (cost {}): a move between cells of costs a and b costs d · (a + b) / 2 (key {})",
            class.name,
            class.cost,
            index + 1
        ));
    }
}

/// The toolbar above the map.
pub fn toolbar_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    // Wrapped, so a narrow window never makes the canvas wider than its panel.
    ui.horizontal_wrapped(|ui| {
        for tool in Tool::ALL {
            ui.selectable_value(&mut studio.tool, tool, tool.label())
                .on_hover_text(with_keys(ui.ctx(), tool.help(), &[Command::UseTool(tool)]));
        }
        if studio.tool == Tool::Terrain {
            terrain_pen_ui(ui, studio);
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut studio.brush, 0..=10).text("brush radius"))
            .on_hover_text(with_keys(
                ui.ctx(),
                "Brush radius in cells for Paint and Erase",
                &[Command::BrushSmaller, Command::BrushLarger],
            ));
        if studio.selection.is_some()
            && ui
                .button("Clear selection")
                .on_hover_text(with_keys(
                    ui.ctx(),
                    "Free every cell of the selection",
                    &[Command::ClearSelection],
                ))
                .clicked()
        {
            studio.clear_selection();
        }
        ui.separator();
        if ui
            .add_enabled(studio.doc.can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            studio.undo();
        }
        if ui
            .add_enabled(studio.doc.can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            studio.redo();
        }
    });
}
