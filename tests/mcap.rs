//! The walk's MCAP recording read back with the crates that wrote it (`mcap`, `cdr-encoding`):
//! every channel with its schema, encoding and QoS, each topic's message count, the first and
//! last message of each decoded and compared with the simulation's records in the map's frame,
//! the same bytes for the same walk, and a broken file refused with an error, never a panic.
//! Also `diaco simulate --mcap` and `diaco plan --out path.yaml` on the command line.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "a test fails loudly on a broken fixture"
)]

use std::collections::BTreeMap;
use std::process::Command;

use diaco::export::recording::{WalkRecording, walk_mcap};
use diaco::export::ros2::cdr::decode;
use diaco::export::ros2::msg::{
    self, JointState, OccupancyGrid, RosMessage, StringMessage, TfMessage, UInt8MultiArray,
    definition,
};
use diaco::export::sim::record_in;
use diaco::gait::preset::Preset;
use diaco::gait::{GaitPlan, plan_along_path};
use diaco::map::{Cell, GridMap, MoveRule};
use diaco::plan::astar::astar;
use diaco::robot::Robot;
use diaco::sim::{Record, SimConfig, simulate};
use glam::{DQuat, EulerRot};

/// The avoidance map with a ROS origin (moved and turned) and one cell of mud.
fn walked_map() -> GridMap {
    let mut map = diaco::map::default_map().unwrap();
    map.set_origin_m(Some([-3.5, 2.25, 0.5]));
    let mud = (0..map.height())
        .flat_map(|row| (0..map.width()).map(move |col| Cell::new(col, row)))
        .find(|&cell| !map.is_blocked(cell) && cell != map.start() && cell != map.goal())
        .unwrap();
    map.set_cost(mud, 5).unwrap();
    map
}

/// Two seconds of the avoidance gait along the A* path of `map`.
fn short_walk(map: &GridMap) -> (GaitPlan, Vec<Record>) {
    let robot = Robot::builtin().unwrap();
    let cells = astar(map, map.start(), map.goal(), MoveRule::NoCornerCutting)
        .unwrap()
        .cells;
    let plan = plan_along_path(&robot, &Preset::Avoidance.params(), map, &cells).unwrap();
    let config = SimConfig {
        duration_s: 2.0,
        feedback: true,
        ..SimConfig::default()
    };
    let run = simulate(&plan, Some(map), &config, &mut |_| {}).unwrap();
    (plan, run.records)
}

/// Every message of a file by topic, in file order, as (log time, data).
fn messages_by_topic(bytes: &[u8]) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let mut topics: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for message in mcap::MessageStream::new(bytes).unwrap() {
        let message = message.unwrap();
        topics
            .entry(message.channel.topic.clone())
            .or_default()
            .push((message.log_time, message.data.into_owned()));
    }
    topics
}

fn first_and_last<T: serde::de::DeserializeOwned>(messages: &[(u64, Vec<u8>)]) -> (T, T) {
    let first = decode::<T>(&messages[0].1).unwrap();
    let last = decode::<T>(&messages[messages.len() - 1].1).unwrap();
    (first, last)
}

fn ns(t_s: f64) -> u64 {
    (t_s * 1e9).round() as u64
}

#[test]
fn every_channel_and_message_reads_back_as_the_simulation_recorded_it() {
    let map = walked_map();
    let (plan, records) = short_walk(&map);
    let robot = plan.robot();
    let recording = WalkRecording {
        robot,
        map: Some(&map),
        route: plan.route(),
        records: &records,
    };
    let (bytes, messages) = walk_mcap(&recording).unwrap();
    let n = records.len();
    assert!(n > 100, "{n} records");

    // The summary: profile, every channel with its schema, encoding and QoS, the counts.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let expected: [(&str, &str, u64, bool); 9] = [
        ("/robot_description", "std_msgs/msg/String", 1, true),
        ("/tf_static", "tf2_msgs/msg/TFMessage", 1, true),
        ("/map", "nav_msgs/msg/OccupancyGrid", 1, true),
        ("/plan", "nav_msgs/msg/Path", 1, false),
        ("/tf", "tf2_msgs/msg/TFMessage", n as u64, false),
        (
            "/joint_states",
            "sensor_msgs/msg/JointState",
            n as u64,
            false,
        ),
        (
            "/foot_contacts",
            "std_msgs/msg/UInt8MultiArray",
            n as u64,
            false,
        ),
        ("/com_track", "nav_msgs/msg/Path", 1, false),
        ("", "", 0, false),
    ];
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.message_count, messages);
    assert_eq!(stats.channel_count as usize, expected.len() - 1);
    assert_eq!(stats.message_start_time, ns(records[0].t_s));
    assert_eq!(stats.message_end_time, ns(records[n - 1].t_s));
    for (topic, schema_name, count, latched) in expected.into_iter().filter(|e| !e.0.is_empty()) {
        let channel = summary
            .channels
            .values()
            .find(|c| c.topic == topic)
            .unwrap_or_else(|| panic!("no channel {topic}"));
        assert_eq!(channel.message_encoding, "cdr", "{topic}");
        let schema = channel.schema.as_ref().unwrap();
        assert_eq!(schema.name, schema_name, "{topic}");
        assert_eq!(schema.encoding, "ros2msg", "{topic}");
        assert!(!schema.data.is_empty());
        assert_eq!(stats.channel_message_counts[&channel.id], count, "{topic}");
        let qos = &channel.metadata["offered_qos_profiles"];
        let qos: serde_yaml_ng::Value = serde_yaml_ng::from_str(qos).unwrap();
        assert_eq!(qos[0]["reliability"].as_u64(), Some(1), "{topic}");
        let durability = if latched { 1 } else { 2 };
        assert_eq!(qos[0]["durability"].as_u64(), Some(durability), "{topic}");
    }
    let schema_of = |name: &str| {
        summary
            .schemas
            .values()
            .find(|s| s.name == name)
            .map(|s| String::from_utf8(s.data.to_vec()).unwrap())
            .unwrap()
    };
    assert_eq!(schema_of(JointState::NAME), definition::<JointState>());
    assert!(schema_of(TfMessage::NAME).contains("\nMSG: geometry_msgs/TransformStamped\n"));
    assert_eq!(summary.schemas.len(), 6, "one schema per type");
    assert!(!summary.chunk_indexes.is_empty());
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|chunk| chunk.compression == "zstd")
    );

    let topics = messages_by_topic(&bytes);
    let frame = map.frame();
    let moved: Vec<Record> = records.iter().map(|r| record_in(&frame, r)).collect();
    let (first, last) = (&moved[0], &moved[n - 1]);
    // Written in time order.
    for messages in topics.values() {
        assert!(messages.windows(2).all(|pair| pair[0].0 <= pair[1].0));
    }

    // /joint_states: names, the measured angles, speeds and torques, bit for bit.
    let joints = &topics["/joint_states"];
    assert_eq!(joints[0].0, ns(first.t_s));
    assert_eq!(joints[n - 1].0, ns(last.t_s));
    let (a, b): (JointState, JointState) = first_and_last(joints);
    assert_eq!(a.name[0], "RF_hip_swing");
    assert_eq!(a.name[11], "LF_knee");
    for (message, record) in [(&a, first), (&b, last)] {
        assert_eq!(message.header.stamp.to_ns(), ns(record.t_s));
        let positions: Vec<f64> = record
            .measured
            .iter()
            .flat_map(|q| [q.hip_swing_rad, q.hip_pitch_rad, q.knee_rad])
            .collect();
        assert_eq!(message.position, positions);
        let velocities: Vec<f64> = record.joint_velocity_rad_per_s.concat();
        assert_eq!(message.velocity, velocities);
        assert_eq!(message.effort, record.joint_effort_n_m.concat());
    }
    assert!(b.effort.iter().any(|&e| e != 0.0), "the motors push");
    assert!(b.velocity.iter().any(|&v| v != 0.0), "the joints move");

    // /tf: the body in the map frame, then each joint of each leg.
    let (a, b): (TfMessage, TfMessage) = first_and_last(&topics["/tf"]);
    for (message, record) in [(&a, first), (&b, last)] {
        assert_eq!(message.transforms.len(), 13);
        let base = &message.transforms[0];
        assert_eq!(base.header.frame_id, "odom");
        assert_eq!(base.child_frame_id, "base_link");
        let t = base.transform.translation;
        assert_eq!([t.x, t.y, t.z], record.body_m);
        let q = base.transform.rotation;
        let body = DQuat::from_euler(
            EulerRot::ZYX,
            record.yaw_rad,
            record.pitch_rad,
            record.roll_rad,
        );
        assert!(DQuat::from_xyzw(q.x, q.y, q.z, q.w).abs_diff_eq(body, 1e-12));
        let knee = &message.transforms[3];
        assert_eq!(
            (knee.header.frame_id.as_str(), knee.child_frame_id.as_str()),
            ("RF_thigh", "RF_shank")
        );
        assert_eq!(knee.transform.translation.z, -robot.thigh.length_m);
        let angle = record.measured[0].knee_rad;
        let q = knee.transform.rotation;
        assert!(
            DQuat::from_xyzw(q.x, q.y, q.z, q.w).abs_diff_eq(DQuat::from_rotation_y(angle), 1e-12)
        );
        let swing = &message.transforms[10];
        assert_eq!(swing.header.frame_id, "body");
        assert_eq!(swing.child_frame_id, "LF_hip");
        assert_eq!(swing.header.stamp.to_ns(), ns(record.t_s));
    }
    // The first record sits where the walk starts: in the map frame, the grid's start turned by
    // the origin's yaw and moved by its offset.
    let grid_start = records[0].body_m;
    let [x, y] = frame.point([grid_start[0], grid_start[1]]);
    assert_eq!([x, y], [first.body_m[0], first.body_m[1]]);

    // /tf_static: map → odom, base_link → body, four shank → foot.
    let tf_static = decode::<TfMessage>(&topics["/tf_static"][0].1).unwrap();
    let edges: Vec<(&str, &str)> = tf_static
        .transforms
        .iter()
        .map(|t| (t.header.frame_id.as_str(), t.child_frame_id.as_str()))
        .collect();
    assert_eq!(
        edges,
        [
            ("map", "odom"),
            ("base_link", "body"),
            ("RF_shank", "RF_foot"),
            ("RH_shank", "RH_foot"),
            ("LH_shank", "LH_foot"),
            ("LF_shank", "LF_foot"),
        ]
    );

    // /robot_description: the URDF, whose every link has a frame.
    let urdf = decode::<StringMessage>(&topics["/robot_description"][0].1).unwrap();
    assert_eq!(urdf.data, diaco::robot::urdf::to_urdf(robot));
    let framed: Vec<String> = a
        .transforms
        .iter()
        .chain(&tf_static.transforms)
        .map(|t| t.child_frame_id.clone())
        .collect();
    for link in urdf.data.split("<link name=\"").skip(1) {
        let name = link.split('"').next().unwrap();
        assert!(framed.iter().any(|f| f == name), "link {name} has no frame");
    }

    // /map: map_server's grid, rows from the bottom, the mud as an occupancy read back as 5.
    let grid = decode::<OccupancyGrid>(&topics["/map"][0].1).unwrap();
    assert_eq!(grid.header.frame_id, "map");
    assert_eq!(
        (grid.info.width as usize, grid.info.height as usize),
        (map.width(), map.height())
    );
    assert_eq!(grid.info.resolution, map.cell_size_m() as f32);
    assert_eq!(
        [grid.info.origin.position.x, grid.info.origin.position.y],
        [-3.5, 2.25]
    );
    assert!((grid.info.origin.orientation.z - 0.25f64.sin()).abs() < 1e-15);
    for row in 0..map.height() {
        for col in 0..map.width() {
            let cell = Cell::new(col, row);
            let value = grid.data[(map.height() - 1 - row) * map.width() + col];
            let expected = match (map.is_blocked(cell), map.cost(cell)) {
                (true, _) => 100,
                (false, 1) => 0,
                (false, cost) => {
                    assert_eq!(diaco::map::formats::ros::scale_cost(value), cost);
                    value
                }
            };
            assert_eq!(value, expected, "{cell:?}");
        }
    }
    assert!(grid.data.iter().any(|&v| (1..=99).contains(&v)));

    // /plan: the route walked, in the map frame, headings as quaternions.
    let planned = decode::<msg::Path>(&topics["/plan"][0].1).unwrap();
    assert_eq!(planned.poses.len(), plan.route().len());
    for (pose, waypoint) in planned.poses.iter().zip(plan.route()) {
        let w = waypoint.in_map_frame(&map);
        assert_eq!([pose.pose.position.x, pose.pose.position.y], [w.x_m, w.y_m]);
        let q = pose.pose.orientation;
        assert!((q.z.atan2(q.w) * 2.0 - w.yaw_rad).abs() < 1e-12);
        assert_eq!(pose.header.frame_id, "map");
    }

    // /foot_contacts and /com_track.
    let (a, b): (UInt8MultiArray, UInt8MultiArray) = first_and_last(&topics["/foot_contacts"]);
    assert_eq!(a.data, first.foot_contact.map(u8::from));
    assert_eq!(b.data, last.foot_contact.map(u8::from));
    assert_eq!(a.layout.dim[0].size, 4);
    let track = decode::<msg::Path>(&topics["/com_track"][0].1).unwrap();
    assert_eq!(topics["/com_track"][0].0, ns(last.t_s));
    assert_eq!(track.poses.len(), n);
    for (pose, record) in [(&track.poses[0], first), (&track.poses[n - 1], last)] {
        let p = pose.pose.position;
        assert_eq!([p.x, p.y, p.z], record.com_m);
        assert_eq!(pose.header.stamp.to_ns(), ns(record.t_s));
    }

    // The same walk, the same bytes.
    assert_eq!(walk_mcap(&recording).unwrap().0, bytes);
}

#[test]
fn a_broken_recording_is_refused_with_an_error() {
    let map = walked_map();
    let (plan, records) = short_walk(&map);
    let recording = WalkRecording {
        robot: plan.robot(),
        map: Some(&map),
        route: plan.route(),
        records: &records[..20],
    };
    let (bytes, _) = walk_mcap(&recording).unwrap();
    let read_all = |bytes: &[u8]| -> Result<usize, mcap::McapError> {
        let mut count = 0;
        for message in mcap::MessageStream::new(bytes)? {
            message?;
            count += 1;
        }
        Ok(count)
    };
    assert!(read_all(&bytes).is_ok());
    // Cut short: no footer, and the stream ends inside a record.
    let cut = &bytes[..bytes.len() / 2];
    assert!(mcap::Summary::read(cut).is_err());
    assert!(read_all(cut).is_err());
    // One byte of the first chunk's compressed data changed: its CRC (or zstd) refuses it.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunk = &summary.chunk_indexes[0];
    let inside = (chunk.chunk_start_offset + chunk.chunk_length - 16) as usize;
    let mut corrupt = bytes.clone();
    corrupt[inside] ^= 0x5a;
    assert!(read_all(&corrupt).is_err());
    // No records, or time running backwards, is said in words.
    let empty = WalkRecording {
        records: &[],
        ..recording
    };
    assert!(walk_mcap(&empty).unwrap_err().contains("no records"));
    let backwards = [records[5], records[4]];
    let backwards = WalkRecording {
        records: &backwards,
        ..recording
    };
    assert!(walk_mcap(&backwards).unwrap_err().contains("back in time"));
}

#[test]
fn simulate_writes_the_recording_and_plan_writes_a_nav2_path() {
    let dir = tempfile::tempdir().unwrap();
    let walk = dir.path().join("walk.mcap");
    let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
        .args([
            "simulate",
            "--preset",
            "avoidance",
            "--set",
            "duration_s=1",
            "--mcap",
        ])
        .arg(&walk)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("wrote "), "{stderr}");
    let bytes = std::fs::read(&walk).unwrap();
    let topics = messages_by_topic(&bytes);
    assert_eq!(topics["/map"].len(), 1);
    assert_eq!(
        topics["/joint_states"].len(),
        61,
        "1 s at 60 Hz and its start"
    );

    let plan_to = |out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_diaco"))
            .args([
                "plan",
                concat!(env!("CARGO_MANIFEST_DIR"), "/maps/liu2017-20x20.json"),
                "--algo",
                "astar",
                "--out",
            ])
            .arg(out)
            .output()
            .unwrap()
    };
    let yaml = dir.path().join("path.yaml");
    assert!(plan_to(&yaml).status.success());
    let text = std::fs::read_to_string(&yaml).unwrap();
    let path: msg::Path = serde_yaml_ng::from_str(&text).unwrap();
    assert_eq!(path.header.frame_id, "map");
    assert!(path.poses.len() > 10);
    let bad = plan_to(&dir.path().join("path.txt"));
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains(".yaml"));
}

#[test]
fn a_urdf_robots_recording_uses_its_own_links_and_joints() {
    let go1 = diaco::robot::ShippedRobot::find("go1")
        .unwrap()
        .load()
        .unwrap();
    let params = Preset::Steering.params().scaled_for(&go1);
    let plan = diaco::gait::preset::steering(&go1, &params, 90f64.to_radians()).unwrap();
    let config = SimConfig {
        duration_s: 3.0,
        ..SimConfig::default()
    };
    let records = simulate(&plan, None, &config, &mut |_| {}).unwrap().records;
    let recording = WalkRecording {
        robot: &go1,
        map: None,
        route: &[],
        records: &records,
    };
    let (bytes, _) = walk_mcap(&recording).unwrap();
    let topics = messages_by_topic(&bytes);
    let imported = go1.imported.as_ref().unwrap();

    // The Go1's own URDF, and its joint names on /joint_states.
    let urdf = decode::<StringMessage>(&topics["/robot_description"][0].1).unwrap();
    assert_eq!(urdf.data, imported.urdf_text);
    let joints = decode::<JointState>(&topics["/joint_states"][0].1).unwrap();
    assert_eq!(
        &joints.name[..3],
        ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"]
    );

    // Every link of the URDF has a frame, under its own name, and composing the tf tree from
    // the root to each link gives the link's pose by the URDF's chain at the measured angles.
    let tf_static = decode::<TfMessage>(&topics["/tf_static"][0].1).unwrap();
    let k = records.len() / 2;
    let moving = decode::<TfMessage>(&topics["/tf"][k].1).unwrap();
    let parent_of: BTreeMap<&str, (&str, glam::DAffine3)> = tf_static
        .transforms
        .iter()
        .chain(&moving.transforms)
        .map(|edge| {
            let (t, q) = (edge.transform.translation, edge.transform.rotation);
            let pose = glam::DAffine3::from_rotation_translation(
                DQuat::from_xyzw(q.x, q.y, q.z, q.w),
                glam::DVec3::new(t.x, t.y, t.z),
            );
            (
                edge.child_frame_id.as_str(),
                (edge.header.frame_id.as_str(), pose),
            )
        })
        .collect();
    let root = &imported.links[0].name;
    assert_eq!(parent_of[root.as_str()].0, "base_link");
    let poses = imported.link_poses(&records[k].measured);
    for (link, expected) in imported.links.iter().zip(&poses) {
        let mut at = link.name.as_str();
        let mut pose = glam::DAffine3::IDENTITY;
        while at != root {
            let (parent, edge) = parent_of
                .get(at)
                .unwrap_or_else(|| panic!("link {at} has no frame"));
            pose = *edge * pose;
            at = parent;
        }
        let error = (pose.translation - expected.translation).length();
        assert!(error < 1e-9, "{}: {error} m off", link.name);
    }
    assert!(parent_of.contains_key("FL_calf") && parent_of.contains_key("FL_foot"));
}
