//! The parts of the compare view a slide can show, and where each was drawn last.

/// The parts of the compare view a slide can show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlidePart {
    /// Both maps, their headers, the colour legend and the path key.
    Maps,
    /// The convergence plot and the ants-arrived plot.
    Plots,
    /// The statistics table or the ablation chart.
    Statistics,
    /// The whole window as it is on screen.
    Window,
    /// Both maps over every iteration of the runs, as an animated GIF.
    MapsAnimation,
}

impl SlidePart {
    /// Every part, for the export menu.
    pub const ALL: [SlidePart; 5] = [
        SlidePart::Maps,
        SlidePart::Plots,
        SlidePart::Statistics,
        SlidePart::Window,
        SlidePart::MapsAnimation,
    ];

    /// The menu entry.
    pub fn label(self) -> &'static str {
        match self {
            SlidePart::Maps => "Maps as PNG…",
            SlidePart::Plots => "Plots as PNG…",
            SlidePart::Statistics => "Statistics as PNG…",
            SlidePart::Window => "Whole window as PNG…",
            SlidePart::MapsAnimation => "Maps as animated GIF…",
        }
    }

    /// The file name offered.
    pub fn file_stem(self) -> &'static str {
        match self {
            SlidePart::Maps => "compare-maps",
            SlidePart::Plots => "compare-plots",
            SlidePart::Statistics => "compare-statistics",
            SlidePart::Window => "compare-window",
            SlidePart::MapsAnimation => "compare-maps",
        }
    }

    /// The file's extension.
    pub fn extension(self) -> &'static str {
        match self {
            SlidePart::MapsAnimation => "gif",
            _ => "png",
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
    /// Where `part` was drawn, if it was.
    pub fn of(&self, part: SlidePart) -> Option<egui::Rect> {
        match part {
            SlidePart::Maps | SlidePart::MapsAnimation => self.maps,
            SlidePart::Plots => self.plots,
            SlidePart::Statistics => self.statistics,
            SlidePart::Window => self.window,
        }
    }
}
