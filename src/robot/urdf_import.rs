//! A quadruped read from its URDF (through `rapier3d-urdf`'s `urdf-rs`) and its robot config
//! ([`RobotConfig`]): the link tree with each joint's origin and axis, each link's collision
//! primitives and mass, and per leg the closed-form chain ([`LegChain`]) taken from the
//! URDF's joints at zero angles. [`ImportedRobot::link_poses`] is the tree's forward
//! kinematics, which the 3D view and the recording draw from.

use std::collections::BTreeMap;

use glam::{DAffine3, DQuat, DVec3, EulerRot};
use rapier3d_urdf::urdf_rs;

use super::chain::LegChain;
use super::config::RobotConfig;
use super::joint_angles::JointAngles;
use super::leg::{Joint, Leg};
use super::vec3::Vec3;
use crate::file_error::ParseError;

/// How far from ±x (abduction) or ±y (flexion, knee) a joint axis may point, in the body
/// frame at zero angles, for the closed-form leg (a unit vector's components).
const AXIS_TOLERANCE: f64 = 1e-9;

/// A collision primitive of a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A box of these sides, metres.
    Box {
        /// Length along x, y and z.
        size_m: [f64; 3],
    },
    /// A cylinder along its z axis.
    Cylinder {
        /// Radius, metres.
        radius_m: f64,
        /// Length, metres.
        length_m: f64,
    },
    /// A capsule along its z axis (`length_m` between the cap centres).
    Capsule {
        /// Radius, metres.
        radius_m: f64,
        /// Length between the centres of the caps, metres.
        length_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, metres.
        radius_m: f64,
    },
}

/// A primitive placed in its link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    /// The primitive's frame in the link frame.
    pub link_from_shape: DAffine3,
    /// The shape.
    pub shape: Shape,
}

/// One link of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkNode {
    /// The URDF name.
    pub name: String,
    /// The parent link's index in [`ImportedRobot::links`] (`None` for the root).
    pub parent: Option<usize>,
    /// The URDF name of the joint from the parent (`None` for the root).
    pub joint: Option<String>,
    /// The joint frame in the parent link's frame (the joint's `<origin>`).
    pub parent_from_joint: DAffine3,
    /// The joint axis in the joint frame (unit), zero for a fixed joint.
    pub axis: DVec3,
    /// The leg joint that moves this link, if any.
    pub moved_by: Option<(Leg, Joint)>,
    /// The collision primitives.
    pub primitives: Vec<Primitive>,
    /// The link's mass, kilograms.
    pub mass_kg: f64,
}

/// One leg as the URDF names it.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedLeg {
    /// The closed-form chain.
    pub chain: LegChain,
    /// The URDF names of the abduction, flexion and knee joints.
    pub joint_names: [String; 3],
    /// The URDF name of the foot link.
    pub foot_link: String,
    /// The foot centre in the foot link's frame.
    pub foot_centre_in_link_m: Vec3,
    /// The joints' torque limits (`effort`), N·m.
    pub effort_n_m: [f64; 3],
    /// The joints' speed limits, rad/s.
    pub velocity_rad_per_s: [f64; 3],
}

/// A quadruped from a URDF and its config.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedRobot {
    /// The config's title ("Unitree Go1").
    pub title: String,
    /// The URDF text as read: the URDF export writes it back and the simulation builds from it.
    pub urdf_text: String,
    /// Every link, parents before children; the root first.
    pub links: Vec<LinkNode>,
    /// The legs in [`Leg::ALL`] order.
    pub legs: [ImportedLeg; 4],
    /// The foot radius, metres.
    pub foot_radius_m: f64,
}

/// A URDF `<origin>` as a transform: fixed-axis roll, pitch, yaw (`Rz·Ry·Rx`), then `xyz`.
pub fn urdf_pose(pose: &urdf_rs::Pose) -> DAffine3 {
    let [roll, pitch, yaw] = pose.rpy.0;
    DAffine3::from_rotation_translation(
        DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll),
        DVec3::from_array(pose.xyz.0),
    )
}

/// The primitive of a URDF geometry; `None` for a mesh.
fn primitive(geometry: &urdf_rs::Geometry) -> Option<Shape> {
    Some(match *geometry {
        urdf_rs::Geometry::Box { ref size } => Shape::Box { size_m: size.0 },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius_m: radius,
            length_m: length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius_m: radius,
            length_m: length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius_m: radius },
        urdf_rs::Geometry::Mesh { .. } => return None,
    })
}

fn finite_positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

/// The shape's dimensions, each of which must be finite and positive.
fn dimensions(shape: &Shape) -> Vec<f64> {
    match *shape {
        Shape::Box { size_m } => size_m.to_vec(),
        Shape::Cylinder { radius_m, length_m } | Shape::Capsule { radius_m, length_m } => {
            vec![radius_m, length_m]
        }
        Shape::Sphere { radius_m } => vec![radius_m],
    }
}

fn vec3(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

impl ImportedRobot {
    /// Reads the URDF text and the config, and checks that the config's legs are chains
    /// body → abduction → flexion → knee → foot with axes ±x, ±y, ±y, that no other joint
    /// moves, and that every mass, limit and collision shape is usable.
    pub fn new(urdf_text: &str, config: &RobotConfig) -> Result<Self, ParseError> {
        let urdf = urdf_rs::read_from_string(urdf_text)
            .map_err(|e| ParseError::whole(format!("not a URDF robot: {e}")))?;
        let mut links = link_tree(&urdf)?;
        let index_of: BTreeMap<String, usize> = links
            .iter()
            .enumerate()
            .map(|(i, link)| (link.name.clone(), i))
            .collect();
        let joint_index: BTreeMap<String, usize> = links
            .iter()
            .enumerate()
            .filter_map(|(i, link)| link.joint.clone().map(|joint| (joint, i)))
            .collect();
        let mut legs = Vec::with_capacity(4);
        for leg in Leg::ALL {
            let Some(leg_config) = config.leg(leg) else {
                return Err(ParseError::whole(format!("legs.{leg} is missing")));
            };
            let names = [
                leg_config.abduction.clone(),
                leg_config.flexion.clone(),
                leg_config.knee.clone(),
            ];
            let mut children = [0usize; 3];
            for (j, name) in names.iter().enumerate() {
                let Some(&child) = joint_index.get(name.as_str()) else {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: the URDF has no joint {name:?}"
                    )));
                };
                let joint = urdf
                    .joints
                    .iter()
                    .find(|joint| &joint.name == name)
                    .map(|joint| &joint.joint_type);
                if !matches!(
                    joint,
                    Some(urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous)
                ) {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: joint {name:?} is not revolute"
                    )));
                }
                if links[child].moved_by.is_some() {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: joint {name:?} is named by another leg too"
                    )));
                }
                links[child].moved_by = Some((leg, Joint::ALL[j]));
                children[j] = child;
            }
            let Some(&foot) = index_of.get(leg_config.foot.as_str()) else {
                return Err(ParseError::whole(format!(
                    "legs.{leg}: the URDF has no link {:?}",
                    leg_config.foot
                )));
            };
            // The chain must run root → abduction → flexion → knee → foot with only fixed
            // joints between them.
            let path = |from: Option<usize>, to: usize| -> Option<Vec<usize>> {
                let mut path = vec![to];
                let mut at = to;
                while Some(at) != from {
                    match (links[at].parent, from) {
                        (Some(parent), _) => at = parent,
                        (None, None) => return Some(path),
                        (None, Some(_)) => return None,
                    }
                    path.push(at);
                }
                Some(path)
            };
            let segments = [
                (None, children[0]),
                (Some(children[0]), children[1]),
                (Some(children[1]), children[2]),
                (Some(children[2]), foot),
            ];
            for (k, (from, to)) in segments.into_iter().enumerate() {
                let Some(path) = path(from, to) else {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: link {:?} does not hang from {}",
                        links[to].name,
                        from.map_or("the root".to_owned(), |f| format!("{:?}", links[f].name))
                    )));
                };
                // The joints on the way are fixed, but for the named joint that ends a
                // segment (the foot's own joint is fixed too).
                let start = usize::from(k < 3);
                let end = path.len() - usize::from(from.is_some());
                if path[start..end.max(start)]
                    .iter()
                    .any(|&i| links[i].axis != DVec3::ZERO)
                {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: a moving joint lies between the named joints before {:?}",
                        links[to].name
                    )));
                }
            }
            legs.push((leg, names, children, foot));
        }
        for link in &links {
            if link.axis != DVec3::ZERO && link.moved_by.is_none() {
                return Err(ParseError::whole(format!(
                    "joint {:?} moves but is not a leg joint of the config; only the twelve leg joints may move",
                    link.joint.as_deref().unwrap_or("")
                )));
            }
        }
        let zero = link_poses(&links, &[JointAngles::default(); 4]);
        let foot_radius_m = {
            let sphere = |foot: usize| {
                links[foot].primitives.iter().find_map(|p| match p.shape {
                    Shape::Sphere { radius_m } => Some((p.link_from_shape.translation, radius_m)),
                    _ => None,
                })
            };
            let spheres: Vec<_> = legs.iter().map(|&(_, _, _, foot)| sphere(foot)).collect();
            match (spheres[0], config.foot_radius_m) {
                (Some((_, radius)), _) => radius,
                (None, Some(radius)) => radius,
                (None, None) => {
                    return Err(ParseError::whole(
                        "the foot links have no sphere collision: give foot_radius_m in the config",
                    ));
                }
            }
        };
        let mut imported_legs = Vec::with_capacity(4);
        for (leg, names, children, foot) in legs {
            let leg_config = config.leg(leg).map(|c| c.knee_points);
            let foot_centre_in_link = links[foot]
                .primitives
                .iter()
                .find_map(|p| match p.shape {
                    Shape::Sphere { .. } => Some(p.link_from_shape.translation),
                    _ => None,
                })
                .unwrap_or(DVec3::ZERO);
            let joint_point = |i: usize| zero[i].translation;
            let joint_axis = |i: usize| zero[i].matrix3 * links[i].axis;
            let foot_point = zero[foot].transform_point3(foot_centre_in_link);
            let wanted = [DVec3::X, DVec3::Y, DVec3::Y];
            let mut axis_sign = [1.0; 3];
            for j in 0..3 {
                let axis = joint_axis(children[j]);
                let sign = axis.dot(wanted[j]).signum();
                if (axis - sign * wanted[j]).abs().max_element() > AXIS_TOLERANCE {
                    return Err(ParseError::whole(format!(
                        "legs.{leg}: joint {:?} turns about [{:.6}, {:.6}, {:.6}] in the body frame; the leg needs the abduction about ±x and flexion and knee about ±y",
                        names[j], axis.x, axis.y, axis.z
                    )));
                }
                axis_sign[j] = sign;
            }
            let mut limits_rad = [[0.0; 2]; 3];
            let mut effort_n_m = [0.0; 3];
            let mut velocity_rad_per_s = [0.0; 3];
            for (j, name) in names.iter().enumerate() {
                let Some(joint) = urdf.joints.iter().find(|joint| &joint.name == name) else {
                    continue;
                };
                let limit = &joint.limit;
                let (lower, upper) = if joint.joint_type == urdf_rs::JointType::Continuous {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                } else {
                    (limit.lower, limit.upper)
                };
                if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                    return Err(ParseError::whole(format!(
                        "joint {name:?}: its limits [{lower}, {upper}] rad are not a range"
                    )));
                }
                if !(finite_positive(limit.effort) && finite_positive(limit.velocity)) {
                    return Err(ParseError::whole(format!(
                        "joint {name:?}: effort {} and velocity {} must be positive",
                        limit.effort, limit.velocity
                    )));
                }
                limits_rad[j] = [lower, upper];
                effort_n_m[j] = limit.effort.min(super::ranges::TORQUE_N_M.max);
                velocity_rad_per_s[j] = limit.velocity.min(super::ranges::SPEED_RAD_PER_S.max);
            }
            let chain = LegChain {
                abduction_m: vec3(joint_point(children[0])),
                to_flexion_m: vec3(joint_point(children[1]) - joint_point(children[0])),
                thigh_m: vec3(joint_point(children[2]) - joint_point(children[1])),
                shank_m: vec3(foot_point - joint_point(children[2])),
                axis_sign,
                limits_rad,
                knee_points: leg_config.unwrap_or(super::leg::KneeDirection::Backward),
            };
            let [thigh, shank] = chain.planar_lengths_m();
            if !(thigh > 1e-3 && shank > 1e-3) {
                return Err(ParseError::whole(format!(
                    "legs.{leg}: the thigh ({thigh} m) and the shank ({shank} m) must be longer than 1 mm in the sagittal plane"
                )));
            }
            imported_legs.push(ImportedLeg {
                chain,
                joint_names: names,
                foot_link: links[foot].name.clone(),
                foot_centre_in_link_m: vec3(foot_centre_in_link),
                effort_n_m,
                velocity_rad_per_s,
            });
        }
        let legs: [ImportedLeg; 4] = imported_legs
            .try_into()
            .map_err(|_| ParseError::whole("a quadruped has four legs"))?;
        Ok(Self {
            title: config.title.clone(),
            urdf_text: urdf_text.to_owned(),
            links,
            legs,
            foot_radius_m,
        })
    }

    /// The URDF robot name.
    pub fn urdf_name(&self) -> String {
        urdf_rs::read_from_string(&self.urdf_text)
            .map(|robot| robot.name)
            .unwrap_or_default()
    }

    /// One leg.
    pub fn leg(&self, leg: Leg) -> &ImportedLeg {
        &self.legs[leg.index()]
    }

    /// Every link's frame in the body (root) frame for the leg joint angles `joints`.
    pub fn link_poses(&self, joints: &[JointAngles; 4]) -> Vec<DAffine3> {
        link_poses(&self.links, joints)
    }

    /// The indices of the links rigidly fixed to the root (the body), the root included.
    pub fn body_links(&self) -> Vec<usize> {
        let mut fixed = vec![false; self.links.len()];
        for (i, link) in self.links.iter().enumerate() {
            fixed[i] = match link.parent {
                None => true,
                Some(parent) => fixed[parent] && link.axis == DVec3::ZERO,
            };
        }
        (0..self.links.len()).filter(|&i| fixed[i]).collect()
    }

    /// The whole robot's mass, kilograms.
    pub fn total_mass_kg(&self) -> f64 {
        self.links.iter().map(|link| link.mass_kg).sum()
    }
}

/// Every link's frame in the root frame: parent pose · joint origin · rotation about the axis.
fn link_poses(links: &[LinkNode], joints: &[JointAngles; 4]) -> Vec<DAffine3> {
    let mut poses: Vec<DAffine3> = Vec::with_capacity(links.len());
    for link in links {
        let parent = link
            .parent
            .and_then(|p| poses.get(p).copied())
            .unwrap_or(DAffine3::IDENTITY);
        let angle = link
            .moved_by
            .map_or(0.0, |(leg, joint)| joints[leg.index()].get(joint));
        let turn = if link.axis == DVec3::ZERO || angle == 0.0 {
            DAffine3::IDENTITY
        } else {
            DAffine3::from_axis_angle(link.axis, angle)
        };
        poses.push(parent * link.parent_from_joint * turn);
    }
    poses
}

/// The links in tree order (parents first) with their joints, primitives and masses.
fn link_tree(urdf: &urdf_rs::Robot) -> Result<Vec<LinkNode>, ParseError> {
    let mut parent_joint: BTreeMap<&str, &urdf_rs::Joint> = BTreeMap::new();
    for joint in &urdf.joints {
        if !urdf.links.iter().any(|l| l.name == joint.parent.link) {
            return Err(ParseError::whole(format!(
                "joint {:?}: no parent link {:?}",
                joint.name, joint.parent.link
            )));
        }
        if parent_joint.insert(&joint.child.link, joint).is_some() {
            return Err(ParseError::whole(format!(
                "link {:?} is the child of two joints",
                joint.child.link
            )));
        }
    }
    let roots: Vec<&urdf_rs::Link> = urdf
        .links
        .iter()
        .filter(|l| !parent_joint.contains_key(l.name.as_str()))
        .collect();
    let [root] = roots.as_slice() else {
        return Err(ParseError::whole(format!(
            "a robot has one root link, this URDF has {}",
            roots.len()
        )));
    };
    let mut order: Vec<&urdf_rs::Link> = vec![root];
    let mut next = 0;
    while next < order.len() {
        let name = order[next].name.clone();
        for joint in urdf.joints.iter().filter(|j| j.parent.link == name) {
            let Some(child) = urdf.links.iter().find(|l| l.name == joint.child.link) else {
                return Err(ParseError::whole(format!(
                    "joint {:?}: no child link {:?}",
                    joint.name, joint.child.link
                )));
            };
            order.push(child);
        }
        next += 1;
    }
    if order.len() != urdf.links.len() {
        return Err(ParseError::whole(
            "some links do not hang from the root (the joints form a loop)",
        ));
    }
    let index_of: BTreeMap<&str, usize> = order
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let mut links = Vec::with_capacity(order.len());
    for link in order {
        let joint = parent_joint.get(link.name.as_str());
        let mut primitives = Vec::new();
        for collision in &link.collision {
            let Some(shape) = primitive(&collision.geometry) else {
                return Err(ParseError::whole(format!(
                    "link {:?}: a mesh collision; DIACO Studio simulates boxes, cylinders, capsules and spheres",
                    link.name
                )));
            };
            // rapier3d-urdf's stand-in for an empty geometry.
            if shape == (Shape::Box { size_m: [0.0; 3] }) {
                continue;
            }
            if !dimensions(&shape).into_iter().all(finite_positive) {
                return Err(ParseError::whole(format!(
                    "link {:?}: a collision shape with a size that is not positive",
                    link.name
                )));
            }
            primitives.push(Primitive {
                link_from_shape: urdf_pose(&collision.origin),
                shape,
            });
        }
        let mass_kg = link.inertial.mass.value;
        if !(mass_kg.is_finite() && (0.0..=super::ranges::BODY_MASS_KG.max).contains(&mass_kg)) {
            return Err(ParseError::whole(format!(
                "link {:?}: mass {mass_kg} kg is outside [0, {}] kg",
                link.name,
                super::ranges::BODY_MASS_KG.max
            )));
        }
        let (parent_from_joint, axis) = match joint {
            None => (DAffine3::IDENTITY, DVec3::ZERO),
            Some(joint) => {
                let origin = urdf_pose(&joint.origin);
                if !origin.is_finite() {
                    return Err(ParseError::whole(format!(
                        "joint {:?}: its origin is not finite",
                        joint.name
                    )));
                }
                let axis = match joint.joint_type {
                    urdf_rs::JointType::Fixed => DVec3::ZERO,
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                        let axis = DVec3::from_array(joint.axis.xyz.0);
                        if !(axis.is_finite() && axis.length() > 1e-9) {
                            return Err(ParseError::whole(format!(
                                "joint {:?}: its axis is not a direction",
                                joint.name
                            )));
                        }
                        axis.normalize()
                    }
                    _ => {
                        return Err(ParseError::whole(format!(
                            "joint {:?}: only revolute, continuous and fixed joints are supported",
                            joint.name
                        )));
                    }
                };
                (origin, axis)
            }
        };
        links.push(LinkNode {
            name: link.name.clone(),
            parent: joint.and_then(|j| index_of.get(j.parent.link.as_str()).copied()),
            joint: joint.map(|j| j.name.clone()),
            parent_from_joint,
            axis,
            moved_by: None,
            primitives,
            mass_kg,
        });
    }
    Ok(links)
}

/// Which of the two files of a robot from a URDF a problem is in.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfImportError {
    /// The URDF.
    #[error("{0}")]
    Urdf(ParseError),
    /// The robot config.
    #[error("{0}")]
    Config(ParseError),
}
