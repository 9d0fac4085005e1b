//! Netpbm greymaps (PGM), binary `P5` and plain `P2`, 8- or 16-bit: what ROS map_server
//! reads and writes. The header is checked before any pixel buffer is allocated.

use crate::map::{ParseError, check_size};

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

struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    /// Skips whitespace and `#` comments, then reads one ASCII token.
    fn token(&mut self, what: &str) -> Result<&str, ParseError> {
        loop {
            match self.bytes.get(self.at) {
                Some(b) if b.is_ascii_whitespace() => self.at += 1,
                Some(b'#') => {
                    while self.bytes.get(self.at).is_some_and(|&b| b != b'\n') {
                        self.at += 1;
                    }
                }
                _ => break,
            }
        }
        let begin = self.at;
        while self
            .bytes
            .get(self.at)
            .is_some_and(|b| !b.is_ascii_whitespace() && *b != b'#')
        {
            self.at += 1;
        }
        if begin == self.at {
            return Err(ParseError::whole(format!(
                "PGM header ends before its {what}"
            )));
        }
        std::str::from_utf8(&self.bytes[begin..self.at])
            .map_err(|_| ParseError::whole(format!("PGM {what} is not ASCII")))
    }

    fn number(&mut self, what: &str) -> Result<u64, ParseError> {
        let token = self.token(what)?;
        token.parse::<u64>().map_err(|_| {
            ParseError::whole(format!(
                "PGM {what} must be a positive whole number, found {token:?}"
            ))
        })
    }
}

/// Decodes a PGM image.
pub fn decode(bytes: &[u8]) -> Result<Greymap, ParseError> {
    let mut cursor = Cursor { bytes, at: 0 };
    let magic = cursor.token("magic number")?.to_owned();
    let binary = match magic.as_str() {
        "P5" => true,
        "P2" => false,
        other => {
            return Err(ParseError::whole(format!(
                "not a PGM greymap (magic {other:?}, expected P5 or P2)"
            )));
        }
    };
    let width = cursor.number("width")?;
    let height = cursor.number("height")?;
    let (width, height) = check_size(width, height)?;
    let max_value = cursor.number("maximum value")?;
    if !(1..=65535).contains(&max_value) {
        return Err(ParseError::whole(format!(
            "PGM maximum value {max_value} is outside 1..=65535"
        )));
    }
    let count = width * height;
    let scale = |v: u64| -> u8 { ((v.min(max_value) * 255 + max_value / 2) / max_value) as u8 };
    let mut pixels = Vec::with_capacity(count);
    if binary {
        // Exactly one whitespace byte separates the header from the raster.
        let start = cursor.at + 1;
        let bytes_per_sample = if max_value > 255 { 2 } else { 1 };
        let needed = count * bytes_per_sample;
        let raster = bytes.get(start..).unwrap_or_default();
        if raster.len() < needed {
            return Err(ParseError::whole(format!(
                "PGM raster is truncated: {} of {needed} bytes for {width}×{height} pixels",
                raster.len()
            )));
        }
        if bytes_per_sample == 1 {
            pixels.extend(raster[..needed].iter().map(|&v| scale(u64::from(v))));
        } else {
            pixels.extend(
                raster[..needed]
                    .chunks_exact(2)
                    .map(|p| scale(u64::from(u16::from_be_bytes([p[0], p[1]])))),
            );
        }
    } else {
        for index in 0..count {
            let value = cursor.number("pixel value").map_err(|_| {
                ParseError::whole(format!(
                    "plain PGM has {index} pixel values, expected {count}"
                ))
            })?;
            pixels.push(scale(value));
        }
    }
    Ok(Greymap {
        width,
        height,
        pixels,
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
    fn hostile_headers() {
        assert!(decode(b"P5\n100000 100000\n255\n").is_err());
        assert!(decode(b"P5\n4 4\n255\n\x00\x01").is_err());
        assert!(decode(b"P6\n1 1\n255\n\x00").is_err());
        assert!(decode(b"P5\n1 1\n0\n\x00").is_err());
        assert!(decode(b"").is_err());
    }
}
