//! The path a walk on a map follows: planned from the map's start to its goal by A* or one
//! of the DIACO presets — for a point, or for the robot's footprint on the map's inflated
//! configuration space — with the same words for "no path", "no ant arrived" and "the robot
//! does not fit" everywhere.

use std::str::FromStr;

use crate::gait::GaitParams;
use crate::map::clearance::{ClearanceField, Inflation, widest_path};
use crate::map::{Cell, GridMap, MoveRule};
use crate::plan::astar::astar;
use crate::plan::colony::{Colony, no_ant_arrived};
use crate::plan::params::Parameters;
use crate::robot::Robot;

/// The planners a walk's path can come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RoutePlanner {
    /// A*: the optimal grid path.
    Astar,
    /// DIACO with the paper's six improvements (seeded).
    #[default]
    Diaco,
    /// DIACO with ours too (straightening, backtracking, the large-map switches): the optimum
    /// in almost every run.
    DiacoPlus,
}

impl RoutePlanner {
    /// Every planner, in the order the help lists them.
    pub const ALL: [RoutePlanner; 3] = [
        RoutePlanner::Astar,
        RoutePlanner::Diaco,
        RoutePlanner::DiacoPlus,
    ];

    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            RoutePlanner::Astar => "astar",
            RoutePlanner::Diaco => "diaco",
            RoutePlanner::DiacoPlus => "diaco+",
        }
    }
}

impl FromStr for RoutePlanner {
    type Err = String;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|planner| planner.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
                format!("unknown planner {name:?} (known: {})", names.join(", "))
            })
    }
}

/// What a path is planned for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Footprint {
    /// The robot's outline: its inscribed radius plus the clearance is a wall band around
    /// every obstacle, and the inflation cost keeps the path in the middle of the free space.
    Robot,
    /// A point, as the paper's grids and the MovingAI optima have it.
    Point,
}

impl Footprint {
    /// Both, in the order the help lists them.
    pub const ALL: [Footprint; 2] = [Footprint::Robot, Footprint::Point];

    /// The name on the command line and in files.
    pub const fn name(self) -> &'static str {
        match self {
            Footprint::Robot => "robot",
            Footprint::Point => "point",
        }
    }

    /// What a walk on `map` is planned for when nobody said: the robot on maps finer than it
    /// (SLAM maps, 0.05 m cells), a point on grids whose cells are as wide as the robot (the
    /// paper's 1 m grids, each cell a place the robot stands on, walked as the paper walks
    /// them: the band would close their 1 m corridors).
    pub fn default_for(map: &GridMap, robot: &Robot) -> Self {
        if map.cell_size_m() >= 2.0 * robot.inscribed_radius_m() {
            Footprint::Point
        } else {
            Footprint::Robot
        }
    }

    /// The room `robot` needs with the clearance and inflation of `params`, or `None` for a
    /// point.
    pub fn inflation(self, robot: &Robot, params: &GaitParams) -> Option<Inflation> {
        match self {
            Footprint::Point => None,
            Footprint::Robot => Some(Inflation {
                lethal_m: robot.inscribed_radius_m() + params.clearance_m,
                radius_m: params.inflation_radius_m,
                cost_scaling: params.cost_scaling,
            }),
        }
    }
}

impl FromStr for Footprint {
    type Err = String;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|footprint| footprint.name() == name)
            .ok_or_else(|| format!("unknown footprint {name:?} (known: robot, point)"))
    }
}

/// How a walk's path is planned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteRequest {
    /// The planner.
    pub planner: RoutePlanner,
    /// The seed of the DIACO planners.
    pub seed: u64,
    /// Whether the path may cut obstacle corners diagonally.
    pub corner_cutting: bool,
    /// The room the robot needs (`None`: plan for a point, as the paper and the benchmarks do).
    pub footprint: Option<Inflation>,
}

/// Why no path was planned.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RouteError {
    /// The planner's parameters or the map were refused.
    #[error("{0}")]
    Refused(String),
    /// The goal cannot be reached from the start.
    #[error("{0}")]
    NoPath(String),
    /// A path exists (A* finds one) but no ant of the colony reached the goal.
    #[error("{0}")]
    NoAntArrived(String),
    /// A point could go from start to goal, but the robot's footprint fits no path.
    #[error("{0}")]
    NoRoom(NoRoom),
}

/// Where a map is too narrow for the robot: the message, and the place that decides it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct NoRoom {
    /// What the user reads: what the robot needs, what the map has, and where.
    pub message: String,
    /// The cell that is too narrow (the start or the goal, or the narrowest cell of the
    /// widest point path).
    pub cell: Cell,
}

/// The grid path from the map's start to its goal as `request` asks: for a point on `map`
/// itself, or for the robot on its [`RobotMap`]. Where the robot does not fit but a point
/// would, the error says what it needs and where the map is narrowest
/// ([`RouteError::NoRoom`]).
pub fn plan_route(map: &GridMap, request: &RouteRequest) -> Result<Vec<Cell>, RouteError> {
    let Some(inflation) = request.footprint else {
        return plan_for_a_point(map, request);
    };
    let robot_map = RobotMap::new(map, inflation)?;
    match plan_for_a_point(&robot_map.planning, request) {
        Err(RouteError::NoPath(no_path)) => Err(robot_map.no_path(
            map,
            MoveRule::from_corner_cutting(request.corner_cutting),
            no_path,
        )),
        other => other,
    }
}

/// The map a robot plans on: the lethal band of [`Inflation`] blocked and its cost added, with
/// the clearance field it came from.
#[derive(Debug, Clone)]
pub struct RobotMap {
    /// The map to plan on (the original's name, endpoints and terrain table).
    pub planning: GridMap,
    field: ClearanceField,
    inflation: Inflation,
}

impl RobotMap {
    /// The planning map of `map` for `inflation`, or [`RouteError::NoRoom`] when the start or
    /// the goal itself lies in the band.
    pub fn new(map: &GridMap, inflation: Inflation) -> Result<Self, RouteError> {
        let field = ClearanceField::new(map);
        for (what, cell) in [("start", map.start()), ("goal", map.goal())] {
            let room_m = field.at(cell);
            if map.is_free(cell) && room_m < inflation.lethal_m {
                return Err(RouteError::NoRoom(NoRoom {
                    message: format!(
                        "{}: no room for the robot at the {what} {} {}: it needs {} from every obstacle, the {what} is {} from the nearest",
                        map.name(),
                        cell,
                        map.describe_point_m(map.centre_m(cell)),
                        metres(inflation.lethal_m),
                        metres(room_m),
                    ),
                    cell,
                }));
            }
        }
        Ok(Self {
            planning: inflation.apply(map, &field),
            field,
            inflation,
        })
    }

    /// Why no path was found on the planning map: [`RouteError::NoRoom`] naming the narrowest
    /// place of the widest point path when a point could go, else `no_path` as it is.
    pub fn no_path(&self, map: &GridMap, rule: MoveRule, no_path: String) -> RouteError {
        match widest_path(map, &self.field, map.start(), map.goal(), rule) {
            None => RouteError::NoPath(no_path),
            Some(widest) => RouteError::NoRoom(NoRoom {
                message: format!(
                    "{}: no path wide enough for the robot: it needs {}, the narrowest passage on the point path is {} at {} {}",
                    map.name(),
                    metres(2.0 * self.inflation.lethal_m),
                    metres(2.0 * widest.clearance_m),
                    widest.narrowest,
                    map.describe_point_m(map.centre_m(widest.narrowest)),
                ),
                cell: widest.narrowest,
            }),
        }
    }
}

/// A distance for a message, to the centimetre.
fn metres(value: f64) -> String {
    format!("{value:.2} m")
}

/// The grid path for a point from the map's start to its goal.
fn plan_for_a_point(map: &GridMap, request: &RouteRequest) -> Result<Vec<Cell>, RouteError> {
    let rule = MoveRule::from_corner_cutting(request.corner_cutting);
    let path = match request.planner {
        RoutePlanner::Astar => astar(map, map.start(), map.goal(), rule),
        RoutePlanner::Diaco | RoutePlanner::DiacoPlus => {
            let mut params = Parameters::for_algorithm(request.planner.name())
                .map_err(|e| RouteError::Refused(e.to_string()))?;
            params.allow_corner_cutting = request.corner_cutting;
            let result = Colony::new(map, params.clone())
                .map_err(|e| RouteError::Refused(format!("{}: {e}", map.name())))?
                .run(request.seed);
            if result.best.is_none()
                && let Some(optimum) = astar(map, map.start(), map.goal(), params.move_rule())
            {
                return Err(RouteError::NoAntArrived(format!(
                    "{}: {}",
                    map.name(),
                    no_ant_arrived(
                        result.history.iterations.len(),
                        optimum.cost(map),
                        map.has_costs(),
                    )
                )));
            }
            result.best
        }
    };
    path.map(|path| path.cells).ok_or_else(|| {
        RouteError::NoPath(format!(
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
    fn planner_names_round_trip() {
        for planner in RoutePlanner::ALL {
            assert_eq!(planner.name().parse::<RoutePlanner>(), Ok(planner));
        }
        assert!("dijkstra".parse::<RoutePlanner>().is_err());
    }
}
