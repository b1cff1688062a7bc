//! Static equilibrium of the gears on elastic bearings (issue 3, "Contact forces and static
//! equilibrium"), checked with the linear involute mesh of `dynamics::reference_models`
//! (F = k δ on the eqs 1–6 contact), so that every expected number is a closed form.

use gearscope::analysis::static_mesh::{
    kinematic_sliding_sign, static_equilibrium, static_mesh, StaticSettings,
};
use gearscope::compliance::MeshForceModel;
use gearscope::dynamics::equations::contact_load;
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
use gearscope::geometry::GearPair;
use gearscope::Params;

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
        assert!((r.pinion_bearing_force_normal - total).abs() < 1e-4 * total.max(1.0));
        assert!((r.gear_bearing_force_normal - total).abs() < 1e-4 * total.max(1.0));
        assert!(r.pinion_bearing_force_frictional.abs() < 1e-2 * total.max(1.0));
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
