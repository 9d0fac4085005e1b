//! The eframe application: lays out the panels, routes keyboard shortcuts, dropped files and
//! the close button, keeps playback and autosave ticking, and persists settings.

mod run_command;
mod settings;
mod shortcuts;

pub use crate::app::commands::Tab;
use crate::app::commands::{Command, CommandContext, with_keys};
use settings::SETTINGS_KEY;
pub use settings::Settings;

use std::time::{Duration, Instant};

use crate::app::dialogs::DialogPurpose;
use crate::app::editor::Pending;
use crate::app::studio::{INFO_SHOWN, Studio};
use crate::app::ui::compare_view::{CompareCanvases, compare_view_ui, teaching_ui};
use crate::app::ui::file_dialog::InAppDialog;
use crate::app::ui::legend::colour_legend_ui;
use crate::app::ui::map_scene::{SceneCache, diffusion_caption, editor_scene};
use crate::app::ui::map_view::{MapCanvas, apply_canvas_input, map_canvas_ui};
use crate::app::ui::menu::{MapShape, menu_bar_ui};
use crate::app::ui::palette::{CommandPalette, palette_ui};
use crate::app::ui::planner_panel::planner_panel_ui;
use crate::app::ui::plot::{Curve, PlotStyle, convergence_plot_ui};
use crate::app::ui::robot_panel::robot_panel_ui;
use crate::app::ui::robot_plots::{RobotPlots, robot_plots_ui};
use crate::app::ui::robot_view::robot_view_area;
use crate::app::ui::slides::SlideShots;
use crate::app::ui::status::{messages_window_ui, status_bar_ui};
use crate::app::ui::timeline::{robot_timeline_ui, timeline_ui};
use crate::app::ui::toolbar::toolbar_ui;
use crate::plan::params::configuration_name;
use crate::render::raster::{fit_cell_px, rasterise};

/// How much presentation mode enlarges everything.
const PRESENTATION_ZOOM: f32 = 1.5;
/// The text colour of presentation mode: near white on the dark theme, for a projector.
pub const PRESENTATION_TEXT: egui::Color32 = egui::Color32::from_gray(240);
/// How often unsaved changes are written to the autosave file.
const AUTOSAVE_EVERY: Duration = Duration::from_secs(20);

/// DIACO Studio as an eframe app.
pub struct DiacoApp {
    /// All state and actions.
    pub studio: Studio,
    /// The shown view.
    pub tab: Tab,
    canvas: MapCanvas,
    compare_canvases: CompareCanvases,
    /// The editor's last composed map scene.
    editor_scene: SceneCache,
    robot_plots: RobotPlots,
    shape: MapShape,
    file_dialog: InAppDialog,
    /// Whether the click catcher is up (see [`DiacoApp::catch_menu_clicks`]).
    catching_clicks: bool,
    /// Where the panels under the menu bar are, as last drawn.
    below_menu: egui::Rect,
    /// The map the canvases were fitted to: `(map generation, width, height)`.
    fitted_to: (u64, usize, usize),
    /// Whether the message log window (View ▸ Messages) is open.
    pub show_messages: bool,
    last_autosave: Instant,
    frame_ms: f32,
    /// The window title last sent to the window.
    window_title: String,
    /// Whether the status bar shows the frame time (the debug overlay, F12).
    pub show_frame_time: bool,
    /// The compare view's slide exports.
    slides: SlideShots,
    /// The command palette (Ctrl+Shift+P).
    pub palette: CommandPalette,
    /// The zoom before presentation mode, while it is on (restored from the settings when the
    /// app was closed while presenting, and put back at the first frame).
    zoom_before_presentation: Option<f32>,
}

impl DiacoApp {
    /// An app around `studio`, restoring settings from `storage` when given.
    pub fn new(mut studio: Studio, storage: Option<&dyn eframe::Storage>) -> Self {
        studio.check_recovery();
        let mut app = Self {
            studio,
            tab: Tab::default(),
            canvas: MapCanvas::default(),
            compare_canvases: CompareCanvases::default(),
            editor_scene: SceneCache::default(),
            robot_plots: RobotPlots::default(),
            shape: MapShape::default(),
            file_dialog: InAppDialog::default(),
            fitted_to: (0, 0, 0),
            catching_clicks: false,
            below_menu: egui::Rect::NOTHING,
            show_messages: false,
            last_autosave: Instant::now(),
            frame_ms: 0.0,
            window_title: String::new(),
            show_frame_time: false,
            slides: SlideShots::default(),
            palette: CommandPalette::default(),
            zoom_before_presentation: None,
        };
        if let Some(settings) = storage.and_then(|s| eframe::get_value::<Settings>(s, SETTINGS_KEY))
        {
            settings.apply(&mut app);
        }
        app
    }

    /// The editor's map canvas (where each cell is on screen).
    pub fn canvas(&self) -> &MapCanvas {
        &self.canvas
    }

    fn prompts_ui(&mut self, ctx: &egui::Context) {
        let studio = &mut self.studio;
        if studio.pending.is_some() {
            let modal = egui::Modal::new(egui::Id::unique("discard-changes")).show(ctx, |ui| {
                ui.heading("Discard unsaved changes?");
                ui.label(format!(
                    "“{}” has changes that are not saved.",
                    studio.doc.name()
                ));
                ui.horizontal(|ui| {
                    if ui.button("Discard").clicked() {
                        studio.confirm_pending();
                    }
                    if ui.button("Cancel").clicked() {
                        studio.pending = None;
                    }
                });
            });
            if modal.should_close() {
                studio.pending = None;
            }
        } else if let Some(map) = studio.recovered.clone() {
            egui::Modal::new(egui::Id::unique("recover-autosave")).show(ctx, |ui| {
                ui.heading("Recover unsaved map?");
                ui.label(format!(
                    "DIACO Studio did not close cleanly last time. An autosave of \"{}\" ({}×{}) was found.",
                    map.name(),
                    map.width(),
                    map.height()
                ));
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        studio.recovered = None;
                        let mut doc = crate::app::editor::document::MapDocument::new(*map);
                        doc.dirty = true;
                        studio.replace_document(doc);
                    }
                    if ui.button("Discard autosave").clicked() {
                        studio.recovered = None;
                        studio.remove_autosave();
                    }
                });
            });
        }
    }

    fn editor_ui(&mut self, ui: &mut egui::Ui) {
        apply_canvas_input(ui.ctx(), &mut self.studio, &mut self.canvas);
        let scene = editor_scene(&mut self.studio, &mut self.editor_scene);
        egui::Panel::right("convergence")
            .resizable(true)
            .default_size(320.0)
            .show(ui, |ui| {
                if let Some(legend) = &scene.legend {
                    colour_legend_ui(ui, legend);
                }
                ui.heading("Convergence");
                let optimum = self.studio.optimal_cost();
                let shown = self
                    .studio
                    .timeline
                    .current(self.studio.snapshots_available());
                match &self.studio.planner.session {
                    Some(session) => {
                        // The run's own name: the algorithm box may have changed since.
                        let name = self
                            .studio
                            .planner
                            .session_basis
                            .as_ref()
                            .map_or_else(String::new, |b| configuration_name(&b.params));
                        let curve = Curve {
                            name: &name,
                            session,
                        };
                        convergence_plot_ui(
                            ui,
                            "convergence",
                            &[curve],
                            optimum,
                            shown,
                            PlotStyle::BestAndMean,
                            self.studio.doc.map().has_costs(),
                        );
                    }
                    None => {
                        ui.label("Run ACO or DIACO to see the best and mean length per iteration.");
                    }
                }
            });
        egui::CentralPanel::default().show(ui, |ui| {
            toolbar_ui(ui, &mut self.studio);
            map_canvas_ui(ui, &mut self.studio, &mut self.canvas, &scene);
            if let Some(caption) = diffusion_caption(&self.studio) {
                caption_ui(ui, self.canvas.last_rect, &caption);
            }
        });
    }

    fn robot_ui(&mut self, ui: &mut egui::Ui) {
        egui::Panel::right("robot-plots")
            .resizable(true)
            .default_size(440.0)
            .show(ui, |ui| {
                robot_plots_ui(ui, &mut self.studio, &mut self.robot_plots);
            });
        egui::CentralPanel::default().show(ui, |ui| robot_view_area(ui, &mut self.studio));
    }

    /// While a menu is open, a transparent layer over the panels (under the menus) takes the
    /// click that closes the menu, and the drag that may follow, so it does not also paint a
    /// cell or press a button underneath.
    fn catch_menu_clicks(&mut self, ctx: &egui::Context) {
        let held = ctx.input(|i| i.pointer.any_down());
        let was_catching = self.catching_clicks;
        self.catching_clicks = egui::Popup::is_any_open(ctx) || (was_catching && held);
        if self.catching_clicks && !was_catching {
            // A menu opened on this frame's click draws on the next: do not wait for an event.
            ctx.request_repaint();
        }
        if !self.catching_clicks || !self.below_menu.is_positive() {
            return;
        }
        let rect = self.below_menu;
        egui::Area::new(egui::Id::unique("menu-click-catcher"))
            .order(egui::Order::Middle)
            .fixed_pos(rect.min)
            .show(ctx, |ui| {
                ui.allocate_rect(
                    egui::Rect::from_min_size(ui.min_rect().min, rect.size()),
                    egui::Sense::click_and_drag(),
                );
            });
    }

    /// Fits every map view to a map that was opened or replaced, or whose size changed, so
    /// the whole map shows (zoom and pan stay otherwise).
    fn fit_new_map(&mut self) {
        let map = self.studio.doc.map();
        let now = (self.studio.robot.map_generation, map.width(), map.height());
        if now != self.fitted_to {
            self.fitted_to = now;
            self.canvas.cell_px = 0.0;
            for pane in &mut self.compare_canvases.panes {
                pane.cell_px = 0.0;
            }
        }
    }

    /// Shows the in-app file dialog; when the user chose a file, runs the action that asked.
    fn file_dialog_ui(&mut self, ctx: &egui::Context) {
        let answered = self.file_dialog.ui(ctx, &mut self.studio);
        let Some(purpose) = answered.or_else(|| self.studio.native_dialog_answer()) else {
            return;
        };
        if !self.studio.resume_file_action(purpose) {
            if matches!(
                purpose,
                DialogPurpose::ExportSlide | DialogPurpose::ExportAnimation
            ) {
                self.slides.request(ctx, &mut self.studio);
            } else {
                self.export_image();
            }
        }
        if purpose == DialogPurpose::OpenLesson && self.studio.compare.current.is_some() {
            self.tab = Tab::Compare;
        }
        if purpose == DialogPurpose::OpenSimLog && self.studio.robot.simulation.is_some() {
            self.tab = Tab::Robot;
        }
    }

    /// Presentation mode: on, the fonts grow by [`PRESENTATION_ZOOM`] (over the zoom chosen
    /// before) and every map view is refitted; off, the zoom chosen before comes back.
    fn apply_presentation(&mut self, ctx: &egui::Context) {
        let wanted = self.studio.compare.presentation;
        let before = match (wanted, self.zoom_before_presentation) {
            (true, None) => {
                let zoom = ctx.zoom_factor();
                ctx.set_zoom_factor(zoom * PRESENTATION_ZOOM);
                ctx.global_style_mut(|style| {
                    style.visuals.override_text_color = Some(PRESENTATION_TEXT);
                });
                Some(zoom)
            }
            (false, Some(zoom)) => {
                ctx.set_zoom_factor(zoom);
                ctx.global_style_mut(|style| style.visuals.override_text_color = None);
                None
            }
            (_, unchanged) => return self.zoom_before_presentation = unchanged,
        };
        self.zoom_before_presentation = before;
        self.canvas.cell_px = 0.0;
        for pane in &mut self.compare_canvases.panes {
            pane.cell_px = 0.0;
        }
    }

    fn export_image(&mut self) {
        let scene = editor_scene(&mut self.studio, &mut self.editor_scene);
        let cell_px = fit_cell_px(&scene, 1600, 1600).max(4);
        let image = rasterise(&scene, cell_px);
        self.studio.export_image(&image);
    }
}

/// `text` on a dark band along the bottom of `rect` (over the map, so the map does not move
/// when the caption comes and goes).
fn caption_ui(ui: &egui::Ui, rect: egui::Rect, text: &str) {
    let font = egui::TextStyle::Body.resolve(ui.style());
    let galley = ui.painter().layout(
        text.to_owned(),
        font,
        egui::Color32::WHITE,
        (rect.width() - 16.0).max(40.0),
    );
    let band = egui::Rect::from_min_max(
        egui::pos2(rect.left(), rect.bottom() - galley.size().y - 8.0),
        rect.max,
    );
    let painter = ui.painter().with_clip_rect(rect);
    painter.rect_filled(band, 0.0, egui::Color32::from_black_alpha(190));
    painter.galley(
        band.min + egui::vec2(8.0, 4.0),
        galley,
        egui::Color32::WHITE,
    );
}

impl eframe::App for DiacoApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let began = Instant::now();
        let ctx = ui.ctx().clone();
        // A click or a key is the user's next action: the message shown has been seen.
        if ctx.input(|i| {
            i.events.iter().any(|e| {
                matches!(
                    e,
                    egui::Event::PointerButton { pressed: true, .. }
                        | egui::Event::Key { pressed: true, .. }
                )
            })
        }) {
            self.studio.acknowledge_message();
        }
        self.studio.poll();
        self.studio.compare_on_screen = self.tab == Tab::Compare;
        let dt = ctx.input(|i| f64::from(i.stable_dt).min(0.1));
        self.studio.advance_playback(dt);
        if self.tab == Tab::Compare {
            self.studio.compare.ant_view.advance(dt);
        }
        self.studio.advance_robot_playback();
        self.shortcuts(&ctx);
        let dropped: Vec<std::path::PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_owned())
                .collect()
        });
        if let Some(path) = dropped.into_iter().next() {
            self.studio.request_open(path);
        }
        if ctx.input(|i| i.viewport().close_requested())
            && self.studio.doc.dirty
            && !self.studio.quit_confirmed
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.studio.pending = Some(Pending::Quit);
        }
        if self.studio.quit_confirmed {
            self.studio.remove_autosave();
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        // Only a new title is sent: every viewport command asks for another frame, and sending
        // it each frame kept the app repainting (a core busy) with nothing to show.
        let title = format!("DIACO Studio — {}", self.studio.doc.title());
        if title != self.window_title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.window_title = title;
        }

        let menu_panel = egui::Panel::top("menu").show(ui, |ui| {
            if let Some(command) = menu_bar_ui(ui, &mut self.studio, &mut self.shape, self.tab) {
                self.run_command(command);
            }
            ui.horizontal(|ui| {
                for (tab, label) in [
                    (Tab::Editor, "Editor"),
                    (Tab::Compare, "Compare & teach"),
                    (Tab::Robot, "Robot"),
                ] {
                    let command = Command::ShowTab(tab);
                    let about = command.row().map_or("", |row| row.tooltip);
                    ui.selectable_value(&mut self.tab, tab, label)
                        .on_hover_text(with_keys(ui.ctx(), about, &[command]));
                }
            });
        });
        let screen = ctx.content_rect();
        self.below_menu = egui::Rect::from_min_max(
            egui::pos2(screen.min.x, menu_panel.response.rect.max.y),
            screen.max,
        );
        self.fit_new_map();
        self.apply_presentation(&ctx);
        if self.tab == Tab::Robot {
            // Nothing on the map is hovered while the map is not shown.
            self.studio.hovered = None;
        }
        egui::Panel::bottom("status").show(ui, |ui| {
            if self.tab == Tab::Robot {
                robot_timeline_ui(ui, &mut self.studio);
            } else {
                timeline_ui(ui, &mut self.studio);
            }
            status_bar_ui(
                ui,
                &self.studio,
                self.show_frame_time.then_some(self.frame_ms),
                self.tab != Tab::Robot,
            );
        });
        // Presentation mode gives the compare view's maps the side panel's room.
        let presenting = self.tab == Tab::Compare && self.studio.compare.presentation;
        if !presenting {
            egui::Panel::left("planner")
                .resizable(true)
                .default_size(280.0)
                .show(ui, |ui| match self.tab {
                    Tab::Editor => planner_panel_ui(ui, &mut self.studio),
                    Tab::Compare => {
                        egui::ScrollArea::vertical()
                            .show(ui, |ui| teaching_ui(ui, &mut self.studio));
                    }
                    Tab::Robot => robot_panel_ui(ui, &mut self.studio),
                });
        }
        match self.tab {
            Tab::Editor => self.editor_ui(ui),
            Tab::Compare => {
                egui::CentralPanel::default().show(ui, |ui| {
                    compare_view_ui(ui, &mut self.studio, &mut self.compare_canvases);
                });
                self.slides.shoot(
                    &ctx,
                    frame.wgpu_render_state(),
                    &mut self.studio,
                    &self.compare_canvases.regions,
                );
                if let Some(part) = self.compare_canvases.wanted_slide.take() {
                    self.slides.wanted = Some(part);
                    self.slides.request(&ctx, &mut self.studio);
                }
            }
            Tab::Robot => self.robot_ui(ui),
        }
        self.file_dialog_ui(&ctx);
        self.catch_menu_clicks(&ctx);
        self.slides.write_arrived(&mut self.studio);
        messages_window_ui(&ctx, &self.studio, &mut self.show_messages);
        self.prompts_ui(&ctx);
        let context = CommandContext {
            tab: self.tab,
            studio: &self.studio,
        };
        if let Some(command) = palette_ui(&ctx, &mut self.palette, context) {
            self.run_command(command);
            ctx.request_repaint();
        }

        if self.last_autosave.elapsed() >= AUTOSAVE_EVERY {
            self.studio.autosave();
            self.last_autosave = Instant::now();
        }
        if self.studio.is_busy()
            || self.studio.timeline.playing
            || self.studio.robot.playback.playing
            || (self.tab == Tab::Compare && self.studio.compare.ant_view.playing)
        {
            ctx.request_repaint();
        }
        // An information line goes when its time is up, without waiting for an event.
        if let Some(message) = self.studio.current_message().filter(|m| !m.is_error) {
            ctx.request_repaint_after(INFO_SHOWN.saturating_sub(message.at.elapsed()));
        }
        let elapsed_ms = began.elapsed().as_secs_f32() * 1e3;
        self.frame_ms = if self.frame_ms == 0.0 {
            elapsed_ms
        } else {
            0.9 * self.frame_ms + 0.1 * elapsed_ms
        };
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, SETTINGS_KEY, &Settings::of(self));
    }

    fn on_exit(&mut self) {
        if !self.studio.doc.dirty {
            self.studio.remove_autosave();
        } else {
            self.studio.autosave();
        }
    }
}
