//! The Rapier3D simulation of the quadruped walking a gait plan (SPEC §7): world, multibody
//! robot, controller, recorder and summary.
//!
//! [`simulate`] builds a fresh world (Z up, gravity −9.81 m/s², ground and the map's obstacles
//! as merged boxes), the robot as a multibody posed at the plan's first sample, then steps at a
//! fixed `step_s`, sending the plan's joint targets (with the feedback's and the balance's
//! corrections, `controller.rs`, `balance.rs`) to force-based position motors. Each step
//! is `substeps` solver substeps of `solver_iterations` PGS iterations each (rapier's
//! `num_solver_iterations` and `num_internal_pgs_iterations`): the multibody's mass matrix is
//! rebuilt and factorised once per substep, so the default of one substep with eight
//! iterations costs about a sixth of eight substeps with one (docs/simulation.md); the stiff
//! foot springs, when on, take four substeps of two. It records
//! at `record_hz` and ends at the plan's end, at `duration_s`, at a fall (body below half the
//! nominal height or tilted beyond 45°) or at a non-finite state — never with a panic. Runs are
//! deterministic: the same inputs give bit-identical records.

mod balance;
mod controller;
mod quadruped;
mod record;
mod urdf_quadruped;
pub mod world;

use std::ops::ControlFlow;
use std::time::Instant;

use rapier3d::prelude::*;
use serde::Serialize;

use crate::gait::{GaitError, GaitPlan};
use crate::map::GridMap;
use crate::map::terrain::{FLOOR_COST, MAX_COST};
use crate::path::Waypoint;
use crate::robot::{Joint, JointAngles, Leg};
use crate::settings::{self, Bounds, Kind, Param, real_param, switch_param};

use controller::{Controller, PlanarPose};
use quadruped::Quadruped;
pub use record::{CycleYaw, FinalPose, Record, Status, Summary, TerrainTime};
use record::{RunTotals, summarise};

/// Two shapes closer than this touch, metres (rapier also keeps predictive contacts a few
/// millimetres apart, which a foot just above the ground is not).
const TOUCH_DISTANCE_M: f32 = 0.001;
/// A tilt beyond this ends the run as a fall, radians (45°).
const FALL_TILT_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// A body below this fraction of the nominal height ends the run as a fall.
const FALL_HEIGHT_FRACTION: f64 = 0.5;
/// A robot part faster than this (m/s, or rad/s turning) means the solver has diverged: the
/// run ends as [`Status::NonFinite`] before the state can become NaN inside rapier.
const DIVERGED_SPEED: f32 = 1000.0;
/// The most physics steps one run may take: the longest gait timeline (500 000 samples at
/// 100 Hz, 5000 s) at the default 1/240 s.
const MAX_STEPS: f64 = 1_200_000.0;

/// The collision shape of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FootShape {
    /// A sphere of the robot file's foot radius (the model's shape).
    Sphere,
    /// A cube whose half side is the foot radius, aligned with the shank: a flat sole, to see
    /// how much the results depend on the contact model.
    Box,
}

/// Which robots the balance controller (`sim/balance.rs`) holds over the support diagonal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BalanceMode {
    /// Robots read from a URDF (the default): our own robot's figures stay those of the
    /// paper's open-loop gait.
    Urdf,
    /// Every robot.
    On,
    /// None.
    Off,
}

/// Every setting of a run, with the names `--set` takes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimConfig {
    /// Fixed physics step, seconds.
    pub step_s: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`): each one rebuilds the
    /// multibody's mass matrix and integrates a fraction of the step. `None`: chosen for the
    /// feet (see [`SimConfig::solver_counts`]).
    pub substeps: Option<usize>,
    /// Projected Gauss–Seidel iterations per substep (rapier's `num_internal_pgs_iterations`).
    /// `None`: chosen for the feet.
    pub solver_iterations: Option<usize>,
    /// Whether rapier may keep a contact pair's points until the bodies moved 5 cm (rapier's
    /// `contact_recycling`; off: every contact is recomputed every step).
    pub contact_recycling: bool,
    /// Motor stiffness, N·m/rad (force-based position motors).
    pub kp: f64,
    /// Motor damping, N·m·s/rad.
    pub kd: f64,
    /// Friction coefficient of the ground, obstacles and robot.
    pub friction: f64,
    /// Recording rate, hertz (at least 50).
    pub record_hz: f64,
    /// Whether the joint motors are on (off: the robot collapses).
    pub motors: bool,
    /// Whether the prismatic spring-damper before each foot is simulated.
    pub foot_spring: bool,
    /// The foot's collision shape.
    pub foot_shape: FootShape,
    /// Whether heading and position feedback re-aims the next phases.
    pub feedback: bool,
    /// Fraction of the pose error the feedback removes per phase.
    pub feedback_gain: f64,
    /// Which robots the balance controller holds over the support diagonal in phases whose
    /// body stays in place (`sim/balance.rs`).
    pub balance: BalanceMode,
    /// The rate at which it removes the angular momentum about the support line, 1/s (`k_L`).
    pub balance_rate_per_s: f64,
    /// The rate at which its body roll brings the centre of mass's lean to the wanted one,
    /// 1/s (`k_θ`).
    pub balance_servo_per_s: f64,
    /// The largest body roll it commands, degrees.
    pub balance_max_deg: f64,
    /// Simulate at most this long, seconds (0: the whole plan).
    pub duration_s: f64,
}

impl Default for SimConfig {
    /// 1/240 s, the solver counts chosen for the feet, no contact recycling, kp 3000, kd 30,
    /// friction 0.9, 60 Hz, motors on, no foot spring, sphere feet, no feedback, balance for
    /// URDF robots (4/s, 10/s, at most 10°).
    fn default() -> Self {
        Self {
            step_s: 1.0 / 240.0,
            substeps: None,
            solver_iterations: None,
            contact_recycling: false,
            kp: 3000.0,
            kd: 30.0,
            friction: 0.9,
            record_hz: 60.0,
            motors: true,
            foot_spring: false,
            foot_shape: FootShape::Sphere,
            feedback: false,
            feedback_gain: 0.5,
            balance: BalanceMode::Urdf,
            balance_rate_per_s: 4.0,
            balance_servo_per_s: 10.0,
            balance_max_deg: 10.0,
            duration_s: 0.0,
        }
    }
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A setting is unknown or out of its range.
    #[error("simulation parameter {name}: {reason}")]
    Parameter {
        /// The setting's name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The plan could not be sampled.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// Rapier refused a joint of the robot.
    #[error("the robot could not be built as a multibody")]
    Build,
}

impl SimConfig {
    /// Substeps and solver iterations per substep that rigid feet get unless set: one substep
    /// of eight iterations (the steering preset turns 100 ± 4 % of its 90°, docs/simulation.md).
    pub const RIGID_FEET_SOLVER: (usize, usize) = (1, 8);
    /// Those foot springs get unless set: four substeps of two iterations, so a substep lasts
    /// about a tenth of the built-in spring's 10 ms period (with one substep the spring is too
    /// stiff for the step and the steering preset turns only 78 %).
    pub const SPRING_FEET_SOLVER: (usize, usize) = (4, 2);

    /// The substeps per step and the solver iterations per substep a run uses: those set, or
    /// those chosen for the feet ([`Self::RIGID_FEET_SOLVER`], [`Self::SPRING_FEET_SOLVER`]).
    pub fn solver_counts(&self) -> (usize, usize) {
        let (substeps, iterations) = if self.foot_spring {
            Self::SPRING_FEET_SOLVER
        } else {
            Self::RIGID_FEET_SOLVER
        };
        (
            self.substeps.unwrap_or(substeps),
            self.solver_iterations.unwrap_or(iterations),
        )
    }

    /// The names `--set` accepts, those of [`SIM_PARAMETERS`].
    pub const NAMES: [&'static str; SIM_PARAMETERS.len()] = settings::names_of(&SIM_PARAMETERS);

    /// Sets one setting from its text form; `Ok(false)` if `name` is not a simulation setting.
    pub fn set(&mut self, name: &str, value: &str) -> Result<bool, SimError> {
        let Some(param) = settings::find(&SIM_PARAMETERS, name) else {
            return Ok(false);
        };
        param
            .set_text(self, value)
            .map_err(|reason| SimError::Parameter {
                name: name.to_owned(),
                reason,
            })?;
        Ok(true)
    }

    /// Whether the balance controller walks `robot`.
    pub fn balances(&self, robot: &crate::robot::Robot) -> bool {
        match self.balance {
            BalanceMode::Urdf => robot.imported.is_some(),
            BalanceMode::On => true,
            BalanceMode::Off => false,
        }
    }

    /// How long a run of `plan` lasts: the plan, or `duration_s` if that is shorter.
    pub fn horizon_s(&self, plan: &GaitPlan) -> f64 {
        if self.duration_s > 0.0 {
            self.duration_s.min(plan.duration_s())
        } else {
            plan.duration_s()
        }
    }

    /// Checks every setting against its range in [`SIM_PARAMETERS`], then the two limits that
    /// depend on the step: recording at most once per step, and at most 1 200 000 steps.
    pub fn validate(&self) -> Result<(), SimError> {
        let refuse = |name: &str, reason: String| {
            Err(SimError::Parameter {
                name: name.to_owned(),
                reason,
            })
        };
        if let Some(param) = settings::first_refused(&SIM_PARAMETERS, self) {
            let value = param.value_text(self);
            return refuse(
                param.name,
                format!("{value} is outside {}", param.allowed()),
            );
        }
        if self.record_hz > 1.0 / self.step_s + 1e-9 {
            return refuse(
                "record_hz",
                format!("{} is outside [50, 1/step_s] Hz", self.record_hz),
            );
        }
        if self.duration_s / self.step_s > MAX_STEPS {
            return refuse(
                "duration_s",
                format!("{} is outside [0, {MAX_STEPS} × step_s] s", self.duration_s),
            );
        }
        Ok(())
    }
}

/// The simulated time, at most `duration_s` (0: the whole plan); the Robot panel's horizon.
pub const DURATION_S: Param<SimConfig> = real_param!(
    duration_s,
    label: "horizon (s)",
    unit: "s",
    bounds: Bounds::at_least(0.0),
    step: 0.5,
    help: "simulate at most this long, s (0: the whole plan). The 1560 s avoidance walk takes minutes; a few seconds give a quick look.",
);

/// Heading and position feedback.
pub const FEEDBACK: Param<SimConfig> = switch_param!(
    feedback,
    label: "Heading and position feedback",
    help: "(ours) at each swing phase part of the body's pose error against the plan (feedback_gain, default half) is removed by moving the support feet. Off in the steering preset, which measures the raw gait.",
);

/// The passive spring-damper before each foot.
pub const FOOT_SPRING: Param<SimConfig> = switch_param!(
    foot_spring,
    label: "Foot springs",
    help: "the paper's passive spring-damper before each foot (20 kN/m, 400 N s/m); off by default, it costs yaw and speed.",
);

/// Every simulation setting: the one place their names, ranges, units and help texts are
/// written down.
pub const SIM_PARAMETERS: [Param<SimConfig>; 18] = [
    real_param!(
        step_s,
        label: "step (s)",
        unit: "s",
        bounds: Bounds::closed(1e-4, 0.02),
        step: 1e-4,
        help: "the fixed physics step, s.",
    ),
    Param {
        name: "substeps",
        label: "substeps",
        unit: "",
        help: "solver substeps per step (rapier's num_solver_iterations), each rebuilding the multibody's mass matrix; unless set 1, or 4 with foot springs.",
        kind: Kind::Count {
            get: |p| p.solver_counts().0,
            set: |p, count| p.substeps = Some(count),
            min: 1,
            max: MAX_SOLVER_COUNT,
        },
    },
    Param {
        name: "solver_iterations",
        label: "solver iterations",
        unit: "",
        help: "projected Gauss–Seidel iterations per substep (rapier's num_internal_pgs_iterations); unless set 8, or 2 with foot springs.",
        kind: Kind::Count {
            get: |p| p.solver_counts().1,
            set: |p, count| p.solver_iterations = Some(count),
            min: 1,
            max: MAX_SOLVER_COUNT,
        },
    },
    switch_param!(
        contact_recycling,
        label: "contact recycling",
        help: "let rapier keep a contact pair's points until the bodies moved 5 cm (off: every contact is recomputed every step).",
    ),
    real_param!(
        kp,
        label: "kp",
        unit: "N·m/rad",
        bounds: Bounds::closed(0.0, 1e6),
        step: 10.0,
        help: "the stiffness of the force-based joint position motors.",
    ),
    real_param!(
        kd,
        label: "kd",
        unit: "N·m·s/rad",
        bounds: Bounds::closed(0.0, 1e4),
        step: 0.5,
        help: "the damping of the joint motors.",
    ),
    real_param!(
        friction,
        label: "friction",
        unit: "",
        bounds: Bounds::closed(0.0, 10.0),
        step: 0.01,
        help: "the friction coefficient of the ground, the obstacles and the robot.",
    ),
    real_param!(
        record_hz,
        label: "record (Hz)",
        unit: "Hz",
        bounds: Bounds::closed(50.0, 10_000.0),
        step: 1.0,
        help: "the recording rate, Hz: at least 50, at most once per physics step.",
    ),
    switch_param!(
        motors,
        label: "motors",
        help: "the joint motors (off: the robot collapses).",
    ),
    FOOT_SPRING,
    Param {
        name: "foot_shape",
        label: "foot shape",
        unit: "",
        help: "the foot's collision shape: a sphere of the robot file's foot radius, or a box of that half side aligned with the shank (a flat sole).",
        kind: Kind::Choice {
            names: &["sphere", "box"],
            get: |p| {
                match p.foot_shape {
                    FootShape::Sphere => "sphere",
                    FootShape::Box => "box",
                }
                .to_owned()
            },
            set: |p, index| p.foot_shape = [FootShape::Sphere, FootShape::Box][index],
        },
    },
    FEEDBACK,
    real_param!(
        feedback_gain,
        label: "feedback gain",
        unit: "",
        bounds: Bounds::closed(0.0, 1.0),
        step: 0.01,
        help: "the fraction of the pose error the feedback removes per phase.",
    ),
    Param {
        name: "balance",
        label: "balance",
        unit: "",
        help: "(ours) which robots are held with the centre of mass over the support diagonal while a pair swings in place (stepping or turning in place), by rolling the body about the support line: urdf (robots read from a URDF, the default), on (every robot) or off (docs/simulation.md, Balance).",
        kind: Kind::Choice {
            names: &["urdf", "on", "off"],
            get: |p| {
                match p.balance {
                    BalanceMode::Urdf => "urdf",
                    BalanceMode::On => "on",
                    BalanceMode::Off => "off",
                }
                .to_owned()
            },
            set: |p, index| {
                p.balance = [BalanceMode::Urdf, BalanceMode::On, BalanceMode::Off][index];
            },
        },
    },
    real_param!(
        balance_rate_per_s,
        label: "balance rate (1/s)",
        unit: "1/s",
        bounds: Bounds::closed(0.5, 50.0),
        step: 0.5,
        help: "k_L: how fast the balance removes the robot's angular momentum about the support line, 1/s (4: about the pendulum's own rate).",
    ),
    real_param!(
        balance_servo_per_s,
        label: "balance servo (1/s)",
        unit: "1/s",
        bounds: Bounds::closed(0.5, 100.0),
        step: 0.5,
        help: "k_θ: how fast the body roll brings the centre of mass's lean across the support line to the one the balance wants, 1/s (10: slower than the joint motors, faster than k_L).",
    ),
    real_param!(
        balance_max_deg,
        label: "balance roll max (°)",
        unit: "°",
        bounds: Bounds::closed(0.0, 30.0),
        step: 0.5,
        help: "the largest roll of the body about the support line the balance commands, degrees.",
    ),
    DURATION_S,
];

/// The most substeps per step, and solver iterations per substep, we accept.
const MAX_SOLVER_COUNT: usize = 100;

/// A finished run: the recorded channels and the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRun {
    /// The records, in time order.
    pub records: Vec<Record>,
    /// The summary.
    pub summary: Summary,
}

/// Whether a contact pair really touches.
fn touches(pair: &ContactPair) -> bool {
    pair.find_deepest_contact()
        .is_some_and(|(_, contact)| contact.dist <= TOUCH_DISTANCE_M)
}

/// The distance from `p` to the polyline through `route`, metres.
fn distance_to_route_m(route: &[Waypoint], p: [f64; 2]) -> f64 {
    route
        .windows(2)
        .map(|pair| {
            let (a, b) = ([pair[0].x_m, pair[0].y_m], [pair[1].x_m, pair[1].y_m]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len_sq = dx * dx + dy * dy;
            let u = if len_sq > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len_sq).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p[0] - a[0] - u * dx).hypot(p[1] - a[1] - u * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// How long the CoM spent over each terrain class of `map`: the time from each record to the
/// next counts for the cell under the earlier one's CoM (off the map: not counted). Classes
/// in order of cost, only those the robot walked on.
fn time_per_terrain(map: &GridMap, records: &[Record]) -> Vec<TerrainTime> {
    let mut seconds = [0.0f64; MAX_COST as usize + 1];
    for pair in records.windows(2) {
        let com = pair[0].com_m;
        if let Some(cell) = map.cell_at_m(com[0], com[1]) {
            seconds[usize::from(map.cost(cell))] += pair[1].t_s - pair[0].t_s;
        }
    }
    (FLOOR_COST..=MAX_COST)
        .filter(|&cost| seconds[usize::from(cost)] > 0.0)
        .map(|cost| TerrainTime {
            class: map.terrain().name_of(cost),
            cost,
            time_s: seconds[usize::from(cost)],
        })
        .collect()
}

/// The torque each force-based position motor applies for `targets` at the measured angles
/// and speeds, N·m: `kp·(target − q) − kd·q̇`, limited to the joint's torque (0 with the
/// motors off).
fn motor_torques(
    robot: &crate::robot::Robot,
    config: &SimConfig,
    targets: &[JointAngles; 4],
    measured: &[JointAngles; 4],
    velocity_rad_per_s: &[[f64; 3]; 4],
) -> [[f64; 3]; 4] {
    std::array::from_fn(|leg| {
        std::array::from_fn(|j| {
            if !config.motors {
                return 0.0;
            }
            let joint = Joint::ALL[j];
            let limit = robot.joint_spec(joint).torque_n_m;
            let error = targets[leg].get(joint) - measured[leg].get(joint);
            (config.kp * error - config.kd * velocity_rad_per_s[leg][j]).clamp(-limit, limit)
        })
    })
}

/// Simulates `plan` on `map` (or on flat ground), calling `progress` with the simulated time
/// at every record.
pub fn simulate(
    plan: &GaitPlan,
    map: Option<&GridMap>,
    config: &SimConfig,
    progress: &mut dyn FnMut(f64),
) -> Result<SimRun, SimError> {
    simulate_with(plan, map, config, &mut |record| {
        progress(record.t_s);
        ControlFlow::Continue(())
    })
}

/// Simulates like [`simulate`], handing each record to `on_record` as soon as it is taken (the
/// app streams them to its plots). `ControlFlow::Break` stops the run at that record with
/// [`Status::Stopped`]; what was recorded until then is returned and summarised.
pub fn simulate_with(
    plan: &GaitPlan,
    map: Option<&GridMap>,
    config: &SimConfig,
    on_record: &mut dyn FnMut(&Record) -> ControlFlow<()>,
) -> Result<SimRun, SimError> {
    config.validate()?;
    if config.horizon_s(plan) / config.step_s > MAX_STEPS {
        return Err(SimError::Parameter {
            name: "step_s".to_owned(),
            reason: format!(
                "a {:.1} s run at {} s per step takes more than {MAX_STEPS} steps",
                config.horizon_s(plan),
                config.step_s
            ),
        });
    }
    let robot = plan.robot();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    let parameters = &mut world.integration_parameters;
    parameters.dt = config.step_s as f32;
    (
        parameters.num_solver_iterations,
        parameters.num_internal_pgs_iterations,
    ) = config.solver_counts();
    parameters.contact_recycling = config.contact_recycling;
    let scene = world::build_scene(&mut world, map, config.friction);
    let start = plan.sample_at(0.0)?;
    let quadruped = Quadruped::build(&mut world, robot, start.body, &start.joints, config)
        .ok_or(SimError::Build)?;
    let mut controller = Controller::new(plan, config);
    if let Some(balance) = controller.balance_mut() {
        // The feet move under the centre of mass before the first step.
        balance.centre_under(quadruped.com_in_body_m(&world));
        let start_pose = PlanarPose {
            x_m: start.body.x_m,
            y_m: start.body.y_m,
            yaw_rad: start.body.yaw_rad,
        };
        let q0 = controller.targets(&start, start_pose, None);
        quadruped.pose_joints(&mut world, &q0);
    }
    let end_s = config.horizon_s(plan);
    let steps = (end_s / config.step_s).round() as u64;
    let record_every = ((1.0 / (config.step_s * config.record_hz)).floor() as u64).max(1);
    let nominal_m = robot.nominal_height_m;
    // Reserve for the whole run, but never more than an hour of records up front.
    let expected_records = (steps / record_every + 1).min((3600.0 * config.record_hz) as u64);
    let mut records = Vec::with_capacity(expected_records as usize);
    let mut totals = RunTotals {
        terrain_time: Vec::new(),
        status: Status::Completed,
        max_tilt_rad: 0.0,
        min_height_m: f64::INFINITY,
        max_height_m: f64::NEG_INFINITY,
        obstacle_onsets: 0,
        reached_goal: None,
        sim_time_s: 0.0,
        wall_time_s: 0.0,
        steps: 0,
    };
    let mut touching = vec![false; quadruped.parts.len()];
    let mut yaw_unwrapped_rad = start.body.yaw_rad;
    let clock = Instant::now();
    for step in 0..=steps {
        let t_s = step as f64 * config.step_s;
        let Some(body) = world.bodies.get(quadruped.body) else {
            return Err(SimError::Build);
        };
        let position = body.translation();
        let rotation = *body.rotation();
        let (yaw, pitch, roll) = rotation.to_euler(glam::EulerRot::ZYX);
        let up = rotation * Vector::Z;
        let tilt_rad = f64::from(up.z.clamp(-1.0, 1.0)).acos();
        let yaw_rate = f64::from(body.angvel().z);
        yaw_unwrapped_rad += crate::path::wrap_angle_rad(f64::from(yaw) - yaw_unwrapped_rad);
        let z_m = f64::from(position.z);
        // Every body, this one included: a position, rotation or speed that is not finite or
        // past any physical speed.
        if quadruped.diverged(&world, DIVERGED_SPEED) {
            totals.status = Status::NonFinite;
            break;
        }
        totals.max_tilt_rad = totals.max_tilt_rad.max(tilt_rad);
        totals.min_height_m = totals.min_height_m.min(z_m);
        totals.max_height_m = totals.max_height_m.max(z_m);
        let sample = plan.sample_at(t_s)?;
        let actual = PlanarPose {
            x_m: f64::from(position.x),
            y_m: f64::from(position.y),
            yaw_rad: yaw_unwrapped_rad,
        };
        let support = controller
            .balanced_stance(t_s)
            .map(|stance| quadruped.support_state(&world, stance));
        let targets = controller.targets(&sample, actual, support.as_ref());
        let fell = z_m < FALL_HEIGHT_FRACTION * nominal_m || tilt_rad > FALL_TILT_RAD;
        if step % record_every == 0 || fell || step == steps {
            let com_m = quadruped.centre_of_mass_m(&world);
            let mut obstacle_contacts = 0;
            for (part, was) in quadruped.parts.iter().zip(touching.iter_mut()) {
                let now = world.narrow_phase.contact_pairs_with(*part).any(|pair| {
                    let other = if pair.collider1 == *part {
                        pair.collider2
                    } else {
                        pair.collider1
                    };
                    touches(pair) && scene.obstacles.contains(&other)
                });
                if now && !*was {
                    totals.obstacle_onsets += 1;
                }
                obstacle_contacts += u32::from(now);
                *was = now;
            }
            let foot_contact = Leg::ALL.map(|leg| {
                if step == 0 {
                    // Nothing has been stepped yet, so the narrow phase knows no contact.
                    quadruped.foot_within(&world, leg, scene.ground, TOUCH_DISTANCE_M)
                } else {
                    world
                        .narrow_phase
                        .contact_pair(quadruped.feet[leg.index()], scene.ground)
                        .is_some_and(touches)
                }
            });
            let com_xy = [com_m[0], com_m[1]];
            let path_deviation_m = if plan.route().len() >= 2 {
                distance_to_route_m(plan.route(), com_xy)
            } else {
                (com_xy[0] - sample.body.x_m).hypot(com_xy[1] - sample.body.y_m)
            };
            let measured = quadruped.joint_angles(&world);
            let joint_velocity_rad_per_s = quadruped.joint_velocities(&world);
            let joint_effort_n_m = motor_torques(
                robot,
                config,
                &targets,
                &measured,
                &joint_velocity_rad_per_s,
            );
            records.push(Record {
                t_s,
                body_m: [actual.x_m, actual.y_m, z_m],
                roll_rad: f64::from(roll),
                pitch_rad: f64::from(pitch),
                yaw_rad: yaw_unwrapped_rad,
                yaw_rate_rad_per_s: yaw_rate,
                com_m,
                foot_contact,
                target: targets,
                measured,
                joint_velocity_rad_per_s,
                joint_effort_n_m,
                obstacle_contacts,
                path_deviation_m,
            });
            if records.last().is_some_and(|r| on_record(r).is_break()) {
                totals.status = Status::Stopped;
            }
        }
        totals.sim_time_s = t_s;
        if fell {
            totals.status = Status::Fell;
            break;
        }
        if step == steps || totals.status == Status::Stopped {
            break;
        }
        quadruped.set_targets(&mut world, &targets, config);
        world.step();
        totals.steps += 1;
    }
    totals.wall_time_s = clock.elapsed().as_secs_f64();
    // The goal is judged at the end of the plan: a run cut short by `duration_s` says nothing.
    let whole_plan = config.horizon_s(plan) >= plan.duration_s();
    totals.reached_goal = map.filter(|_| whole_plan).map(|map| {
        records
            .last()
            .and_then(|r| map.cell_at_m(r.com_m[0], r.com_m[1]))
            == Some(map.goal())
    });
    totals.terrain_time = map.map_or_else(Vec::new, |map| time_per_terrain(map, &records));
    let summary = summarise(plan, &records, &totals, config);
    Ok(SimRun { records, summary })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Cell;

    /// A record at time `t_s` with the CoM at `(x, y)`, everything else at rest.
    fn record_at(t_s: f64, x_m: f64, y_m: f64) -> Record {
        Record {
            t_s,
            body_m: [x_m, y_m, 0.3],
            roll_rad: 0.0,
            pitch_rad: 0.0,
            yaw_rad: 0.0,
            yaw_rate_rad_per_s: 0.0,
            com_m: [x_m, y_m, 0.3],
            foot_contact: [true; 4],
            target: Default::default(),
            measured: Default::default(),
            joint_velocity_rad_per_s: [[0.0; 3]; 4],
            joint_effort_n_m: [[0.0; 3]; 4],
            obstacle_contacts: 0,
            path_deviation_m: 0.0,
        }
    }

    #[test]
    fn time_is_counted_per_terrain_class_under_the_centre_of_mass() {
        let mut map = GridMap::new("t", 3, 1).unwrap();
        map.set_cost(Cell::new(1, 0), 5).unwrap();
        map.set_cost(Cell::new(2, 0), 6).unwrap();
        // 1 s over floor, 2 s over mud, 0.5 s over the unnamed cost 6; the last record ends.
        let records = [
            record_at(0.0, 0.5, 0.5),
            record_at(1.0, 1.2, 0.5),
            record_at(2.0, 1.8, 0.5),
            record_at(3.0, 2.5, 0.5),
            record_at(3.5, 2.6, 0.5),
        ];
        let times = time_per_terrain(&map, &records);
        let seen: Vec<(&str, u8, f64)> = times
            .iter()
            .map(|t| (t.class.as_str(), t.cost, t.time_s))
            .collect();
        assert_eq!(
            seen,
            vec![("floor", 1, 1.0), ("mud", 5, 2.0), ("cost 6", 6, 0.5)]
        );
    }
}
