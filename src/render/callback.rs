//! Drawing the scene inside egui: an `egui_wgpu` paint callback (egui's custom3d_wgpu pattern).
//!
//! The GPU objects live in [`SceneRenderResources`], created once and kept in egui-wgpu's
//! `callback_resources`. Each frame the app adds a [`SceneCallback`] carrying that frame's
//! [`DrawList`]; `prepare` renders it into our own multisampled target (in egui's command
//! encoder, before egui's pass), and `paint` blits the resolved texture into egui's pass over the
//! callback's rectangle.

use super::draw_list::DrawList;
use super::gpu::{SceneRenderer, Target};
use bytemuck::{Pod, Zeroable};
use std::num::NonZeroU64;
use std::sync::Arc;

/// Uniform of `shaders/blit.wgsl` (WGSL `struct Blit`, 16 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct BlitUniform {
    /// 1 when egui's target format is sRGB (decode before writing), else 0.
    pub srgb_target: u32,
    /// Padding to 16 bytes (WGSL `_pad0.._pad2`).
    pub _pad: [u32; 3],
}

/// GPU state of the scene inside egui, kept in `callback_resources`.
pub struct SceneRenderResources {
    renderer: SceneRenderer,
    target: Option<Target>,
    blit_pipeline: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    blit_uniform: wgpu::Buffer,
    sampler: wgpu::Sampler,
    blit_bind_group: Option<wgpu::BindGroup>,
}

impl SceneRenderResources {
    /// Creates the pipelines for egui's target format (single-sampled, no depth, as eframe's
    /// default) and a scene renderer with `sample_count` samples.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let renderer = SceneRenderer::new(device, sample_count);
        let blit_uniform = blit_uniform(device, queue, target_format);
        let blit_layout = blit_bind_group_layout(device);
        let blit_pipeline = blit_pipeline(device, &blit_layout, target_format);
        let sampler = blit_sampler(device);
        Self {
            renderer,
            target: None,
            blit_pipeline,
            blit_layout,
            blit_uniform,
            sampler,
            blit_bind_group: None,
        }
    }

    /// Registers the resources with eframe's wgpu state. Returns `false` when eframe runs
    /// without wgpu (the app then shows a fallback instead of the scene).
    pub fn install(render_state: Option<&egui_wgpu::RenderState>) -> bool {
        let Some(rs) = render_state else {
            return false;
        };
        let samples = super::gpu::supported_sample_count(&rs.adapter);
        let resources = Self::new(&rs.device, &rs.queue, rs.target_format, samples);
        rs.renderer.write().callback_resources.insert(resources);
        true
    }

    fn ensure_target(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        let size = [size[0].max(1), size[1].max(1)];
        if self.target.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let target = Target::new(device, size, self.renderer.sample_count());
        self.blit_bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("gearscope blit bind group"),
            layout: &self.blit_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.blit_uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&target.resolved_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        }));
        self.target = Some(target);
    }
}

/// The blit uniform, written once: whether egui's target format is sRGB.
fn blit_uniform(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    target_format: wgpu::TextureFormat,
) -> wgpu::Buffer {
    let blit_uniform = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("gearscope blit uniform"),
        size: std::mem::size_of::<BlitUniform>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    queue.write_buffer(
        &blit_uniform,
        0,
        bytemuck::bytes_of(&BlitUniform {
            srgb_target: u32::from(target_format.is_srgb()),
            _pad: [0; 3],
        }),
    );
    blit_uniform
}

/// The blit's bind group layout: the uniform (0), the resolved scene texture (1), its sampler (2).
fn blit_bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("gearscope blit bind group layout"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: NonZeroU64::new(std::mem::size_of::<BlitUniform>() as u64),
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

/// The blit pipeline (`shaders/blit.wgsl`) into egui's target format: single-sampled, no depth,
/// no blending, a full-screen triangle without vertex buffers.
fn blit_pipeline(
    device: &wgpu::Device,
    blit_layout: &wgpu::BindGroupLayout,
    target_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("gearscope blit pipeline layout"),
        bind_group_layouts: &[Some(blit_layout)],
        immediate_size: 0,
    });
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("gearscope blit.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/blit.wgsl").into()),
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("gearscope blit pipeline"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The blit's linear sampler.
fn blit_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("gearscope blit sampler"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// One frame's scene for egui: the draw list, built on the UI thread.
pub struct SceneCallback {
    pub list: Arc<DrawList>,
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = callback_resources.get_mut::<SceneRenderResources>() else {
            return Vec::new();
        };
        res.ensure_target(device, self.list.size_px);
        if let Some(target) = res.target.as_ref() {
            res.renderer
                .record(device, queue, egui_encoder, target, &self.list);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: eframe::egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = callback_resources.get::<SceneRenderResources>() else {
            return;
        };
        let Some(bind_group) = res.blit_bind_group.as_ref() else {
            return;
        };
        // egui has set the viewport to the callback's rectangle.
        render_pass.set_pipeline(&res.blit_pipeline);
        render_pass.set_bind_group(0, bind_group, &[]);
        render_pass.draw(0..3, 0..1);
    }
}
