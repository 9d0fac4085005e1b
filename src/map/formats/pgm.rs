//! Netpbm greymaps (PGM), binary `P5` and plain `P2`, 8- or 16-bit: what ROS map_server
//! reads and writes, decoded by the `image` crate. The header is checked before any pixel
//! buffer is allocated.

use image::codecs::pnm::PnmDecoder;
use image::{DynamicImage, ImageDecoder as _};

use crate::file_error::ParseError;
use crate::map::check_size;

/// A decoded greymap: row-major, top row first, values scaled to 0–255.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Greymap {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// One byte per pixel, row-major, top row first.
    pub pixels: Vec<u8>,
}

/// Decodes a PGM image (binary `P5` or plain `P2`, 8- or 16-bit) with `image`'s PNM decoder;
/// the size is checked before the raster is allocated, and other PNM kinds are refused, as is
/// anything but whitespace after the raster.
pub fn decode(bytes: &[u8]) -> Result<Greymap, ParseError> {
    if !(bytes.starts_with(b"P5") || bytes.starts_with(b"P2")) {
        let magic = String::from_utf8_lossy(bytes.get(..2).unwrap_or(bytes)).into_owned();
        return Err(ParseError::whole(format!(
            "not a PGM greymap (magic {magic:?}, expected P5 or P2)"
        )));
    }
    // Netpbm separates the header's fields by whitespace (C's isspace: ASCII's and the
    // vertical tab), the magic number included.
    if bytes
        .get(2)
        .is_some_and(|b| !b.is_ascii_whitespace() && *b != 0x0b)
    {
        return Err(ParseError::whole(format!(
            "PGM header is malformed: no whitespace after the magic number {}",
            String::from_utf8_lossy(&bytes[..2])
        )));
    }
    let mut unread = bytes;
    let decoder = PnmDecoder::new(&mut unread)
        .map_err(|e| ParseError::whole(format!("PGM header is malformed: {e}")))?;
    let (width, height) = decoder.dimensions();
    let (width, height) = check_size(u64::from(width), u64::from(height))?;
    let image = DynamicImage::from_decoder(decoder).map_err(|e| {
        ParseError::whole(format!(
            "PGM raster is truncated or malformed for {width}×{height} pixels: {e}"
        ))
    })?;
    if let Some(offset) = unread.iter().position(|b| !b.is_ascii_whitespace()) {
        return Err(ParseError::whole(format!(
            "{} bytes after the {width}×{height} raster (from byte {}); a PGM map holds one image",
            unread.len(),
            bytes.len() - unread.len() + offset
        )));
    }
    Ok(Greymap {
        width,
        height,
        pixels: image.into_luma8().into_raw(),
    })
}

/// Encodes 8-bit pixels (row-major, top row first) as a binary `P5` greymap.
pub fn encode(pixels: &[u8], width: usize) -> Vec<u8> {
    let height = pixels.len() / width.max(1);
    let mut bytes = format!("P5\n{width} {height}\n255\n").into_bytes();
    bytes.extend_from_slice(pixels);
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_round_trip() {
        let pixels = vec![0, 254, 205, 17, 255, 1];
        let decoded = decode(&encode(&pixels, 3)).unwrap();
        assert_eq!(decoded.width, 3);
        assert_eq!(decoded.height, 2);
        assert_eq!(decoded.pixels, pixels);
    }

    #[test]
    fn plain_with_comments_and_scaling() {
        let decoded = decode(b"P2\n# made by hand\n2 1\n15\n0 15\n").unwrap();
        assert_eq!(decoded.pixels, vec![0, 255]);
    }

    #[test]
    fn sixteen_bit_samples_scale_to_eight() {
        let decoded = decode(b"P5\n2 1\n65535\n\x00\x00\xff\xff").unwrap();
        assert_eq!(decoded.pixels, vec![0, 255]);
        let decoded = decode(b"P2\n2 1\n1000\n0 1000\n").unwrap();
        assert_eq!(decoded.pixels, vec![0, 255]);
    }

    #[test]
    fn hostile_headers() {
        assert!(decode(b"P5\n100000 100000\n255\n").is_err());
        assert!(decode(b"P5\n4 4\n255\n\x00\x01").is_err());
        assert!(decode(b"P6\n1 1\n255\n\x00").is_err());
        assert!(decode(b"P5\n1 1\n0\n\x00").is_err());
        assert!(decode(b"").is_err());
    }

    #[test]
    fn bytes_after_the_raster_are_refused() {
        let error = decode(b"P5\n2 1\n255\n\x00\xffjunk").unwrap_err();
        assert!(
            error.to_string().contains("4 bytes after the 2×1 raster"),
            "{error}"
        );
        assert!(decode(b"P2\n2 1\n15\n0 15 7\n").is_err());
        assert!(decode(b"P5\n2 1\n255\n\x00\xff\n").is_ok());
        assert!(decode(b"P52 1\n255\n\x00\xff").is_err());
    }
}
