//! The map view as a display list: cells, a scalar field (pheromone, τ(0), η) as a heat map
//! with its legend, force arrows, a diffusion fan, paths and the start and goal markers.
//!
//! [`compose`] is the one place that decides what the map view shows. The app draws the
//! resulting [`MapScene`] with egui and the command line rasterises it with
//! [`super::raster`], so a PNG export is the very picture on screen. Coordinates are in cell
//! units: cell `(c, r)` covers `[c, c+1] × [r, r+1]`, y grows downward.

use rayon::prelude::*;

use super::colormap::{Rgba, Scale, ValueRange, viridis};
use crate::map::clearance::{LETHAL, MAX_INFLATION_COST};
use crate::map::{Cell, GridMap};

/// Colour of free cells.
pub const FREE: Rgba = [246, 246, 244, 255];
/// Colour of obstacle cells on the plain map.
pub const OBSTACLE: Rgba = [44, 44, 52, 255];
/// Colour of obstacle cells under a heat map: a grey that viridis never takes.
pub const OBSTACLE_OVER_HEAT: Rgba = [150, 150, 150, 255];
/// Colours of free cells by terrain cost 1–9 (index 0 unused): floor is [`FREE`], then
/// lighter to darker ground — grass, gravel, stairs, mud, …, swamp, and blue water at 9.
const TERRAIN: [Rgba; 10] = [
    FREE,
    FREE,
    [196, 226, 170, 255],
    [214, 206, 186, 255],
    [200, 184, 160, 255],
    [176, 140, 100, 255],
    [160, 130, 96, 255],
    [128, 140, 90, 255],
    [112, 124, 110, 255],
    [120, 164, 214, 255],
];

/// The colour of a free cell of terrain cost `cost` (1–9; floor is [`FREE`]).
pub fn terrain_color(cost: u8) -> Rgba {
    TERRAIN[usize::from(cost).min(TERRAIN.len() - 1)]
}

/// A potential-field arrow over a heat map.
pub const ARROW_ON_HEAT: Rgba = [255, 255, 255, 200];
/// A potential-field arrow over the plain map (light free cells).
pub const ARROW_ON_PLAIN: Rgba = [40, 40, 60, 220];
/// Colour of grid lines.
pub const GRID: Rgba = [0, 0, 0, 40];
/// Colour of the start marker.
pub const START: Rgba = [46, 160, 67, 255];
/// Colour of the goal marker.
pub const GOAL: Rgba = [214, 48, 49, 255];
/// The smallest radius of the start and goal markers, pixels: on a map whose cells are
/// smaller than that (256² and more cells in a window) they stay findable. The 3D view keeps
/// the same floor.
pub const MIN_MARKER_RADIUS_PX: f64 = 5.0;
/// The smallest radius of the diffusion kernel's source dot, pixels.
const MIN_KERNEL_RADIUS_PX: f64 = 2.0;

/// A point in cell units.
pub type Point = [f64; 2];

/// One thing to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// One colour per cell, row-major over the whole map: the background.
    Cells {
        /// `width × height` colours.
        colors: Vec<Rgba>,
    },
    /// Lines between all cells.
    GridLines {
        /// Line colour.
        color: Rgba,
    },
    /// A line through points, `width` in cells.
    Polyline {
        /// The points.
        points: Vec<Point>,
        /// Stroke width in cells.
        width: f64,
        /// Stroke colour.
        color: Rgba,
    },
    /// A filled disc.
    Disc {
        /// Centre.
        centre: Point,
        /// Radius in cells.
        radius: f64,
        /// The smallest radius it is drawn with, pixels, however small the cells are.
        min_radius_px: f64,
        /// Fill colour.
        color: Rgba,
    },
    /// An arrow from `from` to `to`.
    Arrow {
        /// Tail.
        from: Point,
        /// Head.
        to: Point,
        /// Stroke width in cells.
        width: f64,
        /// Colour.
        color: Rgba,
    },
    /// A filled rectangle over one cell, e.g. a diffusion weight.
    CellFill {
        /// The cell.
        cell: Cell,
        /// Fill colour (usually translucent).
        color: Rgba,
    },
    /// Text centred at a point, `size` its height in cells.
    Label {
        /// Centre of the text.
        at: Point,
        /// The text.
        text: String,
        /// Height in cells.
        size: f64,
        /// Colour.
        color: Rgba,
    },
}

/// The colour scale of the heat map, shown beside the map.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// What the colours mean (`pheromone τ`, …).
    pub label: String,
    /// The value range and scale.
    pub range: ValueRange,
}

/// The map view: primitives in drawing order, and the legend of the heat map if one is shown.
#[derive(Debug, Clone, PartialEq)]
pub struct MapScene {
    /// Map width in cells.
    pub width: usize,
    /// Map height in cells.
    pub height: usize,
    /// What to draw, back to front.
    pub primitives: Vec<Primitive>,
    /// The heat map's legend.
    pub legend: Option<Legend>,
}

/// Which scalar field colours the free cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum FieldLayer {
    /// Plain map.
    #[default]
    None,
    /// The pheromone τ of the shown iteration.
    Pheromone,
    /// The initial pheromone τ(0).
    InitialPheromone,
    /// The heuristic η of moving into each cell.
    Heuristic,
}

impl FieldLayer {
    /// Every field layer, for menus.
    pub const ALL: [FieldLayer; 4] = [
        FieldLayer::None,
        FieldLayer::Pheromone,
        FieldLayer::InitialPheromone,
        FieldLayer::Heuristic,
    ];

    /// A short name for menus and legends.
    pub fn label(self) -> &'static str {
        match self {
            FieldLayer::None => "none",
            FieldLayer::Pheromone => "pheromone τ",
            FieldLayer::InitialPheromone => "initial pheromone τ(0)",
            FieldLayer::Heuristic => "heuristic η",
        }
    }
}

/// The layers a user switched on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSet {
    /// The heat map.
    pub field: FieldLayer,
    /// Linear or logarithmic heat map.
    pub scale: Scale,
    /// Lines between cells.
    pub grid_lines: bool,
    /// Paper grid numbers in the cells.
    pub grid_numbers: bool,
    /// Artificial potential field arrows.
    pub force_arrows: bool,
    /// The diffusion fan of the hovered cell.
    pub diffusion_kernel: bool,
    /// Every ant path of the shown iteration.
    pub ant_paths: bool,
    /// The shown iteration's best path.
    pub iteration_best: bool,
    /// The shown iteration's worst path.
    pub iteration_worst: bool,
    /// The best path found so far.
    pub best_so_far: bool,
    /// The A* optimal path.
    pub optimal: bool,
    /// The robot's footprint band: the cells too near an obstacle for the robot, and the
    /// inflation cost beyond them.
    #[serde(default)]
    pub footprint_band: bool,
}

impl Default for LayerSet {
    fn default() -> Self {
        Self {
            field: FieldLayer::Pheromone,
            scale: Scale::Log,
            grid_lines: true,
            grid_numbers: false,
            force_arrows: false,
            diffusion_kernel: false,
            ant_paths: false,
            iteration_best: true,
            iteration_worst: false,
            best_so_far: true,
            optimal: true,
            footprint_band: false,
        }
    }
}

/// The colour of the robot's lethal band: cells too near an obstacle for the robot.
pub const FOOTPRINT_LETHAL: Rgba = [232, 120, 40, 255];

/// `base` with the footprint band of a cell laid over it: the lethal band half covers it, the
/// inflation cost tints it in proportion.
fn with_band(base: Rgba, band: u8) -> Rgba {
    let share = match band {
        0 => return base,
        LETHAL => 0.5,
        extra => 0.35 * f64::from(extra) / f64::from(MAX_INFLATION_COST),
    };
    let mix = |a: u8, b: u8| (f64::from(a) * (1.0 - share) + f64::from(b) * share).round() as u8;
    [
        mix(base[0], FOOTPRINT_LETHAL[0]),
        mix(base[1], FOOTPRINT_LETHAL[1]),
        mix(base[2], FOOTPRINT_LETHAL[2]),
        base[3],
    ]
}

/// What a path layer is, which decides its colour and width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathStyle {
    /// One ant's path (thin, translucent).
    Ant,
    /// The walk of an ant that died (thin, translucent red).
    DeadAnt,
    /// The iteration's best path.
    IterationBest,
    /// The iteration's worst path.
    IterationWorst,
    /// The best path so far.
    BestSoFar,
    /// The A* optimum.
    Optimal,
}

impl PathStyle {
    /// Colour and stroke width in cells.
    pub fn stroke(self) -> (Rgba, f64) {
        match self {
            PathStyle::Ant => ([90, 90, 90, 60], 0.06),
            PathStyle::DeadAnt => ([220, 50, 50, 110], 0.06),
            PathStyle::IterationBest => ([255, 140, 0, 230], 0.16),
            PathStyle::IterationWorst => ([200, 40, 160, 200], 0.12),
            PathStyle::BestSoFar => ([230, 60, 30, 255], 0.22),
            PathStyle::Optimal => ([0, 170, 220, 220], 0.12),
        }
    }
}

/// Everything the layers may show, each part optional.
#[derive(Debug, Clone, Copy, Default)]
pub struct SceneData<'a> {
    /// Pheromone of the shown iteration, one value per cell.
    pub pheromone: Option<&'a [f64]>,
    /// Initial pheromone τ(0), one value per cell.
    pub initial_pheromone: Option<&'a [f64]>,
    /// Heuristic η of moving into each cell, one value per cell.
    pub heuristic: Option<&'a [f64]>,
    /// The potential-field force at each cell, `[F_x, F_y]` in world axes (y north).
    pub forces: Option<&'a [[f64; 2]]>,
    /// A cell and its diffusion fan: `(target cell, weight)` pairs.
    pub kernel: Option<(Cell, &'a [(Cell, f64)])>,
    /// Every ant path of the shown iteration.
    pub ant_paths: &'a [Vec<Cell>],
    /// The walk of every ant that died in the shown iteration.
    pub dead_ant_paths: &'a [Vec<Cell>],
    /// The shown iteration's best path.
    pub iteration_best: Option<&'a [Cell]>,
    /// The shown iteration's worst path.
    pub iteration_worst: Option<&'a [Cell]>,
    /// The best path so far.
    pub best_so_far: Option<&'a [Cell]>,
    /// The A* optimum.
    pub optimal: Option<&'a [Cell]>,
    /// The robot's footprint band, one entry per cell ([`crate::map::clearance::Inflation::band`]).
    pub footprint_band: Option<&'a [u8]>,
    /// Where the map is too narrow for the robot (the place a "does not fit" names): circled.
    pub too_narrow: Option<Cell>,
}

/// The colour of the circle round a place too narrow for the robot.
pub const TOO_NARROW: Rgba = [200, 30, 200, 255];

/// A circle round `cell` that shows at any zoom: at least 1.5 cells, and a sixtieth of the
/// map's longer side, across.
fn too_narrow_circle(map: &GridMap, cell: Cell) -> Primitive {
    let radius = (map.width().max(map.height()) as f64 / 60.0).max(1.5);
    let [cx, cy] = centre(cell);
    let points = (0..=48)
        .map(|k| {
            let angle = std::f64::consts::TAU * f64::from(k) / 48.0;
            [cx + radius * angle.cos(), cy + radius * angle.sin()]
        })
        .collect();
    Primitive::Polyline {
        points,
        width: radius / 6.0,
        color: TOO_NARROW,
    }
}

fn centre(cell: Cell) -> Point {
    [cell.col as f64 + 0.5, cell.row as f64 + 0.5]
}

/// Builds the map view for `map` with the `layers` switched on, from whatever `data` holds.
pub fn compose(map: &GridMap, data: &SceneData<'_>, layers: &LayerSet) -> MapScene {
    compose_in_range(map, data, layers, None)
}

/// [`compose`] with the heat map coloured over `range` when given (a colour scale shared by
/// several views), else over the range of its own values.
pub fn compose_in_range(
    map: &GridMap,
    data: &SceneData<'_>,
    layers: &LayerSet,
    range: Option<ValueRange>,
) -> MapScene {
    let mut primitives = Vec::new();
    let field = match layers.field {
        FieldLayer::None => None,
        FieldLayer::Pheromone => data.pheromone,
        FieldLayer::InitialPheromone => data.initial_pheromone,
        FieldLayer::Heuristic => data.heuristic,
    }
    .filter(|values| values.len() == map.len());
    let range = field.and_then(|values| {
        range.filter(|r| r.scale == layers.scale).or_else(|| {
            let free_values = values
                .iter()
                .zip(map.obstacle_mask())
                .filter(|&(_, &blocked)| !blocked)
                .map(|(&v, _)| v);
            ValueRange::of(free_values, layers.scale)
        })
    });
    let normalise = range.map(|range| range.normaliser());
    let band = data
        .footprint_band
        .filter(|band| layers.footprint_band && band.len() == map.len());
    // Terrain lies under the heat map: free cells show their terrain unless a field covers them.
    // On every core: a 4096² map has 16.7 M cells to colour.
    let colors = map
        .obstacle_mask()
        .par_iter()
        .zip(map.costs().par_iter())
        .enumerate()
        .map(|(index, (&blocked, &cost))| {
            let color = match (blocked, field, &normalise) {
                (true, Some(_), Some(_)) => OBSTACLE_OVER_HEAT,
                (true, _, _) => OBSTACLE,
                (false, Some(values), Some(normalise)) => viridis(normalise(values[index])),
                _ => terrain_color(cost),
            };
            band.map_or(color, |band| with_band(color, band[index]))
        })
        .collect();
    primitives.push(Primitive::Cells { colors });
    if layers.grid_lines {
        primitives.push(Primitive::GridLines { color: GRID });
    }
    if layers.grid_numbers {
        for index in 0..map.len() {
            let cell = map.cell_at(index);
            primitives.push(Primitive::Label {
                at: centre(cell),
                text: map.grid_number(cell).to_string(),
                size: 0.28,
                color: if map.is_blocked(cell) {
                    [200, 200, 200, 255]
                } else {
                    [30, 30, 30, 200]
                },
            });
        }
    }
    if layers.diffusion_kernel
        && let Some((source, fan)) = data.kernel
    {
        let max_weight = fan.iter().map(|&(_, w)| w).fold(0.0, f64::max);
        for &(cell, weight) in fan {
            let alpha = if max_weight > 0.0 {
                60.0 + 170.0 * weight / max_weight
            } else {
                60.0
            };
            primitives.push(Primitive::CellFill {
                cell,
                color: [255, 255, 255, alpha as u8],
            });
        }
        primitives.push(Primitive::Disc {
            centre: centre(source),
            radius: 0.2,
            min_radius_px: MIN_KERNEL_RADIUS_PX,
            color: [255, 255, 255, 255],
        });
    }
    if layers.force_arrows
        && let Some(forces) = data.forces.filter(|f| f.len() == map.len())
    {
        // Light over a heat map, dark over the plain map's light cells: never white on white.
        let arrow_color = if range.is_some() {
            ARROW_ON_HEAT
        } else {
            ARROW_ON_PLAIN
        };
        for (index, &[fx, fy]) in forces.iter().enumerate() {
            let cell = map.cell_at(index);
            let norm = fx.hypot(fy);
            if map.is_blocked(cell) || norm.is_nan() || norm <= 0.0 {
                continue;
            }
            // Screen y grows downward, the force's y points north.
            let [cx, cy] = centre(cell);
            let (ux, uy) = (fx / norm * 0.4, -fy / norm * 0.4);
            primitives.push(Primitive::Arrow {
                from: [cx - ux, cy - uy],
                to: [cx + ux, cy + uy],
                width: 0.05,
                color: arrow_color,
            });
        }
    }
    let mut path = |cells: Option<&[Cell]>, on: bool, style: PathStyle| {
        let Some(cells) = cells.filter(|c| on && c.len() > 1) else {
            return;
        };
        let (color, width) = style.stroke();
        primitives.push(Primitive::Polyline {
            points: cells.iter().map(|&c| centre(c)).collect(),
            width,
            color,
        });
    };
    for dead in data.dead_ant_paths {
        path(Some(dead), layers.ant_paths, PathStyle::DeadAnt);
    }
    for ant in data.ant_paths {
        path(Some(ant), layers.ant_paths, PathStyle::Ant);
    }
    path(data.optimal, layers.optimal, PathStyle::Optimal);
    path(
        data.iteration_worst,
        layers.iteration_worst,
        PathStyle::IterationWorst,
    );
    path(
        data.iteration_best,
        layers.iteration_best,
        PathStyle::IterationBest,
    );
    path(data.best_so_far, layers.best_so_far, PathStyle::BestSoFar);
    for (cell, color) in [(map.start(), START), (map.goal(), GOAL)] {
        primitives.push(Primitive::Disc {
            centre: centre(cell),
            radius: 0.36,
            min_radius_px: MIN_MARKER_RADIUS_PX,
            color,
        });
    }
    if let Some(cell) = data.too_narrow.filter(|&cell| map.contains(cell)) {
        primitives.push(too_narrow_circle(map, cell));
    }
    MapScene {
        width: map.width(),
        height: map.height(),
        primitives,
        legend: range.map(|range| Legend {
            label: layers.field.label().to_owned(),
            range,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obstacles_stay_dark_under_the_heat_map() {
        let mut map = GridMap::new("t", 3, 1).unwrap();
        map.set_blocked(Cell::new(1, 0), true);
        let pheromone = [1.0, 50.0, 2.0];
        let data = SceneData {
            pheromone: Some(&pheromone),
            ..SceneData::default()
        };
        let layers = LayerSet {
            scale: Scale::Linear,
            ..LayerSet::default()
        };
        let scene = compose(&map, &data, &layers);
        let Primitive::Cells { colors } = &scene.primitives[0] else {
            panic!("cells come first");
        };
        assert_eq!(colors[1], OBSTACLE_OVER_HEAT);
        assert_eq!(colors[0], viridis(0.0));
        assert_eq!(colors[2], viridis(1.0));
        let legend = scene.legend.unwrap();
        assert_eq!((legend.range.min, legend.range.max), (1.0, 2.0));
    }

    #[test]
    fn force_arrows_are_dark_on_the_plain_map_and_light_on_a_heat_map_and_a_shared_range_wins() {
        let map = GridMap::new("t", 2, 1).unwrap();
        let forces = [[1.0, 0.0], [0.0, 1.0]];
        let pheromone = [1.0, 3.0];
        let data = SceneData {
            forces: Some(&forces),
            pheromone: Some(&pheromone),
            ..SceneData::default()
        };
        let arrow_colors = |scene: &MapScene| -> Vec<Rgba> {
            scene
                .primitives
                .iter()
                .filter_map(|p| match p {
                    Primitive::Arrow { color, .. } => Some(*color),
                    _ => None,
                })
                .collect()
        };
        let plain = LayerSet {
            field: FieldLayer::None,
            force_arrows: true,
            ..LayerSet::default()
        };
        let heat = LayerSet {
            field: FieldLayer::Pheromone,
            scale: Scale::Linear,
            ..plain
        };
        assert_eq!(
            arrow_colors(&compose(&map, &data, &plain)),
            [ARROW_ON_PLAIN; 2]
        );
        assert_eq!(
            arrow_colors(&compose(&map, &data, &heat)),
            [ARROW_ON_HEAT; 2]
        );
        let shared = ValueRange {
            min: 0.0,
            max: 6.0,
            scale: Scale::Linear,
        };
        let scene = compose_in_range(&map, &data, &heat, Some(shared));
        assert_eq!(scene.legend.unwrap().range, shared);
    }

    #[test]
    fn paths_need_their_layer() {
        let map = GridMap::new("t", 3, 3).unwrap();
        let best = [Cell::new(0, 0), Cell::new(1, 1)];
        let data = SceneData {
            best_so_far: Some(&best),
            ..SceneData::default()
        };
        let on = compose(&map, &data, &LayerSet::default());
        let off = compose(
            &map,
            &data,
            &LayerSet {
                best_so_far: false,
                ..LayerSet::default()
            },
        );
        let lines = |s: &MapScene| {
            s.primitives
                .iter()
                .filter(|p| matches!(p, Primitive::Polyline { .. }))
                .count()
        };
        assert_eq!(lines(&on), 1);
        assert_eq!(lines(&off), 0);
    }

    #[test]
    fn the_footprint_band_tints_cells_and_a_place_too_narrow_is_circled() {
        let map = GridMap::new("t", 3, 1).unwrap();
        let band = [LETHAL, 4, 0];
        let data = SceneData {
            footprint_band: Some(&band),
            too_narrow: Some(Cell::new(1, 0)),
            ..SceneData::default()
        };
        let layers = LayerSet {
            field: FieldLayer::None,
            footprint_band: true,
            ..LayerSet::default()
        };
        let scene = compose(&map, &data, &layers);
        let Primitive::Cells { colors } = &scene.primitives[0] else {
            panic!("cells come first");
        };
        assert_eq!(colors[2], FREE, "no band, no tint");
        assert_eq!(colors[0], with_band(FREE, LETHAL));
        assert_ne!(colors[1], FREE);
        assert_ne!(
            colors[1], colors[0],
            "the inflation tints less than the band"
        );
        let circled = scene
            .primitives
            .iter()
            .any(|p| matches!(p, Primitive::Polyline { color, .. } if *color == TOO_NARROW));
        assert!(circled);
        let hidden = compose(
            &map,
            &data,
            &LayerSet {
                footprint_band: false,
                ..layers
            },
        );
        let Primitive::Cells { colors } = &hidden.primitives[0] else {
            panic!("cells come first");
        };
        assert_eq!(colors[0], FREE, "the band is a layer");
    }
}
