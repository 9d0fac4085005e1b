//! Closed-form kinematics of a leg read from a URDF: an abduction joint about the body's ±x
//! axis, then flexion and knee joints about ±y, with any offsets between them (a Go1's hip
//! sits 8 cm outside its abduction axis, an ANYmal's foot ahead of its shank). The offsets and
//! axis signs are those of the URDF's joints at zero angles, expressed in the body frame, so
//! the foot is the product of exponentials `P1 + Rx(a)·(o1 + Ry(b)·(o2 + Ry(c)·o3))`, and the
//! inverse has a closed form: the abduction from the foot's distance to the leg plane, then a
//! planar two-link arm.

use std::f64::consts::{PI, TAU};

use super::joint_angles::{IkError, JointAngles};
use super::leg::{Joint, KneeDirection, Leg};
use super::vec3::Vec3;

/// How far beyond the workspace or a limit a target may lie and still count as on it.
const TOLERANCE: f64 = 1e-9;

/// One leg's geometry, from its URDF joints at zero angles, in the body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LegChain {
    /// The abduction joint's position in the body frame (where its axis passes).
    pub abduction_m: Vec3,
    /// From the abduction joint to the flexion joint.
    pub to_flexion_m: Vec3,
    /// From the flexion joint to the knee joint.
    pub thigh_m: Vec3,
    /// From the knee joint to the foot centre.
    pub shank_m: Vec3,
    /// The axes' signs: the abduction turns about `sign·x`, flexion and knee about `sign·y`.
    pub axis_sign: [f64; 3],
    /// Each joint's `[lower, upper]` limit in radians, in the URDF's own convention.
    pub limits_rad: [[f64; 2]; 3],
    /// Which side of the line from the flexion joint to the foot the knee lies on.
    pub knee_points: KneeDirection,
}

/// Rotation about y by `angle` of the `(x, z)` components.
fn rotate_y(v: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z)
}

/// Rotation about x by `angle`.
fn rotate_x(v: Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z)
}

/// The angle of `(x, z)` measured from +x towards +z; a rotation about y by θ lowers it by θ.
fn planar_angle(x: f64, z: f64) -> f64 {
    z.atan2(x)
}

impl LegChain {
    /// The leg's reach from the flexion joint: the planar lengths of thigh and shank.
    pub fn planar_lengths_m(&self) -> [f64; 2] {
        [
            self.thigh_m.x.hypot(self.thigh_m.z),
            self.shank_m.x.hypot(self.shank_m.z),
        ]
    }

    /// The foot's constant distance from the leg plane through the abduction axis: the
    /// lateral offsets of hip, thigh and shank together.
    pub fn lateral_offset_m(&self) -> f64 {
        self.to_flexion_m.y + self.thigh_m.y + self.shank_m.y
    }

    /// The abduction, flexion and knee angles as rotations about +x, +y, +y.
    fn rotations(&self, q: JointAngles) -> [f64; 3] {
        [
            self.axis_sign[0] * q.hip_swing_rad,
            self.axis_sign[1] * q.hip_pitch_rad,
            self.axis_sign[2] * q.knee_rad,
        ]
    }

    /// Forward kinematics: the flexion joint, the knee and the foot centre in the body frame.
    pub fn chain_fk(&self, q: JointAngles) -> [Vec3; 3] {
        let [a, b, c] = self.rotations(q);
        let shank = rotate_y(self.shank_m, c);
        let knee_local = self.to_flexion_m + rotate_y(self.thigh_m, b);
        let foot_local = self.to_flexion_m + rotate_y(self.thigh_m + shank, b);
        [
            self.abduction_m + rotate_x(self.to_flexion_m, a),
            self.abduction_m + rotate_x(knee_local, a),
            self.abduction_m + rotate_x(foot_local, a),
        ]
    }

    /// Inverse kinematics: the joint angles that put the foot centre at `foot_m` (body frame)
    /// with the knee on its configured side, each angle within its limits (taken modulo a
    /// turn where the limits allow).
    pub fn ik(&self, leg: Leg, foot_m: Vec3) -> Result<JointAngles, IkError> {
        if !foot_m.is_finite() {
            return Err(IkError::NotFinite { leg });
        }
        let r = foot_m - self.abduction_m;
        let lateral = self.lateral_offset_m();
        let radial = r.y.hypot(r.z);
        if radial + TOLERANCE < lateral.abs() {
            return Err(IkError::Unreachable {
                leg,
                distance_m: radial,
                min_m: lateral.abs(),
                max_m: f64::INFINITY,
            });
        }
        // In the abducted frame the foot lies at (r.x, lateral, below) with `below` < 0.
        let below = -(radial * radial - lateral * lateral).max(0.0).sqrt();
        let abduction = planar_angle(r.y, r.z) - planar_angle(lateral, below);
        // The planar arm from the flexion joint to the foot, in (x, z).
        let (px, pz) = (r.x - self.to_flexion_m.x, below - self.to_flexion_m.z);
        let [thigh, shank] = self.planar_lengths_m();
        let distance_sq = px * px + pz * pz;
        let cos_bend = (distance_sq - thigh * thigh - shank * shank) / (2.0 * thigh * shank);
        if !(-1.0 - TOLERANCE..=1.0 + TOLERANCE).contains(&cos_bend) {
            return Err(IkError::Unreachable {
                leg,
                distance_m: distance_sq.sqrt(),
                min_m: (thigh - shank).abs(),
                max_m: thigh + shank,
            });
        }
        let bend = cos_bend.clamp(-1.0, 1.0).acos();
        // |T + Ry(c)·S|² fixes c + φ, φ the angle from the shank's direction to the thigh's.
        let phi = planar_angle(self.thigh_m.x, self.thigh_m.z)
            - planar_angle(self.shank_m.x, self.shank_m.z);
        let solve = |knee: f64| {
            let shank_now = rotate_y(self.shank_m, knee);
            let (vx, vz) = (self.thigh_m.x + shank_now.x, self.thigh_m.z + shank_now.z);
            let flexion = planar_angle(vx, vz) - planar_angle(px, pz);
            let knee_point = rotate_y(self.thigh_m, flexion);
            // Negative: the knee lies behind the line from the flexion joint to the foot.
            let side = px * knee_point.z - pz * knee_point.x;
            (flexion, knee, side)
        };
        let want_behind = self.knee_points == KneeDirection::Backward;
        let candidates = [solve(bend - phi), solve(-bend - phi)];
        let (flexion, knee, _) = candidates
            .into_iter()
            .find(|&(_, _, side)| (side < 0.0) == want_behind)
            .unwrap_or(candidates[0]);
        let rotations = [abduction, flexion, knee];
        let mut angles = [0.0; 3];
        for (j, joint) in Joint::ALL.into_iter().enumerate() {
            let angle = self.axis_sign[j] * rotations[j];
            let [min_rad, max_rad] = self.limits_rad[j];
            angles[j] = within_limits(angle, min_rad, max_rad).ok_or(IkError::JointLimit {
                leg,
                joint,
                angle_rad: wrap(angle),
                min_rad,
                max_rad,
            })?;
        }
        Ok(JointAngles {
            hip_swing_rad: angles[0],
            hip_pitch_rad: angles[1],
            knee_rad: angles[2],
        })
    }
}

/// `angle` wrapped into `(-π, π]`.
fn wrap(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

/// The angle equal to `angle` modulo a turn that lies within `[min, max]` (the wrapped one
/// first), if any.
fn within_limits(angle: f64, min_rad: f64, max_rad: f64) -> Option<f64> {
    let base = wrap(angle);
    [base, base + TAU, base - TAU]
        .into_iter()
        .find(|&a| a >= min_rad - TOLERANCE && a <= max_rad + TOLERANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Go1-like front-left leg: 8 cm hip offset, 0.213 m thigh and calf.
    fn go1_like() -> LegChain {
        LegChain {
            abduction_m: Vec3::new(0.1881, 0.04675, 0.0),
            to_flexion_m: Vec3::new(0.0, 0.08, 0.0),
            thigh_m: Vec3::new(0.0, 0.0, -0.213),
            shank_m: Vec3::new(0.0, 0.0, -0.213),
            axis_sign: [1.0, 1.0, 1.0],
            limits_rad: [[-0.863, 0.863], [-0.686, 4.501], [-2.818, -0.888]],
            knee_points: KneeDirection::Backward,
        }
    }

    /// A leg with offsets along every axis, flipped axes and a forward knee.
    fn skewed() -> LegChain {
        LegChain {
            abduction_m: Vec3::new(-0.3, -0.1, 0.01),
            to_flexion_m: Vec3::new(-0.06, -0.08, 0.005),
            thigh_m: Vec3::new(0.01, -0.1, -0.285),
            shank_m: Vec3::new(-0.088, -0.013, -0.315),
            axis_sign: [-1.0, -1.0, 1.0],
            limits_rad: [[-0.7, 0.7], [-9.4, 9.4], [-9.4, 9.4]],
            knee_points: KneeDirection::Forward,
        }
    }

    #[test]
    fn ik_inverts_fk_on_both_knee_sides() {
        for chain in [go1_like(), skewed()] {
            let leg = Leg::LF;
            let mut checked = 0;
            for i in 0..200 {
                let t = f64::from(i);
                let q = JointAngles {
                    hip_swing_rad: 0.5 * (t * 0.37).sin(),
                    hip_pitch_rad: 0.9 * (t * 0.53).cos(),
                    knee_rad: if chain.knee_points == KneeDirection::Backward {
                        -0.9 - 1.8 * (t * 0.21).sin().abs()
                    } else {
                        0.2 + 1.8 * (t * 0.21).sin().abs()
                    },
                };
                let foot = chain.chain_fk(q)[2];
                let Ok(back) = chain.ik(leg, foot) else {
                    continue;
                };
                let error_m = (chain.chain_fk(back)[2] - foot).length();
                assert!(error_m < 1e-9, "{q:?} → {back:?}: {error_m} m");
                checked += 1;
            }
            assert!(checked > 150, "only {checked} samples had a solution");
        }
    }

    #[test]
    fn the_knee_lies_on_its_configured_side() {
        let chain = go1_like();
        let foot = chain.abduction_m + Vec3::new(0.0, 0.08, -0.3);
        let q = chain.ik(Leg::LF, foot).unwrap();
        let [flexion, knee, _] = chain.chain_fk(q);
        assert!(knee.x < flexion.x, "a backward knee lies behind: {q:?}");
        assert!(q.knee_rad < 0.0 && q.hip_swing_rad.abs() < 1e-12);
    }

    #[test]
    fn unreachable_targets_and_limits_are_errors() {
        let chain = go1_like();
        let far = chain.abduction_m + Vec3::new(0.0, 0.08, -0.5);
        assert!(matches!(
            chain.ik(Leg::LF, far),
            Err(IkError::Unreachable { .. })
        ));
        let inside_offset = chain.abduction_m + Vec3::new(0.0, 0.01, -0.05);
        assert!(matches!(
            chain.ik(Leg::LF, inside_offset),
            Err(IkError::Unreachable { .. })
        ));
        let straight = chain.abduction_m + Vec3::new(0.0, 0.08, -0.425);
        assert!(matches!(
            chain.ik(Leg::LF, straight),
            Err(IkError::JointLimit {
                joint: Joint::Knee,
                ..
            })
        ));
        assert!(matches!(
            chain.ik(Leg::LF, Vec3::new(f64::NAN, 0.0, 0.0)),
            Err(IkError::NotFinite { .. })
        ));
    }
}
