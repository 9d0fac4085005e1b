//! Fixtures of the headless app tests: file dialogs answered from queues and a small map.

#![allow(
    clippy::unwrap_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use diaco::app::dialogs::{DialogPurpose, FileDialogs};
use diaco::map::{Cell, GridMap};

/// File dialogs that answer from queues the test fills.
#[derive(Clone, Default)]
pub struct ScriptedDialogs {
    /// Answers of the open dialogs, in order (none left: the dialog is cancelled).
    pub opens: Arc<Mutex<VecDeque<PathBuf>>>,
    /// Answers of the save dialogs, in order.
    pub saves: Arc<Mutex<VecDeque<PathBuf>>>,
}

impl FileDialogs for ScriptedDialogs {
    fn pick_open(&mut self, _purpose: DialogPurpose) -> Option<PathBuf> {
        self.opens.lock().unwrap().pop_front()
    }

    fn pick_save(&mut self, _purpose: DialogPurpose, _suggested: &Path) -> Option<PathBuf> {
        self.saves.lock().unwrap().pop_front()
    }
}

/// Ten by eight cells with a wall in column 5 from row 1 to row 5.
pub fn small_map() -> GridMap {
    let mut map = GridMap::new("small", 10, 8).unwrap();
    for row in 1..6 {
        map.set_blocked(Cell::new(5, row), true);
    }
    map
}
