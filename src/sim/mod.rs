//! The Rapier3D simulation of the quadruped walking a gait plan (SPEC §7): world, multibody
//! robot, controller, recorder and summary.
//!
//! [`simulate`] builds a fresh world (Z up, gravity −9.81 m/s², ground and the map's obstacles
//! as merged boxes), the robot as a multibody posed at the plan's first sample (with the
//! balance on, its feet first moved under the centre of mass), then steps at a fixed `step_s`,
//! sending the plan's joint targets (with the feedback's and the balance's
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
mod config;
mod controller;
mod quadruped;
mod record;
mod urdf_quadruped;
pub mod world;

use std::ops::ControlFlow;
use std::time::Instant;

use rapier3d::prelude::*;

use crate::gait::GaitPlan;
use crate::map::GridMap;
use crate::map::terrain::{FLOOR_COST, MAX_COST};
use crate::path::Waypoint;
use crate::robot::{Joint, JointAngles, Leg};

pub use config::{
    BalanceMode, DURATION_S, FEEDBACK, FOOT_SPRING, FootShape, SIM_PARAMETERS, SimConfig, SimError,
};
use controller::{Controller, PlanarPose};
use quadruped::Quadruped;
pub use record::{CycleYaw, FinalPose, Record, Status, Summary, TerrainTime};
use record::{RunTotals, summarise};

/// Gravity in the world (down −z), m/s²; the balance controller's pendulum falls under it too.
const GRAVITY_M_PER_S2: f64 = 9.81;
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
    config.validate_for(plan)?;
    let robot = plan.robot();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -GRAVITY_M_PER_S2 as f32);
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
            com_m: [x_m, y_m, 0.3],
            foot_contact: [true; 4],
            ..Record::default()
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
