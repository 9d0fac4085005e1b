//! The quadruped: its model file, leg kinematics (closed-form IK and FK) and URDF export.

mod kinematics;
mod leg;
mod model;
pub mod urdf;
mod vec3;

pub use kinematics::{IkError, JointAngles};
pub use leg::{Joint, Leg};
pub use model::{
    BUILTIN_JSON, Body, Foot, FootSpring, HipLink, JointSpec, Joints, KneeDirection, LegMount,
    Legs, Link, Robot,
};
pub use vec3::Vec3;
