//! The central area of the Robot tab: the walk in 3D (the wgpu renderer of `render::egui_view`
//! through an egui-wgpu paint callback) above the walk seen from above — the map's obstacles,
//! the planned path, the CoM track up to the playback time over it (the paper's Figure 16) and
//! the robot's body and feet at that time.

use egui::Color32;
use egui_plot::{Line, LineStyle, Plot, PlotPoints, Points, Polygon};

use super::plot::{LegendEntry, legend_row};
use super::robot_plots::{CURSOR, LEG_COLORS, MEASURED, PLANNED};
use super::scene_view::{follow_checkbox_ui, scene_view};
use crate::app::robot::channels::thin_track;
use crate::app::studio::Studio;
use crate::map::GridMap;
use crate::map::frame::Frame;
use crate::robot::{Leg, Robot};
use crate::walk::WalkState;

/// The most points a ground track is drawn with.
const TRACK_POINTS: usize = 4000;
/// The most obstacle boxes drawn (larger maps are shown without their obstacles).
const MAX_OBSTACLE_BOXES: usize = 5000;
/// The share of the area's height the 3D view takes; the view from above gets the rest.
const VIEW_3D_SHARE: f32 = 0.6;
/// How the mouse moves the 3D camera.
const CAMERA_HINT: &str =
    "drag: orbit | right or shift-drag: pan | scroll: zoom | double-click: whole map | F: follow";

/// The central area of the Robot tab: the 3D view, then the walk from above.
pub fn robot_view_area(ui: &mut egui::Ui, studio: &mut Studio) {
    let size = egui::vec2(
        ui.available_width(),
        (ui.available_height() * VIEW_3D_SHARE).max(120.0),
    );
    let waiting = studio
        .robot
        .gait_problem()
        .unwrap_or("Checking the gait...")
        .to_owned();
    ui.allocate_ui(size, |ui| match studio.robot.scene_and_camera() {
        Some((scene, camera)) => {
            ui.horizontal(|ui| {
                follow_checkbox_ui(ui, scene, camera);
                ui.add(egui::Label::new(egui::RichText::new(CAMERA_HINT).weak()).truncate())
                    .on_hover_text(CAMERA_HINT);
            });
            scene_view(ui, scene, camera);
        }
        None => {
            ui.centered_and_justified(|ui| ui.label(waiting));
        }
    });
    ui.separator();
    top_down_plot_ui(ui, studio);
}

/// The body outline and the feet of `robot` in `state`, seen from above (yaw only).
fn footprint(robot: &Robot, state: &WalkState) -> (Vec<[f64; 2]>, [[f64; 2]; 4]) {
    let (sin, cos) = state.roll_pitch_yaw_rad[2].sin_cos();
    let [bx, by, _] = state.body_m;
    let world = |x: f64, y: f64| [bx + cos * x - sin * y, by + sin * x + cos * y];
    let [length, width, _] = robot.body.size_m;
    let (hx, hy) = (length / 2.0, width / 2.0);
    let outline = vec![
        world(hx, hy),
        world(-hx, hy),
        world(-hx, -hy),
        world(hx, -hy),
        world(hx, hy),
        world(hx, 0.0),
        world(0.0, 0.0),
    ];
    let feet = Leg::ALL.map(|leg| {
        let foot = robot.leg_fk(leg, state.joints[leg.index()]);
        world(foot.x, foot.y)
    });
    (outline, feet)
}

/// The obstacles of the top-down plot.
const OBSTACLE_FILL: Color32 = Color32::from_gray(90);
/// The planned path of the top-down plot.
const PATH_COLOR: Color32 = Color32::from_rgb(44, 160, 44);

/// The walk from above (lines drawn as they are: egui_plot's band aggregation is for time
/// series and fills the area under a ground track): obstacles, the planned path, the planned body path, the CoM track up
/// to the playback time, and the robot there.
pub fn top_down_plot_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let robot = &studio.robot;
    let shown = robot.shown();
    let Some(gait) = shown.gait else {
        ui.centered_and_justified(|ui| {
            ui.label(robot.gait_problem().unwrap_or("Checking the gait..."));
        });
        return;
    };
    let state = robot.state();
    let recorded = shown
        .simulation
        .map(|s| &s.channels)
        .filter(|c| !c.is_empty());
    let line = |name: &str, color: Color32, dashed: bool| LegendEntry {
        name: name.to_owned(),
        color,
        dashed,
    };
    let mut entries = vec![
        line("obstacles", OBSTACLE_FILL, false),
        line("planned path", PATH_COLOR, false),
        line("planned body", PLANNED, true),
    ];
    if recorded.is_some() {
        entries.push(line("CoM track", MEASURED, false));
    }
    entries.push(line("robot", CURSOR, false));
    entries.extend(
        Leg::ALL
            .into_iter()
            .map(|leg| line(leg.name(), LEG_COLORS[leg.index()], false)),
    );
    // The legend is a row above the frame, never over the walk.
    legend_row(ui, &entries);
    // Drawn in the map's own frame (a ROS map's origin applied), as the files give it.
    let frame = gait.map.as_ref().map_or(Frame::IDENTITY, GridMap::frame);
    let moved = |points: Vec<[f64; 2]>| -> Vec<[f64; 2]> {
        points.into_iter().map(|p| frame.point(p)).collect()
    };
    Plot::new("robot-top-down")
        .data_aspect(1.0)
        .x_axis_label("x (m), east")
        .y_axis_label("y (m), north")
        .show(ui, |plot| {
            // The 3D view's boxes, built just above for this walk (merged once per walk, as the
            // simulation has them).
            let boxes = robot
                .scene
                .as_ref()
                .filter(|(revision, _)| *revision == robot.walk_revision)
                .map_or(&[][..], |(_, scene)| scene.obstacles.as_slice());
            if boxes.len() <= MAX_OBSTACLE_BOXES {
                // Each box grows by half a pixel: the anti-aliased edges of two boxes side by
                // side would otherwise leave a dark seam (streaks across a wall).
                let [half_x, half_y] = plot.transform().dvalue_dpos().map(|d| 0.5 * d.abs());
                for obstacle in boxes {
                    let ([x0, y0, _], [x1, y1, _]) = (obstacle.min_m, obstacle.max_m);
                    let (x0, x1, y0, y1) = (x0 - half_x, x1 + half_x, y0 - half_y, y1 + half_y);
                    let corners = moved(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]);
                    plot.polygon(
                        Polygon::new("obstacles", PlotPoints::from(corners))
                            .fill_color(OBSTACLE_FILL)
                            .stroke(egui::Stroke::NONE),
                    );
                }
            }
            let route: Vec<[f64; 2]> = gait
                .plan
                .route()
                .iter()
                .map(crate::path::Waypoint::position_m)
                .collect();
            if !route.is_empty() {
                plot.line(
                    Line::new("planned path", PlotPoints::from(moved(route)))
                        .allow_band(false)
                        .color(PATH_COLOR)
                        .width(2.0),
                );
            }
            let planned = &gait.channels;
            plot.line(
                Line::new(
                    "planned body",
                    PlotPoints::from(moved(thin_track(
                        &planned.x_m,
                        &planned.y_m,
                        planned.len(),
                        TRACK_POINTS,
                    ))),
                )
                .color(PLANNED)
                .allow_band(false)
                .style(LineStyle::dashed_dense()),
            );
            if let Some(c) = recorded {
                let until = c.index_at(studio.robot.playback.t_s);
                plot.line(
                    Line::new(
                        "CoM track",
                        PlotPoints::from(moved(thin_track(&c.x_m, &c.y_m, until, TRACK_POINTS))),
                    )
                    .color(MEASURED)
                    .allow_band(false)
                    .width(2.0),
                );
            }
            if let (Some(state), Ok(model)) = (&state, &studio.robot.robot) {
                let (outline, feet) = footprint(model, state);
                plot.line(
                    Line::new("robot", PlotPoints::from(moved(outline)))
                        .color(CURSOR)
                        .allow_band(false),
                );
                for (leg, foot) in Leg::ALL.into_iter().zip(feet) {
                    let down = state.contact[leg.index()];
                    plot.points(
                        Points::new(leg.name(), PlotPoints::from(vec![frame.point(foot)]))
                            .radius(if down { 5.0 } else { 3.0 })
                            .filled(down)
                            .color(LEG_COLORS[leg.index()]),
                    );
                }
            }
        });
}
