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

use super::table;
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::map::frame::Frame;
use crate::robot::{Joint, JointAngles, Leg, Robot};
use crate::sim::{Record, SimConfig, Summary};
use crate::walk::WalkProvenance;

/// The CSV header line (without the newline).
pub fn csv_header() -> String {
    csv_header_with(|leg, joint| format!("{leg}_{joint}"))
}

/// The CSV header line with the joint columns named after `robot`'s joints
/// ([`Robot::joint_name`]: a URDF's own names, `FL_calf_joint_target_rad`); our own robot's is
/// [`csv_header`].
pub fn csv_header_for(robot: &Robot) -> String {
    csv_header_with(|leg, joint| robot.joint_name(leg, joint))
}

/// The header with the joint columns called `<joint_name>_<kind>`.
fn csv_header_with(joint_name: impl Fn(Leg, Joint) -> String) -> String {
    let mut columns: Vec<String> = [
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
    ]
    .map(str::to_owned)
    .to_vec();
    columns.extend(Leg::ALL.map(|leg| format!("{leg}_contact")));
    for kind in [
        "target_rad",
        "measured_rad",
        "velocity_rad_per_s",
        "effort_n_m",
    ] {
        for leg in Leg::ALL {
            columns.extend(Joint::ALL.map(|joint| format!("{}_{kind}", joint_name(leg, joint))));
        }
    }
    columns.extend(["obstacle_contacts", "path_deviation_m"].map(str::to_owned));
    columns.join(",")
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
    table::csv_text(&csv_header(), |rows| {
        for record in records {
            let r = &record_in(frame, record);
            let head = [
                r.t_s,
                r.body_m[0],
                r.body_m[1],
                r.body_m[2],
                r.roll_rad,
                r.pitch_rad,
                r.yaw_rad,
                r.yaw_rate_rad_per_s,
                r.com_m[0],
                r.com_m[1],
                r.com_m[2],
            ];
            let contacts = r.foot_contact.map(|c| if c { 1.0 } else { 0.0 });
            let joints = r
                .target
                .iter()
                .chain(r.measured.iter())
                .flat_map(|q| Joint::ALL.map(|joint| q.get(joint)))
                .chain(r.joint_velocity_rad_per_s.iter().flatten().copied())
                .chain(r.joint_effort_n_m.iter().flatten().copied());
            let tail = [f64::from(r.obstacle_contacts), r.path_deviation_m];
            for value in head.into_iter().chain(contacts).chain(joints).chain(tail) {
                rows.field(value)?;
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
    let text = table::renamed_header(
        sim_csv(records, frame),
        &csv_header(),
        &csv_header_for(robot),
    );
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
/// in `frame`, into the grid frame: the header must be the one this build writes; a bad line
/// is reported with its number.
pub fn read_sim_csv(path: &Path, frame: &Frame) -> Result<Vec<Record>, FileError> {
    let bytes = fsutil::read_bounded(path).map_err(|e| FileError::io(path, &e))?;
    let text = std::str::from_utf8(&bytes).map_err(|_| FileError::whole(path, "not UTF-8 text"))?;
    parse_sim_csv(text, frame).map_err(|e| FileError::parse(path, e))
}

/// Parses the records of a simulation CSV written in `frame`, into the grid frame.
pub fn parse_sim_csv(text: &str, frame: &Frame) -> Result<Vec<Record>, ParseError> {
    let back = frame.inverse();
    let mut records = Vec::new();
    table::for_each_row(text, &csv_header(), "a simulation CSV", |_, v| {
        let joints = |first: usize| -> [JointAngles; 4] {
            std::array::from_fn(|leg| {
                let at = first + 3 * leg;
                JointAngles {
                    hip_swing_rad: v[at],
                    hip_pitch_rad: v[at + 1],
                    knee_rad: v[at + 2],
                }
            })
        };
        let mut foot_contact = [false; 4];
        for (leg, contact) in Leg::ALL.iter().zip(&mut foot_contact) {
            *contact = table::flag(&format!("{leg}_contact"), v[11 + leg.index()])?;
        }
        let per_joint = |first: usize| -> [[f64; 3]; 4] {
            std::array::from_fn(|leg| std::array::from_fn(|j| v[first + 3 * leg + j]))
        };
        let obstacles = v[63];
        if obstacles < 0.0 || obstacles.fract() != 0.0 || obstacles > f64::from(u32::MAX) {
            return Err(format!("obstacle_contacts: {obstacles} is not a count"));
        }
        let record = Record {
            t_s: v[0],
            body_m: [v[1], v[2], v[3]],
            roll_rad: v[4],
            pitch_rad: v[5],
            yaw_rad: v[6],
            yaw_rate_rad_per_s: v[7],
            com_m: [v[8], v[9], v[10]],
            foot_contact,
            target: joints(15),
            measured: joints(27),
            joint_velocity_rad_per_s: per_joint(39),
            joint_effort_n_m: per_joint(51),
            obstacle_contacts: obstacles as u32,
            path_deviation_m: v[64],
        };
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
