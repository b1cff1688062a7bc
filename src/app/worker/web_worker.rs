//! The solver in a browser: a Web Worker running the same wasm module (wasm32 only).
//!
//! Two sides, one module:
//! - the page's side, [`Worker`]: the interface the explorer uses natively (submit, sweep,
//!   poll, cancel flag), over `postMessage`; it sends one job at a time and keeps the rest
//!   pending, so the newest request always goes next;
//! - the Worker's side, [`worker_start`] / [`worker_message`] (called by `web/worker.js`): runs
//!   one job to its end with the native worker's job code ([`super::run_job`], the library's
//!   sweep) and posts progress as it goes.
//!
//! JavaScript cannot interrupt a running call, and a Worker sees no message while it computes.
//! So a run made stale inside its time stepping, and a cancelled sweep, stop by ending the
//! Worker ([`web_sys::Worker::terminate`]) and starting a fresh one; the finite-element tables
//! it had built travel back to the page as cache files ([`crate::compliance::cache`]: key and
//! checksum) and are handed to the next Worker, which also loads the tables shipped with the
//! page (`tables/`, read by `worker.js`).
//!
//! Messages are serde enums as CBOR bytes.

use super::{
    critical_speeds, run_job, sweep_mesh_stiffness, Cache, JobError, ModelChoice, RunEvents,
    RunMode, RunRequest, RunResult, RunSpectra, SceneSource, SweepAnalysis, WorkerEvent,
};
use crate::analysis::dynamic_factor::{iso_method_b, static_max_tooth_force, IsoSettings};
use crate::analysis::modes::modes;
use crate::analysis::steady_state::{RunControl, RunProgress, RunStage, SteadyState};
use crate::analysis::sweep::{
    sweep_speed, sweep_start, sweep_statics, SweepProgress, SweepRow, SweepSettings,
};
use crate::analysis::waterfall::{speed_spectra, SpeedSpectra, Waterfall, WaterfallSettings};
use crate::compliance::{cache, ComplianceSettings, FeMesh, MeshForceModel};
use crate::contact::MeshKinematics;
use crate::geometry::{GearPair, Member};
use crate::scene::SceneFrame;
use crate::Params;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// A run request as it crosses `postMessage`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct WireRequest {
    params: Params,
    mode: RunMode,
    /// `None`: the finite-element model; else the linear stand-in's pair stiffness [N/m].
    linear_stiffness: Option<f64>,
    speed_rpm: f64,
    stiff_bearings: bool,
    samples_per_cycle: usize,
}

impl From<&RunRequest> for WireRequest {
    fn from(r: &RunRequest) -> Self {
        Self {
            params: r.params,
            mode: r.mode,
            linear_stiffness: match r.model {
                ModelChoice::FiniteElement => None,
                ModelChoice::Linear { pair_stiffness } => Some(pair_stiffness),
            },
            speed_rpm: r.speed_rpm,
            stiff_bearings: r.stiff_bearings,
            samples_per_cycle: r.samples_per_cycle,
        }
    }
}

impl WireRequest {
    fn request(&self) -> RunRequest {
        RunRequest {
            params: self.params,
            mode: self.mode,
            model: match self.linear_stiffness {
                None => ModelChoice::FiniteElement,
                Some(pair_stiffness) => ModelChoice::Linear { pair_stiffness },
            },
            speed_rpm: self.speed_rpm,
            stiff_bearings: self.stiff_bearings,
            samples_per_cycle: self.samples_per_cycle,
        }
    }
}

/// Page → Worker.
#[derive(Debug, Serialize, Deserialize)]
enum ToWorker {
    Run {
        generation: u64,
        request: WireRequest,
    },
    Sweep {
        request: WireRequest,
        from_rpm: f64,
        to_rpm: f64,
        step_rpm: f64,
        stiff_bearings: bool,
    },
    /// Finite-element tables (cache-file bytes) built by an earlier Worker.
    Tables(Vec<Vec<u8>>),
}

/// Worker → page.
#[derive(Debug, Serialize, Deserialize)]
enum FromWorker {
    /// Started: ready for jobs.
    Ready,
    /// The job is done: ready for the next.
    Idle,
    Busy {
        generation: u64,
        what: String,
    },
    Run {
        generation: u64,
        frames: Vec<SceneFrame>,
        description: String,
        events: RunEvents,
        spectra: RunSpectra,
    },
    Failed {
        generation: u64,
        error: String,
    },
    RunProgress {
        generation: u64,
        recording: bool,
        steps: u64,
        max_steps: u64,
        cycles: u64,
    },
    SweepRow {
        done: usize,
        total: usize,
        row: SweepRow,
        /// The speed's spectra (the waterfall's column).
        spectra: SpeedSpectra,
    },
    /// The sweep finished; the mean mesh stiffness of a static pass [N/m] for its critical
    /// speeds and the largest static tooth force [N] for its dynamic factor (the page adds the
    /// closed forms: the modes of eqs 41–43 and ISO 6336-1 method B).
    SweepDone {
        mean_stiffness: Option<f64>,
        static_max_tooth_force: Result<f64, String>,
    },
    SweepFailed(String),
    /// Finite-element tables this Worker built (cache-file bytes), for the next one.
    Tables(Vec<Vec<u8>>),
    /// A line for the page's console (how the tables were obtained, and in how long).
    Note(String),
    /// The Worker panicked (it is unusable from now on).
    Panicked(String),
}

fn encode<T: Serialize>(msg: &T) -> Vec<u8> {
    let mut out = Vec::new();
    // Writing into a Vec cannot fail for these plain data types.
    let _ = ciborium::into_writer(msg, &mut out);
    out
}

fn decode<T: for<'de> Deserialize<'de>>(bytes: &[u8]) -> Result<T, String> {
    ciborium::from_reader(bytes).map_err(|e| format!("a malformed solver message: {e}"))
}

/// The file name of a cache key under the page's `tables/` folder.
pub fn table_file_name(key: &[u8; 32]) -> String {
    cache::cache_path(std::path::Path::new(""), key)
        .display()
        .to_string()
}

// ---------------------------------------------------------------------------------------------
// The Worker's side.

/// The Worker's state: the native worker's model cache and the table files it knows.
struct WorkerState {
    cache: Cache,
    tables: Vec<Vec<u8>>,
}

thread_local! {
    static STATE: RefCell<WorkerState> = const { RefCell::new(WorkerState {
        cache: Cache { params: None, source: None, model: None },
        tables: Vec::new(),
    }) };
}

fn post(msg: &FromWorker) {
    let bytes = encode(msg);
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let _ = scope.post_message(&js_sys::Uint8Array::from(bytes.as_slice()));
}

/// Adds a table file shipped with the page (`worker.js` fetches `tables/manifest.json`).
#[wasm_bindgen]
pub fn worker_add_table(bytes: &[u8]) {
    STATE.with(|s| s.borrow_mut().tables.push(bytes.to_vec()));
}

/// Starts the Worker's side (after the shipped tables): a panic is reported to the page.
#[wasm_bindgen]
pub fn worker_start() {
    std::panic::set_hook(Box::new(|info| {
        let text = info.to_string();
        web_sys::console::error_1(&format!("gearscope solver worker: {text}").into());
        post(&FromWorker::Panicked(text));
    }));
    let n = STATE.with(|s| s.borrow().tables.len());
    post(&FromWorker::Note(format!(
        "solver worker started with {n} finite-element table file(s) shipped with the page"
    )));
    post(&FromWorker::Ready);
}

/// One message from the page: runs the job to its end, then says it is idle.
#[wasm_bindgen]
pub fn worker_message(bytes: &[u8]) {
    match decode::<ToWorker>(bytes) {
        Ok(ToWorker::Tables(t)) => STATE.with(|s| s.borrow_mut().tables.extend(t)),
        Ok(ToWorker::Run {
            generation,
            request,
        }) => {
            STATE.with(|s| serve_run(&mut s.borrow_mut(), generation, &request.request()));
            post(&FromWorker::Idle);
        }
        Ok(ToWorker::Sweep {
            request,
            from_rpm,
            to_rpm,
            step_rpm,
            stiff_bearings,
        }) => {
            let settings = SweepSettings {
                from_rpm,
                to_rpm,
                step_rpm,
                stiff_bearings,
                ..SweepSettings::default()
            };
            STATE.with(|s| serve_sweep(&mut s.borrow_mut(), &request.request(), &settings));
            post(&FromWorker::Idle);
        }
        Err(e) => {
            post(&FromWorker::SweepFailed(e));
            post(&FromWorker::Idle);
        }
    }
}

/// Puts the finite-element model of `params` into the cache: from a known table file when its
/// key and checksum match, else built here (and posted to the page for the next Worker).
fn ensure_fe_model(
    state: &mut WorkerState,
    params: &Params,
    busy: &dyn Fn(&str),
) -> crate::Result<()> {
    state.cache.source(params)?;
    if matches!(state.cache.model, Some((ModelChoice::FiniteElement, _))) {
        return Ok(());
    }
    let settings = ComplianceSettings::default();
    settings.validate()?;
    let kin = MeshKinematics::new(&GearPair::new(params))?;
    let mut built = Vec::new();
    let mut table_of = |i: usize, member: Member| {
        let key = cache::table_key(&kin, member, params, &settings);
        let t0 = web_time::Instant::now();
        let known = state
            .tables
            .iter()
            .find(|b| cache::file_key(b) == Some(key))
            .and_then(|b| cache::decode_table(b, &key, &kin, member, &settings));
        let name = match member {
            Member::Pinion => "pinion",
            Member::Gear => "gear",
        };
        let (table, origin) = match known {
            Some(t) => {
                let origin = crate::compliance::model::TableOrigin {
                    from_cache: true,
                    time: t0.elapsed(),
                };
                post(&FromWorker::Note(format!(
                    "{name} table {}: loaded (key and checksum match) in {:.0} ms",
                    table_file_name(&key),
                    origin.time.as_secs_f64() * 1e3
                )));
                (t, origin)
            }
            None => {
                busy(&format!(
                    "building the {name}'s finite-element table in the browser ({} of 2)",
                    i + 1
                ));
                let (t, origin) = cache::table_for(&kin, member, params, &settings)?;
                post(&FromWorker::Note(format!(
                    "{name} table {}: built in the browser in {:.0} ms",
                    table_file_name(&key),
                    origin.time.as_secs_f64() * 1e3
                )));
                if let Ok(bytes) = cache::encode_table(&key, &t) {
                    built.push(bytes);
                }
                (t, origin)
            }
        };
        Ok::<_, crate::Error>((table, origin))
    };
    let (pinion, pinion_origin) = table_of(0, Member::Pinion)?;
    let (gear, gear_origin) = table_of(1, Member::Gear)?;
    let model = FeMesh::from_tables(
        kin,
        pinion,
        gear,
        params,
        &settings,
        [pinion_origin, gear_origin],
    );
    state.cache.model = Some((ModelChoice::FiniteElement, Arc::new(model)));
    if !built.is_empty() {
        state.tables.extend(built.iter().cloned());
        post(&FromWorker::Tables(built));
    }
    Ok(())
}

/// The model of `req` (finite element through [`ensure_fe_model`], else the cache's).
fn model_for(
    state: &mut WorkerState,
    req: &RunRequest,
    busy: &dyn Fn(&str),
) -> crate::Result<Arc<dyn MeshForceModel>> {
    if req.model == ModelChoice::FiniteElement {
        ensure_fe_model(state, &req.params, busy)?;
    }
    state.cache.source(&req.params)?;
    state.cache.model(&req.params, req.model)
}

fn serve_run(state: &mut WorkerState, generation: u64, req: &RunRequest) {
    let busy = |what: &str| {
        post(&FromWorker::Busy {
            generation,
            what: what.into(),
        });
        true
    };
    if req.mode != RunMode::Kinematic {
        if let Err(e) = model_for(state, req, &|w| {
            busy(w);
        }) {
            post(&FromWorker::Failed {
                generation,
                error: e.to_string(),
            });
            return;
        }
    }
    let last_cycle = AtomicU64::new(u64::MAX);
    let progress = |p: RunProgress| {
        if last_cycle.swap(p.cycles, Ordering::Relaxed) != p.cycles {
            post(&FromWorker::RunProgress {
                generation,
                recording: p.stage == RunStage::Record,
                steps: p.steps,
                max_steps: p.max_steps,
                cycles: p.cycles,
            });
        }
    };
    let never = AtomicBool::new(false);
    let control = RunControl {
        cancel: &never,
        progress: &progress,
    };
    match run_job(
        generation,
        req,
        &mut state.cache,
        &busy,
        &|| false,
        &control,
    ) {
        Ok((r, spectra)) => post(&FromWorker::Run {
            generation,
            frames: r.frames,
            description: r.description,
            events: r.events,
            spectra,
        }),
        Err(e) => post(&FromWorker::Failed {
            generation,
            error: e.to_string(),
        }),
    }
}

/// The sweep one speed at a time, each speed the run `gearscope sweep` computes for it (the
/// library's [`sweep_speed`], continued from its predecessor as [`sweep_start`] says), with the
/// spectra of its run; each row is posted as it finishes: a sweep cancelled by ending the
/// Worker keeps its rows and spectra.
fn serve_sweep(state: &mut WorkerState, req: &RunRequest, settings: &SweepSettings) {
    let model = match model_for(state, req, &|_| {}) {
        Ok(m) => m,
        Err(e) => return post(&FromWorker::SweepFailed(e.to_string())),
    };
    let spectra = WaterfallSettings::for_params(&req.params);
    let speeds = match spectra.validate().and_then(|()| settings.speeds()) {
        Ok(s) => s,
        Err(e) => return post(&FromWorker::SweepFailed(e.to_string())),
    };
    let never = AtomicBool::new(false);
    let statics = match sweep_statics(model.as_ref(), &req.params, settings, &never) {
        Ok(s) => s,
        Err(e) => return post(&FromWorker::SweepFailed(e.to_string())),
    };
    let mut previous: Option<SteadyState> = None;
    for (i, &rpm) in speeds.iter().enumerate() {
        let start = sweep_start(i, previous.as_ref());
        let finished = sweep_speed(
            model.as_ref(),
            &req.params,
            settings,
            rpm,
            start,
            &statics,
            &never,
        )
        .and_then(|run| {
            let column = speed_spectra(rpm, &run, &req.params, &spectra)?;
            Ok((run, column))
        })
        .map_err(|e| crate::Error::AtSpeed {
            rpm,
            source: Box::new(e),
        });
        match finished {
            Ok((run, column)) => {
                post(&FromWorker::SweepRow {
                    done: i + 1,
                    total: speeds.len(),
                    row: SweepRow::from_steady_state(rpm, &run),
                    spectra: column,
                });
                previous = Some(run);
            }
            Err(e) => return post(&FromWorker::SweepFailed(e.to_string())),
        }
    }
    post(&FromWorker::SweepDone {
        mean_stiffness: sweep_mesh_stiffness(model.as_ref(), &req.params, settings.stiff_bearings),
        static_max_tooth_force: static_max_tooth_force(
            model.as_ref(),
            &req.params,
            settings.stiff_bearings,
        )
        .map_err(|e| e.report()),
    });
}

// ---------------------------------------------------------------------------------------------
// The page's side.

/// What the Worker is doing.
#[derive(Debug, Clone, Copy)]
enum InFlight {
    Run {
        generation: u64,
        /// In its time stepping (a progress report arrived), with this many steps done.
        steps: Option<u64>,
    },
    Sweep,
}

/// The page's side of one Worker and the jobs waiting for it.
struct Host {
    url: String,
    worker: web_sys::Worker,
    /// Kept alive while the Worker lives.
    _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    inbox: Rc<RefCell<VecDeque<Vec<u8>>>>,
    wake: Arc<dyn Fn() + Send + Sync>,
    ready: bool,
    in_flight: Option<InFlight>,
    /// The newest run not yet sent, and the requests of those sent (by generation).
    pending_run: Option<(u64, RunRequest)>,
    sent_runs: Vec<(u64, RunRequest)>,
    pending_sweep: Option<(RunRequest, SweepSettings)>,
    /// The request and speed step [rpm] of the sweep in flight, its rows and spectra so far.
    sweep: Option<(RunRequest, f64)>,
    sweep_rows: Vec<SweepRow>,
    sweep_columns: Vec<SpeedSpectra>,
    /// Tables built by the Workers so far, handed to each new one.
    built_tables: Vec<Vec<u8>>,
    /// The scene of the last result's parameters (built on the page: geometry only).
    source: Option<Arc<SceneSource>>,
}

/// Handle to the solver Worker; the same interface as the native thread's.
pub struct Worker {
    host: RefCell<Host>,
    latest: AtomicU64,
    /// Set to cancel the running sweep (seen at the next [`Worker::poll`]).
    pub cancel_sweep: Arc<AtomicBool>,
}

/// The Worker script next to the page; `?tables=build` on the page's address is passed on
/// (the Worker then ignores the shipped tables and builds them).
fn worker_url() -> String {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    format!("./worker.js{search}")
}

fn spawn_worker(
    url: &str,
    inbox: &Rc<RefCell<VecDeque<Vec<u8>>>>,
    wake: &Arc<dyn Fn() + Send + Sync>,
) -> Result<(web_sys::Worker, Closure<dyn FnMut(web_sys::MessageEvent)>), JsValue> {
    let options = web_sys::WorkerOptions::new();
    options.set_type(web_sys::WorkerType::Module);
    let worker = web_sys::Worker::new_with_options(url, &options)?;
    let (inbox, wake) = (Rc::clone(inbox), Arc::clone(wake));
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            let bytes = js_sys::Uint8Array::new(&e.data()).to_vec();
            inbox.borrow_mut().push_back(bytes);
            wake();
        });
    worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    // The compiled module (index.html keeps it on `window`) saves the Worker a second download
    // and compile; without it the Worker fetches the .wasm itself.
    let module = web_sys::window()
        .and_then(|w| js_sys::Reflect::get(&w, &"gearscopeModule".into()).ok())
        .unwrap_or(JsValue::UNDEFINED);
    worker.post_message(&module)?;
    Ok((worker, on_message))
}

impl Host {
    fn send(&self, msg: &ToWorker) {
        let bytes = encode(msg);
        let _ = self
            .worker
            .post_message(&js_sys::Uint8Array::from(bytes.as_slice()));
    }

    /// Ends the Worker (whatever it computes) and starts a fresh one.
    fn respawn(&mut self) {
        self.worker.terminate();
        self.inbox.borrow_mut().clear();
        match spawn_worker(&self.url, &self.inbox, &self.wake) {
            Ok((w, c)) => {
                self.worker = w;
                self._on_message = c;
            }
            Err(e) => web_sys::console::error_1(&e),
        }
        self.ready = false;
        self.in_flight = None;
    }

    /// Sends the next job when the Worker is free: the newest run first, then a sweep.
    fn pump(&mut self) {
        if !self.ready || self.in_flight.is_some() {
            return;
        }
        if let Some((generation, req)) = self.pending_run.take() {
            self.send(&ToWorker::Run {
                generation,
                request: (&req).into(),
            });
            self.sent_runs.push((generation, req));
            self.in_flight = Some(InFlight::Run {
                generation,
                steps: None,
            });
        } else if let Some((req, s)) = self.pending_sweep.take() {
            self.send(&ToWorker::Sweep {
                request: (&req).into(),
                from_rpm: s.from_rpm,
                to_rpm: s.to_rpm,
                step_rpm: s.step_rpm,
                stiff_bearings: s.stiff_bearings,
            });
            self.sweep = Some((req, s.step_rpm));
            self.sweep_rows.clear();
            self.sweep_columns.clear();
            self.in_flight = Some(InFlight::Sweep);
        }
    }

    /// The scene of `params` (kept while the parameters stay).
    fn source(&mut self, params: &Params) -> crate::Result<Arc<SceneSource>> {
        if let Some(s) = &self.source {
            if s.params == *params {
                return Ok(Arc::clone(s));
            }
        }
        let s = Arc::new(SceneSource::new(params)?);
        self.source = Some(Arc::clone(&s));
        Ok(s)
    }

    /// One message of the Worker, as the explorer's events.
    fn handle(&mut self, msg: FromWorker, latest: u64, out: &mut Vec<WorkerEvent>) {
        match msg {
            FromWorker::Ready => self.on_ready(),
            FromWorker::Idle => self.in_flight = None,
            FromWorker::Busy { generation, what } => {
                out.push(WorkerEvent::Busy { generation, what })
            }
            FromWorker::Run {
                generation,
                frames,
                description,
                events,
                spectra,
            } => {
                let Some(req) = self.request_of(generation) else {
                    return;
                };
                if generation != latest {
                    return;
                }
                let event = self.run_event(generation, req, frames, description, events);
                let shown = matches!(event, WorkerEvent::Run(_));
                out.push(event);
                if shown {
                    out.push(WorkerEvent::RunSpectra {
                        generation,
                        spectra: Box::new(spectra),
                    });
                }
            }
            FromWorker::Failed { generation, error } => {
                out.push(WorkerEvent::Failed { generation, error })
            }
            FromWorker::RunProgress {
                generation,
                recording,
                steps,
                max_steps,
                cycles,
            } => self.on_run_progress(generation, recording, steps, max_steps, cycles, out),
            FromWorker::SweepRow {
                done,
                total,
                row,
                spectra,
            } => self.on_sweep_row(done, total, row, spectra, out),
            FromWorker::SweepDone {
                mean_stiffness,
                static_max_tooth_force,
            } => self.on_sweep_done(mean_stiffness, static_max_tooth_force, out),
            FromWorker::SweepFailed(e) => {
                self.sweep = None;
                out.push(WorkerEvent::SweepFailed(e));
            }
            FromWorker::Tables(t) => self.keep_tables(t),
            FromWorker::Note(text) => {
                web_sys::console::log_1(&format!("gearscope: {text}").into());
            }
            FromWorker::Panicked(text) => self.on_panicked(text, out),
        }
    }

    /// The Worker started: ready for jobs, and given the tables earlier Workers built.
    fn on_ready(&mut self) {
        self.ready = true;
        if !self.built_tables.is_empty() {
            self.send(&ToWorker::Tables(self.built_tables.clone()));
        }
    }

    /// The explorer's event for a finished run of `req`: the run with its scene, or why it
    /// failed (no scene for its parameters, or no frames).
    fn run_event(
        &mut self,
        generation: u64,
        req: RunRequest,
        frames: Vec<SceneFrame>,
        description: String,
        events: RunEvents,
    ) -> WorkerEvent {
        match self.source(&req.params) {
            Ok(source) => {
                if frames.is_empty() {
                    WorkerEvent::Failed {
                        generation,
                        error: JobError::NoFrames.to_string(),
                    }
                } else {
                    let critical_speeds = critical_speeds(&req.params, &frames);
                    WorkerEvent::Run(Box::new(RunResult {
                        generation,
                        request: req,
                        source,
                        frames,
                        description,
                        critical_speeds,
                        events,
                    }))
                }
            }
            Err(e) => WorkerEvent::Failed {
                generation,
                error: e.to_string(),
            },
        }
    }

    /// A run's progress: remembered for the run in flight (its steps) and passed on.
    fn on_run_progress(
        &mut self,
        generation: u64,
        recording: bool,
        steps: u64,
        max_steps: u64,
        cycles: u64,
        out: &mut Vec<WorkerEvent>,
    ) {
        if let Some(InFlight::Run {
            generation: g,
            steps: s,
        }) = &mut self.in_flight
        {
            if *g == generation {
                *s = Some(steps);
            }
        }
        out.push(WorkerEvent::RunProgress {
            generation,
            progress: RunProgress {
                stage: if recording {
                    RunStage::Record
                } else {
                    RunStage::Settle
                },
                steps,
                max_steps,
                cycles,
            },
        });
    }

    /// One finished speed of the sweep: its row and spectra kept, its progress passed on.
    fn on_sweep_row(
        &mut self,
        done: usize,
        total: usize,
        row: SweepRow,
        spectra: SpeedSpectra,
        out: &mut Vec<WorkerEvent>,
    ) {
        self.sweep_rows.push(row);
        self.sweep_columns.push(spectra);
        out.push(WorkerEvent::SweepProgress(SweepProgress {
            done,
            total,
            rpm: row.rpm,
        }));
    }

    /// The sweep finished: its rows with the critical speeds (eqs 41–43, from the mean mesh
    /// stiffness), then its analysis (modes, ISO 6336-1 method B, the waterfall).
    fn on_sweep_done(
        &mut self,
        mean_stiffness: Option<f64>,
        static_max_tooth_force: Result<f64, String>,
        out: &mut Vec<WorkerEvent>,
    ) {
        let sweep = self.sweep.take();
        let m = match (sweep, mean_stiffness) {
            (Some((r, _)), Some(k)) => modes(&r.params, k).ok(),
            _ => None,
        };
        out.push(WorkerEvent::SweepDone {
            rows: self.take_sweep_rows(),
            cancelled: false,
            critical_speeds: m.map_or_else(Vec::new, |m| m.critical_speeds().to_vec()),
        });
        if let Some((r, step_rpm)) = sweep {
            out.push(WorkerEvent::SweepAnalysis(Box::new(SweepAnalysis {
                modes: m,
                static_max_tooth_force,
                iso: iso_method_b(&r.params, &IsoSettings::default()).map_err(|e| e.report()),
                waterfall: Some(self.take_waterfall()),
                step_rpm,
            })));
        }
    }

    /// Keeps the finite-element tables a Worker built that are not kept yet (by cache key),
    /// for the next Worker.
    fn keep_tables(&mut self, t: Vec<Vec<u8>>) {
        for bytes in t {
            let key = cache::file_key(&bytes);
            if key.is_some() && !self.built_tables.iter().any(|b| cache::file_key(b) == key) {
                self.built_tables.push(bytes);
            }
        }
    }

    /// The Worker panicked: the job in flight fails, and a fresh Worker takes its place.
    fn on_panicked(&mut self, text: String, out: &mut Vec<WorkerEvent>) {
        let what = match self.in_flight {
            Some(InFlight::Sweep) => {
                out.push(WorkerEvent::SweepFailed(format!(
                    "the solver failed: {text}"
                )));
                None
            }
            Some(InFlight::Run { generation, .. }) => Some(generation),
            None => None,
        };
        if let Some(generation) = what {
            out.push(WorkerEvent::Failed {
                generation,
                error: format!("the solver failed: {text}"),
            });
        }
        self.sweep = None;
        self.respawn();
    }

    fn request_of(&mut self, generation: u64) -> Option<RunRequest> {
        let req = self
            .sent_runs
            .iter()
            .find(|(g, _)| *g == generation)
            .map(|(_, r)| *r);
        self.sent_runs.retain(|(g, _)| *g > generation);
        req
    }

    /// The spectra of the sweep's finished speeds, sorted by speed.
    fn take_waterfall(&mut self) -> Waterfall {
        let mut columns = std::mem::take(&mut self.sweep_columns);
        columns.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
        Waterfall { columns }
    }

    fn take_sweep_rows(&mut self) -> Vec<SweepRow> {
        let mut rows = std::mem::take(&mut self.sweep_rows);
        rows.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
        rows
    }
}

impl Worker {
    /// Starts the Worker; `wake` is called after each message (e.g. `ctx.request_repaint()`).
    pub fn spawn(wake: impl Fn() + Send + Sync + 'static) -> Result<Self, String> {
        let url = worker_url();
        let inbox = Rc::new(RefCell::new(VecDeque::new()));
        let wake: Arc<dyn Fn() + Send + Sync> = Arc::new(wake);
        let (worker, on_message) = spawn_worker(&url, &inbox, &wake)
            .map_err(|e| format!("the solver Worker could not be started: {e:?}"))?;
        Ok(Self {
            host: RefCell::new(Host {
                url,
                worker,
                _on_message: on_message,
                inbox,
                wake,
                ready: false,
                in_flight: None,
                pending_run: None,
                sent_runs: Vec::new(),
                pending_sweep: None,
                sweep: None,
                sweep_rows: Vec::new(),
                sweep_columns: Vec::new(),
                built_tables: Vec::new(),
                source: None,
            }),
            latest: AtomicU64::new(0),
            cancel_sweep: Arc::new(AtomicBool::new(false)),
        })
    }

    /// Submits a run; everything submitted before becomes stale, and a run in its time
    /// stepping is stopped (its Worker ended). Returns its generation.
    pub fn submit(&self, req: RunRequest) -> u64 {
        let generation = self.latest.fetch_add(1, Ordering::AcqRel) + 1;
        let mut host = self.host.borrow_mut();
        host.pending_run = Some((generation, req));
        host.pump();
        generation
    }

    /// Starts a speed sweep (runs after the queued run).
    pub fn submit_sweep(&self, req: RunRequest, settings: SweepSettings) {
        self.cancel_sweep.store(false, Ordering::Release);
        let mut host = self.host.borrow_mut();
        host.pending_sweep = Some((req, settings));
        host.pump();
    }

    /// The newest generation submitted.
    pub fn latest(&self) -> u64 {
        self.latest.load(Ordering::Acquire)
    }

    /// Events received so far, without blocking; carries out a stale run's stop and a sweep's
    /// cancel, and sends the next job.
    pub fn poll(&self) -> Vec<WorkerEvent> {
        let latest = self.latest();
        let mut out = Vec::new();
        let mut host = self.host.borrow_mut();
        let messages: Vec<Vec<u8>> = host.inbox.borrow_mut().drain(..).collect();
        for bytes in messages {
            match decode::<FromWorker>(&bytes) {
                Ok(msg) => host.handle(msg, latest, &mut out),
                Err(e) => web_sys::console::error_1(&e.into()),
            }
        }
        // A newer run waits while a stale one steps: stop the stale one.
        if let (
            Some(InFlight::Run {
                generation,
                steps: Some(steps),
            }),
            Some(_),
        ) = (host.in_flight, host.pending_run.as_ref())
        {
            host.respawn();
            out.push(WorkerEvent::RunCancelled {
                generation,
                steps,
                steps_at_request: steps,
            });
        }
        if self.cancel_sweep.swap(false, Ordering::AcqRel) {
            let was_running = matches!(host.in_flight, Some(InFlight::Sweep));
            let was_pending = host.pending_sweep.take().is_some();
            if was_running {
                host.respawn();
            }
            if was_running || was_pending {
                let sweep = host.sweep.take();
                out.push(WorkerEvent::SweepDone {
                    rows: host.take_sweep_rows(),
                    cancelled: true,
                    critical_speeds: Vec::new(),
                });
                // The finished speeds' spectra; no static pass ran.
                if let Some((r, step_rpm)) = sweep {
                    out.push(WorkerEvent::SweepAnalysis(Box::new(SweepAnalysis {
                        modes: None,
                        static_max_tooth_force: Err(
                            "the sweep was cancelled before its static pass".into(),
                        ),
                        iso: iso_method_b(&r.params, &IsoSettings::default())
                            .map_err(|e| e.report()),
                        waterfall: Some(host.take_waterfall()),
                        step_rpm,
                    })));
                }
            }
        }
        host.pump();
        out
    }
}
