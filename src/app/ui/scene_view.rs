//! The 3D view's widgets: the view itself, with the mouse driving its [`Camera`] (drag to
//! orbit, secondary, middle or shift-drag to pan, scroll or pinch to zoom, double-click for the
//! overview), and the follow checkbox. The GPU side is [`crate::render::egui_view`].

use crate::app::commands::{Command, with_keys};
use crate::render::camera::Camera;
use crate::render::egui_view::paint_scene;
use crate::render::scene3d::Scene3d;

/// Degrees of orbit per point dragged.
const ORBIT_DEG_PER_POINT: f64 = 0.3;
/// Zoom per point scrolled: the distance scales by `exp(-points × this)`.
const ZOOM_PER_POINT: f64 = 0.002;

/// A checkbox that switches the follow camera on and off.
pub fn follow_checkbox_ui(ui: &mut egui::Ui, scene: &Scene3d, camera: &mut Camera) {
    let mut follow = camera.follow;
    if ui
        .checkbox(&mut follow, "Follow robot")
        .on_hover_text(with_keys(
            ui.ctx(),
            "Keep the camera behind the body",
            &[Command::FollowRobot],
        ))
        .changed()
    {
        camera.set_follow(scene, follow);
    }
}

/// Applies the mouse to the camera: orbit, pan, zoom, double-click for the overview.
fn camera_input(ui: &egui::Ui, response: &egui::Response, scene: &Scene3d, camera: &mut Camera) {
    let delta = response.drag_delta();
    let shift = ui.input(|i| i.modifiers.shift);
    let height = f64::from(response.rect.height().max(1.0));
    let panning = response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (shift && response.dragged_by(egui::PointerButton::Primary));
    if panning {
        camera.pan_by(
            scene,
            -f64::from(delta.x) / height,
            f64::from(delta.y) / height,
        );
    } else if response.dragged_by(egui::PointerButton::Primary) {
        camera.orbit_by(
            -f64::from(delta.x) * ORBIT_DEG_PER_POINT,
            f64::from(delta.y) * ORBIT_DEG_PER_POINT,
        );
    }
    if response.hovered() {
        let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        let factor = (-f64::from(scroll) * ZOOM_PER_POINT).exp() / f64::from(pinch);
        if factor != 1.0 {
            camera.zoom_by(factor);
        }
    }
    if response.double_clicked() {
        *camera = Camera::overview(scene);
    }
}

/// Shows `scene` through `camera` in all the space the `ui` has left, handling the mouse.
pub fn scene_view(ui: &mut egui::Ui, scene: &Scene3d, camera: &mut Camera) -> egui::Response {
    let (rect, response) =
        ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "3D view"));
    camera_input(ui, &response, scene, camera);
    if !paint_scene(ui, rect, response.id, scene, camera) {
        ui.painter().text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "The 3D view needs the wgpu renderer.",
            egui::FontId::proportional(14.0),
            ui.visuals().weak_text_color(),
        );
    }
    response
}
