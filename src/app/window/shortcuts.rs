//! The keyboard: each frame, before the panels draw, every key of the command table
//! ([`crate::app::commands::COMMANDS`]) is read in its order, and each press runs its
//! command, through the same [`DiacoApp::run_command`] as the menus and the palette.

use super::*;
use crate::app::commands::{KeyFocus, bindings_in_reading_order};

impl DiacoApp {
    /// Runs the commands whose keys were pressed this frame (a key held down counts every
    /// repeat; a key goes to the first available command it is bound to).
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        if self.file_dialog.is_open() {
            // The keys belong to the file dialog (Esc cancels it, Enter confirms a name).
            return;
        }
        let pressed_a_key = ctx.input(|i| {
            (i.events.iter()).any(|e| matches!(e, egui::Event::Key { pressed: true, .. }))
        });
        if !pressed_a_key {
            // Most frames (a plot's animation, a run streaming in) have no key to read.
            return;
        }
        let typing = ctx.text_edit_focused();
        let widget_wants_keys = ctx.egui_wants_keyboard_input();
        let focused = ctx.memory(|m| m.focused().is_some());
        for &(command, binding) in bindings_in_reading_order() {
            // The palette's field has the keys once it is open, also the keys of the frame
            // that opened it (its Ctrl+Shift+P is read before any plain key).
            let palette = self.palette.is_open();
            let blocked = match binding.focus {
                KeyFocus::Anywhere => false,
                KeyFocus::UnlessTyping => typing || palette,
                KeyFocus::UnlessWidgetWantsKeys => widget_wants_keys || palette,
                KeyFocus::UnlessFocused => focused || palette,
            };
            if blocked || !command.available(self.command_context()) {
                continue;
            }
            let shortcut = binding.shortcut;
            let presses = ctx
                .input_mut(|i| i.count_and_consume_key(shortcut.modifiers, shortcut.logical_key));
            for _ in 0..presses {
                self.run_command(command);
            }
        }
    }
}
