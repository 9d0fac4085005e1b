//! The four legs and the three joints of each, with the names used in every file.

use serde::{Deserialize, Serialize};

/// A leg, named as in the paper: right front, right hind, left hind, left front (clockwise
/// seen from above, starting at the right front).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Leg {
    /// Right front.
    RF,
    /// Right hind.
    RH,
    /// Left hind.
    LH,
    /// Left front.
    LF,
}

impl Leg {
    /// The four legs in the paper's order; every per-leg array is indexed in this order.
    pub const ALL: [Leg; 4] = [Leg::RF, Leg::RH, Leg::LH, Leg::LF];

    /// The leg's name in files and column headers (`RF`, `RH`, `LH`, `LF`).
    pub const fn name(self) -> &'static str {
        match self {
            Leg::RF => "RF",
            Leg::RH => "RH",
            Leg::LH => "LH",
            Leg::LF => "LF",
        }
    }

    /// The leg's position in [`Leg::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Leg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One of the three active revolute joints of a leg, from the body outward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    /// Hip swing (abduction), about the body's x axis: moves the foot sideways.
    HipSwing,
    /// Hip pitch, about the y axis.
    HipPitch,
    /// Knee pitch, about the y axis.
    Knee,
}

impl Joint {
    /// The three joints from the body outward.
    pub const ALL: [Joint; 3] = [Joint::HipSwing, Joint::HipPitch, Joint::Knee];

    /// The joint's position in [`Joint::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The joint's name in files (`hip_swing`, `hip_pitch`, `knee`); a column or URDF joint is
    /// called `<LEG>_<joint>`.
    pub const fn name(self) -> &'static str {
        match self {
            Joint::HipSwing => "hip_swing",
            Joint::HipPitch => "hip_pitch",
            Joint::Knee => "knee",
        }
    }
}

impl std::fmt::Display for Joint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which way a knee points: the paper's "front elbow, back knee".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KneeDirection {
    /// Knee behind the hip–foot line, bending like an elbow (front legs); negative knee angles.
    Backward,
    /// Knee ahead of the hip–foot line, bending like a knee (hind legs); positive knee angles.
    Forward,
}

impl KneeDirection {
    /// The sign of the knee angle for this direction.
    pub const fn sign(self) -> f64 {
        match self {
            KneeDirection::Backward => -1.0,
            KneeDirection::Forward => 1.0,
        }
    }
}
