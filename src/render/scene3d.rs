//! What the 3D view shows, as plain data with no GPU in it: the ground and grid of a map, its
//! obstacle boxes, the planned path, the CoM trail up to the shown time, the robot's body and
//! legs posed at that time and which feet touch the ground.
//!
//! Coordinates are the simulation's world (SPEC §7): metres, X east, Y north, Z up, the map's
//! south-west corner at the origin. [`Scene3d::new`] makes the still part from a map and a
//! grid path; [`Motion`] (a gait timeline or a simulation log) poses the robot at any time
//! through the leg forward kinematics.

use glam::{DQuat, DVec3, EulerRot};

use crate::gait::GaitSample;
use crate::map::{Cell, GridMap};
use crate::robot::{JointAngles, Leg, Robot, Vec3};
use crate::sim::Record;
use crate::sim::world::{OBSTACLE_HEIGHT_M, merge_obstacles};

/// The most points of a CoM trail drawn; longer trails are thinned evenly.
pub const MAX_TRAIL_POINTS: usize = 2000;

/// An axis-aligned box, world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// The lower corner.
    pub min_m: [f64; 3],
    /// The upper corner.
    pub max_m: [f64; 3],
}

/// The robot at one instant, in world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotPose {
    /// Body centre.
    pub body_m: [f64; 3],
    /// Body roll, pitch and yaw (rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`, as the simulation
    /// records them), radians.
    pub roll_pitch_yaw_rad: [f64; 3],
    /// Body box size (length, width, height).
    pub body_size_m: [f64; 3],
    /// Per leg in [`Leg::ALL`] order: the hip, the knee and the foot centre.
    pub legs_m: [[[f64; 3]; 3]; 4],
    /// Whether each foot touches the ground.
    pub contact: [bool; 4],
    /// Radius of the hip spheres.
    pub hip_radius_m: f64,
    /// Radius of the thigh links.
    pub thigh_radius_m: f64,
    /// Radius of the shank links.
    pub shank_radius_m: f64,
    /// Radius of the feet.
    pub foot_radius_m: f64,
}

impl RobotPose {
    /// The pose of `robot` with its body at `body_m`, turned by roll, pitch and yaw, and its
    /// joints at `joints` (legs placed by forward kinematics).
    pub fn new(
        robot: &Robot,
        body_m: [f64; 3],
        roll_pitch_yaw_rad: [f64; 3],
        joints: &[JointAngles; 4],
        contact: [bool; 4],
    ) -> Self {
        let [roll, pitch, yaw] = roll_pitch_yaw_rad;
        let rotation = DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll);
        let origin = DVec3::from_array(body_m);
        let world = |p: Vec3| (origin + rotation * DVec3::new(p.x, p.y, p.z)).to_array();
        let legs_m = Leg::ALL.map(|leg| robot.leg_chain_fk(leg, joints[leg.index()]).map(&world));
        Self {
            body_m,
            roll_pitch_yaw_rad,
            body_size_m: robot.body.size_m,
            legs_m,
            contact,
            hip_radius_m: robot.hip_link.radius_m,
            thigh_radius_m: robot.thigh.radius_m,
            shank_radius_m: robot.shank.radius_m,
            foot_radius_m: robot.foot.radius_m,
        }
    }

    /// The body's rotation from the body frame to the world.
    pub fn rotation(&self) -> DQuat {
        let [roll, pitch, yaw] = self.roll_pitch_yaw_rad;
        DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll)
    }
}

/// Where the robot's pose over time comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion<'a> {
    /// A gait timeline (planned, or read back from `diaco gait --out`): the body stays level,
    /// the joints are the plan's targets, the trail is the body's track.
    Gait(&'a [GaitSample]),
    /// A simulation log (`diaco simulate --out`): the measured joints, the body's roll and
    /// pitch, the whole-robot CoM as the trail.
    Sim(&'a [Record]),
}

impl Motion<'_> {
    /// The time of the last sample, seconds (0 when empty).
    pub fn end_s(&self) -> f64 {
        match self {
            Motion::Gait(samples) => samples.last().map_or(0.0, |s| s.t_s),
            Motion::Sim(records) => records.last().map_or(0.0, |r| r.t_s),
        }
    }

    /// How many samples lie at or before `t_s` (at least one when there is any, so a time
    /// before the start shows the first sample).
    fn shown(&self, t_s: f64) -> usize {
        let (count, n) = match self {
            Motion::Gait(samples) => (samples.partition_point(|s| s.t_s <= t_s), samples.len()),
            Motion::Sim(records) => (records.partition_point(|r| r.t_s <= t_s), records.len()),
        };
        count.max(1).min(n)
    }

    /// The robot at the last sample at or before `t_s` (`None` without samples).
    pub fn pose_at(&self, robot: &Robot, t_s: f64) -> Option<RobotPose> {
        let index = self.shown(t_s).checked_sub(1)?;
        Some(match self {
            Motion::Gait(samples) => {
                let s = &samples[index];
                RobotPose::new(
                    robot,
                    [s.body.x_m, s.body.y_m, s.body.z_m],
                    [0.0, 0.0, s.body.yaw_rad],
                    &s.joints,
                    s.contact,
                )
            }
            Motion::Sim(records) => {
                let r = &records[index];
                RobotPose::new(
                    robot,
                    r.body_m,
                    [r.roll_rad, r.pitch_rad, r.yaw_rad],
                    &r.measured,
                    r.foot_contact,
                )
            }
        })
    }

    /// The trail from the start through `t_s`: the CoM of a simulation, the body of a gait,
    /// thinned evenly to at most [`MAX_TRAIL_POINTS`] points, always ending at the shown one.
    pub fn trail_until(&self, t_s: f64) -> Vec<[f64; 3]> {
        let count = self.shown(t_s);
        let point = |index: usize| match self {
            Motion::Gait(samples) => {
                let body = samples[index].body;
                [body.x_m, body.y_m, body.z_m]
            }
            Motion::Sim(records) => records[index].com_m,
        };
        if count == 0 {
            return Vec::new();
        }
        let stride = count.div_ceil(MAX_TRAIL_POINTS - 1).max(1);
        let mut trail: Vec<[f64; 3]> = (0..count).step_by(stride).map(point).collect();
        if !(count - 1).is_multiple_of(stride) {
            trail.push(point(count - 1));
        }
        trail
    }
}

/// Everything the 3D view draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene3d {
    /// The world position of the map's south-west corner, metres (the origin for a map; a
    /// flat ground is centred where the robot walks).
    pub origin_m: [f64; 2],
    /// The map's extent in metres (width east, height north); the ground covers it and more.
    pub size_m: [f64; 2],
    /// Side of one cell, metres.
    pub cell_size_m: f64,
    /// The map's size in cells (columns, rows).
    pub cells: [usize; 2],
    /// The obstacle cells merged into boxes of [`OBSTACLE_HEIGHT_M`], as the simulation has them.
    pub obstacles: Vec<Obstacle>,
    /// Centres of the start and goal cells, metres (none on a flat ground).
    pub endpoints_m: Option<[[f64; 2]; 2]>,
    /// The planned path on the ground, metres.
    pub path_m: Vec<[f64; 2]>,
    /// The CoM trail up to the shown time, metres.
    pub trail_m: Vec<[f64; 3]>,
    /// The robot at the shown time.
    pub robot: Option<RobotPose>,
}

impl Scene3d {
    /// The still scene of `map` with the grid path `path` (no robot, no trail yet).
    pub fn new(map: &GridMap, path: &[Cell]) -> Self {
        let s = map.cell_size_m();
        let height = map.height();
        let obstacles = merge_obstacles(map)
            .into_iter()
            .map(|rect| {
                let x0 = rect.top_left.col as f64 * s;
                let y1 = (height - rect.top_left.row) as f64 * s;
                Obstacle {
                    min_m: [x0, y1 - rect.rows as f64 * s, 0.0],
                    max_m: [x0 + rect.cols as f64 * s, y1, OBSTACLE_HEIGHT_M],
                }
            })
            .collect();
        Self {
            origin_m: [0.0, 0.0],
            size_m: [map.width() as f64 * s, height as f64 * s],
            cell_size_m: s,
            cells: [map.width(), height],
            obstacles,
            endpoints_m: Some([map.centre_m(map.start()), map.centre_m(map.goal())]),
            path_m: path.iter().map(|&cell| map.centre_m(cell)).collect(),
            trail_m: Vec::new(),
            robot: None,
        }
    }

    /// Shows `motion` at `t_s`: the robot posed there and the trail up to it.
    pub fn show(&mut self, robot: &Robot, motion: Motion<'_>, t_s: f64) {
        self.robot = motion.pose_at(robot, t_s);
        self.trail_m = motion.trail_until(t_s);
    }

    /// A flat ground without obstacles or a path: `cells × cells` squares of `cell_size_m`
    /// centred on `centre_m` (for a walk without a map, such as the steering experiment).
    pub fn flat(centre_m: [f64; 2], cells: usize, cell_size_m: f64) -> Self {
        let side_m = cells as f64 * cell_size_m;
        Self {
            origin_m: [centre_m[0] - side_m / 2.0, centre_m[1] - side_m / 2.0],
            size_m: [side_m, side_m],
            cell_size_m,
            cells: [cells, cells],
            obstacles: Vec::new(),
            endpoints_m: None,
            path_m: Vec::new(),
            trail_m: Vec::new(),
            robot: None,
        }
    }

    /// The centre of the map on the ground, metres.
    pub fn centre_m(&self) -> [f64; 3] {
        [
            self.origin_m[0] + self.size_m[0] / 2.0,
            self.origin_m[1] + self.size_m[1] / 2.0,
            0.0,
        ]
    }

    /// Half the map's diagonal, metres (at least one metre): the radius the views frame.
    pub fn radius_m(&self) -> f64 {
        (self.size_m[0].hypot(self.size_m[1]) / 2.0).max(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset::{self, Preset};

    #[test]
    fn legs_are_posed_by_forward_kinematics_in_the_world() {
        let robot = Robot::builtin().unwrap();
        let plan = preset::steering(&robot, &Preset::Steering.params(), 1.0).unwrap();
        let timeline = plan.timeline().unwrap();
        let motion = Motion::Gait(&timeline);
        let sample = plan.sample_at(1.0).unwrap();
        let pose = motion.pose_at(&robot, 1.0).unwrap();
        for leg in Leg::ALL {
            let [hip, knee, foot] = pose.legs_m[leg.index()].map(DVec3::from_array);
            let want = sample.feet_world_m[leg.index()];
            assert!((foot - DVec3::new(want.x, want.y, want.z)).length() < 1e-9);
            assert!(((knee - hip).length() - robot.thigh.length_m).abs() < 1e-9);
            assert!(((foot - knee).length() - robot.shank.length_m).abs() < 1e-9);
        }
        assert_eq!(pose.contact, sample.contact);
    }

    #[test]
    fn trails_end_at_the_shown_time_and_are_thinned() {
        let samples: Vec<GaitSample> = (0..10_000)
            .map(|i| GaitSample {
                t_s: i as f64 * 0.01,
                ..GaitSample::default()
            })
            .collect();
        let motion = Motion::Gait(&samples);
        let robot = Robot::builtin().unwrap();
        assert!(motion.pose_at(&robot, -5.0).is_some());
        assert_eq!(motion.trail_until(-1.0).len(), 1);
        assert_eq!(motion.trail_until(0.05).len(), 6);
        let long = motion.trail_until(1e9);
        assert!(long.len() <= MAX_TRAIL_POINTS, "{}", long.len());
        assert!(Motion::Sim(&[]).pose_at(&robot, 0.0).is_none());
    }

    #[test]
    fn obstacles_are_the_simulation_boxes() {
        let mut map = GridMap::new("t", 4, 3).unwrap();
        map.set_blocked(Cell::new(1, 0), true);
        map.set_blocked(Cell::new(2, 0), true);
        let scene = Scene3d::new(&map, &[]);
        assert_eq!(
            scene.obstacles,
            [Obstacle {
                min_m: [1.0, 2.0, 0.0],
                max_m: [3.0, 3.0, OBSTACLE_HEIGHT_M]
            }]
        );
    }
}
