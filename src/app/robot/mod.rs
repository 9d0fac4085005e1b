//! The Robot tab's state, without drawing and without the studio: the gait parameters, the
//! running gait check (which plans the gait and solves every sample's IK before anything is
//! simulated), the background simulation, the playback clock every plot (and the 3D view)
//! follows, and a running frame export. What is walked is [`walk`]; what the tab does to the
//! studio (plan, simulate, open, export) is in `studio/robot.rs`.

pub mod channels;
pub mod frame_export;
pub mod simulation;
pub mod walk;
pub mod walk_scene;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::app::job::Job;
use crate::walk::{Footprint, Trajectory, WalkState};

use crate::app::robot::channels::Channels;
use crate::app::robot::frame_export::FrameExport;
use crate::app::robot::simulation::Simulation;
use crate::app::robot::walk::{GaitFailure, GaitRequest, PlannedGait, WalkSource};
use crate::gait::GaitParams;
use crate::gait::preset::{Preset, STEERING_TURN_DEG};
use crate::map::Cell;
use crate::render::camera::Camera;
use crate::render::scene3d::Scene3d;
use crate::robot::{Joint, Leg, Robot, SHIPPED_ROBOTS, ShippedRobot};
use crate::sim::SimConfig;

/// The slowest and fastest playback, times real time.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=50.0;

/// A finished gait check: the request and what came of it.
#[derive(Debug)]
pub struct GaitCheck {
    /// What was checked.
    pub request: GaitRequest,
    /// The gait, or why it cannot be walked.
    pub outcome: Result<Arc<PlannedGait>, GaitFailure>,
}

/// A gait check on a worker thread.
#[derive(Debug)]
pub(in crate::app) struct RunningCheck {
    pub(in crate::app) request: GaitRequest,
    pub(in crate::app) job: Job<Result<PlannedGait, GaitFailure>>,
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

/// The walk the Robot tab shows: the simulation if there is one (with the gait it walked),
/// else the checked gait.
#[derive(Debug, Clone, Copy)]
pub struct ShownWalk<'a> {
    /// The gait (planned channels, route, map).
    pub gait: Option<&'a PlannedGait>,
    /// The simulation (recorded channels).
    pub simulation: Option<&'a Simulation>,
}

impl<'a> ShownWalk<'a> {
    /// The channels the playback steps through: recorded if simulated, else planned.
    pub fn channels(&self) -> Option<&Channels> {
        match (self.simulation, self.gait) {
            (Some(sim), _) if !sim.channels.is_empty() => Some(&sim.channels),
            (Some(_), _) => None,
            (None, Some(gait)) => Some(&gait.channels),
            (None, None) => None,
        }
    }

    /// The robot over time: the recorded log once it has a record, else the planned
    /// timeline.
    pub fn trajectory(&self) -> Option<Trajectory<'a>> {
        match (self.simulation, self.gait) {
            (Some(sim), _) if !sim.records.is_empty() => Some(Trajectory::recorded(&sim.records)),
            (_, Some(gait)) => Some(Trajectory::planned(&gait.timeline)),
            _ => None,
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

/// Which robot the Robot tab walks: ours, or one of the shipped real quadrupeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RobotChoice {
    /// Our own robot, the built-in model.
    #[default]
    Ours,
    /// A shipped robot read from its URDF and config (`SHIPPED_ROBOTS`).
    Shipped(ShippedRobot),
    /// A robot read from a URDF file the user chose and the config beside it; the number
    /// counts the files loaded, so each one is another robot.
    UrdfFile(u64),
}

impl RobotChoice {
    /// Every robot the picker offers, ours first.
    pub fn all() -> impl Iterator<Item = RobotChoice> {
        std::iter::once(RobotChoice::Ours).chain(SHIPPED_ROBOTS.map(RobotChoice::Shipped))
    }

    /// The picker's name of the robot.
    pub fn label(self) -> &'static str {
        match self {
            RobotChoice::Ours => "Our robot (default)",
            RobotChoice::Shipped(shipped) => shipped.title,
            RobotChoice::UrdfFile(_) => "URDF file…",
        }
    }

    /// The robot, or why it cannot be used.
    pub fn load(self) -> Result<Robot, String> {
        match self {
            RobotChoice::Ours => {
                Robot::builtin().map_err(|e| format!("the built-in robot model is invalid: {e}"))
            }
            RobotChoice::Shipped(shipped) => shipped
                .load()
                .map_err(|e| format!("{}: {e}", shipped.title)),
            RobotChoice::UrdfFile(_) => Err("a URDF file is loaded with its path".to_owned()),
        }
    }
}

/// What reading a robot from a URDF file does, for the robot picker's entry and the command's
/// tooltip.
pub const URDF_FILE_ABOUT: &str = "Read the robot that walks from a URDF file and the robot config .toml of the same name beside it (as diaco simulate --robot FILE.urdf reads it)";

/// Everything the Robot tab holds.
#[derive(Debug)]
pub struct RobotState {
    /// Which robot is walked (the picker).
    pub choice: RobotChoice,
    /// The chosen robot's model, or why it is unusable.
    pub robot: Result<Robot, String>,
    /// The URDF file of [`RobotChoice::UrdfFile`], the last one loaded.
    pub urdf_file: Option<PathBuf>,
    /// What is walked.
    pub source: WalkSource,
    /// What the walked path is planned for (`None`: [`Footprint::default_for`] the map — the
    /// robot on SLAM maps, a point on the paper's 1 m grids).
    pub footprint: Option<Footprint>,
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
    /// The 3D view's camera (placed by `Camera::opening` when a walk on a map first shows:
    /// over the whole scene, or following the robot on a large map).
    pub camera: Option<Camera>,
    /// A PNG export of the 3D view running in the background.
    pub frame_export: Option<FrameExport>,
    /// The walk's MCAP recording being written in the background: what to say when it is
    /// written, or why it is not.
    pub recording_export: Option<Job<Result<String, String>>>,
    /// The 3D scene of the shown walk, for the `walk_revision` it was built for.
    pub(in crate::app) scene: Option<(u64, Scene3d)>,
    pub(in crate::app) check: Option<RunningCheck>,
    history: ParamHistory,
    /// How many URDF files were loaded this session: the number of the next
    /// [`RobotChoice::UrdfFile`].
    urdf_files_loaded: u64,
}

impl Default for RobotState {
    fn default() -> Self {
        let robot = RobotChoice::Ours.load();
        let foot_spring = robot.as_ref().is_ok_and(|r| r.foot_spring.enabled);
        Self {
            choice: RobotChoice::Ours,
            robot,
            urdf_file: None,
            source: WalkSource::Path,
            footprint: None,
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
            recording_export: None,
            scene: None,
            check: None,
            history: ParamHistory::default(),
            urdf_files_loaded: 0,
        }
    }
}

/// What the Robot tab says before there is a path.
pub(super) const NO_PATH: &str = "No path yet: plan one in the Editor tab (Run), press Avoidance preset to plan DIACO's, or walk the steering experiment";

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
        check.outcome.as_ref().err().map(|f| f.message.as_str())
    }

    /// Where the current map is too narrow for the robot, when the gait check failed for that.
    pub fn too_narrow(&self) -> Option<Cell> {
        let wanted = self.wanted.as_ref().ok()?;
        let check = self.gait.as_ref().filter(|c| &c.request == wanted)?;
        check.outcome.as_ref().err()?.too_narrow
    }

    /// Whether the gait is being checked.
    pub fn checking(&self) -> bool {
        self.check.is_some()
    }

    /// Whether a simulation is running.
    pub fn simulating(&self) -> bool {
        self.simulation.as_ref().is_some_and(Simulation::is_running)
    }

    /// Another map replaced the document: a walk on the old map means nothing on this one, so
    /// its simulation goes (a running one is cancelled) and playback starts over at 0 s. The
    /// steering experiment walks on flat ground and stays.
    pub fn map_replaced(&mut self) {
        self.map_generation += 1;
        let on_old_map = self
            .simulation
            .as_ref()
            .is_some_and(|sim| sim.gait.as_ref().is_none_or(|gait| gait.map.is_some()));
        if on_old_map {
            self.simulation = None;
            self.playback.t_s = 0.0;
            self.playback.playing = false;
            self.walk_revision += 1;
        }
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

    /// The robot whose joints the plots name: the shown walk's, else the chosen one (`None`
    /// if that is unusable).
    pub fn shown_robot(&self) -> Option<&Robot> {
        let walked = match &self.simulation {
            Some(sim) => sim.gait.as_deref(),
            None => self.current_gait().map(Arc::as_ref),
        };
        walked
            .map(|gait| gait.plan.robot())
            .or(self.robot.as_ref().ok())
    }

    /// The robot at the playback time: what the 3D view draws and the status line reads.
    pub fn state(&self) -> Option<WalkState> {
        self.state_at(self.playback.t_s)
    }

    /// The robot at `t_s` of the shown walk: the last record (or planned sample) at or before
    /// it.
    pub fn state_at(&self, t_s: f64) -> Option<WalkState> {
        self.shown().trajectory()?.state_at(t_s)
    }

    /// Takes in a finished gait check and the simulation's news; returns whether anything
    /// changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        if let Some(check) = &mut self.check {
            let outcome = check.job.drain().pop();
            if outcome.is_some() || check.job.has_ended() {
                let request = check.request.clone();
                self.check = None;
                if let Some(outcome) = outcome {
                    self.gait = Some(GaitCheck {
                        request,
                        outcome: outcome.map(Arc::new),
                    });
                }
                changed = true;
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

    /// Walks `choice` from now on: its model is loaded, and the walk of the robot before
    /// (its gait, simulation, 3D scene and camera) goes; the gait is planned again for it.
    pub fn choose_robot(&mut self, choice: RobotChoice) {
        if choice == self.choice {
            return;
        }
        self.choice = choice;
        self.walk_robot(choice.load());
    }

    /// Walks `robot`, read from the URDF file `path` (and [`Robot::config_beside`] it), from now on,
    /// as [`Self::choose_robot`] walks a listed one.
    pub fn choose_urdf_file(&mut self, path: &Path, robot: Robot) {
        // Another number for every file, so that a gait checked for one robot read from a file
        // is never taken for another.
        self.choice = RobotChoice::UrdfFile(self.urdf_files_loaded);
        self.urdf_files_loaded += 1;
        self.urdf_file = Some(path.to_owned());
        self.walk_robot(Ok(robot));
    }

    /// Takes `robot` as the model walked from now on; the walk of the robot before goes.
    fn walk_robot(&mut self, robot: Result<Robot, String>) {
        self.robot = robot;
        self.foot_spring = self.robot.as_ref().is_ok_and(|r| r.foot_spring.enabled);
        self.gait = None;
        self.simulation = None;
        self.scene = None;
        self.camera = None;
        self.playback.t_s = 0.0;
        self.playback.playing = false;
        self.walk_revision += 1;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A URDF file, a listed robot, then another URDF file: two choices, not one that a gait
    /// checked for the first file would match.
    #[test]
    fn every_urdf_file_loaded_is_another_choice() {
        let mut state = RobotState::default();
        let robot = || RobotChoice::Ours.load().unwrap();
        state.choose_urdf_file(Path::new("a.urdf"), robot());
        let first = state.choice;
        state.choose_robot(RobotChoice::Ours);
        state.choose_urdf_file(Path::new("b.urdf"), robot());
        assert!(matches!(first, RobotChoice::UrdfFile(_)));
        assert!(matches!(state.choice, RobotChoice::UrdfFile(_)));
        assert_ne!(state.choice, first);
    }
}
