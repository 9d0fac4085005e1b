//! The body pose in the plane (the gait keeps the body level and at constant height) and the
//! rigid transforms between the body and the world frame.

use serde::{Deserialize, Serialize};

use crate::robot::Vec3;

/// Where the body is: position of the body-frame origin in world metres and heading.
/// `yaw_rad` is unwrapped — after four 22.5° steering cycles it reads π/2, not a wrapped value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyPose {
    /// World X (east) in metres.
    pub x_m: f64,
    /// World Y (north) in metres.
    pub y_m: f64,
    /// Height above the ground in metres.
    pub z_m: f64,
    /// Heading in radians, counter-clockwise from east.
    pub yaw_rad: f64,
}

impl BodyPose {
    /// The pose after moving `forward_m` and `left_m` in this pose's body frame and turning by
    /// `turn_rad`: the pose `T = [R(θ) | (d, e)]` of SPEC §6.3 applied to this one.
    pub fn moved(&self, forward_m: f64, left_m: f64, turn_rad: f64) -> BodyPose {
        let (sin, cos) = self.yaw_rad.sin_cos();
        BodyPose {
            x_m: self.x_m + cos * forward_m - sin * left_m,
            y_m: self.y_m + sin * forward_m + cos * left_m,
            z_m: self.z_m,
            yaw_rad: self.yaw_rad + turn_rad,
        }
    }

    /// The pose a fraction `u` of the way from this one to `other`, each coordinate linear.
    pub fn lerp(&self, other: &BodyPose, u: f64) -> BodyPose {
        let mix = |a: f64, b: f64| a + (b - a) * u;
        BodyPose {
            x_m: mix(self.x_m, other.x_m),
            y_m: mix(self.y_m, other.y_m),
            z_m: mix(self.z_m, other.z_m),
            yaw_rad: mix(self.yaw_rad, other.yaw_rad),
        }
    }

    /// The transform taking body-frame points to the world.
    pub fn world_from_body(&self) -> PlanarTransform {
        let (sin, cos) = self.yaw_rad.sin_cos();
        PlanarTransform {
            cos,
            sin,
            translation: Vec3::new(self.x_m, self.y_m, self.z_m),
        }
    }

    /// The transform taking world points to the body frame.
    pub fn body_from_world(&self) -> PlanarTransform {
        let (sin, cos) = self.yaw_rad.sin_cos();
        // The inverse of p ↦ R p + t is p ↦ Rᵀ p − Rᵀ t.
        PlanarTransform {
            cos,
            sin: -sin,
            translation: Vec3::new(
                -(cos * self.x_m + sin * self.y_m),
                sin * self.x_m - cos * self.y_m,
                -self.z_m,
            ),
        }
    }
}

/// A rotation about z followed by a translation: `p ↦ R(yaw)·p + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarTransform {
    cos: f64,
    sin: f64,
    translation: Vec3,
}

impl PlanarTransform {
    /// The transformed point.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        Vec3::new(
            self.cos * p.x - self.sin * p.y + self.translation.x,
            self.sin * p.x + self.cos * p.y + self.translation.y,
            p.z + self.translation.z,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_from_world_inverts_world_from_body() {
        let pose = BodyPose {
            x_m: 3.0,
            y_m: -1.5,
            z_m: 0.45,
            yaw_rad: 0.7,
        };
        let p = Vec3::new(0.3, 0.2, -0.43);
        let back = pose
            .body_from_world()
            .apply(pose.world_from_body().apply(p));
        assert!((back - p).length() < 1e-12);
        let moved = pose.moved(1.0, 0.0, 0.0);
        let ahead = pose.world_from_body().apply(Vec3::new(1.0, 0.0, 0.0));
        assert!((moved.x_m - ahead.x).abs() < 1e-12 && (moved.y_m - ahead.y).abs() < 1e-12);
    }
}
