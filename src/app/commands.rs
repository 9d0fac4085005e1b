//! Every command of the app in one table: its label, its keys, its tooltip and when it is
//! available. The menus draw their entries from it, the keyboard shortcuts are read from it
//! and the command palette (Ctrl+Shift+P) lists it, so a command is added by one row here and
//! one arm of `DiacoApp::run_command` (`app/window/run_command.rs`). The commands that take a
//! parameter the app supplies (an example map, a robot, a recent file) have no row: [`choices`]
//! lists one entry for each choice there is, for the palette.
//!
//! A key bound to several commands goes to the first one in [`COMMANDS`] that is available
//! (the ant-by-ant view's → before the timeline's), and keys with more modifiers are read
//! before the same key with fewer (Ctrl+Shift+Z before Ctrl+Z, Shift+→ before →), since egui
//! lets a plain key pattern match with Shift held.

use std::borrow::Cow;

use egui::{Key, KeyboardShortcut, Modifiers};

use crate::app::editor::Tool;
use crate::app::robot::RobotChoice;
use crate::app::studio::Studio;
use crate::app::teaching::LowerView;

/// The main views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    /// Map editor and single planner run.
    #[default]
    Editor,
    /// ACO and DIACO side by side.
    Compare,
    /// The robot walking the path: gait, simulation, playback, plots, exports.
    Robot,
}

/// Something the user can ask the app to do, from a menu, a key or the palette.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// A new empty map of the New map dialog's size.
    NewMap,
    /// Open a map (or a lesson, run or simulation log) in a file dialog.
    Open,
    /// Open another format's map in a file dialog.
    Import,
    /// Open the shipped map at this index of [`crate::map::examples::EXAMPLES`].
    OpenExample(usize),
    /// Open again the file at this index of the recent files.
    OpenRecent(usize),
    /// Walk this robot in the Robot tab.
    UseRobot(RobotChoice),
    /// Read the robot to walk from a URDF file chosen in a dialog.
    OpenUrdfRobot,
    /// Save the map to its file.
    Save,
    /// Save the map to a file chosen in a dialog.
    SaveAs,
    /// The paper's experiment in the Compare & teach tab.
    PaperExample,
    /// Export the planned path.
    ExportPath,
    /// Export the run (map, parameters, path, metrics).
    ExportRun,
    /// Export the convergence curve as CSV.
    ExportConvergence,
    /// Export the map view as a PNG.
    ExportImage,
    /// Open a simulation log in a file dialog.
    OpenSimulationLog,
    /// Open the simulation log named in the File menu's Path field.
    OpenSimulationLogAtPath,
    /// Undo, in the Robot tab the gait parameters' last change.
    Undo,
    /// Redo what was undone.
    Redo,
    /// Remove every obstacle.
    ClearObstacles,
    /// Fit the map into the canvas.
    FitView,
    /// Open the message log.
    Messages,
    /// Presentation mode on or off.
    Presentation,
    /// The frame time in the status bar on or off.
    FrameTime,
    /// The command palette.
    Palette,
    /// Show a tab.
    ShowTab(Tab),
    /// Choose an editor tool.
    UseTool(Tool),
    /// The Terrain tool paints the map's class at this index.
    TerrainClass(usize),
    /// A smaller brush.
    BrushSmaller,
    /// A larger brush.
    BrushLarger,
    /// Clear the selection.
    ClearSelection,
    /// Play or pause the iterations.
    PlayIterations,
    /// The next iteration.
    NextIteration,
    /// The previous iteration.
    PreviousIteration,
    /// The first iteration.
    FirstIteration,
    /// The last iteration.
    LastIteration,
    /// The ant-by-ant view: the next move.
    AntStep,
    /// The ant-by-ant view: the move before.
    AntStepBack,
    /// The ant-by-ant view: play or pause.
    AntPlay,
    /// Simulate the walk.
    Simulate,
    /// Cancel the simulation.
    CancelSimulation,
    /// Play or pause the walk.
    PlayWalk,
    /// The next sample of the walk.
    WalkStep,
    /// The sample before.
    WalkStepBack,
    /// One second on.
    WalkSecondOn,
    /// One second back.
    WalkSecondBack,
    /// The start of the walk.
    WalkStart,
    /// The end of the walk.
    WalkEnd,
    /// Loop the walk's playback on or off.
    WalkLoop,
    /// The follow camera on or off.
    FollowRobot,
    /// Half the playback speed.
    WalkSlower,
    /// Twice the playback speed.
    WalkFaster,
}

/// When a key reaches its command, by what holds the keyboard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyFocus {
    /// Always (the Ctrl shortcuts, also while typing).
    Anywhere,
    /// Unless a text field has the keyboard (the Robot tab's keys win over a focused button
    /// or slider).
    UnlessTyping,
    /// Unless any widget wants the keyboard (the map tabs' plain keys).
    UnlessWidgetWantsKeys,
    /// Unless any widget has the focus (Enter presses a focused button instead).
    UnlessFocused,
}

/// A key of a command and when it reaches it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    /// The key with its modifiers.
    pub shortcut: KeyboardShortcut,
    /// What must not hold the keyboard.
    pub focus: KeyFocus,
}

/// One row of the table.
#[derive(Debug, Clone, Copy)]
pub struct CommandRow {
    /// The command.
    pub command: Command,
    /// Its label in menus and the palette.
    pub label: &'static str,
    /// Its keys, the first shown in menus and the palette.
    pub keys: &'static [Binding],
    /// What it does, for the tooltip.
    pub tooltip: &'static str,
}

/// What the availability of a command depends on.
#[derive(Clone, Copy)]
pub struct CommandContext<'a> {
    /// The shown tab.
    pub tab: Tab,
    /// The state.
    pub studio: &'a Studio,
}

const fn key(modifiers: Modifiers, key: Key, focus: KeyFocus) -> Binding {
    Binding {
        shortcut: KeyboardShortcut::new(modifiers, key),
        focus,
    }
}

const fn ctrl(k: Key) -> Binding {
    key(Modifiers::COMMAND, k, KeyFocus::Anywhere)
}

const fn ctrl_shift(k: Key) -> Binding {
    key(
        Modifiers::COMMAND.plus(Modifiers::SHIFT),
        k,
        KeyFocus::Anywhere,
    )
}

/// A plain key of the map tabs.
const fn map_key(k: Key) -> Binding {
    key(Modifiers::NONE, k, KeyFocus::UnlessWidgetWantsKeys)
}

/// A plain key of the Robot tab.
const fn robot_key(modifiers: Modifiers, k: Key) -> Binding {
    key(modifiers, k, KeyFocus::UnlessTyping)
}

const fn row(
    command: Command,
    label: &'static str,
    keys: &'static [Binding],
    tooltip: &'static str,
) -> CommandRow {
    CommandRow {
        command,
        label,
        keys,
        tooltip,
    }
}

const TERRAIN_CLASS: &str =
    "The Terrain tool paints the map's terrain class of this number (View ▸ legend)";

/// Every command, in the order keys are offered to them (one row per line: a table).
#[rustfmt::skip]
pub const COMMANDS: &[CommandRow] = &[
    row(Command::NewMap, "New map", &[ctrl(Key::N)], "An empty map of the size set in File ▸ New map…"),
    row(Command::Open, "Open…", &[ctrl(Key::O)], "A map, lesson, run or simulation log, chosen in a file dialog"),
    row(Command::Import, "Import…", &[], "A map in another format; the dialog's filters list every one"),
    row(Command::OpenUrdfRobot, "Robot from a URDF file…", &[], crate::app::robot::URDF_FILE_ABOUT),
    row(Command::Save, "Save", &[ctrl(Key::S)], "The map to its file (atomic: an interrupted save loses nothing)"),
    row(Command::SaveAs, "Save as…", &[ctrl_shift(Key::S)], "The map to a file chosen in a dialog; the format follows the extension"),
    row(Command::PaperExample, crate::app::teaching::paper::PAPER_EXAMPLE_LABEL, &[], "The paper's experiment in one click: Compare & teach with ACO vs DIACO, start top-left, goal bottom-right, K = 500, and a card with the paper's figures beside ours"),
    row(Command::ExportPath, "Export path…", &[], "The planned path as JSON, CSV or a ROS nav_msgs/Path"),
    row(Command::ExportRun, "Export run…", &[], "The run: map, parameters, seed, path and metrics, to open again or cite"),
    row(Command::ExportConvergence, "Export convergence CSV…", &[], "The best and mean length of every iteration"),
    row(Command::ExportImage, "Export map image…", &[], "The map view as a PNG, with the layers shown"),
    row(Command::OpenSimulationLog, "Open simulation log…", &[], "A CSV of diaco simulate --out, played back in the Robot tab"),
    row(Command::OpenSimulationLogAtPath, "Open simulation log at Path", &[], "The simulation CSV named in the File menu's Path field"),
    row(Command::Redo, "Redo", &[ctrl_shift(Key::Z)], "Redo the change undone (in the Robot tab: of the gait parameters)"),
    row(Command::Undo, "Undo", &[ctrl(Key::Z)], "Undo the last change (in the Robot tab: of the gait parameters)"),
    row(Command::ClearObstacles, "Clear obstacles", &[], "Remove every obstacle (undoable)"),
    row(Command::FitView, "Fit map to view", &[], "Zoom and pan so the whole map shows"),
    row(Command::Messages, "Messages", &[], "Every message of this session, newest last"),
    row(Command::Palette, "Command palette…", &[ctrl_shift(Key::P)], "Find any command by typing part of its name"),
    row(Command::ShowTab(Tab::Editor), "Show the Editor", &[ctrl(Key::Num1)], "Draw the map and run one planner"),
    row(Command::ShowTab(Tab::Compare), "Show Compare & teach", &[ctrl(Key::Num2)], "ACO and DIACO side by side, the pheromone's story, statistics"),
    row(Command::ShowTab(Tab::Robot), "Show the Robot tab", &[ctrl(Key::Num3)], "Walk the path: gait, simulation, playback, plots"),
    row(Command::Simulate, "Simulate the walk", &[key(Modifiers::COMMAND, Key::Enter, KeyFocus::Anywhere)], "Walk the checked gait in the Rapier3D world, in the background"),
    row(Command::CancelSimulation, "Cancel the simulation", &[robot_key(Modifiers::NONE, Key::Escape)], "Stop the simulation running in the background"),
    row(Command::PlayWalk, "Play or pause the walk", &[robot_key(Modifiers::NONE, Key::Space)], "Play the walk at the chosen speed"),
    row(Command::WalkSecondOn, "One second on", &[robot_key(Modifiers::SHIFT, Key::ArrowRight)], "The walk one second later"),
    row(Command::WalkSecondBack, "One second back", &[robot_key(Modifiers::SHIFT, Key::ArrowLeft)], "The walk one second earlier"),
    row(Command::WalkStep, "Next sample", &[robot_key(Modifiers::NONE, Key::ArrowRight)], "The walk's next recorded sample"),
    row(Command::WalkStepBack, "Sample before", &[robot_key(Modifiers::NONE, Key::ArrowLeft)], "The walk's sample before"),
    row(Command::WalkStart, "Start of the walk", &[robot_key(Modifiers::NONE, Key::Home)], "The walk at t = 0"),
    row(Command::WalkEnd, "End of the walk", &[robot_key(Modifiers::NONE, Key::End)], "The walk's last sample"),
    row(Command::WalkLoop, "Loop the walk", &[robot_key(Modifiers::NONE, Key::L)], "Start the playback again at the end"),
    row(Command::FollowRobot, "Follow the robot", &[robot_key(Modifiers::NONE, Key::F)], "Keep the 3D camera behind the body"),
    row(Command::WalkSlower, "Half speed", &[robot_key(Modifiers::NONE, Key::Minus)], "Play the walk at half the speed"),
    row(Command::WalkFaster, "Double speed", &[ robot_key(Modifiers::NONE, Key::Plus), robot_key(Modifiers::NONE, Key::Equals), ], "Play the walk at twice the speed"),
    // The ant by ant takes the stepping keys from the timeline while it is shown.
    row(Command::AntStep, "Ant: next move", &[ map_key(Key::ArrowRight), key(Modifiers::NONE, Key::Enter, KeyFocus::UnlessFocused), ], "The ant by ant view: the ant's next move"),
    row(Command::AntStepBack, "Ant: move before", &[map_key(Key::ArrowLeft)], "The ant by ant view: the ant's move before"),
    row(Command::AntPlay, "Ant: play or pause", &[map_key(Key::Space)], "The ant by ant view: play the moves"),
    row(Command::PlayIterations, "Play or pause the iterations", &[map_key(Key::Space)], "Play the run's iterations on the timeline"),
    row(Command::NextIteration, "Next iteration", &[map_key(Key::ArrowRight)], "The timeline one iteration on"),
    row(Command::PreviousIteration, "Previous iteration", &[map_key(Key::ArrowLeft)], "The timeline one iteration back"),
    row(Command::FirstIteration, "First iteration", &[map_key(Key::Home)], "The timeline at iteration 1"),
    row(Command::LastIteration, "Last iteration", &[map_key(Key::End)], "The timeline at the run's end"),
    row(Command::ClearSelection, "Clear the selection", &[map_key(Key::Delete)], "Free every cell of the selection"),
    row(Command::UseTool(Tool::Paint), "Tool: paint", &[map_key(Key::B)], "Paint obstacles with the brush"),
    row(Command::UseTool(Tool::Erase), "Tool: erase", &[map_key(Key::E)], "Erase obstacles with the brush"),
    row(Command::UseTool(Tool::Rectangle), "Tool: rectangle", &[map_key(Key::R)], "Drag a rectangle of obstacles"),
    row(Command::UseTool(Tool::Fill), "Tool: fill", &[map_key(Key::F)], "Flood-fill a free region with obstacles"),
    row(Command::UseTool(Tool::Start), "Tool: start", &[map_key(Key::S)], "Place the start"),
    row(Command::UseTool(Tool::Goal), "Tool: goal", &[map_key(Key::G)], "Place the goal"),
    row(Command::UseTool(Tool::Select), "Tool: select", &[map_key(Key::V)], "Drag a selection (Delete clears it)"),
    row(Command::UseTool(Tool::Terrain), "Tool: terrain", &[map_key(Key::T)], "Paint terrain costs (1–9 choose the class)"),
    row(Command::TerrainClass(0), "Terrain class 1", &[map_key(Key::Num1)], TERRAIN_CLASS),
    row(Command::TerrainClass(1), "Terrain class 2", &[map_key(Key::Num2)], TERRAIN_CLASS),
    row(Command::TerrainClass(2), "Terrain class 3", &[map_key(Key::Num3)], TERRAIN_CLASS),
    row(Command::TerrainClass(3), "Terrain class 4", &[map_key(Key::Num4)], TERRAIN_CLASS),
    row(Command::TerrainClass(4), "Terrain class 5", &[map_key(Key::Num5)], TERRAIN_CLASS),
    row(Command::TerrainClass(5), "Terrain class 6", &[map_key(Key::Num6)], TERRAIN_CLASS),
    row(Command::TerrainClass(6), "Terrain class 7", &[map_key(Key::Num7)], TERRAIN_CLASS),
    row(Command::TerrainClass(7), "Terrain class 8", &[map_key(Key::Num8)], TERRAIN_CLASS),
    row(Command::TerrainClass(8), "Terrain class 9", &[map_key(Key::Num9)], TERRAIN_CLASS),
    row(Command::BrushSmaller, "Smaller brush", &[map_key(Key::OpenBracket)], "The brush one cell smaller in radius"),
    row(Command::BrushLarger, "Larger brush", &[map_key(Key::CloseBracket)], "The brush one cell larger in radius (up to 10)"),
    row(Command::Presentation, "Presentation mode", &[map_key(Key::F5)], "Large fonts for a projector, the side panel hidden"),
    row(Command::FrameTime, "Frame time", &[map_key(Key::F12)], "The time each frame takes, in the status bar"),
];

impl Command {
    /// This command's row of [`COMMANDS`]; `None` for a command with a parameter the app
    /// supplies ([`choices`] lists those) and for one added without its row (the menus then
    /// leave it out).
    pub fn row(self) -> Option<&'static CommandRow> {
        COMMANDS.iter().find(|row| row.command == self)
    }

    /// Whether the command can run now: the menus grey it out, the palette leaves it out and
    /// its keys pass it by when not.
    pub fn available(self, context: CommandContext<'_>) -> bool {
        let CommandContext { tab, studio } = context;
        let map_tab = tab != Tab::Robot;
        let ant_by_ant = tab == Tab::Compare && studio.compare.lower == LowerView::AntByAnt;
        match self {
            Command::Undo if tab == Tab::Robot => studio.robot.can_undo_params(),
            Command::Undo => studio.doc.can_undo(),
            Command::Redo if tab == Tab::Robot => studio.robot.can_redo_params(),
            Command::Redo => studio.doc.can_redo(),
            Command::Simulate
            | Command::PlayWalk
            | Command::WalkStep
            | Command::WalkStepBack
            | Command::WalkSecondOn
            | Command::WalkSecondBack
            | Command::WalkStart
            | Command::WalkEnd
            | Command::WalkLoop
            | Command::FollowRobot
            | Command::WalkSlower
            | Command::WalkFaster => tab == Tab::Robot,
            Command::CancelSimulation => tab == Tab::Robot && studio.robot.simulating(),
            Command::OpenExample(index) => index < crate::map::examples::EXAMPLES.len(),
            Command::OpenRecent(index) => index < studio.recent.len(),
            Command::UseRobot(choice) => choice != studio.robot.choice,
            Command::AntStep | Command::AntStepBack | Command::AntPlay => ant_by_ant,
            Command::TerrainClass(index) => {
                map_tab
                    && studio.tool == Tool::Terrain
                    && index < studio.doc.map().terrain().classes().len()
            }
            Command::PlayIterations
            | Command::NextIteration
            | Command::PreviousIteration
            | Command::FirstIteration
            | Command::LastIteration
            | Command::ClearSelection
            | Command::UseTool(_)
            | Command::BrushSmaller
            | Command::BrushLarger
            | Command::Presentation
            | Command::FitView
            | Command::ExportImage => map_tab,
            Command::NewMap
            | Command::Open
            | Command::Import
            | Command::Save
            | Command::SaveAs
            | Command::PaperExample
            | Command::ExportPath
            | Command::ExportRun
            | Command::ExportConvergence
            | Command::OpenSimulationLog
            | Command::OpenSimulationLogAtPath
            | Command::ClearObstacles
            | Command::Messages
            | Command::FrameTime
            | Command::OpenUrdfRobot
            | Command::ShowTab(_) => true,
            // Not over a question the app is asking (discard changes? recover?).
            Command::Palette => studio.pending.is_none() && studio.recovered.is_none(),
        }
    }
}

/// Every key binding of the table with its command, those with more modifiers first and the
/// table's order otherwise: the order the keys are read in (sorted once, on first use).
pub fn bindings_in_reading_order() -> &'static [(Command, Binding)] {
    static ORDER: std::sync::LazyLock<Vec<(Command, Binding)>> =
        std::sync::LazyLock::new(sorted_bindings);
    &ORDER
}

fn sorted_bindings() -> Vec<(Command, Binding)> {
    let mut bindings: Vec<(Command, Binding)> = COMMANDS
        .iter()
        .flat_map(|row| row.keys.iter().map(|&binding| (row.command, binding)))
        .collect();
    let modifier_count = |b: &Binding| {
        let m = b.shortcut.modifiers;
        usize::from(m.shift) + usize::from(m.alt) + usize::from(m.command || m.ctrl || m.mac_cmd)
    };
    bindings.sort_by_key(|(_, binding)| std::cmp::Reverse(modifier_count(binding)));
    bindings
}

/// The first key of `command`, as the menus and the palette show it beside its label.
pub fn shortcut_text(ctx: &egui::Context, command: Command) -> Option<String> {
    command
        .row()?
        .keys
        .first()
        .map(|binding| ctx.format_shortcut(&binding.shortcut))
}

/// `text` with the keys of `commands` in brackets, for a tooltip: the same keys the command
/// table binds, e.g. `with_keys(ctx, "First iteration", &[Command::FirstIteration])` is
/// "First iteration (Home)".
pub fn with_keys(ctx: &egui::Context, text: &str, commands: &[Command]) -> String {
    let keys: Vec<String> = commands
        .iter()
        .filter_map(|&command| command.row())
        .flat_map(|row| row.keys)
        .map(|binding| ctx.format_shortcut(&binding.shortcut))
        .collect();
    if keys.is_empty() {
        text.to_owned()
    } else {
        format!("{text} ({})", keys.join(", "))
    }
}

/// A command as the palette lists it: a row of the table, or a command with its parameter
/// chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The command.
    pub command: Command,
    /// Its label.
    pub label: Cow<'static, str>,
    /// What it does, for the tooltip.
    pub tooltip: Cow<'static, str>,
}

impl Entry {
    /// The entry of a row of the table.
    pub fn of(row: &CommandRow) -> Self {
        Self {
            command: row.command,
            label: row.label.into(),
            tooltip: row.tooltip.into(),
        }
    }

    /// Whether the palette's `query` finds this entry: every word of it in the label or the
    /// tooltip, in any case.
    pub fn matches(&self, query: &str) -> bool {
        let label = self.label.to_lowercase();
        let tooltip = self.tooltip.to_lowercase();
        query
            .split_whitespace()
            .map(str::to_lowercase)
            .all(|word| label.contains(&word) || tooltip.contains(&word))
    }
}

/// The commands with a parameter, one entry for each choice the app has now: every shipped
/// example map (File ▸ Examples), every robot of the Robot tab's picker and every recent file
/// (File ▸ Open recent), named as there.
pub fn choices(studio: &Studio) -> impl Iterator<Item = Entry> + '_ {
    let examples = crate::map::examples::EXAMPLES
        .iter()
        .enumerate()
        .map(|(index, example)| Entry {
            command: Command::OpenExample(index),
            label: format!("Open example: {}", example.label).into(),
            tooltip: example.about.into(),
        });
    let robots = RobotChoice::all().map(|choice| Entry {
        command: Command::UseRobot(choice),
        label: format!("Robot: {}", choice.label()).into(),
        tooltip: "Walk this robot in the Robot tab (its gait is planned again for it)".into(),
    });
    let recent = studio.recent.iter().enumerate().map(|(index, path)| Entry {
        command: Command::OpenRecent(index),
        label: format!("Open recent: {}", path.display()).into(),
        tooltip: "Open this file again (File ▸ Open recent)".into(),
    });
    examples.chain(robots).chain(recent)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_has_one_row_with_a_label_and_a_tooltip() {
        for (i, row) in COMMANDS.iter().enumerate() {
            assert!(
                COMMANDS[..i]
                    .iter()
                    .all(|other| other.command != row.command),
                "{:?} has two rows",
                row.command
            );
            assert!(!row.label.is_empty() && !row.tooltip.is_empty());
        }
        for command in [Command::ShowTab(Tab::Robot), Command::TerrainClass(8)] {
            assert_eq!(command.row().map(|row| row.command), Some(command));
        }
    }

    #[test]
    fn keys_with_more_modifiers_are_read_first() {
        let order = bindings_in_reading_order();
        let at = |command| order.iter().position(|(c, _)| *c == command).unwrap();
        // Save's row comes before Save as's in the table: only the sort puts Ctrl+Shift+S
        // first.
        let row = |command| COMMANDS.iter().position(|r| r.command == command).unwrap();
        assert!(row(Command::Save) < row(Command::SaveAs));
        assert!(at(Command::SaveAs) < at(Command::Save));
        assert!(at(Command::Redo) < at(Command::Undo));
        assert!(at(Command::WalkSecondOn) < at(Command::WalkStep));
        assert!(at(Command::AntStep) < at(Command::NextIteration));
    }

    #[test]
    fn the_palette_finds_a_command_by_any_words_of_its_label_or_tooltip() {
        let save = Entry::of(Command::SaveAs.row().unwrap());
        assert!(save.matches("save AS"));
        assert!(save.matches("dialog extension"));
        assert!(!save.matches("save robot"));
        assert!(save.matches("  "));
    }

    #[test]
    fn every_example_and_robot_is_a_choice_and_none_has_a_row() {
        let map = crate::map::examples::DEFAULT.load().unwrap();
        // No dialog opens in this test.
        let studio = crate::app::headless_studio(map, Box::new(crate::app::dialogs::NativeDialogs));
        let found: Vec<Entry> = choices(&studio).collect();
        let examples = crate::map::examples::EXAMPLES.len();
        for index in 0..examples {
            assert!(
                found
                    .iter()
                    .any(|e| e.command == Command::OpenExample(index))
            );
        }
        for choice in RobotChoice::all() {
            assert!(found.iter().any(|e| e.command == Command::UseRobot(choice)));
        }
        assert!(found.iter().all(|e| e.command.row().is_none()));
        let context = CommandContext {
            tab: Tab::Editor,
            studio: &studio,
        };
        assert!(Command::OpenExample(examples - 1).available(context));
        assert!(!Command::OpenExample(examples).available(context));
        assert!(
            !Command::OpenRecent(0).available(context),
            "no recent file yet"
        );
        assert!(
            !Command::UseRobot(studio.robot.choice).available(context),
            "the robot that walks is not offered again"
        );
    }
}
