//! Criterion benchmarks of the foundation: A* on a 512×512 maze (plain, and with corridors 4
//! wide and random terrain costs 1–9), the 160 arena scenarios, A* across real-sized open maps
//! (an open 4096×4096 grid, nav2's depot hall and warehouse; setup included), and loading a
//! 4096×4096 map (version 1, version 2 with random terrain, MovingAI, ROS).
//!
//! Run with `cargo bench --bench astar`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use diaco::fsutil::read_text;
use diaco::map::formats::{LoadOptions, load_map, save_map, scen};
use diaco::map::generate::{maze, random_obstacles, random_terrain, wide_maze};
use diaco::map::{Cell, GridMap, MoveRule};
use diaco::plan::astar::AStar;
use diaco::plan::scenarios::run_scenarios;

fn astar_maze(c: &mut Criterion) {
    let Ok(map) = maze(512, 512, 1) else { return };
    let mut search = AStar::new(&map, MoveRule::NoCornerCutting);
    c.bench_function("astar_maze_512x512", |b| {
        b.iter(|| black_box(search.find(map.start(), map.goal())));
    });
}

/// A* on 512×512 mazes with corridors 2 and 4 cells wide (room to step round a costly
/// cell), with random costs 1–9 on every free cell and, as the baseline, without.
fn astar_weighted_maze(c: &mut Criterion) {
    let mut group = c.benchmark_group("astar_weighted_maze_512x512");
    for corridor in [2, 4] {
        let Ok(plain) = wide_maze(512, 512, corridor, 1) else {
            return;
        };
        let mut weighted = plain.clone();
        random_terrain(&mut weighted, 9, 1);
        for (label, map) in [("costs_1_to_9", &weighted), ("unweighted", &plain)] {
            let mut search = AStar::new(map, MoveRule::NoCornerCutting);
            group.bench_function(format!("corridor_{corridor}_{label}"), |b| {
                b.iter(|| black_box(search.find(map.start(), map.goal())));
            });
        }
    }
    group.finish();
}

fn arena_scenarios(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai");
    let Ok(loaded) = load_map(&root.join("arena.map"), &LoadOptions::default()) else {
        return;
    };
    let Ok(text) = read_text(&root.join("arena.map.scen")) else {
        return;
    };
    let Ok(scenarios) = scen::parse(&text) else {
        return;
    };
    c.bench_function("astar_arena_160_scenarios", |b| {
        b.iter(|| black_box(run_scenarios(&loaded.map, &scenarios)));
    });
}

/// One A* query per iteration with its setup (`AStar::new`) inside the timed closure, as a
/// planner that is handed a map and two cells pays it: the open 4096×4096 grid corner to
/// corner, nav2's depot hall (116,149) → (467,61), and nav2's warehouse between its corners
/// (10,0) → (753,1673) and between the endpoints the loader places (`map/endpoints.rs`: far
/// apart in the largest free area, where the path runs round a wall the straight line crosses).
fn astar_open_maps(c: &mut Criterion) {
    let nav2 = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/ros-nav2");
    let mut cases: Vec<(&str, GridMap, Cell, Cell)> = Vec::new();
    if let Ok(open) = GridMap::new("open", 4096, 4096) {
        cases.push((
            "open_4096x4096",
            open,
            Cell::new(0, 0),
            Cell::new(4095, 4095),
        ));
    }
    if let Ok(depot) = load_map(&nav2.join("depot.yaml"), &LoadOptions::default()) {
        cases.push((
            "nav2_depot",
            depot.map,
            Cell::new(116, 149),
            Cell::new(467, 61),
        ));
    }
    if let Ok(warehouse) = load_map(&nav2.join("warehouse.yaml"), &LoadOptions::default()) {
        let (start, goal) = (warehouse.map.start(), warehouse.map.goal());
        cases.push((
            "nav2_warehouse_corners",
            warehouse.map.clone(),
            Cell::new(10, 0),
            Cell::new(753, 1673),
        ));
        cases.push(("nav2_warehouse_placed", warehouse.map, start, goal));
    }
    let mut group = c.benchmark_group("astar_open");
    for (name, map, start, goal) in &cases {
        group.bench_function(*name, |b| {
            b.iter(|| black_box(AStar::new(map, MoveRule::NoCornerCutting).find(*start, *goal)));
        });
    }
    group.finish();
}

fn load_large_map(c: &mut Criterion) {
    let Ok(map) = random_obstacles(4096, 4096, 0.2, 1) else {
        return;
    };
    let mut weighted = map.clone();
    random_terrain(&mut weighted, 9, 1);
    let Ok(dir) = tempfile::tempdir() else { return };
    let mut group = c.benchmark_group("load_4096x4096");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    let files = [
        ("map.json", &map),
        ("map-v2.json", &weighted),
        ("map.map", &map),
        ("map.yaml", &map),
    ];
    for (file_name, map) in files {
        let path = dir.path().join(file_name);
        if save_map(map, &path).is_err() {
            continue;
        }
        group.bench_function(file_name, |b| {
            b.iter(|| black_box(load_map(&path, &LoadOptions::default())));
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    astar_maze,
    astar_weighted_maze,
    arena_scenarios,
    astar_open_maps,
    load_large_map
);
criterion_main!(benches);
