//! The ROS 2 message types we write, field for field as their `.msg` files declare them (so
//! serde writes them in CDR and in the YAML of `ros2 topic echo` alike), and their
//! definitions in the `ros2msg` form of `ros2 bag record`: the type's own fields, then each
//! type it uses, once, depth first, after a line of 80 `=` and a line `MSG: pkg/Type`.

use serde::{Deserialize, Serialize};

/// A ROS 2 message type: its name and where its definition is.
pub trait RosMessage: Serialize {
    /// The type's name as a schema names it, `pkg/msg/Type`.
    const NAME: &'static str;
}

/// `builtin_interfaces/msg/Time`: a time since the clock's epoch (here: since the walk
/// started).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds past them, below 10⁹.
    pub nanosec: u32,
}

/// The most nanoseconds a [`Time`] holds (`i32::MAX` seconds and a fraction).
const MAX_TIME_NS: u64 = (i32::MAX as u64 + 1) * NS_PER_S - 1;
/// Nanoseconds in a second.
const NS_PER_S: u64 = 1_000_000_000;

impl Time {
    /// `ns` nanoseconds after the epoch (`None` beyond `i32::MAX` seconds).
    pub fn from_ns(ns: u64) -> Option<Self> {
        (ns <= MAX_TIME_NS).then_some(Self {
            sec: (ns / NS_PER_S) as i32,
            nanosec: (ns % NS_PER_S) as u32,
        })
    }

    /// The time as nanoseconds after the epoch (a negative `sec` counts as 0).
    pub fn to_ns(self) -> u64 {
        u64::try_from(self.sec).unwrap_or(0) * NS_PER_S + u64::from(self.nanosec)
    }
}

/// `std_msgs/msg/Header`: when, and in which frame.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken.
    pub stamp: Time,
    /// The frame the data is given in.
    pub frame_id: String,
}

/// `geometry_msgs/msg/Point`, metres.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Vector3`, metres.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`: a rotation, `w` the scalar part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    /// No rotation.
    fn default() -> Self {
        Self::from(glam::DQuat::IDENTITY)
    }
}

impl From<glam::DQuat> for Quaternion {
    fn from(q: glam::DQuat) -> Self {
        Self {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        }
    }
}

impl Quaternion {
    /// A heading: a turn of `yaw_rad` about z.
    pub fn from_yaw(yaw_rad: f64) -> Self {
        Self::from(glam::DQuat::from_rotation_z(yaw_rad))
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Where.
    pub position: Point,
    /// Which way.
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// When, and the frame of the pose.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// `nav_msgs/msg/Path`: poses a robot follows (what nav2's planners publish and its
/// controllers take).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// When, and the frame of the poses.
    pub header: Header,
    /// The poses in order.
    pub poses: Vec<PoseStamped>,
}

impl RosMessage for Path {
    const NAME: &'static str = "nav_msgs/msg/Path";
}

/// `geometry_msgs/msg/Transform`: a child frame's pose in its parent's.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// The child's origin in the parent frame, metres.
    pub translation: Vector3,
    /// The child's axes in the parent frame.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`: one edge of the tf tree.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// When, and the parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent frame.
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`: edges of the tf tree (on `/tf` and `/tf_static`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The edges.
    pub transforms: Vec<TransformStamped>,
}

impl RosMessage for TfMessage {
    const NAME: &'static str = "tf2_msgs/msg/TFMessage";
}

/// `nav_msgs/msg/MapMetaData`: an occupancy grid's size and placement.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// A cell's side, metres.
    pub resolution: f32,
    /// Cells per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The pose of the corner of cell (0, 0) — the lower-left one — in the map frame.
    pub origin: Pose,
}

/// `nav_msgs/msg/OccupancyGrid`: the map as map_server publishes it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// When, and the map frame.
    pub header: Header,
    /// Size and placement.
    pub info: MapMetaData,
    /// Row by row from the lower-left corner: 0 free, 100 occupied, −1 unknown, 1–99 between.
    pub data: Vec<i8>,
}

impl RosMessage for OccupancyGrid {
    const NAME: &'static str = "nav_msgs/msg/OccupancyGrid";
}

/// `sensor_msgs/msg/JointState`: the robot's joints by name.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// When the joints were measured.
    pub header: Header,
    /// The joints' names (the URDF's).
    pub name: Vec<String>,
    /// Angles, radians.
    pub position: Vec<f64>,
    /// Speeds, rad/s.
    pub velocity: Vec<f64>,
    /// Torques, N·m.
    pub effort: Vec<f64>,
}

impl RosMessage for JointState {
    const NAME: &'static str = "sensor_msgs/msg/JointState";
}

/// `std_msgs/msg/String`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StringMessage {
    /// The text.
    pub data: String,
}

impl RosMessage for StringMessage {
    const NAME: &'static str = "std_msgs/msg/String";
}

/// `std_msgs/msg/MultiArrayDimension`: one axis of a multi-array.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// What the axis counts.
    pub label: String,
    /// How many along it.
    pub size: u32,
    /// Elements per step along it, with the axes after it.
    pub stride: u32,
}

/// `std_msgs/msg/MultiArrayLayout`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// The axes, outermost first.
    pub dim: Vec<MultiArrayDimension>,
    /// Elements before the first one.
    pub data_offset: u32,
}

/// `std_msgs/msg/UInt8MultiArray`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct UInt8MultiArray {
    /// The shape.
    pub layout: MultiArrayLayout,
    /// The elements.
    pub data: Vec<u8>,
}

impl RosMessage for UInt8MultiArray {
    const NAME: &'static str = "std_msgs/msg/UInt8MultiArray";
}

/// Each type's own fields as its `.msg` file declares them (without comments or defaults),
/// by `pkg/Type`; a field of another type names it `pkg/Type`.
const OWN_FIELDS: [(&str, &str); 18] = [
    ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"),
    (
        "std_msgs/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
    ),
    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
    ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"),
    (
        "geometry_msgs/Quaternion",
        "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
    ),
    (
        "geometry_msgs/Pose",
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    ),
    (
        "geometry_msgs/PoseStamped",
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
    ),
    (
        "nav_msgs/Path",
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    ),
    (
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
    ),
    (
        "geometry_msgs/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
    ),
    (
        "tf2_msgs/TFMessage",
        "geometry_msgs/TransformStamped[] transforms\n",
    ),
    (
        "nav_msgs/MapMetaData",
        "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
    ),
    (
        "nav_msgs/OccupancyGrid",
        "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
    ),
    (
        "sensor_msgs/JointState",
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
    ),
    ("std_msgs/String", "string data\n"),
    (
        "std_msgs/MultiArrayDimension",
        "string label\nuint32 size\nuint32 stride\n",
    ),
    (
        "std_msgs/MultiArrayLayout",
        "std_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n",
    ),
    (
        "std_msgs/UInt8MultiArray",
        "std_msgs/MultiArrayLayout layout\nuint8[] data\n",
    ),
];

/// The line before each definition a type depends on.
const SEPARATOR: &str =
    "================================================================================\n";

/// The fields of `pkg/Type`, if it is one of ours.
fn own_fields(short_name: &str) -> Option<&'static str> {
    OWN_FIELDS
        .iter()
        .find(|(name, _)| *name == short_name)
        .map(|(_, fields)| *fields)
}

/// The types a definition's fields name (`pkg/Type`, without `[]`), sorted, each once.
fn dependencies(fields: &str) -> Vec<&str> {
    let mut names: Vec<&str> = fields
        .lines()
        .filter_map(|line| line.split_whitespace().next())
        .map(|kind| kind.trim_end_matches("[]"))
        .filter(|kind| kind.contains('/'))
        .collect();
    names.sort_unstable();
    names.dedup();
    names
}

/// The full `ros2msg` definition of `T` as `ros2 bag record` writes it into a schema: its own
/// fields, then every type it depends on, once, depth first in name order, each after the
/// separator line and `MSG: pkg/Type`.
pub fn definition<T: RosMessage>() -> String {
    let short = T::NAME.replacen("/msg/", "/", 1);
    let mut text = String::new();
    let mut seen = vec![short.clone()];
    append_definition(&short, &mut seen, &mut text);
    text
}

fn append_definition(short_name: &str, seen: &mut Vec<String>, text: &mut String) {
    let Some(fields) = own_fields(short_name) else {
        return;
    };
    text.push_str(fields);
    for dependency in dependencies(fields) {
        if seen.iter().any(|s| s == dependency) {
            continue;
        }
        seen.push(dependency.to_owned());
        text.push('\n');
        text.push_str(SEPARATOR);
        text.push_str("MSG: ");
        text.push_str(dependency);
        text.push('\n');
        append_definition(dependency, seen, text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_type_has_its_fields() {
        for (_, fields) in OWN_FIELDS {
            for dependency in dependencies(fields) {
                assert!(own_fields(dependency).is_some(), "{dependency}");
            }
        }
    }

    #[test]
    fn a_definition_lists_each_dependency_once_depth_first() {
        let text = definition::<Path>();
        let expected = format!(
            "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n\n{SEPARATOR}MSG: geometry_msgs/PoseStamped\n\
             std_msgs/Header header\ngeometry_msgs/Pose pose\n\n{SEPARATOR}MSG: geometry_msgs/Pose\n\
             geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n\n{SEPARATOR}MSG: geometry_msgs/Point\n\
             float64 x\nfloat64 y\nfloat64 z\n\n{SEPARATOR}MSG: geometry_msgs/Quaternion\n\
             float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n\n{SEPARATOR}MSG: std_msgs/Header\n\
             builtin_interfaces/Time stamp\nstring frame_id\n\n{SEPARATOR}MSG: builtin_interfaces/Time\n\
             int32 sec\nuint32 nanosec\n"
        );
        assert_eq!(text, expected);
        assert_eq!(SEPARATOR.trim_end().len(), 80);
        assert!(SEPARATOR.trim_end().bytes().all(|b| b == b'='));
    }

    #[test]
    fn time_splits_nanoseconds_and_refuses_what_does_not_fit() {
        let time = Time::from_ns(3_250_000_001).unwrap();
        assert_eq!((time.sec, time.nanosec), (3, 250_000_001));
        assert_eq!(time.to_ns(), 3_250_000_001);
        assert_eq!(Time::from_ns(MAX_TIME_NS).unwrap().sec, i32::MAX);
        assert!(Time::from_ns(MAX_TIME_NS + 1).is_none());
    }
}
