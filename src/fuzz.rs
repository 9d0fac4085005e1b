//! Fuzz targets: one function per file reader, taking the raw bytes of a file. The AFL
//! binaries of `fuzz/` (coverage-guided, `scripts/fuzz.sh TARGET SECONDS`) and the smoke test
//! `tests/fuzz_smoke.rs` (the seed corpus and deterministic mutations of it, in every CI run)
//! call the same functions, so a crash one finds the other replays.
//!
//! A target returns whether the reader accepted the input; it must never panic, hang or
//! allocate without bound, whatever the bytes.

use std::ops::ControlFlow;

use crate::export::gait::{parse_gait_csv, parse_gait_json};
use crate::export::sim::parse_sim_csv;
use crate::gait::GaitParams;
use crate::gait::preset::{avoidance_map, steering};
use crate::map::formats::{diaco_json, literature, movingai, pgm, png, ros, scen};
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
    /// Feeds one input to the reader; `true` if it was accepted.
    pub run: fn(&[u8]) -> bool,
}

/// Every target, one per reader.
pub const TARGETS: [Target; 13] = [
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
];

/// The target called `name`.
pub fn target(name: &str) -> Option<Target> {
    TARGETS.into_iter().find(|target| target.name == name)
}

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Our map JSON.
pub fn map_json(data: &[u8]) -> bool {
    text(data).is_some_and(|text| diaco_json::parse(text).is_ok())
}

/// The literature's map JSON.
pub fn map_literature(data: &[u8]) -> bool {
    text(data).is_some_and(|text| literature::parse(text, "fuzz").is_ok())
}

/// MovingAI `.map`.
pub fn map_movingai(data: &[u8]) -> bool {
    text(data).is_some_and(|text| movingai::parse(text, "fuzz", &mut Vec::new()).is_ok())
}

/// ROS map_server YAML.
pub fn map_ros_yaml(data: &[u8]) -> bool {
    text(data).is_some_and(|text| ros::parse_meta(text).is_ok())
}

/// PGM images.
pub fn map_pgm(data: &[u8]) -> bool {
    pgm::decode(data).is_ok()
}

/// PNG maps.
pub fn map_png(data: &[u8]) -> bool {
    let options = crate::map::formats::LoadOptions {
        png_costs: true,
        ..Default::default()
    };
    png::parse(data, "fuzz", &options).is_ok()
}

/// MovingAI `.scen`.
pub fn scenarios(data: &[u8]) -> bool {
    text(data).is_some_and(|text| scen::parse(text).is_ok())
}

/// Run files of `diaco plan --save-run`.
pub fn run_file(data: &[u8]) -> bool {
    text(data).is_some_and(|text| RunFile::from_json(text).is_ok())
}

/// Path files of `diaco plan --out`, checked against the built-in avoidance map.
pub fn path_file(data: &[u8]) -> bool {
    let Ok(map) = avoidance_map() else {
        return false;
    };
    text(data).is_some_and(|text| parse_path_file(text, &map).is_ok())
}

/// Gait JSON of `diaco gait --json`, for the built-in robot.
pub fn gait_json(data: &[u8]) -> bool {
    let Ok(robot) = Robot::builtin() else {
        return false;
    };
    text(data).is_some_and(|text| parse_gait_json(text, &robot).is_ok())
}

/// Gait timeline CSV of `diaco gait --out`.
pub fn gait_csv(data: &[u8]) -> bool {
    text(data).is_some_and(|text| parse_gait_csv(text).is_ok())
}

/// How long an accepted robot is simulated, seconds: enough steps for a bad model to blow up.
const ROBOT_SIM_S: f64 = 0.25;

/// Robot files; an accepted robot is also built and simulated for [`ROBOT_SIM_S`], which must
/// end without a panic whatever its status.
pub fn robot(data: &[u8]) -> bool {
    let Some(robot) = text(data).and_then(|text| Robot::from_json(text).ok()) else {
        return false;
    };
    let Ok(plan) = steering(&robot, &GaitParams::default(), 0.4) else {
        return true;
    };
    let config = SimConfig {
        duration_s: ROBOT_SIM_S,
        ..SimConfig::default()
    };
    let _ = simulate_with(&plan, None, &config, &mut |_| ControlFlow::Continue(()));
    true
}

/// Simulation logs of `diaco simulate --out`.
pub fn sim_log(data: &[u8]) -> bool {
    text(data).is_some_and(|text| parse_sim_csv(text).is_ok())
}
