//! The robot on real maps (nav2's depot, the TurtleBot3 SLAM map, nav2's test map): paths
//! planned for its footprint, the honest "does not fit", the gait check, the walk's exit code,
//! the map frame of exported paths and endpoints placed where a path can join them.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

mod common;

use std::process::Output;

use common::diaco;
use diaco::map::Cell;
use diaco::map::clearance::ClearanceField;
use diaco::map::formats::{LoadOptions, load_map};

const DEPOT: &str = "maps/ros-nav2/depot.yaml";
const TURTLEBOT3: &str = "maps/ros/turtlebot3-world.yaml";

fn stdout_json(output: &Output) -> serde_json::Value {
    assert!(output.status.success(), "{output:?}");
    serde_json::from_slice(&output.stdout).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The cells of a `plan --json` answer.
fn cells(answer: &serde_json::Value) -> Vec<Cell> {
    serde_json::from_value(answer["path"].clone()).unwrap()
}

/// The least clearance of `cells` on the depot map, metres.
fn least_clearance_m(cells: &[Cell]) -> f64 {
    let map = load_map(&common::repo(DEPOT), &LoadOptions::default())
        .unwrap()
        .map;
    let field = ClearanceField::new(&map);
    cells
        .iter()
        .map(|&cell| field.at(cell))
        .fold(f64::INFINITY, f64::min)
}

/// `diaco gait` across the depot hall, (116,149) → (467,61) by A*, with `extra` flags.
fn depot_gait(extra: &[&str]) -> Output {
    let mut args = vec![
        "gait", "--map", DEPOT, "--start", "116,149", "--goal", "467,61", "--algo", "astar",
    ];
    args.extend(extra);
    diaco(&args)
}

#[test]
fn the_robot_plans_down_the_middle_of_the_depot_where_a_point_hugs_the_shelves() {
    let across = ["--start", "116,149", "--goal", "467,61", "--json"];
    let plan = |footprint: &[&str]| {
        let mut args = vec!["plan", DEPOT];
        args.extend(across);
        args.extend(footprint);
        stdout_json(&diaco(&args))
    };
    let point = plan(&[]);
    assert_eq!(
        point["length"],
        plan(&["--footprint", "point"])["length"],
        "point is plan's default"
    );
    let robot = plan(&["--footprint", "robot"]);
    let (point_cells, robot_cells) = (cells(&point), cells(&robot));
    assert!(
        least_clearance_m(&point_cells) < 0.1,
        "the point path hugs a wall"
    );
    // The built-in robot: inscribed radius 0.22 m + clearance 0.30 m.
    assert!(
        least_clearance_m(&robot_cells) >= 0.52,
        "the robot's keeps its band"
    );
    let (point_length, robot_length) = (
        point["length"].as_f64().unwrap(),
        robot["length"].as_f64().unwrap(),
    );
    assert!(robot_length > point_length && robot_length < 1.2 * point_length);
    assert_eq!(robot_cells.first(), Some(&Cell::new(116, 149)));
    assert_eq!(robot_cells.last(), Some(&Cell::new(467, 61)));
}

#[test]
fn a_start_without_room_and_a_passage_too_narrow_exit_3_naming_the_place() {
    let output = diaco(&[
        "plan",
        TURTLEBOT3,
        "--start",
        "150,190",
        "--goal",
        "245,190",
        "--footprint",
        "robot",
    ]);
    assert_eq!(output.status.code(), Some(3), "{output:?}");
    let text = stderr(&output);
    assert!(
        text.contains("no room for the robot at the start (150, 190) (-2.475, -0.325) m"),
        "{text}"
    );
    assert!(
        text.contains("it needs 0.52 m from every obstacle"),
        "{text}"
    );

    // Two rooms of 0.1 m cells joined by a door 0.6 m wide: a point passes, the robot
    // (1.04 m) does not.
    let dir = tempfile::tempdir().unwrap();
    let mut rows = vec![".".repeat(61); 30];
    for (row, line) in rows.iter_mut().enumerate() {
        if !(12..18).contains(&row) {
            line.replace_range(30..31, "@");
        }
    }
    let map = dir.path().join("door.json");
    let json = serde_json::json!({
        "format": "diaco-map", "version": 1, "name": "door", "width": 61, "height": 30,
        "cell_size_m": 0.1, "start": [10, 15], "goal": [50, 15], "rows": rows,
    });
    std::fs::write(&map, json.to_string()).unwrap();
    let map = map.to_str().unwrap();
    assert!(
        diaco(&["plan", map]).status.success(),
        "a point goes through"
    );
    let output = diaco(&["plan", map, "--footprint", "robot"]);
    assert_eq!(output.status.code(), Some(3), "{output:?}");
    let text = stderr(&output);
    assert!(
        text.contains("no path wide enough for the robot: it needs 1.04 m, the narrowest passage on the point path is 0.50 m at (30, 14)")
            || text.contains("is 0.50 m at (30, 15)"),
        "{text}"
    );
    // The walk says the same, before any gait is planned.
    let walk = diaco(&["gait", "--map", map, "--out", "/dev/null"]);
    assert_eq!(walk.status.code(), Some(3), "{walk:?}");
    assert!(stderr(&walk).contains("no path wide enough"), "{walk:?}");
}

#[test]
fn the_gait_check_names_where_a_point_path_comes_too_near() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("gait.csv");
    let walk =
        |footprint: &str| depot_gait(&["--footprint", footprint, "--out", out.to_str().unwrap()]);
    let point = walk("point");
    assert!(point.status.success(), "{point:?}");
    let text = stderr(&point);
    assert!(
        text.contains("warning: the body track comes within")
            && text.contains("less than the clearance 0.30 m"),
        "{text}"
    );
    let robot = walk("robot");
    assert!(robot.status.success(), "{robot:?}");
    assert!(!stderr(&robot).contains("body track"), "{robot:?}");
}

#[test]
fn a_walk_into_a_wall_exits_5_after_writing_its_files() {
    // A gait planned across an open 4 × 1 map of 1 m cells, walked where a wall stands in
    // its way.
    let dir = tempfile::tempdir().unwrap();
    let write_map = |name: &str, row: &str| {
        let path = dir.path().join(name);
        let json = serde_json::json!({
            "format": "diaco-map", "version": 1, "name": "corridor", "width": 4, "height": 1,
            "cell_size_m": 1.0, "start": [0, 0], "goal": [3, 0], "rows": [row],
        });
        std::fs::write(&path, json.to_string()).unwrap();
        path.to_str().unwrap().to_owned()
    };
    let (open, walled) = (
        write_map("open.json", "...."),
        write_map("walled.json", "..@."),
    );
    let gait = dir.path().join("gait.json");
    let gait = gait.to_str().unwrap();
    let planned = diaco(&[
        "gait",
        "--map",
        &open,
        "--algo",
        "astar",
        "--out",
        "/dev/null",
        "--json-out",
        gait,
    ]);
    assert!(planned.status.success(), "{planned:?}");
    let json = dir.path().join("sim.json");
    let output = diaco(&[
        "simulate",
        "--gait",
        gait,
        "--map",
        &walled,
        "--json-out",
        json.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(5), "{output:?}");
    assert!(stderr(&output).contains("the walk failed:"), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stdout).contains("FAILED:"));
    assert!(json.is_file(), "the summary is written first");
}

#[test]
fn exported_paths_are_in_the_map_frame_of_nav2s_test_map() {
    // testmap.yaml: 10 × 10 cells of 0.1 m, origin (2, 3) turned by 1 rad.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("path.csv");
    let output = diaco(&[
        "plan",
        "tests/data/ros/testmap.yaml",
        "--start",
        "0,9",
        "--goal",
        "9,9",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{output:?}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let (col, row) = (0.0, 9.0);
    let (local_x, local_y) = ((col + 0.5) * 0.1, (10.0 - row - 0.5) * 0.1);
    let (sin, cos) = 1.0_f64.sin_cos();
    let expected = [
        2.0 + cos * local_x - sin * local_y,
        3.0 + sin * local_x + cos * local_y,
    ];
    for (axis, want) in expected.into_iter().enumerate() {
        let got: f64 = first[4 + axis].parse().unwrap();
        assert!((got - want).abs() <= 5e-4, "axis {axis}: {got} vs {want}");
        assert!(first[4 + axis].len() <= 6, "rounded: {}", first[4 + axis]);
    }
}

#[test]
fn a_slam_map_without_endpoints_gets_them_where_a_path_joins_them() {
    let output = diaco(&["plan", TURTLEBOT3, "--json"]);
    let answer = stdout_json(&output);
    assert_eq!(answer["found"], true);
    assert!(answer["length"].as_f64().unwrap() > 60.0, "far apart");
    let text = stderr(&output);
    assert!(
        text.contains("placed") && text.contains("largest free area"),
        "{text}"
    );
    // Both have room for the robot, but the arena's pillars stand too close for a 0.8 m
    // quadruped between them: the honest answer names the narrowest gap.
    let robot = diaco(&["plan", TURTLEBOT3, "--footprint", "robot"]);
    assert_eq!(robot.status.code(), Some(3), "{robot:?}");
    let text = stderr(&robot);
    assert!(!text.contains("no room for the robot at the"), "{text}");
    assert!(
        text.contains("no path wide enough for the robot: it needs 1.04 m"),
        "{text}"
    );
}

#[test]
fn gait_and_simulation_files_are_in_the_map_frame_and_walk_back_from_it() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, json, sim) = (
        dir.path().join("gait.csv"),
        dir.path().join("gait.json"),
        dir.path().join("sim.json"),
    );
    let planned = depot_gait(&[
        "--out",
        csv.to_str().unwrap(),
        "--json-out",
        json.to_str().unwrap(),
    ]);
    assert!(planned.status.success(), "{planned:?}");
    let gait: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(
        gait["frame"]["origin_m"],
        serde_json::json!([-7.14, -7.83, 0.0])
    );
    // Cell (116, 149) of the 604 × 307 map at 0.05 m, from the origin (−7.14, −7.83).
    assert_eq!(gait["initial_pose"]["x_m"], -1.315);
    assert_eq!(gait["initial_pose"]["y_m"], 0.045);
    let first_row = std::fs::read_to_string(&csv).unwrap();
    let first: Vec<&str> = first_row.lines().nth(1).unwrap().split(',').collect();
    assert_eq!((first[1], first[2]), ("-1.315000", "0.045000"));
    // Walked back on the map it was planned on: the body starts where the file says.
    let walked = diaco(&[
        "simulate",
        "--gait",
        json.to_str().unwrap(),
        "--map",
        DEPOT,
        "--set",
        "duration_s=2",
        "--json-out",
        sim.to_str().unwrap(),
    ]);
    assert!(walked.status.success(), "{walked:?}");
    assert!(!stderr(&walked).contains("origin"), "{walked:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sim).unwrap()).unwrap();
    let end_x = summary["final_pose"]["x_m"].as_f64().unwrap();
    let end_y = summary["final_pose"]["y_m"].as_f64().unwrap();
    // Two seconds in, the first step has carried it a few centimetres on.
    assert!(
        (end_x + 1.315).abs() < 0.1 && (end_y - 0.045).abs() < 0.1,
        "{summary}"
    );
}
