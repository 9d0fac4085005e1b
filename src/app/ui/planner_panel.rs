//! The planner panel: algorithm, every parameter with its formula as a tooltip, the DIACO
//! switches, seed, and Run / Pause / Step / Reset.

use super::widgets::param_row;
use crate::app::commands::{Command, with_keys};
use crate::app::planning::Algorithm;
use crate::app::planning::run_report::NoticeKind;
use crate::app::studio::Studio;
use crate::app::teaching::switch_labels::switch_label;
use crate::plan::params::{
    ALLOW_CORNER_CUTTING, CLASSIC_PARAMETERS, COLONY_CONSTANTS, PLANNER_PARAMETERS, Parameters,
    Switch, algorithm_switches,
};
use crate::settings::{Kind, Param};

/// A row for each of `rows`, labelled with its symbol and name: a drag field within the range
/// `Parameters::validate` allows, or for the diffusion fan a choice of its sector counts.
fn parameter_rows(ui: &mut egui::Ui, params: &mut Parameters, rows: &[Param<Parameters>]) {
    for param in rows {
        let label = format!("{} ({})", param.label, param.name);
        match param.kind {
            Kind::Choice { names, get, set } => {
                ui.horizontal(|ui| {
                    let text = ui.label(&label);
                    let current = get(params);
                    egui::ComboBox::from_id_salt(param.name)
                        .selected_text(current.as_str())
                        .show_ui(ui, |ui| {
                            for (index, name) in names.iter().enumerate() {
                                if ui.selectable_label(current == *name, *name).clicked() {
                                    set(params, index);
                                }
                            }
                        })
                        .response
                        .labelled_by(text.id)
                        .on_hover_text(param.tooltip());
                });
            }
            _ => {
                param_row(ui, &label, param, params);
            }
        }
    }
}

fn parameters_ui(ui: &mut egui::Ui, params: &mut Parameters) {
    let (classic, rest) = PLANNER_PARAMETERS.split_at(CLASSIC_PARAMETERS);
    parameter_rows(ui, params, classic);
    egui::CollapsingHeader::new("DIACO constants")
        .default_open(false)
        .show(ui, |ui| {
            parameter_rows(ui, params, &rest[..COLONY_CONSTANTS]);
        });
    param_row(
        ui,
        ALLOW_CORNER_CUTTING.label,
        &ALLOW_CORNER_CUTTING,
        params,
    );
}

/// The switch checkboxes; `enabled` is false for ACO, which runs with every switch off.
pub fn switches_ui(ui: &mut egui::Ui, params: &mut Parameters, enabled: bool) {
    ui.add_enabled_ui(enabled, |ui| {
        for switch in Switch::ALL {
            let mut on = params.switches.get(switch);
            if ui
                .checkbox(&mut on, switch_label(switch))
                .on_hover_text(switch.teaching())
                .changed()
            {
                params.switches.set(switch, on);
            }
        }
    });
}

/// The whole planner panel.
pub fn planner_panel_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("Planner");
    egui::ComboBox::from_label("Algorithm")
        .selected_text(studio.planner.algorithm.label())
        .show_ui(ui, |ui| {
            for algorithm in Algorithm::ALL {
                ui.selectable_value(&mut studio.planner.algorithm, algorithm, algorithm.label());
            }
        });
    ui.horizontal(|ui| {
        let label = ui.label("Seed");
        ui.add(egui::DragValue::new(&mut studio.planner.seed))
            .labelled_by(label.id)
            .on_hover_text("The random seed: the same map, parameters and seed give the same run, bit for bit.");
    });
    ui.horizontal(|ui| {
        if ui
            .button("Run")
            .on_hover_text(with_keys(
                ui.ctx(),
                "Plan; the key plays and pauses",
                &[Command::PlayIterations],
            ))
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
    run_report_ui(ui, studio);
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        let is_aco = studio.planner.algorithm == Algorithm::Aco;
        if studio.planner.algorithm != Algorithm::Astar {
            ui.horizontal(|ui| {
                ui.label("Switches");
                // Classic ACO has no switches: a preset picks DIACO with them.
                let picks_diaco = if is_aco { " Selects DIACO." } else { "" };
                for (preset, tip) in [
                    ("diaco", "The paper's six improvements (faithful DIACO)."),
                    ("diaco+", "The paper's six and ours: straightening, backtracking, obstacle-aware distances, the progress heuristic, dead-end filling, the step budget and the early stop — the colony for large maps."),
                ] {
                    if ui
                        .small_button(preset)
                        .on_hover_text(format!("{tip}{picks_diaco}"))
                        .clicked()
                        && let Ok(switches) = algorithm_switches(preset)
                    {
                        studio.planner.algorithm = Algorithm::Diaco;
                        studio.planner.params.switches = switches;
                    }
                }
            });
            switches_ui(ui, &mut studio.planner.params, !is_aco);
            ui.separator();
            parameters_ui(ui, &mut studio.planner.params);
        }
    });
    // A changed setting leaves the run on screen, marked stale (see `Studio::planner_staleness`),
    // until the next Run.
}

/// Rows of text the notice under the run's numbers always takes, so the switches below never
/// move when the notice changes.
const NOTICE_ROWS: f32 = 5.0;

/// The run's progress, its numbers (best length, gap to A*, iteration found) and a notice, in
/// a block of fixed height.
fn run_report_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let (done, total) = studio
        .planner
        .session
        .as_ref()
        .map_or((0, studio.planner.params.iterations), |s| {
            (s.snapshots.len(), s.iterations)
        });
    let bar_text = if studio.planner.session.is_some() {
        format!("iteration {done} / {total}")
    } else {
        "no run yet".to_owned()
    };
    ui.add(egui::ProgressBar::new(done as f32 / total.max(1) as f32).text(bar_text));
    let report = studio.run_report();
    let dash = || "—".to_owned();
    egui::Grid::new("run-report").num_columns(2).show(ui, |ui| {
        ui.label("best length");
        ui.monospace(report.best_length.map_or_else(dash, |b| format!("{b:.3}")));
        ui.end_row();
        if studio.doc.map().has_costs() {
            ui.label("best cost");
            ui.monospace(report.best.map_or_else(dash, |b| format!("{b:.3}")))
                .on_hover_text("the path's terrain cost: each move costs d · (c_i + c_j) / 2");
            ui.end_row();
        }
        ui.label("gap to A*");
        ui.monospace(report.gap_pct.map_or_else(dash, |g| format!("{g:.2} %")));
        ui.end_row();
        ui.label("found in iteration");
        ui.monospace(report.found_in.map_or_else(dash, |k| k.to_string()));
        ui.end_row();
    });
    if studio.layers.footprint_band
        && let Some(near) = studio.shown_path_too_near()
    {
        let need = studio.footprint_lethal_m().unwrap_or(0.0);
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!("Not walkable: {near} cells of this path lie nearer an obstacle than the robot's {need:.2} m"),
        )
        .on_hover_text("The planners plan for a point. The Robot tab plans the walk again for the robot's footprint (View ▸ Robot footprint band shows where it cannot go).");
    }
    let height = NOTICE_ROWS * ui.text_style_height(&egui::TextStyle::Body);
    let width = ui.available_width();
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::hover());
    if let Some(notice) = report.notice {
        let color = match notice.kind {
            NoticeKind::Info => ui.visuals().weak_text_color(),
            NoticeKind::Warning => ui.visuals().warn_fg_color,
            NoticeKind::Error => ui.visuals().error_fg_color,
        };
        let mut block = ui.new_child(egui::UiBuilder::new().max_rect(rect));
        block.set_clip_rect(rect.intersect(ui.clip_rect()));
        block.add(egui::Label::new(egui::RichText::new(notice.text).color(color)).wrap());
    }
}
