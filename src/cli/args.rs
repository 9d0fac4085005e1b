//! Arguments shared by several subcommands.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use clap::Args;

use crate::file_error::FileError;
use crate::gait::GaitParams;
use crate::gait::preset::Preset;
use crate::map::clearance::Inflation;
use crate::map::formats::{LoadOptions, MapFormat, load_map};
use crate::map::{Cell, GridMap};
use crate::path::read_path_file;
use crate::robot::Robot;
use crate::walk::route::RobotMap;
use crate::walk::{Footprint, Route, RouteError, RoutePlanner, RouteRequest, WalkError, WalkSpec};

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
    /// The map file, in any format `MapFormat::FILES` reads.
    #[arg(help = format!("The map file: {}", MapFormat::help_list(false)))]
    pub map: PathBuf,
    /// Start cell as COL,ROW (column from the left, row from the top, both from 0).
    #[arg(long, value_name = "C,R")]
    pub start: Option<CellArg>,
    /// Goal cell as COL,ROW.
    #[arg(long, value_name = "C,R")]
    pub goal: Option<CellArg>,
    /// PNG import: pixels darker than this (mean of R, G, B, 0–255) are obstacles.
    #[arg(long, default_value_t = MapArgs::DEFAULT_THRESHOLD, value_name = "0-255")]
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
    /// The PNG threshold unless `--threshold` says otherwise.
    pub const DEFAULT_THRESHOLD: u8 = 128;

    /// The arguments of a map file given by another command's flag: `start` and `goal` from
    /// that command, every import option at its default.
    pub fn with_endpoints(map: PathBuf, start: Option<CellArg>, goal: Option<CellArg>) -> Self {
        let defaults = LoadOptions::default();
        Self {
            map,
            start,
            goal,
            threshold: Self::DEFAULT_THRESHOLD,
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
            .endpoints_note("set them with --start/--goal")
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
    let mut turn_deg = 0.0;
    crate::walk::TURN_DEG
        .set_text(&mut turn_deg, value)
        .map_err(|e| CliError::BadInput(format!("--set turn_deg: {e}")))?;
    Ok(turn_deg)
}

/// What `gait`, `simulate` and `render` walk on: the map, its endpoints, and the planner and
/// seed of the path (flattened into each command; the command says which are required).
#[derive(Debug, Clone, Args)]
pub struct WalkArgs {
    /// The map to walk: a path is planned on it from its start to its goal.
    #[arg(long, value_name = "MAP")]
    pub map: Option<PathBuf>,
    /// Start cell as COL,ROW (with --map).
    #[arg(long, value_name = "C,R", requires = "map")]
    pub start: Option<CellArg>,
    /// Goal cell as COL,ROW (with --map).
    #[arg(long, value_name = "C,R", requires = "map")]
    pub goal: Option<CellArg>,
    /// The planner of the path: astar (optimal), diaco (the paper's six improvements, seeded)
    /// or diaco+ (ours too: the optimum in almost every run).
    #[arg(long, value_name = "PLANNER", default_value = "diaco", value_parser = parse_planner)]
    pub algo: RoutePlanner,
    /// The random seed of the DIACO planners.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// What the path is planned for: robot (the robot's inscribed radius plus the clearance is
    /// a wall band around every obstacle, and nav2's inflation cost keeps the path in the middle
    /// of the free space: the default on maps with cells narrower than the robot, SLAM maps) or
    /// point (the default on grids whose cells are as wide as the robot — the paper's 1 m
    /// grids — and of --preset avoidance, whose 1 m corridors the band would close).
    #[arg(long, value_name = "robot|point", value_parser = parse_footprint)]
    pub footprint: Option<Footprint>,
}

/// `--footprint` and `--robot` of the commands that plan for a point by default (`plan`,
/// `compare`): the paper's grids and the MovingAI optima stay exact unless the robot is asked
/// for.
#[derive(Debug, Clone, Args)]
pub struct FootprintArgs {
    /// What the path is planned for: point (the default: the paper's grids and the MovingAI
    /// optima stay exact) or robot (the robot's inscribed radius plus the default clearance is
    /// a wall band around every obstacle, and nav2's inflation cost keeps the path in the
    /// middle of the free space: the path `gait` and `simulate` walk).
    #[arg(long, value_name = "point|robot", value_parser = parse_footprint)]
    pub footprint: Option<Footprint>,
    /// With --footprint robot: a robot model file instead of the built-in one.
    #[arg(long, value_name = "FILE", requires = "footprint")]
    pub robot: Option<PathBuf>,
}

impl FootprintArgs {
    /// The robot's planning map of `map`, or `None` for a point (the default). Refused when
    /// the start or the goal has no room for the robot (exit 3).
    pub fn robot_map(&self, map: &GridMap) -> Result<Option<RobotMap>, CliError> {
        self.inflation()?
            .map(|inflation| RobotMap::new(map, inflation))
            .transpose()
            .map_err(CliError::from)
    }

    /// The room the robot needs (its inscribed radius plus the default clearance and
    /// inflation), or `None` for a point (the default).
    pub fn inflation(&self) -> Result<Option<Inflation>, CliError> {
        if self.footprint.unwrap_or(Footprint::Point) == Footprint::Point {
            return Ok(None);
        }
        let robot = super::robot::load_robot(self.robot.as_deref())?;
        Ok(Footprint::Robot.inflation(&robot, &GaitParams::default()))
    }
}

/// The value of `--footprint`.
pub fn parse_footprint(name: &str) -> Result<Footprint, String> {
    name.parse()
}

fn parse_planner(name: &str) -> Result<RoutePlanner, String> {
    name.parse()
}

/// The value of `--preset`: one of the paper's experiments.
pub fn parse_preset(name: &str) -> Result<Preset, String> {
    Preset::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|preset| preset.name()).collect();
        format!("unknown preset {name:?} (known: {})", names.join(", "))
    })
}

impl WalkArgs {
    /// The map of `--map` with `--start`/`--goal` applied, or `None` without `--map`.
    pub fn load_map(&self) -> Result<Option<GridMap>, CliError> {
        self.map
            .as_ref()
            .map(|map| MapArgs::with_endpoints(map.clone(), self.start, self.goal).load())
            .transpose()
    }

    /// The map of `--map`, or the avoidance preset's built-in one without it.
    pub fn map_or_avoidance(&self) -> Result<GridMap, CliError> {
        match self.load_map()? {
            Some(map) => Ok(map),
            None => crate::map::examples::avoidance_map().map_err(|e| {
                CliError::Failed(format!(
                    "the avoidance preset's built-in map is invalid: {e}"
                ))
            }),
        }
    }

    /// The path walked on `map`: read from `path_file` (which must have been planned on it),
    /// or planned with `--algo` and `--seed`.
    pub fn route(
        &self,
        map: &GridMap,
        path_file: Option<&Path>,
        corner_cutting: bool,
        footprint: Option<Inflation>,
    ) -> Result<Route, CliError> {
        let Some(path_file) = path_file else {
            return Ok(Route::Plan(RouteRequest {
                planner: self.algo,
                seed: self.seed,
                corner_cutting,
                footprint,
            }));
        };
        let file = read_path_file(path_file, map)?;
        if file.map != map.name() {
            eprintln!(
                "warning: {}: planned on map {:?}, walked on map {:?}",
                path_file.display(),
                file.map,
                map.name()
            );
        }
        Ok(Route::File {
            path_file: path_file.to_path_buf(),
            cells: file.cells,
        })
    }

    /// What the path on `map` is planned for: `--footprint`, or without it
    /// [`Footprint::default_for`] — except in the avoidance experiment, which walks the paper's
    /// 1 m corridors as the paper does, for a point (the robot's band would close them).
    pub fn footprint(&self, preset: Option<Preset>, map: &GridMap, robot: &Robot) -> Footprint {
        self.footprint
            .unwrap_or(if preset == Some(Preset::Avoidance) {
                Footprint::Point
            } else {
                Footprint::default_for(map, robot)
            })
    }

    /// The walk of `robot` with `params` on the map of `--map` (or the avoidance preset's), as
    /// the experiment `preset`.
    pub fn on_map(
        &self,
        preset: Option<Preset>,
        path_file: Option<&Path>,
        corner_cutting: bool,
        (robot, params): (&Robot, &GaitParams),
    ) -> Result<WalkSpec, CliError> {
        let map = self.map_or_avoidance()?;
        let footprint = self.footprint(preset, &map, robot).inflation(robot, params);
        let route = self.route(&map, path_file, corner_cutting, footprint)?;
        Ok(WalkSpec::OnMap {
            map: Box::new(map),
            map_file: self.map.clone(),
            route,
            preset,
        })
    }
}

/// A path that cannot be planned: refused input, no path (exit 3) or no ant arrived (exit 4).
impl From<RouteError> for CliError {
    fn from(error: RouteError) -> Self {
        match error {
            RouteError::Refused(text) => CliError::BadInput(text),
            RouteError::NoPath(text) => CliError::NoPath(text),
            RouteError::NoAntArrived(text) => CliError::NoAntArrived(text),
            RouteError::NoRoom(no_room) => CliError::NoPath(no_room.message),
        }
    }
}

/// A walk that cannot be planned: its path's error, or a gait from the user's parameters,
/// path or robot (bad input).
impl From<WalkError> for CliError {
    fn from(error: WalkError) -> Self {
        match error {
            WalkError::Route(error) => error.into(),
            WalkError::Gait(error) => CliError::BadInput(error.to_string()),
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
