//! The 3D camera: an orbit around a target point, or a follow camera that keeps the robot's
//! body in view from behind; its view-projection matrix and the mouse controls of the app
//! (orbit, pan, zoom).
//!
//! Conventions (world frame of [`super::scene3d`], X east, Y north, Z up): the azimuth is the
//! direction from the target to the camera, in degrees counter-clockwise from east (−90: the
//! camera stands south of the target and looks north, the way the 2D map is drawn); the
//! elevation is the camera's angle above the ground plane; the distance is in metres. In follow
//! mode the azimuth is relative to the body's heading (180: straight behind).

use glam::{DVec3, Mat4, Vec3};

use super::scene3d::Scene3d;

/// Vertical field of view, degrees.
pub const FOV_Y_DEG: f64 = 45.0;
/// Default orbit azimuth, degrees: from the south-south-east.
pub const DEFAULT_AZIMUTH_DEG: f64 = -65.0;
/// Default orbit elevation, degrees.
pub const DEFAULT_ELEVATION_DEG: f64 = 40.0;
/// Close-up elevation, degrees: low enough to see the legs move.
pub const CLOSE_UP_ELEVATION_DEG: f64 = 25.0;
/// How much wider than the robot a close-up frames, as a factor of its radius.
const CLOSE_UP_MARGIN: f64 = 1.2;
/// Follow camera azimuth relative to the body heading, degrees: behind, a little to the right.
pub const FOLLOW_AZIMUTH_DEG: f64 = 200.0;
/// Follow camera elevation, degrees.
pub const FOLLOW_ELEVATION_DEG: f64 = 25.0;
/// Follow camera distance from the body, metres.
pub const FOLLOW_DISTANCE_M: f64 = 2.5;
/// The steepest the camera may look, degrees (straight down or up has no "up" direction).
const MAX_ELEVATION_DEG: f64 = 89.0;
/// The nearest and farthest the camera may be from its target, metres.
const DISTANCE_RANGE_M: [f64; 2] = [0.2, 1.0e5];
/// Maps longer than this on their longer side, metres, open following the robot (seen over
/// the whole of such a map the robot is a speck); smaller maps open over the whole scene.
pub const FOLLOW_MAPS_LONGER_THAN_M: f64 = 20.0;

/// How large one pixel of a view is in the world, by how far a point lies from the camera:
/// what keeps markers and lines a few pixels wide however far away they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelScale {
    /// The camera's position, world metres.
    pub eye_m: [f64; 3],
    /// The side of one pixel one metre from the eye, metres.
    pub pixel_m_per_m: f64,
}

impl PixelScale {
    /// `size_m`, or `px` pixels at the point `at_m` (world metres) where that is larger.
    pub fn at_least(&self, size_m: f64, px: f64, at_m: [f64; 3]) -> f64 {
        let distance_m = (DVec3::from_array(at_m) - DVec3::from_array(self.eye_m)).length();
        size_m.max(px * distance_m * self.pixel_m_per_m)
    }
}

/// Where the camera is and what it looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The point the orbit turns around, world metres (ignored while following).
    pub target_m: [f64; 3],
    /// Azimuth, degrees (relative to the body heading while following).
    pub azimuth_deg: f64,
    /// Elevation above the ground plane, degrees.
    pub elevation_deg: f64,
    /// Distance from the target, metres.
    pub distance_m: f64,
    /// Whether the camera follows the robot's body.
    pub follow: bool,
}

impl Camera {
    /// The default orbit around the centre of `scene`, far enough to see all of it.
    pub fn overview(scene: &Scene3d) -> Self {
        Self::orbit(scene, DEFAULT_AZIMUTH_DEG, DEFAULT_ELEVATION_DEG, None)
    }

    /// The default orbit around the robot of `scene`, just far enough to see all of it (the
    /// overview while the scene has no robot): the opening view of a walk on the spot.
    pub fn close_up(scene: &Scene3d) -> Self {
        let Some(robot) = &scene.robot else {
            return Self::overview(scene);
        };
        let [x, y, z] = robot.body_m;
        // Halfway down to the ground, so the body and the feet both stay in the frame.
        let target = DVec3::new(x, y, z / 2.0);
        let [hx, hy, hz] = robot.body_size_m.map(|side| side / 2.0);
        let (body, rotation) = (DVec3::from_array(robot.body_m), robot.rotation());
        let body_corners = (0..8).map(|k: u8| {
            let sign = |bit: u8| if k & bit == 0 { -1.0 } else { 1.0 };
            body + rotation * DVec3::new(sign(1) * hx, sign(2) * hy, sign(4) * hz)
        });
        let leg_points = robot.legs_m.iter().flatten().map(|&p| DVec3::from_array(p));
        let radius_m = body_corners
            .chain(leg_points)
            .map(|p| (p - target).length())
            .fold(robot.foot_radius_m, f64::max)
            + robot.foot_radius_m;
        Self {
            target_m: target.to_array(),
            azimuth_deg: DEFAULT_AZIMUTH_DEG,
            elevation_deg: CLOSE_UP_ELEVATION_DEG,
            distance_m: (CLOSE_UP_MARGIN * radius_m / (FOV_Y_DEG.to_radians() / 2.0).tan())
                .clamp(DISTANCE_RANGE_M[0], DISTANCE_RANGE_M[1]),
            follow: false,
        }
    }

    /// An orbit around the centre of `scene`; `distance_m: None` fits the whole map.
    pub fn orbit(
        scene: &Scene3d,
        azimuth_deg: f64,
        elevation_deg: f64,
        distance_m: Option<f64>,
    ) -> Self {
        // Far enough that the whole map, corners included, fits a 16:9 view seen from 40° up.
        let fit = 1.1 * scene.radius_m() / (FOV_Y_DEG.to_radians() / 2.0).tan();
        Self {
            target_m: scene.centre_m(),
            azimuth_deg,
            elevation_deg: elevation_deg.clamp(-MAX_ELEVATION_DEG, MAX_ELEVATION_DEG),
            distance_m: distance_m
                .unwrap_or(fit)
                .clamp(DISTANCE_RANGE_M[0], DISTANCE_RANGE_M[1]),
            follow: false,
        }
    }

    /// The follow camera, behind the body.
    pub fn following(scene: &Scene3d) -> Self {
        Self {
            target_m: scene.centre_m(),
            azimuth_deg: FOLLOW_AZIMUTH_DEG,
            elevation_deg: FOLLOW_ELEVATION_DEG,
            distance_m: FOLLOW_DISTANCE_M,
            follow: true,
        }
    }

    /// The camera a walk on the map of `scene` opens with: following the robot on a map
    /// longer than [`FOLLOW_MAPS_LONGER_THAN_M`], else the [`Camera::overview`].
    pub fn opening(scene: &Scene3d) -> Self {
        if scene.size_m[0].max(scene.size_m[1]) > FOLLOW_MAPS_LONGER_THAN_M {
            Self::following(scene)
        } else {
            Self::overview(scene)
        }
    }

    /// Parses `orbit`, `orbit:AZ,EL` or `orbit:AZ,EL,DIST` (degrees, degrees, metres; around
    /// the map centre, DIST fitting the map when left out) or `follow`.
    pub fn parse(spec: &str, scene: &Scene3d) -> Result<Self, String> {
        let spec = spec.trim();
        if spec == "follow" {
            return Ok(Self::following(scene));
        }
        let Some(rest) = spec.strip_prefix("orbit") else {
            return Err(format!(
                "unknown camera {spec:?} (expected orbit:AZ,EL[,DIST] or follow)"
            ));
        };
        let Some(numbers) = rest.strip_prefix(':') else {
            return if rest.is_empty() {
                Ok(Self::overview(scene))
            } else {
                Err(format!(
                    "unknown camera {spec:?} (expected orbit:AZ,EL[,DIST] or follow)"
                ))
            };
        };
        let values = numbers
            .split(',')
            .map(|part| match crate::settings::number(part) {
                Ok(value) if value.is_finite() => Ok(value),
                Ok(value) => Err(format!("camera {spec:?}: {value} is not a finite number")),
                Err(e) => Err(format!("camera {spec:?}: {e}")),
            })
            .collect::<Result<Vec<f64>, String>>()?;
        let (azimuth, elevation, distance) = match values[..] {
            [az, el] => (az, el, None),
            [az, el, dist] => (az, el, Some(dist)),
            _ => {
                return Err(format!(
                    "camera {spec:?}: expected orbit:AZ,EL or orbit:AZ,EL,DIST"
                ));
            }
        };
        if elevation.abs() > MAX_ELEVATION_DEG {
            return Err(format!(
                "camera {spec:?}: elevation {elevation}° is outside −{MAX_ELEVATION_DEG}..{MAX_ELEVATION_DEG}°"
            ));
        }
        if let Some(d) =
            distance.filter(|d| !(DISTANCE_RANGE_M[0]..=DISTANCE_RANGE_M[1]).contains(d))
        {
            return Err(format!(
                "camera {spec:?}: distance {d} m is outside {}..{} m",
                DISTANCE_RANGE_M[0], DISTANCE_RANGE_M[1]
            ));
        }
        Ok(Self::orbit(scene, azimuth, elevation, distance))
    }

    /// The camera's position and the point it looks at, world metres. A follow camera looks
    /// at the body (at the map centre while there is no robot).
    pub fn eye_and_target(&self, scene: &Scene3d) -> (DVec3, DVec3) {
        let (target, azimuth_deg) = match (&scene.robot, self.follow) {
            (Some(robot), true) => (
                DVec3::from_array(robot.body_m),
                self.azimuth_deg + robot.roll_pitch_yaw_rad[2].to_degrees(),
            ),
            _ => (DVec3::from_array(self.target_m), self.azimuth_deg),
        };
        let (az, el) = (azimuth_deg.to_radians(), self.elevation_deg.to_radians());
        let offset = DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        (target + offset * self.distance_m, target)
    }

    /// The world-to-clip matrix for a viewport of `aspect` = width / height (depth 0..1).
    pub fn view_proj(&self, scene: &Scene3d, aspect: f64) -> Mat4 {
        let (eye, target) = self.eye_and_target(scene);
        let view = glam::camera::rh::view::look_at_mat4(eye.as_vec3(), target.as_vec3(), Vec3::Z);
        let near = (self.distance_m * 0.01).clamp(0.01, 1.0);
        let far = self.distance_m + 4.0 * scene.radius_m() + 10.0;
        let proj = glam::camera::rh::proj::directx::perspective(
            FOV_Y_DEG.to_radians() as f32,
            aspect.max(1e-3) as f32,
            near as f32,
            far as f32,
        );
        proj * view
    }

    /// The size of this camera's pixels in a view `height_px` pixels high.
    pub fn pixel_scale(&self, scene: &Scene3d, height_px: u32) -> PixelScale {
        let (eye, _) = self.eye_and_target(scene);
        PixelScale {
            eye_m: eye.to_array(),
            pixel_m_per_m: 2.0 * (FOV_Y_DEG.to_radians() / 2.0).tan() / f64::from(height_px.max(1)),
        }
    }

    /// Turns the camera around its target by `azimuth_deg` and tilts it by `elevation_deg`.
    pub fn orbit_by(&mut self, azimuth_deg: f64, elevation_deg: f64) {
        self.azimuth_deg = (self.azimuth_deg + azimuth_deg).rem_euclid(360.0);
        self.elevation_deg =
            (self.elevation_deg + elevation_deg).clamp(-MAX_ELEVATION_DEG, MAX_ELEVATION_DEG);
    }

    /// Moves the target across the view: `right` and `up` in viewport heights (a drag over the
    /// whole height moves the target by what the view shows at its distance). Stops following.
    pub fn pan_by(&mut self, scene: &Scene3d, right: f64, up: f64) {
        self.stop_following(scene);
        let (eye, target) = self.eye_and_target(scene);
        let forward = (target - eye).normalize_or_zero();
        let right_axis = forward.cross(DVec3::Z).normalize_or_zero();
        let up_axis = right_axis.cross(forward);
        let span = 2.0 * self.distance_m * (FOV_Y_DEG.to_radians() / 2.0).tan();
        let moved = target + (right_axis * right + up_axis * up) * span;
        self.target_m = moved.to_array();
    }

    /// Moves the camera towards (`factor` < 1) or away from (> 1) its target.
    pub fn zoom_by(&mut self, factor: f64) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m =
                (self.distance_m * factor).clamp(DISTANCE_RANGE_M[0], DISTANCE_RANGE_M[1]);
        }
    }

    /// Switches following on (to the view from behind the body) or off (keeping the view).
    pub fn set_follow(&mut self, scene: &Scene3d, follow: bool) {
        if follow && !self.follow {
            *self = Self::following(scene);
        } else if !follow {
            self.stop_following(scene);
        }
    }

    /// Turns a follow camera into an orbit with the same view.
    fn stop_following(&mut self, scene: &Scene3d) {
        if !self.follow {
            return;
        }
        if let Some(robot) = &scene.robot {
            self.target_m = robot.body_m;
            self.azimuth_deg += robot.roll_pitch_yaw_rad[2].to_degrees();
        }
        self.follow = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridMap;

    fn scene() -> Scene3d {
        Scene3d::new(&GridMap::new("t", 20, 10).unwrap(), &[])
    }

    #[test]
    fn orbit_specs_parse_with_their_conventions() {
        let scene = scene();
        let camera = Camera::parse("orbit:-90,30,12", &scene).unwrap();
        let (eye, target) = camera.eye_and_target(&scene);
        assert_eq!(target, DVec3::new(10.0, 5.0, 0.0));
        // South of the target, 30° up.
        assert!((eye.x - 10.0).abs() < 1e-9 && eye.y < 5.0);
        assert!(((eye - target).length() - 12.0).abs() < 1e-9);
        assert!((eye.z - 6.0).abs() < 1e-9);
        assert_eq!(
            Camera::parse("orbit", &scene).unwrap(),
            Camera::overview(&scene)
        );
        assert!(Camera::parse("follow", &scene).unwrap().follow);
        for bad in [
            "orbit:1",
            "orbit:1,95",
            "orbit:1,2,0",
            "orbit:x,2",
            "orbit:nan,2",
            "top",
            "orbitx",
        ] {
            assert!(Camera::parse(bad, &scene).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_close_up_frames_the_robot_and_nothing_much_more() {
        let robot = crate::robot::Robot::builtin().unwrap();
        let params = crate::gait::preset::Preset::Steering.params();
        let plan = crate::gait::preset::steering(&robot, &params, 1.0).unwrap();
        let timeline = plan.timeline().unwrap();
        let mut scene = Scene3d::flat([0.0, 0.0], 8, 0.5);
        assert_eq!(Camera::close_up(&scene), Camera::overview(&scene));
        scene.show(&robot, &crate::walk::Trajectory::planned(&timeline), 0.0);
        let close = Camera::close_up(&scene);
        let body = scene.robot.as_ref().unwrap().body_m;
        assert!((close.target_m[0] - body[0]).abs() < 1e-9);
        assert!((close.target_m[1] - body[1]).abs() < 1e-9);
        // The 0.8 m robot fills most of the view's height: about 1.5 m away.
        assert!(
            (1.0..2.5).contains(&close.distance_m),
            "{}",
            close.distance_m
        );
        assert!(close.distance_m < Camera::overview(&scene).distance_m / 3.0);
    }

    #[test]
    fn large_maps_open_following_the_robot_and_smaller_ones_over_the_whole_map() {
        let map = |cols: usize, rows: usize, cell_m: f64| {
            let mut map = GridMap::new("t", cols, rows).unwrap();
            map.set_cell_size_m(cell_m).unwrap();
            Scene3d::new(&map, &[])
        };
        // The built-in 20 m map and TurtleBot3's 19.2 m one keep the whole-map view.
        for scene in [map(20, 20, 1.0), map(384, 384, 0.05), map(20, 10, 1.0)] {
            assert_eq!(Camera::opening(&scene), Camera::overview(&scene));
        }
        // nav2's depot, 30 × 15 m, and a 512² map of 1 m cells: behind the robot.
        for scene in [map(604, 307, 0.05), map(15, 512, 1.0)] {
            assert_eq!(Camera::opening(&scene), Camera::following(&scene));
        }
    }

    #[test]
    fn a_pixel_grows_with_the_distance_from_the_eye() {
        let scene = scene();
        let camera = Camera::parse("orbit:-90,30,12", &scene).unwrap();
        let pixels = camera.pixel_scale(&scene, 720);
        let (eye, target) = camera.eye_and_target(&scene);
        // 12 m away a 720 px view 45° high shows 9.94 m: 1.38 cm a pixel.
        let pixel_m = 2.0 * 12.0 * (22.5f64).to_radians().tan() / 720.0;
        let at_target = pixels.at_least(0.0, 1.0, target.to_array());
        assert!((at_target - pixel_m).abs() < 1e-12, "{at_target}");
        let farther = (target + (target - eye)).to_array();
        assert!((pixels.at_least(0.0, 3.0, farther) - 6.0 * pixel_m).abs() < 1e-12);
        // A size above the floor stays as it is.
        assert_eq!(pixels.at_least(0.5, 3.0, target.to_array()), 0.5);
    }

    #[test]
    fn pan_moves_the_target_and_zoom_the_distance() {
        let scene = scene();
        let mut camera = Camera::parse("orbit:-90,45,10", &scene).unwrap();
        camera.pan_by(&scene, 0.5, 0.0);
        assert!(camera.target_m[0] > 10.0);
        camera.zoom_by(0.5);
        assert!((camera.distance_m - 5.0).abs() < 1e-9);
        camera.orbit_by(0.0, 80.0);
        assert_eq!(camera.elevation_deg, MAX_ELEVATION_DEG);
    }
}
