//! Speed sweeps: the parallel driver, peak finding, and (long, `#[ignore]`) the paper's sweep
//! checked against the eigen-analysis.
//!
//! The driver and the peak finder are checked on a synthetic "solver": the steady response of
//! damped oscillators whose resonances are known in closed form.

use gearscope::analysis::sweep::{
    curve_peaks, find_peaks, peak_near, speed_grid, sweep_with, SweepCurve, SweepRow,
};
use gearscope::Error;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Amplitude of a unit-force oscillator with natural speed `n0` [rpm] and damping ratio ζ, at `n`.
fn resonance(n: f64, n0: f64, zeta: f64) -> f64 {
    let r = n / n0;
    1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
}

fn synthetic_row(rpm: f64) -> SweepRow {
    SweepRow {
        rpm,
        pinion_normal_pp_n: resonance(rpm, 4526.0, 0.03) + resonance(rpm, 6245.0, 0.03),
        pinion_frictional_pp_n: resonance(rpm, 5459.0, 0.04),
        gear_normal_pp_n: 1.0,
        gear_frictional_pp_n: resonance(rpm, 6686.0, 0.04),
        max_tooth_force_n: 21000.0,
        converged: true,
        cycles: 10,
    }
}

#[test]
fn speed_grid_includes_both_ends_of_the_paper_sweep() {
    let g = speed_grid(600.0, 7000.0, 10.0).unwrap();
    assert_eq!(g.len(), 641);
    assert_eq!(g[0], 600.0);
    assert!((g[640] - 7000.0).abs() < 1e-9);
    assert!(speed_grid(600.0, 500.0, 10.0).is_err());
    assert!(speed_grid(600.0, 700.0, 0.0).is_err());
}

#[test]
fn sweep_returns_every_speed_in_order_and_reports_progress() {
    let speeds = speed_grid(600.0, 7000.0, 10.0).unwrap();
    let calls = AtomicUsize::new(0);
    let max_done = AtomicUsize::new(0);
    let progress = |p: gearscope::analysis::sweep::SweepProgress| {
        calls.fetch_add(1, Ordering::Relaxed);
        max_done.fetch_max(p.done, Ordering::Relaxed);
        assert_eq!(p.total, 641);
    };
    let cancel = AtomicBool::new(false);
    let rows = sweep_with(&speeds, 2, |n| Ok(synthetic_row(n)), &progress, &cancel).unwrap();
    assert_eq!(rows.len(), 641);
    assert!(rows.windows(2).all(|w| w[0].rpm < w[1].rpm));
    assert_eq!(calls.load(Ordering::Relaxed), 641);
    assert_eq!(max_done.load(Ordering::Relaxed), 641);
}

#[test]
fn a_cancelled_sweep_keeps_the_rows_already_finished() {
    let speeds = speed_grid(600.0, 7000.0, 10.0).unwrap();
    let cancel = AtomicBool::new(false);
    let started = AtomicUsize::new(0);
    let rows = sweep_with(
        &speeds,
        2,
        |n| {
            if started.fetch_add(1, Ordering::SeqCst) >= 20 {
                cancel.store(true, Ordering::SeqCst);
            }
            Ok(synthetic_row(n))
        },
        &|_| {},
        &cancel,
    )
    .unwrap();
    // 20 started before the flag, plus at most one in flight per thread when it was set.
    assert!(rows.len() >= 20 && rows.len() <= 23, "{} rows", rows.len());
    assert!(rows.windows(2).all(|w| w[0].rpm < w[1].rpm));
}

#[test]
fn the_first_failing_speed_stops_the_sweep_with_its_speed() {
    let speeds = speed_grid(600.0, 2000.0, 10.0).unwrap();
    let cancel = AtomicBool::new(false);
    let err = sweep_with(
        &speeds,
        2,
        |n| {
            if n == 1000.0 {
                Err(Error::NoConvergence {
                    what: "test",
                    iterations: 1,
                    residual: 1.0,
                })
            } else {
                Ok(synthetic_row(n))
            }
        },
        &|_| {},
        &cancel,
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::AtSpeed { rpm, .. } if rpm == 1000.0),
        "{err}"
    );
}

#[test]
fn peaks_of_damped_resonances_are_found_at_their_natural_speeds() {
    // The amplitude peak of a damped oscillator lies at n0 √(1 − 2ζ²): for ζ = 0.03, 0.09 % below
    // n0; the 10 rpm grid plus parabolic refinement locates it to well under 0.1 %.
    let speeds = speed_grid(600.0, 7000.0, 10.0).unwrap();
    let rows: Vec<SweepRow> = speeds.iter().map(|&n| synthetic_row(n)).collect();
    let peaks = curve_peaks(&rows, SweepCurve::PinionNormal, 0.5);
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    for n0 in [4526.0, 6245.0] {
        let expected = n0 * (1.0f64 - 2.0 * 0.03 * 0.03).sqrt();
        let p = peak_near(&peaks, n0, 0.03).expect("peak");
        assert!(
            ((p.rpm - expected) / expected).abs() < 1e-3,
            "{} vs {expected}",
            p.rpm
        );
    }
    assert!(curve_peaks(&rows, SweepCurve::GearNormal, 0.5).is_empty());
    assert!(peak_near(&peaks, 3000.0, 0.03).is_none());
}

#[test]
fn prominence_separates_a_real_peak_from_ripple() {
    // A peak of height 10 on a base of 1, with ±0.01 ripple: only the peak has prominence > 0.1.
    let x: Vec<f64> = (0..200).map(f64::from).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|&t| 1.0 + 0.01 * (t * 1.7).sin() + 9.0 * (-(t - 120.0).powi(2) / 20.0).exp())
        .collect();
    let peaks = find_peaks(&x, &y, 0.1);
    assert_eq!(peaks.len(), 1, "{peaks:?}");
    assert!((peaks[0].rpm - 120.0).abs() < 0.5);
    assert!((peaks[0].prominence - 9.0).abs() < 0.05);
    assert!(find_peaks(&x, &y, 0.0).len() > 10);
}

#[test]
fn csv_line_has_one_field_per_header_column() {
    let row = synthetic_row(1000.0);
    assert_eq!(
        row.csv_line().split(',').count(),
        SweepRow::CSV_HEADER.split(',').count()
    );
    assert!(SweepRow::CSV_HEADER.starts_with(
        "rpm,pinion_normal_pp_n,pinion_frictional_pp_n,gear_normal_pp_n,gear_frictional_pp_n,max_tooth_force_n,converged,cycles"
    ));
}
