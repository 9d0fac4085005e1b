//! The quadruped: its model file, leg kinematics (closed-form IK and FK) and URDF export; or
//! a real quadruped read from its URDF and robot config, with the same closed-form legs.

mod chain;
pub mod config;
mod from_urdf;
mod joint_angles;
mod kinematics;
mod leg;
mod model;
mod ranges;
mod shipped;
pub mod urdf;
pub mod urdf_import;
mod vec3;

pub use chain::LegChain;
pub use joint_angles::{IkError, JointAngles};
pub use leg::{Joint, Leg};
pub use model::{
    BUILTIN_JSON, Body, Foot, FootSpring, HipLink, JointSpec, Joints, KneeDirection, LegMount,
    Legs, Link, Robot,
};
pub use shipped::{SHIPPED_ROBOTS, ShippedRobot};
pub use urdf_import::{ImportedRobot, UrdfImportError};
pub use vec3::Vec3;
