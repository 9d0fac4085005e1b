//! The primary button's whole gesture over a canvas, from every pointer event of the frame.
//!
//! egui's `Response` sees one pointer position per frame. A slow frame (a busy machine, a
//! large map) batches many events: a quick flick can press, move twenty cells and release
//! within one frame, and a drag reported per frame starts where the pointer already is, not
//! where it was pressed. [`PrimaryGesture::steps`] replays the frame's events in order, so a
//! tool sees the press where it happened, every position in between and the release.

use egui::{Event, LayerId, Pos2, Rect};

/// One event of the primary button's gesture, at its screen position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointerStep {
    /// The button went down on the canvas: a gesture begins.
    Press(Pos2),
    /// The pointer moved while the gesture is held.
    Move(Pos2),
    /// The button came up: the gesture ends.
    Release(Pos2),
}

impl PointerStep {
    /// Where the step happened.
    pub fn pos(self) -> Pos2 {
        match self {
            PointerStep::Press(pos) | PointerStep::Move(pos) | PointerStep::Release(pos) => pos,
        }
    }
}

/// Whether a gesture of the primary button is held on one canvas, between frames.
#[derive(Debug, Clone, Copy, Default)]
pub struct PrimaryGesture {
    held: bool,
}

impl PrimaryGesture {
    /// The primary button's steps this frame on the canvas drawn at `rect` in `layer`, in the
    /// order they happened. A gesture begins only with a press inside `rect` where nothing is
    /// drawn above the canvas (a menu, the layer that catches a menu's closing click, a
    /// modal); once begun it follows the pointer anywhere until the release.
    pub fn steps(&mut self, ctx: &egui::Context, layer: LayerId, rect: Rect) -> Vec<PointerStep> {
        let owns = |pos: Pos2| rect.contains(pos) && ctx.layer_id_at(pos) == Some(layer);
        let events = ctx.input(|i| i.events.clone());
        let mut steps = Vec::new();
        for event in events {
            match event {
                Event::PointerButton {
                    pos,
                    button: egui::PointerButton::Primary,
                    pressed: true,
                    ..
                } if !self.held && owns(pos) => {
                    self.held = true;
                    steps.push(PointerStep::Press(pos));
                }
                Event::PointerMoved(pos) if self.held => steps.push(PointerStep::Move(pos)),
                Event::PointerButton {
                    pos,
                    button: egui::PointerButton::Primary,
                    pressed: false,
                    ..
                } if self.held => {
                    self.held = false;
                    steps.push(PointerStep::Release(pos));
                }
                _ => {}
            }
        }
        // A release the canvas never saw (the window lost the pointer, focus went elsewhere)
        // ends the gesture where the pointer was last.
        if self.held && !ctx.input(|i| i.pointer.primary_down()) {
            self.held = false;
            if let Some(pos) = ctx.input(|i| i.pointer.latest_pos()) {
                steps.push(PointerStep::Release(pos));
            }
        }
        steps
    }
}
