//! Gathers what the layers show from the studio's runs and composes the map scene — once per
//! change of what it shows, not once per frame ([`SceneCache`]).

use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::app::planning::Algorithm;
use crate::app::planning::session::{PlannerSession, Snapshot};
use crate::app::studio::Studio;
use crate::map::{Cell, GridMap};
use crate::render::colormap::ValueRange;
use crate::render::layers::{LayerSet, MapScene, SceneData, compose, compose_in_range};

/// The scene of one planner run at one of its frames.
pub fn session_scene(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Snapshot>,
    layers: &LayerSet,
    hovered: Option<Cell>,
    overlays: Overlays<'_>,
) -> MapScene {
    scene_of(map, session, frame, layers, (hovered, overlays), None)
}

/// What the map view draws over a run besides its own layers.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overlays<'a> {
    /// The A* optimum.
    pub optimal: Option<&'a [Cell]>,
    /// The robot's footprint band.
    pub footprint_band: Option<&'a [u8]>,
    /// The place too narrow for the robot.
    pub too_narrow: Option<Cell>,
    /// Pheromone to show instead of the frame's (a stage of a played iteration).
    pub pheromone: Option<&'a [f64]>,
    /// Show the pheromone before the frame's iteration updated it (what its ants walked on)
    /// rather than after.
    pub before_update: bool,
}

/// Which pheromone a compare pane shows, for the scene cache's key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PheromoneShown {
    /// The frame's: after its iteration's update.
    #[default]
    AfterUpdate,
    /// Before the frame's iteration's update: what its ants walked on.
    BeforeUpdate,
    /// A stage of a played iteration (see `AntView::moves_shown`).
    PlayedStage(usize),
}

/// [`session_scene`] with the heat map coloured over `range` (a scale shared by two views),
/// with the `hovered` cell and the `overlays` as given.
pub fn session_scene_in_range(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Snapshot>,
    layers: &LayerSet,
    (hovered, overlays): (Option<Cell>, Overlays<'_>),
    range: ValueRange,
) -> MapScene {
    scene_of(
        map,
        session,
        frame,
        layers,
        (hovered, overlays),
        Some(range),
    )
}

fn scene_of(
    map: &GridMap,
    session: &PlannerSession,
    frame: Option<&Snapshot>,
    layers: &LayerSet,
    (hovered, overlays): (Option<Cell>, Overlays<'_>),
    range: Option<ValueRange>,
) -> MapScene {
    // Before the update of iteration k is after the update of k − 1 (τ(0) for k = 1).
    let shown_iteration = |f: &Snapshot| {
        f.record
            .iteration
            .saturating_sub(usize::from(overlays.before_update))
    };
    let pheromone: Option<Vec<f64>> = frame
        .and_then(|f| session.pheromone_at(shown_iteration(f)))
        .map(|values| values.iter().map(|&v| f64::from(v)).collect());
    let view = session.view.as_ref();
    let kernel = view
        .and_then(|v| v.kernels.as_ref())
        .zip(hovered)
        .and_then(|(kernels, cell)| kernels.get(map.index(cell)).map(|k| (cell, k.as_slice())));
    let data = SceneData {
        pheromone: overlays
            .pheromone
            .or(pheromone.as_deref())
            .or(view.map(|v| v.initial_pheromone.as_slice())),
        initial_pheromone: view.map(|v| v.initial_pheromone.as_slice()),
        heuristic: view.map(|v| v.heuristic.as_slice()),
        forces: view.and_then(|v| v.forces.as_deref()),
        kernel,
        ant_paths: frame.map_or(&[], |f| f.ant_paths.as_slice()),
        dead_ant_paths: frame.map_or(&[], |f| f.dead_ant_paths.as_slice()),
        iteration_best: frame.map(|f| f.record.best_path.as_slice()),
        iteration_worst: frame.map(|f| f.record.worst_path.as_slice()),
        best_so_far: frame.map(|f| f.best_so_far.as_slice()),
        optimal: overlays.optimal,
        footprint_band: overlays.footprint_band,
        too_narrow: overlays.too_narrow,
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
    /// The footprint's lethal distance, while the band layer shows (the gait parameters change
    /// it).
    footprint_lethal: Option<u64>,
    /// The place the Robot tab found too narrow for the robot.
    too_narrow: Option<Cell>,
    /// Which pheromone is shown.
    pheromone: PheromoneShown,
}

impl SceneKey {
    /// The key of `session` (if any) at `frame` on the studio's map, with `layers`, `hovered`
    /// and an optional shared colour `range`.
    pub fn new(
        studio: &Studio,
        session: Option<&PlannerSession>,
        frame: Option<&Snapshot>,
        hovered: Option<Cell>,
        range: Option<ValueRange>,
    ) -> Self {
        Self {
            document: (studio.doc.id(), studio.doc.revision()),
            session: session.map(|s| (s.id, s.snapshots.len(), s.view.is_some())),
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
            footprint_lethal: studio
                .footprint_lethal_m()
                .filter(|_| studio.layers.footprint_band)
                .map(f64::to_bits),
            too_narrow: studio.robot.too_narrow(),
            pheromone: PheromoneShown::AfterUpdate,
        }
    }

    /// The key with `pheromone` shown instead of the frame's after its update.
    pub fn showing(mut self, pheromone: PheromoneShown) -> Self {
        self.pheromone = pheromone;
        self
    }
}

/// The last scene a view composed and what it was composed from. A heat map of a 1024 × 1024
/// map takes tens of milliseconds to colour; the cache colours it once per new iteration,
/// edit or layer change, and every other frame reuses it. While a run streams in iterations
/// faster than that, a new one is coloured only once the time since the last colouring is
/// [`SceneCache::REFRESH_RATIO`] times what that colouring took, so colouring takes at most a
/// fifth of the UI thread; on small maps that is every iteration.
#[derive(Debug, Default)]
pub struct SceneCache {
    kept: Option<Kept>,
}

/// A composed scene, its key, and when and how fast it was composed.
#[derive(Debug)]
struct Kept {
    key: SceneKey,
    scene: Arc<MapScene>,
    composed_at: Instant,
    took: Duration,
}

impl SceneKey {
    /// Whether `self` is `earlier` with only more frames of the same run arrived (and the
    /// view following them): what a running planner changes.
    fn is_later_frame_of(&self, earlier: &SceneKey) -> bool {
        let same_session = |a: &SceneKey, b: &SceneKey| {
            a.session.map(|(id, _, view)| (id, view)) == b.session.map(|(id, _, view)| (id, view))
        };
        let more_frames = match (self.session, earlier.session) {
            (Some((_, now, _)), Some((_, then, _))) => now > then,
            _ => false,
        };
        more_frames
            && same_session(self, earlier)
            && SceneKey {
                session: None,
                frame: None,
                ..self.clone()
            } == SceneKey {
                session: None,
                frame: None,
                ..earlier.clone()
            }
    }
}

impl SceneCache {
    /// While iterations stream in, a new one is coloured once this many times the last
    /// colouring's duration has passed since it.
    pub const REFRESH_RATIO: u32 = 5;

    /// The scene for `key`: the kept one if its key is the same (or only newer frames of a
    /// running plan arrived too soon after the last colouring), else a new one from `compose`.
    pub fn get(&mut self, key: SceneKey, compose: impl FnOnce() -> MapScene) -> Arc<MapScene> {
        if let Some(kept) = &self.kept {
            let too_soon = kept.composed_at.elapsed() < kept.took * Self::REFRESH_RATIO;
            if kept.key == key || (too_soon && key.is_later_frame_of(&kept.key)) {
                return Arc::clone(&kept.scene);
            }
        }
        let began = Instant::now();
        let scene = Arc::new(compose());
        self.kept = Some(Kept {
            key,
            scene: Arc::clone(&scene),
            composed_at: Instant::now(),
            took: began.elapsed(),
        });
        scene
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
    let frame = session.and(studio.shown_snapshot());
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
    let band = if studio.layers.footprint_band {
        studio.footprint_band()
    } else {
        None
    };
    let band = band.as_deref().map(Vec::as_slice);
    let map = studio.doc.map();
    match (&studio.planner.session, studio.planner.algorithm) {
        (Some(session), Algorithm::Aco | Algorithm::Diaco) if studio.session_fits_map() => {
            session_scene(
                map,
                session,
                studio.shown_snapshot(),
                &studio.layers,
                studio.hovered,
                Overlays {
                    optimal: optimal.as_deref(),
                    footprint_band: band,
                    too_narrow: studio.robot.too_narrow(),
                    ..Overlays::default()
                },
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
                footprint_band: band,
                too_narrow: studio.robot.too_narrow(),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn key(frames: usize, frame: usize) -> SceneKey {
        SceneKey {
            document: (1, 0),
            session: Some((7, frames, true)),
            frame: Some(frame),
            layers: LayerSet::default(),
            hovered: None,
            corner_cutting: false,
            astar: None,
            range: None,
            footprint_lethal: None,
            too_narrow: None,
            pheromone: PheromoneShown::AfterUpdate,
        }
    }

    #[test]
    fn a_scene_is_composed_once_per_change_and_later_frames_wait_for_their_turn() {
        let mut cache = SceneCache::default();
        let count = std::cell::Cell::new(0);
        let get = |cache: &mut SceneCache, key: SceneKey, slow: bool| {
            cache.get(key, || {
                count.set(count.get() + 1);
                if slow {
                    std::thread::sleep(Duration::from_millis(40));
                }
                MapScene {
                    width: 1,
                    height: 1,
                    primitives: Vec::new(),
                    legend: None,
                }
            });
        };
        get(&mut cache, key(3, 3), false);
        get(&mut cache, key(3, 3), false);
        assert_eq!(count.get(), 1, "the same key reuses the scene");
        get(&mut cache, key(3, 2), false);
        assert_eq!(count.get(), 2, "scrubbing to another frame composes");
        get(&mut cache, key(4, 4), true);
        assert_eq!(count.get(), 3);
        // The last colouring took 40 ms: the next iteration waits 200 ms for its turn.
        get(&mut cache, key(5, 5), false);
        assert_eq!(
            count.get(),
            3,
            "a newer frame right after a slow colouring waits"
        );
        let mut layers = LayerSet::default();
        layers.grid_lines = !layers.grid_lines;
        get(
            &mut cache,
            SceneKey {
                layers,
                ..key(5, 5)
            },
            false,
        );
        assert_eq!(count.get(), 4, "a changed layer composes at once");
    }
}
