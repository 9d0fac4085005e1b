//! `diaco gui [MAP]` (and `diaco` alone): opens DIACO Studio.

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `diaco gui`.
#[derive(Debug, Args)]
pub struct GuiArgs {
    /// A map to open instead of the built-in default (Liu 2017, 20×20).
    pub map: Option<PathBuf>,
}

/// Opens the app and waits until its window closes.
pub fn run(args: &GuiArgs) -> Result<(), CliError> {
    crate::app::run_native(args.map.as_deref()).map_err(CliError::Failed)
}
