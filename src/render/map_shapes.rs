//! The map picture as pixel shapes: the one layout of a [`MapScene`] — cell size, where the
//! legend goes, arrow heads, the 3×5 bitmap font, the legend bar — reduced to two shapes that
//! both rasterisers draw the same way: integer rectangles and anti-aliased capsules (a disc is
//! a capsule of length zero).
//!
//! [`super::raster`] fills them on the CPU and [`super::map_gpu`] draws each as a quad on wgpu
//! whose fragment shader computes the very coverage the CPU does, so `diaco render-map`, the
//! app's PNG export and the on-screen map are one drawing.

use super::colormap::{Rgba, viridis};
use super::layers::{MapScene, Point, Primitive};

/// Width of the legend strip in pixels, when the scene has a legend.
pub const LEGEND_WIDTH_PX: u32 = 84;

/// The largest picture we make, per side, so a huge map cannot ask for gigabytes.
pub const MAX_IMAGE_SIDE_PX: u32 = 8192;

/// The smallest picture height, so the legend always has room for its labels.
const MIN_HEIGHT_PX: u32 = 80;

/// Colour of the legend's numbers.
const LEGEND_TEXT: Rgba = [20, 20, 20, 255];

/// One thing to fill, in pixels (x right, y down, the picture's top-left corner at 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The pixels `min[0]..max[0]` × `min[1]..max[1]`, fully covered.
    Rect {
        /// Top-left pixel (inclusive).
        min: [i64; 2],
        /// Bottom-right pixel (exclusive).
        max: [i64; 2],
        /// Colour.
        color: Rgba,
    },
    /// Every pixel whose centre lies within `half_width` of the segment `a`–`b`, with a
    /// one-pixel soft edge: coverage `half_width + 0.5 − distance`, clamped to `[0, 1]`.
    Capsule {
        /// One end, pixels.
        a: [f64; 2],
        /// The other end, pixels (equal to `a` for a disc).
        b: [f64; 2],
        /// Half the stroke width (or the radius), pixels.
        half_width: f64,
        /// Colour.
        color: Rgba,
    },
}

/// How cells become pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellScale {
    /// Each cell is a square of this many pixels a side (at least 1).
    PixelsPerCell(u32),
    /// Each pixel shows a square of this many cells a side (at least 2), their colours
    /// averaged: the picture of a map larger than the picture.
    CellsPerPixel(u32),
}

impl From<u32> for CellScale {
    fn from(cell_px: u32) -> Self {
        CellScale::PixelsPerCell(cell_px)
    }
}

impl CellScale {
    /// Pixels per cell, below 1 when cells share a pixel.
    pub fn pixels_per_cell(self) -> f64 {
        match self {
            CellScale::PixelsPerCell(px) => f64::from(px),
            CellScale::CellsPerPixel(cells) => 1.0 / f64::from(cells),
        }
    }
}

/// Under [`CellScale::CellsPerPixel`], the narrowest path, pixels, so a path stays visible
/// over the averaged cells.
const SUBPIXEL_MIN_PATH_PX: f64 = 2.0;

/// How a scene is laid out in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapLayout {
    /// Pixels per cell, or cells per pixel.
    pub scale: CellScale,
    /// Width of the map part, pixels.
    pub map_width_px: u32,
    /// Height of the map part, pixels.
    pub map_height_px: u32,
    /// Width of the whole picture (map and legend), pixels.
    pub width_px: u32,
    /// Height of the whole picture, pixels.
    pub height_px: u32,
}

fn legend_width_px(scene: &MapScene) -> u32 {
    if scene.legend.is_some() {
        LEGEND_WIDTH_PX
    } else {
        0
    }
}

/// How many pixels one cell gets so the map fits `max_width_px × max_height_px` (at least 1).
pub fn fit_cell_px(scene: &MapScene, max_width_px: u32, max_height_px: u32) -> u32 {
    let by_width = max_width_px.saturating_sub(legend_width_px(scene)) / scene.width.max(1) as u32;
    let by_height = max_height_px / scene.height.max(1) as u32;
    by_width.min(by_height).max(1)
}

/// The scale at which the map (and legend) fits `max_width_px × max_height_px`: whole pixels
/// per cell ([`fit_cell_px`]) when a cell gets at least one, else the fewest cells per pixel.
pub fn fit_scale(scene: &MapScene, max_width_px: u32, max_height_px: u32) -> CellScale {
    let map_width_px = max_width_px.saturating_sub(legend_width_px(scene)).max(1);
    let [cols, rows] = [scene.width, scene.height].map(|side| side.max(1) as u32);
    if cols <= map_width_px && rows <= max_height_px.max(1) {
        CellScale::PixelsPerCell(fit_cell_px(scene, max_width_px, max_height_px))
    } else {
        CellScale::CellsPerPixel(
            cols.div_ceil(map_width_px)
                .max(rows.div_ceil(max_height_px.max(1))),
        )
    }
}

impl MapLayout {
    /// The layout at `scale`; whole pixels per cell are clamped so the picture stays within
    /// [`MAX_IMAGE_SIDE_PX`]. The legend goes to the right of the map.
    pub fn new(scene: &MapScene, scale: impl Into<CellScale>) -> Self {
        let longest = scene.width.max(scene.height).max(1) as u32;
        let [cols, rows] = [scene.width, scene.height].map(|side| side as u32);
        let (scale, map_width_px, map_height_px) = match scale.into() {
            CellScale::PixelsPerCell(cell_px) => {
                let cell_px = cell_px
                    .clamp(1, (MAX_IMAGE_SIDE_PX - LEGEND_WIDTH_PX) / longest)
                    .max(1);
                (
                    CellScale::PixelsPerCell(cell_px),
                    cols * cell_px,
                    rows * cell_px,
                )
            }
            CellScale::CellsPerPixel(cells) => {
                let cells = cells.max(2);
                (
                    CellScale::CellsPerPixel(cells),
                    cols.div_ceil(cells),
                    rows.div_ceil(cells),
                )
            }
        };
        Self {
            scale,
            map_width_px,
            map_height_px,
            width_px: map_width_px + legend_width_px(scene),
            height_px: map_height_px.max(MIN_HEIGHT_PX),
        }
    }
}

/// The scene as shapes in drawing order (back to front), laid out by `layout`. The picture's
/// background is white.
pub fn shapes(scene: &MapScene, layout: &MapLayout) -> Vec<Shape> {
    let mut out = Shapes {
        shapes: Vec::new(),
        scale: layout.scale.pixels_per_cell(),
        cells_per_px: match layout.scale {
            CellScale::PixelsPerCell(_) => None,
            CellScale::CellsPerPixel(cells) => Some(cells as usize),
        },
    };
    for primitive in &scene.primitives {
        out.primitive(primitive, scene);
    }
    if let Some(legend) = &scene.legend {
        out.legend(
            layout.map_width_px,
            layout.height_px,
            legend.range.min,
            legend.range.max,
        );
    }
    out.shapes
}

struct Shapes {
    shapes: Vec<Shape>,
    /// Pixels per cell.
    scale: f64,
    /// How many cells a side one pixel shows, when cells are smaller than a pixel.
    cells_per_px: Option<usize>,
}

impl Shapes {
    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, color: Rgba) {
        self.shapes.push(Shape::Rect {
            min: [x0.round() as i64, y0.round() as i64],
            max: [x1.round() as i64, y1.round() as i64],
            color,
        });
    }

    /// One rectangle per run of equal colours in each row of `colors` (`width` a row),
    /// each entry `block_px` pixels a side: the same pixels as one rectangle per entry.
    fn colour_runs(&mut self, colors: &[Rgba], width: usize, block_px: f64) {
        for (row, line) in colors.chunks(width.max(1)).enumerate() {
            let row = row as f64;
            let mut start = 0;
            while let Some(&color) = line.get(start) {
                let run = line[start..].iter().take_while(|&&c| c == color).count();
                let end = start + run;
                self.rect(
                    start as f64 * block_px,
                    row * block_px,
                    end as f64 * block_px,
                    (row + 1.0) * block_px,
                    color,
                );
                start = end;
            }
        }
    }

    /// A stroke between two points in cell units, at least one pixel wide.
    fn segment(&mut self, a: Point, b: Point, width_px: f64, color: Rgba) {
        let s = self.scale;
        self.shapes.push(Shape::Capsule {
            a: [a[0] * s, a[1] * s],
            b: [b[0] * s, b[1] * s],
            half_width: (width_px / 2.0).max(0.5),
            color,
        });
    }

    fn text(&mut self, centre_px: Point, text: &str, height_px: f64, color: Rgba) {
        let dot = font_dot(height_px);
        let advance = 4.0 * dot;
        let width = text_width(text, height_px);
        let left = centre_px[0] - width / 2.0;
        let top = centre_px[1] - 2.5 * dot;
        for (index, ch) in text.chars().enumerate() {
            let Some(rows) = glyph(ch) else { continue };
            for (row, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (0b100 >> col) != 0 {
                        let x = left + index as f64 * advance + col as f64 * dot;
                        let y = top + row as f64 * dot;
                        self.rect(x, y, x + dot, y + dot, color);
                    }
                }
            }
        }
    }

    fn primitive(&mut self, primitive: &Primitive, scene: &MapScene) {
        let s = self.scale;
        match primitive {
            Primitive::Cells { colors } => match self.cells_per_px {
                // A uniform layer of a 4096 × 4096 map is 4096 runs, not 16 million cells.
                None => self.colour_runs(colors, scene.width, s),
                Some(cells) => {
                    let pixels = average_blocks(colors, scene.width, cells);
                    self.colour_runs(&pixels, scene.width.div_ceil(cells), 1.0);
                }
            },
            Primitive::GridLines { color } => {
                if s < 4.0 {
                    return;
                }
                let (w, h) = (scene.width as f64 * s, scene.height as f64 * s);
                for col in 0..=scene.width {
                    let x = col as f64 * s;
                    self.rect(x, 0.0, x + 1.0, h, *color);
                }
                for row in 0..=scene.height {
                    let y = row as f64 * s;
                    self.rect(0.0, y, w, y + 1.0, *color);
                }
            }
            Primitive::Polyline {
                points,
                width,
                color,
            } => {
                let width_px = match self.cells_per_px {
                    None => width * s,
                    Some(_) => (width * s).max(SUBPIXEL_MIN_PATH_PX),
                };
                for pair in points.windows(2) {
                    self.segment(pair[0], pair[1], width_px, *color);
                }
            }
            Primitive::Disc {
                centre,
                radius,
                min_radius_px,
                color,
            } => {
                let radius_px = (radius * s).max(*min_radius_px);
                let at = if radius_px > radius * s {
                    // Larger than its cells: drawn whole inside the map, so a marker in a
                    // corner cell keeps its disc.
                    let inside = |at: f64, cells: usize| {
                        (at * s).clamp(radius_px, (cells as f64 * s - radius_px).max(radius_px))
                    };
                    [
                        inside(centre[0], scene.width),
                        inside(centre[1], scene.height),
                    ]
                } else {
                    [centre[0] * s, centre[1] * s]
                };
                self.shapes.push(Shape::Capsule {
                    a: at,
                    b: at,
                    half_width: radius_px,
                    color: *color,
                });
            }
            Primitive::Arrow {
                from,
                to,
                width,
                color,
            } => {
                self.segment(*from, *to, width * s, *color);
                let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
                let head = 0.35;
                let (sin, cos) = 150f64.to_radians().sin_cos();
                for side in [-1.0, 1.0] {
                    let sn = side * sin;
                    let tip = [
                        to[0] + (dx * cos - dy * sn) * head,
                        to[1] + (dx * sn + dy * cos) * head,
                    ];
                    self.segment(*to, tip, width * s, *color);
                }
            }
            Primitive::CellFill { cell, color } => {
                let (col, row) = (cell.col as f64, cell.row as f64);
                self.rect(col * s, row * s, (col + 1.0) * s, (row + 1.0) * s, *color);
            }
            Primitive::Label {
                at,
                text,
                size,
                color,
            } => {
                if size * s >= 5.0 {
                    self.text([at[0] * s, at[1] * s], text, size * s, *color);
                }
            }
        }
    }

    /// The viridis bar (maximum on top) and its two end values, right of the map.
    fn legend(&mut self, left: u32, height: u32, min: f64, max: f64) {
        let (bar_left, bar_right) = (f64::from(left) + 8.0, f64::from(left) + 24.0);
        let (top, bottom) = (20.0, f64::from(height) - 20.0);
        let mut y = top;
        while y < bottom {
            let t = 1.0 - (y - top) / (bottom - top);
            self.rect(bar_left, y, bar_right, y + 1.0, viridis(t));
            y += 1.0;
        }
        // Left-aligned just right of the bar; seven characters fit the strip.
        for (value, y) in [(max, top - 10.0), (min, bottom + 10.0)] {
            let text = short_number(value);
            let width = text_width(&text, 10.0);
            self.text([bar_right + 4.0 + width / 2.0, y], &text, 10.0, LEGEND_TEXT);
        }
    }
}

/// The colours of `colors` (`width` a row) averaged over squares of `cells × cells` (those
/// cut off at the right and bottom edges over the cells they have), row-major: one colour
/// per pixel. Each channel is the rounded mean, so a uniform square keeps its colour.
fn average_blocks(colors: &[Rgba], width: usize, cells: usize) -> Vec<Rgba> {
    let width = width.max(1);
    let pixel_width = width.div_ceil(cells);
    let mut pixels = Vec::with_capacity(pixel_width * (colors.len() / width).div_ceil(cells));
    let mut sums = vec![[0u32; 5]; pixel_width];
    for block in colors.chunks(width * cells) {
        sums.fill([0; 5]);
        for line in block.chunks(width) {
            for (col, color) in line.iter().enumerate() {
                let sum = &mut sums[col / cells];
                for (total, &channel) in sum.iter_mut().zip(color) {
                    *total += u32::from(channel);
                }
                sum[4] += 1;
            }
        }
        pixels.extend(sums.iter().map(|sum| {
            let count = sum[4].max(1);
            std::array::from_fn(|channel| ((sum[channel] + count / 2) / count) as u8)
        }));
    }
    pixels
}

/// The side of one dot of the bitmap font for text `height_px` high (five dots).
fn font_dot(height_px: f64) -> f64 {
    (height_px / 5.0).floor().max(1.0)
}

/// The width of `text` in the bitmap font, pixels (three dots a glyph, one between glyphs).
fn text_width(text: &str, height_px: f64) -> f64 {
    4.0 * font_dot(height_px) * text.chars().count() as f64 - font_dot(height_px)
}

/// A number in at most about six characters of the bitmap font.
pub fn short_number(value: f64) -> String {
    if value != 0.0 && (value.abs() >= 1e4 || value.abs() < 1e-2) {
        format!("{value:.1e}")
    } else {
        format!("{value:.2}")
    }
}

/// `value` to three significant digits (`0.626`, `0.0412`, `60.0`), in scientific notation
/// (`1.50e-7`) below 0.001 and from 10⁴ on: enough to check a probability by hand.
pub fn significant(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor();
    if !(-3.0..4.0).contains(&magnitude) {
        return format!("{value:.2e}");
    }
    let decimals = (2.0 - magnitude).max(0.0) as usize;
    format!("{value:.decimals$}")
}

/// The 3×5 bitmap of a character (one row a byte, bit 2 the leftmost column).
fn glyph(ch: char) -> Option<[u8; 5]> {
    Some(match ch {
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b010, 0b010, 0b010],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        '+' => [0b000, 0b010, 0b111, 0b010, 0b000],
        'e' => [0b000, 0b111, 0b111, 0b100, 0b111],
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits_or_scientific() {
        assert_eq!(significant(0.626), "0.626");
        assert_eq!(significant(0.04123), "0.0412");
        assert_eq!(significant(60.0), "60.0");
        assert_eq!(significant(1.0), "1.00");
        assert_eq!(significant(1.5e-7), "1.50e-7");
        assert_eq!(significant(25000.0), "2.50e4");
        assert_eq!(significant(0.0), "0");
    }
    use crate::map::GridMap;
    use crate::render::layers::{LayerSet, SceneData, compose};

    #[test]
    fn layout_is_bounded_and_leaves_room_for_the_legend() {
        let map = GridMap::new("t", 2000, 1).unwrap();
        let scene = compose(&map, &SceneData::default(), &LayerSet::default());
        assert_eq!(fit_cell_px(&scene, 800, 800), 1);
        let layout = MapLayout::new(&scene, 50);
        assert!(layout.width_px <= MAX_IMAGE_SIDE_PX && layout.height_px <= MAX_IMAGE_SIDE_PX);
        assert_eq!(layout.height_px, MIN_HEIGHT_PX);
    }

    #[test]
    fn a_map_larger_than_the_picture_gets_cells_per_pixel_and_averaged_squares() {
        let mut map = GridMap::new("t", 5, 3).unwrap();
        map.set_blocked(crate::map::Cell::new(4, 2), true);
        map.set_blocked(crate::map::Cell::new(1, 0), true);
        let layers = LayerSet {
            grid_lines: false,
            ..LayerSet::default()
        };
        let scene = compose(&map, &SceneData::default(), &layers);
        assert_eq!(fit_scale(&scene, 5, 3), CellScale::PixelsPerCell(1));
        assert_eq!(fit_scale(&scene, 10, 9), CellScale::PixelsPerCell(2));
        assert_eq!(fit_scale(&scene, 3, 3), CellScale::CellsPerPixel(2));
        assert_eq!(fit_scale(&scene, 5, 1), CellScale::CellsPerPixel(3));
        let layout = MapLayout::new(&scene, CellScale::CellsPerPixel(2));
        assert_eq!((layout.map_width_px, layout.map_height_px), (3, 2));
        let rects: Vec<([i64; 2], Rgba)> = shapes(&scene, &layout)
            .into_iter()
            .filter_map(|shape| match shape {
                Shape::Rect { min, color, .. } => Some((min, color)),
                Shape::Capsule { .. } => None,
            })
            .collect();
        let mean =
            |a: u8, b: u8, n: u16| ((u16::from(a) * (n - 1) + u16::from(b) + n / 2) / n) as u8;
        let [free, wall] = [crate::render::layers::FREE, crate::render::layers::OBSTACLE];
        let one_wall_in_four: Rgba = std::array::from_fn(|c| mean(free[c], wall[c], 4));
        // Row 0: cells 0–1 × 0–1 hold one wall, the rest is free; row 1 ends in the lone
        // wall cell (4, 2), a square cut to one cell.
        assert_eq!(
            rects,
            [
                ([0, 0], one_wall_in_four),
                ([1, 0], free),
                ([0, 1], free),
                ([2, 1], wall),
            ]
        );
    }

    #[test]
    fn discs_are_capsules_of_length_zero_and_cell_runs_whole_pixels() {
        let map = GridMap::new("t", 2, 2).unwrap();
        let layers = LayerSet {
            grid_lines: false,
            ..LayerSet::default()
        };
        let scene = compose(&map, &SceneData::default(), &layers);
        let layout = MapLayout::new(&scene, 10);
        let shapes = shapes(&scene, &layout);
        // A row of equal cells is one rectangle.
        assert_eq!(
            shapes[0],
            Shape::Rect {
                min: [0, 0],
                max: [20, 10],
                color: crate::render::layers::FREE
            }
        );
        assert_eq!(
            shapes[1],
            Shape::Rect {
                min: [0, 10],
                max: [20, 20],
                color: crate::render::layers::FREE
            }
        );
        let Some(Shape::Capsule { a, b, .. }) = shapes.last() else {
            panic!("the goal marker comes last");
        };
        assert_eq!((a, b), (&[15.0, 15.0], &[15.0, 15.0]));
    }

    #[test]
    fn markers_keep_their_floor_in_pixels_whole_inside_the_map() {
        use crate::render::layers::MIN_MARKER_RADIUS_PX;
        let mut map = GridMap::new("t", 256, 256).unwrap();
        map.set_start(crate::map::Cell::new(0, 0)).unwrap();
        map.set_goal(crate::map::Cell::new(128, 128)).unwrap();
        let scene = compose(&map, &SceneData::default(), &LayerSet::default());
        let markers = |scale: CellScale| -> Vec<([f64; 2], f64)> {
            let layout = MapLayout::new(&scene, scale);
            let shapes = shapes(&scene, &layout);
            shapes[shapes.len() - 2..]
                .iter()
                .map(|shape| match *shape {
                    Shape::Capsule { a, half_width, .. } => (a, half_width),
                    Shape::Rect { .. } => panic!("the markers come last"),
                })
                .collect()
        };
        let floor = MIN_MARKER_RADIUS_PX;
        // One pixel a cell: the floor, the corner marker moved in whole, the other in place.
        assert_eq!(
            markers(CellScale::PixelsPerCell(1)),
            [([floor, floor], floor), ([128.5, 128.5], floor)]
        );
        assert_eq!(
            markers(CellScale::CellsPerPixel(2))[0],
            ([floor, floor], floor)
        );
        // Cells of 20 pixels: 0.36 of a cell, where the cell is.
        assert_eq!(
            markers(CellScale::PixelsPerCell(20))[1],
            ([2570.0, 2570.0], 0.36 * 20.0)
        );
    }
}
