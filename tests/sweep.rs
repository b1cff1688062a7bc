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
        mean_rpm: rpm,
        contact_loss_fraction: 0.0,
        min_back_flank_clearance_m: 3.6e-4,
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

#[test]
fn sweep_rows_equal_the_runs_of_their_continuation_blocks_for_any_number_of_threads() {
    // The library sweep runs blocks of CONTINUATION_SPEEDS consecutive speeds, each speed after
    // a block's first started from its predecessor's run: each row must carry exactly the
    // peak-to-peak values of that chain of runs done one by one (runs are deterministic), on 1
    // and on 2 threads alike, and the mean speed must hold the 0.1 % of the issue (the sweep
    // solves the static part of every start once, the runs here each their own). 17 speeds:
    // a whole block and the first speed of the next, which starts from the static equilibrium.
    // Linear stand-in mesh: fast in the dev profile.
    use gearscope::analysis::steady_state::{
        steady_state_from, RunControl, RunSettings, StartFrom,
    };
    use gearscope::analysis::sweep::{sweep, SweepSettings, CONTINUATION_SPEEDS};
    use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
    let params = gearscope::Params::default();
    let model = InvoluteLinearMesh::new(&params, 1.9e8, ContactLimits::SharpTips);
    assert_eq!(
        CONTINUATION_SPEEDS, 16,
        "the speed grid below spans one block and one speed"
    );
    let settings = SweepSettings {
        from_rpm: 3000.0,
        to_rpm: 4600.0,
        step_rpm: 100.0,
        threads: 2,
        ..SweepSettings::default()
    };
    let rows = sweep(&model, &params, &settings, &|_| {}, &AtomicBool::new(false)).unwrap();
    let one_thread = SweepSettings {
        threads: 1,
        ..settings.clone()
    };
    let rows_1 = sweep(
        &model,
        &params,
        &one_thread,
        &|_| {},
        &AtomicBool::new(false),
    )
    .unwrap();
    assert_eq!(rows, rows_1, "rows on 2 threads and on 1");
    assert_eq!(rows.len(), 17);
    let mut previous = None;
    let mut continued_cycles = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let run = RunSettings {
            rpm: row.rpm,
            ..settings.run
        };
        let start = match &previous {
            Some(p) if i % CONTINUATION_SPEEDS != 0 => StartFrom::Continue(p),
            _ => StartFrom::Static,
        };
        let continued = matches!(start, StartFrom::Continue(_));
        let s = steady_state_from(&model, &params, &run, &RunControl::none(), start).unwrap();
        let p = s.peak_to_peak;
        assert_eq!(row.pinion_normal_pp_n, p.pinion_normal);
        assert_eq!(row.pinion_frictional_pp_n, p.pinion_frictional);
        assert_eq!(row.gear_normal_pp_n, p.gear_normal);
        assert_eq!(row.gear_frictional_pp_n, p.gear_frictional);
        assert_eq!(row.max_tooth_force_n, p.max_tooth_force);
        assert_eq!((row.converged, row.cycles), (s.converged, s.cycles));
        assert!(((row.mean_rpm - row.rpm) / row.rpm).abs() < 1e-3, "{row:?}");
        if continued {
            continued_cycles.push(s.cycles);
        }
        previous = Some(s);
    }
    assert_eq!(
        continued_cycles.len(),
        15,
        "speeds 2–16 of the block continue"
    );
}

// ---------------------------------------------------------------------------------------------
// The paper's sweeps (long: release in CI). Peaks where the eigen-analysis puts them (§4).
// ---------------------------------------------------------------------------------------------

mod paper {
    use gearscope::analysis::modes::{modes, rad_s_to_rpm, Modes};
    use gearscope::analysis::sweep::{
        curve_peaks, peak_near, sweep, SweepCurve, SweepRow, SweepSettings,
    };
    use gearscope::compliance::stiffness::{mesh_cycle, stiffness_summary};
    use gearscope::compliance::{ComplianceSettings, FeMesh, MeshForceModel};
    use gearscope::Params;
    use std::sync::atomic::AtomicBool;

    /// The sweep tolerance in speed the issue sets: 3 %.
    const SPEED_TOLERANCE: f64 = 0.03;
    /// A peak counts when its prominence is at least this fraction of the curve's median: above
    /// the step-to-step ripple of the steady-state values (95th percentile of the relative
    /// second difference ≈ 3 % on the 10 rpm grid), well below a resonance with ζ ≈ 0.03
    /// (amplification ~1/(2ζ) ≈ 16).
    const MIN_PROMINENCE: f64 = 0.1;

    /// Positions over one mesh cycle for the mean mesh stiffness (as `gearscope stiffness`).
    const MEAN_STIFFNESS_POSITIONS: usize = 48;

    /// The finite-element mesh model and its mean mesh stiffness [N/m] (the c of eqs 41–43):
    /// Σ F_i / δ under M_brake, averaged over one mesh cycle.
    fn model(params: &Params) -> (Box<dyn MeshForceModel>, f64) {
        let fe = FeMesh::new(params, &ComplianceSettings::default()).unwrap();
        let points = mesh_cycle(&fe, params.drive.brake_torque, MEAN_STIFFNESS_POSITIONS).unwrap();
        let (_, mean, _) = stiffness_summary(&points);
        (Box::new(fe), mean)
    }

    fn run(params: &Params, stiff: bool, step: f64) -> (Vec<SweepRow>, Modes) {
        let (m, c) = model(params);
        let settings = SweepSettings {
            step_rpm: step,
            stiff_bearings: stiff,
            ..SweepSettings::default()
        };
        let rows = sweep(
            m.as_ref(),
            params,
            &settings,
            &|_| {},
            &AtomicBool::new(false),
        )
        .unwrap();
        (rows, modes(params, c).unwrap())
    }

    /// The tooth force rides on its static value M_brake/g_g ≈ 21 kN, so its dynamic peaks are
    /// a smaller fraction of its median: 5 % (≈ 1.5 kN; its step-to-step ripple is < 1 %).
    const MIN_PROMINENCE_TOOTH_FORCE: f64 = 0.05;

    fn check(rows: &[SweepRow], curve: SweepCurve, name: &str, target_rpm: f64) -> bool {
        let threshold = match curve {
            SweepCurve::MaxToothForce => MIN_PROMINENCE_TOOTH_FORCE,
            _ => MIN_PROMINENCE,
        };
        let peaks = curve_peaks(rows, curve, threshold);
        match peak_near(&peaks, target_rpm, SPEED_TOLERANCE) {
            Some(p) => {
                eprintln!(
                    "{curve:?} {name}: peak at {:.0} rpm ({:+.1} %), {:.0} N",
                    p.rpm,
                    100.0 * (p.rpm - target_rpm) / target_rpm,
                    p.value
                );
                true
            }
            None => {
                eprintln!(
                    "{curve:?} {name}: no peak within 3 % of {target_rpm:.0} rpm; peaks: {:?}",
                    peaks.iter().map(|p| p.rpm.round()).collect::<Vec<_>>()
                );
                false
            }
        }
    }

    /// A sweep's continued start ([`gearscope::analysis::steady_state::continued_state`]) near
    /// the critical speed of the pair turning against both shafts (≈ 2001 rad/s, ζ ≈ 5e-3, at
    /// n = 956 rpm): 970 rpm continued from 960 rpm, under the sweep's criterion, against a
    /// fresh run to a stricter one (0.2 %, 21 windows, stretched to 32 by the beat there). At
    /// 0.1 % the fresh run does not settle in 3000 cycles: its windows keep swinging by 0.13 %
    /// (0.38 % at 950 rpm). Carrying the previous speed's low-mode response over instead would
    /// beat against the new forcing (30 rad/s, 0.1 s per e-fold) slowly enough to pass a 5-window
    /// criterion 25 % off (2057 N against 1645 N for the pinion's normal peak-to-peak, found
    /// while writing this). Tolerance 1 %: what the sweep's criterion leaves against strict
    /// references anywhere in the paper sweep is up to 0.52 % (measured over all 641 speeds).
    #[test]
    #[ignore = "long: run in release by .ci/run"]
    fn a_speed_continued_from_its_neighbour_near_a_critical_speed_settles_where_a_strict_fresh_run_does(
    ) {
        use gearscope::analysis::steady_state::{
            steady_state, steady_state_from, RunControl, RunSettings, StartFrom,
        };
        let params = Params::default();
        let fe = FeMesh::new(&params, &ComplianceSettings::default()).unwrap();
        let default = gearscope::analysis::sweep::SweepSettings::default().run;
        let previous = steady_state(
            &fe,
            &params,
            &RunSettings {
                rpm: 960.0,
                ..default
            },
        )
        .unwrap();
        let at = RunSettings {
            rpm: 970.0,
            ..default
        };
        let continued = steady_state_from(
            &fe,
            &params,
            &at,
            &RunControl::none(),
            StartFrom::Continue(&previous),
        )
        .unwrap();
        let strict = RunSettings {
            tolerance: 2e-3,
            settle_windows: 20,
            max_cycles: 3000,
            ..at
        };
        let reference = steady_state(&fe, &params, &strict).unwrap();
        assert!(
            continued.converged && reference.converged,
            "continued {} after {} cycles, reference {} after {}",
            continued.converged,
            continued.cycles,
            reference.converged,
            reference.cycles
        );
        let floor = 0.01 * params.drive.brake_torque.abs()
            / gearscope::geometry::GearPair::new(&params).gear.base_radius;
        let change = continued
            .peak_to_peak
            .relative_change(&reference.peak_to_peak, floor);
        eprintln!(
            "970 rpm continued from 960: {:?} in {} cycles; strict fresh run {:?} in {} cycles; \
             largest difference {:.3} %",
            continued.peak_to_peak,
            continued.cycles,
            reference.peak_to_peak,
            reference.cycles,
            100.0 * change
        );
        assert!(change < 1e-2, "{:.3} %", 100.0 * change);
    }

    #[test]
    #[ignore = "long: run in release by .ci/run"]
    fn elastic_bearing_sweep_peaks_at_the_critical_speeds_of_the_eigen_analysis() {
        let params = Params::default();
        let (rows, m) = run(&params, false, 10.0);
        assert_eq!(rows.len(), 641);
        let n = |w: f64| rad_s_to_rpm(w);
        let mut ok = true;
        // Normal direction (Figs 8–9): ω_n,1 and ω_n,2 are inside 600–7000 rpm. (On the pinion
        // ω_n,2 is a low hump: its share of modes 1 and 2 has opposite signs, so their
        // responses partly cancel there.)
        ok &= check(&rows, SweepCurve::PinionNormal, "ω_n,1", n(m.normal[0]));
        ok &= check(&rows, SweepCurve::PinionNormal, "ω_n,2", n(m.normal[1]));
        ok &= check(&rows, SweepCurve::GearNormal, "ω_n,1", n(m.normal[0]));
        ok &= check(&rows, SweepCurve::GearNormal, "ω_n,2", n(m.normal[1]));
        // Parametric excitation (§4): peaks also at integer fractions of the normal modes. On
        // the pinion normal curve asserted at ω_n,1/2, ω_n,1/4 and ω_n,2/2, each > 3 % clear of
        // every other critical speed and fraction up to 1/5 in the list of `gearscope modes`
        // except ω_g,f/3 (2.1 % from ω_n,1/2; the frictional mode shows little on the normal
        // curve). ω_n,1/3 is printed only: it lies 3 % from ω_n,2/4, so a peak there cannot
        // be told apart.
        for (mode, k) in [(0, 2), (0, 4), (1, 2)] {
            ok &= check(
                &rows,
                SweepCurve::PinionNormal,
                &format!("ω_n,{}/{k}", mode + 1),
                n(m.normal[mode]) / f64::from(k),
            );
        }
        let _ = check(
            &rows,
            SweepCurve::PinionNormal,
            "ω_n,1/3 (not asserted)",
            n(m.normal[0]) / 3.0,
        );
        // ω_n,3 (≈ 17 000–19 000 rpm depending on the FE mean stiffness) is the mode of
        // dominating tooth deformation (§4, Fig 13): the tooth force peaks at fractions of it
        // (the pinion bearing, which hardly moves in that mode, shows no separate peaks there).
        // Asserted at 1/5 (≈ 3 450 rpm) and 1/8 (≈ 2 160 rpm), each > 5 % clear of the other
        // critical speeds and their fractions up to 1/4. Printed only: 1/3 (≈ 5 750 rpm) lies
        // 8 % below ω_n,2 and merges with it into one hump (at ≈ 5 990 rpm, +4 %); 1/4 lies
        // 5 % below ω_n,1, whose peak it cannot be told from; 1/6 and 1/7 show no peak.
        for k in [5, 8] {
            ok &= check(
                &rows,
                SweepCurve::MaxToothForce,
                &format!("ω_n,3/{k}"),
                n(m.normal[2]) / f64::from(k),
            );
        }
        for k in [3, 4, 6, 7] {
            let _ = check(
                &rows,
                SweepCurve::MaxToothForce,
                &format!("ω_n,3/{k} (not asserted)"),
                n(m.normal[2]) / f64::from(k),
            );
        }
        // Frictional direction (Figs 10–11): ω_p,f on the pinion, ω_g,f on the gear, and the
        // fractions 1/2…1/4 of each (excited by the harmonics of the friction force, eq 44).
        for i in 1..=4 {
            let k = f64::from(i);
            ok &= check(
                &rows,
                SweepCurve::PinionFrictional,
                &format!("ω_p,f/{i}"),
                n(m.pinion_frictional) / k,
            );
            ok &= check(
                &rows,
                SweepCurve::GearFrictional,
                &format!("ω_g,f/{i}"),
                n(m.gear_frictional) / k,
            );
        }
        assert!(ok, "some peaks are missing (see stderr)");
        let unconverged = rows.iter().filter(|r| !r.converged).count();
        assert!(unconverged == 0, "{unconverged} speeds did not converge");
    }

    fn max_over_median(rows: &[SweepRow], curve: SweepCurve) -> (f64, f64) {
        let mut y: Vec<f64> = rows.iter().map(|r| r.value(curve)).collect();
        y.sort_by(f64::total_cmp);
        (y[y.len() - 1], y[y.len() / 2])
    }

    #[test]
    #[ignore = "long: run in release by .ci/run"]
    fn with_stiff_bearings_the_frictional_peak_to_peak_stays_nearly_constant() {
        // Paper Fig 12: without bearing freedoms there is no frictional-direction mode, so the
        // frictional bearing force only follows the friction force μ Σ ±F_i: no resonance
        // (a resonance with ζ ≈ 0.04 amplifies ~12×). Bound: max ≤ 1.5 × median over the sweep,
        // where the elastic case exceeds 3 × median at ω_p,f.
        let params = Params::default();
        let (rows, _) = run(&params, true, 20.0);
        for curve in [SweepCurve::PinionFrictional, SweepCurve::GearFrictional] {
            let (max, median) = max_over_median(&rows, curve);
            eprintln!("stiff {curve:?}: max {max:.0} N, median {median:.0} N");
            assert!(
                max <= 1.5 * median,
                "{curve:?}: max {max} vs median {median}"
            );
        }
        let (elastic, _) = run(&params, false, 20.0);
        let (max, median) = max_over_median(&elastic, SweepCurve::PinionFrictional);
        eprintln!("elastic PinionFrictional: max {max:.0} N, median {median:.0} N");
        assert!(max > 3.0 * median);
    }

    #[test]
    #[ignore = "long: run in release by .ci/run"]
    fn without_friction_the_frictional_peak_to_peak_is_small() {
        // Paper Fig 15 / §4: the frictional-direction excitation is the friction force. With
        // μ = 0 what remains is the normal force's tilt off α_0 (tip-rounding contact at mesh
        // entry and exit, bearing deflections). Asserted: at every speed the μ = 0 value stays
        // below 20 % of the μ = 0.05 curve's peak, and at the frictional critical speeds
        // ω_p,f, ω_g,f below 15 % of the μ = 0.05 value there (FE model: 14 % and 7 %).
        let mut params = Params::default();
        let (with_friction, m) = run(&params, false, 20.0);
        params.mesh.friction_coefficient = 0.0;
        let (without, _) = run(&params, false, 20.0);
        for (curve, critical) in [
            (SweepCurve::PinionFrictional, m.pinion_frictional),
            (SweepCurve::GearFrictional, m.gear_frictional),
        ] {
            let (peak, _) = max_over_median(&with_friction, curve);
            let (max0, _) = max_over_median(&without, curve);
            eprintln!("{curve:?}: μ = 0 max {max0:.0} N, μ = 0.05 peak {peak:.0} N");
            assert!(max0 < 0.2 * peak, "{curve:?}: {max0} vs {peak}");
            let target = rad_s_to_rpm(critical);
            let at = |rows: &[SweepRow]| {
                rows.iter()
                    .min_by(|a, b| (a.rpm - target).abs().total_cmp(&(b.rpm - target).abs()))
                    .map(|r| r.value(curve))
                    .unwrap_or(f64::NAN)
            };
            let (v0, v) = (at(&without), at(&with_friction));
            eprintln!("{curve:?} at {target:.0} rpm: μ = 0 {v0:.0} N, μ = 0.05 {v:.0} N");
            assert!(v0 < 0.15 * v, "{curve:?} at {target}: {v0} vs {v}");
        }
    }

    #[test]
    #[ignore = "long: run in release by .ci/run"]
    fn friction_estimate_is_close_to_the_dynamic_frictional_peaks() {
        // Paper §4 after eq 47: the static-force estimate of eqs 44–47 is "close to the peak
        // values" of the full dynamic sweep, so the frictional oscillation is nearly independent
        // of the normal-direction dynamics. Checked at ω_f/1 and ω_f/2 (the two largest) for both
        // bearings: the largest dynamic peak-to-peak within ±3 % of the speed against the
        // estimate, within 25 %. The estimate leaves out the modulation of the friction force
        // by the dynamic tooth force and the coupling of the two bearings through the mesh
        // friction (paper: "the gears are in fact influenced by each other by the gear
        // friction"); the paper gives no figure for "close".
        use gearscope::analysis::friction_estimate::{
            friction_estimate, static_frictional_force, FrictionEstimateSettings,
        };
        use gearscope::analysis::static_mesh::StaticSettings;
        use gearscope::analysis::steady_state::{steady_state, RunSettings};
        use gearscope::analysis::sweep::sweep_with;
        let params = Params::default();
        let (m, _) = model(&params);
        let fs = FrictionEstimateSettings::default();
        let samples =
            static_frictional_force(m.as_ref(), &params, &StaticSettings::default(), &fs).unwrap();
        let e = friction_estimate(&samples, &params, &fs).unwrap();
        for k in 0..2 {
            for (target, estimate, curve) in [
                (
                    e.pinion_rpm[k],
                    e.delta_f_pinion[k],
                    SweepCurve::PinionFrictional,
                ),
                (e.gear_rpm[k], e.delta_f_gear[k], SweepCurve::GearFrictional),
            ] {
                let speeds: Vec<f64> = (-15..=15)
                    .map(|j| target * (1.0 + 0.002 * f64::from(j)))
                    .collect();
                let rows = sweep_with(
                    &speeds,
                    0,
                    |rpm| {
                        let run = RunSettings {
                            rpm,
                            ..RunSettings::default()
                        };
                        let s = steady_state(m.as_ref(), &params, &run)?;
                        Ok(SweepRow::from_steady_state(rpm, &s))
                    },
                    &|_| {},
                    &AtomicBool::new(false),
                )
                .unwrap();
                let peak = rows.iter().map(|r| r.value(curve)).fold(0.0, f64::max);
                eprintln!(
                    "{curve:?} at {target:.0} rpm (i = {}): estimate {estimate:.0} N, dynamic peak {peak:.0} N",
                    k + 1
                );
                assert!(
                    ((peak - estimate) / estimate).abs() < 0.25,
                    "{peak} vs {estimate}"
                );
            }
        }
    }
}

#[test]
fn the_sweep_cli_reports_loss_of_contact_and_warns_where_the_back_flanks_touched() {
    // The rattle of tests/dynamics.rs (damping cut to 5 %, 10 µm backlash, near 0.93 ω_n,1 of
    // the linear stand-in): the CSV carries the smallest back-flank clearance per speed and
    // stderr names the speeds where it went negative; at 2000 rpm nothing parts.
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("rattle.toml");
    std::fs::write(
        &config,
        "[geometry]\nnormal_backlash_mm = 0.01\n[pinion]\nbearing_damping_n_s_per_m = 70.0\n\
         [gear]\nbearing_damping_n_s_per_m = 70.0\n[mesh]\ndamping_n_s_per_m = 35.0\n",
    )
    .unwrap();
    let csv = dir.path().join("rows.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "sweep", "--model", "linear", "--from", "2000", "--to", "4221", "--step", "2221",
        ])
        .arg("--config")
        .arg(&config)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(
        stderr.contains("back flanks touched (backlash closed) at 1 speeds: 4221 rpm"),
        "{stderr}"
    );
    assert!(
        stdout.contains("loss of contact (teeth parted) at 1 speeds: 4221 rpm"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "min_back_flank_clearance_m")
        .expect("clearance column");
    let clearance: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert_eq!(clearance.len(), 2);
    assert!(clearance[0] > 10e-6 && clearance[1] < 0.0, "{clearance:?}");
}
