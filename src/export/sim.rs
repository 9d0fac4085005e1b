//! Simulation export (SPEC §8): the recorded channels as CSV and the summary as JSON.
//!
//! CSV columns: `t_s, body_x_m, body_y_m, body_z_m, roll_rad, pitch_rad, yaw_rad,
//! yaw_rate_rad_per_s, com_x_m, com_y_m, com_z_m`, then `<LEG>_contact` (0/1), the twelve
//! `<LEG>_<joint>_target_rad`, the twelve `<LEG>_<joint>_measured_rad`, `obstacle_contacts`
//! and `path_deviation_m`; legs in the order RF, RH, LH, LF. Numbers are written in their
//! shortest exact form, so equal runs give byte-identical files.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use crate::fsutil;
use crate::map::FileError;
use crate::robot::{Joint, Leg};
use crate::sim::{Record, SimConfig, Summary};

/// The CSV header line (without the newline).
pub fn csv_header() -> String {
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
    for kind in ["target", "measured"] {
        for leg in Leg::ALL {
            columns.extend(Joint::ALL.map(|joint| format!("{leg}_{joint}_{kind}_rad")));
        }
    }
    columns.extend(["obstacle_contacts", "path_deviation_m"].map(str::to_owned));
    columns.join(",")
}

/// The records as CSV text, one line per record after the header.
pub fn sim_csv(records: &[Record]) -> String {
    let mut out = csv_header();
    out.push('\n');
    for r in records {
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
            .flat_map(|q| Joint::ALL.map(|joint| q.get(joint)));
        let tail = [f64::from(r.obstacle_contacts), r.path_deviation_m];
        let values = head.into_iter().chain(contacts).chain(joints).chain(tail);
        for (index, value) in values.enumerate() {
            if index > 0 {
                out.push(',');
            }
            let _ = write!(out, "{value}");
        }
        out.push('\n');
    }
    out
}

/// Writes the records as CSV to `out`, atomically.
pub fn write_sim_csv(out: &Path, records: &[Record]) -> Result<(), FileError> {
    fsutil::write_atomic(out, sim_csv(records).as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// The summary as JSON (`format: "diaco-sim"`, version 1) with the settings and where the plan
/// came from (`source`, chosen by the caller).
pub fn summary_json(
    summary: &Summary,
    config: &SimConfig,
    source: &serde_json::Value,
) -> serde_json::Value {
    let mut value = json!({
        "format": "diaco-sim",
        "version": 1,
        "source": source,
        "settings": config,
    });
    if let (Some(object), Ok(serde_json::Value::Object(fields))) =
        (value.as_object_mut(), serde_json::to_value(summary))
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
    source: &serde_json::Value,
) -> Result<(), FileError> {
    let text = serde_json::to_string_pretty(&summary_json(summary, config, source))
        .map_err(|e| FileError::whole(out, e.to_string()))?;
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}
