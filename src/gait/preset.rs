//! The paper's two experiments as named presets (SPEC §7.1).

use super::params::GaitParams;
use super::plan::{Builder, GaitPlan};
use super::pose::BodyPose;
use super::{GaitError, Pair};
use crate::robot::Robot;

/// The default total turn of the `steering` preset, in degrees: four cycles of 22.5°.
pub const STEERING_TURN_DEG: f64 = 90.0;

/// A named experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// Paper §5.2: `T_st = T_sw = 2 s`, 20 s: 2 s with LF-RH in support (RF-LH steps in
    /// place, the end of straight walking), four 22.5° steering cycles in place, 2 s standing.
    Steering,
    /// Paper §5.3: `T_st = T_sw = 5 s`, stride 0.25 m, along a planned path on a 20 × 20 map
    /// with 1 m cells.
    Avoidance,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 2] = [Preset::Steering, Preset::Avoidance];

    /// The preset's name on the command line and in files.
    pub const fn name(self) -> &'static str {
        match self {
            Preset::Steering => "steering",
            Preset::Avoidance => "avoidance",
        }
    }

    /// The preset with this name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|preset| preset.name() == name)
    }

    /// The preset's gait parameters.
    pub fn params(self) -> GaitParams {
        match self {
            Preset::Steering => GaitParams::default(),
            Preset::Avoidance => GaitParams {
                swing_s: 5.0,
                stance_s: 5.0,
                stride_m: 0.25,
                ..GaitParams::default()
            },
        }
    }
}

/// The `steering` experiment: one phase of RF-LH stepping in place with LF-RH in support,
/// then `turn_rad` turned in place in steering cycles of at most `θ_max`, then one phase of
/// standing. The robot starts at the world origin facing east.
pub fn steering(robot: &Robot, params: &GaitParams, turn_rad: f64) -> Result<GaitPlan, GaitError> {
    if !turn_rad.is_finite() {
        return Err(GaitError::Parameter {
            name: "turn_deg".to_owned(),
            reason: "must be a finite angle".to_owned(),
        });
    }
    let start = BodyPose {
        z_m: robot.nominal_height_m,
        ..BodyPose::default()
    };
    let mut builder = Builder::new(robot, params, start, Pair::RfLh)?;
    builder.step_in_place();
    builder.turn(turn_rad, 0.0)?;
    builder.stand(params.phase_s());
    Ok(builder.finish(Vec::new(), None))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::{Motion, plan_along_path};
    use crate::map::MoveRule;
    use crate::plan::astar::astar;
    use crate::robot::Leg;

    #[test]
    fn steering_turns_ninety_degrees_in_twenty_seconds_and_ends_nominal() {
        let robot = Robot::builtin().unwrap();
        let params = Preset::Steering.params();
        let plan = steering(&robot, &params, STEERING_TURN_DEG.to_radians()).unwrap();
        assert_eq!(plan.duration_s(), 20.0);
        assert_eq!(plan.steering_cycles(), 4);
        for entry in &plan.schedule()[1..5] {
            assert_eq!(
                entry.motion,
                Motion::Steer {
                    turn_rad: 22.5f64.to_radians(),
                    forward_m: 0.0,
                    lateral_m: 0.0
                }
            );
            assert_eq!(entry.end_s - entry.start_s, 4.0);
        }
        let timeline = plan.timeline().unwrap();
        let last = timeline.last().unwrap();
        assert!((last.body.yaw_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(last.body.x_m.abs() < 1e-12 && last.body.y_m.abs() < 1e-12);
        for leg in Leg::ALL {
            let off = (last.feet_body_m[leg.index()] - robot.nominal_foot_m(leg)).length();
            assert!(off < 1e-12, "{leg}: {off}");
        }
    }

    #[test]
    fn avoidance_walks_the_default_map_from_start_to_goal_within_the_joint_limits() {
        let robot = Robot::builtin().unwrap();
        let map = crate::map::examples::avoidance_map().unwrap();
        assert_eq!(
            (map.width(), map.height(), map.cell_size_m()),
            (20, 20, 1.0)
        );
        let path = astar(&map, map.start(), map.goal(), MoveRule::NoCornerCutting).unwrap();
        let mut params = Preset::Avoidance.params();
        // Joint limits do not depend on the sample rate much; a low rate keeps the test fast.
        params.rate_hz = 10.0;
        let plan = plan_along_path(&robot, &params, &map, &path.cells).unwrap();
        plan.timeline().unwrap();
        let [goal_x, goal_y] = map.centre_m(map.goal());
        let end = plan.final_pose();
        assert!((end.x_m - goal_x).abs() < 1e-9 && (end.y_m - goal_y).abs() < 1e-9);
        let last_yaw = plan.route().last().unwrap().yaw_rad;
        assert!(crate::path::wrap_angle_rad(end.yaw_rad - last_yaw).abs() < 1e-9);
        assert_eq!(plan.phases()[0].swing_s, 5.0);
    }
}
