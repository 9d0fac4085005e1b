//! Whole workflows of the foundation through the `diaco` binary: planning, scenarios,
//! conversion, and the malformed-input corpus (every bad file exits 2 with a message that names
//! the file and the problem, never a panic).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::process::Output;

mod common;
use common::{diaco, repo};

fn stdout_json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).expect("stdout is one JSON object")
}

#[test]
fn plan_json_reports_the_literature_optimum() {
    let output = diaco(&[
        "plan",
        "maps/liu2017-20x20.json",
        "--algo",
        "astar",
        "--json",
    ]);
    assert!(output.status.success(), "{output:?}");
    let json = stdout_json(&output);
    assert_eq!(json["algorithm"], "astar");
    assert_eq!(json["found"], true);
    // Published optimum of Liu et al. (2017) without corner cutting.
    assert!((json["length"].as_f64().unwrap() - 30.384776).abs() < 1e-6);
    let path = json["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), &serde_json::json!([0, 0]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([19, 19]));
    let numbers = json["grid_numbers"].as_array().unwrap();
    assert_eq!(numbers.first().unwrap(), 1);
    assert_eq!(numbers.last().unwrap(), 400);
    assert!(json["elapsed_ms"].as_f64().unwrap() >= 0.0);
}

#[test]
fn plan_json_reports_cost_beside_length_on_terrain() {
    let plan = |extra: &[&str]| {
        let mut args = vec!["plan", "maps/terrain-swamp-20x20.json", "--json"];
        args.extend_from_slice(extra);
        let output = diaco(&args);
        assert!(output.status.success(), "{output:?}");
        stdout_json(&output)
    };
    // From the start the cheapest path walks round the swamp on floor: cost = length.
    let round = plan(&[]);
    let (length, cost) = (
        round["length"].as_f64().unwrap(),
        round["cost"].as_f64().unwrap(),
    );
    assert_eq!(cost, length);
    assert!(length > 17.5, "the shortest way is 17.41 long; {length}");
    // From the middle of the swamp every path pays for the swamp cells it leaves by.
    let out = plan(&["--start", "9,9"]);
    let (length, cost) = (
        out["length"].as_f64().unwrap(),
        out["cost"].as_f64().unwrap(),
    );
    assert!(cost > 4.0 * length / 2.0, "length {length}, cost {cost}");
    assert_eq!(out["length_m"].as_f64().unwrap(), length);
}

#[test]
fn start_and_goal_flags_override_the_map() {
    let output = diaco(&[
        "plan",
        "maps/movingai/empty-8-8.map",
        "--start",
        "0,0",
        "--goal",
        "7,3",
        "--json",
    ]);
    assert!(output.status.success(), "{output:?}");
    let json = stdout_json(&output);
    assert!((json["length"].as_f64().unwrap() - (4.0 + 3.0 * 2f64.sqrt())).abs() < 1e-9);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("stores no start"), "{stderr}");
}

#[test]
fn no_path_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("walled.map");
    std::fs::write(&map, "type octile\nheight 3\nwidth 3\nmap\n.@.\n.@.\n.@.\n").unwrap();
    let output = diaco(&[
        "plan",
        map.to_str().unwrap(),
        "--start",
        "0,0",
        "--goal",
        "2,0",
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(3), "{output:?}");
    assert_eq!(stdout_json(&output)["found"], false);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("no path"), "{stderr}");
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(diaco(&["plan"]).status.code(), Some(2));
    assert_eq!(
        diaco(&["plan", "maps/liu2017-20x20.json", "--start", "x"])
            .status
            .code(),
        Some(2)
    );
    let on_obstacle = diaco(&["plan", "maps/liu2017-20x20.json", "--goal", "16,1"]);
    assert_eq!(on_obstacle.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&on_obstacle.stderr);
    assert!(
        stderr.contains("--goal") && stderr.contains("obstacle"),
        "{stderr}"
    );
    assert_eq!(diaco(&["no-such-command"]).status.code(), Some(2));
    assert!(diaco(&["--help"]).status.success());
}

#[test]
fn plan_help_lists_every_switch_from_the_switch_table() {
    let output = diaco(&["plan", "--help"]);
    assert!(output.status.success());
    let help = String::from_utf8_lossy(&output.stdout);
    for switch in diaco::plan::params::Switch::ALL {
        assert!(
            help.contains(switch.name()),
            "{} missing in\n{help}",
            switch.name()
        );
    }
    assert!(
        help.contains(&diaco::plan::params::diaco_plus_help()),
        "{help}"
    );
}

#[test]
fn plan_exports_csv_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let json = dir.path().join("p.json");
    for out in [&csv, &json] {
        let output = diaco(&[
            "plan",
            "maps/pillars-20x20.json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(output.status.success(), "{output:?}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("step,col,row,grid_number,x_m,y_m"));
    assert_eq!(lines.next(), Some("0,0,0,1,0.5,19.5"));
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(file["format"], "diaco-path");
    assert_eq!(file["map"], "pillars-20x20");
    assert_eq!(
        file["cells"].as_array().unwrap().len(),
        text.lines().count() - 1
    );
    assert!(file["waypoints"].as_array().unwrap().len() >= 2);
    let bad = diaco(&["plan", "maps/pillars-20x20.json", "--out", "p.txt"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn scen_reproduces_every_optimum() {
    for (map, scen, count) in [
        (
            "maps/movingai/arena.map",
            "maps/movingai/arena.map.scen",
            160,
        ),
        (
            "maps/movingai/random-32-32-10.map",
            "maps/movingai/random-32-32-10-random-1.scen",
            461,
        ),
    ] {
        let output = diaco(&["scen", map, scen, "--json"]);
        assert!(output.status.success(), "{output:?}");
        let json = stdout_json(&output);
        assert_eq!(json["scenarios"], count);
        assert_eq!(json["mismatched"], 0);
        assert!(json["max_abs_error"].as_f64().unwrap() < 1e-4);
        // The warning about guessed endpoints would be noise here: scenarios bring their own.
        assert!(
            output.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let limited = diaco(&[
        "scen",
        "maps/movingai/arena.map",
        "maps/movingai/arena.map.scen",
        "--limit",
        "10",
        "--json",
    ]);
    assert_eq!(stdout_json(&limited)["scenarios"], 10);
}

#[test]
fn scen_with_a_wrong_optimum_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let scen = dir.path().join("wrong.scen");
    std::fs::write(&scen, "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\t2\n").unwrap();
    let output = diaco(&[
        "scen",
        "maps/movingai/arena.map",
        scen.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert_eq!(stdout_json(&output)["mismatched"], 1);
}

#[test]
fn movingai_to_json_and_back_keeps_every_cell() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("arena.json");
    let back = dir.path().join("arena.map");
    let output = diaco(&["convert", "maps/movingai/arena.map", json.to_str().unwrap()]);
    assert!(output.status.success(), "{output:?}");
    let output = diaco(&["convert", json.to_str().unwrap(), back.to_str().unwrap()]);
    assert!(output.status.success(), "{output:?}");
    let options = diaco::map::formats::LoadOptions::default();
    let original =
        diaco::map::formats::load_map(&repo("maps/movingai/arena.map"), &options).unwrap();
    let round_trip = diaco::map::formats::load_map(&back, &options).unwrap();
    assert_eq!(original.map.obstacle_mask(), round_trip.map.obstacle_mask());
    assert_eq!(original.map.width(), round_trip.map.width());
    let refused = diaco(&["convert", "maps/movingai/arena.map", "out.png"]);
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn ros_map_converts_with_resolution_and_origin() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("testmap.json");
    let output = diaco(&[
        "convert",
        "tests/data/ros/testmap.yaml",
        json.to_str().unwrap(),
        "--start",
        "0,9",
        "--goal",
        "9,9",
    ]);
    assert!(output.status.success(), "{output:?}");
    let map =
        diaco::map::formats::diaco_json::parse(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(map.cell_size_m(), 0.1);
    assert_eq!(map.origin_m(), Some([2.0, 3.0, 1.0]));
    assert_eq!(map.start(), diaco::map::Cell::new(0, 9));
}

#[test]
fn every_malformed_file_is_refused_cleanly() {
    let bad_dir = repo("tests/data/bad");
    let manifest = std::fs::read_to_string(bad_dir.join("MANIFEST.tsv")).unwrap();
    let mut listed = vec!["MANIFEST.tsv".to_owned()];
    let mut checked = 0;
    for line in manifest.lines().filter(|l| !l.starts_with('#')) {
        let fields: Vec<&str> = line.split('\t').collect();
        let [kind, file, expected] = fields[..] else {
            panic!("manifest line {line:?} needs 3 tab-separated fields");
        };
        listed.push(file.to_owned());
        let path = format!("tests/data/bad/{file}");
        let output = match kind {
            "aux" => continue,
            "map" => diaco(&["plan", &path, "--json"]),
            "gait" => diaco(&["simulate", "--gait", &path, "--json"]),
            "robot" => diaco(&["robot", "--robot", &path]),
            _ => {
                let map = kind
                    .strip_prefix("scen:")
                    .expect("kind is map, gait, robot, aux or scen:MAP");
                diaco(&["scen", map, &path, "--json"])
            }
        };
        checked += 1;
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{file}: {stderr}");
        assert!(!stderr.contains("panicked"), "{file}: {stderr}");
        let error_line = stderr
            .lines()
            .find(|l| l.starts_with("error: "))
            .unwrap_or_else(|| panic!("{file}: no error line in {stderr:?}"));
        assert!(
            error_line.contains(file),
            "{file}: the message must name the file: {error_line}"
        );
        assert!(
            error_line.contains(expected),
            "{file}: expected {expected:?} in {error_line}"
        );
        assert!(
            output.stdout.is_empty(),
            "{file}: nothing on stdout on failure"
        );
    }
    assert!(
        checked >= 25,
        "the corpus must hold at least 25 bad files, has {checked}"
    );
    let mut present: Vec<String> = std::fs::read_dir(&bad_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    listed.sort();
    assert_eq!(
        present, listed,
        "every file in tests/data/bad must be in MANIFEST.tsv"
    );
}

/// Every `.rs` file under `src/`, as a path relative to `src/`.
fn source_files(dir: &std::path::Path, root: &std::path::Path, out: &mut Vec<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            source_files(&path, root, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let relative = path.strip_prefix(root).unwrap();
            out.push(relative.to_string_lossy().replace('\\', "/"));
        }
    }
}

/// Whether `doc` names `name` as a word of its own: not the tail of a longer name
/// (`plant.rs` does not name `ant.rs`).
fn mentions(doc: &str, name: &str) -> bool {
    doc.match_indices(name).any(|(at, _)| {
        doc[..at]
            .chars()
            .next_back()
            .is_none_or(|before| !(before.is_alphanumeric() || before == '_'))
    })
}

#[test]
fn architecture_names_every_source_file_and_no_file_that_is_gone() {
    let doc = std::fs::read_to_string(repo("ARCHITECTURE.md")).unwrap();
    let src = repo("src");
    let mut files = Vec::new();
    source_files(&src, &src, &mut files);
    assert!(files.len() > 100, "{}", files.len());
    let named = |file: &str| {
        let (folder, name) = file.rsplit_once('/').unwrap_or(("", file));
        let folder_name = folder.rsplit('/').next().unwrap_or(folder);
        // A folder's `mod.rs` is named with the folder (`colony/`, `ros2/`); any other file by
        // its name, as `ant.rs` in its folder's row or `plan/colony/ant.rs` in the text.
        if name == "mod.rs" {
            mentions(&doc, &format!("{folder_name}/"))
        } else {
            mentions(&doc, name)
        }
    };
    let missing: Vec<&String> = files.iter().filter(|file| !named(file)).collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md does not name {missing:?}"
    );
    // Every file name the page gives in backticks is a file of src/ (or of the repository).
    let names: std::collections::BTreeSet<String> = files
        .iter()
        .map(|file| file.rsplit('/').next().unwrap().to_owned())
        .collect();
    let stale: Vec<&str> = doc
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|quoted| quoted.ends_with(".rs") && !quoted.contains([' ', '<']))
        .filter(|quoted| {
            let name = quoted.rsplit('/').next().unwrap_or(quoted);
            !names.contains(name) && !repo(quoted).exists()
        })
        .collect();
    assert!(
        stale.is_empty(),
        "ARCHITECTURE.md names files that are gone: {stale:?}"
    );
}
