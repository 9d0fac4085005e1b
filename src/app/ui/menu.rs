//! The menu bar: File (new, open, recent, save, import, exports, the Robot tab's files), Edit
//! (undo, redo, map operations) and View (layers).

use std::path::PathBuf;

use super::robot_panel::ROBOT_EXPORTS;
use crate::app::commands::{Command, CommandContext, Tab, shortcut_text};
use crate::app::studio::Studio;
use crate::render::colormap::Scale;
use crate::render::layers::FieldLayer;

/// Parameters of the New / Resize / Random dialogs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapShape {
    /// Width in cells.
    pub width: usize,
    /// Height in cells.
    pub height: usize,
    /// Obstacle density for a random map.
    pub density: f64,
    /// Seed for a random map.
    pub seed: u64,
}

impl Default for MapShape {
    fn default() -> Self {
        Self {
            width: 20,
            height: 20,
            density: 0.2,
            seed: 1,
        }
    }
}

/// A menu entry that runs `command`: its label and first key from the command table, greyed
/// out while the command is not available; a click chooses it and closes the menu.
fn command_item(
    ui: &mut egui::Ui,
    context: CommandContext<'_>,
    command: Command,
    chosen: &mut Option<Command>,
) {
    let Some(row) = command.row() else {
        return;
    };
    let mut button = egui::Button::new(row.label);
    if let Some(keys) = shortcut_text(ui.ctx(), command) {
        button = button.shortcut_text(keys);
    }
    if ui
        .add_enabled(command.available(context), button)
        .on_hover_text(row.tooltip)
        .clicked()
    {
        *chosen = Some(command);
        ui.close();
    }
}

fn shape_ui(ui: &mut egui::Ui, shape: &mut MapShape, with_random: bool) {
    ui.horizontal(|ui| {
        let label = ui.label("Width");
        ui.add(egui::DragValue::new(&mut shape.width).range(1..=crate::map::MAX_SIDE))
            .labelled_by(label.id);
        let label = ui.label("Height");
        ui.add(egui::DragValue::new(&mut shape.height).range(1..=crate::map::MAX_SIDE))
            .labelled_by(label.id);
    });
    if with_random {
        ui.add(egui::Slider::new(&mut shape.density, 0.0..=0.6).text("density"));
        ui.horizontal(|ui| {
            let label = ui.label("Seed");
            ui.add(egui::DragValue::new(&mut shape.seed))
                .labelled_by(label.id);
        });
    }
}

/// The Robot tab's files: a simulation log to play back, and the walk's exports.
fn robot_files_ui(ui: &mut egui::Ui, studio: &mut Studio, tab: Tab, chosen: &mut Option<Command>) {
    for command in [Command::OpenSimulationLog, Command::OpenSimulationLogAtPath] {
        command_item(ui, CommandContext { tab, studio }, command, chosen);
    }
    for export in ROBOT_EXPORTS {
        if ui
            .button(format!("Export {}…", export.what))
            .on_hover_text(export.help)
            .clicked()
        {
            (export.run)(studio);
            ui.close();
        }
    }
}

/// The menu bar; returns the command an entry chose, for the app to run.
pub fn menu_bar_ui(
    ui: &mut egui::Ui,
    studio: &mut Studio,
    shape: &mut MapShape,
    tab: Tab,
) -> Option<Command> {
    let mut chosen = None;
    egui::MenuBar::new().ui(ui, |ui| {
        // Clicks inside keep the File menu open, so its Path field can be typed in; every
        // entry closes it itself.
        let file_menu = egui::containers::menu::MenuConfig::new()
            .close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
        egui::containers::menu::MenuButton::new("File")
            .config(file_menu)
            .ui(ui, |ui| {
                ui.menu_button("New map…", |ui| {
                    shape_ui(ui, shape, false);
                    if ui.button("Create").clicked() {
                        chosen = Some(Command::NewMap);
                        ui.close();
                    }
                });
                for command in [Command::Open, Command::Import] {
                    command_item(ui, CommandContext { tab, studio }, command, &mut chosen);
                }
                ui.menu_button("Examples", |ui| {
                    let examples = crate::map::examples::EXAMPLES.iter().enumerate();
                    for (index, example) in examples {
                        if ui
                            .button(example.label)
                            .on_hover_text(example.about)
                            .clicked()
                        {
                            chosen = Some(Command::OpenExample(index));
                            ui.close();
                        }
                    }
                    ui.separator();
                    let context = CommandContext { tab, studio };
                    command_item(ui, context, Command::PaperExample, &mut chosen);
                });
                ui.menu_button("Open recent", |ui| {
                    if studio.recent.is_empty() {
                        ui.label("No recent files");
                    }
                    for (index, path) in studio.recent.iter().enumerate() {
                        if ui.button(path.display().to_string()).clicked() {
                            chosen = Some(Command::OpenRecent(index));
                            ui.close();
                        }
                    }
                });
                ui.checkbox(&mut studio.in_app_dialog, "In-app file dialog")
                    .on_hover_text("Choose files in a window of the app instead of the system's dialog (switched on by itself where no system dialog opens)");
                ui.horizontal(|ui| {
                    let label = ui.label("Path");
                    ui.add(egui::TextEdit::singleline(&mut studio.typed_path).desired_width(180.0))
                        .labelled_by(label.id)
                        .on_hover_text("Type a path to open or save the map without a dialog");
                    if ui.button("Open path").clicked() {
                        let path = PathBuf::from(studio.typed_path.trim());
                        studio.request_open(path);
                        ui.close();
                    }
                    if ui.button("Save to path").clicked() {
                        let path = PathBuf::from(studio.typed_path.trim());
                        studio.save_to(&path);
                        ui.close();
                    }
                });
                ui.separator();
                for command in [Command::Save, Command::SaveAs] {
                    command_item(ui, CommandContext { tab, studio }, command, &mut chosen);
                }
                ui.separator();
                for command in [
                    Command::ExportPath,
                    Command::ExportRun,
                    Command::ExportConvergence,
                    Command::ExportImage,
                ] {
                    command_item(ui, CommandContext { tab, studio }, command, &mut chosen);
                }
                ui.separator();
                robot_files_ui(ui, studio, tab, &mut chosen);
            });
        ui.menu_button("Edit", |ui| {
            for command in [Command::Undo, Command::Redo] {
                command_item(ui, CommandContext { tab, studio }, command, &mut chosen);
            }
            ui.separator();
            ui.menu_button("Resize…", |ui| {
                shape_ui(ui, shape, false);
                if ui.button("Resize").clicked() {
                    studio.resize(shape.width, shape.height);
                    ui.close();
                }
            });
            ui.menu_button("Random obstacles…", |ui| {
                shape_ui(ui, shape, true);
                if ui.button("Generate").clicked() {
                    studio.random_obstacles(shape.width, shape.height, shape.density, shape.seed);
                    ui.close();
                }
            });
            command_item(ui, CommandContext { tab, studio }, Command::ClearObstacles, &mut chosen);
        });
        ui.menu_button("View", |ui| {
            let layers = &mut studio.layers;
            ui.label("Heat map");
            for field in FieldLayer::ALL {
                ui.radio_value(&mut layers.field, field, field.label());
            }
            ui.horizontal(|ui| {
                ui.radio_value(&mut layers.scale, Scale::Linear, "linear");
                ui.radio_value(&mut layers.scale, Scale::Log, "log");
            });
            ui.separator();
            ui.checkbox(&mut layers.grid_lines, "Grid lines");
            ui.checkbox(&mut layers.grid_numbers, "Grid numbers")
                .on_hover_text("The paper's n = row·W + col + 1 (maps up to 200×200)");
            ui.checkbox(&mut layers.force_arrows, "Potential-field arrows")
                .on_hover_text("F = F_att + F_rep at each cell (needs the diffusion switch)");
            ui.checkbox(
                &mut layers.diffusion_kernel,
                "Diffusion fan of the hovered cell",
            );
            ui.checkbox(&mut layers.ant_paths, "All ant paths of the iteration")
                .on_hover_text("Grey: the ants that reached G; red: the walks of the ants that died");
            ui.checkbox(&mut layers.iteration_best, "Iteration best path");
            ui.checkbox(&mut layers.iteration_worst, "Iteration worst path");
            ui.checkbox(&mut layers.best_so_far, "Best path so far");
            ui.checkbox(&mut layers.optimal, "A* optimal path");
            ui.checkbox(&mut layers.footprint_band, "Robot footprint band")
                .on_hover_text("Orange: cells nearer an obstacle than the robot's inscribed radius + clearance, where the robot cannot go; lighter beyond: nav2's inflation cost, which keeps its paths in the middle of the free space (Robot tab: clearance, inflation radius, cost scaling)");
            ui.separator();
            let context = CommandContext { tab, studio };
            for command in [
                Command::FitView,
                Command::Presentation,
                Command::FrameTime,
                Command::Messages,
                Command::Palette,
            ] {
                command_item(ui, context, command, &mut chosen);
            }
        });
    });
    chosen
}
