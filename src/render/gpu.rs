//! GPU side: the pipelines, the render target and the recording of one frame.
//!
//! The scene is always drawn into a [`Target`] of our own (multisampled colour + stencil,
//! resolved to a single-sample texture). The offscreen path reads that texture back; the window
//! path blits it into egui's render pass (see [`super::callback`]).

use super::draw_list::{CoverVertex, DiscInstance, DrawCommand, DrawList, FanVertex, LineInstance};
use bytemuck::{Pod, Zeroable};
use std::num::NonZeroU64;

/// Colour format of the scene target: 8-bit RGBA holding sRGB-encoded values (blending happens
/// in sRGB space, like egui's).
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Stencil (with a depth aspect we do not use) for the polygon fills.
pub const STENCIL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;
/// Multisampling wanted for anti-aliased fill edges; lowered to what the adapter supports.
pub const PREFERRED_SAMPLES: u32 = 4;

/// The view uniform shared by every scene pipeline (WGSL `struct View`, 16 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ViewUniform {
    /// Viewport size [px].
    pub size_px: [f32; 2],
    /// Padding: uniform buffers are sized in multiples of 16 bytes (WGSL `_pad`).
    pub _pad: [f32; 2],
}

/// The sample count to use on `adapter`: [`PREFERRED_SAMPLES`] if both formats support it, else 1;
/// also 1 on a software rasteriser (lavapipe), where 4× multisampling costs about 2.5× the frame
/// time and buys little: every fill edge is covered by an analytically anti-aliased outline.
pub fn supported_sample_count(adapter: &wgpu::Adapter) -> u32 {
    if adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        return 1;
    }
    let ok = |f: wgpu::TextureFormat| {
        adapter
            .get_texture_format_features(f)
            .flags
            .sample_count_supported(PREFERRED_SAMPLES)
    };
    if ok(COLOUR_FORMAT) && ok(STENCIL_FORMAT) {
        PREFERRED_SAMPLES
    } else {
        1
    }
}

/// The textures a frame is drawn into.
pub struct Target {
    pub size: [u32; 2],
    pub sample_count: u32,
    /// Multisampled colour (absent when `sample_count` is 1).
    msaa_view: Option<wgpu::TextureView>,
    /// The single-sample result, readable and sampleable.
    pub resolved: wgpu::Texture,
    pub resolved_view: wgpu::TextureView,
    stencil_view: wgpu::TextureView,
}

impl Target {
    pub fn new(device: &wgpu::Device, size: [u32; 2], sample_count: u32) -> Self {
        let extent = wgpu::Extent3d {
            width: size[0].max(1),
            height: size[1].max(1),
            depth_or_array_layers: 1,
        };
        let resolved = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("gearscope scene colour (resolved)"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOUR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let msaa_view = (sample_count > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("gearscope scene colour (multisampled)"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format: COLOUR_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor {
                    label: Some("gearscope scene colour (multisampled) view"),
                    ..Default::default()
                })
        });
        let stencil_view = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("gearscope scene stencil"),
                size: extent,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format: STENCIL_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor {
                label: Some("gearscope scene stencil view"),
                ..Default::default()
            });
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor {
            label: Some("gearscope scene colour (resolved) view"),
            ..Default::default()
        });
        Self {
            size: [extent.width, extent.height],
            sample_count,
            msaa_view,
            resolved,
            resolved_view,
            stencil_view,
        }
    }
}

/// A vertex/instance buffer that grows (doubling) as needed.
struct GrowBuffer {
    label: &'static str,
    buffer: wgpu::Buffer,
    capacity: u64,
}

impl GrowBuffer {
    fn new(device: &wgpu::Device, label: &'static str) -> Self {
        let capacity = 64 * 1024;
        Self {
            label,
            buffer: Self::create(device, label, capacity),
            capacity,
        }
    }

    fn create(device: &wgpu::Device, label: &'static str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let need = bytes.len() as u64;
        if need > self.capacity {
            self.capacity = need.next_power_of_two();
            self.buffer = Self::create(device, self.label, self.capacity);
        }
        if need > 0 {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

/// Pipelines and buffers of the scene renderer, for one sample count.
pub struct SceneRenderer {
    sample_count: u32,
    view_buffer: wgpu::Buffer,
    view_bind_group: wgpu::BindGroup,
    stencil_pipeline: wgpu::RenderPipeline,
    cover_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    disc_pipeline: wgpu::RenderPipeline,
    fan: GrowBuffer,
    cover: GrowBuffer,
    lines: GrowBuffer,
    discs: GrowBuffer,
}

fn alpha_blend() -> Option<wgpu::BlendState> {
    Some(wgpu::BlendState {
        color: wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::SrcAlpha,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        },
        alpha: wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        },
    })
}

/// A stencil state that ignores the stencil (for lines and discs).
fn stencil_ignored() -> wgpu::DepthStencilState {
    depth_stencil(wgpu::StencilState::default())
}

fn stencil_with(face: wgpu::StencilFaceState) -> wgpu::DepthStencilState {
    depth_stencil(wgpu::StencilState {
        front: face,
        back: face,
        read_mask: 0xff,
        write_mask: 0xff,
    })
}

/// The depth aspect of [`STENCIL_FORMAT`] is neither tested nor written.
fn depth_stencil(stencil: wgpu::StencilState) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: STENCIL_FORMAT,
        depth_write_enabled: Some(false),
        depth_compare: Some(wgpu::CompareFunction::Always),
        stencil,
        bias: wgpu::DepthBiasState::default(),
    }
}

/// The vertex attributes of [`FanVertex`] (`shaders/fill_stencil.wgsl`).
const FAN_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x2];
/// The vertex attributes of [`CoverVertex`] (`shaders/fill_cover.wgsl`).
const COVER_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4];
/// The instance attributes of [`LineInstance`] (`shaders/line.wgsl`).
const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32, 3 => Float32x4
];
/// The instance attributes of [`DiscInstance`] (`shaders/disc.wgsl`).
const DISC_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32, 2 => Float32, 3 => Float32x4, 4 => Float32x4
];

/// What sets one scene pipeline apart; the rest (the view layout, multisampling, alpha blending
/// into [`COLOUR_FORMAT`], a triangle list without culling) all four share (see
/// [`PipelineSpec::build`]).
struct PipelineSpec {
    /// Label of the pipeline.
    label: &'static str,
    /// Label of the shader module.
    shader_label: &'static str,
    /// WGSL source with `vs_main` and `fs_main`.
    shader_source: &'static str,
    /// The one vertex buffer: stride [bytes], per vertex or per instance, its attributes.
    array_stride: u64,
    step_mode: wgpu::VertexStepMode,
    attributes: &'static [wgpu::VertexAttribute],
    /// Colour channels written.
    write_mask: wgpu::ColorWrites,
    /// How the pipeline uses the stencil.
    depth_stencil: wgpu::DepthStencilState,
}

impl PipelineSpec {
    /// The fill's stencil fan: no colour, the stencil inverted (even–odd rule).
    fn fill_stencil() -> Self {
        Self {
            label: "gearscope fill stencil pipeline",
            shader_label: "gearscope fill_stencil.wgsl",
            shader_source: include_str!("../../shaders/fill_stencil.wgsl"),
            array_stride: std::mem::size_of::<FanVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &FAN_ATTRIBUTES,
            write_mask: wgpu::ColorWrites::empty(),
            depth_stencil: stencil_with(wgpu::StencilFaceState {
                compare: wgpu::CompareFunction::Always,
                fail_op: wgpu::StencilOperation::Keep,
                depth_fail_op: wgpu::StencilOperation::Keep,
                pass_op: wgpu::StencilOperation::Invert,
            }),
        }
    }

    /// The fill's cover quad: coloured where the stencil is non-zero, which it clears.
    fn fill_cover() -> Self {
        Self {
            label: "gearscope fill cover pipeline",
            shader_label: "gearscope fill_cover.wgsl",
            shader_source: include_str!("../../shaders/fill_cover.wgsl"),
            array_stride: std::mem::size_of::<CoverVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &COVER_ATTRIBUTES,
            write_mask: wgpu::ColorWrites::ALL,
            depth_stencil: stencil_with(wgpu::StencilFaceState {
                compare: wgpu::CompareFunction::NotEqual,
                fail_op: wgpu::StencilOperation::Keep,
                depth_fail_op: wgpu::StencilOperation::Keep,
                pass_op: wgpu::StencilOperation::Zero,
            }),
        }
    }

    /// Anti-aliased line segments, one instance each, ignoring the stencil.
    fn line() -> Self {
        Self {
            label: "gearscope line pipeline",
            shader_label: "gearscope line.wgsl",
            shader_source: include_str!("../../shaders/line.wgsl"),
            array_stride: std::mem::size_of::<LineInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &LINE_ATTRIBUTES,
            write_mask: wgpu::ColorWrites::ALL,
            depth_stencil: stencil_ignored(),
        }
    }

    /// Anti-aliased discs with a border, one instance each, ignoring the stencil.
    fn disc() -> Self {
        Self {
            label: "gearscope disc pipeline",
            shader_label: "gearscope disc.wgsl",
            shader_source: include_str!("../../shaders/disc.wgsl"),
            array_stride: std::mem::size_of::<DiscInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &DISC_ATTRIBUTES,
            write_mask: wgpu::ColorWrites::ALL,
            depth_stencil: stencil_ignored(),
        }
    }

    /// Compiles the shader and creates the labelled pipeline in `layout` with `multisample`.
    fn build(
        self,
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        multisample: wgpu::MultisampleState,
    ) -> wgpu::RenderPipeline {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.shader_label),
            source: wgpu::ShaderSource::Wgsl(self.shader_source.into()),
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: self.array_stride,
                    step_mode: self.step_mode,
                    attributes: self.attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(self.depth_stencil),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOUR_FORMAT,
                    blend: alpha_blend(),
                    write_mask: self.write_mask,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The view uniform buffer, its bind group layout (binding 0, vertex stage) and bind group.
fn view_binding(device: &wgpu::Device) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup) {
    let view_buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("gearscope view uniform"),
        size: std::mem::size_of::<ViewUniform>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("gearscope view bind group layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: NonZeroU64::new(std::mem::size_of::<ViewUniform>() as u64),
            },
            count: None,
        }],
    });
    let view_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("gearscope view bind group"),
        layout: &view_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: view_buffer.as_entire_binding(),
        }],
    });
    (view_buffer, view_layout, view_bind_group)
}

impl SceneRenderer {
    /// Creates the pipelines for targets of `sample_count` samples.
    pub fn new(device: &wgpu::Device, sample_count: u32) -> Self {
        let (view_buffer, view_layout, view_bind_group) = view_binding(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("gearscope scene pipeline layout"),
            bind_group_layouts: &[Some(&view_layout)],
            immediate_size: 0,
        });
        let multisample = wgpu::MultisampleState {
            count: sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        };
        let pipeline = |spec: PipelineSpec| spec.build(device, &layout, multisample);
        Self {
            sample_count,
            view_buffer,
            view_bind_group,
            stencil_pipeline: pipeline(PipelineSpec::fill_stencil()),
            cover_pipeline: pipeline(PipelineSpec::fill_cover()),
            line_pipeline: pipeline(PipelineSpec::line()),
            disc_pipeline: pipeline(PipelineSpec::disc()),
            fan: GrowBuffer::new(device, "gearscope fan vertices"),
            cover: GrowBuffer::new(device, "gearscope cover vertices"),
            lines: GrowBuffer::new(device, "gearscope line instances"),
            discs: GrowBuffer::new(device, "gearscope disc instances"),
        }
    }

    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Uploads `list` and records its render pass into `encoder`, drawing into `target`
    /// (whose sample count must be this renderer's).
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        list: &DrawList,
    ) {
        debug_assert_eq!(target.sample_count, self.sample_count);
        queue.write_buffer(
            &self.view_buffer,
            0,
            bytemuck::bytes_of(&ViewUniform {
                size_px: [target.size[0] as f32, target.size[1] as f32],
                _pad: [0.0; 2],
            }),
        );
        self.fan
            .upload(device, queue, bytemuck::cast_slice(&list.fan));
        self.cover
            .upload(device, queue, bytemuck::cast_slice(&list.cover));
        self.lines
            .upload(device, queue, bytemuck::cast_slice(&list.lines));
        self.discs
            .upload(device, queue, bytemuck::cast_slice(&list.discs));

        let bg = list.background;
        let (view, resolve_target) = match &target.msaa_view {
            Some(msaa) => (msaa, Some(&target.resolved_view)),
            None => (&target.resolved_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gearscope scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(bg[0]),
                        g: f64::from(bg[1]),
                        b: f64::from(bg[2]),
                        a: f64::from(bg[3]),
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.stencil_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0),
                    store: wgpu::StoreOp::Discard,
                }),
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.view_bind_group, &[]);
        pass.set_stencil_reference(0);
        for cmd in &list.commands {
            match cmd {
                DrawCommand::Fill { fan, cover } => {
                    pass.set_pipeline(&self.stencil_pipeline);
                    pass.set_vertex_buffer(0, self.fan.buffer.slice(..));
                    pass.draw(fan.clone(), 0..1);
                    pass.set_pipeline(&self.cover_pipeline);
                    pass.set_vertex_buffer(0, self.cover.buffer.slice(..));
                    pass.draw(cover.clone(), 0..1);
                }
                DrawCommand::Lines(r) => {
                    pass.set_pipeline(&self.line_pipeline);
                    pass.set_vertex_buffer(0, self.lines.buffer.slice(..));
                    pass.draw(0..6, r.clone());
                }
                DrawCommand::Discs(r) => {
                    pass.set_pipeline(&self.disc_pipeline);
                    pass.set_vertex_buffer(0, self.discs.buffer.slice(..));
                    pass.draw(0..6, r.clone());
                }
            }
        }
    }
}
