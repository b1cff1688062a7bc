// Pass 1 of a polygon fill: a triangle fan from the gear centre over the outline, drawn with the
// stencil operation *invert* and no colour writes. Afterwards a pixel's stencil is non-zero
// exactly when it lies inside the outline an odd number of times (even–odd rule), whatever the
// shape of the outline (the rack-generated fillet need not be star-shaped about the centre).

// Mirrors `render::gpu::ViewUniform` (16 bytes).
struct View {
    // Viewport size [px].
    size_px: vec2<f32>,
    // Padding to 16 bytes. Mirrors `ViewUniform::_pad`.
    _pad: vec2<f32>,
};
@group(0) @binding(0) var<uniform> view: View;

@vertex
fn vs_main(@location(0) position_px: vec2<f32>) -> @builtin(position) vec4<f32> {
    return vec4<f32>(
        position_px.x / view.size_px.x * 2.0 - 1.0,
        1.0 - position_px.y / view.size_px.y * 2.0,
        0.0,
        1.0,
    );
}

// The colour target's write mask is empty; this output is discarded by the blend stage.
@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}
