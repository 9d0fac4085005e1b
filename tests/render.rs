//! The renderer: every WGSL shader is valid (naga, no GPU); the 3D scene and the map layers
//! render deterministically and match their snapshots on lavapipe (`WGPU_BACKEND=vulkan`,
//! `UPDATE_SNAPSHOTS=1` to regenerate); the GPU map picture is the CPU rasteriser's; the CLI
//! writes PNGs of the requested size, refuses bad input with exit code 2 and fails without an
//! adapter with exit code 1.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests fail loudly on unexpected errors"
)]

mod common;

use std::sync::{Mutex, OnceLock};

use diaco::gait::{GaitParams, plan_along_path};
use diaco::map::{Cell, GridMap};
use diaco::plan::colony::Colony;
use diaco::plan::params::Parameters;
use diaco::render::camera::Camera;
use diaco::render::colormap::Scale;
use diaco::render::layers::{FieldLayer, LayerSet, SceneData, compose};
use diaco::render::offscreen::Offscreen;
use diaco::render::raster::rasterise;
use diaco::render::scene3d::Scene3d;
use diaco::robot::Robot;
use diaco::walk::Trajectory;
use eframe::egui_wgpu::wgpu::naga;
use image::RgbaImage;

/// One device for the whole test binary, as in the command line.
fn offscreen() -> std::sync::MutexGuard<'static, Offscreen> {
    static GPU: OnceLock<Mutex<Offscreen>> = OnceLock::new();
    GPU.get_or_init(|| {
        Mutex::new(Offscreen::new().expect("a graphics adapter (lavapipe: WGPU_BACKEND=vulkan)"))
    })
    .lock()
    .unwrap_or_else(std::sync::PoisonError::into_inner)
}

#[test]
fn every_shader_is_valid_wgsl() {
    let dir = common::repo("shaders");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "wgsl") {
            continue;
        }
        let source = std::fs::read_to_string(&path).unwrap();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        checked += 1;
    }
    assert_eq!(checked, 3, "scene, map and composite shaders");
}

/// A 6 × 4 map with two obstacles, the robot walking its A* path at `t_s`.
fn small_scene(t_s: f64) -> Scene3d {
    let mut map = GridMap::new("small", 6, 4).unwrap();
    for cell in [Cell::new(2, 1), Cell::new(2, 2), Cell::new(4, 0)] {
        map.set_blocked(cell, true);
    }
    map.set_start(Cell::new(0, 3)).unwrap();
    map.set_goal(Cell::new(5, 1)).unwrap();
    let rule = diaco::map::MoveRule::from_corner_cutting(false);
    let path = diaco::plan::astar::astar(&map, map.start(), map.goal(), rule)
        .unwrap()
        .cells;
    let robot = Robot::builtin().unwrap();
    let plan = plan_along_path(&robot, &GaitParams::default(), &map, &path).unwrap();
    let timeline = plan.timeline().unwrap();
    let trajectory = Trajectory::planned(&timeline);
    let mut scene = Scene3d::new(&map, &path);
    scene.show(&robot, &trajectory, t_s);
    scene
}

/// Colours that cover at least 1 % of a picture each.
fn common_colours(image: &RgbaImage) -> usize {
    let mut counts = std::collections::HashMap::new();
    for pixel in image.pixels() {
        *counts.entry(pixel.0).or_insert(0usize) += 1;
    }
    let total = (image.width() * image.height()) as usize;
    counts.values().filter(|&&n| n * 100 >= total).count()
}

#[test]
fn the_3d_scene_matches_its_snapshots_and_is_deterministic() {
    let scene = small_scene(3.0);
    let orbit = Camera::parse("orbit:-70,45", &scene).unwrap();
    let follow = Camera::parse("follow", &scene).unwrap();
    let mut gpu = offscreen();
    let first = gpu.render_scene(&scene, &orbit, [320, 180]).unwrap();
    assert_eq!(first.dimensions(), (320, 180));
    let again = gpu.render_scene(&scene, &orbit, [320, 180]).unwrap();
    assert!(first == again, "the same scene renders the same picture");
    assert!(common_colours(&first) >= 4, "ground, floor, obstacles, sky");
    let behind = gpu.render_scene(&scene, &follow, [320, 180]).unwrap();
    drop(gpu);
    egui_kittest::image_snapshot(&first, "render_scene_orbit");
    egui_kittest::image_snapshot(&behind, "render_scene_follow");
}

/// The default map with τ(0), APF arrows, grid lines and the A* path.
fn map_scene() -> diaco::render::layers::MapScene {
    let map = diaco::map::default_map().unwrap();
    let colony = Colony::new(&map, Parameters::for_algorithm("diaco").unwrap()).unwrap();
    let forces: Vec<[f64; 2]> = colony
        .force_field()
        .map(|field| (0..map.len()).map(|i| field.force_at_index(i)).collect())
        .unwrap();
    let rule = diaco::map::MoveRule::from_corner_cutting(false);
    let optimal = diaco::plan::astar::astar(&map, map.start(), map.goal(), rule)
        .unwrap()
        .cells;
    let data = SceneData {
        initial_pheromone: Some(colony.initial_pheromone()),
        forces: Some(&forces),
        optimal: Some(&optimal),
        ..SceneData::default()
    };
    let layers = LayerSet {
        field: FieldLayer::InitialPheromone,
        scale: Scale::Linear,
        force_arrows: true,
        grid_numbers: true,
        ..LayerSet::default()
    };
    compose(&map, &data, &layers)
}

#[test]
fn the_map_on_the_gpu_is_the_cpu_picture_and_matches_its_snapshot() {
    let scene = map_scene();
    let gpu_image = offscreen().render_map(&scene, 18).unwrap();
    let cpu_image = rasterise(&scene, 18);
    assert_eq!(gpu_image.dimensions(), cpu_image.dimensions());
    // The same shapes and coverage; only the rasteriser's 8-bit blending may round apart.
    let (mut differing, mut largest) = (0, 0);
    for (g, c) in gpu_image.pixels().zip(cpu_image.pixels()) {
        let most = g.0.iter().zip(c.0).map(|(&a, b)| a.abs_diff(b)).max();
        let most = most.unwrap_or(0);
        largest = largest.max(most);
        differing += usize::from(most > 0);
    }
    let total = (gpu_image.width() * gpu_image.height()) as usize;
    assert!(
        largest <= 3 && differing * 10 < total,
        "{differing} of {total} pixels differ, by up to {largest}"
    );
    egui_kittest::image_snapshot(&gpu_image, "render_map_layers");
}

/// Runs `diaco` with `args` and fails the test, with its stderr, unless it succeeds.
fn diaco_ok(args: &[&str]) {
    let output = common::diaco(args);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn the_cli_renders_frames_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    let map = ["--map", "maps/liu2017-20x20.json", "--algo", "astar"];
    let single = [
        "--time",
        "20",
        "--size",
        "320x200",
        "--camera",
        "orbit:-90,50,30",
    ];
    let out = path("frame.png");
    diaco_ok(&[&["render"][..], &map, &single, &["--out", &out]].concat());
    let image = image::open(&out).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (320, 200));
    assert!(common_colours(&image) >= 4, "not blank");

    let frames = dir.path().join("frames");
    let sequence = [
        "--frames", "0:1:0.5", "--size", "64x48", "--camera", "follow",
    ];
    let out_dir = path("frames");
    diaco_ok(&[&["render"][..], &map, &sequence, &["--out-dir", &out_dir]].concat());
    for k in 0..3 {
        let frame = image::open(frames.join(format!("frame_{k:05}.png"))).unwrap();
        assert_eq!((frame.width(), frame.height()), (64, 48));
    }
    assert!(!frames.join("frame_00003.png").exists());

    let map_png = path("map.png");
    diaco_ok(&[
        "render-map",
        "maps/liu2017-20x20.json",
        "--layers",
        "tau0,grid,paths,apf",
        "--size",
        "400x400",
        "--out",
        &map_png,
    ]);
    let map_image = image::open(&map_png).unwrap();
    assert!(map_image.width() <= 400 && map_image.height() <= 400);
}

#[test]
fn a_run_animates_as_numbered_pngs_and_a_gif_with_one_frame_per_kept_iteration() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    let map = "maps/liu2017-20x20.json";
    let run = path("run.json");
    diaco_ok(&[
        "plan",
        "--algo",
        "diaco",
        map,
        "--iters",
        "12",
        "--save-run",
        &run,
    ]);
    let (gif, frames) = (path("run.gif"), path("frames"));
    let animate = [
        "render-map",
        map,
        "--run",
        &run,
        "--size",
        "200x200",
        "--every",
        "3",
        "--fps",
        "5",
    ];
    diaco_ok(&[&animate[..], &["--gif", &gif, "--frames", &frames]].concat());
    // τ(0) and iterations 1..=12 kept; every third of those 13, and the last.
    let index = std::fs::read_to_string(dir.path().join("frames/frames.csv")).unwrap();
    let iterations: Vec<&str> = index
        .lines()
        .skip(1)
        .map(|line| line.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(iterations, ["0", "3", "6", "9", "12"]);
    let pngs: Vec<RgbaImage> = (0..iterations.len())
        .map(|k| {
            image::open(dir.path().join(format!("frames/frame_{k:05}.png")))
                .unwrap()
                .to_rgba8()
        })
        .collect();
    assert!(!dir.path().join("frames/frame_00005.png").exists());
    assert_ne!(
        pngs[0], pngs[4],
        "the pheromone and paths change over the run"
    );
    let decoded = common::gif_frames(std::path::Path::new(&gif));
    assert_eq!(decoded.len(), pngs.len());
    let delays: Vec<u16> = decoded.iter().map(|(delay, _)| *delay).collect();
    assert_eq!(
        delays,
        [20, 20, 20, 20, diaco::render::animation::FINAL_HOLD_CS]
    );
    // One palette for the whole GIF: each frame is its PNG to within a quantisation step.
    for ((_, rgba), png) in decoded.iter().zip(&pngs) {
        assert_eq!(rgba.len(), png.as_raw().len());
        let error: u64 = rgba
            .iter()
            .zip(png.as_raw())
            .map(|(&a, &b)| u64::from(a.abs_diff(b)))
            .sum();
        assert!(
            error as f64 / (rgba.len() as f64) < 4.0,
            "mean error {error}"
        );
    }
    // The same run gives the same GIF, bit for bit.
    let again = path("again.gif");
    diaco_ok(&[&animate[..], &["--gif", &again]].concat());
    assert_eq!(std::fs::read(&gif).unwrap(), std::fs::read(&again).unwrap());

    // Another heat map than the pheromone keeps its own colours in an animation: the first
    // frame (τ(0), no paths yet) is the map's η picture above the progress bar.
    let eta_frames = path("eta-frames");
    diaco_ok(&[
        "render-map",
        map,
        "--run",
        &run,
        "--size",
        "200x200",
        "--layers",
        "eta,grid",
        "--frames",
        &eta_frames,
    ]);
    let eta_png = path("eta.png");
    diaco_ok(&[
        "render-map",
        map,
        "--size",
        "200x200",
        "--layers",
        "eta,grid",
        "--out",
        &eta_png,
    ]);
    let still = image::open(&eta_png).unwrap().to_rgba8();
    let first = image::open(dir.path().join("eta-frames/frame_00000.png"))
        .unwrap()
        .to_rgba8();
    let (w, h) = still.dimensions();
    assert_eq!(first.width(), w);
    assert_eq!(
        image::imageops::crop_imm(&first, 0, 0, w, h).to_image(),
        still
    );

    // The 3D walk as a GIF in real time: 0.5 s a frame.
    let walk = path("walk.gif");
    diaco_ok(&[
        "render", "--map", map, "--algo", "astar", "--frames", "0:1:0.5", "--size", "64x48",
        "--gif", &walk,
    ]);
    let walk_frames = common::gif_frames(std::path::Path::new(&walk));
    assert_eq!(walk_frames.len(), 3);
    assert_eq!(walk_frames[0].0, 50);
    assert_eq!(walk_frames[0].1.len(), 64 * 48 * 4);
}

#[test]
fn render_map_draws_the_markers_of_a_256_map_at_their_floor() {
    use diaco::render::layers::{GOAL, MIN_MARKER_RADIUS_PX, START};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("boston.png");
    // One pixel a cell: 0.36 of a cell would be a third of a pixel.
    diaco_ok(&[
        "render-map",
        "maps/large/boston-0-256.json",
        "--layers",
        "grid",
        "--size",
        "300x300",
        "--out",
        out.to_str().unwrap(),
    ]);
    let image = image::open(&out).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (256, 256));
    for color in [START, GOAL] {
        let (mut count, mut xs, mut ys) = (0, Vec::new(), Vec::new());
        for (x, y, pixel) in image.enumerate_pixels() {
            if pixel.0 == color {
                count += 1;
                xs.push(x);
                ys.push(y);
            }
        }
        // The pixels wholly inside a disc of the floor's radius (its last half pixel is soft).
        let inner = MIN_MARKER_RADIUS_PX - 0.5;
        let least = (0.9 * std::f64::consts::PI * inner * inner) as usize;
        assert!(count >= least, "{count} pixels of {color:?}, want {least}");
        let across = |v: &[u32]| v.iter().max().unwrap() - v.iter().min().unwrap() + 1;
        let most = (2.0 * MIN_MARKER_RADIUS_PX) as u32;
        assert!(across(&xs) <= most && across(&ys) <= most, "one disc");
    }
}

#[test]
fn the_cli_refuses_bad_input_with_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    let bad_log = dir.path().join("bad.csv");
    std::fs::write(&bad_log, "t,x\n0,1\n").unwrap();
    let map = "maps/liu2017-20x20.json";
    for args in [
        vec!["render", "--map", map, "--size", "0x10", "--out", out],
        vec!["render", "--map", map, "--size", "9000x10", "--out", out],
        vec![
            "render",
            "--map",
            map,
            "--camera",
            "orbit:0,95",
            "--out",
            out,
        ],
        vec![
            "render",
            "--map",
            map,
            "--frames",
            "1:0:1",
            "--out-dir",
            out,
        ],
        vec!["render-map", map, "--layers", "eta,tau0", "--out", out],
        // An animation needs a run to animate.
        vec!["render-map", map, "--gif", out],
        vec!["render-map", map, "--frames", out],
    ] {
        let output = common::diaco(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(!std::path::Path::new(out).exists(), "{args:?}");
    }
    let output = common::diaco(&[
        "render",
        "--map",
        map,
        "--sim",
        bad_log.to_str().unwrap(),
        "--out",
        out,
    ]);
    assert_eq!(output.status.code(), Some(2), "a bad --sim log");
    assert!(!std::path::Path::new(out).exists(), "a bad --sim log");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(&format!("{}:1: not a simulation", bad_log.display())),
        "{stderr}"
    );
}

#[test]
fn without_an_adapter_the_cli_says_so_and_exits_with_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    // No DirectX 12 on this platform: wgpu finds no adapter.
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args([
            "render",
            "--map",
            "maps/liu2017-20x20.json",
            "--algo",
            "astar",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("WGPU_BACKEND", "dx12")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("no graphics adapter found"), "{stderr}");
    assert!(!out.exists());
}

/// A one-view app as the Robot tab would have it.
struct ViewApp {
    scene: Scene3d,
    camera: Camera,
    installed: bool,
}

impl eframe::App for ViewApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| {
            diaco::app::ui::scene_view::follow_checkbox_ui(ui, &self.scene, &mut self.camera);
            diaco::app::ui::scene_view::scene_view(ui, &self.scene, &mut self.camera);
        });
    }
}

#[test]
fn the_egui_view_composites_the_scene_and_orbits_on_drag() {
    let mut harness = egui_kittest::Harness::builder()
        .with_size(egui::vec2(320.0, 220.0))
        .wgpu()
        .build_eframe(|cc| {
            let scene = small_scene(3.0);
            ViewApp {
                camera: Camera::parse("orbit:-70,45", &scene).unwrap(),
                installed: diaco::render::egui_view::install(cc, 0),
                scene,
            }
        });
    harness.run();
    assert!(harness.state().installed);
    harness.snapshot("render_egui_view");
    let before = harness.state().camera;
    harness.drag_at(egui::pos2(160.0, 120.0));
    harness.run();
    harness.hover_at(egui::pos2(200.0, 120.0));
    harness.run();
    harness.drop_at(egui::pos2(200.0, 120.0));
    harness.run();
    let after = harness.state().camera;
    assert!(
        (after.azimuth_deg - before.azimuth_deg).abs() > 1.0,
        "{before:?} → {after:?}"
    );
    assert_eq!(after.distance_m, before.distance_m);
}

/// On a machine without a desktop session Mesa's Vulkan device-select layer would print
/// "error: XDG_RUNTIME_DIR is invalid or not set" twice: a successful render prints no error.
#[test]
fn a_headless_render_prints_no_error_lines() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.png");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args(["render-map", "maps/liu2017-20x20.json", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "render-map failed: {stderr}");
    assert!(
        !stderr.contains("error"),
        "stderr reads as a failure: {stderr}"
    );
    assert!(out.exists());
}

/// A Go1 in the middle of its first swing of the steering experiment, seen close up.
fn go1_scene() -> Scene3d {
    let robot = diaco::robot::ShippedRobot::find("go1")
        .unwrap()
        .load()
        .unwrap();
    let params = GaitParams::default().scaled_for(&robot);
    let plan = diaco::gait::preset::steering(&robot, &params, 90f64.to_radians()).unwrap();
    let timeline = plan.timeline().unwrap();
    let mut scene = Scene3d::flat([0.0, 0.0], 2, 1.0);
    scene.show(&robot, &Trajectory::planned(&timeline), 1.0);
    scene
}

#[test]
fn a_urdf_robot_is_rendered_as_its_links() {
    let scene = go1_scene();
    let pose = scene.robot.as_ref().unwrap();
    assert!(
        pose.parts.len() >= 13,
        "the Go1's trunk, hips, thighs, calves and feet"
    );
    let camera = Camera::parse("orbit:-60,25,1.2", &scene).unwrap();
    let mut gpu = offscreen();
    let links = gpu.render_scene(&scene, &camera, [320, 240]).unwrap();
    // Without its links the Go1 would be drawn as our robot is: a box and tubes.
    let mut ours = scene.clone();
    ours.robot.as_mut().unwrap().parts.clear();
    let as_ours = gpu.render_scene(&ours, &camera, [320, 240]).unwrap();
    // And with no robot at all.
    let mut empty = scene.clone();
    empty.robot = None;
    let ground = gpu.render_scene(&empty, &camera, [320, 240]).unwrap();
    drop(gpu);
    let differing = |a: &RgbaImage, b: &RgbaImage| {
        a.pixels()
            .zip(b.pixels())
            .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 8))
            .count()
    };
    let total = 320 * 240;
    let robot_pixels = differing(&links, &ground);
    assert!(
        robot_pixels * 20 > total,
        "the Go1 covers {robot_pixels} pixels"
    );
    let changed = differing(&links, &as_ours);
    assert!(
        changed * 4 > robot_pixels,
        "the links change {changed} of the robot's {robot_pixels} pixels"
    );
    egui_kittest::image_snapshot(&links, "render_scene_go1");
}
