//! Sampling a plan: body pose, feet in the world and in the body frame, the twelve joint
//! targets from the leg IK, and the contact flags, at any time or at the plan's fixed rate.

use super::GaitError;
use rayon::prelude::*;

use super::plan::{GaitPlan, Phase};
use super::pose::BodyPose;
use super::profile::SwingProfile;
use crate::robot::{JointAngles, Leg, Vec3};

/// The most samples a timeline may hold (about 83 minutes at 100 Hz, some 180 MB and as much
/// again for its CSV text), so a huge map or rate is refused with a clear message, checked
/// before the timeline is allocated, instead of exhausting memory.
pub const MAX_SAMPLES: u64 = 500_000;

/// Samples per parallel work item of [`GaitPlan::timeline`].
const SAMPLES_PER_TASK: usize = 2048;

/// The plan at one instant. Per-leg arrays are in [`Leg::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GaitSample {
    /// Time in seconds.
    pub t_s: f64,
    /// Body pose.
    pub body: BodyPose,
    /// Foot centres in the world, metres.
    pub feet_world_m: [Vec3; 4],
    /// Foot centres in the body frame, metres.
    pub feet_body_m: [Vec3; 4],
    /// Joint targets.
    pub joints: [JointAngles; 4],
    /// Whether each foot is on the ground.
    pub contact: [bool; 4],
}

impl GaitPlan {
    /// The number of samples of [`GaitPlan::timeline`]: every `1/rate_hz` from 0 through the
    /// end.
    pub fn sample_count(&self) -> u64 {
        ((self.duration_s() * self.params.rate_hz + 1e-9).floor() as u64).saturating_add(1)
    }

    /// The plan sampled every `1/rate_hz` seconds from 0 through its end. Fails at the first
    /// sample whose feet the legs cannot reach within their limits. Samples are computed in
    /// parallel; each depends only on its time, so the result is the same on any machine.
    pub fn timeline(&self) -> Result<Vec<GaitSample>, GaitError> {
        let samples = self.sample_count();
        if samples > MAX_SAMPLES {
            return Err(GaitError::TooManySamples {
                samples,
                rate_hz: self.params.rate_hz,
                max: MAX_SAMPLES,
            });
        }
        // The bound above keeps the count within `usize`.
        let samples = samples as usize;
        let mut timeline = vec![GaitSample::default(); samples];
        // Each task fills a run of samples in place, walking the phases forward, and stops at
        // its first failure; the first failing task in time order holds the earliest one.
        let failures: Vec<Option<GaitError>> = timeline
            .par_chunks_mut(SAMPLES_PER_TASK)
            .enumerate()
            .map(|(task, slots)| {
                let first = task * SAMPLES_PER_TASK;
                let mut phase = self.phase_index_at(self.sample_time_s(first));
                for (offset, slot) in slots.iter_mut().enumerate() {
                    let t_s = self.sample_time_s(first + offset);
                    while phase + 1 < self.phases.len() && t_s >= self.phases[phase].end_s() {
                        phase += 1;
                    }
                    if let Err(error) = self.fill(self.phases.get(phase), t_s, slot) {
                        return Some(error);
                    }
                }
                None
            })
            .collect();
        match failures.into_iter().flatten().next() {
            Some(error) => Err(error),
            None => Ok(timeline),
        }
    }

    /// The time of sample `k` of the timeline.
    fn sample_time_s(&self, k: usize) -> f64 {
        k as f64 / self.params.rate_hz
    }

    /// The index into [`GaitPlan::phases`] of the phase running at `t_s` (the first from before
    /// the start, the last from its end on; 0 for a plan without phases).
    pub fn phase_index_at(&self, t_s: f64) -> usize {
        self.phases
            .partition_point(|phase| phase.end_s() <= t_s)
            .min(self.phases.len().saturating_sub(1))
    }

    /// The plan at time `t_s`; before 0 it is the start, after the end the final stance.
    pub fn sample_at(&self, t_s: f64) -> Result<GaitSample, GaitError> {
        let t_s = t_s.clamp(0.0, self.duration_s());
        let mut sample = GaitSample::default();
        self.fill(self.phases.get(self.phase_index_at(t_s)), t_s, &mut sample)?;
        Ok(sample)
    }

    /// Writes the sample at `t_s` within `phase` into `out` (`None`: a plan without phases
    /// stands still).
    fn fill(&self, phase: Option<&Phase>, t_s: f64, out: &mut GaitSample) -> Result<(), GaitError> {
        let foot_radius_m = self.robot.foot.radius_m;
        out.t_s = t_s;
        let Some(phase) = phase else {
            out.body = self.initial_pose;
            out.feet_world_m = self
                .initial_feet_m
                .map(|[x, y]| Vec3::new(x, y, foot_radius_m));
            out.contact = [true; 4];
            return self.solve(out);
        };
        let tau = (t_s - phase.start_s) / phase.swing_s;
        let profile = SwingProfile::at(tau);
        out.body = phase.body_start.lerp(&phase.body_end, profile.progress);
        let swinging = 0.0 < tau && tau < 1.0;
        for leg in Leg::ALL {
            let i = leg.index();
            let [x, y] = phase.feet_start_m[i];
            let swings = phase.swing.is_some_and(|pair| pair.contains(leg));
            out.contact[i] = !(swings && swinging);
            out.feet_world_m[i] = if swings {
                let [forward, lateral] = phase.split_m[i];
                Vec3::new(
                    x + profile.progress * forward[0] + profile.lateral * lateral[0],
                    y + profile.progress * forward[1] + profile.lateral * lateral[1],
                    foot_radius_m + profile.height * self.params.step_height_m,
                )
            } else {
                Vec3::new(x, y, foot_radius_m)
            };
        }
        self.solve(out)
    }

    /// Completes a sample from its time, body pose and world feet: the feet in the body frame
    /// and the joint targets.
    fn solve(&self, out: &mut GaitSample) -> Result<(), GaitError> {
        let body_from_world = out.body.body_from_world();
        for leg in Leg::ALL {
            let i = leg.index();
            out.feet_body_m[i] = body_from_world.apply(out.feet_world_m[i]);
            out.joints[i] = self
                .robot
                .leg_ik(leg, out.feet_body_m[i])
                .map_err(|source| GaitError::Kinematics {
                    t_s: out.t_s,
                    source,
                })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset::{self, Preset};
    use crate::gait::{Motion, Pair};
    use crate::robot::Robot;

    fn steering_plan() -> GaitPlan {
        let robot = Robot::builtin().unwrap();
        let params = Preset::Steering.params();
        preset::steering(&robot, &params, std::f64::consts::FRAC_PI_2).unwrap()
    }

    #[test]
    fn samples_every_step_from_zero_through_the_end() {
        let plan = steering_plan();
        let timeline = plan.timeline().unwrap();
        assert_eq!(timeline.len(), 2001);
        assert_eq!(timeline[0].t_s, 0.0);
        assert_eq!(timeline[2000].t_s, 20.0);
        assert_eq!(timeline[150], plan.sample_at(1.5).unwrap());
        assert_eq!(plan.sample_at(-1.0).unwrap().body, timeline[0].body);
        assert_eq!(plan.sample_at(99.0).unwrap().body, timeline[2000].body);
    }

    #[test]
    fn support_feet_stay_fixed_in_the_world_and_swing_feet_lift() {
        let plan = steering_plan();
        let foot_radius_m = plan.robot().foot.radius_m;
        let timeline = plan.timeline().unwrap();
        for pair in timeline.windows(2) {
            for leg in Leg::ALL {
                let i = leg.index();
                if pair[0].contact[i] && pair[1].contact[i] {
                    let moved = (pair[1].feet_world_m[i] - pair[0].feet_world_m[i]).length();
                    assert!(moved < 1e-12, "{leg} at {}: {moved}", pair[0].t_s);
                }
                if !pair[0].contact[i] {
                    assert!(pair[0].feet_world_m[i].z > foot_radius_m);
                }
            }
        }
        // The first 2 s: RF-LH swings, LF-RH supports.
        let early = plan.sample_at(1.0).unwrap();
        assert_eq!(early.contact, [false, true, false, true]);
    }

    #[test]
    fn swing_feet_move_sideways_only_above_half_the_step_height() {
        let plan = steering_plan();
        let params = *plan.params();
        let foot_radius_m = plan.robot().foot.radius_m;
        let timeline = plan.timeline().unwrap();
        for entry in plan.schedule() {
            let Motion::Steer { .. } = entry.motion else {
                continue;
            };
            let frame = entry.body_start.body_from_world();
            for phase in &plan.phases()[entry.phases.clone()] {
                let Some(pair) = phase.swing else { continue };
                for leg in pair.legs() {
                    let i = leg.index();
                    let lateral = |[x, y]: [f64; 2]| frame.apply(Vec3::new(x, y, 0.0)).y;
                    let (y_start, y_end) =
                        (lateral(phase.feet_start_m[i]), lateral(phase.feet_end_m[i]));
                    assert!((y_end - y_start).abs() > 0.05, "{leg} moves sideways");
                    for sample in timeline
                        .iter()
                        .filter(|s| s.t_s > phase.start_s && s.t_s < phase.start_s + phase.swing_s)
                    {
                        let foot = sample.feet_world_m[i];
                        let y = lateral([foot.x, foot.y]);
                        if foot.z - foot_radius_m < params.step_height_m / 2.0 - 1e-12 {
                            let rising = sample.t_s < phase.start_s + phase.swing_s / 2.0;
                            let expected = if rising { y_start } else { y_end };
                            assert!((y - expected).abs() < 1e-12, "{leg} at {}", sample.t_s);
                        }
                    }
                }
            }
        }
        assert_eq!(plan.phases()[1].swing, Some(Pair::LfRh));
    }

    #[test]
    fn unreachable_feet_fail_at_the_first_bad_sample() {
        let robot = Robot::builtin().unwrap();
        let mut params = Preset::Steering.params();
        params.step_height_m = 0.3;
        let plan = preset::steering(&robot, &params, std::f64::consts::FRAC_PI_2).unwrap();
        let Err(GaitError::Kinematics { t_s, .. }) = plan.timeline() else {
            panic!("a 0.3 m step folds the knee past its limit");
        };
        assert!(t_s > 0.0 && t_s < 1.0, "{t_s}");
        let step_s = 1.0 / params.rate_hz;
        assert!(plan.sample_at(t_s).is_err());
        assert!(plan.sample_at(t_s - step_s).is_ok());
    }
}
