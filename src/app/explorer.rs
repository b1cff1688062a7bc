//! The explorer window: the scene, the panels, playback, plots, export.
//!
//! CPU state only (egui's custom3d_wgpu pattern): the GPU objects live in egui-wgpu's callback
//! resources ([`crate::render::callback`]); each frame adds a paint callback carrying the
//! frame's draw list. The solver runs on the [`Worker`] thread.

use super::params_panel::ParamsPanel;
use super::plots::{PlotTab, Traces};
use super::sweep_panel::{SweepAction, SweepPanel};
use super::worker::{ModelChoice, RunMode, RunRequest, RunResult, Worker, WorkerEvent};
use crate::render::callback::{SceneCallback, SceneRenderResources};
use crate::render::style::EXAGGERATION_LIMITS;
use crate::render::{Builder, Camera, RenderOptions, View};
use crate::scene::ContactFrame;
use crate::Params;
use eframe::egui;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Options of `gearscope explore`.
#[derive(Debug, Clone, Default)]
pub struct ExploreOptions {
    /// Take a screenshot to this PNG after `frames` frames (once the first run is shown) and exit.
    pub screenshot: Option<PathBuf>,
    pub frames: u32,
    /// Initial view (default: the whole pair).
    pub view: Option<View>,
    /// Initial deflection exaggeration.
    pub exaggeration: Option<f64>,
    /// Initial pinion speed [rpm].
    pub rpm: Option<f64>,
    /// Initial solver (default: dynamic).
    pub mode: Option<RunMode>,
    /// Initial mesh force model (default: finite element).
    pub model: Option<ModelChoice>,
    /// Start a speed sweep (from, to, step [rpm]) at once and show its tab.
    pub sweep: Option<[f64; 3]>,
    /// Plot tab shown first.
    pub plot: Option<PlotTab>,
}

/// Screenshot progress, shared with egui's screenshot callback.
const SHOT_NONE: u8 = 0;
const SHOT_REQUESTED: u8 = 1;
const SHOT_SAVED: u8 = 2;
const SHOT_FAILED: u8 = 3;

pub struct ExplorerApp {
    params: Params,
    params_panel: ParamsPanel,
    worker: Option<Worker>,
    busy: Option<String>,
    error: Option<String>,
    run: Option<RunResult>,
    trace: Vec<ContactFrame>,
    traces: Traces,
    // Run controls.
    mode: RunMode,
    model: ModelChoice,
    /// Pair stiffness of the linear stand-in model [N/m].
    linear_stiffness: f64,
    sweep: SweepPanel,
    speed_rpm: f64,
    stiff_bearings: bool,
    playing: bool,
    /// Wall-clock seconds per simulated second.
    slow_motion: f64,
    /// Frame position (fractional while playing).
    cursor: f64,
    last_tick: Option<Instant>,
    // Scene.
    camera: Option<Camera>,
    pending_view: Option<View>,
    options: RenderOptions,
    builder: Builder,
    has_wgpu: bool,
    // Plots, export.
    plot_tab: PlotTab,
    export_path: String,
    export_message: Option<String>,
    // Screenshot mode.
    shot: Option<(PathBuf, u32)>,
    shot_state: Arc<AtomicU8>,
    frames_shown: u32,
    started: Instant,
}

impl ExplorerApp {
    pub fn new(cc: &eframe::CreationContext<'_>, params: Params, opts: &ExploreOptions) -> Self {
        let has_wgpu = SceneRenderResources::install(cc.wgpu_render_state.as_ref());
        let ctx = cc.egui_ctx.clone();
        let worker = Worker::spawn(move || ctx.request_repaint()).ok();
        let mut app = Self {
            params,
            params_panel: ParamsPanel::new(&params),
            worker,
            busy: None,
            error: None,
            run: None,
            trace: Vec::new(),
            traces: Traces::default(),
            mode: opts.mode.unwrap_or(RunMode::Dynamic),
            model: opts.model.unwrap_or(ModelChoice::FiniteElement),
            linear_stiffness: 2.0e8,
            sweep: SweepPanel::default(),
            speed_rpm: opts.rpm.unwrap_or(2000.0),
            stiff_bearings: false,
            playing: true,
            slow_motion: 2000.0,
            cursor: 0.0,
            last_tick: None,
            camera: None,
            pending_view: Some(opts.view.unwrap_or(View::Pair)),
            options: RenderOptions {
                exaggeration: opts.exaggeration.unwrap_or(1.0),
                ..RenderOptions::default()
            },
            builder: Builder::new(),
            has_wgpu,
            plot_tab: opts.plot.unwrap_or(PlotTab::ToothForces),
            export_path: "gearscope_traces.csv".into(),
            export_message: None,
            shot: opts.screenshot.clone().map(|p| (p, opts.frames.max(1))),
            shot_state: Arc::new(AtomicU8::new(SHOT_NONE)),
            frames_shown: 0,
            started: Instant::now(),
        };
        app.restart();
        if let (Some([from_rpm, to_rpm, step_rpm]), Some(w)) = (opts.sweep, &app.worker) {
            app.plot_tab = PlotTab::Sweep;
            app.sweep.from_rpm = from_rpm;
            app.sweep.to_rpm = to_rpm;
            app.sweep.step_rpm = step_rpm;
            app.sweep.running = true;
            w.submit_sweep(
                app.request(),
                crate::analysis::sweep::SweepSettings {
                    from_rpm,
                    to_rpm,
                    step_rpm,
                    stiff_bearings: app.stiff_bearings,
                    ..Default::default()
                },
            );
        }
        app
    }

    /// (Re)starts the worker on the current parameters and run settings.
    fn restart(&mut self) {
        let Some(w) = &self.worker else {
            self.error = Some("the solver thread could not be started".into());
            return;
        };
        w.submit(self.request());
        self.busy = Some("queued".into());
    }

    fn request(&self) -> RunRequest {
        RunRequest {
            params: self.params,
            mode: self.mode,
            model: self.model,
            speed_rpm: self.speed_rpm,
            stiff_bearings: self.stiff_bearings,
            samples_per_cycle: 120,
        }
    }

    fn poll_worker(&mut self) {
        let Some(w) = &self.worker else { return };
        let latest = w.latest();
        for ev in w.poll() {
            match ev {
                WorkerEvent::Busy { generation, what } if generation == latest => {
                    self.busy = Some(what)
                }
                WorkerEvent::Run(r) if r.generation == latest => {
                    self.busy = None;
                    self.error = None;
                    // One mesh cycle of contact points traces the whole path of contact.
                    let cycle = r.source.mesh_cycle_angle();
                    let first = r.frames.first().map_or(0.0, |f| f.pinion_angle);
                    self.trace = r
                        .frames
                        .iter()
                        .take_while(|f| f.pinion_angle - first < cycle)
                        .flat_map(|f| f.contacts.iter().copied())
                        .collect();
                    self.traces = Traces::from_frames(&r.frames);
                    self.cursor = self.cursor.min(r.frames.len().saturating_sub(1) as f64);
                    if !r.critical_speeds.is_empty() {
                        self.sweep.critical_speeds = r.critical_speeds.clone();
                    }
                    self.run = Some(*r);
                }
                WorkerEvent::Failed { generation, error } if generation == latest => {
                    self.busy = None;
                    self.error = Some(error);
                }
                WorkerEvent::SweepProgress(p) => self.sweep.progress = Some(p),
                WorkerEvent::SweepDone {
                    rows,
                    cancelled,
                    critical_speeds,
                } => {
                    self.sweep.running = false;
                    self.sweep.message = Some(format!(
                        "{} speeds{}",
                        rows.len(),
                        if cancelled { " (cancelled)" } else { "" }
                    ));
                    self.sweep.rows = rows;
                    if !critical_speeds.is_empty() {
                        self.sweep.critical_speeds = critical_speeds;
                    }
                }
                WorkerEvent::SweepFailed(e) => {
                    self.sweep.running = false;
                    self.sweep.message = Some(format!("⚠ {e}"));
                }
                _ => {}
            }
        }
    }

    fn frame_count(&self) -> usize {
        self.run.as_ref().map_or(0, |r| r.frames.len())
    }

    fn current_index(&self) -> usize {
        let n = self.frame_count();
        if n == 0 {
            0
        } else {
            (self.cursor.floor().max(0.0) as usize).min(n - 1)
        }
    }

    fn advance_playback(&mut self) {
        let now = Instant::now();
        let dt = self
            .last_tick
            .map_or(0.0, |t| now.duration_since(t).as_secs_f64())
            .min(0.1);
        self.last_tick = Some(now);
        let Some(run) = &self.run else { return };
        let n = run.frames.len();
        if !self.playing || n < 2 {
            return;
        }
        // Simulated time per frame.
        let dt_frame = (run.frames[n - 1].time - run.frames[0].time) / (n - 1) as f64;
        if dt_frame.is_nan() || dt_frame <= 0.0 {
            return;
        }
        self.cursor += dt / self.slow_motion.max(1.0) / dt_frame;
        self.cursor = self.cursor.rem_euclid(n as f64);
    }

    /// Space: play/pause; ← →: single step; P / M: whole pair / mesh zone.
    fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let n = self.frame_count();
        ctx.input(|i| {
            if i.key_pressed(egui::Key::Space) {
                self.playing = !self.playing;
            }
            if n > 0 && i.key_pressed(egui::Key::ArrowRight) {
                self.playing = false;
                self.cursor = (self.cursor.floor() + 1.0).rem_euclid(n as f64);
            }
            if n > 0 && i.key_pressed(egui::Key::ArrowLeft) {
                self.playing = false;
                self.cursor = (self.cursor.floor() - 1.0).rem_euclid(n as f64);
            }
            if i.key_pressed(egui::Key::P) {
                self.pending_view = Some(View::Pair);
            }
            if i.key_pressed(egui::Key::M) {
                self.pending_view = Some(View::Mesh);
            }
        });
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("gearscope");
            ui.separator();
            if ui.button("Whole pair").clicked() {
                self.pending_view = Some(View::Pair);
            }
            if ui.button("Mesh zone").clicked() {
                self.pending_view = Some(View::Mesh);
            }
            ui.separator();
            ui.label("deflection ×");
            ui.add(
                egui::Slider::new(
                    &mut self.options.exaggeration,
                    EXAGGERATION_LIMITS.0..=EXAGGERATION_LIMITS.1,
                )
                .logarithmic(true)
                .max_decimals(0),
            )
            .on_hover_text(
                "bearing deflections drawn this many times their size; ghost = undeflected",
            );
            ui.separator();
            ui.checkbox(&mut self.options.show_circles, "circles");
            ui.checkbox(&mut self.options.show_line_of_action, "line of action");
            ui.checkbox(&mut self.options.show_trace, "path trace");
            ui.checkbox(&mut self.options.show_force_arrows, "forces");
            ui.checkbox(&mut self.options.show_ghost, "ghost");
            ui.separator();
            if let Some(what) = &self.busy {
                ui.spinner();
                ui.label(what.as_str());
            } else if let Some(e) = &self.error {
                ui.colored_label(egui::Color32::from_rgb(235, 90, 90), format!("⚠ {e}"));
            } else if let Some(r) = &self.run {
                ui.weak(r.description.as_str());
            }
        });
    }

    fn run_controls(&mut self, ui: &mut egui::Ui) {
        let mut restart = false;
        egui::Grid::new("run").num_columns(2).show(ui, |ui| {
            ui.label("solver");
            egui::ComboBox::from_id_salt("mode")
                .selected_text(self.mode.name())
                .show_ui(ui, |ui| {
                    for m in [RunMode::Dynamic, RunMode::Static, RunMode::Kinematic] {
                        restart |= ui.selectable_value(&mut self.mode, m, m.name()).changed();
                    }
                });
            ui.end_row();
            ui.label("mesh model");
            let is_fe = matches!(self.model, ModelChoice::FiniteElement);
            egui::ComboBox::from_id_salt("model")
                .selected_text(if is_fe {
                    "finite element + Hertz"
                } else {
                    "linear stand-in"
                })
                .show_ui(ui, |ui| {
                    if ui
                        .selectable_label(is_fe, "finite element + Hertz")
                        .clicked()
                        && !is_fe
                    {
                        self.model = ModelChoice::FiniteElement;
                        restart = true;
                    }
                    if ui.selectable_label(!is_fe, "linear stand-in").clicked() && is_fe {
                        self.model = ModelChoice::Linear(self.linear_stiffness);
                        restart = true;
                    }
                });
            ui.end_row();
            if let ModelChoice::Linear(k) = &mut self.model {
                ui.label("pair stiffness [N/m]");
                if ui
                    .add(egui::DragValue::new(k).range(1e6..=1e11).speed(1e6))
                    .changed()
                {
                    self.linear_stiffness = *k;
                    restart = true;
                }
                ui.end_row();
            }
            ui.label("speed [rpm]");
            restart |= ui
                .add(
                    egui::DragValue::new(&mut self.speed_rpm)
                        .range(1.0..=20_000.0)
                        .speed(10.0),
                )
                .on_hover_text("pinion speed")
                .changed();
            ui.end_row();
            ui.label("friction μ");
            let mut mu = self.params.mesh.friction_coefficient;
            if ui
                .add(
                    egui::DragValue::new(&mut mu)
                        .range(0.0..=1.0)
                        .speed(0.005)
                        .max_decimals(3),
                )
                .changed()
            {
                self.params.mesh.friction_coefficient = mu;
                self.params_panel.draft.mesh.friction_coefficient = mu;
                restart = true;
            }
            ui.end_row();
            ui.label("stiff bearings");
            restart |= ui.checkbox(&mut self.stiff_bearings, "").changed();
            ui.end_row();
            ui.label("slow motion ×");
            ui.add(
                egui::Slider::new(&mut self.slow_motion, 1.0..=100_000.0)
                    .logarithmic(true)
                    .max_decimals(0),
            )
            .on_hover_text("wall-clock seconds per simulated second");
            ui.end_row();
        });
        ui.horizontal(|ui| {
            if ui
                .button(if self.playing { "Pause" } else { "Play" })
                .clicked()
            {
                self.playing = !self.playing;
            }
            let n = self.frame_count();
            if ui.button("< step").on_hover_text("step back").clicked() && n > 0 {
                self.playing = false;
                self.cursor = (self.current_index() as f64 - 1.0).rem_euclid(n as f64);
            }
            if ui.button("step >").on_hover_text("single step").clicked() && n > 0 {
                self.playing = false;
                self.cursor = (self.current_index() as f64 + 1.0).rem_euclid(n as f64);
            }
        });
        let n = self.frame_count();
        if n > 1 {
            let mut idx = self.current_index();
            if ui
                .add(egui::Slider::new(&mut idx, 0..=n - 1).text("frame"))
                .changed()
            {
                self.playing = false;
                self.cursor = idx as f64;
            }
        }
        if restart {
            self.restart();
        }
    }

    fn sweep_ui(&mut self, ui: &mut egui::Ui) {
        match self.sweep.ui(ui, self.stiff_bearings) {
            Some(SweepAction::Start(settings)) => {
                if let Some(w) = &self.worker {
                    self.sweep.running = true;
                    self.sweep.progress = None;
                    self.sweep.rows.clear();
                    w.submit_sweep(self.request(), settings);
                }
            }
            Some(SweepAction::Cancel) => {
                if let Some(w) = &self.worker {
                    w.cancel_sweep.store(true, Ordering::Release);
                }
            }
            Some(SweepAction::JumpTo(rpm)) => {
                self.speed_rpm = (rpm / 10.0).round() * 10.0;
                self.mode = RunMode::Dynamic;
                self.restart();
            }
            None => {}
        }
    }

    fn display_controls(&mut self, ui: &mut egui::Ui) {
        ui.add(
            egui::Slider::new(&mut self.options.trace_magnification, 1.0..=1000.0)
                .logarithmic(true)
                .text("trace off-line ×"),
        )
        .on_hover_text("the trace's distance from the line of action, magnified");
        let mut show_overlap = self.options.overlap_magnification > 0.0;
        ui.horizontal(|ui| {
            ui.checkbox(&mut show_overlap, "overlap δ ×");
            let mut m = self.options.overlap_magnification.max(1.0);
            ui.add_enabled(
                show_overlap,
                egui::DragValue::new(&mut m).range(1.0..=1e5).speed(10.0),
            );
            self.options.overlap_magnification = if show_overlap { m } else { 0.0 };
        });
        ui.add(
            egui::Slider::new(&mut self.options.reference_force, 100.0..=100_000.0)
                .logarithmic(true)
                .text("reference force [N]"),
        );
    }

    fn export_controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("file");
            ui.text_edit_singleline(&mut self.export_path);
        });
        ui.horizontal(|ui| {
            if ui.button("Traces → CSV").clicked() {
                self.export_message = Some(match &self.run {
                    Some(r) => match super::plots::write_csv(
                        std::path::Path::new(&self.export_path),
                        &r.frames,
                    ) {
                        Ok(()) => format!("wrote {}", self.export_path),
                        Err(e) => format!("⚠ {e}"),
                    },
                    None => "nothing computed yet".into(),
                });
            }
            #[cfg(feature = "rerun")]
            if ui.button("Run → Rerun .rrd").clicked() {
                let path = PathBuf::from(self.export_path.replace(".csv", ".rrd"));
                self.export_message = Some(match &self.run {
                    Some(r) => match super::export::write_recording(&path, r) {
                        Ok(bytes) => {
                            format!("wrote {} ({:.2} MB)", path.display(), bytes as f64 / 1e6)
                        }
                        Err(e) => format!("⚠ {e}"),
                    },
                    None => "nothing computed yet".into(),
                });
            }
            if ui.button("Screenshot → PNG").clicked() {
                let path = PathBuf::from(self.export_path.replace(".csv", ".png"));
                self.request_screenshot(ui.ctx(), path.clone());
                self.export_message = Some(format!("screenshot → {}", path.display()));
            }
        });
        if let Some(m) = &self.export_message {
            ui.label(m.as_str());
        }
    }

    fn request_screenshot(&self, ctx: &egui::Context, path: PathBuf) {
        let state = Arc::clone(&self.shot_state);
        state.store(SHOT_REQUESTED, Ordering::Release);
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            let [w, h] = image.size;
            let rgba: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|c| c.to_srgba_unmultiplied())
                .collect();
            let ok = crate::render::offscreen::write_png(&path, w as u32, h as u32, &rgba);
            if let Err(e) = &ok {
                eprintln!("gearscope: screenshot: {e}");
            }
            state.store(
                if ok.is_ok() { SHOT_SAVED } else { SHOT_FAILED },
                Ordering::Release,
            );
            repaint.request_repaint();
        });
    }

    fn scene(&mut self, ui: &mut egui::Ui) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let ppp = f64::from(ui.ctx().pixels_per_point());
        let size_px = [
            (f64::from(rect.width()) * ppp).round().max(1.0),
            (f64::from(rect.height()) * ppp).round().max(1.0),
        ];
        let idx = self.current_index();
        let Some(run) = &self.run else {
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_rgb(24, 27, 33));
            let text = self
                .busy
                .clone()
                .map_or("waiting for the solver…".to_string(), |b| format!("{b}…"));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                text,
                egui::FontId::proportional(18.0),
                egui::Color32::LIGHT_GRAY,
            );
            return;
        };
        let scene = &run.source.scene;
        if let Some(v) = self.pending_view.take() {
            self.camera = Some(Camera::framing(v, scene, size_px));
        }
        let cam = self
            .camera
            .get_or_insert_with(|| Camera::framing(View::Pair, scene, size_px));
        // Pan with a drag, zoom with the wheel or a pinch about the cursor.
        if response.dragged() {
            let d = response.drag_delta();
            cam.pan_px([f64::from(d.x) * ppp, f64::from(d.y) * ppp]);
        }
        if let Some(pos) = response.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = (f64::from(scroll) * 0.003).exp() * f64::from(zoom);
            if (factor - 1.0).abs() > 1e-6 {
                let anchor = [
                    f64::from(pos.x - rect.left()) * ppp,
                    f64::from(pos.y - rect.top()) * ppp,
                ];
                cam.zoom_about(anchor, factor, size_px);
            }
        }
        if response.double_clicked() {
            self.pending_view = Some(View::Pair);
        }
        let Some(frame) = run.frames.get(idx) else {
            return;
        };
        if self.has_wgpu {
            let list = self.builder.build(
                &crate::render::SceneInput {
                    scene,
                    frame,
                    trace: &self.trace,
                    camera: cam,
                    options: &self.options,
                },
                [size_px[0] as u32, size_px[1] as u32],
            );
            ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                rect,
                SceneCallback {
                    list: Arc::new(list.clone()),
                },
            ));
        } else {
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_rgb(24, 27, 33));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "the scene needs the wgpu renderer",
                egui::FontId::proportional(18.0),
                egui::Color32::LIGHT_GRAY,
            );
        }
        // Overlay: readouts, legend and a scale bar.
        let painter = ui.painter_at(rect);
        let mut y = rect.top() + 8.0;
        let mut line = |text: String, colour: egui::Color32| {
            painter.text(
                egui::pos2(rect.left() + 10.0, y),
                egui::Align2::LEFT_TOP,
                text,
                egui::FontId::monospace(13.0),
                colour,
            );
            y += 17.0;
        };
        let grey = egui::Color32::from_gray(220);
        line(
            format!(
                "Γp = {:8.3}°   t = {:.5} s   frame {}/{}",
                frame.pinion_angle.to_degrees(),
                frame.time,
                idx + 1,
                run.frames.len()
            ),
            grey,
        );
        line(
            format!(
                "deflection × {:.0}   TE = {:+.3} µm",
                self.options.exaggeration,
                frame.transmission_error * 1e6
            ),
            grey,
        );
        for c in &frame.contacts {
            let col = self.options.palette.contact_frame(c);
            line(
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
                rgba_to_color32(col),
            );
        }
        if let Some(pos) = response.hover_pos() {
            let w = cam.px_to_world(
                [
                    f64::from(pos.x - rect.left()) * ppp,
                    f64::from(pos.y - rect.top()) * ppp,
                ],
                size_px,
            );
            painter.text(
                egui::pos2(rect.right() - 10.0, rect.top() + 8.0),
                egui::Align2::RIGHT_TOP,
                format!("x = {:9.4} mm  y = {:9.4} mm", w[0] * 1e3, w[1] * 1e3),
                egui::FontId::monospace(12.0),
                grey,
            );
        }
        // Scale bar: a round length of about 120 px.
        let m_per_pt = 1.0 / (cam.pixels_per_metre / ppp);
        let target = 120.0 * m_per_pt;
        let pow = 10f64.powf(target.log10().floor());
        let nice = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|k| k * pow)
            .filter(|v| *v <= target)
            .fold(pow, f64::max);
        let w = (nice / m_per_pt) as f32;
        let base = egui::pos2(rect.right() - 20.0 - w, rect.bottom() - 20.0);
        painter.line_segment(
            [base, base + egui::vec2(w, 0.0)],
            egui::Stroke::new(2.0, grey),
        );
        painter.text(
            base + egui::vec2(w / 2.0, -4.0),
            egui::Align2::CENTER_BOTTOM,
            fmt_length(nice),
            egui::FontId::monospace(12.0),
            grey,
        );
        let legend = [
            ("involute–involute", self.options.palette.involute_contact),
            (
                "pinion tip on gear flank",
                self.options.palette.pinion_tip_contact,
            ),
            (
                "gear tip on pinion flank",
                self.options.palette.gear_tip_contact,
            ),
            (
                "back flanks (rattle)",
                self.options.palette.back_flank_contact,
            ),
        ];
        for (k, (name, col)) in legend.iter().enumerate() {
            let p = egui::pos2(
                rect.left() + 16.0,
                rect.bottom() - 20.0 - 17.0 * (legend.len() - 1 - k) as f32,
            );
            painter.circle_filled(p, 5.0, rgba_to_color32(*col));
            painter.text(
                p + egui::vec2(10.0, 0.0),
                egui::Align2::LEFT_CENTER,
                *name,
                egui::FontId::proportional(13.0),
                grey,
            );
        }
    }

    fn handle_screenshot_mode(&mut self, ctx: &egui::Context) {
        let Some((path, frames)) = self.shot.clone() else {
            return;
        };
        ctx.request_repaint();
        match self.shot_state.load(Ordering::Acquire) {
            SHOT_NONE => {
                // Count frames once the first run is shown and a sweep asked for has finished
                // (or after 600 s without).
                let ready = self.run.is_some() && !self.sweep.running;
                if ready || self.started.elapsed().as_secs() > 600 {
                    self.frames_shown += 1;
                }
                if self.frames_shown >= frames {
                    self.request_screenshot(ctx, path);
                }
            }
            SHOT_SAVED | SHOT_FAILED => {
                if self.shot_state.load(Ordering::Acquire) == SHOT_SAVED {
                    println!("wrote {}", path.display());
                }
                self.shot = None;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            _ => {}
        }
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

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.poll_worker();
        self.keyboard(&ctx);
        self.advance_playback();
        if self.playing || self.busy.is_some() {
            ctx.request_repaint();
        }
        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui));
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    egui::CollapsingHeader::new("Run")
                        .default_open(true)
                        .show(ui, |ui| self.run_controls(ui));
                    egui::CollapsingHeader::new("Display")
                        .default_open(true)
                        .show(ui, |ui| self.display_controls(ui));
                    egui::CollapsingHeader::new("Parameters")
                        .default_open(false)
                        .show(ui, |ui| {
                            if let Some(p) = self.params_panel.ui(ui, &self.params) {
                                self.params = p;
                                self.pending_view = Some(View::Pair);
                                self.restart();
                            }
                        });
                    egui::CollapsingHeader::new("Export")
                        .default_open(false)
                        .show(ui, |ui| self.export_controls(ui));
                });
            });
        let cursor_angle = self
            .run
            .as_ref()
            .and_then(|r| r.frames.get(self.current_index()))
            .map(|f| f.pinion_angle.to_degrees());
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(250.0)
            .show(ui, |ui| {
                if super::plots::plots_ui(ui, &mut self.plot_tab, &self.traces, cursor_angle) {
                    self.sweep_ui(ui);
                }
            });
        egui::CentralPanel::no_frame().show(ui, |ui| self.scene(ui));
        self.handle_screenshot_mode(&ctx);
    }
}

/// Opens the explorer window. Without a display it says how to run headless instead.
pub fn run_native(params: Params, opts: ExploreOptions) -> anyhow::Result<()> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !has_display {
        anyhow::bail!(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set). To run the explorer headless use a \
             virtual X server: `xvfb-run -a -s \"-screen 0 1280x800x24\" gearscope explore …`; for a picture \
             without any window use `gearscope snapshot --pinion-angle DEG --view mesh --out FILE.png`"
        );
    }
    let native = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_title("gearscope — dynamic gear tooth loads (Vedmar & Andersson 2003)")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([640.0, 400.0]),
        ..Default::default()
    };
    eframe::run_native(
        "gearscope",
        native,
        Box::new(move |cc| Ok(Box::new(ExplorerApp::new(cc, params, &opts)))),
    )
    .map_err(|e| anyhow::anyhow!("the explorer window could not be opened: {e}. Without a usable display, run it under `xvfb-run -a -s \"-screen 0 1280x800x24\" gearscope explore …`, or use `gearscope snapshot` for a PNG"))
}
