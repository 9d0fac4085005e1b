//! Criterion benchmarks of the ant colony planners: one DIACO run and one ACO run of 50 ants ×
//! 200 iterations on the Liu 2017 20×20 map, the ant steps per second of each, how a run
//! scales on 32×32, 128×128 and 256×256 random maps, and one whole `diaco+` run (50 × 200) on
//! the shipped 256×256 city map and the 512×512 maze (`-- large`).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use diaco::map::formats::{LoadOptions, load_map};
use diaco::map::generate::random_obstacles;
use diaco::map::{GridMap, MoveRule};
use diaco::plan::astar::astar;
use diaco::plan::colony::Colony;
use diaco::plan::params::Parameters;

/// The seed of every benchmark run.
const SEED: u64 = 1;

fn shipped_map(name: &str) -> GridMap {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps")
        .join(name);
    match load_map(&path, &LoadOptions::default()) {
        Ok(loaded) => loaded.map,
        Err(error) => panic!("cannot load the benchmark map: {error}"),
    }
}

fn colony<'map>(map: &'map GridMap, algorithm: &str, iterations: usize) -> Colony<'map> {
    let params = match Parameters::for_algorithm(algorithm) {
        Ok(params) => Parameters {
            iterations,
            ..params
        },
        Err(error) => panic!("{error}"),
    };
    match Colony::new(map, params) {
        Ok(colony) => colony,
        Err(error) => panic!("{error}"),
    }
}

/// One whole run of each preset on the Liu 2017 map, with its ant steps as throughput.
fn liu2017_runs(c: &mut Criterion) {
    let map = shipped_map("liu2017-20x20.json");
    let mut group = c.benchmark_group("liu2017-20x20 50x200");
    group.sample_size(20);
    for algorithm in ["aco", "diaco", "diaco+"] {
        let colony = colony(&map, algorithm, 200);
        let steps = colony.run(SEED).ant_steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_function(BenchmarkId::new("run", algorithm), |b| {
            b.iter(|| black_box(colony.run(black_box(SEED))));
        });
    }
    group.finish();
}

/// The first seeded random map of `side` × `side` cells (15 % obstacles) whose start and goal
/// are connected.
fn connected_random_map(side: usize) -> GridMap {
    for seed in 0..100 {
        if let Ok(map) = random_obstacles(side, side, 0.15, seed)
            && astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting).is_some()
        {
            return map;
        }
    }
    panic!("no connected {side}×{side} random map among 100 seeds");
}

/// DIACO and DIACO+ runs of 50 ants × 20 iterations on random maps of growing size
/// (15 % obstacles).
fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling 50x20");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for side in [32usize, 128, 256] {
        // A run is long on the large maps: keep the sample count at criterion's minimum.
        let map = connected_random_map(side);
        for algorithm in ["diaco", "diaco+"] {
            let colony = colony(&map, algorithm, 20);
            let steps = colony.run(SEED).ant_steps;
            group.throughput(Throughput::Elements(steps));
            let id = BenchmarkId::new(algorithm, format!("{side}x{side}"));
            group.bench_function(id, |b| {
                b.iter(|| black_box(colony.run(black_box(SEED))));
            });
        }
    }
    group.finish();
}

/// One whole `diaco+` run (50 ants × 200 iterations, the defaults) on the large shipped maps.
fn large_maps(c: &mut Criterion) {
    let mut group = c.benchmark_group("large diaco+ 50x200");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    for name in ["boston-0-256", "maze-512-c32"] {
        let map = shipped_map(&format!("large/{name}.json"));
        let colony = colony(&map, "diaco+", 200);
        group.bench_function(BenchmarkId::new("run", name), |b| {
            b.iter(|| black_box(colony.run(black_box(SEED))));
        });
    }
    group.finish();
}

criterion_group!(benches, liu2017_runs, scaling, large_maps);
criterion_main!(benches);
