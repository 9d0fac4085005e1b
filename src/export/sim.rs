//! Simulation export (SPEC §8): the recorded channels as CSV and the summary as JSON;
//! [`read_sim_csv`] reads the CSV back (the app plays a `diaco simulate --out` log back).
//!
//! CSV columns: `t_s, body_x_m, body_y_m, body_z_m, roll_rad, pitch_rad, yaw_rad,
//! yaw_rate_rad_per_s, com_x_m, com_y_m, com_z_m`, then `<LEG>_contact` (0/1), the twelve
//! `<LEG>_<joint>_target_rad`, the twelve `<LEG>_<joint>_measured_rad`, the twelve
//! `<LEG>_<joint>_velocity_rad_per_s`, the twelve `<LEG>_<joint>_effort_n_m`,
//! `obstacle_contacts` and `path_deviation_m`; legs in the order RF, RH, LH, LF. Positions and headings are in the
//! map's frame (a ROS map's origin applied; the same as the grid frame on a map without one).
//! Numbers are written in their shortest exact form, so equal runs give byte-identical files.

use std::path::Path;

use serde_json::json;

use super::table::{self, our_joint_name};
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::map::frame::Frame;
use crate::robot::{Joint, Leg, Robot};
use crate::sim::{Record, SimConfig, Summary};
use crate::walk::WalkProvenance;

/// What a joint column of the CSV holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JointValue {
    /// The motor's target angle.
    Target,
    /// The measured angle.
    Measured,
    /// The measured speed.
    Velocity,
    /// The motor's torque.
    Effort,
}

impl JointValue {
    /// In the order of the file.
    const ALL: [JointValue; 4] = [
        JointValue::Target,
        JointValue::Measured,
        JointValue::Velocity,
        JointValue::Effort,
    ];

    /// The column name's ending after the joint's name.
    const fn suffix(self) -> &'static str {
        match self {
            JointValue::Target => "target_rad",
            JointValue::Measured => "measured_rad",
            JointValue::Velocity => "velocity_rad_per_s",
            JointValue::Effort => "effort_n_m",
        }
    }
}

/// One column of the CSV: what it holds. [`COLUMNS`] lists them in the file's order, and the
/// writer and the reader both go through it — the reader finds each by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    /// One of the record's numbers before the contacts, named as it is written.
    Scalar(&'static str),
    /// Whether a foot touches the ground (0/1).
    Contact(Leg),
    /// A joint's angle, speed or torque.
    Joint(JointValue, Leg, Joint),
    /// How many robot–obstacle contacts there were.
    ObstacleContacts,
    /// The body's distance from the planned path.
    PathDeviation,
}

/// The numbers before the contacts, in the file's order.
const SCALARS: [&str; 11] = [
    "t_s",
    "body_x_m",
    "body_y_m",
    "body_z_m",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "yaw_rate_rad_per_s",
    "com_x_m",
    "com_y_m",
    "com_z_m",
];

/// How many columns the CSV has.
const COLUMN_COUNT: usize = SCALARS.len() + 4 + 4 * 12 + 2;

/// Every column of the CSV in the file's order: the scalars, the contacts (legs RF, RH, LH,
/// LF), the joints' targets, angles, speeds and torques (each leg's three joints), the
/// obstacle contacts and the path deviation.
const COLUMNS: [Column; COLUMN_COUNT] = {
    let mut columns = [Column::ObstacleContacts; COLUMN_COUNT];
    let mut at = 0;
    while at < SCALARS.len() {
        columns[at] = Column::Scalar(SCALARS[at]);
        at += 1;
    }
    let mut leg = 0;
    while leg < 4 {
        columns[at] = Column::Contact(Leg::ALL[leg]);
        at += 1;
        leg += 1;
    }
    let mut value = 0;
    while value < 4 {
        let mut leg = 0;
        while leg < 4 {
            let mut joint = 0;
            while joint < 3 {
                columns[at] =
                    Column::Joint(JointValue::ALL[value], Leg::ALL[leg], Joint::ALL[joint]);
                at += 1;
                joint += 1;
            }
            leg += 1;
        }
        value += 1;
    }
    columns[at] = Column::ObstacleContacts;
    columns[at + 1] = Column::PathDeviation;
    columns
};

impl Column {
    /// The column's name, a joint's column starting with `joint_name(leg, joint)`.
    fn name(self, joint_name: &dyn Fn(Leg, Joint) -> String) -> String {
        match self {
            Column::Scalar(name) => name.to_owned(),
            Column::Contact(leg) => format!("{leg}_contact"),
            Column::Joint(value, leg, joint) => {
                format!("{}_{}", joint_name(leg, joint), value.suffix())
            }
            Column::ObstacleContacts => "obstacle_contacts".to_owned(),
            Column::PathDeviation => "path_deviation_m".to_owned(),
        }
    }

    /// A scalar's place in the record.
    fn scalar_mut<'r>(name: &str, r: &'r mut Record) -> Option<&'r mut f64> {
        Some(match name {
            "t_s" => &mut r.t_s,
            "body_x_m" => &mut r.body_m[0],
            "body_y_m" => &mut r.body_m[1],
            "body_z_m" => &mut r.body_m[2],
            "roll_rad" => &mut r.roll_rad,
            "pitch_rad" => &mut r.pitch_rad,
            "yaw_rad" => &mut r.yaw_rad,
            "yaw_rate_rad_per_s" => &mut r.yaw_rate_rad_per_s,
            "com_x_m" => &mut r.com_m[0],
            "com_y_m" => &mut r.com_m[1],
            "com_z_m" => &mut r.com_m[2],
            _ => return None,
        })
    }

    /// A joint number's place in the record.
    fn joint_mut(value: JointValue, leg: Leg, joint: Joint, r: &mut Record) -> &mut f64 {
        let (i, j) = (leg.index(), joint.index());
        match value {
            JointValue::Target => r.target[i].get_mut(joint),
            JointValue::Measured => r.measured[i].get_mut(joint),
            JointValue::Velocity => &mut r.joint_velocity_rad_per_s[i][j],
            JointValue::Effort => &mut r.joint_effort_n_m[i][j],
        }
    }

    /// The column's number in `r`.
    fn get(self, r: &Record) -> f64 {
        let (i, j) = match self {
            Column::Joint(_, leg, joint) => (leg.index(), joint.index()),
            _ => (0, 0),
        };
        match self {
            Column::Scalar(name) => match name {
                "t_s" => r.t_s,
                "body_x_m" => r.body_m[0],
                "body_y_m" => r.body_m[1],
                "body_z_m" => r.body_m[2],
                "roll_rad" => r.roll_rad,
                "pitch_rad" => r.pitch_rad,
                "yaw_rad" => r.yaw_rad,
                "yaw_rate_rad_per_s" => r.yaw_rate_rad_per_s,
                "com_x_m" => r.com_m[0],
                "com_y_m" => r.com_m[1],
                "com_z_m" => r.com_m[2],
                _ => f64::NAN,
            },
            Column::Contact(leg) => f64::from(u8::from(r.foot_contact[leg.index()])),
            Column::Joint(JointValue::Target, _, joint) => r.target[i].get(joint),
            Column::Joint(JointValue::Measured, _, joint) => r.measured[i].get(joint),
            Column::Joint(JointValue::Velocity, ..) => r.joint_velocity_rad_per_s[i][j],
            Column::Joint(JointValue::Effort, ..) => r.joint_effort_n_m[i][j],
            Column::ObstacleContacts => f64::from(r.obstacle_contacts),
            Column::PathDeviation => r.path_deviation_m,
        }
    }

    /// Sets the column's number `value` (read from the file) in `record`.
    fn set(self, record: &mut Record, value: f64) -> Result<(), String> {
        match self {
            Column::Scalar(name) => {
                if let Some(slot) = Self::scalar_mut(name, record) {
                    *slot = value;
                }
            }
            Column::Contact(leg) => {
                record.foot_contact[leg.index()] = table::flag(&format!("{leg}_contact"), value)?;
            }
            Column::Joint(kind, leg, joint) => *Self::joint_mut(kind, leg, joint, record) = value,
            Column::ObstacleContacts => {
                if value < 0.0 || value.fract() != 0.0 || value > f64::from(u32::MAX) {
                    return Err(format!("obstacle_contacts: {value} is not a count"));
                }
                record.obstacle_contacts = value as u32;
            }
            Column::PathDeviation => record.path_deviation_m = value,
        }
        Ok(())
    }
}

/// The column names with the joints called `joint_name(leg, joint)`.
fn column_names(joint_name: &dyn Fn(Leg, Joint) -> String) -> Vec<String> {
    COLUMNS
        .iter()
        .map(|column| column.name(joint_name))
        .collect()
}

/// The CSV header line (without the newline).
pub fn csv_header() -> String {
    column_names(&our_joint_name).join(",")
}

/// The CSV header line with the joint columns named after `robot`'s joints
/// ([`Robot::joint_name`]: a URDF's own names, `FL_calf_joint_target_rad`); our own robot's is
/// [`csv_header`].
pub fn csv_header_for(robot: &Robot) -> String {
    column_names(&|leg, joint| robot.joint_name(leg, joint)).join(",")
}

/// A record moved into `frame`: the body's and the CoM's position and the heading.
pub fn record_in(frame: &Frame, record: &Record) -> Record {
    if frame.is_identity() {
        return *record;
    }
    let moved = |[x, y, z]: [f64; 3]| {
        let [x, y] = frame.point([x, y]);
        [x, y, z]
    };
    Record {
        body_m: moved(record.body_m),
        com_m: moved(record.com_m),
        yaw_rad: frame.yaw(record.yaw_rad),
        ..*record
    }
}

/// The records (grid frame) as CSV text in the map's `frame`, one line per record after the
/// header.
pub fn sim_csv(records: &[Record], frame: &Frame) -> String {
    sim_csv_with(records, frame, &csv_header())
}

/// [`sim_csv`] under the header `header` (its joint columns named for a robot).
fn sim_csv_with(records: &[Record], frame: &Frame, header: &str) -> String {
    table::csv_text(header, |rows| {
        for record in records {
            let r = &record_in(frame, record);
            for column in COLUMNS {
                rows.field(column.get(r))?;
            }
            rows.end_row()?;
        }
        Ok(())
    })
}

/// Writes the records as CSV in the map's `frame` to `out`, atomically.
pub fn write_sim_csv(out: &Path, records: &[Record], frame: &Frame) -> Result<(), FileError> {
    fsutil::write_atomic(out, sim_csv(records, frame).as_bytes())
        .map_err(|e| FileError::io(out, &e))
}

/// Writes the records of a run of `robot` like [`write_sim_csv`], the joint columns named
/// after the robot's joints ([`csv_header_for`]; the same file for our own robot).
pub fn write_sim_csv_for(
    out: &Path,
    records: &[Record],
    frame: &Frame,
    robot: &Robot,
) -> Result<(), FileError> {
    let text = sim_csv_with(records, frame, &csv_header_for(robot));
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// The summary as JSON (`format: "diaco-sim"`, version 1) with the settings and where the plan
/// came from (`source`).
pub fn summary_json(
    summary: &Summary,
    config: &SimConfig,
    source: &WalkProvenance,
    frame: &Frame,
) -> serde_json::Value {
    let mut value = json!({
        "format": "diaco-sim",
        "version": 1,
        "source": source,
        "settings": config,
    });
    if !frame.is_identity()
        && let Some(object) = value.as_object_mut()
    {
        object.insert("frame".to_owned(), json!({ "origin_m": frame.origin() }));
    }
    let mut shown = summary.clone();
    let end = &mut shown.final_pose;
    [end.x_m, end.y_m] = frame.point([end.x_m, end.y_m]);
    end.yaw_deg = frame.yaw(end.yaw_deg.to_radians()).to_degrees();
    if let (Some(object), Ok(serde_json::Value::Object(fields))) =
        (value.as_object_mut(), serde_json::to_value(&shown))
    {
        object.extend(fields);
    }
    value
}

/// Writes the summary JSON to `out`, atomically.
pub fn write_sim_json(
    out: &Path,
    summary: &Summary,
    config: &SimConfig,
    source: &WalkProvenance,
    frame: &Frame,
) -> Result<(), FileError> {
    let text = serde_json::to_string_pretty(&summary_json(summary, config, source, frame))
        .map_err(|e| FileError::whole(out, e.to_string()))?;
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// Reads the records back from a CSV written by [`write_sim_csv`] (or `diaco simulate --out`)
/// in `frame`, into the grid frame: the columns are found by name, the joints' as `robot`
/// names them (our own robot's `RF_knee_target_rad`, a Go1's `FR_calf_joint_target_rad`); a
/// bad line is reported with its number.
pub fn read_sim_csv(path: &Path, frame: &Frame, robot: &Robot) -> Result<Vec<Record>, FileError> {
    let bytes = fsutil::read_bounded(path).map_err(|e| FileError::io(path, &e))?;
    let text = std::str::from_utf8(&bytes).map_err(|_| FileError::whole(path, "not UTF-8 text"))?;
    parse_sim_csv_for(text, frame, robot).map_err(|e| FileError::parse(path, e))
}

/// Parses the records of a simulation CSV of our own robot written in `frame`, into the grid
/// frame.
pub fn parse_sim_csv(text: &str, frame: &Frame) -> Result<Vec<Record>, ParseError> {
    parse_records(text, frame, &our_joint_name)
}

/// Parses the records of a simulation CSV of `robot` (its joint names) written in `frame`.
pub fn parse_sim_csv_for(
    text: &str,
    frame: &Frame,
    robot: &Robot,
) -> Result<Vec<Record>, ParseError> {
    parse_records(text, frame, &|leg, joint| robot.joint_name(leg, joint))
}

/// The records of `text`, its joint columns named by `joint_name`.
fn parse_records(
    text: &str,
    frame: &Frame,
    joint_name: &dyn Fn(Leg, Joint) -> String,
) -> Result<Vec<Record>, ParseError> {
    let back = frame.inverse();
    let mut records = Vec::new();
    let names = column_names(joint_name);
    table::for_each_named_row(text, &names, "a simulation CSV", |_, values| {
        let mut record = Record::default();
        for (column, &value) in COLUMNS.iter().zip(values) {
            column.set(&mut record, value)?;
        }
        records.push(if frame.is_identity() {
            record
        } else {
            record_in(&back, &record)
        });
        Ok(())
    })?;
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::JointAngles;

    fn record(t_s: f64) -> Record {
        let q = |k: f64| JointAngles {
            hip_swing_rad: 0.1 * k,
            hip_pitch_rad: 0.7 + k / 3.0,
            knee_rad: -1.5 - k / 7.0,
        };
        Record {
            t_s,
            body_m: [1.0 / 3.0, -2.5, 0.45],
            roll_rad: 0.01,
            pitch_rad: -0.02,
            yaw_rad: 1.234_567_890_123,
            yaw_rate_rad_per_s: -0.5,
            com_m: [0.3, 0.2, 0.4],
            foot_contact: [true, false, true, false],
            target: [q(1.0), q(2.0), q(3.0), q(4.0)],
            measured: [q(5.0), q(6.0), q(7.0), q(8.0)],
            joint_velocity_rad_per_s: std::array::from_fn(|leg| {
                std::array::from_fn(|j| (leg * 3 + j) as f64 / 9.0 - 0.5)
            }),
            joint_effort_n_m: std::array::from_fn(|leg| {
                std::array::from_fn(|j| 12.5 - (leg * 3 + j) as f64 * 1.75)
            }),
            obstacle_contacts: 2,
            path_deviation_m: 0.0125,
        }
    }

    #[test]
    fn csv_round_trips_bit_for_bit() {
        let records = vec![record(0.0), record(1.0 / 60.0)];
        let back = parse_sim_csv(&sim_csv(&records, &Frame::IDENTITY), &Frame::IDENTITY).unwrap();
        let frame = Frame::of_origin([-7.14, -7.83, 0.5], None);
        let moved = parse_sim_csv(&sim_csv(&records, &frame), &frame).unwrap();
        assert!((moved[0].body_m[0] - records[0].body_m[0]).abs() < 1e-12);
        assert!((moved[0].yaw_rad - records[0].yaw_rad).abs() < 1e-12);
        assert_eq!(back, records);
        assert_eq!(csv_header().split(',').count(), 65);
    }

    #[test]
    fn columns_are_read_by_name_with_a_urdf_robots_joint_names_in_any_order() {
        let records = vec![record(0.0), record(0.5)];
        let go1 = crate::robot::ShippedRobot::find("go1")
            .unwrap()
            .load()
            .unwrap();
        let text = sim_csv_with(&records, &Frame::IDENTITY, &csv_header_for(&go1));
        assert!(text.starts_with("t_s,") && text.contains(",FL_calf_joint_measured_rad,"));
        assert_eq!(
            parse_sim_csv_for(&text, &Frame::IDENTITY, &go1).unwrap(),
            records
        );
        // Our own robot's names are not the Go1's: the reader names the first it misses.
        let ours = parse_sim_csv(&text, &Frame::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(
            ours.contains("unknown column \"FR_hip_joint_target_rad\""),
            "{ours}"
        );
        // Columns another tool reordered (time first) read the same.
        let table: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        let reordered: String = table
            .iter()
            .map(|row| {
                let mut row = row.clone();
                row[1..].reverse();
                row.join(",") + "\n"
            })
            .collect();
        assert_eq!(
            parse_sim_csv_for(&reordered, &Frame::IDENTITY, &go1).unwrap(),
            records
        );
        // A missing or doubled column is named.
        let missing = text.replacen(",path_deviation_m", ",path_error_m", 1);
        assert!(
            parse_sim_csv_for(&missing, &Frame::IDENTITY, &go1)
                .unwrap_err()
                .to_string()
                .contains("path_error_m")
        );
        let twice = text.replacen(",com_z_m,", ",com_y_m,", 1);
        assert!(
            parse_sim_csv_for(&twice, &Frame::IDENTITY, &go1)
                .unwrap_err()
                .to_string()
                .contains("\"com_y_m\" twice")
        );
    }

    #[test]
    fn bad_csv_names_the_line() {
        let text = sim_csv(&[record(0.0)], &Frame::IDENTITY);
        let broken = text.replacen(",0.45,", ",x,", 1);
        assert_eq!(
            parse_sim_csv(&broken, &Frame::IDENTITY).unwrap_err().line,
            Some(2)
        );
        let contact = text.replacen(",1,0,1,0,", ",1,0,2,0,", 1);
        assert_eq!(
            parse_sim_csv(&contact, &Frame::IDENTITY).unwrap_err().line,
            Some(2)
        );
        assert!(parse_sim_csv(&format!("{}\n1,2,3\n", csv_header()), &Frame::IDENTITY).is_err());
        assert!(parse_sim_csv("t,x\n1,2\n", &Frame::IDENTITY).is_err());
    }
}
