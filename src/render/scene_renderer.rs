//! The 3D scene on wgpu (`shaders/scene.wgsl`): a shadow-map pass from the light, then the lit
//! pass from the camera into multisampled colour and depth targets resolved into one texture.
//! The same [`SceneRenderer`] serves the command line (see [`super::offscreen`]) and the app
//! (see [`super::egui_view`]); it only records into the encoder it is given.

use glam::{DVec3, Mat4};

use super::camera::Camera;
use super::gpu::{
    COLOR_FORMAT, DEPTH_FORMAT, color_texture, f32_bytes, texture_2d, texture_sampler_layout,
};
use super::mesh::{FLOATS_PER_VERTEX, Mesh, linear};
use super::scene3d::Scene3d;

/// The shader source.
pub const SHADER: &str = include_str!("../../shaders/scene.wgsl");

/// Side of the square shadow map, texels.
const SHADOW_MAP_PX: u32 = 2048;
/// Direction towards the light (from the south-west, high), before normalising.
const LIGHT_FROM: [f64; 3] = [-0.45, -0.6, 1.0];
/// Share of the light that reaches surfaces facing away from it.
const AMBIENT: f32 = 0.38;
/// How dark shadows are (0 none, 1 black beyond the ambient term).
const SHADOW_DARKNESS: f32 = 0.75;
/// The sky behind the scene.
const SKY: [u8; 4] = [214, 224, 236, 255];
/// Bytes of the uniform block: two matrices and two vectors.
const GLOBALS_BYTES: u64 = (16 + 16 + 4 + 4) * 4;

/// Colour and depth targets of one view, multisampled where the renderer is, and the
/// single-sample texture they resolve into (the picture).
pub struct SceneTargets {
    size: [u32; 2],
    msaa_view: Option<wgpu::TextureView>,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl SceneTargets {
    /// Targets of `size` pixels with `samples` samples per pixel.
    pub fn new(device: &wgpu::Device, size: [u32; 2], samples: u32) -> Self {
        let resolved = color_texture(device, "scene colour", size, COLOR_FORMAT, 1);
        let msaa_view = (samples > 1).then(|| {
            color_texture(device, "scene colour (MSAA)", size, COLOR_FORMAT, samples)
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth = depth_texture(device, "scene depth", size, samples);
        Self {
            size,
            msaa_view,
            resolved_view: resolved.create_view(&wgpu::TextureViewDescriptor::default()),
            resolved,
            depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
        }
    }

    /// The size in pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The resolved picture.
    pub fn texture(&self) -> &wgpu::Texture {
        &self.resolved
    }

    /// A view of the resolved picture, for sampling.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.resolved_view
    }
}

fn depth_texture(
    device: &wgpu::Device,
    label: &str,
    size: [u32; 2],
    samples: u32,
) -> wgpu::Texture {
    let usage = if samples > 1 {
        wgpu::TextureUsages::RENDER_ATTACHMENT
    } else {
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
    };
    texture_2d(device, label, size, DEPTH_FORMAT, samples, usage)
}

/// The uniform block of the scene shader for `camera` on `scene` in a `width × height` view:
/// the camera's and the light's view-projection, the light direction, the shading constants.
pub fn frame_globals(scene: &Scene3d, camera: &Camera, [width, height]: [u32; 2]) -> Vec<f32> {
    let aspect = f64::from(width) / f64::from(height.max(1));
    let light = DVec3::from_array(LIGHT_FROM).normalize();
    // The shadow map covers what the camera frames: the map, or the near part of it.
    let (_, target) = camera.eye_and_target(scene);
    let radius = (scene.radius_m() + 1.0).min((camera.distance_m * 1.2).max(3.0));
    let centre = DVec3::new(target.x, target.y, 0.0);
    let reach = radius + 5.0;
    let light_view = glam::camera::rh::view::look_at_mat4(
        (centre + light * reach).as_vec3(),
        centre.as_vec3(),
        glam::Vec3::Z,
    );
    let depth_range = 2.0 * reach;
    let light_proj = glam::camera::rh::proj::directx::orthographic(
        -radius as f32,
        radius as f32,
        -radius as f32,
        radius as f32,
        0.0,
        depth_range as f32,
    );
    let light_view_proj: Mat4 = light_proj * light_view;
    let mut out = Vec::with_capacity((GLOBALS_BYTES / 4) as usize);
    out.extend_from_slice(&camera.view_proj(scene, aspect).to_cols_array());
    out.extend_from_slice(&light_view_proj.to_cols_array());
    out.extend_from_slice(&[light.x as f32, light.y as f32, light.z as f32, 0.0]);
    out.extend_from_slice(&[AMBIENT, SHADOW_DARKNESS, 0.0, 1.0 / depth_range as f32]);
    out
}

/// The scene's pipelines, uniform and vertex buffers and shadow map.
pub struct SceneRenderer {
    samples: u32,
    pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    shadow_group: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    vertices: Option<wgpu::Buffer>,
    vertex_count: u32,
    casters_from: u32,
}

impl SceneRenderer {
    /// Creates the pipelines for targets with `samples` samples per pixel.
    pub fn new(device: &wgpu::Device, samples: u32) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(GLOBALS_BYTES),
                },
                count: None,
            }],
        });
        let shadow_layout = texture_sampler_layout(
            device,
            "scene shadow map",
            wgpu::TextureSampleType::Depth,
            wgpu::SamplerBindingType::Comparison,
        );
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene globals"),
            size: GLOBALS_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let shadow_view = depth_texture(device, "shadow map", [SHADOW_MAP_PX; 2], 1)
            .create_view(&wgpu::TextureViewDescriptor::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow map"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..wgpu::SamplerDescriptor::default()
        });
        let shadow_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene shadow map"),
            layout: &shadow_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&shadow_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: (FLOATS_PER_VERTEX * 4) as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        };
        let primitive = wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..wgpu::PrimitiveState::default()
        };
        let depth = |bias: wgpu::DepthBiasState| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: wgpu::StencilState::default(),
                bias,
            })
        };
        let main_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&globals_layout), Some(&shadow_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("scene"),
            layout: Some(&main_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(vertex_layout.clone())],
            },
            primitive,
            depth_stencil: depth(wgpu::DepthBiasState::default()),
            multisample: wgpu::MultisampleState {
                count: samples,
                ..wgpu::MultisampleState::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("scene shadow"),
                bind_group_layouts: &[Some(&globals_layout)],
                immediate_size: 0,
            });
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("scene shadow"),
            layout: Some(&shadow_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_shadow"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(vertex_layout)],
            },
            primitive,
            depth_stencil: depth(wgpu::DepthBiasState {
                constant: 2,
                slope_scale: 2.0,
                clamp: 0.0,
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        Self {
            samples,
            pipeline,
            shadow_pipeline,
            globals,
            globals_group,
            shadow_group,
            shadow_view,
            vertices: None,
            vertex_count: 0,
            casters_from: 0,
        }
    }

    /// Samples per pixel of the targets this renderer draws into.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Uploads the triangles of `mesh` and the uniform block of [`frame_globals`].
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &Mesh,
        globals: &[f32],
    ) {
        queue.write_buffer(&self.globals, 0, &f32_bytes(globals));
        let bytes = f32_bytes(&mesh.floats);
        let needed = (bytes.len() as u64).max(4);
        let fits = self.vertices.as_ref().is_some_and(|b| b.size() >= needed);
        if !fits {
            self.vertices = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("scene vertices"),
                size: needed.next_power_of_two(),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.vertices {
            queue.write_buffer(buffer, 0, &bytes);
        }
        self.vertex_count = mesh.vertex_count();
        self.casters_from = mesh.casters_from.min(self.vertex_count);
    }

    /// Records the shadow pass and the scene pass of the last upload into `targets`.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, targets: &SceneTargets) {
        let Some(vertices) = &self.vertices else {
            return;
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene shadow"),
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                ..wgpu::RenderPassDescriptor::default()
            });
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &self.globals_group, &[]);
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.draw(self.casters_from..self.vertex_count, 0..1);
        }
        let [r, g, b, a] = linear(SKY).map(f64::from);
        let (view, resolve_target) = match &targets.msaa_view {
            Some(msaa) => (msaa, Some(&targets.resolved_view)),
            None => (&targets.resolved_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            ..wgpu::RenderPassDescriptor::default()
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.globals_group, &[]);
        pass.set_bind_group(1, &self.shadow_group, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.draw(0..self.vertex_count, 0..1);
    }
}
