//! The map canvas: draws a [`MapScene`] with egui (the heat map as a nearest-filtered
//! texture), and turns mouse input into edits with the chosen tool. Scroll to zoom, drag with
//! the middle or right button to pan.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};

use crate::app::editor::edit::line_cells;
use crate::app::editor::{TerrainShape, Tool};
use crate::app::studio::Studio;
use crate::app::ui::pointer::{PointerStep, PrimaryGesture};
use crate::map::Cell;
use crate::render::colormap::Rgba;
use crate::render::layers::{MapScene, Primitive, terrain_color};

/// Zoom, pan and the cached heat-map texture of one map canvas.
pub struct MapCanvas {
    /// Pixels per cell; 0 until the first frame fits the map.
    pub cell_px: f32,
    /// Offset of the map's upper-left corner from the canvas' upper-left corner.
    pub pan: Vec2,
    texture: Option<egui::TextureHandle>,
    texture_colors: Vec<Rgba>,
    /// The primary button's gesture, followed event by event.
    gesture: PrimaryGesture,
    /// What the held gesture does; `None` while the button is up.
    action: Option<CanvasAction>,
    /// Where the canvas was drawn last frame, in screen points.
    pub last_rect: Rect,
    /// The layer it was drawn in last frame (`None` before the first frame).
    last_layer: Option<egui::LayerId>,
}

impl Default for MapCanvas {
    fn default() -> Self {
        Self {
            cell_px: 0.0,
            pan: Vec2::ZERO,
            texture: None,
            texture_colors: Vec::new(),
            gesture: PrimaryGesture::default(),
            action: None,
            last_rect: Rect::NOTHING,
            last_layer: None,
        }
    }
}

fn color(rgba: Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(rgba[0], rgba[1], rgba[2], rgba[3])
}

impl MapCanvas {
    /// Fits the whole map into `size`.
    pub fn fit(&mut self, size: Vec2, width: usize, height: usize) {
        let cell_px = (size.x / width.max(1) as f32).min(size.y / height.max(1) as f32);
        self.cell_px = cell_px.max(0.05);
        self.pan = (size - Vec2::new(width as f32, height as f32) * self.cell_px) / 2.0;
    }

    fn to_screen(&self, origin: Pos2, point: [f64; 2]) -> Pos2 {
        origin + self.pan + Vec2::new(point[0] as f32, point[1] as f32) * self.cell_px
    }

    /// The screen position of a cell's centre as last drawn.
    pub fn screen_centre(&self, cell: Cell) -> Pos2 {
        self.to_screen(
            self.last_rect.min,
            [cell.col as f64 + 0.5, cell.row as f64 + 0.5],
        )
    }

    /// A screen position in cells from the map's upper-left corner.
    fn in_cells(&self, origin: Pos2, pos: Pos2) -> Vec2 {
        (pos - origin - self.pan) / self.cell_px
    }

    /// The cell under a screen position, if it lies on the map.
    pub fn cell_at(&self, origin: Pos2, pos: Pos2, width: usize, height: usize) -> Option<Cell> {
        let local = self.in_cells(origin, pos);
        if local.x < 0.0 || local.y < 0.0 {
            return None;
        }
        let (col, row) = (local.x as usize, local.y as usize);
        (col < width && row < height).then_some(Cell::new(col, row))
    }

    /// The map cell nearest a screen position: a stroke that overshoots the map's edge paints
    /// up to the edge.
    fn nearest_cell(&self, origin: Pos2, pos: Pos2, width: usize, height: usize) -> Cell {
        let local = self.in_cells(origin, pos);
        let clamp = |v: f32, size: usize| (v.max(0.0) as usize).min(size.saturating_sub(1));
        Cell::new(clamp(local.x, width), clamp(local.y, height))
    }

    fn upload(&mut self, ctx: &egui::Context, width: usize, height: usize, colors: &[Rgba]) {
        if self.texture.is_some() && self.texture_colors == colors {
            return;
        }
        let bytes: Vec<u8> = colors.iter().flatten().copied().collect();
        let image = egui::ColorImage::from_rgba_unmultiplied([width, height], &bytes);
        match &mut self.texture {
            Some(texture) if texture.size() == [width, height] => {
                texture.set(image, egui::TextureOptions::NEAREST);
            }
            _ => {
                self.texture =
                    Some(ctx.load_texture("map-cells", image, egui::TextureOptions::NEAREST));
            }
        }
        self.texture_colors = colors.to_vec();
    }

    /// Draws `scene` into `rect` with `painter`.
    pub fn paint(&mut self, ui: &egui::Ui, painter: &egui::Painter, rect: Rect, scene: &MapScene) {
        self.last_rect = rect;
        let origin = rect.min;
        let px = self.cell_px;
        let map_rect = Rect::from_min_size(
            origin + self.pan,
            Vec2::new(scene.width as f32, scene.height as f32) * px,
        );
        for primitive in &scene.primitives {
            match primitive {
                Primitive::Cells { colors } => {
                    self.upload(ui.ctx(), scene.width, scene.height, colors);
                    if let Some(texture) = &self.texture {
                        painter.image(
                            texture.id(),
                            map_rect,
                            Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                            Color32::WHITE,
                        );
                    }
                }
                Primitive::GridLines { color: rgba } => {
                    if px < 6.0 {
                        continue;
                    }
                    let stroke = Stroke::new(1.0, color(*rgba));
                    let visible = map_rect.intersect(rect);
                    for col in 0..=scene.width {
                        let x = map_rect.min.x + col as f32 * px;
                        if x >= visible.min.x && x <= visible.max.x {
                            painter.vline(x, visible.y_range(), stroke);
                        }
                    }
                    for row in 0..=scene.height {
                        let y = map_rect.min.y + row as f32 * px;
                        if y >= visible.min.y && y <= visible.max.y {
                            painter.hline(visible.x_range(), y, stroke);
                        }
                    }
                }
                Primitive::Polyline {
                    points,
                    width,
                    color: rgba,
                } => {
                    let points = points.iter().map(|&p| self.to_screen(origin, p)).collect();
                    painter.add(Shape::line(
                        points,
                        Stroke::new((*width as f32 * px).max(1.0), color(*rgba)),
                    ));
                }
                Primitive::Disc {
                    centre,
                    radius,
                    min_radius_px,
                    color: rgba,
                } => {
                    painter.circle_filled(
                        self.to_screen(origin, *centre),
                        (*radius as f32 * px).max(*min_radius_px as f32),
                        color(*rgba),
                    );
                }
                Primitive::Arrow {
                    from,
                    to,
                    width,
                    color: rgba,
                } => {
                    let (a, b) = (self.to_screen(origin, *from), self.to_screen(origin, *to));
                    painter.arrow(
                        a,
                        b - a,
                        Stroke::new((*width as f32 * px).max(1.0), color(*rgba)),
                    );
                }
                Primitive::CellFill { cell, color: rgba } => {
                    let min = self.to_screen(origin, [cell.col as f64, cell.row as f64]);
                    painter.rect_filled(
                        Rect::from_min_size(min, Vec2::splat(px)),
                        0.0,
                        color(*rgba),
                    );
                }
                Primitive::Label {
                    at,
                    text,
                    size,
                    color: rgba,
                } => {
                    let height = *size as f32 * px;
                    let pos = self.to_screen(origin, *at);
                    if height >= 7.0 && rect.contains(pos) {
                        painter.text(
                            pos,
                            egui::Align2::CENTER_CENTER,
                            text,
                            egui::FontId::monospace(height),
                            color(*rgba),
                        );
                    }
                }
            }
        }
    }
}

/// The map canvas of the editor: draws the scene and applies the tool under the mouse.
pub fn map_canvas_ui(
    ui: &mut egui::Ui,
    studio: &mut Studio,
    canvas: &mut MapCanvas,
    scene: &MapScene,
) {
    // What is visible of the space left: a toolbar row wider than the panel must not push the
    // canvas (and a wide map's far end) under the panel beside it.
    let visible = ui.available_rect_before_wrap().intersect(ui.clip_rect());
    let size = visible.size().max(Vec2::splat(64.0));
    let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Map canvas"));
    let rect = response.rect;
    let (width, height) = (scene.width, scene.height);
    // Fit on the first frame and whenever the canvas changes size (window or panel resized).
    if canvas.cell_px <= 0.0 || canvas.last_rect.size() != rect.size() {
        canvas.fit(rect.size(), width, height);
    }
    painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
    // Zoom about the pointer.
    if response.hovered() {
        let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        let factor = zoom * (scroll / 400.0).exp();
        if (factor - 1.0).abs() > 1e-4
            && let Some(pointer) = response.hover_pos()
        {
            let before = (pointer - rect.min - canvas.pan) / canvas.cell_px;
            canvas.cell_px = (canvas.cell_px * factor).clamp(0.05, 200.0);
            canvas.pan = pointer - rect.min - before * canvas.cell_px;
        }
    }
    if response.dragged_by(egui::PointerButton::Middle)
        || response.dragged_by(egui::PointerButton::Secondary)
    {
        canvas.pan += response.drag_delta();
    }
    let painter = painter.with_clip_rect(rect);
    canvas.paint(ui, &painter, rect, scene);
    let pointer_cell = response
        .interact_pointer_pos()
        .or(response.hover_pos())
        .and_then(|pos| canvas.cell_at(rect.min, pos, width, height));
    studio.hovered = response
        .hover_pos()
        .and_then(|pos| canvas.cell_at(rect.min, pos, width, height));
    let drags_a_rectangle = matches!(studio.tool, Tool::Rectangle | Tool::Select)
        || (studio.tool == Tool::Terrain && studio.terrain_pen.shape == TerrainShape::Rectangle);
    if let Some((a, b)) = studio.selection.or_else(|| {
        drags_a_rectangle
            .then_some(())
            .and(studio.drag_anchor.zip(pointer_cell))
    }) {
        let min = canvas.to_screen(rect.min, [a.col.min(b.col) as f64, a.row.min(b.row) as f64]);
        let max = canvas.to_screen(
            rect.min,
            [a.col.max(b.col) as f64 + 1.0, a.row.max(b.row) as f64 + 1.0],
        );
        painter.rect_stroke(
            Rect::from_min_max(min, max),
            0.0,
            Stroke::new(2.0, Color32::from_rgb(60, 140, 255)),
            egui::StrokeKind::Inside,
        );
    }
    if studio.doc.map().has_costs() || studio.tool == Tool::Terrain {
        terrain_legend_ui(ui, &painter, rect, studio);
    }
    canvas.last_layer = Some(ui.layer_id());
}

/// The terrain legend in the canvas's upper-left corner: each class of the map's table with
/// its colour and cost, the Terrain tool's class outlined.
fn terrain_legend_ui(ui: &egui::Ui, painter: &egui::Painter, rect: Rect, studio: &Studio) {
    let font = egui::FontId::proportional(12.0);
    let row_height = 16.0;
    let classes = studio.doc.map().terrain().classes();
    let width = 110.0;
    let frame = Rect::from_min_size(
        rect.min + Vec2::splat(6.0),
        Vec2::new(width, row_height * classes.len() as f32 + 6.0),
    );
    painter.rect_filled(
        frame,
        4.0,
        ui.visuals().extreme_bg_color.gamma_multiply(0.85),
    );
    for (index, class) in classes.iter().enumerate() {
        let top = frame.min + Vec2::new(4.0, 3.0 + row_height * index as f32);
        let swatch = Rect::from_min_size(top + Vec2::new(0.0, 2.0), Vec2::splat(12.0));
        painter.rect_filled(swatch, 2.0, color(terrain_color(class.cost)));
        let chosen = studio.tool == Tool::Terrain && studio.terrain_pen.cost == class.cost;
        let outline = if chosen {
            Stroke::new(2.0, Color32::from_rgb(60, 140, 255))
        } else {
            Stroke::new(1.0, Color32::from_gray(120))
        };
        painter.rect_stroke(swatch, 2.0, outline, egui::StrokeKind::Outside);
        painter.text(
            top + Vec2::new(18.0, 0.0),
            egui::Align2::LEFT_TOP,
            format!("{} {} ({})", index + 1, class.name, class.cost),
            font.clone(),
            ui.visuals().text_color(),
        );
    }
}

/// What the held gesture of the primary button does on the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CanvasAction {
    /// A brush stroke (paint, erase, terrain) that reached `last`; one undo step.
    Stroke {
        /// The cell the stroke painted last; the next position is joined to it by a line.
        last: Cell,
    },
    /// Start (`true`) or goal dragged to the pointer's cell; one undo step.
    Marker(bool),
    /// A rectangle from `Studio::drag_anchor` to the release (Rectangle, Select, terrain box).
    Rectangle,
    /// Nothing more to do until the release (a click tool, or a press beside the map).
    Done,
}

/// Applies the tool to every step of the primary button's gesture this frame, in order, on
/// the canvas as it was drawn last frame (where the user saw the cells they pressed). Called
/// before the scene is composed, so an edit shows in the frame of its press.
pub fn apply_canvas_input(ctx: &egui::Context, studio: &mut Studio, canvas: &mut MapCanvas) {
    // Nothing was drawn yet, or the map was just replaced and is fitted this frame.
    let (Some(layer), rect) = (canvas.last_layer, canvas.last_rect) else {
        return;
    };
    if canvas.cell_px <= 0.0 {
        return;
    }
    let shift = ctx.input(|i| i.modifiers.shift);
    for step in canvas.gesture.steps(ctx, layer, rect) {
        let map = studio.doc.map();
        let (width, height) = (map.width(), map.height());
        let on_map = canvas.cell_at(rect.min, step.pos(), width, height);
        let cell = canvas.nearest_cell(rect.min, step.pos(), width, height);
        match step {
            PointerStep::Press(_) => {
                canvas.action = Some(match on_map {
                    Some(cell) => press(studio, cell),
                    None => CanvasAction::Done,
                });
            }
            PointerStep::Move(_) => follow(studio, canvas, cell),
            PointerStep::Release(_) => {
                follow(studio, canvas, cell);
                release(studio, canvas.action.take(), cell, shift);
            }
        }
    }
}

/// A press on `cell`: what the gesture will do, with its first edit done.
fn press(studio: &mut Studio, cell: Cell) -> CanvasAction {
    let map = studio.doc.map();
    let (start, goal) = (map.start(), map.goal());
    if cell == start || cell == goal {
        return CanvasAction::Marker(cell == start);
    }
    match (studio.tool, studio.terrain_pen.shape) {
        (Tool::Paint | Tool::Erase, _) | (Tool::Terrain, TerrainShape::Brush) => {
            paint_line(studio, cell, cell);
            CanvasAction::Stroke { last: cell }
        }
        (Tool::Rectangle | Tool::Select, _) | (Tool::Terrain, TerrainShape::Rectangle) => {
            studio.drag_anchor = Some(cell);
            studio.selection = None;
            CanvasAction::Rectangle
        }
        (Tool::Fill, _) => {
            studio.flood_fill(cell);
            CanvasAction::Done
        }
        (Tool::Terrain, TerrainShape::Fill) => {
            studio.terrain_fill(cell);
            CanvasAction::Done
        }
        (Tool::Start, _) => {
            if !studio.doc.set_endpoints(cell, goal) {
                studio.fail(format!(
                    "The start must be on a free cell; {cell} is an obstacle"
                ));
            }
            CanvasAction::Done
        }
        (Tool::Goal, _) => {
            if !studio.doc.set_endpoints(start, cell) {
                studio.fail(format!(
                    "The goal must be on a free cell; {cell} is an obstacle"
                ));
            }
            CanvasAction::Done
        }
    }
}

/// The held gesture follows the pointer to `cell`: a stroke paints the line to it, a marker
/// moves onto it when it is free and not the other marker.
fn follow(studio: &mut Studio, canvas: &mut MapCanvas, cell: Cell) {
    match canvas.action {
        Some(CanvasAction::Stroke { last }) => {
            paint_line(studio, last, cell);
            canvas.action = Some(CanvasAction::Stroke { last: cell });
        }
        Some(CanvasAction::Marker(is_start)) => {
            let map = studio.doc.map();
            let (start, goal) = if is_start {
                (cell, map.goal())
            } else {
                (map.start(), cell)
            };
            if start != goal {
                studio.doc.drag_endpoints(start, goal);
            }
        }
        Some(CanvasAction::Rectangle | CanvasAction::Done) | None => {}
    }
}

/// The release at `cell` ends the gesture: a stroke or a marker drag becomes one undo step, a
/// rectangle is painted (erased with Shift) or selected.
fn release(studio: &mut Studio, action: Option<CanvasAction>, cell: Cell, shift: bool) {
    match action {
        Some(CanvasAction::Stroke { .. } | CanvasAction::Marker(_)) => studio.doc.end_stroke(),
        Some(CanvasAction::Rectangle) => {
            let Some(anchor) = studio.drag_anchor.take() else {
                return;
            };
            let cells = Studio::rect_cells(anchor, cell);
            match studio.tool {
                Tool::Rectangle => studio.doc.paint(cells, !shift),
                Tool::Select => studio.selection = Some((anchor, cell)),
                _ => studio.doc.paint_terrain(cells, studio.terrain_pen.cost),
            }
            studio.doc.end_stroke();
        }
        Some(CanvasAction::Done) | None => {}
    }
}

/// Paints the brush along the line from `from` to `to` with the stroke's tool.
fn paint_line(studio: &mut Studio, from: Cell, to: Cell) {
    let cells: Vec<Cell> = line_cells(from, to)
        .into_iter()
        .flat_map(|c| studio.brush_cells(c))
        .collect();
    match studio.tool {
        Tool::Terrain => studio.doc.paint_terrain(cells, studio.terrain_pen.cost),
        tool => studio.doc.paint(cells, tool == Tool::Paint),
    }
}
