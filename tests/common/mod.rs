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

/// A path inside the repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}
