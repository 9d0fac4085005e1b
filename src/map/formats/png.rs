//! PNG images as maps: one pixel per cell, dark pixels are obstacles (read only); as an option
//! the grey level of a free pixel is its terrain cost. The image size is read from the header
//! and checked before decoding.

use std::io::Cursor;

use super::LoadOptions;
use crate::file_error::ParseError;
use crate::map::terrain::{FLOOR_COST, MAX_COST};
use crate::map::{GridMap, MAX_SIDE, check_size};

/// An image decoded to RGBA8, row-major, top row first, after its size was checked.
pub(crate) fn decode_rgba(bytes: &[u8]) -> Result<image::RgbaImage, ParseError> {
    let open = || image::ImageReader::with_format(Cursor::new(bytes), image::ImageFormat::Png);
    let (width, height) = open()
        .into_dimensions()
        .map_err(|e| ParseError::whole(format!("not a readable PNG image: {e}")))?;
    check_size(u64::from(width), u64::from(height))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_SIDE as u32);
    limits.max_image_height = Some(MAX_SIDE as u32);
    let mut reader = open();
    reader.limits(limits);
    let image = reader
        .decode()
        .map_err(|e| ParseError::whole(format!("PNG image could not be decoded: {e}")))?;
    Ok(image.to_rgba8())
}

/// The mean of a pixel's red, green and blue values (what ROS map_server uses for colour
/// images).
pub(crate) fn mean_rgb(pixel: image::Rgba<u8>) -> u8 {
    let [r, g, b, _] = pixel.0;
    ((u16::from(r) + u16::from(g) + u16::from(b)) / 3) as u8
}

/// The terrain cost of a free pixel's grey level `grey` (at least `threshold`): white is
/// floor (1), and the costs 1–9 split the greys from white down to `threshold` evenly.
pub fn grey_cost(grey: u8, threshold: u8) -> u8 {
    let darkness = u32::from(255 - grey.max(threshold));
    let span = 256 - u32::from(threshold);
    FLOOR_COST + (darkness * u32::from(MAX_COST) / span) as u8
}

/// Reads a PNG: a pixel whose mean of R, G and B is below `options.png_threshold` is an
/// obstacle; fully transparent pixels are free. With `options.png_costs` a free pixel's grey
/// level is its cost ([`grey_cost`]; transparent pixels are floor). Start and goal go on the
/// first and last free cells.
pub fn parse(bytes: &[u8], name: &str, options: &LoadOptions) -> Result<GridMap, ParseError> {
    let threshold = options.png_threshold;
    let image = decode_rgba(bytes)?;
    let (width, height) = (image.width() as usize, image.height() as usize);
    let blocked = image
        .pixels()
        .map(|&p| p.0[3] > 0 && mean_rgb(p) < threshold)
        .collect();
    if !options.png_costs {
        return Ok(GridMap::from_mask(name, width, height, blocked)?);
    }
    let costs = image
        .pixels()
        .map(|&p| {
            if p.0[3] == 0 {
                FLOOR_COST
            } else {
                grey_cost(mean_rgb(p), threshold)
            }
        })
        .collect();
    Ok(GridMap::from_mask_and_costs(
        name, width, height, blocked, costs,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    fn png_bytes(image: &image::RgbaImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), image::ImageFormat::Png)
            .unwrap();
        bytes
    }

    #[test]
    fn dark_pixels_are_obstacles() {
        let mut image = image::RgbaImage::from_pixel(3, 2, image::Rgba([255, 255, 255, 255]));
        image.put_pixel(1, 0, image::Rgba([10, 10, 10, 255]));
        image.put_pixel(2, 1, image::Rgba([0, 0, 0, 0]));
        let map = parse(&png_bytes(&image), "img", &LoadOptions::default()).unwrap();
        assert!(map.is_blocked(Cell::new(1, 0)));
        assert!(map.is_free(Cell::new(2, 1)));
        assert_eq!(map.obstacle_count(), 1);
        assert!(!map.has_costs());
    }

    #[test]
    fn grey_levels_become_costs_on_request() {
        let mut image = image::RgbaImage::from_pixel(4, 1, image::Rgba([255, 255, 255, 255]));
        image.put_pixel(1, 0, image::Rgba([128, 128, 128, 255]));
        image.put_pixel(2, 0, image::Rgba([192, 192, 192, 255]));
        image.put_pixel(3, 0, image::Rgba([0, 0, 0, 255]));
        let options = LoadOptions {
            png_costs: true,
            ..LoadOptions::default()
        };
        let map = parse(&png_bytes(&image), "img", &options).unwrap();
        let costs: Vec<u8> = (0..4).map(|col| map.cost(Cell::new(col, 0))).collect();
        assert_eq!(costs, vec![1, 9, 5, 1]);
        assert!(map.is_blocked(Cell::new(3, 0)));
        assert!((0..=255).all(|g| (1..=9).contains(&grey_cost(g, 128))));
        assert_eq!(grey_cost(255, 0), 1);
        assert_eq!(grey_cost(0, 0), 9);
    }

    #[test]
    fn garbage_is_refused() {
        let options = LoadOptions::default();
        assert!(parse(b"\x89PNG\r\n\x1a\nnot really", "x", &options).is_err());
        assert!(parse(b"", "x", &options).is_err());
    }
}
