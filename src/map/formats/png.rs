//! PNG images as maps: one pixel per cell, dark pixels are obstacles (read only).
//! The image size is read from the header and checked before decoding.

use std::io::Cursor;

use crate::file_error::ParseError;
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

/// Reads a PNG: a pixel whose mean of R, G and B is below `threshold` is an obstacle; fully
/// transparent pixels are free. Start and goal go on the first and last free cells.
pub fn parse(bytes: &[u8], name: &str, threshold: u8) -> Result<GridMap, ParseError> {
    let image = decode_rgba(bytes)?;
    let (width, height) = (image.width() as usize, image.height() as usize);
    let blocked = image
        .pixels()
        .map(|&p| p.0[3] > 0 && mean_rgb(p) < threshold)
        .collect();
    Ok(GridMap::from_mask(name, width, height, blocked)?)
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
        let map = parse(&png_bytes(&image), "img", 128).unwrap();
        assert!(map.is_blocked(Cell::new(1, 0)));
        assert!(map.is_free(Cell::new(2, 1)));
        assert_eq!(map.obstacle_count(), 1);
    }

    #[test]
    fn garbage_is_refused() {
        assert!(parse(b"\x89PNG\r\n\x1a\nnot really", "x", 128).is_err());
        assert!(parse(b"", "x", 128).is_err());
    }
}
