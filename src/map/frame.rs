//! Frames of the plane. The planner, the gait and the physics work in the *grid frame*: metres
//! from the map's lower-left corner, x east, y north. Users, files and ROS tools see the *map
//! frame*: a ROS map's origin `[x, y, yaw]` applied as map_server has it, `origin + R(yaw)·p`.
//! A [`Frame`] is that rigid motion (or its inverse), with the rounding of a map's resolution
//! for the points that are cell centres.

/// A rigid motion of the plane: turn by `yaw_rad` about the origin, then move by `offset_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    offset_m: [f64; 2],
    yaw_rad: f64,
    /// Decimals that points which are cell centres keep (`None`: no rounding).
    decimals: Option<i32>,
}

impl Frame {
    /// The frame that changes nothing.
    pub const IDENTITY: Frame = Frame {
        offset_m: [0.0, 0.0],
        yaw_rad: 0.0,
        decimals: None,
    };

    /// The motion `origin + R(yaw)·p` of a map origin `[x, y, yaw]`, rounding cell centres to
    /// `decimals` places.
    pub const fn of_origin([x, y, yaw]: [f64; 3], decimals: Option<i32>) -> Self {
        Self {
            offset_m: [x, y],
            yaw_rad: yaw,
            decimals,
        }
    }

    /// Whether it changes nothing (a map without an origin).
    pub fn is_identity(&self) -> bool {
        self.offset_m == [0.0, 0.0] && self.yaw_rad == 0.0
    }

    /// The origin `[x, y, yaw]` it applies.
    pub const fn origin(&self) -> [f64; 3] {
        [self.offset_m[0], self.offset_m[1], self.yaw_rad]
    }

    /// The motion back: from the map frame to the grid frame (without rounding).
    pub fn inverse(&self) -> Frame {
        let (sin, cos) = self.yaw_rad.sin_cos();
        let [x, y] = self.offset_m;
        Frame {
            offset_m: [-(cos * x + sin * y), sin * x - cos * y],
            yaw_rad: -self.yaw_rad,
            decimals: None,
        }
    }

    /// A vector turned (a displacement: no offset).
    pub fn vector(&self, [x, y]: [f64; 2]) -> [f64; 2] {
        if self.yaw_rad == 0.0 {
            return [x, y];
        }
        let (sin, cos) = self.yaw_rad.sin_cos();
        [cos * x - sin * y, sin * x + cos * y]
    }

    /// A point moved.
    pub fn point(&self, p: [f64; 2]) -> [f64; 2] {
        let [x, y] = self.vector(p);
        [x + self.offset_m[0], y + self.offset_m[1]]
    }

    /// A point that is a cell centre moved, rounded to the frame's decimals (7.475, not
    /// 7.4750000000000005).
    pub fn cell_point(&self, p: [f64; 2]) -> [f64; 2] {
        self.point(p).map(|value| self.round(value))
    }

    /// A coordinate rounded to the frame's decimals (unchanged without them).
    pub fn round(&self, value: f64) -> f64 {
        self.decimals.map_or(value, |decimals| {
            let scale = 10f64.powi(decimals);
            (value * scale).round() / scale
        })
    }

    /// A heading turned (not wrapped: a gait's heading may run past ±π).
    pub fn yaw(&self, yaw_rad: f64) -> f64 {
        yaw_rad + self.yaw_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_undoes_the_motion() {
        let frame = Frame::of_origin([2.0, 3.0, 1.0], None);
        let there = frame.point([0.05, 0.95]);
        let back = frame.inverse().point(there);
        assert!((back[0] - 0.05).abs() < 1e-12 && (back[1] - 0.95).abs() < 1e-12);
        assert!((frame.inverse().yaw(frame.yaw(0.3)) - 0.3).abs() < 1e-15);
        assert!(Frame::IDENTITY.is_identity() && !frame.is_identity());
        assert_eq!(
            Frame::of_origin([-10.0, -10.0, 0.0], Some(3)).cell_point([7.525, 9.675]),
            [-2.475, -0.325]
        );
    }
}
