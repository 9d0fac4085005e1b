//! Snapshot times of the desktop app, headless (egui_kittest without a renderer, so this is the
//! UI thread's own work per frame: polling the planner, composing the layers, the heat-map
//! texture, the plot and the widgets):
//! - a frame while DIACO plans a 200×200 map in the background, and while `diaco+` plans a
//!   1024×1024 one;
//! - a frame of scrubbing the timeline of a finished 500-iteration run on a 100×100 map;
//! - Robot tab, the `avoidance` walk (DIACO's path on the built-in map, 1560 s), plots, the
//!   3D view (the harness has wgpu here, so the view builds its triangles each frame; the GPU
//!   work is egui's render pass, not measured) and the top-down view visible: a frame scrubbing the planned gait (156 k samples), and — with the
//!   simulation log of `diaco simulate --preset avoidance --out avoid.csv` given in
//!   `DIACO_BENCH_SIM_LOG` (94 k records; simulating it takes minutes, so it is not done here)
//!   — a frame playing it back at 50× and a frame scrubbing it.
//!
//! Run with `cargo bench --bench app`, or
//! `DIACO_BENCH_SIM_LOG=avoid.csv cargo bench --bench app -- robot` for the Robot tab.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use diaco::app::dialogs::{DialogPurpose, FileDialogs};
use diaco::app::headless_studio;
use diaco::app::window::{DiacoApp, Tab};
use diaco::map::generate::random_obstacles;
use egui_kittest::Harness;

/// Benchmarks never open a file dialog.
struct NoDialogs;

impl FileDialogs for NoDialogs {
    fn pick_open(&mut self, _purpose: DialogPurpose) -> Option<std::path::PathBuf> {
        None
    }

    fn pick_save(
        &mut self,
        _purpose: DialogPurpose,
        _suggested: &std::path::Path,
    ) -> Option<std::path::PathBuf> {
        None
    }
}

fn app_on_random_map(side: usize, iterations: usize) -> Option<Harness<'static, DiacoApp>> {
    let map = random_obstacles(side, side, 0.2, 1).ok()?;
    let mut studio = headless_studio(map, Box::new(NoDialogs));
    studio.planner.params.iterations = iterations;
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(2);
    Some(harness)
}

fn frame_while_planning(c: &mut Criterion) {
    let Some(mut harness) = app_on_random_map(200, 5000) else {
        return;
    };
    harness.state_mut().studio.run();
    c.bench_function("app_frame_while_planning_200x200", |b| {
        b.iter(|| {
            harness.step();
            black_box(harness.state().studio.snapshots_available());
        });
    });
}

/// The same on a 1024 × 1024 map with `diaco+`: every new iteration repaints a heat map of a
/// million cells.
fn frame_while_planning_large(c: &mut Criterion) {
    let Some(mut harness) = app_on_random_map(1024, 5000) else {
        return;
    };
    let studio = &mut harness.state_mut().studio;
    studio.planner.algorithm = diaco::app::planning::Algorithm::Diaco;
    studio.planner.params.switches = diaco::plan::params::plus_switches();
    studio.planner.params.switches.early_stop = false;
    studio.run();
    c.bench_function("app_frame_while_planning_1024x1024", |b| {
        b.iter(|| {
            harness.step();
            black_box(harness.state().studio.snapshots_available());
        });
    });
}

fn frame_while_scrubbing(c: &mut Criterion) {
    let Some(mut harness) = app_on_random_map(100, 500) else {
        return;
    };
    harness.state_mut().studio.run();
    let Some(session) = harness.state_mut().studio.planner.session.as_mut() else {
        return;
    };
    if !session.wait_for_snapshots(500, Duration::from_secs(600)) {
        return;
    }
    harness.step();
    let mut shown = 1;
    c.bench_function("app_frame_scrubbing_500_iterations_100x100", |b| {
        b.iter(|| {
            // Jump as the slider does: each frame shows another stored iteration.
            shown = shown % 500 + 7;
            harness.state_mut().studio.timeline.shown = Some(shown.min(500));
            harness.step();
        });
    });
}

/// The app in the Robot tab with the avoidance preset's gait checked (DIACO planned first).
fn app_with_avoidance_gait() -> Option<Harness<'static, DiacoApp>> {
    let map = diaco::map::default_map().ok()?;
    let studio = headless_studio(map, Box::new(NoDialogs));
    // With wgpu, so the 3D view builds its triangles every frame as in the app.
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_eframe(|cc| {
            diaco::render::egui_view::install(cc, 0);
            DiacoApp::new(studio, None)
        });
    harness.state_mut().tab = Tab::Robot;
    harness.run_steps(2);
    let studio = &mut harness.state_mut().studio;
    studio.apply_robot_preset(diaco::gait::preset::Preset::Avoidance);
    let iterations = studio.planner.params.iterations;
    if !studio
        .planner
        .session
        .as_mut()?
        .wait_for_snapshots(iterations, Duration::from_secs(600))
    {
        return None;
    }
    for _ in 0..3 {
        harness.step();
        harness
            .state_mut()
            .studio
            .robot
            .wait_for_check(Duration::from_secs(600));
    }
    harness.state().studio.robot.current_gait()?;
    harness.step();
    Some(harness)
}

/// Scrubs: each frame shows another time of the walk.
fn scrub_frames(c: &mut Criterion, name: &str, harness: &mut Harness<'static, DiacoApp>) {
    let end_s = harness.state().studio.robot.shown().end_s();
    let mut t_s = 0.0;
    c.bench_function(name, |b| {
        b.iter(|| {
            t_s = (t_s + 37.3) % end_s;
            harness.state_mut().studio.robot_seek(t_s);
            harness.step();
        });
    });
}

fn robot_frames(c: &mut Criterion) {
    let Some(mut harness) = app_with_avoidance_gait() else {
        eprintln!("robot benchmarks skipped: the avoidance gait could not be planned");
        return;
    };
    scrub_frames(
        c,
        "robot_frame_scrubbing_avoidance_plan_1560s",
        &mut harness,
    );
    let Some(log) = std::env::var_os("DIACO_BENCH_SIM_LOG") else {
        eprintln!(
            "robot log benchmarks skipped: set DIACO_BENCH_SIM_LOG to the CSV of `diaco simulate --preset avoidance --out FILE`"
        );
        return;
    };
    harness
        .state_mut()
        .studio
        .load_simulation_log(std::path::Path::new(&log));
    harness.step();
    let records = harness
        .state()
        .studio
        .robot
        .simulation
        .as_ref()
        .map_or(0, |s| s.records.len());
    if records == 0 {
        eprintln!(
            "robot log benchmarks skipped: {:?} did not load",
            harness.state().studio.message
        );
        return;
    }
    scrub_frames(c, "robot_frame_scrubbing_avoidance_log_1560s", &mut harness);
    // The worst frame: every plot decimates its lines afresh (as when zooming or panning).
    c.bench_function("robot_frame_redecimating_avoidance_log_1560s", |b| {
        b.iter(|| {
            harness.state_mut().studio.robot.walk_revision += 1;
            harness.step();
        });
    });
    let playback = &mut harness.state_mut().studio.robot.playback;
    playback.speed = 50.0;
    playback.looping = true;
    playback.playing = true;
    c.bench_function("robot_frame_playing_avoidance_log_1560s", |b| {
        b.iter(|| {
            harness.step();
            black_box(harness.state().studio.robot.playback.t_s);
        });
    });
}

criterion_group!(
    benches,
    frame_while_planning,
    frame_while_planning_large,
    frame_while_scrubbing,
    robot_frames
);
criterion_main!(benches);
