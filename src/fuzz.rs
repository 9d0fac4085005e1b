//! Fuzz targets: one function per file reader, taking the raw bytes of a file. The AFL
//! binaries of `fuzz/` (coverage-guided, `scripts/fuzz.sh TARGET SECONDS`) and the smoke test
//! `tests/fuzz_smoke.rs` (the seed corpus and deterministic mutations of it, in every CI run)
//! call the same functions, so a crash one finds the other replays.
//!
//! A target returns what the reader read, or `None` if it refused the input; it must never
//! panic, hang or allocate without bound, whatever the bytes. The smoke test compares what was
//! read from a mutated input with what was read from its seed: a reader that reads the same
//! from bytes that mean something else has ignored part of its input (accepted garbage).

use std::fmt::Debug;
use std::ops::ControlFlow;

use crate::export::gait::{parse_gait_csv, parse_gait_json};
use crate::export::sim::parse_sim_csv;
use crate::gait::GaitParams;
use crate::gait::preset::steering;
use crate::map::examples::avoidance_map;
use crate::map::formats::{diaco_json, literature, movingai, pgm, png, ros, scen};
use crate::map::frame::Frame;
use crate::path::parse_path_file;
use crate::plan::run_file::RunFile;
use crate::robot::Robot;
use crate::sim::{SimConfig, simulate_with};

/// A fuzz target: its name (`scripts/fuzz.sh NAME SECONDS`), the seed files under
/// `tests/data/` and `maps/` whose names end in one of `seeds`, and the reader.
#[derive(Debug, Clone, Copy)]
pub struct Target {
    /// The name the scripts and the AFL binary take.
    pub name: &'static str,
    /// File name endings of its seed files.
    pub seeds: &'static [&'static str],
    /// Feeds one input to the reader: what it read, or `None` if it refused the input.
    pub run: fn(&[u8]) -> Option<Reading>,
}

/// What a reader read from an input, to compare by its `Debug` text.
pub type Reading = Box<dyn Debug>;

fn reading(value: impl Debug + 'static) -> Reading {
    Box::new(value)
}

/// Every target, one per reader. The lesson files of the app are read only with the `gui`
/// feature (the AFL harness of `fuzz/` builds without it unless told `--features gui`).
pub const TARGETS: &[Target] = &[
    Target {
        name: "map_json",
        seeds: &[".json"],
        run: map_json,
    },
    Target {
        name: "map_literature",
        seeds: &[".json"],
        run: map_literature,
    },
    Target {
        name: "map_movingai",
        seeds: &[".map"],
        run: map_movingai,
    },
    Target {
        name: "map_ros_yaml",
        seeds: &[".yaml"],
        run: map_ros_yaml,
    },
    Target {
        name: "map_pgm",
        seeds: &[".pgm"],
        run: map_pgm,
    },
    Target {
        name: "map_png",
        seeds: &[".png"],
        run: map_png,
    },
    Target {
        name: "scen",
        seeds: &[".scen"],
        run: scenarios,
    },
    Target {
        name: "run",
        seeds: &["run.json"],
        run: run_file,
    },
    Target {
        name: "path",
        seeds: &["path.json"],
        run: path_file,
    },
    Target {
        name: "gait_json",
        seeds: &["gait.json"],
        run: gait_json,
    },
    Target {
        name: "gait_csv",
        seeds: &["gait.csv"],
        run: gait_csv,
    },
    Target {
        name: "robot",
        seeds: &["robot.json"],
        run: robot,
    },
    Target {
        name: "sim_log",
        seeds: &["sim.csv"],
        run: sim_log,
    },
    #[cfg(feature = "gui")]
    Target {
        name: "lesson",
        seeds: &["lesson.json"],
        run: lesson,
    },
];

/// The target called `name`.
pub fn target(name: &str) -> Option<Target> {
    TARGETS.iter().copied().find(|target| target.name == name)
}

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Reads `data` as UTF-8 text with `parse`.
fn read_text<T: Debug + 'static, E>(
    data: &[u8],
    parse: impl FnOnce(&str) -> Result<T, E>,
) -> Option<Reading> {
    text(data).and_then(|text| parse(text).ok()).map(reading)
}

/// Our map JSON, with the warnings the reader gave (an ignored obstacle cost is read, not
/// silent).
pub fn map_json(data: &[u8]) -> Option<Reading> {
    read_text(data, |text| {
        let mut warnings = Vec::new();
        diaco_json::parse_with_warnings(text, &mut warnings).map(|map| (map, warnings))
    })
}

/// The literature's map JSON, with its notes: free text for people that the reader lets
/// through by design, read here so that a changed note is not taken for ignored input.
pub fn map_literature(data: &[u8]) -> Option<Reading> {
    read_text(data, |text| {
        let map = literature::parse(text, "fuzz").map_err(|e| e.to_string())?;
        let file: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(text).map_err(|e| e.to_string())?;
        let notes: Vec<_> = literature::NOTE_KEYS
            .iter()
            .map(|key| file.get(*key).cloned())
            .collect();
        Ok::<_, String>((map, notes))
    })
}

/// MovingAI `.map`, with the warnings the reader gave.
pub fn map_movingai(data: &[u8]) -> Option<Reading> {
    read_text(data, |text| {
        let mut warnings = Vec::new();
        movingai::parse(text, "fuzz", &mut warnings).map(|map| (map, warnings))
    })
}

/// ROS map_server YAML.
pub fn map_ros_yaml(data: &[u8]) -> Option<Reading> {
    read_text(data, ros::parse_meta)
}

/// PGM images.
pub fn map_pgm(data: &[u8]) -> Option<Reading> {
    pgm::decode(data).ok().map(reading)
}

/// PNG maps.
pub fn map_png(data: &[u8]) -> Option<Reading> {
    let options = crate::map::formats::LoadOptions {
        png_costs: true,
        ..Default::default()
    };
    png::parse(data, "fuzz", &options).ok().map(reading)
}

/// MovingAI `.scen`.
pub fn scenarios(data: &[u8]) -> Option<Reading> {
    read_text(data, scen::parse)
}

/// Run files of `diaco plan --save-run`.
pub fn run_file(data: &[u8]) -> Option<Reading> {
    read_text(data, RunFile::from_json)
}

/// Path files of `diaco plan --out`, checked against the built-in avoidance map.
pub fn path_file(data: &[u8]) -> Option<Reading> {
    let map = avoidance_map().ok()?;
    read_text(data, |text| parse_path_file(text, &map))
}

/// Gait JSON of `diaco gait --json`, for the built-in robot.
pub fn gait_json(data: &[u8]) -> Option<Reading> {
    let robot = Robot::builtin().ok()?;
    read_text(data, |text| parse_gait_json(text, &robot))
}

/// Gait timeline CSV of `diaco gait --out`.
pub fn gait_csv(data: &[u8]) -> Option<Reading> {
    read_text(data, |text| parse_gait_csv(text, &Frame::IDENTITY))
}

/// How long an accepted robot is simulated, seconds: enough steps for a bad model to blow up.
const ROBOT_SIM_S: f64 = 0.25;

/// Robot files; an accepted robot is also built and simulated for [`ROBOT_SIM_S`], which must
/// end without a panic whatever its status.
pub fn robot(data: &[u8]) -> Option<Reading> {
    let robot = text(data).and_then(|text| Robot::from_json(text).ok())?;
    if let Ok(plan) = steering(&robot, &GaitParams::default(), 0.4) {
        let config = SimConfig {
            duration_s: ROBOT_SIM_S,
            ..SimConfig::default()
        };
        let _ = simulate_with(&plan, None, &config, &mut |_| ControlFlow::Continue(()));
    }
    Some(reading(robot))
}

/// Simulation logs of `diaco simulate --out`.
pub fn sim_log(data: &[u8]) -> Option<Reading> {
    read_text(data, |text| parse_sim_csv(text, &Frame::IDENTITY))
}

/// Lesson files of the app's compare view (`diaco-lesson`), which no command reads.
#[cfg(feature = "gui")]
pub fn lesson(data: &[u8]) -> Option<Reading> {
    read_text(data, crate::app::teaching::lesson::Lesson::from_json)
}
