//! Static equilibrium of the gears on elastic bearings (issue 3, "Contact forces and static
//! equilibrium"), checked with the linear involute mesh of `dynamics::reference_models`
//! (F = k δ on the eqs 1–6 contact), so that every expected number is a closed form.

use gearscope::analysis::static_mesh::{
    kinematic_sliding_sign, static_equilibrium, static_mesh, StaticSettings,
};
use gearscope::compliance::MeshForceModel;
use gearscope::contact::ContactKind;
use gearscope::dynamics::equations::contact_load;
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
use gearscope::geometry::GearPair;
use gearscope::Params;

mod common;

/// Single-pair stiffness of the stand-in mesh [N/m] (the paper's mean mesh stiffness is ≈ 3e8).
const K: f64 = 2.0e8;

fn model(params: &Params) -> InvoluteLinearMesh {
    InvoluteLinearMesh::new(params, K, ContactLimits::SharpTips)
}

#[test]
fn every_static_position_balances_the_brake_torque_and_the_bearing_springs_to_1e_minus_6() {
    let params = Params::default();
    let m = model(&params);
    let settings = StaticSettings {
        positions: 61,
        ..StaticSettings::default()
    };
    let rows = static_mesh(&m, &params, &settings).unwrap();
    let mut buf = Vec::new();
    let mu = params.mesh.friction_coefficient;
    let f_ref = params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    for row in &rows {
        // Re-evaluate the contacts at the solution and sum eqs 24 and 26–29 independently.
        m.loaded_contacts(row.pinion_angle, row.gear_angle, &row.deflection, &mut buf)
            .unwrap();
        let (mut tg, mut tp, mut fx, mut fy) = (0.0, 0.0, 0.0, 0.0);
        for lc in &buf {
            let c = &lc.contact;
            let s = kinematic_sliding_sign(
                &params,
                c.lever_arm_friction_pinion,
                c.lever_arm_friction_gear,
            );
            let l = contact_load(c, lc.force, mu * s * lc.force);
            tg += l.torque_gear;
            tp += l.torque_pinion;
            fx += l.force[0];
            fy += l.force[1];
        }
        let moment_error = (tg - params.drive.brake_torque).abs() / params.drive.brake_torque;
        assert!(
            moment_error < 1e-6,
            "Γp = {}: gear moment error {moment_error:e}",
            row.pinion_angle
        );
        assert!(((tp - row.pinion_torque) / row.pinion_torque).abs() < 1e-6);
        let d = &row.deflection;
        for (force, spring) in [
            (fx, params.pinion.bearing_stiffness * d.pinion_x),
            (fy, params.pinion.bearing_stiffness * d.pinion_y),
            (fx, params.gear.bearing_stiffness * d.gear_x),
            (fy, params.gear.bearing_stiffness * d.gear_y),
        ] {
            assert!(
                (force - spring).abs() / f_ref < 1e-6,
                "bearing imbalance {force} vs {spring}"
            );
        }
        assert!(row.contacts.iter().all(|c| c.loaded.force >= 0.0));
    }
}

#[test]
fn the_single_pair_force_jumps_at_the_pitch_point_by_the_ratio_of_eq_32() {
    // Eq 32: F = M_brake / g_g / (1 ± μ tan α); relative to μ = 0 the factor is 1/(1 ∓ μ tan α),
    // 1.0185 before the pitch point (sliding sign +) and 0.9821 after it. Under load the line of
    // centres turns by τ ≈ −1.7e-3 rad (bearing deflection), which moves the point where sliding
    // reverses by ≈ 0.1° of pinion rotation, so the positions are taken ±0.5° from Γ_p = 0.
    // There h_g,f/g_g differs from tan α_0 by ≲ 0.011, which moves the exact ratio
    // 1/(1 ∓ μ h_g,f/g_g) from eq 32's by ≲ μ·0.011 = 5.5e-4: inside the 0.2 % tolerance.
    let mut with = Params::default();
    with.mesh.friction_coefficient = 0.05;
    let mut without = with;
    without.mesh.friction_coefficient = 0.0;
    let settings = StaticSettings::default();
    let tan_a = GearPair::new(&with).working_pressure_angle.tan();
    for (angle, sign) in [(-0.5f64.to_radians(), 1.0), (0.5f64.to_radians(), -1.0)] {
        let a = static_equilibrium(&model(&with), &with, angle, &settings, None).unwrap();
        let b = static_equilibrium(&model(&without), &without, angle, &settings, None).unwrap();
        assert_eq!(
            a.contacts.iter().filter(|c| c.loaded.force > 0.0).count(),
            1
        );
        let ratio = a.total_tooth_force() / b.total_tooth_force();
        let expected = 1.0 / (1.0 - sign * 0.05 * tan_a);
        assert!(
            (ratio / expected - 1.0).abs() < 2e-3,
            "Γp = {angle}: ratio {ratio}, eq 32 gives {expected}"
        );
    }
}

#[test]
fn without_friction_the_static_bearing_force_equals_the_tooth_force_sum() {
    // μ = 0: each bearing carries Σ F_i in the normal direction (up to the tiny tilt α+τ−α_0 of
    // the deflected line of action, cos of which is 1 − O(1e-6)).
    let mut params = Params::default();
    params.mesh.friction_coefficient = 0.0;
    let rows = static_mesh(
        &model(&params),
        &params,
        &StaticSettings {
            positions: 31,
            ..StaticSettings::default()
        },
    )
    .unwrap();
    for r in &rows {
        let total = r.total_tooth_force();
        assert!((r.bearing_forces.pinion.normal - total).abs() < 1e-4 * total.max(1.0));
        assert!((r.bearing_forces.gear.normal - total).abs() < 1e-4 * total.max(1.0));
        assert!(r.bearing_forces.pinion.frictional.abs() < 1e-2 * total.max(1.0));
    }
}

#[test]
fn stiff_bearing_single_pair_overlap_is_force_over_stiffness() {
    // Rigid bearings, μ = 0, one pair: F = M_brake/g_g exactly and δ = F/k.
    let mut params = Params::default();
    params.mesh.friction_coefficient = 0.0;
    let settings = StaticSettings {
        stiff_bearings: true,
        ..StaticSettings::default()
    };
    let sol = static_equilibrium(&model(&params), &params, 0.001, &settings, None).unwrap();
    let f = params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    assert!((sol.total_tooth_force() / f - 1.0).abs() < 1e-9);
    assert!((sol.transmission_error / (f / K) - 1.0).abs() < 1e-6);
    assert!((sol.mesh_stiffness / K - 1.0).abs() < 1e-6);
}

/// The real contact kinematics (tip roundings, contact off the line of action) with a linear
/// spring per pair.
fn real_kinematics(params: &Params) -> gearscope::dynamics::reference_models::LinearMesh {
    gearscope::dynamics::reference_models::LinearMesh::new(params, K).unwrap()
}

#[test]
fn tooth_force_builds_up_from_zero_at_entry_and_ends_at_zero_at_exit_off_the_line_of_action() {
    // Tooth pair 0 through its whole mesh: its force must start at 0 (first loaded position
    // small compared with the nominal M_brake/g_g ≈ 21.3 kN) and end at 0, and the loaded
    // contacts at entry/exit (tip rounding on involute) lie off the theoretical line of action.
    let params = Params::default();
    let m = real_kinematics(&params);
    let rows = static_mesh(
        &m,
        &params,
        &StaticSettings {
            positions: 401,
            ..StaticSettings::default()
        },
    )
    .unwrap();
    let f_nom = params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let force_of_0: Vec<f64> = rows
        .iter()
        .map(|r| {
            r.contacts
                .iter()
                .filter(|c| c.loaded.contact.pinion_tooth == 0)
                .map(|c| c.loaded.force)
                .sum()
        })
        .collect();
    let first = force_of_0
        .iter()
        .position(|f| *f > 0.0)
        .expect("pair 0 loaded");
    let last = force_of_0
        .iter()
        .rposition(|f| *f > 0.0)
        .expect("pair 0 loaded");
    assert!(
        first > 0 && last < rows.len() - 1,
        "the range covers the whole mesh"
    );
    // With 401 positions over ≈ 35°, one step is 0.09° ≈ 0.07 mm of roll; a linear build-up over
    // the ≈ 3 mm of extended contact reaches ≈ 2 % of F_nom in one step, so 5 % bounds the first
    // and last loaded values.
    assert!(
        force_of_0[first] < 0.05 * f_nom,
        "entry force {}",
        force_of_0[first]
    );
    assert!(
        force_of_0[last] < 0.05 * f_nom,
        "exit force {}",
        force_of_0[last]
    );
    let peak = force_of_0.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 0.9 * f_nom);
    let mut largest: f64 = 0.0;
    for r in &rows {
        for c in &r.contacts {
            if c.loaded.force > 0.0 && c.loaded.contact.kind != ContactKind::InvoluteInvolute {
                largest = largest.max(c.distance_from_line_of_action.abs());
            }
        }
    }
    eprintln!(
        "entry {:.1} N, exit {:.1} N, largest distance from the line of action {largest:.3e} m",
        force_of_0[first], force_of_0[last]
    );
    // Tip contact lies off the straight line by more than the bearing-induced shift of the
    // involute contacts (≈ a few µm here).
    assert!(largest > 1e-5, "largest tip-contact distance {largest:e} m");
}

#[test]
fn with_the_fe_model_every_position_balances_the_brake_torque_and_force_starts_and_ends_at_zero() {
    // The same checks as above on the method's own mesh model: moment balance 1e-6 at every
    // position, eq 32's jump within 0.2 %, the build-up from zero at entry and the unloading to
    // zero at exit of pair 0 (first/last loaded values < 5 % of F_nom, see the linear case), and
    // the tip contacts off the line of action.
    let params = Params::default();
    let m = common::fe_model(&params);
    let rows = static_mesh(
        &m,
        &params,
        &StaticSettings {
            positions: 201,
            ..StaticSettings::default()
        },
    )
    .unwrap();
    let mut buf = Vec::new();
    let mu = params.mesh.friction_coefficient;
    let f_nom = params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let mut worst_moment: f64 = 0.0;
    for row in &rows {
        m.loaded_contacts(row.pinion_angle, row.gear_angle, &row.deflection, &mut buf)
            .unwrap();
        let tg: f64 = buf
            .iter()
            .map(|lc| {
                let c = &lc.contact;
                let s = kinematic_sliding_sign(
                    &params,
                    c.lever_arm_friction_pinion,
                    c.lever_arm_friction_gear,
                );
                contact_load(c, lc.force, mu * s * lc.force).torque_gear
            })
            .sum();
        worst_moment = worst_moment.max((tg / params.drive.brake_torque - 1.0).abs());
    }
    assert!(worst_moment < 1e-6, "moment balance {worst_moment:e}");
    let force_of_0: Vec<f64> = rows
        .iter()
        .map(|r| {
            r.contacts
                .iter()
                .filter(|c| c.loaded.contact.pinion_tooth == 0)
                .map(|c| c.loaded.force)
                .sum()
        })
        .collect();
    let first = force_of_0.iter().position(|f| *f > 0.0).unwrap();
    let last = force_of_0.iter().rposition(|f| *f > 0.0).unwrap();
    assert!(first > 0 && last < rows.len() - 1);
    eprintln!(
        "FE pair 0 around entry {:?}\n around exit {:?}",
        &force_of_0[first.saturating_sub(1)..first + 4],
        &force_of_0[last - 3..last + 2]
    );
    // No jump: the last two loaded values extrapolate to zero within one step (a force that
    // jumped would have f_last ≈ f_prev), and the first/last values are a small fraction of
    // the nominal force.
    assert!(force_of_0[first] <= 0.5 * force_of_0[first + 1], "entry");
    assert!(force_of_0[last] <= 0.5 * force_of_0[last - 1], "exit");
    assert!(force_of_0[first] < 0.1 * f_nom && force_of_0[last] < 0.1 * f_nom);
    let largest = rows
        .iter()
        .flat_map(|r| r.contacts.iter())
        .filter(|c| c.loaded.force > 0.0)
        .map(|c| c.distance_from_line_of_action.abs())
        .fold(0.0, f64::max);
    let mean_k = {
        let loaded: Vec<f64> = rows
            .iter()
            .map(|r| r.mesh_stiffness)
            .filter(|k| *k > 0.0)
            .collect();
        loaded.iter().sum::<f64>() / loaded.len() as f64
    };
    eprintln!(
        "FE: moment balance {worst_moment:.1e}; pair 0 entry {:.1} N, exit {:.1} N; largest \
         distance from the line of action {largest:.3e} m; mean mesh stiffness {mean_k:.3e} N/m",
        force_of_0[first], force_of_0[last]
    );
    assert!(largest > 1e-5);

    let mut without = params;
    without.mesh.friction_coefficient = 0.0;
    let m0 = common::fe_model(&without);
    let tan_a = GearPair::new(&params).working_pressure_angle.tan();
    let settings = StaticSettings::default();
    for (angle, sign) in [(-0.5f64.to_radians(), 1.0), (0.5f64.to_radians(), -1.0)] {
        let a = static_equilibrium(&m, &params, angle, &settings, None).unwrap();
        let b = static_equilibrium(&m0, &without, angle, &settings, None).unwrap();
        let ratio = a.total_tooth_force() / b.total_tooth_force();
        let expected = 1.0 / (1.0 - sign * mu * tan_a);
        eprintln!("FE: Γp = {angle:.4}: ratio {ratio:.5}, eq 32 {expected:.5}");
        assert!((ratio / expected - 1.0).abs() < 2e-3);
    }
}

/// `gearscope static --json` keeps its keys and adds `contact_events`: the entry and exit of
/// pair (0, 0), located by bisection between the positions. Independent check: the entry lies
/// between the last unloaded and the first loaded of the rows (the bracket it was found in),
/// and its distance from the line of action is that of the rows' first loaded contact of the
/// pair to within the change over one position step.
#[test]
fn static_json_reports_the_entry_and_exit_between_its_positions() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "static",
            "--model",
            "linear",
            "--positions",
            "121",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "friction_coefficient",
        "largest_distance_from_line_of_action_m",
        "rows",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let events = v["contact_events"].as_array().unwrap();
    let kinds: Vec<&str> = events.iter().map(|e| e["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["entry", "exit"]);
    let rows = v["rows"].as_array().unwrap();
    let pair0 = |r: &serde_json::Value| {
        r["tooth_forces_n"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| {
                c["pinion_tooth"] == 0
                    && c["gear_tooth"] == 0
                    && c["force_n"].as_f64().unwrap() > 0.0
            })
            .cloned()
    };
    let first = rows.iter().position(|r| pair0(r).is_some()).unwrap();
    let angle = |r: &serde_json::Value| r["pinion_angle_deg"].as_f64().unwrap();
    let entry = &events[0];
    let a = entry["pinion_angle_deg"].as_f64().unwrap();
    assert!(
        angle(&rows[first - 1]) < a && a <= angle(&rows[first]),
        "{a}"
    );
    let d_event = entry["distance_from_line_of_action_m"].as_f64().unwrap();
    let d_row = pair0(&rows[first]).unwrap()["distance_from_line_of_action_m"]
        .as_f64()
        .unwrap();
    let d_next = pair0(&rows[first + 1]).unwrap()["distance_from_line_of_action_m"]
        .as_f64()
        .unwrap();
    assert!(
        (d_event - d_row).abs() <= (d_next - d_row).abs() + 1e-9,
        "{d_event} {d_row} {d_next}"
    );
    assert!(entry["time_s"].is_null());
}

#[test]
fn a_position_whose_warm_start_fails_is_solved_by_continuation_to_the_same_equilibrium() {
    // The paper pair at 1810 N m over 121 positions: at Γp = −13.209° Newton from the previous
    // position's solution stalls (residual 4.5e-3; seen with `te-map`), and the position is
    // solved by continuation. Independent value: the same angle inside a 241-position sweep
    // (there the warm start is half as far away and converges at once). Both are converged to
    // the same tolerance, so their transmission errors agree far inside 1e-6 of the TE.
    let mut params = Params::default();
    params.drive.brake_torque = 1810.0;
    let m = common::fe_model(&params);
    let sweep = |positions| {
        static_mesh(
            &m,
            &params,
            &StaticSettings {
                positions,
                ..StaticSettings::default()
            },
        )
        .expect("every position solved")
    };
    let (coarse, fine) = (sweep(121), sweep(241));
    let mut worst = 0.0_f64;
    for (i, c) in coarse.iter().enumerate() {
        let f = &fine[2 * i];
        assert!((c.pinion_angle - f.pinion_angle).abs() < 1e-12);
        let scale = f.transmission_error.abs().max(1e-9);
        worst = worst.max((c.transmission_error - f.transmission_error).abs() / scale);
    }
    eprintln!("121 vs 241 positions at 1810 N m: largest TE difference {worst:e} (relative)");
    assert!(worst < 1e-6, "{worst:e}");
}
