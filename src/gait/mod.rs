//! The trot and steering gait (SPEC §6.2–6.5, paper §4): diagonal pairs, steering-cycle foot
//! displacements from the rotation matrix, swing trajectories, support feet fixed in the
//! world, and the path → gait plan timeline with joint targets from the leg IK.
//!
//! A plan is a list of [`Phase`]s — one diagonal pair swings while the other supports — grouped
//! into [`ScheduleEntry`]s (a straight walk, a steering cycle, a step in place or a stand).
//! [`GaitPlan::timeline`] samples it at the fixed rate; [`GaitPlan::sample_at`] at any time.

mod params;
mod plan;
mod pose;
pub mod preset;
mod profile;
mod route;
mod timeline;

use serde::{Deserialize, Serialize};

use crate::robot::{IkError, Leg};

pub use params::{GAIT_PARAMETERS, GaitParams, REFERENCE_LEG_M, TurnMode};
pub use plan::{GaitPlan, MAX_PHASES, Motion, Phase, ScheduleEntry};
pub use pose::{BodyPose, PlanarTransform};
pub use profile::SwingProfile;
pub use route::plan_along_path;
pub use timeline::{GaitSample, MAX_SAMPLES};

/// A diagonal pair of legs, the unit that swings together in a trot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Pair {
    /// Left front and right hind.
    #[serde(rename = "LF-RH")]
    LfRh,
    /// Right front and left hind.
    #[serde(rename = "RF-LH")]
    RfLh,
}

impl Pair {
    /// The two legs of the pair.
    pub const fn legs(self) -> [Leg; 2] {
        match self {
            Pair::LfRh => [Leg::LF, Leg::RH],
            Pair::RfLh => [Leg::RF, Leg::LH],
        }
    }

    /// The other pair.
    pub const fn other(self) -> Pair {
        match self {
            Pair::LfRh => Pair::RfLh,
            Pair::RfLh => Pair::LfRh,
        }
    }

    /// The pair that swings first in a steering cycle turning by `turn_rad` (ours; SPEC §6.3
    /// leaves it open): the one whose front foot moves outwards — LF-RH turning left, RF-LH
    /// turning right — so that foot lands where it catches the body as it rocks over the
    /// support diagonal. With the other pair first, the front foot moves inwards and right
    /// turns tipped the simulated robot over.
    pub fn leading_turn(turn_rad: f64) -> Pair {
        if turn_rad >= 0.0 {
            Pair::LfRh
        } else {
            Pair::RfLh
        }
    }

    /// Whether `leg` belongs to the pair.
    pub fn contains(self, leg: Leg) -> bool {
        self.legs().contains(&leg)
    }

    /// The pair's name, `LF-RH` or `RF-LH`.
    pub const fn name(self) -> &'static str {
        match self {
            Pair::LfRh => "LF-RH",
            Pair::RfLh => "RF-LH",
        }
    }
}

/// Why a gait could not be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// A parameter is unknown or out of its range.
    #[error("gait parameter {name}: {reason}")]
    Parameter {
        /// The parameter's name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The path to walk has no cells.
    #[error("the path has no cells")]
    EmptyPath,
    /// A foot target of the plan has no joint solution within the limits.
    #[error(
        "at t = {t_s:.3} s, {source} (try a shorter stride_m, a lower step_height_m or a smaller max_turn_deg)"
    )]
    Kinematics {
        /// When in the plan.
        t_s: f64,
        /// The leg and the joint problem.
        source: IkError,
    },
    /// The plan would need more phases than a plan may hold.
    #[error(
        "the plan would need more than {max} phases; raise stride_m or max_turn_deg, or walk a shorter path"
    )]
    TooManyPhases {
        /// The most phases a plan may hold.
        max: usize,
    },
    /// The timeline would be too long to hold.
    #[error(
        "the timeline would have {samples} samples at {rate_hz} Hz, more than the {max} allowed; lower rate_hz"
    )]
    TooManySamples {
        /// Samples the plan needs.
        samples: u64,
        /// The sample rate.
        rate_hz: f64,
        /// The most a timeline may hold.
        max: u64,
    },
}
