//! Gait export (SPEC §8): the timeline as CSV — `t,body_x,body_y,body_z,body_yaw`, then the
//! foot centres in the body frame `<LEG>_foot_x/y/z` for each leg, the twelve joints
//! `<LEG>_hip_swing,<LEG>_hip_pitch,<LEG>_knee` (rad) and the contacts `<LEG>_contact` (0/1),
//! legs in the order RF, RH, LH, LF — and the plan as JSON (`format: "diaco-gait"`, version 1)
//! with the parameters, the cycle schedule and the phases.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use crate::fsutil;
use crate::gait::{GaitPlan, GaitSample, Pair};
use crate::map::FileError;
use crate::robot::{Joint, Leg};

/// Decimal places of every number in the CSV: micrometres and microradians.
pub const CSV_DECIMALS: usize = 6;

/// The CSV header line (without the newline).
pub fn csv_header() -> String {
    let mut columns: Vec<String> = ["t", "body_x", "body_y", "body_z", "body_yaw"]
        .map(str::to_owned)
        .to_vec();
    for leg in Leg::ALL {
        columns.extend(["x", "y", "z"].map(|axis| format!("{leg}_foot_{axis}")));
    }
    for leg in Leg::ALL {
        columns.extend(Joint::ALL.map(|joint| format!("{leg}_{joint}")));
    }
    columns.extend(Leg::ALL.map(|leg| format!("{leg}_contact")));
    columns.join(",")
}

/// Appends `value` with [`CSV_DECIMALS`] places, writing a rounded negative zero as zero so
/// equal plans give equal files.
fn push_number(out: &mut String, value: f64) {
    let start = out.len();
    let _ = write!(out, "{value:.CSV_DECIMALS$}");
    if out[start..]
        .bytes()
        .all(|b| matches!(b, b'-' | b'0' | b'.'))
        && out[start..].starts_with('-')
    {
        out.remove(start);
    }
}

/// The timeline as CSV text, one line per sample after the header.
pub fn gait_csv(timeline: &[GaitSample]) -> String {
    let mut out = csv_header();
    out.push('\n');
    for sample in timeline {
        let body = sample.body;
        let head = [sample.t_s, body.x_m, body.y_m, body.z_m, body.yaw_rad];
        let feet = sample
            .feet_body_m
            .iter()
            .flat_map(|foot| [foot.x, foot.y, foot.z]);
        let joints = sample
            .joints
            .iter()
            .flat_map(|q| Joint::ALL.map(|joint| q.get(joint)));
        for (index, value) in head.into_iter().chain(feet).chain(joints).enumerate() {
            if index > 0 {
                out.push(',');
            }
            push_number(&mut out, value);
        }
        for contact in sample.contact {
            out.push_str(if contact { ",1" } else { ",0" });
        }
        out.push('\n');
    }
    out
}

/// The plan as JSON: where it came from (`source`, chosen by the caller), the robot's name,
/// the parameters, timing, legs and pairs, the nominal feet, the route and its metrics, the
/// schedule and the phases.
pub fn gait_json(plan: &GaitPlan, source: &serde_json::Value) -> String {
    let robot = plan.robot();
    let pairs = [Pair::LfRh, Pair::RfLh];
    let value = json!({
        "format": "diaco-gait",
        "version": 1,
        "source": source,
        "robot": robot.name,
        "parameters": plan.params(),
        "duration_s": plan.duration_s(),
        "rate_hz": plan.params().rate_hz,
        "samples": plan.sample_count(),
        "legs": Leg::ALL,
        "pairs": pairs.map(|pair| json!({ "name": pair.name(), "legs": pair.legs() })),
        "nominal_feet_body_m": Leg::ALL.map(|leg| robot.nominal_foot_m(leg)),
        "initial_pose": plan.initial_pose(),
        "final_pose": plan.final_pose(),
        "steering_cycles": plan.steering_cycles(),
        "route": plan.route(),
        "route_metrics": plan.route_metrics(),
        "schedule": plan.schedule(),
        "phases": plan.phases(),
    });
    let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
    text.push('\n');
    text
}

/// Writes the timeline as CSV to `out`, atomically.
pub fn write_gait_csv(out: &Path, timeline: &[GaitSample]) -> Result<(), FileError> {
    fsutil::write_atomic(out, gait_csv(timeline).as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// Writes the plan as JSON to `out`, atomically.
pub fn write_gait_json(
    out: &Path,
    plan: &GaitPlan,
    source: &serde_json::Value,
) -> Result<(), FileError> {
    let text = gait_json(plan, source);
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::preset;
    use crate::robot::Robot;

    #[test]
    fn header_has_the_thirty_three_columns_of_the_spec() {
        let header = csv_header();
        let columns: Vec<&str> = header.split(',').collect();
        assert_eq!(columns.len(), 5 + 12 + 12 + 4);
        assert_eq!(
            columns[..6],
            ["t", "body_x", "body_y", "body_z", "body_yaw", "RF_foot_x"]
        );
        assert_eq!(columns[17..20], ["RF_hip_swing", "RF_hip_pitch", "RF_knee"]);
        assert_eq!(columns[32], "LF_contact");
    }

    #[test]
    fn numbers_are_fixed_and_never_negative_zero() {
        let mut out = String::new();
        push_number(&mut out, -1e-9);
        out.push(' ');
        push_number(&mut out, -0.25);
        out.push(' ');
        push_number(&mut out, 1.0 / 3.0);
        assert_eq!(out, "0.000000 -0.250000 0.333333");
    }

    #[test]
    fn json_names_the_schedule_and_the_parameters() {
        let robot = Robot::builtin().unwrap();
        let params = preset::Preset::Steering.params();
        let plan = preset::steering(&robot, &params, std::f64::consts::FRAC_PI_2).unwrap();
        let value: serde_json::Value =
            serde_json::from_str(&gait_json(&plan, &json!({"preset": "steering"}))).unwrap();
        assert_eq!(value["format"], "diaco-gait");
        assert_eq!(value["parameters"]["swing_s"], 2.0);
        assert_eq!(value["steering_cycles"], 4);
        let schedule = value["schedule"].as_array().unwrap();
        assert_eq!(schedule[0]["kind"], "step_in_place");
        assert_eq!(schedule[1]["kind"], "steer");
        assert_eq!(schedule[5]["kind"], "stand");
        assert_eq!(value["phases"][0]["swing"], "RF-LH");
    }
}
