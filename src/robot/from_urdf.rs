//! A [`Robot`] from a URDF and its robot config: the imported tree ([`ImportedRobot`]) and the
//! model's summary fields filled from it, the stance checked, and the names files use.

use super::config::RobotConfig;
use super::joint_angles::JointAngles;
use super::leg::{Joint, Leg};
use super::model::{
    Body, Foot, FootSpring, HipLink, JointSpec, Joints, LegMount, Legs, Link, Robot,
};
use super::ranges::{BODY_MASS_KG, LENGTH_M, PART_MASS_KG, RADIUS_M};
use super::urdf_import::{ImportedRobot, Shape, UrdfImportError};
use crate::file_error::ParseError;

/// The largest box among the primitives of the body's links, in the body frame: its sides.
fn body_box_m(imported: &ImportedRobot) -> Option<[f64; 3]> {
    let poses = imported.link_poses(&[JointAngles::default(); 4]);
    imported
        .body_links()
        .into_iter()
        .flat_map(|i| {
            let pose = poses[i];
            imported.links[i]
                .primitives
                .iter()
                .filter_map(move |p| match p.shape {
                    // An axis-aligned box of the body frame (a rotated one is skipped).
                    Shape::Box { size_m } => {
                        let m = (pose * p.link_from_shape).matrix3;
                        let aligned = m.abs_diff_eq(glam::DMat3::IDENTITY, 1e-9);
                        aligned.then_some(size_m)
                    }
                    _ => None,
                })
        })
        .max_by(|a, b| (a[0] * a[1] * a[2]).total_cmp(&(b[0] * b[1] * b[2])))
}

impl Robot {
    /// A robot from its URDF text and its config's text (TOML): the kinematics, limits,
    /// masses, shapes and names come from the URDF; the model's summary fields (body box,
    /// link lengths, masses) are filled from them, and the nominal stance must be reachable.
    pub fn from_urdf(urdf_text: &str, config_text: &str) -> Result<Self, UrdfImportError> {
        let config = RobotConfig::from_toml(config_text).map_err(UrdfImportError::Config)?;
        // A leg's problem (`legs.LF: …`) is the config's: it names what the URDF lacks.
        let imported = ImportedRobot::new(urdf_text, &config).map_err(|e| {
            if e.reason.starts_with("legs.") {
                UrdfImportError::Config(e)
            } else {
                UrdfImportError::Urdf(e)
            }
        })?;
        let config_error = |reason: String| UrdfImportError::Config(ParseError::whole(reason));
        LENGTH_M
            .check("nominal_height_m", config.nominal_height_m)
            .map_err(config_error)?;
        if let Some(radius) = config.foot_radius_m {
            RADIUS_M
                .check("foot_radius_m", radius)
                .map_err(config_error)?;
        }
        let lf = imported.leg(Leg::LF);
        let [thigh_m, shank_m] = lf.chain.planar_lengths_m();
        // The mass of the link a joint of the left front leg moves.
        let mass_of = |joint: usize| {
            imported
                .links
                .iter()
                .filter(|link| link.moved_by == Some((Leg::LF, Joint::ALL[joint])))
                .map(|link| link.mass_kg)
                .sum::<f64>()
                .max(PART_MASS_KG.min)
        };
        let spec = |joint: usize| {
            let [min_rad, max_rad] = lf.chain.limits_rad[joint];
            let torque = imported
                .legs
                .iter()
                .map(|leg| leg.effort_n_m[joint])
                .fold(0.0, f64::max);
            JointSpec {
                min_rad,
                max_rad,
                torque_n_m: torque,
                speed_rad_per_s: lf.velocity_rad_per_s[joint],
            }
        };
        let mount = |leg: Leg| LegMount {
            hip_m: imported.leg(leg).chain.abduction_m,
            knee_points: imported.leg(leg).chain.knee_points,
        };
        let body_mass_kg: f64 = imported
            .body_links()
            .iter()
            .map(|&i| imported.links[i].mass_kg)
            .sum();
        let half_span = imported.legs.iter().fold([0.0f64; 2], |[x, y], leg| {
            [
                x.max(leg.chain.abduction_m.x.abs()),
                y.max(leg.chain.abduction_m.y.abs()),
            ]
        });
        let size_m = body_box_m(&imported)
            .unwrap_or([2.0 * half_span[0], 2.0 * half_span[1], 0.1].map(|s| s.max(0.05)));
        let foot_mass_kg = imported
            .links
            .iter()
            .find(|link| link.name == lf.foot_link)
            .map_or(0.0, |link| link.mass_kg);
        let robot = Self {
            _format: serde::de::IgnoredAny,
            _version: serde::de::IgnoredAny,
            name: imported.urdf_name(),
            body: Body {
                size_m,
                mass_kg: body_mass_kg.max(BODY_MASS_KG.min),
            },
            nominal_height_m: config.nominal_height_m,
            legs: Legs {
                rf: mount(Leg::RF),
                rh: mount(Leg::RH),
                lh: mount(Leg::LH),
                lf: mount(Leg::LF),
            },
            hip_link: HipLink {
                radius_m: 0.03,
                mass_kg: mass_of(0),
            },
            thigh: Link {
                length_m: thigh_m,
                radius_m: 0.02,
                mass_kg: mass_of(1),
            },
            shank: Link {
                length_m: shank_m,
                radius_m: 0.015,
                mass_kg: mass_of(2),
            },
            foot: Foot {
                radius_m: imported.foot_radius_m,
                mass_kg: foot_mass_kg.max(PART_MASS_KG.min),
            },
            foot_spring: FootSpring {
                enabled: false,
                stiffness_n_per_m: 0.0,
                damping_n_s_per_m: 0.0,
                travel_m: 0.0,
            },
            joints: Joints {
                hip_swing: spec(0),
                hip_pitch: spec(1),
                knee: spec(2),
            },
            imported: Some(std::sync::Arc::new(imported)),
        };
        if robot.nominal_height_m <= robot.foot.radius_m {
            return Err(config_error(
                "nominal_height_m must exceed the foot radius".to_owned(),
            ));
        }
        for leg in Leg::ALL {
            robot.leg_ik(leg, robot.nominal_foot_m(leg)).map_err(|e| {
                config_error(format!(
                    "nominal_height_m {}: the nominal stance is not reachable: {e}",
                    robot.nominal_height_m
                ))
            })?;
        }
        Ok(robot)
    }

    /// The robot config that goes with the URDF at `urdf_path` when none is named: the `.toml`
    /// of the same name beside it (`diaco simulate --robot FILE.urdf`, the app's picker).
    pub fn config_beside(urdf_path: &std::path::Path) -> std::path::PathBuf {
        urdf_path.with_extension("toml")
    }

    /// Reads a robot from its URDF file and config file; an error names the file at fault.
    pub fn load_urdf(
        urdf_path: &std::path::Path,
        config_path: &std::path::Path,
    ) -> Result<Self, crate::file_error::FileError> {
        let urdf = crate::fsutil::read_text(urdf_path)?;
        let config = crate::fsutil::read_text(config_path)?;
        Self::from_urdf(&urdf, &config).map_err(|e| match e {
            UrdfImportError::Urdf(e) => crate::file_error::FileError::parse(urdf_path, e),
            UrdfImportError::Config(e) => crate::file_error::FileError::parse(config_path, e),
        })
    }

    /// The robot's name for people: a URDF robot's config title, else the model name.
    pub fn title(&self) -> &str {
        self.imported
            .as_ref()
            .map_or(self.name.as_str(), |imported| imported.title.as_str())
    }

    /// The name of a leg joint in files: the URDF's (`FL_calf_joint`), or `<LEG>_<joint>`
    /// (`LF_knee`) for our own model.
    pub fn joint_name(&self, leg: Leg, joint: Joint) -> String {
        match &self.imported {
            Some(imported) => imported.leg(leg).joint_names[joint.index()].clone(),
            None => format!("{leg}_{joint}"),
        }
    }

    /// The name a joint picker shows for a joint of `leg`: the URDF's (`FL_calf_joint`), or
    /// the joint's own (`knee`) for our model, whose legs are picked apart.
    pub fn joint_label(&self, leg: Leg, joint: Joint) -> String {
        if self.imported.is_some() {
            self.joint_name(leg, joint)
        } else {
            joint.name().to_owned()
        }
    }
}
