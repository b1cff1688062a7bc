// Anti-aliased line segments with round caps, one instance per segment.
// Each instance expands to a quad around the capsule (plus a 1 px margin for the edge ramp); the
// fragment computes its distance to the segment and turns it into coverage.

// Mirrors `render::gpu::ViewUniform` (16 bytes).
struct View {
    // Viewport size [px].
    size_px: vec2<f32>,
    // Padding: uniform structs are sized in multiples of 16 bytes. Mirrors `ViewUniform::_pad`.
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> view: View;

// Mirrors `render::draw_list::LineInstance` (36-byte stride).
struct Instance {
    @location(0) a_px: vec2<f32>,
    @location(1) b_px: vec2<f32>,
    @location(2) half_width_px: f32,
    @location(3) colour: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) a_px: vec2<f32>,
    @location(1) @interpolate(flat) b_px: vec2<f32>,
    @location(2) @interpolate(flat) half_width_px: f32,
    @location(3) @interpolate(flat) colour: vec4<f32>,
};

// Pixels (origin top-left, y down) to clip space.
fn px_to_clip(p: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(p.x / view.size_px.x * 2.0 - 1.0, 1.0 - p.y / view.size_px.y * 2.0, 0.0, 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, inst: Instance) -> VsOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let d = inst.b_px - inst.a_px;
    let len = length(d);
    var u = vec2<f32>(1.0, 0.0);
    if (len > 1e-6) {
        u = d / len;
    }
    let n = vec2<f32>(-u.y, u.x);
    let reach = inst.half_width_px + 1.0;
    let c = corners[vi];
    let end = select(inst.a_px, inst.b_px, c.x > 0.0);
    let p = end + u * (c.x * reach) + n * (c.y * reach);
    var out: VsOut;
    out.clip = px_to_clip(p);
    out.a_px = inst.a_px;
    out.b_px = inst.b_px;
    out.half_width_px = inst.half_width_px;
    out.colour = inst.colour;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    // Framebuffer coordinates are pixels with origin top-left: the same frame as the instance.
    let p = in.clip.xy;
    let d = in.b_px - in.a_px;
    let h = clamp(dot(p - in.a_px, d) / max(dot(d, d), 1e-12), 0.0, 1.0);
    let dist = length(p - in.a_px - d * h);
    // A one-pixel linear ramp centred on the edge; a stroke thinner than 1 px fades instead.
    let coverage = clamp(in.half_width_px + 0.5 - dist, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    return vec4<f32>(in.colour.rgb, in.colour.a * coverage);
}
