//! The map picture on wgpu (`shaders/map.wgsl`): every [`Shape`] of
//! [`super::map_shapes`] becomes one instance, a quad of two triangles whose fragment shader
//! applies the CPU rasteriser's coverage rule, blended in the same 8-bit non-sRGB space. So
//! `diaco render-map` draws the very picture of [`super::raster::rasterise`].

use image::RgbaImage;

use super::gpu::{check_size, color_texture, f32_bytes, read_texture};
use super::layers::MapScene;
use super::map_shapes::{CellScale, MapLayout, Shape, shapes};

/// The colour format of map pictures: not sRGB, so blending matches the CPU's.
pub const MAP_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The shader source.
pub const SHADER: &str = include_str!("../../shaders/map.wgsl");
/// Floats per instance: geometry (4), parameters (4), colour (4).
const FLOATS_PER_SHAPE: usize = 12;

/// The map pipeline and its uniform buffer.
pub struct MapRenderer {
    pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
}

/// A shape as instance data.
fn instance(shape: &Shape, out: &mut Vec<f32>) {
    let (geometry, params, color) = match *shape {
        Shape::Rect { min, max, color } => (
            [min[0] as f32, min[1] as f32, max[0] as f32, max[1] as f32],
            [0.0, 0.0, 0.0, 0.0],
            color,
        ),
        Shape::Capsule {
            a,
            b,
            half_width,
            color,
        } => (
            [a[0] as f32, a[1] as f32, b[0] as f32, b[1] as f32],
            [half_width as f32, 1.0, 0.0, 0.0],
            color,
        ),
    };
    out.extend_from_slice(&geometry);
    out.extend_from_slice(&params);
    out.extend(color.map(|c| f32::from(c) / 255.0));
}

impl MapRenderer {
    /// Creates the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("map.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("map globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(16),
                },
                count: None,
            }],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("map globals"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("map globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("map"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("map"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: (FLOATS_PER_SHAPE * 4) as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: MAP_FORMAT,
                    // Colour over what is below by alpha; the picture stays opaque.
                    blend: Some(wgpu::BlendState {
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::SrcAlpha,
                            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::Zero,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            pipeline,
            globals,
            globals_group,
        }
    }

    /// Draws `scene` at `scale` (pixels per cell, clamped as the CPU rasteriser does, or cells
    /// per pixel) and reads the picture back.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &MapScene,
        scale: impl Into<CellScale>,
    ) -> Result<RgbaImage, super::gpu::RenderError> {
        let layout = MapLayout::new(scene, scale);
        check_size(layout.width_px, layout.height_px)?;
        let size = [layout.width_px, layout.height_px];
        let target = color_texture(device, "map picture", size, MAP_FORMAT, 1);
        let view = target.create_view(&wgpu::TextureViewDescriptor::default());
        let shapes = shapes(scene, &layout);
        let mut floats = Vec::with_capacity(shapes.len() * FLOATS_PER_SHAPE);
        for shape in &shapes {
            instance(shape, &mut floats);
        }
        let instances = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("map shapes"),
            size: (floats.len() as u64 * 4).max(16),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&instances, 0, &f32_bytes(&floats));
        let size_px = [size[0] as f32, size[1] as f32, 0.0, 0.0];
        queue.write_buffer(&self.globals, 0, &f32_bytes(&size_px));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("map picture"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("map picture"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..wgpu::RenderPassDescriptor::default()
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.globals_group, &[]);
            pass.set_vertex_buffer(0, instances.slice(..));
            pass.draw(0..6, 0..shapes.len() as u32);
        }
        queue.submit([encoder.finish()]);
        read_texture(device, queue, &target)
    }
}
