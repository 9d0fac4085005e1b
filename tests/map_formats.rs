//! Map formats: save ∘ load = id for every writable format (property-tested on random maps),
//! the ROS map_server oracle, and the literature maps' published optima.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use diaco::map::formats::ros::{decode_occupancy, parse_meta};
use diaco::map::formats::{LoadOptions, MapFormat, load_map, save_map};
use diaco::map::generate::{random_obstacles, random_terrain};
use diaco::map::terrain::{TerrainClass, TerrainTable};
use diaco::map::{Cell, GridMap, MoveRule};
use diaco::plan::astar::astar;
use proptest::prelude::*;

mod common;
use common::repo;

fn random_map(width: usize, height: usize, density: f64, seed: u64) -> GridMap {
    let mut map = random_obstacles(width, height, density, seed).unwrap();
    map.set_cell_size_m(0.05 * (1 + seed % 40) as f64).unwrap();
    map.set_name(format!("random \"{seed}\""));
    map
}

fn round_trip(map: &GridMap, file_name: &str) -> GridMap {
    round_trip_with(map, file_name, &LoadOptions::default())
}

fn round_trip_with(map: &GridMap, file_name: &str, options: &LoadOptions) -> GridMap {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(file_name);
    save_map(map, &path).unwrap();
    load_map(&path, options).unwrap().map
}

/// A random map with random terrain costs (and, for odd seeds, a table of its own).
fn weighted_map(width: usize, height: usize, density: f64, seed: u64) -> GridMap {
    let mut map = random_map(width, height, density, seed);
    random_terrain(&mut map, 1 + (seed % 9) as u8, seed);
    if seed % 2 == 1 {
        let class = |name: &str, cost| TerrainClass {
            name: name.to_owned(),
            cost,
        };
        map.set_terrain(
            TerrainTable::new(vec![class("floor", 1), class("ice \"slick\"", 6)]).unwrap(),
        );
    }
    map
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn diaco_json_round_trip_is_identity(
        width in 1usize..40, height in 1usize..40, density in 0.0f64..0.6, seed in 0u64..1000
    ) {
        let mut map = random_map(width, height, density, seed);
        map.set_origin_m((seed % 2 == 0).then_some([-1.25, 3.5, 0.1]));
        prop_assert_eq!(round_trip(&map, "m.json"), map);
    }

    #[test]
    fn diaco_json_round_trip_keeps_terrain(
        width in 1usize..40, height in 1usize..40, density in 0.0f64..0.6, seed in 0u64..1000
    ) {
        let map = weighted_map(width, height, density, seed);
        prop_assert_eq!(round_trip(&map, "m.json"), map);
    }

    #[test]
    fn ros_scale_round_trip_keeps_costs(
        width in 1usize..40, height in 1usize..40, density in 0.0f64..0.6, seed in 0u64..1000
    ) {
        let map = weighted_map(width, height, density, seed);
        let options = LoadOptions { ros_scale_costs: true, ..LoadOptions::default() };
        let back = round_trip_with(&map, "m.yaml", &options);
        prop_assert_eq!(back.obstacle_mask(), map.obstacle_mask());
        prop_assert_eq!(back.costs(), map.costs());
        // Without the option a scale map decodes as map_server does: terrain is occupied
        // (when that leaves a free cell at all).
        let costly = map.costs().iter().filter(|&&c| c > 1).count();
        if map.obstacle_count() + costly < map.len() {
            let plain = round_trip(&map, "m.yaml");
            prop_assert_eq!(plain.obstacle_count(), map.obstacle_count() + costly);
        }
    }

    #[test]
    fn movingai_round_trip_keeps_cells(
        width in 1usize..40, height in 1usize..40, density in 0.0f64..0.6, seed in 0u64..1000
    ) {
        let map = random_map(width, height, density, seed);
        let back = round_trip(&map, "m.map");
        prop_assert_eq!((back.width(), back.height()), (map.width(), map.height()));
        prop_assert_eq!(back.obstacle_mask(), map.obstacle_mask());
    }

    #[test]
    fn ros_round_trip_keeps_cells_resolution_and_origin(
        width in 1usize..40, height in 1usize..40, density in 0.0f64..0.6, seed in 0u64..1000
    ) {
        let mut map = random_map(width, height, density, seed);
        map.set_origin_m(Some([seed as f64 * 0.1, -2.0, 0.5]));
        let back = round_trip(&map, "m.yaml");
        prop_assert_eq!(back.obstacle_mask(), map.obstacle_mask());
        prop_assert_eq!(back.cell_size_m(), map.cell_size_m());
        prop_assert_eq!(back.origin_m(), map.origin_m());
    }
}

#[test]
fn ros_testmap_decodes_like_map_server() {
    #[derive(serde::Deserialize)]
    struct Expected {
        width: usize,
        height: usize,
        data: Vec<i8>,
    }
    let expected: Expected = serde_json::from_str(
        &std::fs::read_to_string(repo("tests/data/ros/testmap.expected.json")).unwrap(),
    )
    .unwrap();
    let yaml_path = repo("tests/data/ros/testmap.yaml");
    let meta = parse_meta(&std::fs::read_to_string(&yaml_path).unwrap()).unwrap();
    // The YAML names the PNG; the PGM beside it must decode to the same grid.
    for image in ["testmap.png", "testmap.pgm"] {
        let meta = diaco::map::formats::ros::RosMapMeta {
            image: image.to_owned(),
            ..meta.clone()
        };
        let grid = decode_occupancy(&yaml_path, &meta).unwrap();
        assert_eq!((grid.width, grid.height), (expected.width, expected.height));
        assert_eq!(grid.data, expected.data, "{image}");
    }
    let loaded = load_map(&yaml_path, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.format, MapFormat::Ros);
    assert_eq!(loaded.map.cell_size_m(), 0.1);
    assert_eq!(loaded.map.origin_m(), Some([2.0, 3.0, 1.0]));
    // Lower-left first in the oracle, row 0 at the top in our grid.
    for (index, &value) in expected.data.iter().enumerate() {
        let cell = Cell::new(index % 10, 9 - index / 10);
        assert_eq!(loaded.map.is_blocked(cell), value != 0, "{cell}");
    }
}

#[test]
fn literature_maps_reach_their_published_optima() {
    for name in ["liu2017-20x20", "classic-matlab-20x20"] {
        #[derive(serde::Deserialize)]
        struct Optima {
            optimal_length_no_corner_cutting: f64,
            optimal_length_with_corner_cutting: f64,
        }
        let source = repo(&format!("tests/data/literature/{name}.json"));
        let optima: Optima =
            serde_json::from_str(&std::fs::read_to_string(&source).unwrap()).unwrap();
        let literature = load_map(&source, &LoadOptions::default()).unwrap();
        assert_eq!(literature.format, MapFormat::Literature);
        let shipped =
            load_map(&repo(&format!("maps/{name}.json")), &LoadOptions::default()).unwrap();
        assert!(
            shipped.map.same_layout(&literature.map),
            "maps/{name}.json differs from its source"
        );
        let map = &shipped.map;
        for (rule, optimum) in [
            (
                MoveRule::NoCornerCutting,
                optima.optimal_length_no_corner_cutting,
            ),
            (
                MoveRule::CornerCutting,
                optima.optimal_length_with_corner_cutting,
            ),
        ] {
            let path = astar(map, map.start(), map.goal(), rule).unwrap();
            assert!(
                (path.length - optimum).abs() < 1e-5,
                "{name} {rule:?}: {}",
                path.length
            );
        }
    }
}

#[test]
fn every_shipped_map_loads_and_has_a_path() {
    let mut checked = 0;
    for entry in std::fs::read_dir(repo("maps")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let map = load_map(&path, &LoadOptions::default()).unwrap().map;
            assert!(
                astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting).is_some(),
                "{} has no path from start to goal",
                path.display()
            );
            checked += 1;
        }
    }
    assert!(checked >= 5);
}

#[test]
fn png_import_reads_dark_pixels_as_obstacles() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("drawn.png");
    let mut image = image::RgbImage::from_pixel(5, 4, image::Rgb([250, 250, 250]));
    image.put_pixel(2, 1, image::Rgb([20, 20, 20]));
    image.put_pixel(3, 1, image::Rgb([140, 140, 140]));
    image.save(&path).unwrap();
    let loaded = load_map(&path, &LoadOptions::default()).unwrap();
    assert!(loaded.map.is_blocked(Cell::new(2, 1)));
    assert!(loaded.map.is_free(Cell::new(3, 1)));
    let strict = load_map(
        &path,
        &LoadOptions {
            png_threshold: 200,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert!(strict.map.is_blocked(Cell::new(3, 1)));
}

/// A MovingAI map holds only swamp and water: writing mud there would lose it, so the save is
/// refused with the cell and the formats that keep it, and nothing is written.
#[test]
fn terrain_a_movingai_map_cannot_hold_is_not_written() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut map = GridMap::new("mud", 4, 3).unwrap_or_else(|e| panic!("{e}"));
    map.set_cost(Cell::new(2, 1), 5)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = dir.path().join("mud.map");
    let error = save_map(&map, &out).map(|_| ()).unwrap_err().to_string();
    assert!(
        error.contains("cell (2, 1) costs 5 and would be lost"),
        "{error}"
    );
    assert!(!out.exists());
    // Swamp is what the format has a letter for.
    map.set_cost(Cell::new(2, 1), 7)
        .unwrap_or_else(|e| panic!("{e}"));
    save_map(&map, &out).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(round_trip(&map, "m.map").cost(Cell::new(2, 1)), 7);
}
