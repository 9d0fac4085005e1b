//! Closed-form kinematics of one leg: hip swing about x, then hip pitch and knee about y, thigh
//! and shank hanging along −z at zero angles. Angles are right-handed about +axis, so a
//! positive hip swing moves the foot left (+y) and a positive hip pitch swings it back (−x).

pub use super::joint_angles::{IkError, JointAngles};
use super::leg::{Joint, Leg};
use super::model::Robot;
use super::vec3::Vec3;

/// How far beyond the workspace or a limit a target may lie and still count as on it, so a
/// foot placed exactly at a limit by arithmetic is not refused for a rounding error.
const TOLERANCE: f64 = 1e-9;

/// `atan2(y, x)`, through the cheaper `atan(y/x)` when `x > 0` (the same angle: a leg's
/// solution almost always lies there, and the IK is the gait timeline's hot spot).
fn atan2(y: f64, x: f64) -> f64 {
    if x > 0.0 { (y / x).atan() } else { y.atan2(x) }
}

impl Robot {
    /// Inverse kinematics: the joint angles that put the foot centre of `leg` at `foot_m` (body
    /// frame), on the branch of the leg's knee direction, within the joint limits.
    pub fn leg_ik(&self, leg: Leg, foot_m: Vec3) -> Result<JointAngles, IkError> {
        if let Some(imported) = &self.imported {
            return imported.leg(leg).chain.ik(leg, foot_m);
        }
        if !foot_m.is_finite() {
            return Err(IkError::NotFinite { leg });
        }
        let mount = self.mount(leg);
        let from_hip = foot_m - mount.hip_m;
        let (thigh, shank) = (self.thigh.length_m, self.shank.length_m);
        // The hip swing turns the leg plane about x; in that plane the foot lies `reach_yz`
        // below the hip.
        let reach_yz = (from_hip.y * from_hip.y + from_hip.z * from_hip.z).sqrt();
        let hip_swing_rad = atan2(from_hip.y, -from_hip.z);
        let distance_sq = from_hip.x * from_hip.x + reach_yz * reach_yz;
        let cos_knee = (distance_sq - thigh * thigh - shank * shank) / (2.0 * thigh * shank);
        if !(-1.0 - TOLERANCE..=1.0 + TOLERANCE).contains(&cos_knee) {
            return Err(IkError::Unreachable {
                leg,
                distance_m: distance_sq.sqrt(),
                min_m: (thigh - shank).abs(),
                max_m: thigh + shank,
            });
        }
        let cos_knee = cos_knee.clamp(-1.0, 1.0);
        let sign = mount.knee_points.sign();
        let knee_rad = sign * cos_knee.acos();
        let sin_knee = sign * (1.0 - cos_knee * cos_knee).sqrt();
        // Hip pitch = (direction of the foot from −z) − (angle the bent knee adds), folded into
        // one atan2 by the angle-difference identity.
        let (foot_y, foot_x) = (-from_hip.x, reach_yz);
        let (bend_y, bend_x) = (shank * sin_knee, thigh + shank * cos_knee);
        let hip_pitch_rad = atan2(
            foot_y * bend_x - foot_x * bend_y,
            foot_x * bend_x + foot_y * bend_y,
        );
        let angles = JointAngles {
            hip_swing_rad,
            hip_pitch_rad,
            knee_rad,
        };
        for joint in Joint::ALL {
            let angle_rad = angles.get(joint);
            let [min_rad, max_rad] = self.joint_range_rad(leg, joint);
            if angle_rad < min_rad - TOLERANCE || angle_rad > max_rad + TOLERANCE {
                return Err(IkError::JointLimit {
                    leg,
                    joint,
                    angle_rad,
                    min_rad,
                    max_rad,
                });
            }
        }
        Ok(angles)
    }

    /// Forward kinematics: the foot centre of `leg` in the body frame for joint angles `q`.
    pub fn leg_fk(&self, leg: Leg, q: JointAngles) -> Vec3 {
        let [_, _, foot] = self.leg_chain_fk(leg, q);
        foot
    }

    /// Forward kinematics of the whole leg: the hip, the knee and the foot centre of `leg` in
    /// the body frame for joint angles `q` (what a renderer draws the links between); for a
    /// robot from a URDF the hip is its flexion joint.
    pub fn leg_chain_fk(&self, leg: Leg, q: JointAngles) -> [Vec3; 3] {
        if let Some(imported) = &self.imported {
            return imported.leg(leg).chain.chain_fk(q);
        }
        let (thigh, shank) = (self.thigh.length_m, self.shank.length_m);
        let pitch = q.hip_pitch_rad;
        let shank_pitch = q.hip_pitch_rad + q.knee_rad;
        // In the leg plane (after the hip swing): forward and downward components.
        let knee_forward = -thigh * pitch.sin();
        let knee_down = -thigh * pitch.cos();
        let forward = knee_forward - shank * shank_pitch.sin();
        let down = knee_down - shank * shank_pitch.cos();
        let (sin_swing, cos_swing) = q.hip_swing_rad.sin_cos();
        let hip = self.mount(leg).hip_m;
        let in_plane =
            |forward: f64, down: f64| hip + Vec3::new(forward, -sin_swing * down, cos_swing * down);
        [
            hip,
            in_plane(knee_forward, knee_down),
            in_plane(forward, down),
        ]
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn robot() -> Robot {
        Robot::builtin().unwrap()
    }

    #[test]
    fn nominal_stance_bends_front_elbows_back_and_hind_knees_forward() {
        let robot = robot();
        for leg in Leg::ALL {
            let q = robot.leg_ik(leg, robot.nominal_foot_m(leg)).unwrap();
            assert!(q.hip_swing_rad.abs() < 1e-12);
            let front = matches!(leg, Leg::RF | Leg::LF);
            // A front knee behind the foot: positive hip pitch, negative knee.
            assert_eq!(q.knee_rad < 0.0, front, "{leg}: {q:?}");
            assert_eq!(q.hip_pitch_rad > 0.0, front, "{leg}: {q:?}");
            // The knee itself lies behind (front) or ahead of (hind) the hip–foot line.
            let knee_x = -robot.thigh.length_m * q.hip_pitch_rad.sin();
            assert_eq!(knee_x < 0.0, front);
        }
    }

    #[test]
    fn unreachable_and_limit_violations_are_errors() {
        let robot = robot();
        let hip = robot.mount(Leg::RF).hip_m;
        let too_far = hip + Vec3::new(0.0, 0.0, -0.7);
        assert!(matches!(
            robot.leg_ik(Leg::RF, too_far),
            Err(IkError::Unreachable { leg: Leg::RF, .. })
        ));
        let sideways = hip + Vec3::new(0.0, 0.35, -0.3);
        assert!(matches!(
            robot.leg_ik(Leg::RF, sideways),
            Err(IkError::JointLimit {
                joint: Joint::HipSwing,
                ..
            })
        ));
        let straight = hip + Vec3::new(0.0, 0.0, -0.6);
        assert!(matches!(
            robot.leg_ik(Leg::RF, straight),
            Err(IkError::JointLimit {
                joint: Joint::Knee,
                ..
            })
        ));
        let nan = Vec3::new(f64::NAN, 0.0, 0.0);
        assert_eq!(
            robot.leg_ik(Leg::LH, nan),
            Err(IkError::NotFinite { leg: Leg::LH })
        );
    }

    #[test]
    fn ik_inverts_fk_on_joint_samples() {
        let robot = robot();
        for leg in Leg::ALL {
            let sign = robot.mount(leg).knee_points.sign();
            let q = JointAngles {
                hip_swing_rad: 0.2,
                hip_pitch_rad: -0.4 * sign,
                knee_rad: 1.1 * sign,
            };
            let back = robot.leg_ik(leg, robot.leg_fk(leg, q)).unwrap();
            for joint in Joint::ALL {
                assert!(
                    (back.get(joint) - q.get(joint)).abs() < 1e-9,
                    "{leg} {joint}"
                );
            }
        }
    }

    proptest! {
        #[test]
        fn fk_of_ik_is_identity_on_reachable_targets(
            leg_index in 0usize..4,
            dx in -0.25f64..0.25,
            dy in -0.15f64..0.15,
            dz in -0.55f64..-0.2,
        ) {
            let robot = robot();
            let leg = Leg::ALL[leg_index];
            let target = robot.mount(leg).hip_m + Vec3::new(dx, dy, dz);
            let solution = robot.leg_ik(leg, target);
            prop_assume!(solution.is_ok());
            let q = solution.unwrap();
            let error_m = (robot.leg_fk(leg, q) - target).length();
            prop_assert!(error_m < 1e-9, "{leg}: error {error_m} m for {target:?}");
        }
    }
}
