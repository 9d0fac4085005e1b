//! Map edits: the brush, rectangles, flood fill, resizing, clearing, undo and redo.

use crate::map::{Cell, GridMap};

use super::*;

impl Studio {
    /// Cells within the brush radius of `centre`.
    pub fn brush_cells(&self, centre: Cell) -> Vec<Cell> {
        let r = self.brush as isize;
        let map = self.doc.map();
        let mut cells = Vec::new();
        for dr in -r..=r {
            for dc in -r..=r {
                if dr * dr + dc * dc > r * r + r {
                    continue;
                }
                let (Some(col), Some(row)) = (
                    centre.col.checked_add_signed(dc),
                    centre.row.checked_add_signed(dr),
                ) else {
                    continue;
                };
                let cell = Cell::new(col, row);
                if map.contains(cell) {
                    cells.push(cell);
                }
            }
        }
        cells
    }

    /// Cells of the rectangle between two corners (inclusive).
    pub fn rect_cells(a: Cell, b: Cell) -> impl Iterator<Item = Cell> {
        let (c0, c1) = (a.col.min(b.col), a.col.max(b.col));
        let (r0, r1) = (a.row.min(b.row), a.row.max(b.row));
        (r0..=r1).flat_map(move |row| (c0..=c1).map(move |col| Cell::new(col, row)))
    }

    /// Flood-fills the 4-connected region of `seed` with its opposite state.
    pub fn flood_fill(&mut self, seed: Cell) {
        let map = self.doc.map();
        if !map.contains(seed) {
            return;
        }
        let target = map.is_blocked(seed);
        let region = self.region_of(seed, |map, cell| map.is_blocked(cell) == target);
        self.doc.paint(region, !target);
        self.doc.end_stroke();
    }

    /// Fills the 4-connected free cells of `seed`'s cost with the Terrain tool's cost (one
    /// undo step); an obstacle takes no terrain.
    pub fn terrain_fill(&mut self, seed: Cell) {
        let map = self.doc.map();
        if map.is_blocked(seed) {
            return;
        }
        let cost = map.cost(seed);
        let region = self.region_of(seed, |map, cell| {
            map.is_free(cell) && map.cost(cell) == cost
        });
        self.doc.paint_terrain(region, self.terrain_pen.cost);
        self.doc.end_stroke();
    }

    /// The 4-connected region of `seed` (inside the map) whose cells all pass `same`.
    fn region_of(&self, seed: Cell, same: impl Fn(&GridMap, Cell) -> bool) -> Vec<Cell> {
        let map = self.doc.map();
        let mut seen = vec![false; map.len()];
        let mut stack = vec![seed];
        let mut region = Vec::new();
        seen[map.index(seed)] = true;
        while let Some(cell) = stack.pop() {
            region.push(cell);
            for direction in [
                crate::map::Direction::North,
                crate::map::Direction::East,
                crate::map::Direction::South,
                crate::map::Direction::West,
            ] {
                if let Some(next) = map.step(cell, direction)
                    && !seen[map.index(next)]
                    && same(map, next)
                {
                    seen[map.index(next)] = true;
                    stack.push(next);
                }
            }
        }
        region
    }

    /// Clears the obstacles inside the selection.
    pub fn clear_selection(&mut self) {
        if let Some((a, b)) = self.selection {
            self.doc.paint(Self::rect_cells(a, b), false);
            self.doc.end_stroke();
        }
    }

    /// Resizes the map, keeping the overlapping cells; start and goal stay where they fit.
    pub fn resize(&mut self, width: usize, height: usize) {
        let old = self.doc.map();
        let mut map = match GridMap::new(old.name(), width, height) {
            Ok(map) => map,
            Err(error) => return self.fail(error.to_string()),
        };
        let _ = map.set_cell_size_m(old.cell_size_m());
        map.set_terrain(old.terrain().clone());
        for row in 0..height.min(old.height()) {
            for col in 0..width.min(old.width()) {
                let cell = Cell::new(col, row);
                map.set_blocked(cell, old.is_blocked(cell));
                let _ = map.set_cost(cell, old.cost(cell));
            }
        }
        let (start, goal) = (old.start(), old.goal());
        if map.set_start(start).is_err() || map.set_goal(goal).is_err() || start == goal {
            let placed = map.place_default_endpoints();
            if placed.is_err() {
                return self.fail("The resized map has no free cell for start and goal");
            }
        }
        self.doc.replace(map);
    }

    /// Removes every obstacle (one undo step).
    pub fn clear_obstacles(&mut self) {
        let mut map = self.doc.map().clone();
        for index in 0..map.len() {
            let cell = map.cell_at(index);
            map.set_blocked(cell, false);
        }
        self.doc.replace(map);
    }

    /// Replaces the map by random obstacles of that size, density and seed (one undo step),
    /// or says why it cannot.
    pub fn random_obstacles(&mut self, width: usize, height: usize, density: f64, seed: u64) {
        match crate::map::generate::random_obstacles(width, height, density, seed) {
            Ok(map) => self.doc.replace(map),
            Err(error) => self.fail(error.to_string()),
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if !self.doc.undo() {
            self.inform("Nothing to undo");
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if !self.doc.redo() {
            self.inform("Nothing to redo");
        }
    }
}
