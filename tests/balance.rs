//! The balance controller on the support diagonal (`sim/balance.rs`): with it the shipped URDF
//! robots take the paper's steering turn within 95–105 % of the commanded yaw over the corners
//! of the kp × friction ensemble, upright; without it the Go1 under-turns as it did; and the
//! first record of a run shows the feet that stand on the ground in contact.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

mod common;

use diaco::gait::GaitPlan;
use diaco::gait::preset::{self, Preset};
use diaco::robot::{Robot, ShippedRobot};
use diaco::sim::{BalanceMode, SimConfig, Status, simulate};

/// The steering preset of `robot`, planned as `diaco simulate --preset steering --robot` plans
/// it: stride and step height scaled to its legs.
fn steering(robot: &Robot) -> GaitPlan {
    let params = Preset::Steering.params().scaled_for(robot);
    preset::steering(robot, &params, preset::STEERING_TURN_DEG.to_radians()).unwrap()
}

/// A shipped robot by its key.
fn shipped(key: &str) -> Robot {
    ShippedRobot::find(key).unwrap().load().unwrap()
}

/// Checks the steering figure of `key` over the corners of the ensemble: completed, tilted less
/// than 12°, the mean within 95–105 % and every corner within 90–110 %.
fn turns_as_commanded(key: &str) {
    let plan = steering(&shipped(key));
    let summaries = common::steering_corners(&plan, SimConfig::default());
    common::assert_turns_in_band(key, &summaries, 12.0);
}

#[test]
fn a_balanced_go1_turns_95_to_105_percent_of_the_steering_preset() {
    turns_as_commanded("go1");
}

#[test]
fn a_balanced_a1_turns_95_to_105_percent_of_the_steering_preset() {
    turns_as_commanded("a1");
}

#[test]
fn a_balanced_anymal_c_turns_95_to_105_percent_of_the_steering_preset() {
    turns_as_commanded("anymal_c");
}

#[test]
fn without_balance_the_go1_falls_onto_its_swinging_feet_and_under_turns() {
    let plan = steering(&shipped("go1"));
    let config = SimConfig {
        balance: BalanceMode::Off,
        ..SimConfig::default()
    };
    let summary = simulate(&plan, None, &config, &mut |_| {}).unwrap().summary;
    assert_eq!(summary.status, Status::Completed);
    assert!(summary.max_tilt_deg > 12.0, "{summary:?}");
    assert!(summary.yaw_ratio_percent.unwrap() < 95.0, "{summary:?}");
}

#[test]
fn the_balance_leaves_our_robot_alone_unless_it_is_switched_on_for_every_robot() {
    let robot = Robot::builtin().unwrap();
    // One cycle of the steering preset.
    let one_cycle = (preset::STEERING_TURN_DEG / 4.0).to_radians();
    let plan = preset::steering(&robot, &Preset::Steering.params(), one_cycle).unwrap();
    let run = |balance| {
        let config = SimConfig {
            balance,
            duration_s: 4.0,
            ..SimConfig::default()
        };
        simulate(&plan, None, &config, &mut |_| {}).unwrap().records
    };
    let unbalanced = run(BalanceMode::Off);
    assert_eq!(run(BalanceMode::Urdf), unbalanced);
    let balanced = run(BalanceMode::On);
    // Balanced, our robot barely tilts while a pair swings (unbalanced it leans to 15°).
    let tilt_deg = |records: &[diaco::sim::Record]| {
        records
            .iter()
            .map(|r| r.roll_rad.abs().max(r.pitch_rad.abs()).to_degrees())
            .fold(0.0, f64::max)
    };
    assert!(tilt_deg(&balanced) < 2.0, "{}", tilt_deg(&balanced));
    assert!(tilt_deg(&unbalanced) > 5.0);
}

#[test]
fn the_first_record_shows_the_feet_standing_on_the_ground() {
    for robot in [Robot::builtin().unwrap(), shipped("go1")] {
        let plan = steering(&robot);
        let config = SimConfig {
            duration_s: 0.05,
            ..SimConfig::default()
        };
        let records = simulate(&plan, None, &config, &mut |_| {}).unwrap().records;
        // At t = 0 every foot stands where the plan puts it, on the ground.
        assert_eq!(plan.sample_at(0.0).unwrap().contact, [true; 4]);
        assert_eq!(records[0].t_s, 0.0);
        assert_eq!(records[0].foot_contact, [true; 4], "{}", robot.title());
    }
}
