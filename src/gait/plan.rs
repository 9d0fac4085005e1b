//! The gait plan: phases grouped into schedule entries, and the builder that lays them out
//! (SPEC §6.2–6.3).
//!
//! A phase lasts `(T_sw + T_st) / 2`: one pair swings for `T_sw` while the body moves under the
//! other pair with the profile `s(τ)`, then all four feet stand for the rest. Swing feet move
//! in the world from a start to a target; support feet stay where they are.

use std::ops::Range;

use serde::Serialize;

use super::params::GaitParams;
use super::pose::BodyPose;
use super::{GaitError, Pair};
use crate::map::frame::Frame;
use crate::path::{PathMetrics, Waypoint};
use crate::robot::{Leg, Robot, Vec3};

/// The most phases a plan may hold (over 40 days of walking at the default 2 s phases), so a
/// tiny stride on a huge map is refused instead of exhausting memory.
pub const MAX_PHASES: usize = 1_000_000;

/// What a schedule entry does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Motion {
    /// A straight trot from the nominal stance to the nominal stance: a half step, whole steps,
    /// a half step.
    Walk {
        /// How far the body advances, in metres.
        distance_m: f64,
        /// The stride of the whole steps (at most `stride_m`), in metres.
        stride_m: f64,
    },
    /// One steering cycle: both pairs swing once and the body moves by
    /// `T = [R(turn) | (forward, lateral)]`.
    Steer {
        /// The commanded turn θ, in radians.
        turn_rad: f64,
        /// Forward displacement d of the body, in the cycle's starting frame, in metres.
        forward_m: f64,
        /// Lateral (left) displacement e, in metres.
        lateral_m: f64,
    },
    /// One pair lifts and puts its feet back down; the body stays.
    StepInPlace,
    /// All four feet stand; nothing moves.
    Stand,
}

/// One entry of the cycle schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScheduleEntry {
    /// What it does.
    #[serde(flatten)]
    pub motion: Motion,
    /// When it begins, in seconds.
    pub start_s: f64,
    /// When it ends, in seconds.
    pub end_s: f64,
    /// The body pose at its start.
    pub body_start: BodyPose,
    /// The body pose at its end.
    pub body_end: BodyPose,
    /// Its phases, as indices into [`GaitPlan::phases`].
    pub phases: Range<usize>,
}

/// One phase: a pair swings (or, for a stand, no pair) while the body moves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Phase {
    /// When the phase begins, in seconds.
    pub start_s: f64,
    /// How long the swing (and the body's motion) lasts, in seconds.
    pub swing_s: f64,
    /// How long the whole phase lasts, in seconds (swing plus four-foot dwell).
    pub duration_s: f64,
    /// The swinging pair; `None` while all four feet stand.
    pub swing: Option<Pair>,
    /// Body pose at the start.
    pub body_start: BodyPose,
    /// Body pose at the end of the swing.
    pub body_end: BodyPose,
    /// World `[x, y]` of each foot centre at the start, in [`Leg::ALL`] order.
    pub feet_start_m: [[f64; 2]; 4],
    /// World `[x, y]` of each foot centre at the end (support feet do not move).
    pub feet_end_m: [[f64; 2]; 4],
    /// Each foot's displacement split into its forward (X) and lateral (Y) parts in the
    /// frame of the cycle's start (SPEC §6.4), as world vectors.
    #[serde(skip)]
    pub(super) split_m: [[[f64; 2]; 2]; 4],
}

impl Phase {
    /// When the phase ends, in seconds.
    pub fn end_s(&self) -> f64 {
        self.start_s + self.duration_s
    }
}

/// A planned gait: the robot, the parameters, the path it follows and the phases.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitPlan {
    pub(super) robot: Robot,
    pub(super) params: GaitParams,
    pub(super) initial_pose: BodyPose,
    pub(super) initial_feet_m: [[f64; 2]; 4],
    pub(super) phases: Vec<Phase>,
    pub(super) schedule: Vec<ScheduleEntry>,
    pub(super) route: Vec<Waypoint>,
    pub(super) route_metrics: Option<PathMetrics>,
}

impl GaitPlan {
    /// The robot the plan is for.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The parameters it was planned with.
    pub fn params(&self) -> &GaitParams {
        &self.params
    }

    /// The phases, in time order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The cycle schedule, in time order.
    pub fn schedule(&self) -> &[ScheduleEntry] {
        &self.schedule
    }

    /// The robot path the plan follows (empty for the steering preset).
    pub fn route(&self) -> &[Waypoint] {
        &self.route
    }

    /// The metrics of that path, when there is one.
    pub fn route_metrics(&self) -> Option<&PathMetrics> {
        self.route_metrics.as_ref()
    }

    /// The body pose at time zero.
    pub fn initial_pose(&self) -> BodyPose {
        self.initial_pose
    }

    /// The body pose at the end.
    pub fn final_pose(&self) -> BodyPose {
        self.phases
            .last()
            .map_or(self.initial_pose, |phase| phase.body_end)
    }

    /// The plan's length in seconds.
    pub fn duration_s(&self) -> f64 {
        self.phases.last().map_or(0.0, Phase::end_s)
    }

    /// How many steering cycles the plan has.
    pub fn steering_cycles(&self) -> usize {
        self.schedule
            .iter()
            .filter(|entry| matches!(entry.motion, Motion::Steer { .. }))
            .count()
    }
}

impl GaitPlan {
    /// The same walk in another frame: laid out again ([`GaitPlan::replay`]) from the initial
    /// pose and the route moved by `frame`, so every pose, foot and waypoint is in that frame
    /// and the plan is one a gait file's reader rebuilds exactly. Cell centres (the route, and
    /// the initial pose, which stands on the first) are rounded as the frame rounds them. The
    /// identity gives the plan itself, bit for bit.
    pub fn in_frame(&self, frame: &Frame) -> Result<GaitPlan, GaitError> {
        if frame.is_identity() {
            return Ok(self.clone());
        }
        let moved = |x_m: f64, y_m: f64| frame.cell_point([x_m, y_m]);
        let [x_m, y_m] = moved(self.initial_pose.x_m, self.initial_pose.y_m);
        let initial_pose = BodyPose {
            x_m,
            y_m,
            yaw_rad: frame.yaw(self.initial_pose.yaw_rad),
            ..self.initial_pose
        };
        let route = self
            .route
            .iter()
            .map(|waypoint| {
                let [x_m, y_m] = moved(waypoint.x_m, waypoint.y_m);
                Waypoint {
                    x_m,
                    y_m,
                    yaw_rad: frame.yaw(waypoint.yaw_rad),
                    ..*waypoint
                }
            })
            .collect();
        let first_swing = self
            .phases
            .iter()
            .find_map(|phase| phase.swing)
            .unwrap_or(Pair::LfRh);
        let motions: Vec<(Motion, f64)> = self
            .schedule
            .iter()
            .map(|entry| (entry.motion, entry.end_s - entry.start_s))
            .collect();
        GaitPlan::replay(
            &self.robot,
            &self.params,
            initial_pose,
            first_swing,
            &motions,
            route,
            self.route_metrics,
        )
    }

    /// Rebuilds a plan from the motions of its schedule, as a gait file stores them: the robot
    /// stands nominally at `initial_pose`, `first_swing` swings first, and each motion is laid
    /// out again exactly as the planner did (a stand lasts its `f64`, which the other motions
    /// ignore). Non-finite or negative motions are refused with the index of the entry.
    pub fn replay(
        robot: &Robot,
        params: &GaitParams,
        initial_pose: BodyPose,
        first_swing: Pair,
        motions: &[(Motion, f64)],
        route: Vec<Waypoint>,
        route_metrics: Option<PathMetrics>,
    ) -> Result<GaitPlan, GaitError> {
        let mut builder = Builder::new(robot, params, initial_pose, first_swing)?;
        for (index, &(motion, duration_s)) in motions.iter().enumerate() {
            let bad = |reason: &str| GaitError::Parameter {
                name: format!("schedule[{index}]"),
                reason: reason.to_owned(),
            };
            match motion {
                Motion::Walk {
                    distance_m,
                    stride_m,
                } => {
                    if !(distance_m.is_finite() && distance_m >= 0.0) {
                        return Err(bad("a walk needs a finite distance of at least 0 m"));
                    }
                    if !(stride_m.is_finite() && stride_m > 0.0) && distance_m > 1e-9 {
                        return Err(bad("a walk needs a finite, positive stride"));
                    }
                    // The stored stride (2L/k; less than the gait's on costly terrain) lays the
                    // walk out again in the same k steps.
                    builder.walk(distance_m, stride_m.min(params.stride_m))?;
                }
                Motion::Steer {
                    turn_rad,
                    forward_m,
                    lateral_m,
                } => {
                    if ![turn_rad, forward_m, lateral_m]
                        .iter()
                        .all(|v| v.is_finite())
                    {
                        return Err(bad("a steering cycle needs a finite turn and displacement"));
                    }
                    builder.reserve(2.0)?;
                    builder.steer(turn_rad, forward_m, lateral_m);
                }
                Motion::StepInPlace => {
                    builder.reserve(1.0)?;
                    builder.step_in_place();
                }
                Motion::Stand => {
                    if !(duration_s.is_finite() && duration_s > 0.0) {
                        return Err(bad("a stand needs a finite, positive duration"));
                    }
                    builder.reserve(1.0)?;
                    builder.stand(duration_s);
                }
            }
        }
        Ok(builder.finish(route, route_metrics))
    }
}

/// Lays out phases one motion at a time, keeping the body pose, the feet and the pair whose
/// turn it is to swing.
pub(super) struct Builder<'a> {
    robot: &'a Robot,
    params: &'a GaitParams,
    nominal_m: [Vec3; 4],
    initial_pose: BodyPose,
    pose: BodyPose,
    feet_m: [[f64; 2]; 4],
    next_swing: Pair,
    time_s: f64,
    phases: Vec<Phase>,
    schedule: Vec<ScheduleEntry>,
}

impl<'a> Builder<'a> {
    /// A builder with the robot standing nominally at `pose`, `first_swing` to swing first.
    pub(super) fn new(
        robot: &'a Robot,
        params: &'a GaitParams,
        pose: BodyPose,
        first_swing: Pair,
    ) -> Result<Self, GaitError> {
        params.validate()?;
        let nominal_m = Leg::ALL.map(|leg| robot.nominal_foot_m(leg));
        let mut builder = Self {
            robot,
            params,
            nominal_m,
            initial_pose: pose,
            pose,
            feet_m: [[0.0; 2]; 4],
            next_swing: first_swing,
            time_s: 0.0,
            phases: Vec::new(),
            schedule: Vec::new(),
        };
        builder.feet_m = builder.nominal_feet_m(&pose);
        Ok(builder)
    }

    /// The world `[x, y]` of each nominal foot for the body at `pose`.
    fn nominal_feet_m(&self, pose: &BodyPose) -> [[f64; 2]; 4] {
        let world_from_body = pose.world_from_body();
        self.nominal_m.map(|foot| {
            let p = world_from_body.apply(foot);
            [p.x, p.y]
        })
    }

    /// Appends one phase: `swing` (if any) moves its feet to `targets_m`, the body moves to
    /// `body_end`; the X/Y split of the swing uses the frame at heading `frame_yaw_rad`.
    fn push_phase(
        &mut self,
        swing: Option<Pair>,
        body_end: BodyPose,
        frame_yaw_rad: f64,
        targets_m: &[[f64; 2]; 4],
        swing_s: f64,
        duration_s: f64,
    ) {
        let (sin, cos) = frame_yaw_rad.sin_cos();
        let mut feet_end_m = self.feet_m;
        let mut split_m = [[[0.0; 2]; 2]; 4];
        for leg in Leg::ALL {
            if !swing.is_some_and(|pair| pair.contains(leg)) {
                continue;
            }
            let i = leg.index();
            let [dx, dy] = [
                targets_m[i][0] - self.feet_m[i][0],
                targets_m[i][1] - self.feet_m[i][1],
            ];
            let forward = cos * dx + sin * dy;
            let lateral = -sin * dx + cos * dy;
            split_m[i] = [
                [cos * forward, sin * forward],
                [-sin * lateral, cos * lateral],
            ];
            feet_end_m[i] = targets_m[i];
        }
        self.phases.push(Phase {
            start_s: self.time_s,
            swing_s,
            duration_s,
            swing,
            body_start: self.pose,
            body_end,
            feet_start_m: self.feet_m,
            feet_end_m,
            split_m,
        });
        self.time_s += duration_s;
        self.pose = body_end;
        self.feet_m = feet_end_m;
        if let Some(pair) = swing {
            self.next_swing = pair.other();
        }
    }

    /// Fails if `phases` more phases would exceed [`MAX_PHASES`].
    fn reserve(&self, phases: f64) -> Result<(), GaitError> {
        if self.phases.len() as f64 + phases > MAX_PHASES as f64 {
            return Err(GaitError::TooManyPhases { max: MAX_PHASES });
        }
        Ok(())
    }

    /// A trot phase of the pair whose turn it is.
    fn push_swing(&mut self, body_end: BodyPose, frame_yaw_rad: f64, targets_m: &[[f64; 2]; 4]) {
        let pair = self.next_swing;
        let (swing_s, duration_s) = (self.params.swing_s, self.params.phase_s());
        self.push_phase(
            Some(pair),
            body_end,
            frame_yaw_rad,
            targets_m,
            swing_s,
            duration_s,
        );
    }

    /// Runs `lay_out` and records its phases as one schedule entry.
    fn entry(&mut self, motion: Motion, lay_out: impl FnOnce(&mut Self)) {
        let (start_s, body_start, first) = (self.time_s, self.pose, self.phases.len());
        lay_out(self);
        self.schedule.push(ScheduleEntry {
            motion,
            start_s,
            end_s: self.time_s,
            body_start,
            body_end: self.pose,
            phases: first..self.phases.len(),
        });
    }

    /// A straight walk of `distance_m` along the current heading, from and to the nominal
    /// stance, with strides of at most `max_stride_m` (the gait's `stride_m`, or less on
    /// costly terrain). With k = ⌈2L/S⌉ and stride s = 2L/k it has k + 1 phases: the body advances s/4,
    /// then s/2 per phase, then s/4; each swing foot lands at its nominal place for the body
    /// s/4 ahead of the touch-down pose, but never beyond the walk's end — so the first and last
    /// swings are half steps (s/2), the others whole steps (s), and the walk ends nominal.
    pub(super) fn walk(&mut self, distance_m: f64, max_stride_m: f64) -> Result<(), GaitError> {
        if distance_m <= 1e-9 {
            return Ok(());
        }
        let half_steps = (2.0 * distance_m / max_stride_m - 1e-9).ceil().max(1.0);
        self.reserve(half_steps + 1.0)?;
        let stride_m = 2.0 * distance_m / half_steps;
        let motion = Motion::Walk {
            distance_m,
            stride_m,
        };
        self.entry(motion, |builder| {
            let origin = builder.pose;
            let phases = half_steps as usize + 1;
            for j in 1..=phases {
                let body_at_m = if j < phases {
                    stride_m / 4.0 + (j - 1) as f64 * stride_m / 2.0
                } else {
                    distance_m
                };
                let foot_for_m = (body_at_m + stride_m / 4.0).min(distance_m);
                let targets_m = builder.nominal_feet_m(&origin.moved(foot_for_m, 0.0, 0.0));
                let body_end = origin.moved(body_at_m, 0.0, 0.0);
                builder.push_swing(body_end, origin.yaw_rad, &targets_m);
            }
        });
        Ok(())
    }

    /// One steering cycle (SPEC §6.3): with `T = [R(θ) | (d, e)]` the new body pose, every foot
    /// swings to its nominal place in the new frame, `Δp_i = R(θ)·p_i + (d, e) − p_i` in the
    /// old one. The first pair swings while the body covers half of T under the second pair;
    /// then the second pair swings while the body covers the rest under the first.
    pub(super) fn steer(&mut self, turn_rad: f64, forward_m: f64, lateral_m: f64) {
        let motion = Motion::Steer {
            turn_rad,
            forward_m,
            lateral_m,
        };
        if turn_rad != 0.0 {
            self.next_swing = Pair::leading_turn(turn_rad);
        }
        self.entry(motion, |builder| {
            let origin = builder.pose;
            let halfway = origin.moved(forward_m / 2.0, lateral_m / 2.0, turn_rad / 2.0);
            let end = origin.moved(forward_m, lateral_m, turn_rad);
            let targets_m = builder.nominal_feet_m(&end);
            builder.push_swing(halfway, origin.yaw_rad, &targets_m);
            builder.push_swing(end, origin.yaw_rad, &targets_m);
        });
    }

    /// The heading change `turn_rad` as `n = ⌈|Δψ|/θ_max⌉` steering cycles of `Δψ/n`: in place,
    /// or along an arc of radius `radius_m` (each cycle's chord, `2ρ·sin(θ/2)`, leaves at θ/2
    /// to the heading).
    pub(super) fn turn(&mut self, turn_rad: f64, radius_m: f64) -> Result<(), GaitError> {
        let cycles = turn_cycles(turn_rad, self.params);
        self.reserve(2.0 * cycles)?;
        if cycles == 0.0 {
            return Ok(());
        }
        let step_rad = turn_rad / cycles;
        let chord_m = 2.0 * radius_m * (step_rad.abs() / 2.0).sin();
        let (sin, cos) = (step_rad / 2.0).sin_cos();
        for _ in 0..cycles as usize {
            self.steer(step_rad, chord_m * cos, chord_m * sin);
        }
        Ok(())
    }

    /// The pair whose turn it is lifts its feet and puts them back where they were.
    pub(super) fn step_in_place(&mut self) {
        self.entry(Motion::StepInPlace, |builder| {
            let (pose, feet_m) = (builder.pose, builder.feet_m);
            builder.push_swing(pose, pose.yaw_rad, &feet_m);
        });
    }

    /// All four feet stand for `duration_s`.
    pub(super) fn stand(&mut self, duration_s: f64) {
        self.entry(Motion::Stand, |builder| {
            let (pose, feet_m) = (builder.pose, builder.feet_m);
            builder.push_phase(None, pose, pose.yaw_rad, &feet_m, duration_s, duration_s);
        });
    }

    /// The finished plan, following `route`.
    pub(super) fn finish(
        self,
        route: Vec<Waypoint>,
        route_metrics: Option<PathMetrics>,
    ) -> GaitPlan {
        let initial_feet_m = self.nominal_feet_m(&self.initial_pose);
        GaitPlan {
            robot: self.robot.clone(),
            params: *self.params,
            initial_pose: self.initial_pose,
            initial_feet_m,
            phases: self.phases,
            schedule: self.schedule,
            route,
            route_metrics,
        }
    }
}

/// How many steering cycles a heading change takes: `⌈|Δψ|/θ_max⌉` (none for no change), as a
/// float so a huge turn can be refused before it is counted out.
pub(super) fn turn_cycles(turn_rad: f64, params: &GaitParams) -> f64 {
    if turn_rad.abs() <= 1e-12 {
        return 0.0;
    }
    (turn_rad.abs() / params.max_turn_rad() - 1e-9)
        .ceil()
        .max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Robot {
        Robot::builtin().unwrap()
    }

    fn start(robot: &Robot) -> BodyPose {
        BodyPose {
            x_m: 1.0,
            y_m: 2.0,
            z_m: robot.nominal_height_m,
            yaw_rad: 0.3,
        }
    }

    fn planar_distance(a: &BodyPose, b: &BodyPose) -> f64 {
        (b.x_m - a.x_m).hypot(b.y_m - a.y_m)
    }

    /// How far each foot is from its nominal place for the body at `pose`, in metres.
    fn off_nominal_m(builder: &Builder<'_>, feet_m: &[[f64; 2]; 4], pose: &BodyPose) -> f64 {
        let nominal = builder.nominal_feet_m(pose);
        (0..4)
            .map(|i| (feet_m[i][0] - nominal[i][0]).hypot(feet_m[i][1] - nominal[i][1]))
            .fold(0.0, f64::max)
    }

    #[test]
    fn every_steering_cycle_leads_with_the_pair_whose_front_foot_moves_outwards() {
        let robot = robot();
        let params = GaitParams::default();
        for (turn_rad, leading) in [(1.2, Pair::LfRh), (-1.2, Pair::RfLh)] {
            for first in [Pair::LfRh, Pair::RfLh] {
                let mut builder = Builder::new(&robot, &params, start(&robot), first).unwrap();
                builder.walk(0.5, params.stride_m).unwrap();
                builder.turn(turn_rad, 0.0).unwrap();
                let plan = builder.finish(Vec::new(), None);
                let steering = plan
                    .schedule()
                    .iter()
                    .filter(|entry| matches!(entry.motion, Motion::Steer { .. }));
                for entry in steering {
                    let swings: Vec<_> = plan.phases()[entry.phases.clone()]
                        .iter()
                        .map(|phase| phase.swing)
                        .collect();
                    assert_eq!(swings, [Some(leading), Some(leading.other())]);
                }
                // The leading front foot moves outwards: left for a left turn.
                let cycle = &plan.phases()[plan.schedule()[1].phases.start];
                let front = leading.legs()[0];
                let [from, to] = [
                    cycle.feet_start_m[front.index()],
                    cycle.feet_end_m[front.index()],
                ];
                let (sin, cos) = cycle.body_start.yaw_rad.sin_cos();
                let left_m = -sin * (to[0] - from[0]) + cos * (to[1] - from[1]);
                assert!(
                    left_m * turn_rad > 0.0,
                    "{front} moved {left_m} m to the left"
                );
            }
        }
    }

    #[test]
    fn straight_cycles_advance_one_stride_with_half_steps_at_both_ends() {
        let robot = robot();
        let params = GaitParams::default();
        let stride_m = params.stride_m;
        let mut builder = Builder::new(&robot, &params, start(&robot), Pair::LfRh).unwrap();
        builder.walk(2.0, params.stride_m).unwrap();
        assert!(off_nominal_m(&builder, &builder.feet_m, &builder.pose) < 1e-12);
        let plan = builder.finish(Vec::new(), None);
        let phases = plan.phases();
        assert_eq!(phases.len(), 2 * 8 + 1);
        let advance = |phase: &Phase| planar_distance(&phase.body_start, &phase.body_end);
        assert!((advance(&phases[0]) - stride_m / 4.0).abs() < 1e-12);
        assert!((advance(&phases[16]) - stride_m / 4.0).abs() < 1e-12);
        for cycle in phases[1..16].chunks(2).filter(|c| c.len() == 2) {
            assert!((advance(&cycle[0]) + advance(&cycle[1]) - stride_m).abs() < 1e-12);
        }
        let walked = planar_distance(&plan.initial_pose(), &plan.final_pose());
        assert!((walked - 2.0).abs() < 1e-12);
        assert!((plan.final_pose().yaw_rad - 0.3).abs() < 1e-15);
        // Swing feet move half a stride on the first and last phase, a stride in between.
        for (index, phase) in phases.iter().enumerate() {
            let leg = phase.swing.unwrap().legs()[0].index();
            let [a, b] = [phase.feet_start_m[leg], phase.feet_end_m[leg]];
            let step_m = (b[0] - a[0]).hypot(b[1] - a[1]);
            let expected_m = if index == 0 || index == 16 {
                stride_m / 2.0
            } else {
                stride_m
            };
            assert!(
                (step_m - expected_m).abs() < 1e-12,
                "phase {index}: {step_m}"
            );
            let pair = if index % 2 == 0 {
                Pair::LfRh
            } else {
                Pair::RfLh
            };
            assert_eq!(phase.swing, Some(pair));
        }
        assert_eq!(plan.duration_s(), 17.0 * params.phase_s());
    }

    #[test]
    fn steering_cycles_turn_by_n_theta_and_return_every_foot_to_nominal() {
        let robot = robot();
        let params = GaitParams::default();
        let theta_rad = params.max_turn_rad();
        for (forward_m, lateral_m) in [(0.0, 0.0), (0.2, 0.04)] {
            let origin = start(&robot);
            let mut builder = Builder::new(&robot, &params, origin, Pair::LfRh).unwrap();
            for cycle in 1..=4 {
                let before = builder.pose;
                let feet_before = builder.feet_m;
                builder.steer(theta_rad, forward_m, lateral_m);
                let yaw_rad = builder.pose.yaw_rad - origin.yaw_rad;
                assert!((yaw_rad - f64::from(cycle) * theta_rad).abs() < 1e-12);
                assert!(off_nominal_m(&builder, &builder.feet_m, &builder.pose) < 1e-12);
                // Each foot moved by Δp = R(θ)·p + (d, e) − p in the old body frame.
                let old_from_world = before.body_from_world();
                for leg in Leg::ALL {
                    let i = leg.index();
                    let to_old = |[x, y]: [f64; 2]| old_from_world.apply(Vec3::new(x, y, 0.0));
                    let moved = to_old(builder.feet_m[i]) - to_old(feet_before[i]);
                    let p = robot.nominal_foot_m(leg);
                    let (sin, cos) = theta_rad.sin_cos();
                    let dx = cos * p.x - sin * p.y + forward_m - p.x;
                    let dy = sin * p.x + cos * p.y + lateral_m - p.y;
                    assert!((moved.x - dx).abs() < 1e-12 && (moved.y - dy).abs() < 1e-12);
                }
            }
            let plan = builder.finish(Vec::new(), None);
            assert_eq!(plan.steering_cycles(), 4);
            // Each cycle: first pair swings while the body covers half the transform.
            let first = &plan.phases()[0];
            assert!(
                (first.body_end.yaw_rad - first.body_start.yaw_rad - theta_rad / 2.0).abs() < 1e-12
            );
        }
    }

    #[test]
    fn a_turn_becomes_equal_cycles_of_at_most_theta_max() {
        let robot = robot();
        let params = GaitParams::default();
        let mut builder = Builder::new(&robot, &params, start(&robot), Pair::LfRh).unwrap();
        builder.turn(-100f64.to_radians(), 0.0).unwrap();
        let plan = builder.finish(Vec::new(), None);
        assert_eq!(plan.steering_cycles(), 5);
        for entry in plan.schedule() {
            let Motion::Steer { turn_rad, .. } = entry.motion else {
                panic!("{entry:?}");
            };
            assert!((turn_rad + 20f64.to_radians()).abs() < 1e-12);
        }
        assert!((plan.final_pose().yaw_rad - (0.3 - 100f64.to_radians())).abs() < 1e-12);
    }

    #[test]
    fn plans_beyond_the_phase_budget_are_refused() {
        let robot = robot();
        let params = GaitParams::default();
        let mut builder = Builder::new(&robot, &params, start(&robot), Pair::LfRh).unwrap();
        assert_eq!(
            builder.turn(1e9, 0.0),
            Err(GaitError::TooManyPhases { max: MAX_PHASES })
        );
        assert!(builder.walk(1e9, params.stride_m).is_err());
        assert!(builder.phases.is_empty());
    }
}
