//! The Robot tab driven headless through egui_kittest and AccessKit: the steering preset
//! simulated over a short horizon in the background, playback that follows a (fake) wall
//! clock whatever the frame rate, loops and follows the speed, the 3D view opening close on
//! the robot or over the whole map and following it on one key (and following the robot on
//! a map longer than 20 m), the expected wall time of a
//! simulation, scrubbing that changes the pose, Cancel, a gait out of the legs' reach
//! refused before anything is simulated, the avoidance preset planning DIACO's path in one
//! click, the path of the planner walked on its map, every export written through a scripted
//! file dialog (and the simulation log read back), the tabs switched by keyboard, undo and
//! redo of the gait parameters, and a small image snapshot of the tab.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use diaco::app::editor::document::MapDocument;
use diaco::app::headless_studio;
use diaco::app::planning::Algorithm;
use diaco::app::robot::simulation::SimState;
use diaco::app::robot::{Clock, RobotChoice};
use diaco::app::window::{DiacoApp, Tab};
use diaco::map::GridMap;
use diaco::render::camera::FOLLOW_MAPS_LONGER_THAN_M;
use diaco::sim::Status;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

mod common;

use common::app::{ScriptedDialogs, small_map};

fn harness_of(map: GridMap, dialogs: ScriptedDialogs, wgpu: bool) -> Harness<'static, DiacoApp> {
    let studio = headless_studio(map, Box::new(dialogs));
    let builder = Harness::builder().with_size(if wgpu {
        egui::vec2(960.0, 600.0)
    } else {
        egui::vec2(1280.0, 800.0)
    });
    let builder = if wgpu { builder.wgpu() } else { builder };
    let mut harness = builder.build_eframe(|cc| {
        if wgpu {
            diaco::render::egui_view::install(cc, 0);
        }
        DiacoApp::new(studio, None)
    });
    harness.set_render_cursor(false);
    harness.run_steps(2);
    harness
}

fn harness(map: GridMap, dialogs: ScriptedDialogs) -> Harness<'static, DiacoApp> {
    harness_of(map, dialogs, false)
}

/// The app on the built-in map, with dialogs that answer nothing.
fn on_default_map() -> Harness<'static, DiacoApp> {
    harness(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
    )
}

/// Runs frames until `done` holds (or a minute passed, which fails the test).
fn run_until(
    harness: &mut Harness<'static, DiacoApp>,
    what: &str,
    done: impl Fn(&DiacoApp) -> bool,
) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while !done(harness.state()) {
        assert!(Instant::now() < deadline, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(10));
        harness.run_steps(1);
    }
    harness.run_steps(1);
}

fn open_robot_tab(harness: &mut Harness<'static, DiacoApp>) {
    harness
        .get_by_role_and_label(egui::accesskit::Role::Button, "Robot")
        .click();
    harness.run_steps(2);
    assert_eq!(harness.state().tab, Tab::Robot);
}

/// Opens the Robot tab, picks the steering preset, and simulates its first `horizon_s`
/// seconds through the Simulate button.
fn simulate_steering(harness: &mut Harness<'static, DiacoApp>, horizon_s: f64) {
    open_robot_tab(harness);
    harness.get_by_label("Steering (paper 5.2)").click();
    harness.run_steps(1);
    run_until(harness, "the gait check", |app| {
        app.studio.robot.current_gait().is_some()
    });
    simulate(harness, horizon_s);
}

/// Simulates the checked gait's first `horizon_s` seconds through the Simulate button and
/// waits for the end.
fn simulate(harness: &mut Harness<'static, DiacoApp>, horizon_s: f64) {
    harness.state_mut().studio.robot.horizon_s = horizon_s;
    harness.get_by_label("Simulate").click();
    harness.run_steps(1);
    assert!(harness.state().studio.robot.simulation.is_some());
    run_until(harness, "the simulation", |app| {
        !app.studio.robot.simulating()
    });
}

/// The small map with A*'s path planned in the Editor and its gait checked in the Robot tab.
fn with_a_planned_walk() -> Harness<'static, DiacoApp> {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.planner.algorithm = Algorithm::Astar;
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    open_robot_tab(&mut harness);
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.current_gait().is_some()
    });
    harness
}

/// The records of the simulation on screen.
fn simulated_records(harness: &Harness<'static, DiacoApp>) -> Vec<diaco::sim::Record> {
    let simulation = harness.state().studio.robot.simulation.as_ref();
    simulation.unwrap().records.clone()
}

/// Presses the export button `button`, the dialog answering `path`.
fn export_to(
    harness: &mut Harness<'static, DiacoApp>,
    dialogs: &ScriptedDialogs,
    button: &str,
    path: std::path::PathBuf,
) {
    dialogs.saves.lock().unwrap().push_back(path);
    click_in_panel(harness, button);
}

/// Opens the simulation log `path` through the File menu's dialog and checks that it plays
/// back exactly the records `simulated`.
fn open_log_and_compare(
    harness: &mut Harness<'static, DiacoApp>,
    dialogs: &ScriptedDialogs,
    path: std::path::PathBuf,
    simulated: &[diaco::sim::Record],
) {
    dialogs.opens.lock().unwrap().push_back(path);
    harness.state_mut().studio.open_simulation_log();
    harness.run_steps(1);
    let studio = &harness.state().studio;
    let sim = studio.robot.simulation.as_ref().unwrap();
    assert!(
        matches!(sim.state, SimState::Loaded(_)),
        "{:?}",
        studio.message
    );
    assert_eq!(sim.records, simulated);
}

/// Scrolls the panel to the button labelled `label` and clicks it.
fn click_in_panel(harness: &mut Harness<'static, DiacoApp>, label: &str) {
    harness.get_by_label(label).scroll_to_me();
    harness.run_steps(1);
    harness.get_by_label(label).click_accesskit();
    harness.run_steps(1);
}

fn playback_s(harness: &Harness<'static, DiacoApp>) -> f64 {
    harness.state().studio.robot.playback.t_s
}

/// A wall clock that moves only when the test says so.
#[derive(Debug, Default)]
struct FakeClock(Mutex<f64>);

impl Clock for FakeClock {
    fn now_s(&self) -> f64 {
        *self.0.lock().unwrap()
    }
}

impl FakeClock {
    /// Puts the fake clock in the Robot tab's playback.
    fn install(harness: &mut Harness<'static, DiacoApp>) -> Arc<Self> {
        let clock = Arc::new(Self::default());
        harness.state_mut().studio.robot.clock = clock.clone();
        clock
    }

    fn pass(&self, seconds: f64) {
        *self.0.lock().unwrap() += seconds;
    }
}

#[test]
fn steering_preset_simulates_in_the_background_and_plays_back() {
    let mut harness = on_default_map();
    simulate_steering(&mut harness, 2.0);
    let robot = &harness.state().studio.robot;
    let sim = robot.simulation.as_ref().unwrap();
    let summary = sim.summary().expect("the run finished");
    assert_eq!(summary.status, Status::Completed);
    assert!(
        (summary.sim_time_s - 2.0).abs() < 0.01,
        "{}",
        summary.sim_time_s
    );
    assert!(sim.records.len() >= 100, "60 Hz for 2 s");
    assert_eq!(sim.channels.len(), sim.records.len());
    assert!(!robot.feedback, "the steering preset measures the raw gait");
    // The next run's wall time is reckoned from the rate this one measured.
    let rate = robot.measured_rate.expect("the run measured its rate");
    let (expected_s, factor) = robot.expected_wall_s().unwrap();
    assert_eq!(factor, rate.real_time_factor);
    assert!(factor > 0.0 && (expected_s - 2.0 / factor).abs() < 1e-9);
    // A walk of another kind is not reckoned from it.
    let mut on_a_map = rate;
    on_a_map.source = diaco::app::robot::walk::WalkSource::Path;
    harness.state_mut().studio.robot.measured_rate = Some(on_a_map);
    assert!(harness.state().studio.robot.expected_wall_s().is_none());
    harness.state_mut().studio.robot.measured_rate = Some(rate);
    harness.run_steps(1);
    assert!(
        harness
            .query_by_label_contains("Simulate takes about")
            .is_some()
    );
    harness.get_by_label("Body yaw (paper Figure 12)");
    harness.get_by_label("Gait diagram: feet on the ground (simulated)");

    // Space plays by the wall clock: 0.3 s later the walk is 0.3 s on, however many frames
    // were drawn in between (one, five, or a hundred at a fast frame rate).
    let clock = FakeClock::install(&mut harness);
    assert_eq!(playback_s(&harness), 0.0);
    harness.key_press(egui::Key::Space);
    harness.run_steps(3);
    assert_eq!(playback_s(&harness), 0.0, "no time passed");
    clock.pass(0.3);
    harness.run_steps(5);
    assert!(
        (playback_s(&harness) - 0.3).abs() < 1e-9,
        "{}",
        playback_s(&harness)
    );
    for _ in 0..100 {
        clock.pass(0.002);
        harness.run_steps(1);
    }
    assert!(
        (playback_s(&harness) - 0.5).abs() < 1e-9,
        "{}",
        playback_s(&harness)
    );
    clock.pass(0.25);
    harness.run_steps(1);
    let played = playback_s(&harness);
    assert!((played - 0.75).abs() < 1e-9, "a slow frame: {played}");
    // Ten times faster.
    harness.state_mut().studio.robot.playback.speed = 10.0;
    clock.pass(0.1);
    harness.run_steps(1);
    assert!((playback_s(&harness) - (played + 1.0)).abs() < 1e-9);
    // At the end it stops, or with Loop starts over.
    clock.pass(1.0);
    harness.run_steps(2);
    let end = harness.state().studio.robot.shown().end_s();
    assert_eq!(playback_s(&harness), end);
    assert!(!harness.state().studio.robot.playback.playing);
    harness.get_by_label("Loop").click();
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    clock.pass(0.25);
    harness.run_steps(1);
    assert!(harness.state().studio.robot.playback.playing);
    let looped = 2.5 % end;
    assert!(
        (playback_s(&harness) - looped).abs() < 1e-9,
        "from the start, looped"
    );
    clock.pass(0.1);
    harness.run_steps(1);
    assert!(harness.state().studio.robot.playback.playing);
    assert!((playback_s(&harness) - (looped + 1.0)).abs() < 1e-9);
    harness.key_press(egui::Key::Space);
    harness.run_steps(1);
    assert!(!harness.state().studio.robot.playback.playing);
}

#[test]
fn scrubbing_changes_the_pose() {
    let mut harness = on_default_map();
    simulate_steering(&mut harness, 1.5);
    harness.key_press(egui::Key::Home);
    harness.run_steps(1);
    let first = harness.state().studio.robot.state().unwrap();
    assert!(first.recorded && first.t_s == 0.0);
    for _ in 0..30 {
        harness.key_press(egui::Key::ArrowRight);
        harness.run_steps(1);
    }
    let later = harness.state().studio.robot.state().unwrap();
    assert!(
        (later.t_s - 0.5).abs() < 1e-6,
        "30 samples at 60 Hz: {}",
        later.t_s
    );
    assert_ne!(later.joints, first.joints, "the legs moved");
    assert_ne!(later.body_m, first.body_m, "the body moved");
    harness.key_press(egui::Key::End);
    harness.run_steps(1);
    let last = harness.state().studio.robot.state().unwrap();
    assert_eq!(last.t_s, harness.state().studio.robot.shown().end_s());
    harness.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::ArrowLeft);
    harness.run_steps(1);
    assert!((playback_s(&harness) - (last.t_s - 1.0)).abs() < 1e-9);
}

#[test]
fn the_3d_view_opens_close_on_a_robot_turning_on_the_spot_and_over_a_whole_map() {
    let mut harness = on_default_map();
    open_robot_tab(&mut harness);
    harness.get_by_label("Steering (paper 5.2)").click();
    harness.run_steps(1);
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.camera.is_some()
    });
    let close = harness.state().studio.robot.camera.unwrap();
    let body = harness.state().studio.robot.state().unwrap().body_m;
    let to_body = (close.target_m[0] - body[0]).hypot(close.target_m[1] - body[1]);
    assert!(to_body < 1e-6 && close.distance_m < 2.5, "{close:?}");
    // F follows the robot and F again lets it go.
    harness.key_press(egui::Key::F);
    harness.run_steps(1);
    assert!(harness.state().studio.robot.camera.unwrap().follow);
    harness.key_press(egui::Key::F);
    harness.run_steps(1);
    assert!(!harness.state().studio.robot.camera.unwrap().follow);

    // The avoidance walk opens over the whole 20 m map.
    harness.get_by_label("Avoidance (paper 5.3)").click();
    harness.run_steps(1);
    run_until(&mut harness, "the avoidance gait", |app| {
        app.studio
            .robot
            .current_gait()
            .is_some_and(|g| g.map.is_some())
            && app.studio.robot.camera.is_some()
    });
    let overview = harness.state().studio.robot.camera.unwrap();
    let map = harness.state().studio.doc.map().clone();
    let side_m = map.width() as f64 * map.cell_size_m();
    assert!(
        (overview.target_m[0] - side_m / 2.0).abs() < 1e-6 && overview.distance_m > side_m,
        "{overview:?}"
    );
}

#[test]
fn a_walk_on_a_map_longer_than_20_m_opens_following_the_robot() {
    // The small map stretched to 21 cells of a metre: just over the threshold.
    let mut map = GridMap::new("long", 21, 8).unwrap();
    for row in 1..6 {
        map.set_blocked(diaco::map::Cell::new(10, row), true);
    }
    assert!(map.width() as f64 * map.cell_size_m() > FOLLOW_MAPS_LONGER_THAN_M);
    let mut harness = harness(map, ScriptedDialogs::default());
    harness.state_mut().studio.planner.algorithm = Algorithm::Astar;
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    open_robot_tab(&mut harness);
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.camera.is_some()
    });
    assert!(harness.state().studio.robot.camera.unwrap().follow);
    // F lets the robot go, and F again follows it.
    harness.key_press(egui::Key::F);
    harness.run_steps(1);
    assert!(!harness.state().studio.robot.camera.unwrap().follow);
    harness.key_press(egui::Key::F);
    harness.run_steps(1);
    assert!(harness.state().studio.robot.camera.unwrap().follow);
}

#[test]
fn cancel_stops_a_running_simulation() {
    let mut harness = on_default_map();
    open_robot_tab(&mut harness);
    harness.get_by_label("Steering (paper 5.2)").click();
    harness.run_steps(1);
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.current_gait().is_some()
    });
    harness.get_by_label("Simulate").click();
    harness.run_steps(1);
    run_until(&mut harness, "the first records", |app| {
        app.studio
            .robot
            .simulation
            .as_ref()
            .is_some_and(|s| !s.records.is_empty())
    });
    harness.get_by_label("Cancel").click();
    harness.run_steps(1);
    run_until(&mut harness, "the cancel", |app| {
        !app.studio.robot.simulating()
    });
    let sim = harness.state().studio.robot.simulation.as_ref().unwrap();
    let summary = sim.summary().unwrap();
    assert_eq!(summary.status, Status::Stopped);
    assert!(summary.sim_time_s < 20.0);
    assert!(!sim.records.is_empty(), "what was recorded stays");
}

#[test]
fn a_gait_out_of_reach_is_refused_before_simulating() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    harness.state_mut().studio.planner.algorithm = Algorithm::Astar;
    harness.get_by_label("Run").click();
    harness.run_steps(1);
    open_robot_tab(&mut harness);
    harness.state_mut().studio.robot.params.stride_m = 2.0;
    harness.run_steps(1);
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.gait_problem().is_some()
    });
    let problem = harness
        .state()
        .studio
        .robot
        .gait_problem()
        .unwrap()
        .to_owned();
    assert!(problem.contains("stride_m"), "{problem}");
    harness.state_mut().studio.simulate_walk();
    harness.run_steps(1);
    let studio = &harness.state().studio;
    assert!(studio.robot.simulation.is_none(), "nothing was simulated");
    let message = studio.message.as_ref().unwrap();
    assert!(
        message.is_error && message.text.contains("Cannot simulate"),
        "{}",
        message.text
    );
}

#[test]
fn the_planned_path_is_walked_on_its_map() {
    let mut harness = with_a_planned_walk();
    let gait = harness.state().studio.robot.current_gait().unwrap().clone();
    assert!(gait.plan.route().len() >= 2 && gait.map.is_some());
    // Before simulating, the playback shows the plan.
    harness.key_press(egui::Key::End);
    harness.run_steps(1);
    let end = harness.state().studio.robot.state().unwrap();
    assert!(!end.recorded);
    let [goal_x, goal_y] = small_map().centre_m(small_map().goal());
    assert!((end.body_m[0] - goal_x).abs() < 1e-6 && (end.body_m[1] - goal_y).abs() < 1e-6);
    simulate(&mut harness, 1.0);
    let sim = harness.state().studio.robot.simulation.as_ref().unwrap();
    let [start_x, start_y] = small_map().centre_m(small_map().start());
    let com = sim.records[0].com_m;
    assert!((com[0] - start_x).hypot(com[1] - start_y) < 0.1, "{com:?}");
    assert!(
        sim.config.feedback,
        "a path walk is steered back onto its path"
    );
    // Another planner setting is another path: the simulation is marked stale.
    harness.state_mut().studio.robot.params.shortcut = true;
    harness.run_steps(2);
    assert!(harness.state().studio.robot.simulation_is_stale());
}

#[test]
fn the_avoidance_preset_plans_diacos_path_in_one_click() {
    let mut harness = on_default_map();
    open_robot_tab(&mut harness);
    harness.get_by_label("Avoidance (paper 5.3)").click();
    harness.run_steps(1);
    assert!(
        harness.state().studio.planner.session.is_some(),
        "DIACO runs"
    );
    run_until(&mut harness, "the DIACO run", |app| {
        app.studio
            .planner
            .session
            .as_ref()
            .is_some_and(|s| s.result.is_some())
    });
    run_until(&mut harness, "the gait check", |app| {
        app.studio.robot.current_gait().is_some()
    });
    let gait = harness.state().studio.robot.current_gait().unwrap().clone();
    // The same walk as `diaco simulate --preset avoidance` (docs/gait.md: 1560 s, 26 cycles).
    assert_eq!(gait.plan.duration_s(), 1560.0);
    assert_eq!(gait.plan.steering_cycles(), 26);
    assert_eq!(gait.provenance.preset.as_deref(), Some("avoidance"));
}

#[test]
fn exports_write_files_through_the_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(diaco::map::default_map().unwrap(), dialogs.clone());
    simulate_steering(&mut harness, 1.0);
    let files = [
        ("Gait CSV", "gait.csv"),
        ("Gait JSON", "gait.json"),
        ("Simulation CSV", "sim.csv"),
        ("Simulation JSON", "sim.json"),
        ("Robot URDF", "robot.urdf"),
    ];
    for (button, name) in files {
        export_to(&mut harness, &dialogs, button, dir.path().join(name));
        let message = harness.state().studio.message.clone();
        assert!(
            dir.path().join(name).exists(),
            "{button} wrote {name}: {message:?}"
        );
    }
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    assert_eq!(
        read("gait.csv").lines().next().unwrap(),
        diaco::export::gait::csv_header()
    );
    let gait: serde_json::Value = serde_json::from_str(&read("gait.json")).unwrap();
    assert_eq!(gait["format"], "diaco-gait");
    assert_eq!(gait["source"]["preset"], "steering");
    let sim: serde_json::Value = serde_json::from_str(&read("sim.json")).unwrap();
    assert_eq!(sim["format"], "diaco-sim");
    assert_eq!(sim["status"], "completed");
    assert!(read("robot.urdf").contains("<robot"));
    let records = diaco::export::sim::read_sim_csv(
        &dir.path().join("sim.csv"),
        &diaco::map::frame::Frame::IDENTITY,
        &diaco::robot::Robot::builtin().unwrap(),
    )
    .unwrap();
    let simulated = simulated_records(&harness);
    assert_eq!(records, simulated, "the CSV holds every record exactly");

    // The walk as MCAP, written on a worker thread: one message per record on /joint_states.
    dialogs
        .saves
        .lock()
        .unwrap()
        .push_back(dir.path().join("walk.mcap"));
    click_in_panel(&mut harness, "Walk as MCAP");
    run_until(&mut harness, "the MCAP export", |app| {
        app.studio.robot.recording_export.is_none()
    });
    let message = harness.state().studio.message.clone().unwrap();
    assert!(!message.is_error, "{message:?}");
    let bytes = std::fs::read(dir.path().join("walk.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let stats = summary.stats.unwrap();
    let joints = summary
        .channels
        .values()
        .find(|c| c.topic == "/joint_states")
        .unwrap();
    assert_eq!(
        stats.channel_message_counts[&joints.id],
        simulated.len() as u64
    );
    // The steering experiment walks on flat ground: no map, no plan.
    assert!(summary.channels.values().all(|c| c.topic != "/map"));

    // The log opens again for playback.
    open_log_and_compare(
        &mut harness,
        &dialogs,
        dir.path().join("sim.csv"),
        &simulated,
    );
    // A log has no summary to export.
    dialogs
        .saves
        .lock()
        .unwrap()
        .push_back(dir.path().join("again.json"));
    click_in_panel(&mut harness, "Simulation JSON");
    assert!(!dir.path().join("again.json").exists());
    assert!(harness.state().studio.message.as_ref().unwrap().is_error);
}

#[test]
fn the_3d_view_exports_a_frame_and_the_walk_as_pngs() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness_of(diaco::map::default_map().unwrap(), dialogs.clone(), true);
    simulate_steering(&mut harness, 1.0);
    harness.state_mut().studio.robot_seek(0.5);
    harness.run_steps(2);
    let view = harness.get_by_label("3D view").rect();
    assert!(view.width() > 100.0 && view.height() > 100.0, "{view:?}");
    let before = harness.state().studio.robot.camera.unwrap();
    harness.drag_at(view.center());
    harness.hover_at(view.center() + egui::vec2(60.0, 0.0));
    harness.event(egui::Event::PointerButton {
        pos: view.center() + egui::vec2(60.0, 0.0),
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run_steps(2);
    let after = harness.state().studio.robot.camera.unwrap();
    assert!(
        after.azimuth_deg != before.azimuth_deg,
        "a drag orbits the camera"
    );

    let wait_for_export = |harness: &mut Harness<'static, DiacoApp>| {
        run_until(harness, "the export", |app| {
            app.studio.robot.frame_export.is_none()
        });
        let message = harness.state().studio.message.clone().unwrap();
        assert!(!message.is_error, "{}", message.text);
    };
    dialogs
        .saves
        .lock()
        .unwrap()
        .push_back(dir.path().join("frame.png"));
    click_in_panel(&mut harness, "3D view PNG");
    wait_for_export(&mut harness);
    let frame = image::open(dir.path().join("frame.png"))
        .unwrap()
        .to_rgba8();
    assert_eq!(frame.dimensions(), (1280, 720));
    let first = *frame.get_pixel(0, 0);
    assert!(
        frame.pixels().any(|p| *p != first),
        "the frame is not blank"
    );

    dialogs
        .saves
        .lock()
        .unwrap()
        .push_back(dir.path().join("walk.png"));
    click_in_panel(&mut harness, "Walk as PNG frames");
    wait_for_export(&mut harness);
    let end_s = harness.state().studio.robot.shown().end_s();
    let frames = diaco::app::robot::frame_export::sequence_times_s(end_s).len();
    assert_eq!(frames, 3, "0, 0.5 and 1 s of the 1 s walk");
    for k in 0..frames {
        assert!(
            dir.path().join(format!("walk_{k:05}.png")).exists(),
            "frame {k}"
        );
    }
    assert!(!dir.path().join(format!("walk_{frames:05}.png")).exists());
}

#[test]
fn snapshot_of_the_robot_tab() {
    let mut harness = harness_of(
        diaco::map::default_map().unwrap(),
        ScriptedDialogs::default(),
        true,
    );
    simulate_steering(&mut harness, 2.0);
    harness.state_mut().studio.robot_seek(1.0);
    // The expected wall time depends on the machine: left out, so pictures compare.
    harness.state_mut().studio.robot.measured_rate = None;
    harness.run_steps(3);
    harness.snapshot("robot_tab");
}

#[test]
fn tabs_switch_by_keyboard() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    for (key, tab) in [
        (egui::Key::Num3, Tab::Robot),
        (egui::Key::Num2, Tab::Compare),
        (egui::Key::Num1, Tab::Editor),
    ] {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, key);
        harness.run_steps(1);
        assert_eq!(harness.state().tab, tab);
    }
    // Without a path the Robot tab says how to get one.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Num3);
    harness.run_steps(2);
    let problem = harness
        .state()
        .studio
        .robot
        .gait_problem()
        .unwrap()
        .to_owned();
    assert!(problem.starts_with("No path yet"), "{problem}");
}

#[test]
fn gait_parameter_edits_undo_and_redo() {
    let mut harness = harness(small_map(), ScriptedDialogs::default());
    open_robot_tab(&mut harness);
    harness.state_mut().studio.robot.params.stride_m = 0.2;
    harness.run_steps(1);
    harness.get_by_label("Steering (paper 5.2)").click();
    harness.run_steps(2);
    let map = harness.state().studio.doc.map().clone();
    let undo = |harness: &mut Harness<'static, DiacoApp>, shift: bool| {
        let modifiers = if shift {
            egui::Modifiers::COMMAND | egui::Modifiers::SHIFT
        } else {
            egui::Modifiers::COMMAND
        };
        harness.key_press_modifiers(modifiers, egui::Key::Z);
        harness.run_steps(1);
        harness.state().studio.robot.params
    };
    assert_eq!(
        undo(&mut harness, false).stride_m,
        0.2,
        "the preset is undone"
    );
    assert_eq!(undo(&mut harness, false).stride_m, 0.25, "then the stride");
    assert!(!harness.state().studio.robot.can_undo_params());
    assert_eq!(undo(&mut harness, true).stride_m, 0.2, "redo");
    assert_eq!(
        undo(&mut harness, true),
        diaco::gait::preset::Preset::Steering.params()
    );
    assert_eq!(
        harness.state().studio.doc.map(),
        &map,
        "Ctrl+Z in the Robot tab leaves the map alone"
    );
}

#[test]
fn a_log_opens_from_the_path_typed_in_the_file_menu() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("walk.csv");
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(diaco::map::default_map().unwrap(), dialogs.clone());
    simulate_steering(&mut harness, 0.5);
    dialogs.saves.lock().unwrap().push_back(log.clone());
    click_in_panel(&mut harness, "Simulation CSV");
    harness.state_mut().studio.discard_simulation();
    harness.state_mut().tab = Tab::Editor;
    harness.run_steps(1);
    // Where no dialog opens: type the path into File > Path and open it from there.
    harness.get_by_label("File").click();
    harness.run_steps(2);
    harness.get_by_label("Path").click();
    harness.run_steps(1);
    harness
        .get_by_label("Path")
        .type_text(&log.display().to_string());
    harness.run_steps(1);
    harness.get_by_label("Open simulation log at Path").click();
    harness.run_steps(2);
    let app = harness.state();
    assert_eq!(app.tab, Tab::Robot, "the log is shown in the Robot tab");
    let sim = app
        .studio
        .robot
        .simulation
        .as_ref()
        .expect("the log opened");
    assert!(matches!(sim.state, SimState::Loaded(_)));
    assert_eq!(sim.records.len(), 31, "0.5 s at 60 Hz");
}

#[test]
fn a_new_map_clears_the_walk_of_the_old_one_and_keeps_the_steering_experiment() {
    let mut harness = with_a_planned_walk();
    simulate(&mut harness, 1.0);
    harness.state_mut().studio.robot_seek(0.6);
    harness.run_steps(1);
    assert!(playback_s(&harness) > 0.5);
    let other = || MapDocument::new(GridMap::new("other", 12, 9).unwrap());
    harness.state_mut().studio.replace_document(other());
    harness.run_steps(2);
    let robot = &harness.state().studio.robot;
    assert!(
        robot.simulation.is_none() && robot.shown().simulation.is_none(),
        "the old map's walk is no longer shown"
    );
    assert_eq!(playback_s(&harness), 0.0, "the time field starts over");
    // The steering experiment walks on flat ground: a new map leaves it be.
    simulate_steering(&mut harness, 1.0);
    harness.state_mut().studio.replace_document(other());
    harness.run_steps(2);
    assert!(harness.state().studio.robot.simulation.is_some());
}

/// Picks `title` in the Robot tab's robot picker.
fn pick_robot(harness: &mut Harness<'static, DiacoApp>, title: &str) {
    harness
        .get_by_role_and_label(egui::accesskit::Role::ComboBox, "Robot")
        .click();
    harness.run_steps(2);
    harness.get_by_label(title).click();
    harness.run_steps(2);
}

#[test]
fn the_robot_picker_walks_a_go1_and_exports_its_own_joint_names() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = ScriptedDialogs::default();
    let mut harness = harness(diaco::map::default_map().unwrap(), dialogs.clone());
    open_robot_tab(&mut harness);
    pick_robot(&mut harness, "Unitree Go1");
    let robot = harness.state().studio.robot.robot.as_ref().unwrap();
    assert_eq!(robot.title(), "Unitree Go1");
    simulate_steering(&mut harness, 2.5);
    let studio = &harness.state().studio;
    let gait = studio.robot.current_gait().unwrap();
    assert_eq!(gait.plan.robot().title(), "Unitree Go1");
    // Planned as `diaco gait --robot go1` plans it: the stride and step scaled to its legs.
    let scaled = diaco::gait::GaitParams::default().scaled_for(gait.plan.robot());
    assert_eq!(gait.plan.params(), &scaled);
    assert!(gait.plan.params().step_height_m < diaco::gait::GaitParams::default().step_height_m);
    let sim = studio.robot.simulation.as_ref().unwrap();
    let summary = sim.summary().expect("the run finished");
    assert_eq!(summary.status, Status::Completed);
    // The Go1 stands at its own height, not ours (0.45 m).
    let first = sim.records.first().unwrap();
    let height_m = gait.plan.robot().nominal_height_m;
    assert!(
        (first.body_m[2] - height_m).abs() < 0.02,
        "{:?}",
        first.body_m
    );
    // The first frame shows the Go1 standing on its four feet, as it does.
    assert_eq!(first.foot_contact, [true; 4]);
    // The joint-angle plot names the Go1's own joints (right front hip flexion by default),
    // and lists them, not ours.
    let joint = harness.get_by_role_and_label(egui::accesskit::Role::ComboBox, "joint");
    assert_eq!(joint.value().as_deref(), Some("FR_thigh_joint"));
    joint.click();
    harness.run_steps(2);
    for name in ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"] {
        assert!(
            harness.query_by_label(name).is_some(),
            "{name} is not listed"
        );
    }
    assert!(harness.query_by_label("hip_pitch").is_none());
    harness.key_press(egui::Key::Escape);
    harness.run_steps(2);

    for (button, name) in [("Gait CSV", "gait.csv"), ("Simulation CSV", "sim.csv")] {
        export_to(&mut harness, &dialogs, button, dir.path().join(name));
    }
    let header = |name: &str| {
        std::fs::read_to_string(dir.path().join(name))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_owned()
    };
    assert!(header("gait.csv").contains(",FL_calf_joint,"));
    assert!(!header("gait.csv").contains("LF_knee"));
    assert!(header("sim.csv").contains(",FL_calf_joint_target_rad,"));
    // The Go1's log, read by its joint names, holds every record and opens for playback.
    let simulated = simulated_records(&harness);
    open_log_and_compare(
        &mut harness,
        &dialogs,
        dir.path().join("sim.csv"),
        &simulated,
    );

    // Back to ours: its own model and names again, and the Go1's walk is gone.
    pick_robot(&mut harness, "Our robot (default)");
    let robot = &harness.state().studio.robot;
    assert!(robot.robot.as_ref().unwrap().imported.is_none());
    assert!(robot.simulation.is_none());
}

/// The text of the status line now.
fn status_line(harness: &Harness<'static, DiacoApp>) -> (String, bool) {
    let message = harness.state().studio.current_message().unwrap();
    (message.text.clone(), message.is_error)
}

#[test]
fn the_robot_picker_reads_a_urdf_file_with_the_config_beside_it_and_refuses_bad_ones() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = diaco::robot::ShippedRobot::find("go1").unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let good = write("my_go1.urdf", shipped.urdf);
    write("my_go1.toml", shipped.config);
    let bad = write("broken.urdf", "<robot name=\"x\"><link name=");
    write("broken.toml", shipped.config);
    let lonely = write("lonely.urdf", shipped.urdf);
    let dialogs = ScriptedDialogs::default();
    dialogs
        .opens
        .lock()
        .unwrap()
        .extend([good.clone(), bad, lonely]);
    let mut harness = harness(diaco::map::default_map().unwrap(), dialogs);
    open_robot_tab(&mut harness);

    // "URDF file…" asks the dialog, reads the URDF and my_go1.toml beside it, and walks it.
    pick_robot(&mut harness, "URDF file…");
    let robot = &harness.state().studio.robot;
    assert!(
        matches!(robot.choice, RobotChoice::UrdfFile(_)),
        "{:?}",
        robot.choice
    );
    assert_eq!(robot.robot.as_ref().unwrap().title(), "Unitree Go1");
    assert_eq!(robot.urdf_file.as_deref(), Some(good.as_path()));
    let (text, is_error) = status_line(&harness);
    assert!(!is_error && text.contains("my_go1.urdf"), "{text}");
    // The picker shows the robot read.
    let picker = harness.get_by_role_and_label(egui::accesskit::Role::ComboBox, "Robot");
    assert_eq!(picker.value().as_deref(), Some("Unitree Go1"));
    let read_from = format!("Read from {}", good.display());
    assert!(harness.query_by_label(&read_from).is_some(), "{read_from}");
    let first = harness.state().studio.robot.choice;

    // A broken URDF: the status line names the file, and the robot stays the one before.
    pick_robot(&mut harness, "URDF file…");
    let (text, is_error) = status_line(&harness);
    assert!(is_error && text.contains("broken.urdf"), "{text}");
    let robot = &harness.state().studio.robot;
    assert_eq!(robot.choice, first);
    assert_eq!(robot.robot.as_ref().unwrap().title(), "Unitree Go1");
    assert_eq!(robot.urdf_file.as_deref(), Some(good.as_path()));

    // A URDF without its config: the status line names the config it looked for.
    pick_robot(&mut harness, "URDF file…");
    let (text, is_error) = status_line(&harness);
    assert!(is_error && text.contains("lonely.toml"), "{text}");
    assert_eq!(harness.state().studio.robot.choice, first);

    // No file chosen (the dialog cancelled): nothing changes.
    pick_robot(&mut harness, "URDF file…");
    assert_eq!(harness.state().studio.robot.choice, first);
}
