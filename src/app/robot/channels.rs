//! A walk's channels as columns over time — recorded by the simulation or planned by the gait —
//! for the Robot tab's plots, and the decimation that keeps a plot at a few points per pixel
//! column however long the log is (a 1560 s walk records 94 k samples at 60 Hz).

use crate::gait::GaitSample;
use crate::robot::{Joint, JointAngles, Leg};
use crate::sim::Record;

/// The number of joints of the robot, in [`Leg::ALL`] × [`Joint::ALL`] order.
pub const JOINTS: usize = 12;

/// The column index of `joint` of `leg` in the per-joint arrays.
pub const fn joint_index(leg: Leg, joint: Joint) -> usize {
    leg.index() * 3 + joint as usize
}

/// One walk as columns of equal length, sorted by time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Channels {
    /// Time, seconds.
    pub t_s: Vec<f64>,
    /// Body heading (unwrapped), degrees.
    pub yaw_deg: Vec<f64>,
    /// Yaw rate, degrees per second.
    pub yaw_rate_deg_per_s: Vec<f64>,
    /// Ground-plane position: the whole robot's CoM (recorded) or the body origin (planned), m.
    pub x_m: Vec<f64>,
    /// See [`Channels::x_m`].
    pub y_m: Vec<f64>,
    /// 1 while the foot is on the ground, else 0, per leg in [`Leg::ALL`] order.
    pub contact: [Vec<f64>; 4],
    /// Joint targets (planned, or as sent to the motors), radians, per [`joint_index`].
    pub target_rad: [Vec<f64>; JOINTS],
    /// Measured joint angles, radians (empty for a plan).
    pub measured_rad: [Vec<f64>; JOINTS],
}

fn push_joints(columns: &mut [Vec<f64>; JOINTS], angles: &[JointAngles; 4]) {
    for leg in Leg::ALL {
        for joint in Joint::ALL {
            columns[joint_index(leg, joint)].push(angles[leg.index()].get(joint));
        }
    }
}

impl Channels {
    /// The channels of a planned timeline; the yaw rate is the central difference of the yaw.
    pub fn from_plan(timeline: &[GaitSample]) -> Self {
        let mut channels = Self::default();
        for sample in timeline {
            channels.t_s.push(sample.t_s);
            channels.yaw_deg.push(sample.body.yaw_rad.to_degrees());
            channels.x_m.push(sample.body.x_m);
            channels.y_m.push(sample.body.y_m);
            for (column, on) in channels.contact.iter_mut().zip(sample.contact) {
                column.push(f64::from(u8::from(on)));
            }
            push_joints(&mut channels.target_rad, &sample.joints);
        }
        let (t, yaw) = (&channels.t_s, &channels.yaw_deg);
        channels.yaw_rate_deg_per_s = (0..t.len())
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(t.len() - 1));
                let dt = t[b] - t[a];
                if dt > 0.0 {
                    (yaw[b] - yaw[a]) / dt
                } else {
                    0.0
                }
            })
            .collect();
        channels
    }

    /// Appends recorded instants.
    pub fn extend_records(&mut self, records: &[Record]) {
        for r in records {
            self.t_s.push(r.t_s);
            self.yaw_deg.push(r.yaw_rad.to_degrees());
            self.yaw_rate_deg_per_s
                .push(r.yaw_rate_rad_per_s.to_degrees());
            self.x_m.push(r.com_m[0]);
            self.y_m.push(r.com_m[1]);
            for (column, on) in self.contact.iter_mut().zip(r.foot_contact) {
                column.push(f64::from(u8::from(on)));
            }
            push_joints(&mut self.target_rad, &r.target);
            push_joints(&mut self.measured_rad, &r.measured);
        }
    }

    /// How many instants the channels hold.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// The last time, seconds (0 when empty).
    pub fn end_s(&self) -> f64 {
        self.t_s.last().copied().unwrap_or(0.0)
    }

    /// The index of the last instant at or before `t_s` (the first one before the start).
    pub fn index_at(&self, t_s: f64) -> usize {
        self.t_s
            .partition_point(|&t| t <= t_s)
            .saturating_sub(1)
            .min(self.len().saturating_sub(1))
    }
}

/// Min/max decimation of the series `(t, y)` over the time range `[from, to]` into at most
/// `columns` pixel columns: each column keeps its lowest and highest point in time order, so
/// spikes and square waves survive at any zoom. Series short enough are copied whole; one
/// point beyond each end of the range is kept so the line reaches the plot's edges.
pub fn decimate(
    t: &[f64],
    y: &[f64],
    [from, to]: [f64; 2],
    columns: usize,
    out: &mut Vec<[f64; 2]>,
) {
    out.clear();
    let n = t.len().min(y.len());
    let first = t[..n].partition_point(|&v| v < from).saturating_sub(1);
    let last = (t[..n].partition_point(|&v| v <= to) + 1).min(n);
    if first >= last {
        return;
    }
    let columns = columns.max(1);
    if last - first <= 2 * columns || to <= from {
        out.extend((first..last).map(|i| [t[i], y[i]]));
        return;
    }
    let per_s = columns as f64 / (to - from);
    let mut i = first;
    while i < last {
        // The column's right edge; the inner loop only compares times with it.
        let edge = from + (((t[i] - from) * per_s).floor() + 1.0) / per_s;
        let (mut low, mut high) = (i, i);
        let mut j = i + 1;
        while j < last && t[j] < edge {
            if y[j] < y[low] {
                low = j;
            }
            if y[j] > y[high] {
                high = j;
            }
            j += 1;
        }
        let (a, b) = (low.min(high), low.max(high));
        out.push([t[a], y[a]]);
        if b != a {
            out.push([t[b], y[b]]);
        }
        i = j;
    }
}

/// Every `stride`-th point of the track `(x, y)` up to index `until` (inclusive), and that last
/// point, so at most about `max_points` remain: a ground track is smooth, so thinning by time
/// keeps its shape.
pub fn thin_track(x: &[f64], y: &[f64], until: usize, max_points: usize) -> Vec<[f64; 2]> {
    let n = x.len().min(y.len()).min(until.saturating_add(1));
    if n == 0 {
        return Vec::new();
    }
    let stride = n.div_ceil(max_points.max(1)).max(1);
    let mut points: Vec<[f64; 2]> = (0..n).step_by(stride).map(|i| [x[i], y[i]]).collect();
    if !(n - 1).is_multiple_of(stride) {
        points.push([x[n - 1], y[n - 1]]);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes_and_bounds_the_point_count() {
        let t: Vec<f64> = (0..100_000).map(|i| f64::from(i) * 0.01).collect();
        let mut y: Vec<f64> = t.iter().map(|v| v.sin()).collect();
        y[54_321] = 10.0;
        let mut out = Vec::new();
        decimate(&t, &y, [0.0, 1000.0], 500, &mut out);
        assert!(out.len() <= 2 * 502, "{}", out.len());
        assert!(out.iter().any(|p| p[1] == 10.0), "the spike survives");
        assert!(out.windows(2).all(|w| w[0][0] <= w[1][0]), "time order");
        // A zoomed range keeps one point beyond each edge and nothing further out.
        decimate(&t, &y, [10.0, 20.0], 2000, &mut out);
        assert_eq!(out.len(), 1003);
        assert_eq!(out.first().map(|p| p[0]), Some(t[999]));
        assert_eq!(out.last().map(|p| p[0]), Some(t[2001]));
    }

    #[test]
    fn square_waves_stay_square() {
        let t: Vec<f64> = (0..10_000).map(f64::from).collect();
        let y: Vec<f64> = (0..10_000)
            .map(|i| f64::from(u8::from(i / 500 % 2 == 0)))
            .collect();
        let mut out = Vec::new();
        decimate(&t, &y, [0.0, 9999.0], 100, &mut out);
        assert!(out.len() <= 202);
        let highs = out.iter().filter(|p| p[1] == 1.0).count();
        let lows = out.iter().filter(|p| p[1] == 0.0).count();
        assert!(highs >= 20 && lows >= 20);
    }

    #[test]
    fn thinning_ends_on_the_last_point() {
        let x: Vec<f64> = (0..1001).map(f64::from).collect();
        let track = thin_track(&x, &x, 1000, 100);
        assert!(track.len() <= 102);
        assert_eq!(track.last(), Some(&[1000.0, 1000.0]));
        assert_eq!(thin_track(&x, &x, 5, 100).len(), 6);
        assert!(thin_track(&[], &[], 3, 10).is_empty());
    }

    #[test]
    fn the_index_at_a_time_is_the_instant_before_it() {
        let channels = Channels {
            t_s: vec![0.0, 0.5, 1.0],
            ..Channels::default()
        };
        assert_eq!(channels.index_at(-1.0), 0);
        assert_eq!(channels.index_at(0.7), 1);
        assert_eq!(channels.index_at(1.0), 2);
        assert_eq!(channels.index_at(9.0), 2);
    }
}
