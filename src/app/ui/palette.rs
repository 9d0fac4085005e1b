//! The command palette (Ctrl+Shift+P, as in VS Code and rerun): every available command of
//! [`COMMANDS`], and of the [`choices`] of an example map, a robot or a recent file, whose
//! label or tooltip holds the typed words; ↑ and ↓ choose, Enter or a click runs it, Esc or a
//! click outside closes it.

use crate::app::commands::{COMMANDS, Command, CommandContext, Entry, choices, shortcut_text};

/// The palette's heading, also the name of its text field.
pub const PALETTE_LABEL: &str = "Run a command";

/// The most rows the list shows before it scrolls.
const LIST_HEIGHT: f32 = 320.0;

/// The palette's state: whether it is open, what is typed, which row is chosen.
#[derive(Debug, Default)]
pub struct CommandPalette {
    open: bool,
    query: String,
    selected: usize,
    /// Set when the palette opens: its text field takes the keyboard once (asking every
    /// frame would take the text input method's ownership away from it each time, and typed
    /// text would be lost on X11).
    focus_field: bool,
}

impl CommandPalette {
    /// Opens the palette with nothing typed, or closes it.
    pub fn toggle(&mut self) {
        self.open = !self.open;
        self.query.clear();
        self.selected = 0;
        self.focus_field = self.open;
    }

    /// Whether the palette is open.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// The commands the typed words find, in the table's order (the palette itself left out),
    /// then the choices.
    pub fn found(&self, context: CommandContext<'_>) -> Vec<Entry> {
        COMMANDS
            .iter()
            .filter(|row| row.command != Command::Palette)
            .map(Entry::of)
            .chain(choices(context.studio))
            .filter(|entry| entry.command.available(context) && entry.matches(&self.query))
            .collect()
    }
}

/// Draws the open palette over the window; returns the command chosen this frame (the
/// palette has closed then).
pub fn palette_ui(
    ctx: &egui::Context,
    palette: &mut CommandPalette,
    context: CommandContext<'_>,
) -> Option<Command> {
    if !palette.open {
        return None;
    }
    let (up, down, enter, escape) = ctx.input_mut(|i| {
        use egui::{Key, Modifiers};
        (
            i.count_and_consume_key(Modifiers::NONE, Key::ArrowUp),
            i.count_and_consume_key(Modifiers::NONE, Key::ArrowDown),
            i.consume_key(Modifiers::NONE, Key::Enter),
            i.consume_key(Modifiers::NONE, Key::Escape),
        )
    });
    let field = egui::Id::unique("command-palette-query");
    let opened = std::mem::take(&mut palette.focus_field);
    if opened {
        take_text_typed_with_the_opening_key(ctx, field, &mut palette.query);
    }
    let mut chosen = None;
    let modal = egui::Modal::new(egui::Id::unique("command-palette")).show(ctx, |ui| {
        ui.set_width(440.0);
        let label = ui.strong(PALETTE_LABEL);
        let typed = ui
            .add(
                egui::TextEdit::singleline(&mut palette.query)
                    .id(field)
                    .hint_text("Type part of a command's name…")
                    .desired_width(f32::INFINITY),
            )
            .labelled_by(label.id);
        if opened {
            typed.request_focus();
        }
        if typed.changed() {
            palette.selected = 0;
        }
        // Found once the field has taken this frame's text, so an Enter that came with it
        // runs what the whole query finds.
        let found = palette.found(context);
        let last = found.len().saturating_sub(1);
        palette.selected = (palette.selected + down).saturating_sub(up).min(last);
        if enter {
            chosen = found.get(palette.selected).map(|entry| entry.command);
        }
        ui.separator();
        if found.is_empty() {
            ui.weak("No command matches.");
        }
        let mut list = egui::ScrollArea::vertical()
            .max_height(LIST_HEIGHT)
            .min_scrolled_height(LIST_HEIGHT);
        if opened || typed.changed() {
            list = list.vertical_scroll_offset(0.0);
        }
        list.show(ui, |ui| {
            for (index, entry) in found.iter().enumerate() {
                // Every row has a key column, empty or not, so every label sits left.
                let keys = shortcut_text(ui.ctx(), entry.command).unwrap_or_default();
                let label = entry.label.as_ref();
                let button =
                    egui::Button::selectable(index == palette.selected, label).shortcut_text(keys);
                let response = ui
                    .add_sized([ui.available_width(), 0.0], button)
                    .on_hover_text(entry.tooltip.as_ref());
                if index == palette.selected && (up > 0 || down > 0) {
                    response.scroll_to_me(None);
                }
                if response.clicked() {
                    chosen = Some(entry.command);
                }
            }
        });
    });
    if chosen.is_some() || escape || modal.should_close() {
        palette.toggle();
    }
    chosen
}

/// Moves the text of this frame's input into `query`, the cursor of the field `field` after
/// it: a slow frame batches the keys typed after Ctrl+Shift+P with it, and the field cannot
/// take them in the frame that opens it (it is not focused yet, and the palette's first frame
/// in a session only measures it).
fn take_text_typed_with_the_opening_key(ctx: &egui::Context, field: egui::Id, query: &mut String) {
    ctx.input_mut(|i| {
        i.events.retain(|event| match event {
            egui::Event::Text(text) => {
                query.push_str(text);
                false
            }
            _ => true,
        });
    });
    let mut state = egui::text_edit::TextEditState::load(ctx, field).unwrap_or_default();
    let end = egui::text::CCursor::new(query.chars().count());
    state
        .cursor
        .set_char_range(Some(egui::text::CCursorRange::one(end)));
    state.store(ctx, field);
}
