//! Criterion benchmarks of the gait: planning the `avoidance` preset along the A* path of its
//! built-in 20×20 map (schedule and the whole 100 Hz timeline), the `steering` preset, and the
//! inverse kinematics of one leg.
//!
//! Run with `cargo bench --bench gait`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use diaco::gait::plan_along_path;
use diaco::gait::preset::{self, Preset};
use diaco::map::MoveRule;
use diaco::plan::astar::astar;
use diaco::robot::{Leg, Robot, Vec3};

fn avoidance_plan(c: &mut Criterion) {
    let (Ok(robot), Ok(map)) = (Robot::builtin(), diaco::map::examples::avoidance_map()) else {
        return;
    };
    let Some(path) = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting) else {
        return;
    };
    let params = Preset::Avoidance.params();
    c.bench_function("gait_avoidance_plan_and_timeline", |b| {
        b.iter(|| {
            let plan = plan_along_path(&robot, &params, &map, black_box(&path.cells));
            black_box(plan.and_then(|plan| plan.timeline()))
        });
    });
    let Ok(plan) = plan_along_path(&robot, &params, &map, &path.cells) else {
        return;
    };
    c.bench_function("gait_avoidance_schedule_only", |b| {
        b.iter(|| {
            black_box(plan_along_path(
                &robot,
                &params,
                &map,
                black_box(&path.cells),
            ))
        });
    });
    c.bench_function("gait_avoidance_timeline_only", |b| {
        b.iter(|| black_box(plan.timeline()));
    });
}

fn steering_plan(c: &mut Criterion) {
    let Ok(robot) = Robot::builtin() else { return };
    let params = Preset::Steering.params();
    let turn_rad = preset::STEERING_TURN_DEG.to_radians();
    c.bench_function("gait_steering_plan_and_timeline", |b| {
        b.iter(|| {
            let plan = preset::steering(&robot, &params, black_box(turn_rad));
            black_box(plan.and_then(|plan| plan.timeline()))
        });
    });
}

fn leg_ik(c: &mut Criterion) {
    let Ok(robot) = Robot::builtin() else { return };
    let target = robot.nominal_foot_m(Leg::RF) + Vec3::new(0.05, 0.03, 0.02);
    c.bench_function("leg_ik", |b| {
        b.iter(|| black_box(robot.leg_ik(black_box(Leg::RF), black_box(target))));
    });
}

criterion_group!(benches, avoidance_plan, steering_plan, leg_ik);
criterion_main!(benches);
