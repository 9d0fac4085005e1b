//! Animations out of the pictures we render: a numbered PNG sequence (`frame_00000.png`, …,
//! what `ffmpeg -i frame_%05d.png` reads) and an animated GIF.
//!
//! A GIF frame holds at most 256 colours. Every frame here is indexed into one palette, made
//! once from sample frames spread over the animation, so a colour never changes from one frame
//! to the next (per-frame palettes make heat maps flicker). Where the samples hold at most 256
//! colours the palette is exactly those colours; else NeuQuant (`color_quant`) picks 256. The
//! file is built in memory and written atomically.

use std::collections::HashMap;
use std::path::Path;

use color_quant::NeuQuant;
use image::RgbaImage;

use crate::file_error::FileError;
use crate::fsutil::write_atomic;

use super::gpu::write_png;

/// How many frames [`palette_samples`] picks at most.
pub const PALETTE_SAMPLES: usize = 8;
/// How long the last frame of a GIF stays, in hundredths of a second, before it loops: long
/// enough to read the end state.
pub const FINAL_HOLD_CS: u16 = 200;
/// NeuQuant's sampling factor (1 best, 30 fastest).
const NEUQUANT_SAMPLING: i32 = 10;

/// The name of frame `k` of a sequence.
pub fn frame_name(k: usize) -> String {
    format!("frame_{k:05}.png")
}

/// Writes `image` as frame `k` of a sequence in `dir`.
pub fn write_frame(dir: &Path, k: usize, image: &RgbaImage) -> Result<(), FileError> {
    write_png(&dir.join(frame_name(k)), image)
}

/// The indices of at most [`PALETTE_SAMPLES`] frames of `count`, spread evenly, first and
/// last included.
pub fn palette_samples(count: usize) -> Vec<usize> {
    if count <= PALETTE_SAMPLES {
        return (0..count).collect();
    }
    let mut picked: Vec<usize> = (0..PALETTE_SAMPLES)
        .map(|i| i * (count - 1) / (PALETTE_SAMPLES - 1))
        .collect();
    picked.dedup();
    picked
}

/// The colours of a GIF: at most 256, each frame's pixels mapped to the nearest.
pub struct Palette {
    /// `r, g, b` per entry.
    rgb: Vec<u8>,
    /// NeuQuant's net when the samples held more than 256 colours.
    quantiser: Option<NeuQuant>,
    /// The entry of each colour met so far.
    index: HashMap<[u8; 3], u8>,
}

impl Palette {
    /// The palette of `samples`: their own colours if there are at most 256, else NeuQuant's
    /// 256. Alpha is ignored (the pictures are opaque).
    pub fn from_samples(samples: &[RgbaImage]) -> Self {
        let mut index: HashMap<[u8; 3], u8> = HashMap::new();
        let mut rgb = Vec::new();
        let mut exact = true;
        'scan: for sample in samples {
            for pixel in sample.pixels() {
                let color = [pixel[0], pixel[1], pixel[2]];
                if !index.contains_key(&color) {
                    if index.len() == 256 {
                        exact = false;
                        break 'scan;
                    }
                    index.insert(color, index.len() as u8);
                    rgb.extend_from_slice(&color);
                }
            }
        }
        if exact {
            if rgb.is_empty() {
                rgb.extend_from_slice(&[0, 0, 0]);
            }
            return Self {
                rgb,
                quantiser: None,
                index,
            };
        }
        let pixels: Vec<u8> = samples
            .iter()
            .flat_map(|sample| sample.pixels())
            .flat_map(|pixel| [pixel[0], pixel[1], pixel[2], 255])
            .collect();
        let quantiser = NeuQuant::new(NEUQUANT_SAMPLING, 256, &pixels);
        Self {
            rgb: quantiser.color_map_rgb(),
            quantiser: Some(quantiser),
            index: HashMap::new(),
        }
    }

    /// The palette as `r, g, b` bytes.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The entry for `color`: its own in an exact palette, else the nearest.
    fn entry(&mut self, color: [u8; 3]) -> u8 {
        if let Some(&entry) = self.index.get(&color) {
            return entry;
        }
        let entry = match &self.quantiser {
            Some(quantiser) => quantiser.index_of(&[color[0], color[1], color[2], 255]) as u8,
            // A colour the samples did not have: the nearest entry in RGB.
            None => nearest(&self.rgb, color),
        };
        self.index.insert(color, entry);
        entry
    }

    /// `image` as palette indices, row-major.
    pub fn indices(&mut self, image: &RgbaImage) -> Vec<u8> {
        image
            .pixels()
            .map(|pixel| self.entry([pixel[0], pixel[1], pixel[2]]))
            .collect()
    }
}

/// The entry of `rgb` nearest `color` (squared RGB distance; the first of equals).
fn nearest(rgb: &[u8], color: [u8; 3]) -> u8 {
    let distance = |entry: &[u8]| -> u32 {
        entry
            .iter()
            .zip(color)
            .map(|(&a, b)| u32::from(a.abs_diff(b)).pow(2))
            .sum()
    };
    rgb.chunks(3)
        .enumerate()
        .min_by_key(|(_, entry)| distance(entry))
        .map_or(0, |(i, _)| i as u8)
}

/// An animated GIF being built in memory: frames of one size, one palette, looping forever.
pub struct Gif {
    encoder: gif::Encoder<Vec<u8>>,
    palette: Palette,
    width: u16,
    height: u16,
    delay_cs: u16,
    /// The last frame added, held back so it can be given [`FINAL_HOLD_CS`].
    pending: Option<Vec<u8>>,
    frames: usize,
}

impl Gif {
    /// A GIF of `width × height` frames shown `delay_cs` hundredths of a second each, in the
    /// colours of `palette`.
    pub fn new(width: u32, height: u32, delay_cs: u16, palette: Palette) -> Result<Self, String> {
        let side = |side: u32| {
            u16::try_from(side)
                .map_err(|_| format!("a GIF is at most 65535 pixels a side, not {side}"))
        };
        let (width, height) = (side(width)?, side(height)?);
        let mut encoder = gif::Encoder::new(Vec::new(), width, height, palette.rgb())
            .map_err(|e| e.to_string())?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        Ok(Self {
            encoder,
            palette,
            width,
            height,
            delay_cs: delay_cs.max(1),
            pending: None,
            frames: 0,
        })
    }

    /// Adds the next frame (of the GIF's size).
    pub fn push(&mut self, image: &RgbaImage) -> Result<(), String> {
        if image.width() != u32::from(self.width) || image.height() != u32::from(self.height) {
            return Err(format!(
                "frame {} is {}x{}, the animation {}x{}",
                self.frames,
                image.width(),
                image.height(),
                self.width,
                self.height
            ));
        }
        let indices = self.palette.indices(image);
        if let Some(previous) = self.pending.replace(indices) {
            self.write(previous, self.delay_cs)?;
        }
        self.frames += 1;
        Ok(())
    }

    fn write(&mut self, indices: Vec<u8>, delay_cs: u16) -> Result<(), String> {
        let frame = gif::Frame {
            width: self.width,
            height: self.height,
            delay: delay_cs,
            buffer: indices.into(),
            ..gif::Frame::default()
        };
        self.encoder.write_frame(&frame).map_err(|e| e.to_string())
    }

    /// The frames added so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Ends the GIF (the last frame held [`FINAL_HOLD_CS`]) and writes it to `path`
    /// atomically.
    pub fn finish(mut self, path: &Path) -> Result<(), FileError> {
        let failed = |reason: String| FileError::whole(path, reason);
        if let Some(last) = self.pending.take() {
            let hold = self.delay_cs.max(FINAL_HOLD_CS);
            self.write(last, hold).map_err(failed)?;
        }
        let bytes = self
            .encoder
            .into_inner()
            .map_err(|e| failed(e.to_string()))?;
        write_atomic(path, &bytes).map_err(|e| FileError::io(path, &e))
    }
}

/// Hundredths of a second per frame at `fps` frames per second (at least one).
pub fn delay_cs(fps: f64) -> u16 {
    (100.0 / fps).round().clamp(1.0, f64::from(u16::MAX)) as u16
}

/// A bar `height_px` high under `image` that shows how far through the animation the frame
/// is (`done` of `total`): the animation's clock, readable without text.
pub fn with_progress_bar(
    image: &RgbaImage,
    done: usize,
    total: usize,
    height_px: u32,
) -> RgbaImage {
    const TRACK: image::Rgba<u8> = image::Rgba([60, 60, 60, 255]);
    const FILLED: image::Rgba<u8> = image::Rgba([230, 230, 230, 255]);
    let (width, height) = image.dimensions();
    let mut out = RgbaImage::from_pixel(width, height + height_px, TRACK);
    image::imageops::replace(&mut out, image, 0, 0);
    let filled = (u64::from(width) * done as u64 / total.max(1) as u64) as u32;
    for y in height..height + height_px {
        for x in 0..filled.min(width) {
            out.put_pixel(x, y, FILLED);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(width: u32, height: u32, rgb: [u8; 3]) -> RgbaImage {
        RgbaImage::from_pixel(width, height, image::Rgba([rgb[0], rgb[1], rgb[2], 255]))
    }

    #[test]
    fn samples_are_spread_with_both_ends() {
        assert_eq!(palette_samples(3), vec![0, 1, 2]);
        let picked = palette_samples(100);
        assert_eq!(picked.len(), PALETTE_SAMPLES);
        assert_eq!((picked[0], picked[PALETTE_SAMPLES - 1]), (0, 99));
        assert!(picked.windows(2).all(|w| w[0] < w[1]));
        assert!(palette_samples(0).is_empty());
    }

    #[test]
    fn few_colours_are_kept_exactly_and_an_unseen_one_maps_to_the_nearest() {
        let mut image = solid(4, 2, [10, 20, 30]);
        image.put_pixel(3, 1, image::Rgba([200, 0, 0, 255]));
        let mut palette = Palette::from_samples(std::slice::from_ref(&image));
        assert_eq!(palette.rgb(), &[10, 20, 30, 200, 0, 0]);
        let indices = palette.indices(&image);
        assert_eq!(indices.iter().filter(|&&i| i == 1).count(), 1);
        assert_eq!(palette.indices(&solid(1, 1, [190, 5, 5])), vec![1]);
    }

    #[test]
    fn many_colours_are_quantised_to_256() {
        let image = RgbaImage::from_fn(64, 64, |x, y| {
            image::Rgba([(x * 4) as u8, (y * 4) as u8, 128, 255])
        });
        let mut palette = Palette::from_samples(std::slice::from_ref(&image));
        assert_eq!(palette.rgb().len(), 256 * 3);
        // On average a pixel lands within a quantisation step of its colour, and none far
        // off: 4096 colours into 256 entries is a grid of about 6.3 steps of 40 per channel,
        // whose mean error summed over three channels is 30.
        let indices = palette.indices(&image);
        let errors: Vec<u32> = image
            .pixels()
            .zip(&indices)
            .map(|(pixel, &i)| {
                let entry = &palette.rgb()[usize::from(i) * 3..usize::from(i) * 3 + 3];
                entry
                    .iter()
                    .zip(pixel.0)
                    .map(|(&a, b)| u32::from(a.abs_diff(b)))
                    .sum()
            })
            .collect();
        let mean = f64::from(errors.iter().sum::<u32>()) / errors.len() as f64;
        assert!(mean < 24.0, "mean error {mean}");
        assert!(errors.iter().all(|&e| e < 100), "{:?}", errors.iter().max());
    }

    #[test]
    fn a_gif_reads_back_with_its_frames_delays_and_colours() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.gif");
        let frames = [[255, 0, 0], [0, 255, 0], [0, 0, 255]].map(|c| solid(6, 4, c));
        let mut gif = Gif::new(6, 4, delay_cs(10.0), Palette::from_samples(&frames)).unwrap();
        for frame in &frames {
            gif.push(frame).unwrap();
        }
        assert!(gif.push(&solid(5, 4, [0, 0, 0])).is_err());
        assert_eq!(gif.frames(), 3);
        gif.finish(&path).unwrap();
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(std::fs::File::open(&path).unwrap())
            .unwrap();
        let mut read = Vec::new();
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            read.push((frame.delay, frame.buffer[..4].to_vec()));
        }
        assert_eq!(
            read,
            vec![
                (10, vec![255, 0, 0, 255]),
                (10, vec![0, 255, 0, 255]),
                (FINAL_HOLD_CS, vec![0, 0, 255, 255]),
            ]
        );
    }

    #[test]
    fn the_progress_bar_fills_its_share() {
        let image = solid(10, 3, [1, 2, 3]);
        let barred = with_progress_bar(&image, 3, 10, 2);
        assert_eq!(barred.dimensions(), (10, 5));
        assert_eq!(barred.get_pixel(2, 4).0, [230, 230, 230, 255]);
        assert_eq!(barred.get_pixel(3, 4).0, [60, 60, 60, 255]);
        assert_eq!(barred.get_pixel(9, 2).0, [1, 2, 3, 255]);
    }
}
