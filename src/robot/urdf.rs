//! URDF export of the robot model, so RViz, Foxglove or rerun show the same robot as DIACO
//! Studio. Joint names are the gait CSV's column names (`RF_hip_swing`, …), so a gait plays
//! back on the URDF by name.

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};

use super::leg::{Joint, Leg};
use super::model::{Link, Robot};
use super::vec3::Vec3;

/// The speed limit written for the foot spring's prismatic joint, which URDF requires and the
/// model does not need (the spring is passive).
pub const FOOT_SPRING_SPEED_M_PER_S: f64 = 1.0;

/// The URDF's root link, the body (a ROS `base_link` stands on it).
pub const ROOT_LINK: &str = "body";

/// The URDF's name of a leg's link `part` (`hip`, `thigh`, `shank`, `foot`) or joint
/// (`hip_swing`, …): `<LEG>_<part>`.
pub fn leg_link(leg: Leg, part: &str) -> String {
    format!("{leg}_{part}")
}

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

/// The XML writer of a URDF document, two spaces per level.
type Xml = Writer<Vec<u8>>;

/// Writes `<origin xyz="…" rpy="0 0 0"/>`.
fn origin(xml: &mut Xml, at: Vec3) -> io::Result<()> {
    xml.create_element("origin")
        .with_attributes([("xyz", xyz(at).as_str()), ("rpy", "0 0 0")])
        .write_empty()?;
    Ok(())
}

/// Writes a comment; XML forbids `--` inside one (and a trailing `-`), so none is left.
fn comment(xml: &mut Xml, text: &str) -> io::Result<()> {
    let mut text = text.replace("--", "- -");
    if text.ends_with('-') {
        text.push(' ');
    }
    xml.write_event(Event::Comment(BytesText::from_escaped(format!(" {text} "))))
}

/// A link's shape: the element name and its attributes.
struct Geometry<'a> {
    shape: &'a str,
    attributes: Vec<(&'a str, String)>,
}

/// One link: its geometry (the same for visual and collision), placed at `at`, with its mass
/// and inertia about that origin.
fn link(
    xml: &mut Xml,
    name: &str,
    geometry: &Geometry<'_>,
    at: Vec3,
    mass_kg: f64,
    inertia: Inertia,
) -> io::Result<()> {
    let [ixx, iyy, izz] = inertia.map(|i| i.to_string());
    let shape = |xml: &mut Xml| -> io::Result<()> {
        origin(xml, at)?;
        xml.create_element("geometry").write_inner_content(|xml| {
            xml.create_element(geometry.shape)
                .with_attributes(geometry.attributes.iter().map(|(k, v)| (*k, v.as_str())))
                .write_empty()?;
            Ok(())
        })?;
        Ok(())
    };
    xml.create_element("link")
        .with_attribute(("name", name))
        .write_inner_content(|xml| {
            xml.create_element("visual").write_inner_content(shape)?;
            xml.create_element("collision").write_inner_content(shape)?;
            xml.create_element("inertial").write_inner_content(|xml| {
                origin(xml, at)?;
                xml.create_element("mass")
                    .with_attribute(("value", mass_kg.to_string().as_str()))
                    .write_empty()?;
                xml.create_element("inertia")
                    .with_attributes([
                        ("ixx", ixx.as_str()),
                        ("ixy", "0"),
                        ("ixz", "0"),
                        ("iyy", iyy.as_str()),
                        ("iyz", "0"),
                        ("izz", izz.as_str()),
                    ])
                    .write_empty()?;
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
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

fn joint(xml: &mut Xml, tag: &JointTag<'_>) -> io::Result<()> {
    xml.create_element("joint")
        .with_attributes([("name", tag.name.as_str()), ("type", tag.kind)])
        .write_inner_content(|xml| {
            xml.create_element("parent")
                .with_attribute(("link", tag.parent.as_str()))
                .write_empty()?;
            xml.create_element("child")
                .with_attribute(("link", tag.child.as_str()))
                .write_empty()?;
            origin(xml, tag.origin)?;
            if let Some(limit) = tag.limit {
                let [lower, upper, effort, velocity] = limit.map(|v| v.to_string());
                xml.create_element("axis")
                    .with_attribute(("xyz", tag.axis))
                    .write_empty()?;
                xml.create_element("limit")
                    .with_attributes([
                        ("lower", lower.as_str()),
                        ("upper", upper.as_str()),
                        ("effort", effort.as_str()),
                        ("velocity", velocity.as_str()),
                    ])
                    .write_empty()?;
            }
            if let Some(damping) = tag.damping {
                xml.create_element("dynamics")
                    .with_attributes([("damping", damping.to_string().as_str()), ("friction", "0")])
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

/// The robot as a URDF document, written with an XML writer (`quick-xml`), so every name is
/// escaped and the document is well-formed: a `body` link and, per leg, `<LEG>_hip`,
/// `<LEG>_thigh`, `<LEG>_shank` and `<LEG>_foot` links joined by the revolute joints
/// `<LEG>_hip_swing`, `<LEG>_hip_pitch`, `<LEG>_knee` and a fixed foot joint, or a prismatic
/// `<LEG>_foot_spring` when the foot spring is enabled (URDF has no spring stiffness; a
/// comment gives it). A robot read from a URDF is its own file, as it was read.
pub fn to_urdf(robot: &Robot) -> String {
    if let Some(imported) = &robot.imported {
        return imported.urdf_text.clone();
    }
    let mut xml = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into memory cannot fail; a failure would leave the document unfinished.
    if write_robot(&mut xml, robot).is_err() {
        return String::new();
    }
    let mut text = String::from_utf8_lossy(&xml.into_inner()).into_owned();
    text.push('\n');
    text
}

fn write_robot(xml: &mut Xml, robot: &Robot) -> io::Result<()> {
    xml.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    comment(
        xml,
        "A DIACO Studio robot model, written by the command diaco robot (option urdf). Z up, x forward.",
    )?;
    xml.create_element("robot")
        .with_attribute(("name", robot.name.as_str()))
        .write_inner_content(|xml| write_links(xml, robot))?;
    Ok(())
}

fn write_links(xml: &mut Xml, robot: &Robot) -> io::Result<()> {
    let [length, width, height] = robot.body.size_m;
    link(
        xml,
        ROOT_LINK,
        &Geometry {
            shape: "box",
            attributes: vec![("size", format!("{length} {width} {height}"))],
        },
        Vec3::default(),
        robot.body.mass_kg,
        box_inertia(robot.body.mass_kg, robot.body.size_m),
    )?;
    let (thigh, shank) = (robot.thigh, robot.shank);
    let spring = robot.foot_spring;
    let sphere = |radius_m: f64| Geometry {
        shape: "sphere",
        attributes: vec![("radius", radius_m.to_string())],
    };
    for leg in Leg::ALL {
        let link_name = |part: &str| leg_link(leg, part);
        let revolute = |joint: Joint, parent: String, child: &str, origin: Vec3| {
            let [lower, upper] = robot.joint_range_rad(leg, joint);
            let spec = robot.joint_spec(joint);
            JointTag {
                name: leg_link(leg, joint.name()),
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
        let cylinder = |xml: &mut Xml, part: &str, spec: Link| {
            link(
                xml,
                &link_name(part),
                &Geometry {
                    shape: "cylinder",
                    attributes: vec![
                        ("radius", spec.radius_m.to_string()),
                        ("length", spec.length_m.to_string()),
                    ],
                },
                Vec3::new(0.0, 0.0, -spec.length_m / 2.0),
                spec.mass_kg,
                cylinder_inertia(spec.mass_kg, spec.radius_m, spec.length_m),
            )
        };
        let hip_at = robot.mount(leg).hip_m;
        joint(
            xml,
            &revolute(Joint::HipSwing, ROOT_LINK.to_owned(), "hip", hip_at),
        )?;
        let hip = robot.hip_link;
        link(
            xml,
            &link_name("hip"),
            &sphere(hip.radius_m),
            Vec3::default(),
            hip.mass_kg,
            sphere_inertia(hip.mass_kg, hip.radius_m),
        )?;
        let pitch = revolute(Joint::HipPitch, link_name("hip"), "thigh", Vec3::default());
        joint(xml, &pitch)?;
        cylinder(xml, "thigh", thigh)?;
        let knee_at = Vec3::new(0.0, 0.0, -thigh.length_m);
        joint(
            xml,
            &revolute(Joint::Knee, link_name("thigh"), "shank", knee_at),
        )?;
        cylinder(xml, "shank", shank)?;
        let foot_at = Vec3::new(0.0, 0.0, -shank.length_m);
        let foot_joint = if spring.enabled {
            comment(
                xml,
                &format!(
                    "{leg} foot spring: stiffness {} N/m, damping {} N·s/m, travel ±{} m",
                    spring.stiffness_n_per_m, spring.damping_n_s_per_m, spring.travel_m
                ),
            )?;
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
        joint(xml, &foot_joint)?;
        let foot = robot.foot;
        link(
            xml,
            &link_name("foot"),
            &sphere(foot.radius_m),
            Vec3::default(),
            foot.mass_kg,
            sphere_inertia(foot.mass_kg, foot.radius_m),
        )?;
    }
    Ok(())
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
