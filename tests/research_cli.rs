//! What a researcher uses through the command line (issue 28): every configuration name in
//! `plan --algo`, four-neighbour moves, the peers' variants as switches, `scen` with a colony,
//! and `diaco bench` over MovingAI files — resumable, sharded and merged to the same table.
#![expect(
    clippy::expect_used,
    reason = "a test whose binary cannot run or whose output does not parse must fail loudly"
)]

use std::path::Path;
use std::process::Output;

mod common;
use common::{diaco, json_of, success_stdout};

const LIU: &str = "maps/liu2017-20x20.json";

/// The text a run that succeeded printed.
fn stdout_of(output: &Output) -> String {
    String::from_utf8_lossy(success_stdout(output)).into_owned()
}

#[test]
fn plan_takes_every_configuration_name_and_names_the_run_the_same_way() {
    for name in [
        "diaco+-no-geodesic",
        "diaco-no-diffusion",
        "aco+edge-pheromone",
        "aco+loop-erase",
        "diaco+local-update",
        "aco (aco_heuristic=goal)",
    ] {
        let run = json_of(&diaco(&[
            "plan", LIU, "--algo", name, "--ants", "20", "--iters", "10", "--json",
        ]));
        assert_eq!(run["algorithm"], name);
        assert_eq!(run["found"], true, "{name}");
    }
    let output = diaco(&["plan", LIU, "--algo", "diaco+-no-warp"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("diaco+-no-warp"));
}

#[test]
fn four_neighbour_moves_reach_the_four_neighbour_optimum_on_liu_2017() {
    let astar = json_of(&diaco(&["plan", LIU, "--moves", "4", "--json"]));
    assert_eq!(astar["length"], 38.0);
    let cells = astar["path"].as_array().expect("a path");
    for pair in cells.windows(2) {
        let step = |i: usize| {
            pair[i].as_array().expect("a cell")[0].as_i64().unwrap_or(0)
                + 1000 * pair[i].as_array().expect("a cell")[1].as_i64().unwrap_or(0)
        };
        let difference = (step(0) - step(1)).abs();
        assert!(difference == 1 || difference == 1000, "a diagonal step");
    }
    let aco = json_of(&diaco(&[
        "plan", LIU, "--algo", "aco", "--moves", "4", "--json",
    ]));
    assert_eq!(aco["optimal_length"], 38.0);
    assert_eq!(aco["length"], 38.0);
    assert_eq!(aco["optimal"], true);
    assert_eq!(aco["parameters"]["moves"], 4);
    // The default move rule leaves the field out, so files stay as they were.
    let eight = json_of(&diaco(&[
        "plan", LIU, "--algo", "aco", "--ants", "20", "--iters", "10", "--json",
    ]));
    assert!(eight["parameters"].get("moves").is_none());
    assert!(eight["parameters"]["switches"].get("loop_erase").is_none());
    let refused = diaco(&["plan", LIU, "--moves", "6"]);
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn scen_runs_a_colony_through_the_planning_api() {
    let output = diaco(&[
        "scen",
        "maps/movingai/arena.map",
        "maps/movingai/arena.map.scen",
        "--algo",
        "diaco+",
        "--limit",
        "5",
        "--json",
    ]);
    // The first scenarios of arena are short: diaco+ finds every optimum.
    let report = json_of(&output);
    assert_eq!(report["algorithm"], "diaco+");
    assert_eq!(report["scenarios"], 5);
    assert_eq!(report["mismatched"], 0);
}

/// A bench over arena's first two buckets, two scenarios each, A* and two colonies.
fn bench(dir: &Path, out: &str, extra: &[&str]) -> String {
    let out = dir.join(out);
    let mut args = vec![
        "bench",
        "maps/movingai/arena.map.scen",
        "--algos",
        "astar,aco,diaco+",
        "--seeds",
        "2",
        "--buckets",
        "0-1",
        "--per-bucket",
        "2",
        "--ants",
        "10",
        "--iters",
        "10",
        "--no-time",
        "--jobs",
        "2",
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    stdout_of(&diaco(&args))
}

#[test]
fn bench_resumes_shards_and_merges_to_the_same_table() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let plot = dir.path().join("plot.png");
    let csv = dir.path().join("summary.csv");
    let whole = bench(
        dir.path(),
        "all.jsonl",
        &[
            "--plot",
            plot.to_str().expect("a UTF-8 path"),
            "--csv",
            csv.to_str().expect("a UTF-8 path"),
        ],
    );
    // 4 scenarios × (A* once + 2 colonies × 2 seeds).
    let lines = std::fs::read_to_string(dir.path().join("all.jsonl")).expect("the results");
    assert_eq!(lines.lines().count(), 4 * 5);
    assert!(
        whole.contains("| arena.map | all | astar | 4 | 100.0 | 100.0 | 0.000 | 0.000 |"),
        "{whole}"
    );
    assert!(whole.contains("| diaco+ |") && whole.contains("| aco |"));
    let picture = image::open(&plot).expect("a PNG plot");
    assert!(picture.width() > 100 && picture.height() > 100);
    let per_bucket = std::fs::read_to_string(&csv).expect("the CSV");
    assert!(
        per_bucket
            .lines()
            .any(|l| l.starts_with("arena.map,1,diaco+,4,")),
        "{per_bucket}"
    );
    // A rerun finds every run done and gives the same table.
    assert_eq!(bench(dir.path(), "all.jsonl", &[]), whole);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("all.jsonl")).expect("the results"),
        lines,
        "nothing is run twice"
    );
    // A run cut off in the middle of its line is dropped and run again.
    let cut = &lines[..lines.len() - 10];
    std::fs::write(dir.path().join("cut.jsonl"), cut).expect("write");
    assert_eq!(bench(dir.path(), "cut.jsonl", &[]), whole);
    // Two shards, merged, give the same table.
    let first = bench(dir.path(), "one.jsonl", &["--shard", "1/2"]);
    let second = bench(dir.path(), "two.jsonl", &["--shard", "2/2"]);
    assert_ne!(first, whole);
    assert_ne!(second, whole);
    let merged = stdout_of(&diaco(&[
        "bench",
        "--merge",
        dir.path().join("one.jsonl").to_str().expect("a UTF-8 path"),
        dir.path().join("two.jsonl").to_str().expect("a UTF-8 path"),
        "--algos",
        "astar,aco,diaco+",
        "--no-time",
    ]));
    assert_eq!(merged, whole);
}

#[test]
fn bench_refuses_what_it_cannot_run() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("r.jsonl");
    let out = out.to_str().expect("a UTF-8 path");
    for (args, words) in [
        (
            vec![
                "bench",
                "maps/movingai",
                "--out",
                out,
                "--algos",
                "dijkstra",
            ],
            "dijkstra",
        ),
        (
            vec!["bench", "maps/movingai", "--out", out, "--shard", "3/2"],
            "K/N",
        ),
        (vec!["bench", "maps/movingai"], "--out"),
        (
            vec!["bench", "maps/liu2017-20x20.json", "--out", out],
            "not a folder or a .scen",
        ),
    ] {
        let output = diaco(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(words), "{args:?}: {stderr}");
    }
    std::fs::write(dir.path().join("bad.jsonl"), "{\"scen\": 1}\n{}\n").expect("write");
    let output = diaco(&[
        "bench",
        "--merge",
        dir.path().join("bad.jsonl").to_str().expect("a UTF-8 path"),
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("bad.jsonl:1"));
}
