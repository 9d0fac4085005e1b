//! The desktop app driven headless through egui_kittest and AccessKit: painting with undo and
//! redo, placing start and goal, Run / Pause / Step, a DIACO switch that changes the run,
//! saving and re-opening through a scripted file dialog, and a bad file that leaves the map
//! untouched. Two small image snapshots of the editor and the compare view.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::path::Path;
use std::time::Duration;

use diaco::app::app::{DiacoApp, Tab};
use diaco::app::headless_studio;
use diaco::map::{Cell, GridMap};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

mod common;

use common::app::{ScriptedDialogs, small_map};

fn harness(map: GridMap, dialogs: ScriptedDialogs) -> Harness<'static, DiacoApp> {
    let studio = headless_studio(map, Box::new(dialogs));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1200.0, 760.0))
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(3);
    harness
}

fn click_cell(harness: &mut Harness<'static, DiacoApp>, cell: Cell) {
    let pos = harness.state().canvas().screen_centre(cell);
    harness.hover_at(pos);
    harness.run_steps(1);
    harness.drag_at(pos);
    harness.run_steps(1);
    // Release where the press was, with the pointer still over the canvas, as a mouse does.
    harness.event(egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run_steps(2);
}

fn wait_frames(harness: &mut Harness<'static, DiacoApp>, frames: usize) {
    let session = harness
        .state_mut()
        .studio
        .planner
        .session
        .as_mut()
        .expect("a run exists");
    assert!(
        session.wait_for_frames(frames, Duration::from_secs(20)),
        "planner too slow"
    );
    harness.run_steps(2);
}

#[test]
fn paint_then_undo_and_redo() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    let cell = Cell::new(2, 3);
    assert!(harness.state().studio.doc.map().is_free(cell));
    click_cell(&mut harness, cell);
    assert!(
        harness.state().studio.doc.map().is_blocked(cell),
        "painting blocks the cell"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(2);
    assert!(
        harness.state().studio.doc.map().is_free(cell),
        "Ctrl+Z undoes the paint"
    );
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run_steps(2);
    assert!(
        harness.state().studio.doc.map().is_blocked(cell),
        "Ctrl+Shift+Z redoes it"
    );
    assert!(harness.state().studio.doc.dirty);
}

#[test]
fn start_and_goal_tools_move_the_endpoints() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.get_by_label("Start").click();
    harness.run_steps(1);
    click_cell(&mut harness, Cell::new(1, 6));
    harness.get_by_label("Goal").click();
    harness.run_steps(1);
    click_cell(&mut harness, Cell::new(8, 2));
    let map = harness.state().studio.doc.map();
    assert_eq!(
        (map.start(), map.goal()),
        (Cell::new(1, 6), Cell::new(8, 2))
    );
    // An obstacle refuses the goal and says why.
    click_cell(&mut harness, Cell::new(5, 3));
    assert_eq!(harness.state().studio.doc.map().goal(), Cell::new(8, 2));
    assert!(
        harness
            .state()
            .studio
            .message
            .as_ref()
            .is_some_and(|m| m.is_error)
    );
}

#[test]
fn run_pause_and_step_advance_the_iterations() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.planner.params.iterations = 40;
    harness.state_mut().studio.planner.params.ants = 10;
    harness.get_by_label("Step").click();
    harness.run_steps(1);
    wait_frames(&mut harness, 1);
    assert_eq!(
        harness
            .state()
            .studio
            .planner
            .session
            .as_ref()
            .unwrap()
            .frames
            .len(),
        1
    );
    harness.get_by_label("Step").click();
    harness.run_steps(1);
    wait_frames(&mut harness, 2);
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(&mut harness, 10);
    harness.get_by_label("Pause").click();
    harness.run_steps(1);
    let session = harness.state_mut().studio.planner.session.as_mut().unwrap();
    std::thread::sleep(Duration::from_millis(50));
    session.poll();
    let paused_at = session.frames.len();
    assert!(paused_at >= 10);
    std::thread::sleep(Duration::from_millis(100));
    session.poll();
    assert_eq!(
        session.frames.len(),
        paused_at,
        "a paused run does not advance"
    );
    // Scrubbing back shows an earlier iteration.
    harness.key_press(egui::Key::ArrowLeft);
    harness.run_steps(1);
    let studio = &harness.state().studio;
    assert_eq!(
        studio.timeline.current(studio.frames_available()),
        Some(paused_at - 1)
    );
}

fn finished_bests(harness: &mut Harness<'static, DiacoApp>) -> Vec<Option<f64>> {
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(harness, 15);
    let session = harness.state().studio.planner.session.as_ref().unwrap();
    session.frames.iter().map(|f| f.record.best).collect()
}

#[test]
fn toggling_a_switch_changes_the_run() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    harness.state_mut().studio.planner.params.iterations = 15;
    harness.state_mut().studio.planner.params.ants = 20;
    let with_all = finished_bests(&mut harness);
    let again = {
        harness.get_by_label("Reset").click();
        harness.run_steps(1);
        finished_bests(&mut harness)
    };
    assert_eq!(with_all, again, "the same seed gives the same run");
    harness.get_by_label("heuristic").click();
    harness.run_steps(2);
    assert!(!harness.state().studio.planner.params.switches.heuristic);
    let without = finished_bests(&mut harness);
    assert_ne!(
        with_all, without,
        "switching the heuristic off changes the run"
    );
}

#[test]
fn save_and_reopen_through_the_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("drawn.json");
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    click_cell(&mut harness, Cell::new(2, 2));
    let drawn = harness.state().studio.doc.map().clone();
    dialogs.saves.lock().unwrap().push_back(path.clone());
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    harness.run_steps(2);
    assert!(path.exists(), "Ctrl+S saved through the dialog");
    assert!(!harness.state().studio.doc.dirty);
    harness.state_mut().studio.clear_obstacles();
    harness.state_mut().studio.doc.dirty = false;
    dialogs.opens.lock().unwrap().push_back(path.clone());
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(2);
    assert!(harness.state().studio.doc.map().same_layout(&drawn));
    assert_eq!(harness.state().studio.recent.first(), Some(&path));
}

#[test]
fn a_bad_file_shows_an_error_and_keeps_the_map() {
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    let before = harness.state().studio.doc.map().clone();
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad/row-too-short.json");
    dialogs.opens.lock().unwrap().push_back(bad);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(2);
    let studio = &harness.state().studio;
    let message = studio.message.as_ref().expect("an error is shown");
    assert!(
        message.is_error && message.text.contains("row-too-short.json"),
        "{}",
        message.text
    );
    assert_eq!(studio.doc.map(), &before);
}

#[test]
fn unsaved_changes_are_not_discarded_without_asking() {
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    click_cell(&mut harness, Cell::new(1, 1));
    let edited = harness.state().studio.doc.map().clone();
    let other = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/pillars-20x20.json");
    dialogs.opens.lock().unwrap().push_back(other);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(2);
    assert_eq!(
        harness.state().studio.doc.map(),
        &edited,
        "nothing changes before the answer"
    );
    harness.get_by_label("Cancel").click();
    harness.run_steps(2);
    assert_eq!(harness.state().studio.doc.map(), &edited);
    assert!(harness.state().studio.pending.is_none());
}

/// Opens the compare view, presses Compare and waits until both runs have `iterations` frames.
fn compare_both(harness: &mut Harness<'static, DiacoApp>, iterations: usize, ants: usize) {
    harness.state_mut().studio.planner.params.iterations = iterations;
    harness.state_mut().studio.planner.params.ants = ants;
    harness.state_mut().tab = Tab::Compare;
    harness.run_steps(2);
    harness.get_by_label("Compare").click();
    harness.run_steps(1);
    for index in 0..2 {
        let sessions = harness
            .state_mut()
            .studio
            .compare
            .sessions
            .as_mut()
            .unwrap();
        assert!(sessions[index].wait_for_frames(iterations, Duration::from_secs(20)));
    }
    harness.run_steps(4);
}

#[test]
fn compare_view_runs_both_planners() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    compare_both(&mut harness, 10, 10);
    assert_eq!(harness.state().studio.frames_available(), 10);
    harness.get_by_label("ACO map");
    harness.get_by_label("DIACO map");
    // The statistics table: every preset and ablation over a few seeds, in the background.
    harness.state_mut().studio.compare.stats_seeds = 2;
    harness.get_by_label("Run statistics").click();
    harness.run_steps(1);
    let deadline = std::time::Instant::now() + Duration::from_secs(60);
    while harness.state().studio.stats_running() && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
        harness.run_steps(1);
    }
    let job = harness.state().studio.compare.stats.as_ref().unwrap();
    let rows = job.result.as_ref().unwrap().as_ref().unwrap();
    assert_eq!(rows.len(), diaco::plan::params::ALGORITHM_NAMES.len());
    assert!(rows.iter().all(|(_, stats)| stats.runs == 2));
    harness.run_steps(1);
    harness.get_by_label("diaco-no-diffusion");
}

fn snapshot_harness(map: GridMap) -> Harness<'static, DiacoApp> {
    let studio = headless_studio(map, Box::new(ScriptedDialogs::default()));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(960.0, 600.0))
        .wgpu()
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.set_render_cursor(false);
    harness.run_steps(3);
    harness
}

#[test]
fn snapshot_of_the_editor_with_a_heat_map() {
    let mut harness = snapshot_harness(diaco::map::default_map().unwrap());
    harness.state_mut().studio.planner.params.iterations = 8;
    harness.state_mut().studio.planner.params.ants = 20;
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(&mut harness, 8);
    harness.run_steps(4);
    harness.snapshot("editor_heat_map");
}

#[test]
fn snapshot_of_the_compare_view() {
    let mut harness = snapshot_harness(diaco::map::default_map().unwrap());
    compare_both(&mut harness, 8, 20);
    harness.snapshot("compare_view");
}

#[test]
fn a_dialog_that_returns_nothing_points_to_the_path_field() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    let before = harness.state().studio.doc.map().clone();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(2);
    let studio = &harness.state().studio;
    let message = studio
        .message
        .as_ref()
        .expect("the user is told what happened");
    assert!(
        !message.is_error && message.text.contains("File > Path"),
        "{}",
        message.text
    );
    assert_eq!(studio.doc.map(), &before);
}
