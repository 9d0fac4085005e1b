//! The path a walk on a map follows: planned from the map's start to its goal by A* or one
//! of the DIACO presets — for a point, or for the robot's footprint on the map's inflated
//! configuration space — with the same words for "no path", "no ant arrived" and "the robot
//! does not fit" everywhere.

use std::str::FromStr;

use crate::gait::GaitParams;
use crate::map::clearance::Inflation;
use crate::map::{Cell, GridMap, MoveRule};
use crate::plan::params::Parameters;
use crate::plan::{PlanRequest, Planner, plan};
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

pub use crate::plan::request::{NoRoom, PlanError as RouteError, RobotMap};

/// The grid path from the map's start to its goal as `request` asks: for a point on `map`
/// itself, or for the robot on its [`RobotMap`]. Where the robot does not fit but a point
/// would, the error says what it needs and where the map is narrowest
/// ([`RouteError::NoRoom`]).
pub fn plan_route(map: &GridMap, request: &RouteRequest) -> Result<Vec<Cell>, RouteError> {
    let outcome = plan(&request.plan_request(map))?;
    outcome.path_or_error().map(|path| path.cells.clone())
}

impl RouteRequest {
    /// The planning API's request for this walk's path on `map`: A* or the preset's colony
    /// (its default parameters), under the move rule of `corner_cutting`.
    pub fn plan_request<'a>(&self, map: &'a GridMap) -> PlanRequest<'a> {
        let rule = MoveRule::from_corner_cutting(self.corner_cutting);
        let planner = match self.planner {
            RoutePlanner::Astar => Planner::Astar(rule),
            RoutePlanner::Diaco | RoutePlanner::DiacoPlus => {
                let mut params = Parameters::for_algorithm(self.planner.name())
                    .unwrap_or_else(|_| Parameters::default());
                params.allow_corner_cutting = self.corner_cutting;
                Planner::Colony(Box::new(params))
            }
        };
        PlanRequest {
            map,
            planner,
            seed: self.seed,
            footprint: self.footprint,
        }
    }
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
