//! The desktop app driven headless through egui_kittest and AccessKit: painting with undo and
//! redo, a fast drag that leaves no cell out, placing start and goal, Run / Pause / Step, a
//! DIACO switch that changes the run, saving and re-opening through a scripted file dialog and
//! through the in-app one (its real widgets), a bad file that leaves the map untouched, the
//! status bar's one message and the message log, a map fitted on open, a menu's closing click
//! that paints nothing, Space on a stale run, a switch toggled after a run, classic ACO's
//! "no ant reached the goal" notice, and the Terrain tool (brush, fill, number keys, undo, the
//! panel's cost). Two small image snapshots of the editor and the compare
//! view.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::path::Path;
use std::time::Duration;

use diaco::app::headless_studio;
use diaco::app::window::{DiacoApp, Tab};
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
        session.wait_for_snapshots(frames, Duration::from_secs(20)),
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
            .snapshots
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
    let paused_at = session.snapshots.len();
    assert!(paused_at >= 10);
    std::thread::sleep(Duration::from_millis(100));
    session.poll();
    assert_eq!(
        session.snapshots.len(),
        paused_at,
        "a paused run does not advance"
    );
    // Scrubbing back shows an earlier iteration.
    harness.key_press(egui::Key::ArrowLeft);
    harness.run_steps(1);
    let studio = &harness.state().studio;
    assert_eq!(
        studio.timeline.current(studio.snapshots_available()),
        Some(paused_at - 1)
    );
}

fn finished_bests(harness: &mut Harness<'static, DiacoApp>) -> Vec<Option<f64>> {
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(harness, 15);
    let session = harness.state().studio.planner.session.as_ref().unwrap();
    session.snapshots.iter().map(|f| f.record.best).collect()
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
        let sessions = harness.state_mut().studio.compare.sessions_mut().unwrap();
        assert!(sessions[index].wait_for_snapshots(iterations, Duration::from_secs(20)));
    }
    harness.run_steps(4);
}

/// Runs the statistics table over `seeds` seeds through its button and waits for it (at most
/// a minute).
fn run_statistics(harness: &mut Harness<'static, DiacoApp>, seeds: u64) {
    harness.get_by_label("Statistics").click();
    harness.run_steps(1);
    harness.state_mut().studio.compare.stats_seeds = seeds;
    harness.get_by_label("Run statistics").click();
    harness.run_steps(1);
    let deadline = std::time::Instant::now() + Duration::from_secs(60);
    while harness.state().studio.stats_running() && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
        harness.run_steps(1);
    }
    assert!(
        !harness.state().studio.stats_running(),
        "timed out waiting for the statistics"
    );
}

#[test]
fn compare_view_runs_both_planners() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    compare_both(&mut harness, 10, 10);
    assert_eq!(harness.state().studio.snapshots_available(), 10);
    harness.get_by_label("Left map");
    harness.get_by_label("Right map");
    // The statistics table: every preset and ablation over a few seeds, in the background.
    run_statistics(&mut harness, 2);
    let job = harness.state().studio.compare.stats.as_ref().unwrap();
    let rows = job.result.as_ref().unwrap().as_ref().unwrap();
    // Every preset and ablation, and ACO plus each of the paper's six switches.
    assert_eq!(rows.len(), diaco::plan::params::ALGORITHM_NAMES.len() + 6);
    assert!(rows.iter().all(|(_, stats)| stats.runs == 2));
    harness.run_steps(1);
    harness.get_by_label("diaco-no-diffusion");
    harness.get_by_label("aco+best-worst");
    // The same statistics as the ablation chart: one bar per configuration of both groups.
    harness.get_by_label("Chart").click();
    harness.run_steps(2);
    harness.get_by_label_contains("diaco-no-diffusion: gap");
    harness.get_by_label_contains("aco+diffusion: gap");
    assert_eq!(harness.query_all_by_label_contains(": gap ").count(), 14);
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

/// Presses at `from`, moves to `to` in one event (a fast drag), and releases there.
fn fast_drag(harness: &mut Harness<'static, DiacoApp>, from: Cell, to: Cell) {
    let (a, b) = {
        let canvas = harness.state().canvas();
        (canvas.screen_centre(from), canvas.screen_centre(to))
    };
    harness.hover_at(a);
    harness.run_steps(1);
    harness.drag_at(a);
    harness.run_steps(1);
    harness.hover_at(b);
    harness.run_steps(1);
    harness.event(egui::Event::PointerButton {
        pos: b,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run_steps(2);
}

#[test]
fn a_fast_drag_paints_every_cell_between_the_two_pointer_positions() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    fast_drag(&mut harness, Cell::new(1, 6), Cell::new(8, 7));
    let map = harness.state().studio.doc.map();
    for cell in diaco::app::editor::edit::line_cells(Cell::new(1, 6), Cell::new(8, 7)) {
        assert!(
            map.is_blocked(cell) || cell == map.goal(),
            "{cell} was skipped"
        );
    }
    assert!(
        (1..=8).all(|col| (6..=7).any(|row| map.is_blocked(Cell::new(col, row)))),
        "a column of the stroke is free"
    );
}

#[test]
fn the_terrain_tool_paints_classes_undoes_and_reports_cost() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.get_by_label("Terrain").click();
    harness.run_steps(1);
    // Key 5 picks the fifth class of the table, mud (cost 5); the brush paints it.
    harness.key_press(egui::Key::Num5);
    harness.run_steps(1);
    assert_eq!(harness.state().studio.terrain_pen.cost, 5);
    fast_drag(&mut harness, Cell::new(1, 2), Cell::new(3, 2));
    let map = harness.state().studio.doc.map();
    for col in 1..=3 {
        assert_eq!(map.cost(Cell::new(col, 2)), 5, "column {col}");
    }
    assert_eq!(map.terrain().name_of(map.cost(Cell::new(2, 2))), "mud");
    // Grass by its toolbar button, laid down as a fill: the floor region of the cell
    // clicked, everything but the obstacles and the mud.
    harness.get_by_label("2 grass").click();
    harness.get_by_label("fill").click();
    harness.run_steps(1);
    click_cell(&mut harness, Cell::new(8, 6));
    let map = harness.state().studio.doc.map();
    assert_eq!(map.cost(Cell::new(8, 6)), 2);
    assert_eq!(
        map.cost(Cell::new(0, 0)),
        2,
        "the fill reaches round the wall"
    );
    assert_eq!(map.cost(Cell::new(2, 2)), 5, "the mud is another region");
    assert!(map.is_blocked(Cell::new(5, 3)) && map.cost(Cell::new(5, 3)) == 1);
    // A* plans round the costly cells; the panel shows length and cost.
    harness.state_mut().studio.planner.algorithm = diaco::app::planning::Algorithm::Astar;
    harness.get_by_label("Run").click();
    harness.run_steps(2);
    let report = harness.state_mut().studio.run_report();
    let (cost, length) = (report.best.unwrap(), report.best_length.unwrap());
    assert!(
        cost > length,
        "grass costs 2 per cell: cost {cost}, length {length}"
    );
    harness.get_by_label("best cost");
    // Each stroke is one undo step; the saved map keeps the terrain.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(2);
    let map = harness.state().studio.doc.map();
    assert_eq!(
        (map.cost(Cell::new(8, 6)), map.cost(Cell::new(2, 2))),
        (1, 5)
    );
    let text = diaco::map::formats::diaco_json::to_string(map);
    assert!(text.contains("\"version\": 2") && text.contains("\"costs\""));
    assert_eq!(diaco::map::formats::diaco_json::parse(&text).unwrap(), *map);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(2);
    assert!(!harness.state().studio.doc.map().has_costs());
}

/// The in-app file dialog of the harness, in `dir` (the native dialog answers nothing at
/// once, as where no desktop portal runs).
fn in_app_harness(map: GridMap, dir: &Path) -> Harness<'static, DiacoApp> {
    let mut harness = harness(map, ScriptedDialogs::default());
    harness.state_mut().studio.dialog_dir = Some(dir.to_owned());
    harness
}

/// Plans A* on the small map and exports the path through File ▸ Export path…, where no
/// native dialog answers, so the app's own opens and saves into `dir`.
fn export_path_through_the_in_app_dialog(dir: &Path) -> Harness<'static, DiacoApp> {
    let mut harness = in_app_harness(small_map(), dir);
    harness.state_mut().studio.planner.algorithm = diaco::app::planning::Algorithm::Astar;
    harness.get_by_label("Run").click();
    harness.run_steps(2);
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness.get_by_label("Export path…").click();
    harness.run_steps(3);
    assert!(harness.state().studio.in_app_dialog);
    harness.get_by_label("Save").click();
    harness.run_steps(3);
    harness
}

#[test]
fn the_in_app_dialog_exports_the_path_and_opens_a_map() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = export_path_through_the_in_app_dialog(dir.path());
    let written = dir.path().join("small-path.json");
    let text = std::fs::read_to_string(&written).expect("the path file is written");
    assert!(text.contains("\"astar\""), "{text}");
    let message = harness.state().studio.current_message().unwrap();
    assert!(message.text.starts_with("Wrote"), "{}", message.text);

    // Open a map through the same dialog: pick the file in the list, press Open.
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/pillars-20x20.json"),
        dir.path().join("pillars.json"),
    )
    .unwrap();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(3);
    harness.get_by_label_contains("pillars.json").click();
    harness.run_steps(2);
    harness.get_by_label("Open").click();
    harness.run_steps(3);
    assert_eq!(harness.state().studio.doc.map().width(), 20);
    assert_eq!(
        harness.state().studio.recent.first(),
        Some(&dir.path().join("pillars.json"))
    );
}

#[test]
fn cancelling_the_in_app_dialog_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = in_app_harness(small_map(), dir.path());
    harness.state_mut().studio.save_as();
    harness.run_steps(3);
    harness.get_by_label("Cancel").click();
    harness.run_steps(3);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    let message = harness.state().studio.current_message().unwrap();
    assert_eq!(message.text, diaco::app::studio::NO_FILE_CHOSEN);
}

#[test]
fn the_status_bar_shows_one_message_and_the_log_keeps_all() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.fail("First problem");
    harness.state_mut().studio.inform("Second news");
    harness.run_steps(2);
    assert!(harness.query_by_label("First problem").is_none());
    harness.get_by_label("Second news");
    // An error stays until the next action, which clears it.
    harness.state_mut().studio.fail("Third problem");
    harness.run_steps(2);
    harness.get_by_label("Third problem");
    harness.key_press(egui::Key::B);
    harness.run_steps(2);
    assert!(harness.query_by_label("Third problem").is_none());
    // View ▸ Messages lists them all.
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Messages").click();
    harness.run_steps(2);
    for text in ["First problem", "Second news", "Third problem"] {
        harness.get_by_label_contains(text);
    }
}

#[test]
fn a_movingai_map_opens_fitted_with_gui_wording() {
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai/random-32-32-10.map");
    dialogs.opens.lock().unwrap().push_back(map);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    harness.run_steps(3);
    let app = harness.state();
    let (w, h) = (app.studio.doc.map().width(), app.studio.doc.map().height());
    assert_eq!((w, h), (32, 32));
    let canvas = app.canvas();
    for cell in [Cell::new(0, 0), Cell::new(w - 1, h - 1)] {
        assert!(
            canvas.last_rect.contains(canvas.screen_centre(cell)),
            "{cell} is off screen"
        );
    }
    let message = app.studio.current_message().unwrap();
    assert!(
        message.text.contains("Start and Goal tools") && !message.text.contains("--start"),
        "{}",
        message.text
    );
}

#[test]
fn the_click_that_closes_a_menu_does_not_paint() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.get_by_label("View").click();
    harness.run_steps(2);
    let cell = Cell::new(2, 3);
    click_cell(&mut harness, cell);
    assert!(
        harness.state().studio.doc.map().is_free(cell),
        "the click only closed the menu"
    );
    assert!(
        harness.query_by_label("Messages").is_none(),
        "the menu closed"
    );
    click_cell(&mut harness, cell);
    assert!(harness.state().studio.doc.map().is_blocked(cell));
}

/// Runs the planner panel's algorithm to the end.
fn run_to_end(harness: &mut Harness<'static, DiacoApp>, iterations: usize) {
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(harness, iterations);
    harness.run_steps(2);
}

#[test]
fn space_on_a_stale_run_runs_anew_and_undo_makes_it_current_again() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.planner.params.iterations = 5;
    harness.state_mut().studio.planner.params.ants = 5;
    run_to_end(&mut harness, 5);
    click_cell(&mut harness, Cell::new(2, 2));
    assert!(harness.state().studio.planner_is_stale());
    harness.get_by_label_contains("The map changed since this run");
    // Undo back to the map that was run: the run is current again.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(2);
    assert!(!harness.state().studio.planner_is_stale());
    // Edit again; Space runs on the edited map instead of playing the old run back.
    click_cell(&mut harness, Cell::new(2, 2));
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    let studio = &harness.state().studio;
    assert!(!studio.planner_is_stale());
    assert!(!studio.timeline.playing, "Space ran, it did not play back");
    let basis = studio.planner.session_basis.as_ref().unwrap();
    assert!(basis.map.is_blocked(Cell::new(2, 2)));
}

#[test]
fn a_switch_toggled_after_a_run_keeps_the_run_and_the_layout() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.planner.params.iterations = 5;
    harness.state_mut().studio.planner.params.ants = 5;
    let before = harness.get_by_label("heuristic").rect();
    run_to_end(&mut harness, 5);
    assert_eq!(
        harness.get_by_label("heuristic").rect(),
        before,
        "the switches moved"
    );
    harness.get_by_label("best length");
    let report = harness.state_mut().studio.run_report();
    assert!(report.best.is_some() && report.gap_pct.is_some() && report.found_in.is_some());
    harness.get_by_label("heuristic").click();
    harness.run_steps(2);
    let studio = &harness.state().studio;
    assert_eq!(
        studio.planner.session.as_ref().unwrap().snapshots.len(),
        5,
        "the run is kept"
    );
    assert_eq!(
        studio.planner_staleness(),
        Some(diaco::app::planning::Staleness::SettingsChanged)
    );
    harness.get_by_label_contains("The settings changed since this run");
    harness.get_by_label("Reset").click();
    harness.run_steps(2);
    assert_eq!(
        harness.get_by_label("heuristic").rect(),
        before,
        "the switches moved"
    );
}

#[test]
fn classic_aco_in_the_corridors_says_no_ant_arrived_and_what_to_try() {
    let corridors = diaco::map::formats::load_map(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/corridors-20x20.json"),
        &diaco::map::formats::LoadOptions::default(),
    )
    .unwrap()
    .map;
    let mut harness = harness(corridors, ScriptedDialogs::default());
    let studio = &mut harness.state_mut().studio;
    studio.planner.algorithm = diaco::app::planning::Algorithm::Aco;
    studio.planner.params.iterations = 20;
    studio.planner.params.ants = 20;
    run_to_end(&mut harness, 20);
    let optimum = harness.state_mut().studio.optimal_path().unwrap().length;
    let expected = diaco::plan::colony::no_ant_arrived(20, optimum, false);
    let notice = harness.state_mut().studio.run_report().notice.unwrap();
    assert!(notice.text.contains(&expected), "{}", notice.text);
    assert!(notice.text.contains("backtrack"), "{}", notice.text);
    // The planner panel and the status bar both say it.
    let shown = harness
        .query_all_by_label_contains("no ant reached the goal in 20 iterations")
        .count();
    assert_eq!(shown, 2);
    let message = harness.state().studio.current_message().unwrap();
    assert!(
        message.is_error && message.text.contains(&expected),
        "{}",
        message.text
    );
}

#[test]
fn menus_open_again_after_an_export_through_the_in_app_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = export_path_through_the_in_app_dialog(dir.path());
    harness.get_by_label("View").click();
    harness.run_steps(2);
    harness.get_by_label("Messages");
    click_cell(&mut harness, Cell::new(2, 3));
}

#[test]
fn compare_panes_take_any_configuration_on_one_colour_scale_and_keep_earlier_comparisons() {
    use diaco::app::teaching::PaneConfig;
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    {
        let compare = &mut harness.state_mut().studio.compare;
        compare.panes[0] = PaneConfig::MATLAB_BASELINE;
        let mut plus_one = PaneConfig::named("aco").unwrap();
        plus_one.switches.best_worst = true;
        compare.panes[1] = plus_one;
    }
    compare_both(&mut harness, 6, 10);
    let names = |harness: &Harness<'static, DiacoApp>| {
        harness
            .state()
            .studio
            .compare
            .current
            .as_ref()
            .unwrap()
            .names
            .clone()
    };
    assert_eq!(
        names(&harness),
        ["aco (aco_heuristic=goal)", "aco+best-worst"]
    );
    harness.get_by_label_contains("aco (aco_heuristic=goal): best so far");
    harness.get_by_label_contains("aco+best-worst: best so far");
    // One colour scale: one legend under both panes, with its τ values.
    assert_eq!(
        harness
            .query_all_by_label_contains("pheromone τ legend")
            .count(),
        1
    );
    harness.get_by_label("One colour scale").click();
    harness.run_steps(2);
    assert_eq!(
        harness
            .query_all_by_label_contains("pheromone τ legend")
            .count(),
        2,
        "each pane's own scale has its own legend"
    );
    // Hovering one pane reads the cell out in both.
    let centre = harness.get_by_label("Left map").rect().center();
    harness.hover_at(centre);
    harness.run_steps(2);
    assert_eq!(harness.query_all_by_label_contains("n = ").count(), 2);
    // A second comparison keeps the first in the list, and the list brings it back.
    harness.state_mut().studio.compare.panes[0] = PaneConfig::named("diaco").unwrap();
    compare_both(&mut harness, 6, 10);
    assert_eq!(names(&harness), ["diaco", "aco+best-worst"]);
    assert_eq!(harness.state().studio.compare.earlier.len(), 1);
    harness.state_mut().studio.show_earlier_comparison(0);
    harness.run_steps(2);
    assert_eq!(
        names(&harness),
        ["aco (aco_heuristic=goal)", "aco+best-worst"]
    );
    assert_eq!(harness.state().studio.compare.earlier.len(), 1);
}

/// Opens the ant-by-ant view on `pane`'s ant `ant` and waits for its trace.
/// Runs frames until `done` holds, at most 20 seconds (the caller asserts what it waited for).
fn run_until(
    harness: &mut Harness<'static, DiacoApp>,
    done: impl Fn(&Harness<'static, DiacoApp>) -> bool,
) {
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while !done(harness) && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
        harness.run_steps(1);
    }
}

fn trace_ant(harness: &mut Harness<'static, DiacoApp>, pane: usize, ant: usize) {
    harness.get_by_label("Ant by ant").click();
    harness.run_steps(1);
    {
        let view = &mut harness.state_mut().studio.compare.ant_view;
        view.pane = pane;
        view.ant = ant;
    }
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    let traced = |harness: &Harness<'static, DiacoApp>| {
        let studio = &harness.state().studio;
        let view = &studio.compare.ant_view;
        let session = studio.compare.sessions().unwrap()[pane].id;
        !view.tracing()
            && view
                .request
                .is_some_and(|r| r.session == session && r.ant == ant)
            && view.shown_trace().is_some_and(|t| t.ant == ant)
    };
    while !traced(harness) && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
        harness.run_steps(1);
    }
    assert!(
        traced(harness),
        "timed out waiting for the trace of ant {ant}"
    );
    harness.run_steps(2);
}

#[test]
fn ant_by_ant_shows_each_move_s_roulette_wheel_and_how_the_walk_ended() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    compare_both(&mut harness, 3, 10);
    trace_ant(&mut harness, 0, 4);
    let trace = harness
        .state()
        .studio
        .compare
        .ant_view
        .shown_trace()
        .unwrap()
        .clone();
    assert_eq!(
        (trace.iteration, trace.ant),
        (3, 4),
        "the shown iteration's ant"
    );
    let moves = trace.moves.len();
    harness.get_by_label(&format!("move 0 / {moves}"));
    // The first move's wheel: one bar per open neighbour of S, the chosen one marked.
    let first = &trace.moves[0];
    assert_eq!(
        harness.query_all_by_label_contains("neighbour (").count(),
        first.candidates.len()
    );
    harness.get_by_label_contains("(chosen)");
    harness.get_by_label("Move on").click();
    harness.run_steps(2);
    harness.get_by_label(&format!("move 1 / {moves}"));
    harness.get_by_label("To the end").click();
    harness.run_steps(2);
    harness.get_by_label_contains(&format!(
        "Ant 4 of iteration 3: {} after {moves} moves",
        trace.fate.text()
    ));
    // The trace is the walk the run made: an ant that arrived is among the frame's ant paths.
    let session = &harness.state().studio.compare.sessions().unwrap()[0];
    let frame = &session.snapshots[2];
    assert_eq!(
        trace.fate == diaco::plan::colony::AntFate::Arrived,
        frame.ant_paths.contains(&trace.deposited)
    );
    // The ant-path layer has the ants that died too: every ant of the frame is drawn.
    assert_eq!(
        frame.ant_paths.len() + frame.dead_ant_paths.len(),
        10,
        "arrived and dead ants of the frame"
    );
    assert_eq!(
        trace.fate != diaco::plan::colony::AntFate::Arrived,
        frame.dead_ant_paths.contains(&trace.walked)
    );
}

#[test]
fn snapshot_of_an_aco_ant_dying() {
    // Wide enough for the ant by ant's controls beside its wheel.
    let studio = headless_studio(
        diaco::map::default_map().unwrap(),
        Box::new(ScriptedDialogs::default()),
    );
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1280.0, 860.0))
        .wgpu()
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.set_render_cursor(false);
    harness.run_steps(3);
    // With the ant-path layer: the walks of the ants that died (red) and those that arrived.
    harness.state_mut().studio.layers.ant_paths = true;
    compare_both(&mut harness, 2, 10);
    // Ant 1 of classic ACO's second iteration dies on this map and seed.
    trace_ant(&mut harness, 0, 1);
    let trace = harness
        .state()
        .studio
        .compare
        .ant_view
        .shown_trace()
        .unwrap()
        .clone();
    assert_ne!(trace.fate, diaco::plan::colony::AntFate::Arrived);
    harness.state_mut().studio.compare.ant_view.moves_shown = trace.moves.len() / 2;
    harness.run_steps(3);
    harness.snapshot("ant_by_ant");
}

#[test]
fn clicking_a_cell_of_a_compare_pane_plots_its_tau_over_the_iterations() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    compare_both(&mut harness, 4, 10);
    harness.get_by_label("Left map").click();
    harness.run_steps(3);
    let cell = harness.state().studio.compare.probe.expect("a probed cell");
    harness.get_by_label_contains(&format!("Cell probe {cell}"));
    let studio = &harness.state().studio;
    let index = studio.doc.map().index(cell);
    let rho = studio.planner.params.rho;
    let sessions = studio.compare.sessions().unwrap();
    for session in sessions {
        let tau = diaco::app::ui::cell_probe::tau_over_iterations(session, index);
        assert_eq!(tau.len(), 5, "τ(0) and one value per iteration");
    }
    // Classic ACO (the left pane): in an iteration where no ant arrived, nothing is deposited
    // and τ only evaporates, by the factor 1 − ρ.
    let aco = &sessions[0];
    let tau = diaco::app::ui::cell_probe::tau_over_iterations(aco, index);
    let mut evaporation_only = 0;
    for (k, pair) in tau.windows(2).enumerate() {
        if aco.snapshots[k].record.successes == 0 {
            let evaporated = (1.0 - rho) * pair[0][1];
            assert!((pair[1][1] - evaporated).abs() <= 1e-5 * evaporated);
            evaporation_only += 1;
        }
    }
    assert!(
        evaporation_only > 0,
        "classic ACO loses every ant in some early iteration"
    );
}

#[test]
fn a_saved_lesson_reopens_with_its_map_settings_panes_and_the_same_runs() {
    use diaco::app::teaching::PaneConfig;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lecture.json");
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    {
        let studio = &mut harness.state_mut().studio;
        studio.planner.seed = 9;
        studio.compare.panes = [
            PaneConfig::MATLAB_BASELINE,
            PaneConfig::named("diaco").unwrap(),
        ];
        studio.compare.probe = Some(Cell::new(2, 3));
    }
    compare_both(&mut harness, 5, 8);
    harness.state_mut().studio.timeline.shown = Some(3);
    run_statistics(&mut harness, 2);
    let table = harness
        .state()
        .studio
        .compare
        .stats
        .as_ref()
        .and_then(|job| job.result.clone())
        .unwrap()
        .unwrap();
    trace_ant(&mut harness, 1, 2);
    harness.state_mut().studio.compare.ant_view.moves_shown = 2;
    let saved = harness.state().studio.lesson();
    assert_eq!(saved.statistics.as_ref(), Some(&table));
    let records = |harness: &Harness<'static, DiacoApp>| -> Vec<Vec<_>> {
        harness
            .state()
            .studio
            .compare
            .sessions()
            .unwrap()
            .iter()
            .map(|s| s.snapshots.iter().map(|f| f.record.clone()).collect())
            .collect()
    };
    let runs = records(&harness);
    dialogs.saves.lock().unwrap().push_back(path.clone());
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Save lesson…").click();
    harness.run_steps(2);
    assert!(path.exists(), "the lesson was written");

    // A fresh app on another map opens it and shows the same comparison.
    let dialogs = ScriptedDialogs::default();
    let mut harness = self::harness(diaco::map::default_map().unwrap(), dialogs.clone());
    harness.state_mut().tab = Tab::Compare;
    harness.run_steps(2);
    dialogs.opens.lock().unwrap().push_back(path.clone());
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Open lesson…").click();
    harness.run_steps(2);
    // The statistics came with the lesson: shown at once, not run again.
    let job = harness.state().studio.compare.stats.as_ref().unwrap();
    assert!(job.job.is_none(), "no statistics worker");
    assert_eq!(job.result.clone().unwrap().unwrap(), table);
    assert!(!harness.state().studio.stats_running());
    for index in 0..2 {
        let sessions = harness.state_mut().studio.compare.sessions_mut().unwrap();
        assert!(sessions[index].wait_for_snapshots(5, Duration::from_secs(20)));
    }
    harness.run_steps(3);
    // The followed ant is traced again, and shown at the saved move.
    run_until(&mut harness, |h| {
        h.state().studio.compare.ant_view.shown_trace().is_some()
    });
    assert!(
        harness
            .state()
            .studio
            .compare
            .ant_view
            .shown_trace()
            .is_some(),
        "timed out waiting for the reopened lesson's trace"
    );
    assert_eq!(harness.state().studio.lesson(), saved);
    assert_eq!(
        records(&harness),
        runs,
        "the same frames: the runs are deterministic"
    );
    assert_eq!(harness.state().studio.doc.map(), &small_map());
}

#[test]
fn the_statistics_export_as_csv_each_part_of_the_view_as_a_png_and_the_maps_as_a_gif() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("table.csv");
    let png = dir.path().join("maps.png");
    let statistics = dir.path().join("statistics.png");
    let window = dir.path().join("window.png");
    let gif = dir.path().join("maps.gif");
    let dialogs = ScriptedDialogs::default();
    for path in [&csv, &png, &statistics, &window, &gif] {
        dialogs.saves.lock().unwrap().push_back(path.clone());
    }
    let studio = headless_studio(diaco::map::default_map().unwrap(), Box::new(dialogs));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1200.0, 800.0))
        .wgpu()
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(3);
    compare_both(&mut harness, 3, 6);
    run_statistics(&mut harness, 2);
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Statistics as CSV…").click();
    harness.run_steps(2);
    let table = std::fs::read_to_string(&csv).unwrap();
    let mut lines = table.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("algorithm,runs,success_rate")
    );
    assert_eq!(
        lines.count(),
        diaco::plan::params::ALGORITHM_NAMES.len() + 6
    );
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Maps as PNG…").click();
    harness.run_steps(4);
    let picture = image::open(&png).unwrap();
    // The two maps side by side with their legend: wider than high, and not the whole window.
    assert!(
        picture.width() > picture.height(),
        "{}×{}",
        picture.width(),
        picture.height()
    );
    assert!(picture.width() < 1200 && picture.height() < 800);
    // The statistics drawn for the slide: every row, not the part the panel scrolls to.
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Statistics as PNG…").click();
    harness.run_steps(4);
    let picture = image::open(&statistics).unwrap();
    let rows = diaco::plan::params::ALGORITHM_NAMES.len() + 6;
    assert!(
        picture.height() as usize >= 16 * (rows + 1),
        "{} pixels for {rows} rows",
        picture.height()
    );
    let panel = harness.get_by_label("Statistics").rect();
    assert!(picture.height() as f32 > harness.ctx.content_rect().bottom() - panel.top());
    // The whole window as it is on screen.
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Whole window as PNG…").click();
    harness.run_steps(4);
    let picture = image::open(&window).unwrap();
    assert_eq!((picture.width(), picture.height()), (1200, 800));
    // Both maps over the three iterations as a GIF, the size of the maps' PNG, drawn one frame
    // of the app at a time (the three palette samples, then the three frames); the shown
    // iteration comes back.
    let maps = image::open(&png).unwrap();
    harness.state_mut().studio.timeline.shown = Some(2);
    harness.get_by_label("Lesson").click();
    harness.run_steps(2);
    harness.get_by_label("Maps as animated GIF…").click();
    harness.run_steps(12);
    assert_eq!(harness.state().studio.timeline.shown, Some(2));
    let (width, height) = {
        let decoder = gif::DecodeOptions::new()
            .read_info(std::fs::File::open(&gif).unwrap())
            .unwrap();
        (u32::from(decoder.width()), u32::from(decoder.height()))
    };
    assert_eq!((width, height), (maps.width(), maps.height()));
    let frames: Vec<Vec<u8>> = common::gif_frames(&gif)
        .into_iter()
        .map(|(_, rgba)| rgba)
        .collect();
    assert_eq!(frames.len(), 3);
    assert_ne!(frames[0], frames[2], "the maps change over the iterations");
    // Every frame on one colour range: that of all iterations of both runs.
    let studio = &harness.state().studio;
    let range = diaco::app::ui::compare_view::all_iterations_scale(studio).unwrap();
    for session in studio.compare.sessions().unwrap() {
        for frame in &session.snapshots {
            let most = frame.pheromone.iter().copied().fold(0.0_f32, f32::max);
            assert!(f64::from(most) <= range.max, "{most} above {range:?}");
        }
    }
}

#[test]
fn presentation_mode_enlarges_the_fonts_hides_the_side_panel_and_refits_the_maps() {
    let mut harness = harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    );
    compare_both(&mut harness, 2, 6);
    harness.get_by_label("What DIACO changes");
    harness.get_by_label("Presentation").click();
    harness.run_steps(4);
    assert!(harness.query_by_label("What DIACO changes").is_none());
    let zoom = harness.ctx.zoom_factor();
    assert!((zoom - 1.5).abs() < 1e-6, "{zoom}");
    // Both maps still lie inside the window (today's Ctrl+plus clipped them), each refitted.
    let screen = harness.ctx.content_rect();
    for side in ["Left map", "Right map"] {
        let pane = harness.get_by_label(side).rect();
        assert!(pane.is_positive(), "{side}: {pane:?}");
        assert!(
            screen.contains_rect(pane),
            "{side}: {pane:?} outside {screen:?}"
        );
    }
    harness.get_by_label("Presentation").click();
    harness.run_steps(4);
    assert!((harness.ctx.zoom_factor() - 1.0).abs() < 1e-6);
    harness.get_by_label("What DIACO changes");
}

#[test]
fn snapshot_of_the_ablation_chart_and_the_cell_probe() {
    // Tall enough for the chart's fourteen rows in the statistics panel.
    let studio = headless_studio(
        diaco::map::default_map().unwrap(),
        Box::new(ScriptedDialogs::default()),
    );
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1300.0, 1300.0))
        .wgpu()
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.set_render_cursor(false);
    harness.run_steps(3);
    compare_both(&mut harness, 8, 20);
    run_statistics(&mut harness, 3);
    harness.get_by_label("Chart").click();
    harness.run_steps(2);
    assert!(harness.state().studio.compare.stats_as_chart);
    harness.get_by_label_contains("diaco: gap");
    harness.snapshot("ablation_chart");
    // A cell next to the start, where both colonies walk, on the log axis.
    {
        let compare = &mut harness.state_mut().studio.compare;
        compare.probe = Some(Cell::new(1, 1));
        compare.probe_log_scale = true;
    }
    harness.run_steps(1);
    harness.get_by_label("Cell probe (1, 1)").click();
    harness.run_steps(4);
    harness.get_by_label_contains("falls to (1 − ρ)·τ, i.e. by ρ = 30 %");
    harness.snapshot("cell_probe");
}

#[test]
fn an_exported_run_reopens_in_the_app_with_every_iteration() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.json");
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(small_map(), dialogs.clone());
    harness.state_mut().studio.planner.params.iterations = 6;
    harness.state_mut().studio.planner.params.ants = 8;
    harness.state_mut().studio.planner.seed = 4;
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    wait_frames(&mut harness, 6);
    harness.run_steps(3);
    let session = harness.state().studio.planner.session.as_ref().unwrap();
    let records: Vec<_> = session.snapshots.iter().map(|f| f.record.clone()).collect();
    let last = session.snapshots.last().unwrap().clone();
    dialogs.saves.lock().unwrap().push_back(path.clone());
    harness.state_mut().studio.export_run();
    assert!(path.exists());

    let dialogs = ScriptedDialogs::default();
    let mut harness = self::harness(diaco::map::default_map().unwrap(), dialogs.clone());
    dialogs.opens.lock().unwrap().push_back(path.clone());
    harness.state_mut().studio.open_dialog();
    harness.run_steps(3);
    let studio = &harness.state().studio;
    assert_eq!(studio.doc.map(), &small_map());
    assert_eq!(studio.planner.seed, 4);
    assert!(
        !studio.planner_is_stale(),
        "the reopened run matches the panel"
    );
    let session = studio.planner.session.as_ref().unwrap();
    let reopened: Vec<_> = session.snapshots.iter().map(|f| f.record.clone()).collect();
    assert_eq!(reopened, records);
    let shown = studio.shown_snapshot().unwrap();
    assert_eq!(shown.best_so_far, last.best_so_far);
    // The run file keeps the pheromone of the last iteration: the heat map shows it.
    assert_eq!(session.pheromone_at(6), Some(last.pheromone.as_slice()));
}

/// Delivers a whole gesture in one frame, as a slow frame batches it: the press at `cells[0]`,
/// a move to each cell after it, and the release at the last.
fn gesture_in_one_frame(harness: &mut Harness<'static, DiacoApp>, cells: &[Cell]) {
    let points: Vec<egui::Pos2> = {
        let canvas = harness.state().canvas();
        cells.iter().map(|&c| canvas.screen_centre(c)).collect()
    };
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    harness.event(egui::Event::PointerMoved(points[0]));
    harness.event(button(points[0], true));
    for &point in &points[1..] {
        harness.event(egui::Event::PointerMoved(point));
    }
    harness.event(button(points[points.len() - 1], false));
    harness.run_steps(1);
}

#[test]
fn a_whole_stroke_in_one_frame_paints_every_cell_and_erases_them_again() {
    let mut harness = harness(
        GridMap::new("wide", 24, 8).unwrap(),
        ScriptedDialogs::default(),
    );
    // Press, 20 moves of one cell and the release: one slow frame of a quick flick.
    let stroke: Vec<Cell> = (1..=21).map(|col| Cell::new(col, 3)).collect();
    gesture_in_one_frame(&mut harness, &stroke);
    let map = harness.state().studio.doc.map();
    let missed: Vec<Cell> = stroke.iter().copied().filter(|&c| map.is_free(c)).collect();
    assert!(missed.is_empty(), "cells left free: {missed:?}");
    assert_eq!(
        map.obstacle_count(),
        stroke.len(),
        "only the stroke is painted"
    );
    // Jumps of five cells per event paint the cells between them too.
    harness.state_mut().studio.tool = diaco::app::editor::Tool::Erase;
    let jumps: Vec<Cell> = (0..5).map(|k| Cell::new(1 + 5 * k, 3)).collect();
    gesture_in_one_frame(&mut harness, &jumps);
    let map = harness.state().studio.doc.map();
    let kept: Vec<Cell> = (1..=21)
        .map(|col| Cell::new(col, 3))
        .filter(|&c| map.is_blocked(c))
        .collect();
    assert!(kept.is_empty(), "cells left painted: {kept:?}");
    // Two strokes, two undo steps.
    assert!(harness.state_mut().studio.doc.undo());
    assert_eq!(harness.state().studio.doc.map().obstacle_count(), 21);
}

#[test]
fn a_marker_dragged_in_one_frame_moves_and_is_one_undo_step() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    let goal = harness.state().studio.doc.map().goal();
    let path: Vec<Cell> = (0..5).map(|k| Cell::new(goal.col - k, goal.row)).collect();
    gesture_in_one_frame(&mut harness, &path);
    let map = harness.state().studio.doc.map();
    assert_eq!(map.goal(), path[4], "the goal follows the drag");
    assert_eq!(map.obstacle_count(), 5, "the drag paints nothing");
    assert!(harness.state_mut().studio.doc.undo());
    assert_eq!(
        harness.state().studio.doc.map().goal(),
        goal,
        "one step undoes the drag"
    );
    assert!(!harness.state().studio.doc.can_undo());
}

#[test]
fn at_1600_by_1000_the_plots_and_the_statistics_table_have_room() {
    let studio = headless_studio(
        diaco::map::default_map().unwrap(),
        Box::new(ScriptedDialogs::default()),
    );
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(3);
    compare_both(&mut harness, 51, 10);
    let height = |harness: &Harness<'static, DiacoApp>, label: &str| {
        harness.get_by_label(label).rect().height()
    };
    let convergence = height(&harness, "convergence plot");
    let arrivals = height(&harness, "ants arrived plot");
    assert!(
        convergence >= 200.0,
        "convergence plot {convergence} points tall"
    );
    assert!(arrivals >= 90.0, "arrivals plot {arrivals} points tall");
    run_statistics(&mut harness, 1);
    harness.run_steps(2);
    // Rows scrolled out of the table lie under its panel's bottom: the timeline bar's top.
    let bottom = harness.get_by_label("Play").rect().top();
    let job = harness.state().studio.compare.stats.as_ref().unwrap();
    let names: Vec<String> = job
        .result
        .as_ref()
        .unwrap()
        .as_ref()
        .unwrap()
        .iter()
        .map(|(name, _)| name.clone())
        .collect();
    let visible = names
        .iter()
        .filter(|name| {
            harness
                .query_by_label(name)
                .is_some_and(|node| node.rect().bottom() <= bottom)
        })
        .count();
    assert!(visible >= 12, "{visible} rows of {} visible", names.len());
}

/// Dialogs that block like the native ones: each answers from the scripted queues after
/// `delay`, on the worker thread the studio asks them on.
#[derive(Clone)]
struct SlowDialogs {
    scripted: ScriptedDialogs,
    delay: Duration,
}

impl diaco::app::dialogs::FileDialogs for SlowDialogs {
    fn pick_open(
        &mut self,
        purpose: diaco::app::dialogs::DialogPurpose,
    ) -> Option<std::path::PathBuf> {
        std::thread::sleep(self.delay);
        self.scripted.pick_open(purpose)
    }

    fn pick_save(
        &mut self,
        purpose: diaco::app::dialogs::DialogPurpose,
        suggested: &Path,
    ) -> Option<std::path::PathBuf> {
        std::thread::sleep(self.delay);
        self.scripted.pick_save(purpose, suggested)
    }

    fn for_worker(&self) -> Option<Box<dyn diaco::app::dialogs::FileDialogs + Send>> {
        Some(Box::new(self.clone()))
    }
}

#[test]
fn a_blocking_native_dialog_leaves_the_window_drawing_and_its_answer_opens_the_map() {
    use diaco::app::dialogs::FileDialogs as _;
    let scripted = ScriptedDialogs::default();
    let liu = common::repo("maps/liu2017-20x20.json");
    scripted.opens.lock().unwrap().push_back(liu);
    let slow = SlowDialogs {
        scripted,
        delay: Duration::from_millis(600),
    };
    assert!(slow.for_worker().is_some());
    let studio = headless_studio(small_map(), Box::new(slow));
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1200.0, 760.0))
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(2);
    let asked = std::time::Instant::now();
    harness.state_mut().studio.open_dialog();
    assert!(
        asked.elapsed() < Duration::from_millis(300),
        "asking waited for the dialog"
    );
    let mut frames = 0;
    while harness.state().studio.doc.map().width() != 20 {
        assert!(
            asked.elapsed() < Duration::from_secs(20),
            "the answer never came"
        );
        std::thread::sleep(Duration::from_millis(20));
        harness.run_steps(1);
        frames += 1;
    }
    assert!(
        frames >= 5,
        "only {frames} frames while the dialog was open"
    );
    // A cancelled dialog (an empty answer after the user took their time) opens nothing.
    harness.state_mut().studio.open_dialog();
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while harness
        .state()
        .studio
        .current_message()
        .is_none_or(|m| !m.text.contains(diaco::app::studio::NO_FILE_CHOSEN))
    {
        assert!(
            std::time::Instant::now() < deadline,
            "no word of the cancel"
        );
        std::thread::sleep(Duration::from_millis(20));
        harness.run_steps(1);
    }
    assert_eq!(harness.state().studio.doc.map().width(), 20);
}

/// A 1600 × 1000 window (the lecture's projector) on the default map with a finished
/// comparison of `iterations` iterations of 10 ants.
fn projector_harness(iterations: usize) -> Harness<'static, DiacoApp> {
    let studio = headless_studio(
        diaco::map::default_map().unwrap(),
        Box::new(ScriptedDialogs::default()),
    );
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_eframe(|_cc| DiacoApp::new(studio, None));
    harness.run_steps(3);
    compare_both(&mut harness, iterations, 10);
    harness
}

/// The rects of the labelled parts of the compare view that must never overlap.
fn compare_parts(
    harness: &Harness<'static, DiacoApp>,
    lower: &[&str],
) -> Vec<(String, egui::Rect)> {
    let mut parts: Vec<(String, egui::Rect)> = ["Left map", "Right map"]
        .iter()
        .map(|label| (label.to_string(), harness.get_by_label(label).rect()))
        .collect();
    parts.push((
        "readout".to_owned(),
        harness
            .query_all_by_label_contains("Hover a cell for its τ")
            .next()
            .unwrap()
            .rect(),
    ));
    parts.push((
        "legend".to_owned(),
        harness.get_by_label_contains("legend").rect(),
    ));
    parts.push((
        "path key".to_owned(),
        harness.get_by_label_contains("path key").rect(),
    ));
    for label in lower {
        parts.push((
            label.to_string(),
            harness.get_by_label_contains(label).rect(),
        ));
    }
    parts
}

fn assert_apart(parts: &[(String, egui::Rect)]) {
    for (i, (a, ra)) in parts.iter().enumerate() {
        for (b, rb) in &parts[i + 1..] {
            let overlap = ra.intersect(*rb);
            assert!(
                !overlap.is_positive() || overlap.area() < 1.0,
                "{a} {ra:?} overlaps {b} {rb:?}"
            );
        }
    }
}

#[test]
fn in_presentation_mode_at_1600_by_1000_nothing_overlaps() {
    let mut harness = projector_harness(10);
    run_statistics(&mut harness, 1);
    harness.key_press(egui::Key::F5);
    harness.run_steps(4);
    assert!(harness.state().studio.compare.presentation);
    let style = harness.ctx.global_style();
    assert_eq!(
        style.visuals.override_text_color,
        Some(diaco::app::window::PRESENTATION_TEXT),
        "near-white text for a projector"
    );
    let screen = harness.ctx.content_rect();
    // With the statistics table shown: the maps, readouts, legend and key beside the table.
    let parts = compare_parts(&harness, &["diaco-no-diffusion", "aco+best-worst"]);
    assert_apart(&parts);
    for side in ["Left map", "Right map"] {
        let map = harness.get_by_label(side).rect();
        assert!(map.height() >= 180.0, "{side} {} points high", map.height());
        assert!(
            screen.contains_rect(map),
            "{side} {map:?} outside {screen:?}"
        );
    }
    // The chart too.
    harness.get_by_label("Chart").click();
    harness.run_steps(2);
    assert_apart(&compare_parts(&harness, &["diaco: gap", "aco+init: gap"]));
    // Whole rows, the stable column included: the chart fits the panel (means alone).
    let row = harness
        .query_all_by_label_contains("aco+init: gap")
        .next()
        .unwrap()
        .rect();
    assert!(
        row.right() <= screen.right(),
        "the chart row {row:?} runs past {screen:?}"
    );
    // The plots: both at a useful height.
    harness.get_by_label("Convergence").click();
    harness.run_steps(2);
    let parts = compare_parts(&harness, &["convergence plot", "ants arrived plot"]);
    assert_apart(&parts);
    assert!(harness.get_by_label("convergence plot").rect().height() >= 150.0);
    // The ant by ant: docked in the panel, over nothing, and its buttons stay put.
    trace_ant(&mut harness, 0, 2);
    let parts = compare_parts(&harness, &["Move on", "Auto-play", "Σ τ^α·η^β = "]);
    assert_apart(&parts);
    let before = harness.get_by_label("Move on").rect();
    for _ in 0..3 {
        harness.get_by_label("Move on").click();
        harness.run_steps(2);
        assert_eq!(
            harness.get_by_label("Move on").rect(),
            before,
            "the button moved"
        );
    }
    // The probe as well.
    harness.state_mut().studio.compare.probe = Some(Cell::new(1, 1));
    harness.run_steps(1);
    harness.get_by_label("Cell probe (1, 1)").click();
    harness.run_steps(3);
    assert_apart(&compare_parts(&harness, &["cell probe plot"]));
}

#[test]
fn the_wheel_uses_tau_before_the_update_and_the_readout_shows_both() {
    use diaco::app::ui::status::{cell_readout, tau_before_and_after};
    use diaco::render::raster::significant;
    let mut harness = projector_harness(3);
    trace_ant(&mut harness, 1, 1);
    let studio = &harness.state().studio;
    let trace = studio.compare.ant_view.shown_trace().unwrap().clone();
    assert_eq!(trace.iteration, 3);
    let session = &studio.compare.sessions().unwrap()[1];
    let map = studio.doc.map();
    let alpha = studio.planner.params.alpha;
    let mut differ = 0;
    for candidate in &trace.moves[0].candidates {
        let index = map.index(candidate.cell);
        let (before, after) = tau_before_and_after(session, index, 3).unwrap();
        // The wheel's τ^α is τ before the iteration's update (the frames keep f32).
        let expected = before.powf(alpha);
        assert!(
            (candidate.tau_part - expected).abs() <= 1e-5 * expected,
            "{}: wheel {} vs τ before^α {expected}",
            candidate.cell,
            candidate.tau_part
        );
        differ += usize::from((before - after).abs() > 1e-6 * before);
        let readout = cell_readout(map, candidate.cell, Some(session), Some(3));
        let both = format!(
            "τ before {}, after {}",
            significant(before),
            significant(after)
        );
        assert!(readout.contains(&both), "{readout} lacks {both}");
    }
    assert!(differ > 0, "the update changed τ around S");
    // The maps say which τ they show, and "τ before" switches them.
    assert_eq!(
        harness
            .query_all_by_label_contains("τ after iteration 3's update")
            .count(),
        2
    );
    harness.get_by_label("τ before").click();
    harness.run_steps(2);
    assert!(harness.state().studio.compare.tau_before_update);
    assert_eq!(
        harness
            .query_all_by_label("τ before iteration 3's update")
            .count(),
        2
    );
    // The sum under the wheel, to check p by hand.
    harness.get_by_label_contains("Σ τ^α·η^β = ");
}

#[test]
fn the_ant_by_ant_steps_with_the_keys_plays_itself_and_plays_a_whole_iteration() {
    let mut harness = projector_harness(3);
    trace_ant(&mut harness, 0, 3);
    let moves = harness
        .state()
        .studio
        .compare
        .ant_view
        .shown_trace()
        .unwrap()
        .moves
        .len();
    assert!(moves >= 3, "{moves} moves");
    let shown =
        |harness: &Harness<'static, DiacoApp>| harness.state().studio.compare.ant_view.moves_shown;
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(1);
    assert_eq!(shown(&harness), 1, "→ steps on");
    harness.key_press(egui::Key::Enter);
    harness.run_steps(1);
    assert_eq!(shown(&harness), 2, "Return steps on");
    harness.key_press(egui::Key::ArrowLeft);
    harness.run_steps(1);
    assert_eq!(shown(&harness), 1, "← steps back");
    assert_eq!(
        harness.state().studio.timeline.current(3),
        Some(3),
        "the timeline kept its iteration"
    );
    // Space plays: at 4 steps per second, one second of frames (kittest steps 1/4 s).
    harness.state_mut().studio.compare.ant_view.steps_per_second = 4.0;
    harness.key_press(egui::Key::Space);
    harness.run_steps(4);
    assert!(shown(&harness) > 1, "auto-play stepped on");
    harness.run_steps(4 * moves);
    assert_eq!(shown(&harness), moves, "auto-play stops at the end");
    assert!(!harness.state().studio.compare.ant_view.playing);
    // The whole iteration: the ants, then the update step by step with its counts.
    harness.get_by_label("Whole iteration").click();
    run_until(&mut harness, |h| {
        h.state().studio.compare.ant_view.shown_play().is_some()
    });
    let play = harness
        .state()
        .studio
        .compare
        .ant_view
        .shown_play()
        .expect("the played iteration")
        .clone();
    assert_eq!(play.iteration, 3);
    assert_eq!(play.ants.len(), 10);
    harness.run_steps(2);
    harness.get_by_label_contains(&format!(
        "Iteration 3, the ants: move 0 of {}",
        play.longest_walk()
    ));
    harness.state_mut().studio.compare.ant_view.moves_shown = play.longest_walk() + 1;
    harness.run_steps(2);
    harness.get_by_label_contains("Evaporation: τ × (1 − ρ) = τ × 0.700");
    harness.get_by_label_contains("τ after evaporation (iteration 3)");
    harness.key_press(egui::Key::ArrowRight);
    harness.run_steps(2);
    harness.get_by_label_contains(&format!(
        "Deposits: the {} ant(s) that reached G",
        play.arrived()
    ));
    // The played iteration ends on the run's own τ.
    let session = &harness.state().studio.compare.sessions().unwrap()[0];
    let kept = session.pheromone_at(3).unwrap();
    for (a, b) in play.after.iter().zip(kept) {
        assert!(
            (*a as f32 - b).abs() <= 1e-6 * b.abs().max(1e-30),
            "{a} vs {b}"
        );
    }
}

#[test]
fn the_paper_example_opens_aco_against_diaco_with_its_card() {
    use diaco::app::teaching::paper;
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness.get_by_label("Examples").click();
    harness.run_steps(2);
    harness.get_by_label(paper::PAPER_EXAMPLE_LABEL).click();
    harness.run_steps(3);
    assert_eq!(harness.state().tab, Tab::Compare);
    let studio = &harness.state().studio;
    assert_eq!(studio.planner.params.iterations, paper::PAPER_ITERATIONS);
    assert!(studio.planner.params.iterations >= 500);
    let map = studio.doc.map();
    assert_eq!(map.name(), "liu2017-20x20");
    assert_eq!(map.start(), Cell::new(0, 0), "start top-left");
    assert_eq!(map.goal(), Cell::new(19, 19), "goal bottom-right");
    let comparison = studio.compare.current.as_ref().unwrap();
    assert_eq!(comparison.names, ["aco".to_owned(), "diaco".to_owned()]);
    assert!(studio.compare.paper_card);
    harness.get_by_label("The paper's §5.1, beside ours");
    for figure in ["211", "428", "40", "22.5°", "83.8° of 90° (Adams)"] {
        assert!(
            harness.query_all_by_label(figure).count() >= 1,
            "the paper's {figure} on the card"
        );
    }
    harness.get_by_label_contains("The paper's own map is not in our copy of it");
    // Ours, once the runs are done: the first-best iterations of this seed.
    for index in 0..2 {
        let sessions = harness.state_mut().studio.compare.sessions_mut().unwrap();
        assert!(sessions[index].wait_for_snapshots(500, Duration::from_secs(120)));
    }
    harness.run_steps(4);
    let sessions = harness.state().studio.compare.sessions().unwrap();
    let optimum = None;
    let first_best: Vec<String> = sessions
        .iter()
        .map(|s| {
            let result = s.result.as_ref().expect("finished");
            diaco::plan::metrics::RunMetrics::of(&result.history, optimum)
                .first_best_iter
                .map_or_else(|| "none in 500".to_owned(), |k| k.to_string())
        })
        .collect();
    for value in &first_best {
        assert!(
            harness.query_all_by_label(value).count() >= 1,
            "ours {value} on the card"
        );
    }
}

/// Opens the command palette with Ctrl+Shift+P and types `words` into it.
fn open_palette(harness: &mut Harness<'static, DiacoApp>, words: &str) {
    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::P,
    );
    harness.run_steps(2);
    assert!(harness.state().palette.is_open());
    harness
        .get_by_label(diaco::app::ui::palette::PALETTE_LABEL)
        .type_text(words);
    harness.run_steps(2);
}

/// Ctrl+Shift+P opens the command palette; what is typed there filters the command table (and
/// no letter reaches the editor's tool keys), ↓ and Enter run the command found, and the
/// palette closes. The menus show the keys of the same table.
#[test]
fn the_command_palette_runs_a_command_found_by_typing_its_name() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    let tool = harness.state().studio.tool;
    open_palette(&mut harness, "show robot");
    assert_eq!(harness.state().studio.tool, tool, "typing chose no tool");
    harness.get_by_label_contains("Show the Robot tab");
    assert!(
        harness.query_by_label_contains("Show the Editor").is_none(),
        "only what the words find is listed"
    );
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    assert_eq!(harness.state().tab, Tab::Robot);
    assert!(
        !harness.state().palette.is_open(),
        "running a command closes it"
    );

    open_palette(&mut harness, "iteration");
    assert!(
        harness.query_by_label_contains("Next iteration").is_none(),
        "the timeline's commands are not available in the Robot tab"
    );
    harness.key_press(egui::Key::Escape);
    harness.run_steps(2);
    assert!(!harness.state().palette.is_open(), "Esc closes it");

    // ↓ chooses further down the list: "show" finds the three tabs, and more.
    open_palette(&mut harness, "show");
    let found = {
        let app = harness.state();
        app.palette.found(app.command_context())
    };
    let compare = found
        .iter()
        .position(|entry| entry.command == diaco::app::commands::Command::ShowTab(Tab::Compare))
        .expect("\"show\" finds Show Compare & teach");
    assert!(compare > 0, "not the first line, so ↓ is needed");
    for _ in 0..compare {
        harness.key_press(egui::Key::ArrowDown);
    }
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    assert_eq!(harness.state().tab, Tab::Compare);

    harness.state_mut().tab = Tab::Editor;
    harness.run_steps(1);
    harness.get_by_label("Edit").click();
    harness.run_steps(2);
    // The menu entry's name is its label and the key the table gives it.
    harness.get_by_label("Undo Ctrl+Z");
}

/// The palette also offers what the menus pick from a list: "boston" finds File ▸ Examples ▸
/// Boston and Enter opens it; "robot a1" walks the Unitree A1 in the Robot tab; the robot
/// that walks already is not offered again.
#[test]
fn the_palette_opens_an_example_map_and_picks_a_robot_by_name() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    open_palette(&mut harness, "boston");
    harness.get_by_label_contains("Open example: Boston");
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    let map = harness.state().studio.doc.map();
    assert_eq!(
        (map.width(), map.height()),
        (256, 256),
        "the Boston map is open"
    );

    open_palette(&mut harness, "robot a1");
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    assert_eq!(harness.state().tab, Tab::Robot);
    let robot = harness.state().studio.robot.choice;
    assert_eq!(robot.label(), "Unitree A1");

    open_palette(&mut harness, "robot");
    assert!(
        harness
            .query_by_label_contains("Robot: Unitree A1")
            .is_none()
    );
    harness.get_by_label_contains("Robot: Unitree Go1");
}

/// On a slow frame the keys typed after Ctrl+Shift+P arrive with it: the palette takes the
/// text (no letter picks an editor tool) and the Enter that came along runs what the whole
/// query finds.
#[test]
fn keys_typed_in_the_frame_that_opens_the_palette_are_its_query() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    let tool = harness.state().studio.tool;
    let key = |key, modifiers| egui::Event::Key {
        key,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers,
    };
    let ctrl_shift = egui::Modifiers::COMMAND | egui::Modifiers::SHIFT;
    // One frame's input (kittest's queue gives every event a frame of its own): "maze", whose
    // E alone would choose the eraser, and Enter.
    let mut frame = vec![key(egui::Key::P, ctrl_shift)];
    for letter in [egui::Key::M, egui::Key::A, egui::Key::Z, egui::Key::E] {
        frame.push(key(letter, egui::Modifiers::NONE));
    }
    frame.push(egui::Event::Text("maze".into()));
    frame.push(key(egui::Key::Enter, egui::Modifiers::NONE));
    harness.input_mut().events.extend(frame);
    harness.step();
    harness.run_steps(2);
    assert_eq!(harness.state().studio.tool, tool, "no key chose a tool");
    assert!(!harness.state().palette.is_open(), "Enter ran a command");
    let map = harness.state().studio.doc.map();
    assert_eq!((map.width(), map.height()), (512, 512), "the maze is open");
}

/// File ▸ New map… ▸ Create runs the New map command: an empty map of the dialog's size
/// (20 × 20 at first) replaces the unchanged one.
#[test]
fn the_new_map_dialog_creates_an_empty_map_of_its_size() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness.get_by_label("New map…").click();
    harness.run_steps(2);
    harness.get_by_label("Create").click();
    harness.run_steps(2);
    let map = harness.state().studio.doc.map();
    assert_eq!(map.name(), "untitled");
    assert_eq!(
        (map.width(), map.height(), map.obstacle_count()),
        (20, 20, 0)
    );
}
