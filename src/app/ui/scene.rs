//! Gathers what the layers show from the studio's runs and composes the map scene — once per
//! change of what it shows, not once per frame ([`SceneCache`]).

use std::sync::Arc;

use crate::app::planner::{Frame, PlannerSession};
use crate::app::studio::{Algorithm, Studio};
use crate::map::{Cell, GridMap};
use crate::render::colormap::ValueRange;
use crate::render::layers::{LayerSet, MapScene, SceneData, compose, compose_in_range};

/// The scene of one planner run at one of its frames.
pub fn session_scene(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Frame>,
    layers: &LayerSet,
    hovered: Option<Cell>,
    optimal: Option<&[Cell]>,
) -> MapScene {
    scene_of(map, session, frame, layers, (hovered, optimal), None)
}

/// [`session_scene`] with the heat map coloured over `range` (a scale shared by two views),
/// nothing hovered and no optimum.
pub fn session_scene_in_range(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Frame>,
    layers: &LayerSet,
    range: ValueRange,
) -> MapScene {
    scene_of(map, session, frame, layers, (None, None), Some(range))
}

fn scene_of(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Frame>,
    layers: &LayerSet,
    (hovered, optimal): (Option<Cell>, Option<&[Cell]>),
    range: Option<ValueRange>,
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
    compose_in_range(map, &data, layers, range)
}

/// Everything a composed scene depends on, by identity: the document and its revision, the
/// session, how many frames it holds (a frame's pheromone may be thinned when the next one
/// arrives), the shown frame, the layers, the hovered cell where the diffusion fan shows it,
/// the move rule of the A* layer, the A* result and a shared colour range.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneKey {
    document: (u64, u64),
    session: Option<(u64, usize, bool)>,
    frame: Option<usize>,
    layers: LayerSet,
    hovered: Option<Cell>,
    corner_cutting: bool,
    astar: Option<(u64, bool)>,
    range: Option<ValueRange>,
}

impl SceneKey {
    /// The key of `session` (if any) at `frame` on the studio's map, with `layers`, `hovered`
    /// and an optional shared colour `range`.
    pub fn new(
        studio: &Studio,
        session: Option<&PlannerSession>,
        frame: Option<&Frame>,
        hovered: Option<Cell>,
        range: Option<ValueRange>,
    ) -> Self {
        Self {
            document: (studio.doc.id(), studio.doc.revision()),
            session: session.map(|s| (s.id, s.frames.len(), s.view.is_some())),
            frame: frame.map(|f| f.record.iteration),
            layers: studio.layers,
            hovered: hovered.filter(|_| studio.layers.diffusion_kernel),
            corner_cutting: studio.planner.params.allow_corner_cutting,
            astar: studio
                .planner
                .astar_result
                .as_ref()
                .map(|(revision, path)| (*revision, path.is_some())),
            range,
        }
    }
}

/// The last scene a view composed and what it was composed from. A heat map of a 1024 × 1024
/// map takes tens of milliseconds to colour; the cache colours it once per new iteration,
/// edit or layer change, and every other frame reuses it.
#[derive(Debug, Default)]
pub struct SceneCache {
    kept: Option<(SceneKey, Arc<MapScene>)>,
}

impl SceneCache {
    /// The scene for `key`: the kept one if its key is the same, else a new one from `compose`.
    pub fn get(&mut self, key: SceneKey, compose: impl FnOnce() -> MapScene) -> Arc<MapScene> {
        match &self.kept {
            Some((kept, scene)) if *kept == key => Arc::clone(scene),
            _ => {
                let scene = Arc::new(compose());
                self.kept = Some((key, Arc::clone(&scene)));
                scene
            }
        }
    }
}

/// The scene of the editor's map view (the planner's shown frame, or the A* result), from
/// `cache` while nothing it shows has changed.
pub fn editor_scene(studio: &mut Studio, cache: &mut SceneCache) -> Arc<MapScene> {
    let with_session = matches!(
        (&studio.planner.session, studio.planner.algorithm),
        (Some(_), Algorithm::Aco | Algorithm::Diaco)
    ) && studio.session_fits_map();
    let session = studio.planner.session.as_ref().filter(|_| with_session);
    let frame = session.and(studio.shown_frame());
    let key = SceneKey::new(studio, session, frame, studio.hovered, None);
    cache.get(key, || compose_editor_scene(studio))
}

/// The scene of the editor's map view, composed now.
fn compose_editor_scene(studio: &mut Studio) -> MapScene {
    let optimal = if studio.layers.optimal {
        studio.optimal_path().map(|p| p.cells.clone())
    } else {
        None
    };
    let map = studio.doc.map();
    match (&studio.planner.session, studio.planner.algorithm) {
        (Some(session), Algorithm::Aco | Algorithm::Diaco) if studio.session_fits_map() => {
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

/// The compass names of the paper's eight sectors, 1 = N to 8 = NW.
const SECTOR_NAMES: [&str; 8] = ["N", "NE", "E", "SE", "S", "SW", "W", "NW"];

/// What the diffusion fan of the hovered cell shows, in words: the cell, the sector toward
/// the goal the fan is centred on, and the weights its cells receive of a deposit there.
pub fn diffusion_caption(studio: &Studio) -> Option<String> {
    if !studio.layers.diffusion_kernel || !studio.session_fits_map() {
        return None;
    }
    let cell = studio.hovered?;
    let map = studio.doc.map();
    let view = studio.planner.session.as_ref()?.view.as_ref()?;
    let fan = view.kernels.as_ref()?.get(map.index(cell))?;
    let head = format!(
        "Diffusion fan of n = {} (col {} row {})",
        map.grid_number(cell),
        cell.col,
        cell.row
    );
    if fan.is_empty() {
        return Some(format!(
            "{head}: no diffusion here (an obstacle, the goal, or too few free neighbours: N_exit/8 < δ)"
        ));
    }
    let goal = map.goal();
    // East is +col, north is −row.
    let bearing = crate::plan::diffusion::bearing_from_north(
        goal.col as f64 - cell.col as f64,
        cell.row as f64 - goal.row as f64,
    );
    let sector = crate::plan::diffusion::sector(bearing);
    let name = SECTOR_NAMES[usize::from(sector - 1)];
    let weights = fan.iter().map(|&(_, w)| w);
    let (min, max) = weights
        .clone()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), w| {
            (lo.min(w), hi.max(w))
        });
    let sum: f64 = weights.sum();
    let fan_width = studio.planner.session_basis.as_ref()?.params.fan;
    Some(format!(
        "{head}: centred on sector {sector} ({name}, toward the goal), {fan_width} sector(s) wide; {} cells get w = {} … {} of a deposit there (Σ {}); brighter = more",
        fan.len(),
        crate::render::raster::short_number(min),
        crate::render::raster::short_number(max),
        crate::render::raster::short_number(sum),
    ))
}
