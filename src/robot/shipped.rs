//! The real quadrupeds shipped with DIACO Studio, each a URDF and its robot config built into
//! the binary (`assets/robots/`, with their licences and credits in `CREDITS.md`).

use super::model::Robot;
use super::urdf_import::UrdfImportError;

/// A shipped robot: its short name and its two files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShippedRobot {
    /// The short name the command line takes (`--robot go1`) and the file stem.
    pub key: &'static str,
    /// The name people know it by, as its config's `title` (the Robot tab's picker).
    pub title: &'static str,
    /// The URDF text.
    pub urdf: &'static str,
    /// The robot config text (TOML).
    pub config: &'static str,
}

/// Every shipped robot, in the order of the Robot tab's picker.
pub const SHIPPED_ROBOTS: [ShippedRobot; 3] = [
    ShippedRobot {
        key: "go1",
        title: "Unitree Go1",
        urdf: include_str!("../../assets/robots/go1.urdf"),
        config: include_str!("../../assets/robots/go1.toml"),
    },
    ShippedRobot {
        key: "a1",
        title: "Unitree A1",
        urdf: include_str!("../../assets/robots/a1.urdf"),
        config: include_str!("../../assets/robots/a1.toml"),
    },
    ShippedRobot {
        key: "anymal_c",
        title: "ANYbotics ANYmal C",
        urdf: include_str!("../../assets/robots/anymal_c.urdf"),
        config: include_str!("../../assets/robots/anymal_c.toml"),
    },
];

impl ShippedRobot {
    /// The shipped robot of this short name.
    pub fn find(key: &str) -> Option<Self> {
        SHIPPED_ROBOTS.into_iter().find(|robot| robot.key == key)
    }

    /// The robot, read from its files.
    pub fn load(&self) -> Result<Robot, UrdfImportError> {
        Robot::from_urdf(self.urdf, self.config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{Joint, Leg};

    #[test]
    fn every_shipped_robot_loads_and_stands() {
        for shipped in SHIPPED_ROBOTS {
            let robot = shipped
                .load()
                .unwrap_or_else(|e| panic!("{}: {e}", shipped.key));
            for leg in Leg::ALL {
                let q = robot.leg_ik(leg, robot.nominal_foot_m(leg)).unwrap();
                assert!(q.hip_swing_rad.abs() < 1e-9, "{} {leg}: {q:?}", shipped.key);
                let foot = robot.leg_fk(leg, q);
                assert!((foot - robot.nominal_foot_m(leg)).length() < 1e-9);
            }
            assert!(robot.total_mass_kg() > 5.0, "{}", shipped.key);
            assert_eq!(robot.title(), shipped.title);
        }
    }

    #[test]
    fn the_go1_keeps_its_own_names_and_dimensions() {
        let robot = ShippedRobot::find("go1").unwrap().load().unwrap();
        assert_eq!(robot.title(), "Unitree Go1");
        assert_eq!(robot.name, "go1");
        assert_eq!(robot.joint_name(Leg::LF, Joint::Knee), "FL_calf_joint");
        assert_eq!(robot.joint_name(Leg::RH, Joint::HipSwing), "RR_hip_joint");
        assert!((robot.thigh.length_m - 0.213).abs() < 1e-12);
        assert_eq!(robot.body.size_m, [0.3762, 0.0935, 0.114]);
        let lf = robot.nominal_foot_m(Leg::LF);
        assert!((lf.y - (0.04675 + 0.08)).abs() < 1e-12 && (lf.x - 0.1881).abs() < 1e-12);
        assert_eq!(
            robot.joint_range_rad(Leg::RF, Joint::Knee),
            [-2.818, -0.888]
        );
    }
}
