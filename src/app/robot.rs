//! The Robot tab's state and actions, without drawing: the gait parameters for the current path
//! (or the paper's steering experiment), a background check that plans the gait and solves
//! every sample's IK before anything is simulated, the background simulation, the playback
//! clock every plot (and the 3D view) follows, and the exports.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver};

use serde_json::json;

use super::channels::Channels;
use super::dialogs::DialogPurpose;
use super::robot_scene::FrameExport;
use super::simulation::Simulation;
use super::studio::Studio;
use crate::export::gait::{write_gait_csv, write_gait_json};
use crate::export::path::PathProvenance;
use crate::export::sim::{read_sim_csv, write_sim_csv, write_sim_json};
use crate::fsutil::write_atomic;
use crate::gait::preset::{self, Preset, STEERING_TURN_DEG};
use crate::gait::{GaitParams, GaitPlan, GaitSample, plan_along_path};
use crate::map::{Cell, FileError, GridMap};
use crate::render::camera::Camera;
use crate::render::scene3d::Scene3d;
use crate::robot::urdf::to_urdf;
use crate::robot::{Joint, JointAngles, Leg, Robot};
use crate::sim::SimConfig;

/// The slowest and fastest playback, times real time.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=50.0;

/// What the robot walks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WalkSource {
    /// The current path of the planner (the A* path or the best path of the ACO/DIACO run).
    #[default]
    Path,
    /// The paper's steering experiment (§5.2): turning in place on flat ground.
    Steering,
}

/// The path a gait walks and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkPath {
    /// The grid path.
    pub cells: Vec<Cell>,
    /// The planner that found it.
    pub provenance: PathProvenance,
    /// Which map (see [`RobotState::map_generation`]) and which edit of it.
    pub map_version: (u64, u64),
}

/// Everything a gait depends on; a gait is planned again whenever this changes.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitRequest {
    /// What is walked.
    pub source: WalkSource,
    /// The gait parameters.
    pub params: GaitParams,
    /// The total turn of the steering experiment, degrees.
    pub turn_deg: f64,
    /// The path, for [`WalkSource::Path`].
    pub path: Option<WalkPath>,
}

/// A gait that passed the check: planned, and every sample of its timeline within reach and
/// within the joint limits.
#[derive(Debug)]
pub struct PlannedGait {
    /// What it was planned for.
    pub request: GaitRequest,
    /// The plan.
    pub plan: GaitPlan,
    /// The plan sampled at its rate.
    pub timeline: Vec<GaitSample>,
    /// The timeline as plot columns.
    pub channels: Channels,
    /// The map it walks on (`None`: flat ground).
    pub map: Option<GridMap>,
    /// Where it came from, for the files it is exported to.
    pub source: serde_json::Value,
}

/// Plans `request` for `robot` (a path on `map`): the work of the gait check.
pub fn plan_gait(
    robot: &Robot,
    request: GaitRequest,
    map: Option<GridMap>,
) -> Result<PlannedGait, String> {
    let params = request.params;
    let (plan, map, source) = match (&request.source, &request.path, map) {
        (WalkSource::Steering, _, _) => {
            let plan = preset::steering(robot, &params, request.turn_deg.to_radians())
                .map_err(|e| e.to_string())?;
            let source = json!({ "preset": "steering", "turn_deg": request.turn_deg, "app": "DIACO Studio" });
            (plan, None, source)
        }
        (WalkSource::Path, Some(path), Some(map)) => {
            let plan =
                plan_along_path(robot, &params, &map, &path.cells).map_err(|e| e.to_string())?;
            let preset = (params == Preset::Avoidance.params()).then_some(Preset::Avoidance.name());
            let source = json!({
                "preset": preset,
                "map": map.name(),
                "algorithm": path.provenance.algorithm,
                "seed": path.provenance.seed,
                "planner_parameters": path.provenance.parameters,
                "app": "DIACO Studio",
            });
            (plan, Some(map), source)
        }
        (WalkSource::Path, _, _) => return Err("no path to walk".to_owned()),
    };
    let timeline = plan.timeline().map_err(|e| e.to_string())?;
    Ok(PlannedGait {
        channels: Channels::from_plan(&timeline),
        request,
        plan,
        timeline,
        map,
        source,
    })
}

/// A finished gait check: the request and what came of it.
#[derive(Debug)]
pub struct GaitCheck {
    /// What was checked.
    pub request: GaitRequest,
    /// The gait, or why it cannot be walked.
    pub outcome: Result<Arc<PlannedGait>, String>,
}

/// A gait check on a worker thread.
#[derive(Debug)]
struct RunningCheck {
    request: GaitRequest,
    receiver: Receiver<Result<PlannedGait, String>>,
}

/// The wall clock the playback follows.
pub trait Clock: std::fmt::Debug + Send + Sync {
    /// Seconds since an origin of the clock's own; never decreases.
    fn now_s(&self) -> f64;
}

/// The machine's monotonic clock, counted from when it was made.
#[derive(Debug, Clone, Copy)]
pub struct SystemClock {
    origin: std::time::Instant,
}

impl Default for SystemClock {
    fn default() -> Self {
        Self {
            origin: std::time::Instant::now(),
        }
    }
}

impl Clock for SystemClock {
    fn now_s(&self) -> f64 {
        self.origin.elapsed().as_secs_f64()
    }
}

/// The playback clock of the Robot tab: while playing it moves by the wall-clock time between
/// two ticks times the speed, however many frames were drawn between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    /// The time shown, seconds.
    pub t_s: f64,
    /// Whether the clock runs.
    pub playing: bool,
    /// Times real time, within [`SPEED_RANGE`].
    pub speed: f64,
    /// Whether playback starts over at the end.
    pub looping: bool,
    /// The wall clock at the last tick while playing (`None`: the next tick starts counting).
    last_tick_s: Option<f64>,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            t_s: 0.0,
            playing: false,
            speed: 1.0,
            looping: false,
            last_tick_s: None,
        }
    }
}

impl Playback {
    /// Starts playing at the wall-clock time `now_s` (seconds of a [`Clock`]).
    pub fn play(&mut self, now_s: f64) {
        self.playing = true;
        self.last_tick_s = Some(now_s);
    }

    /// Moves the clock on to the wall-clock time `now_s` on a walk that lasts `end_s`: by the
    /// time since the last tick (or since [`Playback::play`]) times the speed. A clock set
    /// playing without `play` starts counting at its first tick.
    pub fn tick(&mut self, now_s: f64, end_s: f64) {
        if !self.playing {
            self.last_tick_s = None;
            return;
        }
        let elapsed_s = self.last_tick_s.map_or(0.0, |last| (now_s - last).max(0.0));
        self.last_tick_s = Some(now_s);
        self.t_s += elapsed_s * self.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
        if self.t_s >= end_s {
            if self.looping && end_s > 0.0 {
                self.t_s %= end_s;
            } else {
                self.t_s = end_s;
                self.playing = false;
            }
        }
    }
}

/// The robot at the playback time: what the 3D view draws and the status line reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotFrame {
    /// The time, seconds.
    pub t_s: f64,
    /// Body origin in world metres.
    pub body_m: [f64; 3],
    /// Body roll, radians (0 for a plan).
    pub roll_rad: f64,
    /// Body pitch, radians (0 for a plan).
    pub pitch_rad: f64,
    /// Body heading, radians.
    pub yaw_rad: f64,
    /// Joint angles: measured in a simulation, the targets in a plan.
    pub joints: [JointAngles; 4],
    /// Whether each foot is on the ground.
    pub contact: [bool; 4],
    /// Whole-robot CoM (a plan gives the body origin), world metres.
    pub com_m: [f64; 3],
    /// Whether this comes from a simulation (else from the plan).
    pub simulated: bool,
}

/// The walk the Robot tab shows: the simulation if there is one (with the gait it walked),
/// else the checked gait.
#[derive(Debug, Clone, Copy)]
pub struct ShownWalk<'a> {
    /// The gait (planned channels, route, map).
    pub gait: Option<&'a PlannedGait>,
    /// The simulation (recorded channels).
    pub simulation: Option<&'a Simulation>,
}

impl ShownWalk<'_> {
    /// The channels the playback steps through: recorded if simulated, else planned.
    pub fn channels(&self) -> Option<&Channels> {
        match (self.simulation, self.gait) {
            (Some(sim), _) if !sim.channels.is_empty() => Some(&sim.channels),
            (Some(_), _) => None,
            (None, Some(gait)) => Some(&gait.channels),
            (None, None) => None,
        }
    }

    /// How long the shown walk lasts (so far), seconds.
    pub fn end_s(&self) -> f64 {
        self.channels().map_or(0.0, Channels::end_s)
    }
}

/// The real-time factor a simulation run measured, with what it walked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredRate {
    /// What was walked (a path on a map, or the steering experiment on flat ground).
    pub source: WalkSource,
    /// Whether the foot springs were simulated.
    pub foot_spring: bool,
    /// Simulated over wall-clock seconds.
    pub real_time_factor: f64,
}

/// The most gait-parameter edits that can be undone.
const MAX_UNDO: usize = 100;

/// The undo history of the gait parameters.
#[derive(Debug, Default)]
struct ParamHistory {
    /// The parameters of the last undo step.
    committed: Option<GaitParams>,
    undo: Vec<GaitParams>,
    redo: Vec<GaitParams>,
}

/// Everything the Robot tab holds.
#[derive(Debug)]
pub struct RobotState {
    /// The robot model (the built-in one), or why it is unusable.
    pub robot: Result<Robot, String>,
    /// What is walked.
    pub source: WalkSource,
    /// The gait parameters.
    pub params: GaitParams,
    /// The steering experiment's total turn, degrees.
    pub turn_deg: f64,
    /// Simulate at most this long, seconds (0: the whole plan).
    pub horizon_s: f64,
    /// Whether heading and position feedback re-aims the walk (see docs/simulation.md).
    pub feedback: bool,
    /// Whether the paper's spring-damper before each foot is simulated.
    pub foot_spring: bool,
    /// The last finished gait check.
    pub gait: Option<GaitCheck>,
    /// The gait the panel asks for, or why there is none (no path yet).
    pub wanted: Result<GaitRequest, String>,
    /// The current simulation (or loaded log).
    pub simulation: Option<Simulation>,
    /// The real-time factor the latest simulation run of this session measured: what the
    /// panel's expected wall time of the next run of the same kind is reckoned from.
    pub measured_rate: Option<MeasuredRate>,
    /// The playback clock.
    pub playback: Playback,
    /// The wall clock the playback follows (the system's; tests put in their own).
    pub clock: Arc<dyn Clock>,
    /// The joint the joint-angle plot shows.
    pub joint: (Leg, Joint),
    /// Bumped whenever the map is replaced, so a path on another map is another path.
    pub map_generation: u64,
    /// Bumped whenever the shown walk changes (plot caches key on it).
    pub walk_revision: u64,
    /// The 3D view's camera (placed over the whole scene when a walk first shows).
    pub camera: Option<Camera>,
    /// A PNG export of the 3D view running in the background.
    pub frame_export: Option<FrameExport>,
    /// The 3D scene of the shown walk, for the `walk_revision` it was built for.
    pub(super) scene: Option<(u64, Scene3d)>,
    check: Option<RunningCheck>,
    history: ParamHistory,
}

impl Default for RobotState {
    fn default() -> Self {
        let robot =
            Robot::builtin().map_err(|e| format!("the built-in robot model is invalid: {e}"));
        let foot_spring = robot.as_ref().is_ok_and(|r| r.foot_spring.enabled);
        Self {
            robot,
            source: WalkSource::Path,
            params: GaitParams::default(),
            turn_deg: STEERING_TURN_DEG,
            horizon_s: 0.0,
            feedback: true,
            foot_spring,
            gait: None,
            wanted: Err(NO_PATH.to_owned()),
            simulation: None,
            measured_rate: None,
            playback: Playback::default(),
            clock: Arc::new(SystemClock::default()),
            joint: (Leg::RF, Joint::HipPitch),
            map_generation: 0,
            walk_revision: 0,
            camera: None,
            frame_export: None,
            scene: None,
            check: None,
            history: ParamHistory::default(),
        }
    }
}

/// What the Robot tab says before there is a path.
const NO_PATH: &str = "No path yet: plan one in the Editor tab (Run), press Avoidance preset to plan DIACO's, or walk the steering experiment";

impl RobotState {
    /// The gait checked for the current request, if it passed.
    pub fn current_gait(&self) -> Option<&Arc<PlannedGait>> {
        let check = self.gait.as_ref()?;
        let wanted = self.wanted.as_ref().ok()?;
        (&check.request == wanted)
            .then_some(check.outcome.as_ref().ok())
            .flatten()
    }

    /// Why the current request cannot be walked, if the check said so (or there is no path).
    pub fn gait_problem(&self) -> Option<&str> {
        let wanted = match &self.wanted {
            Ok(wanted) => wanted,
            Err(message) => return Some(message),
        };
        let check = self.gait.as_ref().filter(|c| &c.request == wanted)?;
        check.outcome.as_ref().err().map(String::as_str)
    }

    /// Whether the gait is being checked.
    pub fn checking(&self) -> bool {
        self.check.is_some()
    }

    /// Whether a simulation is running.
    pub fn simulating(&self) -> bool {
        self.simulation.as_ref().is_some_and(Simulation::is_running)
    }

    /// Whether the simulation walked other parameters or another path than the panel's.
    pub fn simulation_is_stale(&self) -> bool {
        let Some(sim) = &self.simulation else {
            return false;
        };
        let walked = sim.gait.as_ref().map(|g| &g.request);
        walked != self.wanted.as_ref().ok()
    }

    /// The walk on screen.
    pub fn shown(&self) -> ShownWalk<'_> {
        match &self.simulation {
            Some(sim) => ShownWalk {
                gait: sim.gait.as_deref(),
                simulation: Some(sim),
            },
            None => ShownWalk {
                gait: self.current_gait().map(Arc::as_ref),
                simulation: None,
            },
        }
    }

    /// The robot at the playback time.
    pub fn frame(&self) -> Option<RobotFrame> {
        self.frame_at(self.playback.t_s)
    }

    /// The robot at `t_s` of the shown walk: the last record (or planned sample) at or before
    /// it. For a PNG sequence, step `t_s` through `self.shown().channels()`' times.
    pub fn frame_at(&self, t_s: f64) -> Option<RobotFrame> {
        let shown = self.shown();
        if let Some(sim) = shown.simulation {
            let record = sim.records.get(sim.channels.index_at(t_s))?;
            return Some(RobotFrame {
                t_s: record.t_s,
                body_m: record.body_m,
                roll_rad: record.roll_rad,
                pitch_rad: record.pitch_rad,
                yaw_rad: record.yaw_rad,
                joints: record.measured,
                contact: record.foot_contact,
                com_m: record.com_m,
                simulated: true,
            });
        }
        let gait = shown.gait?;
        let sample = gait.timeline.get(gait.channels.index_at(t_s))?;
        let body = sample.body;
        Some(RobotFrame {
            t_s: sample.t_s,
            body_m: [body.x_m, body.y_m, body.z_m],
            roll_rad: 0.0,
            pitch_rad: 0.0,
            yaw_rad: body.yaw_rad,
            joints: sample.joints,
            contact: sample.contact,
            com_m: [body.x_m, body.y_m, body.z_m],
            simulated: false,
        })
    }

    /// Takes in a finished gait check and the simulation's news; returns whether anything
    /// changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        if let Some(check) = &self.check {
            match check.receiver.try_recv() {
                Ok(outcome) => {
                    let request = check.request.clone();
                    self.gait = Some(GaitCheck {
                        request,
                        outcome: outcome.map(Arc::new),
                    });
                    self.check = None;
                    changed = true;
                }
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.check = None;
                    changed = true;
                }
                Err(mpsc::TryRecvError::Empty) => {}
            }
        }
        if let Some(sim) = &mut self.simulation
            && sim.poll()
        {
            changed = true;
            if let (Some(real_time_factor), Some(gait)) = (sim.real_time_factor(), &sim.gait) {
                self.measured_rate = Some(MeasuredRate {
                    source: gait.request.source,
                    foot_spring: sim.config.foot_spring,
                    real_time_factor,
                });
            }
        }
        if changed {
            self.walk_revision += 1;
        }
        changed
    }

    /// Blocks until the gait check is done: for tests and benchmarks.
    pub fn wait_for_check(&mut self, timeout: std::time::Duration) -> bool {
        let deadline = std::time::Instant::now() + timeout;
        while self.check.is_some() && std::time::Instant::now() < deadline {
            self.poll();
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        self.check.is_none()
    }

    /// The wall-clock seconds a simulation of the current gait should take, and the
    /// real-time factor that says so: the latest run's, if it walked the same kind of walk
    /// (on a map or on the spot) with the same feet (springs cost several times the time).
    pub fn expected_wall_s(&self) -> Option<(f64, f64)> {
        let plan = &self.current_gait()?.plan;
        let config = self.sim_config();
        let rate = self
            .measured_rate
            .filter(|rate| rate.source == self.source && rate.foot_spring == config.foot_spring)?;
        Some((
            config.horizon_s(plan) / rate.real_time_factor,
            rate.real_time_factor,
        ))
    }

    /// The simulation settings of the panel.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            feedback: self.feedback,
            foot_spring: self.foot_spring,
            duration_s: self.horizon_s,
            ..SimConfig::default()
        }
    }

    /// Makes the gait parameters one undo step once they changed and `settled` (no drag going
    /// on), so dragging a value is one step, not one per frame.
    pub fn commit_params(&mut self, settled: bool) {
        let history = &mut self.history;
        match history.committed {
            None => history.committed = Some(self.params),
            Some(committed) if committed != self.params && settled => {
                history.undo.push(committed);
                if history.undo.len() > MAX_UNDO {
                    history.undo.remove(0);
                }
                history.redo.clear();
                history.committed = Some(self.params);
            }
            Some(_) => {}
        }
    }

    /// Goes back to the gait parameters before the last change; returns whether there was one.
    pub fn undo_params(&mut self) -> bool {
        let Some(previous) = self.history.undo.pop() else {
            return false;
        };
        self.history.redo.push(self.params);
        self.params = previous;
        self.history.committed = Some(previous);
        true
    }

    /// Redoes the last undone change of the gait parameters; returns whether there was one.
    pub fn redo_params(&mut self) -> bool {
        let Some(next) = self.history.redo.pop() else {
            return false;
        };
        self.history.undo.push(self.params);
        self.params = next;
        self.history.committed = Some(next);
        true
    }

    /// Whether a change of the gait parameters can be undone.
    pub fn can_undo_params(&self) -> bool {
        !self.history.undo.is_empty()
    }

    /// Whether an undone change of the gait parameters can be redone.
    pub fn can_redo_params(&self) -> bool {
        !self.history.redo.is_empty()
    }

    /// Puts one of the paper's experiments into the panel.
    pub fn apply_preset(&mut self, preset: Preset) {
        self.params = preset.params();
        match preset {
            Preset::Steering => {
                self.source = WalkSource::Steering;
                self.turn_deg = STEERING_TURN_DEG;
                // The paper measured the raw gait: no feedback (docs/simulation.md).
                self.feedback = false;
            }
            Preset::Avoidance => {
                self.source = WalkSource::Path;
                self.feedback = true;
            }
        }
    }
}

impl Studio {
    /// The gait the Robot tab asks for now.
    fn gait_request(&self) -> Result<GaitRequest, String> {
        let path = match self.robot.source {
            WalkSource::Steering => None,
            WalkSource::Path => {
                let (path, provenance) = self.result_path().ok_or_else(|| NO_PATH.to_owned())?;
                Some(WalkPath {
                    cells: path.cells,
                    provenance,
                    map_version: (self.robot.map_generation, self.doc.revision()),
                })
            }
        };
        Ok(GaitRequest {
            source: self.robot.source,
            params: self.robot.params,
            turn_deg: self.robot.turn_deg,
            path,
        })
    }

    /// Brings the gait in line with the panel: when the request changed, checks the new gait
    /// in the background (one check at a time; the newest request is taken up when it ends).
    pub fn sync_robot(&mut self) {
        self.robot.wanted = self.gait_request();
        let Ok(wanted) = &self.robot.wanted else {
            return;
        };
        let done = self
            .robot
            .gait
            .as_ref()
            .is_some_and(|c| &c.request == wanted);
        if done || self.robot.check.is_some() {
            return;
        }
        let robot = match &self.robot.robot {
            Ok(robot) => robot.clone(),
            Err(message) => {
                self.robot.gait = Some(GaitCheck {
                    request: wanted.clone(),
                    outcome: Err(message.clone()),
                });
                return;
            }
        };
        let (sender, receiver) = mpsc::channel();
        let request = wanted.clone();
        // The steering experiment walks on flat ground.
        let map = request.path.is_some().then(|| self.doc.map().clone());
        let wake = self.wake.clone();
        let worker_request = request.clone();
        let spawned = std::thread::Builder::new()
            .name("diaco-gait-check".to_owned())
            .spawn(move || {
                let _ = sender.send(plan_gait(&robot, worker_request, map));
                wake();
            });
        match spawned {
            Ok(_) => self.robot.check = Some(RunningCheck { request, receiver }),
            Err(_) => self.fail("Could not start the gait check thread"),
        }
    }

    /// Puts one of the paper's experiments into the Robot tab. The avoidance walk follows the
    /// current path; without one, DIACO plans it first (as `diaco simulate --preset avoidance`
    /// walks DIACO's path).
    pub fn apply_robot_preset(&mut self, preset: Preset) {
        self.robot.apply_preset(preset);
        if preset == Preset::Avoidance && self.result_path().is_none() {
            self.planner.algorithm = super::studio::Algorithm::Diaco;
            self.run();
            self.inform("Planning the DIACO path for the avoidance walk (see the Editor tab)");
        }
        self.sync_robot();
    }

    /// Simulates the checked gait in the background; a gait that failed its check (IK out of
    /// reach, a joint limit) is reported instead.
    pub fn simulate_walk(&mut self) {
        self.sync_robot();
        if let Some(problem) = self.robot.gait_problem() {
            let problem = problem.to_owned();
            self.fail(format!("Cannot simulate: {problem}"));
            return;
        }
        let Some(gait) = self.robot.current_gait().cloned() else {
            self.inform("The gait is still being checked; Simulate again in a moment");
            return;
        };
        let config = self.robot.sim_config();
        if let Err(error) = config.validate() {
            self.fail(format!("Cannot simulate: {error}"));
            return;
        }
        self.robot.simulation = Some(Simulation::start(gait, config, self.wake.clone()));
        self.robot.playback.t_s = 0.0;
        self.robot.walk_revision += 1;
        self.inform("Simulating in the background (Esc cancels)");
    }

    /// Stops the running simulation at its next record; what it recorded stays.
    pub fn cancel_simulation(&mut self) {
        if let Some(sim) = &self.robot.simulation
            && sim.is_running()
        {
            sim.cancel();
            self.inform("Simulation cancelled");
        }
    }

    /// Forgets the simulation, so the tab shows the gait of the panel again.
    pub fn discard_simulation(&mut self) {
        self.robot.simulation = None;
        self.robot.walk_revision += 1;
    }

    /// Moves the Robot tab's playback on by the wall-clock time since the last frame.
    pub fn advance_robot_playback(&mut self) {
        let end_s = self.robot.shown().end_s();
        let now_s = self.robot.clock.now_s();
        self.robot.playback.tick(now_s, end_s);
    }

    /// Space in the Robot tab: plays or pauses (from the start when at the end).
    pub fn robot_toggle_play(&mut self) {
        let end_s = self.robot.shown().end_s();
        let playback = &mut self.robot.playback;
        if playback.playing {
            playback.playing = false;
        } else if end_s > 0.0 {
            if playback.t_s >= end_s {
                playback.t_s = 0.0;
            }
            playback.play(self.robot.clock.now_s());
        }
    }

    /// Moves the playback time to `t_s`, within the shown walk; pauses playback.
    pub fn robot_seek(&mut self, t_s: f64) {
        let end_s = self.robot.shown().end_s();
        self.robot.playback.t_s = if t_s.is_finite() {
            t_s.clamp(0.0, end_s)
        } else if t_s > 0.0 {
            end_s
        } else {
            0.0
        };
        self.robot.playback.playing = false;
    }

    /// Steps the playback by `delta` recorded (or planned) samples.
    pub fn robot_step(&mut self, delta: isize) {
        let shown = self.robot.shown();
        let Some(channels) = shown.channels() else {
            return;
        };
        let index = channels.index_at(self.robot.playback.t_s);
        let target = index.saturating_add_signed(delta).min(channels.len() - 1);
        let t_s = channels.t_s[target];
        self.robot_seek(t_s);
    }

    // ----- exports ------------------------------------------------------------------------

    /// The gait on screen, or a message saying why there is none.
    fn shown_gait(&mut self) -> Option<Arc<PlannedGait>> {
        let gait = match &self.robot.simulation {
            Some(sim) => sim.gait.clone(),
            None => self.robot.current_gait().cloned(),
        };
        if gait.is_none() {
            let reason = self
                .robot
                .gait_problem()
                .unwrap_or("the gait is still being checked")
                .to_owned();
            self.fail(format!("No gait to export: {reason}"));
        }
        gait
    }

    pub(super) fn walk_name(&self) -> String {
        match self.robot.source {
            WalkSource::Steering => "steering".to_owned(),
            WalkSource::Path => self.doc.map().name().to_owned(),
        }
    }

    /// Exports the gait on screen: its timeline as CSV, or the plan as JSON (SPEC §8).
    pub fn export_gait(&mut self, json: bool) {
        let Some(gait) = self.shown_gait() else {
            return;
        };
        let (purpose, suffix) = if json {
            (DialogPurpose::ExportGaitJson, "gait.json")
        } else {
            (DialogPurpose::ExportGaitCsv, "gait.csv")
        };
        let suggested = PathBuf::from(format!("{}-{suffix}", self.walk_name()));
        let Some(out) = self.pick_save(purpose, &suggested) else {
            return;
        };
        let result = if json {
            write_gait_json(&out, &gait.plan, &gait.source)
        } else {
            write_gait_csv(&out, &gait.timeline)
        };
        self.report_write(&out, result);
    }

    /// Exports the simulation: its records as CSV, or the summary as JSON.
    pub fn export_simulation(&mut self, json: bool) {
        let Some(sim) = &self.robot.simulation else {
            self.fail("No simulation to export yet: press Simulate");
            return;
        };
        if sim.is_running() {
            self.fail("The simulation is still running: wait for it or cancel it first");
            return;
        }
        if json && sim.summary().is_none() {
            self.fail("A loaded log has no summary to export: export it as CSV");
            return;
        }
        let (purpose, suffix) = if json {
            (DialogPurpose::ExportSimJson, "sim.json")
        } else {
            (DialogPurpose::ExportSimCsv, "sim.csv")
        };
        let suggested = PathBuf::from(format!("{}-{suffix}", self.walk_name()));
        let Some(out) = self.pick_save(purpose, &suggested) else {
            return;
        };
        let Some(sim) = &self.robot.simulation else {
            return;
        };
        let source = sim.gait.as_ref().map_or(json!(null), |g| g.source.clone());
        let result = match (json, sim.summary()) {
            (true, Some(summary)) => write_sim_json(&out, summary, &sim.config, &source),
            (true, None) => Err(FileError::whole(&out, "a loaded log has no summary")),
            (false, _) => write_sim_csv(&out, &sim.records),
        };
        self.report_write(&out, result);
    }

    /// A copy of the robot model, or `None` after saying why it is unusable.
    pub(super) fn robot_model(&mut self) -> Option<Robot> {
        match &self.robot.robot {
            Ok(robot) => Some(robot.clone()),
            Err(message) => {
                let message = message.clone();
                self.fail(message);
                None
            }
        }
    }

    /// Exports the robot model as URDF (for RViz, Foxglove or rerun).
    pub fn export_urdf(&mut self) {
        let Some(robot) = self.robot_model() else {
            return;
        };
        let suggested = PathBuf::from(format!("{}.urdf", robot.name));
        let Some(out) = self.pick_save(DialogPurpose::ExportUrdf, &suggested) else {
            return;
        };
        let result =
            write_atomic(&out, to_urdf(&robot).as_bytes()).map_err(|e| FileError::io(&out, &e));
        self.report_write(&out, result);
    }

    /// Opens a simulation CSV (`diaco simulate --out`) through the dialog and plays it back
    /// with the gait on screen.
    pub fn open_simulation_log(&mut self) {
        if let Some(path) = self.pick_open(DialogPurpose::OpenSimLog) {
            self.load_simulation_log(&path);
        }
    }

    /// Reads the simulation CSV at `path` and shows it; a bad file leaves everything as it was.
    pub fn load_simulation_log(&mut self, path: &Path) {
        match read_sim_csv(path) {
            Ok(records) => {
                let gait = self.robot.current_gait().cloned();
                let count = records.len();
                self.robot.simulation = Some(Simulation::loaded(path.to_owned(), records, gait));
                self.robot.playback.t_s = 0.0;
                self.robot.walk_revision += 1;
                self.inform(format!("Opened {} ({count} records)", path.display()));
            }
            Err(error) => self.fail(format!("Could not open: {error}")),
        }
    }
}
