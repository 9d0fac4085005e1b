//! Slides: a part of the compare view (the two maps with their legend and path key, the
//! plots, the statistics) drawn again for the picture alone — by the view's own code, in a
//! context of its own rendered off screen with egui's wgpu renderer, complete (every row of the
//! statistics, unscrolled) and without the hover readouts, hints, tooltips or pointer — and
//! saved as a PNG; or the whole window as it is on screen, from a screenshot.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, Sender};

use super::compare_stats::stats_ui;
use super::compare_view::{CompareCanvases, all_iterations_scale, convergence_ui, maps_ui};
use super::slide_parts::{SlidePart, SlideRegions};
use crate::app::studio::Studio;
use crate::render::animation::{Gif, Palette, delay_cs, palette_samples};
use crate::render::colormap::ValueRange;
use eframe::egui_wgpu;

/// Frames per second of the maps' animation: ten iterations a second, the timeline's
/// default playback speed.
const ANIMATION_FPS: f64 = 10.0;

/// The least and the most height of a slide drawn for itself, in points.
const SLIDE_HEIGHT: std::ops::RangeInclusive<f32> = 120.0..=4000.0;

/// Draws `part` of the compare view into a picture of its own, `size` points large (the
/// statistics as tall as all their rows need), at `pixels_per_point`, with the style of
/// `style`, the maps on `fixed_scale` when given; `render_state` is the app's wgpu device.
pub fn render_part(
    render_state: &egui_wgpu::RenderState,
    style: Arc<egui::Style>,
    pixels_per_point: f32,
    size: egui::Vec2,
    studio: &mut Studio,
    part: SlidePart,
    fixed_scale: Option<ValueRange>,
) -> Result<image::RgbaImage, String> {
    let ctx = egui::Context::default();
    ctx.set_global_style(style);
    let mut canvases = CompareCanvases::default();
    canvases.fixed_scale = fixed_scale;
    let mut draw = |ui: &mut egui::Ui, studio: &mut Studio| match part {
        SlidePart::Maps | SlidePart::MapsAnimation => {
            maps_ui(ui, studio, &mut canvases, false, None);
        }
        SlidePart::Plots => convergence_ui(ui, studio),
        SlidePart::Statistics | SlidePart::Window => stats_ui(ui, studio, true),
    };
    let input = |size: egui::Vec2| {
        let mut input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, size)),
            ..egui::RawInput::default()
        };
        input
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .native_pixels_per_point = Some(pixels_per_point);
        input
    };
    // Every pass's textures (the font atlas first) are kept to upload in order.
    let mut textures = Vec::new();
    let mut run = |size: egui::Vec2, studio: &mut Studio, used: &mut f32| {
        let mut pass = ctx.run_ui(input(size), |ui| {
            egui::CentralPanel::default().show(ui, |ui| {
                draw(ui, studio);
                *used = ui.min_rect().height();
            });
        });
        textures.extend(std::mem::take(&mut pass.textures_delta.set));
        pass.textures_delta.clear();
        pass
    };
    let mut used = 0.0_f32;
    // The statistics take the height all their rows need: measured in a first, tall pass.
    let size = if part == SlidePart::Statistics {
        run(egui::vec2(size.x, *SLIDE_HEIGHT.end()), studio, &mut used);
        egui::vec2(
            size.x,
            (used + 24.0).clamp(*SLIDE_HEIGHT.start(), *SLIDE_HEIGHT.end()),
        )
    } else {
        size
    };
    // A few passes: the first lays out and loads the fonts, the plots fit their bounds on
    // the next.
    let mut output = None;
    for _ in 0..3 {
        output = Some(run(size, studio, &mut used));
    }
    let output = output.ok_or("nothing was drawn")?;
    let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
    let width = (size.x * pixels_per_point).round() as u32;
    let height = (size.y * pixels_per_point).round() as u32;
    crate::render::gpu::check_size(width, height).map_err(|e| e.to_string())?;
    let (device, queue) = (&render_state.device, &render_state.queue);
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let mut renderer =
        egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::default());
    for (id, images) in textures {
        for image in &images {
            renderer.update_texture(device, queue, id, image);
        }
    }
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [width, height],
        pixels_per_point,
    };
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("slide"),
    });
    let buffers = renderer.update_buffers(device, queue, &mut encoder, &jobs, &screen);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("slide"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    {
        let background = ctx.global_style().visuals.panel_fill;
        let [r, g, b, a] = background.to_normalized_gamma_f32();
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("slide"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: f64::from(r),
                            g: f64::from(g),
                            b: f64::from(b),
                            a: f64::from(a),
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                ..Default::default()
            })
            .forget_lifetime();
        renderer.render(&mut pass, &jobs, &screen);
    }
    queue.submit(buffers.into_iter().chain(std::iter::once(encoder.finish())));
    crate::render::gpu::read_texture(device, queue, &texture).map_err(|e| e.to_string())
}

impl MapsAnimation {
    /// Draws one frame: a palette sample while the palette is being made, else the next
    /// iteration into the GIF. True when every iteration is in.
    fn step(
        &mut self,
        ctx: &egui::Context,
        render_state: &egui_wgpu::RenderState,
        studio: &mut Studio,
    ) -> Result<bool, String> {
        let draw = |studio: &mut Studio, iteration: usize| {
            studio.timeline.shown = Some(iteration);
            render_part(
                render_state,
                ctx.global_style(),
                ctx.pixels_per_point(),
                self.size,
                studio,
                SlidePart::MapsAnimation,
                self.scale,
            )
        };
        match &mut self.gif {
            None => {
                let index = self.samples[self.sampled.len()];
                let picture = draw(studio, self.iterations[index])?;
                self.sampled.push(picture);
                if self.sampled.len() == self.samples.len() {
                    let (width, height) = self.sampled[0].dimensions();
                    let palette = Palette::from_samples(&self.sampled);
                    self.gif = Some(Gif::new(width, height, delay_cs(ANIMATION_FPS), palette)?);
                    self.sampled = Vec::new();
                }
                Ok(false)
            }
            Some(_) => {
                let picture = draw(studio, self.iterations[self.next])?;
                if let Some(gif) = &mut self.gif {
                    gif.push(&picture)?;
                }
                self.next += 1;
                Ok(self.next == self.iterations.len())
            }
        }
    }
}

/// A screenshot on its way: the window's pixels, where to cut and where to write.
struct Shot {
    image: Arc<egui::ColorImage>,
    region: egui::Rect,
    pixels_per_point: f32,
    out: PathBuf,
}

/// The maps' animation being made, one frame of the app at a time (so the window stays live
/// and Esc cancels): first the sample frames the GIF's palette is made from, then every
/// iteration in turn.
struct MapsAnimation {
    out: PathBuf,
    /// The size of the maps on screen, points.
    size: egui::Vec2,
    /// The iterations shown, 1-based.
    iterations: Vec<usize>,
    /// The indices in `iterations` of the palette's sample frames.
    samples: Vec<usize>,
    sampled: Vec<image::RgbaImage>,
    gif: Option<Gif>,
    /// The next index in `iterations` to draw into the GIF.
    next: usize,
    /// The timeline's shown iteration before the export, given back after it.
    shown_before: Option<usize>,
    /// The colour range of all iterations, which every frame is drawn on.
    scale: Option<ValueRange>,
}

/// The slide exports of the app: the part asked for (until its file is chosen), the part
/// whose file was chosen (shot on the next frame, once the menu that asked has closed), and
/// the screenshots the integration sends back.
pub struct SlideShots {
    /// The part whose file is being chosen (the in-app dialog answers over later frames).
    pub wanted: Option<SlidePart>,
    /// The part and its file, to shoot on the next frame.
    chosen: Option<(SlidePart, PathBuf)>,
    sender: Sender<Shot>,
    shots: Receiver<Shot>,
    animation: Option<MapsAnimation>,
}

impl Default for SlideShots {
    fn default() -> Self {
        let (sender, shots) = mpsc::channel();
        Self {
            wanted: None,
            chosen: None,
            sender,
            shots,
            animation: None,
        }
    }
}

impl SlideShots {
    /// Asks for the file of the wanted part; once it is chosen, the next frame is shot (see
    /// [`SlideShots::shoot`]).
    pub fn request(&mut self, ctx: &egui::Context, studio: &mut Studio) {
        let Some(part) = self.wanted else {
            return;
        };
        let suggested = PathBuf::from(format!("{}.{}", part.file_stem(), part.extension()));
        let picked = if part == SlidePart::MapsAnimation {
            studio.pick_animation_file(&suggested)
        } else {
            studio.pick_slide_file(&suggested)
        };
        let Some(out) = picked else {
            return;
        };
        self.wanted = None;
        self.chosen = Some((part, out));
        ctx.request_repaint();
    }

    /// Writes the part chosen on an earlier frame: drawn for itself at the size it has on
    /// screen ([`render_part`], with `render_state`), or for the whole window, a screenshot
    /// of this frame.
    pub fn shoot(
        &mut self,
        ctx: &egui::Context,
        render_state: Option<&egui_wgpu::RenderState>,
        studio: &mut Studio,
        regions: &SlideRegions,
    ) {
        if let (Some(render_state), Some(_)) = (render_state, &self.animation) {
            self.animate(ctx, render_state, studio);
        }
        let Some((part, out)) = self.chosen.take() else {
            return;
        };
        let Some(region) = regions.of(part) else {
            studio.fail("That part of the compare view is not shown: nothing to export");
            return;
        };
        if part != SlidePart::Window {
            let Some(render_state) = render_state else {
                studio
                    .fail("Slides are drawn with the GPU renderer, which this window does not use");
                return;
            };
            if part == SlidePart::MapsAnimation {
                self.start_animation(ctx, studio, out, region.size());
                return;
            }
            let picture = render_part(
                render_state,
                ctx.global_style(),
                ctx.pixels_per_point(),
                region.size(),
                studio,
                part,
                None,
            );
            match picture {
                Ok(picture) => studio.write_png(&out, &picture),
                Err(error) => studio.fail(format!("Could not draw the slide: {error}")),
            }
            return;
        }
        let sender = self.sender.clone();
        let pixels_per_point = ctx.pixels_per_point();
        ctx.request_screenshot(move |image| {
            // The app is gone when this fails; then there is nobody to tell.
            let _ = sender.send(Shot {
                image,
                region,
                pixels_per_point,
                out,
            });
        });
    }

    /// Starts the maps' animation into `out`: every iteration both runs have, at `size`.
    fn start_animation(
        &mut self,
        ctx: &egui::Context,
        studio: &mut Studio,
        out: PathBuf,
        size: egui::Vec2,
    ) {
        let available = studio.snapshots_available();
        if available == 0 {
            studio.fail("Run the comparison first: there are no iterations to animate");
            return;
        }
        let iterations: Vec<usize> = (1..=available).collect();
        self.animation = Some(MapsAnimation {
            out,
            size,
            samples: palette_samples(iterations.len()),
            iterations,
            sampled: Vec::new(),
            gif: None,
            next: 0,
            shown_before: studio.timeline.shown,
            scale: all_iterations_scale(studio),
        });
        studio.timeline.playing = false;
        ctx.request_repaint();
    }

    /// Draws the next frame of the maps' animation (or ends it: done, cancelled with Esc, or
    /// failed), and shows how far it is.
    fn animate(
        &mut self,
        ctx: &egui::Context,
        render_state: &egui_wgpu::RenderState,
        studio: &mut Studio,
    ) {
        let Some(animation) = &mut self.animation else {
            return;
        };
        if ctx.input(|i| i.key_pressed(egui::Key::Escape)) {
            self.end_animation(studio);
            studio.inform("Animation cancelled: nothing was written");
            return;
        }
        let step = animation.step(ctx, render_state, studio);
        // The palette's samples are drawn first, then every frame.
        let total = animation.samples.len() + animation.iterations.len();
        let done = if animation.gif.is_some() {
            animation.samples.len() + animation.next
        } else {
            animation.sampled.len()
        };
        match step {
            Ok(false) => {
                egui::Area::new(egui::Id::unique("animation-progress"))
                    .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 48.0))
                    .show(ctx, |ui| {
                        egui::Frame::popup(ui.style()).show(ui, |ui| {
                            ui.label(format!(
                                "Exporting the maps as a GIF of {} iterations (Esc cancels)",
                                animation.iterations.len()
                            ));
                            ui.add(
                                egui::ProgressBar::new(done as f32 / total as f32)
                                    .show_percentage(),
                            );
                        });
                    });
                ctx.request_repaint();
                return;
            }
            Ok(true) => {}
            Err(reason) => {
                self.end_animation(studio);
                studio.fail(format!("The animation was not written: {reason}"));
                return;
            }
        }
        if let Some(MapsAnimation {
            out,
            gif: Some(gif),
            ..
        }) = self.end_animation(studio)
        {
            studio.write_gif(&out, gif);
        }
    }

    /// Ends the maps' animation, giving the timeline back the iteration it showed before.
    fn end_animation(&mut self, studio: &mut Studio) -> Option<MapsAnimation> {
        let animation = self.animation.take()?;
        studio.timeline.shown = animation.shown_before;
        Some(animation)
    }

    /// Writes the screenshots that came back, each cut to its part.
    pub fn write_arrived(&mut self, studio: &mut Studio) {
        while let Ok(shot) = self.shots.try_recv() {
            let bounds = egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(shot.image.width() as f32, shot.image.height() as f32)
                    / shot.pixels_per_point,
            );
            let region = shot.region.intersect(bounds);
            if !region.is_positive() {
                studio.fail("The part to export lies outside the window");
                continue;
            }
            let cut = shot.image.region(&region, Some(shot.pixels_per_point));
            let [width, height] = cut.size;
            let bytes: Vec<u8> = cut
                .pixels
                .iter()
                .flat_map(egui::Color32::to_srgba_unmultiplied)
                .collect();
            match image::RgbaImage::from_raw(width as u32, height as u32, bytes) {
                Some(picture) => studio.write_png(&shot.out, &picture),
                None => studio.fail("The screenshot had an unexpected size"),
            }
        }
    }
}
