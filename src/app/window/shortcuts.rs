//! The keyboard shortcuts of every tab, read each frame before the panels draw.

use super::*;

impl DiacoApp {
    /// Handles the shortcuts pressed this frame (the menus show the same keys).
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        if self.file_dialog.is_open() {
            // The keys belong to the file dialog (Esc cancels it, Enter confirms a name).
            return;
        }
        let studio = &mut self.studio;
        let tab = &mut self.tab;
        let shortcut = |modifiers, key| KeyboardShortcut::new(modifiers, key);
        ctx.input_mut(|i| {
            // In the Robot tab, undo and redo act on the gait parameters it shows.
            if i.consume_shortcut(&shortcut(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)) {
                if *tab == Tab::Robot {
                    studio.robot.redo_params();
                } else {
                    studio.redo();
                }
            }
            if i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::Z)) {
                if *tab == Tab::Robot {
                    studio.robot.undo_params();
                } else {
                    studio.undo();
                }
            }
            if i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::S)) {
                studio.save();
            }
            if i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::O)) {
                studio.open_dialog();
            }
            if i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::N)) {
                let shape = self.shape;
                if let Ok(map) = crate::map::GridMap::new("untitled", shape.width, shape.height) {
                    studio.request_replace(map);
                }
            }
            for (key, to) in [
                (Key::Num1, Tab::Editor),
                (Key::Num2, Tab::Compare),
                (Key::Num3, Tab::Robot),
            ] {
                if i.consume_shortcut(&shortcut(Modifiers::COMMAND, key)) {
                    *tab = to;
                }
            }
            if *tab == Tab::Robot && i.consume_shortcut(&shortcut(Modifiers::COMMAND, Key::Enter)) {
                studio.simulate_walk();
            }
        });
        if *tab == Tab::Robot {
            // The playback keys win over a focused button or slider (Enter still presses a
            // focused button); only a text field keeps its keys.
            if !ctx.text_edit_focused() {
                Self::robot_shortcuts(ctx, studio);
            }
            return;
        }
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        if *tab == Tab::Compare && studio.compare.lower == crate::app::planning::LowerView::AntByAnt
        {
            // The ant by ant takes the stepping keys from the timeline while it is shown: →
            // and Return step on, ← steps back, Space plays (Enter still presses a focused
            // button, and then does not step as well).
            let focused_button = ctx.memory(|m| m.focused().is_some());
            ctx.input_mut(|i| {
                let view = &mut studio.compare.ant_view;
                let on = i.count_and_consume_key(Modifiers::NONE, Key::ArrowRight) as isize
                    + if focused_button {
                        0
                    } else {
                        i.count_and_consume_key(Modifiers::NONE, Key::Enter) as isize
                    };
                let back = i.count_and_consume_key(Modifiers::NONE, Key::ArrowLeft) as isize;
                if on != back {
                    view.step_by(on - back);
                }
                if i.consume_key(Modifiers::NONE, Key::Space) {
                    view.toggle_play();
                }
            });
        }
        ctx.input_mut(|i| {
            let mut pressed = |key| i.consume_key(Modifiers::NONE, key);
            if pressed(Key::Space) {
                studio.toggle_play();
            }
            if pressed(Key::ArrowRight) {
                studio.scrub(1);
            }
            if pressed(Key::ArrowLeft) {
                studio.scrub(-1);
            }
            if pressed(Key::Home) {
                studio.timeline.shown = Some(1);
            }
            if pressed(Key::End) {
                studio.timeline.shown = None;
            }
            if pressed(Key::Delete) {
                studio.clear_selection();
            }
            for (key, tool) in [
                (Key::B, Tool::Paint),
                (Key::E, Tool::Erase),
                (Key::R, Tool::Rectangle),
                (Key::F, Tool::Fill),
                (Key::S, Tool::Start),
                (Key::G, Tool::Goal),
                (Key::V, Tool::Select),
                (Key::T, Tool::Terrain),
            ] {
                if pressed(key) {
                    studio.tool = tool;
                }
            }
            if studio.tool == Tool::Terrain {
                let digits = [
                    Key::Num1,
                    Key::Num2,
                    Key::Num3,
                    Key::Num4,
                    Key::Num5,
                    Key::Num6,
                    Key::Num7,
                    Key::Num8,
                    Key::Num9,
                ];
                let classes = studio.doc.map().terrain().classes();
                for (key, class) in digits.into_iter().zip(classes) {
                    if pressed(key) {
                        studio.terrain_pen.cost = class.cost;
                    }
                }
            }
            if pressed(Key::OpenBracket) {
                studio.brush = studio.brush.saturating_sub(1);
            }
            if pressed(Key::F12) {
                self.show_frame_time = !self.show_frame_time;
            }
            if pressed(Key::F5) {
                studio.compare.presentation = !studio.compare.presentation;
            }
            if pressed(Key::CloseBracket) {
                studio.brush = (studio.brush + 1).min(10);
            }
        });
    }

    /// The Robot tab's keys: Space plays, Left/Right step a sample (with Shift a second),
    /// Home/End, L loops, F follows the robot, - and + halve and double the speed, Esc
    /// cancels the simulation.
    fn robot_shortcuts(ctx: &egui::Context, studio: &mut Studio) {
        use egui::{Key, Modifiers};
        let t_s = studio.robot.playback.t_s;
        ctx.input_mut(|i| {
            // Shift first: a plain key pattern also matches with Shift held. Keys repeated
            // within one frame all count.
            let mut count = |modifiers, key| i.count_and_consume_key(modifiers, key) as isize;
            let seconds =
                count(Modifiers::SHIFT, Key::ArrowRight) - count(Modifiers::SHIFT, Key::ArrowLeft);
            if seconds != 0 {
                studio.robot_seek(t_s + seconds as f64);
            }
            let samples =
                count(Modifiers::NONE, Key::ArrowRight) - count(Modifiers::NONE, Key::ArrowLeft);
            if samples != 0 {
                studio.robot_step(samples);
            }
            let mut pressed = |key| i.consume_key(Modifiers::NONE, key);
            if pressed(Key::Space) {
                studio.robot_toggle_play();
            }
            if pressed(Key::Home) {
                studio.robot_seek(0.0);
            }
            if pressed(Key::End) {
                studio.robot_seek(f64::INFINITY);
            }
            if pressed(Key::L) {
                studio.robot.playback.looping = !studio.robot.playback.looping;
            }
            if pressed(Key::F) {
                studio.robot.toggle_follow();
            }
            let speeds = crate::app::robot::SPEED_RANGE;
            let speed = &mut studio.robot.playback.speed;
            if pressed(Key::Minus) {
                *speed = (*speed / 2.0).clamp(*speeds.start(), *speeds.end());
            }
            if pressed(Key::Plus) || pressed(Key::Equals) {
                *speed = (*speed * 2.0).clamp(*speeds.start(), *speeds.end());
            }
            if studio.robot.simulating() && pressed(Key::Escape) {
                studio.cancel_simulation();
            }
        });
    }
}
