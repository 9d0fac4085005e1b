//! The robot model file (`format: "diaco-robot"`, version 1): body, hips, links, knee
//! directions, feet, the optional foot spring, and the limits and masses of every joint and
//! link. The default model is `assets/robot.json`, built into the binary.

use std::path::Path;
use std::sync::Arc;

use serde::Deserialize;

pub use super::leg::KneeDirection;
use super::leg::{Joint, Leg};
use super::vec3::Vec3;
use crate::file_error::{FileError, ParseError};
use crate::fsutil::read_text;
use crate::json_file::parse_tagged;

use super::ranges::{
    BODY_MASS_KG, DAMPING_N_S_PER_M, JOINT_ANGLE_RAD, KNEE_BEND_RAD, LENGTH_M, PART_MASS_KG,
    RADIUS_M, SPEED_RAD_PER_S, STIFFNESS_N_PER_M, TORQUE_N_M, TRAVEL_M, shown,
};
use super::urdf_import::ImportedRobot;

/// The value of the `format` field of a robot file.
pub const FORMAT_TAG: &str = "diaco-robot";
/// The only version this build reads.
pub const VERSION: u32 = 1;
/// The text of the built-in model, `assets/robot.json`.
pub const BUILTIN_JSON: &str = include_str!("../../assets/robot.json");

/// The quadruped: one rigid body and four three-joint legs (SPEC §6.1).
///
/// Frames: the body frame has x forward, y left, z up, its origin at the body centre, which
/// stands `nominal_height_m` above the ground. With every joint at zero a leg hangs straight
/// down from its hip.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Checked by [`parse_tagged`] before the rest is read.
    #[serde(rename = "format")]
    pub(super) _format: serde::de::IgnoredAny,
    /// Checked by [`parse_tagged`] before the rest is read.
    #[serde(rename = "version")]
    pub(super) _version: serde::de::IgnoredAny,
    /// The model's name (the URDF robot name).
    pub name: String,
    /// The trunk.
    pub body: Body,
    /// Height of the body-frame origin above flat ground in the nominal stance, in metres.
    pub nominal_height_m: f64,
    /// Where each leg is mounted and which way its knee points.
    pub legs: Legs,
    /// The short link between the hip-swing and the hip-pitch joint (their axes intersect).
    pub hip_link: HipLink,
    /// Hip pitch to knee.
    pub thigh: Link,
    /// Knee to foot centre.
    pub shank: Link,
    /// The sphere foot.
    pub foot: Foot,
    /// The paper's passive spring-damper along the shank, before the foot (default off).
    pub foot_spring: FootSpring,
    /// Limits of the three joints, the same on every leg.
    pub joints: Joints,
    /// The URDF this robot was read from, if any: then its kinematics, joint limits, link
    /// names and shapes come from there, and the fields above summarise it.
    #[serde(skip)]
    pub imported: Option<Arc<ImportedRobot>>,
}

/// The trunk, a box.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Length (x), width (y) and height (z) in metres.
    pub size_m: [f64; 3],
    /// Mass in kilograms.
    pub mass_kg: f64,
}

/// The four legs, one entry each.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Legs {
    /// Right front.
    #[serde(rename = "RF")]
    pub rf: LegMount,
    /// Right hind.
    #[serde(rename = "RH")]
    pub rh: LegMount,
    /// Left hind.
    #[serde(rename = "LH")]
    pub lh: LegMount,
    /// Left front.
    #[serde(rename = "LF")]
    pub lf: LegMount,
}

/// Where a leg is attached and how it bends.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegMount {
    /// The hip (where the hip-swing and hip-pitch axes meet) in the body frame, metres.
    pub hip_m: Vec3,
    /// Which way the knee points.
    pub knee_points: KneeDirection,
}

/// The hip link, a small sphere at the hip.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HipLink {
    /// Radius in metres (visual and inertia only).
    pub radius_m: f64,
    /// Mass in kilograms.
    pub mass_kg: f64,
}

/// A leg link, a cylinder along its length.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Joint-to-joint length in metres.
    pub length_m: f64,
    /// Radius in metres (visual, collision and inertia only).
    pub radius_m: f64,
    /// Mass in kilograms.
    pub mass_kg: f64,
}

/// The sphere foot at the end of the shank.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Foot {
    /// Radius in metres; the gait keeps the foot centre this far above the ground.
    pub radius_m: f64,
    /// Mass in kilograms.
    pub mass_kg: f64,
}

/// The passive spring-damper between shank and foot (paper §4.1). Off by default: in a trial
/// it cost a fifth of the steering yaw and 40 % of the simulation speed. At rest it changes no
/// length, so the kinematics ignore it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootSpring {
    /// Whether the simulation and the URDF include the spring.
    pub enabled: bool,
    /// Stiffness in N/m.
    pub stiffness_n_per_m: f64,
    /// Damping in N·s/m.
    pub damping_n_s_per_m: f64,
    /// Travel either side of rest, in metres.
    pub travel_m: f64,
}

/// The limits of the three joints of every leg.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joints {
    /// Hip swing, signed angles.
    pub hip_swing: JointSpec,
    /// Hip pitch, signed angles.
    pub hip_pitch: JointSpec,
    /// Knee: `min_rad`/`max_rad` bound the bend (its magnitude, ≥ 0); a backward knee's
    /// signed range is `[-max, -min]`, a forward knee's `[min, max]`.
    pub knee: JointSpec,
}

/// Position, torque and speed limits of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Lower angle limit in radians.
    pub min_rad: f64,
    /// Upper angle limit in radians.
    pub max_rad: f64,
    /// Motor torque limit in N·m.
    pub torque_n_m: f64,
    /// Motor speed limit in rad/s.
    pub speed_rad_per_s: f64,
}

impl Robot {
    /// The built-in model (`assets/robot.json`).
    pub fn builtin() -> Result<Self, ParseError> {
        Self::from_json(BUILTIN_JSON)
    }

    /// Reads and checks a model file.
    pub fn load(path: &Path) -> Result<Self, FileError> {
        let text = read_text(path)?;
        Self::from_json(&text).map_err(|e| FileError::parse(path, e))
    }

    /// Parses and checks a model from its JSON text.
    pub fn from_json(text: &str) -> Result<Self, ParseError> {
        let robot: Robot = parse_tagged(text, FORMAT_TAG, VERSION)?;
        robot.validate().map_err(ParseError::whole)?;
        Ok(robot)
    }

    /// Checks every number against its documented range ([`RANGES`]), that the hips lie on the
    /// body and the links are longer than they are thick, and that the nominal stance is
    /// reachable within the joint limits. Whatever passes builds a simulation that stays finite.
    pub fn validate(&self) -> Result<(), String> {
        let values = [
            ("body.size_m[0]", self.body.size_m[0], LENGTH_M),
            ("body.size_m[1]", self.body.size_m[1], LENGTH_M),
            ("body.size_m[2]", self.body.size_m[2], LENGTH_M),
            ("body.mass_kg", self.body.mass_kg, BODY_MASS_KG),
            ("nominal_height_m", self.nominal_height_m, LENGTH_M),
            ("hip_link.radius_m", self.hip_link.radius_m, RADIUS_M),
            ("hip_link.mass_kg", self.hip_link.mass_kg, PART_MASS_KG),
            ("thigh.length_m", self.thigh.length_m, LENGTH_M),
            ("thigh.radius_m", self.thigh.radius_m, RADIUS_M),
            ("thigh.mass_kg", self.thigh.mass_kg, PART_MASS_KG),
            ("shank.length_m", self.shank.length_m, LENGTH_M),
            ("shank.radius_m", self.shank.radius_m, RADIUS_M),
            ("shank.mass_kg", self.shank.mass_kg, PART_MASS_KG),
            ("foot.radius_m", self.foot.radius_m, RADIUS_M),
            ("foot.mass_kg", self.foot.mass_kg, PART_MASS_KG),
            (
                "foot_spring.stiffness_n_per_m",
                self.foot_spring.stiffness_n_per_m,
                STIFFNESS_N_PER_M,
            ),
            (
                "foot_spring.damping_n_s_per_m",
                self.foot_spring.damping_n_s_per_m,
                DAMPING_N_S_PER_M,
            ),
            ("foot_spring.travel_m", self.foot_spring.travel_m, TRAVEL_M),
        ];
        for (name, value, range) in values {
            range.check(name, value)?;
        }
        for joint in Joint::ALL {
            let spec = self.joint_spec(joint);
            let name = joint.name();
            let angle = if joint == Joint::Knee {
                KNEE_BEND_RAD
            } else {
                JOINT_ANGLE_RAD
            };
            angle.check(&format!("joints.{name}.min_rad"), spec.min_rad)?;
            angle.check(&format!("joints.{name}.max_rad"), spec.max_rad)?;
            if spec.min_rad >= spec.max_rad {
                return Err(format!(
                    "joints.{name}: min_rad {} must be below max_rad {}",
                    spec.min_rad, spec.max_rad
                ));
            }
            TORQUE_N_M.check(&format!("joints.{name}.torque_n_m"), spec.torque_n_m)?;
            SPEED_RAD_PER_S.check(
                &format!("joints.{name}.speed_rad_per_s"),
                spec.speed_rad_per_s,
            )?;
        }
        for (name, link) in [("thigh", self.thigh), ("shank", self.shank)] {
            if link.radius_m * 2.0 > link.length_m {
                return Err(format!(
                    "{name}.radius_m {} is more than half its length {} m",
                    link.radius_m, link.length_m
                ));
            }
        }
        if self.foot_spring.travel_m >= self.shank.length_m {
            return Err(format!(
                "foot_spring.travel_m {} must be shorter than the shank ({} m)",
                self.foot_spring.travel_m, self.shank.length_m
            ));
        }
        if self.nominal_height_m <= self.foot.radius_m {
            return Err("nominal_height_m must exceed foot.radius_m".to_owned());
        }
        let half = self.body.size_m.map(|side| side / 2.0);
        for leg in Leg::ALL {
            let hip = self.mount(leg).hip_m;
            let on_body = [hip.x, hip.y, hip.z]
                .iter()
                .zip(half)
                .all(|(coordinate, half)| coordinate.is_finite() && coordinate.abs() <= half);
            if !on_body {
                return Err(format!(
                    "legs.{leg}.hip_m [{}, {}, {}] must lie on the body (within ±{}, ±{}, ±{} m)",
                    shown(hip.x),
                    shown(hip.y),
                    shown(hip.z),
                    half[0],
                    half[1],
                    half[2]
                ));
            }
            self.leg_ik(leg, self.nominal_foot_m(leg))
                .map_err(|e| format!("the nominal stance is not reachable: {e}"))?;
        }
        Ok(())
    }

    /// How a leg is mounted.
    pub fn mount(&self, leg: Leg) -> &LegMount {
        match leg {
            Leg::RF => &self.legs.rf,
            Leg::RH => &self.legs.rh,
            Leg::LH => &self.legs.lh,
            Leg::LF => &self.legs.lf,
        }
    }

    /// The limits of one joint, as given in the file (the knee's as a bend range).
    pub fn joint_spec(&self, joint: Joint) -> &JointSpec {
        match joint {
            Joint::HipSwing => &self.joints.hip_swing,
            Joint::HipPitch => &self.joints.hip_pitch,
            Joint::Knee => &self.joints.knee,
        }
    }

    /// The signed angle range `[min, max]` of a joint on a leg, in radians.
    pub fn joint_range_rad(&self, leg: Leg, joint: Joint) -> [f64; 2] {
        if let Some(imported) = &self.imported {
            return imported.leg(leg).chain.limits_rad[joint.index()];
        }
        let spec = self.joint_spec(joint);
        match (joint, self.mount(leg).knee_points) {
            (Joint::Knee, KneeDirection::Backward) => [-spec.max_rad, -spec.min_rad],
            _ => [spec.min_rad, spec.max_rad],
        }
    }

    /// The nominal foot centre of a leg in the body frame: under its hip, one foot radius above
    /// the ground.
    pub fn nominal_foot_m(&self, leg: Leg) -> Vec3 {
        if let Some(imported) = &self.imported {
            let chain = &imported.leg(leg).chain;
            let flexion = chain.abduction_m + chain.to_flexion_m;
            return Vec3::new(
                flexion.x,
                chain.abduction_m.y + chain.lateral_offset_m(),
                self.foot.radius_m - self.nominal_height_m,
            );
        }
        let hip = self.mount(leg).hip_m;
        Vec3::new(hip.x, hip.y, self.foot.radius_m - self.nominal_height_m)
    }

    /// Half the length and half the width of the robot's outline seen from above, metres: the
    /// body box and the feet of the nominal stance (each a circle of the foot radius under its
    /// hip), whichever reaches further.
    pub fn footprint_half_extents_m(&self) -> [f64; 2] {
        let [length, width, _] = self.body.size_m;
        Leg::ALL
            .into_iter()
            .fold([length / 2.0, width / 2.0], |[x, y], leg| {
                let foot = self.nominal_foot_m(leg);
                [
                    x.max(foot.x.abs() + self.foot.radius_m),
                    y.max(foot.y.abs() + self.foot.radius_m),
                ]
            })
    }

    /// The radius of the largest circle inside the outline (nav2's inscribed radius), metres:
    /// the half width for a robot longer than wide. A path that keeps this far plus the
    /// clearance from every obstacle fits the body, sideways included.
    pub fn inscribed_radius_m(&self) -> f64 {
        let [half_length, half_width] = self.footprint_half_extents_m();
        half_length.min(half_width)
    }

    /// The radius of the smallest circle around the outline (nav2's circumscribed radius),
    /// metres: what a turn in place sweeps.
    pub fn circumscribed_radius_m(&self) -> f64 {
        let [half_length, half_width] = self.footprint_half_extents_m();
        half_length.hypot(half_width)
    }

    /// The whole robot's mass in kilograms.
    pub fn total_mass_kg(&self) -> f64 {
        if let Some(imported) = &self.imported {
            return imported.total_mass_kg();
        }
        let leg =
            self.hip_link.mass_kg + self.thigh.mass_kg + self.shank.mass_kg + self.foot.mass_kg;
        self.body.mass_kg + 4.0 * leg
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_builtin_outline_is_its_body_and_feet() {
        let robot = Robot::builtin().unwrap();
        // Body 0.80 × 0.40 m; the feet stand 0.20 m out with a 0.02 m radius.
        let [half_length, half_width] = robot.footprint_half_extents_m();
        assert!((half_length - 0.40).abs() < 1e-12 && (half_width - 0.22).abs() < 1e-12);
        assert!((robot.inscribed_radius_m() - 0.22).abs() < 1e-12);
        assert!((robot.circumscribed_radius_m() - 0.40_f64.hypot(0.22)).abs() < 1e-12);
    }

    use super::*;

    #[test]
    fn the_builtin_model_matches_the_spec() {
        let robot = Robot::builtin().unwrap();
        assert_eq!(robot.body.size_m, [0.80, 0.40, 0.15]);
        assert_eq!(robot.mount(Leg::LF).hip_m, Vec3::new(0.30, 0.20, 0.0));
        assert_eq!(robot.mount(Leg::RF).knee_points, KneeDirection::Backward);
        assert_eq!(robot.mount(Leg::RH).knee_points, KneeDirection::Forward);
        assert!(!robot.foot_spring.enabled);
        assert_eq!(robot.joint_range_rad(Leg::LF, Joint::Knee), [-2.6, -0.1]);
        assert_eq!(robot.joint_range_rad(Leg::LH, Joint::Knee), [0.1, 2.6]);
        assert_eq!(
            robot.nominal_foot_m(Leg::RH),
            Vec3::new(-0.30, -0.20, -0.43)
        );
    }

    #[test]
    fn bad_files_are_refused_with_a_reason() {
        let cases = [
            (
                BUILTIN_JSON.replace("\"version\": 1", "\"version\": 2"),
                "unsupported version",
            ),
            (
                BUILTIN_JSON.replace("diaco-robot", "diaco-map"),
                "expected \"diaco-robot\"",
            ),
            (
                BUILTIN_JSON.replace("\"mass_kg\": 20.0", "\"mass_kg\": 20.0, \"colour\": 1"),
                "unknown field",
            ),
            (
                BUILTIN_JSON.replace("\"min_rad\": -0.6", "\"min_rad\": 0.7"),
                "below max_rad",
            ),
            (
                BUILTIN_JSON.replace(
                    "\"radius_m\": 0.02, \"mass_kg\": 0.05",
                    "\"radius_m\": -1, \"mass_kg\": 0.05",
                ),
                "foot.radius_m",
            ),
            (
                BUILTIN_JSON.replace("\"mass_kg\": 0.05", "\"mass_kg\": 1e9"),
                "foot.mass_kg must lie in",
            ),
            (
                BUILTIN_JSON.replace("[0.30, -0.20, 0.0]", "[-1e308, -0.20, 0.0]"),
                "legs.RF.hip_m",
            ),
            (
                BUILTIN_JSON.replace("\"radius_m\": 0.025", "\"radius_m\": 18446744073709551616"),
                "thigh.radius_m",
            ),
        ];
        for (text, expected) in cases {
            let error = Robot::from_json(&text).unwrap_err().to_string();
            assert!(error.contains(expected), "{expected}: {error}");
        }
    }
}
