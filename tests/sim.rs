//! The Rapier3D simulation (SPEC §7) on short horizons: steering turns the right way by about
//! the commanded angle, the whole steering preset turns 95–105 % of its 90° on average over a
//! small ensemble of motor stiffness and friction, runs are bit-identical, a robot without
//! motors falls, every shipped map's avoidance plan stays finite, feet touch the ground mostly
//! in support phases, and the `diaco simulate` command line.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::process::Command;

mod common;

use diaco::export::sim::sim_csv;
use diaco::gait::preset::{self, Preset};
use diaco::gait::{GaitParams, GaitPlan, plan_along_path};
use diaco::map::{MoveRule, formats::diaco_json};
use diaco::plan::astar::astar;
use diaco::robot::Robot;
use diaco::sim::{SimConfig, SimRun, Status, simulate};

/// One 22.5° steering cycle with 1 s phases: 4 s in all.
fn short_steering() -> GaitPlan {
    let robot = Robot::builtin().unwrap();
    let params = GaitParams {
        swing_s: 1.0,
        stance_s: 1.0,
        ..Preset::Steering.params()
    };
    preset::steering(&robot, &params, 22.5f64.to_radians()).unwrap()
}

fn run(plan: &GaitPlan, config: &SimConfig) -> SimRun {
    simulate(plan, None, config, &mut |_| {}).unwrap()
}

#[test]
fn a_steering_cycle_turns_left_by_about_the_commanded_angle_and_feet_touch_in_support() {
    let plan = short_steering();
    let sim = run(&plan, &SimConfig::default());
    let summary = &sim.summary;
    assert_eq!(summary.status, Status::Completed, "{summary:?}");
    assert!((summary.commanded_yaw_deg - 22.5).abs() < 1e-9);
    let achieved = summary.per_cycle_yaw_deg[0].unwrap();
    assert!((15.0..30.0).contains(&achieved), "achieved {achieved}°");
    let nominal = summary.nominal_height_m;
    assert!(summary.min_body_height_m > 0.85 * nominal, "{summary:?}");
    // Feet in swing are mostly off the ground (a swing foot is within 4 mm of it for the first
    // and last tenth of its swing); feet in support are mostly on it.
    let (mut swing, mut swing_touching, mut support, mut support_touching) = (0, 0, 0, 0);
    for record in &sim.records {
        let planned = plan.sample_at(record.t_s).unwrap().contact;
        for (planned, touching) in planned.into_iter().zip(record.foot_contact) {
            if planned {
                support += 1;
                support_touching += usize::from(touching);
            } else {
                swing += 1;
                swing_touching += usize::from(touching);
            }
        }
    }
    assert!(swing > 0 && support > 0);
    assert!(
        swing_touching * 3 < swing,
        "{swing_touching} of {swing} swing samples touch"
    );
    assert!(
        support_touching * 5 > support * 4,
        "{support_touching} of {support} support samples touch"
    );
}

#[test]
fn the_steering_preset_turns_95_to_105_percent_over_an_ensemble_of_kp_and_friction() {
    // One run's yaw moves by a few percent with kp ± 10 or friction ± 0.01 (the model's own
    // numerical spread, docs/simulation.md), so the band holds for the ensemble's mean, and
    // every member stays near it and upright.
    let robot = Robot::builtin().unwrap();
    let plan = preset::steering(&robot, &Preset::Steering.params(), 90f64.to_radians()).unwrap();
    let summaries = common::steering_corners(&plan, SimConfig::default());
    common::assert_turns_in_band("our robot", &summaries, 25.0);
}

#[test]
fn the_same_inputs_give_a_bit_identical_log() {
    let plan = short_steering();
    let config = SimConfig {
        duration_s: 1.5,
        ..SimConfig::default()
    };
    let (a, b) = (run(&plan, &config), run(&plan, &config));
    assert_eq!(a.records, b.records);
    let grid = diaco::map::frame::Frame::IDENTITY;
    assert_eq!(sim_csv(&a.records, &grid), sim_csv(&b.records, &grid));
}

#[test]
fn without_motors_the_robot_collapses_and_the_run_reports_a_fall() {
    let plan = short_steering();
    let config = SimConfig {
        motors: false,
        ..SimConfig::default()
    };
    let sim = run(&plan, &config);
    assert_eq!(sim.summary.status, Status::Fell);
    assert!(sim.summary.fell);
    assert!(sim.summary.sim_time_s < 3.0, "{}", sim.summary.sim_time_s);
}

#[test]
fn every_shipped_map_s_avoidance_plan_stays_finite_on_a_short_horizon() {
    let robot = Robot::builtin().unwrap();
    let params = Preset::Avoidance.params();
    let config = SimConfig {
        duration_s: 1.0,
        feedback: true,
        ..SimConfig::default()
    };
    let mut maps = 0;
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/maps")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|ext| ext != "json") {
            continue;
        }
        let map = diaco_json::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let path_cells = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting)
            .unwrap()
            .cells;
        let plan = plan_along_path(&robot, &params, &map, &path_cells).unwrap();
        let sim = simulate(&plan, Some(&map), &config, &mut |_| {}).unwrap();
        assert_eq!(sim.summary.status, Status::Completed, "{}", path.display());
        // Every second of the run is counted for the terrain under the robot.
        let counted: f64 = sim.summary.time_per_terrain.iter().map(|t| t.time_s).sum();
        let recorded = sim.records.last().unwrap().t_s - sim.records[0].t_s;
        assert!((counted - recorded).abs() < 1e-9, "{}", path.display());
        for record in &sim.records {
            let values = record.body_m.into_iter().chain(record.com_m).chain([
                record.roll_rad,
                record.pitch_rad,
                record.yaw_rad,
                record.yaw_rate_rad_per_s,
            ]);
            assert!(values.into_iter().all(f64::is_finite), "{}", path.display());
        }
        maps += 1;
    }
    assert!(maps >= 3, "only {maps} maps");
}

#[test]
fn the_command_line_prints_the_summary_and_rejects_bad_settings() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sim.csv");
    let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args([
            "simulate",
            "--preset",
            "steering",
            "--set",
            "duration_s=0.25",
            "--json",
            "--out",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    for field in [
        "commanded_yaw_deg",
        "achieved_yaw_deg",
        "per_cycle_yaw_deg",
        "fell",
        "obstacle_contacts",
        "reached_goal",
        "max_path_deviation_m",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "substeps",
        "solver_iterations",
    ] {
        assert!(json.get(field).is_some(), "{field} missing");
    }
    let speed = String::from_utf8_lossy(&output.stderr);
    assert!(speed.contains("× real time"), "{speed}");
    // The settings before one substep of eight iterations are one --set each away.
    let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args(["simulate", "--preset", "steering", "--json"])
        .args(["--set", "duration_s=0.1", "--set", "substeps=8"])
        .args([
            "--set",
            "solver_iterations=1",
            "--set",
            "contact_recycling=on",
        ])
        .output()
        .unwrap();
    assert!(output.status.success());
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(
        (
            json["substeps"].as_u64(),
            json["solver_iterations"].as_u64()
        ),
        (Some(8), Some(1))
    );
    assert_eq!(json["settings"]["contact_recycling"], true);
    // Foot springs get the finer substeps they need, unless the counts are set.
    let counts = |extra: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
            .args(["simulate", "--preset", "steering", "--json"])
            .args(["--set", "duration_s=0.05", "--set", "foot_spring=on"])
            .args(extra)
            .output()
            .unwrap();
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        (
            json["substeps"].as_u64(),
            json["solver_iterations"].as_u64(),
        )
    };
    assert_eq!(counts(&[]), (Some(4), Some(2)));
    assert_eq!(counts(&["--set", "substeps=1"]), (Some(1), Some(2)));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t_s,body_x_m"));
    assert!(text.lines().count() > 10);
    for bad in [
        "step_s=0",
        "kp=-1",
        "bogus=1",
        "motors=maybe",
        "substeps=0",
        "solver_iterations=101",
        "contact_recycling=2",
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
            .args(["simulate", "--preset", "steering", "--set", bad])
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{bad}");
        assert!(!output.stderr.is_empty());
    }
}

#[test]
fn a_gait_file_walks_exactly_like_the_command_that_planned_it() {
    let dir = tempfile::tempdir().unwrap();
    let diaco = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
            .current_dir(dir.path())
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        (output.status.code(), stderr)
    };
    let (code, stderr) = diaco(&[
        "gait",
        "--preset",
        "avoidance",
        "--out",
        "gait.csv",
        "--json-out",
        "gait.json",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let short = "duration_s=0.5";
    let (code, stderr) = diaco(&[
        "simulate",
        "--preset",
        "avoidance",
        "--set",
        short,
        "--out",
        "preset.csv",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let map = env!("CARGO_MANIFEST_DIR").to_owned() + "/maps/liu2017-20x20.json";
    let (code, stderr) = diaco(&[
        "simulate",
        "--gait",
        "gait.json",
        "--map",
        &map,
        "--set",
        short,
        "--out",
        "file.csv",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let read = |name: &str| std::fs::read(dir.path().join(name)).unwrap();
    assert!(read("file.csv") == read("preset.csv"), "the logs differ");

    let text = String::from_utf8(read("gait.json")).unwrap();
    let edited = text.replacen("\"stance_s\": 5.0", "\"stance_s\": 6.0", 1);
    std::fs::write(dir.path().join("edited.json"), edited).unwrap();
    let (code, stderr) = diaco(&["simulate", "--gait", "edited.json"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("error: edited.json: \"schedule\"[0] does not follow"),
        "{stderr}"
    );
    let (code, stderr) = diaco(&["simulate", "--gait", "gait.json", "--set", "swing_s=3"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("the gait comes from gait.json as it is"),
        "{stderr}"
    );
}
