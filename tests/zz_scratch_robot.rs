//! Scratch (temporary).
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "scratch")]
use diaco::app::app::{DiacoApp, Tab};
use diaco::app::headless_studio;
use diaco::app::studio::Algorithm;
use egui_kittest::Harness;
struct D;
impl diaco::app::dialogs::FileDialogs for D {
    fn pick_open(&mut self, _p: diaco::app::dialogs::DialogPurpose) -> Option<std::path::PathBuf> { None }
    fn pick_save(&mut self, _p: diaco::app::dialogs::DialogPurpose, _s: &std::path::Path) -> Option<std::path::PathBuf> { None }
}
#[test]
fn scratch() {
    let studio = headless_studio(diaco::map::default_map().unwrap(), Box::new(D));
    let mut h = Harness::builder().with_size(egui::vec2(1280.0, 800.0)).wgpu().build_eframe(|_cc| DiacoApp::new(studio, None));
    h.state_mut().studio.planner.algorithm = Algorithm::Astar;
    h.state_mut().studio.run();
    h.state_mut().tab = Tab::Robot;
    for _ in 0..50 { h.run_steps(1); std::thread::sleep(std::time::Duration::from_millis(50)); }
    let img = h.render().unwrap();
    img.save("/tmp/robotwork/k1.png").unwrap();
}
