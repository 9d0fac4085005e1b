//! The three joint angles of a leg, and why a foot target has none.

use super::leg::{Joint, Leg};

/// The three joint angles of one leg, in radians.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct JointAngles {
    /// Hip swing (about x).
    pub hip_swing_rad: f64,
    /// Hip pitch (about y).
    pub hip_pitch_rad: f64,
    /// Knee pitch (about y).
    pub knee_rad: f64,
}

impl JointAngles {
    /// The angle of one joint.
    pub const fn get(&self, joint: Joint) -> f64 {
        match joint {
            Joint::HipSwing => self.hip_swing_rad,
            Joint::HipPitch => self.hip_pitch_rad,
            Joint::Knee => self.knee_rad,
        }
    }

    /// The angle of one joint, to set it.
    pub const fn get_mut(&mut self, joint: Joint) -> &mut f64 {
        match joint {
            Joint::HipSwing => &mut self.hip_swing_rad,
            Joint::HipPitch => &mut self.hip_pitch_rad,
            Joint::Knee => &mut self.knee_rad,
        }
    }
}

/// Why a foot target has no joint solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The target has a non-finite coordinate.
    #[error("{leg}: the foot target is not a finite point")]
    NotFinite {
        /// The leg.
        leg: Leg,
    },
    /// The target is nearer to or farther from the hip than the leg can reach.
    #[error(
        "{leg}: the foot target is {distance_m:.4} m from the hip, outside the leg's reach {min_m:.4}..{max_m:.4} m"
    )]
    Unreachable {
        /// The leg.
        leg: Leg,
        /// Distance from the hip to the target.
        distance_m: f64,
        /// The shortest reach, |thigh − shank|.
        min_m: f64,
        /// The longest reach, thigh + shank.
        max_m: f64,
    },
    /// The solution exists but a joint would pass its limit.
    #[error(
        "{leg}: {joint} would be {angle_rad:.4} rad, outside its limits {min_rad:.4}..{max_rad:.4} rad"
    )]
    JointLimit {
        /// The leg.
        leg: Leg,
        /// The joint.
        joint: Joint,
        /// The angle the target needs.
        angle_rad: f64,
        /// Lower limit.
        min_rad: f64,
        /// Upper limit.
        max_rad: f64,
    },
}
