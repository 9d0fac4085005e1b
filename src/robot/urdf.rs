//! URDF export of the robot model, so RViz, Foxglove or rerun show the same robot as DIACO
//! Studio. Joint names are the gait CSV's column names (`RF_hip_swing`, …), so a gait plays
//! back on the URDF by name.

use std::fmt::Write as _;

use super::leg::{Joint, Leg};
use super::model::{Link, Robot};
use super::vec3::Vec3;

/// The speed limit written for the foot spring's prismatic joint, which URDF requires and the
/// model does not need (the spring is passive).
pub const FOOT_SPRING_SPEED_M_PER_S: f64 = 1.0;

/// The diagonal of an inertia tensor in kg·m², about the link's centre of mass.
type Inertia = [f64; 3];

fn box_inertia(mass_kg: f64, [x, y, z]: [f64; 3]) -> Inertia {
    let k = mass_kg / 12.0;
    [
        k * (y * y + z * z),
        k * (x * x + z * z),
        k * (x * x + y * y),
    ]
}

/// A solid cylinder along z.
fn cylinder_inertia(mass_kg: f64, radius_m: f64, length_m: f64) -> Inertia {
    let side = mass_kg * (3.0 * radius_m * radius_m + length_m * length_m) / 12.0;
    [side, side, mass_kg * radius_m * radius_m / 2.0]
}

fn sphere_inertia(mass_kg: f64, radius_m: f64) -> Inertia {
    let i = 0.4 * mass_kg * radius_m * radius_m;
    [i, i, i]
}

fn xyz(v: Vec3) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// One link: its geometry (the same for visual and collision), placed at `origin`, with its
/// mass and inertia about that origin.
fn link(
    out: &mut String,
    name: &str,
    geometry: &str,
    origin: Vec3,
    mass_kg: f64,
    inertia: Inertia,
) {
    let origin = xyz(origin);
    let [ixx, iyy, izz] = inertia;
    let _ = write!(
        out,
        r#"  <link name="{name}">
    <visual>
      <origin xyz="{origin}" rpy="0 0 0"/>
      <geometry>{geometry}</geometry>
    </visual>
    <collision>
      <origin xyz="{origin}" rpy="0 0 0"/>
      <geometry>{geometry}</geometry>
    </collision>
    <inertial>
      <origin xyz="{origin}" rpy="0 0 0"/>
      <mass value="{mass_kg}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>
    </inertial>
  </link>
"#
    );
}

/// What a joint between two links looks like in URDF.
struct JointTag<'a> {
    name: String,
    kind: &'a str,
    parent: String,
    child: String,
    origin: Vec3,
    axis: &'a str,
    /// `lower upper effort velocity`, for revolute and prismatic joints.
    limit: Option<[f64; 4]>,
    damping: Option<f64>,
}

fn joint(out: &mut String, tag: &JointTag<'_>) {
    let JointTag {
        name,
        kind,
        parent,
        child,
        origin,
        axis,
        ..
    } = tag;
    let origin = xyz(*origin);
    let _ = write!(
        out,
        r#"  <joint name="{name}" type="{kind}">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{origin}" rpy="0 0 0"/>
"#
    );
    if let Some([lower, upper, effort, velocity]) = tag.limit {
        let _ = write!(
            out,
            r#"    <axis xyz="{axis}"/>
    <limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="{velocity}"/>
"#
        );
    }
    if let Some(damping) = tag.damping {
        let _ = writeln!(out, r#"    <dynamics damping="{damping}" friction="0"/>"#);
    }
    out.push_str("  </joint>\n");
}

/// The robot as a URDF document: a `body` link and, per leg, `<LEG>_hip`, `<LEG>_thigh`,
/// `<LEG>_shank` and `<LEG>_foot` links joined by the revolute joints `<LEG>_hip_swing`,
/// `<LEG>_hip_pitch`, `<LEG>_knee` and a fixed foot joint, or a prismatic `<LEG>_foot_spring`
/// when the foot spring is enabled (URDF has no spring stiffness; a comment gives it).
pub fn to_urdf(robot: &Robot) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<?xml version="1.0"?>
<!-- The DIACO Studio robot model "{}", written by `diaco robot --urdf`. Z up, x forward. -->
<robot name="{}">
"#,
        robot.name, robot.name
    );
    let [length, width, height] = robot.body.size_m;
    link(
        &mut out,
        "body",
        &format!(r#"<box size="{length} {width} {height}"/>"#),
        Vec3::default(),
        robot.body.mass_kg,
        box_inertia(robot.body.mass_kg, robot.body.size_m),
    );
    let (thigh, shank) = (robot.thigh, robot.shank);
    let spring = robot.foot_spring;
    for leg in Leg::ALL {
        let link_name = |part: &str| format!("{leg}_{part}");
        let revolute = |joint: Joint, parent: String, child: &str, origin: Vec3| {
            let [lower, upper] = robot.joint_range_rad(leg, joint);
            let spec = robot.joint_spec(joint);
            JointTag {
                name: format!("{leg}_{joint}"),
                kind: "revolute",
                parent,
                child: link_name(child),
                origin,
                axis: if joint == Joint::HipSwing {
                    "1 0 0"
                } else {
                    "0 1 0"
                },
                limit: Some([lower, upper, spec.torque_n_m, spec.speed_rad_per_s]),
                damping: None,
            }
        };
        let cylinder = |out: &mut String, part: &str, spec: Link| {
            link(
                out,
                &link_name(part),
                &format!(
                    r#"<cylinder radius="{}" length="{}"/>"#,
                    spec.radius_m, spec.length_m
                ),
                Vec3::new(0.0, 0.0, -spec.length_m / 2.0),
                spec.mass_kg,
                cylinder_inertia(spec.mass_kg, spec.radius_m, spec.length_m),
            );
        };
        let hip_at = robot.mount(leg).hip_m;
        joint(
            &mut out,
            &revolute(Joint::HipSwing, "body".to_owned(), "hip", hip_at),
        );
        let hip = robot.hip_link;
        link(
            &mut out,
            &link_name("hip"),
            &format!(r#"<sphere radius="{}"/>"#, hip.radius_m),
            Vec3::default(),
            hip.mass_kg,
            sphere_inertia(hip.mass_kg, hip.radius_m),
        );
        let pitch = revolute(Joint::HipPitch, link_name("hip"), "thigh", Vec3::default());
        joint(&mut out, &pitch);
        cylinder(&mut out, "thigh", thigh);
        let knee_at = Vec3::new(0.0, 0.0, -thigh.length_m);
        joint(
            &mut out,
            &revolute(Joint::Knee, link_name("thigh"), "shank", knee_at),
        );
        cylinder(&mut out, "shank", shank);
        let foot_at = Vec3::new(0.0, 0.0, -shank.length_m);
        let foot_joint = if spring.enabled {
            let _ = writeln!(
                out,
                "  <!-- {leg} foot spring: stiffness {} N/m, damping {} N·s/m, travel ±{} m -->",
                spring.stiffness_n_per_m, spring.damping_n_s_per_m, spring.travel_m
            );
            JointTag {
                name: link_name("foot_spring"),
                kind: "prismatic",
                parent: link_name("shank"),
                child: link_name("foot"),
                origin: foot_at,
                axis: "0 0 1",
                limit: Some([
                    -spring.travel_m,
                    spring.travel_m,
                    spring.stiffness_n_per_m * spring.travel_m,
                    FOOT_SPRING_SPEED_M_PER_S,
                ]),
                damping: Some(spring.damping_n_s_per_m),
            }
        } else {
            JointTag {
                name: link_name("foot_fixed"),
                kind: "fixed",
                parent: link_name("shank"),
                child: link_name("foot"),
                origin: foot_at,
                axis: "",
                limit: None,
                damping: None,
            }
        };
        joint(&mut out, &foot_joint);
        let foot = robot.foot;
        link(
            &mut out,
            &link_name("foot"),
            &format!(r#"<sphere radius="{}"/>"#, foot.radius_m),
            Vec3::default(),
            foot.mass_kg,
            sphere_inertia(foot.mass_kg, foot.radius_m),
        );
    }
    out.push_str("</robot>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urdf_has_twelve_named_revolute_joints_and_balanced_tags() {
        let robot = Robot::builtin().unwrap();
        let urdf = to_urdf(&robot);
        assert_eq!(urdf.matches(r#"type="revolute""#).count(), 12);
        assert_eq!(urdf.matches(r#"type="fixed""#).count(), 4);
        for leg in Leg::ALL {
            for joint in Joint::ALL {
                assert!(urdf.contains(&format!(r#"<joint name="{leg}_{joint}""#)));
            }
        }
        assert_eq!(urdf.matches("<link ").count(), 17);
        assert_eq!(
            urdf.matches("<link ").count(),
            urdf.matches("</link>").count()
        );
        assert_eq!(
            urdf.matches("<joint ").count(),
            urdf.matches("</joint>").count()
        );
        assert!(urdf.contains(r#"<limit lower="-2.6" upper="-0.1""#));
    }

    #[test]
    fn enabled_spring_becomes_a_damped_prismatic_joint() {
        let mut robot = Robot::builtin().unwrap();
        robot.foot_spring.enabled = true;
        let urdf = to_urdf(&robot);
        assert_eq!(urdf.matches(r#"type="prismatic""#).count(), 4);
        assert!(urdf.contains(r#"<dynamics damping="400""#));
    }
}
