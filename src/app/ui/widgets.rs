//! Small widgets shared by the panels.

/// A label and a number field it names (for AccessKit and the tests), with `help` as the
/// field's tooltip; returns whether the value changed.
pub fn drag_row<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut T,
    range: std::ops::RangeInclusive<T>,
    speed: f64,
    help: Option<&str>,
) -> bool {
    ui.horizontal(|ui| {
        let label_response = ui.label(label);
        let response = ui
            .add(egui::DragValue::new(value).range(range).speed(speed))
            .labelled_by(label_response.id);
        let response = match help {
            Some(help) => response.on_hover_text(help),
            None => response,
        };
        response.changed()
    })
    .inner
}
