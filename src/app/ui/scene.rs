//! Gathers what the layers show from the studio's runs and composes the map scene.

use crate::app::planner::{Frame, PlannerSession};
use crate::app::studio::{Algorithm, Studio};
use crate::map::{Cell, GridMap};
use crate::render::layers::{LayerSet, MapScene, SceneData, compose};

/// The scene of one planner run at one of its frames.
pub fn session_scene(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Frame>,
    layers: &LayerSet,
    hovered: Option<Cell>,
    optimal: Option<&[Cell]>,
) -> MapScene {
    let pheromone: Option<Vec<f64>> = frame
        .and_then(|f| session.pheromone_at(f.record.iteration))
        .map(|values| values.iter().map(|&v| f64::from(v)).collect());
    let view = session.view.as_ref();
    let kernel = view
        .and_then(|v| v.kernels.as_ref())
        .zip(hovered)
        .and_then(|(kernels, cell)| kernels.get(map.index(cell)).map(|k| (cell, k.as_slice())));
    let data = SceneData {
        pheromone: pheromone
            .as_deref()
            .or(view.map(|v| v.initial_pheromone.as_slice())),
        initial_pheromone: view.map(|v| v.initial_pheromone.as_slice()),
        heuristic: view.map(|v| v.heuristic.as_slice()),
        forces: view.and_then(|v| v.forces.as_deref()),
        kernel,
        ant_paths: frame.map_or(&[], |f| f.ant_paths.as_slice()),
        iteration_best: frame.map(|f| f.record.best_path.as_slice()),
        iteration_worst: frame.map(|f| f.record.worst_path.as_slice()),
        best_so_far: frame.map(|f| f.best_so_far.as_slice()),
        optimal,
    };
    compose(map, &data, layers)
}

/// The scene of the editor's map view: the planner's shown frame, or the A* result.
pub fn editor_scene(studio: &mut Studio) -> MapScene {
    let optimal = if studio.layers.optimal {
        studio.optimal_path().map(|p| p.cells.clone())
    } else {
        None
    };
    let map = studio.doc.map();
    match (&studio.planner.session, studio.planner.algorithm) {
        (Some(session), Algorithm::Aco | Algorithm::Diaco) if !studio.planner_is_stale() => {
            session_scene(
                map,
                session,
                studio.shown_frame(),
                &studio.layers,
                studio.hovered,
                optimal.as_deref(),
            )
        }
        _ => {
            let astar = studio
                .planner
                .astar_result
                .as_ref()
                .filter(|(revision, _)| *revision == studio.doc.revision())
                .and_then(|(_, p)| p.as_ref())
                .map(|p| p.cells.as_slice());
            let data = SceneData {
                best_so_far: astar,
                optimal: optimal.as_deref(),
                ..SceneData::default()
            };
            compose(map, &data, &studio.layers)
        }
    }
}
