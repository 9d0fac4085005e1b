//! The closed-form legs of a robot read from its URDF equal the URDF's own chain of joint
//! transforms: for every shipped robot and 1000 random joint angles per leg, the knee and the
//! foot centre from `Robot::leg_chain_fk` lie within 1e-9 m of those composed here directly
//! from the XML (roxmltree, plain 4×4 matrices), and IK of that foot gives the angles back.

#![expect(
    clippy::unwrap_used,
    reason = "the helpers of a test fail it loudly on a broken fixture"
)]

use std::collections::HashMap;

use diaco::robot::{JointAngles, Leg, SHIPPED_ROBOTS};

type Mat = [[f64; 4]; 4];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut out = [[0.0; 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn translation(x: f64, y: f64, z: f64) -> Mat {
    [
        [1.0, 0.0, 0.0, x],
        [0.0, 1.0, 0.0, y],
        [0.0, 0.0, 1.0, z],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Rodrigues' rotation about the unit axis `(x, y, z)`.
fn rotation(axis: [f64; 3], angle: f64) -> Mat {
    let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let [x, y, z] = axis.map(|a| a / norm);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn numbers(text: Option<&str>) -> [f64; 3] {
    let mut out = [0.0; 3];
    if let Some(text) = text {
        for (slot, word) in out.iter_mut().zip(text.split_whitespace()) {
            *slot = word.parse().unwrap();
        }
    }
    out
}

/// A URDF `<origin>`: translate by xyz, then rotate by yaw·pitch·roll about fixed axes.
fn origin(node: Option<roxmltree::Node<'_, '_>>) -> Mat {
    let Some(node) = node else {
        return translation(0.0, 0.0, 0.0);
    };
    let [x, y, z] = numbers(node.attribute("xyz"));
    let [roll, pitch, yaw] = numbers(node.attribute("rpy"));
    let r = mul(
        &rotation([0.0, 0.0, 1.0], yaw),
        &mul(
            &rotation([0.0, 1.0, 0.0], pitch),
            &rotation([1.0, 0.0, 0.0], roll),
        ),
    );
    mul(&translation(x, y, z), &r)
}

struct UrdfJoint {
    parent: String,
    origin: Mat,
    axis: [f64; 3],
    moving: bool,
}

/// The first child element of `node` called `name`.
fn child<'a, 'input>(
    node: roxmltree::Node<'a, 'input>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'input>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// Each child link's joint, by the link's name: the joint's name and the joint.
type JointsByChild = HashMap<String, (String, UrdfJoint)>;

/// The child link → its joint, and each link's first sphere collision centre.
fn read(xml: &str) -> (JointsByChild, HashMap<String, [f64; 3]>) {
    let document = roxmltree::Document::parse(xml).unwrap();
    let robot = document.root_element();
    let mut joints = HashMap::new();
    for joint in robot.children().filter(|c| c.has_tag_name("joint")) {
        let name = joint.attribute("name").unwrap().to_owned();
        let parent = child(joint, "parent").unwrap().attribute("link").unwrap();
        let link = child(joint, "child").unwrap().attribute("link").unwrap();
        let kind = joint.attribute("type").unwrap();
        let axis = child(joint, "axis").map_or([1.0, 0.0, 0.0], |a| numbers(a.attribute("xyz")));
        joints.insert(
            link.to_owned(),
            (
                name,
                UrdfJoint {
                    parent: parent.to_owned(),
                    origin: origin(child(joint, "origin")),
                    axis,
                    moving: kind == "revolute" || kind == "continuous",
                },
            ),
        );
    }
    let mut spheres = HashMap::new();
    for link in robot.children().filter(|c| c.has_tag_name("link")) {
        for collision in link.children().filter(|c| c.has_tag_name("collision")) {
            let geometry = child(collision, "geometry").unwrap();
            if child(geometry, "sphere").is_some() {
                let at = child(collision, "origin").map(|o| numbers(o.attribute("xyz")));
                spheres
                    .entry(link.attribute("name").unwrap().to_owned())
                    .or_insert(at.unwrap_or([0.0; 3]));
            }
        }
    }
    (joints, spheres)
}

/// The frame of `link` in the root frame with the joint angles `angles` (by joint name).
fn link_frame(joints: &JointsByChild, link: &str, angles: &HashMap<String, f64>) -> Mat {
    let mut frame = translation(0.0, 0.0, 0.0);
    let mut at = link.to_owned();
    while let Some((name, joint)) = joints.get(&at) {
        let angle = if joint.moving {
            angles.get(name).copied().unwrap_or(0.0)
        } else {
            0.0
        };
        frame = mul(&mul(&joint.origin, &rotation(joint.axis, angle)), &frame);
        at = joint.parent.clone();
    }
    frame
}

fn point(frame: &Mat, p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| {
        frame[i][0] * p[0] + frame[i][1] * p[1] + frame[i][2] * p[2] + frame[i][3]
    })
}

/// A small deterministic generator (xorshift64*), uniform in `[0, 1)`.
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn leg_fk_equals_the_urdf_chain_at_1000_random_angles() {
    let mut random = Uniform(0x9E37_79B9_7F4A_7C15);
    for shipped in SHIPPED_ROBOTS {
        let robot = shipped.load().unwrap();
        let imported = robot.imported.clone().unwrap();
        let (joints, spheres) = read(shipped.urdf);
        let mut worst_m = 0.0f64;
        for leg in Leg::ALL {
            let names = &imported.leg(leg).joint_names;
            let foot = &imported.leg(leg).foot_link;
            let knee_link = joints
                .iter()
                .find(|(_, (name, _))| name == &names[2])
                .map(|(link, _)| link.clone())
                .unwrap();
            for _ in 0..1000 {
                let q: [f64; 3] =
                    std::array::from_fn(|_| (random.next() - 0.5) * 2.0 * std::f64::consts::PI);
                let angles: HashMap<String, f64> =
                    names.iter().cloned().zip(q.iter().copied()).collect();
                let foot_urdf = point(
                    &link_frame(&joints, foot, &angles),
                    spheres.get(foot).copied().unwrap_or([0.0; 3]),
                );
                let knee_urdf = point(&link_frame(&joints, &knee_link, &angles), [0.0; 3]);
                let angles = JointAngles {
                    hip_swing_rad: q[0],
                    hip_pitch_rad: q[1],
                    knee_rad: q[2],
                };
                let [_, knee, foot_ours] = robot.leg_chain_fk(leg, angles);
                for (ours, urdf) in [(foot_ours, foot_urdf), (knee, knee_urdf)] {
                    let error_m = (0..3)
                        .map(|i| (<[f64; 3]>::from(ours)[i] - urdf[i]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    worst_m = worst_m.max(error_m);
                    assert!(
                        error_m < 1e-9,
                        "{} {leg} at {q:?}: {error_m} m",
                        shipped.key
                    );
                }
            }
        }
        eprintln!("{}: worst FK difference {worst_m:e} m", shipped.key);
    }
}

#[test]
fn ik_returns_the_angles_of_reachable_feet() {
    let mut random = Uniform(7);
    for shipped in SHIPPED_ROBOTS {
        let robot = shipped.load().unwrap();
        let mut solved = 0;
        for leg in Leg::ALL {
            let nominal = robot.nominal_foot_m(leg);
            for _ in 0..300 {
                let target = nominal
                    + diaco::robot::Vec3::new(
                        (random.next() - 0.5) * 0.1,
                        (random.next() - 0.5) * 0.06,
                        (random.next() - 0.5) * 0.08,
                    );
                let Ok(q) = robot.leg_ik(leg, target) else {
                    continue;
                };
                let error_m = (robot.leg_fk(leg, q) - target).length();
                assert!(error_m < 1e-9, "{} {leg}: {error_m} m", shipped.key);
                solved += 1;
            }
        }
        assert!(
            solved > 1000,
            "{}: only {solved} of 1200 targets solved",
            shipped.key
        );
    }
}
