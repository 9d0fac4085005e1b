//! Where a walk came from, as written into the gait and simulation JSON files (`source`):
//! one typed record instead of ad-hoc JSON, so every writer names the same fields alike.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::route::RouteRequest;
use crate::export::path::PathProvenance;
use crate::gait::preset::Preset;
use crate::map::GridMap;

/// What a walk was made from; a field that does not apply is left out of the file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkProvenance {
    /// The paper's experiment (`steering`, `avoidance`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// The steering experiment's total turn, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_deg: Option<f64>,
    /// The map's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    /// The map file, as given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map_file: Option<String>,
    /// The path file walked, as given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_file: Option<String>,
    /// The gait file walked as it is, as given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait_file: Option<String>,
    /// The planner of the path (`astar`, `diaco`, `diaco+`, …).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub algorithm: Option<String>,
    /// Its random seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Whether the planner could cut obstacle corners.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allow_corner_cutting: Option<bool>,
    /// Every planner parameter, as saved with a run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner_parameters: Option<serde_json::Value>,
    /// The program that made the walk, when not the command line (`DIACO Studio`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub app: Option<String>,
}

impl WalkProvenance {
    /// The steering experiment with a total turn of `turn_deg`.
    pub fn steering(turn_deg: f64) -> Self {
        Self {
            preset: Some(Preset::Steering.name().to_owned()),
            turn_deg: Some(turn_deg),
            ..Self::default()
        }
    }

    /// A walk on `map` (read from `map_file`), as the experiment `preset` if any.
    pub fn on_map(map: &GridMap, map_file: Option<&Path>, preset: Option<Preset>) -> Self {
        Self {
            preset: preset.map(|p| p.name().to_owned()),
            map: Some(map.name().to_owned()),
            map_file: map_file.map(|p| p.display().to_string()),
            ..Self::default()
        }
    }

    /// A gait file walked as it is, on `map` (from `map_file`) or on flat ground.
    pub fn gait_file(gait_file: &Path, map: Option<&GridMap>, map_file: Option<&Path>) -> Self {
        Self {
            gait_file: Some(gait_file.display().to_string()),
            map: map.map(|m| m.name().to_owned()),
            map_file: map_file.map(|p| p.display().to_string()),
            ..Self::default()
        }
    }

    /// Notes the planner, seed and move rule a path was planned with.
    pub fn add_request(&mut self, request: &RouteRequest) {
        self.algorithm = Some(request.planner.name().to_owned());
        self.seed = Some(request.seed);
        self.allow_corner_cutting = Some(request.corner_cutting);
    }

    /// Notes the planner that found a path before, with its parameters.
    pub fn add_found(&mut self, by: PathProvenance) {
        self.algorithm = Some(by.algorithm);
        self.seed = by.seed;
        self.planner_parameters = Some(by.parameters);
    }
}
