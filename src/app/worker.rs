//! The solver on a background thread: the UI sends jobs and polls results, and never blocks.
//!
//! Every job carries a generation number; submitting a new run (a parameter change, a new speed)
//! makes every older run stale, and a stale run stops at its next check and sends nothing. A
//! sweep has its own cancel flag. The mesh force model (the finite-element tables take a while
//! on first use; they are cached on disk by the compliance module) is built once per parameter
//! set and shared by the runs and the sweep.

use super::source::SceneSource;
use crate::analysis::modes::{modes, CriticalSpeed};
use crate::analysis::scene_frames::{frames_from_history, frames_from_static};
use crate::analysis::static_mesh::{static_mesh, StaticSettings};
use crate::analysis::steady_state::{steady_state, RunSettings};
use crate::analysis::sweep::{sweep, SweepProgress, SweepRow, SweepSettings};
use crate::compliance::{ComplianceSettings, FeMesh, MeshForceModel};
use crate::dynamics::reference_models::LinearMesh;
use crate::geometry::GearPair;
use crate::scene::SceneFrame;
use crate::Params;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;

/// How the live view's frames are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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

/// Which mesh force model the solver uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ModelChoice {
    /// The finite-element compliance with the Hertz near-contact term (the method).
    #[default]
    FiniteElement,
    /// A linear spring per tooth pair on the real contact kinematics (fast stand-in) [N/m].
    Linear(f64),
}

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
}

enum Job {
    Run(u64, RunRequest),
    Sweep(RunRequest, SweepSettings),
}

/// Handle to the worker thread.
pub struct Worker {
    jobs: Sender<Job>,
    events: Receiver<WorkerEvent>,
    latest: Arc<AtomicU64>,
    /// Set to cancel the running sweep.
    pub cancel_sweep: Arc<AtomicBool>,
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
        let m: Arc<dyn MeshForceModel> = match choice {
            ModelChoice::FiniteElement => {
                Arc::new(FeMesh::new(params, &ComplianceSettings::default())?)
            }
            ModelChoice::Linear(k) => Arc::new(LinearMesh::new(params, k)?),
        };
        self.model = Some((choice, Arc::clone(&m)));
        Ok(m)
    }
}

fn model_busy_text(choice: ModelChoice) -> &'static str {
    match choice {
        ModelChoice::FiniteElement => {
            "building the finite-element compliance tables (cached after the first time)"
        }
        ModelChoice::Linear(_) => "building the linear mesh model",
    }
}

/// Critical speeds with the mean mesh stiffness of `frames` (frames without load are skipped).
fn critical_speeds(params: &Params, frames: &[SceneFrame]) -> Vec<CriticalSpeed> {
    let k: Vec<f64> = frames
        .iter()
        .map(|f| f.mesh_stiffness)
        .filter(|k| *k > 0.0)
        .collect();
    if k.is_empty() {
        return Vec::new();
    }
    let mean = k.iter().sum::<f64>() / k.len() as f64;
    modes(params, mean)
        .map(|m| m.critical_speeds().to_vec())
        .unwrap_or_default()
}

impl Worker {
    /// Starts the thread; `wake` is called after each event (e.g. `ctx.request_repaint()`).
    pub fn spawn(wake: impl Fn() + Send + Sync + 'static) -> std::io::Result<Self> {
        let (jobs, job_rx) = channel::<Job>();
        let (event_tx, events) = channel::<WorkerEvent>();
        let latest = Arc::new(AtomicU64::new(0));
        let latest_w = Arc::clone(&latest);
        let cancel_sweep = Arc::new(AtomicBool::new(false));
        let cancel_w = Arc::clone(&cancel_sweep);
        let wake = Arc::new(wake);
        std::thread::Builder::new()
            .name("gearscope solver".into())
            .spawn(move || {
                let send = |e: WorkerEvent| {
                    let ok = event_tx.send(e).is_ok();
                    wake();
                    ok
                };
                let mut cache = Cache {
                    params: None,
                    source: None,
                    model: None,
                };
                while let Ok(job) = job_rx.recv() {
                    match job {
                        Job::Run(generation, req) => {
                            if generation != latest_w.load(Ordering::Acquire) {
                                continue;
                            }
                            let stale = || generation != latest_w.load(Ordering::Acquire);
                            let busy = |what: &str| {
                                send(WorkerEvent::Busy {
                                    generation,
                                    what: what.into(),
                                })
                            };
                            if !busy("building the gear geometry") {
                                return;
                            }
                            let result = run_job(generation, &req, &mut cache, &busy, &stale);
                            if stale() {
                                continue;
                            }
                            let ok = match result {
                                Ok(r) => send(WorkerEvent::Run(Box::new(r))),
                                Err(error) => send(WorkerEvent::Failed { generation, error }),
                            };
                            if !ok {
                                return;
                            }
                        }
                        Job::Sweep(req, settings) => {
                            let model = match cache
                                .source(&req.params)
                                .and_then(|_| cache.model(&req.params, req.model))
                            {
                                Ok(m) => m,
                                Err(e) => {
                                    send(WorkerEvent::SweepFailed(e.to_string()));
                                    continue;
                                }
                            };
                            let tx = event_tx.clone();
                            let wake2 = Arc::clone(&wake);
                            let progress = move |p: SweepProgress| {
                                let _ = tx.send(WorkerEvent::SweepProgress(p));
                                wake2();
                            };
                            let progress = std::sync::Mutex::new(progress);
                            let report = |p: SweepProgress| {
                                if let Ok(f) = progress.lock() {
                                    f(p);
                                }
                            };
                            let mut params = req.params;
                            params.mesh.friction_coefficient = req.params.mesh.friction_coefficient;
                            match sweep(model.as_ref(), &params, &settings, &report, &cancel_w) {
                                Ok(rows) => {
                                    // Critical speeds from a quick static pass for the mean stiffness.
                                    let pair = GearPair::new(&params);
                                    let st = StaticSettings {
                                        positions: 21,
                                        stiff_bearings: req.stiff_bearings,
                                        ..StaticSettings::default()
                                    };
                                    let cs = static_mesh(model.as_ref(), &params, &st)
                                        .map(|rows| {
                                            critical_speeds(
                                                &params,
                                                &frames_from_static(&pair, &rows),
                                            )
                                        })
                                        .unwrap_or_default();
                                    send(WorkerEvent::SweepDone {
                                        rows,
                                        cancelled: cancel_w.load(Ordering::Acquire),
                                        critical_speeds: cs,
                                    });
                                }
                                Err(e) => {
                                    send(WorkerEvent::SweepFailed(e.to_string()));
                                }
                            }
                        }
                    }
                }
            })?;
        Ok(Self {
            jobs,
            events,
            latest,
            cancel_sweep,
        })
    }

    /// Submits a run; everything submitted before becomes stale. Returns its generation.
    pub fn submit(&self, req: RunRequest) -> u64 {
        let generation = self.latest.fetch_add(1, Ordering::AcqRel) + 1;
        // A send fails only when the thread has ended; the UI then shows no new results.
        let _ = self.jobs.send(Job::Run(generation, req));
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

fn run_job(
    generation: u64,
    req: &RunRequest,
    cache: &mut Cache,
    busy: &dyn Fn(&str) -> bool,
    stale: &dyn Fn() -> bool,
) -> Result<RunResult, String> {
    let source = cache.source(&req.params).map_err(|e| e.to_string())?;
    let params = req.params;
    let pair = GearPair::new(&params);
    let (frames, description) = match req.mode {
        RunMode::Kinematic => {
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
        RunMode::Static => {
            busy(model_busy_text(req.model));
            let model = cache.model(&params, req.model).map_err(|e| e.to_string())?;
            if stale() {
                return Err("stale".into());
            }
            busy("static equilibrium through one mesh");
            let st = StaticSettings {
                positions: req.samples_per_cycle.max(8) + 1,
                stiff_bearings: req.stiff_bearings,
                ..StaticSettings::default()
            };
            let rows = static_mesh(model.as_ref(), &params, &st).map_err(|e| e.to_string())?;
            (
                frames_from_static(&pair, &rows),
                format!(
                    "static through one mesh, μ = {}",
                    params.mesh.friction_coefficient
                ),
            )
        }
        RunMode::Dynamic => {
            busy(model_busy_text(req.model));
            let model = cache.model(&params, req.model).map_err(|e| e.to_string())?;
            if stale() {
                return Err("stale".into());
            }
            busy(&format!("steady state at {:.0} rpm", req.speed_rpm));
            let run = RunSettings {
                rpm: req.speed_rpm,
                stiff_bearings: req.stiff_bearings,
                ..RunSettings::default()
            };
            let s = steady_state(model.as_ref(), &params, &run).map_err(|e| e.to_string())?;
            let frames = frames_from_history(&pair, &s.history.samples);
            let d = format!(
                "steady state at {:.0} rpm after {} mesh cycles{}, μ = {}",
                req.speed_rpm,
                s.cycles,
                if s.converged { "" } else { " (not converged)" },
                params.mesh.friction_coefficient
            );
            (frames, d)
        }
    };
    if frames.is_empty() {
        return Err("the solver returned no frames".into());
    }
    let critical = critical_speeds(&params, &frames);
    Ok(RunResult {
        generation,
        request: *req,
        source,
        frames,
        description,
        critical_speeds: critical,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn linear_request() -> RunRequest {
        RunRequest {
            params: Params::default(),
            mode: RunMode::Dynamic,
            model: ModelChoice::Linear(2e8),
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
                model: ModelChoice::Linear(2e8),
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
}
