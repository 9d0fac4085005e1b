//! The gait end to end: `diaco gait` and `diaco robot` on the command line, the CSV and JSON
//! they write, and joint limits on plans for every map shipped in `maps/`.

#![expect(
    clippy::unwrap_used,
    reason = "the helpers of a test fail it loudly on a broken fixture"
)]

use std::fs;
use std::path::{Path, PathBuf};

mod common;

use diaco::gait::{GaitParams, TurnMode, plan_along_path};
use diaco::map::MoveRule;
use diaco::map::formats::{LoadOptions, MapFormat, load_map};
use diaco::plan::astar::astar;
use diaco::robot::Robot;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary; returns the exit code, stdout and stderr.
fn diaco(args: &[&str]) -> (i32, String, String) {
    let output = common::diaco(args);
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn steering_preset_csv_parses_back_with_the_expected_columns() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, json) = (dir.path().join("gait.csv"), dir.path().join("gait.json"));
    let (code, stdout, stderr) = diaco(&[
        "gait",
        "--preset",
        "steering",
        "--out",
        text(&csv),
        "--json-out",
        text(&json),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("4 steering cycles"), "{stdout}");
    let content = fs::read_to_string(&csv).unwrap();
    let mut lines = content.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec!["t", "body_x", "body_y", "body_z", "body_yaw"];
    let legs = ["RF", "RH", "LH", "LF"];
    let feet: Vec<String> = legs
        .iter()
        .flat_map(|leg| ["x", "y", "z"].map(|axis| format!("{leg}_foot_{axis}")))
        .collect();
    let joints: Vec<String> = legs
        .iter()
        .flat_map(|leg| ["hip_swing", "hip_pitch", "knee"].map(|joint| format!("{leg}_{joint}")))
        .collect();
    let contacts: Vec<String> = legs.iter().map(|leg| format!("{leg}_contact")).collect();
    expected.extend(
        feet.iter()
            .chain(&joints)
            .chain(&contacts)
            .map(String::as_str),
    );
    assert_eq!(header, expected);
    let rows: Vec<Vec<f64>> = lines
        .map(|line| line.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert!((row[0] - k as f64 / 100.0).abs() < 1e-9);
        assert!(row[29..].iter().all(|&c| c == 0.0 || c == 1.0));
    }
    let last = rows.last().unwrap();
    assert!(
        (last[4] - std::f64::consts::FRAC_PI_2).abs() < 1e-6,
        "yaw {}",
        last[4]
    );
    let plan: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(plan["format"], "diaco-gait");
    assert_eq!(plan["source"]["preset"], "steering");
    assert_eq!(plan["schedule"].as_array().unwrap().len(), 6);
}

#[test]
fn avoidance_preset_equals_walking_the_saved_path_of_the_same_map() {
    let dir = tempfile::tempdir().unwrap();
    let (preset_csv, path_json, path_csv) = (
        dir.path().join("preset.csv"),
        dir.path().join("path.json"),
        dir.path().join("walked.csv"),
    );
    let low_rate = ["--set", "rate_hz=1"];
    let mut args = vec!["gait", "--preset", "avoidance", "--out", text(&preset_csv)];
    args.extend(low_rate);
    let (code, stdout, stderr) = diaco(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("(19.500, 0.500)"),
        "ends on the goal cell: {stdout}"
    );
    let map = "maps/liu2017-20x20.json";
    // The preset walks the DIACO path of seed 1; plan the same one.
    let plan = [
        "plan",
        map,
        "--algo",
        "diaco",
        "--seed",
        "1",
        "--out",
        text(&path_json),
    ];
    let (code, _, stderr) = diaco(&plan);
    assert_eq!(code, 0, "{stderr}");
    let mut args = vec!["gait", "--preset", "avoidance", "--map", map];
    args.extend(["--path", text(&path_json), "--out", text(&path_csv)]);
    args.extend(low_rate);
    let (code, _, stderr) = diaco(&args);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(fs::read(&preset_csv).unwrap(), fs::read(&path_csv).unwrap());
}

#[test]
fn bad_input_exits_with_2_and_no_path_with_3() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("gait.csv");
    let out = text(&out);
    let bad_runs: [&[&str]; 8] = [
        &[
            "gait", "--preset", "steering", "--set", "bogus=1", "--out", out,
        ],
        &[
            "gait",
            "--preset",
            "steering",
            "--set",
            "stride_m=-1",
            "--out",
            out,
        ],
        &[
            "gait", "--preset", "steering", "--set", "stride_m", "--out", out,
        ],
        &[
            "gait",
            "--preset",
            "avoidance",
            "--set",
            "turn_deg=10",
            "--out",
            out,
        ],
        &[
            "gait",
            "--preset",
            "steering",
            "--map",
            "maps/liu2017-20x20.json",
            "--out",
            out,
        ],
        &["gait", "--map", "no/such/map.json", "--out", out],
        &["gait", "--path", "p.json", "--out", out],
        &[
            "gait",
            "--preset",
            "steering",
            "--set",
            "step_height_m=0.3",
            "--out",
            out,
        ],
    ];
    for args in bad_runs {
        let (code, _, stderr) = diaco(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.starts_with("error"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    let walled = dir.path().join("walled.json");
    fs::write(
        &walled,
        r#"{"format":"diaco-map","version":1,"name":"walled","width":3,"height":3,
        "cell_size_m":1.0,"start":[0,0],"goal":[2,2],"rows":["...","..@",".@."]}"#,
    )
    .unwrap();
    let (code, _, stderr) = diaco(&["gait", "--map", text(&walled), "--out", out]);
    assert_eq!(code, 3, "{stderr}");
    let jump = dir.path().join("jump.json");
    fs::write(
        &jump,
        r#"{"format":"diaco-path","version":1,"map":"walled","cells":[[0,0],[2,0]]}"#,
    )
    .unwrap();
    let args = [
        "gait",
        "--map",
        text(&walled),
        "--path",
        text(&jump),
        "--out",
        out,
    ];
    let (code, _, stderr) = diaco(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("not a move to a neighbouring cell"),
        "{stderr}"
    );
    assert!(!Path::new(out).exists());
}

#[test]
fn robot_command_writes_a_urdf_with_the_csv_joint_names() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("robot.urdf");
    let (code, stdout, stderr) = diaco(&["robot", "--urdf", text(&urdf)]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("foot spring off"), "{stdout}");
    let content = fs::read_to_string(&urdf).unwrap();
    assert!(content.starts_with("<?xml"));
    assert_eq!(content.matches(r#"type="revolute""#).count(), 12);
    assert!(content.contains(r#"<joint name="LH_hip_pitch" type="revolute">"#));
    let model = dir.path().join("robot.json");
    fs::write(&model, diaco::robot::BUILTIN_JSON.replace("0.45", "0.7")).unwrap();
    let (code, _, stderr) = diaco(&["robot", "--robot", text(&model)]);
    assert_eq!(code, 2, "a 0.7 m stance is beyond 0.6 m legs: {stderr}");
    assert!(stderr.contains("nominal stance"), "{stderr}");
}

/// Every file under `dir` whose extension names a map format, sorted.
fn map_files(dir: &Path, found: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            map_files(&path, found);
        } else if MapFormat::from_extension(&path).is_some() {
            found.push(path);
        }
    }
}

#[test]
fn plans_on_every_shipped_map_stay_within_the_joint_limits() {
    let robot = Robot::builtin().unwrap();
    let mut files = Vec::new();
    map_files(&root().join("maps"), &mut files);
    let mut planned = 0;
    for file in &files {
        let map = load_map(file, &LoadOptions::default()).unwrap().map;
        let Some(path) = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting) else {
            continue;
        };
        for (turn, shortcut) in [(TurnMode::InPlace, false), (TurnMode::Blended, true)] {
            // Sampled at 10 Hz so the whole sweep stays fast in debug builds.
            let params = GaitParams {
                turn,
                shortcut,
                rate_hz: 10.0,
                ..GaitParams::default()
            };
            let plan = plan_along_path(&robot, &params, &map, &path.cells).unwrap();
            let timeline = plan.timeline();
            assert!(timeline.is_ok(), "{}: {:?}", file.display(), timeline.err());
            let [x, y] = map.centre_m(map.goal());
            let end = plan.final_pose();
            assert!((end.x_m - x).abs() < 1e-9 && (end.y_m - y).abs() < 1e-9);
        }
        planned += 1;
    }
    assert!(
        planned >= 3,
        "only {planned} of {} maps had a path",
        files.len()
    );
}
