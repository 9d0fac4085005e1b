//! Balance on the support diagonal *(ours)*: while one diagonal pair carries the body, two
//! point feet are a line and the robot an inverted pendulum about it (on a Go1 its lean grows
//! by a factor e every 0.18 s, `√(J / m g h)`), until a swinging foot touches down early and is
//! dragged along its swing. The ground gives no moment about that line, so only gravity
//! changes the robot's angular momentum `L` about it: `L̇ = m·g·h·θ`, with `θ` the lean of the
//! centre of mass across the line (its offset over its height `h`). What the legs can change
//! at once is `θ` itself: rolling the body (with the swinging legs fixed to it) by `β` about
//! the support line moves the centre of mass across it by about `−b·β·h`, `b = I / J`
//! (`I` the moment of inertia of the body and the swinging legs about the line through the
//! centre of mass, `J = m·h² + I`), with `L` unchanged. So the controller is a cascade:
//!
//! ```text
//! θ* = −k_L · L / (m·g·h)                 the lean that makes L decay at the rate k_L,
//! β ← β + k_θ · (θ − θ*) / b · Δt         the roll that brings θ to θ*, at the rate k_θ,
//! ```
//!
//! so that `L̇ = m·g·h·θ* = −k_L·L` and, with `L` gone, the centre of mass rests over the line.
//! `k_L` is `balance_rate_per_s` (4/s: about the pendulum's own rate, 1/0.18 s), `k_θ` is
//! `balance_servo_per_s` (10/s: slower than the position motors, which follow a roll within a
//! few steps, and fast against `k_L`); both were chosen over the steering ensembles of the
//! three URDF robots (docs/simulation.md, Balance). `θ`, `L`, `m`, `h` and `I` are measured
//! from the rapier bodies at each step, against the line through the two support feet. The
//! roll is clamped to `balance_max_deg` and changes by at most 6 rad/s. It turns the stance
//! feet's body-frame targets about the support line through the body origin.
//!
//! It acts from 10 % to 90 % of a swing, while the swinging feet are more than about 5 % of
//! the step height up (before and after, four feet carry the body and a roll moves it about
//! four times as much); outside that the roll returns to zero at that rate. Before the first step
//! the feet are moved under the centre of mass (its horizontal offset from the body origin),
//! so both diagonals pass under it.
//!
//! It balances only phases whose planned body stays in place (stepping and turning in place,
//! the steering preset and the corners of a walk): a body planned to cross the support line
//! (straight walking) is a fall the legs catch by design, which no body roll can hold.

use glam::{DQuat, DVec3};

use super::{GRAVITY_M_PER_S2, SimConfig};
use crate::gait::{GaitPlan, Phase};
use crate::robot::{Leg, Vec3};

/// A phase whose planned body moves less than this, metres (and turns any amount), is
/// balanced.
const IN_PLACE_M: f64 = 1e-3;

/// What the balance controller measures on the robot at a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SupportState {
    /// The whole robot's centre of mass in the world, metres.
    pub com_m: DVec3,
    /// The robot's mass, kg.
    pub mass_kg: f64,
    /// The two support feet's centres in the world, in the pair's order, metres.
    pub feet_m: [DVec3; 2],
    /// The moment of inertia about the support line's direction through the centre of mass of
    /// every body but the two stance legs', kg·m².
    pub inertia_kg_m2: f64,
    /// The robot's angular momentum about the support line (through the first foot, along
    /// the line from it to the second), kg·m²/s.
    pub angular_momentum_kg_m2_per_s: f64,
}

/// The lean of the centre of mass across the support line `θ`, the model's `b = I / J` and
/// the height `h` of the centre of mass over the line, from a measured state; `None` if the
/// feet coincide or the centre of mass is not above them.
fn pendulum(state: &SupportState, foot_radius_m: f64) -> Option<(f64, f64, f64)> {
    let [a_m, b_m] = state.feet_m;
    let along = DVec3::new(b_m.x - a_m.x, b_m.y - a_m.y, 0.0).try_normalize()?;
    let across = along.cross(DVec3::Z);
    let height_m = state.com_m.z - (a_m.z + b_m.z) / 2.0 + foot_radius_m;
    if height_m <= 0.0 {
        return None;
    }
    let theta = across.dot(state.com_m - a_m) / height_m;
    let inertia = state.mass_kg * height_m * height_m + state.inertia_kg_m2;
    Some((theta, state.inertia_kg_m2 / inertia, height_m))
}

/// A roll of the body about a body-frame axis.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Roll {
    axis: DVec3,
    angle_rad: f64,
}

impl Roll {
    /// A body-frame point as seen from the body rolled by this roll.
    fn seen_after(&self, p: Vec3) -> Vec3 {
        let turned = DQuat::from_axis_angle(self.axis, -self.angle_rad) * DVec3::new(p.x, p.y, p.z);
        Vec3::new(turned.x, turned.y, turned.z)
    }
}

/// The balance controller's state.
pub(super) struct Balance {
    rate_per_s: f64,
    servo_per_s: f64,
    max_rad: f64,
    step_s: f64,
    foot_radius_m: f64,
    /// Where the feet are moved in the body frame, so they centre under the centre of mass.
    centre_shift_m: Vec3,
    phase: Option<usize>,
    /// The roll commanded in this phase, about the support line (`β`).
    roll: Roll,
}

/// The fastest the commanded roll changes, rad/s.
const MAX_ROLL_RATE_RAD_PER_S: f64 = 6.0;
/// The part of a swing at each end in which the balance does not act: the swinging feet are
/// still within about 5 % of the step height of the ground.
const SWING_EDGE: f64 = 0.1;

impl Balance {
    /// A controller for `plan` with the settings of `config`.
    pub(super) fn new(plan: &GaitPlan, config: &SimConfig) -> Self {
        Self {
            rate_per_s: config.balance_rate_per_s,
            servo_per_s: config.balance_servo_per_s,
            max_rad: config.balance_max_deg.to_radians(),
            step_s: config.step_s,
            foot_radius_m: plan.robot().foot.radius_m,
            centre_shift_m: Vec3::default(),
            phase: None,
            roll: Roll {
                axis: DVec3::X,
                angle_rad: 0.0,
            },
        }
    }

    /// Moves every foot by the centre of mass's horizontal offset `com_body_m` from the body
    /// origin (body frame).
    pub(super) fn centre_under(&mut self, com_body_m: Vec3) {
        self.centre_shift_m = Vec3::new(com_body_m.x, com_body_m.y, 0.0);
    }

    /// The stance legs of `phase` if it is balanced: it has a swing pair and its planned body
    /// stays in place.
    fn balanced_stance(phase: &Phase) -> Option<[Leg; 2]> {
        let swing = phase.swing?;
        let moved_m = (phase.body_end.x_m - phase.body_start.x_m)
            .hypot(phase.body_end.y_m - phase.body_start.y_m);
        (moved_m < IN_PLACE_M).then(|| swing.other().legs())
    }

    /// The support pair to measure at `t_s` in `phase`: the stance legs of a balanced phase
    /// while the swing feet are off the ground.
    pub(super) fn stance_at(phase: &Phase, t_s: f64) -> Option<[Leg; 2]> {
        let tau = (t_s - phase.start_s) / phase.swing_s;
        Self::balanced_stance(phase).filter(|_| SWING_EDGE < tau && tau < 1.0 - SWING_EDGE)
    }

    /// Adjusts the body-frame feet `feet_m` of phase `index`, given the support state measured
    /// for [`Self::stance_at`]'s legs (`None` where it names none).
    pub(super) fn adjust(
        &mut self,
        index: usize,
        phase: &Phase,
        state: Option<&SupportState>,
        feet_m: &mut [Vec3; 4],
    ) {
        let stance = Self::balanced_stance(phase);
        if self.phase != Some(index) {
            self.phase = Some(index);
            self.roll.angle_rad = 0.0;
            if let Some([a, b]) = stance.map(|legs| legs.map(|leg| feet_m[leg.index()]))
                && let Some(axis) = DVec3::new(b.x - a.x, b.y - a.y, 0.0).try_normalize()
            {
                self.roll.axis = axis;
            }
        }
        let target = state.map_or(0.0, |state| self.target_rad(state));
        let step = MAX_ROLL_RATE_RAD_PER_S * self.step_s;
        self.roll.angle_rad += (target - self.roll.angle_rad).clamp(-step, step);
        for leg in Leg::ALL {
            let i = leg.index();
            let mut foot = feet_m[i] + self.centre_shift_m;
            if stance.is_some_and(|legs| legs.contains(&leg)) {
                foot = self.roll.seen_after(foot);
            }
            feet_m[i] = foot;
        }
    }

    /// The roll the cascade asks for (the module's formula), clamped to `max_rad`.
    fn target_rad(&self, state: &SupportState) -> f64 {
        let Some((theta, b, height_m)) = pendulum(state, self.foot_radius_m) else {
            return 0.0;
        };
        let lean_wanted = -self.rate_per_s * state.angular_momentum_kg_m2_per_s
            / (state.mass_kg * GRAVITY_M_PER_S2 * height_m);
        let target =
            self.roll.angle_rad + self.servo_per_s * (theta - lean_wanted) / b * self.step_s;
        if target.is_finite() {
            target.clamp(-self.max_rad, self.max_rad)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset::{self, Preset};
    use crate::robot::Robot;

    /// A robot of 10 kg with its centre of mass `offset_m` across the line from (0.2, 0.1) to
    /// (−0.2, −0.1) at 0.3 m, 0.1 kg·m² about that line besides the stance legs, and the
    /// angular momentum `momentum` about it.
    fn state(offset_m: f64, momentum: f64) -> SupportState {
        let along = DVec3::new(-0.4, -0.2, 0.0).normalize();
        SupportState {
            com_m: DVec3::new(0.0, 0.0, 0.3) + along.cross(DVec3::Z) * offset_m,
            mass_kg: 10.0,
            feet_m: [DVec3::new(0.2, 0.1, 0.0), DVec3::new(-0.2, -0.1, 0.0)],
            inertia_kg_m2: 0.1,
            angular_momentum_kg_m2_per_s: momentum,
        }
    }

    fn controller() -> Balance {
        let robot = Robot::builtin().unwrap();
        let plan = preset::steering(&robot, &Preset::Steering.params(), 0.4).unwrap();
        Balance::new(&plan, &SimConfig::default())
    }

    #[test]
    fn the_lean_is_the_offset_across_the_support_line_over_the_height() {
        let (theta, b, height_m) = pendulum(&state(0.006, 0.0), 0.0).unwrap();
        assert!((height_m - 0.3).abs() < 1e-12);
        assert!((theta - 0.02).abs() < 1e-12, "{theta}");
        assert!((b - 0.1 / (10.0 * 0.09 + 0.1)).abs() < 1e-12);
        let mut flat = state(0.0, 0.0);
        flat.feet_m[1] = flat.feet_m[0];
        assert_eq!(pendulum(&flat, 0.0), None);
    }

    #[test]
    fn a_lean_rolls_the_body_towards_it_and_momentum_asks_for_a_lean_against_it() {
        let balance = controller();
        // Leaning across the line: roll the same way, so the rest of the robot moves back.
        assert!(balance.target_rad(&state(0.003, 0.0)) > 0.0);
        assert!(balance.target_rad(&state(-0.003, 0.0)) < 0.0);
        // Upright but turning over (positive momentum about the line): lean against it first.
        assert!(balance.target_rad(&state(0.0, 0.05)) > 0.0);
        // Balanced and at rest: no roll.
        assert_eq!(balance.target_rad(&state(0.0, 0.0)), 0.0);
        // Never beyond the limit.
        let far = balance.target_rad(&state(0.2, 0.0));
        assert!((far - SimConfig::default().balance_max_deg.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn only_in_place_swings_are_balanced_and_only_while_the_feet_are_up() {
        let robot = Robot::builtin().unwrap();
        let plan = preset::steering(&robot, &Preset::Steering.params(), 0.4).unwrap();
        let phase = &plan.phases()[1];
        assert!(phase.swing.is_some());
        let at = |tau: f64| Balance::stance_at(phase, phase.start_s + tau * phase.swing_s);
        let stance = phase.swing.unwrap().other().legs();
        assert_eq!(at(0.5), Some(stance));
        assert_eq!(at(0.05), None);
        assert_eq!(at(0.95), None);
        let mut walking = phase.clone();
        walking.body_end.x_m += 0.1;
        assert_eq!(
            Balance::stance_at(&walking, phase.start_s + 0.5 * phase.swing_s),
            None
        );
    }
}
