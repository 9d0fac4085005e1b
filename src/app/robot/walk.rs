//! What the Robot tab walks: the request a gait is planned for (the steering experiment or the
//! planner's path on the map) and the checked gait with its timeline — planned through
//! [`crate::walk`] as the command line plans it. A leaf module that the robot state, the
//! simulation worker and the studio's actions all read.

use crate::app::robot::RobotChoice;
use crate::app::robot::channels::Channels;
use crate::gait::preset::Preset;
use crate::gait::{GaitParams, GaitPlan, GaitSample};
use crate::map::{Cell, GridMap};
use crate::path::PathProvenance;
use crate::robot::Robot;
use crate::walk::{
    Footprint, PlannedWalk, Route, RouteError, RoutePlanner, RouteRequest, WalkError,
    WalkProvenance, WalkSpec,
};

/// What the robot walks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WalkSource {
    /// The current path of the planner (the A* path or the best path of the ACO/DIACO run).
    #[default]
    Path,
    /// The paper's steering experiment (§5.2): turning in place on flat ground.
    Steering,
}

/// The path a gait walks and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkPath {
    /// The grid path (empty when the Robot tab plans it itself, for the robot's footprint,
    /// with the planner and seed of `provenance`).
    pub cells: Vec<Cell>,
    /// The planner that found it.
    pub provenance: PathProvenance,
    /// Which map (see [`RobotState::map_generation`]) and which edit of it.
    pub map_version: (u64, u64),
}

/// Everything a gait depends on; a gait is planned again whenever this changes.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitRequest {
    /// The robot that walks.
    pub robot: RobotChoice,
    /// What is walked.
    pub source: WalkSource,
    /// The gait parameters, as the panel shows them (for a robot from a URDF the gait is
    /// planned with them scaled to its legs, [`GaitParams::scaled_for`]).
    pub params: GaitParams,
    /// The total turn of the steering experiment, degrees.
    pub turn_deg: f64,
    /// The path, for [`WalkSource::Path`].
    pub path: Option<WalkPath>,
    /// What the walked path is planned for: the robot (planned again on the map's inflated
    /// configuration space, with the planner and seed that found the path) or a point (the
    /// path as it is); `None`: [`Footprint::default_for`] the map. The avoidance experiment
    /// always walks its path as it is.
    pub footprint: Option<Footprint>,
}

/// A gait that passed the check: planned, and every sample of its timeline within reach and
/// within the joint limits.
#[derive(Debug)]
pub struct PlannedGait {
    /// What it was planned for.
    pub request: GaitRequest,
    /// The plan.
    pub plan: GaitPlan,
    /// The plan sampled at its rate.
    pub timeline: Vec<GaitSample>,
    /// The timeline as plot columns.
    pub channels: Channels,
    /// The map it walks on (`None`: flat ground).
    pub map: Option<GridMap>,
    /// Where it came from, for the files it is exported to.
    pub provenance: WalkProvenance,
    /// Where the planned body track first comes nearer than the clearance to an obstacle, in
    /// words (`None`: it keeps the clearance everywhere, and the gait is OK).
    pub clearance_problem: Option<String>,
}

/// Why a gait cannot be walked, and where the map is too narrow for the robot when that is
/// why.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitFailure {
    /// What the panel says.
    pub message: String,
    /// The cell a "does not fit" names (the editor's map circles it).
    pub too_narrow: Option<Cell>,
}

impl From<String> for GaitFailure {
    fn from(message: String) -> Self {
        Self {
            message,
            too_narrow: None,
        }
    }
}

impl From<WalkError> for GaitFailure {
    fn from(error: WalkError) -> Self {
        let too_narrow = match &error {
            WalkError::Route(RouteError::NoRoom(no_room)) => Some(no_room.cell),
            _ => None,
        };
        Self {
            message: error.to_string(),
            too_narrow,
        }
    }
}

/// The app's name in the provenance of what it exports.
const APP_NAME: &str = "DIACO Studio";

/// Plans `request` for `robot` (a path on `map`): the work of the gait check.
pub fn plan_gait(
    robot: &Robot,
    request: GaitRequest,
    map: Option<GridMap>,
) -> Result<PlannedGait, GaitFailure> {
    let spec = match (&request.source, &request.path, map) {
        (WalkSource::Steering, _, _) => WalkSpec::Steering {
            turn_deg: request.turn_deg,
        },
        (WalkSource::Path, Some(path), Some(map)) => {
            let preset =
                (request.params == Preset::Avoidance.params()).then_some(Preset::Avoidance);
            let footprint = match preset {
                Some(Preset::Avoidance) => None,
                _ => request
                    .footprint
                    .unwrap_or_else(|| Footprint::default_for(&map, robot))
                    .inflation(robot, &request.params),
            };
            let route = match footprint {
                None if path.cells.is_empty() => return Err("no path to walk".to_owned().into()),
                None => Route::Found {
                    cells: path.cells.clone(),
                    by: path.provenance.clone(),
                },
                Some(footprint) => Route::Plan(RouteRequest {
                    planner: planner_of(&path.provenance),
                    seed: path.provenance.seed.unwrap_or(1),
                    corner_cutting: false,
                    footprint: Some(footprint),
                }),
            };
            WalkSpec::OnMap {
                map: Box::new(map),
                map_file: None,
                route,
                preset,
            }
        }
        (WalkSource::Path, _, _) => return Err("no path to walk".to_owned().into()),
    };
    // The stride and step height scaled to the robot's legs, as `diaco gait --robot` scales
    // its defaults; here the panel's values are scaled too (the CLI takes `--set` as given).
    let params = request.params.scaled_for(robot);
    let mut walk = PlannedWalk::plan(robot, &params, spec)?;
    walk.provenance.app = Some(APP_NAME.to_owned());
    let timeline = walk.plan.timeline().map_err(|e| e.to_string())?;
    Ok(PlannedGait {
        channels: Channels::from_plan(&timeline),
        clearance_problem: walk.clearance_problem(params.clearance_m),
        request,
        plan: walk.plan,
        timeline,
        map: walk.map,
        provenance: walk.provenance,
    })
}

/// The walk planner closest to the one that found the editor's path: A* for A*, the paper's
/// DIACO for DIACO, and DIACO+ (which finds the optimum on large maps) for every other colony.
fn planner_of(provenance: &PathProvenance) -> RoutePlanner {
    match provenance.algorithm.as_str() {
        "astar" => RoutePlanner::Astar,
        "diaco" => RoutePlanner::Diaco,
        _ => RoutePlanner::DiacoPlus,
    }
}
