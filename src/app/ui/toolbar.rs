//! The editing toolbar: tools, brush size and selection actions.

use crate::app::editor::Tool;
use crate::app::studio::Studio;

/// The toolbar above the map.
pub fn toolbar_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    // Wrapped, so a narrow window never makes the canvas wider than its panel.
    ui.horizontal_wrapped(|ui| {
        for tool in Tool::ALL {
            ui.selectable_value(&mut studio.tool, tool, tool.label())
                .on_hover_text(tool.help());
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut studio.brush, 0..=10).text("brush radius"))
            .on_hover_text("Brush radius in cells for Paint and Erase ([ and ])");
        if studio.selection.is_some() && ui.button("Clear selection (Delete)").clicked() {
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
