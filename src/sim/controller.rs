//! The controller: the plan's joint targets at time t, and (optionally) heading and position
//! feedback that re-aims the next phases when the body drifts from the plan.
//!
//! Feedback *(ours)*: at the start of each swing phase the body's pose error against the
//! plan's pose, `E = P⁻¹·A`, is measured; during that phase the support feet are moved in the
//! body frame as if the body made the extra motion `C(s) = s·(−g·E)` (clamped), so the body
//! walks back towards the plan under them, and the swing feet land at their planned body-frame
//! positions relative to the corrected body. Offsets a foot carries into its next swing
//! decay to zero during that swing, so the stance returns to nominal.

use super::SimConfig;
use super::balance::{Balance, SupportState};
use crate::gait::{GaitPlan, GaitSample, Phase, SwingProfile};
use crate::path::wrap_angle_rad;
use crate::robot::{JointAngles, Leg, Vec3};

/// Largest correction per phase, translation, in metres.
const MAX_SHIFT_M: f64 = 0.04;
/// Largest correction per phase, yaw, in radians (4°).
const MAX_TURN_RAD: f64 = 0.07;

/// A planar body motion: translation in the body frame and a turn.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Correction {
    x_m: f64,
    y_m: f64,
    yaw_rad: f64,
}

impl Correction {
    /// A world-fixed point `p` (body frame) seen from the body after the motion `s·self`.
    fn inverse_apply(&self, s: f64, p: Vec3) -> Vec3 {
        let (sin, cos) = (-s * self.yaw_rad).sin_cos();
        let (dx, dy) = (p.x - s * self.x_m, p.y - s * self.y_m);
        Vec3::new(cos * dx - sin * dy, sin * dx + cos * dy, p.z)
    }
}

/// The measured planar pose of the body the controller reacts to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlanarPose {
    /// World x in metres.
    pub x_m: f64,
    /// World y in metres.
    pub y_m: f64,
    /// Heading in radians.
    pub yaw_rad: f64,
}

/// Joint targets from the plan, with the feedback and balance state.
pub(super) struct Controller<'p> {
    plan: &'p GaitPlan,
    balance: Option<Balance>,
    gain: f64,
    phase: Option<usize>,
    correction: Correction,
    carried_m: [Vec3; 4],
    last_offset_m: [Vec3; 4],
}

impl<'p> Controller<'p> {
    /// A controller for `plan`; feedback with the configured gain when `config.feedback`.
    pub(super) fn new(plan: &'p GaitPlan, config: &SimConfig) -> Self {
        Self {
            plan,
            balance: config
                .balances(plan.robot())
                .then(|| Balance::new(plan, config)),
            gain: if config.feedback {
                config.feedback_gain
            } else {
                0.0
            },
            phase: None,
            correction: Correction::default(),
            carried_m: [Vec3::default(); 4],
            last_offset_m: [Vec3::default(); 4],
        }
    }

    /// The balance controller, if it is on.
    pub(super) fn balance_mut(&mut self) -> Option<&mut Balance> {
        self.balance.as_mut()
    }

    /// The support legs whose state the balance controller needs at `t_s`, if any.
    pub(super) fn balanced_stance(&self, t_s: f64) -> Option<[Leg; 2]> {
        self.balance.as_ref()?;
        let phase = self.plan.phases().get(self.plan.phase_index_at(t_s))?;
        Balance::stance_at(phase, t_s)
    }

    /// The twelve joint targets at `t_s` for a body measured at `actual`, with the support
    /// state of [`Self::balanced_stance`]'s legs.
    pub(super) fn targets(
        &mut self,
        sample: &GaitSample,
        actual: PlanarPose,
        support: Option<&SupportState>,
    ) -> [JointAngles; 4] {
        if self.gain == 0.0 && self.balance.is_none() {
            return sample.joints;
        }
        let index = self.plan.phase_index_at(sample.t_s);
        let Some(phase) = self.plan.phases().get(index) else {
            return sample.joints;
        };
        let mut feet_m = if self.gain == 0.0 {
            sample.feet_body_m
        } else {
            self.fed_back_feet(index, phase, sample, actual)
        };
        if let Some(balance) = &mut self.balance {
            balance.adjust(index, phase, support, &mut feet_m);
        }
        let robot = self.plan.robot();
        let mut joints = sample.joints;
        for leg in Leg::ALL {
            if let Ok(q) = robot.leg_ik(leg, feet_m[leg.index()]) {
                joints[leg.index()] = q;
            }
        }
        joints
    }

    /// The body-frame feet at `sample` with the feedback's corrections, in `phase` (number
    /// `index`).
    fn fed_back_feet(
        &mut self,
        index: usize,
        phase: &Phase,
        sample: &GaitSample,
        actual: PlanarPose,
    ) -> [Vec3; 4] {
        if self.phase != Some(index) {
            self.phase = Some(index);
            self.carried_m = self.last_offset_m;
            self.correction = if phase.swing.is_some() {
                self.correction_for(phase.body_start, actual)
            } else {
                Correction::default()
            };
        }
        let s = SwingProfile::at((sample.t_s - phase.start_s) / phase.swing_s).progress;
        let mut feet_m = sample.feet_body_m;
        for leg in Leg::ALL {
            let i = leg.index();
            let planned = sample.feet_body_m[i];
            let carried = self.carried_m[i];
            let foot = match phase.swing {
                Some(pair) if pair.contains(leg) => planned + carried * (1.0 - s),
                Some(_) => self.correction.inverse_apply(s, planned + carried),
                None => planned + carried,
            };
            self.last_offset_m[i] = foot - planned;
            feet_m[i] = foot;
        }
        feet_m
    }

    /// `−g·E` for the pose error `E = P⁻¹·A`, clamped.
    fn correction_for(&self, planned: crate::gait::BodyPose, actual: PlanarPose) -> Correction {
        let (sin, cos) = planned.yaw_rad.sin_cos();
        let (dx, dy) = (actual.x_m - planned.x_m, actual.y_m - planned.y_m);
        let (ex, ey) = (cos * dx + sin * dy, -sin * dx + cos * dy);
        let eyaw = wrap_angle_rad(actual.yaw_rad - planned.yaw_rad);
        let (mut x_m, mut y_m) = (-self.gain * ex, -self.gain * ey);
        let shift_m = x_m.hypot(y_m);
        if shift_m > MAX_SHIFT_M {
            x_m *= MAX_SHIFT_M / shift_m;
            y_m *= MAX_SHIFT_M / shift_m;
        }
        Correction {
            x_m,
            y_m,
            yaw_rad: (-self.gain * eyaw).clamp(-MAX_TURN_RAD, MAX_TURN_RAD),
        }
    }
}
