//! The run's stages, its cancel flag and progress callback (issue 10, "Runs").
//!
//! - Stage branches: a converged run, a capped one, one without output windows and one with a
//!   plain start each end as their settings say (grid, settle, record). Until issue 13 changed
//!   the stepping (steps that stop at the force switches), the staged run was also held to the
//!   numbers of the single function it replaced (commit 02e43bc) to 1e-10; the static mesh,
//!   whose method did not change, still is.
//! - Cancel: a flag set at a known step stops the run at the next check, CANCEL_CHECK_STEPS
//!   steps later, with `Error::Cancelled`; progress reports come at every check and a run with
//!   a control returns exactly what the plain run returns.
//! - A cancelled sweep stops inside the speed it is running.

use gearscope::analysis::static_mesh::{static_mesh, StaticSettings};
use gearscope::analysis::steady_state::{
    steady_state, steady_state_with, RunControl, RunProgress, RunSettings, RunStage, StaticStart,
    CANCEL_CHECK_STEPS,
};
use gearscope::analysis::sweep::{sweep, SweepSettings};
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::{Error, Params};
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

mod common;

/// Single-pair stiffness of the stand-in mesh [N/m] (as in tests/dynamics.rs).
const K: f64 = 2.0e8;

/// Runs covering every branch of the stages: converged default run, a capped run that does not
/// converge (stiff bearings, output thinned), no output window (the last settle window is the
/// result) with two-cycle windows, and a start without the mean-torque twist or forced orbit.
fn cases() -> Vec<(&'static str, RunSettings)> {
    let d = RunSettings::default();
    vec![
        ("default_2000", RunSettings { rpm: 2000.0, ..d }),
        (
            "stiff_1000_capped",
            RunSettings {
                rpm: 1000.0,
                stiff_bearings: true,
                max_cycles: 5,
                output_every: 3,
                output_cycles: 1,
                ..d
            },
        ),
        (
            "no_output_windows2",
            RunSettings {
                rpm: 3000.0,
                output_cycles: 0,
                max_cycles: 8,
                window_cycles: 2,
                ..d
            },
        ),
        (
            "plain_start_5000",
            RunSettings {
                rpm: 5000.0,
                start_on_forced_orbit: false,
                mean_torque_positions: 0,
                start_pinion_angle: Some(0.01),
                max_cycles: 40,
                ..d
            },
        ),
    ]
}

#[test]
fn every_stage_branch_ends_as_its_settings_say() {
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    for (name, settings) in cases() {
        let r = steady_state(&model, &params, &settings).unwrap();
        let steps = r.steps_per_mesh_cycle;
        let period = TAU / (settings.rpm * TAU / 60.0 * f64::from(params.pinion.teeth));
        // The grid: at least the asked steps per cycle, Δt within the largest step, whole cycles.
        assert!(steps >= settings.steps_per_mesh_cycle, "{name}: {steps}");
        assert!(
            r.time_step <= settings.max_time_step * (1.0 + 1e-12),
            "{name}"
        );
        assert!(
            (r.time_step * steps as f64 - period).abs() < 1e-12 * period,
            "{name}"
        );
        // Settle: converged exactly when the last span agreed within the tolerance, else capped.
        assert_eq!(r.converged, r.last_change < settings.tolerance, "{name}");
        assert!(r.cycles <= settings.max_cycles, "{name}: {}", r.cycles);
        assert_eq!(r.cycles % settings.window_cycles, 0, "{name}: {}", r.cycles);
        if !r.converged {
            assert_eq!(r.cycles, settings.max_cycles, "{name}");
        }
        // The default run settles; the capped one stops at its cap.
        match name {
            "default_2000" => assert!(r.converged),
            "stiff_1000_capped" => assert!(!r.converged),
            _ => {}
        }
        // Record: every output_every-th step of output_cycles cycles, on the grid after settle.
        let kept = (settings.output_cycles * steps).div_ceil(settings.output_every);
        assert_eq!(r.history.samples.len(), kept, "{name}");
        for (k, h) in r.history.samples.iter().enumerate() {
            let step = r.cycles * steps + k * settings.output_every;
            assert!(
                (h.time - step as f64 * r.time_step).abs() < 1e-9 * r.time_step,
                "{name}"
            );
        }
        let pp = &r.peak_to_peak;
        for v in [pp.pinion_normal, pp.gear_normal, pp.max_tooth_force] {
            assert!(v.is_finite() && v > 0.0, "{name}: {pp:?}");
        }
        // The pinion turns at the input's constant speed but for the shaft twist's change over
        // the output window: under 1e-4 of it once settled; the plain start's shaft is still
        // winding up after its 40 cycles (0.12 %).
        let rpm = r.mean_pinion_speed * 60.0 / TAU;
        let allowed = if r.converged { 1e-4 } else { 2e-3 };
        assert!((rpm / settings.rpm - 1.0).abs() < allowed, "{name}: {rpm}");
    }
}

/// Asserts `got` equals `reference` to 1e-10 relative (and says whether bit-for-bit), except
/// the entries of `absolute` (index, bound), which are round-off-sized themselves or a
/// difference of nearly equal values, and are held to |Δ| ≤ bound instead.
fn assert_close(name: &str, got: &[f64], reference: &[f64], absolute: &[(usize, f64)]) {
    assert_eq!(got.len(), reference.len());
    let bitwise = got
        .iter()
        .zip(reference)
        .all(|(a, b)| a.to_bits() == b.to_bits());
    eprintln!("{name}: bit-for-bit equal: {bitwise}");
    for (i, (a, b)) in got.iter().zip(reference).enumerate() {
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        let bound = absolute
            .iter()
            .find(|(k, _)| *k == i)
            .map_or(1e-10 * scale, |(_, bound)| *bound);
        assert!(
            (a - b).abs() <= bound,
            "{name}[{i}]: {a:e} now, {b:e} before the refactor"
        );
    }
}

/// Printed by `static_mesh` before the refactor (31 positions, linear stand-in mesh; elastic,
/// then stiff bearings): Σ M_p, Σ Newton iterations, Σ transmission error, Σ mesh stiffness,
/// Σ pinion normal bearing force, largest residual.
const STATIC_REFERENCE: [[f64; 6]; 2] = [
    [
        31344.13584679625,
        38.0,
        0.007765182430511264,
        10149764945.28034,
        664775.4921880173,
        4.891272710280718e-11,
    ],
    [
        31350.28045804369,
        38.0,
        0.0022067202615863564,
        10223520123.461584,
        665010.2360200458,
        9.751613561093108e-11,
    ],
];

#[test]
fn the_static_mesh_reproduces_the_numbers_of_the_code_before_the_refactor() {
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    for (stiff, reference) in [false, true].into_iter().zip(STATIC_REFERENCE) {
        let settings = StaticSettings {
            positions: 31,
            stiff_bearings: stiff,
            ..StaticSettings::default()
        };
        let rows = static_mesh(&model, &params, &settings).unwrap();
        let got = [
            rows.iter().map(|r| r.pinion_torque).sum::<f64>(),
            rows.iter().map(|r| r.iterations as f64).sum::<f64>(),
            rows.iter().map(|r| r.transmission_error).sum::<f64>(),
            rows.iter().map(|r| r.mesh_stiffness).sum::<f64>(),
            rows.iter()
                .map(|r| r.bearing_forces.pinion.normal)
                .sum::<f64>(),
            rows.iter().map(|r| r.residual).fold(0.0, f64::max),
        ];
        // The largest residual (index 5, ≈ 5e-11) is round-off of the solve itself, which a
        // change of rounding in the contact search moves (4.9e-11 → 6.1e-11 with the search's
        // tangent directions formed without trigonometry): it must stay below the solve's
        // tolerance, 1e-10, as both do.
        // The Newton iterations (index 1) are held to ±2 of 38: where a position's first step
        // leaves a residual of round-off size near the tolerance, round-off decides whether it
        // takes one more (position 1 of the stiff-bearing case took one, to 2.8e-11, before the
        // tip contact's roll length came from its tangent point's turn, and takes two, to
        // 3.1e-14, since); every number the solve gives is still held to 1e-10.
        let tolerance = StaticSettings::default().tolerance;
        assert!(got[5] < tolerance, "largest residual {:e}", got[5]);
        assert_close("static_mesh", &got, &reference, &[(1, 2.0), (5, tolerance)]);
    }
}

/// A short run: 2000 rpm, at most 6 settle cycles (≈ 300 steps each) and 1 output cycle.
fn short_run() -> RunSettings {
    RunSettings {
        rpm: 2000.0,
        max_cycles: 6,
        output_cycles: 1,
        ..RunSettings::default()
    }
}

#[test]
fn a_cancel_set_at_a_check_stops_the_run_at_the_next_check() {
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    let cancel = AtomicBool::new(false);
    let set_at = AtomicU64::new(u64::MAX);
    let progress = |p: RunProgress| {
        if p.steps >= 200 && set_at.load(Ordering::SeqCst) == u64::MAX {
            set_at.store(p.steps, Ordering::SeqCst);
            cancel.store(true, Ordering::SeqCst);
        }
    };
    let control = RunControl {
        cancel: &cancel,
        progress: &progress,
    };
    let err = steady_state_with(&model, &params, &short_run(), &control).unwrap_err();
    let set_at = set_at.load(Ordering::SeqCst);
    // The first check at or after step 200 is 256 = 4·64; the flag is seen at the next one.
    assert_eq!(set_at, 4 * CANCEL_CHECK_STEPS);
    match err {
        Error::Cancelled { steps } => assert_eq!(steps, set_at + CANCEL_CHECK_STEPS),
        e => panic!("expected Error::Cancelled, got {e}"),
    }
}

#[test]
fn progress_comes_at_every_check_through_both_stages_and_leaves_the_result_unchanged() {
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    let settings = short_run();
    let reports: Mutex<Vec<RunProgress>> = Mutex::new(Vec::new());
    let progress = |p: RunProgress| reports.lock().unwrap().push(p);
    let cancel = AtomicBool::new(false);
    let control = RunControl {
        cancel: &cancel,
        progress: &progress,
    };
    let with = steady_state_with(&model, &params, &settings, &control).unwrap();
    let plain = steady_state(&model, &params, &settings).unwrap();
    assert_eq!(with, plain, "the control changed the run");
    let reports = reports.into_inner().unwrap();
    let steps = (with.cycles + settings.output_cycles) as u64 * with.steps_per_mesh_cycle as u64;
    // One report at every multiple of CANCEL_CHECK_STEPS below the run's step count.
    let expected: Vec<u64> = (0..steps).step_by(CANCEL_CHECK_STEPS as usize).collect();
    let got: Vec<u64> = reports.iter().map(|p| p.steps).collect();
    assert_eq!(got, expected);
    let settle_steps = with.cycles as u64 * with.steps_per_mesh_cycle as u64;
    for p in &reports {
        let stage = if p.steps < settle_steps {
            RunStage::Settle
        } else {
            RunStage::Record
        };
        assert_eq!(p.stage, stage, "at step {}", p.steps);
        assert_eq!(p.cycles, p.steps / with.steps_per_mesh_cycle as u64);
        assert!(p.steps < p.max_steps);
    }
}

#[test]
fn a_cancelled_sweep_stops_inside_the_speed_it_is_running() {
    // One speed whose run cannot settle (tolerance 1e-300) and so steps through 5000 mesh
    // cycles (≈ 1.5 million steps, tens of seconds in a debug build); the cancel comes 100 ms
    // after the start. Before the cancel reached into the run the running speed finished and
    // came back as a row; now the sweep returns without it.
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    let settings = SweepSettings {
        from_rpm: 2000.0,
        to_rpm: 2000.0,
        step_rpm: 10.0,
        threads: 1,
        run: RunSettings {
            tolerance: 1e-300,
            max_cycles: 5000,
            ..RunSettings::default()
        },
        ..SweepSettings::default()
    };
    let cancel = AtomicBool::new(false);
    let start = Instant::now();
    let rows = std::thread::scope(|s| {
        s.spawn(|| {
            std::thread::sleep(Duration::from_millis(100));
            cancel.store(true, Ordering::SeqCst);
        });
        sweep(&model, &params, &settings, &|_| {}, &cancel)
    })
    .unwrap();
    eprintln!("the cancelled sweep returned after {:?}", start.elapsed());
    assert!(rows.is_empty(), "the running speed finished: {rows:?}");
}

#[test]
#[ignore = "long: builds the finite-element model; run in release"]
fn with_the_fe_model_at_2000_rpm_a_cancel_is_seen_within_one_check() {
    // The explorer's case: a 2000 rpm run with the method's own mesh model, cancelled while it
    // steps. Prints the time from the cancel to the run's return (the worker starts the new run
    // right after it), which the issue wants ≤ 100 ms; asserts only the step bound.
    let params = Params::default();
    let model = common::fe_model(&params);
    let cancel = AtomicBool::new(false);
    let steps = AtomicU64::new(0);
    let progress = |p: RunProgress| steps.store(p.steps, Ordering::SeqCst);
    let control = RunControl {
        cancel: &cancel,
        progress: &progress,
    };
    // A criterion no run meets, so that the run still steps when the cancel comes however
    // late this thread is woken (a default run at 2000 rpm ends in 1700 steps, a few ms).
    let settings = RunSettings {
        rpm: 2000.0,
        tolerance: 1e-15,
        max_cycles: 5000,
        ..RunSettings::default()
    };
    std::thread::scope(|s| {
        let run = s.spawn(|| steady_state_with(&model, &params, &settings, &control));
        let waiting = Instant::now();
        while steps.load(Ordering::SeqCst) < 4 * CANCEL_CHECK_STEPS {
            assert!(waiting.elapsed() < Duration::from_secs(600), "no progress");
            std::thread::sleep(Duration::from_millis(1));
        }
        let cancelled_at = Instant::now();
        cancel.store(true, Ordering::SeqCst);
        let at_request = steps.load(Ordering::SeqCst);
        let result = run.join().unwrap();
        let latency = cancelled_at.elapsed();
        match result {
            Err(Error::Cancelled { steps }) => {
                assert!(
                    steps <= at_request + 2 * CANCEL_CHECK_STEPS,
                    "{steps} vs {at_request}"
                );
                eprintln!(
                    "FE model, 2000 rpm: cancel at step ≥ {at_request}, stopped at {steps}, \
                     returned {:.1} ms after the cancel",
                    latency.as_secs_f64() * 1e3
                );
            }
            other => panic!(
                "expected Error::Cancelled, got {:?}",
                other.map(|r| r.cycles)
            ),
        }
    });
}

#[test]
fn a_cancel_stops_the_static_start_between_its_solutions() {
    // The start of a run solves the static mesh at 16 positions per mesh cycle over the whole
    // period of the per-tooth errors (3200 solutions, about 0.2 s, for the longest period
    // allowed): a cancel set before it is seen there, before the first of them, not only at the
    // first time step. Without the check the start returns its solutions.
    let params = Params::default();
    let model = LinearMesh::new(&params, K).unwrap();
    let settings = RunSettings::default();
    let cancel = AtomicBool::new(false);
    assert!(StaticStart::new(&model, &params, &settings, &cancel).is_ok());
    cancel.store(true, Ordering::SeqCst);
    match StaticStart::new(&model, &params, &settings, &cancel) {
        Err(Error::Cancelled { steps: 0 }) => {}
        other => panic!("expected Error::Cancelled, got {:?}", other.map(|_| ())),
    }
    // A sweep cancelled there is not a failure: it ends without rows, as one cancelled at a
    // speed does.
    let sweep_settings = SweepSettings {
        from_rpm: 1000.0,
        to_rpm: 1100.0,
        ..SweepSettings::default()
    };
    let rows = sweep(&model, &params, &sweep_settings, &|_| {}, &cancel).unwrap();
    assert!(rows.is_empty());
}
