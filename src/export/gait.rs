//! Gait export (SPEC §8): the timeline as CSV — `t,body_x,body_y,body_z,body_yaw`, then the
//! foot centres in the body frame `<LEG>_foot_x/y/z` for each leg, the twelve joints
//! `<LEG>_hip_swing,<LEG>_hip_pitch,<LEG>_knee` (rad) and the contacts `<LEG>_contact` (0/1),
//! legs in the order RF, RH, LH, LF — and the plan as JSON (`format: "diaco-gait"`, version 1)
//! with the parameters, the cycle schedule and the phases — which [`read_gait_json`] reads
//! back into the same plan, so `diaco simulate --gait` walks exactly what was exported.

use std::path::Path;

use serde::Deserialize;
use serde::de::IgnoredAny;
use serde_json::json;

use super::table::{csv_text, flag, for_each_named_row, our_joint_name};
use crate::derived::check_agrees;
use crate::file_error::{FileError, ParseError};
use crate::fsutil;
use crate::fsutil::read_text;
use crate::gait::{BodyPose, GaitParams, GaitPlan, GaitSample, MAX_SAMPLES, Motion, Pair};
use crate::json_file::{json_error, parse_tagged, pretty_text};
use crate::map::frame::Frame;
use crate::path::{PathMetrics, Waypoint};
use crate::robot::{Joint, Leg, Robot};
use crate::walk::WalkProvenance;

/// The `format` tag of a gait file.
pub const FORMAT_TAG: &str = "diaco-gait";
/// The gait file version this build writes and reads.
pub const VERSION: u32 = 1;

/// Decimal places of every number in the CSV: micrometres and microradians.
pub const CSV_DECIMALS: usize = 6;

/// One column of the CSV: what it holds. [`COLUMNS`] lists them in the file's order; the
/// writer writes through it and the reader finds each by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    /// The time, seconds (`t`).
    Time,
    /// The body's x, y, z (metres) or yaw (radians): index 0–3.
    Body(usize),
    /// A foot centre's x, y or z in the body frame, metres.
    Foot(Leg, usize),
    /// A joint angle, radians.
    Joint(Leg, Joint),
    /// Whether a foot is on the ground (0/1).
    Contact(Leg),
}

/// How many columns the CSV has.
const COLUMN_COUNT: usize = 5 + 12 + 12 + 4;

/// The body's columns after the time.
const BODY: [&str; 4] = ["body_x", "body_y", "body_z", "body_yaw"];

/// Every column in the file's order: time, body, each leg's foot (legs RF, RH, LH, LF), each
/// leg's three joints, each leg's contact.
const COLUMNS: [Column; COLUMN_COUNT] = {
    let mut columns = [Column::Time; COLUMN_COUNT];
    let mut at = 1;
    while at < 5 {
        columns[at] = Column::Body(at - 1);
        at += 1;
    }
    let mut leg = 0;
    while leg < 4 {
        let mut axis = 0;
        while axis < 3 {
            columns[at] = Column::Foot(Leg::ALL[leg], axis);
            at += 1;
            axis += 1;
        }
        leg += 1;
    }
    let mut leg = 0;
    while leg < 4 {
        let mut joint = 0;
        while joint < 3 {
            columns[at] = Column::Joint(Leg::ALL[leg], Joint::ALL[joint]);
            at += 1;
            joint += 1;
        }
        leg += 1;
    }
    let mut leg = 0;
    while leg < 4 {
        columns[at] = Column::Contact(Leg::ALL[leg]);
        at += 1;
        leg += 1;
    }
    columns
};

impl Column {
    /// The column's name, a joint's `joint_name(leg, joint)`.
    fn name(self, joint_name: &dyn Fn(Leg, Joint) -> String) -> String {
        match self {
            Column::Time => "t".to_owned(),
            Column::Body(i) => BODY[i].to_owned(),
            Column::Foot(leg, axis) => format!("{leg}_foot_{}", ["x", "y", "z"][axis]),
            Column::Joint(leg, joint) => joint_name(leg, joint),
            Column::Contact(leg) => format!("{leg}_contact"),
        }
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
/// ([`Robot::joint_name`]); our own robot's is [`csv_header`].
pub fn csv_header_for(robot: &Robot) -> String {
    column_names(&|leg, joint| robot.joint_name(leg, joint)).join(",")
}

/// A sample moved into `frame`: the body's position and heading (the feet in the body frame,
/// the joints and the contacts are the same; the world feet follow the body).
fn sample_in(frame: &Frame, sample: &GaitSample) -> GaitSample {
    if frame.is_identity() {
        return *sample;
    }
    let [x_m, y_m] = frame.point([sample.body.x_m, sample.body.y_m]);
    let body = BodyPose {
        x_m,
        y_m,
        yaw_rad: frame.yaw(sample.body.yaw_rad),
        ..sample.body
    };
    let world_from_body = body.world_from_body();
    GaitSample {
        body,
        feet_world_m: sample.feet_body_m.map(|foot| world_from_body.apply(foot)),
        ..*sample
    }
}

/// The timeline as CSV text in the map's `frame` (grid frame → map frame; the body's `x, y,
/// yaw`), one line per sample after the header, every number with [`CSV_DECIMALS`] places (a
/// rounded negative zero written as zero).
pub fn gait_csv(timeline: &[GaitSample], frame: &Frame) -> String {
    gait_csv_with(timeline, frame, &csv_header())
}

/// [`gait_csv`] under the header `header` (its joint columns named for a robot).
fn gait_csv_with(timeline: &[GaitSample], frame: &Frame, header: &str) -> String {
    csv_text(header, |rows| {
        for sample in timeline {
            let body = sample_in(frame, sample).body;
            for column in COLUMNS {
                let value = match column {
                    Column::Time => sample.t_s,
                    Column::Body(i) => [body.x_m, body.y_m, body.z_m, body.yaw_rad][i],
                    Column::Foot(leg, axis) => {
                        let foot = sample.feet_body_m[leg.index()];
                        [foot.x, foot.y, foot.z][axis]
                    }
                    Column::Joint(leg, joint) => sample.joints[leg.index()].get(joint),
                    Column::Contact(leg) => {
                        rows.field(u8::from(sample.contact[leg.index()]))?;
                        continue;
                    }
                };
                rows.fixed(value, CSV_DECIMALS)?;
            }
            rows.end_row()?;
        }
        Ok(())
    })
}

/// What the reader calls the file in its errors.
const WHAT: &str = "a gait timeline of `diaco gait --out`";

/// Reads the samples back from the CSV text of [`gait_csv`] written in `frame` (the map's
/// frame the file is in), into the grid frame; the world feet follow from the body pose and
/// the body-frame feet. The columns are found by name, the joints' as our own robot names them.
pub fn parse_gait_csv(text: &str, frame: &Frame) -> Result<Vec<GaitSample>, ParseError> {
    parse_samples(text, frame, &our_joint_name)
}

/// [`parse_gait_csv`] of a timeline of `robot`, its joint columns named as the robot names
/// them ([`csv_header_for`]).
pub fn parse_gait_csv_for(
    text: &str,
    frame: &Frame,
    robot: &Robot,
) -> Result<Vec<GaitSample>, ParseError> {
    parse_samples(text, frame, &|leg, joint| robot.joint_name(leg, joint))
}

/// The samples of `text`, its joint columns named by `joint_name`.
fn parse_samples(
    text: &str,
    frame: &Frame,
    joint_name: &dyn Fn(Leg, Joint) -> String,
) -> Result<Vec<GaitSample>, ParseError> {
    let back = frame.inverse();
    let names = column_names(joint_name);
    let mut samples = Vec::new();
    for_each_named_row(text, &names, WHAT, |_, values| {
        let mut sample = GaitSample::default();
        for (&column, &value) in COLUMNS.iter().zip(values) {
            match column {
                Column::Time => sample.t_s = value,
                Column::Body(0) => sample.body.x_m = value,
                Column::Body(1) => sample.body.y_m = value,
                Column::Body(2) => sample.body.z_m = value,
                Column::Body(_) => sample.body.yaw_rad = value,
                Column::Foot(leg, axis) => {
                    let foot = &mut sample.feet_body_m[leg.index()];
                    *[&mut foot.x, &mut foot.y, &mut foot.z][axis] = value;
                }
                Column::Joint(leg, joint) => *sample.joints[leg.index()].get_mut(joint) = value,
                Column::Contact(leg) => {
                    sample.contact[leg.index()] = flag(&format!("{leg}_contact"), value)?;
                }
            }
        }
        let world_from_body = sample.body.world_from_body();
        sample.feet_world_m = sample.feet_body_m.map(|foot| world_from_body.apply(foot));
        samples.push(if frame.is_identity() {
            sample
        } else {
            sample_in(&back, &sample)
        });
        Ok(())
    })?;
    Ok(samples)
}

/// Reads a gait timeline of `robot` written by [`write_gait_csv_for`] in `frame` (at most
/// [`fsutil::MAX_INPUT_BYTES`]) into the grid frame; errors name the file and line.
pub fn read_gait_csv(
    path: &Path,
    frame: &Frame,
    robot: &Robot,
) -> Result<Vec<GaitSample>, FileError> {
    parse_gait_csv_for(&read_text(path)?, frame, robot).map_err(|e| FileError::parse(path, e))
}

/// The plan (in the grid frame) as JSON in the map's `frame`: where it came from (`source`),
/// the frame's origin (`frame`, left out for a map without one), the robot's name, the
/// parameters, timing, legs and pairs, the nominal feet, the route and its metrics, the
/// schedule and the phases, every pose and foot in that frame ([`GaitPlan::in_frame`]).
pub fn gait_json(plan: &GaitPlan, source: &WalkProvenance, frame: &Frame) -> String {
    match plan.in_frame(frame) {
        Ok(shown) => gait_text(&shown, source, frame),
        // A plan that was laid out once lays out again: this is not reached.
        Err(_) => gait_text(plan, source, &Frame::IDENTITY),
    }
}

/// [`gait_json`] of a plan already in `frame`.
fn gait_text(plan: &GaitPlan, source: &WalkProvenance, frame: &Frame) -> String {
    let robot = plan.robot();
    let pairs = [Pair::LfRh, Pair::RfLh];
    let mut value = json!({
        "format": FORMAT_TAG,
        "version": VERSION,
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
    if let (false, Some(fields)) = (frame.is_identity(), value.as_object_mut()) {
        fields.insert("frame".to_owned(), json!({ "origin_m": frame.origin() }));
    }
    pretty_text(&value).unwrap_or_default()
}

/// Writes the timeline as CSV in the map's `frame` to `out`, atomically.
pub fn write_gait_csv(out: &Path, timeline: &[GaitSample], frame: &Frame) -> Result<(), FileError> {
    fsutil::write_atomic(out, gait_csv(timeline, frame).as_bytes())
        .map_err(|e| FileError::io(out, &e))
}

/// Writes the timeline of `robot` like [`write_gait_csv`], the joint columns named after the
/// robot's joints ([`csv_header_for`]; the same file for our own robot).
pub fn write_gait_csv_for(
    out: &Path,
    timeline: &[GaitSample],
    frame: &Frame,
    robot: &Robot,
) -> Result<(), FileError> {
    let text = gait_csv_with(timeline, frame, &csv_header_for(robot));
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// Writes the plan as JSON to `out`, atomically.
pub fn write_gait_json(
    out: &Path,
    plan: &GaitPlan,
    source: &WalkProvenance,
    frame: &Frame,
) -> Result<(), FileError> {
    let text = gait_json(plan, source, frame);
    fsutil::write_atomic(out, text.as_bytes()).map_err(|e| FileError::io(out, &e))
}

/// The parts of a gait file that decide the plan, and where it came from; the rest (timing,
/// phases' poses, metrics of the samples) follows from them and is checked against the
/// rebuilt plan.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredGait {
    #[serde(rename = "format")]
    _format: Option<IgnoredAny>,
    #[serde(rename = "version")]
    _version: Option<IgnoredAny>,
    source: Option<WalkProvenance>,
    frame: Option<StoredFrame>,
    #[serde(rename = "duration_s")]
    _duration_s: Option<IgnoredAny>,
    #[serde(rename = "rate_hz")]
    _rate_hz: Option<IgnoredAny>,
    #[serde(rename = "samples")]
    _samples: Option<IgnoredAny>,
    #[serde(rename = "legs")]
    _legs: Option<IgnoredAny>,
    #[serde(rename = "pairs")]
    _pairs: Option<IgnoredAny>,
    #[serde(rename = "final_pose")]
    _final_pose: Option<IgnoredAny>,
    #[serde(rename = "steering_cycles")]
    _steering_cycles: Option<IgnoredAny>,
    robot: String,
    parameters: GaitParams,
    nominal_feet_body_m: [[f64; 3]; 4],
    initial_pose: BodyPose,
    route: Vec<Waypoint>,
    route_metrics: Option<PathMetrics>,
    schedule: Vec<StoredEntry>,
    phases: Vec<StoredPhase>,
}

/// The frame a gait file is in: the map origin its poses are given from.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredFrame {
    origin_m: [f64; 3],
}

/// The kinds of [`Motion`], as a schedule entry's `kind` names them.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum MotionKind {
    Walk,
    Steer,
    StepInPlace,
    Stand,
}

/// One schedule entry as stored: its motion's `kind` and numbers (only those of its kind may
/// be there) and the times and pose that are checked against the rebuilt plan.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredEntry {
    kind: MotionKind,
    distance_m: Option<f64>,
    stride_m: Option<f64>,
    turn_rad: Option<f64>,
    forward_m: Option<f64>,
    lateral_m: Option<f64>,
    start_s: f64,
    end_s: f64,
    #[serde(rename = "body_start")]
    _body_start: Option<IgnoredAny>,
    body_end: BodyPose,
    #[serde(rename = "phases")]
    _phases: Option<IgnoredAny>,
}

impl StoredEntry {
    /// The entry's motion; a number the kind needs must be there, and no other.
    fn motion(&self, index: usize) -> Result<Motion, ParseError> {
        let numbers = [
            ("distance_m", self.distance_m),
            ("stride_m", self.stride_m),
            ("turn_rad", self.turn_rad),
            ("forward_m", self.forward_m),
            ("lateral_m", self.lateral_m),
        ];
        let (kind, wanted): (&str, &[&str]) = match self.kind {
            MotionKind::Walk => ("walk", &["distance_m", "stride_m"]),
            MotionKind::Steer => ("steer", &["turn_rad", "forward_m", "lateral_m"]),
            MotionKind::StepInPlace => ("step_in_place", &[]),
            MotionKind::Stand => ("stand", &[]),
        };
        let mut values = [0.0; 3];
        let mut slots = values.iter_mut();
        for (name, value) in numbers {
            match (wanted.contains(&name), value) {
                (true, Some(value)) => {
                    if let Some(slot) = slots.next() {
                        *slot = value;
                    }
                }
                (true, None) => {
                    return Err(ParseError::whole(format!(
                        "\"schedule\"[{index}]: missing field `{name}` of a {kind}"
                    )));
                }
                (false, Some(_)) => {
                    return Err(ParseError::whole(format!(
                        "\"schedule\"[{index}]: unknown field `{name}` for a {kind}"
                    )));
                }
                (false, None) => {}
            }
        }
        let [a, b, c] = values;
        Ok(match self.kind {
            MotionKind::Walk => Motion::Walk {
                distance_m: a,
                stride_m: b,
            },
            MotionKind::Steer => Motion::Steer {
                turn_rad: a,
                forward_m: b,
                lateral_m: c,
            },
            MotionKind::StepInPlace => Motion::StepInPlace,
            MotionKind::Stand => Motion::Stand,
        })
    }
}

/// What a stored phase says about the plan: which pair swings.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredPhase {
    #[serde(rename = "start_s")]
    _start_s: Option<IgnoredAny>,
    #[serde(rename = "swing_s")]
    _swing_s: Option<IgnoredAny>,
    #[serde(rename = "duration_s")]
    _duration_s: Option<IgnoredAny>,
    swing: Option<Pair>,
    #[serde(rename = "body_start")]
    _body_start: Option<IgnoredAny>,
    #[serde(rename = "body_end")]
    _body_end: Option<IgnoredAny>,
    #[serde(rename = "feet_start_m")]
    _feet_start_m: Option<IgnoredAny>,
    #[serde(rename = "feet_end_m")]
    _feet_end_m: Option<IgnoredAny>,
}

/// Times and poses agree with the rebuilt plan to a micrometre (the file keeps every digit, so
/// only an edit makes them differ).
const REPLAY_TOLERANCE: f64 = 1e-6;

/// A gait file as read: the plan and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitFile {
    /// The plan, rebuilt from the file's parameters and schedule, in the grid frame.
    pub plan: GaitPlan,
    /// What the walk was made from, as far as the file says.
    pub source: WalkProvenance,
    /// The map origin the file's poses were given from (`None`: the grid frame itself).
    pub origin_m: Option<[f64; 3]>,
}

/// Parses a gait file's text into its plan for `robot`: the schedule is laid out again with
/// the stored parameters from the stored initial pose, every entry's times and end pose and
/// every phase's swinging pair must match what the file says, and so must every other value
/// the file repeats from the plan.
pub fn parse_gait_json(text: &str, robot: &Robot) -> Result<GaitFile, ParseError> {
    let stored: StoredGait = parse_tagged(text, FORMAT_TAG, VERSION)?;
    if stored.robot != robot.name {
        return Err(ParseError::whole(format!(
            "the gait was planned for the robot {:?}, not {:?}; pass its model file with --robot",
            stored.robot, robot.name
        )));
    }
    for leg in Leg::ALL {
        let foot = robot.nominal_foot_m(leg);
        let [x, y, z] = stored.nominal_feet_body_m[leg.index()];
        let within = |d: f64| d.abs() <= REPLAY_TOLERANCE;
        if ![foot.x - x, foot.y - y, foot.z - z].into_iter().all(within) {
            return Err(ParseError::whole(format!(
                "\"nominal_feet_body_m\": the {leg} foot differs from the robot {:?}; the gait was planned for another model",
                robot.name
            )));
        }
    }
    stored
        .parameters
        .validate()
        .map_err(|e| ParseError::whole(format!("\"parameters\": {e}")))?;
    let first_swing = stored
        .phases
        .iter()
        .find_map(|phase| phase.swing)
        .unwrap_or(Pair::LfRh);
    let motions: Vec<(Motion, f64)> = stored
        .schedule
        .iter()
        .enumerate()
        .map(|(index, entry)| Ok((entry.motion(index)?, entry.end_s - entry.start_s)))
        .collect::<Result<_, ParseError>>()?;
    let plan = GaitPlan::replay(
        robot,
        &stored.parameters,
        stored.initial_pose,
        first_swing,
        &motions,
        stored.route,
        stored.route_metrics,
    )
    .map_err(|e| ParseError::whole(e.to_string()))?;
    if plan.sample_count() > MAX_SAMPLES {
        return Err(ParseError::whole(format!(
            "the gait lasts {:.0} s, more than the {MAX_SAMPLES} samples a timeline may hold",
            plan.duration_s()
        )));
    }
    check_replay(&plan, &motions, &stored.schedule, &stored.phases)?;
    let given: serde_json::Value = serde_json::from_str(text).map_err(|e| json_error(&e))?;
    let source = stored.source.unwrap_or_default();
    let origin_m = stored.frame.map(|frame| frame.origin_m);
    if let Some(origin) = origin_m.filter(|o| !o.iter().all(|v| v.is_finite())) {
        return Err(ParseError::whole(format!(
            "\"frame\".origin_m {origin:?}: not three finite numbers"
        )));
    }
    let frame = origin_m.map_or(Frame::IDENTITY, |origin| Frame::of_origin(origin, None));
    let derived: serde_json::Value =
        serde_json::from_str(&gait_text(&plan, &source, &frame)).map_err(|e| json_error(&e))?;
    check_agrees(&given, &derived, REPLAY_TOLERANCE).map_err(|e| {
        ParseError::whole(format!(
            "{e}: it does not follow from \"parameters\" and the schedule (was the file edited?)"
        ))
    })?;
    let plan = plan
        .in_frame(&frame.inverse())
        .map_err(|e| ParseError::whole(e.to_string()))?;
    Ok(GaitFile {
        plan,
        source,
        origin_m,
    })
}

/// Fails, naming the first entry or phase, where the rebuilt plan differs from the file.
fn check_replay(
    plan: &GaitPlan,
    motions: &[(Motion, f64)],
    schedule: &[StoredEntry],
    phases: &[StoredPhase],
) -> Result<(), ParseError> {
    let close = |a: f64, b: f64| (a - b).abs() <= REPLAY_TOLERANCE;
    let same_pose = |a: &BodyPose, b: &BodyPose| {
        close(a.x_m, b.x_m)
            && close(a.y_m, b.y_m)
            && close(a.z_m, b.z_m)
            && close(a.yaw_rad, b.yaw_rad)
    };
    let inconsistent = |what: String| {
        ParseError::whole(format!(
            "{what} does not follow from \"parameters\" and the motions before it (was the file edited? change parameters with diaco gait --set instead)"
        ))
    };
    if plan.schedule().len() != schedule.len() {
        return Err(inconsistent(format!(
            "\"schedule\" has {} entries where {} are laid out: it",
            schedule.len(),
            plan.schedule().len()
        )));
    }
    for (index, ((rebuilt, stored), (motion, _))) in plan
        .schedule()
        .iter()
        .zip(schedule)
        .zip(motions)
        .enumerate()
    {
        let same = same_motion(&rebuilt.motion, motion)
            && close(rebuilt.start_s, stored.start_s)
            && close(rebuilt.end_s, stored.end_s)
            && same_pose(&rebuilt.body_end, &stored.body_end);
        if !same {
            return Err(inconsistent(format!("\"schedule\"[{index}]")));
        }
    }
    if plan.phases().len() != phases.len() {
        return Err(inconsistent(format!(
            "\"phases\" has {} entries where {} are laid out: it",
            phases.len(),
            plan.phases().len()
        )));
    }
    for (index, (rebuilt, stored)) in plan.phases().iter().zip(phases).enumerate() {
        if rebuilt.swing != stored.swing {
            return Err(inconsistent(format!("\"phases\"[{index}].swing")));
        }
    }
    Ok(())
}

/// Whether two motions are the same kind with the same numbers, to [`REPLAY_TOLERANCE`].
fn same_motion(a: &Motion, b: &Motion) -> bool {
    let close = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .all(|(x, y)| (x - y).abs() <= REPLAY_TOLERANCE)
    };
    match (a, b) {
        (
            Motion::Walk {
                distance_m: d1,
                stride_m: s1,
            },
            Motion::Walk {
                distance_m: d2,
                stride_m: s2,
            },
        ) => close(&[*d1, *s1], &[*d2, *s2]),
        (
            Motion::Steer {
                turn_rad: t1,
                forward_m: f1,
                lateral_m: l1,
            },
            Motion::Steer {
                turn_rad: t2,
                forward_m: f2,
                lateral_m: l2,
            },
        ) => close(&[*t1, *f1, *l1], &[*t2, *f2, *l2]),
        (Motion::StepInPlace, Motion::StepInPlace) | (Motion::Stand, Motion::Stand) => true,
        _ => false,
    }
}

/// Reads a gait file (`format: "diaco-gait"`) into its plan for `robot`.
pub fn read_gait_json(path: &Path, robot: &Robot) -> Result<GaitFile, FileError> {
    let text = read_text(path)?;
    parse_gait_json(&text, robot).map_err(|e| FileError::parse(path, e))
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
    fn csv_reads_back_to_its_decimals() {
        let robot = Robot::builtin().unwrap();
        let params = preset::Preset::Steering.params();
        let plan = preset::steering(&robot, &params, 1.0).unwrap();
        let timeline = plan.timeline().unwrap();
        let back =
            parse_gait_csv(&gait_csv(&timeline, &Frame::IDENTITY), &Frame::IDENTITY).unwrap();
        assert_eq!(back.len(), timeline.len());
        for (read, written) in back.iter().zip(&timeline) {
            assert_eq!(read.contact, written.contact);
            assert!((read.body.yaw_rad - written.body.yaw_rad).abs() <= 5e-7);
            for leg in Leg::ALL {
                let i = leg.index();
                let error = (read.feet_world_m[i] - written.feet_world_m[i]).length();
                assert!(error < 1e-5, "{leg} at {}: {error}", written.t_s);
                assert!((read.joints[i].knee_rad - written.joints[i].knee_rad).abs() <= 5e-7);
            }
        }
        let text = gait_csv(&timeline[..1], &Frame::IDENTITY);
        assert!(
            parse_gait_csv(&text.replace(",1,", ",x,"), &Frame::IDENTITY)
                .unwrap_err()
                .to_string()
                .starts_with("2: ")
        );
    }

    #[test]
    fn a_urdf_robots_timeline_reads_back_by_its_joint_names() {
        let go1 = crate::robot::ShippedRobot::find("go1")
            .unwrap()
            .load()
            .unwrap();
        let params = preset::Preset::Steering.params().scaled_for(&go1);
        let plan = preset::steering(&go1, &params, 1.0).unwrap();
        let timeline = plan.timeline().unwrap();
        let text = gait_csv_with(&timeline, &Frame::IDENTITY, &csv_header_for(&go1));
        assert!(text.contains(",FL_hip_joint,FL_thigh_joint,FL_calf_joint,"));
        let back = parse_gait_csv_for(&text, &Frame::IDENTITY, &go1).unwrap();
        // The same numbers as our own robot's names would read (the reader maps by name).
        let ours = gait_csv(&timeline, &Frame::IDENTITY);
        assert_eq!(back, parse_gait_csv(&ours, &Frame::IDENTITY).unwrap());
        assert_eq!(back.len(), timeline.len());
        let (read, written) = (&back[150], &timeline[150]);
        for leg in Leg::ALL {
            let i = leg.index();
            assert!((read.joints[i].hip_pitch_rad - written.joints[i].hip_pitch_rad).abs() <= 5e-7);
        }
        let wrong = parse_gait_csv(&text, &Frame::IDENTITY)
            .unwrap_err()
            .to_string();
        assert!(wrong.contains("unknown column \"FR_hip_joint\""), "{wrong}");
    }

    #[test]
    fn json_names_the_schedule_and_the_parameters() {
        let robot = Robot::builtin().unwrap();
        let params = preset::Preset::Steering.params();
        let plan = preset::steering(&robot, &params, std::f64::consts::FRAC_PI_2).unwrap();
        let value: serde_json::Value = serde_json::from_str(&gait_json(
            &plan,
            &WalkProvenance::steering(90.0),
            &Frame::IDENTITY,
        ))
        .unwrap();
        assert_eq!(value["format"], "diaco-gait");
        assert_eq!(value["parameters"]["swing_s"], 2.0);
        assert_eq!(value["steering_cycles"], 4);
        let schedule = value["schedule"].as_array().unwrap();
        assert_eq!(schedule[0]["kind"], "step_in_place");
        assert_eq!(schedule[1]["kind"], "steer");
        assert_eq!(schedule[5]["kind"], "stand");
        assert_eq!(value["phases"][0]["swing"], "RF-LH");
    }

    /// The plan of the avoidance preset along the A* route of its map.
    fn route_plan(robot: &Robot) -> GaitPlan {
        let map = crate::map::examples::avoidance_map().unwrap();
        let rule = crate::map::MoveRule::default();
        let cells = crate::plan::astar::astar(&map, map.start(), map.goal(), rule)
            .unwrap()
            .cells;
        crate::gait::plan_along_path(robot, &preset::Preset::Avoidance.params(), &map, &cells)
            .unwrap()
    }

    #[test]
    fn a_gait_file_in_a_map_frame_reads_back_into_the_grid_frame() {
        let robot = Robot::builtin().unwrap();
        let plan = route_plan(&robot);
        let frame = Frame::of_origin([2.0, 3.0, 1.0], Some(3));
        let text = gait_json(&plan, &WalkProvenance::default(), &frame);
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            value["frame"]["origin_m"],
            serde_json::json!([2.0, 3.0, 1.0])
        );
        // The initial pose stands on the first cell centre, in the map frame.
        let [x, y] = frame.cell_point([plan.initial_pose().x_m, plan.initial_pose().y_m]);
        assert_eq!(value["initial_pose"]["x_m"], x);
        assert_eq!(value["initial_pose"]["y_m"], y);
        let back = parse_gait_json(&text, &robot).unwrap();
        assert_eq!(back.origin_m, Some([2.0, 3.0, 1.0]));
        assert_eq!(back.plan.schedule().len(), plan.schedule().len());
        let (a, b) = (back.plan.final_pose(), plan.final_pose());
        let off = (a.x_m - b.x_m).hypot(a.y_m - b.y_m);
        assert!(off < 1e-3 && (a.yaw_rad - b.yaw_rad).abs() < 1e-9, "{off}");
        // The timeline's CSV goes there and back the same way.
        let timeline = plan.timeline().unwrap();
        let csv = gait_csv(&timeline[..3], &frame);
        let first = &parse_gait_csv(&csv, &frame).unwrap()[0];
        assert!(
            (first.body.x_m - timeline[0].body.x_m).abs() < 1e-5,
            "{first:?}"
        );
        assert!((first.body.yaw_rad - timeline[0].body.yaw_rad).abs() < 1e-5);
    }

    #[test]
    fn a_gait_file_reads_back_into_the_same_plan() {
        let robot = Robot::builtin().unwrap();
        let steering = preset::steering(&robot, &preset::Preset::Steering.params(), 1.0).unwrap();
        for plan in [steering, route_plan(&robot)] {
            let text = gait_json(&plan, &WalkProvenance::default(), &Frame::IDENTITY);
            assert_eq!(parse_gait_json(&text, &robot).unwrap().plan, plan);
        }
    }

    #[test]
    fn an_edited_or_foreign_gait_file_is_refused_with_the_reason() {
        let robot = Robot::builtin().unwrap();
        let text = gait_json(
            &route_plan(&robot),
            &WalkProvenance::default(),
            &Frame::IDENTITY,
        );
        let error = |text: &str| parse_gait_json(text, &robot).unwrap_err().to_string();
        let edited = text.replacen("\"swing_s\": 5.0", "\"swing_s\": 4.0", 1);
        assert!(error(&edited).contains("\"schedule\"[0] does not follow"));
        let renamed = text.replacen(&format!("{:?}", robot.name), "\"other\"", 1);
        assert!(error(&renamed).contains("planned for the robot \"other\""));
        let newer = text.replacen("\"version\": 1", "\"version\": 2", 1);
        assert!(error(&newer).contains("unsupported version 2"));
        let bad_range = text.replacen("\"stride_m\": 0.25", "\"stride_m\": -1.0", 1);
        assert!(error(&bad_range).contains("\"parameters\": gait parameter stride_m"));
        let stand = gait_json(
            &preset::steering(&robot, &preset::Preset::Steering.params(), 1.0).unwrap(),
            &WalkProvenance::default(),
            &Frame::IDENTITY,
        );
        let value: serde_json::Value = serde_json::from_str(&stand).unwrap();
        let last = value["schedule"].as_array().unwrap().len() - 1;
        let mut forever = value.clone();
        forever["schedule"][last]["end_s"] = json!(1e12);
        assert!(
            error(&forever.to_string()).contains(&format!("more than the {MAX_SAMPLES} samples"))
        );
        let mut dropped = value;
        dropped["phases"].as_array_mut().unwrap().pop();
        assert!(error(&dropped.to_string()).contains("\"phases\" has"));
    }
}
