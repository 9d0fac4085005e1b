//! The one way into planning: a [`PlanRequest`] (the map, the planner — A* or any colony
//! configuration — its parameters, the seed, the move rule and the footprint) gives a
//! [`PlanOutcome`] (the path, the colony's history and metrics, and the provenance that names
//! the configuration). `diaco plan`, `compare`, `scen`, `bench`, the walk and the app all plan
//! through it, so a configuration has one name everywhere ([`configuration_name`]).

use std::time::Instant;

use serde::Serialize;

use crate::map::clearance::{ClearanceField, Inflation, widest_path};
use crate::map::{Cell, GridMap, MoveRule};

use super::GridPath;
use super::astar::astar;
use super::colony::{Colony, RunResult, no_ant_arrived};
use super::metrics::RunMetrics;
use super::params::{ALGORITHM_NAMES, ParamError, Parameters, configuration_name};

/// What produced a path: the configuration's name, its parameters and seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathProvenance {
    /// The configuration's name: `astar`, or [`configuration_name`] of a colony's parameters
    /// (`aco`, `diaco`, `diaco+-no-geodesic`, `aco+best-worst`, …).
    pub algorithm: String,
    /// Every planner parameter, as saved with a run.
    pub parameters: serde_json::Value,
    /// The random seed, for stochastic planners.
    pub seed: Option<u64>,
}

/// Which planner runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Planner {
    /// A* under a move rule: the optimal path.
    Astar(MoveRule),
    /// The ant colony with these parameters (their switches say which configuration it is;
    /// their `allow_corner_cutting` and `moves` its move rule).
    Colony(Box<Parameters>),
}

/// Every name [`Planner::named`] knows: `astar`, then [`ALGORITHM_NAMES`].
pub fn planner_names() -> Vec<&'static str> {
    std::iter::once("astar").chain(ALGORITHM_NAMES).collect()
}

impl Planner {
    /// The planner called `name`: `astar` (without corner cutting), or a preset or ablation of
    /// [`ALGORITHM_NAMES`] with its default parameters.
    pub fn named(name: &str) -> Result<Self, ParamError> {
        if name == "astar" {
            return Ok(Planner::Astar(MoveRule::NoCornerCutting));
        }
        Parameters::for_algorithm(name)
            .map(Box::new)
            .map(Planner::Colony)
            .map_err(|_| ParamError::UnknownAlgorithm {
                name: name.to_owned(),
                known: planner_names().join(", "),
            })
    }

    /// The move rule the planner plans under.
    pub fn move_rule(&self) -> MoveRule {
        match self {
            Planner::Astar(rule) => *rule,
            Planner::Colony(params) => params.move_rule(),
        }
    }

    /// The configuration's name: `astar`, or [`configuration_name`] of the parameters.
    pub fn configuration(&self) -> String {
        match self {
            Planner::Astar(_) => "astar".to_owned(),
            Planner::Colony(params) => configuration_name(params),
        }
    }

    /// The provenance of a path this planner found with `seed` (A* takes none): A*'s move
    /// rule (`allow_corner_cutting`, and `moves: 4` with four neighbours), or every colony
    /// parameter.
    pub fn provenance(&self, seed: u64) -> PathProvenance {
        match self {
            Planner::Astar(rule) => {
                let mut parameters = serde_json::json!({
                    "allow_corner_cutting": *rule == MoveRule::CornerCutting,
                });
                if *rule == MoveRule::FourNeighbour
                    && let Some(fields) = parameters.as_object_mut()
                {
                    fields.insert("moves".to_owned(), serde_json::json!(4));
                }
                PathProvenance {
                    algorithm: self.configuration(),
                    parameters,
                    seed: None,
                }
            }
            Planner::Colony(params) => PathProvenance {
                algorithm: self.configuration(),
                parameters: serde_json::to_value(params.as_ref())
                    .unwrap_or(serde_json::Value::Null),
                seed: Some(seed),
            },
        }
    }
}

/// One planning problem: the map (its start and goal), the planner, the seed, and what the
/// path is for.
#[derive(Debug, Clone)]
pub struct PlanRequest<'a> {
    /// The map, with the start and goal to plan between.
    pub map: &'a GridMap,
    /// The planner and its parameters (with the move rule).
    pub planner: Planner,
    /// The colony's random seed (A* ignores it).
    pub seed: u64,
    /// The room a robot needs, planned on the map's inflated configuration space
    /// ([`RobotMap`]); `None` plans for a point, as the paper and the benchmarks do.
    pub footprint: Option<Inflation>,
}

/// What a plan gave.
#[derive(Debug, Clone)]
pub struct PlanOutcome {
    /// The path found, on the map searched (the robot's planning map for a footprint); `None`
    /// when there is none ([`PlanOutcome::failure`] says why).
    pub path: Option<GridPath>,
    /// The colony's whole run (its best path, history and ant steps); `None` for A*, and when
    /// A* proves there is no path (the colony does not run then).
    pub run: Option<RunResult>,
    /// The convergence metrics of the colony's run against the optimum.
    pub metrics: Option<RunMetrics>,
    /// The A* optimum's cost on the map searched (its length on a map without costs).
    pub optimal_cost: Option<f64>,
    /// What produced the path, named as everywhere else.
    pub provenance: PathProvenance,
    /// The planner's own time (the colony's run, or A*'s search), in milliseconds.
    pub elapsed_ms: f64,
    /// The robot's planning map when a footprint was asked for.
    pub robot_map: Option<RobotMap>,
    /// Why there is no path, when there is none.
    pub failure: Option<PlanError>,
}

impl PlanOutcome {
    /// The map the planner searched: the robot's planning map, or `map` itself.
    pub fn searched<'m>(&'m self, map: &'m GridMap) -> &'m GridMap {
        self.robot_map
            .as_ref()
            .map_or(map, |robot_map| &robot_map.planning)
    }

    /// The path, or why there is none.
    pub fn path_or_error(&self) -> Result<&GridPath, PlanError> {
        match (&self.path, &self.failure) {
            (Some(path), _) => Ok(path),
            (None, Some(failure)) => Err(failure.clone()),
            (None, None) => Err(PlanError::NoPath("no path".to_owned())),
        }
    }
}

/// Why no path was planned. The messages name the map by its name; a caller that reads the
/// map from a file may put the file in front.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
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

/// Plans `request`: for a point on the map itself, or for the robot on its [`RobotMap`].
/// `Err` only when nothing could run (refused parameters, no room for the robot at the start
/// or the goal); a search that finds no path is an outcome without a path and with its
/// [`PlanOutcome::failure`].
pub fn plan(request: &PlanRequest) -> Result<PlanOutcome, PlanError> {
    let Some(inflation) = request.footprint else {
        return Planning::new(request.map, &request.planner).map(|p| p.run(request.seed));
    };
    let robot_map = RobotMap::new(request.map, inflation)?;
    let mut outcome = Planning::new(&robot_map.planning, &request.planner)?.run(request.seed);
    if let Some(PlanError::NoPath(no_path)) = &outcome.failure {
        let rule = request.planner.move_rule();
        outcome.failure = Some(robot_map.no_path(request.map, rule, no_path.clone()));
    }
    outcome.robot_map = Some(robot_map);
    Ok(outcome)
}

/// A planner set up on one map (its colony tables and the A* optimum computed once), to run
/// with as many seeds as wanted: what [`plan`] does for one seed, and batches for many.
#[derive(Debug, Clone)]
pub struct Planning<'m> {
    map: &'m GridMap,
    planner: Planner,
    colony: Option<Colony<'m>>,
    optimum: Option<GridPath>,
    /// A*'s time for the optimum, in milliseconds.
    astar_ms: f64,
    /// Whether a colony's history keeps pheromone snapshots.
    snapshots: bool,
}

impl<'m> Planning<'m> {
    /// `planner` set up on `map`: the A* optimum, and for a colony its tables (refused when
    /// the parameters or the map are).
    pub fn new(map: &'m GridMap, planner: &Planner) -> Result<Self, PlanError> {
        let colony = match planner {
            Planner::Astar(_) => None,
            Planner::Colony(params) => Some(
                Colony::new(map, params.as_ref().clone())
                    .map_err(|e| PlanError::Refused(format!("{}: {e}", map.name())))?,
            ),
        };
        let began = Instant::now();
        let optimum = astar(map, map.start(), map.goal(), planner.move_rule());
        let astar_ms = began.elapsed().as_secs_f64() * 1e3;
        Ok(Self {
            map,
            planner: planner.clone(),
            colony,
            optimum,
            astar_ms,
            snapshots: true,
        })
    }

    /// The same planning, its colony runs without pheromone snapshots (for statistics: the
    /// same runs, without a copy of the map's pheromone per iteration).
    pub fn without_snapshots(mut self) -> Self {
        self.snapshots = false;
        self
    }

    /// The A* optimum's cost, if there is a path.
    pub fn optimal_cost(&self) -> Option<f64> {
        self.optimum.as_ref().map(|path| path.cost(self.map))
    }

    /// The planner it runs.
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// The plan with `seed`. Where A* finds no path the colony does not run (its ants would
    /// only exhaust their step limits).
    pub fn run(&self, seed: u64) -> PlanOutcome {
        let map = self.map;
        let optimal_cost = self.optimal_cost();
        let provenance = self.planner.provenance(seed);
        let no_path = || {
            let why = if self.colony.is_some() {
                " (A* finds none, so the colony does not run)"
            } else {
                ""
            };
            PlanError::NoPath(format!(
                "{}: no path from start {} to goal {}{why}",
                map.name(),
                map.start(),
                map.goal()
            ))
        };
        let (Some(colony), Some(optimum)) = (&self.colony, optimal_cost) else {
            return PlanOutcome {
                path: self.optimum.clone(),
                run: None,
                metrics: None,
                optimal_cost,
                provenance,
                elapsed_ms: self.astar_ms,
                robot_map: None,
                failure: self.optimum.is_none().then(no_path),
            };
        };
        let began = Instant::now();
        let run = if self.snapshots {
            colony.run(seed)
        } else {
            colony.run_without_snapshots(seed)
        };
        let elapsed_ms = began.elapsed().as_secs_f64() * 1e3;
        let metrics = RunMetrics::of(&run.history, Some(optimum));
        let failure = run.best.is_none().then(|| {
            PlanError::NoAntArrived(format!(
                "{}: {}",
                map.name(),
                no_ant_arrived(run.history.iterations.len(), optimum, map.has_costs())
            ))
        });
        PlanOutcome {
            path: run.best.clone(),
            run: Some(run),
            metrics: Some(metrics),
            optimal_cost,
            provenance,
            elapsed_ms,
            robot_map: None,
            failure,
        }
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
    /// The planning map of `map` for `inflation`, or [`PlanError::NoRoom`] when the start or
    /// the goal itself lies in the band.
    pub fn new(map: &GridMap, inflation: Inflation) -> Result<Self, PlanError> {
        let field = ClearanceField::new(map);
        for (what, cell) in [("start", map.start()), ("goal", map.goal())] {
            let room_m = field.at(cell);
            if map.is_free(cell) && room_m < inflation.lethal_m {
                return Err(PlanError::NoRoom(NoRoom {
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

    /// Why no path was found on the planning map: [`PlanError::NoRoom`] naming the narrowest
    /// place of the widest point path when a point could go, else `no_path` as it is.
    pub fn no_path(&self, map: &GridMap, rule: MoveRule, no_path: String) -> PlanError {
        match widest_path(map, &self.field, map.start(), map.goal(), rule) {
            None => PlanError::NoPath(no_path),
            Some(widest) => PlanError::NoRoom(NoRoom {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_plans_and_names_itself_the_same_way() {
        let map = crate::map::default_map().unwrap();
        for name in planner_names() {
            let mut planner = Planner::named(name).unwrap();
            if let Planner::Colony(params) = &mut planner {
                params.ants = 5;
                params.iterations = 3;
            }
            let request = PlanRequest {
                map: &map,
                planner,
                seed: 2,
                footprint: None,
            };
            let outcome = plan(&request).unwrap();
            assert_eq!(outcome.provenance.algorithm, name);
            assert_eq!(
                outcome.provenance.algorithm,
                request.planner.configuration()
            );
            assert_eq!(outcome.run.is_some(), name != "astar", "{name}");
            if name == "astar" {
                assert_eq!(
                    outcome.path.as_ref().map(|p| p.length),
                    outcome.optimal_cost
                );
            }
        }
        assert!(Planner::named("dijkstra").is_err());
    }

    #[test]
    fn a_request_is_the_colony_run_bit_for_bit() {
        let map = crate::map::default_map().unwrap();
        let mut params = Parameters::for_algorithm("diaco").unwrap();
        params.iterations = 20;
        let direct = Colony::new(&map, params.clone()).unwrap().run(7);
        let outcome = plan(&PlanRequest {
            map: &map,
            planner: Planner::Colony(Box::new(params)),
            seed: 7,
            footprint: None,
        })
        .unwrap();
        assert_eq!(outcome.run.as_ref(), Some(&direct));
        assert_eq!(outcome.path, direct.best);
        assert_eq!(outcome.provenance.seed, Some(7));
    }

    #[test]
    fn no_path_is_an_outcome_and_the_colony_does_not_run() {
        let mut map = GridMap::new("walled", 5, 3).unwrap();
        for row in 0..3 {
            map.set_blocked(Cell::new(2, row), true);
        }
        map.set_start(Cell::new(0, 1)).unwrap();
        map.set_goal(Cell::new(4, 1)).unwrap();
        let outcome = plan(&PlanRequest {
            map: &map,
            planner: Planner::named("diaco").unwrap(),
            seed: 1,
            footprint: None,
        })
        .unwrap();
        assert!(outcome.run.is_none() && outcome.path.is_none());
        let error = outcome.path_or_error().unwrap_err();
        assert!(
            matches!(&error, PlanError::NoPath(m) if m.contains("colony does not run")),
            "{error}"
        );
    }

    #[test]
    fn four_neighbour_astar_takes_no_diagonal() {
        let map = GridMap::new("open", 6, 4).unwrap();
        let outcome = plan(&PlanRequest {
            map: &map,
            planner: Planner::Astar(MoveRule::FourNeighbour),
            seed: 1,
            footprint: None,
        })
        .unwrap();
        let path = outcome.path.unwrap();
        // From the top left to the bottom right corner: 5 + 3 straight steps.
        assert_eq!(path.length, 8.0);
        assert_eq!(outcome.provenance.parameters["moves"], 4);
    }
}
