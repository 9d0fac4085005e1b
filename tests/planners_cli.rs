//! The ant colony planners through the command line: `plan --algo aco|diaco|diaco+`,
//! `compare`, their exit codes, and that a saved run re-runs to the same result.
#![expect(
    clippy::expect_used,
    reason = "a test whose binary cannot run or whose output does not parse must fail loudly"
)]

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{diaco, json_of};

use serde_json::Value;

fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

const LIU: &str = "maps/liu2017-20x20.json";

/// A 5 × 3 map whose goal is walled off.
fn walled_map(dir: &Path) -> PathBuf {
    let path = dir.join("walled.json");
    let text = r#"{"format":"diaco-map","version":1,"name":"walled","width":5,"height":3,
        "cell_size_m":1.0,"start":[0,1],"goal":[4,1],"rows":["...@.","...@.","...@."]}"#;
    std::fs::write(&path, text).expect("write the test map");
    path
}

/// The name `plan` gives a short classic-ACO run on Liu 2017 with the `--set` settings given.
fn aco_run_name(settings: &[&str]) -> Value {
    let mut args = vec!["plan", LIU, "--algo", "aco", "--ants", "4", "--iters", "3"];
    for setting in settings {
        args.extend(["--set", setting]);
    }
    args.push("--json");
    json_of(&diaco(&args))["algorithm"].clone()
}

#[test]
fn a_run_is_named_by_its_switches_not_by_the_preset_it_started_from() {
    assert_eq!(aco_run_name(&["switches.backtrack=true"]), "aco+backtrack");
    assert_eq!(
        aco_run_name(&["aco_heuristic=goal", "switches.backtrack=true"]),
        "aco+backtrack (aco_heuristic=goal)",
        "the MATLAB-style baseline says its heuristic"
    );
    let output = diaco(&[
        "compare",
        LIU,
        "--seeds",
        "1",
        "--algos",
        "aco,diaco-no-init",
        "--ants",
        "4",
        "--iters",
        "3",
        "--set",
        "switches.init=true",
        "--json",
    ]);
    let value = json_of(&output);
    assert_eq!(value["order"], serde_json::json!(["aco+init", "diaco"]));
}

#[test]
fn plan_diaco_json_reports_convergence_and_history() {
    let output = diaco(&[
        "plan", LIU, "--algo", "diaco", "--ants", "8", "--iters", "6", "--seed", "3", "--json",
    ]);
    let value = json_of(&output);
    assert_eq!(value["algorithm"], "diaco");
    assert_eq!(value["seed"], 3);
    assert_eq!(value["ants"], 8);
    assert_eq!(value["iterations"], 6);
    let optimum = value["optimal_length"].as_f64().expect("A* optimum");
    assert!((optimum - 30.384776).abs() < 1e-5);
    for field in [
        "first_best_iter",
        "stable_iter",
        "optimal",
        "length",
        "path",
    ] {
        assert!(value.get(field).is_some(), "missing {field}");
    }
    let history = value["history"].as_array().expect("history array");
    assert_eq!(history.len(), 6);
    for (index, record) in history.iter().enumerate() {
        assert_eq!(record["iteration"], index + 1);
        for field in ["best", "mean", "worst", "successes", "best_so_far"] {
            assert!(record.get(field).is_some(), "missing history {field}");
        }
    }
    if value["found"] == true {
        let length = value["length"].as_f64().expect("length");
        assert!(length >= optimum - 1e-9);
        assert_eq!(value["optimal"], (length - optimum).abs() < 1e-6);
    }
}

#[test]
fn plan_is_deterministic_and_switches_none_is_aco() {
    let run = |algo: &str, extra: &[&str]| {
        let mut args = vec![
            "plan", LIU, "--algo", algo, "--ants", "6", "--iters", "5", "--json",
        ];
        args.extend_from_slice(extra);
        // ACO may find no path in so short a run (exit 4); its JSON is printed either way.
        let output = diaco(&args);
        assert!(
            matches!(output.status.code(), Some(0 | 4)),
            "{}",
            stderr_of(&output)
        );
        let mut value: Value = serde_json::from_slice(&output.stdout).expect("one JSON object");
        value["elapsed_ms"] = Value::Null;
        value["algorithm"] = Value::Null;
        value
    };
    let aco = run("aco", &[]);
    assert_eq!(aco, run("aco", &[]));
    assert_eq!(aco, run("diaco", &["--switches", "none"]));
}

#[test]
fn compare_json_has_every_statistic() {
    let output = diaco(&[
        "compare",
        LIU,
        "--seeds",
        "2",
        "--ants",
        "5",
        "--iters",
        "5",
        "--algos",
        "aco,diaco,diaco+,diaco-no-diffusion",
        "--json",
    ]);
    let value = json_of(&output);
    assert_eq!(value["map"], "liu2017-20x20");
    assert!(value["optimal_length"].as_f64().is_some());
    let algorithms = value["algorithms"].as_object().expect("algorithms object");
    assert_eq!(algorithms.len(), 4);
    for (name, stats) in algorithms {
        assert_eq!(stats["runs"], 2, "{name}");
        for field in ["success_rate", "optimal_rate"] {
            assert!(stats[field].as_f64().is_some(), "{name} {field}");
        }
        for field in ["first_best_iter", "stable_iter"] {
            for part in ["median", "mean", "p90", "ci95"] {
                assert!(
                    stats[field][part].as_f64().is_some(),
                    "{name} {field}.{part}"
                );
            }
        }
        assert!(stats["elapsed_ms"]["median"].as_f64().is_some());
        assert!(stats["gap_pct"].get("mean").is_some());
        assert!(stats["best_length"].get("std").is_some() || stats["best_length"].is_null());
    }
}

#[test]
fn compare_gives_the_same_numbers_on_any_thread_count() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let run = |jobs: &str| {
        let csv = dir.path().join(format!("runs-{jobs}.csv"));
        let csv_arg = csv.to_string_lossy().into_owned();
        let mut value = json_of(&diaco(&[
            "compare",
            LIU,
            "--seeds",
            "3",
            "--ants",
            "4",
            "--iters",
            "4",
            "--jobs",
            jobs,
            "--algos",
            "diaco,aco",
            "--json",
            "--csv",
            &csv_arg,
        ]));
        let text = std::fs::read_to_string(&csv).expect("csv written");
        assert!(text.starts_with("algorithm,seed,success,best_length"));
        assert_eq!(text.lines().count(), 1 + 2 * 3);
        for key in ["threads", "wall_ms"] {
            value[key] = Value::Null;
        }
        for stats in value["algorithms"]
            .as_object_mut()
            .expect("algorithms")
            .values_mut()
        {
            stats["elapsed_ms"] = Value::Null;
        }
        value
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn bad_settings_exit_2_with_a_clear_reason() {
    let cases: [(&[&str], &str); 8] = [
        (&["plan", LIU, "--algo", "diaco", "--set", "warp=1"], "warp"),
        (&["plan", LIU, "--algo", "diaco", "--set", "rho=5"], "rho"),
        (&["plan", LIU, "--algo", "aco", "--set", "beta=abc"], "beta"),
        (
            &["plan", LIU, "--algo", "aco", "--set", "beta"],
            "NAME=VALUE",
        ),
        (
            &["plan", LIU, "--algo", "diaco", "--switches", "init,warp"],
            "warp",
        ),
        (&["plan", LIU, "--algo", "diaco", "--ants", "0"], "ants"),
        (&["plan", LIU, "--ants", "5"], "--ants"),
        (
            &[
                "compare",
                LIU,
                "--algos",
                "aco,diaco-no-magic",
                "--seeds",
                "1",
            ],
            "diaco-no-magic",
        ),
    ];
    for (args, needle) in cases {
        let output = diaco(args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = stderr_of(&output);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn no_path_exits_3() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let map = walled_map(dir.path());
    let map = map.to_string_lossy().into_owned();
    let plan = diaco(&[
        "plan", &map, "--algo", "diaco", "--ants", "3", "--iters", "2",
    ]);
    assert_eq!(plan.status.code(), Some(3), "{}", stderr_of(&plan));
    let compare = diaco(&[
        "compare", &map, "--seeds", "1", "--ants", "3", "--iters", "2",
    ]);
    assert_eq!(compare.status.code(), Some(3), "{}", stderr_of(&compare));
}

/// On the corridors map every discarding ant dies in a pocket although A* finds a path: exit
/// 4 with the SPEC's message (not "no path", exit 3), the JSON still printed, and `compare`
/// counts such runs as failures; `diaco+` finds the optimum there.
#[test]
fn no_ant_arriving_exits_4_and_says_a_path_exists() {
    let corridors = "maps/corridors-20x20.json";
    let plan = diaco(&[
        "plan", corridors, "--algo", "diaco", "--ants", "5", "--iters", "3", "--json",
    ]);
    assert_eq!(plan.status.code(), Some(4), "{}", stderr_of(&plan));
    let stderr = stderr_of(&plan);
    assert!(
        stderr.contains(
            "error: maps/corridors-20x20.json: no ant reached the goal in 3 iterations \
             (A* finds a path of length 83.727922)"
        ),
        "{stderr}"
    );
    assert!(stderr.contains("hint: "), "{stderr}");
    let value: Value = serde_json::from_slice(&plan.stdout).expect("one JSON object");
    assert_eq!(value["found"], Value::Bool(false));
    let compare = json_of(&diaco(&[
        "compare",
        corridors,
        "--seeds",
        "2",
        "--ants",
        "5",
        "--iters",
        "3",
        "--algos",
        "diaco,diaco+",
        "--json",
    ]));
    assert_eq!(compare["algorithms"]["diaco"]["success_rate"], 0.0);
    assert_eq!(compare["algorithms"]["diaco+"]["optimal_rate"], 1.0);
}

#[test]
fn a_saved_run_reruns_to_the_same_result() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let saved = dir.path().join("run.json");
    let saved_arg = saved.to_string_lossy().into_owned();
    let first = json_of(&diaco(&[
        "plan",
        LIU,
        "--algo",
        "diaco+",
        "--ants",
        "6",
        "--iters",
        "5",
        "--seed",
        "9",
        "--set",
        "gamma=0.5",
        "--save-run",
        &saved_arg,
        "--json",
    ]));
    let text = std::fs::read_to_string(&saved).expect("run file written");
    let file: Value = serde_json::from_str(&text).expect("run file is JSON");
    assert_eq!(file["format"], "diaco-run");
    assert_eq!(file["version"], 1);
    assert_eq!(file["parameters"]["gamma"], 0.5);
    let again = json_of(&diaco(&["plan", &saved_arg, "--json"]));
    assert_eq!(again["reproduced"], true);
    for field in [
        "algorithm",
        "seed",
        "length",
        "path",
        "history",
        "first_best_iter",
    ] {
        assert_eq!(again[field], first[field], "{field}");
    }
    let refused = diaco(&["plan", &saved_arg, "--seed", "2"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(stderr_of(&refused).contains("--seed"));
    let newer = dir.path().join("newer.json");
    std::fs::write(&newer, text.replacen("\"version\": 1", "\"version\": 9", 1))
        .expect("write the newer run file");
    let refused = diaco(&["plan", &newer.to_string_lossy()]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(stderr_of(&refused).contains("unsupported version 9"));
}
