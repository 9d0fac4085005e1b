//! The CPU rasteriser of the map picture: fills the [`Shape`]s of
//! [`super::map_shapes`] with the same coverage rule the GPU uses. Deterministic, with no GPU,
//! so map pictures can be made anywhere (the app's PNG export).

use image::RgbaImage;

use super::colormap::Rgba;
use super::layers::MapScene;
use super::map_shapes::{CellScale, MapLayout, Shape, shapes};

pub use super::map_shapes::{MAX_IMAGE_SIDE_PX, fit_cell_px, fit_scale, short_number, significant};

/// Rasterises the scene at `scale`: pixels per cell (clamped so the picture stays within
/// [`MAX_IMAGE_SIDE_PX`]) or cells per pixel; the legend to the right of the map.
pub fn rasterise(scene: &MapScene, scale: impl Into<CellScale>) -> RgbaImage {
    let layout = MapLayout::new(scene, scale);
    let mut image = RgbaImage::from_pixel(layout.width_px, layout.height_px, image::Rgba([255; 4]));
    for shape in shapes(scene, &layout) {
        fill(&mut image, &shape);
    }
    image
}

/// Blends `color` over one pixel with `coverage` in `[0, 1]`; pixels outside are skipped.
fn blend(image: &mut RgbaImage, x: i64, y: i64, color: Rgba, coverage: f64) {
    if x < 0 || y < 0 || x >= i64::from(image.width()) || y >= i64::from(image.height()) {
        return;
    }
    let alpha = f64::from(color[3]) / 255.0 * coverage.clamp(0.0, 1.0);
    let pixel = image.get_pixel_mut(x as u32, y as u32);
    for (under, &over) in pixel.0.iter_mut().zip(&color).take(3) {
        let below = f64::from(*under);
        *under = (below + (f64::from(over) - below) * alpha).round() as u8;
    }
    pixel.0[3] = 255;
}

/// Fills one shape.
fn fill(image: &mut RgbaImage, shape: &Shape) {
    match *shape {
        Shape::Rect { min, max, color } => {
            let (width, height) = (i64::from(image.width()), i64::from(image.height()));
            for y in min[1].max(0)..max[1].min(height) {
                for x in min[0].max(0)..max[0].min(width) {
                    blend(image, x, y, color, 1.0);
                }
            }
        }
        Shape::Capsule {
            a,
            b,
            half_width,
            color,
        } => {
            let [ax, ay] = a;
            let [bx, by] = b;
            let (min_x, max_x) = (ax.min(bx) - half_width - 1.0, ax.max(bx) + half_width + 1.0);
            let (min_y, max_y) = (ay.min(by) - half_width - 1.0, ay.max(by) + half_width + 1.0);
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
                    let coverage = half_width + 0.5 - distance;
                    if coverage > 0.0 {
                        blend(image, x, y, color, coverage);
                    }
                }
            }
        }
    }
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
