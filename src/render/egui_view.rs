//! The 3D scene inside egui (the app's Robot tab): the same [`SceneRenderer`] as the command
//! line, drawn through an `egui_wgpu` paint callback, with mouse control of a [`Camera`].
//!
//! egui's render pass has no depth buffer, so each view renders into its own colour and depth
//! targets in [`CallbackTrait::prepare`] (recorded into egui's encoder) and only composites the
//! resolved picture in [`CallbackTrait::paint`] with one full-screen triangle
//! (`shaders/composite.wgsl`). GPU resources live in egui's `callback_resources`, never in UI
//! state; one set of targets per view id, resized with the view.
//!
//! Wiring it into an app:
//!
//! ```ignore
//! // At app creation (NativeOptions::multisampling is 0 unless the app sets it):
//! let has_3d = diaco::render::egui_view::install(cc, 0);
//!
//! // In the app state: the scene (plain data) and the camera.
//! let mut scene = Scene3d::new(&map, &path_cells);
//! let mut camera = Camera::overview(&scene);
//!
//! // Every frame, in the tab's UI (the app's widget around it, with the mouse on the
//! // camera, is `app::ui::scene_view`):
//! scene.show(&robot, motion, t_s);        // the robot and the trail at time t
//! let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
//! let drawn = paint_scene(ui, rect, response.id, &scene, &camera);
//! ```
//!
//! Without wgpu (`install` returned `false`) [`paint_scene`] draws nothing and says so.

use std::collections::HashMap;

use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor, wgpu};

use super::camera::Camera;
use super::gpu::{MAX_SIDE_PX, texture_sampler_layout};
use super::mesh::{self, Mesh};
use super::scene_renderer::{SceneRenderer, SceneTargets, frame_globals};
use super::scene3d::Scene3d;

/// The composite shader source.
pub const COMPOSITE_SHADER: &str = include_str!("../../shaders/composite.wgsl");

/// The key under which [`install`] records that the 3D view can draw.
fn installed_key() -> egui::Id {
    egui::Id::unique("diaco-scene-view-installed")
}

/// Everything the 3D views need on the GPU, kept in egui's callback resources.
struct SceneViewResources {
    composite: wgpu::RenderPipeline,
    composite_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    samples: u32,
    views: HashMap<egui::Id, View>,
}

/// One view's renderer, targets and composite bind group.
struct View {
    renderer: SceneRenderer,
    targets: Option<(SceneTargets, wgpu::BindGroup)>,
}

/// Sets the 3D view up on the app's wgpu renderer (`cc.wgpu_render_state`).
/// `egui_msaa_samples` is the app's `NativeOptions::multisampling` (0 by default). Returns
/// whether the view can draw: `false` when the app runs without wgpu.
pub fn install(cc: &eframe::CreationContext<'_>, egui_msaa_samples: u32) -> bool {
    let Some(render_state) = &cc.wgpu_render_state else {
        return false;
    };
    let device = &render_state.device;
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("composite.wgsl"),
        source: wgpu::ShaderSource::Wgsl(COMPOSITE_SHADER.into()),
    });
    let composite_layout = texture_sampler_layout(
        device,
        "scene composite",
        wgpu::TextureSampleType::Float { filterable: true },
        wgpu::SamplerBindingType::Filtering,
    );
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("scene composite"),
        bind_group_layouts: &[Some(&composite_layout)],
        immediate_size: 0,
    });
    let format = render_state.target_format;
    let composite = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("scene composite"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState {
            count: egui_msaa_samples.max(1),
            ..wgpu::MultisampleState::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some(if format.is_srgb() {
                "fs_linear"
            } else {
                "fs_gamma"
            }),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("scene composite"),
        ..wgpu::SamplerDescriptor::default()
    });
    let samples = super::gpu::scene_samples(&render_state.adapter);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(SceneViewResources {
            composite,
            composite_layout,
            sampler,
            samples,
            views: HashMap::new(),
        });
    cc.egui_ctx
        .data_mut(|data| data.insert_temp(installed_key(), true));
    true
}

/// Paints `scene` through `camera` into `rect` of the `ui` as the view `id` (one set of GPU
/// targets per id). Returns `false`, painting nothing, when [`install`] found no wgpu.
pub fn paint_scene(
    ui: &egui::Ui,
    rect: egui::Rect,
    id: egui::Id,
    scene: &Scene3d,
    camera: &Camera,
) -> bool {
    let installed = ui
        .ctx()
        .data(|data| data.get_temp::<bool>(installed_key()))
        .unwrap_or(false);
    if !installed {
        return false;
    }
    let pixels_per_point = ui.ctx().pixels_per_point();
    let side = |points: f32| ((points * pixels_per_point).round() as u32).clamp(1, MAX_SIDE_PX);
    let size = [side(rect.width()), side(rect.height())];
    // The markers' and lines' floors are in points, as the rest of the UI.
    let pixels = camera.pixel_scale(scene, side(rect.height() / pixels_per_point));
    let callback = SceneCallback {
        id,
        globals: frame_globals(scene, camera, size),
        mesh: mesh::build(scene, &pixels),
        size,
    };
    ui.painter()
        .add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    true
}

/// One frame of one view: its triangles and uniforms, made on the UI thread.
struct SceneCallback {
    id: egui::Id,
    mesh: Mesh,
    globals: Vec<f32>,
    size: [u32; 2],
}

impl CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(resources) = callback_resources.get_mut::<SceneViewResources>() else {
            return Vec::new();
        };
        let samples = resources.samples;
        let view = resources.views.entry(self.id).or_insert_with(|| View {
            renderer: SceneRenderer::new(device, samples),
            targets: None,
        });
        if view
            .targets
            .as_ref()
            .is_none_or(|(targets, _)| targets.size() != self.size)
        {
            let targets = SceneTargets::new(device, self.size, samples);
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("scene composite"),
                layout: &resources.composite_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(targets.view()),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&resources.sampler),
                    },
                ],
            });
            view.targets = Some((targets, group));
        }
        view.renderer
            .upload(device, queue, &self.mesh, &self.globals);
        if let Some((targets, _)) = &view.targets {
            view.renderer.encode(egui_encoder, targets);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &CallbackResources,
    ) {
        let Some(resources) = callback_resources.get::<SceneViewResources>() else {
            return;
        };
        let Some((_, group)) = resources
            .views
            .get(&self.id)
            .and_then(|view| view.targets.as_ref())
        else {
            return;
        };
        render_pass.set_pipeline(&resources.composite);
        render_pass.set_bind_group(0, group, &[]);
        render_pass.draw(0..3, 0..1);
    }
}
