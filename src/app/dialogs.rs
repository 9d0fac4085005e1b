//! File dialogs: the platform's native dialog behind a small interface (so tests never open a
//! window), and what the in-app dialog (`ui::file_dialog`, the fallback where no native dialog
//! answers) needs to know about each purpose.

use std::path::{Path, PathBuf};

use crate::map::formats::MapFormat;

/// What a file dialog is for, which decides its title and filters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DialogPurpose {
    /// Open or import a map.
    OpenMap,
    /// Save a map in our format (or MovingAI / ROS by extension).
    SaveMap,
    /// Save a path (JSON or CSV).
    ExportPath,
    /// Save a run (JSON).
    ExportRun,
    /// Save the convergence curve (CSV).
    ExportConvergence,
    /// Save a picture of the map view (PNG).
    ExportImage,
    /// Save the gait timeline (CSV).
    ExportGaitCsv,
    /// Save the gait plan (JSON).
    ExportGaitJson,
    /// Save the simulation records (CSV).
    ExportSimCsv,
    /// Save the simulation summary (JSON).
    ExportSimJson,
    /// Save the robot model (URDF).
    ExportUrdf,
    /// Save the walk as an MCAP recording of ROS 2 messages.
    ExportMcap,
    /// Open a simulation log (CSV of `diaco simulate --out`).
    OpenSimLog,
    /// Open a robot's URDF (its config is the `.toml` beside it).
    OpenUrdf,
    /// Save the 3D view at the playback time (PNG).
    ExportFrame,
    /// Name a PNG sequence of the walk (its frames are numbered after the name).
    ExportFrameSequence,
    /// Save a lesson (JSON).
    SaveLesson,
    /// Open a lesson (JSON).
    OpenLesson,
    /// Save the statistics table (CSV).
    ExportStatsCsv,
    /// Save a part of the compare view as seen (PNG), for a slide.
    ExportSlide,
    /// Save the compare view's maps over the iterations (animated GIF).
    ExportAnimation,
}

/// A file dialog's filter: its name and the extensions it lists.
type Filter = (&'static str, &'static [&'static str]);

/// Every map a file dialog can open: all of them, then each format of
/// [`MapFormat::FILES`].
static OPEN_MAP_FILTERS: [Filter; MapFormat::FILES.len() + 1] = {
    let mut filters: [Filter; MapFormat::FILES.len() + 1] =
        [("All maps", &MapFormat::ALL_EXTENSIONS); MapFormat::FILES.len() + 1];
    let mut i = 0;
    while i < MapFormat::FILES.len() {
        filters[i + 1] = (MapFormat::FILES[i].filter, MapFormat::FILES[i].extensions);
        i += 1;
    }
    filters
};

/// How many formats of [`MapFormat::FILES`] maps can be saved in.
const WRITABLE_FORMATS: usize = 3;

/// The formats a map can be saved in, each with the extension a saved file gets.
static SAVE_MAP_FILTERS: [Filter; WRITABLE_FORMATS] = {
    let mut filters: [Filter; WRITABLE_FORMATS] = [("", &[]); WRITABLE_FORMATS];
    let (mut n, mut i) = (0, 0);
    while i < MapFormat::FILES.len() {
        let files = MapFormat::FILES[i];
        if files.format.is_writable() {
            filters[n] = (files.filter, files.extensions.split_at(1).0);
            n += 1;
        }
        i += 1;
    }
    assert!(n == WRITABLE_FORMATS, "WRITABLE_FORMATS is the table's");
    filters
};

impl DialogPurpose {
    /// The dialog's title.
    pub fn title(self) -> &'static str {
        match self {
            DialogPurpose::OpenMap => "Open or import a map",
            DialogPurpose::SaveMap => "Save map",
            DialogPurpose::ExportPath => "Export path",
            DialogPurpose::ExportRun => "Export run",
            DialogPurpose::ExportConvergence => "Export convergence curve",
            DialogPurpose::ExportImage => "Export map image",
            DialogPurpose::ExportGaitCsv => "Export gait timeline",
            DialogPurpose::ExportGaitJson => "Export gait plan",
            DialogPurpose::ExportSimCsv => "Export simulation records",
            DialogPurpose::ExportSimJson => "Export simulation summary",
            DialogPurpose::ExportUrdf => "Export robot URDF",
            DialogPurpose::ExportMcap => "Export the walk as MCAP",
            DialogPurpose::OpenSimLog => "Open simulation log",
            DialogPurpose::OpenUrdf => "Open a robot URDF (its config .toml beside it)",
            DialogPurpose::ExportFrame => "Export 3D view",
            DialogPurpose::ExportFrameSequence => "Export the walk as PNG frames",
            DialogPurpose::SaveLesson => "Save lesson",
            DialogPurpose::OpenLesson => "Open lesson",
            DialogPurpose::ExportStatsCsv => "Export statistics table",
            DialogPurpose::ExportSlide => "Export view for a slide",
            DialogPurpose::ExportAnimation => "Export the maps as an animated GIF",
        }
    }

    /// Whether the dialog names a file to write (a save dialog) rather than one to read.
    pub fn is_save(self) -> bool {
        !matches!(
            self,
            DialogPurpose::OpenMap
                | DialogPurpose::OpenSimLog
                | DialogPurpose::OpenLesson
                | DialogPurpose::OpenUrdf
        )
    }

    /// Whether a file named `path` is one this dialog lists (its extension is in a filter).
    pub fn accepts(self, path: &Path) -> bool {
        let Some(extension) = path.extension().and_then(|e| e.to_str()) else {
            return false;
        };
        self.filters()
            .iter()
            .flat_map(|(_, extensions)| extensions.iter())
            .any(|e| e.eq_ignore_ascii_case(extension))
    }

    /// `path` with the first filter's extension added when it has none the dialog accepts
    /// (a save dialog where the user typed a bare name).
    pub fn with_extension(self, path: PathBuf) -> PathBuf {
        match self.filters().first().and_then(|(_, e)| e.first()) {
            Some(extension) if !self.accepts(&path) => {
                let mut name = path.into_os_string();
                name.push(".");
                name.push(extension);
                PathBuf::from(name)
            }
            _ => path,
        }
    }

    /// `(filter name, extensions)` pairs offered by the dialog.
    pub fn filters(self) -> &'static [(&'static str, &'static [&'static str])] {
        match self {
            DialogPurpose::OpenMap => &OPEN_MAP_FILTERS,
            DialogPurpose::SaveMap => &SAVE_MAP_FILTERS,
            DialogPurpose::ExportPath => &[
                ("Path JSON", &["json"]),
                ("Path CSV", &["csv"]),
                ("nav_msgs Path YAML", &["yaml"]),
            ],
            DialogPurpose::ExportRun => &[("Run JSON", &["json"])],
            DialogPurpose::ExportConvergence => &[("CSV", &["csv"])],
            DialogPurpose::ExportImage
            | DialogPurpose::ExportFrame
            | DialogPurpose::ExportFrameSequence
            | DialogPurpose::ExportSlide => &[("PNG image", &["png"])],
            DialogPurpose::ExportAnimation => &[("GIF animation", &["gif"])],
            DialogPurpose::SaveLesson | DialogPurpose::OpenLesson => &[("DIACO lesson", &["json"])],
            DialogPurpose::ExportStatsCsv => &[("CSV", &["csv"])],
            DialogPurpose::ExportGaitCsv | DialogPurpose::ExportSimCsv => &[("CSV", &["csv"])],
            DialogPurpose::OpenSimLog => &[("Simulation CSV", &["csv"])],
            DialogPurpose::ExportGaitJson | DialogPurpose::ExportSimJson => &[("JSON", &["json"])],
            DialogPurpose::ExportUrdf | DialogPurpose::OpenUrdf => &[("URDF", &["urdf"])],
            DialogPurpose::ExportMcap => &[("MCAP recording", &["mcap"])],
        }
    }
}

/// Asks the user for files.
pub trait FileDialogs {
    /// A file to read, or `None` when the user cancelled.
    fn pick_open(&mut self, purpose: DialogPurpose) -> Option<PathBuf>;
    /// A file to write, starting from `suggested`, or `None` when the user cancelled.
    fn pick_save(&mut self, purpose: DialogPurpose, suggested: &Path) -> Option<PathBuf>;
    /// Dialogs that ask on a worker thread, for dialogs that block until the user answers
    /// (the native ones): the window keeps drawing meanwhile instead of turning grey. `None`
    /// (the default): ask on the UI thread, for dialogs that answer at once (scripted ones).
    fn for_worker(&self) -> Option<Box<dyn FileDialogs + Send>> {
        None
    }
}

/// A file dialog the studio wants the app to show in its own window (the in-app dialog).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DialogRequest {
    /// What the file is for.
    pub purpose: DialogPurpose,
    /// The suggested file name of a save dialog.
    pub suggested: Option<PathBuf>,
}

/// The platform's native dialogs (rfd). Where no desktop portal answers (Xvfb, a bare X
/// server, many tiling window managers), the dialog returns nothing at once and the studio
/// falls back to the in-app dialog.
#[derive(Debug, Default)]
pub struct NativeDialogs;

impl NativeDialogs {
    fn dialog(purpose: DialogPurpose) -> rfd::FileDialog {
        purpose.filters().iter().fold(
            rfd::FileDialog::new().set_title(purpose.title()),
            |d, (name, ext)| d.add_filter(*name, ext),
        )
    }
}

impl FileDialogs for NativeDialogs {
    fn pick_open(&mut self, purpose: DialogPurpose) -> Option<PathBuf> {
        Self::dialog(purpose).pick_file()
    }

    fn for_worker(&self) -> Option<Box<dyn FileDialogs + Send>> {
        // The desktop portal answers any thread; macOS and Windows want their own UI thread.
        cfg!(target_os = "linux").then(|| Box::new(NativeDialogs) as Box<dyn FileDialogs + Send>)
    }

    fn pick_save(&mut self, purpose: DialogPurpose, suggested: &Path) -> Option<PathBuf> {
        let mut dialog = Self::dialog(purpose);
        if let Some(dir) = suggested.parent().filter(|d| !d.as_os_str().is_empty()) {
            dialog = dialog.set_directory(dir);
        }
        if let Some(name) = suggested.file_name().and_then(|n| n.to_str()) {
            dialog = dialog.set_file_name(name);
        }
        dialog.save_file()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bare_save_name_gets_the_first_extension_and_open_lists_only_its_formats() {
        let export = DialogPurpose::ExportPath;
        assert_eq!(
            export.with_extension(PathBuf::from("out")),
            PathBuf::from("out.json")
        );
        assert_eq!(
            export.with_extension(PathBuf::from("out.CSV")),
            PathBuf::from("out.CSV")
        );
        assert!(DialogPurpose::OpenMap.accepts(Path::new("a/b.map")));
        assert!(!DialogPurpose::OpenMap.accepts(Path::new("a/b.csv")));
        assert!(DialogPurpose::ExportGaitCsv.is_save() && !DialogPurpose::OpenSimLog.is_save());
    }

    #[test]
    fn the_map_filters_come_from_the_format_table() {
        let open: &[Filter] = &[
            ("All maps", &["json", "map", "yaml", "yml", "png"]),
            ("DIACO map", &["json"]),
            ("MovingAI map", &["map"]),
            ("ROS map", &["yaml", "yml"]),
            ("Image", &["png"]),
        ];
        assert_eq!(DialogPurpose::OpenMap.filters(), open);
        let save: &[Filter] = &[
            ("DIACO map", &["json"]),
            ("MovingAI map", &["map"]),
            ("ROS map", &["yaml"]),
        ];
        assert_eq!(DialogPurpose::SaveMap.filters(), save);
        // Every extension a dialog offers names its format, in any case.
        for (_, extensions) in open {
            for extension in *extensions {
                let path = PathBuf::from(format!("m.{}", extension.to_uppercase()));
                assert!(MapFormat::from_extension(&path).is_some(), "{path:?}");
            }
        }
        assert_eq!(
            MapFormat::from_extension(Path::new("a/b.YML")),
            Some(MapFormat::Ros)
        );
        assert_eq!(MapFormat::from_extension(Path::new("a/b.pgm")), None);
    }
}
