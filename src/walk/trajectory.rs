//! The robot over time: a planned gait timeline or a recorded simulation log behind one type,
//! so the status line, the plots' cursor, the 3D view and the offscreen renderer all pose the
//! robot the same way.

use std::borrow::Cow;

use crate::gait::GaitSample;
use crate::robot::JointAngles;
use crate::sim::Record;

/// The robot at one instant of a walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkState {
    /// The time, seconds.
    pub t_s: f64,
    /// Body origin in world metres.
    pub body_m: [f64; 3],
    /// Body roll, pitch and yaw (rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`), radians; a plan keeps
    /// the body level (roll and pitch 0).
    pub roll_pitch_yaw_rad: [f64; 3],
    /// Joint angles: measured in a simulation, the targets in a plan.
    pub joints: [JointAngles; 4],
    /// Whether each foot is on the ground.
    pub contact: [bool; 4],
    /// Whole-robot CoM (a plan gives the body origin), world metres: the trail's points.
    pub com_m: [f64; 3],
    /// Whether this was recorded by the simulation (else planned).
    pub recorded: bool,
}

impl WalkState {
    fn planned(sample: &GaitSample) -> Self {
        let body = sample.body;
        let body_m = [body.x_m, body.y_m, body.z_m];
        Self {
            t_s: sample.t_s,
            body_m,
            roll_pitch_yaw_rad: [0.0, 0.0, body.yaw_rad],
            joints: sample.joints,
            contact: sample.contact,
            com_m: body_m,
            recorded: false,
        }
    }

    fn recorded(record: &Record) -> Self {
        Self {
            t_s: record.t_s,
            body_m: record.body_m,
            roll_pitch_yaw_rad: [record.roll_rad, record.pitch_rad, record.yaw_rad],
            joints: record.measured,
            contact: record.foot_contact,
            com_m: record.com_m,
            recorded: true,
        }
    }
}

/// A walk over time, borrowed or owned.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory<'a> {
    /// A gait timeline (planned, or read back from `diaco gait --out`).
    Planned(Cow<'a, [GaitSample]>),
    /// A simulation log (`diaco simulate --out`).
    Recorded(Cow<'a, [Record]>),
}

/// The most points of a trail; longer trails are thinned evenly.
pub const MAX_TRAIL_POINTS: usize = 2000;

impl<'a> Trajectory<'a> {
    /// The planned timeline `samples`.
    pub fn planned(samples: &'a [GaitSample]) -> Self {
        Trajectory::Planned(Cow::Borrowed(samples))
    }

    /// The recorded log `records`.
    pub fn recorded(records: &'a [Record]) -> Self {
        Trajectory::Recorded(Cow::Borrowed(records))
    }

    /// A copy that owns its samples (for a job on another thread).
    pub fn into_owned(self) -> Trajectory<'static> {
        match self {
            Trajectory::Planned(samples) => Trajectory::Planned(Cow::Owned(samples.into_owned())),
            Trajectory::Recorded(records) => Trajectory::Recorded(Cow::Owned(records.into_owned())),
        }
    }

    /// How many instants it holds.
    pub fn len(&self) -> usize {
        match self {
            Trajectory::Planned(samples) => samples.len(),
            Trajectory::Recorded(records) => records.len(),
        }
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn time_s(&self, index: usize) -> f64 {
        match self {
            Trajectory::Planned(samples) => samples[index].t_s,
            Trajectory::Recorded(records) => records[index].t_s,
        }
    }

    /// The time of the last instant, seconds (0 when empty).
    pub fn end_s(&self) -> f64 {
        self.len()
            .checked_sub(1)
            .map_or(0.0, |last| self.time_s(last))
    }

    /// The index of the last instant at or before `t_s` (the first one before the start);
    /// `None` when empty.
    pub fn index_at(&self, t_s: f64) -> Option<usize> {
        let after = match self {
            Trajectory::Planned(samples) => samples.partition_point(|s| s.t_s <= t_s),
            Trajectory::Recorded(records) => records.partition_point(|r| r.t_s <= t_s),
        };
        after.max(1).min(self.len()).checked_sub(1)
    }

    /// The state at instant `index`.
    fn state(&self, index: usize) -> WalkState {
        match self {
            Trajectory::Planned(samples) => WalkState::planned(&samples[index]),
            Trajectory::Recorded(records) => WalkState::recorded(&records[index]),
        }
    }

    /// The robot at the last instant at or before `t_s` (`None` when empty).
    pub fn state_at(&self, t_s: f64) -> Option<WalkState> {
        self.index_at(t_s).map(|index| self.state(index))
    }

    /// The trail of [`WalkState::com_m`] from the start through `t_s`, thinned evenly to at
    /// most [`MAX_TRAIL_POINTS`] points, always ending at the shown one.
    pub fn trail_until(&self, t_s: f64) -> Vec<[f64; 3]> {
        let Some(last) = self.index_at(t_s) else {
            return Vec::new();
        };
        let count = last + 1;
        let stride = count.div_ceil(MAX_TRAIL_POINTS - 1).max(1);
        let mut trail: Vec<[f64; 3]> = (0..count)
            .step_by(stride)
            .map(|index| self.state(index).com_m)
            .collect();
        if !last.is_multiple_of(stride) {
            trail.push(self.state(last).com_m);
        }
        trail
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset;
    use crate::robot::Robot;

    #[test]
    fn the_state_at_a_time_is_the_instant_before_it() {
        let robot = Robot::builtin().unwrap_or_else(|e| panic!("{e}"));
        let plan = preset::steering(&robot, &preset::Preset::Steering.params(), 1.0)
            .unwrap_or_else(|e| panic!("{e}"));
        let samples = plan.timeline().unwrap_or_else(|e| panic!("{e}"));
        let trajectory = Trajectory::planned(&samples);
        let first = trajectory.state_at(-1.0).map(|s| s.t_s);
        assert_eq!(first, Some(samples[0].t_s));
        let mid = samples[samples.len() / 2].t_s;
        assert_eq!(trajectory.state_at(mid + 1e-9).map(|s| s.t_s), Some(mid));
        assert_eq!(trajectory.end_s(), samples[samples.len() - 1].t_s);
        let trail = trajectory.trail_until(f64::INFINITY);
        assert!(trail.len() <= MAX_TRAIL_POINTS);
        assert_eq!(
            trail.last().copied(),
            trajectory.state_at(f64::INFINITY).map(|s| s.com_m)
        );
        assert!(Trajectory::recorded(&[]).state_at(0.0).is_none());
        assert!(Trajectory::recorded(&[]).trail_until(1.0).is_empty());
    }
}
