//! The map editor's data: the document and its undoable edits, the tools, and what waits
//! for "discard unsaved changes?". Imports no studio.

pub mod document;
pub mod edit;

use std::path::PathBuf;

use crate::map::GridMap;

/// What waits for the user to confirm discarding unsaved changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    /// Open this file.
    Open(PathBuf),
    /// Replace the map with this one (New, recovered autosave, …).
    Replace(Box<GridMap>),
    /// Close the app.
    Quit,
}

/// The editing tools.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Tool {
    /// Paint obstacles with the brush.
    #[default]
    Paint,
    /// Erase obstacles with the brush.
    Erase,
    /// Drag a rectangle of obstacles.
    Rectangle,
    /// Fill the connected region under the cursor with obstacles (or free it).
    Fill,
    /// Click to place the start.
    Start,
    /// Click to place the goal.
    Goal,
    /// Drag a selection; Delete clears its obstacles.
    Select,
    /// Paint terrain of one class with the brush, a rectangle or a fill ([`TerrainPen`]).
    Terrain,
}

/// How the Terrain tool lays its class down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TerrainShape {
    /// Drag to paint with the brush.
    #[default]
    Brush,
    /// Drag a rectangle.
    Rectangle,
    /// Click to fill the connected free cells of the same cost.
    Fill,
}

impl TerrainShape {
    /// Every shape, for the toolbar.
    pub const ALL: [TerrainShape; 3] = [
        TerrainShape::Brush,
        TerrainShape::Rectangle,
        TerrainShape::Fill,
    ];

    /// The toolbar label.
    pub fn label(self) -> &'static str {
        match self {
            TerrainShape::Brush => "brush",
            TerrainShape::Rectangle => "rectangle",
            TerrainShape::Fill => "fill",
        }
    }
}

/// What the Terrain tool paints: a shape and a cost (one of the map's terrain classes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TerrainPen {
    /// How it is laid down.
    pub shape: TerrainShape,
    /// The cost it paints, 1–9.
    pub cost: u8,
}

impl Default for TerrainPen {
    /// The brush with mud (cost 5): what a teacher paints across the straight line.
    fn default() -> Self {
        Self {
            shape: TerrainShape::Brush,
            cost: 5,
        }
    }
}

impl Tool {
    /// Every tool, for the toolbar.
    pub const ALL: [Tool; 8] = [
        Tool::Paint,
        Tool::Erase,
        Tool::Rectangle,
        Tool::Fill,
        Tool::Start,
        Tool::Goal,
        Tool::Select,
        Tool::Terrain,
    ];

    /// The toolbar label.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Paint => "Paint",
            Tool::Erase => "Erase",
            Tool::Rectangle => "Rectangle",
            Tool::Fill => "Fill",
            Tool::Start => "Start",
            Tool::Goal => "Goal",
            Tool::Select => "Select",
            Tool::Terrain => "Terrain",
        }
    }

    /// What the tool does, for its tooltip.
    pub fn help(self) -> &'static str {
        match self {
            Tool::Paint => "Drag to paint obstacles with the brush.",
            Tool::Erase => "Drag to erase obstacles with the brush.",
            Tool::Rectangle => "Drag a rectangle of obstacles; hold Shift to erase.",
            Tool::Fill => {
                "Click a free region to fill it with obstacles, or an obstacle region to free it."
            }
            Tool::Start => "Click a free cell to put the start there, or drag the green marker.",
            Tool::Goal => "Click a free cell to put the goal there, or drag the red marker.",
            Tool::Select => "Drag a selection; Delete clears its obstacles.",
            Tool::Terrain => {
                "Paint terrain of the chosen class (grass, gravel, mud, …) with the brush, a rectangle or a fill; the number keys 1–9 pick the class."
            }
        }
    }
}
