//! The plot of `diaco bench --plot`: for each map, the mean gap to the optimum and the mean
//! time per run against the scenario bucket, one line per configuration, drawn on the CPU with
//! a 5×7 bitmap font into a PNG (written atomically).

use std::collections::BTreeMap;
use std::path::Path;

use image::{Rgb, RgbImage};

use crate::file_error::FileError;
use crate::fsutil;
use crate::plan::bench::SummaryRow;

/// One panel's size in pixels.
const PANEL_W: u32 = 420;
const PANEL_H: u32 = 220;
/// The space round a panel's plot area: left (for the axis numbers), top (title), right,
/// bottom (bucket numbers).
const MARGIN: [u32; 4] = [56, 24, 12, 28];
/// The legend's height at the top of the picture.
const LEGEND_H: u32 = 28;
/// The colours of the configurations, in order (Okabe–Ito, which colour-blind readers tell
/// apart).
const COLOURS: [[u8; 3]; 8] = [
    [0, 114, 178],
    [213, 94, 0],
    [0, 158, 115],
    [204, 121, 167],
    [230, 159, 0],
    [86, 180, 233],
    [120, 120, 120],
    [240, 228, 66],
];
const INK: [u8; 3] = [30, 30, 30];
const GRID: [u8; 3] = [225, 225, 225];

/// One bucket of one configuration: the bucket, its mean gap (if any run found a path) and its
/// mean time.
type BucketPoint = (f64, Option<f64>, f64);

/// Writes the plot of the per-bucket rows of `rows` (the whole-map rows are left out) to
/// `path` as PNG.
pub fn write_bench_plot(path: &Path, rows: &[SummaryRow]) -> Result<(), FileError> {
    let image = bench_plot(rows);
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| FileError::whole(path, format!("cannot encode the PNG: {e}")))?;
    fsutil::write_atomic(path, &bytes).map_err(|e| FileError::io(path, &e))
}

/// The plot as an image: one row of two panels (gap, time) per map, the legend on top.
pub fn bench_plot(rows: &[SummaryRow]) -> RgbImage {
    let mut algorithms: Vec<&str> = Vec::new();
    let mut maps: BTreeMap<&str, BTreeMap<usize, Vec<BucketPoint>>> = BTreeMap::new();
    for row in rows {
        let Some(bucket) = row.bucket else { continue };
        let index = match algorithms.iter().position(|&a| a == row.algorithm) {
            Some(index) => index,
            None => {
                algorithms.push(&row.algorithm);
                algorithms.len() - 1
            }
        };
        maps.entry(&row.map)
            .or_default()
            .entry(index)
            .or_default()
            .push((f64::from(bucket), row.gap_pct_mean, row.elapsed_ms_mean));
    }
    let height = LEGEND_H + PANEL_H * maps.len().max(1) as u32;
    let mut image = RgbImage::from_pixel(2 * PANEL_W, height, Rgb([255, 255, 255]));
    let mut x = 8;
    for (index, name) in algorithms.iter().enumerate() {
        let colour = COLOURS[index % COLOURS.len()];
        fill_rect(&mut image, x, 10, x + 14, 18, colour);
        x += 18;
        x += text(&mut image, x, 8, name, INK) + 16;
    }
    for (row, (map, lines)) in maps.iter().enumerate() {
        let top = LEGEND_H + row as u32 * PANEL_H;
        let gap: Vec<(usize, Vec<(f64, f64)>)> = lines
            .iter()
            .map(|(&a, points)| {
                (
                    a,
                    points
                        .iter()
                        .filter_map(|&(b, g, _)| g.map(|g| (b, g)))
                        .collect(),
                )
            })
            .collect();
        let time: Vec<(usize, Vec<(f64, f64)>)> = lines
            .iter()
            .map(|(&a, points)| (a, points.iter().map(|&(b, _, t)| (b, t)).collect()))
            .collect();
        panel(&mut image, 0, top, &format!("{map} mean gap %"), &gap);
        panel(&mut image, PANEL_W, top, &format!("{map} mean ms"), &time);
    }
    image
}

/// One panel at `(left, top)`: the title, the axes with their extremes, and a polyline per
/// configuration.
fn panel(
    image: &mut RgbImage,
    left: u32,
    top: u32,
    title: &str,
    lines: &[(usize, Vec<(f64, f64)>)],
) {
    text(image, left + MARGIN[0], top + 6, title, INK);
    let (x0, y0) = (left + MARGIN[0], top + MARGIN[1]);
    let (x1, y1) = (left + PANEL_W - MARGIN[2], top + PANEL_H - MARGIN[3]);
    let points = lines.iter().flat_map(|(_, points)| points.iter());
    let (mut b_min, mut b_max, mut v_max) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for &(b, v) in points {
        b_min = b_min.min(b);
        b_max = b_max.max(b);
        v_max = v_max.max(v);
    }
    if !b_min.is_finite() {
        text(image, x0 + 8, y0 + 20, "no runs", INK);
        return;
    }
    if v_max <= 0.0 {
        v_max = 1.0;
    }
    let span = (b_max - b_min).max(1.0);
    let to_px = |b: f64, v: f64| {
        let x = f64::from(x0) + (b - b_min) / span * f64::from(x1 - x0);
        let y = f64::from(y1) - v / v_max * f64::from(y1 - y0);
        (x, y)
    };
    for quarter in 1..=4 {
        let y = y1 - (y1 - y0) * quarter / 4;
        fill_rect(image, x0, y, x1, y + 1, GRID);
    }
    fill_rect(image, x0, y0, x0 + 1, y1, INK);
    fill_rect(image, x0, y1, x1, y1 + 1, INK);
    let number = |v: f64| {
        if v >= 100.0 {
            format!("{v:.0}")
        } else {
            format!("{v:.2}")
        }
    };
    let label = number(v_max);
    let width = text_width(&label);
    text(
        image,
        x0.saturating_sub(width + 4),
        y0.saturating_sub(3),
        &label,
        INK,
    );
    text(
        image,
        x0.saturating_sub(text_width("0") + 4),
        y1 - 3,
        "0",
        INK,
    );
    text(image, x0, y1 + 6, &format!("bucket {b_min:.0}"), INK);
    let last = format!("{b_max:.0}");
    text(
        image,
        x1.saturating_sub(text_width(&last)),
        y1 + 6,
        &last,
        INK,
    );
    for (algorithm, points) in lines {
        let colour = COLOURS[algorithm % COLOURS.len()];
        for pair in points.windows(2) {
            let (a, b) = (to_px(pair[0].0, pair[0].1), to_px(pair[1].0, pair[1].1));
            line(image, a, b, colour);
        }
        for &(b, v) in points {
            let (x, y) = to_px(b, v);
            let (px, py) = (x as u32, y as u32);
            fill_rect(
                image,
                px.saturating_sub(1),
                py.saturating_sub(1),
                px + 2,
                py + 2,
                colour,
            );
        }
    }
}

/// Fills the pixels `x0..x1` × `y0..y1` (clipped to the image).
fn fill_rect(image: &mut RgbImage, x0: u32, y0: u32, x1: u32, y1: u32, colour: [u8; 3]) {
    for y in y0..y1.min(image.height()) {
        for x in x0..x1.min(image.width()) {
            image.put_pixel(x, y, Rgb(colour));
        }
    }
}

/// A two-pixel line from `a` to `b`.
fn line(image: &mut RgbImage, a: (f64, f64), b: (f64, f64), colour: [u8; 3]) {
    let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0) as usize;
    for step in 0..=steps {
        let t = step as f64 / steps as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        if x >= 0.0 && y >= 0.0 {
            fill_rect(
                image,
                x as u32,
                y as u32,
                x as u32 + 2,
                y as u32 + 2,
                colour,
            );
        }
    }
}

/// The width of `label` in the font, pixels (six a character).
fn text_width(label: &str) -> u32 {
    6 * label.chars().count() as u32
}

/// Writes `label` with its top-left corner at `(x, y)`, upper case; returns its width.
fn text(image: &mut RgbImage, x: u32, y: u32, label: &str, colour: [u8; 3]) -> u32 {
    for (index, ch) in label.chars().enumerate() {
        let rows = glyph(ch.to_ascii_uppercase());
        for (row, bits) in rows.iter().enumerate() {
            for col in 0..5 {
                if bits & (0b1_0000 >> col) != 0 {
                    let px = x + 6 * index as u32 + col;
                    let py = y + row as u32;
                    if px < image.width() && py < image.height() {
                        image.put_pixel(px, py, Rgb(colour));
                    }
                }
            }
        }
    }
    text_width(label)
}

/// The 5×7 bitmap of a character (one row a byte, bit 4 the leftmost column); a character
/// the font lacks is a small box.
fn glyph(ch: char) -> [u8; 7] {
    match ch {
        '0' => [14, 17, 19, 21, 25, 17, 14],
        '1' => [4, 12, 4, 4, 4, 4, 14],
        '2' => [14, 17, 1, 2, 4, 8, 31],
        '3' => [31, 2, 4, 2, 1, 17, 14],
        '4' => [2, 6, 10, 18, 31, 2, 2],
        '5' => [31, 16, 30, 1, 1, 17, 14],
        '6' => [6, 8, 16, 30, 17, 17, 14],
        '7' => [31, 1, 2, 4, 8, 8, 8],
        '8' => [14, 17, 17, 14, 17, 17, 14],
        '9' => [14, 17, 17, 15, 1, 2, 12],
        'A' => [14, 17, 17, 31, 17, 17, 17],
        'B' => [30, 17, 17, 30, 17, 17, 30],
        'C' => [14, 17, 16, 16, 16, 17, 14],
        'D' => [28, 18, 17, 17, 17, 18, 28],
        'E' => [31, 16, 16, 30, 16, 16, 31],
        'F' => [31, 16, 16, 30, 16, 16, 16],
        'G' => [14, 17, 16, 23, 17, 17, 15],
        'H' => [17, 17, 17, 31, 17, 17, 17],
        'I' => [14, 4, 4, 4, 4, 4, 14],
        'J' => [7, 2, 2, 2, 2, 18, 12],
        'K' => [17, 18, 20, 24, 20, 18, 17],
        'L' => [16, 16, 16, 16, 16, 16, 31],
        'M' => [17, 27, 21, 21, 17, 17, 17],
        'N' => [17, 17, 25, 21, 19, 17, 17],
        'O' => [14, 17, 17, 17, 17, 17, 14],
        'P' => [30, 17, 17, 30, 16, 16, 16],
        'Q' => [14, 17, 17, 17, 21, 18, 13],
        'R' => [30, 17, 17, 30, 20, 18, 17],
        'S' => [15, 16, 16, 14, 1, 1, 30],
        'T' => [31, 4, 4, 4, 4, 4, 4],
        'U' => [17, 17, 17, 17, 17, 17, 14],
        'V' => [17, 17, 17, 17, 17, 10, 4],
        'W' => [17, 17, 17, 21, 21, 21, 10],
        'X' => [17, 17, 10, 4, 10, 17, 17],
        'Y' => [17, 17, 17, 10, 4, 4, 4],
        'Z' => [31, 1, 2, 4, 8, 16, 31],
        '.' => [0, 0, 0, 0, 0, 12, 12],
        '-' => [0, 0, 0, 31, 0, 0, 0],
        '+' => [0, 4, 4, 31, 4, 4, 0],
        '_' => [0, 0, 0, 0, 0, 0, 31],
        '%' => [24, 25, 2, 4, 8, 19, 3],
        '/' => [0, 1, 2, 4, 8, 16, 0],
        '(' => [2, 4, 8, 8, 8, 4, 2],
        ')' => [8, 4, 2, 2, 2, 4, 8],
        ' ' => [0; 7],
        _ => [0, 31, 17, 17, 17, 31, 0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(map: &str, bucket: Option<u32>, algorithm: &str, gap: f64, ms: f64) -> SummaryRow {
        SummaryRow {
            map: map.to_owned(),
            bucket,
            algorithm: algorithm.to_owned(),
            runs: 3,
            success_pct: 100.0,
            optimal_pct: 50.0,
            gap_pct_mean: Some(gap),
            gap_pct_ci95: None,
            first_best_iter_mean: Some(4.0),
            iterations_mean: 200.0,
            ant_steps_mean: 1e4,
            elapsed_ms_mean: ms,
        }
    }

    #[test]
    fn the_plot_has_a_row_per_map_and_a_colour_per_configuration() {
        let rows = [
            row("a.map", None, "aco", 9.0, 5.0),
            row("a.map", Some(0), "aco", 2.0, 1.0),
            row("a.map", Some(1), "aco", 4.0, 3.0),
            row("a.map", Some(0), "diaco+", 0.0, 2.0),
            row("a.map", Some(1), "diaco+", 1.0, 2.5),
            row("b.map", Some(3), "aco", 1.0, 1.0),
        ];
        let image = bench_plot(&rows);
        assert_eq!(image.dimensions(), (2 * PANEL_W, LEGEND_H + 2 * PANEL_H));
        let has = |colour: [u8; 3]| image.pixels().any(|p| p.0 == colour);
        assert!(has(COLOURS[0]) && has(COLOURS[1]) && !has(COLOURS[2]));
        // The same rows give the same picture.
        assert_eq!(bench_plot(&rows), image);
    }
}
