//! Helpers shared by the integration tests: running the `diaco` binary from the repository
//! root and finding files in the repository.

#![allow(
    dead_code,
    reason = "each test file uses the helpers it needs; the others are unused there"
)]

pub mod app;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `diaco` binary with `args` from the repository root.
pub fn diaco(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| panic!("the diaco binary does not run: {e}"))
}

/// The standard output of a run that succeeded (the test fails with its exit code and
/// standard error otherwise).
pub fn success_stdout(output: &Output) -> &[u8] {
    assert!(
        output.status.success(),
        "exit {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    &output.stdout
}

/// The one JSON object a run that succeeded printed.
pub fn json_of(output: &Output) -> serde_json::Value {
    serde_json::from_slice(success_stdout(output))
        .unwrap_or_else(|e| panic!("stdout is not one JSON object: {e}"))
}

/// A path inside the repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A small deterministic generator (SplitMix64) for the fuzz tests' mutations.
pub struct Mix(pub u64);

impl Mix {
    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// The frames of the GIF at `path` as RGBA bytes, each with its delay in hundredths of a
/// second.
pub fn gif_frames(path: &Path) -> Vec<(u16, Vec<u8>)> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let file = std::fs::File::open(path)
        .unwrap_or_else(|e| panic!("{}: cannot open: {e}", path.display()));
    let mut decoder = options
        .read_info(file)
        .unwrap_or_else(|e| panic!("{}: not a GIF: {e}", path.display()));
    let mut frames = Vec::new();
    while let Some(frame) = decoder
        .read_next_frame()
        .unwrap_or_else(|e| panic!("{}: a bad frame: {e}", path.display()))
    {
        frames.push((frame.delay, frame.buffer.to_vec()));
    }
    frames
}

/// Fails unless every run of `summaries` (an ensemble of `what` walking the steering preset)
/// completed tilted less than `max_tilt_deg`, their yaws (of the commanded turn) average 95–105 %
/// (the paper's band) and each is within 90–110 %.
pub fn assert_turns_in_band(what: &str, summaries: &[diaco::sim::Summary], max_tilt_deg: f64) {
    let percents: Vec<f64> = summaries
        .iter()
        .map(|summary| {
            assert_eq!(
                summary.status,
                diaco::sim::Status::Completed,
                "{what}: {summary:?}"
            );
            assert!(summary.max_tilt_deg < max_tilt_deg, "{what}: {summary:?}");
            summary.yaw_ratio_percent.unwrap_or(f64::NAN)
        })
        .collect();
    let mean = percents.iter().sum::<f64>() / percents.len() as f64;
    assert!(
        (95.0..=105.0).contains(&mean),
        "{what}: mean {mean:.1} % of {percents:?}"
    );
    for percent in &percents {
        assert!((90.0..=110.0).contains(percent), "{what}: {percents:?}");
    }
}

/// The summaries of `plan` run with `config` at the four corners of the steering ensemble,
/// its kp ± 10 × its friction ± 0.01 (2990/3010 × 0.89/0.91 at the defaults,
/// docs/simulation.md), all four at once.
pub fn steering_corners(
    plan: &diaco::gait::GaitPlan,
    config: diaco::sim::SimConfig,
) -> Vec<diaco::sim::Summary> {
    let (kp, friction) = (config.kp, config.friction);
    let ensemble = [
        (kp - 10.0, friction - 0.01),
        (kp - 10.0, friction + 0.01),
        (kp + 10.0, friction - 0.01),
        (kp + 10.0, friction + 0.01),
    ];
    std::thread::scope(|scope| {
        let runs: Vec<_> = ensemble
            .iter()
            .map(|&(kp, friction)| {
                let config = diaco::sim::SimConfig {
                    kp,
                    friction,
                    ..config
                };
                scope.spawn(move || diaco::sim::simulate(plan, None, &config, &mut |_| {}))
            })
            .collect();
        runs.into_iter()
            .map(|run| match run.join() {
                Ok(Ok(run)) => run.summary,
                Ok(Err(error)) => panic!("the run failed: {error}"),
                Err(_) => panic!("the run panicked"),
            })
            .collect()
    })
}
