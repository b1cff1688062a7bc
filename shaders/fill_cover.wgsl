// Pass 2 of a polygon fill: a quad over the polygon's bounds, coloured where the stencil written
// by `fill_stencil.wgsl` is non-zero; the stencil is reset to zero there for the next polygon.
// Anti-aliasing of the edge comes from multisampling (the stencil is per sample).

// Mirrors `render::gpu::ViewUniform` (16 bytes).
struct View {
    // Viewport size [px].
    size_px: vec2<f32>,
    // Padding to 16 bytes. Mirrors `ViewUniform::_pad`.
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> view: View;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

// Mirrors `render::draw_list::CoverVertex` (24-byte stride).
@vertex
fn vs_main(@location(0) position_px: vec2<f32>, @location(1) colour: vec4<f32>) -> VsOut {
    var out: VsOut;
    out.clip = vec4<f32>(
        position_px.x / view.size_px.x * 2.0 - 1.0,
        1.0 - position_px.y / view.size_px.y * 2.0,
        0.0,
        1.0,
    );
    out.colour = colour;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    return in.colour;
}
