//! Arguments shared by several subcommands.

use std::path::PathBuf;
use std::str::FromStr;

use clap::{Args, ValueEnum};

use crate::map::formats::{LoadOptions, load_map};
use crate::map::{Cell, FileError, GridMap, MoveRule};
use crate::plan::astar::astar;
use crate::plan::colony::Colony;
use crate::plan::params::Parameters;

use super::CliError;

/// A cell given on the command line as `COL,ROW`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellArg(pub Cell);

impl FromStr for CellArg {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let Some((col, row)) = text.split_once(',') else {
            return Err(format!("expected COL,ROW, found {text:?}"));
        };
        let parse = |part: &str, what: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| format!("{what} must be a non-negative whole number, found {part:?}"))
        };
        Ok(CellArg(Cell::new(
            parse(col, "column")?,
            parse(row, "row")?,
        )))
    }
}

/// A map file and the flags that complete what its format lacks.
#[derive(Debug, Clone, Args)]
pub struct MapArgs {
    /// The map file: our .json, a MovingAI .map, a ROS .yaml, a .png image or a literature .json.
    pub map: PathBuf,
    /// Start cell as COL,ROW (column from the left, row from the top, both from 0).
    #[arg(long, value_name = "C,R")]
    pub start: Option<CellArg>,
    /// Goal cell as COL,ROW.
    #[arg(long, value_name = "C,R")]
    pub goal: Option<CellArg>,
    /// PNG import: pixels darker than this (mean of R, G, B, 0–255) are obstacles.
    #[arg(long, default_value_t = 128, value_name = "0-255")]
    pub threshold: u8,
    /// PNG import: read the grey level of free pixels as terrain costs (white 1, the
    /// threshold's grey 9).
    #[arg(long)]
    pub png_costs: bool,
    /// ROS maps in `scale` mode: cells between the thresholds are terrain of cost 2–9 instead
    /// of obstacles.
    #[arg(long)]
    pub ros_scale_costs: bool,
}

impl MapArgs {
    /// The arguments of a map file given by another command's flag: `start` and `goal` from
    /// that command, every import option at its default.
    pub fn with_endpoints(map: PathBuf, start: Option<CellArg>, goal: Option<CellArg>) -> Self {
        let defaults = LoadOptions::default();
        Self {
            map,
            start,
            goal,
            threshold: defaults.png_threshold,
            png_costs: defaults.png_costs,
            ros_scale_costs: defaults.ros_scale_costs,
        }
    }

    /// Loads the map, prints its warnings on stderr and applies `--start` / `--goal`; tells
    /// where the endpoints went when the format has none and no flag gave them.
    pub fn load(&self) -> Result<GridMap, CliError> {
        self.load_inner(true)
    }

    /// Loads the map for work that needs no start or goal (scenario files bring their own).
    pub fn load_without_endpoints(&self) -> Result<GridMap, CliError> {
        self.load_inner(false)
    }

    fn load_inner(&self, uses_endpoints: bool) -> Result<GridMap, CliError> {
        let options = LoadOptions {
            png_threshold: self.threshold,
            png_costs: self.png_costs,
            ros_scale_costs: self.ros_scale_costs,
        };
        let loaded = load_map(&self.map, &options)?;
        let warn = |text: &str| eprintln!("warning: {}: {text}", self.map.display());
        loaded.warnings.iter().for_each(|w| warn(w));
        let has_override = self.start.is_some() || self.goal.is_some();
        if let Some(note) = loaded
            .endpoints_note()
            .filter(|_| uses_endpoints && !has_override)
        {
            warn(&note);
        }
        let mut map = loaded.map;
        let bad_flag = |flag: &str, reason: String| {
            CliError::BadInput(FileError::whole(&self.map, format!("{flag}: {reason}")).to_string())
        };
        if let Some(CellArg(cell)) = self.start {
            map.set_start(cell)
                .map_err(|e| bad_flag("--start", e.to_string()))?;
        }
        if let Some(CellArg(cell)) = self.goal {
            map.set_goal(cell)
                .map_err(|e| bad_flag("--goal", e.to_string()))?;
        }
        Ok(map)
    }
}

/// One `--set NAME=VALUE`, split and trimmed.
pub fn split_setting(setting: &str) -> Result<(&str, &str), CliError> {
    setting
        .split_once('=')
        .map(|(name, value)| (name.trim(), value.trim()))
        .ok_or_else(|| CliError::BadInput(format!("--set {setting:?}: expected NAME=VALUE")))
}

/// The value of `--set turn_deg=…`, the total turn of the `steering` preset (the only preset
/// that takes it).
pub fn steering_turn_deg(value: &str, steering: bool) -> Result<f64, CliError> {
    if !steering {
        return Err(CliError::BadInput(
            "--set turn_deg applies only to --preset steering".to_owned(),
        ));
    }
    crate::settings::number(value).map_err(|e| CliError::BadInput(format!("--set turn_deg: {e}")))
}

/// The planners whose path `diaco gait` and `diaco simulate` walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RouteAlgorithm {
    /// A*: the optimal grid path.
    Astar,
    /// DIACO with the paper's six improvements (seeded by --seed).
    Diaco,
    /// DIACO with ours too (straightening, backtracking): the optimum in almost every run.
    #[value(name = "diaco+")]
    DiacoPlus,
}

impl RouteAlgorithm {
    /// The name used in the JSON output.
    pub fn name(self) -> &'static str {
        match self {
            RouteAlgorithm::Astar => "astar",
            RouteAlgorithm::Diaco => "diaco",
            RouteAlgorithm::DiacoPlus => "diaco+",
        }
    }
}

/// Parses `WIDTHxHEIGHT` (or `WIDTHXHEIGHT`), each side from 1 to `max` `unit`.
pub fn parse_sides(text: &str, max: u32, unit: &str) -> Result<[u32; 2], String> {
    let Some((w, h)) = text.split_once(['x', 'X']) else {
        return Err(format!("expected WIDTHxHEIGHT, found {text:?}"));
    };
    let side = |part: &str| {
        part.trim()
            .parse::<u32>()
            .ok()
            .filter(|side| (1..=max).contains(side))
            .ok_or_else(|| format!("{part:?} is not a side of 1..={max} {unit}"))
    };
    Ok([side(w)?, side(h)?])
}

/// The grid path from the map's start to its goal with the chosen planner.
pub fn plan_route(
    map: &GridMap,
    algo: RouteAlgorithm,
    seed: u64,
    corner_cutting: bool,
) -> Result<Vec<Cell>, CliError> {
    let path = match algo {
        RouteAlgorithm::Astar => astar(
            map,
            map.start(),
            map.goal(),
            MoveRule::from_corner_cutting(corner_cutting),
        ),
        RouteAlgorithm::Diaco | RouteAlgorithm::DiacoPlus => {
            let mut params = Parameters::for_algorithm(algo.name())
                .map_err(|e| CliError::BadInput(e.to_string()))?;
            params.allow_corner_cutting = corner_cutting;
            let result = Colony::new(map, params.clone())
                .map_err(|e| CliError::BadInput(format!("{}: {e}", map.name())))?
                .run(seed);
            if result.best.is_none()
                && let Some(optimum) = astar(map, map.start(), map.goal(), params.move_rule())
            {
                return Err(CliError::NoAntArrived(format!(
                    "{}: {}",
                    map.name(),
                    crate::plan::colony::no_ant_arrived(
                        result.history.iterations.len(),
                        optimum.cost(map)
                    )
                )));
            }
            result.best
        }
    };
    path.map(|path| path.cells).ok_or_else(|| {
        CliError::NoPath(format!(
            "{}: no path from start {} to goal {}",
            map.name(),
            map.start(),
            map.goal()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_arguments() {
        assert_eq!("3,4".parse::<CellArg>(), Ok(CellArg(Cell::new(3, 4))));
        assert!("3".parse::<CellArg>().is_err());
        assert!("-1,2".parse::<CellArg>().is_err());
    }
}
