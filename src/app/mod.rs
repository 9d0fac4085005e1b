//! DIACO Studio, the desktop app (eframe/egui with the wgpu renderer): map editor, live
//! pheromone view, ACO vs DIACO side by side, and the robot walking the path (gait,
//! simulation, playback, plots, exports).
//!
//! One folder per feature holds its data and imports no [`studio::Studio`]: [`editor`],
//! [`planning`], [`teaching`], [`robot`]. [`studio`] holds the whole state and every action on it, one child
//! module per feature; [`ui`] draws it; [`window`] is the eframe app; [`commands`] is the table of
//! every command its menus, keys and palette offer; [`job`] runs every background worker.

pub mod commands;
pub mod dialogs;
pub mod editor;
pub mod job;
pub mod planning;
pub mod robot;
pub mod studio;
pub mod teaching;
pub mod ui;
pub mod window;

use std::path::Path;
use std::sync::Arc;

use crate::map::GridMap;

/// A number no earlier call in this process returned: the identity of a document or a planner
/// session, so a cached scene knows what it was drawn from.
pub fn next_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// The app's identifier for settings and autosave.
pub const APP_ID: &str = "diaco-studio";

/// Opens the app window on `map_path`, or on the built-in default map. Blocks until the
/// window closes.
pub fn run_native(map_path: Option<&Path>) -> Result<(), String> {
    let default_map = crate::map::default_map().map_err(|e| e.to_string())?;
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([640.0, 400.0])
            .with_drag_and_drop(true)
            .with_title("DIACO Studio"),
        ..Default::default()
    };
    let options_msaa = u32::from(options.multisampling);
    let path = map_path.map(Path::to_owned);
    eframe::run_native(
        "DIACO Studio",
        options,
        Box::new(move |cc| {
            let ctx = cc.egui_ctx.clone();
            let wake: job::Wake = Arc::new(move || ctx.request_repaint());
            let mut studio =
                studio::Studio::new(default_map, Box::new(dialogs::NativeDialogs), wake);
            studio.autosave_path = eframe::storage_dir(APP_ID).map(|d| d.join("autosave.json"));
            if let Some(path) = &path {
                studio.open_now(path);
            }
            crate::render::egui_view::install(cc, options_msaa);
            let mut app = window::DiacoApp::new(studio, cc.storage);
            app.show_frame_time = std::env::var_os("DIACO_FRAME_TIME").is_some();
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| format!("could not open the window: {e}"))
}

/// A studio on `map` whose dialogs are given and whose worker wake-ups do nothing: for
/// headless use and tests.
pub fn headless_studio(map: GridMap, dialogs: Box<dyn dialogs::FileDialogs>) -> studio::Studio {
    studio::Studio::new(map, dialogs, Arc::new(|| {}))
}
