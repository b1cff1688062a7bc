//! The equations of motion (eqs 18–29), their RK4 integration and the steady-state run.
//!
//! Physics checked here, each against a number that does not come from the code under test:
//! - With μ = 0, no damping and no external torques the system is conservative: kinetic +
//!   bearing + shaft + mesh strain energy stays constant (the linear involute mesh of eqs 1–6 is
//!   exactly conservative: dδ/dt = Δv_n of eq 20).
//! - The RK4 solution converges: halving the step changes the peak-to-peak forces < 0.5 %.
//! - The regularised friction sign's velocity scale does not matter.
//! - At 10 rpm the dynamic tooth force is the static one at the same output shaft torque, and
//!   that torque follows the closed-form response of the torsional chain.
//! - Over a steady-state window the bearings carry the mean tooth force (momentum balance).
//! - The constant-speed input keeps the mean pinion speed within 0.1 %.
//! - The low external modes match the closed forms of the torsional chain.

use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
use gearscope::analysis::steady_state::{steady_state, RunSettings};
use gearscope::analysis::torsional_chain::{forced_response, static_excitation};
use gearscope::compliance::{LoadedContact, MeshForceModel};
use gearscope::contact::BearingDeflection;
use gearscope::dynamics::equations::contact_load;
use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh, LinearMesh};
use gearscope::dynamics::state::idx;
use gearscope::dynamics::BearingForce;
use gearscope::dynamics::{
    external_mode_frequencies, DynamicsOptions, GearTrain, InputDrive, Rk4, State, SwitchedRk4,
};
use gearscope::geometry::GearPair;
use gearscope::{Error, Params};
use std::f64::consts::TAU;

mod common;

/// Single-pair stiffness of the stand-in mesh [N/m].
const K: f64 = 2.0e8;

/// The stand-in mesh for dynamic runs: a linear spring per pair on the real contact kinematics
/// (find_contacts: tip-rounding contact at entry and exit, where the force starts and ends at 0).
fn ramped_mesh(params: &Params) -> LinearMesh {
    LinearMesh::new(params, K).unwrap()
}

fn conservative_params() -> Params {
    let mut params = Params::default();
    params.mesh.friction_coefficient = 0.0;
    params.mesh.damping = 0.0;
    params.pinion.bearing_damping = 0.0;
    params.gear.bearing_damping = 0.0;
    params.drive.input_damping = 0.0;
    params.drive.output_damping = 0.0;
    params
}

/// Integrates 100 mesh periods (at speed `w`) from `y` and returns the largest relative energy
/// change, relative to the initial kinetic + elastic energy, and the largest mesh strain energy.
/// The constant torques M_drive (on Γ_1) and M_brake (on Γ_2) enter through their potentials
/// −M_drive Γ_1 + M_brake Γ_2.
fn energy_drift(params: &Params, y: State, w: f64, drive: f64) -> (f64, f64) {
    let model = InvoluteLinearMesh::new(params, K, ContactLimits::Perpetual);
    energy_drift_with(
        &model,
        &|y: &State| model.strain_energy(y.q(idx::GAMMA_P), y.q(idx::GAMMA_G), &y.deflection()),
        params,
        y,
        w,
        drive,
        5e-6,
    )
}

fn energy_drift_with(
    model: &dyn MeshForceModel,
    mesh: &dyn Fn(&State) -> f64,
    params: &Params,
    mut y: State,
    w: f64,
    drive: f64,
    dt: f64,
) -> (f64, f64) {
    let options = DynamicsOptions {
        stiff_bearings: false,
        input: InputDrive::Torque {
            drive_torque_n_m: drive,
        },
        friction_velocity_scale: 0.0,
    };
    let mut train = GearTrain::new(model, params, options).unwrap();
    let potential =
        |y: &State| -drive * y.q(idx::GAMMA_1) + params.drive.brake_torque * y.q(idx::GAMMA_2);
    let scale = train.mechanical_energy(&y) + mesh(&y);
    let e0 = scale + potential(&y);
    let mesh_period = TAU / (w * 20.0);
    let steps = (100.0 * mesh_period / dt).ceil() as usize;
    let mut rk = Rk4::new();
    let (mut worst, mut max_mesh): (f64, f64) = (0.0, 0.0);
    for i in 0..steps {
        rk.step(&mut train, i as f64 * dt, dt, &mut y).unwrap();
        let m = mesh(&y);
        let e = train.mechanical_energy(&y) + m + potential(&y);
        worst = worst.max((e - e0).abs() / scale);
        max_mesh = max_mesh.max(m);
    }
    (worst, max_mesh)
}

// RK4 with ω dt ≤ 0.17 on the fastest mode loses ≈ (ω dt)^6/72 ≈ 3e-7 of that mode's energy per
// step, and that mode holds a small part of the total: 1e-4 (the bound) has margin.

#[test]
fn without_friction_damping_and_torques_the_total_energy_is_conserved_over_100_mesh_periods() {
    let mut params = conservative_params();
    params.drive.brake_torque = 0.0;
    // Spin at 100 rpm, both shafts twisted by 0.05 rad so that the teeth are pressed together
    // (≈ 8 kN), and the bearings displaced: every kind of energy is present. (The twist
    // oscillates about zero, so the teeth part and meet again.)
    let w = 100.0 * TAU / 60.0;
    let mut y = State::default();
    y.set_q(idx::GAMMA_1, 0.05);
    y.set_q(idx::GAMMA_G, -2e-4);
    y.set_q(idx::GAMMA_2, -2e-4 - 0.05);
    y.set_q(idx::PINION_X, -2e-5);
    y.set_q(idx::GEAR_Y, 1e-5);
    for i in [idx::GAMMA_1, idx::GAMMA_P, idx::GAMMA_G, idx::GAMMA_2] {
        y.set_v(i, w);
    }
    let (worst, max_mesh) = energy_drift(&params, y, w, 0.0);
    eprintln!("free: drift {worst:e}, max mesh energy {max_mesh} J");
    assert!(
        max_mesh > 0.1,
        "the mesh carried load (max strain energy {max_mesh} J)"
    );
    assert!(worst < 1e-4, "energy drift {worst:e}");
}

#[test]
fn a_free_rattle_through_the_backlash_onto_the_back_flanks_conserves_energy() {
    // The free twist of the test above on the real contact kinematics with a linear spring per
    // pair: once the twist reverses the teeth part, cross the 0.36 mm backlash and strike their
    // back flanks (modelled as the working flanks of the mirrored pair), then come back. With
    // μ = 0 and no damping the total energy, strain energy of both flank sets included, must
    // stay constant; this checks the back-flank lever arms, normal and sign mapping (a wrong
    // sign would pull instead of push and the energy would not return).
    let mut params = conservative_params();
    params.drive.brake_torque = 0.0;
    let model = LinearMesh::new(&params, K).unwrap();
    let kin = gearscope::contact::MeshKinematics::new(&GearPair::new(&params)).unwrap();
    let w = 100.0 * TAU / 60.0;
    let st = static_equilibrium(&model, &params, 0.0, &StaticSettings::default(), None).unwrap();
    let mut y = State::default();
    y.set_q(idx::GAMMA_1, 0.05);
    y.set_q(idx::GAMMA_G, st.gear_angle);
    y.set_q(idx::GAMMA_2, st.gear_angle - 0.05);
    y.set_q(idx::PINION_X, -2e-5);
    for i in [idx::GAMMA_1, idx::GAMMA_P, idx::GAMMA_G, idx::GAMMA_2] {
        y.set_v(i, w);
    }
    let working =
        |y: &State| model.strain_energy(y.q(idx::GAMMA_P), y.q(idx::GAMMA_G), &y.deflection());
    let back = |y: &State| {
        let m = kin.back_flank_mirror(y.q(idx::GAMMA_P), y.q(idx::GAMMA_G), &y.deflection());
        model.strain_energy(m.gamma_pinion, m.gamma_gear, &m.deflection)
    };
    let max_back = std::cell::Cell::new(0.0f64);
    let mesh = |y: &State| {
        let b = back(y);
        max_back.set(max_back.get().max(b));
        working(y) + b
    };
    // Each impact switches the stiffness on at δ = 0, a kink where RK4 falls to low order: the
    // drift is 8e-4 at 5 µs and 1.6e-5 at 1.25 µs (order ≈ 2.8), so this test takes the latter.
    let (worst, max_mesh) = energy_drift_with(&model, &mesh, &params, y, w, 0.0, 1.25e-6);
    eprintln!(
        "rattle onto the back flanks: drift {worst:e}, max mesh energy {max_mesh} J, max back-flank energy {} J",
        max_back.get()
    );
    assert!(
        max_mesh > 0.1 && max_back.get() > 0.1,
        "both flank sets carried load"
    );
    assert!(worst < 1e-4, "energy drift {worst:e}");
}

#[test]
fn under_balanced_constant_torques_without_friction_the_energy_with_their_potential_is_conserved() {
    // M_drive = M_brake = 1000 N m (z_p = z_g) keep the teeth loaded through all 100 pitches, at
    // 2000 rpm, starting from the static equilibrium with the bearings pushed off it.
    let params = conservative_params();
    let model = InvoluteLinearMesh::new(&params, K, ContactLimits::Perpetual);
    let w = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(&model, &params, 0.0, &StaticSettings::default(), None).unwrap();
    let mut y = st.to_state(&params, w);
    y.set_q(idx::PINION_X, y.q(idx::PINION_X) + 2e-5);
    y.set_q(idx::GEAR_Y, y.q(idx::GEAR_Y) - 1e-5);
    let (worst, max_mesh) = energy_drift(&params, y, w, params.drive.brake_torque);
    eprintln!("loaded: drift {worst:e}, max mesh energy {max_mesh} J");
    assert!(
        max_mesh > 0.5,
        "the mesh carried load (max strain energy {max_mesh} J)"
    );
    assert!(worst < 1e-4, "energy drift {worst:e}");
}

#[test]
fn with_the_real_contact_kinematics_a_linear_mesh_conserves_energy_through_entry_and_exit() {
    // The linear spring on geo's contacts (tip-rounding contact at entry and exit included),
    // balanced torques, μ = 0, no damping: 100 pitches pass through the mesh, each pair entering
    // and leaving under load. Conservation then checks that the lever arms of every contact kind
    // are the derivatives of its overlap (eq 20 = dδ/dt).
    let params = conservative_params();
    let model = LinearMesh::new(&params, K).unwrap();
    let w = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(&model, &params, 0.0, &StaticSettings::default(), None).unwrap();
    let mut y = st.to_state(&params, w);
    y.set_q(idx::PINION_X, y.q(idx::PINION_X) + 2e-5);
    let mesh =
        |y: &State| model.strain_energy(y.q(idx::GAMMA_P), y.q(idx::GAMMA_G), &y.deflection());
    let (worst, max_mesh) = energy_drift_with(
        &model,
        &mesh,
        &params,
        y,
        w,
        params.drive.brake_torque,
        5e-6,
    );
    eprintln!("linear mesh on find_contacts: drift {worst:e}, max mesh energy {max_mesh} J");
    assert!(
        max_mesh > 0.5,
        "the mesh carried load (max strain energy {max_mesh} J)"
    );
    assert!(worst < 1e-4, "energy drift {worst:e}");
}

#[test]
fn every_pair_entering_the_mesh_is_held_before_its_entry_on_the_piece_up_to_it() {
    // One pair enters per mesh cycle. With mesh damping its normal force jumps at the entry,
    // so each entry is a located switch, and the piece up to it must be stepped with the
    // entering pair held before its entry (GearTrain::continue_before_entry): the pairs that
    // enter are those of the regime just past the switch (the bisection's upper end), not of
    // its last midpoint, which half the time still has the regime before.
    let cycles = 6;
    let (switches, entries, _) = switched_linear_run(cycles, 150);
    eprintln!("{switches} switches, {entries} entries over {cycles} mesh cycles");
    assert!(
        entries.abs_diff(cycles as u64) <= 1,
        "{entries} entries held over {cycles} mesh cycles"
    );
}

/// Steps the linear stand-in mesh at 2000 rpm through `cycles` mesh cycles of `steps` switched
/// RK4 steps each from its static equilibrium; returns the stepper's switches, entries and
/// changes of surfaces.
fn switched_linear_run(cycles: u32, steps: u32) -> (u64, u64, u64) {
    let params = Params::default();
    switched_linear_run_with(&params, DynamicsOptions::default(), cycles, steps)
}

/// [`switched_linear_run`] of `params`, with `options` but for the drive.
fn switched_linear_run_with(
    params: &Params,
    options: DynamicsOptions,
    cycles: u32,
    steps: u32,
) -> (u64, u64, u64) {
    let params = *params;
    let model = LinearMesh::new(&params, K).unwrap();
    let w = 2000.0 * TAU / 60.0;
    let st = static_equilibrium(&model, &params, 0.0, &StaticSettings::default(), None).unwrap();
    let mut y = st.to_state(&params, w);
    let options = DynamicsOptions {
        input: InputDrive::ConstantSpeed { speed_rad_s: w },
        ..options
    };
    let mut stepper = SwitchedRk4::new(GearTrain::new(&model, &params, options).unwrap());
    let mesh_period = TAU / (w * f64::from(params.pinion.teeth));
    let dt = mesh_period / f64::from(steps);
    for i in 0..cycles * steps {
        stepper.step(f64::from(i) * dt, dt, &mut y, |_| {}).unwrap();
    }
    (
        stepper.switches(),
        stepper.entries(),
        stepper.surface_changes(),
    )
}

#[test]
fn every_loaded_pair_passing_between_a_rounding_and_its_involute_is_stepped_across() {
    // Each pair's contact starts on the gear's tip rounding and hands over to the involutes,
    // and ends handing over from the involutes to the pinion's tip rounding: two changes of
    // surfaces per pair, one pair per mesh cycle, each a located switch stepped across.
    let cycles = 6;
    let (switches, _, changes) = switched_linear_run(cycles, 100);
    eprintln!("{switches} switches, {changes} changes of surfaces over {cycles} mesh cycles");
    assert!(
        changes.abs_diff(2 * cycles as u64) <= 1,
        "{changes} changes of surfaces over {cycles} mesh cycles"
    );
}

#[test]
fn without_friction_no_step_stops_at_the_friction_bands_edges() {
    // With μ = 0 a sliding velocity crossing the band |Δv_f| ≤ v_ε changes no force: the
    // switches are those of a band so wide (1 km/s) that no sliding leaves it. With μ = 0.05
    // the band's edges are switches, located (one pair passes the pitch point per cycle).
    let cycles = 6;
    let switches = |mu: f64, band: f64| {
        let mut params = Params::default();
        params.mesh.friction_coefficient = mu;
        let options = DynamicsOptions {
            friction_velocity_scale: band,
            ..DynamicsOptions::default()
        };
        switched_linear_run_with(&params, options, cycles, 100).0
    };
    let (narrow, wide) = (switches(0.0, 0.01), switches(0.0, 1e3));
    assert_eq!(
        narrow, wide,
        "μ = 0: {narrow} switches, {wide} without band edges"
    );
    let (narrow, wide) = (switches(0.05, 0.01), switches(0.05, 1e3));
    eprintln!("μ = 0.05: {narrow} switches, {wide} without band edges over {cycles} cycles");
    assert!(
        narrow >= wide + 2 * cycles as u64,
        "μ = 0.05: {narrow} against {wide}"
    );
}

#[test]
fn with_the_changes_of_surfaces_located_the_fe_run_at_the_default_step_is_that_of_a_sixth_of_it() {
    // At 2570 rpm the unlocated jump of the Hertz term's radius of curvature (involute ρ to
    // rounding r) left the gear's normal bearing-force p-p 0.95 % off at 15 µs (2587.6 N
    // against 2612.5 N at 2.5 µs) and varying erratically with the step. Located, every p-p at
    // the default step lies within the 0.5 % of the run at a sixth of it, both
    // settled to 0.1 %.
    let params = Params::default();
    let model = common::fe_model(&params);
    let floor = 0.01 * params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let coarse = steady_state(&model, &params, &tight(2570.0)).unwrap();
    let fine = steady_state(
        &model,
        &params,
        &RunSettings {
            max_time_step: coarse.time_step / 6.0,
            ..tight(2570.0)
        },
    )
    .unwrap();
    assert!(coarse.converged && fine.converged);
    let change = coarse
        .peak_to_peak
        .relative_change(&fine.peak_to_peak, floor);
    eprintln!(
        "FE 2570 rpm: dt {:.2e} against {:.2e} s: pp {:?} against {:?}, change {change:.2e}",
        coarse.time_step, fine.time_step, coarse.peak_to_peak, fine.peak_to_peak
    );
    assert!(change < 5e-3, "{change}");
}

fn quick(rpm: f64) -> RunSettings {
    RunSettings {
        rpm,
        output_cycles: 2,
        ..RunSettings::default()
    }
}

/// Settings for comparing two runs: settled to 0.1 %, five times tighter than the 0.5 % the
/// comparison allows, so that the comparison measures the step (or v_ε), not the settling.
fn tight(rpm: f64) -> RunSettings {
    RunSettings {
        tolerance: 1e-3,
        max_cycles: 1500,
        ..quick(rpm)
    }
}

#[test]
fn at_2000_rpm_the_run_settles_and_keeps_the_mean_pinion_speed_within_0_1_percent() {
    let params = Params::default();
    let r = steady_state(&ramped_mesh(&params), &params, &quick(2000.0)).unwrap();
    assert!(
        r.converged,
        "not converged after {} cycles (change {})",
        r.cycles, r.last_change
    );
    let speed_error = (r.mean_pinion_speed / r.requested_pinion_speed - 1.0).abs();
    assert!(speed_error < 1e-3, "mean pinion speed off by {speed_error}");
    assert!(r.peak_to_peak.pinion_normal > 0.0 && r.peak_to_peak.max_tooth_force > 0.0);
    eprintln!(
        "2000 rpm: {} cycles, dt {:e}, pp {:?}, speed error {speed_error:e}",
        r.cycles, r.time_step, r.peak_to_peak
    );
}

#[test]
fn halving_the_time_step_changes_the_peak_to_peak_forces_by_less_than_half_a_percent() {
    let params = Params::default();
    let model = ramped_mesh(&params);
    let coarse = steady_state(&model, &params, &tight(2000.0)).unwrap();
    let fine = steady_state(
        &model,
        &params,
        &RunSettings {
            max_time_step: 0.5 * coarse.time_step,
            ..tight(2000.0)
        },
    )
    .unwrap();
    assert!(coarse.converged && fine.converged);
    let floor = 0.01 * params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let change = fine
        .peak_to_peak
        .relative_change(&coarse.peak_to_peak, floor);
    eprintln!(
        "coarse {:?}\nfine {:?}\nchange {change:e}",
        coarse.peak_to_peak, fine.peak_to_peak
    );
    assert!(
        change < 5e-3,
        "step halving changed the peak-to-peak by {change}"
    );
}

#[test]
fn halving_the_friction_velocity_scale_changes_the_peak_to_peak_forces_by_less_than_half_a_percent()
{
    // v_ε = 0.01 → 0.005 m/s, both at a step small enough for the stiffer band (2.5 µs).
    let params = Params::default();
    let model = ramped_mesh(&params);
    let base = RunSettings {
        max_time_step: 2.5e-6,
        ..tight(2000.0)
    };
    let a = steady_state(&model, &params, &base).unwrap();
    let b = steady_state(
        &model,
        &params,
        &RunSettings {
            friction_velocity_scale: 0.005,
            ..base
        },
    )
    .unwrap();
    let floor = 0.01 * params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let change = b.peak_to_peak.relative_change(&a.peak_to_peak, floor);
    eprintln!(
        "v_eps 0.01 {:?}\nv_eps 0.005 {:?}\nchange {change:e}",
        a.peak_to_peak, b.peak_to_peak
    );
    assert!(
        change < 5e-3,
        "v_ε halving changed the peak-to-peak by {change}"
    );
}

#[test]
fn over_a_steady_window_the_bearings_carry_the_mean_tooth_force() {
    // Momentum balance of eqs 26–29: mean(c δ + d δ̇) = mean(Σ tooth force) − m·Δδ̇/T; over a
    // periodic window the last term vanishes. 0.5 % of the mean covers a residual transient of
    // Δδ̇ ≈ 0.01 m/s.
    let params = Params::default();
    let r = steady_state(&ramped_mesh(&params), &params, &quick(2000.0)).unwrap();
    let alpha0 = GearPair::new(&params).working_pressure_angle;
    let n = r.history.samples.len() as f64;
    let (mut bearing_n, mut bearing_f, mut tooth_n, mut tooth_f) = (0.0, 0.0, 0.0, 0.0);
    for s in &r.history.samples {
        let mut sum = [0.0; 2];
        for c in &s.contacts {
            let l = contact_load(&c.contact, c.normal_force, c.friction_force);
            sum[0] += l.force[0];
            sum[1] += l.force[1];
        }
        let BearingForce {
            normal: tn,
            frictional: tf,
        } = BearingForce::from_bearing_frame(sum, alpha0);
        tooth_n += tn / n;
        tooth_f += tf / n;
        bearing_n += s.bearing_forces.pinion.normal / n;
        bearing_f += s.bearing_forces.pinion.frictional / n;
    }
    assert!(
        (bearing_n - tooth_n).abs() < 5e-3 * tooth_n,
        "{bearing_n} vs {tooth_n}"
    );
    assert!(
        (bearing_f - tooth_f).abs() < 5e-3 * tooth_n,
        "{bearing_f} vs {tooth_f}"
    );
}

/// Tooth force of the sample's pair `k`, or 0.
fn pair_force(contacts: &[LoadedContact], k: i32) -> f64 {
    contacts
        .iter()
        .filter(|c| c.contact.pinion_tooth == k)
        .map(|c| c.force)
        .sum()
}

#[test]
#[ignore = "long: run in release by .ci/run"]
fn at_10_rpm_the_tooth_force_is_the_static_one_and_the_shaft_torque_follows_the_chain_response() {
    // At 10 rpm the mesh and bearings are quasi-static (their modes start at 9 500 rad/s, the
    // mesh harmonics that matter end below 2 000), but the output inertia is not: with Table 1
    // J_2 = 0.62 kg m² on c_1, c_2 (input held at constant speed) rings at 78 rad/s with
    // ζ ≈ 4e-4, and the 4th mesh harmonic (83.8 rad/s) of the static mesh's transmission error
    // drives it. The output shaft torque M_g therefore swings about M_brake by ≈ 1.4 %, and
    // every tooth force with it. Three checks:
    // 1. that swing is the closed-form periodic response of the torsional chain
    //    (analysis::torsional_chain, from 96 static positions): its amplitude within 10 %,
    //    pointwise within 0.5 % of M_brake (the chain model leaves out the mesh and bearing
    //    dynamics and the harmonics above 47);
    // 2. the dynamic tooth force equals the static analysis solved at the instantaneous M_g
    //    within 1 % of the nominal tooth force M_brake/g_g;
    // 3. against the static analysis at M_brake it differs by no more than 1 % plus the
    //    chain's predicted torque swing (printed: ≈ 1.4 %; not < 1 % with Table 1's J_2 and d_2).
    let params0 = Params::default();
    let model = common::fe_model(&params0);
    let pair = GearPair::new(&params0);
    let zp = f64::from(params0.pinion.teeth);
    let start = -std::f64::consts::PI / zp;
    let never = std::sync::atomic::AtomicBool::new(false);
    for mu in [0.0, 0.05] {
        let mut params = params0;
        params.mesh.friction_coefficient = mu;
        let m_brake = params.drive.brake_torque;
        let st = StaticSettings::default();
        let at_start = static_equilibrium(&model, &params, start, &st, None).unwrap();
        let speed = 10.0 * TAU / 60.0;
        let excitation =
            static_excitation(&model, &params, &st, speed, &at_start, (96, 1), &never).unwrap();
        let chain = forced_response(&params, &excitation).unwrap();
        let predicted_swing = chain.max_output_torque_deviation() / m_brake;
        let r = steady_state(
            &model,
            &params,
            &RunSettings {
                rpm: 10.0,
                output_cycles: 2,
                output_every: 400,
                max_cycles: 3,
                mean_torque_positions: 48,
                // A 10× narrower friction band (|Δv_f| < 1 mm/s, i.e. ±0.5 mm of the path at
                // 10 rpm, inside the excluded ±1.5 mm) at a step that keeps it stable
                // (μ N dt / (v_ε m_eff) ≈ 1.4 < 2.78).
                friction_velocity_scale: 1e-3,
                max_time_step: 1e-6,
                start_pinion_angle: Some(start),
                ..RunSettings::default()
            },
        )
        .unwrap();
        let f_nom = m_brake / pair.gear.base_radius;
        let mut compared = 0;
        let (mut worst, mut worst_plain, mut swing, mut chain_error): (f64, f64, f64, f64) =
            (0.0, 0.0, 0.0, 0.0);
        for s in &r.history.samples {
            let gamma_p = s.state.q(idx::GAMMA_P);
            let y = &s.state;
            let m_g = params.drive.output_stiffness * (y.q(idx::GAMMA_G) - y.q(idx::GAMMA_2))
                + params.drive.output_damping * (y.v(idx::GAMMA_G) - y.v(idx::GAMMA_2));
            swing = swing.max((m_g / m_brake - 1.0).abs());
            chain_error =
                chain_error.max((m_g - m_brake - chain.output_torque_deviation(s.time)).abs());
            let mut at_torque = params;
            at_torque.drive.brake_torque = m_g;
            let st = static_equilibrium(
                &model,
                &at_torque,
                gamma_p,
                &StaticSettings::default(),
                None,
            )
            .unwrap();
            let plain =
                static_equilibrium(&model, &params, gamma_p, &StaticSettings::default(), None)
                    .unwrap();
            // Within ±1.5 mm of the point where sliding reverses the static analysis (kinematic
            // sliding sign) cannot hold: the elastic bearings let the teeth stick while the
            // friction force reverses over √(2μF g / c_eff) ≈ 0.9 mm of the path.
            let near_reversal = st.contacts.iter().any(|c| {
                let l = &c.loaded.contact;
                c.loaded.force > 0.0
                    && (l.lever_arm_friction_gear - l.lever_arm_friction_pinion).abs() < 3.0e-3
            });
            if mu > 0.0 && near_reversal {
                continue;
            }
            let statics: Vec<LoadedContact> = st.contacts.iter().map(|c| c.loaded).collect();
            let plains: Vec<LoadedContact> = plain.contacts.iter().map(|c| c.loaded).collect();
            let dynamics: Vec<LoadedContact> = s
                .contacts
                .iter()
                .map(|c| LoadedContact::new(c.contact, c.elastic_force))
                .collect();
            for c in &statics {
                let k = c.contact.pinion_tooth;
                let diff = pair_force(&dynamics, k) - pair_force(&statics, k);
                worst = worst.max(diff.abs() / f_nom);
                let plain_diff = pair_force(&dynamics, k) - pair_force(&plains, k);
                worst_plain = worst_plain.max(plain_diff.abs() / f_nom);
                assert!(
                    diff.abs() < 0.01 * f_nom,
                    "μ = {mu}, Γp = {gamma_p}: pair {k} dynamic − static at M_g = {diff} N"
                );
            }
            compared += 1;
        }
        eprintln!(
            "μ = {mu}: {compared} samples; |dynamic − static at M_g| ≤ {worst:.2e} F_nom; \
             against M_brake ≤ {worst_plain:.2e} F_nom; |M_g/M_brake − 1| ≤ {swing:.2e} \
             (chain response {predicted_swing:.2e}, pointwise error {:.2e} M_brake)",
            chain_error / m_brake
        );
        assert!(compared > 20, "only {compared} samples compared");
        assert!(
            (swing - predicted_swing).abs() < 0.1 * predicted_swing,
            "torque swing {swing} vs chain response {predicted_swing}"
        );
        assert!(
            chain_error < 5e-3 * m_brake,
            "chain error {chain_error} N m"
        );
        assert!(
            worst_plain < 0.01 + predicted_swing,
            "against M_brake {worst_plain} F_nom, chain swing {predicted_swing}"
        );
    }
}

/// A mesh that returns a non-finite force past a given pinion angle.
struct Poisoned {
    inner: LinearMesh,
    from_angle: f64,
}

impl MeshForceModel for Poisoned {
    fn loaded_contacts(
        &self,
        gamma_p: f64,
        gamma_g: f64,
        d: &BearingDeflection,
        out: &mut Vec<LoadedContact>,
    ) -> gearscope::Result<()> {
        self.inner.loaded_contacts(gamma_p, gamma_g, d, out)?;
        if gamma_p > self.from_angle {
            for c in out.iter_mut() {
                c.force = f64::NAN;
            }
        }
        Ok(())
    }
}

#[test]
fn a_non_finite_tooth_force_stops_the_run_saying_when_and_where() {
    let params = Params::default();
    let model = Poisoned {
        inner: ramped_mesh(&params),
        from_angle: 0.5,
    };
    let err = steady_state(&model, &params, &quick(2000.0)).unwrap_err();
    match err {
        Error::NonFinite {
            time_s,
            pinion_angle_deg,
            quantity,
        } => {
            // Γ_p starts at −π/20 and turns at 209.4 rad/s: it passes 0.5 rad (beyond the
            // static positions of the start, which span one pitch) at
            // t = (0.5 + 0.157)/209.4 ≈ 3.14 ms; the step is 5 µs ≈ 0.06°.
            assert!(
                (pinion_angle_deg - 0.5f64.to_degrees()).abs() < 0.1,
                "{pinion_angle_deg}"
            );
            assert!((time_s - (0.5 + std::f64::consts::PI / 20.0) / 209.44).abs() < 2e-5);
            assert!(quantity.contains("tooth force"));
        }
        other => panic!("expected NonFinite, got {other}"),
    }
}

#[test]
fn the_external_modes_match_the_closed_forms_of_the_torsional_chain() {
    // Free input, z_p = z_g: chain J – c – J_m – c – J with J_m = J_p + J_g. Antisymmetric mode
    // ω² = c/J, symmetric ω² = c (1/J + 2/J_m).
    let p = Params::default();
    let (c, j, jm): (f64, f64, f64) = (7596.0, 0.62, 0.0038);
    let w = external_mode_frequencies(
        &p,
        &InputDrive::Torque {
            drive_torque_n_m: 0.0,
        },
    )
    .unwrap();
    assert_eq!(w.len(), 2);
    assert!((w[0] / (c / j).sqrt() - 1.0).abs() < 1e-9);
    assert!((w[1] / (c * (1.0 / j + 2.0 / jm)).sqrt() - 1.0).abs() < 1e-9);
    // Held input: [[2c, −c], [−c, c]] on diag(J_m, J): ω² = roots of
    // J_m J ω⁴ − c (J_m + 2 J) ω² + c² = 0.
    let w = external_mode_frequencies(&p, &InputDrive::ConstantSpeed { speed_rad_s: 1.0 }).unwrap();
    let (a, b, cc): (f64, f64, f64) = (jm * j, -c * (jm + 2.0 * j), c * c);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let lo = ((-b - disc) / (2.0 * a)).sqrt();
    let hi = ((-b + disc) / (2.0 * a)).sqrt();
    assert!((w[0] / lo - 1.0).abs() < 1e-9 && (w[1] / hi - 1.0).abs() < 1e-9);
    eprintln!("held-input external modes: {w:?} rad/s");
}

#[test]
fn with_stiff_bearings_the_bearing_force_is_the_tooth_force_sum() {
    let params = Params::default();
    let settings = RunSettings {
        stiff_bearings: true,
        ..quick(2000.0)
    };
    let r = steady_state(&ramped_mesh(&params), &params, &settings).unwrap();
    assert!(r.converged);
    let alpha0 = GearPair::new(&params).working_pressure_angle;
    for s in &r.history.samples {
        assert_eq!(s.state.q(idx::PINION_X), 0.0);
        let mut sum = [0.0; 2];
        for c in &s.contacts {
            let l = contact_load(&c.contact, c.normal_force, c.friction_force);
            sum[0] += l.force[0];
            sum[1] += l.force[1];
        }
        let tn = BearingForce::from_bearing_frame(sum, alpha0).normal;
        assert!((s.bearing_forces.pinion.normal - tn).abs() < 1e-9 * tn.abs().max(1.0));
        assert!((s.bearing_forces.gear.normal - tn).abs() < 1e-9 * tn.abs().max(1.0));
    }
}

#[test]
fn with_the_fe_model_halving_the_step_or_the_friction_scale_changes_the_peak_to_peak_below_half_a_percent(
) {
    // The method's own mesh model at 2000 rpm (paper Fig. 7): the default step (15 µs) and
    // half of it, and at the half v_ε = 0.01 → 0.005 m/s; both comparisons settled to 0.1 %.
    let params = Params::default();
    let model = common::fe_model(&params);
    let floor = 0.01 * params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    let coarse = steady_state(&model, &params, &tight(2000.0)).unwrap();
    let fine_settings = RunSettings {
        max_time_step: 0.5 * coarse.time_step,
        ..tight(2000.0)
    };
    let fine = steady_state(&model, &params, &fine_settings).unwrap();
    let narrow = steady_state(
        &model,
        &params,
        &RunSettings {
            friction_velocity_scale: 0.005,
            ..fine_settings
        },
    )
    .unwrap();
    assert!(coarse.converged && fine.converged && narrow.converged);
    let step_change = fine
        .peak_to_peak
        .relative_change(&coarse.peak_to_peak, floor);
    let scale_change = narrow
        .peak_to_peak
        .relative_change(&fine.peak_to_peak, floor);
    eprintln!(
        "FE 2000 rpm: {} cycles, pp {:?}\n step halving {step_change:.2e}, v_ε halving {scale_change:.2e}, back-flank min {:.3e} m",
        coarse.cycles, coarse.peak_to_peak, coarse.min_back_flank_clearance
    );
    assert!(step_change < 5e-3 && scale_change < 5e-3);
    assert!(coarse.back_flank_contact.is_none());
}

#[test]
fn starting_on_the_forced_orbit_reaches_the_same_steady_state_in_fewer_cycles() {
    // The start only shortens the transient: with and without it the settled peak-to-peak
    // values agree within the settling tolerance (0.1 % each, so 0.5 % apart at most).
    let params = Params::default();
    let model = common::fe_model(&params);
    let floor = 0.01 * params.drive.brake_torque / GearPair::new(&params).gear.base_radius;
    for rpm in [600.0, 2000.0] {
        let on = steady_state(&model, &params, &tight(rpm)).unwrap();
        let off = steady_state(
            &model,
            &params,
            &RunSettings {
                start_on_forced_orbit: false,
                ..tight(rpm)
            },
        )
        .unwrap();
        let change = on.peak_to_peak.relative_change(&off.peak_to_peak, floor);
        eprintln!(
            "{rpm} rpm: {} cycles on the forced orbit, {} from rest; pp differ by {change:.2e}",
            on.cycles, off.cycles
        );
        // From rest the run may not settle at all: the 78 rad/s mode (ζ ≈ 4e-4, 32 s per
        // e-fold) still drifts, and the settle criterion's extrapolated drift sees it (600 rpm:
        // 1500 cycles, its last window 0.15 % from the forced-orbit start's steady state).
        assert!(on.converged);
        assert!(off.converged || off.cycles == tight(rpm).max_cycles);
        assert!(change < 5e-3);
        assert!(on.cycles <= off.cycles);
    }
}

/// The paper set with the mesh and bearing damping cut to 5 %, run at 0.93 ω_n,1 of the linear
/// stand-in mesh (mean stiffness ≈ 1.5 K): the resonance grows until the teeth part.
fn rattling_run(normal_backlash: f64) -> gearscope::analysis::steady_state::SteadyState {
    use gearscope::analysis::modes::{modes, rad_s_to_rpm};
    let mut params = Params::default();
    params.mesh.damping *= 0.05;
    params.pinion.bearing_damping *= 0.05;
    params.gear.bearing_damping *= 0.05;
    params.geometry.normal_backlash = normal_backlash;
    let model = ramped_mesh(&params);
    let m = modes(&params, 1.5 * K).unwrap();
    let settings = RunSettings {
        rpm: 0.93 * rad_s_to_rpm(m.normal[0]),
        max_cycles: 60,
        ..RunSettings::default()
    };
    steady_state(&model, &params, &settings).unwrap()
}

#[test]
fn loss_of_contact_is_modelled_as_free_flight_and_counted() {
    // Loss of contact is physics, not an error: the run goes on with no tooth force while the
    // flanks are apart (never a negative, pulling force), counts the fraction of such samples,
    // and the back flanks stay apart here (default backlash 0.36 mm).
    let r = rattling_run(Params::default().geometry.normal_backlash);
    let unloaded = r
        .history
        .samples
        .iter()
        .filter(|s| s.contacts.iter().all(|c| c.normal_force <= 0.0))
        .count();
    let fraction = unloaded as f64 / r.history.samples.len() as f64;
    eprintln!(
        "{} cycles, converged {}, contact lost in {:.1} % of the output samples, min back-flank clearance {:.3e} m",
        r.cycles,
        r.converged,
        100.0 * r.contact_loss_fraction,
        r.min_back_flank_clearance
    );
    assert!(
        r.contact_loss_fraction > 0.01,
        "{}",
        r.contact_loss_fraction
    );
    assert!((fraction - r.contact_loss_fraction).abs() < 1e-12);
    for s in &r.history.samples {
        for c in &s.contacts {
            assert!(c.normal_force >= 0.0 && c.elastic_force >= 0.0, "{c:?}");
            assert!(c.normal_force.is_finite() && c.friction_force.is_finite());
        }
        assert!(s.state.first_non_finite().is_none());
    }
    assert!(r.back_flank_contact.is_none());
    let jn = Params::default().geometry.normal_backlash;
    assert!(r.min_back_flank_clearance > 0.0 && r.min_back_flank_clearance < jn);
}

#[test]
fn closing_a_small_backlash_in_the_same_rattle_is_reported_and_the_back_flanks_stop_the_teeth() {
    // Under load the back-flank clearance is j_n plus the mesh deflection (≈ 85 µm at 2000 rpm
    // with j_n = 10 µm); in the rattle the parting teeth cross that and reach their back flanks,
    // which eqs 1–17 do not cover. The run reports the first instant (time, pinion angle,
    // interpenetration), and the back-flank model pushes the teeth apart again: the deepest
    // back-flank overlap stays at the scale of a tooth deflection (10 µm here, 50 µm allowed ≈
    // 10 kN on the 2e8 N/m pair spring), where without it the teeth ran 0.5–0.9 mm into each
    // other.
    let jn = 10e-6;
    let r = rattling_run(jn);
    let b = r.back_flank_contact.expect("back-flank contact reported");
    eprintln!(
        "back flanks touch at t = {:.4e} s, Γ_p = {:.4} rad ({:.2e} m); deepest {:.2e} m",
        b.time, b.pinion_angle, b.clearance, r.min_back_flank_clearance
    );
    assert!(b.time > 0.0 && b.clearance < 0.0 && b.pinion_angle.is_finite());
    assert!(r.min_back_flank_clearance <= b.clearance);
    assert!(r.min_back_flank_clearance > -50e-6);
}
