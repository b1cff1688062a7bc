//! The static transmission error of modified and erroneous gears (issue 12's checks), each
//! against an independent value:
//! - an eccentric gear (e, light load) turns its TE into a once-per-revolution sinusoid of
//!   peak-to-peak 2e: the ring's offset moves its flanks along the line of action by its
//!   projection on it, e·sin(·), since all involute normals lie on that line;
//! - a pinion tooth with a single pitch deviation shifts the TE, while that tooth alone carries
//!   the load, by its accumulated deviation projected on the line of action, −F_p,k cos α
//!   (tooth k turned by F_p,k / r moves its flank by g F_p,k / r = F_p,k cos α);
//! - a measured profile CSV that samples a linear relief gives the relief's TE;
//! - a tip relief on both gears has a TE peak-to-peak minimum near C = F_n / c_single, the
//!   single-pair deflection at the design load.

use gearscope::analysis::static_mesh::{static_mesh, static_revolutions, StaticSettings};
use gearscope::analysis::te_map::te_statistics;
use gearscope::dynamics::reference_models::LinearMesh;
use gearscope::geometry::modification::{MeasuredProfile, Relief, ReliefShape, ToothValues};
use gearscope::geometry::GearPair;
use gearscope::Params;

/// Linear spring per tooth pair [N/m] on the real contact kinematics.
const K: f64 = 2e8;

fn light(mut p: Params) -> Params {
    p.drive.brake_torque = 1.0;
    p
}

fn settings(positions: usize) -> StaticSettings {
    StaticSettings {
        positions,
        ..StaticSettings::default()
    }
}

#[test]
fn an_eccentric_gear_gives_a_once_per_revolution_sinusoid_of_peak_to_peak_2e() {
    let e = 20e-6;
    let mut p = light(Params::default());
    p.gear.modification.eccentricity = e;
    p.gear.modification.eccentricity_phase = 0.3;
    let model = LinearMesh::new(&p, K).unwrap();
    let rows = static_revolutions(&model, &p, &settings(20 * 12 + 1), 1.0).unwrap();
    let te: Vec<f64> = rows.iter().map(|r| r.transmission_error).collect();
    let pp = te.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - te.iter().cloned().fold(f64::INFINITY, f64::min);
    eprintln!("eccentricity {e:e} m: TE p-p {pp:e} m (2e = {:e})", 2.0 * e);
    assert!((pp / (2.0 * e) - 1.0).abs() < 0.02, "p-p {pp:e}");
    // Once per revolution: a least-squares fit c + a cos Γ_g + b sin Γ_g leaves a residual far
    // below e (the mesh-frequency ripple of 1 N m on 2e8 N/m is ~0.1 µm).
    let n = te.len() - 1;
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for r in &rows[..n] {
        let (s, co) = r.gear_angle.sin_cos();
        a += 2.0 * r.transmission_error * co / n as f64;
        b += 2.0 * r.transmission_error * s / n as f64;
        c += r.transmission_error / n as f64;
    }
    let amplitude = a.hypot(b);
    let residual = rows[..n]
        .iter()
        .map(|r| {
            let (s, co) = r.gear_angle.sin_cos();
            (r.transmission_error - c - a * co - b * s).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        (amplitude / e - 1.0).abs() < 0.02,
        "amplitude {amplitude:e}"
    );
    assert!(residual < 0.02 * e, "residual {residual:e}");
}

#[test]
fn a_pinion_pitch_deviation_shifts_the_single_contact_te_by_the_accumulated_deviation() {
    let ideal = light(Params::default());
    let mut p = ideal;
    let mut f = [0.0; 20];
    f[5] = 10e-6;
    p.pinion.modification.pitch_deviations = ToothValues::new(&f).unwrap();
    let s = settings(20 * 16 + 1);
    let rows = static_revolutions(&LinearMesh::new(&p, K).unwrap(), &p, &s, 1.0).unwrap();
    let base = static_revolutions(&LinearMesh::new(&ideal, K).unwrap(), &ideal, &s, 1.0).unwrap();
    // F_p,k = Σ_{i=1..k} (f_i − f̄), f̄ = 0.5 µm.
    let mean = 10e-6 / 20.0;
    let fp: Vec<f64> = (0..20)
        .map(|k| (1..=k).map(|i| f[i] - mean).sum::<f64>())
        .collect();
    let cos_a = 20f64.to_radians().cos();
    let (mut checked, mut worst) = (0, 0.0_f64);
    for (r, b) in rows.iter().zip(&base) {
        let loaded: Vec<_> = r.contacts.iter().filter(|c| c.loaded.force > 0.0).collect();
        let base_loaded: Vec<_> = b.contacts.iter().filter(|c| c.loaded.force > 0.0).collect();
        // The same pair alone in both, and no other pair within 1 µm of touching (the step
        // moves the ends of the single-contact zone).
        let near = |cs: &[gearscope::analysis::static_mesh::StaticContact]| {
            cs.iter()
                .filter(|c| c.loaded.contact.overlap > -1e-6)
                .count()
        };
        if loaded.len() != 1
            || base_loaded.len() != 1
            || loaded[0].loaded.contact.pinion_tooth != base_loaded[0].loaded.contact.pinion_tooth
            || near(&r.contacts) != 1
            || near(&b.contacts) != 1
        {
            continue;
        }
        let k = loaded[0].loaded.contact.pinion_tooth as usize;
        let expected = -fp[k] * cos_a;
        let shift = r.transmission_error - b.transmission_error;
        worst = worst.max((shift - expected).abs());
        checked += 1;
    }
    eprintln!("pitch deviation: {checked} single-contact positions, worst error {worst:e} m");
    assert!(checked > 50, "{checked}");
    assert!(worst < 0.2e-6, "worst {worst:e}");
}

/// The paper set with a linear tip relief of `amount` over `length` on both gears.
fn tip_relieved(amount: f64, length: f64) -> Params {
    let mut p = Params::default();
    for m in [&mut p.pinion.modification, &mut p.gear.modification] {
        m.tip_relief = Relief {
            amount,
            roll_length: length,
            shape: ReliefShape::Linear,
        };
    }
    p
}

#[test]
fn a_measured_profile_sampling_a_linear_relief_reproduces_its_te_within_1_percent() {
    let (amount, length) = (20e-6, 5e-3);
    let relieved = tip_relieved(amount, length);
    let kin = gearscope::contact::MeshKinematics::new(&GearPair::new(&relieved)).unwrap();
    let mut measured = Params::default();
    for (profile, m) in [
        (kin.pinion_profile(), &mut measured.pinion.modification),
        (kin.gear_profile(), &mut measured.gear.modification),
    ] {
        let (form, end) = profile.involute_roll_range();
        // Samples every 0.2 mm from the form point, and at the relief start.
        let start = end - length;
        let mut rho: Vec<f64> = (0..)
            .map(|i| form + 0.2e-3 * f64::from(i))
            .take_while(|r| *r < end)
            .collect();
        rho.push(start);
        rho.push(end);
        rho.sort_by(f64::total_cmp);
        rho.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let samples: Vec<(f64, f64)> = rho
            .iter()
            .map(|r| (*r, amount * ((r - start) / length).max(0.0)))
            .collect();
        m.measured_profile = MeasuredProfile::new("sampled.csv", &samples).unwrap();
    }
    let s = settings(121);
    let a = static_mesh(&LinearMesh::new(&relieved, K).unwrap(), &relieved, &s).unwrap();
    let b = static_mesh(&LinearMesh::new(&measured, K).unwrap(), &measured, &s).unwrap();
    let scale = a
        .iter()
        .map(|r| r.transmission_error.abs())
        .fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.transmission_error - y.transmission_error).abs())
        .fold(0.0, f64::max);
    eprintln!("measured vs parametric relief: worst TE difference {worst:e} m of {scale:e} m");
    assert!(worst < 0.01 * scale, "{worst:e} of {scale:e}");
}

/// The TE peak-to-peak of the static analysis with a linear tip relief of `amount` on both gears
/// over the long length (ε − 1) p_b (from the end of single contact to the tip), for each amount.
fn relief_map(
    amounts: &[f64],
    model_of: impl Fn(&Params) -> Box<dyn gearscope::compliance::MeshForceModel>,
) -> Vec<(f64, f64)> {
    let pair = GearPair::new(&Params::default());
    let length = (pair.contact_ratio() - 1.0) * pair.base_pitch();
    let s = settings(61);
    amounts
        .iter()
        .map(|&amount| {
            let p = tip_relieved(amount, length);
            let rows = static_mesh(model_of(&p).as_ref(), &p, &s).unwrap();
            (amount, te_statistics(&rows, &pair, None).0)
        })
        .collect()
}

fn minimum(map: &[(f64, f64)]) -> (f64, f64) {
    map.iter()
        .cloned()
        .fold(map[0], |b, v| if v.1 < b.1 { v } else { b })
}

/// Why the optimum is where it is: in the double-contact zone the two pairs' long reliefs add
/// up to C at every position (one falls along the path as the other rises), so with the
/// double-contact mesh stiffness c_double the deflection there is F_n / c_double + C / 2
/// against F_n / c_single in single contact. The TE steps vanish at
///   C* = 2 F_n (1 / c_single − 1 / c_double),
/// which is the F_n / c_single exactly when c_double = 2 c_single (two equal linear
/// pairs, checked first), and smaller for the FE pair, whose pairs near the tips are softer
/// than at the pitch point (`gearscope stiffness`: c_double = max 3.84e8 against c_single
/// = 2.79e8 N/m, not 5.6e8), so that C* ≈ 0.55 F_n / c_single there.
#[test]
fn a_tip_relief_map_has_its_te_minimum_near_the_single_pair_deflection() {
    let ideal = Params::default();
    let pair = GearPair::new(&ideal);
    let f_n = ideal.drive.brake_torque / pair.gear.base_radius;

    // Linear pairs (c_double = 2 c_single = 2K): the minimum at F_n / K.
    let predicted = f_n / K;
    let amounts: Vec<f64> = (0..=12).map(|i| 0.1 * predicted * f64::from(i)).collect();
    let map = relief_map(&amounts, |p| Box::new(LinearMesh::new(p, K).unwrap()));
    let best = minimum(&map);
    for (c, pp) in &map {
        eprintln!(
            "linear pairs: C_a = {:6.2} µm: TE p-p {:6.3} µm",
            c * 1e6,
            pp * 1e6
        );
    }
    eprintln!(
        "linear pairs: F_n/c_single = {:.2} µm, map minimum at {:.2} µm",
        predicted * 1e6,
        best.0 * 1e6
    );
    // The map's grid is 0.1 F_n/K: the minimum at the grid point nearest F_n/K.
    assert!((best.0 / predicted - 1.0).abs() <= 0.1 + 1e-9, "{map:?}");

    // The FE pair at M_brake, with c_single and c_double as `gearscope stiffness` gives them.
    let fe_settings = gearscope::compliance::ComplianceSettings::default();
    let fe = gearscope::compliance::FeMesh::new(&ideal, &fe_settings).unwrap();
    let c_single =
        gearscope::compliance::stiffness::static_mesh_point(&fe, 0.0, ideal.drive.brake_torque)
            .unwrap()
            .mesh_stiffness;
    let cycle =
        gearscope::compliance::stiffness::mesh_cycle(&fe, ideal.drive.brake_torque, 48).unwrap();
    let (_, _, c_double) = gearscope::compliance::stiffness::stiffness_summary(&cycle);
    let single = f_n / c_single;
    let predicted = 2.0 * f_n * (1.0 / c_single - 1.0 / c_double);
    let amounts: Vec<f64> = (0..=12).map(|i| 0.1 * single * f64::from(i)).collect();
    let map = relief_map(&amounts, |p| {
        Box::new(gearscope::compliance::FeMesh::new(p, &fe_settings).unwrap())
    });
    for (c, pp) in &map {
        eprintln!("FE: C_a = {:6.2} µm: TE p-p {:6.3} µm", c * 1e6, pp * 1e6);
    }
    let best = minimum(&map);
    eprintln!(
        "FE: c_single {c_single:.4e}, c_double {c_double:.4e} N/m; F_n/c_single = {:.2} µm, \
         predicted C* = {:.2} µm, map minimum at {:.2} µm (TE p-p {:.3} µm, unmodified {:.3} µm)",
        single * 1e6,
        predicted * 1e6,
        best.0 * 1e6,
        best.1 * 1e6,
        map[0].1 * 1e6
    );
    assert!((best.0 / predicted - 1.0).abs() <= 0.3, "{map:?}");
    // The relief must cut the unmodified p-p by at least half: without relief the TE steps by
    // F_n (1/c_single − 1/c_double) ≈ 21 µm between the zones, most of the unmodified p-p; the
    // right relief removes that step, leaving the variation of the stiffness within each zone.
    assert!(best.1 < 0.5 * map[0].1, "{map:?}");
}
