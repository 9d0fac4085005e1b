//! A walk, from what is asked to what the robot does: [`WalkSpec`] says what is walked (the
//! steering experiment, or a path on a map with the planner and seed that find it, or the
//! cells of a path found before), [`PlannedWalk::plan`] turns it into a gait plan with its
//! typed [`WalkProvenance`], and [`Trajectory`] is the robot over time — planned (a gait
//! timeline) or recorded (a simulation log) — that the plots, the 3D view and the renderer all
//! read with [`Trajectory::state_at`].
//!
//! The command line (`gait`, `simulate`, `render`) and the app's Robot tab walk through here
//! alike.

pub mod provenance;
pub mod route;
pub mod trajectory;

use std::path::PathBuf;

pub use provenance::WalkProvenance;
pub use route::{Footprint, NoRoom, RouteError, RoutePlanner, RouteRequest, plan_route};
pub use trajectory::{Trajectory, WalkState};

use crate::gait::preset::{self, Preset};
use crate::gait::{GaitError, GaitParams, GaitPlan, plan_along_path};
use crate::map::{Cell, GridMap};
use crate::path::{PathProvenance, Waypoint, first_breach};
use crate::robot::Robot;
use crate::settings::{Bounds, Kind, Param};

/// The steering experiment's total turn, degrees: two full turns either way at most (the
/// paper turns 90°), which bounds the number of steering cycles.
pub const TURN_DEG: Param<f64> = Param {
    name: "turn_deg",
    label: "total turn (deg)",
    unit: "deg",
    help: "the steering experiment's whole turn, in cycles of at most theta_max (paper: 90 deg)",
    kind: Kind::Real {
        get: |turn_deg| *turn_deg,
        set: |turn_deg, value| *turn_deg = value,
        bounds: Bounds::closed(-720.0, 720.0),
        drag_step: 0.5,
    },
};

/// What the robot walks.
#[derive(Debug, Clone, PartialEq)]
pub enum WalkSpec {
    /// The paper's steering experiment (§5.2): turning in place on flat ground, `turn_deg` in
    /// all.
    Steering {
        /// The total turn, degrees.
        turn_deg: f64,
    },
    /// A path on a map.
    OnMap {
        /// The map walked on (its obstacles stand on the ground).
        map: Box<GridMap>,
        /// The file the map was read from, for the provenance.
        map_file: Option<PathBuf>,
        /// The path.
        route: Route,
        /// The paper's experiment this walk is, if any (`avoidance`).
        preset: Option<Preset>,
    },
}

/// Where the path of a walk on a map comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Route {
    /// Planned from the map's start to its goal.
    Plan(RouteRequest),
    /// Read from a path file (`diaco plan --out`).
    File {
        /// The file.
        path_file: PathBuf,
        /// Its cells.
        cells: Vec<Cell>,
    },
    /// Found before by a planner (the app's current path).
    Found {
        /// The cells.
        cells: Vec<Cell>,
        /// The planner that found them.
        by: PathProvenance,
    },
}

impl Route {
    /// The cells walked on `map`: planned now, or as given.
    pub fn cells(&self, map: &GridMap) -> Result<Vec<Cell>, RouteError> {
        match self {
            Route::Plan(request) => plan_route(map, request),
            Route::File { cells, .. } | Route::Found { cells, .. } => Ok(cells.clone()),
        }
    }
}

/// Why a walk cannot be planned.
#[derive(Debug, thiserror::Error)]
pub enum WalkError {
    /// The path could not be planned.
    #[error(transparent)]
    Route(#[from] RouteError),
    /// The gait could not be planned along it.
    #[error(transparent)]
    Gait(#[from] GaitError),
}

/// A walk planned for a robot: its gait plan, the map it walks on and where it came from.
#[derive(Debug, Clone)]
pub struct PlannedWalk {
    /// The gait plan.
    pub plan: GaitPlan,
    /// The map walked on (`None`: flat ground).
    pub map: Option<GridMap>,
    /// What was walked, for the files it is written to.
    pub provenance: WalkProvenance,
}

impl PlannedWalk {
    /// Where the planned body track first comes nearer than `clearance_m` to an obstacle (or
    /// the map's border), in words with the place in the map frame; `None` when it keeps the
    /// clearance everywhere, or walks no map. What the gait check reports, so that "Gait OK"
    /// predicts a walk that touches nothing.
    pub fn clearance_problem(&self, clearance_m: f64) -> Option<String> {
        let map = self.map.as_ref()?;
        let points: Vec<[f64; 2]> = self.plan.route().iter().map(Waypoint::position_m).collect();
        let breach = first_breach(map, &points, clearance_m)?;
        Some(format!(
            "the body track comes within {:.3} m of an obstacle at {}, less than the clearance {clearance_m:.2} m (plan for the robot's footprint, or lower clearance_m)",
            breach.distance_m,
            map.describe_point_m(breach.point_m)
        ))
    }

    /// Plans `spec` for `robot` with the gait parameters `params`: the path first where it is
    /// to be planned, then the gait along it (or the steering experiment's turn in place).
    pub fn plan(robot: &Robot, params: &GaitParams, spec: WalkSpec) -> Result<Self, WalkError> {
        match spec {
            WalkSpec::Steering { turn_deg } if !TURN_DEG.allows(&turn_deg) => {
                Err(WalkError::Gait(GaitError::Parameter {
                    name: TURN_DEG.name.to_owned(),
                    reason: format!("{} is not in {}", turn_deg, TURN_DEG.allowed()),
                }))
            }
            WalkSpec::Steering { turn_deg } => Ok(Self {
                plan: preset::steering(robot, params, turn_deg.to_radians())?,
                map: None,
                provenance: WalkProvenance::steering(turn_deg),
            }),
            WalkSpec::OnMap {
                map,
                map_file,
                route,
                preset,
            } => {
                let mut provenance = WalkProvenance::on_map(&map, map_file.as_deref(), preset);
                let map = *map;
                let cells = route.cells(&map)?;
                match route {
                    Route::Plan(request) => provenance.add_request(&request),
                    Route::File { path_file, .. } => {
                        provenance.path_file = Some(path_file.display().to_string());
                    }
                    Route::Found { by, .. } => provenance.add_found(by),
                }
                Ok(Self {
                    plan: plan_along_path(robot, params, &map, &cells)?,
                    map: Some(map),
                    provenance,
                })
            }
        }
    }
}
