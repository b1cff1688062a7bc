// Copies the scene texture (rendered offscreen by the other pipelines) into egui's render pass,
// over the viewport egui gives the paint callback. One full-viewport triangle.

// Mirrors `render::callback::BlitUniform` (16 bytes).
struct Blit {
    // 1 when egui's target is an sRGB format: the scene texture holds sRGB-encoded values, which
    // must then be decoded to linear so that the hardware's re-encoding restores them.
    srgb_target: u32,
    // Padding to 16 bytes. Mirrors `BlitUniform::_pad`.
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};
@group(0) @binding(0) var<uniform> blit: Blit;
@group(0) @binding(1) var scene_texture: texture_2d<f32>;
@group(0) @binding(2) var scene_sampler: sampler;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VsOut {
    // (0,0), (2,0), (0,2) in uv: a triangle covering the unit square.
    let uv = vec2<f32>(f32((vi << 1u) & 2u), f32(vi & 2u));
    var out: VsOut;
    out.clip = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let c = textureSample(scene_texture, scene_sampler, in.uv);
    if (blit.srgb_target == 1u) {
        return vec4<f32>(srgb_to_linear(c.rgb), c.a);
    }
    return c;
}
