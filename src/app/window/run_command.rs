//! What each command of [`crate::app::commands::COMMANDS`] does: the one place the menus, the
//! keys and the palette all end.

use super::*;
use crate::app::commands::{Command, CommandContext};

impl DiacoApp {
    /// What the availability of a command depends on, now.
    pub fn command_context(&self) -> CommandContext<'_> {
        CommandContext {
            tab: self.tab,
            studio: &self.studio,
        }
    }

    /// Runs `command` (a menu entry, a key or the palette asked for it).
    pub fn run_command(&mut self, command: Command) {
        let studio = &mut self.studio;
        let robot_tab = self.tab == Tab::Robot;
        match command {
            Command::NewMap => {
                match crate::map::GridMap::new("untitled", self.shape.width, self.shape.height) {
                    Ok(map) => studio.request_replace(map),
                    Err(error) => studio.fail(error.to_string()),
                }
            }
            Command::Open | Command::Import => studio.open_dialog(),
            Command::OpenExample(index) => {
                if let Some(example) = crate::map::examples::EXAMPLES.get(index) {
                    match example.load() {
                        Ok(map) => studio.request_replace(map),
                        Err(error) => studio.fail(error.to_string()),
                    }
                }
            }
            Command::OpenRecent(index) => {
                if let Some(path) = studio.recent.get(index).cloned() {
                    studio.request_open(path);
                }
            }
            Command::UseRobot(choice) => {
                studio.robot.choose_robot(choice);
                self.tab = Tab::Robot;
            }
            Command::OpenUrdfRobot => {
                studio.open_urdf_robot();
                self.tab = Tab::Robot;
            }
            Command::Save => studio.save(),
            Command::SaveAs => studio.save_as(),
            Command::PaperExample => {
                if studio.open_paper_example() {
                    self.tab = Tab::Compare;
                }
            }
            Command::ExportPath => studio.export_path(),
            Command::ExportRun => studio.export_run(),
            Command::ExportConvergence => studio.export_convergence(),
            Command::ExportImage => self.export_image(),
            Command::OpenSimulationLog | Command::OpenSimulationLogAtPath => {
                if command == Command::OpenSimulationLog {
                    studio.open_simulation_log();
                } else {
                    let path = std::path::PathBuf::from(studio.typed_path.trim());
                    studio.load_simulation_log(&path);
                }
                if studio.robot.simulation.is_some() {
                    self.tab = Tab::Robot;
                }
            }
            Command::Undo if robot_tab => _ = studio.robot.undo_params(),
            Command::Undo => studio.undo(),
            Command::Redo if robot_tab => _ = studio.robot.redo_params(),
            Command::Redo => studio.redo(),
            Command::ClearObstacles => studio.clear_obstacles(),
            Command::FitView => self.canvas.cell_px = 0.0,
            Command::Messages => self.show_messages = true,
            Command::Presentation => studio.compare.presentation = !studio.compare.presentation,
            Command::FrameTime => self.show_frame_time = !self.show_frame_time,
            Command::Palette => self.palette.toggle(),
            Command::ShowTab(tab) => self.tab = tab,
            Command::UseTool(tool) => studio.tool = tool,
            Command::TerrainClass(index) => {
                if let Some(class) = studio.doc.map().terrain().classes().get(index) {
                    studio.terrain_pen.cost = class.cost;
                }
            }
            Command::BrushSmaller => studio.brush = studio.brush.saturating_sub(1),
            Command::BrushLarger => studio.brush = (studio.brush + 1).min(10),
            Command::ClearSelection => studio.clear_selection(),
            Command::PlayIterations => studio.toggle_play(),
            Command::NextIteration => studio.scrub(1),
            Command::PreviousIteration => studio.scrub(-1),
            Command::FirstIteration => studio.timeline.shown = Some(1),
            Command::LastIteration => studio.timeline.shown = None,
            Command::AntStep => studio.compare.ant_view.step_by(1),
            Command::AntStepBack => studio.compare.ant_view.step_by(-1),
            Command::AntPlay => studio.compare.ant_view.toggle_play(),
            Command::Simulate => studio.simulate_walk(),
            Command::CancelSimulation => studio.cancel_simulation(),
            Command::PlayWalk => studio.robot_toggle_play(),
            Command::WalkStep => studio.robot_step(1),
            Command::WalkStepBack => studio.robot_step(-1),
            Command::WalkSecondOn => studio.robot_seek(studio.robot.playback.t_s + 1.0),
            Command::WalkSecondBack => studio.robot_seek(studio.robot.playback.t_s - 1.0),
            Command::WalkStart => studio.robot_seek(0.0),
            Command::WalkEnd => studio.robot_seek(f64::INFINITY),
            Command::WalkLoop => {
                studio.robot.playback.looping = !studio.robot.playback.looping;
            }
            Command::FollowRobot => studio.robot.toggle_follow(),
            Command::WalkSlower | Command::WalkFaster => {
                let speeds = crate::app::robot::SPEED_RANGE;
                let factor = if command == Command::WalkFaster {
                    2.0
                } else {
                    0.5
                };
                let speed = &mut studio.robot.playback.speed;
                *speed = (*speed * factor).clamp(*speeds.start(), *speeds.end());
            }
        }
    }
}
