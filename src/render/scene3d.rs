//! What the 3D view shows, as plain data with no GPU in it: the ground and grid of a map, its
//! obstacle boxes, the planned path, the CoM trail up to the shown time, the robot's body and
//! legs posed at that time and which feet touch the ground.
//!
//! Coordinates are the simulation's world (SPEC §7): metres, X east, Y north, Z up, the map's
//! south-west corner at the origin. [`Scene3d::new`] makes the still part from a map and a
//! grid path; [`Scene3d::show`] poses the robot at any time of a [`Trajectory`] (a gait
//! timeline or a simulation log) through the leg forward kinematics.

use glam::{DAffine3, DQuat, DVec3, EulerRot};

use crate::map::rects::merge_obstacles;
use crate::map::{Cell, GridMap};
use crate::robot::urdf_import::Shape;
use crate::robot::{ImportedRobot, JointAngles, Leg, Robot, Vec3};
use crate::sim::world::OBSTACLE_HEIGHT_M;
use crate::walk::Trajectory;
use crate::walk::trajectory::WalkState;

/// An axis-aligned box, world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// The lower corner.
    pub min_m: [f64; 3],
    /// The upper corner.
    pub max_m: [f64; 3],
}

/// What a URDF link's primitive is part of, for its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartKind {
    /// A link fixed to the body (the trunk and what is bolted to it).
    Body,
    /// A moving link of a leg.
    Leg,
    /// The foot of the leg with this index in [`Leg::ALL`] order.
    Foot(usize),
}

/// One collision primitive of a robot read from a URDF, placed in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosedPart {
    /// The primitive's frame in the world (a cylinder or capsule lies along its z axis).
    pub world_from_shape: DAffine3,
    /// Its shape.
    pub shape: Shape,
    /// What it is part of.
    pub kind: PartKind,
}

/// The robot at one instant, in world metres.
#[derive(Debug, Clone, PartialEq)]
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
    /// For a robot read from a URDF, its links' collision primitives posed by the joint
    /// angles (drawn instead of our own robot's body box and legs); empty for ours.
    pub parts: Vec<PosedPart>,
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
        let parts = robot.imported.as_ref().map_or_else(Vec::new, |imported| {
            posed_parts(
                imported,
                DAffine3::from_rotation_translation(rotation, origin),
                joints,
            )
        });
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
            parts,
        }
    }

    /// The pose of `robot` in the walk state `state`.
    pub fn of(robot: &Robot, state: &WalkState) -> Self {
        Self::new(
            robot,
            state.body_m,
            state.roll_pitch_yaw_rad,
            &state.joints,
            state.contact,
        )
    }

    /// The body's rotation from the body frame to the world.
    pub fn rotation(&self) -> DQuat {
        let [roll, pitch, yaw] = self.roll_pitch_yaw_rad;
        DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll)
    }
}

/// Every collision primitive of `imported`'s links in the world, for the body at
/// `world_from_body` and the leg joints at `joints` ([`ImportedRobot::link_poses`]).
fn posed_parts(
    imported: &ImportedRobot,
    world_from_body: DAffine3,
    joints: &[JointAngles; 4],
) -> Vec<PosedPart> {
    let body_links = imported.body_links();
    let poses = imported.link_poses(joints);
    let mut parts = Vec::new();
    for (i, (link, pose)) in imported.links.iter().zip(&poses).enumerate() {
        let foot = Leg::ALL
            .into_iter()
            .position(|leg| imported.leg(leg).foot_link == link.name);
        for primitive in &link.primitives {
            let kind = match (foot, primitive.shape) {
                (Some(leg), Shape::Sphere { .. }) => PartKind::Foot(leg),
                _ if body_links.contains(&i) => PartKind::Body,
                _ => PartKind::Leg,
            };
            parts.push(PosedPart {
                world_from_shape: world_from_body * *pose * primitive.link_from_shape,
                shape: primitive.shape,
                kind,
            });
        }
    }
    parts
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
                let [[x0, y0], [x1, y1]] = rect.extent_m(map);
                Obstacle {
                    min_m: [x0, y0, 0.0],
                    max_m: [x1, y1, OBSTACLE_HEIGHT_M],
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

    /// Shows `trajectory` at `t_s`: the robot posed there and the trail up to it.
    pub fn show(&mut self, robot: &Robot, trajectory: &Trajectory<'_>, t_s: f64) {
        self.robot = trajectory
            .state_at(t_s)
            .map(|state| RobotPose::of(robot, &state));
        self.trail_m = trajectory.trail_until(t_s);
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
        let sample = plan.sample_at(1.0).unwrap();
        let state = Trajectory::planned(&timeline).state_at(1.0).unwrap();
        let pose = RobotPose::of(&robot, &state);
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
        let samples: Vec<crate::gait::GaitSample> = (0..10_000)
            .map(|i| crate::gait::GaitSample {
                t_s: i as f64 * 0.01,
                ..crate::gait::GaitSample::default()
            })
            .collect();
        let trajectory = Trajectory::planned(&samples);
        let robot = Robot::builtin().unwrap();
        let mut scene = Scene3d::flat([0.0, 0.0], 4, 0.5);
        scene.show(&robot, &trajectory, -5.0);
        assert!(scene.robot.is_some());
        assert_eq!(scene.trail_m.len(), 1);
        scene.show(&robot, &trajectory, 0.05);
        assert_eq!(scene.trail_m.len(), 6);
        scene.show(&robot, &trajectory, 1e9);
        assert!(scene.trail_m.len() <= crate::walk::trajectory::MAX_TRAIL_POINTS);
        scene.show(&robot, &Trajectory::recorded(&[]), 0.0);
        assert!(scene.robot.is_none());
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
