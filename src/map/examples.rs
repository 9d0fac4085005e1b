//! The maps shipped in `maps/`, built into the binary so the app's File ▸ Examples opens them
//! wherever it runs: the five 20×20 teaching and literature maps, the two 20×20 terrain maps
//! and the large maps of the
//! "Large maps" of docs/planners.md (a 256×256 city, a 412×395 game map, a real SLAM map, a 512×512
//! maze), each with its start and goal.

use super::GridMap;
use super::formats::diaco_json;
use crate::file_error::ParseError;

/// One shipped map: its menu label, what it shows, and its file's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Example {
    /// The label in the menu.
    pub label: &'static str,
    /// What the map is good for, for the tooltip.
    pub about: &'static str,
    /// The map file (our JSON).
    pub json: &'static str,
}

impl Example {
    /// The map itself.
    pub fn load(&self) -> Result<GridMap, ParseError> {
        diaco_json::parse(self.json)
    }
}

/// The map the app opens on and the gait's `avoidance` preset walks: Liu et al. (2017),
/// `maps/liu2017-20x20.json` (20 × 20, 1 m cells).
pub const DEFAULT: Example = Example {
    label: "Liu 2017 (20×20)",
    about: "The map of Liu et al. (2017), reference [25] of the paper; the default map.",
    json: include_str!("../../maps/liu2017-20x20.json"),
};

/// The map the gait's `avoidance` preset walks when no map is given: [`DEFAULT`].
pub fn avoidance_map() -> Result<GridMap, ParseError> {
    DEFAULT.load()
}

/// Every shipped map, small ones first.
pub const EXAMPLES: [Example; 11] = [
    DEFAULT,
    Example {
        label: "Classic MATLAB (20×20)",
        about: "The map of the widely used MATLAB grid ACO code.",
        json: include_str!("../../maps/classic-matlab-20x20.json"),
    },
    Example {
        label: "U-trap (20×20)",
        about: "A U-shaped trap facing the start: the straight line to the goal leads into it.",
        json: include_str!("../../maps/u-trap-20x20.json"),
    },
    Example {
        label: "Corridors (20×20)",
        about: "A serpentine route with one-cell pockets: ants that die in dead ends never get through.",
        json: include_str!("../../maps/corridors-20x20.json"),
    },
    Example {
        label: "Pillars (20×20)",
        about: "Scattered pillars: many near-optimal routes.",
        json: include_str!("../../maps/pillars-20x20.json"),
    },
    Example {
        label: "Swamp (20×20 terrain)",
        about: "A swamp with a mud rim across the straight line: the cheapest path walks round it.",
        json: include_str!("../../maps/terrain-swamp-20x20.json"),
    },
    Example {
        label: "Gravel strip (20×20 terrain)",
        about: "A rock in a field: the short way round is a gravel strip, the cheap way the longer floor above.",
        json: include_str!("../../maps/terrain-gravel-20x20.json"),
    },
    Example {
        label: "Boston (256×256 city)",
        about: "Boston_0_256 of the MovingAI city set, its longest scenario (379.53).",
        json: include_str!("../../maps/large/boston-0-256.json"),
    },
    Example {
        label: "orz100d (412×395 game map)",
        about: "orz100d of Dragon Age: Origins (MovingAI), its longest scenario (966.98).",
        json: include_str!("../../maps/large/orz100d.json"),
    },
    Example {
        label: "TurtleBot3 world (384×384 SLAM map)",
        about: "The real SLAM map of ROBOTIS' TurtleBot3 world at 0.05 m per cell; unknown cells are walls.",
        json: include_str!("../../maps/large/turtlebot3-world.json"),
    },
    Example {
        label: "Maze (512×512, corridors 32 wide)",
        about: "diaco generate maze --size 512x512 --corridor 32 --seed 1, corner to corner.",
        json: include_str!("../../maps/large/maze-512-c32.json"),
    },
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::MoveRule;
    use crate::plan::astar::astar;

    /// On both terrain maps the cheapest path is not the shortest: A* with costs pays less
    /// than the shortest path would, over a longer way.
    #[test]
    fn terrain_maps_make_the_cheapest_path_longer() {
        for example in EXAMPLES.iter().filter(|e| e.label.contains("terrain")) {
            let map = example.load().unwrap();
            assert!(map.has_costs(), "{}", example.label);
            let rule = MoveRule::NoCornerCutting;
            let cheapest = astar(&map, map.start(), map.goal(), rule).unwrap();
            let unweighted = map.without_costs();
            let shortest = astar(&unweighted, map.start(), map.goal(), rule).unwrap();
            assert!(
                cheapest.cost(&map) < shortest.cost(&map) - 1.0,
                "{}: {} vs {}",
                example.label,
                cheapest.cost(&map),
                shortest.cost(&map)
            );
            assert!(cheapest.length > shortest.length, "{}", example.label);
            assert_eq!(diaco_json::to_string(&map), example.json);
        }
    }

    #[test]
    fn every_example_loads_and_has_a_path() {
        for example in EXAMPLES {
            let map = example
                .load()
                .unwrap_or_else(|e| panic!("{}: {e}", example.label));
            let rule = MoveRule::NoCornerCutting;
            let path = astar(&map, map.start(), map.goal(), rule);
            assert!(path.is_some(), "{}", example.label);
        }
    }
}
