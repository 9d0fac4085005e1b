//! The planner panel: algorithm, every parameter with its formula as a tooltip, the DIACO
//! switches, seed, and Run / Pause / Step / Reset.

use super::widgets::drag_row;
use crate::app::studio::{Algorithm, Studio};
use crate::app::teaching::{param_doc, switch_text};
use crate::plan::params::{
    CLASSIC_REAL_PARAMETERS, Parameters, REAL_PARAMETERS, RealParameter, Switch, algorithm_switches,
};

/// A labelled number field with the parameter's formula as tooltip.
fn number_row<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    name: &str,
    value: &mut T,
    range: std::ops::RangeInclusive<T>,
    speed: f64,
) -> bool {
    let doc = param_doc(name);
    let label = doc.map_or(name, |d| d.symbol);
    drag_row(
        ui,
        &format!("{label} ({name})"),
        value,
        range,
        speed,
        doc.map(|d| d.text),
    )
}

/// A drag row for each of `reals`, within the range `Parameters::validate` allows.
fn real_rows(ui: &mut egui::Ui, params: &mut Parameters, reals: &[RealParameter]) -> bool {
    let mut changed = false;
    for real in reals {
        let (range, step) = (real.drag_range(), real.drag_step);
        changed |= number_row(ui, real.name, (real.field)(params), range, step);
    }
    changed
}

fn parameters_ui(ui: &mut egui::Ui, params: &mut Parameters) -> bool {
    let mut changed = false;
    changed |= number_row(ui, "ants", &mut params.ants, 1..=2000, 1.0);
    changed |= number_row(ui, "iterations", &mut params.iterations, 1..=5000, 1.0);
    let (classic, diaco) = REAL_PARAMETERS.split_at(CLASSIC_REAL_PARAMETERS);
    changed |= real_rows(ui, params, classic);
    egui::CollapsingHeader::new("DIACO constants")
        .default_open(false)
        .show(ui, |ui| {
            changed |= real_rows(ui, params, diaco);
            changed |= number_row(ui, "fan", &mut params.fan, 1..=5, 2.0);
            changed |= number_row(ui, "patience", &mut params.patience, 1..=5000, 1.0);
        });
    changed |= ui
        .checkbox(&mut params.allow_corner_cutting, "Allow corner cutting")
        .on_hover_text("Diagonal moves past obstacle corners (the classic MATLAB rule). Off: a diagonal needs both orthogonal neighbours free.")
        .changed();
    changed
}

/// The switch checkboxes; `enabled` is false for ACO, which runs with every switch off.
pub fn switches_ui(ui: &mut egui::Ui, params: &mut Parameters, enabled: bool) -> bool {
    let mut changed = false;
    ui.add_enabled_ui(enabled, |ui| {
        for switch in Switch::ALL {
            let mut on = params.switches.get(switch);
            let ours = !Switch::PAPER.contains(&switch);
            let label = if ours {
                format!("{} (ours)", switch.name())
            } else {
                switch.name().to_owned()
            };
            if ui
                .checkbox(&mut on, label)
                .on_hover_text(switch_text(switch))
                .changed()
            {
                params.switches.set(switch, on);
                changed = true;
            }
        }
    });
    changed
}

/// The whole planner panel.
pub fn planner_panel_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("Planner");
    let mut changed = false;
    egui::ComboBox::from_label("Algorithm")
        .selected_text(studio.planner.algorithm.label())
        .show_ui(ui, |ui| {
            for algorithm in Algorithm::ALL {
                changed |= ui
                    .selectable_value(&mut studio.planner.algorithm, algorithm, algorithm.label())
                    .changed();
            }
        });
    ui.horizontal(|ui| {
        let label = ui.label("Seed");
        changed |= ui
            .add(egui::DragValue::new(&mut studio.planner.seed))
            .labelled_by(label.id)
            .on_hover_text("The random seed: the same map, parameters and seed give the same run, bit for bit.")
            .changed();
    });
    ui.horizontal(|ui| {
        if ui
            .button("Run")
            .on_hover_text("Plan (Space plays/pauses)")
            .clicked()
        {
            studio.run();
        }
        if ui.button("Pause").clicked() {
            studio.pause();
        }
        if ui
            .button("Step")
            .on_hover_text("One iteration (→)")
            .clicked()
        {
            studio.step();
        }
        if ui
            .button("Reset")
            .on_hover_text("Cancel the run and forget it")
            .clicked()
        {
            studio.reset();
        }
    });
    if let Some(session) = &studio.planner.session {
        let done = session.frames.len();
        ui.add(
            egui::ProgressBar::new(done as f32 / session.iterations.max(1) as f32)
                .text(format!("iteration {done} / {}", session.iterations)),
        );
        if studio.planner_is_stale() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "The map changed since this run: Run starts a new one.",
            );
        }
    }
    if let Some(failure) = studio.planner_failure() {
        ui.colored_label(ui.visuals().error_fg_color, failure.to_owned());
    }
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        let is_aco = studio.planner.algorithm == Algorithm::Aco;
        if studio.planner.algorithm != Algorithm::Astar {
            ui.horizontal(|ui| {
                ui.label("Switches");
                ui.add_enabled_ui(!is_aco, |ui| {
                    for (preset, tip) in [
                        ("diaco", "The paper's six improvements (faithful DIACO)."),
                        ("diaco+", "The paper's six and ours: straightening, backtracking, obstacle-aware distances, the progress heuristic, dead-end filling, the step budget and the early stop — the colony for large maps."),
                    ] {
                        if ui.small_button(preset).on_hover_text(tip).clicked()
                            && let Ok(switches) = algorithm_switches(preset)
                        {
                            studio.planner.params.switches = switches;
                            changed = true;
                        }
                    }
                });
            });
            changed |= switches_ui(ui, &mut studio.planner.params, !is_aco);
            ui.separator();
            changed |= parameters_ui(ui, &mut studio.planner.params);
        }
    });
    if changed && studio.planner.session.is_some() {
        // New settings make a new run; the old one would no longer match the panel.
        studio.reset();
    }
}
