//! What persists between launches: [`Settings`], declared by one table (`settings_table!`
//! below) that names each setting once — its field, its type and where it lives in the app —
//! and from which the stored struct, [`Settings::of`] and [`Settings::apply`] all come. The
//! struct is `#[serde(default)]`: a setting the stored text lacks (written by another version)
//! takes the value a fresh app starts with.

use std::path::PathBuf;

use super::DiacoApp;
use crate::app::editor::Tool;
use crate::app::planning::Algorithm;
use crate::render::layers::LayerSet;

/// The key under which the settings persist in eframe's storage.
pub(super) const SETTINGS_KEY: &str = "diaco-studio-settings";

/// Declares [`Settings`] from rows `doc, field: Type = path.in.the.app`.
macro_rules! settings_table {
    ($($(#[doc = $doc:literal])+ $field:ident: $ty:ty = $($path:ident).+;)+) => {
        /// What persists between launches (see the module's doc).
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(default)]
        pub struct Settings {
            $($(#[doc = $doc])+ pub $field: $ty,)+
        }

        impl Settings {
            /// The settings `app` holds now.
            pub fn of(app: &DiacoApp) -> Self {
                Self {
                    $($field: app.$($path).+.clone(),)+
                }
            }

            /// Puts these settings into `app`.
            pub fn apply(self, app: &mut DiacoApp) {
                $(app.$($path).+ = self.$field;)+
            }
        }
    };
}

settings_table! {
    /// Recently opened files, newest first.
    recent: Vec<PathBuf> = studio.recent;
    /// The layers switched on.
    layers: LayerSet = studio.layers;
    /// The chosen tool.
    tool: Tool = studio.tool;
    /// Brush radius.
    brush: usize = studio.brush;
    /// The chosen planner.
    algorithm: Algorithm = studio.planner.algorithm;
    /// The seed.
    seed: u64 = studio.planner.seed;
    /// Playback speed (iterations per second).
    speed: f64 = studio.timeline.speed;
    /// The Robot tab's playback speed, times real time.
    robot_speed: f64 = studio.robot.playback.speed;
    /// Whether the Robot tab's playback loops.
    robot_loop: bool = studio.robot.playback.looping;
    /// Whether files are chosen in the in-app dialog instead of the system's.
    in_app_dialog: bool = studio.in_app_dialog;
    /// The zoom chosen before presentation mode, when the app was closed while presenting
    /// (egui keeps the enlarged zoom; the first frame puts this one back).
    zoom_before_presentation: Option<f32> = zoom_before_presentation;
}

impl Default for Settings {
    /// What a fresh app starts with (its studio on an empty map, nothing restored).
    fn default() -> Self {
        let Ok(map) = crate::map::GridMap::new("untitled", 1, 1) else {
            unreachable!("a 1 × 1 map is within every limit")
        };
        let studio = crate::app::headless_studio(map, Box::new(crate::app::dialogs::NativeDialogs));
        Self::of(&DiacoApp::new(studio, None))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::app::dialogs::NativeDialogs;

    /// eframe's storage in memory.
    #[derive(Default)]
    struct MemoryStorage(HashMap<String, String>);

    impl eframe::Storage for MemoryStorage {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_owned(), value);
        }
        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn flush(&mut self) {}
    }

    fn app(storage: Option<&dyn eframe::Storage>) -> DiacoApp {
        let studio = crate::app::headless_studio(
            crate::map::default_map().unwrap(),
            Box::new(NativeDialogs),
        );
        DiacoApp::new(studio, storage)
    }

    #[test]
    fn every_setting_comes_back_at_the_next_launch() {
        let mut first = app(None);
        let changed = Settings {
            recent: vec![PathBuf::from("maps/u-trap-20x20.json")],
            layers: LayerSet {
                grid_lines: !LayerSet::default().grid_lines,
                ..LayerSet::default()
            },
            tool: Tool::Erase,
            brush: 3,
            algorithm: Algorithm::Aco,
            seed: 77,
            speed: 12.5,
            robot_speed: 0.25,
            robot_loop: true,
            in_app_dialog: true,
            zoom_before_presentation: Some(1.25),
        };
        assert_ne!(
            Settings::of(&first),
            changed,
            "the test changes every setting"
        );
        // Every one of them, not just some: each field of the stored form differs.
        let fields = |settings: &Settings| match serde_json::to_value(settings) {
            Ok(serde_json::Value::Object(fields)) => fields,
            other => panic!("settings serialise as a map, not {other:?}"),
        };
        let (fresh, wanted) = (fields(&Settings::of(&first)), fields(&changed));
        assert_eq!(fresh.len(), wanted.len());
        for (name, value) in &wanted {
            assert_ne!(fresh.get(name), Some(value), "the test changes {name}");
        }
        changed.clone().apply(&mut first);
        let mut storage = MemoryStorage::default();
        eframe::App::save(&mut first, &mut storage);
        let second = app(Some(&storage));
        assert_eq!(Settings::of(&second), changed);
    }

    #[test]
    fn a_setting_the_stored_text_lacks_starts_as_in_a_fresh_app() {
        let mut storage = MemoryStorage::default();
        // What eframe stores (RON), as a version with two settings would have written it.
        eframe::Storage::set_string(
            &mut storage,
            SETTINGS_KEY,
            "(seed: 9, robot_loop: true)".to_owned(),
        );
        let restored = Settings::of(&app(Some(&storage)));
        let fresh = Settings::default();
        assert_eq!((restored.seed, restored.robot_loop), (9, true));
        assert_eq!(
            Settings {
                seed: fresh.seed,
                robot_loop: fresh.robot_loop,
                ..restored
            },
            fresh
        );
    }
}
