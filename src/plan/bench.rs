//! A benchmark over a set of MovingAI maps (`diaco bench`): which scenarios of each `.scen`
//! file run (buckets, a sample per bucket, or all), the work cut into units (one scenario × one
//! configuration, every seed), a shard's share of them (`--shard K/N`), one JSON line per run
//! ([`BenchRecord`]) so a study resumes where it stopped and shards merge, and the summary per
//! map, bucket and configuration ([`summarise`]) as Markdown or CSV.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::file_error::ParseError;
use crate::map::formats::scen::Scenario;

use super::metrics::ci95_half_width;
use super::scenarios::ScenarioRun;
use crate::settings::{Param, count_param};

/// How many scenarios per bucket a benchmark runs (`diaco bench --per-bucket`).
pub const PER_BUCKET: Param<Selection> = count_param!(
    per_bucket,
    label: "Scenarios per bucket",
    unit: "",
    min: 1,
    max: 100_000,
    help: "At most this many scenarios of each bucket, spread evenly over it",
);

/// Which scenarios of a file run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Selection {
    /// Only these buckets (`None`: every bucket).
    pub buckets: Option<Vec<u32>>,
    /// At most this many scenarios per bucket, spread evenly over it (`usize::MAX`: all).
    pub per_bucket: usize,
}

impl Selection {
    /// The scenarios of `scenarios` this selection keeps, in file order: per bucket the
    /// scenarios at ranks `⌊i·n/N⌋` for `i < N` (all when the bucket has at most N).
    pub fn pick<'s>(&self, scenarios: &'s [Scenario]) -> Vec<&'s Scenario> {
        let mut by_bucket: BTreeMap<u32, Vec<&Scenario>> = BTreeMap::new();
        for scenario in scenarios {
            if self
                .buckets
                .as_ref()
                .is_none_or(|buckets| buckets.contains(&scenario.bucket))
            {
                by_bucket.entry(scenario.bucket).or_default().push(scenario);
            }
        }
        let mut picked: Vec<&Scenario> = Vec::new();
        for bucket in by_bucket.values() {
            let wanted = self.per_bucket;
            if wanted < bucket.len() {
                picked.extend((0..wanted).map(|i| bucket[i * bucket.len() / wanted]));
            } else {
                picked.extend(bucket.iter().copied());
            }
        }
        picked.sort_by_key(|scenario| scenario.line);
        picked
    }
}

/// Parses a `--buckets` value: numbers and ranges, `0-9,20`.
pub fn parse_buckets(text: &str) -> Result<Vec<u32>, String> {
    let mut buckets = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let number = |t: &str| {
            t.trim()
                .parse::<u32>()
                .map_err(|_| format!("{t:?} is not a bucket number"))
        };
        match part.split_once('-') {
            Some((low, high)) => {
                let (low, high) = (number(low)?, number(high)?);
                if low > high || high - low > 100_000 {
                    return Err(format!("{part:?} is not a range from low to high"));
                }
                buckets.extend(low..=high);
            }
            None => buckets.push(number(part)?),
        }
    }
    if buckets.is_empty() {
        return Err("names no bucket".to_owned());
    }
    Ok(buckets)
}

/// Parses a `--shard K/N` value: shard K (from 1) of N.
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("{text:?} is not K/N with 1 ≤ K ≤ N");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Whether unit number `index` (in the order every shard enumerates them) belongs to shard
/// `k` of `n`: units are dealt round-robin, so every shard gets buckets of each map.
pub const fn in_shard(index: usize, (k, n): (usize, usize)) -> bool {
    index % n == k - 1
}

/// One run of a benchmark: the scenario file and map, the configuration and its setup, and
/// the run itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRecord {
    /// The `.scen` file's name (without its folder, so shards run anywhere merge).
    pub scen: String,
    /// The map file's name.
    pub map: String,
    /// The configuration's name, as the planning API names it (`astar`, `diaco+`, …).
    pub algorithm: String,
    /// A fingerprint of every parameter of the configuration ([`fingerprint`]): a rerun with
    /// other parameters does not take these runs for its own.
    pub setup: String,
    /// The run.
    #[serde(flatten)]
    pub run: ScenarioRun,
}

/// The identity of a run: what a rerun skips and a merge matches.
pub type RecordKey = (String, String, String, usize, u64);

impl BenchRecord {
    /// Its key: scenario file, configuration, setup, line, seed.
    pub fn key(&self) -> RecordKey {
        (
            self.scen.clone(),
            self.algorithm.clone(),
            self.setup.clone(),
            self.run.line,
            self.run.seed,
        )
    }

    /// Whether `other` is the same run with the same result (its time aside, which is
    /// measured).
    pub fn same_result(&self, other: &BenchRecord) -> bool {
        let mut other = other.clone();
        other.run.elapsed_ms = self.run.elapsed_ms;
        *self == other
    }
}

/// A 64-bit FNV-1a fingerprint of `text`, as 16 hexadecimal digits.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Reads the JSON lines of a results file. A last line without its newline is a run cut off
/// mid-write: it is dropped (the caller rewrites the file without it), and `true` says so.
pub fn read_records(text: &str) -> Result<(Vec<BenchRecord>, bool), ParseError> {
    let mut records = Vec::new();
    let mut cut = false;
    let lines: Vec<&str> = text.split('\n').collect();
    for (index, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<BenchRecord>(line) {
            Ok(record) => records.push(record),
            // The last piece of the text has no newline after it.
            Err(_) if index + 1 == lines.len() => cut = true,
            Err(error) => {
                return Err(ParseError::at(
                    index + 1,
                    format!("not a bench record: {error}"),
                ));
            }
        }
    }
    Ok((records, cut))
}

/// The records of several files as one set, each run once, in key order; a run found twice
/// with different results is refused.
pub fn merge(records: impl IntoIterator<Item = BenchRecord>) -> Result<Vec<BenchRecord>, String> {
    let mut merged: BTreeMap<RecordKey, BenchRecord> = BTreeMap::new();
    for record in records {
        match merged.get(&record.key()) {
            Some(seen) if !seen.same_result(&record) => {
                return Err(format!(
                    "{} line {} ({}, seed {}) has two different results",
                    record.scen, record.run.line, record.algorithm, record.run.seed
                ));
            }
            Some(_) => {}
            None => {
                merged.insert(record.key(), record);
            }
        }
    }
    Ok(merged.into_values().collect())
}

/// The summary of one group of runs (one map and configuration, over all buckets or one).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// The map file.
    pub map: String,
    /// The bucket, or `None` for the whole map.
    pub bucket: Option<u32>,
    /// The configuration.
    pub algorithm: String,
    /// How many runs.
    pub runs: usize,
    /// The share of runs that found a path, percent.
    pub success_pct: f64,
    /// The share of runs that found the optimum, percent.
    pub optimal_pct: f64,
    /// The mean gap to the optimum over the runs that found a path, percent.
    pub gap_pct_mean: Option<f64>,
    /// The half width of its 95 % confidence interval.
    pub gap_pct_ci95: Option<f64>,
    /// The mean first iteration of the best path (colonies, runs that found a path).
    pub first_best_iter_mean: Option<f64>,
    /// The mean iterations run (colonies; less than K where the early stop ended a run).
    pub iterations_mean: f64,
    /// The mean ant steps per run.
    pub ant_steps_mean: f64,
    /// The mean time per run, milliseconds (measured: differs between two studies).
    pub elapsed_ms_mean: f64,
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

fn summary_of(
    map: &str,
    bucket: Option<u32>,
    algorithm: &str,
    runs: &[&BenchRecord],
) -> SummaryRow {
    let count = runs.len().max(1) as f64;
    let share = |n: usize| 100.0 * n as f64 / count;
    let gaps: Vec<f64> = runs.iter().filter_map(|r| r.run.gap_pct).collect();
    let firsts: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.run.first_best_iter.map(|i| i as f64))
        .collect();
    let of = |field: fn(&ScenarioRun) -> f64| {
        mean(&runs.iter().map(|r| field(&r.run)).collect::<Vec<_>>()).unwrap_or(0.0)
    };
    SummaryRow {
        map: map.to_owned(),
        bucket,
        algorithm: algorithm.to_owned(),
        runs: runs.len(),
        success_pct: share(runs.iter().filter(|r| r.run.length.is_some()).count()),
        optimal_pct: share(runs.iter().filter(|r| r.run.optimal).count()),
        gap_pct_mean: mean(&gaps),
        gap_pct_ci95: ci95_half_width(&gaps),
        first_best_iter_mean: mean(&firsts),
        iterations_mean: of(|run| run.iterations as f64),
        ant_steps_mean: of(|run| run.ant_steps as f64),
        elapsed_ms_mean: of(|run| run.elapsed_ms),
    }
}

/// The summary of `records` (in key order, as [`merge`] gives them): per map and
/// configuration, one row over all buckets and (with `per_bucket`) one per bucket. Maps come
/// in name order, configurations in the order of `order` (then by name), buckets ascending.
pub fn summarise(records: &[BenchRecord], order: &[String], per_bucket: bool) -> Vec<SummaryRow> {
    let rank = |algorithm: &str| {
        order
            .iter()
            .position(|name| name == algorithm)
            .unwrap_or(order.len())
    };
    let mut groups: BTreeMap<(String, usize, String, Option<u32>), Vec<&BenchRecord>> =
        BTreeMap::new();
    for record in records {
        let algorithm = (
            record.map.clone(),
            rank(&record.algorithm),
            record.algorithm.clone(),
        );
        groups
            .entry((algorithm.0.clone(), algorithm.1, algorithm.2.clone(), None))
            .or_default()
            .push(record);
        if per_bucket {
            groups
                .entry((
                    algorithm.0,
                    algorithm.1,
                    algorithm.2,
                    Some(record.run.bucket),
                ))
                .or_default()
                .push(record);
        }
    }
    groups
        .iter()
        .map(|((map, _, algorithm, bucket), runs)| summary_of(map, *bucket, algorithm, runs))
        .collect()
}

/// The columns of the summary: their Markdown headers and their CSV names.
const COLUMNS: [(&str, &str); 12] = [
    ("map", "map"),
    ("bucket", "bucket"),
    ("configuration", "configuration"),
    ("runs", "runs"),
    ("success %", "success_pct"),
    ("optimal %", "optimal_pct"),
    ("mean gap %", "gap_pct_mean"),
    ("± 95 % CI", "gap_pct_ci95"),
    ("first best (mean)", "first_best_iter_mean"),
    ("iterations (mean)", "iterations_mean"),
    ("ant steps (mean)", "ant_steps_mean"),
    ("ms (mean)", "elapsed_ms_mean"),
];

/// The cells of `row`: rounded for a reader (`–` for none, `all` for the whole map), or in
/// full for a program (empty for none); the time only with `times`.
fn cells(row: &SummaryRow, rounded: bool, times: bool) -> Vec<String> {
    let number = |value: Option<f64>, decimals: usize| match (value, rounded) {
        (Some(value), true) => format!("{value:.decimals$}"),
        (Some(value), false) => value.to_string(),
        (None, true) => "–".to_owned(),
        (None, false) => String::new(),
    };
    let whole = if rounded { "all" } else { "" };
    let mut cells = vec![
        row.map.clone(),
        row.bucket
            .map_or_else(|| whole.to_owned(), |b| b.to_string()),
        row.algorithm.clone(),
        row.runs.to_string(),
        number(Some(row.success_pct), 1),
        number(Some(row.optimal_pct), 1),
        number(row.gap_pct_mean, 3),
        number(row.gap_pct_ci95, 3),
        number(row.first_best_iter_mean, 1),
        number(Some(row.iterations_mean), 1),
        number(Some(row.ant_steps_mean), 0),
    ];
    if times {
        cells.push(number(Some(row.elapsed_ms_mean), 2));
    }
    cells
}

/// The columns shown: all, or all but the time.
fn shown_columns(times: bool) -> &'static [(&'static str, &'static str)] {
    if times {
        &COLUMNS
    } else {
        &COLUMNS[..COLUMNS.len() - 1]
    }
}

/// The summary as a Markdown table (with the time column unless `times` is false, so two
/// studies of the same runs give the same table).
pub fn markdown(rows: &[SummaryRow], times: bool) -> String {
    let columns = shown_columns(times);
    let headers: Vec<&str> = columns.iter().map(|(header, _)| *header).collect();
    let mut text = format!("| {} |\n|---|---|---|", headers.join(" | "));
    text.push_str(&"---:|".repeat(columns.len() - 3));
    text.push('\n');
    for row in rows {
        let _ = writeln!(text, "| {} |", cells(row, true, times).join(" | "));
    }
    text
}

/// The summary as CSV, one line per row (the bucket empty for a whole map's row).
pub fn csv(rows: &[SummaryRow], times: bool) -> String {
    let names: Vec<&str> = shown_columns(times).iter().map(|(_, name)| *name).collect();
    let mut text = names.join(",") + "\n";
    for row in rows {
        let _ = writeln!(text, "{}", cells(row, false, times).join(","));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    fn scenario(line: usize, bucket: u32) -> Scenario {
        Scenario {
            line,
            bucket,
            map_name: "m.map".to_owned(),
            width: 4,
            height: 4,
            start: Cell::new(0, 0),
            goal: Cell::new(3, 3),
            optimal_length: 3.0 * std::f64::consts::SQRT_2,
            length_tolerance: 1e-6,
        }
    }

    fn record(line: usize, seed: u64, length: Option<f64>) -> BenchRecord {
        BenchRecord {
            scen: "m.map.scen".to_owned(),
            map: "m.map".to_owned(),
            algorithm: "diaco".to_owned(),
            setup: fingerprint("p"),
            run: ScenarioRun {
                line,
                bucket: 1,
                seed,
                optimal_length: 4.0,
                length,
                gap_pct: length.map(|l| 100.0 * (l - 4.0) / 4.0),
                optimal: length == Some(4.0),
                first_best_iter: length.map(|_| 3),
                iterations: 10,
                ant_steps: 100,
                elapsed_ms: seed as f64,
            },
        }
    }

    #[test]
    fn a_sample_per_bucket_spreads_over_the_bucket() {
        let scenarios: Vec<Scenario> = (0..25).map(|i| scenario(i + 2, (i / 10) as u32)).collect();
        let picked = Selection {
            buckets: None,
            per_bucket: 3,
        }
        .pick(&scenarios);
        let lines: Vec<usize> = picked.iter().map(|s| s.line).collect();
        // Buckets of 10, 10 and 5: ranks 0, 3, 6 of each, then 0, 1, 3 of the last.
        assert_eq!(lines, [2, 5, 8, 12, 15, 18, 22, 23, 25]);
        let only = Selection {
            buckets: Some(vec![2]),
            per_bucket: usize::MAX,
        };
        assert_eq!(only.pick(&scenarios).len(), 5);
        assert_eq!(parse_buckets("0-2, 7").unwrap(), [0, 1, 2, 7]);
        assert!(parse_buckets("3-1").is_err() && parse_buckets("x").is_err());
    }

    #[test]
    fn shards_deal_every_unit_once() {
        assert_eq!(parse_shard("2/3"), Ok((2, 3)));
        assert!(parse_shard("0/3").is_err() && parse_shard("4/3").is_err());
        for index in 0..20 {
            let owners = (1..=3).filter(|&k| in_shard(index, (k, 3))).count();
            assert_eq!(owners, 1);
        }
    }

    #[test]
    fn records_round_trip_resume_after_a_cut_and_merge() {
        let records = [
            record(2, 1, Some(4.0)),
            record(2, 2, Some(5.0)),
            record(3, 1, None),
        ];
        let mut text: String = records
            .iter()
            .map(|r| serde_json::to_string(r).unwrap() + "\n")
            .collect();
        text.push_str("{\"scen\": \"m.map.sc");
        let (read, cut) = read_records(&text).unwrap();
        assert!(cut);
        assert_eq!(read, records);
        assert!(read_records("{}\n{}\n").is_err());
        // The same run twice is one run; the time may differ.
        let mut again = records[0].clone();
        again.run.elapsed_ms = 99.0;
        let merged = merge(records.iter().cloned().chain([again])).unwrap();
        assert_eq!(merged.len(), 3);
        let mut other = records[0].clone();
        other.run.length = Some(6.0);
        assert!(merge([records[0].clone(), other]).is_err());
    }

    #[test]
    fn the_summary_counts_failures_and_gives_the_gap_with_its_interval() {
        let records = merge([
            record(2, 1, Some(4.0)),
            record(2, 2, Some(5.0)),
            record(3, 1, None),
        ])
        .unwrap();
        let rows = summarise(&records, &["diaco".to_owned()], true);
        assert_eq!(rows.len(), 2);
        let all = &rows[0];
        assert_eq!((all.bucket, all.runs), (None, 3));
        assert!((all.success_pct - 200.0 / 3.0).abs() < 1e-9);
        assert!((all.optimal_pct - 100.0 / 3.0).abs() < 1e-9);
        assert_eq!(all.gap_pct_mean, Some(12.5));
        // Two gaps, 0 and 25: s = 17.68, t(1) = 12.706, half width 12.706·s/√2 = 158.8.
        assert!((all.gap_pct_ci95.unwrap() - 12.706 * 12.5).abs() < 1e-6);
        let table = markdown(&rows, false);
        assert!(
            table.contains("| m.map | all | diaco | 3 | 66.7 | 33.3 | 12.500 | 158.825 | 3.0 |"),
            "{table}"
        );
        assert!(!table.contains("ms (mean)"));
        assert_eq!(csv(&rows, true).lines().count(), 3);
    }
}
