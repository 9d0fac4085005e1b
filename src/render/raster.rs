//! A small CPU rasteriser for [`MapScene`]: anti-aliased lines and discs, cell fills, grid
//! lines, digits from a 3×5 bitmap font, and the heat map's legend bar. Deterministic, with
//! no GPU, so map pictures can be made anywhere.

use image::RgbaImage;

use super::colormap::{Rgba, viridis};
use super::layers::{MapScene, Point, Primitive};

/// Width of the legend strip in pixels, when the scene has a legend.
const LEGEND_WIDTH_PX: u32 = 64;

/// The largest picture we make, per side, so a huge map cannot ask for gigabytes.
pub const MAX_IMAGE_SIDE_PX: u32 = 8192;

/// How many pixels one cell gets so the map fits `max_width_px × max_height_px` (at least 1).
pub fn fit_cell_px(scene: &MapScene, max_width_px: u32, max_height_px: u32) -> u32 {
    let legend = if scene.legend.is_some() {
        LEGEND_WIDTH_PX
    } else {
        0
    };
    let by_width = max_width_px.saturating_sub(legend) / scene.width.max(1) as u32;
    let by_height = max_height_px / scene.height.max(1) as u32;
    by_width.min(by_height).max(1)
}

/// Rasterises the scene with `cell_px` pixels per cell (clamped so the picture stays within
/// [`MAX_IMAGE_SIDE_PX`]), the legend to the right of the map.
pub fn rasterise(scene: &MapScene, cell_px: u32) -> RgbaImage {
    let longest = scene.width.max(scene.height).max(1) as u32;
    let cell_px = cell_px
        .clamp(1, (MAX_IMAGE_SIDE_PX - LEGEND_WIDTH_PX) / longest.max(1))
        .max(1);
    let map_w = scene.width as u32 * cell_px;
    let map_h = scene.height as u32 * cell_px;
    let legend_w = if scene.legend.is_some() {
        LEGEND_WIDTH_PX
    } else {
        0
    };
    let mut canvas = Canvas {
        image: RgbaImage::from_pixel(map_w + legend_w, map_h.max(80), image::Rgba([255; 4])),
        scale: f64::from(cell_px),
    };
    for primitive in &scene.primitives {
        canvas.draw(primitive, scene);
    }
    if let Some(legend) = &scene.legend {
        canvas.legend(map_w, map_h.max(80), legend.range.min, legend.range.max);
    }
    canvas.image
}

struct Canvas {
    image: RgbaImage,
    /// Pixels per cell.
    scale: f64,
}

impl Canvas {
    fn blend(&mut self, x: i64, y: i64, color: Rgba, coverage: f64) {
        if x < 0
            || y < 0
            || x >= i64::from(self.image.width())
            || y >= i64::from(self.image.height())
        {
            return;
        }
        let alpha = f64::from(color[3]) / 255.0 * coverage.clamp(0.0, 1.0);
        let pixel = self.image.get_pixel_mut(x as u32, y as u32);
        for (under, &over) in pixel.0.iter_mut().zip(&color).take(3) {
            let below = f64::from(*under);
            *under = (below + (f64::from(over) - below) * alpha).round() as u8;
        }
        pixel.0[3] = 255;
    }

    fn fill_rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, color: Rgba) {
        for y in (y0.round() as i64)..(y1.round() as i64) {
            for x in (x0.round() as i64)..(x1.round() as i64) {
                self.blend(x, y, color, 1.0);
            }
        }
    }

    /// Draws everything within `half_width` pixels of the segment, with a one-pixel soft edge.
    fn segment(&mut self, a: Point, b: Point, width_px: f64, color: Rgba) {
        let half = (width_px / 2.0).max(0.5);
        let [ax, ay] = [a[0] * self.scale, a[1] * self.scale];
        let [bx, by] = [b[0] * self.scale, b[1] * self.scale];
        let (min_x, max_x) = (ax.min(bx) - half - 1.0, ax.max(bx) + half + 1.0);
        let (min_y, max_y) = (ay.min(by) - half - 1.0, ay.max(by) + half + 1.0);
        let (dx, dy) = (bx - ax, by - ay);
        let length_sq = dx * dx + dy * dy;
        for y in (min_y.floor() as i64)..=(max_y.ceil() as i64) {
            for x in (min_x.floor() as i64)..=(max_x.ceil() as i64) {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if length_sq > 0.0 {
                    (((px - ax) * dx + (py - ay) * dy) / length_sq).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let distance = (px - (ax + t * dx)).hypot(py - (ay + t * dy));
                let coverage = half + 0.5 - distance;
                if coverage > 0.0 {
                    self.blend(x, y, color, coverage);
                }
            }
        }
    }

    fn disc(&mut self, centre: Point, radius_px: f64, color: Rgba) {
        let [cx, cy] = [centre[0] * self.scale, centre[1] * self.scale];
        for y in ((cy - radius_px - 1.0).floor() as i64)..=((cy + radius_px + 1.0).ceil() as i64) {
            for x in
                ((cx - radius_px - 1.0).floor() as i64)..=((cx + radius_px + 1.0).ceil() as i64)
            {
                let distance = (x as f64 + 0.5 - cx).hypot(y as f64 + 0.5 - cy);
                let coverage = radius_px + 0.5 - distance;
                if coverage > 0.0 {
                    self.blend(x, y, color, coverage);
                }
            }
        }
    }

    fn text(&mut self, centre_px: Point, text: &str, height_px: f64, color: Rgba) {
        let dot = (height_px / 5.0).floor().max(1.0);
        let advance = 4.0 * dot;
        let width = advance * text.chars().count() as f64 - dot;
        let left = centre_px[0] - width / 2.0;
        let top = centre_px[1] - 2.5 * dot;
        for (index, ch) in text.chars().enumerate() {
            let Some(rows) = glyph(ch) else { continue };
            for (row, bits) in rows.iter().enumerate() {
                for col in 0..3 {
                    if bits & (0b100 >> col) != 0 {
                        let x = left + index as f64 * advance + col as f64 * dot;
                        let y = top + row as f64 * dot;
                        self.fill_rect(x, y, x + dot, y + dot, color);
                    }
                }
            }
        }
    }

    fn draw(&mut self, primitive: &Primitive, scene: &MapScene) {
        let s = self.scale;
        match primitive {
            Primitive::Cells { colors } => {
                for (index, &color) in colors.iter().enumerate() {
                    let (col, row) = ((index % scene.width) as f64, (index / scene.width) as f64);
                    self.fill_rect(col * s, row * s, (col + 1.0) * s, (row + 1.0) * s, color);
                }
            }
            Primitive::GridLines { color } => {
                if s < 4.0 {
                    return;
                }
                let (w, h) = (scene.width as f64 * s, scene.height as f64 * s);
                for col in 0..=scene.width {
                    let x = col as f64 * s;
                    self.fill_rect(x, 0.0, x + 1.0, h, *color);
                }
                for row in 0..=scene.height {
                    let y = row as f64 * s;
                    self.fill_rect(0.0, y, w, y + 1.0, *color);
                }
            }
            Primitive::Polyline {
                points,
                width,
                color,
            } => {
                for pair in points.windows(2) {
                    self.segment(pair[0], pair[1], width * s, *color);
                }
            }
            Primitive::Disc {
                centre,
                radius,
                color,
            } => self.disc(*centre, radius * s, *color),
            Primitive::Arrow {
                from,
                to,
                width,
                color,
            } => {
                self.segment(*from, *to, width * s, *color);
                let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
                let head = 0.35;
                for side in [-1.0, 1.0] {
                    let (c, sn) = (
                        (150f64).to_radians().cos(),
                        side * (150f64).to_radians().sin(),
                    );
                    let tip = [
                        to[0] + (dx * c - dy * sn) * head,
                        to[1] + (dx * sn + dy * c) * head,
                    ];
                    self.segment(*to, tip, width * s, *color);
                }
            }
            Primitive::CellFill { cell, color } => {
                let (col, row) = (cell.col as f64, cell.row as f64);
                self.fill_rect(col * s, row * s, (col + 1.0) * s, (row + 1.0) * s, *color);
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

    fn legend(&mut self, left: u32, height: u32, min: f64, max: f64) {
        let (bar_left, bar_right) = (f64::from(left) + 8.0, f64::from(left) + 24.0);
        let (top, bottom) = (20.0, f64::from(height) - 20.0);
        let mut y = top;
        while y < bottom {
            let t = 1.0 - (y - top) / (bottom - top);
            self.fill_rect(bar_left, y, bar_right, y + 1.0, viridis(t));
            y += 1.0;
        }
        let label_x = f64::from(left) + 44.0;
        self.text(
            [label_x, top - 10.0],
            &short_number(max),
            10.0,
            [20, 20, 20, 255],
        );
        self.text(
            [label_x, bottom + 10.0],
            &short_number(min),
            10.0,
            [20, 20, 20, 255],
        );
    }
}

/// A number in at most about six characters of the bitmap font.
pub fn short_number(value: f64) -> String {
    if value != 0.0 && (value.abs() >= 1e4 || value.abs() < 1e-2) {
        format!("{value:.1e}")
    } else {
        format!("{value:.2}")
    }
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
    use crate::map::{Cell, GridMap};
    use crate::render::layers::{LayerSet, SceneData, compose};

    #[test]
    fn picture_has_the_map_colours_where_expected() {
        let mut map = GridMap::new("t", 4, 3).unwrap();
        map.set_blocked(Cell::new(1, 1), true);
        let layers = LayerSet {
            grid_lines: false,
            ..LayerSet::default()
        };
        let scene = compose(&map, &SceneData::default(), &layers);
        let image = rasterise(&scene, 10);
        assert_eq!(image.dimensions(), (40, 80));
        assert_eq!(image.get_pixel(15, 15).0, crate::render::layers::OBSTACLE);
        assert_eq!(image.get_pixel(25, 5).0, crate::render::layers::FREE);
        // The start marker sits in cell (0, 0), the goal in (3, 2).
        assert_eq!(image.get_pixel(5, 5).0, crate::render::layers::START);
        assert_eq!(image.get_pixel(35, 25).0, crate::render::layers::GOAL);
    }

    #[test]
    fn size_is_bounded_for_huge_maps() {
        let map = GridMap::new("t", 2000, 1).unwrap();
        let scene = compose(&map, &SceneData::default(), &LayerSet::default());
        assert_eq!(fit_cell_px(&scene, 800, 800), 1);
        let image = rasterise(&scene, 50);
        assert!(image.width() <= MAX_IMAGE_SIDE_PX && image.height() <= MAX_IMAGE_SIDE_PX);
    }
}
