//! The Robot tab's time plots (egui_plot): body yaw and yaw rate over time (the paper's
//! Figures 12 and 13), one joint's target and measured angle, and the gait diagram of the
//! foot contacts. Each has a cursor at the playback time; a click in a plot moves the
//! playback there; their time axes zoom and pan together. Lines are min/max-decimated to the
//! plot's pixel width and cached until the data, the visible range or the width change, so a
//! frame costs the same for a 20 s run and a 1560 s one.

use egui::Color32;
use egui_plot::{GridInput, Line, LineStyle, Plot, PlotPoints, VLine, uniform_grid_spacer};

use super::plot::{LegendEntry, legend_row};
use crate::app::robot::channels::{Channels, decimate, joint_index};
use crate::app::studio::Studio;
use crate::robot::{Joint, Leg};

/// Recorded channels.
pub const MEASURED: Color32 = Color32::from_rgb(31, 119, 180);
/// Joint targets.
pub const TARGET: Color32 = Color32::from_rgb(255, 127, 14);
/// The plan.
pub const PLANNED: Color32 = Color32::from_gray(140);
/// The playback cursor.
pub const CURSOR: Color32 = Color32::from_rgb(214, 39, 40);

/// One colour per leg, in [`Leg::ALL`] order.
pub const LEG_COLORS: [Color32; 4] = [
    Color32::from_rgb(31, 119, 180),
    Color32::from_rgb(255, 127, 14),
    Color32::from_rgb(44, 160, 44),
    Color32::from_rgb(148, 103, 189),
];

/// Vertical distance between two legs' rows in the gait diagram.
const GAIT_ROW: f64 = 1.5;

/// One line of a time plot.
struct Series<'a> {
    name: String,
    t: &'a [f64],
    y: &'a [f64],
    /// Added to every value (the gait diagram stacks its legs; the yaw plot adds the map
    /// origin's yaw).
    offset: f64,
    color: Color32,
    dashed: bool,
}

/// What a cached set of lines was computed for.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CacheKey {
    data: [u64; 3],
    range: [u64; 2],
    columns: usize,
}

/// The decimated lines of one plot.
#[derive(Debug, Default)]
struct LineCache {
    key: Option<CacheKey>,
    lines: Vec<Vec<[f64; 2]>>,
}

impl LineCache {
    /// The lines for `series` over `range` (`None`: each series whole) at `columns` pixel
    /// columns, recomputed only when something changed.
    fn lines(
        &mut self,
        data: [u64; 3],
        range: Option<[f64; 2]>,
        columns: usize,
        series: &[Series<'_>],
    ) -> &[Vec<[f64; 2]>] {
        let bits = range.map_or([0, 0], |[a, b]| [a.to_bits(), b.to_bits()]);
        let key = CacheKey {
            data,
            range: bits,
            columns,
        };
        if self.key != Some(key) || self.lines.len() != series.len() {
            self.lines.resize_with(series.len(), Vec::new);
            for (line, s) in self.lines.iter_mut().zip(series) {
                let whole = [
                    s.t.first().copied().unwrap_or(0.0),
                    s.t.last().copied().unwrap_or(0.0),
                ];
                decimate(s.t, s.y, range.unwrap_or(whole), columns, line);
                if s.offset != 0.0 {
                    line.iter_mut().for_each(|p| p[1] += s.offset);
                }
            }
            self.key = Some(key);
        }
        &self.lines
    }
}

/// The caches of the Robot tab's plots.
#[derive(Debug, Default)]
pub struct RobotPlots {
    yaw: LineCache,
    yaw_rate: LineCache,
    joint: LineCache,
    gait: LineCache,
}

/// 1, 2 or 5 times a power of ten: the smallest such step of at least `x`.
fn nice_step(x: f64) -> f64 {
    let power = 10f64.powf(x.max(1e-9).log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&step| step >= x)
        .unwrap_or(10.0 * power)
}

/// Grid steps of about a quarter of the visible range (1-2-5 steps), so a plot a few hundred
/// pixels wide still labels its axis: egui_plot's powers of ten leave 640 s with one label.
#[expect(
    clippy::needless_pass_by_value,
    reason = "the signature uniform_grid_spacer asks for"
)]
fn quarter_steps(input: GridInput) -> [f64; 3] {
    let large = nice_step((input.bounds.1 - input.bounds.0).abs() / 4.0);
    [large, large / 2.0, large / 10.0]
}

/// The id that links the time axes and cursors of the plots.
fn time_group() -> egui::Id {
    egui::Id::unique("robot-time-axis")
}

/// A line of `channels`' values `y` over their time up to `until_s`, if there are channels.
fn series<'a>(
    name: &str,
    (color, dashed): (Color32, bool),
    channels: Option<&'a Channels>,
    until_s: f64,
    y: impl FnOnce(&'a Channels) -> &'a [f64],
) -> Option<Series<'a>> {
    channels.map(|c| {
        let n = c.t_s.partition_point(|&t| t <= until_s);
        Series {
            name: name.to_owned(),
            t: &c.t_s[..n],
            y: &y(c)[..n],
            offset: 0.0,
            color,
            dashed,
        }
    })
}

/// One time plot with a cursor at `cursor_s`; returns the time clicked, if any.
fn time_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    y_label: &str,
    height: f32,
    series: &[Series<'_>],
    (data, cursor_s, extent_s): ([u64; 3], f64, f64),
    cache: &mut LineCache,
) -> Option<f64> {
    let entries: Vec<LegendEntry> = series
        .iter()
        .map(|s| LegendEntry {
            name: s.name.clone(),
            color: s.color,
            dashed: s.dashed,
        })
        .collect();
    legend_row(ui, &entries);
    Plot::new(id)
        .height(height)
        .include_x(0.0)
        .include_x(extent_s)
        .x_grid_spacer(uniform_grid_spacer(quarter_steps))
        .x_axis_formatter(|mark, _| {
            // As many decimals as the step needs (0.5 s steps read 0.5, not 0).
            let decimals = (-mark.step_size.log10()).ceil().max(0.0) as usize;
            format!("{:.decimals$}", mark.value)
        })
        .x_axis_label("time (s)")
        .y_axis_label(y_label)
        .allow_scroll(false)
        .link_axis(time_group(), [true, false])
        .link_cursor(time_group(), [true, false])
        .show(ui, |plot| {
            let bounds = plot.plot_bounds();
            let range = (!plot.auto_bounds().x).then(|| [bounds.min()[0], bounds.max()[0]]);
            let columns = plot.transform().frame().width().max(1.0) as usize;
            let lines = cache.lines(data, range, columns, series);
            for (s, points) in series.iter().zip(lines) {
                let style = if s.dashed {
                    LineStyle::dashed_dense()
                } else {
                    LineStyle::Solid
                };
                plot.line(
                    Line::new(s.name.clone(), PlotPoints::from(points.clone()))
                        .color(s.color)
                        .style(style),
                );
            }
            // Unnamed, so the legend leaves it out.
            plot.vline(VLine::new("", cursor_s).color(CURSOR));
            let clicked = plot.response().clicked();
            clicked
                .then(|| plot.pointer_coordinate().map(|p| p.x))
                .flatten()
        })
        .inner
}

/// The yaw, yaw-rate, joint and gait-diagram plots of the walk on screen.
pub fn robot_plots_ui(ui: &mut egui::Ui, studio: &mut Studio, plots: &mut RobotPlots) {
    let (mut leg, mut joint) = studio.robot.joint;
    let robot = &studio.robot;
    let shown = robot.shown();
    let shown_robot = robot.shown_robot();
    let planned = shown.gait.map(|g| &g.channels);
    let recorded = shown
        .simulation
        .map(|s| &s.channels)
        .filter(|c| !c.is_empty());
    if planned.is_none() && recorded.is_none() {
        ui.label("The plots appear once the gait passed its check.");
        return;
    }
    let data = [
        robot.walk_revision,
        recorded.map_or(0, |c| c.len() as u64),
        planned.map_or(0, |c| std::ptr::from_ref::<Channels>(c) as u64),
    ];
    // Every time axis spans the whole walk: the plan, or the simulation's horizon (a short
    // simulation is compared with the plan over its own horizon).
    let extent_s = shown
        .simulation
        .map_or_else(|| planned.map_or(0.0, Channels::end_s), |s| s.horizon_s);
    let all = f64::INFINITY;
    let key = |extra: u64| {
        (
            [data[0], data[1], data[2] ^ extra],
            robot.playback.t_s,
            extent_s,
        )
    };
    // Room for the four headings and the four legend rows above the plots.
    let height = ((ui.available_height() - 200.0) / 4.0).max(70.0);
    let mut seek = None;
    ui.strong("Body yaw (paper Figure 12)");
    // Headings in the map's own frame, as the files give them: the origin's yaw added.
    let origin_yaw_deg = shown
        .gait
        .and_then(|gait| gait.map.as_ref())
        .and_then(crate::map::GridMap::origin_m)
        .map_or(0.0, |[_, _, yaw]| yaw.to_degrees());
    let yaw: Vec<Series<'_>> = [
        series("planned", (PLANNED, true), planned, extent_s, |c| {
            &c.yaw_deg
        }),
        series("measured", (MEASURED, false), recorded, all, |c| &c.yaw_deg),
    ]
    .into_iter()
    .flatten()
    .map(|series| Series {
        offset: origin_yaw_deg,
        ..series
    })
    .collect();
    seek = seek.or(time_plot_ui(
        ui,
        "robot-yaw",
        "yaw (deg)",
        height,
        &yaw,
        key(0),
        &mut plots.yaw,
    ));

    ui.strong("Yaw rate (paper Figure 13)");
    let rate: Vec<Series<'_>> = [
        series("planned", (PLANNED, true), planned, extent_s, |c| {
            &c.yaw_rate_deg_per_s
        }),
        series("measured", (MEASURED, false), recorded, all, |c| {
            &c.yaw_rate_deg_per_s
        }),
    ]
    .into_iter()
    .flatten()
    .collect();
    seek = seek.or(time_plot_ui(
        ui,
        "robot-yaw-rate",
        "yaw rate (deg/s)",
        height,
        &rate,
        key(0),
        &mut plots.yaw_rate,
    ));

    ui.horizontal(|ui| {
        ui.strong("Joint angle");
        let label = ui.label("leg");
        egui::ComboBox::from_id_salt("robot-joint-leg")
            .selected_text(leg.name())
            .show_ui(ui, |ui| {
                for choice in Leg::ALL {
                    ui.selectable_value(&mut leg, choice, choice.name());
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("RF right front, RH right hind, LH left hind, LF left front");
        let label = ui.label("joint");
        // The shown robot's own joint names: a URDF robot's per leg, ours per joint.
        let name = |choice: Joint| {
            shown_robot.map_or_else(
                || choice.name().to_owned(),
                |robot| robot.joint_label(leg, choice),
            )
        };
        egui::ComboBox::from_id_salt("robot-joint-name")
            .selected_text(name(joint))
            .show_ui(ui, |ui| {
                for choice in Joint::ALL {
                    ui.selectable_value(&mut joint, choice, name(choice));
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(if shown_robot.is_some_and(|r| r.imported.is_some()) {
                "the leg's hip abduction, hip flexion and knee joints, as its URDF names them"
            } else {
                "hip_swing about x (sideways), hip_pitch and knee about y"
            });
    });
    let index = joint_index(leg, joint);
    // The axis names the joint as the files do: a URDF robot's own name, ours by leg.
    let axis = shown_robot.map_or_else(
        || format!("{leg}_{joint}"),
        |robot| robot.joint_name(leg, joint),
    );
    let targets = recorded.or(planned);
    let angles: Vec<Series<'_>> = [
        series("target", (TARGET, true), targets, all, |c| {
            &c.target_rad[index]
        }),
        series("measured", (MEASURED, false), recorded, all, |c| {
            &c.measured_rad[index]
        }),
    ]
    .into_iter()
    .flatten()
    .collect();
    seek = seek.or(time_plot_ui(
        ui,
        "robot-joint",
        &format!("{axis} (rad)"),
        height,
        &angles,
        key(index as u64 + 1),
        &mut plots.joint,
    ));

    let contacts = recorded.or(planned);
    let label = if recorded.is_some() {
        "Gait diagram: feet on the ground (simulated)"
    } else {
        "Gait diagram: feet on the ground (planned)"
    };
    ui.strong(label);
    let gait: Vec<Series<'_>> = contacts
        .map(|c| {
            Leg::ALL
                .iter()
                .map(|&l| Series {
                    name: l.name().to_owned(),
                    t: &c.t_s,
                    y: &c.contact[l.index()],
                    offset: GAIT_ROW * l.index() as f64,
                    color: LEG_COLORS[l.index()],
                    dashed: false,
                })
                .collect()
        })
        .unwrap_or_default();
    seek = seek.or(time_plot_ui(
        ui,
        "robot-gait",
        "stance",
        height,
        &gait,
        key(u64::MAX),
        &mut plots.gait,
    ));

    studio.robot.joint = (leg, joint);
    if let Some(t_s) = seek {
        studio.robot_seek(t_s);
    }
}
