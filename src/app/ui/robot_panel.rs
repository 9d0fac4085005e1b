//! The Robot tab's panel: what is walked, the paper's two presets, every gait parameter with
//! its meaning as a tooltip, the simulation settings, the gait check, Simulate / Cancel with
//! progress, the run's summary and the exports.

use super::widgets::{drag_row, param_row};
use crate::app::commands::{Command, with_keys};
use crate::app::robot::RobotChoice;
use crate::app::robot::simulation::SimState;
use crate::app::robot::walk::WalkSource;
use crate::app::studio::Studio;
use crate::gait::preset::Preset;
use crate::gait::{GAIT_PARAMETERS, GaitParams, TurnMode};
use crate::settings::{Kind, Param};
use crate::sim::{DURATION_S, FEEDBACK, FOOT_SPRING, Summary};
use crate::walk::Footprint;

/// The gait parameters, each from its descriptor in [`GAIT_PARAMETERS`]; returns whether one
/// changed.
fn gait_params_ui(ui: &mut egui::Ui, params: &mut GaitParams) -> bool {
    let mut changed = false;
    for param in &GAIT_PARAMETERS {
        changed |= match param.kind {
            Kind::Choice { .. } => turn_mode_ui(ui, param, params),
            _ => param_row(ui, param.label, param, params),
        };
    }
    changed
}

/// How corners are turned, with a tooltip for each way; returns whether it changed.
fn turn_mode_ui(ui: &mut egui::Ui, param: &Param<GaitParams>, params: &mut GaitParams) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        let label = ui.label(param.label);
        egui::ComboBox::from_id_salt("turn-mode")
            .selected_text(match params.turn {
                TurnMode::InPlace => "in place",
                TurnMode::Blended => "blended",
            })
            .show_ui(ui, |ui| {
                changed |= ui
                    .selectable_value(&mut params.turn, TurnMode::InPlace, "in place")
                    .on_hover_text("Stop at each corner and turn on the spot (the paper)")
                    .changed();
                changed |= ui
                    .selectable_value(&mut params.turn, TurnMode::Blended, "blended")
                    .on_hover_text("Arcs of radius S / theta_max where both segments have room and the arc keeps the clearance; elsewhere in place")
                    .changed();
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(param.tooltip());
    });
    changed
}

/// The run's summary, a line per figure.
fn summary_ui(ui: &mut egui::Ui, summary: &Summary) {
    let status = match summary.status {
        crate::sim::Status::Completed => "completed",
        crate::sim::Status::Fell => "fell",
        crate::sim::Status::NonFinite => "non-finite state",
        crate::sim::Status::Stopped => "cancelled",
    };
    // The real-time factor depends on the machine: a tooltip, so pictures of the tab compare.
    ui.label(format!(
        "{status} after {:.1} s simulated",
        summary.sim_time_s
    ))
    .on_hover_text(format!(
        "{:.1} s of wall time, {:.1}x real time ({} physics steps of {:.5} s, {} substep(s) of {} solver iterations)",
        summary.wall_time_s,
        summary.real_time_factor,
        summary.steps,
        summary.step_s,
        summary.substeps,
        summary.solver_iterations
    ));
    let failures = summary.failures();
    if failures.is_empty() {
        ui.label(if summary.reached_goal == Some(true) {
            "Walk OK: the robot reached the goal"
        } else {
            "Walk OK: upright, no obstacle touched"
        });
    } else {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("The walk failed: {}", failures.join(", ")),
        );
    }
    ui.label(match summary.yaw_ratio_percent {
        Some(ratio) => format!(
            "yaw {:.1} of {:.1} deg commanded ({ratio:.1} %)",
            summary.achieved_yaw_deg, summary.commanded_yaw_deg
        ),
        None => format!("yaw {:.1} deg", summary.achieved_yaw_deg),
    });
    if !summary.per_cycle_yaw_deg.is_empty() {
        let cycles: Vec<String> = summary
            .per_cycle_yaw_deg
            .iter()
            .take(8)
            .map(|c| c.map_or_else(|| "-".to_owned(), |d| format!("{d:.1}")))
            .collect();
        let more = if summary.per_cycle_yaw_deg.len() > 8 {
            ", ..."
        } else {
            ""
        };
        ui.label(format!("per cycle: {}{more} deg", cycles.join(", ")));
    }
    ui.label(format!(
        "max tilt {:.1} deg; body {:.3} to {:.3} m (nominal {:.2})",
        summary.max_tilt_deg,
        summary.min_body_height_m,
        summary.max_body_height_m,
        summary.nominal_height_m
    ));
    ui.label(format!(
        "path deviation max {:.3} m, mean {:.3} m; {}",
        summary.max_path_deviation_m,
        summary.mean_path_deviation_m,
        summary.obstacle_contacts_text()
    ));
}

/// A wall-clock time to read at a glance: `0.4 s`, `12 s`, `3 min 05 s`.
fn wall_time(seconds: f64) -> String {
    let whole = seconds.max(0.0).round() as u64;
    if seconds < 9.95 {
        format!("{:.1} s", seconds.max(0.0))
    } else if whole < 60 {
        format!("{whole} s")
    } else {
        format!("{} min {:02} s", whole / 60, whole % 60)
    }
}

/// The simulation settings, with the ranges and tooltips of their descriptors.
fn sim_settings_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let robot = &mut studio.robot;
    ui.heading("Simulation");
    if let Some(range) = DURATION_S.drag_range() {
        drag_row(
            ui,
            DURATION_S.label,
            &mut robot.horizon_s,
            range,
            DURATION_S.drag_step(),
            Some(&DURATION_S.tooltip()),
        );
    }
    ui.checkbox(&mut robot.feedback, FEEDBACK.label)
        .on_hover_text(FEEDBACK.tooltip());
    ui.checkbox(&mut robot.foot_spring, FOOT_SPRING.label)
        .on_hover_text(FOOT_SPRING.tooltip());
}

/// Simulate, Cancel, the progress and the summary.
fn simulation_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let robot = &studio.robot;
    let can_simulate = robot.current_gait().is_some() && !robot.simulating();
    ui.horizontal(|ui| {
        if ui
            .add_enabled(can_simulate, egui::Button::new("Simulate"))
            .on_hover_text(with_keys(
                ui.ctx(),
                "Walk the checked gait in the Rapier3D world, in the background",
                &[Command::Simulate],
            ))
            .on_disabled_hover_text(
                "Needs a gait that passed its check (and no simulation running)",
            )
            .clicked()
        {
            studio.simulate_walk();
        }
        if ui
            .add_enabled(studio.robot.simulating(), egui::Button::new("Cancel"))
            .on_hover_text(with_keys(
                ui.ctx(),
                "Stop the simulation; what it recorded stays",
                &[Command::CancelSimulation],
            ))
            .clicked()
        {
            studio.cancel_simulation();
        }
        if studio.robot.simulation.is_some()
            && !studio.robot.simulating()
            && ui
                .button("Clear")
                .on_hover_text("Forget the simulation and show the planned gait again")
                .clicked()
        {
            studio.discard_simulation();
        }
    });
    let robot = &studio.robot;
    if !robot.simulating()
        && let Some((wall_s, rate)) = robot.expected_wall_s()
    {
        ui.label(format!(
            "Simulate takes about {} here ({rate:.0}x real time, as the last run)",
            wall_time(wall_s)
        ));
    }
    let stale = robot.simulation_is_stale();
    let Some(sim) = &robot.simulation else {
        return;
    };
    match &sim.state {
        SimState::Running => {
            ui.add(egui::ProgressBar::new(sim.progress()).text(format!(
                "{:.1} / {:.1} s simulated",
                sim.simulated_s(),
                sim.horizon_s
            )));
            // The pace on a line of its own: inside the bar it was cut at the panel's edge.
            if let (Some(rate), Some(left_s)) = (sim.real_time_factor(), sim.remaining_wall_s()) {
                ui.label(format!(
                    "{rate:.0}x real time, about {} left",
                    wall_time(left_s)
                ));
            }
        }
        SimState::Finished(summary) => summary_ui(ui, summary),
        SimState::Loaded(path) => {
            ui.label(format!(
                "log {} ({} records, {:.1} s)",
                path.display(),
                sim.records.len(),
                sim.simulated_s()
            ));
        }
        SimState::Failed(message) => {
            ui.colored_label(ui.visuals().error_fg_color, message);
        }
    }
    if stale {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "The panel changed since this simulation: Simulate walks the new gait.",
        );
    }
}

/// The exports of the Robot tab.
/// One export of the Robot tab, offered in its panel and in the File menu.
pub struct RobotExport {
    /// The panel's button.
    pub button: &'static str,
    /// What the File menu's "Export ..." entry names.
    pub what: &'static str,
    /// The tooltip.
    pub help: &'static str,
    /// What it does.
    pub run: fn(&mut Studio),
}

/// Every export of the Robot tab, in the order they are offered.
pub const ROBOT_EXPORTS: [RobotExport; 8] = [
    RobotExport {
        button: "Gait CSV",
        what: "gait CSV",
        help: "The gait timeline: body pose, feet, twelve joints, contacts (SPEC 8)",
        run: |s| s.export_gait(false),
    },
    RobotExport {
        button: "Gait JSON",
        what: "gait JSON",
        help: "The gait plan: parameters, route, cycle schedule and phases",
        run: |s| s.export_gait(true),
    },
    RobotExport {
        button: "Simulation CSV",
        what: "simulation CSV",
        help: "Every recorded channel of the simulation",
        run: |s| s.export_simulation(false),
    },
    RobotExport {
        button: "Simulation JSON",
        what: "simulation JSON",
        help: "The simulation's summary with its settings",
        run: |s| s.export_simulation(true),
    },
    RobotExport {
        button: "Walk as MCAP",
        what: "walk as MCAP",
        help: "The simulated walk as ROS 2 messages in an MCAP file, for Foxglove or ros2 bag play: map, plan, tf of every link, joint states, URDF, CoM track, foot contacts",
        run: Studio::export_walk_mcap,
    },
    RobotExport {
        button: "Robot URDF",
        what: "robot URDF",
        help: "The robot model for RViz, Foxglove or rerun",
        run: Studio::export_urdf,
    },
    RobotExport {
        button: "3D view PNG",
        what: "3D view PNG",
        help: "The 3D view at the playback time, 1280 x 720, with the view's camera",
        run: Studio::export_frame_png,
    },
    RobotExport {
        button: "Walk as PNG frames",
        what: "walk as PNG frames",
        help: "The whole walk in the 3D view as numbered PNGs (name_00000.png ...) beside the chosen file, for a video",
        run: Studio::export_walk_pngs,
    },
];

fn exports_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("Export");
    ui.horizontal_wrapped(|ui| {
        for export in ROBOT_EXPORTS {
            if ui
                .button(export.button)
                .on_hover_text(export.help)
                .clicked()
            {
                (export.run)(studio);
            }
        }
    });
    if studio.robot.recording_export.is_some() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("Writing the MCAP recording");
        });
    }
    if let Some(export) = &studio.robot.frame_export {
        let done = export.done as f32 / export.total.max(1) as f32;
        ui.horizontal(|ui| {
            ui.add(
                egui::ProgressBar::new(done)
                    .text(format!("{} / {} frames", export.done, export.total))
                    .desired_width(160.0),
            );
            if ui.button("Cancel export").clicked() {
                export.cancel();
            }
        });
    }
}

/// The whole Robot panel.
pub fn robot_panel_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    ui.heading("Walk the robot");
    robot_picker_ui(ui, studio);
    ui.horizontal_wrapped(|ui| {
        ui.label("Presets:");
        if ui
            .button("Steering (paper 5.2)")
            .on_hover_text("T_sw = T_st = 2 s: 2 s stepping in place, four 22.5 deg steering cycles in place, 2 s standing; no feedback")
            .clicked()
        {
            studio.apply_robot_preset(Preset::Steering);
        }
        if ui
            .button("Avoidance (paper 5.3)")
            .on_hover_text("T_sw = T_st = 5 s, stride 0.25 m along the current path (DIACO plans one if there is none); feedback on")
            .clicked()
        {
            studio.apply_robot_preset(Preset::Avoidance);
        }
    });
    ui.horizontal(|ui| {
        let source = &mut studio.robot.source;
        ui.radio_value(source, WalkSource::Path, "Walk the path")
            .on_hover_text(
                "The planner's current path: the A* path, or the best path of the ACO / DIACO run",
            );
        ui.radio_value(source, WalkSource::Steering, "Steer in place")
            .on_hover_text("The paper's steering experiment on flat ground");
    });
    if studio.robot.source == WalkSource::Path {
        ui.horizontal(|ui| {
            let footprint = &mut studio.robot.footprint;
            ui.label("Plan for");
            ui.radio_value(footprint, None, "auto")
                .on_hover_text("The robot's footprint on maps with cells narrower than the robot (SLAM maps), a point on grids whose cells are as wide as the robot (the paper's 1 m grids, walked as the paper does)");
            ui.radio_value(footprint, Some(Footprint::Robot), "the robot")
                .on_hover_text("Plan the path again for the robot's footprint, with the planner and seed of the editor's path: cells nearer an obstacle than the inscribed radius + clearance are walls, and nav2's inflation cost keeps the path in the middle of the free space (the avoidance preset walks the paper's 1 m corridors as the paper does, for a point)");
            ui.radio_value(footprint, Some(Footprint::Point), "a point")
                .on_hover_text("Walk the editor's path as it is: it may run one cell from a wall, too near for the body");
        });
    }
    let settled = !ui.input(|i| i.pointer.any_down());
    studio.robot.commit_params(settled);
    studio.sync_robot();
    gait_status_ui(ui, studio);
    simulation_ui(ui, studio);
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.heading("Gait");
        gait_params_ui(ui, &mut studio.robot.params);
        if studio.robot.source == WalkSource::Steering {
            let turn = crate::walk::TURN_DEG;
            param_row(ui, turn.label, &turn, &mut studio.robot.turn_deg);
        }
        ui.horizontal(|ui| {
            if ui
                .button("Default gait")
                .on_hover_text(
                    "The trot of paper 5.2: 2 s phases, 0.25 m stride, 0.08 m step, 22.5 deg",
                )
                .clicked()
            {
                studio.robot.params = GaitParams::default();
            }
            let robot = &mut studio.robot;
            if ui
                .add_enabled(robot.can_undo_params(), egui::Button::new("Undo"))
                .on_hover_text(with_keys(
                    ui.ctx(),
                    "The gait parameters before the last change (the key in this tab)",
                    &[Command::Undo],
                ))
                .clicked()
            {
                robot.undo_params();
            }
            if ui
                .add_enabled(robot.can_redo_params(), egui::Button::new("Redo"))
                .on_hover_text(with_keys(
                    ui.ctx(),
                    "Redo the change undone (the key in this tab)",
                    &[Command::Redo],
                ))
                .clicked()
            {
                robot.redo_params();
            }
        });
        ui.separator();
        sim_settings_ui(ui, studio);
        ui.separator();
        exports_ui(ui, studio);
    });
}

/// Which robot walks: ours, a shipped real quadruped read from its URDF, or one read from a
/// URDF file.
fn robot_picker_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let mut choice = studio.robot.choice;
    let mut open_file = false;
    let selected = match (choice, &studio.robot.robot) {
        (RobotChoice::UrdfFile(_), Ok(robot)) => robot.title().to_owned(),
        _ => choice.label().to_owned(),
    };
    ui.horizontal(|ui| {
        let label = ui.label("Robot");
        egui::ComboBox::from_id_salt("robot-choice")
            .selected_text(selected)
            .show_ui(ui, |ui| {
                for option in RobotChoice::all() {
                    ui.selectable_value(&mut choice, option, option.label());
                }
                let from_file = matches!(choice, RobotChoice::UrdfFile(_));
                open_file = ui
                    .selectable_label(from_file, RobotChoice::UrdfFile(0).label())
                    .on_hover_text(crate::app::robot::URDF_FILE_ABOUT)
                    .clicked();
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("The robot that walks: ours, or a real quadruped read from its URDF (the stride and step height are scaled to its legs; docs/gait.md#robots-from-a-urdf)");
    });
    studio.robot.choose_robot(choice);
    if open_file {
        studio.open_urdf_robot();
    }
    match &studio.robot.robot {
        Err(message) => {
            ui.colored_label(ui.visuals().error_fg_color, message);
        }
        Ok(robot) if robot.imported.is_some() => {
            let leg_m = robot.thigh.length_m + robot.shank.length_m;
            ui.label(format!(
                "S and H below x {:.2} for its {leg_m:.3} m legs",
                leg_m / crate::gait::REFERENCE_LEG_M
            ));
            if let (RobotChoice::UrdfFile(_), Some(path)) = (choice, &studio.robot.urdf_file) {
                ui.label(format!("Read from {}", path.display()));
            }
        }
        Ok(_) => {}
    }
}

/// Whether the gait passed its check, and the plan's figures.
fn gait_status_ui(ui: &mut egui::Ui, studio: &Studio) {
    let robot = &studio.robot;
    if let Some(problem) = robot.gait_problem() {
        ui.colored_label(ui.visuals().error_fg_color, problem.to_owned());
        if robot.too_narrow().is_some() {
            ui.label("The place is circled on the Editor's map; View ▸ Robot footprint band shows where the robot cannot go. \"Plan for: a point\" walks the editor's path as it is.");
        }
    } else if let Some(gait) = robot.current_gait() {
        let plan = &gait.plan;
        let figures = format!(
            "{:.1} s, {} steering cycles, {} samples",
            plan.duration_s(),
            plan.steering_cycles(),
            gait.timeline.len()
        );
        match &gait.clearance_problem {
            None => {
                ui.label(format!("Gait OK: {figures}"));
            }
            Some(problem) => {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    format!("Gait too near an obstacle: {problem}"),
                );
                ui.label(figures);
            }
        }
    } else {
        ui.label("Checking the gait (IK and joint limits of every sample)...");
    }
    if robot.source == WalkSource::Path && studio.planners_running() {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "The planner is still running: the path may change.",
        );
    }
}
