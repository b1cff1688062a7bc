//! The solver on a background thread: the UI sends jobs and polls results, and never blocks.
//!
//! Every job carries a generation number; submitting a new job (a parameter change, a new speed)
//! makes every older one stale, and a stale job stops at its next check and sends nothing. A
//! sweep can also be cancelled on its own.

use super::source::SceneSource;
use crate::scene::SceneFrame;
use crate::Params;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;

/// How the live view's frames are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RunMode {
    /// Rigid teeth turned by the kinematic ratio: geometry and the contact search only.
    #[default]
    Kinematic,
}

/// Settings of a run (the run-control panel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRequest {
    pub params: Params,
    pub mode: RunMode,
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
    /// Bearings treated as rigid.
    pub stiff_bearings: bool,
    /// Frames per mesh cycle.
    pub samples_per_cycle: usize,
    /// Mesh cycles computed.
    pub cycles: usize,
}

/// A computed run: the scene and its frames, one or more mesh cycles.
#[derive(Clone)]
pub struct RunResult {
    pub generation: u64,
    pub request: RunRequest,
    pub source: Arc<SceneSource>,
    pub frames: Vec<SceneFrame>,
    /// What the frames are (shown in the status line).
    pub description: String,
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
}

enum Job {
    Run(u64, RunRequest),
}

/// Handle to the worker thread.
pub struct Worker {
    jobs: Sender<Job>,
    events: Receiver<WorkerEvent>,
    latest: Arc<AtomicU64>,
    /// Set to cancel the running sweep.
    pub cancel_sweep: Arc<AtomicBool>,
}

impl Worker {
    /// Starts the thread; `wake` is called after each event (e.g. `ctx.request_repaint()`).
    pub fn spawn(wake: impl Fn() + Send + 'static) -> std::io::Result<Self> {
        let (jobs, job_rx) = channel::<Job>();
        let (event_tx, events) = channel::<WorkerEvent>();
        let latest = Arc::new(AtomicU64::new(0));
        let latest_w = Arc::clone(&latest);
        std::thread::Builder::new()
            .name("gearscope solver".into())
            .spawn(move || {
                let send = |e: WorkerEvent| {
                    let ok = event_tx.send(e).is_ok();
                    wake();
                    ok
                };
                // Cache the geometry: rebuilding it is needed only when the parameters change.
                let mut cached: Option<Arc<SceneSource>> = None;
                while let Ok(mut job) = job_rx.recv() {
                    // Skip to the newest queued job.
                    while let Ok(newer) = job_rx.try_recv() {
                        job = newer;
                    }
                    let Job::Run(generation, req) = job;
                    if generation != latest_w.load(Ordering::Acquire) {
                        continue;
                    }
                    let stale = || generation != latest_w.load(Ordering::Acquire);
                    if !send(WorkerEvent::Busy {
                        generation,
                        what: "building the gear geometry".into(),
                    }) {
                        return;
                    }
                    let source = match cached.as_ref().filter(|s| s.params == req.params) {
                        Some(s) => Arc::clone(s),
                        None => match SceneSource::new(&req.params) {
                            Ok(s) => {
                                let s = Arc::new(s);
                                cached = Some(Arc::clone(&s));
                                s
                            }
                            Err(e) => {
                                send(WorkerEvent::Failed {
                                    generation,
                                    error: e.to_string(),
                                });
                                continue;
                            }
                        },
                    };
                    if stale() {
                        continue;
                    }
                    let result = compute_run(generation, &req, source, &stale);
                    if let Some(r) = result {
                        if !stale() && !send(WorkerEvent::Run(Box::new(r))) {
                            return;
                        }
                    }
                }
            })?;
        Ok(Self {
            jobs,
            events,
            latest,
            cancel_sweep: Arc::new(AtomicBool::new(false)),
        })
    }

    /// Submits a run; everything submitted before becomes stale. Returns its generation.
    pub fn submit(&self, req: RunRequest) -> u64 {
        let generation = self.latest.fetch_add(1, Ordering::AcqRel) + 1;
        // A send fails only when the thread has ended; the UI then shows no new results.
        let _ = self.jobs.send(Job::Run(generation, req));
        generation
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

fn compute_run(
    generation: u64,
    req: &RunRequest,
    source: Arc<SceneSource>,
    stale: &dyn Fn() -> bool,
) -> Option<RunResult> {
    match req.mode {
        RunMode::Kinematic => {
            let n = req.samples_per_cycle.max(8) * req.cycles.max(1);
            let step = source.mesh_cycle_angle() / req.samples_per_cycle.max(8) as f64;
            // Time from the speed: Γ_p = ω t.
            let omega = req.speed_rpm.max(1e-9) * std::f64::consts::TAU / 60.0;
            let start = -0.5 * source.mesh_cycle_angle();
            let mut frames = Vec::with_capacity(n);
            for k in 0..n {
                if k % 64 == 0 && stale() {
                    return None;
                }
                let g = start + step * k as f64;
                let mut f = source.kinematic_frame(g);
                f.time = (g - start) / omega;
                frames.push(f);
            }
            Some(RunResult {
                generation,
                request: *req,
                source,
                frames,
                description: "rigid kinematics (no loads): geometry and contact search".into(),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn the_result_that_arrives_last_answers_the_newest_request() {
        let worker = Worker::spawn(|| {}).expect("thread");
        let mut last = 0;
        for rpm in [500.0, 1000.0, 1500.0] {
            last = worker.submit(RunRequest {
                params: Params::default(),
                mode: RunMode::Kinematic,
                speed_rpm: rpm,
                stiff_bearings: false,
                samples_per_cycle: 16,
                cycles: 1,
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
        assert_eq!(r.frames.len(), 16);
        // Kinematic time stamps follow Γ_p = ω t at 1500 rpm (exact up to round-off).
        let omega = 1500.0 * std::f64::consts::TAU / 60.0;
        let (a, b) = (&r.frames[0], &r.frames[15]);
        let dt = (b.pinion_angle - a.pinion_angle) / omega;
        assert!(((b.time - a.time) - dt).abs() < 1e-12 * dt.abs().max(1.0));
    }
}
