//! A run of a pair whose teeth differ (pitch deviations, flank offsets, an eccentricity) settles
//! and reports over whole periods of those errors (issue 12: everything downstream takes the
//! modified pair). The response then repeats only after the teeth that carry the errors come
//! round again: a window over part of that period holds only some of the teeth, and its
//! peak-to-peak values depend on which.

use gearscope::analysis::steady_state::{
    error_period_cycles, steady_state, RunSettings, MAX_ERROR_PERIOD_CYCLES,
};
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::geometry::modification::ToothValues;
use gearscope::Params;

mod common;

/// The paper pair with one pinion tooth ground back by `offset` [m].
fn one_tooth_ground_back(offset: f64) -> Params {
    let mut p = Params::default();
    let mut offsets = [0.0; 20];
    offsets[7] = offset;
    p.pinion.modification.flank_offsets = ToothValues::new(&offsets).unwrap();
    p
}

#[test]
fn the_period_is_a_revolution_of_the_gear_with_errors_or_the_hunting_period_of_both() {
    let mut p = Params::default();
    assert_eq!(error_period_cycles(&p), 1, "ideal pair");
    p.pinion.modification.tip_relief.amount = 15e-6;
    p.pinion.modification.tip_relief.roll_length = 7e-3;
    assert_eq!(
        error_period_cycles(&p),
        1,
        "a relief is the same on every tooth"
    );
    p.gear.modification.eccentricity = 10e-6;
    assert_eq!(error_period_cycles(&p), 20, "gear eccentricity: z_g");
    p.gear.teeth = 21;
    assert_eq!(error_period_cycles(&p), 21);
    let mut devs = [0.0; 20];
    devs[3] = 8e-6;
    p.pinion.modification.pitch_deviations = ToothValues::new(&devs).unwrap();
    assert_eq!(error_period_cycles(&p), 420, "both: lcm(20, 21)");
    p.gear.modification.eccentricity = 0.0;
    assert_eq!(error_period_cycles(&p), 20, "pinion only: z_p");
    // A list of zeros is no error.
    p.pinion.modification.pitch_deviations = ToothValues::new(&[0.0; 20]).unwrap();
    assert_eq!(error_period_cycles(&p), 1);
}

#[test]
fn the_windows_are_rounded_up_to_whole_periods_and_a_period_too_long_is_refused() {
    let p = one_tooth_ground_back(20e-6);
    let s = RunSettings {
        output_cycles: 25,
        ..RunSettings::default()
    }
    .in_whole_error_periods(&p)
    .unwrap();
    assert_eq!((s.window_cycles, s.output_cycles), (20, 40));
    let ideal = RunSettings::default()
        .in_whole_error_periods(&Params::default())
        .unwrap();
    assert_eq!(ideal, RunSettings::default());
    // Errors on both gears of 23 and 29 teeth repeat every 667 mesh cycles.
    let mut q = Params::default();
    q.pinion.teeth = 23;
    q.gear.teeth = 29;
    q.pinion.modification.eccentricity = 5e-6;
    q.gear.modification.eccentricity = 5e-6;
    assert!(error_period_cycles(&q) > MAX_ERROR_PERIOD_CYCLES);
    let e = RunSettings::default()
        .in_whole_error_periods(&q)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("eccentricity_um") && e.contains("667") && e.contains("200"),
        "{e}"
    );
}

#[test]
fn with_one_tooth_ground_back_the_reported_peak_to_peak_covers_a_revolution() {
    // The linear stand-in mesh on the modified flanks (one pinion tooth 20 µm back), 1500 rpm.
    let p = one_tooth_ground_back(20e-6);
    let model = LinearMesh::new(&p, 2.0e8).unwrap();
    let run = |output_cycles: usize| {
        let settings = RunSettings {
            rpm: 1500.0,
            output_cycles,
            max_cycles: 5000,
            ..RunSettings::default()
        };
        let r = steady_state(&model, &p, &settings).unwrap();
        assert!(
            r.converged,
            "{output_cycles}: last change {}",
            r.last_change
        );
        r
    };
    // The default output (2 mesh cycles) is widened to the revolution: 20 mesh cycles of
    // history, every step of them.
    let short = run(2);
    let span = short.history.samples.len() as f64 / short.steps_per_mesh_cycle as f64;
    assert!((span - 20.0).abs() < 0.1, "history of {span} mesh cycles");
    // Over whole revolutions the values no longer depend on the window: two revolutions give
    // the same peak-to-peak values within the run's tolerance (0.5 %), and the ground tooth's
    // unloading shows in both.
    let long = run(40);
    let (a, b) = (short.peak_to_peak, long.peak_to_peak);
    for (name, x, y) in [
        ("pinion normal", a.pinion_normal, b.pinion_normal),
        ("gear normal", a.gear_normal, b.gear_normal),
        ("max tooth force", a.max_tooth_force, b.max_tooth_force),
    ] {
        assert!((x - y).abs() <= 0.005 * x.max(y), "{name}: {x} against {y}");
    }
    eprintln!(
        "one tooth 20 µm back, 1500 rpm: {} cycles to settle; gear normal p-p {:.1} N over one \
         revolution, {:.1} N over two",
        short.cycles, a.gear_normal, b.gear_normal
    );
}

#[test]
fn the_low_modes_start_on_their_orbit_over_the_period_so_a_strict_run_settles_in_a_few() {
    // The shipped preset (a pinion pitch deviation and an eccentric gear: period 20 mesh
    // cycles), FE model, 2000 rpm. Its errors excite the shaft chain once per revolution
    // (209 rad/s), near the 78 rad/s mode (ζ ≈ 4e-4, 32 s per e-fold). Started on the orbit of
    // the mesh harmonics only, that mode rang freely: a default run "settled" after 3880 mesh
    // cycles with the pinion's normal bearing-force p-p 1 % off, and a strict one (below)
    // did not settle in 30 000. Started on the orbit of the period's harmonics
    // (`torsional_chain`, P = 20), the strict criterion — six further 20-cycle windows agreeing
    // within 2e-4, over which a free 78 rad/s oscillation beating against the 209 rad/s
    // forcing (period 32 mesh cycles) would change the peak-to-peak values — is met within ten
    // periods, and the default run's values lie within its tolerance of the strict run's.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/presets/paper_pitch_error_eccentricity.toml");
    let p = gearscope::config::load(&path).unwrap();
    assert_eq!(error_period_cycles(&p), 20);
    let model = common::fe_model(&p);
    let run = |tolerance: f64, settle_windows: usize| {
        let settings = RunSettings {
            rpm: 2000.0,
            tolerance,
            settle_windows,
            max_cycles: 200,
            ..RunSettings::default()
        };
        let r = steady_state(&model, &p, &settings).unwrap();
        assert!(
            r.converged,
            "tolerance {tolerance}: {} cycles, last change {}",
            r.cycles, r.last_change
        );
        r
    };
    let default = run(RunSettings::default().tolerance, 3);
    let strict = run(2e-4, 6);
    let (a, b) = (default.peak_to_peak, strict.peak_to_peak);
    for (name, x, y) in [
        ("pinion normal", a.pinion_normal, b.pinion_normal),
        (
            "pinion frictional",
            a.pinion_frictional,
            b.pinion_frictional,
        ),
        ("gear normal", a.gear_normal, b.gear_normal),
        ("gear frictional", a.gear_frictional, b.gear_frictional),
        ("max tooth force", a.max_tooth_force, b.max_tooth_force),
    ] {
        assert!((x - y).abs() <= 0.005 * x.max(y), "{name}: {x} against {y}");
    }
    eprintln!(
        "pitch-error preset, 2000 rpm: {} cycles to settle (strict: {}); pinion normal p-p \
         {:.1} N (strict {:.1} N), gear normal {:.1} N (strict {:.1} N)",
        default.cycles,
        strict.cycles,
        a.pinion_normal,
        b.pinion_normal,
        a.gear_normal,
        b.gear_normal
    );
}
