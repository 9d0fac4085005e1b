//! `diaco convert IN OUT`: converts a map between formats.

use std::path::PathBuf;

use clap::Args;

use crate::map::formats::{MapFormat, save_map};

use super::{CliError, MapArgs};

/// Arguments of `diaco convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The input map and its start/goal flags.
    #[command(flatten)]
    pub input: MapArgs,
    /// The output file, in any format `MapFormat::FILES` writes.
    #[arg(help = format!(
        "The output file: {} (ROS with a .pgm beside it)",
        MapFormat::help_list(true)
    ))]
    pub out: PathBuf,
    /// Cell size in metres for the output (default: the input's, 1 m where the format has none).
    #[arg(long, value_name = "METRES")]
    pub cell_size: Option<f64>,
    /// A new name for the map.
    #[arg(long)]
    pub name: Option<String>,
}

/// Runs `diaco convert`.
pub fn run(args: &ConvertArgs) -> Result<(), CliError> {
    if !MapFormat::from_extension(&args.out).is_some_and(MapFormat::is_writable) {
        return Err(CliError::BadInput(format!(
            "{}: cannot write this format (write .json, .map or .yaml/.yml)",
            args.out.display()
        )));
    }
    let mut map = args.input.load()?;
    if let Some(size) = args.cell_size {
        map.set_cell_size_m(size)
            .map_err(|e| CliError::BadInput(format!("--cell-size: {e}")))?;
    }
    if let Some(name) = &args.name {
        map.set_name(name.clone());
    }
    let written = save_map(&map, &args.out)?;
    for written in written {
        eprintln!("wrote {}", written.display());
    }
    Ok(())
}
