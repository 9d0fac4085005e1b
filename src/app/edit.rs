//! Undo and redo for every map edit: each edit records only what it changed, so undo history
//! stays small on large maps.

use crate::map::{Cell, GridMap};

/// One undoable change of a map.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Cells whose obstacle state changed: `(cell, blocked before, blocked after)`.
    Cells(Vec<(Cell, bool, bool)>),
    /// Start and goal moved: `(start, goal)` before and after.
    Endpoints {
        /// Start and goal before the edit.
        before: (Cell, Cell),
        /// Start and goal after the edit.
        after: (Cell, Cell),
    },
    /// The whole map replaced (new, resize, random, clear).
    Replace {
        /// The map before.
        before: Box<GridMap>,
        /// The map after.
        after: Box<GridMap>,
    },
}

impl Edit {
    fn apply(&self, map: &mut GridMap, forward: bool) {
        match self {
            Edit::Cells(changes) => {
                for &(cell, before, after) in changes {
                    map.set_blocked(cell, if forward { after } else { before });
                }
            }
            Edit::Endpoints { before, after } => {
                let (start, goal) = if forward { *after } else { *before };
                // Both were legal when recorded and cells are restored first, so this holds.
                let _ = map.set_start(start);
                let _ = map.set_goal(goal);
            }
            Edit::Replace { before, after } => {
                *map = if forward {
                    (**after).clone()
                } else {
                    (**before).clone()
                };
            }
        }
    }
}

/// The undo and redo stacks of one document.
#[derive(Debug, Clone, Default)]
pub struct EditHistory {
    undo: Vec<Edit>,
    redo: Vec<Edit>,
}

/// The most edits kept for undo.
const MAX_UNDO: usize = 500;

impl EditHistory {
    /// Records an edit that was just applied; clears the redo stack.
    pub fn record(&mut self, edit: Edit) {
        if matches!(&edit, Edit::Cells(changes) if changes.is_empty()) {
            return;
        }
        self.undo.push(edit);
        if self.undo.len() > MAX_UNDO {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Undoes the last edit on `map`; false when there is nothing to undo.
    pub fn undo(&mut self, map: &mut GridMap) -> bool {
        let Some(edit) = self.undo.pop() else {
            return false;
        };
        edit.apply(map, false);
        self.redo.push(edit);
        true
    }

    /// Redoes the last undone edit on `map`; false when there is nothing to redo.
    pub fn redo(&mut self, map: &mut GridMap) -> bool {
        let Some(edit) = self.redo.pop() else {
            return false;
        };
        edit.apply(map, true);
        self.undo.push(edit);
        true
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything (after opening another map).
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undo_and_redo_restore_cells_and_endpoints() {
        let mut map = GridMap::new("t", 4, 4).unwrap();
        let original = map.clone();
        let mut history = EditHistory::default();
        map.set_blocked(Cell::new(1, 1), true);
        history.record(Edit::Cells(vec![(Cell::new(1, 1), false, true)]));
        let before = (map.start(), map.goal());
        map.set_goal(Cell::new(2, 0)).unwrap();
        history.record(Edit::Endpoints {
            before,
            after: (map.start(), map.goal()),
        });
        let edited = map.clone();
        assert!(history.undo(&mut map) && history.undo(&mut map));
        assert_eq!(map, original);
        assert!(!history.undo(&mut map));
        assert!(history.redo(&mut map) && history.redo(&mut map));
        assert_eq!(map, edited);
    }
}
