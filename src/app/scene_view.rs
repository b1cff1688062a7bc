//! The explorer's central view: the gear scene drawn through the wgpu paint callback, with the
//! camera's input handling and the overlay of readouts, scale bar and legend.
//!
//! One frame is three steps: [`SceneView::input`] moves the camera (drag, wheel, pinch,
//! double-click), [`SceneView::paint`] adds the paint callback (or a fallback without wgpu),
//! [`paint_overlay`] writes the readouts on top.

use super::worker::RunResult;
use crate::contact::flank_view::flank_view;
use crate::geometry::Member;
use crate::render::callback::SceneCallback;
use crate::render::draw_list::exaggerated_pose;
use crate::render::{Builder, Camera, RenderOptions, SceneInput, View};
use crate::scene::{ContactFrame, SceneFrame, SceneStatic};
use eframe::egui;
use std::sync::Arc;

/// Background of the view while nothing can be drawn (the palette's background, sRGB).
const EMPTY_BACKGROUND: egui::Color32 = egui::Color32::from_rgb(24, 27, 33);

/// The scene's camera, display options and draw-list builder (CPU state only).
pub struct SceneView {
    camera: Option<Camera>,
    /// The viewport the scene was last drawn in.
    last_viewport: Option<Viewport>,
    /// A framing asked for, applied on the next frame (its size is known only then).
    pending_view: Option<View>,
    pub options: RenderOptions,
    builder: Builder,
    /// Whether the wgpu callback resources are installed (otherwise a fallback is shown).
    has_wgpu: bool,
    /// The modified flanks drawn over the teeth.
    pub flank: FlankOverlay,
}

/// The modified working flanks ([`crate::contact::flank_view`]): each modified tooth's
/// flank with its removal from the involute exaggerated, over the unmodified flank, the relief
/// starts marked. Drawn only for a gear with a modification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankOverlay {
    pub show: bool,
    /// Magnification of the removal (micrometres to the scale of a tooth), in
    /// [`FLANK_EXAGGERATION`].
    pub exaggeration: f64,
}

/// Range of the flank overlay's magnification (the issue asks for ×100 … ×2000).
pub const FLANK_EXAGGERATION: std::ops::RangeInclusive<f64> = 100.0..=2000.0;
/// Points per drawn flank.
const FLANK_SAMPLES: usize = 48;
const FLANK_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 215, 90);
const IDEAL_FLANK_COLOUR: egui::Color32 =
    egui::Color32::from_rgba_premultiplied(140, 140, 150, 160);

impl Default for FlankOverlay {
    fn default() -> Self {
        Self {
            show: true,
            exaggeration: 500.0,
        }
    }
}

/// Where the view lies on screen: its rect [pt], points → pixels, and its size [px].
#[derive(Debug, Clone, Copy)]
struct Viewport {
    rect: egui::Rect,
    pixels_per_point: f64,
    size_px: [f64; 2],
}

impl Viewport {
    fn new(rect: egui::Rect, pixels_per_point: f64) -> Self {
        Self {
            rect,
            pixels_per_point,
            size_px: [
                (f64::from(rect.width()) * pixels_per_point)
                    .round()
                    .max(1.0),
                (f64::from(rect.height()) * pixels_per_point)
                    .round()
                    .max(1.0),
            ],
        }
    }

    /// A screen position [pt] as pixels from the view's top-left corner.
    fn px(&self, pos: egui::Pos2) -> [f64; 2] {
        [
            f64::from(pos.x - self.rect.left()) * self.pixels_per_point,
            f64::from(pos.y - self.rect.top()) * self.pixels_per_point,
        ]
    }
}

/// What the view shows this frame.
pub struct Shown<'a> {
    pub run: Option<&'a RunResult>,
    /// Index of the frame shown.
    pub index: usize,
    /// Contacts over one mesh cycle (the traced path of contact).
    pub trace: &'a [ContactFrame],
    /// What the solver is doing, when there is nothing to show yet.
    pub busy: Option<&'a str>,
}

impl SceneView {
    pub fn new(view: View, options: RenderOptions, has_wgpu: bool) -> Self {
        Self {
            camera: None,
            last_viewport: None,
            pending_view: Some(view),
            options,
            builder: Builder::new(),
            has_wgpu,
            flank: FlankOverlay::default(),
        }
    }

    /// Where the world point `p` [m] was drawn in the last frame [pt]; `None` before the scene
    /// was first drawn.
    pub fn world_to_screen(&self, p: [f64; 2]) -> Option<egui::Pos2> {
        let (cam, vp) = (self.camera.as_ref()?, self.last_viewport.as_ref()?);
        let px = cam.world_to_px(p, vp.size_px);
        Some(egui::pos2(
            vp.rect.left() + (px[0] / vp.pixels_per_point) as f32,
            vp.rect.top() + (px[1] / vp.pixels_per_point) as f32,
        ))
    }

    /// Frames the camera on `view` on the next frame.
    pub fn frame_view(&mut self, view: View) {
        self.pending_view = Some(view);
    }

    /// Draws the view into all of `ui`'s available space.
    pub fn ui(&mut self, ui: &mut egui::Ui, shown: &Shown<'_>) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let vp = Viewport::new(rect, f64::from(ui.ctx().pixels_per_point()));
        let Some(run) = shown.run else {
            let text = shown
                .busy
                .map_or("waiting for the solver…".to_string(), |b| format!("{b}…"));
            placeholder(ui, rect, &text);
            return;
        };
        let scene = &run.source.scene;
        self.last_viewport = Some(vp);
        super::marks::mark(ui.ctx(), super::marks::SCENE, rect);
        self.input(ui, &response, &vp, scene);
        let Some(frame) = run.frames.get(shown.index) else {
            return;
        };
        self.paint(ui, &vp, scene, frame, shown.trace);
        if let Some(cam) = &self.camera {
            let overlay = Overlay {
                frame,
                index: shown.index,
                frames: run.frames.len(),
                hover_world: response
                    .hover_pos()
                    .map(|p| cam.px_to_world(vp.px(p), vp.size_px)),
            };
            paint_overlay(&ui.painter_at(rect), &vp, cam, &self.options, &overlay);
        }
        self.flank_overlay(&ui.painter_at(rect), run, frame);
        self.event_rings(&ui.painter_at(rect), run);
    }

    /// Each modified tooth's working flank, placed with its gear's (exaggerated) pose as the
    /// renderer places the teeth: the unmodified flank thin and grey, the modified one over it,
    /// the relief starts as dots.
    fn flank_overlay(&self, painter: &egui::Painter, run: &RunResult, frame: &SceneFrame) {
        if !self.flank.show {
            return;
        }
        let source = &run.source;
        let gears = [
            (
                Member::Pinion,
                &frame.pinion_pose,
                frame.pinion_deflection,
                source.params.pinion.teeth,
            ),
            (
                Member::Gear,
                &frame.gear_pose,
                frame.gear_deflection,
                source.params.gear.teeth,
            ),
        ];
        for (member, pose, deflection, teeth) in gears {
            let pose = exaggerated_pose(pose, deflection, self.options.exaggeration);
            let screen = |p: &[f64; 2]| self.world_to_screen(pose.apply(*p));
            for tooth in 0..teeth as i32 {
                let Some(view) = flank_view(
                    &source.kinematics,
                    member,
                    tooth,
                    self.flank.exaggeration,
                    FLANK_SAMPLES,
                ) else {
                    continue;
                };
                let ideal: Option<Vec<egui::Pos2>> = view.ideal.iter().map(screen).collect();
                let modified: Option<Vec<egui::Pos2>> = view.modified.iter().map(screen).collect();
                let (Some(ideal), Some(modified)) = (ideal, modified) else {
                    return;
                };
                painter.line(ideal, egui::Stroke::new(1.0, IDEAL_FLANK_COLOUR));
                painter.line(modified, egui::Stroke::new(1.6, FLANK_COLOUR));
                for p in view.relief_starts.iter().filter_map(screen) {
                    painter.circle_filled(p, 2.5, FLANK_COLOUR);
                }
            }
        }
    }

    /// A ring of its kind's colour where each contact event of the run happened (true
    /// positions; the contact points of the frames share them up to the exaggerated bearing
    /// deflection).
    fn event_rings(&self, painter: &egui::Painter, run: &RunResult) {
        let Ok(events) = &run.events else { return };
        for e in events.iter().filter(|e| super::events_panel::is_shown(e)) {
            if let Some(p) = self.world_to_screen(e.point) {
                let colour = super::events_panel::colour(e.kind);
                painter.circle_stroke(p, 6.0, egui::Stroke::new(1.5, colour));
            }
        }
    }

    /// Input: pan with a drag, zoom with the wheel or a pinch about the cursor, double-click
    /// frames the whole pair; a pending framing is applied first.
    fn input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        vp: &Viewport,
        scene: &SceneStatic,
    ) {
        if let Some(v) = self.pending_view.take() {
            self.camera = Some(Camera::framing(v, scene, vp.size_px));
        }
        let cam = self
            .camera
            .get_or_insert_with(|| Camera::framing(View::Pair, scene, vp.size_px));
        if response.dragged() {
            let d = response.drag_delta();
            cam.pan_px([
                f64::from(d.x) * vp.pixels_per_point,
                f64::from(d.y) * vp.pixels_per_point,
            ]);
        }
        if let Some(pos) = response.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = (f64::from(scroll) * 0.003).exp() * f64::from(zoom);
            if (factor - 1.0).abs() > 1e-6 {
                cam.zoom_about(vp.px(pos), factor, vp.size_px);
            }
        }
        if response.double_clicked() {
            self.pending_view = Some(View::Pair);
        }
    }

    /// Paint: the frame's draw list through the wgpu paint callback, or a fallback.
    fn paint(
        &mut self,
        ui: &egui::Ui,
        vp: &Viewport,
        scene: &SceneStatic,
        frame: &SceneFrame,
        trace: &[ContactFrame],
    ) {
        let Some(cam) = &self.camera else { return };
        if !self.has_wgpu {
            placeholder(ui, vp.rect, "the scene needs the wgpu renderer");
            return;
        }
        let list = self.builder.build(
            &SceneInput {
                scene,
                frame,
                trace,
                camera: cam,
                options: &self.options,
            },
            [vp.size_px[0] as u32, vp.size_px[1] as u32],
        );
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            vp.rect,
            SceneCallback {
                list: Arc::new(list.clone()),
            },
        ));
    }
}

/// An empty view with a centred message.
fn placeholder(ui: &egui::Ui, rect: egui::Rect, text: &str) {
    ui.painter().rect_filled(rect, 0.0, EMPTY_BACKGROUND);
    ui.painter().text(
        rect.center(),
        egui::Align2::CENTER_CENTER,
        text,
        egui::FontId::proportional(18.0),
        egui::Color32::LIGHT_GRAY,
    );
}

/// What the overlay reads out.
struct Overlay<'a> {
    frame: &'a SceneFrame,
    index: usize,
    frames: usize,
    /// World point under the pointer [m].
    hover_world: Option<[f64; 2]>,
}

const OVERLAY_GREY: egui::Color32 = egui::Color32::from_gray(220);

/// Overlay: readouts (top left), pointer position (top right), scale bar (bottom right),
/// contact legend (bottom left).
fn paint_overlay(
    painter: &egui::Painter,
    vp: &Viewport,
    cam: &Camera,
    options: &RenderOptions,
    o: &Overlay<'_>,
) {
    readouts(painter, vp.rect, options, o);
    if let Some(w) = o.hover_world {
        painter.text(
            egui::pos2(vp.rect.right() - 10.0, vp.rect.top() + 8.0),
            egui::Align2::RIGHT_TOP,
            format!("x = {:9.4} mm  y = {:9.4} mm", w[0] * 1e3, w[1] * 1e3),
            egui::FontId::monospace(12.0),
            OVERLAY_GREY,
        );
    }
    scale_bar(painter, vp, cam);
    legend(painter, vp.rect, options);
}

/// The frame's angle, time, exaggeration and transmission error, then one line per contact.
fn readouts(painter: &egui::Painter, rect: egui::Rect, options: &RenderOptions, o: &Overlay<'_>) {
    let frame = o.frame;
    let mut lines = vec![
        (
            format!(
                "Γp = {:8.3}°   t = {:.5} s   frame {}/{}",
                frame.pinion_angle.to_degrees(),
                frame.time,
                o.index + 1,
                o.frames
            ),
            OVERLAY_GREY,
        ),
        (
            format!(
                "deflection × {:.0}   TE = {:+.3} µm",
                options.exaggeration,
                frame.transmission_error * 1e6
            ),
            OVERLAY_GREY,
        ),
    ];
    for c in &frame.contacts {
        lines.push((
            format!(
                "tooth {:>3}/{:<3} {:<26} F = {:8.1} N  δ = {:+7.2} µm  off-line {:+6.2} µm{}",
                c.pinion_tooth,
                c.gear_tooth,
                c.kind.name(),
                c.force,
                c.overlap * 1e6,
                c.distance_from_line_of_action * 1e6,
                if c.back_flank { "  BACK FLANK" } else { "" }
            ),
            rgba_to_color32(options.palette.contact_frame(c)),
        ));
    }
    text_panel(
        painter,
        egui::pos2(rect.left() + 10.0, rect.top() + 8.0),
        lines,
    );
}

/// Line spacing of the overlay's text panels [pt].
const LINE_HEIGHT: f32 = 17.0;

/// Lines of monospace text from `origin` down, on a translucent dark panel so that they read
/// over the teeth as over the background.
fn text_panel(painter: &egui::Painter, origin: egui::Pos2, lines: Vec<(String, egui::Color32)>) {
    let galleys: Vec<_> = lines
        .into_iter()
        .map(|(text, colour)| painter.layout_no_wrap(text, egui::FontId::monospace(13.0), colour))
        .collect();
    let width = galleys.iter().map(|g| g.size().x).fold(0.0, f32::max);
    let height = LINE_HEIGHT * galleys.len() as f32;
    painter.rect_filled(
        egui::Rect::from_min_size(
            origin - egui::vec2(6.0, 4.0),
            egui::vec2(width + 12.0, height + 6.0),
        ),
        4.0,
        egui::Color32::from_black_alpha(150),
    );
    for (i, galley) in galleys.into_iter().enumerate() {
        let pos = origin + egui::vec2(0.0, LINE_HEIGHT * i as f32);
        painter.galley(pos, galley, OVERLAY_GREY);
    }
}

/// A scale bar of a round length of about 120 pt.
fn scale_bar(painter: &egui::Painter, vp: &Viewport, cam: &Camera) {
    let m_per_pt = 1.0 / (cam.pixels_per_metre / vp.pixels_per_point);
    let nice = round_length(120.0 * m_per_pt);
    let w = (nice / m_per_pt) as f32;
    let base = egui::pos2(vp.rect.right() - 20.0 - w, vp.rect.bottom() - 20.0);
    painter.line_segment(
        [base, base + egui::vec2(w, 0.0)],
        egui::Stroke::new(2.0, OVERLAY_GREY),
    );
    painter.text(
        base + egui::vec2(w / 2.0, -4.0),
        egui::Align2::CENTER_BOTTOM,
        fmt_length(nice),
        egui::FontId::monospace(12.0),
        OVERLAY_GREY,
    );
}

/// The largest of 1, 2, 5, 10 × a power of ten not above `target` [m].
fn round_length(target: f64) -> f64 {
    let pow = 10f64.powf(target.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * pow)
        .filter(|v| *v <= target)
        .fold(pow, f64::max)
}

/// The colours of the contact kinds.
fn legend(painter: &egui::Painter, rect: egui::Rect, options: &RenderOptions) {
    let p = &options.palette;
    let entries = [
        ("involute–involute", p.involute_contact),
        ("pinion tip on gear flank", p.pinion_tip_contact),
        ("gear tip on pinion flank", p.gear_tip_contact),
        ("back flanks (rattle)", p.back_flank_contact),
    ];
    for (k, (name, col)) in entries.iter().enumerate() {
        let at = egui::pos2(
            rect.left() + 16.0,
            rect.bottom() - 20.0 - 17.0 * (entries.len() - 1 - k) as f32,
        );
        painter.circle_filled(at, 5.0, rgba_to_color32(*col));
        painter.text(
            at + egui::vec2(10.0, 0.0),
            egui::Align2::LEFT_CENTER,
            *name,
            egui::FontId::proportional(13.0),
            OVERLAY_GREY,
        );
    }
}

fn rgba_to_color32(c: [f32; 4]) -> egui::Color32 {
    egui::Color32::from_rgba_unmultiplied(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
        (c[3] * 255.0) as u8,
    )
}

fn fmt_length(m: f64) -> String {
    if m >= 1e-3 {
        format!("{} mm", m * 1e3)
    } else if m >= 1e-6 {
        format!("{} µm", (m * 1e6 * 1000.0).round() / 1000.0)
    } else {
        format!("{} nm", (m * 1e9).round())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_bar_takes_the_largest_round_length_that_fits() {
        // 1-2-5 steps: 3.7 mm → 2 mm, 0.9 mm → 0.5 mm, 25 mm → 20 mm.
        assert!((round_length(3.7e-3) - 2e-3).abs() < 1e-15);
        assert!((round_length(0.9e-3) - 0.5e-3).abs() < 1e-15);
        assert!((round_length(25e-3) - 20e-3).abs() < 1e-15);
    }
}
