//! The CI smoke run of every fuzz target (`diaco::fuzz`): its seed files from `tests/data/`,
//! `maps/` and `assets/`, then deterministic mutations of them (bit flips, interesting bytes
//! and numbers, deleted, duplicated and truncated spans) for a bounded number of inputs and
//! seconds per target. A panic anywhere fails the test with the target and the input's recipe,
//! and so does accepted garbage: a mutation that changes what the input says (see
//! [`says_the_same`]) while the reader reads exactly what it read from the seed.
//! Long coverage-guided campaigns run with `scripts/fuzz.sh TARGET SECONDS` (cargo-afl).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use diaco::fuzz::{Reading, TARGETS, Target};

mod common;

use common::Mix;

/// Inputs per target, at most (`DIACO_FUZZ_INPUTS` overrides it for a longer run).
const INPUTS_PER_TARGET: usize = 20_000;
/// Seconds per target, at most (debug builds in CI: the whole test stays near a minute;
/// `DIACO_FUZZ_SECONDS` overrides it).
const SECONDS_PER_TARGET: u64 = 4;

/// A budget from the environment, or its default.
fn budget(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|value| value.parse().ok())
        .unwrap_or(default)
}
/// Seed files larger than this are skipped (mutating them is slow and adds little).
const MAX_SEED_BYTES: u64 = 64 * 1024;

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// Targets whose reader may read two different inputs alike by design, so the accepted-garbage
/// check does not apply: a PNG map thresholds its grey levels (a pixel a little lighter reads
/// the same free cell).
const READS_ALIKE_BY_DESIGN: [&str; 1] = ["map_png"];

/// One piece of what a text says: a number by its value, a word, or a mark.
#[derive(Debug)]
enum Token<'a> {
    Number(f64),
    Word(&'a [u8]),
    Mark(u8),
}

/// What a line-based input says, as tokens: whitespace separates them and is dropped, the
/// marks of CSV and headers stand alone, and a word that is a number is its value (`8`, `08`
/// and `8.0` say the same; see [`same_number`]).
fn tokens(data: &[u8]) -> Vec<Token<'_>> {
    let mut tokens = Vec::new();
    // C's isspace, the whitespace of Netpbm headers: ASCII's and the vertical tab.
    for word in data.split(|b| b.is_ascii_whitespace() || *b == 0x0b) {
        let mut rest = word;
        while !rest.is_empty() {
            let mark = rest.iter().position(|b| b",;:=#".contains(b));
            let (head, tail) = rest.split_at(mark.unwrap_or(rest.len()));
            if !head.is_empty() {
                let number = std::str::from_utf8(head).ok().and_then(|t| t.parse().ok());
                tokens.push(number.map_or(Token::Word(head), Token::Number));
            }
            rest = match tail.split_first() {
                Some((&mark, tail)) => {
                    tokens.push(Token::Mark(mark));
                    tail
                }
                None => tail,
            };
        }
    }
    tokens
}

/// Whether two token lists say the same, numbers by [`same_number`].
fn same_tokens(a: &[Token], b: &[Token]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|pair| match pair {
            (Token::Number(a), Token::Number(b)) => same_number(*a, *b),
            (Token::Word(a), Token::Word(b)) => a == b,
            (Token::Mark(a), Token::Mark(b)) => a == b,
            _ => false,
        })
}

/// A JSON or YAML input as a JSON value, for the targets that read those.
fn structured(target: &Target, data: &[u8]) -> Option<serde_json::Value> {
    if target.seeds.iter().any(|end| end.ends_with(".json")) {
        serde_json::from_slice(data).ok()
    } else if target.seeds.contains(&".yaml") {
        let value: serde_yaml_ng::Value = serde_yaml_ng::from_slice(data).ok()?;
        serde_json::to_value(value).ok().map(numbers_as_read)
    } else {
        None
    }
}

/// A YAML value with its plain scalars that are numbers as numbers: `00` stays a string in a
/// YAML value, but a reader asking for a number reads 0.
fn numbers_as_read(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::String(text) => match text
            .parse::<f64>()
            .ok()
            .and_then(serde_json::Number::from_f64)
        {
            Some(number) => Value::Number(number),
            None => Value::String(text),
        },
        Value::Array(items) => Value::Array(items.into_iter().map(numbers_as_read).collect()),
        Value::Object(map) => Value::Object(
            map.into_iter()
                .map(|(k, v)| (k, numbers_as_read(v)))
                .collect(),
        ),
        other => other,
    }
}

/// Whether two numbers are the same to two millionths (relative beyond 1). Our readers keep or
/// check numbers to a millionth (a run's pheromone in single precision, a gait's poses to a
/// micrometre), and two inputs that each lie within that of what the data gives may differ
/// by twice it; a change below it is not something a reader should see.
fn same_number(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 2e-6 * a.abs().max(b.abs()).max(1.0)
}

/// Whether `mutated` says what `seed` says, or only leaves out some of its keys (which a
/// reader may fill with their defaults): the same structure, numbers the same by
/// [`same_number`], everything else equal.
fn leaves_out_only(mutated: &serde_json::Value, seed: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (mutated, seed) {
        (Value::Object(mutated), Value::Object(seed)) => mutated
            .iter()
            .all(|(key, value)| seed.get(key).is_some_and(|s| leaves_out_only(value, s))),
        (Value::Array(mutated), Value::Array(seed)) => {
            mutated.len() == seed.len()
                && mutated.iter().zip(seed).all(|(m, s)| leaves_out_only(m, s))
        }
        (Value::Number(a), Value::Number(b)) => match (a.as_f64(), b.as_f64()) {
            (Some(a), Some(b)) => same_number(a, b),
            _ => a == b,
        },
        _ => mutated == seed,
    }
}

/// Whether a mutation may be read as its seed: it says the same thing (JSON and YAML by their
/// values, other texts by their tokens), or it only leaves keys out.
fn says_the_same(target: &Target, seed: &[u8], mutated: &[u8]) -> bool {
    match (structured(target, seed), structured(target, mutated)) {
        (Some(seed), Some(mutated)) => leaves_out_only(&mutated, &seed),
        _ => same_tokens(&tokens(seed), &tokens(mutated)),
    }
}

/// Where `mutated` differs from `seed`: `…before[seed's bytes → mutated bytes]after…`.
fn change(seed: &[u8], mutated: &[u8]) -> String {
    let prefix = seed.iter().zip(mutated).take_while(|(a, b)| a == b).count();
    let suffix = seed[prefix..]
        .iter()
        .rev()
        .zip(mutated[prefix..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let show = |bytes: &[u8]| format!("{:?}", String::from_utf8_lossy(bytes));
    let before = &seed[prefix.saturating_sub(30)..prefix];
    let after = &seed[seed.len() - suffix..][..suffix.min(30)];
    format!(
        "{} [{} -> {}] {}",
        show(before),
        show(&seed[prefix..seed.len() - suffix]),
        show(&mutated[prefix..mutated.len() - suffix]),
        show(after)
    )
}

/// The `Debug` text of a reading, what two readings are compared by.
fn said(reading: &Option<Reading>) -> Option<String> {
    reading.as_ref().map(|reading| format!("{reading:?}"))
}

/// The seed files of a target, sorted, so every run mutates the same inputs.
fn seeds(target: &Target) -> Vec<Vec<u8>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["tests/data", "maps", "assets"] {
        files_under(&root.join(dir), &mut files);
    }
    files
        .into_iter()
        .filter(|path| {
            let name = path.to_string_lossy();
            target.seeds.iter().any(|end| name.ends_with(end))
                && path.metadata().is_ok_and(|m| m.len() <= MAX_SEED_BYTES)
        })
        .filter_map(|path| std::fs::read(path).ok())
        .collect()
}

/// Texts that break readers: extreme numbers, structure characters, huge sizes.
const INTERESTING: [&[u8]; 14] = [
    b"1e308",
    b"-1e308",
    b"NaN",
    b"18446744073709551616",
    b"-1",
    b"0",
    b"4096",
    b"\"",
    b"{",
    b"[",
    b",",
    b"\n",
    b"999999999",
    b": ",
];

/// One mutation of `seed`.
fn mutate(seed: &[u8], mix: &mut Mix) -> Vec<u8> {
    let mut data = seed.to_vec();
    for _ in 0..=mix.below(3) {
        let at = mix.below(data.len() + 1);
        match mix.below(6) {
            0 if !data.is_empty() => {
                let at = at.min(data.len() - 1);
                data[at] ^= 1 << mix.below(8);
            }
            1 => {
                let word = INTERESTING[mix.below(INTERESTING.len())];
                data.splice(at..at, word.iter().copied());
            }
            2 => {
                let end = (at + 1 + mix.below(16)).min(data.len());
                data.drain(at.min(end)..end);
            }
            3 => {
                let end = (at + 1 + mix.below(64)).min(data.len());
                let span: Vec<u8> = data[at.min(end)..end].to_vec();
                data.splice(at..at, span);
            }
            4 => data.truncate(at),
            _ => {
                // Replace a digit run with an interesting number.
                if let Some(start) = data[at.min(data.len())..]
                    .iter()
                    .position(u8::is_ascii_digit)
                    .map(|p| p + at)
                {
                    let end = data[start..]
                        .iter()
                        .position(|b| !b.is_ascii_digit())
                        .map_or(data.len(), |p| p + start);
                    let word = INTERESTING[mix.below(7)];
                    data.splice(start..end, word.iter().copied());
                }
            }
        }
    }
    data
}

#[test]
fn every_fuzz_target_survives_its_seeds_and_their_mutations() {
    let max_inputs = budget("DIACO_FUZZ_INPUTS", INPUTS_PER_TARGET as u64) as usize;
    let max_time = Duration::from_secs(budget("DIACO_FUZZ_SECONDS", SECONDS_PER_TARGET));
    // Another sequence of mutations for a fresh run; CI always runs the same one.
    let sequence = budget("DIACO_FUZZ_SEED", 0xD1AC0);
    let mut report = Vec::new();
    let mut garbage = Vec::new();
    for &target in TARGETS {
        let seeds = seeds(&target);
        assert!(!seeds.is_empty(), "{}: no seed files", target.name);
        let seed_readings: Vec<Option<String>> =
            seeds.iter().map(|seed| said(&(target.run)(seed))).collect();
        let accepted = seed_readings.iter().flatten().count();
        let check_garbage = !READS_ALIKE_BY_DESIGN.contains(&target.name);
        assert!(
            accepted > 0,
            "{}: none of its {} seeds is accepted, so mutations would not reach the reader's depth",
            target.name,
            seeds.len()
        );
        let mut mix = Mix(sequence);
        let started = Instant::now();
        let mut inputs = seeds.len();
        while inputs < max_inputs && started.elapsed() < max_time {
            let index = mix.below(seeds.len());
            let seed = &seeds[index];
            let data = mutate(seed, &mut mix);
            let outcome = std::panic::catch_unwind(|| (target.run)(&data));
            let Ok(reading) = outcome else {
                panic!(
                    "{}: input {inputs} panicked: {:?}",
                    target.name,
                    String::from_utf8_lossy(&data)
                );
            };
            if check_garbage
                && seed_readings[index].is_some()
                && said(&reading) == seed_readings[index]
                && !says_the_same(&target, seed, &data)
            {
                garbage.push(format!(
                    "{}: input {inputs} reads as its seed {index} though it changes {}",
                    target.name,
                    change(seed, &data)
                ));
            }
            inputs += 1;
        }
        report.push(format!(
            "{} {inputs} ({accepted} seeds accepted)",
            target.name
        ));
    }
    eprintln!("fuzz smoke: {}", report.join(", "));
    assert!(
        garbage.is_empty(),
        "{} inputs with accepted garbage, the first ones:\n{}",
        garbage.len(),
        garbage[..garbage.len().min(4000)].join("\n")
    );
}

/// The parent of an AFL queue entry (`id:000123,src:000045,…`; a splice names two, the first
/// is the one it was mutated from), or `None` for a seed (`orig:`).
fn afl_parent(name: &str) -> Option<usize> {
    let source = name.split(',').find_map(|part| part.strip_prefix("src:"))?;
    source.split('+').next()?.parse().ok()
}

/// The accepted-garbage check over the corpora of AFL campaigns (`scripts/fuzz.sh`): every
/// queue entry against the entry it was mutated from. Run it after a campaign with
/// `DIACO_FUZZ_QUEUES=fuzz/out cargo test --release --test fuzz_smoke -- --ignored`.
#[test]
#[ignore = "needs the output of AFL campaigns: DIACO_FUZZ_QUEUES=fuzz/out"]
fn afl_corpora_hold_no_accepted_garbage() {
    let root = PathBuf::from(std::env::var("DIACO_FUZZ_QUEUES").expect("DIACO_FUZZ_QUEUES"));
    let mut garbage = Vec::new();
    let mut report = Vec::new();
    for &target in TARGETS {
        if READS_ALIKE_BY_DESIGN.contains(&target.name) {
            continue;
        }
        let Ok(entries) = std::fs::read_dir(root.join(target.name).join("default/queue")) else {
            continue;
        };
        let mut queue: Vec<(usize, String, Vec<u8>)> = entries
            .filter_map(Result::ok)
            .filter(|entry| entry.path().is_file())
            .filter_map(|entry| {
                let name = entry.file_name().to_string_lossy().into_owned();
                let id = name.strip_prefix("id:")?.get(..6)?.parse().ok()?;
                Some((id, name, std::fs::read(entry.path()).ok()?))
            })
            .collect();
        queue.sort_by_key(|(id, _, _)| *id);
        let readings: Vec<Option<String>> = queue
            .iter()
            .map(|(_, _, data)| said(&(target.run)(data)))
            .collect();
        let index_of = |id: usize| queue.iter().position(|(entry, _, _)| *entry == id);
        for (index, (_, name, data)) in queue.iter().enumerate() {
            let Some(parent) = afl_parent(name).and_then(index_of) else {
                continue;
            };
            if readings[index].is_some()
                && readings[index] == readings[parent]
                && !says_the_same(&target, &queue[parent].2, data)
            {
                garbage.push(format!(
                    "{}: {name} reads as its parent though it changes {}",
                    target.name,
                    change(&queue[parent].2, data)
                ));
            }
        }
        report.push(format!("{} {}", target.name, queue.len()));
    }
    eprintln!("AFL corpora: {}", report.join(", "));
    assert!(
        garbage.is_empty(),
        "{} entries with accepted garbage:\n{}",
        garbage.len(),
        garbage[..garbage.len().min(40)].join("\n")
    );
}
