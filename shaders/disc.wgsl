// Anti-aliased discs with a border, one instance per disc (contact markers, centres, trace dots).

// Mirrors `render::gpu::ViewUniform` (16 bytes).
struct View {
    // Viewport size [px].
    size_px: vec2<f32>,
    // Padding to 16 bytes. Mirrors `ViewUniform::_pad`.
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> view: View;

// Mirrors `render::draw_list::DiscInstance` (48-byte stride).
struct Instance {
    @location(0) centre_px: vec2<f32>,
    @location(1) radius_px: f32,
    @location(2) border_px: f32,
    @location(3) fill: vec4<f32>,
    @location(4) border: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) centre_px: vec2<f32>,
    @location(1) @interpolate(flat) radius_px: f32,
    @location(2) @interpolate(flat) border_px: f32,
    @location(3) @interpolate(flat) fill: vec4<f32>,
    @location(4) @interpolate(flat) border: vec4<f32>,
};

fn px_to_clip(p: vec2<f32>) -> vec4<f32> {
    return vec4<f32>(p.x / view.size_px.x * 2.0 - 1.0, 1.0 - p.y / view.size_px.y * 2.0, 0.0, 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, inst: Instance) -> VsOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let reach = inst.radius_px + 1.0;
    var out: VsOut;
    out.clip = px_to_clip(inst.centre_px + corners[vi] * reach);
    out.centre_px = inst.centre_px;
    out.radius_px = inst.radius_px;
    out.border_px = inst.border_px;
    out.fill = inst.fill;
    out.border = inst.border;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let dist = length(in.clip.xy - in.centre_px);
    let outer = clamp(in.radius_px + 0.5 - dist, 0.0, 1.0);
    if (outer <= 0.0) {
        discard;
    }
    // 1 inside the border's inner edge, 0 on the border, with a one-pixel ramp between.
    let inner = clamp(in.radius_px - in.border_px + 0.5 - dist, 0.0, 1.0);
    let c = mix(in.border, in.fill, inner);
    return vec4<f32>(c.rgb, c.a * outer);
}
