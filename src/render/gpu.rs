//! The headless wgpu device and what every offscreen picture needs: colour and depth targets
//! (multisampled where the adapter allows), GPU errors turned into [`RenderError`]s instead of
//! panics, and the padded copy of a texture back into an [`RgbaImage`].
//!
//! One [`Gpu`] per process: creating it (instance, adapter, device) is the slow part, so the
//! command line makes it once and renders every frame of a sequence with it.

use std::future::Future;
use std::sync::Arc;
use std::task::{Context, Poll, Wake, Waker};
use std::time::Duration;

use image::RgbaImage;

/// The largest picture side in pixels (wgpu's default texture limit).
pub const MAX_SIDE_PX: u32 = 8192;

/// How long a frame may take on the GPU before we give up (software rasterisers are slow, but
/// not this slow).
const WAIT_TIMEOUT: Duration = Duration::from_secs(60);

/// Why a picture could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter (GPU or software rasteriser) was found.
    #[error(
        "no graphics adapter found ({0}); install a Vulkan driver, e.g. lavapipe: apt-get install mesa-vulkan-drivers libvulkan1, and set WGPU_BACKEND=vulkan"
    )]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the graphics adapter {adapter} refused a device: {reason}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// Why.
        reason: String,
    },
    /// A requested picture size is zero or too large.
    #[error("picture size {width}×{height} is outside 1..={MAX_SIDE_PX} pixels per side")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// The GPU reported an error while rendering or reading back.
    #[error("rendering failed on the GPU: {0}")]
    Gpu(String),
}

/// The colour format of the 3D targets: sRGB, so lighting is computed in linear light.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The depth format of the 3D targets and of the shadow map.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The samples per pixel of the 3D scene on `adapter`: 4 where both target formats support
/// 4× MSAA, else 1.
pub fn scene_samples(adapter: &wgpu::Adapter) -> u32 {
    let supported = [COLOR_FORMAT, DEPTH_FORMAT].iter().all(|&format| {
        adapter
            .get_texture_format_features(format)
            .flags
            .sample_count_supported(4)
    });
    if supported { 4 } else { 1 }
}

/// Runs a future to completion on this thread (wgpu's native futures resolve at once or after
/// a device poll, so parking until woken is enough).
pub fn block_on<F: Future>(future: F) -> F::Output {
    struct Unpark(std::thread::Thread);
    impl Wake for Unpark {
        fn wake(self: Arc<Self>) {
            self.0.unpark();
        }
    }
    let mut future = std::pin::pin!(future);
    let waker = Waker::from(Arc::new(Unpark(std::thread::current())));
    let mut context = Context::from_waker(&waker);
    loop {
        if let Poll::Ready(value) = future.as_mut().poll(&mut context) {
            return value;
        }
        std::thread::park();
    }
}

/// Checks a picture size against `1..=MAX_SIDE_PX`.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if (1..=MAX_SIDE_PX).contains(&width) && (1..=MAX_SIDE_PX).contains(&height) {
        Ok(())
    } else {
        Err(RenderError::Size { width, height })
    }
}

/// Runs `work` inside a validation and an out-of-memory error scope and returns the first
/// error either caught, so a GPU error never panics.
pub fn checked<T>(device: &wgpu::Device, work: impl FnOnce() -> T) -> Result<T, RenderError> {
    let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let value = work();
    let validation = block_on(validation.pop());
    let memory = block_on(memory.pop());
    match validation.or(memory) {
        Some(error) => Err(RenderError::Gpu(error.to_string())),
        None => Ok(value),
    }
}

/// A headless device and queue.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is (name, backend, driver).
    pub info: wgpu::AdapterInfo,
    /// The largest of 4 and 1 samples the adapter supports for the 3D colour and depth targets.
    pub msaa_samples: u32,
}

impl std::fmt::Debug for Gpu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpu")
            .field("adapter", &self.info.name)
            .field("backend", &self.info.backend)
            .field("msaa_samples", &self.msaa_samples)
            .finish()
    }
}

impl Gpu {
    /// Opens the adapter that `WGPU_BACKEND`, `WGPU_ADAPTER_NAME` and `WGPU_POWER_PREF` choose
    /// (any adapter when they are unset) and a device on it.
    pub fn new() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            ..wgpu::RequestAdapterOptions::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let (device, queue) = block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("diaco render"),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        let msaa_samples = scene_samples(&adapter) == 4;
        Ok(Self {
            device,
            queue,
            info,
            msaa_samples: if msaa_samples { 4 } else { 1 },
        })
    }

    /// A one-line description of the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn describe(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }
}

/// A colour texture of `format` that can be drawn into, copied out and sampled.
pub fn color_texture(
    device: &wgpu::Device,
    label: &str,
    size: [u32; 2],
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> wgpu::Texture {
    let usage = if sample_count > 1 {
        wgpu::TextureUsages::RENDER_ATTACHMENT
    } else {
        wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING
    };
    texture_2d(device, label, size, format, sample_count, usage)
}

/// A bind group layout of one 2D texture (binding 0) and its sampler (binding 1), both read by
/// the fragment stage.
pub fn texture_sampler_layout(
    device: &wgpu::Device,
    label: &str,
    sample_type: wgpu::TextureSampleType,
    sampler: wgpu::SamplerBindingType,
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(sampler),
                count: None,
            },
        ],
    })
}

/// A 2D texture of `width × height` pixels with one mip level.
pub fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    [width, height]: [u32; 2],
    format: wgpu::TextureFormat,
    sample_count: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The bytes of a 4-byte-per-pixel texture, row padding removed.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<RgbaImage, RenderError> {
    let (width, height) = (texture.width(), texture.height());
    let row_bytes = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let padded_row_bytes = row_bytes.div_ceil(align) * align;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded_row_bytes) * u64::from(height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("readback"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row_bytes),
                rows_per_image: None,
            },
        },
        texture.size(),
    );
    let submission = queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        // The receiver waits below; if it is gone there is no one to tell.
        let _ = sender.send(result);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(WAIT_TIMEOUT),
        })
        .map_err(|e| RenderError::Gpu(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| RenderError::Gpu(e.to_string()))?
        .map_err(|e| RenderError::Gpu(e.to_string()))?;
    let bytes = {
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        mapped
            .chunks_exact(padded_row_bytes as usize)
            .flat_map(|row| &row[..row_bytes as usize])
            .copied()
            .collect::<Vec<u8>>()
    };
    buffer.unmap();
    RgbaImage::from_raw(width, height, bytes)
        .ok_or_else(|| RenderError::Gpu("the read-back picture has the wrong size".to_owned()))
}

/// Native-endian bytes of `f32`s, for vertex, instance and uniform buffers.
pub fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_ne_bytes()).collect()
}

/// Encodes a picture as PNG and writes it to `path` atomically.
pub fn write_png(
    path: &std::path::Path,
    image: &RgbaImage,
) -> Result<(), crate::file_error::FileError> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| crate::file_error::FileError::whole(path, e.to_string()))?;
    crate::fsutil::write_atomic(path, &bytes)
        .map_err(|e| crate::file_error::FileError::io(path, &e))
}
