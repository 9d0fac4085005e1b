//! Frame times of the desktop app, headless (egui_kittest without a renderer, so this is the
//! UI thread's own work per frame: polling the planner, composing the layers, the heat-map
//! texture, the plot and the widgets):
//! - a frame while DIACO plans a 200×200 map in the background;
//! - a frame of scrubbing the timeline of a finished 500-iteration run on a 100×100 map.
//!
//! Run with `cargo bench --bench app`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use diaco::app::app::DiacoApp;
use diaco::app::dialogs::{DialogPurpose, FileDialogs};
use diaco::app::headless_studio;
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
            black_box(harness.state().studio.frames_available());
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
    if !session.wait_for_frames(500, Duration::from_secs(600)) {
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

criterion_group!(benches, frame_while_planning, frame_while_scrubbing);
criterion_main!(benches);
