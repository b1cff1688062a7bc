//! Rendering without a window: a headless wgpu device, a frame read back to RGBA, a PNG.
//!
//! Any adapter will do, a software one included (lavapipe's `llvmpipe` on a machine without a
//! GPU): a hardware adapter is tried first, then the fallback adapter.

use super::draw_list::DrawList;
use super::gpu::{supported_sample_count, SceneRenderer, Target, COLOUR_FORMAT};
use std::path::Path;

/// An error of the graphics stack or the file system, kept as the source.
type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// Why offscreen rendering failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No wgpu adapter (no Vulkan/GL driver, not even a software one); the source is the last
    /// adapter request's error.
    #[error("no graphics adapter found (install a Vulkan driver, e.g. mesa-vulkan-drivers for lavapipe)")]
    NoAdapter {
        #[source]
        source: Option<wgpu::RequestAdapterError>,
    },
    /// The adapter would not open a device with the limits asked for.
    #[error("could not open the graphics device on {adapter}")]
    NoDevice {
        adapter: String,
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// Copying the rendered frame back to the CPU failed at `stage`.
    #[error("reading the rendered frame back failed ({stage})")]
    Readback {
        stage: &'static str,
        #[source]
        source: BoxError,
    },
    #[error("image size {width}×{height} px is out of range: 1 to {max} px per side")]
    BadSize { width: u32, height: u32, max: u32 },
    /// Creating or encoding the PNG file failed.
    #[error("writing {path}")]
    Png {
        path: String,
        #[source]
        source: BoxError,
    },
}

/// A headless device with the scene renderer.
pub struct Headless {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
    renderer: SceneRenderer,
    /// The last target, reused while the size stays the same.
    target: Option<Target>,
    max_side: u32,
}

/// A rendered frame: tightly packed 8-bit RGBA rows, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    /// The RGBA value of pixel (x, y), or `None` outside the image.
    pub fn pixel(&self, x: i64, y: i64) -> Option<[u8; 4]> {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return None;
        }
        let i = 4 * (y as usize * self.width as usize + x as usize);
        Some([
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ])
    }

    /// Writes the image as an 8-bit RGBA PNG.
    pub fn write_png(&self, path: &Path) -> Result<(), RenderError> {
        write_png(path, self.width, self.height, &self.rgba)
    }
}

/// Writes tightly packed RGBA rows as a PNG.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
    let err = |e: BoxError| RenderError::Png {
        path: path.display().to_string(),
        source: e,
    };
    let file = std::fs::File::create(path).map_err(|e| err(e.into()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut w = enc.write_header().map_err(|e| err(e.into()))?;
    w.write_image_data(rgba).map_err(|e| err(e.into()))?;
    w.finish().map_err(|e| err(e.into()))
}

/// The [`RenderError::Readback`] of one stage of the readback.
fn readback_error(stage: &'static str) -> impl Fn(BoxError) -> RenderError {
    move |source| RenderError::Readback { stage, source }
}

impl Headless {
    /// Opens the first adapter that works, hardware first, then the software fallback, with
    /// 4× multisampling where the adapter has it.
    pub fn new() -> Result<Self, RenderError> {
        Self::with_samples(super::gpu::PREFERRED_SAMPLES)
    }

    /// As [`Self::new`] with at most `samples` samples per pixel (1 turns multisampling off).
    pub fn with_samples(samples: u32) -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let mut adapter = None;
        let mut last_err = None;
        for force_fallback_adapter in [false, true] {
            match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter,
                compatible_surface: None,
                apply_limit_buckets: false,
            })) {
                Ok(a) => {
                    adapter = Some(a);
                    break;
                }
                Err(e) => last_err = Some(e),
            }
        }
        let adapter = adapter.ok_or(RenderError::NoAdapter { source: last_err })?;
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("gearscope headless device"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|source| RenderError::NoDevice {
            adapter: adapter_info.name.clone(),
            source,
        })?;
        let max_side = device.limits().max_texture_dimension_2d;
        let renderer = SceneRenderer::new(
            &device,
            supported_sample_count(&adapter).min(samples.max(1)),
        );
        Ok(Self {
            device,
            queue,
            adapter_info,
            renderer,
            target: None,
            max_side,
        })
    }

    /// Multisample count in use (4, or 1 where the adapter cannot).
    pub fn sample_count(&self) -> u32 {
        self.renderer.sample_count()
    }

    /// Renders `list` and reads it back.
    pub fn render(&mut self, list: &DrawList) -> Result<Image, RenderError> {
        let [width, height] = list.size_px;
        if width == 0 || height == 0 || width > self.max_side || height > self.max_side {
            return Err(RenderError::BadSize {
                width,
                height,
                max: self.max_side,
            });
        }
        if self
            .target
            .as_ref()
            .is_none_or(|t| t.size != [width, height])
        {
            self.target = Some(Target::new(
                &self.device,
                [width, height],
                self.renderer.sample_count(),
            ));
        }
        let Some(target) = self.target.as_ref() else {
            return Err(readback_error("render target")("no render target".into()));
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("gearscope offscreen encoder"),
            });
        self.renderer
            .record(&self.device, &self.queue, &mut encoder, target, list);
        // Rows of a texture→buffer copy are padded to 256 bytes.
        let unpadded = 4 * width;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded = unpadded.div_ceil(align) * align;
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("gearscope readback buffer"),
            size: u64::from(padded) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &target.resolved,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit(Some(encoder.finish()));
        let (tx, rx) = std::sync::mpsc::channel();
        readback.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| readback_error("device poll")(e.into()))?;
        rx.recv()
            .map_err(|e| readback_error("map callback")(e.into()))?
            .map_err(|e| readback_error("buffer map")(e.into()))?;
        let mut rgba = Vec::with_capacity((unpadded * height) as usize);
        {
            let view = readback
                .get_mapped_range(..)
                .map_err(|e| readback_error("mapped range")(e.into()))?;
            for row in view.chunks_exact(padded as usize) {
                rgba.extend_from_slice(&row[..unpadded as usize]);
            }
        }
        readback.unmap();
        debug_assert_eq!(COLOUR_FORMAT, wgpu::TextureFormat::Rgba8Unorm);
        Ok(Image {
            width,
            height,
            rgba,
        })
    }
}
