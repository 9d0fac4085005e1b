//! What the Robot tab does to the studio: plan and check the gait for the current path or the
//! steering experiment, simulate, open simulation logs, and export gaits, logs and the URDF.
//! The tab's own state, without the studio, is [`crate::app::robot`].

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::app::dialogs::DialogPurpose;
use crate::app::job::Job;
use crate::app::planning::Algorithm;
use crate::app::robot::frame_export::{FrameExport, FrameJob, FrameTarget, sequence_times_s};
use crate::app::robot::simulation::Simulation;
use crate::app::robot::walk::{GaitRequest, PlannedGait, WalkPath, WalkSource, plan_gait};
use crate::app::robot::{GaitCheck, NO_PATH, RunningCheck};
use crate::app::studio::Studio;
use crate::export::gait::{write_gait_csv_for, write_gait_json};
use crate::export::recording::{WalkRecording, write_walk_mcap};
use crate::export::sim::{read_sim_csv, write_sim_csv, write_sim_csv_for, write_sim_json};
use crate::file_error::FileError;
use crate::fsutil::write_atomic;
use crate::gait::preset::Preset;
use crate::map::GridMap;
use crate::map::clearance::{ClearanceField, LETHAL};
use crate::map::frame::Frame;
use crate::path::PathProvenance;
use crate::robot::Robot;
use crate::robot::urdf::to_urdf;
use crate::walk::{Footprint, Trajectory, WalkProvenance};

/// What a footprint band was computed for: the document and its revision, and the lethal
/// distance, inflation radius and cost scaling (as bits).
pub type FootprintKey = ((u64, u64), [u64; 3]);

/// Maps up to this many cells get their footprint band (and the editor's "too near for the
/// robot" warning) whether the layer is on or not: one distance transform takes a few
/// milliseconds there.
const ALWAYS_BANDED_CELLS: usize = 1 << 20;

impl Studio {
    /// The robot's footprint band of the map (cells too near an obstacle for the robot, and the
    /// inflation cost beyond: [`crate::map::clearance::Inflation::band`]) for the Robot tab's
    /// robot and gait parameters, computed once per edit; `None` when the layer is off on a
    /// large map, or the robot model is unusable.
    pub fn footprint_band(&mut self) -> Option<Arc<Vec<u8>>> {
        let map = self.doc.map();
        if !self.layers.footprint_band && map.len() > ALWAYS_BANDED_CELLS {
            return None;
        }
        let robot = self.robot.robot.as_ref().ok()?;
        let inflation = Footprint::Robot.inflation(robot, &self.robot.params)?;
        let key = (
            (self.doc.id(), self.doc.revision()),
            [
                inflation.lethal_m.to_bits(),
                inflation.radius_m.to_bits(),
                inflation.cost_scaling.to_bits(),
            ],
        );
        if let Some((kept, band)) = &self.footprint_band
            && *kept == key
        {
            return Some(Arc::clone(band));
        }
        let band = Arc::new(inflation.band(map, &ClearanceField::new(map)));
        self.footprint_band = Some((key, Arc::clone(&band)));
        Some(band)
    }

    /// Whether the Robot tab plans the walked path for the robot's footprint on this map (its
    /// choice, or the automatic one), outside the avoidance experiment.
    fn walks_for_the_robot(&self) -> bool {
        let Ok(robot) = &self.robot.robot else {
            return false;
        };
        let footprint = self
            .robot
            .footprint
            .unwrap_or_else(|| Footprint::default_for(self.doc.map(), robot));
        footprint == Footprint::Robot && self.robot.params != Preset::Avoidance.params()
    }

    /// The lethal distance of the robot's footprint, metres (inscribed radius plus clearance).
    pub fn footprint_lethal_m(&self) -> Option<f64> {
        let robot = self.robot.robot.as_ref().ok()?;
        Footprint::Robot
            .inflation(robot, &self.robot.params)
            .map(|inflation| inflation.lethal_m)
    }

    /// How many cells of the shown path lie too near an obstacle for the robot, when any do
    /// and the band is known: what the editor warns of.
    pub fn shown_path_too_near(&mut self) -> Option<usize> {
        let (path, _) = self.result_path()?;
        let band = self.footprint_band()?;
        let map = self.doc.map();
        let near = path
            .cells
            .iter()
            .filter(|&&cell| map.contains(cell) && band[map.index(cell)] == LETHAL)
            .count();
        (near > 0).then_some(near)
    }

    /// The gait the Robot tab asks for now.
    fn gait_request(&self) -> Result<GaitRequest, String> {
        let path = match self.robot.source {
            WalkSource::Steering => None,
            WalkSource::Path => {
                let map_version = (self.robot.map_generation, self.doc.revision());
                match self.result_path() {
                    Some((path, provenance)) => Some(WalkPath {
                        cells: path.cells,
                        provenance,
                        map_version,
                    }),
                    // For the robot's footprint the tab plans the path itself: no Run needed.
                    None if self.walks_for_the_robot() => Some(WalkPath {
                        cells: Vec::new(),
                        provenance: PathProvenance {
                            algorithm: match self.planner.algorithm {
                                Algorithm::Astar => "astar",
                                // The paper's colonies get lost on large maps; ours does not.
                                Algorithm::Aco | Algorithm::Diaco => "diaco+",
                            }
                            .to_owned(),
                            parameters: serde_json::Value::Null,
                            seed: Some(self.planner.seed),
                        },
                        map_version,
                    }),
                    None => return Err(NO_PATH.to_owned()),
                }
            }
        };
        Ok(GaitRequest {
            robot: self.robot.choice,
            source: self.robot.source,
            params: self.robot.params,
            turn_deg: self.robot.turn_deg,
            path,
            footprint: self.robot.footprint,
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
                    outcome: Err(message.clone().into()),
                });
                return;
            }
        };
        let request = wanted.clone();
        // The steering experiment walks on flat ground.
        let map = request.path.is_some().then(|| self.doc.map().clone());
        let worker_request = request.clone();
        let job = Job::spawn("gait-check", self.wake.clone(), move |reporter| {
            reporter.send(plan_gait(&robot, worker_request, map));
        });
        match job {
            Ok(job) => self.robot.check = Some(RunningCheck { request, job }),
            Err(error) => self.fail(error),
        }
    }

    /// Puts one of the paper's experiments into the Robot tab. The avoidance walk follows the
    /// current path; without one, DIACO plans it first (as `diaco simulate --preset avoidance`
    /// walks DIACO's path).
    pub fn apply_robot_preset(&mut self, preset: Preset) {
        self.robot.apply_preset(preset);
        if preset == Preset::Avoidance && self.result_path().is_none() {
            self.planner.algorithm = Algorithm::Diaco;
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
        let frame = gait.map.as_ref().map_or(Frame::IDENTITY, GridMap::frame);
        let result = if json {
            write_gait_json(&out, &gait.plan, &gait.provenance, &frame)
        } else {
            write_gait_csv_for(&out, &gait.timeline, &frame, gait.plan.robot())
        };
        self.report_write(&out, result);
    }

    /// Whether there is a simulation to export; says why not when there is none: not
    /// simulated yet, or still running.
    fn simulation_finished(&mut self) -> bool {
        let problem = match &self.robot.simulation {
            None => "No simulation to export yet: press Simulate",
            Some(sim) if sim.is_running() => {
                "The simulation is still running: wait for it or cancel it first"
            }
            Some(_) => return true,
        };
        self.fail(problem);
        false
    }

    /// Exports the simulation: its records as CSV, or the summary as JSON.
    pub fn export_simulation(&mut self, json: bool) {
        if !self.simulation_finished() {
            return;
        }
        let Some(sim) = &self.robot.simulation else {
            return;
        };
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
        let source = sim
            .gait
            .as_ref()
            .map_or_else(WalkProvenance::default, |g| g.provenance.clone());
        let frame = sim
            .gait
            .as_ref()
            .and_then(|g| g.map.as_ref())
            .map_or(Frame::IDENTITY, GridMap::frame);
        let result = match (json, sim.summary()) {
            (true, Some(summary)) => write_sim_json(&out, summary, &sim.config, &source, &frame),
            (true, None) => Err(FileError::whole(&out, "a loaded log has no summary")),
            (false, _) => match &sim.gait {
                Some(gait) => write_sim_csv_for(&out, &sim.records, &frame, gait.plan.robot()),
                None => write_sim_csv(&out, &sim.records, &frame),
            },
        };
        self.report_write(&out, result);
    }

    /// Writes the finished (or loaded) simulation as an MCAP recording of ROS 2 messages, on
    /// a worker thread: the map, route and robot of the gait it walked, and every record.
    pub fn export_walk_mcap(&mut self) {
        if self.robot.recording_export.is_some() {
            self.fail("The last MCAP export is still being written");
            return;
        }
        if !self.simulation_finished() {
            return;
        }
        let Some(sim) = &self.robot.simulation else {
            return;
        };
        if sim.records.is_empty() {
            self.fail("The simulation recorded nothing to export");
            return;
        }
        let walked = sim.gait.as_ref().map(|g| g.plan.robot().clone());
        let Some(robot) = walked.or_else(|| self.robot_model()) else {
            return;
        };
        let suggested = PathBuf::from(format!("{}-walk.mcap", self.walk_name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportMcap, &suggested) else {
            return;
        };
        let Some(sim) = &self.robot.simulation else {
            return;
        };
        let records = sim.records.clone();
        let (map, route) = sim.gait.as_ref().map_or((None, Vec::new()), |g| {
            (g.map.clone(), g.plan.route().to_vec())
        });
        let job = Job::spawn("mcap-export", self.wake.clone(), move |reporter| {
            let recording = WalkRecording {
                robot: &robot,
                map: map.as_ref(),
                route: &route,
                records: &records,
            };
            reporter.send(
                write_walk_mcap(&out, &recording)
                    .map(|size| {
                        format!(
                            "Wrote {} ({} messages, {:.1} MB)",
                            out.display(),
                            size.messages,
                            size.bytes as f64 / 1e6
                        )
                    })
                    .map_err(|error| format!("Could not write: {error}")),
            );
        });
        match job {
            Ok(job) => {
                self.robot.recording_export = Some(job);
                self.inform("Writing the MCAP recording in the background");
            }
            Err(error) => self.fail(error),
        }
    }

    /// Takes in the gait check and the simulation; tells how a simulation ended.
    pub(super) fn poll_walk(&mut self) -> bool {
        let simulating = self.robot.simulating();
        let changed = self.robot.poll();
        if simulating
            && let Some(summary) = self.robot.simulation.as_ref().and_then(|s| s.summary())
        {
            let text = format!(
                "Simulation ended ({:?}) after {:.1} s",
                summary.status, summary.sim_time_s
            );
            self.inform(text);
        }
        changed
    }

    /// Takes in the end of the MCAP export; returns whether it ended.
    pub(super) fn poll_recording_export(&mut self) -> bool {
        let Some(job) = &mut self.robot.recording_export else {
            return false;
        };
        let outcome = job.drain().pop();
        let ended = job.has_ended();
        let text = match outcome {
            Some(outcome) => outcome,
            None if ended => Err("The MCAP export stopped before it wrote the file".to_owned()),
            None => return false,
        };
        self.robot.recording_export = None;
        match text {
            Ok(text) => self.inform(text),
            Err(text) => self.fail(text),
        }
        true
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

    /// Asks for a URDF file through the dialog and walks the robot it describes (with the
    /// config beside it) from now on.
    pub fn open_urdf_robot(&mut self) {
        if let Some(path) = self.pick_open(DialogPurpose::OpenUrdf) {
            self.load_urdf_robot(&path);
        }
    }

    /// Reads the URDF at `path` and the robot config beside it ([`Robot::config_beside`]) and walks
    /// that robot; a bad file says why in the status line and leaves the robot as it was.
    pub fn load_urdf_robot(&mut self, path: &Path) {
        match Robot::load_urdf(path, &Robot::config_beside(path)) {
            Ok(robot) => {
                let title = robot.title().to_owned();
                self.robot.choose_urdf_file(path, robot);
                self.inform(format!("Walking {title} from {}", path.display()));
            }
            Err(error) => self.fail(format!("Could not load the robot: {error}")),
        }
    }

    /// Opens a simulation CSV (`diaco simulate --out`) through the dialog and plays it back
    /// with the gait on screen.
    pub fn open_simulation_log(&mut self) {
        if let Some(path) = self.pick_open(DialogPurpose::OpenSimLog) {
            self.load_simulation_log(&path);
        }
    }

    /// Reads the simulation CSV at `path` (of the robot chosen in the Robot tab: its joint
    /// columns carry that robot's names) and shows it; a bad file leaves everything as it was.
    pub fn load_simulation_log(&mut self, path: &Path) {
        let Some(robot) = self.robot_model() else {
            return;
        };
        // A log is read in the frame of the map on screen (the one it was walked on).
        match read_sim_csv(path, &self.doc.map().frame(), &robot) {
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

impl Studio {
    /// Exports the 3D view at the playback time as a PNG (1280 × 720, the view's camera).
    pub fn export_frame_png(&mut self) {
        let suggested = PathBuf::from(format!("{}-3d.png", self.walk_name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportFrame, &suggested) else {
            return;
        };
        let t_s = self.robot.playback.t_s;
        self.start_frame_export(vec![t_s], FrameTarget::One(out));
    }

    /// Exports the shown walk as a numbered PNG sequence next to the chosen file, one frame
    /// every [`SEQUENCE_STEP_S`] of the walk (at most [`MAX_SEQUENCE_FRAMES`]).
    pub fn export_walk_pngs(&mut self) {
        let suggested = PathBuf::from(format!("{}-frames.png", self.walk_name()));
        let Some(out) = self.pick_save(DialogPurpose::ExportFrameSequence, &suggested) else {
            return;
        };
        let dir = out
            .parent()
            .filter(|dir| !dir.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        let stem = out
            .file_stem()
            .map_or_else(|| "frame".to_owned(), |s| s.to_string_lossy().into_owned());
        let times_s = sequence_times_s(self.robot.shown().end_s());
        self.start_frame_export(times_s, FrameTarget::Sequence { dir, stem });
    }

    /// Starts rendering `times_s` of the shown walk to `target` in the background.
    fn start_frame_export(&mut self, times_s: Vec<f64>, target: FrameTarget) {
        if self.robot.simulating() {
            self.fail("The simulation is still running: wait for it or cancel it first");
            return;
        }
        let Some(robot) = self.robot_model() else {
            return;
        };
        let Some((scene, camera)) = self.robot.scene_and_camera() else {
            self.fail("No walk to draw yet: plan a path or choose the steering experiment");
            return;
        };
        let (scene, camera) = (scene.clone(), *camera);
        let Some(trajectory) = self.robot.shown().trajectory().map(Trajectory::into_owned) else {
            return;
        };
        let job = FrameJob {
            scene,
            camera,
            robot,
            trajectory,
            times_s,
            target,
        };
        let total = job.times_s.len();
        match FrameExport::start(job, Arc::clone(&self.wake)) {
            Ok(export) => {
                self.robot.frame_export = Some(export);
                self.inform(format!(
                    "Rendering {total} frame(s) in the background (Esc cancels)"
                ));
            }
            Err(error) => self.fail(error),
        }
    }

    /// Takes in the export's news; reports its end. Returns whether anything changed.
    pub(super) fn poll_frame_export(&mut self) -> bool {
        let Some(export) = &mut self.robot.frame_export else {
            return false;
        };
        let before = export.done;
        match export.poll() {
            Some(outcome) => {
                self.robot.frame_export = None;
                match outcome {
                    Ok(text) => self.inform(text),
                    Err(text) => self.fail(text),
                }
                true
            }
            None => export.done != before,
        }
    }
}
