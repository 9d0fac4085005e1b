//! Slides: a part of the compare view (the two maps with their legend, the plots, the
//! statistics, or the whole window with the ant-by-ant and cell-probe windows) saved as a PNG
//! exactly as it is drawn, from a screenshot of the window.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, Sender};

use crate::app::studio::Studio;

/// The parts of the compare view a slide can show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlidePart {
    /// Both maps, their headers, readouts and the colour legend.
    Maps,
    /// The convergence plot and the ants-arrived plot.
    Plots,
    /// The statistics table or the ablation chart.
    Statistics,
    /// The whole window, with the ant-by-ant and cell-probe windows where they are open.
    Window,
}

impl SlidePart {
    /// Every part, for the export menu.
    pub const ALL: [SlidePart; 4] = [
        SlidePart::Maps,
        SlidePart::Plots,
        SlidePart::Statistics,
        SlidePart::Window,
    ];

    /// The menu entry.
    pub fn label(self) -> &'static str {
        match self {
            SlidePart::Maps => "Maps as PNG…",
            SlidePart::Plots => "Plots as PNG…",
            SlidePart::Statistics => "Statistics as PNG…",
            SlidePart::Window => "Whole window as PNG…",
        }
    }

    /// The file name offered.
    fn file_stem(self) -> &'static str {
        match self {
            SlidePart::Maps => "compare-maps",
            SlidePart::Plots => "compare-plots",
            SlidePart::Statistics => "compare-statistics",
            SlidePart::Window => "compare-window",
        }
    }
}

/// Where each part of the compare view was drawn last, in points.
#[derive(Debug, Clone, Copy, Default)]
pub struct SlideRegions {
    /// The maps.
    pub maps: Option<egui::Rect>,
    /// The plots.
    pub plots: Option<egui::Rect>,
    /// The statistics.
    pub statistics: Option<egui::Rect>,
    /// The whole window.
    pub window: Option<egui::Rect>,
}

impl SlideRegions {
    fn of(&self, part: SlidePart) -> Option<egui::Rect> {
        match part {
            SlidePart::Maps => self.maps,
            SlidePart::Plots => self.plots,
            SlidePart::Statistics => self.statistics,
            SlidePart::Window => self.window,
        }
    }
}

/// A screenshot on its way: the window's pixels, where to cut and where to write.
struct Shot {
    image: Arc<egui::ColorImage>,
    region: egui::Rect,
    pixels_per_point: f32,
    out: PathBuf,
}

/// The slide exports of the app: the part asked for (until its file is chosen), the part
/// whose file was chosen (shot on the next frame, once the menu that asked has closed), and
/// the screenshots the integration sends back.
pub struct SlideShots {
    /// The part whose file is being chosen (the in-app dialog answers over later frames).
    pub wanted: Option<SlidePart>,
    /// The part and its file, to shoot on the next frame.
    chosen: Option<(SlidePart, PathBuf)>,
    sender: Sender<Shot>,
    shots: Receiver<Shot>,
}

impl Default for SlideShots {
    fn default() -> Self {
        let (sender, shots) = mpsc::channel();
        Self {
            wanted: None,
            chosen: None,
            sender,
            shots,
        }
    }
}

impl SlideShots {
    /// Asks for the file of the wanted part; once it is chosen, the next frame is shot (see
    /// [`SlideShots::shoot`]).
    pub fn request(&mut self, ctx: &egui::Context, studio: &mut Studio) {
        let Some(part) = self.wanted else {
            return;
        };
        let suggested = PathBuf::from(format!("{}.png", part.file_stem()));
        let Some(out) = studio.pick_slide_file(&suggested) else {
            return;
        };
        self.wanted = None;
        self.chosen = Some((part, out));
        ctx.request_repaint();
    }

    /// Asks the integration for a screenshot of this frame, to cut out the part chosen on an
    /// earlier frame.
    pub fn shoot(&mut self, ctx: &egui::Context, studio: &mut Studio, regions: &SlideRegions) {
        let Some((part, out)) = self.chosen.take() else {
            return;
        };
        let Some(region) = regions.of(part) else {
            studio.fail("That part of the compare view is not shown: nothing to export");
            return;
        };
        let sender = self.sender.clone();
        let pixels_per_point = ctx.pixels_per_point();
        ctx.request_screenshot(move |image| {
            // The app is gone when this fails; then there is nobody to tell.
            let _ = sender.send(Shot {
                image,
                region,
                pixels_per_point,
                out,
            });
        });
    }

    /// Writes the screenshots that came back, each cut to its part.
    pub fn write_arrived(&mut self, studio: &mut Studio) {
        while let Ok(shot) = self.shots.try_recv() {
            let bounds = egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(shot.image.width() as f32, shot.image.height() as f32)
                    / shot.pixels_per_point,
            );
            let region = shot.region.intersect(bounds);
            if !region.is_positive() {
                studio.fail("The part to export lies outside the window");
                continue;
            }
            let cut = shot.image.region(&region, Some(shot.pixels_per_point));
            let [width, height] = cut.size;
            let bytes: Vec<u8> = cut
                .pixels
                .iter()
                .flat_map(egui::Color32::to_srgba_unmultiplied)
                .collect();
            match image::RgbaImage::from_raw(width as u32, height as u32, bytes) {
                Some(picture) => studio.write_png(&shot.out, &picture),
                None => studio.fail("The screenshot had an unexpected size"),
            }
        }
    }
}
