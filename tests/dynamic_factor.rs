//! The dynamic factor (analysis::dynamic_factor).
//!
//! - ISO 6336-1 method B's resonance speed n_E1 (from c_γα and the reduced mass) is the
//!   stiff-bearing critical speed of eq 43 (analysis::modes) with the mesh stiffness
//!   c = c_γα · b: two routes to the same resonance, within 0.5 %.
//! - K_v by the standard's formulas for the paper pair (Table 1, accuracy grade 6, K_A = 1, no
//!   tip relief) against a hand calculation written out below, in each speed range.
//! - K_v,sim from sweep rows is the largest dynamic over the largest static tooth force.

use gearscope::analysis::dynamic_factor::{dynamic_factor, iso_method_b, IsoSettings, Regime};
use gearscope::analysis::modes::modes;
use gearscope::analysis::sweep::SweepRow;
use gearscope::Params;

#[test]
fn n_e1_from_c_gamma_alpha_is_the_stiff_bearing_critical_speed_of_eq_43_within_half_a_percent() {
    let params = Params::default();
    let iso = iso_method_b(&params, &IsoSettings::default()).unwrap();
    // c_γα [N/(mm µm)] = 1e9 N/m per metre of face width.
    let c = iso.c_gamma_alpha * 1e9 * params.geometry.face_width;
    let m = modes(&params, c).unwrap();
    let n0 = m.critical_speeds()[5].rpm();
    let rel = (iso.n_e1_rpm / n0 - 1.0).abs();
    eprintln!(
        "n_E1 = {:.1} rpm, ω_n,0 → {n0:.1} rpm ({rel:e})",
        iso.n_e1_rpm
    );
    assert!(rel < 5e-3, "n_E1 {} vs {n0}", iso.n_e1_rpm);
}

/// The hand calculation for the paper pair (z_1 = z_2 = 20, m = 5 mm, α = 20°, x = 0,
/// h_fP = 1.25 m, b = 25 mm, J = 0.0019 kg m², M_brake = 1000 N m), grade 6, K_A = 1:
///
/// ```text
/// q′   = 0.04723 + 0.15551/20 + 0.25791/20           = 0.0679010 mm µm/N
/// c′   = (1/q′) · C_M 0.8 · C_R 1 · C_B 0.975          = 11.4873 N/(mm µm)
///        (C_B = 1 + 0.5 (1.2 − 1.25))
/// ε_α  = (2 √(55² − 46.985²) − 100 sin 20°)/(5 π cos 20°) = 1.55684
/// c_γα = c′ (0.75 ε_α + 0.25)                          = 16.2848 N/(mm µm)
/// r_b  = 50 cos 20° = 46.9846 mm; m* = J/(r_b² b) = 0.0019/(0.0469846² · 25) = 0.034427 kg/mm
/// m_red = m*/2                                          = 0.0172135 kg/mm
/// n_E1 = 30000/(20 π) · √(c_γα/m_red)                  = 14 686 rpm
/// F_t = 1000 N m/0.05 m = 20 000 N; F_t K_A/b = 800 N/mm ≥ 100 → N_S = 0.85
/// f_pt = 0.3 (5 + 0.4 √100 + 4) · 2^{1/2} = 5.51543 µm; f_pb = f_pt cos 20° = 5.18281 µm
/// y_p = 0.075 f_pb = 0.38871 → f_pb,eff = 4.79410 µm
/// f_fα = (2.5 √5 + 0.17 √100 + 0.5) · 2^{1/2} = 11.01697 µm; y_f = 0.82627 → f_f,eff = 10.19070
/// B_p = c′ f_pb,eff/800 = 0.068839; B_f = c′ f_f,eff/800 = 0.146330; B_k = |1 − 0| = 1
/// C_v1…6 = 0.32, 0.34, 0.23, 0.90, 0.47, 0.47 (ε_γ ≤ 2);
/// C_v7 = 0.125 sin(π (ε_γ − 2)) + 0.875 = 0.125 sin(−1.39223) + 0.875 = 0.75199
/// N = 0.5: K_v = 1 + 0.5 (0.32 B_p + 0.34 B_f + 0.23 B_k)  = 1.15089
/// N = 1.0: K_v = 0.32 B_p + 0.34 B_f + 0.90 B_k + 1        = 1.97178
/// N = 2.0: K_v = 0.47 B_p + 0.47 B_f + C_v7                = 0.85312
/// N = 1.3: K_v = K_v(1.5) + (K_v(1.15) − K_v(1.5))/0.35 · 0.2 = 1.49235
/// ```
#[test]
fn k_v_of_method_b_for_the_paper_pair_matches_the_hand_calculation() {
    let params = Params::default();
    let iso = iso_method_b(&params, &IsoSettings::default()).unwrap();
    // The hand values carry 5–6 significant digits: compare to 2e-5 relative.
    let close = |a: f64, b: f64, what: &str| {
        assert!(((a - b) / b).abs() < 2e-5, "{what}: {a} vs hand {b}");
    };
    close(iso.c_prime, 11.4873, "c′");
    close(iso.contact_ratio, 1.55684, "ε_α");
    close(iso.c_gamma_alpha, 16.2848, "c_γα");
    close(iso.reduced_mass_kg_per_mm, 0.0172135, "m_red");
    assert!(
        (iso.n_e1_rpm - 14686.0).abs() < 1.0,
        "n_E1 {}",
        iso.n_e1_rpm
    );
    close(iso.line_load_n_per_mm, 800.0, "F_t K_A/b");
    assert_eq!(iso.n_s, 0.85);
    close(iso.f_pb_um, 5.18281, "f_pb");
    close(iso.f_pb_eff_um, 4.79410, "f_pb,eff");
    close(iso.f_f_alpha_um, 11.01697, "f_fα");
    close(iso.f_f_eff_um, 10.19070, "f_f,eff");
    close(iso.b_p, 0.068839, "B_p");
    close(iso.b_f, 0.146330, "B_f");
    close(iso.b_k, 1.0, "B_k");
    close(iso.c_v[6], 0.75199, "C_v7");
    for (n, regime, kv) in [
        (0.5, Regime::Subcritical, 1.15089),
        (1.0, Regime::MainResonance, 1.97178),
        (1.3, Regime::Intermediate, 1.49235),
        (2.0, Regime::Supercritical, 0.85312),
    ] {
        assert_eq!(iso.regime(n), regime, "N = {n}");
        close(iso.k_v(n), kv, &format!("K_v(N = {n})"));
    }
    // K_v is continuous at N = 1.15 and 1.5 (the intermediate range joins the two).
    assert!((iso.k_v(1.15) - iso.k_v(1.150_000_001)).abs() < 1e-6);
    assert!((iso.k_v(1.5) - iso.k_v(1.499_999_999)).abs() < 1e-6);
}

#[test]
fn a_finer_grade_lowers_the_deviations_by_root_two_per_grade() {
    // The grade is a configuration key (rating.accuracy_grade), read as any other.
    let q5 = gearscope::config::parse("[rating]\naccuracy_grade = 5\n").unwrap();
    let q5 = iso_method_b(&q5, &IsoSettings::default()).unwrap();
    let q6 = iso_method_b(&Params::default(), &IsoSettings::default()).unwrap();
    assert_eq!((q5.accuracy_grade, q6.accuracy_grade), (5, 6));
    assert!((q6.f_pb_um / q5.f_pb_um - 2f64.sqrt()).abs() < 1e-12);
    assert!((q6.f_f_alpha_um / q5.f_f_alpha_um - 2f64.sqrt()).abs() < 1e-12);
    for bad in ["13", "0", "5.5"] {
        let e = gearscope::config::parse(&format!("[rating]\naccuracy_grade = {bad}\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("rating.accuracy_grade") && e.contains("12"),
            "grade {bad}: {e}"
        );
    }
}

#[test]
fn k_v_sim_is_the_largest_dynamic_over_the_largest_static_tooth_force() {
    let params = Params::default();
    let iso = iso_method_b(&params, &IsoSettings::default()).unwrap();
    let row = |rpm: f64, f: f64| SweepRow {
        rpm,
        pinion_normal_pp_n: 0.0,
        pinion_frictional_pp_n: 0.0,
        gear_normal_pp_n: 0.0,
        gear_frictional_pp_n: 0.0,
        max_tooth_force_n: f,
        converged: true,
        cycles: 10,
        mean_rpm: rpm,
        contact_loss_fraction: 0.0,
        min_back_flank_clearance_m: 3e-4,
    };
    let rows = [row(1000.0, 21000.0), row(14686.0, 42000.0)];
    let out = dynamic_factor(&rows, 20000.0, &iso);
    assert!((out[0].kv_sim - 1.05).abs() < 1e-12);
    assert!((out[1].kv_sim - 2.1).abs() < 1e-12);
    assert!((out[1].n_over_n_e1 - 14686.0 / iso.n_e1_rpm).abs() < 1e-12);
    assert_eq!(out[1].regime, Regime::MainResonance);
    assert_eq!(out[0].kv_iso, iso.k_v(1000.0 / iso.n_e1_rpm));
}
