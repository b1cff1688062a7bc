//! The explorer as a web page (wasm32, feature `web`; `scripts/web.sh` builds it into
//! `web/dist/`).
//!
//! The page's thread runs eframe's [`eframe::WebRunner`] on a canvas with the same
//! [`ExplorerApp`] as the desktop window, on the paper preset; the solver runs in a Web Worker
//! (`crate::app::worker::web_worker`), so no frame waits for it. The page's address may set the
//! first view: `?rpm=2000&view=mesh&exaggeration=1000&solver=static&model=linear`,
//! `&sweep_range=FROM,TO,STEP` (the sweep panel's fields) and `&tables=build` (ignore the
//! finite-element tables shipped with the page and build them in the browser).
//!
//! Each frame the page publishes `window.gearscopeStats` (JSON): the times to the first frame
//! and to the first steady state, frame times, and where the scene, the contacts and the sweep
//! widgets were drawn, the parameters in use (as the TOML a download would hold) and what the
//! parameter editor and the export section last said, which the headless-browser test reads
//! (tests/web_page.rs).

use crate::app::worker::{ModelChoice, RunMode};
use crate::app::{marks, ExploreOptions, ExplorerApp};
use crate::render::View;
use crate::Params;
use eframe::egui;
use serde::Serialize;
use std::collections::{BTreeMap, VecDeque};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

pub use crate::app::worker::web_worker::{worker_add_table, worker_message, worker_start};

/// Milliseconds since the page's navigation started (`performance.now()`).
fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

fn console_log(text: &str) {
    web_sys::console::log_1(&text.into());
}

/// The page address's `?key=value&…` pairs.
fn query() -> BTreeMap<String, String> {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    search
        .trim_start_matches('?')
        .split('&')
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// The explorer's options from the address (unknown or unparsable values are ignored, with a
/// console warning).
fn options(q: &BTreeMap<String, String>) -> ExploreOptions {
    let number = |key: &str| -> Option<f64> {
        let v = q.get(key)?;
        let n = v.parse::<f64>().ok().filter(|x| x.is_finite() && *x > 0.0);
        if n.is_none() {
            web_sys::console::warn_1(&format!("gearscope: ignoring {key}={v}").into());
        }
        n
    };
    ExploreOptions {
        rpm: number("rpm").map(|r| {
            r.clamp(
                crate::config::limits::PINION_SPEED_RPM.min,
                crate::config::limits::PINION_SPEED_RPM.max,
            )
        }),
        exaggeration: number("exaggeration").map(|e| {
            e.clamp(
                crate::render::style::EXAGGERATION_LIMITS.0,
                crate::render::style::EXAGGERATION_LIMITS.1,
            )
        }),
        view: q.get("view").and_then(|v| View::parse(v)),
        mode: q.get("solver").map(|s| match s.as_str() {
            "static" => RunMode::Static,
            "kinematic" => RunMode::Kinematic,
            _ => RunMode::Dynamic,
        }),
        model: q
            .get("model")
            .filter(|m| m.as_str() == "linear")
            .map(|_| ModelChoice::Linear {
                pair_stiffness: 2.0e8,
            }),
        ..ExploreOptions::default()
    }
}

/// Starts the explorer on the canvas with id `canvas_id` (index.html calls this).
#[wasm_bindgen]
pub async fn start(canvas_id: String) -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let canvas: web_sys::HtmlCanvasElement = document
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| format!("no element #{canvas_id}"))?
        .dyn_into()?;
    let q = query();
    let opts = options(&q);
    let sweep_range: Option<Vec<f64>> = q
        .get("sweep_range")
        .map(|v| v.split(',').filter_map(|x| x.parse().ok()).collect());
    eframe::WebRunner::new()
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                let mut app = ExplorerApp::new(cc, Params::default(), &opts);
                if let Some([from, to, step]) = sweep_range.as_deref() {
                    let panel = app.sweep_panel_mut();
                    (panel.from_rpm, panel.to_rpm, panel.step_rpm) = (*from, *to, *step);
                }
                Ok(Box::new(WebApp::new(app)))
            }),
        )
        .await
}

/// The last `N` samples of a time [ms].
#[derive(Default)]
struct Window(VecDeque<f64>);

impl Window {
    const N: usize = 120;

    fn push(&mut self, v: f64) {
        if self.0.len() == Self::N {
            self.0.pop_front();
        }
        self.0.push_back(v);
    }

    fn mean(&self) -> Option<f64> {
        (!self.0.is_empty()).then(|| self.0.iter().sum::<f64>() / self.0.len() as f64)
    }

    fn max(&self) -> Option<f64> {
        self.0.iter().copied().reduce(f64::max)
    }
}

/// The explorer with the page's measurements around it.
struct WebApp {
    app: ExplorerApp,
    frames: u64,
    first_frame_ms: Option<f64>,
    /// When the first dynamic steady state was shown.
    steady_state_ms: Option<f64>,
    /// Time inside the explorer's `show` per frame, egui's CPU time per frame (layout,
    /// tessellation, the paint callback's draw list), and the time between frames.
    ui_ms: Window,
    cpu_ms: Window,
    interval_ms: Window,
    last_start: Option<f64>,
    /// The parameters in use and their TOML ([`crate::config::to_toml`]), written again only
    /// when they change.
    params_toml: Option<(Params, String)>,
}

impl WebApp {
    fn new(app: ExplorerApp) -> Self {
        Self {
            app,
            frames: 0,
            first_frame_ms: None,
            steady_state_ms: None,
            ui_ms: Window::default(),
            cpu_ms: Window::default(),
            interval_ms: Window::default(),
            last_start: None,
            params_toml: None,
        }
    }
}

/// One contact marker: its kind, where it was drawn [pt] and its force [N].
#[derive(Serialize)]
struct ContactMark {
    kind: String,
    x: f32,
    y: f32,
    force_n: f64,
}

/// A measured profile deviation: the file's name as given and its number of samples.
#[derive(Serialize)]
struct ProfileMark {
    path: String,
    samples: usize,
}

/// What the page publishes each frame as `window.gearscopeStats`.
#[derive(Serialize)]
struct Stats<'a> {
    frames: u64,
    first_frame_ms: Option<f64>,
    steady_state_ms: Option<f64>,
    run: Option<&'a str>,
    run_rpm: Option<f64>,
    run_mode: Option<RunMode>,
    error: Option<&'a str>,
    ui_ms_mean: Option<f64>,
    ui_ms_max: Option<f64>,
    cpu_ms_mean: Option<f64>,
    frame_interval_ms_mean: Option<f64>,
    pixels_per_point: f32,
    /// Rectangles [x0, y0, x1, y1] in points of the marked widgets drawn this frame.
    marks: BTreeMap<String, [f32; 4]>,
    contacts: Vec<ContactMark>,
    /// Points inside the pinion's and the gear's bodies (halfway between the shaft and the
    /// root circle, on the side away from the mesh) [pt].
    pinion_body: Option<[f32; 2]>,
    gear_body: Option<[f32; 2]>,
    sweep_running: bool,
    /// Speeds finished of the running sweep, and its total.
    sweep_done: Option<[usize; 2]>,
    sweep_rows: usize,
    sweep_message: Option<&'a str>,
    /// Where the pinion-normal curve's points were drawn [pt].
    sweep_points: Vec<[f32; 2]>,
    /// The frames of the run shown, and the brake torque [N m] and pinion's measured profile
    /// that run was computed with.
    run_frames: usize,
    run_brake_torque_n_m: Option<f64>,
    run_pinion_profile: Option<ProfileMark>,
    /// The parameters in use as TOML ([`crate::config::to_toml`], what *Download TOML* offers).
    params_toml: Option<&'a str>,
    /// Whether the editor's draft differs from the parameters in use, the draft's problems,
    /// and the editor's file message (ok, text).
    draft_edited: bool,
    param_errors: Vec<&'a str>,
    file_message: Option<(bool, &'a str)>,
    /// The export section's last message.
    export_message: Option<&'a str>,
}

/// The marked widgets the page reports (`crate::app::marks`).
fn mark_names() -> Vec<String> {
    let fixed = [
        marks::SCENE,
        marks::SWEEP_TAB,
        marks::RUN_SWEEP,
        marks::CANCEL_SWEEP,
        marks::PLAY_PAUSE,
        marks::CONTROLS,
        marks::CONTROLS_PANEL,
        marks::PARAMETERS,
        marks::EXPORT,
        marks::APPLY_PARAMS,
        marks::OPEN_TOML,
        marks::DOWNLOAD_TOML,
        marks::EXPORT_CSV,
        marks::SCREENSHOT_PNG,
    ];
    let mut names: Vec<String> = fixed.iter().map(|n| n.to_string()).collect();
    names.extend(
        crate::config::parameter_table::Section::ALL
            .iter()
            .map(|s| marks::section(s.name())),
    );
    for who in ["pinion", "gear"] {
        names.push(marks::browse(&format!(
            "{who}.modification.profile_deviation_csv"
        )));
    }
    names
}

impl WebApp {
    /// Publishes this frame's [`Stats`] as `window.gearscopeStats` (JSON).
    fn publish(&self, ctx: &egui::Context) {
        let stats = self.stats(ctx);
        if let (Some(w), Ok(json)) = (web_sys::window(), serde_json::to_string(&stats)) {
            let _ = js_sys::Reflect::set(&w, &"gearscopeStats".into(), &json.into());
        }
    }

    /// This frame's stats: timings, where the marked widgets, the contacts, the gear bodies and
    /// the sweep's points were drawn, and what the run, the editor and the export section hold.
    fn stats(&self, ctx: &egui::Context) -> Stats<'_> {
        let app = &self.app;
        let run = app.shown_run();
        let marks_drawn = drawn_marks(ctx);
        let frame = app.shown_frame();
        let contacts = contact_marks(app, frame);
        let (pinion_body, gear_body) = body_marks(app, run, frame);
        let sweep = app.sweep_panel();
        let editor = app.params_panel();
        let run_params = run.map(|r| &r.request.params);
        Stats {
            frames: self.frames,
            first_frame_ms: self.first_frame_ms,
            steady_state_ms: self.steady_state_ms,
            run: run.map(|r| r.description.as_str()),
            run_rpm: run.map(|r| r.request.speed_rpm),
            run_mode: run.map(|r| r.request.mode),
            error: app.solver_error(),
            ui_ms_mean: self.ui_ms.mean(),
            ui_ms_max: self.ui_ms.max(),
            cpu_ms_mean: self.cpu_ms.mean(),
            frame_interval_ms_mean: self.interval_ms.mean(),
            pixels_per_point: ctx.pixels_per_point(),
            marks: marks_drawn,
            contacts,
            pinion_body,
            gear_body,
            sweep_running: sweep.running,
            sweep_done: sweep.progress.map(|p| [p.done, p.total]),
            sweep_rows: sweep.rows.len(),
            sweep_message: sweep.message.as_deref(),
            sweep_points: sweep
                .rows
                .iter()
                .filter_map(|r| sweep.screen_position(r.rpm, r.pinion_normal_pp_n))
                .map(|p| [p.x, p.y])
                .collect(),
            run_frames: run.map_or(0, |r| r.frames.len()),
            run_brake_torque_n_m: run_params.map(|p| p.drive.brake_torque),
            run_pinion_profile: run_params.map(|p| {
                let m = &p.pinion.modification.measured_profile;
                ProfileMark {
                    path: m.path().to_string(),
                    samples: m.samples().0.len(),
                }
            }),
            params_toml: self.params_toml.as_ref().map(|(_, t)| t.as_str()),
            draft_edited: editor.draft != *app.params(),
            param_errors: editor.errors.iter().map(|(_, m)| m.as_str()).collect(),
            file_message: editor
                .file_message
                .as_ref()
                .map(|(ok, m)| (*ok, m.as_str())),
            export_message: app.export_message(),
        }
    }
}

/// Where each mark of [`mark_names`] was drawn this frame: [min x, min y, max x, max y] [pt].
fn drawn_marks(ctx: &egui::Context) -> BTreeMap<String, [f32; 4]> {
    let mut marks_drawn = BTreeMap::new();
    for name in mark_names() {
        if let Some(r) = marks::get(ctx, &name) {
            marks_drawn.insert(name, [r.min.x, r.min.y, r.max.x, r.max.y]);
        }
    }
    marks_drawn
}

/// The contacts of `frame` drawn on screen: kind, position [pt] and force [N].
fn contact_marks(app: &ExplorerApp, frame: Option<&crate::scene::SceneFrame>) -> Vec<ContactMark> {
    frame.map_or_else(Vec::new, |f| {
        f.contacts
            .iter()
            .filter_map(|c| {
                let p = app.contact_on_screen(c)?;
                Some(ContactMark {
                    kind: c.kind.name().to_string(),
                    x: p.x,
                    y: p.y,
                    force_n: c.force,
                })
            })
            .collect()
    })
}

/// A point on each gear's body [pt], midway between its shaft and root circles on the
/// horizontal through its centre (the pinion's to the left, the gear's to the right); `None`
/// without a run and frame, or off screen.
fn body_marks(
    app: &ExplorerApp,
    run: Option<&crate::app::worker::RunResult>,
    frame: Option<&crate::scene::SceneFrame>,
) -> (Option<[f32; 2]>, Option<[f32; 2]>) {
    let body = |centre: [f64; 2], shaft: f64, root: f64, side: f64| {
        let r = 0.5 * (shaft + root);
        app.world_to_screen([centre[0] + side * r, centre[1]])
            .map(|p| [p.x, p.y])
    };
    match (run, frame) {
        (Some(r), Some(f)) => {
            let s = &r.source.scene;
            let p = &r.request.params;
            (
                body(
                    f.pinion_pose.centre,
                    p.pinion.shaft_radius,
                    s.pinion_circles.root_radius,
                    -1.0,
                ),
                body(
                    f.gear_pose.centre,
                    p.gear.shaft_radius,
                    s.gear_circles.root_radius,
                    1.0,
                ),
            )
        }
        _ => (None, None),
    }
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let start = now_ms();
        if let Some(last) = self.last_start {
            self.interval_ms.push(start - last);
        }
        self.last_start = Some(start);
        if let Some(cpu) = frame.info().cpu_usage {
            self.cpu_ms.push(f64::from(cpu) * 1e3);
        }
        self.app.show(ui);
        let end = now_ms();
        self.ui_ms.push(end - start);
        self.frames += 1;
        if self.first_frame_ms.is_none() {
            self.first_frame_ms = Some(end);
            console_log(&format!("gearscope: first frame at {end:.0} ms"));
        }
        if self.steady_state_ms.is_none() {
            if let Some(r) = self.app.shown_run() {
                if r.request.mode == RunMode::Dynamic {
                    self.steady_state_ms = Some(end);
                    console_log(&format!(
                        "gearscope: steady state at {:.0} rpm shown at {end:.0} ms ({})",
                        r.request.speed_rpm, r.description
                    ));
                }
            }
        }
        let params = *self.app.params();
        if self.params_toml.as_ref().is_none_or(|(p, _)| *p != params) {
            self.params_toml = crate::config::to_toml(&params).ok().map(|t| (params, t));
        }
        self.publish(ui.ctx());
    }
}
