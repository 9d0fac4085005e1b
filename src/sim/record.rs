//! What a run records (SPEC §7, at `record_hz` ≥ 50 Hz) and the summary computed from it.

use serde::Serialize;

use super::SimConfig;
use crate::gait::{GaitPlan, Motion};
use crate::robot::JointAngles;

/// One recorded instant. Per-leg arrays are in [`crate::robot::Leg::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Record {
    /// Simulated time in seconds.
    pub t_s: f64,
    /// Body position in world metres.
    pub body_m: [f64; 3],
    /// Body roll (about x), radians.
    pub roll_rad: f64,
    /// Body pitch (about y), radians.
    pub pitch_rad: f64,
    /// Body heading, radians, unwrapped from the start.
    pub yaw_rad: f64,
    /// Yaw rate (world z angular velocity), rad/s.
    pub yaw_rate_rad_per_s: f64,
    /// Whole-robot centre of mass, world metres.
    pub com_m: [f64; 3],
    /// Whether each foot touches the ground.
    pub foot_contact: [bool; 4],
    /// Joint targets sent to the motors.
    pub target: [JointAngles; 4],
    /// Joint angles measured.
    pub measured: [JointAngles; 4],
    /// Joint speeds measured, rad/s, per leg in [`crate::robot::Joint::ALL`] order.
    pub joint_velocity_rad_per_s: [[f64; 3]; 4],
    /// The torque of each joint's motor, N·m, per leg in [`crate::robot::Joint::ALL`] order:
    /// the force-based position motor's spring-damper `kp·(target − q) − kd·q̇` at the
    /// record, limited to the joint's torque (rapier reports no impulse of a multibody motor);
    /// 0 with the motors off.
    pub joint_effort_n_m: [[f64; 3]; 4],
    /// How many non-foot parts of the robot touch an obstacle.
    pub obstacle_contacts: u32,
    /// Distance of the CoM from the planned path (or, without a path, from the planned body
    /// position), metres, in the ground plane.
    pub path_deviation_m: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The whole plan (or the requested horizon) was simulated.
    Completed,
    /// The body fell: its height dropped below half the nominal height or it tilted beyond 45°.
    Fell,
    /// The physics produced a non-finite state.
    NonFinite,
    /// The caller stopped the run before its end (the app's Cancel).
    Stopped,
}

/// Commanded and achieved yaw of one steering cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleYaw {
    /// When the cycle starts, seconds.
    pub start_s: f64,
    /// When it ends, seconds.
    pub end_s: f64,
    /// The commanded turn, degrees.
    pub commanded_deg: f64,
    /// The body's yaw change over the cycle, degrees (`None` if the run ended before).
    pub achieved_deg: Option<f64>,
}

/// The final body pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinalPose {
    /// World x, metres.
    pub x_m: f64,
    /// World y, metres.
    pub y_m: f64,
    /// Height, metres.
    pub z_m: f64,
    /// Roll, degrees.
    pub roll_deg: f64,
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// Heading (unwrapped), degrees.
    pub yaw_deg: f64,
}

/// The time the robot spent over one terrain class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TerrainTime {
    /// The class's name (`floor`, `mud`, … or `cost N`).
    pub class: String,
    /// Its cost.
    pub cost: u8,
    /// Seconds the CoM spent over cells of this cost.
    pub time_s: f64,
}

/// The summary of a run (the JSON of `diaco simulate --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// How the run ended.
    pub status: Status,
    /// Whether the robot fell.
    pub fell: bool,
    /// Yaw the plan commands over the simulated time, degrees.
    pub commanded_yaw_deg: f64,
    /// Yaw the body turned over the simulated time, degrees.
    pub achieved_yaw_deg: f64,
    /// Achieved over commanded yaw, percent (`None` when less than [`MIN_RATIO_YAW_DEG`] was
    /// commanded: a ratio to a sliver of a turn says nothing).
    pub yaw_ratio_percent: Option<f64>,
    /// Achieved yaw of each steering cycle, degrees.
    pub per_cycle_yaw_deg: Vec<Option<f64>>,
    /// Each steering cycle in detail.
    pub cycles: Vec<CycleYaw>,
    /// Where the body ended.
    pub final_pose: FinalPose,
    /// Largest tilt of the body from upright, degrees.
    pub max_tilt_deg: f64,
    /// Lowest body height, metres.
    pub min_body_height_m: f64,
    /// Highest body height, metres.
    pub max_body_height_m: f64,
    /// The robot's nominal body height, metres.
    pub nominal_height_m: f64,
    /// How many times a non-foot part started touching an obstacle.
    pub obstacle_contacts: u32,
    /// Whether the CoM ended in the goal cell (`None` without a map, or when `duration_s` cut
    /// the run short of the plan's end).
    pub reached_goal: Option<bool>,
    /// Largest CoM distance from the planned path, metres.
    pub max_path_deviation_m: f64,
    /// Mean CoM distance from the planned path, metres.
    pub mean_path_deviation_m: f64,
    /// The time over each terrain class walked on, cheapest first (empty without a map).
    pub time_per_terrain: Vec<TerrainTime>,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
    /// Wall-clock time of the physics loop, seconds.
    pub wall_time_s: f64,
    /// Simulated over wall-clock time.
    pub real_time_factor: f64,
    /// Physics step, seconds.
    pub step_s: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Solver iterations per substep.
    pub solver_iterations: usize,
    /// Physics steps taken.
    pub steps: u64,
}

/// The least commanded yaw, degrees, that the summary gives a percentage of.
pub const MIN_RATIO_YAW_DEG: f64 = 1.0;

impl Summary {
    /// "1 obstacle contact", "0 obstacle contacts": the count in words.
    pub fn obstacle_contacts_text(&self) -> String {
        let plural = if self.obstacle_contacts == 1 { "" } else { "s" };
        format!("{} obstacle contact{plural}", self.obstacle_contacts)
    }

    /// What went wrong with the walk, in words, worst first (empty when the robot walked the
    /// whole plan upright, touched no obstacle and, on a map, ended in the goal cell).
    pub fn failures(&self) -> Vec<String> {
        let mut failures = Vec::new();
        match self.status {
            Status::Fell => failures.push(format!("fell after {:.1} s", self.sim_time_s)),
            Status::NonFinite => failures.push(format!(
                "the physics diverged after {:.1} s",
                self.sim_time_s
            )),
            Status::Completed | Status::Stopped => {}
        }
        if self.obstacle_contacts > 0 {
            failures.push(self.obstacle_contacts_text());
        }
        if self.reached_goal == Some(false) {
            failures.push(format!(
                "goal not reached (ended {:.2} m off the path at most)",
                self.max_path_deviation_m
            ));
        }
        failures
    }
}

/// What the run loop tracked besides the records.
pub(super) struct RunTotals {
    pub terrain_time: Vec<TerrainTime>,
    pub status: Status,
    pub max_tilt_rad: f64,
    pub min_height_m: f64,
    pub max_height_m: f64,
    pub obstacle_onsets: u32,
    pub reached_goal: Option<bool>,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub steps: u64,
}

/// The record nearest to `t_s` (records are in time order).
fn yaw_at(records: &[Record], t_s: f64) -> Option<f64> {
    let end = records.last()?;
    if t_s > end.t_s + 1e-6 {
        return None;
    }
    let i = records.partition_point(|r| r.t_s < t_s);
    let after = records.get(i);
    let before = i.checked_sub(1).and_then(|j| records.get(j));
    match (before, after) {
        (Some(b), Some(a)) if (t_s - b.t_s) < (a.t_s - t_s) => Some(b.yaw_rad),
        (_, Some(a)) => Some(a.yaw_rad),
        (b, None) => b.map(|b| b.yaw_rad),
    }
}

/// The summary of a run of `plan` from its records and totals.
pub(super) fn summarise(
    plan: &GaitPlan,
    records: &[Record],
    totals: &RunTotals,
    config: &SimConfig,
) -> Summary {
    let cycles: Vec<CycleYaw> = plan
        .schedule()
        .iter()
        .filter_map(|entry| match entry.motion {
            Motion::Steer { turn_rad, .. } => Some(CycleYaw {
                start_s: entry.start_s,
                end_s: entry.end_s,
                commanded_deg: turn_rad.to_degrees(),
                achieved_deg: yaw_at(records, entry.end_s)
                    .zip(yaw_at(records, entry.start_s))
                    .map(|(end, start)| (end - start).to_degrees()),
            }),
            _ => None,
        })
        .collect();
    let first = records.first();
    let last = records.last();
    let planned_start = plan.sample_at(0.0).map(|s| s.body.yaw_rad);
    let planned_end = plan.sample_at(totals.sim_time_s).map(|s| s.body.yaw_rad);
    let commanded_yaw_deg = match (planned_start, planned_end) {
        (Ok(start), Ok(end)) => (end - start).to_degrees(),
        _ => 0.0,
    };
    let achieved_yaw_deg = first
        .zip(last)
        .map_or(0.0, |(f, l)| (l.yaw_rad - f.yaw_rad).to_degrees());
    let deviations = records.iter().map(|r| r.path_deviation_m);
    let max_path_deviation_m = deviations.clone().fold(0.0, f64::max);
    let mean_path_deviation_m = if records.is_empty() {
        0.0
    } else {
        deviations.sum::<f64>() / records.len() as f64
    };
    let final_pose = last.map_or(
        FinalPose {
            x_m: 0.0,
            y_m: 0.0,
            z_m: 0.0,
            roll_deg: 0.0,
            pitch_deg: 0.0,
            yaw_deg: 0.0,
        },
        |r| FinalPose {
            x_m: r.body_m[0],
            y_m: r.body_m[1],
            z_m: r.body_m[2],
            roll_deg: r.roll_rad.to_degrees(),
            pitch_deg: r.pitch_rad.to_degrees(),
            yaw_deg: r.yaw_rad.to_degrees(),
        },
    );
    let (substeps, solver_iterations) = config.solver_counts();
    Summary {
        status: totals.status,
        fell: totals.status == Status::Fell,
        commanded_yaw_deg,
        achieved_yaw_deg,
        yaw_ratio_percent: (commanded_yaw_deg.abs() >= MIN_RATIO_YAW_DEG)
            .then(|| 100.0 * achieved_yaw_deg / commanded_yaw_deg),
        per_cycle_yaw_deg: cycles.iter().map(|c| c.achieved_deg).collect(),
        cycles,
        final_pose,
        max_tilt_deg: totals.max_tilt_rad.to_degrees(),
        min_body_height_m: totals.min_height_m,
        max_body_height_m: totals.max_height_m,
        nominal_height_m: plan.robot().nominal_height_m,
        obstacle_contacts: totals.obstacle_onsets,
        reached_goal: totals.reached_goal,
        max_path_deviation_m,
        mean_path_deviation_m,
        time_per_terrain: totals.terrain_time.clone(),
        sim_time_s: totals.sim_time_s,
        wall_time_s: totals.wall_time_s,
        real_time_factor: if totals.wall_time_s > 0.0 {
            totals.sim_time_s / totals.wall_time_s
        } else {
            0.0
        },
        step_s: config.step_s,
        substeps,
        solver_iterations,
        steps: totals.steps,
    }
}
