//! The solver on a background thread (natively; in a browser a Web Worker, [`web`]): the UI
//! sends jobs and polls results, and never blocks.
//!
//! Every job carries a generation number and a cancel handle; submitting a new run (a parameter
//! change, a new speed) makes every older run stale and sets the running one's cancel flag, which
//! its steady state checks every
//! [`CANCEL_CHECK_STEPS`](crate::analysis::steady_state::CANCEL_CHECK_STEPS) time steps. A stale
//! run sends no result (one stopped inside its time stepping says so with
//! [`WorkerEvent::RunCancelled`]). A
//! sweep has its own cancel flag. The mesh force model (the finite-element tables take a while
//! on first use; they are cached on disk by the compliance module) is built once per parameter
//! set and shared by the runs and the sweep.
//!
//! In a browser (wasm32) the same jobs run in a Web Worker ([`web`]): the page's thread keeps
//! the same [`Worker`] interface; a run made stale inside its time stepping, and a cancelled
//! sweep, stop by ending that Worker and starting a fresh one (JavaScript cannot interrupt a
//! running call), which gets the finite-element tables built so far.

use super::source::SceneSource;
use crate::analysis::dynamic_factor::IsoMethodB;
#[cfg(not(target_arch = "wasm32"))]
use crate::analysis::dynamic_factor::{iso_method_b, static_max_tooth_force, IsoSettings};
use crate::analysis::events::{
    events_of_run, static_events, ContactEvent, STATIC_EVENT_ANGLE_TOLERANCE,
};
use crate::analysis::modes::{modes, CriticalSpeed, Modes};
use crate::analysis::spectrum::{
    amplitude_spectrum, signal_record, Signal, Spectrum, SpectrumSettings,
};
use crate::analysis::static_mesh::{static_mesh, StaticSettings};
use crate::analysis::steady_state::{
    steady_state_with, RunControl, RunProgress, RunSettings, SteadyState,
};
#[cfg(not(target_arch = "wasm32"))]
use crate::analysis::sweep::SweepSettings;
use crate::analysis::sweep::{SweepProgress, SweepRow};
use crate::analysis::waterfall::Waterfall;
#[cfg(not(target_arch = "wasm32"))]
use crate::analysis::waterfall::{sweep_with_spectra, WaterfallSettings};
use crate::compliance::{ComplianceSettings, MeshForceModel};
use crate::geometry::GearPair;
use crate::scene::frames::{frames_from_history, frames_from_static};
use crate::scene::SceneFrame;
use crate::Params;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::Mutex;

#[cfg(target_arch = "wasm32")]
pub mod web_worker;
#[cfg(target_arch = "wasm32")]
pub use web_worker::Worker;

/// How the live view's frames are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum RunMode {
    /// Rigid teeth turned by the kinematic ratio: geometry and the contact search only.
    Kinematic,
    /// Static equilibrium through one tooth mesh (paper Fig. 6).
    Static,
    /// Steady-state dynamic run at the chosen speed (paper Fig. 7).
    #[default]
    Dynamic,
}

impl RunMode {
    pub fn name(self) -> &'static str {
        match self {
            RunMode::Kinematic => "rigid kinematics",
            RunMode::Static => "static (Fig. 6)",
            RunMode::Dynamic => "dynamic steady state (Fig. 7)",
        }
    }
}

/// Which mesh force model the solver uses: the library's one choice, as the CLI's `--model`.
pub use crate::analysis::mesh_model::MeshModelChoice as ModelChoice;

/// Settings of a run (the run-control panel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRequest {
    pub params: Params,
    pub mode: RunMode,
    pub model: ModelChoice,
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
    /// Bearings treated as rigid.
    pub stiff_bearings: bool,
    /// Frames per mesh cycle of the kinematic and static modes.
    pub samples_per_cycle: usize,
}

/// A computed run: the scene and its frames.
#[derive(Clone)]
pub struct RunResult {
    pub generation: u64,
    pub request: RunRequest,
    pub source: Arc<SceneSource>,
    pub frames: Vec<SceneFrame>,
    /// What the frames are (shown in the status line).
    pub description: String,
    /// Critical speeds of the eigen-analysis (eqs 41–43) with the run's mean mesh stiffness.
    pub critical_speeds: Vec<CriticalSpeed>,
    /// The run's contact events (entry, exit, …; [`crate::analysis::events`]).
    pub events: RunEvents,
}

/// The contact events of a run, or why they could not be located (the run itself stands). A
/// kinematic run has none.
pub type RunEvents = Result<Vec<ContactEvent>, String>;

/// The amplitude spectra of a run's signals ([`crate::analysis::spectrum`]), for the
/// *Spectrum* tab; computed on the worker right after the run's frames are sent.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSpectra {
    /// One per signal that has a spectrum, in [`Signal::ALL`]'s order.
    pub spectra: Vec<Spectrum>,
    /// Why a signal (or the whole run) has none, and whether the run missed its steady state.
    pub notes: Vec<String>,
}

/// What the analysis tabs need of a finished sweep besides its rows: the modes of its mesh
/// stiffness (*Campbell*), the static tooth force and ISO 6336-1 method B (*Dynamic factor*).
#[derive(Debug, Clone)]
pub struct SweepAnalysis {
    /// The modes (eqs 41–43) with the mean mesh stiffness of a static pass, as the sweep
    /// plot's critical speeds; `None` when that pass failed.
    pub modes: Option<Modes>,
    /// Largest static tooth force through one mesh at the sweep's torque [N] (the K_v,sim
    /// denominator, [`crate::analysis::dynamic_factor::static_max_tooth_force`]).
    pub static_max_tooth_force: Result<f64, String>,
    /// ISO 6336-1 method B for the run's parameters (their `[rating]` and modification).
    pub iso: Result<IsoMethodB, String>,
    /// The spectra of every finished speed (*Waterfall*), and the sweep's speed step [rpm].
    pub waterfall: Option<Waterfall>,
    pub step_rpm: f64,
}

/// A message from the worker.
pub enum WorkerEvent {
    /// Work started (show a spinner with this text).
    Busy {
        generation: u64,
        what: String,
    },
    Run(Box<RunResult>),
    Failed {
        generation: u64,
        error: String,
    },
    SweepProgress(SweepProgress),
    /// The sweep's rows (all, or those finished before a cancel).
    SweepDone {
        rows: Vec<SweepRow>,
        cancelled: bool,
        critical_speeds: Vec<CriticalSpeed>,
    },
    SweepFailed(String),
    /// Sent right after [`WorkerEvent::SweepDone`] (also after a cancelled sweep).
    SweepAnalysis(Box<SweepAnalysis>),
    /// The spectra of run `generation`, sent right after its [`WorkerEvent::Run`].
    RunSpectra {
        generation: u64,
        spectra: Box<RunSpectra>,
    },
    /// Progress of a run's time stepping, once per mesh cycle.
    RunProgress {
        generation: u64,
        progress: RunProgress,
    },
    /// A run made stale by a newer one stopped inside its time stepping after `steps` steps;
    /// it had done `steps_at_request` steps (at its last progress report) when the newer run
    /// was submitted.
    RunCancelled {
        generation: u64,
        steps: u64,
        steps_at_request: u64,
    },
}

#[cfg(not(target_arch = "wasm32"))]
enum Job {
    Run(u64, RunRequest, Arc<RunHandle>),
    Sweep(RunRequest, SweepSettings),
}

/// Handle to the worker thread.
#[cfg(not(target_arch = "wasm32"))]
pub struct Worker {
    jobs: Sender<Job>,
    events: Receiver<WorkerEvent>,
    latest: Arc<AtomicU64>,
    /// Set to cancel the running sweep.
    pub cancel_sweep: Arc<AtomicBool>,
    /// The cancel handle of the newest run.
    current_run: Mutex<Arc<RunHandle>>,
}

struct Cache {
    params: Option<Params>,
    source: Option<Arc<SceneSource>>,
    model: Option<(ModelChoice, Arc<dyn MeshForceModel>)>,
}

impl Cache {
    fn source(&mut self, params: &Params) -> crate::Result<Arc<SceneSource>> {
        if self.params.as_ref() != Some(params) {
            self.params = Some(*params);
            self.source = None;
            self.model = None;
        }
        if let Some(s) = &self.source {
            return Ok(Arc::clone(s));
        }
        let s = Arc::new(SceneSource::new(params)?);
        self.source = Some(Arc::clone(&s));
        Ok(s)
    }

    fn model(
        &mut self,
        params: &Params,
        choice: ModelChoice,
    ) -> crate::Result<Arc<dyn MeshForceModel>> {
        if let Some((c, m)) = &self.model {
            if *c == choice {
                return Ok(Arc::clone(m));
            }
        }
        let m: Arc<dyn MeshForceModel> = choice
            .build(params, &ComplianceSettings::default(), "pair stiffness")?
            .into();
        self.model = Some((choice, Arc::clone(&m)));
        Ok(m)
    }
}

fn model_busy_text(choice: ModelChoice) -> &'static str {
    match choice {
        ModelChoice::FiniteElement => {
            "building the finite-element compliance tables (cached after the first time)"
        }
        ModelChoice::Linear { .. } => "building the linear mesh model",
    }
}

/// Critical speeds with the mean mesh stiffness of `frames` (frames without load are skipped).
fn critical_speeds(params: &Params, frames: &[SceneFrame]) -> Vec<CriticalSpeed> {
    mean_mesh_stiffness(frames).map_or_else(Vec::new, |k| critical_speeds_at(params, k))
}

/// The modes (eqs 41–43) with the mean mesh stiffness of `frames`; `None` when no frame is
/// loaded (a kinematic run) or the eigen-analysis fails. (A 4 × 4 and a 3 × 3 symmetric
/// eigenproblem: cheap enough to compute where the frames arrive.)
pub fn run_modes(params: &Params, frames: &[SceneFrame]) -> Option<Modes> {
    mean_mesh_stiffness(frames).and_then(|k| modes(params, k).ok())
}

/// The mean mesh stiffness [N/m] of the loaded frames; `None` when none is loaded.
fn mean_mesh_stiffness(frames: &[SceneFrame]) -> Option<f64> {
    let k: Vec<f64> = frames
        .iter()
        .map(|f| f.mesh_stiffness)
        .filter(|k| *k > 0.0)
        .collect();
    (!k.is_empty()).then(|| k.iter().sum::<f64>() / k.len() as f64)
}

/// Critical speeds of the eigen-analysis (eqs 41–43) with mean mesh stiffness `k` [N/m].
fn critical_speeds_at(params: &Params, k: f64) -> Vec<CriticalSpeed> {
    modes(params, k)
        .map(|m| m.critical_speeds().to_vec())
        .unwrap_or_default()
}

/// The mean mesh stiffness [N/m] of a quick static pass through one mesh (21 positions), for
/// the critical speeds drawn on a sweep.
fn sweep_mesh_stiffness(
    model: &dyn MeshForceModel,
    params: &Params,
    stiff_bearings: bool,
) -> Option<f64> {
    let st = StaticSettings {
        positions: 21,
        stiff_bearings,
        ..StaticSettings::default()
    };
    let rows = static_mesh(model, params, &st).ok()?;
    mean_mesh_stiffness(&frames_from_static(&GearPair::new(params), &rows))
}

/// The sweep's analysis besides its rows and spectra ([`SweepAnalysis`], no waterfall): one
/// static pass for the mesh stiffness of the modes, one for the static tooth force, ISO 6336-1
/// method B.
#[cfg(not(target_arch = "wasm32"))]
fn sweep_analysis(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &crate::analysis::sweep::SweepSettings,
) -> SweepAnalysis {
    let stiff_bearings = settings.stiff_bearings;
    SweepAnalysis {
        waterfall: None,
        step_rpm: settings.step_rpm,
        modes: sweep_mesh_stiffness(model, params, stiff_bearings)
            .and_then(|k| modes(params, k).ok()),
        static_max_tooth_force: static_max_tooth_force(model, params, stiff_bearings)
            .map_err(|e| e.report()),
        iso: iso_method_b(params, &IsoSettings::default()).map_err(|e| e.report()),
    }
}

/// The spectra of every signal of a steady-state run; a signal without one says why.
fn run_spectra(run: &SteadyState, params: &Params) -> RunSpectra {
    let settings = SpectrumSettings::default();
    let mut out = RunSpectra::default();
    if !run.converged {
        out.notes.push(format!(
            "not converged after {} mesh cycles: the spectra are of the last cycles run",
            run.cycles
        ));
    }
    for signal in Signal::ALL {
        match signal_record(run, params, signal).and_then(|r| amplitude_spectrum(&r, &settings)) {
            Ok(s) => out.spectra.push(s),
            Err(e) => out
                .notes
                .push(format!("{}: {}", signal.label(), e.report())),
        }
    }
    out
}

/// The cancel handle of one submitted run: [`Worker::submit`] sets its flag when a newer run
/// is submitted, and the run's steady state sees it within
/// [`CANCEL_CHECK_STEPS`](crate::analysis::steady_state::CANCEL_CHECK_STEPS) steps.
#[derive(Default)]
#[cfg(not(target_arch = "wasm32"))]
struct RunHandle {
    cancel: AtomicBool,
    /// Steps the run had done at its last progress report.
    steps: AtomicU64,
    /// `steps` as read right after the flag was set; written under the lock, so a run that saw
    /// the flag reads it complete.
    steps_at_cancel: Mutex<Option<u64>>,
}

#[cfg(not(target_arch = "wasm32"))]
impl RunHandle {
    fn cancel(&self) {
        let mut at = self
            .steps_at_cancel
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        self.cancel.store(true, Ordering::SeqCst);
        *at = Some(self.steps.load(Ordering::SeqCst));
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::SeqCst)
    }

    fn steps_at_cancel(&self) -> Option<u64> {
        *self
            .steps_at_cancel
            .lock()
            .unwrap_or_else(|p| p.into_inner())
    }
}

/// Why a run job sent no result.
#[derive(Debug, thiserror::Error)]
enum JobError {
    /// A newer run was submitted before this one reached its time stepping.
    #[error("stale: a newer run was submitted")]
    Stale,
    /// A newer run was submitted; the steady state stopped after `steps` time steps.
    #[error("cancelled after {steps} time steps: a newer run was submitted")]
    Cancelled { steps: u64 },
    #[error(transparent)]
    Solver(crate::Error),
    #[error("the solver returned no frames")]
    NoFrames,
}

impl From<crate::Error> for JobError {
    fn from(e: crate::Error) -> Self {
        match e {
            crate::Error::Cancelled { steps } => JobError::Cancelled { steps },
            e => JobError::Solver(e),
        }
    }
}

/// The worker thread's side: its channels, the generation counter and the model cache.
#[cfg(not(target_arch = "wasm32"))]
struct Solver {
    events: Sender<WorkerEvent>,
    wake: Arc<dyn Fn() + Send + Sync>,
    latest: Arc<AtomicU64>,
    cancel_sweep: Arc<AtomicBool>,
    cache: Cache,
}

#[cfg(not(target_arch = "wasm32"))]
impl Solver {
    /// Sends an event and wakes the UI; false once the UI has gone.
    fn send(&self, e: WorkerEvent) -> bool {
        let ok = self.events.send(e).is_ok();
        (self.wake)();
        ok
    }

    /// Receives jobs until the UI goes.
    fn serve(mut self, jobs: Receiver<Job>) {
        while let Ok(job) = jobs.recv() {
            let alive = match job {
                Job::Run(generation, req, handle) => self.run(generation, &req, &handle),
                Job::Sweep(req, settings) => self.sweep(&req, &settings),
            };
            if !alive {
                return;
            }
        }
    }

    /// One run: sends its result unless a newer run made it stale (then a stale run stopped
    /// inside its time stepping reports [`WorkerEvent::RunCancelled`]).
    fn run(&mut self, generation: u64, req: &RunRequest, handle: &RunHandle) -> bool {
        let latest = Arc::clone(&self.latest);
        let stale = || handle.cancelled() || generation != latest.load(Ordering::Acquire);
        if stale() {
            return true;
        }
        let events = self.events.clone();
        let wake = Arc::clone(&self.wake);
        let busy = |what: &str| {
            let ok = events
                .send(WorkerEvent::Busy {
                    generation,
                    what: what.into(),
                })
                .is_ok();
            wake();
            ok
        };
        if !busy("building the gear geometry") {
            return false;
        }
        let last_cycle = AtomicU64::new(u64::MAX);
        let progress = |p: RunProgress| {
            handle.steps.store(p.steps, Ordering::SeqCst);
            // One event per mesh cycle.
            if last_cycle.swap(p.cycles, Ordering::Relaxed) != p.cycles {
                let _ = events.send(WorkerEvent::RunProgress {
                    generation,
                    progress: p,
                });
                wake();
            }
        };
        let control = RunControl {
            cancel: &handle.cancel,
            progress: &progress,
        };
        match run_job(generation, req, &mut self.cache, &busy, &stale, &control) {
            Err(JobError::Cancelled { steps }) => self.send(WorkerEvent::RunCancelled {
                generation,
                steps,
                steps_at_request: handle.steps_at_cancel().unwrap_or(steps),
            }),
            _ if stale() => true,
            Ok((r, spectra)) => {
                self.send(WorkerEvent::Run(Box::new(r)))
                    && self.send(WorkerEvent::RunSpectra {
                        generation,
                        spectra: Box::new(spectra),
                    })
            }
            Err(JobError::Solver(e)) => self.send(WorkerEvent::Failed {
                generation,
                error: e.report(),
            }),
            Err(e) => self.send(WorkerEvent::Failed {
                generation,
                error: e.to_string(),
            }),
        }
    }

    /// One sweep, with progress events and the sweep's cancel flag.
    fn sweep(&mut self, req: &RunRequest, settings: &SweepSettings) -> bool {
        let model = match self
            .cache
            .source(&req.params)
            .and_then(|_| self.cache.model(&req.params, req.model))
        {
            Ok(m) => m,
            Err(e) => return self.send(WorkerEvent::SweepFailed(e.report())),
        };
        let tx = self.events.clone();
        let wake = Arc::clone(&self.wake);
        let progress = move |p: SweepProgress| {
            let _ = tx.send(WorkerEvent::SweepProgress(p));
            wake();
        };
        let progress = Mutex::new(progress);
        let report = |p: SweepProgress| {
            if let Ok(f) = progress.lock() {
                f(p);
            }
        };
        let params = req.params;
        match sweep_with_spectra(
            model.as_ref(),
            &params,
            settings,
            &WaterfallSettings::for_params(&params),
            &report,
            &self.cancel_sweep,
        ) {
            Ok((rows, waterfall)) => {
                let analysis = SweepAnalysis {
                    waterfall: Some(waterfall),
                    ..sweep_analysis(model.as_ref(), &params, settings)
                };
                let critical_speeds = analysis
                    .modes
                    .map_or_else(Vec::new, |m| m.critical_speeds().to_vec());
                self.send(WorkerEvent::SweepDone {
                    rows,
                    cancelled: self.cancel_sweep.load(Ordering::Acquire),
                    critical_speeds,
                }) && self.send(WorkerEvent::SweepAnalysis(Box::new(analysis)))
            }
            Err(e) => self.send(WorkerEvent::SweepFailed(e.report())),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Worker {
    /// Starts the thread; `wake` is called after each event (e.g. `ctx.request_repaint()`).
    pub fn spawn(wake: impl Fn() + Send + Sync + 'static) -> std::io::Result<Self> {
        let (jobs, job_rx) = channel::<Job>();
        let (event_tx, events) = channel::<WorkerEvent>();
        let latest = Arc::new(AtomicU64::new(0));
        let cancel_sweep = Arc::new(AtomicBool::new(false));
        let solver = Solver {
            events: event_tx,
            wake: Arc::new(wake),
            latest: Arc::clone(&latest),
            cancel_sweep: Arc::clone(&cancel_sweep),
            cache: Cache {
                params: None,
                source: None,
                model: None,
            },
        };
        std::thread::Builder::new()
            .name("gearscope solver".into())
            .spawn(move || solver.serve(job_rx))?;
        Ok(Self {
            jobs,
            events,
            latest,
            cancel_sweep,
            current_run: Mutex::new(Arc::new(RunHandle::default())),
        })
    }

    /// Submits a run; everything submitted before becomes stale, and a run in its time
    /// stepping stops at its next cancel check. Returns its generation.
    pub fn submit(&self, req: RunRequest) -> u64 {
        let generation = self.latest.fetch_add(1, Ordering::AcqRel) + 1;
        let handle = Arc::new(RunHandle::default());
        let previous = {
            let mut current = self.current_run.lock().unwrap_or_else(|p| p.into_inner());
            std::mem::replace(&mut *current, Arc::clone(&handle))
        };
        previous.cancel();
        // A send fails only when the thread has ended; the UI then shows no new results.
        let _ = self.jobs.send(Job::Run(generation, req, handle));
        generation
    }

    /// Starts a speed sweep (runs after the queued run).
    pub fn submit_sweep(&self, req: RunRequest, settings: SweepSettings) {
        self.cancel_sweep.store(false, Ordering::Release);
        let _ = self.jobs.send(Job::Sweep(req, settings));
    }

    /// The newest generation submitted.
    pub fn latest(&self) -> u64 {
        self.latest.load(Ordering::Acquire)
    }

    /// Events received so far, without blocking.
    pub fn poll(&self) -> Vec<WorkerEvent> {
        self.events.try_iter().collect()
    }
}

/// What one run mode computed.
struct ModeOutput {
    frames: Vec<SceneFrame>,
    description: String,
    events: RunEvents,
    spectra: RunSpectra,
}

/// The spectra of a mode without a steady state: none, and why.
fn no_spectra(mode: RunMode) -> RunSpectra {
    RunSpectra {
        spectra: Vec::new(),
        notes: vec![format!(
            "spectra are of a dynamic steady-state run; the solver is set to {}",
            mode.name()
        )],
    }
}

/// One run job: the frames of `req`'s mode, their critical speeds and (dynamic runs) their
/// spectra. A stale run stops before its solve ([`JobError::Stale`]) or inside its time
/// stepping ([`JobError::Cancelled`]).
fn run_job(
    generation: u64,
    req: &RunRequest,
    cache: &mut Cache,
    busy: &dyn Fn(&str) -> bool,
    stale: &dyn Fn() -> bool,
    control: &RunControl<'_>,
) -> Result<(RunResult, RunSpectra), JobError> {
    let source = cache.source(&req.params)?;
    let params = req.params;
    let out = match req.mode {
        RunMode::Kinematic => {
            let (frames, description) = kinematic_frames(req, &source);
            ModeOutput {
                frames,
                description,
                events: Ok(Vec::new()),
                spectra: no_spectra(req.mode),
            }
        }
        RunMode::Static | RunMode::Dynamic => {
            busy(model_busy_text(req.model));
            let model = cache.model(&params, req.model)?;
            if stale() {
                return Err(JobError::Stale);
            }
            if req.mode == RunMode::Static {
                static_frames(req, model.as_ref(), busy)?
            } else {
                dynamic_frames(req, model.as_ref(), busy, control)?
            }
        }
    };
    if out.frames.is_empty() {
        return Err(JobError::NoFrames);
    }
    let critical = critical_speeds(&params, &out.frames);
    Ok((
        RunResult {
            generation,
            request: *req,
            source,
            frames: out.frames,
            description: out.description,
            critical_speeds: critical,
            events: out.events,
        },
        out.spectra,
    ))
}

/// The static equilibrium through one mesh (paper Fig. 6).
fn static_frames(
    req: &RunRequest,
    model: &dyn MeshForceModel,
    busy: &dyn Fn(&str) -> bool,
) -> Result<ModeOutput, JobError> {
    let params = req.params;
    busy("static equilibrium through one mesh");
    let st = StaticSettings {
        positions: req.samples_per_cycle.max(8) + 1,
        stiff_bearings: req.stiff_bearings,
        ..StaticSettings::default()
    };
    let rows = static_mesh(model, &params, &st)?;
    // Entry and exit of pair (0, 0), as `gearscope static` locates them.
    let events = static_events(model, &params, &st, &rows, STATIC_EVENT_ANGLE_TOLERANCE)
        .map_err(|e| e.report());
    Ok(ModeOutput {
        frames: frames_from_static(&GearPair::new(&params), &rows),
        description: format!(
            "static through one mesh, μ = {}",
            params.mesh.friction_coefficient
        ),
        events,
        spectra: no_spectra(req.mode),
    })
}

/// The steady state at the requested speed (paper Fig. 7) and its spectra, cancellable through
/// `control`.
fn dynamic_frames(
    req: &RunRequest,
    model: &dyn MeshForceModel,
    busy: &dyn Fn(&str) -> bool,
    control: &RunControl<'_>,
) -> Result<ModeOutput, JobError> {
    let params = req.params;
    busy(&format!("steady state at {:.0} rpm", req.speed_rpm));
    let run = RunSettings {
        rpm: req.speed_rpm,
        stiff_bearings: req.stiff_bearings,
        ..RunSettings::default()
    };
    let s = steady_state_with(model, &params, &run, control)?;
    let frames = frames_from_history(&GearPair::new(&params), &s.history.samples);
    let events = events_of_run(model, &params, &run, &s).map_err(|e| e.report());
    let d = format!(
        "steady state at {:.0} rpm after {} mesh cycles{}, μ = {}",
        req.speed_rpm,
        s.cycles,
        if s.converged { "" } else { " (not converged)" },
        params.mesh.friction_coefficient
    );
    Ok(ModeOutput {
        frames,
        description: d,
        events,
        spectra: run_spectra(&s, &params),
    })
}

/// Rigid kinematics through two mesh cycles, time-stamped at the requested speed.
fn kinematic_frames(req: &RunRequest, source: &SceneSource) -> (Vec<SceneFrame>, String) {
    let n = req.samples_per_cycle.max(8);
    let start = -0.5 * source.mesh_cycle_angle();
    let omega = req.speed_rpm.max(1e-9) * std::f64::consts::TAU / 60.0;
    let mut frames = source.kinematic_cycle(start, 2 * n);
    for f in &mut frames {
        f.time = (f.pinion_angle - start) / omega;
    }
    (
        frames,
        "rigid kinematics (no loads): geometry and contact search".to_string(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn linear_request() -> RunRequest {
        RunRequest {
            params: Params::default(),
            mode: RunMode::Dynamic,
            model: ModelChoice::Linear {
                pair_stiffness: 2e8,
            },
            speed_rpm: 1000.0,
            stiff_bearings: false,
            samples_per_cycle: 16,
        }
    }

    /// Waits for the sweep's end, collecting the progress reports.
    fn wait_sweep(worker: &Worker) -> (Vec<SweepProgress>, Vec<SweepRow>, bool) {
        let start = Instant::now();
        let mut progress = Vec::new();
        while start.elapsed() < Duration::from_secs(300) {
            for ev in worker.poll() {
                match ev {
                    WorkerEvent::SweepProgress(p) => progress.push(p),
                    WorkerEvent::SweepDone {
                        rows, cancelled, ..
                    } => return (progress, rows, cancelled),
                    WorkerEvent::SweepFailed(e) => panic!("{e}"),
                    _ => {}
                }
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        panic!("the sweep did not finish in 300 s");
    }

    #[test]
    fn a_sweep_from_the_app_reports_every_speed_and_returns_them_in_order() {
        let worker = Worker::spawn(|| {}).expect("thread");
        let settings = SweepSettings {
            from_rpm: 1000.0,
            to_rpm: 1400.0,
            step_rpm: 200.0,
            threads: 2,
            ..SweepSettings::default()
        };
        worker.submit_sweep(linear_request(), settings);
        let (progress, rows, cancelled) = wait_sweep(&worker);
        assert!(!cancelled);
        assert_eq!(progress.len(), 3);
        assert_eq!(progress.iter().map(|p| p.done).max(), Some(3));
        let speeds: Vec<f64> = rows.iter().map(|r| r.rpm).collect();
        assert_eq!(speeds, vec![1000.0, 1200.0, 1400.0]);
        assert!(rows
            .iter()
            .all(|r| r.pinion_normal_pp_n.is_finite() && r.pinion_normal_pp_n >= 0.0));
    }

    #[test]
    fn a_cancelled_sweep_stops_early_and_says_so() {
        let worker = Worker::spawn(|| {}).expect("thread");
        // 200 speeds on one thread: far more than can finish before the cancel lands.
        let settings = SweepSettings {
            from_rpm: 1000.0,
            to_rpm: 2990.0,
            step_rpm: 10.0,
            threads: 1,
            ..SweepSettings::default()
        };
        worker.submit_sweep(linear_request(), settings);
        worker.cancel_sweep.store(true, Ordering::Release);
        let (_, rows, cancelled) = wait_sweep(&worker);
        assert!(cancelled);
        assert!(rows.len() < 200, "{} rows", rows.len());
    }

    #[test]
    fn the_result_that_arrives_last_answers_the_newest_request() {
        let worker = Worker::spawn(|| {}).expect("thread");
        let mut last = 0;
        for rpm in [500.0, 1000.0, 1500.0] {
            last = worker.submit(RunRequest {
                params: Params::default(),
                mode: RunMode::Kinematic,
                model: ModelChoice::Linear {
                    pair_stiffness: 2e8,
                },
                speed_rpm: rpm,
                stiff_bearings: false,
                samples_per_cycle: 16,
            });
        }
        let start = Instant::now();
        let mut newest = None;
        while start.elapsed() < Duration::from_secs(60) && newest.is_none() {
            for ev in worker.poll() {
                match ev {
                    WorkerEvent::Run(r) if r.generation == last => newest = Some(r),
                    WorkerEvent::Failed { error, .. } => panic!("{error}"),
                    _ => {}
                }
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let r = newest.expect("a result for the last request within 60 s");
        assert_eq!(r.request.speed_rpm, 1500.0);
        // Two mesh cycles of 16 frames.
        assert_eq!(r.frames.len(), 32);
        // Kinematic time stamps follow Γ_p = ω t at 1500 rpm (exact up to round-off).
        let omega = 1500.0 * std::f64::consts::TAU / 60.0;
        let (a, b) = (&r.frames[0], &r.frames[31]);
        let dt = (b.pinion_angle - a.pinion_angle) / omega;
        assert!(((b.time - a.time) - dt).abs() < 1e-12 * dt.abs().max(1.0));
    }

    /// Polls the worker every millisecond for up to 300 s until `done` says stop.
    fn poll_until(worker: &Worker, mut done: impl FnMut(WorkerEvent) -> bool) {
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(300) {
            for ev in worker.poll() {
                if done(ev) {
                    return;
                }
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        panic!("no such event within 300 s");
    }

    #[test]
    fn a_parameter_change_cancels_the_running_steady_state_within_two_cancel_checks() {
        use crate::analysis::steady_state::CANCEL_CHECK_STEPS;
        // The linear stand-in mesh (the finite-element one is too slow to build in a debug
        // test); the cancel path does not depend on the mesh model. Without mesh and bearing
        // damping the 2000 rpm run takes ≈ 560 mesh cycles to settle (≈ 2 s in a debug build,
        // against 15 cycles with damping), so it is surely still stepping when the change comes.
        let worker = Worker::spawn(|| {}).expect("thread");
        let mut slow = RunRequest {
            speed_rpm: 2000.0,
            ..linear_request()
        };
        slow.params.mesh.damping = 0.0;
        slow.params.pinion.bearing_damping = 0.0;
        slow.params.gear.bearing_damping = 0.0;
        let old = worker.submit(slow);
        poll_until(&worker, |ev| match ev {
            WorkerEvent::RunProgress { generation, .. } => generation == old,
            WorkerEvent::Run(r) => panic!("run {} finished before the change", r.generation),
            WorkerEvent::Failed { error, .. } => panic!("{error}"),
            _ => false,
        });
        // The old run is inside its time stepping: change a parameter.
        let mut changed = slow;
        changed.params.mesh.friction_coefficient *= 0.5;
        let submitted = Instant::now();
        let new = worker.submit(changed);
        let mut cancelled = None;
        let mut started = None;
        poll_until(&worker, |ev| {
            match ev {
                WorkerEvent::RunCancelled {
                    generation,
                    steps,
                    steps_at_request,
                } if generation == old => cancelled = Some((steps, steps_at_request)),
                WorkerEvent::Busy { generation, .. } if generation == new && started.is_none() => {
                    started = Some(submitted.elapsed())
                }
                WorkerEvent::Run(r) if r.generation == old => panic!("the stale run sent a result"),
                WorkerEvent::Failed { error, .. } => panic!("{error}"),
                _ => {}
            }
            cancelled.is_some() && started.is_some()
        });
        let (steps, at_request) = cancelled.expect("cancelled");
        // The flag is read every CANCEL_CHECK_STEPS steps; the step count read at the request
        // lags the run by at most one check, so the run stops within two checks of it.
        assert!(
            steps.is_multiple_of(CANCEL_CHECK_STEPS),
            "stopped at step {steps}"
        );
        assert!(
            steps <= at_request + 2 * CANCEL_CHECK_STEPS,
            "stopped at step {steps}, {at_request} steps done at the request"
        );
        eprintln!(
            "parameter change → new run started: {:.1} ms (old run stopped at step {steps}, \
             {at_request} at the request)",
            started.expect("started").as_secs_f64() * 1e3
        );
        // Stop the new run too (a kinematic request finishes at once).
        worker.submit(RunRequest {
            mode: RunMode::Kinematic,
            ..changed
        });
    }
}
