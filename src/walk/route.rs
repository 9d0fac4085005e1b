//! The path a walk on a map follows: planned from the map's start to its goal by A* or one
//! of the DIACO presets, with the same words for "no path" and "no ant arrived" everywhere.

use std::str::FromStr;

use crate::map::{Cell, GridMap, MoveRule};
use crate::plan::astar::astar;
use crate::plan::colony::{Colony, no_ant_arrived};
use crate::plan::params::Parameters;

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

/// How a walk's path is planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RouteRequest {
    /// The planner.
    pub planner: RoutePlanner,
    /// The seed of the DIACO planners.
    pub seed: u64,
    /// Whether the path may cut obstacle corners diagonally.
    pub corner_cutting: bool,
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
}

/// The grid path from the map's start to its goal as `request` asks.
pub fn plan_route(map: &GridMap, request: &RouteRequest) -> Result<Vec<Cell>, RouteError> {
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
