//! What the Robot tab walks: the steering experiment or a path on a map, the request a gait is
//! planned for, and the planned gait with its provenance — a leaf module that the robot state,
//! the simulation worker and the studio's actions all read.

use serde_json::json;

use super::channels::Channels;
use crate::export::path::PathProvenance;
use crate::gait::preset::{self, Preset};
use crate::gait::{GaitParams, GaitPlan, GaitSample, plan_along_path};
use crate::map::{Cell, GridMap};
use crate::robot::Robot;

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
    /// The grid path.
    pub cells: Vec<Cell>,
    /// The planner that found it.
    pub provenance: PathProvenance,
    /// Which map (see [`RobotState::map_generation`]) and which edit of it.
    pub map_version: (u64, u64),
}

/// Everything a gait depends on; a gait is planned again whenever this changes.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitRequest {
    /// What is walked.
    pub source: WalkSource,
    /// The gait parameters.
    pub params: GaitParams,
    /// The total turn of the steering experiment, degrees.
    pub turn_deg: f64,
    /// The path, for [`WalkSource::Path`].
    pub path: Option<WalkPath>,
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
    pub source: serde_json::Value,
}

/// Plans `request` for `robot` (a path on `map`): the work of the gait check.
pub fn plan_gait(
    robot: &Robot,
    request: GaitRequest,
    map: Option<GridMap>,
) -> Result<PlannedGait, String> {
    let params = request.params;
    let (plan, map, source) = match (&request.source, &request.path, map) {
        (WalkSource::Steering, _, _) => {
            let plan = preset::steering(robot, &params, request.turn_deg.to_radians())
                .map_err(|e| e.to_string())?;
            let source = json!({ "preset": "steering", "turn_deg": request.turn_deg, "app": "DIACO Studio" });
            (plan, None, source)
        }
        (WalkSource::Path, Some(path), Some(map)) => {
            let plan =
                plan_along_path(robot, &params, &map, &path.cells).map_err(|e| e.to_string())?;
            let preset = (params == Preset::Avoidance.params()).then_some(Preset::Avoidance.name());
            let source = json!({
                "preset": preset,
                "map": map.name(),
                "algorithm": path.provenance.algorithm,
                "seed": path.provenance.seed,
                "planner_parameters": path.provenance.parameters,
                "app": "DIACO Studio",
            });
            (plan, Some(map), source)
        }
        (WalkSource::Path, _, _) => return Err("no path to walk".to_owned()),
    };
    let timeline = plan.timeline().map_err(|e| e.to_string())?;
    Ok(PlannedGait {
        channels: Channels::from_plan(&timeline),
        request,
        plan,
        timeline,
        map,
        source,
    })
}
