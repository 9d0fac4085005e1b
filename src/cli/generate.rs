//! `diaco generate KIND OUT`: writes a seeded map — a maze with corridors of any width, or
//! random obstacles — in any writable format.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::map::formats::{MapFormat, save_map};
use crate::map::generate::{random_obstacles, wide_maze};

use super::CliError;
use super::args::parse_sides;

/// What `diaco generate` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MapKind {
    /// A perfect maze whose corridors and walls are `--corridor` cells wide; start upper left,
    /// goal lower right.
    Maze,
    /// Obstacles dropped at random with density `--density`; start and goal in the corners.
    Random,
}

/// Arguments of `diaco generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// What to draw.
    pub kind: MapKind,
    /// The output file, in any format `MapFormat::FILES` writes.
    #[arg(help = format!(
        "The output file: {} (ROS with a .pgm beside it)",
        MapFormat::help_list(true)
    ))]
    pub out: PathBuf,
    /// Width × height in cells, e.g. 512x512 (1 to 4096 each).
    #[arg(long, default_value = "64x64", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Corridor (and wall) width of a maze, in cells.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub corridor: u32,
    /// Share of obstacle cells of a random map, from 0 to 0.9.
    #[arg(long, default_value_t = 0.2)]
    pub density: f64,
    /// The random seed: the same seed draws the same map.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Parses `WIDTHxHEIGHT` in cells, each side from 1 to [`MAX_SIDE`].
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    parse_sides(text, MAX_SIDE, "cells").map(|[w, h]| (w, h))
}

/// The longest side a map may have, in cells.
const MAX_SIDE: u32 = crate::map::MAX_SIDE as u32;

/// Runs `diaco generate`.
pub fn run(args: &GenerateArgs) -> Result<(), CliError> {
    if !MapFormat::from_extension(&args.out).is_some_and(MapFormat::is_writable) {
        return Err(CliError::BadInput(format!(
            "{}: cannot write this format (write .json, .map or .yaml/.yml)",
            args.out.display()
        )));
    }
    if !(0.0..=0.9).contains(&args.density) {
        return Err(CliError::BadInput(format!(
            "--density {}: expected a share from 0 to 0.9",
            args.density
        )));
    }
    let (width, height) = (args.size.0 as usize, args.size.1 as usize);
    let map = match args.kind {
        MapKind::Maze => wide_maze(width, height, args.corridor as usize, args.seed),
        MapKind::Random => random_obstacles(width, height, args.density, args.seed),
    }
    .map_err(|e| CliError::BadInput(format!("--size: {e}")))?;
    let written = save_map(&map, &args.out)?;
    for written in written {
        eprintln!("wrote {}", written.display());
    }
    Ok(())
}
