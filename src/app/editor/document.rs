//! The map being edited: its file, unsaved changes, undo history and a revision number that
//! every change bumps (runs on an older revision are stale).

use std::path::{Path, PathBuf};

use crate::app::editor::edit::{CellState, Edit, EditHistory};
use crate::file_error::FileError;
use crate::map::formats::{LoadOptions, MapFormat, load_map, save_map};
use crate::map::{Cell, GridMap};

/// One open map.
#[derive(Debug, Clone)]
pub struct MapDocument {
    map: GridMap,
    /// Where the map is saved, in a writable format; `None` for new and imported maps.
    pub path: Option<PathBuf>,
    /// Whether there are changes since the last save.
    pub dirty: bool,
    /// Unique among the documents of this process (what a cached scene was drawn from).
    id: u64,
    revision: u64,
    history: EditHistory,
    stroke: Vec<(Cell, CellState, CellState)>,
    /// Start and goal before the marker drag in progress (recorded at the stroke's end).
    dragged_from: Option<(Cell, Cell)>,
}

impl MapDocument {
    /// A document for a map that has no file yet.
    pub fn new(map: GridMap) -> Self {
        Self {
            map,
            path: None,
            dirty: false,
            id: crate::app::next_id(),
            revision: 0,
            history: EditHistory::default(),
            stroke: Vec::new(),
            dragged_from: None,
        }
    }

    /// Opens or imports a map file. Files in a format we write become the document's file;
    /// imports (PNG, literature JSON) must be saved under a new name.
    pub fn open(path: &Path) -> Result<(Self, Vec<String>), FileError> {
        let loaded = load_map(path, &LoadOptions::default())?;
        let mut warnings = loaded.warnings.clone();
        warnings.extend(loaded.endpoints_note("move them with the Start and Goal tools (S and G)"));
        let mut document = Self::new(loaded.map);
        if loaded.format == MapFormat::DiacoJson {
            document.path = Some(path.to_owned());
        }
        Ok((document, warnings))
    }

    /// Saves to `path` (format by extension), atomically; it becomes the document's file when
    /// the format keeps everything (our JSON).
    pub fn save_as(&mut self, path: &Path) -> Result<(), FileError> {
        save_map(&self.map, path)?;
        if MapFormat::from_extension(path) == Some(MapFormat::DiacoJson) {
            self.path = Some(path.to_owned());
            self.dirty = false;
        }
        Ok(())
    }

    /// The map.
    pub fn map(&self) -> &GridMap {
        &self.map
    }

    /// Unique among the documents of this process.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Bumped by every change; a run remembers the revision it planned on.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    fn changed(&mut self) {
        self.revision += 1;
        self.dirty = true;
    }

    /// Paints cells as part of the current brush stroke (start and goal are never painted
    /// over). The stroke becomes one undo step at [`Self::end_stroke`].
    pub fn paint(&mut self, cells: impl IntoIterator<Item = Cell>, blocked: bool) {
        let (start, goal) = (self.map.start(), self.map.goal());
        self.change_cells(cells, |map, cell| {
            if cell != start && cell != goal {
                map.set_blocked(cell, blocked);
            }
        });
    }

    /// Paints terrain of cost `cost` on the free cells among `cells` (obstacles keep no
    /// terrain), as part of the current stroke like [`Self::paint`].
    pub fn paint_terrain(&mut self, cells: impl IntoIterator<Item = Cell>, cost: u8) {
        self.change_cells(cells, |map, cell| {
            let _ = map.set_cost(cell, cost);
        });
    }

    /// Applies `change` to each cell inside the map and records what it changed in the stroke.
    fn change_cells(
        &mut self,
        cells: impl IntoIterator<Item = Cell>,
        change: impl Fn(&mut GridMap, Cell),
    ) {
        let mut any = false;
        for cell in cells {
            if !self.map.contains(cell) {
                continue;
            }
            let before = CellState::of(&self.map, cell);
            change(&mut self.map, cell);
            let after = CellState::of(&self.map, cell);
            if before != after {
                self.stroke.push((cell, before, after));
                any = true;
            }
        }
        if any {
            self.changed();
        }
    }

    /// Ends the brush stroke or the marker drag: everything painted, and the markers' move,
    /// since the last call is one undo step each.
    pub fn end_stroke(&mut self) {
        let stroke = std::mem::take(&mut self.stroke);
        self.history.record(Edit::Cells(stroke));
        if let Some(before) = self.dragged_from.take() {
            let after = (self.map.start(), self.map.goal());
            if after != before {
                self.history.record(Edit::Endpoints { before, after });
            }
        }
    }

    /// Moves start and goal to free cells as one undo step; returns whether anything changed.
    pub fn set_endpoints(&mut self, start: Cell, goal: Cell) -> bool {
        let moved = self.drag_endpoints(start, goal);
        self.end_stroke();
        moved
    }

    /// Moves start and goal to free cells as part of a marker drag: the whole drag is one undo
    /// step at [`Self::end_stroke`]. Returns whether anything changed.
    pub fn drag_endpoints(&mut self, start: Cell, goal: Cell) -> bool {
        let before = (self.map.start(), self.map.goal());
        if before == (start, goal) || self.map.is_blocked(start) || self.map.is_blocked(goal) {
            return false;
        }
        // The goal's check first: once the start has moved, the goal cannot fail.
        let moved = self.map.check_endpoint("goal", goal).is_ok()
            && self
                .map
                .set_start(start)
                .and_then(|()| self.map.set_goal(goal))
                .is_ok();
        if !moved {
            return false;
        }
        self.dragged_from.get_or_insert(before);
        self.changed();
        true
    }

    /// Replaces the whole map (new, resize, random, clear) as one undo step.
    pub fn replace(&mut self, map: GridMap) {
        let before = Box::new(std::mem::replace(&mut self.map, map));
        self.history.record(Edit::Replace {
            before,
            after: Box::new(self.map.clone()),
        });
        self.changed();
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) -> bool {
        self.end_stroke();
        let done = self.history.undo(&mut self.map);
        if done {
            self.changed();
        }
        done
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) -> bool {
        let done = self.history.redo(&mut self.map);
        if done {
            self.changed();
        }
        done
    }

    /// Whether undo has something to do.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo() || !self.stroke.is_empty() || self.dragged_from.is_some()
    }

    /// Whether redo has something to do.
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// The document's name: its file's name, or the map's for a map without a file.
    pub fn name(&self) -> String {
        self.path
            .as_deref()
            .and_then(|p| p.file_name())
            .and_then(|n| n.to_str())
            .map_or_else(|| self.map.name().to_owned(), str::to_owned)
    }

    /// The name shown in the title bar, with `•` when there are unsaved changes.
    pub fn title(&self) -> String {
        let name = self.name();
        if self.dirty {
            format!("{name} •")
        } else {
            name
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stroke_is_one_undo_step_and_spares_the_endpoints() {
        let mut doc = MapDocument::new(GridMap::new("t", 5, 5).unwrap());
        doc.paint([Cell::new(0, 0), Cell::new(1, 0)], true);
        doc.paint([Cell::new(2, 0)], true);
        doc.end_stroke();
        assert!(doc.map().is_free(Cell::new(0, 0)), "start is never painted");
        assert_eq!(doc.map().obstacle_count(), 2);
        assert!(doc.dirty);
        assert!(doc.undo());
        assert_eq!(doc.map().obstacle_count(), 0);
        assert!(doc.redo());
        assert_eq!(doc.map().obstacle_count(), 2);
    }

    #[test]
    fn terrain_strokes_undo_and_spare_obstacles() {
        let mut doc = MapDocument::new(GridMap::new("t", 5, 5).unwrap());
        doc.paint([Cell::new(2, 2)], true);
        doc.end_stroke();
        doc.paint_terrain([Cell::new(1, 2), Cell::new(2, 2), Cell::new(3, 2)], 5);
        doc.paint_terrain([Cell::new(3, 2)], 3);
        doc.end_stroke();
        let map = doc.map();
        assert_eq!(
            (map.cost(Cell::new(1, 2)), map.cost(Cell::new(3, 2))),
            (5, 3)
        );
        assert!(map.is_blocked(Cell::new(2, 2)) && map.cost(Cell::new(2, 2)) == 1);
        assert!(doc.undo());
        assert!(!doc.map().has_costs(), "one stroke, one undo step");
        assert!(doc.redo());
        assert_eq!(doc.map().cost(Cell::new(3, 2)), 3);
    }

    #[test]
    fn endpoints_refuse_obstacles() {
        let mut doc = MapDocument::new(GridMap::new("t", 5, 5).unwrap());
        doc.paint([Cell::new(2, 2)], true);
        doc.end_stroke();
        assert!(!doc.set_endpoints(Cell::new(2, 2), Cell::new(4, 4)));
        assert!(doc.set_endpoints(Cell::new(4, 4), Cell::new(0, 0)));
        assert_eq!(doc.map().start(), Cell::new(4, 4));
        assert!(doc.undo());
        assert_eq!(doc.map().start(), Cell::new(0, 0));
    }

    #[test]
    fn a_marker_drag_is_one_undo_step() {
        let mut doc = MapDocument::new(GridMap::new("t", 5, 5).unwrap());
        let goal = doc.map().goal();
        for col in 1..4 {
            assert!(doc.drag_endpoints(Cell::new(col, 0), goal));
        }
        doc.end_stroke();
        assert_eq!(doc.map().start(), Cell::new(3, 0));
        assert!(doc.undo());
        assert_eq!(
            doc.map().start(),
            Cell::new(0, 0),
            "the whole drag is undone"
        );
        assert!(!doc.undo(), "one step only");
        assert!(doc.redo());
        assert_eq!(doc.map().start(), Cell::new(3, 0));
    }
}
