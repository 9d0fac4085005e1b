//! Small widgets shared by the panels.

use crate::settings::{Kind, Param};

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

/// The row of one parameter of `params`, labelled `label`, from its descriptor: a drag field
/// over exactly the range validation allows ([`Param::drag_range`]) or a checkbox, with the
/// descriptor's tooltip; returns whether the value changed. Choices get no row here: each panel
/// words its own options.
pub fn param_row<P>(ui: &mut egui::Ui, label: &str, param: &Param<P>, params: &mut P) -> bool {
    match (param.kind, param.drag_range()) {
        (Kind::Real { get, set, .. }, Some(range)) => {
            drag_param(ui, label, param, params, (get, set), range)
        }
        (Kind::Count { get, set, .. }, Some(range)) => {
            let range = *range.start() as usize..=*range.end() as usize;
            drag_param(ui, label, param, params, (get, set), range)
        }
        (Kind::Switch { get, set }, _) => {
            let mut on = get(params);
            let changed = ui
                .checkbox(&mut on, label)
                .on_hover_text(param.tooltip())
                .changed();
            if changed {
                set(params, on);
            }
            changed
        }
        _ => false,
    }
}

/// How a drag row reads and writes its value.
type Accessors<P, T> = (fn(&P) -> T, fn(&mut P, T));

/// A drag row over `range` for the value `get` reads and `set` writes, with the tooltip of
/// `param`; returns whether the value changed.
fn drag_param<P, T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    label: &str,
    param: &Param<P>,
    params: &mut P,
    (get, set): Accessors<P, T>,
    range: std::ops::RangeInclusive<T>,
) -> bool {
    let mut value = get(params);
    let tooltip = param.tooltip();
    let changed = drag_row(
        ui,
        label,
        &mut value,
        range,
        param.drag_step(),
        Some(&tooltip),
    );
    if changed {
        set(params, value);
    }
    changed
}
