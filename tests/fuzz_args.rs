//! The command-line half of the CI fuzz smoke (issue 26): a seeded set of argument mutations
//! per subcommand. Each subcommand has one or more small, quick baselines, and each mutation
//! puts one extreme value (0, −1, 2^32, 2^63 − 1, NaN, 1e308, huge strings) into one of its
//! flags, `--set` parameters or positional arguments. Every run has [`TIME_LIMIT`] of wall time
//! and [`MEMORY_LIMIT_KB`] of data memory (`ulimit -d`: an allocation beyond it fails, and
//! the program aborts); the test fails on a panic, a signal, a run over its time, or any exit
//! code but 0, 2, 3 and 4 (and 5, "the walk failed", for `simulate`). The file readers have
//! their own half in `tests/fuzz_smoke.rs`.
//!
//! `DIACO_FUZZ_ARGS_SEED` picks another set, `DIACO_FUZZ_ARGS_PER_BASELINE` its size (`all`:
//! every mutation of every baseline).
//!
//! Unix only: the limits come from `sh`'s `ulimit`, the peak memory from Linux's `/proc`.

#![cfg(unix)]

mod common;

use common::Mix;

use std::os::unix::process::ExitStatusExt as _;
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use common::repo;

/// The longest a mutated run may take.
const TIME_LIMIT: Duration = Duration::from_secs(5);
/// The data memory (heap and private mappings) a run may have, KiB: 1 GiB.
const MEMORY_LIMIT_KB: u64 = 1024 * 1024;
/// Mutations drawn per baseline unless `DIACO_FUZZ_ARGS_PER_BASELINE` says otherwise.
const PER_BASELINE: usize = 48;
/// The set CI draws.
const SEED: u64 = 0xA26;

/// A subcommand's baseline: its arguments (flags as `--flag=value`, so that a mutated value
/// starting with `-` stays a value) and where a mutation puts its value. A slot is an argument
/// with `{}` for the value: it replaces the baseline's argument of the same key (the text
/// before the last `=`, or `#N` for the N-th positional argument) or is added.
struct Baseline {
    args: &'static [&'static str],
    slots: &'static [&'static str],
}

const LIU: &str = "maps/liu2017-20x20.json";

/// Every subcommand but `gui` (it opens a window), each with quick baselines.
const BASELINES: &[Baseline] = &[
    Baseline {
        args: &[
            "plan",
            LIU,
            "--algo=diaco",
            "--ants=5",
            "--iters=10",
            "--seed=1",
        ],
        slots: &[
            "#1:{}",
            "--ants={}",
            "--iters={}",
            "--seed={}",
            "--start={},0",
            "--goal=19,{}",
            "--switches={}",
            "--set=beta={}",
            "--set=patience={}",
            "--set=step_factor={}",
            "--set=r_max={}",
            "--out={}",
        ],
    },
    Baseline {
        args: &["plan", "maps/terrain-swamp-20x20.json", "--out=path.json"],
        slots: &[
            "--threshold={}",
            "--start=0,{}",
            "--footprint={}",
            "--out={}",
        ],
    },
    Baseline {
        args: &[
            "scen",
            "maps/movingai/arena.map",
            "maps/movingai/arena.map.scen",
            "--limit=5",
        ],
        slots: &["--limit={}", "#1:{}", "#2:{}", "--threshold={}"],
    },
    Baseline {
        args: &["convert", LIU, "out.map"],
        slots: &[
            "--cell-size={}",
            "--name={}",
            "#2:{}",
            "--start={},0",
            "--goal=0,{}",
        ],
    },
    Baseline {
        args: &[
            "generate",
            "maze",
            "maze.json",
            "--size=16x16",
            "--corridor=2",
            "--seed=1",
        ],
        slots: &[
            "--size={}x16",
            "--size=16x{}",
            "--corridor={}",
            "--seed={}",
            "#2:{}",
        ],
    },
    Baseline {
        args: &[
            "generate",
            "random",
            "random.map",
            "--size=16x16",
            "--density=0.2",
        ],
        slots: &["--density={}", "--size={}x{}", "--seed={}"],
    },
    Baseline {
        args: &[
            "compare",
            LIU,
            "--seeds=2",
            "--ants=5",
            "--iters=10",
            "--jobs=2",
        ],
        slots: &[
            "--seeds={}",
            "--ants={}",
            "--iters={}",
            "--jobs={}",
            "--algos={}",
            "--set=beta={}",
            "--set=patience={}",
            "--csv={}",
        ],
    },
    Baseline {
        args: &["gait", "--preset=steering", "--out=gait.csv"],
        slots: &[
            "--set=turn_deg={}",
            "--set=swing_s={}",
            "--set=stance_s={}",
            "--set=rate_hz={}",
            "--set=stride_m={}",
            "--set=max_turn_deg={}",
            "--set=step_height_m={}",
            "--out={}",
            "--json-out={}",
        ],
    },
    Baseline {
        args: &[
            "gait",
            "--map=maps/movingai/2x1.map",
            "--algo=astar",
            "--out=gait.csv",
        ],
        slots: &[
            "--seed={}",
            "--start={},0",
            "--algo={}",
            "--footprint={}",
            "--set=clearance_m={}",
            "--robot={}",
        ],
    },
    Baseline {
        args: &["robot", "--urdf=robot.urdf"],
        slots: &["--robot={}", "--urdf={}"],
    },
    Baseline {
        args: &["robot", "--robot=go1", "--urdf=go1.urdf"],
        slots: &["--robot={}", "--robot-config={}"],
    },
    Baseline {
        // A coarse step, so that even the whole 20 s plan (`duration_s=0`) is quick.
        args: &[
            "simulate",
            "--preset=steering",
            "--set=duration_s=0.2",
            "--set=step_s=0.01",
            "--set=record_hz=50",
        ],
        slots: &[
            "--set=duration_s={}",
            "--set=step_s={}",
            "--set=record_hz={}",
            "--set=substeps={}",
            "--set=solver_iterations={}",
            "--set=kp={}",
            "--set=kd={}",
            "--set=friction={}",
            "--set=feedback_gain={}",
            "--set=turn_deg={}",
            "--out={}",
        ],
    },
    Baseline {
        args: &[
            "render",
            "--map=maps/movingai/2x1.map",
            "--size=32x32",
            "--out=frame.png",
        ],
        slots: &[
            "--time={}",
            "--size={}x32",
            "--size=32x{}",
            "--camera=orbit:{},40",
            "--camera=orbit:-65,40,{}",
            "--seed={}",
        ],
    },
    Baseline {
        args: &[
            "render",
            "--map=maps/movingai/2x1.map",
            "--size=16x16",
            "--frames=0:0.2:0.1",
            "--out-dir=frames",
        ],
        slots: &["--frames=0:{}:0.1", "--frames=0:1:{}", "--frames={}:1:0.5"],
    },
    Baseline {
        args: &[
            "render-map",
            "maps/terrain-swamp-20x20.json",
            "--run=tests/data/fuzz/terrain-swamp-run.json",
            "--size=32x32",
            "--out=map.png",
        ],
        slots: &[
            "--iter={}",
            "--size={}x32",
            "--layers={}",
            "--threshold={}",
            "--out={}",
        ],
    },
    Baseline {
        args: &[
            "bench",
            "maps/movingai/arena.map.scen",
            "--out=results.jsonl",
            "--algos=aco,astar",
            "--seeds=1",
            "--per-bucket=1",
            "--buckets=0-1",
            "--ants=2",
            "--iters=2",
        ],
        slots: &[
            "#1:{}",
            "--seeds={}",
            "--per-bucket={}",
            "--buckets={}",
            "--shard={}/2",
            "--out={}",
            "--ants={}",
            "--moves={}",
        ],
    },
];

/// The values a mutation puts in a slot.
fn values() -> Vec<String> {
    let mut values: Vec<String> = [
        "0",
        "-1",
        "4294967296",
        "9223372036854775807",
        "NaN",
        "1e308",
    ]
    .map(str::to_owned)
    .into();
    // Huge strings: twice one (a slot may take the value twice) stays below Linux's 128 KiB
    // limit on one argument.
    values.push("9".repeat(60_000));
    values.push("x".repeat(60_000));
    values
}

/// The key of an argument: `#N` for the N-th positional one, else the text before the last
/// `=` (`--ants`, `--set=beta`).
fn key(arg: &str, positional: usize) -> String {
    match arg.strip_prefix("--") {
        Some(_) => arg.rsplit_once('=').map_or(arg, |(key, _)| key).to_owned(),
        None => format!("#{positional}"),
    }
}

/// The baseline's arguments with `value` in `slot`.
fn mutated(baseline: &Baseline, slot: &str, value: &str) -> Vec<String> {
    let (slot_key, arg) = match slot.strip_prefix('#') {
        Some(rest) => {
            let (index, arg) = rest.split_once(':').unwrap_or((rest, "{}"));
            (format!("#{index}"), arg.replace("{}", value))
        }
        None => (key(slot, 0), slot.replace("{}", value)),
    };
    let mut args = Vec::new();
    let mut replaced = false;
    let mut positional = 0;
    for &given in baseline.args {
        let given_key = key(given, positional);
        if !given.starts_with("--") {
            positional += 1;
        }
        if given_key == slot_key && !replaced {
            args.push(arg.clone());
            replaced = true;
        } else {
            args.push(given.to_owned());
        }
    }
    if !replaced {
        args.push(arg);
    }
    args
}

/// One run's outcome.
struct Outcome {
    status: Option<ExitStatus>,
    wall: Duration,
    peak_kb: u64,
    stderr: String,
}

/// The peak resident memory of a running process, KiB (`VmHWM`), or 0 once it is gone.
fn peak_kb(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|status| {
            status
                .lines()
                .find_map(|line| line.strip_prefix("VmHWM:"))
                .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
        })
        .unwrap_or(0)
}

/// Runs the binary with `args` in `dir` under the limits, watching its time and memory.
fn run_limited(args: &[String], dir: &Path) -> Outcome {
    let started = Instant::now();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -d {MEMORY_LIMIT_KB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_diaco"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("sh does not run: {e}"));
    let mut stderr = child
        .stderr
        .take()
        .unwrap_or_else(|| panic!("stderr is piped"));
    let reader = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = std::io::Read::read_to_end(&mut stderr, &mut text);
        String::from_utf8_lossy(&text).into_owned()
    });
    let mut peak = 0;
    let status = loop {
        peak = peak.max(peak_kb(child.id()));
        match child
            .try_wait()
            .unwrap_or_else(|e| panic!("cannot wait on diaco: {e}"))
        {
            Some(status) => break Some(status),
            None if started.elapsed() > TIME_LIMIT => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    };
    Outcome {
        status,
        wall: started.elapsed(),
        peak_kb: peak,
        stderr: reader.join().unwrap_or_default(),
    }
}

/// Why an outcome fails the test, if it does.
fn problem(subcommand: &str, outcome: &Outcome) -> Option<String> {
    let allowed: &[i32] = if subcommand == "simulate" {
        &[0, 2, 3, 4, 5]
    } else {
        &[0, 2, 3, 4]
    };
    // The line that says what happened: a panic's, an allocation's, an error's, or the last.
    let lines: Vec<&str> = outcome.stderr.lines().collect();
    let telling = ["panicked", "memory allocation", "error:"]
        .iter()
        .find_map(|word| lines.iter().find(|line| line.contains(word)))
        .or(lines.last())
        .map_or("", |line| line);
    let last_line: String = telling.chars().take(200).collect();
    match outcome.status {
        None => Some(format!("ran over {TIME_LIMIT:?}")),
        Some(status) => match (status.code(), status.signal()) {
            (_, Some(signal)) => Some(format!("killed by signal {signal}: {last_line}")),
            (Some(code), _) if !allowed.contains(&code) => {
                Some(format!("exit code {code}: {last_line}"))
            }
            _ if outcome.stderr.contains("panicked") => Some(format!("panicked: {last_line}")),
            _ => None,
        },
    }
}

/// A budget from the environment, or its default.
fn budget(name: &str, default: usize) -> usize {
    match std::env::var(name) {
        Ok(value) if value == "all" => usize::MAX,
        Ok(value) => value.parse().unwrap_or(default),
        Err(_) => default,
    }
}

#[test]
fn argument_mutations_of_every_subcommand_end_in_time_with_a_documented_code() {
    let per_baseline = budget("DIACO_FUZZ_ARGS_PER_BASELINE", PER_BASELINE);
    let mut mix = Mix(budget("DIACO_FUZZ_ARGS_SEED", SEED as usize) as u64);
    let values = values();
    // The seeded set: for each baseline, its mutations in a shuffled order, the first ones.
    let mut runs: Vec<(&'static str, Vec<String>)> = Vec::new();
    for baseline in BASELINES {
        let mut all: Vec<(&str, &str)> = baseline
            .slots
            .iter()
            .flat_map(|&slot| values.iter().map(move |value| (slot, value.as_str())))
            .collect();
        for i in (1..all.len()).rev() {
            all.swap(i, (mix.next_u64() % (i as u64 + 1)) as usize);
        }
        for (slot, value) in all.into_iter().take(per_baseline) {
            runs.push((baseline.args[0], mutated(baseline, slot, value)));
        }
    }
    let dir = tempfile::tempdir().expect("temporary directory");
    // The inputs the baselines name, where the runs find them.
    for input in ["maps", "tests/data/fuzz"] {
        let target = dir.path().join(input);
        std::fs::create_dir_all(target.parent().expect("a parent")).expect("a folder");
        std::os::unix::fs::symlink(repo(input), &target).expect("a link to the inputs");
    }
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get().min(4));
    let next = AtomicUsize::new(0);
    let problems = Mutex::new(Vec::new());
    let slowest = Mutex::new((Duration::ZERO, String::new()));
    let largest = Mutex::new((0, String::new()));
    let codes = Mutex::new(std::collections::BTreeMap::<String, usize>::new());
    let started = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                while let Some((subcommand, args)) = runs.get(next.fetch_add(1, Ordering::Relaxed))
                {
                    let outcome = run_limited(args, dir.path());
                    let shown: Vec<String> = args
                        .iter()
                        .map(|arg| match arg.char_indices().nth(60) {
                            Some((at, _)) => format!("{}…({} chars)", &arg[..at], arg.len()),
                            None => arg.clone(),
                        })
                        .collect();
                    let shown = shown.join(" ");
                    let code = outcome
                        .status
                        .and_then(|status| status.code())
                        .map_or_else(|| "none".to_owned(), |code| code.to_string());
                    *codes.lock().expect("codes").entry(code).or_default() += 1;
                    if let Some(problem) = problem(subcommand, &outcome) {
                        problems
                            .lock()
                            .expect("problems")
                            .push(format!("diaco {shown}: {problem}"));
                    }
                    let mut slowest = slowest.lock().expect("slowest");
                    if outcome.wall > slowest.0 {
                        *slowest = (outcome.wall, shown.clone());
                    }
                    let mut largest = largest.lock().expect("largest");
                    if outcome.peak_kb > largest.0 {
                        *largest = (outcome.peak_kb, shown);
                    }
                }
            });
        }
    });
    let (slowest, slowest_run) = slowest.into_inner().expect("slowest");
    let (largest, largest_run) = largest.into_inner().expect("largest");
    eprintln!(
        "argument fuzz: {} runs in {:.1} s on {workers} workers; exit codes {:?}; slowest {:.2} s ({slowest_run}); largest peak {} MB ({largest_run})",
        runs.len(),
        started.elapsed().as_secs_f64(),
        codes.into_inner().expect("codes"),
        slowest.as_secs_f64(),
        largest / 1024
    );
    let problems = problems.into_inner().expect("problems");
    assert!(
        problems.is_empty(),
        "{} of {} argument mutations failed:\n{}",
        problems.len(),
        runs.len(),
        problems.join("\n")
    );
}

/// The mutation of a baseline replaces the argument of the slot's key, or adds it.
#[test]
fn a_mutation_replaces_its_slot_or_adds_it() {
    let baseline = &BASELINES[0];
    let args = mutated(baseline, "--ants={}", "0");
    assert_eq!(args[3], "--ants=0");
    assert_eq!(args.len(), baseline.args.len());
    let args = mutated(baseline, "#1:{}", "x");
    assert_eq!(args[1], "x");
    let args = mutated(baseline, "--set=beta={}", "NaN");
    assert_eq!(args.last().map(String::as_str), Some("--set=beta=NaN"));
    assert_eq!(args.len(), baseline.args.len() + 1);
    let args = mutated(&BASELINES[7], "--out={}", "-1");
    assert_eq!(args, ["gait", "--preset=steering", "--out=-1"]);
}
