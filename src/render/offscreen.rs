//! Pictures without a window: one [`Offscreen`] holds the device, the 3D and map pipelines and
//! the 3D targets, and renders any number of frames with them (a sequence resizes nothing and
//! recreates nothing between frames).

use image::RgbaImage;

use super::camera::Camera;
use super::gpu::{Gpu, RenderError, check_size, checked, read_texture};
use super::layers::MapScene;
use super::map_gpu::MapRenderer;
use super::map_shapes::CellScale;
use super::mesh;
use super::scene_renderer::{SceneRenderer, SceneTargets, frame_globals};
use super::scene3d::Scene3d;

/// A headless renderer.
pub struct Offscreen {
    gpu: Gpu,
    scene: SceneRenderer,
    map: MapRenderer,
    targets: Option<SceneTargets>,
}

impl std::fmt::Debug for Offscreen {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Offscreen").field("gpu", &self.gpu).finish()
    }
}

impl Offscreen {
    /// Opens the device (see [`Gpu::new`]) and creates the pipelines.
    pub fn new() -> Result<Self, RenderError> {
        let gpu = Gpu::new()?;
        let (scene, map) = checked(&gpu.device, || {
            (
                SceneRenderer::new(&gpu.device, gpu.msaa_samples),
                MapRenderer::new(&gpu.device),
            )
        })?;
        Ok(Self {
            gpu,
            scene,
            map,
            targets: None,
        })
    }

    /// The device in use.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The 3D scene seen by `camera` as a `width × height` picture.
    pub fn render_scene(
        &mut self,
        scene: &Scene3d,
        camera: &Camera,
        size: [u32; 2],
    ) -> Result<RgbaImage, RenderError> {
        check_size(size[0], size[1])?;
        let mesh = mesh::build(scene, &camera.pixel_scale(scene, size[1]));
        let Self {
            gpu,
            scene: renderer,
            targets,
            ..
        } = self;
        let device = &gpu.device;
        checked(device, || {
            let targets = match targets {
                Some(t) if t.size() == size => t,
                _ => targets.insert(SceneTargets::new(device, size, renderer.samples())),
            };
            renderer.upload(
                device,
                &gpu.queue,
                &mesh,
                &frame_globals(scene, camera, size),
            );
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("scene frame"),
            });
            renderer.encode(&mut encoder, targets);
            gpu.queue.submit([encoder.finish()]);
            read_texture(device, &gpu.queue, targets.texture())
        })?
    }

    /// The map picture of `scene` at `scale` (pixels per cell, or cells per pixel), drawn on
    /// the GPU.
    pub fn render_map(
        &self,
        scene: &MapScene,
        scale: impl Into<CellScale>,
    ) -> Result<RgbaImage, RenderError> {
        let scale = scale.into();
        checked(&self.gpu.device, || {
            self.map
                .render(&self.gpu.device, &self.gpu.queue, scene, scale)
        })?
    }
}
