//! The explorer window: the scene, the panels, playback, plots, export.
//!
//! CPU state only (egui's custom3d_wgpu pattern): the GPU objects live in egui-wgpu's callback
//! resources ([`crate::render::callback`]); each frame adds a paint callback carrying the
//! frame's draw list ([`super::scene_view`]). The solver runs on the [`Worker`] thread.
//!
//! The state is grouped by concern ([`Solver`], [`RunControls`], [`Playback`], [`SceneView`],
//! [`ExportPanel`], [`ScreenshotMode`]). Panels edit only their own state and return
//! [`Command`]s for everything else; [`ExplorerApp::apply`] carries them out in one place after
//! the panels are drawn (egui's `WrapApp` + `Command` pattern).

use super::analysis_tabs::{AnalysisTabs, TabAction, TabInputs};
pub use super::command::Command;
use super::display_panel::{display_controls, flank_controls};
use super::export_panel::{export_controls, ExportPanel, ShotOutcome};
use super::params_panel::ParamsPanel;
use super::playback::{keyboard, playback_controls, Playback};
use super::plot_tabs::PlotTab;
use super::plots::Traces;
use super::run_panel::{run_controls, RunControls};
use super::scene_view::{SceneView, Shown};
use super::sweep_panel::{SweepAction, SweepPanel};
use super::worker::{ModelChoice, RunMode, RunRequest, RunResult, Worker, WorkerEvent};
use crate::analysis::events::EventKind;
use crate::analysis::sweep::SweepSettings;
use crate::render::callback::SceneRenderResources;
use crate::render::style::EXAGGERATION_LIMITS;
use crate::render::{RenderOptions, View};
use crate::scene::{ContactFrame, SceneFrame};
use crate::Params;
use eframe::egui;
#[cfg(not(target_arch = "wasm32"))]
use std::path::Path;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Arc;
// std's Instant panics in a browser; web_time's is std's natively.
use web_time::Instant;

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

/// The solver thread and what it last delivered.
struct Solver {
    worker: Option<Worker>,
    /// What the solver is doing (the status line's spinner).
    busy: Option<String>,
    error: Option<String>,
    run: Option<RunResult>,
    /// Contacts over one mesh cycle of the run (the traced path of contact).
    trace: Vec<ContactFrame>,
    traces: Traces,
    /// The run's contact events as plot marks (pinion angle [deg], kind).
    event_marks: Vec<(f64, EventKind)>,
}

impl Solver {
    fn frames(&self) -> &[SceneFrame] {
        self.run.as_ref().map_or(&[][..], |r| r.frames.as_slice())
    }
}

/// `gearscope explore --screenshot`: wait for the first run, take one picture, close.
enum ScreenshotMode {
    /// An interactive session.
    Off,
    /// Counting the frames shown once the first run (and an asked-for sweep) is ready.
    Counting {
        path: PathBuf,
        frames: u32,
        shown: u32,
        started: Instant,
    },
    /// Asked egui for the picture; the callback reports in `outcome`.
    Taken { path: PathBuf, outcome: ShotOutcome },
}

/// Seconds after which `--screenshot` counts frames even without a run (or sweep) to show.
const SCREENSHOT_PATIENCE_S: u64 = 600;

pub struct ExplorerApp {
    /// The parameters in use.
    params: Params,
    params_panel: ParamsPanel,
    solver: Solver,
    controls: RunControls,
    sweep: SweepPanel,
    /// The Spectrum, Waterfall, Campbell and Dynamic factor tabs.
    analysis: AnalysisTabs,
    playback: Playback,
    view: SceneView,
    plot_tab: PlotTab,
    export: ExportPanel,
    screenshot: ScreenshotMode,
    /// The browser's file dialog for a TOML (the page has no file system).
    #[cfg(target_arch = "wasm32")]
    toml_picker: super::browser::FilePicker,
}

impl ExplorerApp {
    pub fn new(cc: &eframe::CreationContext<'_>, params: Params, opts: &ExploreOptions) -> Self {
        let ctx = cc.egui_ctx.clone();
        Self::with_renderer(
            cc.wgpu_render_state.as_ref(),
            move || ctx.request_repaint(),
            params,
            opts,
        )
    }

    /// The app without an eframe window (a test harness, another host): the scene is drawn
    /// through `render_state` (without one, a fallback says it needs wgpu); `wake` is called
    /// whenever the solver has news (in a window: a repaint request). Starts the first run.
    pub fn with_renderer(
        render_state: Option<&egui_wgpu::RenderState>,
        wake: impl Fn() + Send + Sync + 'static,
        params: Params,
        opts: &ExploreOptions,
    ) -> Self {
        let has_wgpu = SceneRenderResources::install(render_state);
        let options = RenderOptions {
            exaggeration: opts.exaggeration.unwrap_or(1.0),
            ..RenderOptions::default()
        };
        let mut app = Self {
            params,
            params_panel: ParamsPanel::new(&params),
            solver: Solver {
                worker: Worker::spawn(wake).ok(),
                busy: None,
                error: None,
                run: None,
                trace: Vec::new(),
                traces: Traces::default(),
                event_marks: Vec::new(),
            },
            controls: RunControls {
                mode: opts.mode.unwrap_or(RunMode::Dynamic),
                model: opts.model.unwrap_or(ModelChoice::FiniteElement),
                linear_stiffness: 2.0e8,
                speed_rpm: opts.rpm.unwrap_or(2000.0),
                stiff_bearings: false,
            },
            sweep: SweepPanel::default(),
            analysis: AnalysisTabs::default(),
            playback: Playback {
                playing: true,
                slow_motion: 2000.0,
                cursor: 0.0,
                last_tick: None,
            },
            view: SceneView::new(opts.view.unwrap_or(View::Pair), options, has_wgpu),
            plot_tab: opts.plot.unwrap_or(PlotTab::ToothForces),
            export: ExportPanel {
                path: "gearscope_traces.csv".into(),
                message: None,
                shot: None,
            },
            screenshot: match &opts.screenshot {
                Some(path) => ScreenshotMode::Counting {
                    path: path.clone(),
                    frames: opts.frames.max(1),
                    shown: 0,
                    started: Instant::now(),
                },
                None => ScreenshotMode::Off,
            },
            #[cfg(target_arch = "wasm32")]
            toml_picker: Default::default(),
        };
        app.restart();
        if let Some([from_rpm, to_rpm, step_rpm]) = opts.sweep {
            if app.solver.worker.is_some() {
                app.plot_tab = PlotTab::Sweep;
                app.sweep.from_rpm = from_rpm;
                app.sweep.to_rpm = to_rpm;
                app.sweep.step_rpm = step_rpm;
                app.start_sweep(SweepSettings {
                    from_rpm,
                    to_rpm,
                    step_rpm,
                    stiff_bearings: app.controls.stiff_bearings,
                    ..Default::default()
                });
            }
        }
        app
    }

    /// The speed-sweep panel (its rows, and where its plot was drawn).
    pub fn sweep_panel(&self) -> &SweepPanel {
        &self.sweep
    }

    /// The sweep panel's settings (the web page sets its range from the address).
    pub fn sweep_panel_mut(&mut self) -> &mut SweepPanel {
        &mut self.sweep
    }

    /// The analysis tabs (what they computed, and where their plots were drawn).
    pub fn analysis_tabs(&self) -> &AnalysisTabs {
        &self.analysis
    }

    /// The parameter editor (for tests: what a file dialog's answer does).
    pub fn params_panel_mut(&mut self) -> &mut ParamsPanel {
        &mut self.params_panel
    }

    /// The parameter editor (its draft, problems and file message).
    pub fn params_panel(&self) -> &ParamsPanel {
        &self.params_panel
    }

    /// The parameters in use (the last applied).
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The export section's last message (what was written or downloaded, or why not).
    pub fn export_message(&self) -> Option<&str> {
        self.export.message.as_deref()
    }

    /// The run shown, if one has arrived.
    pub fn shown_run(&self) -> Option<&RunResult> {
        self.solver.run.as_ref()
    }

    /// The frame shown (of the run shown), if any.
    pub fn shown_frame(&self) -> Option<&SceneFrame> {
        let frames = self.solver.frames();
        frames.get(self.playback.index(frames.len()))
    }

    /// Where the world point `p` [m] was drawn in the last frame [pt] (automation checks).
    pub fn world_to_screen(&self, p: [f64; 2]) -> Option<egui::Pos2> {
        self.view.world_to_screen(p)
    }

    /// Where the contact `c` of the frame shown was drawn [pt] (moved with the exaggerated
    /// deflections as the renderer draws it).
    pub fn contact_on_screen(&self, c: &ContactFrame) -> Option<egui::Pos2> {
        let frame = self.shown_frame()?;
        let e = self.view.options.exaggeration;
        self.world_to_screen(crate::render::draw_list::exaggerated_contact_point(
            frame, c.point, e,
        ))
    }

    /// The solver's error shown in the status line, if any.
    pub fn solver_error(&self) -> Option<&str> {
        self.solver.error.as_deref()
    }

    /// One frame of the whole window: the panels, then their commands, then the
    /// screenshot mode. (`eframe::App::ui` calls this.)
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_worker();
        let mut commands = keyboard(&ctx, self.solver.frames().len());
        self.playback.advance(self.solver.frames());
        if self.playback.playing || self.solver.busy.is_some() {
            ctx.request_repaint();
        }
        egui::Panel::top("top").show(ui, |ui| {
            top_bar(ui, &mut self.view.options, &self.solver, &mut commands);
        });
        let panel = egui::Panel::left("controls")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    super::marks::mark(ui.ctx(), super::marks::CONTROLS, ui.clip_rect());
                    self.side_panels(ui, &mut commands);
                });
            });
        super::marks::mark(&ctx, super::marks::CONTROLS_PANEL, panel.response.rect);
        let n = self.solver.frames().len();
        let index = self.playback.index(n);
        let cursor_angle = self
            .solver
            .frames()
            .get(index)
            .map(|f| f.pinion_angle.to_degrees());
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(250.0)
            .show(ui, |ui| {
                let traces = &self.solver.traces;
                let marks = &self.solver.event_marks;
                if super::plots::plots_ui(ui, &mut self.plot_tab, traces, cursor_angle, marks) {
                    self.caller_drawn_tab(ui, &mut commands);
                }
            });
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let shown = Shown {
                run: self.solver.run.as_ref(),
                index,
                trace: &self.solver.trace,
                busy: self.solver.busy.as_deref(),
            };
            self.view.ui(ui, &shown);
        });
        for c in commands {
            self.apply(c, &ctx);
        }
        self.screenshot_mode(&ctx);
        if let Some(shot) = &self.export.shot {
            if shot.get().is_some() {
                self.export.shot = None;
            } else {
                ctx.request_repaint_after(std::time::Duration::from_millis(50));
            }
        }
    }

    /// The plot tabs the plot panel leaves to the app: the sweep panel and the analysis tabs.
    fn caller_drawn_tab(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        if self.plot_tab == PlotTab::Sweep {
            if let Some(a) = self.sweep.ui(ui, self.controls.stiff_bearings) {
                commands.push(Command::Sweep(a));
            }
            return;
        }
        let inputs = TabInputs {
            current_rpm: self.controls.speed_rpm,
            sweep_rows: &self.sweep.rows,
            sweep_from_rpm: self.sweep.from_rpm,
            sweep_to_rpm: self.sweep.to_rpm,
            pinion_teeth: f64::from(self.params.pinion.teeth),
        };
        if let Some(TabAction::JumpTo(rpm)) = self.analysis.ui(ui, self.plot_tab, &inputs) {
            commands.push(Command::Sweep(SweepAction::JumpTo(rpm)));
        }
    }

    /// The left panel: run controls, display, parameters, export.
    fn side_panels(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        egui::CollapsingHeader::new("Run")
            .default_open(true)
            .show(ui, |ui| {
                let friction = self.params.mesh.friction_coefficient;
                run_controls(
                    ui,
                    &mut self.controls,
                    &mut self.playback,
                    friction,
                    commands,
                );
                playback_controls(ui, &self.playback, self.solver.frames().len(), commands);
            });
        if let Some(run) = &self.solver.run {
            egui::CollapsingHeader::new("Contact events")
                .default_open(false)
                .show(ui, |ui| {
                    if let Some(i) = super::events_panel::events_ui(ui, &run.events, &run.frames) {
                        commands.push(Command::Seek(i));
                    }
                });
        }
        egui::CollapsingHeader::new("Display")
            .default_open(true)
            .show(ui, |ui| {
                display_controls(ui, &mut self.view.options);
                let modified = self
                    .solver
                    .run
                    .as_ref()
                    .is_some_and(|r| r.source.kinematics.modifiers().is_some());
                if modified {
                    flank_controls(ui, &mut self.view.flank);
                }
            });
        let header = egui::CollapsingHeader::new("Parameters")
            .default_open(false)
            .show(ui, |ui| {
                if let Some(p) = self.params_panel.ui(ui, &self.params) {
                    commands.push(Command::ApplyParams(Box::new(p)));
                }
                #[cfg(target_arch = "wasm32")]
                self.browser_toml(ui);
            })
            .header_response;
        super::marks::mark(ui.ctx(), super::marks::PARAMETERS, header.rect);
        let header = egui::CollapsingHeader::new("Export")
            .default_open(false)
            .show(ui, |ui| export_controls(ui, &mut self.export, commands))
            .header_response;
        super::marks::mark(ui.ctx(), super::marks::EXPORT, header.rect);
    }

    /// Carries out one command (the one place where panels' requests change the app).
    pub fn apply(&mut self, command: Command, ctx: &egui::Context) {
        let n = self.solver.frames().len();
        match command {
            Command::Restart => self.restart(),
            Command::ApplyParams(p) => {
                self.params = *p;
                self.view.frame_view(View::Pair);
                self.restart();
            }
            Command::SetFriction(mu) => {
                self.params.mesh.friction_coefficient = mu;
                self.params_panel.draft.mesh.friction_coefficient = mu;
                self.restart();
            }
            Command::FrameView(v) => self.view.frame_view(v),
            Command::TogglePlay => self.playback.playing = !self.playback.playing,
            Command::Step(by) => self.playback.step(by, n),
            Command::Seek(index) => self.playback.seek(index),
            Command::Sweep(SweepAction::Start(settings)) => self.start_sweep(settings),
            Command::Sweep(SweepAction::Cancel) => {
                if let Some(w) = &self.solver.worker {
                    w.cancel_sweep.store(true, Ordering::Release);
                }
            }
            Command::Sweep(SweepAction::JumpTo(rpm)) => {
                self.controls.speed_rpm = (rpm / 10.0).round() * 10.0;
                self.controls.mode = RunMode::Dynamic;
                self.restart();
            }
            #[cfg(not(target_arch = "wasm32"))]
            Command::ExportCsv => {
                let path = self.export.path.clone();
                self.export.message = Some(self.export_with(|r| {
                    super::plots::write_csv(Path::new(&path), &r.frames)
                        .map(|()| format!("wrote {path}"))
                        .map_err(|e| e.to_string())
                }));
            }
            #[cfg(target_arch = "wasm32")]
            Command::ExportCsv => {
                let name = self.export.file_name(".csv");
                self.export.message = Some(self.export_with(|r| {
                    let bytes = super::plots::csv_bytes(&r.frames).map_err(|e| e.to_string())?;
                    super::browser::download(&name, "text/csv", &bytes)
                        .map(|()| format!("downloaded {name}"))
                }));
            }
            #[cfg(feature = "rerun")]
            Command::ExportRecording => {
                let path = self.export.sibling(".rrd");
                self.export.message = Some(self.export_with(|r| {
                    super::export::write_recording(&path, r)
                        .map(|bytes| {
                            format!("wrote {} ({:.2} MB)", path.display(), bytes as f64 / 1e6)
                        })
                        .map_err(|e| e.to_string())
                }));
            }
            Command::Screenshot(path) => {
                self.export.shot = Some(request_screenshot(ctx, path.clone()));
                #[cfg(not(target_arch = "wasm32"))]
                let message = format!("screenshot saved to {}", path.display());
                #[cfg(target_arch = "wasm32")]
                let message = format!("screenshot downloaded as {}", path.display());
                self.export.message = Some(message);
            }
        }
    }

    /// The export panel's message for writing the current run with `write`.
    fn export_with(&self, write: impl FnOnce(&RunResult) -> Result<String, String>) -> String {
        match &self.solver.run {
            Some(r) => write(r).unwrap_or_else(|e| format!("Error: {e}")),
            None => "nothing computed yet".into(),
        }
    }

    /// The browser's TOML rows: open a file through the browser's dialog into the editor's
    /// draft (validated as a file given to `--config`), or download the parameters in use.
    #[cfg(target_arch = "wasm32")]
    fn browser_toml(&mut self, ui: &mut egui::Ui) {
        if let Some(picked) = self.toml_picker.take() {
            let panel = &mut self.params_panel;
            panel.file_message = Some(match picked {
                Ok((name, text)) => match crate::config::parse(&text) {
                    Ok(p) => {
                        panel.draft = p;
                        panel.errors = super::params_panel::validate(&p);
                        (true, format!("loaded {name} (press Apply)"))
                    }
                    Err(e) => (false, format!("{name}: {}", e.report())),
                },
                Err(e) => (false, e),
            });
        }
        ui.horizontal(|ui| {
            let open = ui
                .button("Open TOML…")
                .on_hover_text("a configuration file, as `gearscope --config FILE`");
            super::marks::mark(ui.ctx(), super::marks::OPEN_TOML, open.rect);
            if open.clicked() {
                let ctx = ui.ctx().clone();
                if let Err(e) = self
                    .toml_picker
                    .open(".toml", move || ctx.request_repaint())
                {
                    self.params_panel.file_message = Some((false, e));
                }
            }
            let download = ui
                .button("Download TOML")
                .on_hover_text("the parameters in use");
            super::marks::mark(ui.ctx(), super::marks::DOWNLOAD_TOML, download.rect);
            if download.clicked() {
                let saved = crate::config::to_toml(&self.params)
                    .map_err(|e| e.report())
                    .and_then(|t| {
                        super::browser::download("gearscope.toml", "application/toml", t.as_bytes())
                    });
                self.params_panel.file_message = Some(match saved {
                    Ok(()) => (true, "downloaded gearscope.toml".into()),
                    Err(e) => (false, e),
                });
            }
        });
    }

    /// (Re)starts the worker on the current parameters and run settings.
    fn restart(&mut self) {
        let Some(w) = &self.solver.worker else {
            self.solver.error = Some("the solver thread could not be started".into());
            return;
        };
        w.submit(self.request());
        self.solver.busy = Some("queued".into());
    }

    fn start_sweep(&mut self, settings: SweepSettings) {
        if let Some(w) = &self.solver.worker {
            self.sweep.running = true;
            self.sweep.progress = None;
            self.sweep.rows.clear();
            self.analysis.sweep_started();
            w.submit_sweep(self.request(), settings);
        }
    }

    fn request(&self) -> RunRequest {
        RunRequest {
            params: self.params,
            mode: self.controls.mode,
            model: self.controls.model,
            speed_rpm: self.controls.speed_rpm,
            stiff_bearings: self.controls.stiff_bearings,
            samples_per_cycle: 120,
        }
    }

    fn poll_worker(&mut self) {
        let events = match &self.solver.worker {
            Some(w) => w.poll(),
            None => return,
        };
        for ev in events {
            self.handle_worker_event(ev);
        }
    }

    /// What the app does with a message of the solver thread (public so that a test can feed
    /// a finished sweep or run without waiting for the solver). A run's messages count only
    /// when they answer the newest request.
    pub fn handle_worker_event(&mut self, ev: WorkerEvent) {
        let latest = self.solver.worker.as_ref().map_or(0, Worker::latest);
        match ev {
            WorkerEvent::Busy { generation, what } if generation == latest => {
                self.solver.busy = Some(what);
            }
            WorkerEvent::Run(r) if r.generation == latest => self.show_run(*r),
            WorkerEvent::Failed { generation, error } if generation == latest => {
                self.solver.busy = None;
                self.solver.error = Some(error);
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
                self.sweep.message = Some(format!("Error: {e}"));
            }
            WorkerEvent::SweepAnalysis(a) => self.analysis.set_sweep_analysis(&self.sweep.rows, *a),
            WorkerEvent::RunSpectra {
                generation,
                spectra,
            } if generation == latest => {
                if let Some(r) = self
                    .solver
                    .run
                    .as_ref()
                    .filter(|r| r.generation == generation)
                {
                    let (rpm, z_p) = (r.request.speed_rpm, r.request.params.pinion.teeth);
                    self.analysis.set_run_spectra(rpm, z_p, *spectra);
                }
            }
            _ => {}
        }
    }

    fn show_run(&mut self, r: RunResult) {
        self.solver.busy = None;
        self.solver.error = None;
        // One mesh cycle of contact points traces the whole path of contact.
        let cycle = r.source.mesh_cycle_angle();
        let first = r.frames.first().map_or(0.0, |f| f.pinion_angle);
        self.solver.trace = r
            .frames
            .iter()
            .take_while(|f| f.pinion_angle - first < cycle)
            .flat_map(|f| f.contacts.iter().copied())
            .collect();
        self.solver.traces = Traces::from_frames(&r.frames);
        self.solver.event_marks = super::events_panel::plot_marks(&r.events);
        self.playback.cursor = self
            .playback
            .cursor
            .min(r.frames.len().saturating_sub(1) as f64);
        if !r.critical_speeds.is_empty() {
            self.sweep.critical_speeds = r.critical_speeds.clone();
        }
        self.analysis
            .set_run_modes(super::worker::run_modes(&r.request.params, &r.frames));
        self.solver.run = Some(r);
    }

    fn screenshot_mode(&mut self, ctx: &egui::Context) {
        let next = match &mut self.screenshot {
            ScreenshotMode::Off => return,
            ScreenshotMode::Counting {
                path,
                frames,
                shown,
                started,
            } => {
                // Count frames once the first run is shown and a sweep asked for has finished
                // (or after a long wait without).
                let ready = self.solver.run.is_some() && !self.sweep.running;
                if ready || started.elapsed().as_secs() > SCREENSHOT_PATIENCE_S {
                    *shown += 1;
                }
                if *shown < *frames {
                    None
                } else {
                    let outcome = request_screenshot(ctx, path.clone());
                    Some(ScreenshotMode::Taken {
                        path: path.clone(),
                        outcome,
                    })
                }
            }
            ScreenshotMode::Taken { path, outcome } => match outcome.get() {
                None => None,
                Some(saved) => {
                    if *saved {
                        println!("wrote {}", path.display());
                    }
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    Some(ScreenshotMode::Off)
                }
            },
        };
        ctx.request_repaint();
        if let Some(next) = next {
            self.screenshot = next;
        }
    }
}

/// Asks egui for a picture of the window and saves it to `path` as a PNG when it arrives
/// (in a browser: offers it as a download named after `path`).
fn request_screenshot(ctx: &egui::Context, path: PathBuf) -> ShotOutcome {
    let outcome = ShotOutcome::default();
    let reported = Arc::clone(&outcome);
    let repaint = ctx.clone();
    ctx.request_screenshot(move |image| {
        let [w, h] = image.size;
        let rgba: Vec<u8> = image
            .pixels
            .iter()
            .flat_map(|c| c.to_srgba_unmultiplied())
            .collect();
        #[cfg(not(target_arch = "wasm32"))]
        let ok = crate::render::offscreen::write_png(&path, w as u32, h as u32, &rgba);
        #[cfg(target_arch = "wasm32")]
        let ok = super::browser::png_bytes(w as u32, h as u32, &rgba).and_then(|png| {
            super::browser::download(&path.display().to_string(), "image/png", &png)
        });
        if let Err(e) = &ok {
            eprintln!("gearscope: screenshot: {e}");
        }
        let _ = reported.set(ok.is_ok());
        repaint.request_repaint();
    });
    outcome
}

/// The top bar: views, exaggeration, layers, the solver's status.
fn top_bar(
    ui: &mut egui::Ui,
    options: &mut RenderOptions,
    solver: &Solver,
    commands: &mut Vec<Command>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.strong("gearscope");
        ui.separator();
        if ui.button("Whole pair").clicked() {
            commands.push(Command::FrameView(View::Pair));
        }
        if ui.button("Mesh zone").clicked() {
            commands.push(Command::FrameView(View::Mesh));
        }
        ui.separator();
        let label = ui.label("deflection ×");
        ui.add(
            egui::Slider::new(
                &mut options.exaggeration,
                EXAGGERATION_LIMITS.0..=EXAGGERATION_LIMITS.1,
            )
            .logarithmic(true)
            .max_decimals(0),
        )
        .labelled_by(label.id)
        .on_hover_text("bearing deflections drawn this many times their size; ghost = undeflected");
        ui.separator();
        ui.checkbox(&mut options.show_circles, "circles");
        ui.checkbox(&mut options.show_line_of_action, "line of action");
        ui.checkbox(&mut options.show_trace, "path trace");
        ui.checkbox(&mut options.show_force_arrows, "forces");
        ui.checkbox(&mut options.show_ghost, "ghost");
        ui.separator();
        if let Some(what) = &solver.busy {
            ui.spinner();
            ui.label(what.as_str());
        } else if let Some(e) = &solver.error {
            ui.colored_label(egui::Color32::from_rgb(235, 90, 90), format!("Error: {e}"));
        } else if let Some(r) = &solver.run {
            ui.weak(r.description.as_str());
        }
    });
}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }
}

/// Opens the explorer window. Without a display it says how to run headless instead.
#[cfg(not(target_arch = "wasm32"))]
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
