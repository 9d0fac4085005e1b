//! The quadruped as a rapier multibody rooted at the body: per leg a hip-swing revolute about
//! x, hip-pitch and knee revolutes about y with force-based position motors, capsule thigh and
//! shank, a sphere foot, and optionally the paper's prismatic spring-damper before the foot.

use rapier3d::prelude::*;

use super::balance::SupportState;
use super::{FootShape, SimConfig};
use crate::gait::BodyPose;
use crate::robot::{Joint, JointAngles, Leg, Robot, Vec3};

/// Gap left between a link's capsule and the joints at its ends, in metres, so the capsules
/// never reach below the foot sphere.
const LINK_END_GAP_M: f64 = 0.03;

/// The robot in the world: handles of its bodies, joints and colliders.
pub(super) struct Quadruped {
    /// The body (the multibody's root).
    pub body: RigidBodyHandle,
    /// Every rigid body of the robot.
    pub bodies: Vec<RigidBodyHandle>,
    /// The three motor joints of each leg, in [`Leg::ALL`] × [`Joint::ALL`] order.
    pub joints: [[MultibodyJointHandle; 3]; 4],
    /// The foot colliders, in [`Leg::ALL`] order.
    pub feet: [ColliderHandle; 4],
    /// Every other collider of the robot (body, hip links, thighs, shanks).
    pub parts: Vec<ColliderHandle>,
}

/// A revolute joint with the configured motor model and this joint's torque limit.
fn revolute(
    axis: Vector,
    anchor1: Vector,
    robot: &Robot,
    leg: Leg,
    joint: Joint,
    config: &SimConfig,
) -> RevoluteJointBuilder {
    let [lo, hi] = robot.joint_range_rad(leg, joint);
    let builder = RevoluteJointBuilder::new(axis)
        .local_anchor1(anchor1)
        .local_anchor2(Vector::ZERO)
        .limits([lo as f32, hi as f32])
        .contacts_enabled(false);
    if config.motors {
        builder
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, config.kp as f32, config.kd as f32)
            .motor_max_force(robot.joint_spec(joint).torque_n_m as f32)
    } else {
        builder
    }
}

/// The robot's colliders meet only the scene's (self-contacts are never even computed).
pub(super) const ROBOT_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);

/// A dynamic link body at the origin (the multibody places it), never sleeping.
fn link_body() -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic().can_sleep(false)
}

/// A capsule along −z from `LINK_END_GAP_M` below its joint to `LINK_END_GAP_M` above the
/// next one.
fn link_collider(length_m: f64, radius_m: f64, mass_kg: f64, friction: f64) -> ColliderBuilder {
    let half_m = (length_m / 2.0 - LINK_END_GAP_M).max(0.0);
    ColliderBuilder::capsule_z(half_m as f32, radius_m as f32)
        .translation(Vector::new(0.0, 0.0, (-length_m / 2.0) as f32))
        .mass(mass_kg as f32)
        .friction(friction as f32)
        .collision_groups(ROBOT_GROUPS)
}

impl Quadruped {
    /// Builds the robot standing at `pose` with the joint angles `q0` (a robot from a URDF
    /// through [`Quadruped::build_from_urdf`]).
    pub(super) fn build(
        world: &mut PhysicsWorld,
        robot: &Robot,
        pose: BodyPose,
        q0: &[JointAngles; 4],
        config: &SimConfig,
    ) -> Option<Quadruped> {
        if let Some(imported) = &robot.imported {
            return Self::build_from_urdf(world, imported, pose, q0, config);
        }
        let friction = config.friction;
        let [bx, by, bz] = robot.body.size_m;
        let (body, body_collider) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(
                    pose.x_m as f32,
                    pose.y_m as f32,
                    pose.z_m as f32,
                ))
                .rotation(Vector::new(0.0, 0.0, pose.yaw_rad as f32))
                .can_sleep(false),
            ColliderBuilder::cuboid((bx / 2.0) as f32, (by / 2.0) as f32, (bz / 2.0) as f32)
                .mass(robot.body.mass_kg as f32)
                .friction(friction as f32)
                .collision_groups(ROBOT_GROUPS),
        );
        let mut bodies = vec![body];
        let mut parts = vec![body_collider];
        let mut joints = Vec::with_capacity(4);
        let mut feet = Vec::with_capacity(4);
        for leg in Leg::ALL {
            let hip = robot.mount(leg).hip_m;
            let hip_anchor = Vector::new(hip.x as f32, hip.y as f32, hip.z as f32);
            let (hip_link, hip_collider) = world.insert(
                link_body(),
                ColliderBuilder::ball(robot.hip_link.radius_m as f32)
                    .mass(robot.hip_link.mass_kg as f32)
                    .friction(friction as f32)
                    .collision_groups(ROBOT_GROUPS),
            );
            let (thigh, thigh_collider) = world.insert(
                link_body(),
                link_collider(
                    robot.thigh.length_m,
                    robot.thigh.radius_m,
                    robot.thigh.mass_kg,
                    friction,
                ),
            );
            let (shank, shank_collider) = world.insert(
                link_body(),
                link_collider(
                    robot.shank.length_m,
                    robot.shank.radius_m,
                    robot.shank.mass_kg,
                    friction,
                ),
            );
            let knee_anchor = Vector::new(0.0, 0.0, -robot.thigh.length_m as f32);
            let foot_anchor = Vector::new(0.0, 0.0, -robot.shank.length_m as f32);
            let spec = [
                (body, hip_link, Vector::X, hip_anchor, Joint::HipSwing),
                (hip_link, thigh, Vector::Y, Vector::ZERO, Joint::HipPitch),
                (thigh, shank, Vector::Y, knee_anchor, Joint::Knee),
            ];
            let mut leg_joints = Vec::with_capacity(3);
            for (parent, child, axis, anchor, joint) in spec {
                leg_joints.push(world.insert_multibody_joint(
                    parent,
                    child,
                    revolute(axis, anchor, robot, leg, joint, config),
                )?);
            }
            let radius = robot.foot.radius_m as f32;
            let foot_shape = match config.foot_shape {
                FootShape::Sphere => ColliderBuilder::ball(radius),
                FootShape::Box => ColliderBuilder::cuboid(radius, radius, radius),
            }
            .mass(robot.foot.mass_kg as f32)
            .friction(friction as f32)
            .collision_groups(ROBOT_GROUPS);
            let foot = if config.foot_spring {
                let (foot_body, foot) = world.insert(link_body(), foot_shape);
                let spring = &robot.foot_spring;
                let travel = spring.travel_m as f32;
                world.insert_multibody_joint(
                    shank,
                    foot_body,
                    PrismaticJointBuilder::new(Vector::Z)
                        .local_anchor1(foot_anchor)
                        .local_anchor2(Vector::ZERO)
                        .limits([-travel, travel])
                        .motor_model(MotorModel::ForceBased)
                        .motor_position(
                            0.0,
                            spring.stiffness_n_per_m as f32,
                            spring.damping_n_s_per_m as f32,
                        )
                        .contacts_enabled(false),
                )?;
                bodies.push(foot_body);
                foot
            } else {
                world.colliders.insert_with_parent(
                    foot_shape.translation(foot_anchor),
                    shank,
                    &mut world.bodies,
                )
            };
            bodies.extend([hip_link, thigh, shank]);
            parts.extend([hip_collider, thigh_collider, shank_collider]);
            joints.push(<[MultibodyJointHandle; 3]>::try_from(leg_joints).ok()?);
            feet.push(foot);
        }
        let quadruped = Quadruped {
            body,
            bodies,
            joints: joints.try_into().ok()?,
            feet: feet.try_into().ok()?,
            parts,
        };
        quadruped.pose_joints(world, q0);
        Some(quadruped)
    }

    /// Puts every joint at `q0` (multibody links start at zero angles whatever the builders
    /// said), switches self-contacts off and updates the link bodies.
    pub(super) fn pose_joints(&self, world: &mut PhysicsWorld, q0: &[JointAngles; 4]) {
        let now = self.joint_angles(world);
        for leg in Leg::ALL {
            for (j, joint) in Joint::ALL.into_iter().enumerate() {
                if let Some((mb, link)) =
                    world.multibody_joints.get_mut(self.joints[leg.index()][j])
                    && let Some(link) = mb.link_mut(link)
                {
                    // The displacement is added to the joint's coordinate: move by the rest.
                    let angle = q0[leg.index()].get(joint) - now[leg.index()].get(joint);
                    link.joint.apply_displacement(&[angle as f32]);
                }
            }
        }
        if let Some((mb, _)) = world.multibody_joints.get_mut(self.joints[0][0]) {
            mb.set_self_contacts_enabled(false);
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
    }

    /// Sets the motor targets of the twelve joints.
    pub(super) fn set_targets(
        &self,
        world: &mut PhysicsWorld,
        q: &[JointAngles; 4],
        config: &SimConfig,
    ) {
        if !config.motors {
            return;
        }
        for leg in Leg::ALL {
            for (j, joint) in Joint::ALL.into_iter().enumerate() {
                if let Some((mb, link)) =
                    world.multibody_joints.get_mut(self.joints[leg.index()][j])
                    && let Some(link) = mb.link_mut(link)
                {
                    link.joint.data.set_motor_position(
                        JointAxis::AngX,
                        q[leg.index()].get(joint) as f32,
                        config.kp as f32,
                        config.kd as f32,
                    );
                }
            }
        }
    }

    /// The measured joint angles.
    pub(super) fn joint_angles(&self, world: &PhysicsWorld) -> [JointAngles; 4] {
        let angle = |handle: MultibodyJointHandle| {
            world
                .multibody_joints
                .get(handle)
                .and_then(|(mb, link)| mb.link(link))
                .map_or(f64::NAN, |link| f64::from(link.joint.coords()[3]))
        };
        Leg::ALL.map(|leg| {
            let [swing, pitch, knee] = self.joints[leg.index()];
            JointAngles {
                hip_swing_rad: angle(swing),
                hip_pitch_rad: angle(pitch),
                knee_rad: angle(knee),
            }
        })
    }

    /// The measured joint speeds, rad/s, in [`Leg::ALL`] × [`Joint::ALL`] order.
    pub(super) fn joint_velocities(&self, world: &PhysicsWorld) -> [[f64; 3]; 4] {
        self.joints.map(|leg| {
            leg.map(|handle| {
                world
                    .multibody_joints
                    .get(handle)
                    .and_then(|(mb, link)| {
                        let link = mb.link(link)?;
                        mb.joint_velocity(link).iter().next().copied()
                    })
                    .map_or(f64::NAN, f64::from)
            })
        })
    }

    /// The whole robot's centre of mass in the world, metres.
    pub(super) fn centre_of_mass_m(&self, world: &PhysicsWorld) -> [f64; 3] {
        self.mass_and_centre(world).1.to_array()
    }

    /// The whole robot's mass, kg, and its centre of mass in the world, metres.
    fn mass_and_centre(&self, world: &PhysicsWorld) -> (f64, glam::DVec3) {
        let (mut mass_kg, mut moment) = (0.0, glam::DVec3::ZERO);
        for rb in self.bodies.iter().filter_map(|&h| world.bodies.get(h)) {
            let m = f64::from(rb.mass());
            mass_kg += m;
            moment += rb.center_of_mass().as_dvec3() * m;
        }
        (mass_kg, moment / mass_kg)
    }

    /// The link bodies the three joints of `leg` move (the hip link, thigh and shank, or the
    /// URDF's links below them that are not merged into them) and the body of its foot (the
    /// shank's, or the foot spring's own).
    fn leg_bodies(&self, world: &PhysicsWorld, leg: Leg) -> [Option<RigidBodyHandle>; 4] {
        let [hip, thigh, shank] = self.joints[leg.index()].map(|handle| {
            let (mb, link) = world.multibody_joints.get(handle)?;
            Some(mb.link(link)?.rigid_body_handle())
        });
        let foot = (world.colliders.get(self.feet[leg.index()])).and_then(Collider::parent);
        [hip, thigh, shank, foot]
    }

    /// The centre of mass, the mass, the feet of `stance`, the moment of inertia of every
    /// other body about the line from the first to the second foot through the centre of mass,
    /// and the angular momentum about that line: what the balance controller measures.
    pub(super) fn support_state(&self, world: &PhysicsWorld, stance: [Leg; 2]) -> SupportState {
        let feet_m = stance.map(|leg| {
            world
                .colliders
                .get(self.feet[leg.index()])
                .map_or(glam::DVec3::NAN, |c| c.translation().as_dvec3())
        });
        let (mass_kg, com_m) = self.mass_and_centre(world);
        let along = (feet_m[1] - feet_m[0])
            .with_z(0.0)
            .try_normalize()
            .unwrap_or(glam::DVec3::X);
        // The two stance legs' bodies (an array: this runs every step).
        let [first, second] = stance.map(|leg| self.leg_bodies(world, leg));
        let stance_bodies: [Option<RigidBodyHandle>; 8] =
            std::array::from_fn(|i| if i < 4 { first[i] } else { second[i - 4] });
        let (mut inertia_kg_m2, mut angular_momentum) = (0.0, 0.0);
        for &handle in &self.bodies {
            let Some(rb) = world.bodies.get(handle) else {
                continue;
            };
            let m = f64::from(rb.mass());
            let props = &rb.mass_properties().local_mprops;
            let frame = *rb.rotation() * props.principal_inertia_local_frame;
            let principal = props.principal_inertia();
            let omega = rb.angvel().as_dvec3();
            let centre = rb.center_of_mass().as_dvec3();
            let wheel = !stance_bodies.contains(&Some(handle));
            for (k, axis) in [Vector::X, Vector::Y, Vector::Z].into_iter().enumerate() {
                let e = (frame * axis).as_dvec3();
                let inertia = f64::from(principal[k]);
                angular_momentum += inertia * omega.dot(e) * along.dot(e);
                if wheel {
                    inertia_kg_m2 += inertia * along.dot(e) * along.dot(e);
                }
            }
            angular_momentum += m
                * (centre - feet_m[0])
                    .cross(rb.linvel().as_dvec3())
                    .dot(along);
            if wheel {
                let offset = centre - com_m;
                let across = offset - along * offset.dot(along);
                inertia_kg_m2 += m * across.length_squared();
            }
        }
        SupportState {
            com_m,
            mass_kg,
            feet_m,
            inertia_kg_m2,
            angular_momentum_kg_m2_per_s: angular_momentum,
        }
    }

    /// Whether the foot of `leg` is within `distance_m` of the collider `ground`, from the poses
    /// of the bodies (before the first step the narrow phase has no contact pairs yet, and a
    /// link's colliders still sit where the multibody first put it).
    pub(super) fn foot_within(
        &self,
        world: &PhysicsWorld,
        leg: Leg,
        ground: ColliderHandle,
        distance_m: f32,
    ) -> bool {
        let (Some(foot), Some(ground)) = (
            world.colliders.get(self.feet[leg.index()]),
            world.colliders.get(ground),
        ) else {
            return false;
        };
        let pose = match (foot.parent(), foot.position_wrt_parent()) {
            (Some(parent), Some(offset)) => match world.bodies.get(parent) {
                Some(body) => *body.position() * *offset,
                None => return false,
            },
            _ => *foot.position(),
        };
        rapier3d::parry::query::distance(&pose, foot.shape(), ground.position(), ground.shape())
            .is_ok_and(|d| d.distance <= distance_m)
    }

    /// The whole robot's centre of mass in the frame of its body (the multibody's root),
    /// metres.
    pub(super) fn com_in_body_m(&self, world: &PhysicsWorld) -> Vec3 {
        let [x, y, z] = self.centre_of_mass_m(world);
        let Some(body) = world.bodies.get(self.body) else {
            return Vec3::default();
        };
        let world_com = glam::DVec3::new(x, y, z);
        let origin = body.translation().as_dvec3();
        let local = body.rotation().as_dquat().inverse() * (world_com - origin);
        Vec3::new(local.x, local.y, local.z)
    }

    /// Whether any part of the robot has a non-finite pose or moves faster than `max_speed`
    /// (m/s or rad/s): the solver has diverged.
    pub(super) fn diverged(&self, world: &PhysicsWorld, max_speed: f32) -> bool {
        self.bodies.iter().any(|&handle| {
            world.bodies.get(handle).is_none_or(|rb| {
                let (linear, angular) = (rb.linvel().length(), rb.angvel().length());
                !(rb.translation().is_finite()
                    && rb.rotation().is_finite()
                    && linear < max_speed
                    && angular < max_speed)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset::{self, Preset};

    /// A foot spring's body stands with its leg: the support state of a robot standing on one
    /// diagonal is the same with and without springs (the feet's mass in a body of their own
    /// or in the shanks' adds the same to the swinging legs, and nothing to the stance legs).
    #[test]
    fn a_foot_spring_body_stands_with_its_leg() {
        let robot = Robot::builtin().unwrap();
        let plan = preset::steering(&robot, &Preset::Steering.params(), 0.4).unwrap();
        let start = plan.sample_at(0.0).unwrap();
        let inertia_kg_m2 = |foot_spring| {
            let config = SimConfig {
                foot_spring,
                ..SimConfig::default()
            };
            let mut world = PhysicsWorld::new();
            let quadruped =
                Quadruped::build(&mut world, &robot, start.body, &start.joints, &config).unwrap();
            quadruped
                .support_state(&world, [Leg::RF, Leg::LH])
                .inertia_kg_m2
        };
        let (springless, sprung) = (inertia_kg_m2(false), inertia_kg_m2(true));
        assert!(springless > 0.0);
        assert!(
            (sprung - springless).abs() < 1e-4 * springless,
            "{sprung} kg·m² with springs, {springless} without"
        );
    }
}
