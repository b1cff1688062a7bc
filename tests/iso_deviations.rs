//! ISO 6336-1 method B's deviations taken from the configuration's modification (issue 14), each
//! against an independent value:
//! - the base pitch deviation f_pb is the largest step of the light-load static transmission error
//!   between successive meshes at the same mesh phase (the ideal pair's TE repeats every mesh, so
//!   what changes from one mesh to the next is where the next tooth's flank lies on the line of
//!   action): for pitch deviations with flank offsets, and for an eccentric gear (closed form
//!   2 e sin(π/z));
//! - the profile form deviation f_fα of a measured trace "line + A cos(3 periods)" is 2A (the
//!   least-squares line of the trace is its line: the cosine of whole periods has no mean and no
//!   correlation with a line through the range's middle);
//! - the tip relief C_a is the modification's, and CLI flags and the grade key override as said.

use gearscope::analysis::dynamic_factor::{iso_method_b, DeviationSource, IsoSettings};
use gearscope::analysis::static_mesh::{static_revolutions, StaticSettings};
use gearscope::contact::MeshKinematics;
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::geometry::modification::{MeasuredProfile, Relief, ReliefShape, ToothValues};
use gearscope::geometry::{GearPair, Member};
use gearscope::Params;
use std::process::Command;

/// Positions per mesh of the static analysis.
const PER_MESH: usize = 24;

/// The largest change of the static TE at 1 N m between successive meshes at the same mesh
/// phase, over one revolution (both gears have 20 teeth) [m].
fn largest_te_step_between_meshes(p: &Params) -> f64 {
    let mut p = *p;
    p.drive.brake_torque = 1.0;
    let z = p.pinion.teeth as usize;
    let settings = StaticSettings {
        positions: z * PER_MESH + 1,
        ..StaticSettings::default()
    };
    let model = LinearMesh::new(&p, 2e8).unwrap();
    let rows = static_revolutions(&model, &p, &settings, 1.0).unwrap();
    let te: Vec<f64> = rows[..z * PER_MESH]
        .iter()
        .map(|r| r.transmission_error)
        .collect();
    (0..z * PER_MESH)
        .map(|i| (te[i] - te[(i + PER_MESH) % (z * PER_MESH)]).abs())
        .fold(0.0, f64::max)
}

fn f_pb_um(p: &Params) -> (f64, DeviationSource) {
    let iso = iso_method_b(p, &IsoSettings::default()).unwrap();
    (iso.f_pb_um, iso.f_pb_source)
}

#[test]
fn f_pb_of_pitch_deviations_and_flank_offsets_is_the_largest_te_step_between_meshes() {
    let mut p = Params::default();
    let f_um = [
        0.0, 3.0, -2.0, 6.0, 1.0, -4.0, 0.5, 2.0, -1.0, 0.0, 5.0, -3.0, 1.5, 0.0, -2.5, 2.0, 0.0,
        -1.0, 3.0, -6.0,
    ];
    let f: Vec<f64> = f_um.iter().map(|v| v * 1e-6).collect();
    p.pinion.modification.pitch_deviations = ToothValues::new(&f).unwrap();
    // Large enough that the largest step is the one into tooth 8, where the offset's sign against
    // the pitch deviation's matters (9.15 µm; 7.2 µm with the offset's sign reversed).
    let mut o = [0.0; 20];
    o[8] = 8e-6;
    o[9] = 1e-6;
    p.pinion.modification.flank_offsets = ToothValues::new(&o).unwrap();
    let (f_pb, source) = f_pb_um(&p);
    assert_eq!(source, DeviationSource::Modification);
    let step = largest_te_step_between_meshes(&p) * 1e6;
    eprintln!("f_pb {f_pb:.4} µm; largest TE step between meshes {step:.4} µm");
    // The load of 1 N m on 2e8 N/m deflects by ~1e-8 m, the same in every mesh: 0.05 µm covers
    // it and the static solver's tolerance.
    assert!(
        (f_pb - step).abs() < 0.05,
        "f_pb {f_pb} µm, TE step {step} µm"
    );
    // Without the modification the grade's tolerance is used.
    assert_eq!(f_pb_um(&Params::default()).1, DeviationSource::Grade);
}

#[test]
fn f_pb_of_an_eccentric_gear_is_2e_sin_pi_over_z_and_the_largest_te_step_between_meshes() {
    let e = 20e-6;
    let mut p = Params::default();
    p.gear.modification.eccentricity = e;
    p.gear.modification.eccentricity_phase = 0.7;
    let (f_pb, source) = f_pb_um(&p);
    assert_eq!(source, DeviationSource::Modification);
    let closed_form = 2.0 * e * (std::f64::consts::PI / 20.0).sin() * 1e6;
    assert!(
        (f_pb - closed_form).abs() < 1e-9,
        "{f_pb} against {closed_form}"
    );
    let step = largest_te_step_between_meshes(&p) * 1e6;
    eprintln!("eccentricity {e:e}: f_pb {f_pb:.4} µm; largest TE step {step:.4} µm");
    // The phases sampled are 1/24 of a mesh apart, so the largest step found lies within
    // 1 − cos(π/(20·24)) ≈ 2e-5 of the true one; 2 % covers the TE's light-load ripple.
    assert!((step / f_pb - 1.0).abs() < 0.02, "{step} against {f_pb}");
}

#[test]
fn f_f_alpha_of_a_measured_trace_is_its_deviation_from_the_least_squares_line() {
    let mut p = Params::default();
    let ideal_kin = MeshKinematics::new(&GearPair::new(&p)).unwrap();
    let rho_s = ideal_kin.active_start_roll_length(Member::Pinion);
    let rho_e = ideal_kin.pinion_profile().involute_roll_range().1;
    // 3 µm rising over the active profile and a 1 µm cosine of three periods, 181 samples.
    let amplitude = 1e-6;
    let samples: Vec<(f64, f64)> = (0..=180)
        .map(|i| {
            let t = f64::from(i) / 180.0;
            let phase = 3.0 * std::f64::consts::TAU * t;
            (
                rho_s + t * (rho_e - rho_s),
                3e-6 * t + amplitude * phase.cos(),
            )
        })
        .collect();
    p.pinion.modification.measured_profile = MeasuredProfile::new("trace.csv", &samples).unwrap();
    let iso = iso_method_b(&p, &IsoSettings::default()).unwrap();
    assert_eq!(iso.f_f_alpha_source, DeviationSource::Modification);
    let expected = 2.0 * amplitude * 1e6;
    eprintln!("f_fα {:.5} µm against 2A = {expected} µm", iso.f_f_alpha_um);
    // The interpolant between 181 samples (60 per period) misses the cosine's crests by less
    // than (π/60)²/8 ≈ 3.4e-4 of A; 1 % bounds it with the discrete least-squares fit.
    assert!((iso.f_f_alpha_um / expected - 1.0).abs() < 0.01);
    // A trace that is a line only has no form deviation.
    let line: Vec<(f64, f64)> = samples
        .iter()
        .map(|&(x, _)| (x, 2e-6 * x / rho_e))
        .collect();
    p.pinion.modification.measured_profile = MeasuredProfile::new("line.csv", &line).unwrap();
    let iso = iso_method_b(&p, &IsoSettings::default()).unwrap();
    assert!(iso.f_f_alpha_um < 1e-6, "{}", iso.f_f_alpha_um);
}

#[test]
fn the_tip_relief_is_the_larger_of_the_two_and_a_given_value_overrides_the_modification() {
    let mut p = Params::default();
    let relief = |amount| Relief {
        amount,
        roll_length: 5e-3,
        shape: ReliefShape::Linear,
    };
    p.pinion.modification.tip_relief = relief(15e-6);
    p.gear.modification.tip_relief = relief(20e-6);
    let iso = iso_method_b(&p, &IsoSettings::default()).unwrap();
    assert_eq!(iso.tip_relief_source, DeviationSource::Modification);
    assert!((iso.tip_relief_um - 20.0).abs() < 1e-9);
    // B_k = |1 − c′ C_a/(F_t K_A/b)|.
    let b_k = (1.0 - iso.c_prime * 20.0 / iso.line_load_n_per_mm).abs();
    assert!((iso.b_k - b_k).abs() < 1e-12);
    let given = IsoSettings {
        tip_relief_um: Some(5.0),
        pitch_deviation_um: Some(7.0),
        ..IsoSettings::default()
    };
    let iso = iso_method_b(&p, &given).unwrap();
    assert_eq!(
        (iso.tip_relief_um, iso.tip_relief_source),
        (5.0, DeviationSource::Given)
    );
    assert_eq!(
        (iso.f_pb_um, iso.f_pb_source),
        (7.0, DeviationSource::Given)
    );
    let iso = iso_method_b(&Params::default(), &IsoSettings::default()).unwrap();
    assert_eq!(
        (iso.tip_relief_um, iso.tip_relief_source, iso.b_k),
        (0.0, DeviationSource::None, 1.0)
    );
}

fn gearscope(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .env(
            "GEARSCOPE_CACHE_DIR",
            std::env::temp_dir().join("gearscope-iso-deviations"),
        )
        .output()
        .unwrap()
}

#[test]
fn dynamic_factor_takes_the_grade_from_the_config_and_the_flag_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("q4.toml");
    std::fs::write(
        &config,
        "[rating]\naccuracy_grade = 4\napplication_factor = 1.25\n\
         [pinion.modification]\ntip_relief_um = 12\ntip_relief_roll_length_mm = 5\n",
    )
    .unwrap();
    let config = config.to_str().unwrap();
    let json = |extra: &[&str]| {
        let mut args = vec![
            "dynamic-factor",
            "--model",
            "linear",
            "--from",
            "1000",
            "--to",
            "1000",
            "--json",
            "--config",
            config,
        ];
        args.extend_from_slice(extra);
        let out = gearscope(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["iso"].clone()
    };
    let iso = json(&[]);
    assert_eq!(iso["accuracy_grade"], 4);
    assert_eq!(iso["application_factor"], 1.25);
    assert_eq!(iso["f_pb_source"], "grade");
    assert_eq!(iso["tip_relief_um"], 12.0);
    assert_eq!(iso["tip_relief_source"], "modification");
    let iso = json(&["--grade", "7", "--tip-relief", "3"]);
    assert_eq!(iso["accuracy_grade"], 7);
    assert_eq!(iso["tip_relief_source"], "given");
    // Out of range: the flag or the key as written, with the allowed range, exit 2.
    for (args, named) in [
        (vec!["dynamic-factor", "--grade", "13"], "--grade"),
        (vec!["dynamic-factor", "--grade", "6.5"], "--grade"),
        (
            vec!["dynamic-factor", "--application-factor", "0.5"],
            "--application-factor",
        ),
    ] {
        let out = gearscope(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(named), "{args:?}: {err}");
    }
}
