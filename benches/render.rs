//! Criterion benchmarks of the renderer on whatever adapter `WGPU_BACKEND` picks (lavapipe
//! here): one 3D frame of the default map with the robot mid-walk at 1280×720 and 640×360
//! (mesh, upload, shadow and MSAA passes, read-back; PNG encoding apart), the PNG encoding of a
//! 1280×720 frame, the map picture with its layers, and starting the device.
//!
//! Run with `WGPU_BACKEND=vulkan cargo bench --bench render`. Without an adapter it prints why
//! and measures nothing.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use diaco::gait::{GaitParams, plan_along_path};
use diaco::map::{MoveRule, default_map};
use diaco::plan::astar::astar;
use diaco::render::camera::Camera;
use diaco::render::layers::{LayerSet, SceneData, compose};
use diaco::render::offscreen::Offscreen;
use diaco::render::scene3d::Scene3d;
use diaco::robot::Robot;
use diaco::walk::Trajectory;

fn frames(c: &mut Criterion) {
    let (Ok(robot), Ok(map)) = (Robot::builtin(), default_map()) else {
        return;
    };
    let Some(path) = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting) else {
        return;
    };
    let Ok(timeline) = plan_along_path(&robot, &GaitParams::default(), &map, &path.cells)
        .and_then(|plan| plan.timeline())
    else {
        return;
    };
    let mut offscreen = match Offscreen::new() {
        Ok(offscreen) => offscreen,
        Err(error) => {
            eprintln!("render benchmarks skipped: {error}");
            return;
        }
    };
    eprintln!("adapter: {}", offscreen.gpu().describe());
    let trajectory = Trajectory::planned(&timeline);
    let mut scene = Scene3d::new(&map, &path.cells);
    scene.show(&robot, &trajectory, 60.0);
    let camera = Camera::overview(&scene);
    for (name, size) in [
        ("render_scene_1280x720", [1280, 720]),
        ("render_scene_640x360", [640, 360]),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| black_box(offscreen.render_scene(black_box(&scene), &camera, size)));
        });
    }
    if let Ok(image) = offscreen.render_scene(&scene, &camera, [1280, 720]) {
        c.bench_function("encode_png_1280x720", |b| {
            b.iter(|| {
                let mut bytes = Vec::new();
                black_box(image.write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::Png,
                ))
            });
        });
    }
    let map_scene = compose(
        &map,
        &SceneData {
            optimal: Some(&path.cells),
            ..SceneData::default()
        },
        &LayerSet::default(),
    );
    c.bench_function("render_map_20x20_at_32px", |b| {
        b.iter(|| black_box(offscreen.render_map(black_box(&map_scene), 32)));
    });
    drop(offscreen);
    let mut group = c.benchmark_group("device");
    group.sample_size(10);
    group.bench_function("device_start", |b| b.iter(|| black_box(Offscreen::new())));
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = frames
}
criterion_main!(benches);
