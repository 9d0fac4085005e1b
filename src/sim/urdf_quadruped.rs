//! A robot read from its URDF as a rapier multibody, through `rapier3d-urdf`: its links,
//! joints, limits, inertias and collision primitives. Every fixed joint is merged into its
//! parent link first (masses and inertias combined, shapes carried over), so the multibody
//! has one body per moving part — thirteen for a Go1 instead of forty-odd sensor and rotor
//! frames — and the twelve leg joints get the same force-based position motors as our own
//! robot.

use std::collections::BTreeMap;

use glam::{DAffine3, DMat3, DQuat, DVec3, EulerRot};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, urdf_rs};

use super::SimConfig;
use super::quadruped::{Quadruped, ROBOT_GROUPS};
use crate::gait::BodyPose;
use crate::robot::urdf_import::urdf_pose;
use crate::robot::{ImportedRobot, Joint, JointAngles, Leg};

/// A transform as a URDF `<origin>`.
fn to_urdf_pose(pose: DAffine3) -> urdf_rs::Pose {
    let (yaw, pitch, roll) = DQuat::from_mat3(&pose.matrix3).to_euler(EulerRot::ZYX);
    urdf_rs::Pose {
        xyz: urdf_rs::Vec3(pose.translation.to_array()),
        rpy: urdf_rs::Vec3([roll, pitch, yaw]),
    }
}

/// A link's mass, centre of mass and inertia tensor about it, in the link frame.
fn mass_properties(inertial: &urdf_rs::Inertial) -> (f64, DVec3, DMat3) {
    let i = &inertial.inertia;
    let tensor = DMat3::from_cols_array(&[
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    ]);
    let frame = urdf_pose(&inertial.origin);
    let rotation = frame.matrix3;
    (
        inertial.mass.value,
        frame.translation,
        rotation * tensor * rotation.transpose(),
    )
}

/// The inertial of two parts together (each given in the same frame).
fn combined(parts: [(f64, DVec3, DMat3); 2]) -> urdf_rs::Inertial {
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let centre = if mass > 0.0 {
        parts.iter().map(|p| p.1 * p.0).sum::<DVec3>() / mass
    } else {
        DVec3::ZERO
    };
    let mut tensor = DMat3::ZERO;
    for (m, c, inertia) in parts {
        let d = c - centre;
        // The parallel-axis theorem: m (|d|² E − d dᵀ).
        let shift = DMat3::from_diagonal(DVec3::splat(d.length_squared()))
            - DMat3::from_cols(d * d.x, d * d.y, d * d.z);
        tensor += inertia + shift * m;
    }
    let t = tensor.to_cols_array();
    urdf_rs::Inertial {
        origin: urdf_rs::Pose {
            xyz: urdf_rs::Vec3(centre.to_array()),
            rpy: urdf_rs::Vec3([0.0; 3]),
        },
        mass: urdf_rs::Mass { value: mass },
        inertia: urdf_rs::Inertia {
            ixx: t[0],
            ixy: t[3],
            ixz: t[6],
            iyy: t[4],
            iyz: t[7],
            izz: t[8],
        },
    }
}

/// Where an original link ended up: the merged link's name and its frame in that link.
type Placement = BTreeMap<String, (String, DAffine3)>;

/// The URDF with every fixed joint merged into its parent link, visuals dropped and each
/// collision named after the link it came from; and where every original link now lies.
fn merge_fixed_joints(robot: &urdf_rs::Robot) -> (urdf_rs::Robot, Placement) {
    let mut robot = robot.clone();
    let mut placement: Placement = robot
        .links
        .iter()
        .map(|l| (l.name.clone(), (l.name.clone(), DAffine3::IDENTITY)))
        .collect();
    for link in &mut robot.links {
        link.visual.clear();
        link.collision.retain(
            |c| !matches!(c.geometry, urdf_rs::Geometry::Box { size } if size.0 == [0.0; 3]),
        );
        for collision in &mut link.collision {
            collision.name = Some(link.name.clone());
        }
    }
    while let Some(at) = robot
        .joints
        .iter()
        .position(|j| j.joint_type == urdf_rs::JointType::Fixed)
    {
        let joint = robot.joints.remove(at);
        let parent_from_child = urdf_pose(&joint.origin);
        let Some(child_at) = robot.links.iter().position(|l| l.name == joint.child.link) else {
            continue;
        };
        let child = robot.links.remove(child_at);
        for (merged, frame) in placement.values_mut() {
            if *merged == child.name {
                *merged = joint.parent.link.clone();
                *frame = parent_from_child * *frame;
            }
        }
        for other in &mut robot.joints {
            if other.parent.link == child.name {
                other.parent.link = joint.parent.link.clone();
                other.origin = to_urdf_pose(parent_from_child * urdf_pose(&other.origin));
            }
        }
        let Some(parent) = robot.links.iter_mut().find(|l| l.name == joint.parent.link) else {
            continue;
        };
        for mut collision in child.collision {
            collision.origin = to_urdf_pose(parent_from_child * urdf_pose(&collision.origin));
            parent.collision.push(collision);
        }
        let (m, c, inertia) = mass_properties(&child.inertial);
        let rotation = parent_from_child.matrix3;
        let moved = (
            m,
            parent_from_child.transform_point3(c),
            rotation * inertia * rotation.transpose(),
        );
        parent.inertial = combined([mass_properties(&parent.inertial), moved]);
    }
    (robot, placement)
}

impl Quadruped {
    /// Builds a robot read from a URDF standing at `pose` with the leg joint angles `q0`.
    pub(super) fn build_from_urdf(
        world: &mut PhysicsWorld,
        imported: &ImportedRobot,
        pose: BodyPose,
        q0: &[JointAngles; 4],
        config: &SimConfig,
    ) -> Option<Quadruped> {
        let urdf = urdf_rs::read_from_string(&imported.urdf_text).ok()?;
        let (merged, placement) = merge_fixed_joints(&urdf);
        let friction = config.friction as f32;
        let options = UrdfLoaderOptions {
            collider_blueprint: ColliderBuilder::default()
                .density(0.0)
                .friction(friction)
                .collision_groups(ROBOT_GROUPS),
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            squeeze_empty_fixed_links: false,
            shift: Pose::from_parts(
                Vector::new(pose.x_m as f32, pose.y_m as f32, pose.z_m as f32),
                Rotation::from_rotation_z(pose.yaw_rad as f32),
            ),
            ..UrdfLoaderOptions::default()
        };
        let robot = UrdfRobot::from_robot(&merged, options, std::path::Path::new("."));
        let handles = robot.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let link_index: BTreeMap<&str, usize> = merged
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let root = merged
            .links
            .iter()
            .position(|l| !merged.joints.iter().any(|j| j.child.link == l.name))?;
        let mut joints = [[None; 3]; 4];
        for (joint, handle) in merged.joints.iter().zip(&handles.joints) {
            for leg in Leg::ALL {
                for (j, name) in imported.leg(leg).joint_names.iter().enumerate() {
                    if &joint.name == name {
                        joints[leg.index()][j] = handle.joint;
                    }
                }
            }
        }
        let joints = joints.map(|leg| leg.map(|handle| handle.ok_or(())));
        let joints: [[MultibodyJointHandle; 3]; 4] = {
            let mut out = Vec::with_capacity(4);
            for leg in joints {
                let [a, b, c] = leg;
                out.push([a.ok()?, b.ok()?, c.ok()?]);
            }
            out.try_into().ok()?
        };
        let mut feet = Vec::with_capacity(4);
        let mut foot_colliders = Vec::with_capacity(4);
        for leg in Leg::ALL {
            let foot_link = &imported.leg(leg).foot_link;
            let (merged_link, link_from_foot) = placement.get(foot_link)?;
            let i = *link_index.get(merged_link.as_str())?;
            let sphere = merged.links[i].collision.iter().position(|c| {
                c.name.as_deref() == Some(foot_link.as_str())
                    && matches!(c.geometry, urdf_rs::Geometry::Sphere { .. })
            });
            let foot = match sphere.and_then(|k| handles.links[i].colliders.get(k)) {
                Some(collider) => collider.handle,
                None => {
                    let c = imported.leg(leg).foot_centre_in_link_m;
                    let centre = link_from_foot.transform_point3(DVec3::new(c.x, c.y, c.z));
                    world.colliders.insert_with_parent(
                        ColliderBuilder::ball(imported.foot_radius_m as f32)
                            .translation(centre.as_vec3())
                            .density(0.0)
                            .friction(friction)
                            .collision_groups(ROBOT_GROUPS),
                        handles.links[i].body,
                        &mut world.bodies,
                    )
                }
            };
            feet.push(foot);
            foot_colliders.push(foot);
        }
        let parts = handles
            .links
            .iter()
            .flat_map(|link| link.colliders.iter().map(|c| c.handle))
            .filter(|handle| !foot_colliders.contains(handle))
            .collect();
        let bodies: Vec<RigidBodyHandle> = handles.links.iter().map(|l| l.body).collect();
        let quadruped = Quadruped {
            body: handles.links.get(root)?.body,
            bodies,
            joints,
            feet: feet.try_into().ok()?,
            parts,
        };
        for leg in Leg::ALL {
            for (j, joint) in Joint::ALL.into_iter().enumerate() {
                let effort = imported.leg(leg).effort_n_m[j] as f32;
                let target = q0[leg.index()].get(joint) as f32;
                if let Some((mb, link)) = world.multibody_joints.get_mut(joints[leg.index()][j])
                    && let Some(link) = mb.link_mut(link)
                {
                    let data = &mut link.joint.data;
                    data.set_contacts_enabled(false);
                    if config.motors {
                        data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
                            .set_motor_position(
                                JointAxis::AngX,
                                target,
                                config.kp as f32,
                                config.kd as f32,
                            )
                            .set_motor_max_force(JointAxis::AngX, effort);
                    }
                }
            }
        }
        quadruped.pose_joints(world, q0);
        // The URDF's masses are the bodies' own (the colliders have no density): apply them
        // now, not at the first step, so the first record's centre of mass is known.
        for &handle in &quadruped.bodies {
            if let Some(body) = world.bodies.get_mut(handle) {
                body.recompute_mass_properties_from_colliders(&world.colliders);
            }
        }
        Some(quadruped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::ShippedRobot;

    #[test]
    fn merging_fixed_joints_keeps_the_mass_and_the_centre_of_mass() {
        let shipped = ShippedRobot::find("go1").unwrap();
        let urdf = urdf_rs::read_from_string(shipped.urdf).unwrap();
        let (merged, placement) = merge_fixed_joints(&urdf);
        assert!(
            merged
                .joints
                .iter()
                .all(|j| j.joint_type != urdf_rs::JointType::Fixed)
        );
        assert_eq!(merged.links.len(), 13);
        let total = |r: &urdf_rs::Robot| r.links.iter().map(|l| l.inertial.mass.value).sum::<f64>();
        assert!((total(&urdf) - total(&merged)).abs() < 1e-9);
        let (calf, frame) = &placement["FL_foot"];
        assert_eq!(calf, "FL_calf");
        assert!((frame.translation - DVec3::new(0.0, 0.0, -0.213)).length() < 1e-12);
        // The foot's 0.06 kg at −0.213 m moves the calf's centre of mass down.
        let calf = merged.links.iter().find(|l| l.name == "FL_calf").unwrap();
        assert!(calf.inertial.origin.xyz.0[2] < -0.1);
    }
}
