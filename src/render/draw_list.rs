//! CPU side of a frame: the scene as lists of GPU primitives in pixel coordinates.
//!
//! Everything is transformed world → pixels here in `f64` (poses, exaggerated deflections, the
//! camera), then handed to the GPU as `f32` pixels, so a deep zoom keeps its precision. The GPU
//! draws four kinds of primitive, in the order of [`DrawList::commands`]:
//! - filled polygons: a triangle fan from the gear centre written to the stencil buffer with
//!   *invert* (even–odd rule, correct for any simple outline, convex or not), then a cover quad
//!   coloured where the stencil is non-zero (which also clears it);
//! - anti-aliased line segments with round caps (a capsule distance field per instance);
//! - anti-aliased discs with a border (a distance field per instance).
//!
//! The vertex and instance structs are `#[repr(C)]` and mirror the WGSL vertex inputs of the
//! pipelines in `shaders/` attribute by attribute (vertex buffers need no uniform padding).

use super::camera::Camera;
use super::refine::{decimate_closed, refine_closed};
use super::style::{RenderOptions, Rgba};
use crate::scene::{ContactFrame, Pose, SceneFrame, SceneStatic};
use bytemuck::{Pod, Zeroable};
use std::ops::Range;

/// A vertex of a stencil fan (`shaders/fill_stencil.wgsl`, location 0).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FanVertex {
    /// Position [px], origin top-left, y down.
    pub position_px: [f32; 2],
}

/// A vertex of a cover quad (`shaders/fill_cover.wgsl`, locations 0–1).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct CoverVertex {
    pub position_px: [f32; 2],
    pub colour: [f32; 4],
}

/// One line segment (`shaders/line.wgsl`, instance locations 0–3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineInstance {
    pub a_px: [f32; 2],
    pub b_px: [f32; 2],
    /// Half the stroke width [px].
    pub half_width_px: f32,
    pub colour: [f32; 4],
}

/// One disc (`shaders/disc.wgsl`, instance locations 0–4).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DiscInstance {
    pub centre_px: [f32; 2],
    pub radius_px: f32,
    /// Border width [px] (inside the radius).
    pub border_px: f32,
    pub fill: [f32; 4],
    pub border: [f32; 4],
}

/// One draw call of a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum DrawCommand {
    /// Stencil fan vertices, then the cover quad vertices (6 per polygon).
    Fill {
        fan: Range<u32>,
        cover: Range<u32>,
    },
    Lines(Range<u32>),
    Discs(Range<u32>),
}

/// A frame ready for the GPU.
#[derive(Debug, Clone, Default)]
pub struct DrawList {
    /// Viewport [px].
    pub size_px: [u32; 2],
    pub background: Rgba,
    pub fan: Vec<FanVertex>,
    pub cover: Vec<CoverVertex>,
    pub lines: Vec<LineInstance>,
    pub discs: Vec<DiscInstance>,
    pub commands: Vec<DrawCommand>,
}

/// What one frame of the scene shows.
#[derive(Debug, Clone, Copy)]
pub struct SceneInput<'a> {
    pub scene: &'a SceneStatic,
    /// The state to draw.
    pub frame: &'a SceneFrame,
    /// Contacts collected over the mesh cycle (the traced path of contact); may be empty.
    pub trace: &'a [ContactFrame],
    pub camera: &'a Camera,
    pub options: &'a RenderOptions,
}

/// Scratch buffers reused from frame to frame.
#[derive(Debug, Default)]
pub struct Builder {
    list: DrawList,
    px: Vec<[f64; 2]>,
    refined: Vec<[f64; 2]>,
}

/// Pose of a gear with its bearing deflection multiplied by `exaggeration`.
pub fn exaggerated_pose(pose: &Pose, deflection: [f64; 2], exaggeration: f64) -> Pose {
    Pose {
        centre: [
            pose.centre[0] + (exaggeration - 1.0) * deflection[0],
            pose.centre[1] + (exaggeration - 1.0) * deflection[1],
        ],
        angle: pose.angle,
    }
}

/// Where a contact point is drawn: moved with the two gears' exaggerated displacement, half of
/// each (the solver puts it midway between the two surfaces).
pub fn exaggerated_contact_point(
    frame: &SceneFrame,
    point: [f64; 2],
    exaggeration: f64,
) -> [f64; 2] {
    let k = 0.5 * (exaggeration - 1.0);
    [
        point[0] + k * (frame.pinion_deflection[0] + frame.gear_deflection[0]),
        point[1] + k * (frame.pinion_deflection[1] + frame.gear_deflection[1]),
    ]
}

/// Shortest outline segment kept on screen [px] (see [`decimate_closed`]).
const MIN_SEGMENT_PX: f64 = 0.75;

impl Builder {
    pub fn new() -> Self {
        Self::default()
    }

    /// `outline` (local frame) posed, in pixels, decimated and refined into `self.refined`.
    fn outline_px(
        &mut self,
        outline: &[[f64; 2]],
        pose: &Pose,
        cam: &Camera,
        size: [f64; 2],
        viewport: [f64; 4],
        max_segment_px: f64,
    ) {
        self.refined.clear();
        self.refined.extend(
            outline
                .iter()
                .map(|&p| cam.world_to_px(pose.apply(p), size)),
        );
        decimate_closed(&self.refined, MIN_SEGMENT_PX, &mut self.px);
        refine_closed(&self.px, viewport, max_segment_px, &mut self.refined);
    }

    /// Builds the draw list of one frame in a viewport of `size_px`: the layers in drawing order,
    /// each one a stage below.
    pub fn build(&mut self, input: &SceneInput<'_>, size_px: [u32; 2]) -> &DrawList {
        let mut taken = std::mem::take(&mut self.list);
        let list = &mut taken;
        list.size_px = size_px;
        list.background = input.options.palette.background;
        list.fan.clear();
        list.cover.clear();
        list.lines.clear();
        list.discs.clear();
        list.commands.clear();
        let v = FrameView::new(input, size_px);
        self.push_ghosts(list, &v);
        self.push_bodies(list, &v);
        push_reference_circles(list, &v);
        push_line_of_action(list, &v);
        self.push_outlines(list, &v);
        push_centres(list, &v);
        push_trace(list, &v);
        push_overlap_bars_and_force_arrows(list, &v);
        push_contact_markers(list, &v);
        self.list = taken;
        &self.list
    }

    /// Ghosts: the undeflected gears (nominal centres, same rotation).
    fn push_ghosts(&mut self, list: &mut DrawList, v: &FrameView<'_>) {
        let FrameView {
            size,
            opt,
            cam,
            scene,
            frame,
            e,
            viewport,
            stroke,
            ..
        } = *v;
        let pal = &opt.palette;
        let deflected = |d: [f64; 2]| d[0].hypot(d[1]) * e * cam.pixels_per_metre > 0.5;
        if opt.show_ghost
            && (deflected(frame.pinion_deflection) || deflected(frame.gear_deflection))
        {
            for (outline, centre, angle) in [
                (
                    &scene.pinion_outline,
                    scene.pinion_centre,
                    frame.pinion_pose.angle,
                ),
                (
                    &scene.gear_outline,
                    scene.gear_centre,
                    frame.gear_pose.angle,
                ),
            ] {
                let pose = Pose { centre, angle };
                self.outline_px(outline, &pose, cam, size, viewport, opt.max_segment_px);
                push_polyline(list, &self.refined, true, stroke, pal.ghost, viewport);
            }
        }
    }

    /// Bodies: the two gears filled at their exaggerated poses.
    fn push_bodies(&mut self, list: &mut DrawList, v: &FrameView<'_>) {
        let FrameView {
            size,
            opt,
            cam,
            scene,
            pinion_pose,
            gear_pose,
            viewport,
            ..
        } = *v;
        let pal = &opt.palette;
        for (outline, pose, colour, tip) in [
            (
                &scene.pinion_outline,
                &pinion_pose,
                pal.pinion_fill,
                scene.pinion_circles.tip_radius,
            ),
            (
                &scene.gear_outline,
                &gear_pose,
                pal.gear_fill,
                scene.gear_circles.tip_radius,
            ),
        ] {
            self.outline_px(outline, pose, cam, size, viewport, opt.max_segment_px);
            let centre = cam.world_to_px(pose.centre, size);
            let r = tip * cam.pixels_per_metre * 1.02 + 2.0;
            push_fill(
                list,
                centre,
                &self.refined,
                [centre[0] - r, centre[1] - r, centre[0] + r, centre[1] + r],
                viewport,
                colour,
                &mut self.px,
            );
        }
    }

    /// Outlines on top of fills and circles.
    fn push_outlines(&mut self, list: &mut DrawList, v: &FrameView<'_>) {
        let FrameView {
            size,
            opt,
            cam,
            scene,
            pinion_pose,
            gear_pose,
            viewport,
            stroke,
            ..
        } = *v;
        let pal = &opt.palette;
        for (outline, pose) in [
            (&scene.pinion_outline, &pinion_pose),
            (&scene.gear_outline, &gear_pose),
        ] {
            self.outline_px(outline, pose, cam, size, viewport, opt.max_segment_px);
            push_polyline(list, &self.refined, true, stroke, pal.outline, viewport);
        }
    }
}

/// What every layer of one frame needs: the viewport, the options, the scene and the state, and
/// the poses with their deflections exaggerated (computed once per frame in [`FrameView::new`]).
#[derive(Clone, Copy)]
struct FrameView<'a> {
    /// Viewport [px] as `f64`.
    size: [f64; 2],
    opt: &'a RenderOptions,
    cam: &'a Camera,
    scene: &'a SceneStatic,
    frame: &'a SceneFrame,
    /// Contacts collected over the mesh cycle; may be empty.
    trace: &'a [ContactFrame],
    /// Deflection exaggeration, clamped to [`super::style::EXAGGERATION_LIMITS`].
    e: f64,
    pinion_pose: Pose,
    gear_pose: Pose,
    /// The viewport with a 2 px margin, for clipping [px].
    viewport: [f64; 4],
    /// Half the outline stroke width [px].
    stroke: f64,
}

impl<'a> FrameView<'a> {
    /// The frame's view of `input` in a viewport of `size_px`.
    fn new(input: &SceneInput<'a>, size_px: [u32; 2]) -> Self {
        let size = [f64::from(size_px[0]), f64::from(size_px[1])];
        let opt = input.options;
        let cam = input.camera;
        let scene = input.scene;
        let frame = input.frame;
        let e = opt.exaggeration.clamp(
            super::style::EXAGGERATION_LIMITS.0,
            super::style::EXAGGERATION_LIMITS.1,
        );
        let pinion_pose = exaggerated_pose(&frame.pinion_pose, frame.pinion_deflection, e);
        let gear_pose = exaggerated_pose(&frame.gear_pose, frame.gear_deflection, e);
        let viewport = [-2.0, -2.0, size[0] + 2.0, size[1] + 2.0];
        let stroke = opt.outline_width_px * 0.5;
        Self {
            size,
            opt,
            cam,
            scene,
            frame,
            trace: input.trace,
            e,
            pinion_pose,
            gear_pose,
            viewport,
            stroke,
        }
    }
}

/// Reference circles, about the displaced centres.
fn push_reference_circles(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        scene,
        pinion_pose,
        gear_pose,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    if opt.show_circles {
        for (pose, c) in [
            (&pinion_pose, &scene.pinion_circles),
            (&gear_pose, &scene.gear_circles),
        ] {
            for (radius, colour) in [
                (c.base_radius, pal.base_circle),
                (c.pitch_radius, pal.pitch_circle),
                (c.tip_radius, pal.tip_circle),
            ] {
                push_circle(
                    list,
                    cam.world_to_px(pose.centre, size),
                    radius * cam.pixels_per_metre,
                    0.6,
                    colour,
                    viewport,
                );
            }
        }
    }
}

/// The theoretical line of action and its active part.
fn push_line_of_action(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        scene,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    if opt.show_line_of_action {
        let [a, b] = scene.line_of_action;
        push_segment(
            list,
            cam.world_to_px(a, size),
            cam.world_to_px(b, size),
            0.9,
            pal.line_of_action,
            viewport,
        );
        let [a, b] = scene.path_of_contact;
        push_segment(
            list,
            cam.world_to_px(a, size),
            cam.world_to_px(b, size),
            1.8,
            pal.line_of_action,
            viewport,
        );
    }
}

/// Centres: the true (displaced) one as a disc, a cross at the nominal one.
fn push_centres(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        scene,
        pinion_pose,
        gear_pose,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    for (pose, nominal) in [
        (&pinion_pose, scene.pinion_centre),
        (&gear_pose, scene.gear_centre),
    ] {
        let n = cam.world_to_px(nominal, size);
        push_segment(
            list,
            [n[0] - 6.0, n[1]],
            [n[0] + 6.0, n[1]],
            0.6,
            pal.centre_mark,
            viewport,
        );
        push_segment(
            list,
            [n[0], n[1] - 6.0],
            [n[0], n[1] + 6.0],
            0.6,
            pal.centre_mark,
            viewport,
        );
        let c = cam.world_to_px(pose.centre, size);
        push_disc(list, c, 3.0, 1.0, pal.outline, pal.centre_mark, viewport);
    }
}

/// The traced path of contact.
fn push_trace(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        scene,
        frame,
        trace,
        e,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    if opt.show_trace && !trace.is_empty() {
        let (origin, along, normal) = line_frame(scene.line_of_action);
        let mag = opt.trace_magnification.max(1.0);
        for c in trace {
            let p = exaggerated_contact_point(frame, c.point, e);
            // Magnify the departure from the line of action only.
            let rel = [p[0] - origin[0], p[1] - origin[1]];
            let s = rel[0] * along[0] + rel[1] * along[1];
            let d = rel[0] * normal[0] + rel[1] * normal[1];
            let q = [
                origin[0] + s * along[0] + mag * d * normal[0],
                origin[1] + s * along[1] + mag * d * normal[1],
            ];
            let mut colour = pal.contact_frame(c);
            colour[3] = 0.8;
            push_disc(
                list,
                cam.world_to_px(q, size),
                1.6,
                0.0,
                colour,
                colour,
                viewport,
            );
        }
    }
}

/// Contacts: overlap bars and force arrows below the markers.
fn push_overlap_bars_and_force_arrows(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        frame,
        e,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    for c in &frame.contacts {
        let p = cam.world_to_px(exaggerated_contact_point(frame, c.point, e), size);
        // Normal on screen (y flips).
        let n = [c.normal[0], -c.normal[1]];
        if opt.overlap_magnification > 0.0 && c.overlap > 0.0 {
            let half = 0.5 * c.overlap * opt.overlap_magnification * cam.pixels_per_metre;
            push_segment(
                list,
                [p[0] - half * n[0], p[1] - half * n[1]],
                [p[0] + half * n[0], p[1] + half * n[1]],
                2.0,
                pal.overlap_bar,
                viewport,
            );
        }
        if opt.show_force_arrows && c.force > 0.0 {
            let len = opt.arrow_length_px * (c.force / opt.reference_force.max(1e-9)).min(3.0);
            push_arrow(list, p, n, len, 1.4, pal.force_arrow, viewport);
        }
    }
}

/// Contact markers on top of the bars and arrows: a disc per loaded contact, a ring with a dot
/// for a geometric contact without load.
fn push_contact_markers(list: &mut DrawList, v: &FrameView<'_>) {
    let FrameView {
        size,
        opt,
        cam,
        frame,
        e,
        viewport,
        ..
    } = *v;
    let pal = &opt.palette;
    for c in &frame.contacts {
        let p = cam.world_to_px(exaggerated_contact_point(frame, c.point, e), size);
        let colour = pal.contact_frame(c);
        let r = opt.marker_radius_px(c.force);
        if c.force > 0.0 {
            push_disc(list, p, r, 1.2, colour, pal.outline, viewport);
        } else {
            // Geometric contact without load: a ring with a dot.
            push_disc(list, p, r, 1.6, [0.0; 4], colour, viewport);
            push_disc(list, p, 1.5, 0.0, colour, colour, viewport);
        }
    }
}

/// Origin, unit direction and unit left normal of the line through `ends`.
fn line_frame(ends: [[f64; 2]; 2]) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let [a, b] = ends;
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = d[0].hypot(d[1]).max(1e-300);
    let u = [d[0] / l, d[1] / l];
    (a, u, [-u[1], u[0]])
}

fn to_f32(p: [f64; 2]) -> [f32; 2] {
    [p[0] as f32, p[1] as f32]
}

fn bbox_hits(a: [f64; 2], b: [f64; 2], pad: f64, viewport: [f64; 4]) -> bool {
    a[0].min(b[0]) - pad <= viewport[2]
        && a[0].max(b[0]) + pad >= viewport[0]
        && a[1].min(b[1]) - pad <= viewport[3]
        && a[1].max(b[1]) + pad >= viewport[1]
}

fn push_line_instance(
    list: &mut DrawList,
    a: [f64; 2],
    b: [f64; 2],
    half_width: f64,
    colour: Rgba,
) {
    let i = list.lines.len() as u32;
    list.lines.push(LineInstance {
        a_px: to_f32(a),
        b_px: to_f32(b),
        half_width_px: half_width as f32,
        colour,
    });
    match list.commands.last_mut() {
        Some(DrawCommand::Lines(r)) if r.end == i => r.end = i + 1,
        _ => list.commands.push(DrawCommand::Lines(i..i + 1)),
    }
}

/// A segment, culled when off screen.
fn push_segment(
    list: &mut DrawList,
    a: [f64; 2],
    b: [f64; 2],
    half_width: f64,
    colour: Rgba,
    viewport: [f64; 4],
) {
    if a.iter().chain(b.iter()).all(|v| v.is_finite())
        && bbox_hits(a, b, half_width + 1.0, viewport)
    {
        // Clip very long segments to a generous box around the viewport so f32 keeps precision.
        let (a, b) = clip_to_box(a, b, expand(viewport, 64.0)).unwrap_or((a, b));
        push_line_instance(list, a, b, half_width, colour);
    }
}

fn expand(v: [f64; 4], m: f64) -> [f64; 4] {
    [v[0] - m, v[1] - m, v[2] + m, v[3] + m]
}

/// Liang–Barsky clipping of a segment to a box; `None` when it misses the box.
fn clip_to_box(a: [f64; 2], b: [f64; 2], bx: [f64; 4]) -> Option<([f64; 2], [f64; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0] - bx[0]),
        (d[0], bx[2] - a[0]),
        (-d[1], a[1] - bx[1]),
        (d[1], bx[3] - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| {
        (
            [a[0] + t0 * d[0], a[1] + t0 * d[1]],
            [a[0] + t1 * d[0], a[1] + t1 * d[1]],
        )
    })
}

fn push_polyline(
    list: &mut DrawList,
    pts: &[[f64; 2]],
    closed: bool,
    half_width: f64,
    colour: Rgba,
    viewport: [f64; 4],
) {
    let n = pts.len();
    if n < 2 {
        return;
    }
    let segments = if closed { n } else { n - 1 };
    for i in 0..segments {
        push_segment(list, pts[i], pts[(i + 1) % n], half_width, colour, viewport);
    }
}

/// A circle of `radius` px about `centre`, as a polyline fine enough for a sagitta below 0.05 px.
fn push_circle(
    list: &mut DrawList,
    centre: [f64; 2],
    radius: f64,
    half_width: f64,
    colour: Rgba,
    viewport: [f64; 4],
) {
    if !(radius > 0.0 && radius.is_finite()) {
        return;
    }
    // Entirely outside, or the viewport entirely inside the circle: nothing to draw.
    let nearest = [
        centre[0].clamp(viewport[0], viewport[2]),
        centre[1].clamp(viewport[1], viewport[3]),
    ];
    let near = (nearest[0] - centre[0]).hypot(nearest[1] - centre[1]);
    let far = [viewport[0], viewport[2]]
        .iter()
        .flat_map(|&x| [viewport[1], viewport[3]].map(|y| (x - centre[0]).hypot(y - centre[1])))
        .fold(0.0, f64::max);
    if near > radius + 2.0 || far < radius - 2.0 {
        return;
    }
    // Sagitta r (1 − cos(π/n)) ≈ r π² / (2 n²) ≤ 0.05 px.
    let n = ((std::f64::consts::PI * (radius / 0.1).sqrt()).ceil() as usize).clamp(48, 1 << 16);
    let step = std::f64::consts::TAU / n as f64;
    let mut prev = [centre[0] + radius, centre[1]];
    for k in 1..=n {
        let t = step * k as f64;
        let p = [centre[0] + radius * t.cos(), centre[1] + radius * t.sin()];
        push_segment(list, prev, p, half_width, colour, viewport);
        prev = p;
    }
}

fn push_arrow(
    list: &mut DrawList,
    from: [f64; 2],
    dir: [f64; 2],
    len: f64,
    half_width: f64,
    colour: Rgba,
    viewport: [f64; 4],
) {
    if len.is_nan() || len <= 1.0 {
        return;
    }
    let tip = [from[0] + len * dir[0], from[1] + len * dir[1]];
    push_segment(list, from, tip, half_width, colour, viewport);
    let head = (0.25 * len).clamp(5.0, 12.0);
    for side in [-1.0, 1.0] {
        // Rotate −dir by ±25°.
        let (s, c) = (side * 25f64.to_radians()).sin_cos();
        let back = [-dir[0], -dir[1]];
        let w = [c * back[0] - s * back[1], s * back[0] + c * back[1]];
        push_segment(
            list,
            tip,
            [tip[0] + head * w[0], tip[1] + head * w[1]],
            half_width,
            colour,
            viewport,
        );
    }
}

fn push_disc(
    list: &mut DrawList,
    centre: [f64; 2],
    radius: f64,
    border: f64,
    fill: Rgba,
    stroke: Rgba,
    viewport: [f64; 4],
) {
    if !centre[0].is_finite()
        || !centre[1].is_finite()
        || !bbox_hits(centre, centre, radius + 1.0, viewport)
    {
        return;
    }
    let i = list.discs.len() as u32;
    list.discs.push(DiscInstance {
        centre_px: to_f32(centre),
        radius_px: radius as f32,
        border_px: border as f32,
        fill,
        border: stroke,
    });
    match list.commands.last_mut() {
        Some(DrawCommand::Discs(r)) if r.end == i => r.end = i + 1,
        _ => list.commands.push(DrawCommand::Discs(i..i + 1)),
    }
}

/// Sectors of the fill decomposition (see [`fill_triangles`]).
const FILL_SECTORS: usize = 64;

/// Triangles whose even–odd coverage is exactly the interior of the closed `outline`, for any
/// simple outline (convex or not, star-shaped about `centre` or not), appended to `out`.
///
/// A fan from `centre` would do, but on a gear its triangles are slivers as long as the radius,
/// which a software rasteriser pays for by their bounding boxes. Instead each outline segment
/// p_i p_{i+1} is fanned from a point Q_j of a coarse inner polygon (one per 1/64 of a turn, on a
/// circle inside the outline) chosen by the sector of p_i; where the sector changes at p_i from
/// j to k a connector triangle (Q_j, p_i, Q_k) is added, and the fan (centre, Q_j, Q_k) closes the
/// chain. As 1-chains mod 2 the boundaries of these triangles sum to the outline itself (every
/// added edge appears twice), so the stencil's parity equals the polygon's even–odd interior.
pub fn fill_triangles(centre: [f64; 2], outline: &[[f64; 2]], out: &mut Vec<[f64; 2]>) {
    let n = outline.len();
    if n < 3 {
        return;
    }
    let r_in = 0.9
        * outline
            .iter()
            .map(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]))
            .fold(f64::INFINITY, f64::min);
    let sector_angle = std::f64::consts::TAU / FILL_SECTORS as f64;
    let sector = |p: [f64; 2]| {
        let a = (p[1] - centre[1])
            .atan2(p[0] - centre[0])
            .rem_euclid(std::f64::consts::TAU);
        ((a / sector_angle) as usize).min(FILL_SECTORS - 1)
    };
    let q = |j: usize| {
        let a = (j as f64 + 0.5) * sector_angle;
        [centre[0] + r_in * a.cos(), centre[1] + r_in * a.sin()]
    };
    let first = sector(outline[0]);
    let mut current = first;
    for i in 0..n {
        let a = outline[i];
        let b = outline[(i + 1) % n];
        let j = sector(a);
        if j != current {
            out.extend_from_slice(&[q(current), a, q(j)]);
            out.extend_from_slice(&[centre, q(current), q(j)]);
            current = j;
        }
        out.extend_from_slice(&[q(j), a, b]);
    }
    // Close the chain at p_0 (the loop started in `first`).
    if current != first {
        out.extend_from_slice(&[q(current), outline[0], q(first)]);
        out.extend_from_slice(&[centre, q(current), q(first)]);
    }
}

/// A filled polygon: [`fill_triangles`] into the stencil, then a cover quad over `bounds`.
fn push_fill(
    list: &mut DrawList,
    centre: [f64; 2],
    outline: &[[f64; 2]],
    bounds: [f64; 4],
    viewport: [f64; 4],
    colour: Rgba,
    scratch: &mut Vec<[f64; 2]>,
) {
    let n = outline.len();
    if n < 3
        || !bbox_hits(
            [bounds[0], bounds[1]],
            [bounds[2], bounds[3]],
            0.0,
            viewport,
        )
    {
        return;
    }
    let f0 = list.fan.len() as u32;
    scratch.clear();
    fill_triangles(centre, outline, scratch);
    list.fan.extend(scratch.iter().map(|&p| FanVertex {
        position_px: to_f32(p),
    }));
    let f1 = list.fan.len() as u32;
    // The cover quad only needs to span the visible part.
    let b = [
        bounds[0].max(viewport[0]),
        bounds[1].max(viewport[1]),
        bounds[2].min(viewport[2]),
        bounds[3].min(viewport[3]),
    ];
    let c0 = list.cover.len() as u32;
    for p in [
        [b[0], b[1]],
        [b[2], b[1]],
        [b[2], b[3]],
        [b[0], b[1]],
        [b[2], b[3]],
        [b[0], b[3]],
    ] {
        list.cover.push(CoverVertex {
            position_px: to_f32(p),
            colour,
        });
    }
    let c1 = list.cover.len() as u32;
    list.commands.push(DrawCommand::Fill {
        fan: f0..f1,
        cover: c0..c1,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_part_of_a_segment_inside_the_box() {
        let (a, b) = clip_to_box([-10.0, 5.0], [20.0, 5.0], [0.0, 0.0, 10.0, 10.0]).unwrap();
        assert_eq!((a, b), ([0.0, 5.0], [10.0, 5.0]));
        assert!(clip_to_box([-10.0, 50.0], [20.0, 50.0], [0.0, 0.0, 10.0, 10.0]).is_none());
    }

    /// Even–odd point-in-polygon by ray casting (the independent reference).
    fn inside_even_odd(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
        let mut inside = false;
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x > p[0] {
                    inside = !inside;
                }
            }
        }
        inside
    }

    fn in_triangle(t: &[[f64; 2]], p: [f64; 2]) -> bool {
        let cross = |a: [f64; 2], b: [f64; 2]| {
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        };
        let (d1, d2, d3) = (cross(t[0], t[1]), cross(t[1], t[2]), cross(t[2], t[0]));
        let neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
        let pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
        !(neg && pos)
    }

    #[test]
    fn fill_triangles_cover_exactly_the_even_odd_interior_of_a_non_star_shaped_outline() {
        // A "gear" whose teeth curl back (polar angle not monotonic along the outline, so a plain
        // fan from the centre is not a triangulation) and a centre off the middle.
        let mut poly = Vec::new();
        for k in 0..12 {
            let a0 = std::f64::consts::TAU * k as f64 / 12.0;
            for (r, da) in [
                (60.0, 0.0),
                (95.0, 0.05),
                (100.0, 0.30),
                (80.0, 0.12),
                (60.0, 0.4),
            ] {
                let a = a0 + da;
                poly.push([r * a.cos(), r * a.sin()]);
            }
        }
        let centre = [7.0, -3.0];
        let mut tris = Vec::new();
        fill_triangles(centre, &poly, &mut tris);
        assert_eq!(tris.len() % 3, 0);
        // 101 × 101 sample points on an irrational offset grid (never exactly on an edge).
        let mut mismatches = 0;
        for i in 0..101 {
            for j in 0..101 {
                let p = [
                    -110.0 + 2.2 * i as f64 + 0.013,
                    -110.0 + 2.2 * j as f64 + 0.0071,
                ];
                let count = tris.chunks_exact(3).filter(|t| in_triangle(t, p)).count();
                if (count % 2 == 1) != inside_even_odd(&poly, p) {
                    mismatches += 1;
                }
            }
        }
        assert_eq!(mismatches, 0);
    }

    #[test]
    fn exaggeration_one_leaves_the_true_pose() {
        let pose = Pose {
            centre: [0.1, 1e-5],
            angle: 0.3,
        };
        assert_eq!(exaggerated_pose(&pose, [0.0, 1e-5], 1.0), pose);
        // × 1000: the displacement from nominal (0.1, 0) becomes 1000 × 1e-5.
        let p = exaggerated_pose(&pose, [0.0, 1e-5], 1000.0);
        assert!((p.centre[1] - 1e-2).abs() < 1e-15);
    }
}
