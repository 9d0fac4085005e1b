//! The walk as an MCAP recording of ROS 2 messages, for Foxglove, `ros2 bag play`, RViz and
//! PlotJuggler (docs/ros.md): one file, profile `ros2`, chunked and compressed with zstd,
//! every channel `message_encoding: cdr` with its schema in `ros2msg` (the full definition,
//! as `ros2 bag record` stores it) and the QoS profile its publisher offers
//! (`offered_qos_profiles`, as rosbag2 writes it). Messages are stamped with the simulated
//! time (nanoseconds since the walk started) and written in time order:
//!
//! - at the start: `/robot_description` (`std_msgs/msg/String`, the URDF), `/tf_static`
//!   (`map → odom` and `base_link → body`, both identities, and each leg's `shank → foot`),
//!   `/map` (`nav_msgs/msg/OccupancyGrid`, map_server's 0/100, a terrain cost 2–9 as the
//!   occupancy 1–99 that reads back as it) and `/plan` (`nav_msgs/msg/Path`: the route
//!   walked, headings as quaternions) when walked on a map;
//! - at every record: `/tf` (`odom → base_link`, the simulated body, and every joint of the
//!   legs: `body → <LEG>_hip → <LEG>_thigh → <LEG>_shank`), `/joint_states` (the twelve
//!   joints' measured angle, speed and motor torque, by their URDF names) and
//!   `/foot_contacts` (`std_msgs/msg/UInt8MultiArray`: 1 where a foot touches the ground, in
//!   the order RF, RH, LH, LF);
//! - at the end: `/com_track` (`nav_msgs/msg/Path`: the centre of mass at every record).
//!
//! A robot read from a URDF is described by its own file, and its tf tree is that file's: an
//! edge per joint from parent to child link under the URDF's link names (`trunk → FL_hip →
//! FL_thigh → FL_calf`, the fixed joints in `/tf_static`), and `/joint_states` names its joints
//! (`FL_calf_joint`).
//!
//! Positions are in the map's own frame (a ROS map's origin applied), like every file we
//! write. Nothing here depends on the clock or the machine, so a walk gives the same bytes.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::marker::PhantomData;
use std::path::Path;

use glam::{DQuat, DVec3, EulerRot};

use super::ros2::cdr::encode_into;
use super::ros2::msg::{
    self, Header, JointState, MapMetaData, MultiArrayDimension, MultiArrayLayout, OccupancyGrid,
    Point, Pose, PoseStamped, Quaternion, RosMessage, StringMessage, TfMessage, Time, Transform,
    TransformStamped, UInt8MultiArray, Vector3,
};
use super::sim::record_in;
use crate::file_error::FileError;
use crate::fsutil;
use crate::map::GridMap;
use crate::map::formats::ros::cost_occupancy;
use crate::map::frame::Frame;
use crate::map::terrain::FLOOR_COST;
use crate::path::Waypoint;
use crate::robot::urdf::{ROOT_LINK, leg_link, to_urdf};
use crate::robot::urdf_import::LinkNode;
use crate::robot::{ImportedRobot, Joint, Leg, Robot};
use crate::sim::Record;

/// The fixed frame: the map's own.
pub const MAP_FRAME: &str = "map";
/// The odometry frame (the same as the map frame: the simulation knows the true pose).
pub const ODOM_FRAME: &str = "odom";
/// The robot's base frame (REP 105), on the URDF's root link.
pub const BASE_FRAME: &str = "base_link";

/// What a recording is made of: the robot, the map and route walked, and the records.
#[derive(Debug, Clone, Copy)]
pub struct WalkRecording<'a> {
    /// The robot walked.
    pub robot: &'a Robot,
    /// The map walked on (`None`: flat ground, no `/map`).
    pub map: Option<&'a GridMap>,
    /// The route the gait follows, in the grid frame (empty: no `/plan`).
    pub route: &'a [Waypoint],
    /// The simulation's records, in time order.
    pub records: &'a [Record],
}

/// What was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordingSize {
    /// Messages in the file.
    pub messages: u64,
    /// The file's size, bytes.
    pub bytes: u64,
}

/// The QoS durability a publisher offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Durability {
    /// Late subscribers get the last messages (map_server's map, the robot description,
    /// static transforms).
    TransientLocal,
    /// Only messages sent after subscribing.
    Volatile,
}

/// The `offered_qos_profiles` of a channel as rosbag2 writes it: one reliable keep-last
/// profile of `depth`, with rmw's numbers for the policies (the form every rosbag2 release
/// reads from an MCAP file) and unspecified durations.
fn offered_qos(durability: Durability, depth: u32) -> BTreeMap<String, String> {
    let durability = match durability {
        Durability::TransientLocal => 1,
        Durability::Volatile => 2,
    };
    let unspecified = "\n    sec: 0\n    nsec: 0";
    let profile = format!(
        "- history: 1\n  depth: {depth}\n  reliability: 1\n  durability: {durability}\n  \
         deadline:{unspecified}\n  lifespan:{unspecified}\n  liveliness: 1\n  \
         liveliness_lease_duration:{unspecified}\n  avoid_ros_namespace_conventions: false\n"
    );
    BTreeMap::from([("offered_qos_profiles".to_owned(), profile)])
}

/// A channel of messages of type `T` and the sequence number of its next message.
struct Channel<T> {
    id: u16,
    sequence: u32,
    kind: PhantomData<T>,
}

/// The MCAP writer with the buffer each message is encoded into.
struct Recorder {
    writer: mcap::Writer<Cursor<Vec<u8>>>,
    buffer: Vec<u8>,
    messages: u64,
}

impl Recorder {
    /// Adds the channel `topic` of `T` messages (its schema once per type).
    fn channel<T: RosMessage>(
        &mut self,
        topic: &str,
        durability: Durability,
        depth: u32,
    ) -> Result<Channel<T>, String> {
        let schema = self
            .writer
            .add_schema(T::NAME, "ros2msg", msg::definition::<T>().as_bytes())
            .map_err(|e| e.to_string())?;
        let id = self
            .writer
            .add_channel(schema, topic, "cdr", &offered_qos(durability, depth))
            .map_err(|e| e.to_string())?;
        Ok(Channel {
            id,
            sequence: 0,
            kind: PhantomData,
        })
    }

    /// Writes `message` on `channel`, logged and published at `time`.
    fn write<T: RosMessage>(
        &mut self,
        channel: &mut Channel<T>,
        time: Time,
        message: &T,
    ) -> Result<(), String> {
        encode_into(message, &mut self.buffer)?;
        let ns = time.to_ns();
        let header = mcap::records::MessageHeader {
            channel_id: channel.id,
            sequence: channel.sequence,
            log_time: ns,
            publish_time: ns,
        };
        self.writer
            .write_to_known_channel(&header, &self.buffer)
            .map_err(|e| e.to_string())?;
        channel.sequence += 1;
        self.messages += 1;
        Ok(())
    }
}

/// A header in `frame_id` at `stamp`.
fn header(stamp: Time, frame_id: &str) -> Header {
    Header {
        stamp,
        frame_id: frame_id.to_owned(),
    }
}

/// An edge of the tf tree at `stamp`.
fn edge(stamp: Time, parent: &str, child: &str, transform: Transform) -> TransformStamped {
    TransformStamped {
        header: header(stamp, parent),
        child_frame_id: child.to_owned(),
        transform,
    }
}

/// A transform that moves by `[x, y, z]` and turns by `rotation`.
fn transform([x, y, z]: [f64; 3], rotation: DQuat) -> Transform {
    Transform {
        translation: Vector3 { x, y, z },
        rotation: Quaternion::from(rotation),
    }
}

/// A pose in the map frame at `stamp`: `[x, y, z]`, turned by `rotation`.
fn pose_stamped(stamp: Time, [x, y, z]: [f64; 3], rotation: Quaternion) -> PoseStamped {
    PoseStamped {
        header: header(stamp, MAP_FRAME),
        pose: Pose {
            position: Point { x, y, z },
            orientation: rotation,
        },
    }
}

/// The simulated time `t_s` as a ROS time, or why it cannot be one.
fn stamp(t_s: f64) -> Result<Time, String> {
    let ns = t_s * 1e9;
    if !(ns.is_finite() && ns >= 0.0) {
        return Err(format!(
            "a record's time {t_s} s is not a time after the start"
        ));
    }
    Time::from_ns(ns.round() as u64).ok_or_else(|| format!("a record's time {t_s} s is too late"))
}

/// The map as map_server publishes it: free 0, blocked 100, a terrain cost above the floor's
/// as [`cost_occupancy`]; rows from the bottom; the origin and resolution of the map.
pub fn occupancy_grid(map: &GridMap, stamp: Time) -> OccupancyGrid {
    let [x, y, yaw] = map.origin_m().unwrap_or([0.0; 3]);
    let (width, height) = (map.width(), map.height());
    let mut data = Vec::with_capacity(width * height);
    for row in (0..height).rev() {
        for col in 0..width {
            let cell = crate::map::Cell::new(col, row);
            data.push(match map.cost(cell) {
                _ if map.is_blocked(cell) => 100,
                FLOOR_COST => 0,
                cost => cost_occupancy(cost),
            });
        }
    }
    OccupancyGrid {
        header: header(stamp, MAP_FRAME),
        info: MapMetaData {
            map_load_time: stamp,
            resolution: map.cell_size_m() as f32,
            width: width as u32,
            height: height as u32,
            origin: Pose {
                position: Point { x, y, z: 0.0 },
                orientation: Quaternion::from_yaw(yaw),
            },
        },
        data,
    }
}

/// Waypoints (in the map frame) as a `nav_msgs/msg/Path` in the map frame, every pose at
/// `stamp`, headings as quaternions.
pub fn waypoint_path(waypoints: &[Waypoint], stamp: Time) -> msg::Path {
    msg::Path {
        header: header(stamp, MAP_FRAME),
        poses: waypoints
            .iter()
            .map(|w| pose_stamped(stamp, [w.x_m, w.y_m, 0.0], Quaternion::from_yaw(w.yaw_rad)))
            .collect(),
    }
}

/// The rotation of a leg's joint at `angle_rad`: about x for the hip swing, y otherwise.
fn joint_rotation(joint: Joint, angle_rad: f64) -> DQuat {
    match joint {
        Joint::HipSwing => DQuat::from_rotation_x(angle_rad),
        Joint::HipPitch | Joint::Knee => DQuat::from_rotation_y(angle_rad),
    }
}

/// The parent link, child link and the child joint's offset in the parent of each joint.
fn joint_links(robot: &Robot, leg: Leg, joint: Joint) -> (String, String, [f64; 3]) {
    match joint {
        Joint::HipSwing => {
            let hip = robot.mount(leg).hip_m;
            (
                ROOT_LINK.to_owned(),
                leg_link(leg, "hip"),
                [hip.x, hip.y, hip.z],
            )
        }
        Joint::HipPitch => (leg_link(leg, "hip"), leg_link(leg, "thigh"), [0.0; 3]),
        Joint::Knee => (
            leg_link(leg, "thigh"),
            leg_link(leg, "shank"),
            [0.0, 0.0, -robot.thigh.length_m],
        ),
    }
}

/// The edges of the tf tree that never move: `map → odom`, `base_link → body` and each leg's
/// `shank → foot` (a foot spring drawn at its rest length: its travel is not recorded).
fn static_transforms(robot: &Robot, stamp: Time) -> TfMessage {
    if let Some(imported) = &robot.imported {
        return urdf_static_transforms(imported, stamp);
    }
    let none = transform([0.0; 3], DQuat::IDENTITY);
    let mut transforms = vec![
        edge(stamp, MAP_FRAME, ODOM_FRAME, none),
        edge(stamp, BASE_FRAME, ROOT_LINK, none),
    ];
    for leg in Leg::ALL {
        let foot = transform([0.0, 0.0, -robot.shank.length_m], DQuat::IDENTITY);
        transforms.push(edge(
            stamp,
            &leg_link(leg, "shank"),
            &leg_link(leg, "foot"),
            foot,
        ));
    }
    TfMessage { transforms }
}

/// The moving edges of the tf tree, to be filled at each record: `odom → base_link`, then
/// each leg's three joints in [`Leg::ALL`] × [`Joint::ALL`] order.
fn moving_transforms(robot: &Robot) -> TfMessage {
    let mut transforms = vec![edge(
        Time::default(),
        ODOM_FRAME,
        BASE_FRAME,
        Transform::default(),
    )];
    if let Some(imported) = &robot.imported {
        for (parent, link) in moving_links(imported) {
            transforms.push(edge(
                Time::default(),
                &parent.name,
                &link.name,
                Transform::default(),
            ));
        }
        return TfMessage { transforms };
    }
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            let (parent, child, _) = joint_links(robot, leg, joint);
            transforms.push(edge(Time::default(), &parent, &child, Transform::default()));
        }
    }
    TfMessage { transforms }
}

/// The record's body pose and joint angles put into `tf` (made by [`moving_transforms`]).
fn fill_transforms(tf: &mut TfMessage, robot: &Robot, record: &Record, stamp: Time) {
    let body = DQuat::from_euler(
        EulerRot::ZYX,
        record.yaw_rad,
        record.pitch_rad,
        record.roll_rad,
    );
    let mut edges = tf.transforms.iter_mut();
    if let Some(base) = edges.next() {
        base.header.stamp = stamp;
        base.transform = transform(record.body_m, body);
    }
    if let Some(imported) = &robot.imported {
        for ((_, link), edge) in moving_links(imported).zip(edges) {
            let angle = link
                .moved_by
                .map_or(0.0, |(leg, joint)| record.measured[leg.index()].get(joint));
            edge.header.stamp = stamp;
            edge.transform = link_transform(link, angle);
        }
        return;
    }
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            if let Some(edge) = edges.next() {
                let (_, _, offset) = joint_links(robot, leg, joint);
                let angle = record.measured[leg.index()].get(joint);
                edge.header.stamp = stamp;
                edge.transform = transform(offset, joint_rotation(joint, angle));
            }
        }
    }
}

/// A robot read from a URDF: each link below the root with its parent, those the leg joints
/// move (their edges are in `/tf` at every record), parents before children.
fn moving_links(imported: &ImportedRobot) -> impl Iterator<Item = (&LinkNode, &LinkNode)> {
    links_with_parents(imported).filter(|(_, link)| link.moved_by.is_some())
}

/// Every link below the root of a robot read from a URDF, with its parent.
fn links_with_parents(imported: &ImportedRobot) -> impl Iterator<Item = (&LinkNode, &LinkNode)> {
    imported.links.iter().filter_map(|link| {
        let parent = imported.links.get(link.parent?)?;
        Some((parent, link))
    })
}

/// A URDF link's frame in its parent's with its joint at `angle_rad`: the joint's `<origin>`,
/// then the turn about its axis.
fn link_transform(link: &LinkNode, angle_rad: f64) -> Transform {
    let origin = link.parent_from_joint;
    let mut rotation = DQuat::from_mat3(&origin.matrix3);
    if link.axis != DVec3::ZERO {
        rotation *= DQuat::from_axis_angle(link.axis, angle_rad);
    }
    transform(origin.translation.to_array(), rotation)
}

/// The still edges of a robot read from a URDF: `map → odom`, `base_link →` its root link
/// (unless the root is called `base_link`), and every joint the legs do not move (fixed
/// joints: sensors, feet, rotor housings) as the URDF places it, under the URDF's link names.
fn urdf_static_transforms(imported: &ImportedRobot, stamp: Time) -> TfMessage {
    let none = transform([0.0; 3], DQuat::IDENTITY);
    let mut transforms = vec![edge(stamp, MAP_FRAME, ODOM_FRAME, none)];
    if let Some(root) = imported.links.first()
        && root.name != BASE_FRAME
    {
        transforms.push(edge(stamp, BASE_FRAME, &root.name, none));
    }
    for (parent, link) in links_with_parents(imported) {
        if link.moved_by.is_none() {
            transforms.push(edge(
                stamp,
                &parent.name,
                &link.name,
                link_transform(link, 0.0),
            ));
        }
    }
    TfMessage { transforms }
}

/// The recording of a walk as the bytes of an MCAP file; the error says why there is none.
pub fn walk_mcap(recording: &WalkRecording<'_>) -> Result<(Vec<u8>, u64), String> {
    let records = recording.records;
    let (Some(first), Some(last)) = (records.first(), records.last()) else {
        return Err("the walk has no records to write".to_owned());
    };
    if let Some(pair) = records.windows(2).find(|pair| pair[1].t_s < pair[0].t_s) {
        return Err(format!(
            "the records go back in time, from {} s to {} s",
            pair[0].t_s, pair[1].t_s
        ));
    }
    let (start, end) = (stamp(first.t_s)?, stamp(last.t_s)?);
    let robot = recording.robot;
    let frame = recording.map.map_or(Frame::IDENTITY, GridMap::frame);
    let writer = mcap::WriteOptions::new()
        .profile("ros2")
        .library(format!("diaco {}", env!("CARGO_PKG_VERSION")))
        .compression(Some(mcap::Compression::Zstd))
        // Single-threaded zstd: its bytes do not depend on the machine's cores.
        .compression_threads(0)
        .create(Cursor::new(Vec::new()))
        .map_err(|e| e.to_string())?;
    let mut out = Recorder {
        writer,
        buffer: Vec::new(),
        messages: 0,
    };
    let mut description =
        out.channel::<StringMessage>("/robot_description", Durability::TransientLocal, 1)?;
    let mut tf_static = out.channel::<TfMessage>("/tf_static", Durability::TransientLocal, 1)?;
    let mut tf = out.channel::<TfMessage>("/tf", Durability::Volatile, 100)?;
    let mut joint_states = out.channel::<JointState>("/joint_states", Durability::Volatile, 10)?;
    let mut contacts =
        out.channel::<UInt8MultiArray>("/foot_contacts", Durability::Volatile, 10)?;
    let mut com_track = out.channel::<msg::Path>("/com_track", Durability::Volatile, 1)?;
    let description_text = StringMessage {
        data: to_urdf(robot),
    };
    out.write(&mut description, start, &description_text)?;
    out.write(&mut tf_static, start, &static_transforms(robot, start))?;
    if let Some(map) = recording.map {
        let mut grid = out.channel::<OccupancyGrid>("/map", Durability::TransientLocal, 1)?;
        out.write(&mut grid, start, &occupancy_grid(map, start))?;
    }
    if !recording.route.is_empty() {
        let route: Vec<Waypoint> = match recording.map {
            Some(map) => recording
                .route
                .iter()
                .map(|w| w.in_map_frame(map))
                .collect(),
            None => recording.route.to_vec(),
        };
        let mut plan = out.channel::<msg::Path>("/plan", Durability::Volatile, 1)?;
        out.write(&mut plan, start, &waypoint_path(&route, start))?;
    }
    let mut moving = moving_transforms(robot);
    let mut joints = JointState {
        header: header(start, ""),
        name: Leg::ALL
            .iter()
            .flat_map(|&leg| Joint::ALL.map(|joint| robot.joint_name(leg, joint)))
            .collect(),
        ..JointState::default()
    };
    let mut feet = UInt8MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: "leg (RF, RH, LH, LF)".to_owned(),
                size: 4,
                stride: 4,
            }],
            data_offset: 0,
        },
        data: vec![0; 4],
    };
    let mut track = msg::Path {
        header: header(end, MAP_FRAME),
        poses: Vec::with_capacity(records.len()),
    };
    for grid_record in records {
        let record = record_in(&frame, grid_record);
        let at = stamp(record.t_s)?;
        fill_transforms(&mut moving, robot, &record, at);
        out.write(&mut tf, at, &moving)?;
        joints.header.stamp = at;
        joints.position.clear();
        joints.velocity.clear();
        joints.effort.clear();
        for leg in Leg::ALL {
            let i = leg.index();
            joints
                .position
                .extend(Joint::ALL.map(|joint| record.measured[i].get(joint)));
            joints.velocity.extend(record.joint_velocity_rad_per_s[i]);
            joints.effort.extend(record.joint_effort_n_m[i]);
        }
        out.write(&mut joint_states, at, &joints)?;
        feet.data
            .copy_from_slice(&record.foot_contact.map(u8::from));
        out.write(&mut contacts, at, &feet)?;
        track.poses.push(pose_stamped(
            at,
            record.com_m,
            Quaternion::from_yaw(record.yaw_rad),
        ));
    }
    out.write(&mut com_track, end, &track)?;
    let messages = out.messages;
    out.writer.finish().map_err(|e| e.to_string())?;
    Ok((out.writer.into_inner().into_inner(), messages))
}

/// Writes the recording of a walk to `out` as MCAP, atomically.
pub fn write_walk_mcap(
    out: &Path,
    recording: &WalkRecording<'_>,
) -> Result<RecordingSize, FileError> {
    let (bytes, messages) = walk_mcap(recording).map_err(|e| FileError::whole(out, e))?;
    fsutil::write_atomic(out, &bytes).map_err(|e| FileError::io(out, &e))?;
    Ok(RecordingSize {
        messages,
        bytes: bytes.len() as u64,
    })
}
