//! `diaco bench PATH…`: a benchmark over a set of MovingAI maps — every `.scen` file found
//! (a folder, or the files themselves) with the map it names, its scenarios (buckets, a sample
//! per bucket, or all) × configurations × seeds, on every core with a progress bar. Each run
//! is one JSON line appended to `--out`, so a study that stops resumes where it was; `--shard
//! K/N` runs one share of the units for a cluster's job array, and `--merge` joins the shards'
//! files. The summary (success, optimal, mean gap with its 95 % CI, iterations, time, per map
//! and bucket) goes to Markdown, CSV and a PNG plot.

use std::fs::OpenOptions;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::export::bench_plot::write_bench_plot;
use crate::file_error::FileError;
use crate::fsutil::{self, read_text};
use crate::map::GridMap;
use crate::map::formats::scen::{Scenario, parse};
use crate::map::formats::{LoadOptions, load_map};
use crate::plan::Planner;
use crate::plan::batch::{JOBS, SEEDS, worker_threads};
use crate::plan::bench::{
    BenchRecord, PER_BUCKET, Selection, csv, fingerprint, in_shard, markdown, merge, parse_buckets,
    parse_shard, read_records, summarise,
};
use crate::plan::request::planner_names;
use crate::plan::scenarios::plan_scenario;

use super::plan::ColonyArgs;
use super::{CliError, print_stdout};

/// Arguments of `diaco bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Folders (every `.scen` file in them) or `.scen` files; each file's map is the one its
    /// lines name, in the same folder. With --merge: the results files to join.
    #[arg(required = true, value_name = "PATH")]
    pub paths: Vec<PathBuf>,
    /// Comma-separated configurations: astar, aco, diaco, diaco+, or any ablation `compare`
    /// knows (default aco,diaco,diaco+).
    #[arg(long, default_value = "aco,diaco,diaco+", value_name = "LIST")]
    pub algos: String,
    /// Run every colony on seeds 1..=N (A* runs once).
    #[arg(long, default_value_t = 3, value_name = "N", value_parser = seeds_value,
          help = SEEDS.flag_help("Run every colony on seeds 1..=N (A* runs once)"))]
    pub seeds: u64,
    /// At most N scenarios per bucket, spread evenly over it (default 10).
    #[arg(long, value_name = "N", conflicts_with = "all", value_parser = per_bucket_value,
          help = PER_BUCKET.flag_help("At most N scenarios per bucket, spread evenly over it (default 10)"))]
    pub per_bucket: Option<usize>,
    /// Every scenario of every selected bucket.
    #[arg(long)]
    pub all: bool,
    /// Only these buckets, e.g. `0-9,20` (default: every bucket).
    #[arg(long, value_name = "LIST", value_parser = buckets_value)]
    pub buckets: Option<Buckets>,
    /// Run only shard K of N (units dealt round-robin), e.g. `--shard $SLURM_ARRAY_TASK_ID/8`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Join results files (the PATHs) instead of running: each run once, a run with two
    /// different results refused.
    #[arg(long)]
    pub merge: bool,
    /// The results file: one JSON line per run, appended; runs already in it are skipped.
    /// With --merge: where the joined runs are written (optional).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the summary as a Markdown table to this file (it is also printed).
    #[arg(long, value_name = "FILE")]
    pub table: Option<PathBuf>,
    /// Write the summary per map and bucket as CSV to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write a plot of the mean gap and time per bucket to this PNG file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Leave the measured time out of the table and CSV, so two studies of the same runs
    /// (one run, or shards merged) give the same files.
    #[arg(long)]
    pub no_time: bool,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "J", value_parser = jobs_value,
          help = JOBS.flag_help("Worker threads (default: every core)"))]
    pub jobs: Option<usize>,
    /// The ant colony's flags, applied to every colony.
    #[command(flatten)]
    pub colony: ColonyArgs,
}

/// The value of `--seeds`, within [`SEEDS`]' range.
fn seeds_value(text: &str) -> Result<u64, String> {
    SEEDS.count_value(text).map(|seeds| seeds as u64)
}

/// The buckets of `--buckets` (one value on the command line, a list in it).
#[derive(Debug, Clone)]
pub struct Buckets(Vec<u32>);

/// The value of `--buckets`.
fn buckets_value(text: &str) -> Result<Buckets, String> {
    parse_buckets(text).map(Buckets)
}

/// The value of `--per-bucket`, within [`PER_BUCKET`]'s range.
fn per_bucket_value(text: &str) -> Result<usize, String> {
    PER_BUCKET.count_value(text)
}

/// The value of `--jobs`, within [`JOBS`]' range.
fn jobs_value(text: &str) -> Result<usize, String> {
    JOBS.count_value(text)
}

/// One `.scen` file with its map and the scenarios selected.
struct Study {
    scen_name: String,
    map_name: String,
    map: GridMap,
    scenarios: Vec<Scenario>,
}

/// One configuration: its name, setup fingerprint and planner.
struct Configuration {
    name: String,
    setup: String,
    planner: Planner,
}

/// One unit of work: a scenario of a study × a configuration, every seed.
struct Unit<'a> {
    study: &'a Study,
    scenario: &'a Scenario,
    configuration: &'a Configuration,
    seeds: Vec<u64>,
}

/// Runs `diaco bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    if args.merge {
        return run_merge(args);
    }
    let Some(out) = &args.out else {
        return Err(CliError::BadInput(
            "--out FILE is needed: the results file the runs are appended to".to_owned(),
        ));
    };
    let configurations = configurations(args)?;
    let selection = Selection {
        buckets: args.buckets.as_ref().map(|buckets| buckets.0.clone()),
        per_bucket: if args.all {
            usize::MAX
        } else {
            args.per_bucket.unwrap_or(10)
        },
    };
    let studies = studies(&args.paths, &selection)?;
    let (done, cut) = previous_runs(out)?;
    let done_keys: std::collections::BTreeSet<_> = done.iter().map(BenchRecord::key).collect();
    let all_seeds: Vec<u64> = (1..=args.seeds).collect();
    let mut units = Vec::new();
    let mut index = 0;
    for study in &studies {
        for scenario in &study.scenarios {
            for configuration in &configurations {
                let mine = args.shard.is_none_or(|shard| in_shard(index, shard));
                index += 1;
                if !mine {
                    continue;
                }
                let seeds: Vec<u64> = match configuration.planner {
                    Planner::Astar(_) => vec![0],
                    Planner::Colony(_) => all_seeds.clone(),
                };
                let missing: Vec<u64> = seeds
                    .into_iter()
                    .filter(|&seed| {
                        let key = (
                            study.scen_name.clone(),
                            configuration.name.clone(),
                            configuration.setup.clone(),
                            scenario.line,
                            seed,
                        );
                        !done_keys.contains(&key)
                    })
                    .collect();
                if !missing.is_empty() {
                    units.push(Unit {
                        study,
                        scenario,
                        configuration,
                        seeds: missing,
                    });
                }
            }
        }
    }
    let runs: usize = units.iter().map(|unit| unit.seeds.len()).sum();
    if !done.is_empty() {
        eprintln!(
            "{}: {} runs done before, {runs} to run",
            out.display(),
            done.len()
        );
    }
    let file = open_results(out, &done, cut)?;
    let (threads, _) = worker_threads(args.jobs);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start worker threads: {e}")))?;
    let progress = ProgressBar::with_draw_target(Some(runs as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} ({eta} left) {msg}")
    {
        progress.set_style(style);
    }
    let writer = Mutex::new(file);
    let failure: Mutex<Option<CliError>> = Mutex::new(None);
    pool.install(|| {
        units.par_iter().for_each(|unit| {
            let Ok(guard) = failure.lock() else { return };
            if guard.is_some() {
                return;
            }
            drop(guard);
            let result = run_unit(unit).and_then(|records| append(&writer, out, &records));
            match result {
                Ok(count) => progress.inc(count as u64),
                Err(error) => {
                    if let Ok(mut slot) = failure.lock() {
                        slot.get_or_insert(error);
                    }
                }
            }
        });
    });
    progress.finish_and_clear();
    if let Some(error) = failure.into_inner().ok().flatten() {
        return Err(error);
    }
    let (records, _) = previous_runs(out)?;
    let order: Vec<String> = configurations.iter().map(|c| c.name.clone()).collect();
    // The summary is of this study's configurations (a results file may hold others too).
    let records: Vec<BenchRecord> = merge(records)
        .map_err(|e| CliError::Failed(format!("{}: {e}", out.display())))?
        .into_iter()
        .filter(|record| {
            configurations
                .iter()
                .any(|c| c.name == record.algorithm && c.setup == record.setup)
                && studies.iter().any(|s| s.scen_name == record.scen)
        })
        .collect();
    write_summaries(args, &records, &order)
}

/// The configurations of `--algos` with the colony flags applied, checked before any file
/// is read.
fn configurations(args: &BenchArgs) -> Result<Vec<Configuration>, CliError> {
    let mut configurations: Vec<Configuration> = Vec::new();
    for name in args
        .algos
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
    {
        let planner = if name == "astar" {
            Planner::named(name).map_err(|e| CliError::BadInput(format!("--algos: {e}")))?
        } else {
            Planner::named(name).map_err(|e| CliError::BadInput(format!("--algos: {e}")))?;
            Planner::Colony(Box::new(args.colony.parameters(name, None, false)?))
        };
        let setup = match &planner {
            Planner::Astar(rule) => fingerprint(&format!("{rule:?}")),
            Planner::Colony(params) => fingerprint(
                &serde_json::to_string(params.as_ref())
                    .map_err(|e| CliError::Failed(e.to_string()))?,
            ),
        };
        let name = planner.configuration();
        if !configurations.iter().any(|c| c.name == name) {
            configurations.push(Configuration {
                name,
                setup,
                planner,
            });
        }
    }
    if configurations.is_empty() {
        return Err(CliError::BadInput(format!(
            "--algos names no configuration (known: {})",
            planner_names().join(", ")
        )));
    }
    Ok(configurations)
}

/// Every `.scen` file of `paths` (folders searched one level deep, in name order) with its
/// map and the scenarios `selection` keeps.
fn studies(paths: &[PathBuf], selection: &Selection) -> Result<Vec<Study>, CliError> {
    let mut scen_files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let entries = std::fs::read_dir(path).map_err(|e| FileError::io(path, &e))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|entry| entry.path())
                .filter(|p| {
                    p.extension()
                        .is_some_and(|e| e.eq_ignore_ascii_case("scen"))
                })
                .collect();
            found.sort();
            scen_files.extend(found);
        } else if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("scen"))
        {
            scen_files.push(path.clone());
        } else {
            return Err(CliError::BadInput(format!(
                "{}: not a folder or a .scen file",
                path.display()
            )));
        }
    }
    if scen_files.is_empty() {
        return Err(CliError::BadInput(
            "no .scen file found in the paths given".to_owned(),
        ));
    }
    let mut studies: Vec<Study> = Vec::new();
    for scen in scen_files {
        let text = read_text(&scen)?;
        let scenarios = parse(&text).map_err(|e| FileError::parse(&scen, e))?;
        let Some(first) = scenarios.first() else {
            return Err(FileError::whole(&scen, "the scenario file has no scenario").into());
        };
        // The map a scenario names may carry the folders of the benchmark's own layout.
        let map_name = Path::new(&first.map_name).file_name().map_or_else(
            || first.map_name.clone(),
            |n| n.to_string_lossy().into_owned(),
        );
        let map_path = scen.with_file_name(&map_name);
        let map = load_map(&map_path, &LoadOptions::default())
            .map_err(|e| {
                CliError::BadInput(format!("{}: its map {map_name}: {e}", scen.display()))
            })?
            .map;
        let scen_name = scen
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        if studies.iter().any(|s| s.scen_name == scen_name) {
            return Err(CliError::BadInput(format!(
                "{}: a second scenario file of this name (results name files by their name)",
                scen.display()
            )));
        }
        let picked: Vec<Scenario> = selection.pick(&scenarios).into_iter().cloned().collect();
        studies.push(Study {
            scen_name,
            map_name,
            map,
            scenarios: picked,
        });
    }
    Ok(studies)
}

/// The runs already in the results file `out` (none when it does not exist), and whether its
/// last line was cut off.
fn previous_runs(out: &Path) -> Result<(Vec<BenchRecord>, bool), CliError> {
    if !out.exists() {
        return Ok((Vec::new(), false));
    }
    let text = read_text(out)?;
    read_records(&text).map_err(|e| FileError::parse(out, e).into())
}

/// The results file opened for appending; a last line cut off mid-write is dropped first
/// (the file rewritten atomically with the runs that were whole).
fn open_results(out: &Path, done: &[BenchRecord], cut: bool) -> Result<std::fs::File, CliError> {
    if cut {
        let mut text = String::new();
        for record in done {
            text.push_str(&record_line(record)?);
        }
        fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))?;
        eprintln!("{}: dropped a last line that was cut off", out.display());
    }
    OpenOptions::new()
        .create(true)
        .append(true)
        .open(out)
        .map_err(|e| FileError::io(out, &e).into())
}

/// One record as its JSON line.
fn record_line(record: &BenchRecord) -> Result<String, CliError> {
    serde_json::to_string(record)
        .map(|line| line + "\n")
        .map_err(|e| CliError::Failed(e.to_string()))
}

/// Runs one unit: its scenario with its configuration on each of its seeds.
fn run_unit(unit: &Unit) -> Result<Vec<BenchRecord>, CliError> {
    let runs = plan_scenario(
        &unit.study.map,
        unit.scenario,
        &unit.configuration.planner,
        &unit.seeds,
    )
    .map_err(|e| CliError::BadInput(format!("{}: {e}", unit.study.scen_name)))?;
    Ok(runs
        .into_iter()
        .map(|run| BenchRecord {
            scen: unit.study.scen_name.clone(),
            map: unit.study.map_name.clone(),
            algorithm: unit.configuration.name.clone(),
            setup: unit.configuration.setup.clone(),
            run,
        })
        .collect())
}

/// Appends `records` to the results file, one whole line each, flushed at once.
fn append(
    writer: &Mutex<std::fs::File>,
    out: &Path,
    records: &[BenchRecord],
) -> Result<usize, CliError> {
    let mut text = String::new();
    for record in records {
        text.push_str(&record_line(record)?);
    }
    let mut file = writer
        .lock()
        .map_err(|_| CliError::Failed("a worker thread failed".to_owned()))?;
    file.write_all(text.as_bytes())
        .and_then(|()| file.flush())
        .map_err(|e| FileError::io(out, &e))?;
    Ok(records.len())
}

/// `diaco bench --merge FILE…`: joins results files and summarises them.
fn run_merge(args: &BenchArgs) -> Result<(), CliError> {
    let mut all = Vec::new();
    for path in &args.paths {
        let text = read_text(path)?;
        let (records, cut) = read_records(&text).map_err(|e| FileError::parse(path, e))?;
        if cut {
            eprintln!(
                "warning: {}: its last line was cut off and is left out",
                path.display()
            );
        }
        all.extend(records);
    }
    let records = merge(all).map_err(CliError::BadInput)?;
    if let Some(out) = &args.out {
        let mut text = String::new();
        for record in &records {
            text.push_str(&record_line(record)?);
        }
        fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))?;
        eprintln!("wrote {} ({} runs)", out.display(), records.len());
    }
    // Configurations in the order of --algos, as the planning API names them.
    let order: Vec<String> = args
        .algos
        .split(',')
        .filter_map(|name| Planner::named(name.trim()).ok())
        .map(|planner| planner.configuration())
        .collect();
    write_summaries(args, &records, &order)
}

/// Prints the summary per map and writes the table, the CSV per bucket and the plot.
fn write_summaries(
    args: &BenchArgs,
    records: &[BenchRecord],
    order: &[String],
) -> Result<(), CliError> {
    let times = !args.no_time;
    let per_map = summarise(records, order, false);
    let table = markdown(&per_map, times);
    print_stdout(&table)?;
    let write = |path: &Path, bytes: &[u8]| -> Result<(), CliError> {
        fsutil::write_atomic(path, bytes).map_err(|e| FileError::io(path, &e))?;
        eprintln!("wrote {}", path.display());
        Ok(())
    };
    if let Some(path) = &args.table {
        write(path, table.as_bytes())?;
    }
    let per_bucket = summarise(records, order, true);
    if let Some(path) = &args.csv {
        write(path, csv(&per_bucket, times).as_bytes())?;
    }
    if let Some(path) = &args.plot {
        write_bench_plot(path, &per_bucket)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
