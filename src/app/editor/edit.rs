//! Undo and redo for every map edit: each edit records only what it changed, so undo history
//! stays small on large maps.

use crate::map::{Cell, GridMap};

/// The cells of a brush stroke from `a` to `b`, both included: Bresenham's line, with a
/// side cell added at each diagonal step so the stroke is 4-connected (a painted wall has
/// no diagonal gap an ant could slip through). A fast drag reports pointer positions many
/// cells apart; painting this line between them leaves no cell out.
pub fn line_cells(a: Cell, b: Cell) -> Vec<Cell> {
    let (mut col, mut row) = (a.col as isize, a.row as isize);
    let (end_col, end_row) = (b.col as isize, b.row as isize);
    let (dc, dr) = ((end_col - col).abs(), -(end_row - row).abs());
    let (step_c, step_r) = ((end_col - col).signum(), (end_row - row).signum());
    let mut error = dc + dr;
    let mut cells = vec![a];
    while (col, row) != (end_col, end_row) {
        let twice = 2 * error;
        let move_col = twice >= dr;
        let move_row = twice <= dc;
        if move_col {
            error += dr;
            col += step_c;
        }
        if move_row {
            if move_col {
                // The side cell of a diagonal step (coordinates stay in 0..=max(a, b)).
                cells.push(Cell::new(col as usize, row as usize));
            }
            error += dc;
            row += step_r;
        }
        cells.push(Cell::new(col as usize, row as usize));
    }
    cells
}

/// What an edit changes of one cell: whether it is an obstacle and, if free, its terrain cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellState {
    /// Whether the cell is an obstacle.
    pub blocked: bool,
    /// Its terrain cost (1 for an obstacle).
    pub cost: u8,
}

impl CellState {
    /// The state of `cell` on `map`.
    pub fn of(map: &GridMap, cell: Cell) -> Self {
        Self {
            blocked: map.is_blocked(cell),
            cost: map.cost(cell),
        }
    }

    /// Gives `cell` this state on `map`.
    fn apply(self, map: &mut GridMap, cell: Cell) {
        map.set_blocked(cell, self.blocked);
        // A free cell takes its cost back; an obstacle has none (`set_cost` leaves it).
        let _ = map.set_cost(cell, self.cost);
    }
}

/// One undoable change of a map.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Cells whose obstacle state or terrain changed: `(cell, before, after)`.
    Cells(Vec<(Cell, CellState, CellState)>),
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
                if forward {
                    for &(cell, _, after) in changes {
                        after.apply(map, cell);
                    }
                } else {
                    // Backwards, last change first: a cell changed twice in one stroke ends
                    // as it began.
                    for &(cell, before, _) in changes.iter().rev() {
                        before.apply(map, cell);
                    }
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
    fn a_stroke_line_is_four_connected_and_covers_every_column() {
        let (a, b) = (Cell::new(1, 2), Cell::new(17, 7));
        let cells = line_cells(a, b);
        assert_eq!((cells[0], *cells.last().unwrap()), (a, b));
        for pair in cells.windows(2) {
            let step = pair[0].col.abs_diff(pair[1].col) + pair[0].row.abs_diff(pair[1].row);
            assert_eq!(step, 1, "{pair:?} is not a side step");
        }
        for col in 1..=17 {
            assert!(
                cells.iter().any(|c| c.col == col),
                "column {col} is skipped"
            );
        }
        assert_eq!(line_cells(b, b), vec![b]);
        assert_eq!(line_cells(Cell::new(3, 3), Cell::new(3, 0)).len(), 4);
    }

    #[test]
    fn undo_and_redo_restore_cells_terrain_and_endpoints() {
        let mut map = GridMap::new("t", 4, 4).unwrap();
        let mut history = EditHistory::default();
        map.set_cost(Cell::new(1, 1), 5).unwrap();
        let original = map.clone();
        let mud = CellState::of(&map, Cell::new(1, 1));
        map.set_blocked(Cell::new(1, 1), true);
        let wall = CellState::of(&map, Cell::new(1, 1));
        history.record(Edit::Cells(vec![(Cell::new(1, 1), mud, wall)]));
        let before = (map.start(), map.goal());
        map.set_goal(Cell::new(2, 0)).unwrap();
        history.record(Edit::Endpoints {
            before,
            after: (map.start(), map.goal()),
        });
        let edited = map.clone();
        assert!(history.undo(&mut map) && history.undo(&mut map));
        assert_eq!(map, original, "the mud under the wall comes back");
        assert!(!history.undo(&mut map));
        assert!(history.redo(&mut map) && history.redo(&mut map));
        assert_eq!(map, edited);
    }
}
