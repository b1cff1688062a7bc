//! Speed sweeps of the steady-state peak-to-peak forces (paper Figs 8–15) and peak finding on them.
//!
//! The peak-to-peak bearing forces are those of [`super::steady_state`]: the force each bearing
//! exerts on its gear resolved along the normal and frictional directions of eqs 39–40 (in the
//! bearing frames: pinion x_b = +y_world, y_b = −x_world; gear x_b = −y_world, y_b = +x_world;
//! δ_n = δ_x cos α_0 − δ_y sin α_0, δ_f = δ_x sin α_0 + δ_y cos α_0).
//!
//! Each speed is a steady-state run of its own, settled by the full criterion of
//! [`super::steady_state`]; consecutive speeds in blocks of [`CONTINUATION_SPEEDS`] start each
//! from its predecessor's steady state ([`super::steady_state::continued_state`]), which needs
//! fewer settle cycles than a static start, and the blocks run in parallel on a rayon pool. A
//! progress callback is called after every finished speed and a cancel flag stops the sweep,
//! also inside the running speeds ([`super::steady_state::RunControl`]): the rows already
//! finished are returned (sorted by speed). The first speed that
//! fails stops the sweep with [`Error::AtSpeed`].

use super::steady_state::{
    steady_state_started, RunControl, RunSettings, StartFrom, StaticStart, SteadyState,
};
use crate::compliance::MeshForceModel;
use crate::{Error, Params, Result};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// One speed of a sweep: the steady-state peak-to-peak forces.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepRow {
    /// Requested pinion speed n_p [rpm].
    pub rpm: f64,
    /// Peak-to-peak pinion bearing force, normal direction [N] (Fig 8).
    pub pinion_normal_pp_n: f64,
    /// Peak-to-peak pinion bearing force, frictional direction [N] (Fig 10).
    pub pinion_frictional_pp_n: f64,
    /// Peak-to-peak gear bearing force, normal direction [N] (Fig 9).
    pub gear_normal_pp_n: f64,
    /// Peak-to-peak gear bearing force, frictional direction [N] (Fig 11).
    pub gear_frictional_pp_n: f64,
    /// Largest tooth normal force over the analysed window [N] (Fig 13).
    pub max_tooth_force_n: f64,
    /// Whether the steady-state criterion was met.
    pub converged: bool,
    /// Mesh cycles simulated.
    pub cycles: usize,
    /// Mean pinion speed over the analysed window [rpm] (within 0.1 % of `rpm`).
    pub mean_rpm: f64,
    /// Fraction of the analysed window without any loaded tooth contact (loss of contact).
    pub contact_loss_fraction: f64,
    /// Smallest back-flank clearance over the whole run [m]; negative when the backlash closed
    /// (back-flank contact: rattle through the whole backlash; its forces are included).
    pub min_back_flank_clearance_m: f64,
}

impl SweepRow {
    /// CSV header of [`SweepRow::csv_line`].
    pub const CSV_HEADER: &'static str = "rpm,pinion_normal_pp_n,pinion_frictional_pp_n,\
gear_normal_pp_n,gear_frictional_pp_n,max_tooth_force_n,converged,cycles,mean_rpm,\
contact_loss_fraction,min_back_flank_clearance_m";

    /// One CSV line (no newline), columns as [`SweepRow::CSV_HEADER`].
    pub fn csv_line(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{}",
            self.rpm,
            self.pinion_normal_pp_n,
            self.pinion_frictional_pp_n,
            self.gear_normal_pp_n,
            self.gear_frictional_pp_n,
            self.max_tooth_force_n,
            self.converged,
            self.cycles,
            self.mean_rpm,
            self.contact_loss_fraction,
            self.min_back_flank_clearance_m
        )
    }

    /// Whether the back flanks touched at this speed (see `min_back_flank_clearance_m`).
    pub fn back_flank_contact(&self) -> bool {
        self.min_back_flank_clearance_m < 0.0
    }

    /// The value of one curve.
    pub fn value(&self, curve: SweepCurve) -> f64 {
        match curve {
            SweepCurve::PinionNormal => self.pinion_normal_pp_n,
            SweepCurve::PinionFrictional => self.pinion_frictional_pp_n,
            SweepCurve::GearNormal => self.gear_normal_pp_n,
            SweepCurve::GearFrictional => self.gear_frictional_pp_n,
            SweepCurve::MaxToothForce => self.max_tooth_force_n,
        }
    }
}

/// The curves of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SweepCurve {
    PinionNormal,
    PinionFrictional,
    GearNormal,
    GearFrictional,
    MaxToothForce,
}

/// Progress report, sent after each finished speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepProgress {
    /// Speeds finished so far.
    pub done: usize,
    /// Speeds in the sweep.
    pub total: usize,
    /// The speed just finished [rpm].
    pub rpm: f64,
}

/// The speeds from, from + step, … up to `to` inclusive (to within 1e-9 step) [rpm].
pub fn speed_grid(from_rpm: f64, to_rpm: f64, step_rpm: f64) -> Result<Vec<f64>> {
    for (field, v) in [("from_rpm", from_rpm), ("to_rpm", to_rpm)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::out_of_range(field, v, "finite and > 0"));
        }
    }
    if !(step_rpm.is_finite() && step_rpm > 0.0) {
        return Err(Error::out_of_range("step_rpm", step_rpm, "finite and > 0"));
    }
    if to_rpm < from_rpm {
        return Err(Error::out_of_range(
            "to_rpm",
            to_rpm,
            format!(">= from_rpm = {from_rpm}"),
        ));
    }
    let n = ((to_rpm - from_rpm) / step_rpm + 1e-9).floor();
    if n > 1e6 {
        return Err(Error::out_of_range(
            "step_rpm",
            step_rpm,
            "at most 1e6 speeds in a sweep",
        ));
    }
    Ok((0..=n as usize)
        .map(|k| from_rpm + k as f64 * step_rpm)
        .collect())
}

/// Runs `solve` at every speed of `speeds` in parallel and returns the rows sorted by speed.
///
/// `threads` = 0 uses rayon's global pool, otherwise a pool of that many threads. `progress` is
/// called (from worker threads) after each finished speed. When `cancel` becomes true no new
/// speed is started and the rows finished so far are returned. The first error stops the sweep
/// and is returned wrapped in [`Error::AtSpeed`].
pub fn sweep_with<F>(
    speeds: &[f64],
    threads: usize,
    solve: F,
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<SweepRow>>
where
    F: Fn(f64) -> Result<SweepRow> + Sync,
{
    let mut rows: Vec<SweepRow> = sweep_map(speeds, threads, solve, progress, cancel)?
        .into_iter()
        .map(|(_, row)| row)
        .collect();
    rows.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    Ok(rows)
}

/// [`sweep_with`] for any per-speed result `T`: the pairs (speed, result) sorted by speed, with
/// the same threads, progress, cancel and error rules.
pub fn sweep_map<T, F>(
    speeds: &[f64],
    threads: usize,
    solve: F,
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<(f64, T)>>
where
    T: Send,
    F: Fn(f64) -> Result<T> + Sync,
{
    let solve = |_: usize, rpm: f64, _: Option<&()>| solve(rpm).map(|t| (t, ()));
    sweep_chains(speeds, 1, threads, solve, progress, cancel)
}

/// The engine of [`sweep_map`] and [`sweep_runs`]: the speeds cut into chains of `chain`
/// consecutive ones, the chains in parallel, each chain's speeds in order. `solve(index, rpm,
/// previous)` gets the speed's index in `speeds` and what it returned beside its result for
/// the speed before in the same chain (None for a chain's first speed). Threads, progress,
/// cancel and errors as [`sweep_with`] says; the pairs (speed, result) come back sorted by
/// speed.
fn sweep_chains<T, C, F>(
    speeds: &[f64],
    chain: usize,
    threads: usize,
    solve: F,
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<(f64, T)>>
where
    T: Send,
    F: Fn(usize, f64, Option<&C>) -> Result<(T, C)> + Sync,
{
    let chain = chain.max(1);
    let total = speeds.len();
    let done = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let first_error: Mutex<Option<Error>> = Mutex::new(None);
    let run_chain = |(c, speeds): (usize, &[f64])| -> Vec<(f64, T)> {
        let mut out = Vec::with_capacity(speeds.len());
        let mut previous: Option<C> = None;
        for (k, &rpm) in speeds.iter().enumerate() {
            if cancel.load(Ordering::Relaxed) || failed.load(Ordering::Relaxed) {
                break;
            }
            match solve(c * chain + k, rpm, previous.as_ref()) {
                Ok((result, carried)) => {
                    let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress(SweepProgress {
                        done: n,
                        total,
                        rpm,
                    });
                    out.push((rpm, result));
                    previous = Some(carried);
                }
                // A speed stopped by the sweep's own cancel flag is not a failure.
                Err(Error::Cancelled { .. }) if cancel.load(Ordering::Relaxed) => break,
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    if let Ok(mut slot) = first_error.lock() {
                        if slot.is_none() {
                            *slot = Some(Error::AtSpeed {
                                rpm,
                                source: Box::new(e),
                            });
                        }
                    }
                    break;
                }
            }
        }
        out
    };
    let work = || -> Vec<(f64, T)> {
        speeds
            .par_chunks(chain)
            .enumerate()
            .flat_map_iter(run_chain)
            .collect()
    };
    let mut rows = in_pool(threads, work)?;
    let error = match first_error.into_inner() {
        Ok(e) => e,
        Err(poisoned) => poisoned.into_inner(),
    };
    if let Some(e) = error {
        return Err(e);
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(rows)
}

/// Settings of a speed sweep.
#[derive(Debug, Clone)]
pub struct SweepSettings {
    /// First pinion speed [rpm]. Paper: 600.
    pub from_rpm: f64,
    /// Last pinion speed [rpm], inclusive. Paper: 7000.
    pub to_rpm: f64,
    /// Speed step [rpm]. Paper figures: 10 (641 speeds).
    pub step_rpm: f64,
    /// Rigid bearings (paper Fig 12); overrides `run.stiff_bearings`.
    pub stiff_bearings: bool,
    /// Worker threads; 0 = rayon's global pool (one per core).
    pub threads: usize,
    /// Settings of each steady-state run; its `rpm` is replaced by each speed of the sweep.
    /// Default: [`RunSettings::default`] with [`SWEEP_SETTLE_WINDOWS`].
    pub run: RunSettings,
}

/// The windows a sweep's speed must agree over beyond the first
/// ([`RunSettings::settle_windows`]): 5, where a single run's default is 3. The settle criterion
/// compares peak-to-peak values between windows, so a slowly decaying transient passes it once it
/// changes less than the tolerance over the span, and a longer span leaves less of it. Against a
/// strict reference sweep of fresh runs (tolerance 0.1 %, 21 windows) the paper sweep's values
/// lie within 0.5 % at all but 15 of its 3205 values (largest 1.6 %) with 5 windows and
/// continued starts, in 9 635 settle cycles; fresh starts with 3 windows missed 52 (largest
/// 4.8 %) in 15 830 cycles, continued starts with 3 windows 41 (largest 4.3 %) in 6 905.
pub const SWEEP_SETTLE_WINDOWS: usize = 5;

impl Default for SweepSettings {
    fn default() -> Self {
        Self {
            from_rpm: 600.0,
            to_rpm: 7000.0,
            step_rpm: 10.0,
            stiff_bearings: false,
            threads: 0,
            run: RunSettings {
                settle_windows: SWEEP_SETTLE_WINDOWS,
                ..RunSettings::default()
            },
        }
    }
}

impl SweepSettings {
    /// The speeds of the sweep [rpm] ([`speed_grid`]).
    pub fn speeds(&self) -> Result<Vec<f64>> {
        speed_grid(self.from_rpm, self.to_rpm, self.step_rpm)
    }

    /// The settings of the run at `rpm`: [`Self::run`] at that speed, with this sweep's bearings.
    pub fn run_at(&self, rpm: f64) -> RunSettings {
        RunSettings {
            rpm,
            stiff_bearings: self.stiff_bearings,
            ..self.run
        }
    }
}

impl SweepRow {
    /// The row of one steady-state run at `rpm`.
    pub fn from_steady_state(rpm: f64, s: &SteadyState) -> Self {
        let p = &s.peak_to_peak;
        Self {
            rpm,
            pinion_normal_pp_n: p.pinion_normal,
            pinion_frictional_pp_n: p.pinion_frictional,
            gear_normal_pp_n: p.gear_normal,
            gear_frictional_pp_n: p.gear_frictional,
            max_tooth_force_n: p.max_tooth_force,
            converged: s.converged,
            cycles: s.cycles,
            mean_rpm: super::modes::rad_s_to_rpm(s.mean_pinion_speed),
            contact_loss_fraction: s.contact_loss_fraction,
            min_back_flank_clearance_m: s.min_back_flank_clearance,
        }
    }
}

/// The steady-state peak-to-peak forces at every speed of `settings` (paper Figs 8–15), in
/// parallel; see [`sweep_with`] for progress, cancel and errors. μ is
/// `params.mesh.friction_coefficient`.
pub fn sweep(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &SweepSettings,
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<SweepRow>> {
    let rows = sweep_runs(model, params, settings, &|_, _| Ok(()), progress, cancel)?;
    Ok(rows.into_iter().map(|(row, ())| row).collect())
}

/// Consecutive speeds of a sweep run as one continuation: the speeds are cut into blocks of
/// this many, in order; a block's first speed starts from the static equilibrium, every other
/// one from the end of its predecessor's run ([`StartFrom::Continue`]), which starts it close
/// to its own steady state (each speed is still settled by the full criterion of
/// [`super::steady_state`]). The blocks are fixed by the speed list alone, so a sweep's rows do
/// not depend on the number of threads, and blocks are what the threads share out.
pub const CONTINUATION_SPEEDS: usize = 16;

/// Where the speed with index `index` in a sweep's speed list starts: from the static
/// equilibrium at the start of each block of [`CONTINUATION_SPEEDS`], else from its
/// predecessor's run (`previous`, which must be the run of speed `index − 1`).
pub fn sweep_start<'a>(index: usize, previous: Option<&'a SteadyState>) -> StartFrom<'a> {
    match previous {
        Some(p) if !index.is_multiple_of(CONTINUATION_SPEEDS) => StartFrom::Continue(p),
        _ => StartFrom::Static,
    }
}

/// The steady-state run of one speed of a sweep (the run a row is taken from), started as
/// [`sweep_start`] says.
pub fn sweep_speed(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &SweepSettings,
    rpm: f64,
    start: StartFrom<'_>,
    statics: &StaticStart,
    cancel: &AtomicBool,
) -> Result<SteadyState> {
    let control = RunControl {
        cancel,
        ..RunControl::none()
    };
    steady_state_started(
        model,
        params,
        &settings.run_at(rpm),
        &control,
        start,
        statics,
    )
}

/// The speed-independent part of every start of a sweep ([`StaticStart`]: the static
/// equilibrium at the start angle and the static excitation from there), solved once for all
/// its speeds ([`sweep_speed`]). A failure is that of the sweep's first speed, which is where a
/// speed-by-speed start would have met it; a set `cancel` stops it with [`Error::Cancelled`].
pub fn sweep_statics(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &SweepSettings,
    cancel: &AtomicBool,
) -> Result<StaticStart> {
    let run = settings.run_at(settings.from_rpm);
    run.validate()
        .and_then(|()| StaticStart::new(model, params, &run, cancel))
        .map_err(|e| match e {
            // Stopped by the caller, not failed at a speed.
            Error::Cancelled { .. } => e,
            e => Error::AtSpeed {
                rpm: settings.from_rpm,
                source: Box::new(e),
            },
        })
}

/// [`sweep`] with a hook: `per_run` sees each speed's steady-state run (the one its row is
/// taken from, no second run) and returns what it derives from it, kept beside the row. The
/// rows are those of [`sweep`] bit for bit (the same run per speed).
///
/// The blocks of [`CONTINUATION_SPEEDS`] speeds run in parallel, each block's speeds in order.
/// When `cancel` becomes true no new speed starts; the first error stops the sweep, wrapped in
/// [`Error::AtSpeed`]; `progress` is called after each finished speed.
pub fn sweep_runs<T: Send>(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &SweepSettings,
    per_run: &(dyn Fn(f64, &SteadyState) -> Result<T> + Sync),
    progress: &(dyn Fn(SweepProgress) + Sync),
    cancel: &AtomicBool,
) -> Result<Vec<(SweepRow, T)>> {
    let speeds = settings.speeds()?;
    let statics = match sweep_statics(model, params, settings, cancel) {
        // Cancelled before any speed started: a sweep without rows, as when no speed finished.
        Err(Error::Cancelled { .. }) if cancel.load(Ordering::Relaxed) => return Ok(Vec::new()),
        statics => statics?,
    };
    let solve = |index: usize, rpm: f64, previous: Option<&SteadyState>| {
        let start = sweep_start(index, previous);
        let run = sweep_speed(model, params, settings, rpm, start, &statics, cancel)?;
        let extra = per_run(rpm, &run)?;
        Ok(((SweepRow::from_steady_state(rpm, &run), extra), run))
    };
    let rows = sweep_chains(
        &speeds,
        CONTINUATION_SPEEDS,
        settings.threads,
        solve,
        progress,
        cancel,
    )?;
    Ok(rows.into_iter().map(|(_, pair)| pair).collect())
}

/// Runs `work` on rayon's global pool (`threads` = 0) or on a pool of `threads` threads.
fn in_pool<R: Send>(threads: usize, work: impl FnOnce() -> R + Send) -> Result<R> {
    if threads == 0 {
        return Ok(work());
    }
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::out_of_range("threads", threads, format!("a rayon pool: {e}")))?
        .install(work))
}

/// A local maximum of a sampled curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Index of the largest sample.
    pub index: usize,
    /// Speed of the peak [rpm], refined by the parabola through the sample and its neighbours.
    pub rpm: f64,
    /// Largest sampled value.
    pub value: f64,
    /// Topographic prominence: height above the higher of the two lowest points that separate it
    /// from a higher sample (or the ends of the curve).
    pub prominence: f64,
}

/// Local maxima of `y(x)` (x increasing) whose prominence is at least `min_prominence`, sorted by
/// x. A plateau counts once, at its first sample.
pub fn find_peaks(x: &[f64], y: &[f64], min_prominence: f64) -> Vec<Peak> {
    let n = x.len().min(y.len());
    let mut peaks = Vec::new();
    for i in 0..n {
        let left_lower = i == 0 || y[i] > y[i - 1];
        // Walk over a plateau to the first different sample on the right.
        let mut r = i + 1;
        while r < n && y[r] == y[i] {
            r += 1;
        }
        let right_lower = r == n || y[r] < y[i];
        if !(left_lower && right_lower && y[i].is_finite()) {
            continue;
        }
        // Prominence: the lowest value on each side before a higher sample.
        let mut left_min = y[i];
        for k in (0..i).rev() {
            if y[k] > y[i] {
                break;
            }
            left_min = left_min.min(y[k]);
        }
        let mut right_min = y[i];
        for &v in &y[r.min(n)..n] {
            if v > y[i] {
                break;
            }
            right_min = right_min.min(v);
        }
        let prominence = y[i] - left_min.max(right_min);
        if prominence < min_prominence {
            continue;
        }
        // Parabolic refinement where both neighbours exist and the step is even.
        let mut xp = x[i];
        if i > 0 && i + 1 < n && r == i + 1 {
            let (y0, y1, y2) = (y[i - 1], y[i], y[i + 1]);
            let den = y0 - 2.0 * y1 + y2;
            let h = 0.5 * (x[i + 1] - x[i - 1]);
            if den < 0.0 && ((x[i + 1] - x[i]) - (x[i] - x[i - 1])).abs() < 1e-9 * h {
                xp = x[i] + 0.5 * h * (y0 - y2) / den;
            }
        }
        peaks.push(Peak {
            index: i,
            rpm: xp,
            value: y[i],
            prominence,
        });
    }
    peaks
}

/// Peaks of one curve of a sweep with prominence ≥ `min_relative_prominence` × the curve's
/// median value.
pub fn curve_peaks(
    rows: &[SweepRow],
    curve: SweepCurve,
    min_relative_prominence: f64,
) -> Vec<Peak> {
    let x: Vec<f64> = rows.iter().map(|r| r.rpm).collect();
    let y: Vec<f64> = rows.iter().map(|r| r.value(curve)).collect();
    let mut sorted = y.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    find_peaks(&x, &y, min_relative_prominence * median.abs())
}

/// The peak closest to `target_rpm` within the relative tolerance `tolerance` (|Δn|/n), if any.
pub fn peak_near(peaks: &[Peak], target_rpm: f64, tolerance: f64) -> Option<Peak> {
    peaks
        .iter()
        .filter(|p| ((p.rpm - target_rpm) / target_rpm).abs() <= tolerance)
        .min_by(|a, b| {
            (a.rpm - target_rpm)
                .abs()
                .total_cmp(&(b.rpm - target_rpm).abs())
        })
        .copied()
}
