//! The CI smoke run of every fuzz target (`diaco::fuzz`): its seed files from `tests/data/`,
//! `maps/` and `assets/`, then deterministic mutations of them (bit flips, interesting bytes
//! and numbers, deleted, duplicated and truncated spans) for a bounded number of inputs and
//! seconds per target. A panic anywhere fails the test with the target and the input's recipe.
//! Long coverage-guided campaigns run with `scripts/fuzz.sh TARGET SECONDS` (cargo-afl).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use diaco::fuzz::{TARGETS, Target};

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

/// A small deterministic generator (SplitMix64).
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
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
    let mut report = Vec::new();
    for target in TARGETS {
        let seeds = seeds(&target);
        assert!(!seeds.is_empty(), "{}: no seed files", target.name);
        let accepted = seeds.iter().filter(|seed| (target.run)(seed)).count();
        assert!(
            accepted > 0,
            "{}: none of its {} seeds is accepted, so mutations would not reach the reader's depth",
            target.name,
            seeds.len()
        );
        let mut mix = Mix(0xD1AC0);
        let started = Instant::now();
        let mut inputs = seeds.len();
        while inputs < max_inputs && started.elapsed() < max_time {
            let seed = &seeds[mix.below(seeds.len())];
            let data = mutate(seed, &mut mix);
            let outcome = std::panic::catch_unwind(|| (target.run)(&data));
            assert!(
                outcome.is_ok(),
                "{}: input {inputs} panicked: {:?}",
                target.name,
                String::from_utf8_lossy(&data)
            );
            inputs += 1;
        }
        report.push(format!(
            "{} {inputs} ({accepted} seeds accepted)",
            target.name
        ));
    }
    eprintln!("fuzz smoke: {}", report.join(", "));
}
