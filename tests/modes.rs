//! The simplified eigen-analysis of paper §4 (eqs 33–43).
//!
//! Physics: with constant speeds of the external inertias, a constant mesh spring c along the
//! fixed normal, no friction and no damping, the gear pair on elastic bearings has three coupled
//! modes in the normal direction (eq 41) and two uncoupled ones in the frictional direction
//! (eqs 42–43); with stiff bearings a single torsional mode remains. The paper's values are
//! critical pinion speeds, the natural frequencies divided by z_p.

use gearscope::analysis::modes::{eq41_matrix, modes, normal_direction_matrices, rad_s_to_rpm};
use gearscope::Params;

/// The paper's approximate mesh stiffness [N/m] (§4).
const PAPER_MESH_STIFFNESS: f64 = 3.0e8;

use common::relative_error as rel;

mod common;

#[test]
fn paper_critical_speeds_are_reproduced_within_one_percent() {
    let m = modes(&Params::default(), PAPER_MESH_STIFFNESS).unwrap();
    // The paper prints three significant figures; its c = 3e8 is "approximately" the mean. The
    // issue fixes 1 % as the acceptance tolerance.
    let expected = [
        (m.normal[0], 474.0, "ω_n,1"),
        (m.normal[1], 654.0, "ω_n,2"),
        (m.normal[2], 1695.0, "ω_n,3"),
        (m.pinion_frictional, 571.0, "ω_p,f"),
        (m.gear_frictional, 700.0, "ω_g,f"),
        (m.stiff_bearing, 1315.0, "ω_n,0"),
    ];
    for (computed, paper, name) in expected {
        eprintln!("{name}: computed {computed:.1} rad/s, paper {paper} rad/s");
        // The paper prints its frequencies to three or four digits: 1 % covers the rounding.
        common::assert_relative(name, computed, paper, 0.01);
    }
}

#[test]
fn normal_modes_equal_the_eigenvalues_of_the_eq41_matrix() {
    // Independent route: the eigenvalues of the (non-symmetric) eq 41 matrix, by nalgebra's real
    // Schur form, against the symmetric generalised problem used by `modes`.
    let params = Params::default();
    let zp = f64::from(params.pinion.teeth);
    let m = modes(&params, PAPER_MESH_STIFFNESS).unwrap();
    let a = eq41_matrix(&params, PAPER_MESH_STIFFNESS);
    let mut ev: Vec<f64> = a
        .complex_eigenvalues()
        .iter()
        .map(|z| {
            // The matrix is similar to a symmetric positive definite one: real eigenvalues.
            assert!(z.im.abs() < 1e-9 * z.re.abs(), "complex eigenvalue {z}");
            z.re
        })
        .collect();
    ev.sort_by(f64::total_cmp);
    for (k, lambda) in ev.iter().enumerate() {
        let omega = lambda.sqrt() / zp;
        // Two eigen-solvers in double precision on a well-conditioned 3×3: 1e-9 relative.
        assert!(
            rel(m.normal[k], omega) < 1e-9,
            "{k}: {} vs {omega}",
            m.normal[k]
        );
    }
}

#[test]
fn normal_modes_satisfy_the_generalised_eigenproblem_and_have_a_rigid_mode() {
    // Residual check: det(K − ω² M) = 0 at each returned ω (scaled by the z_p division), and
    // K has the rigid rotation Γ_p g_p = Γ_g g_g as null vector.
    let params = Params::default();
    let zp = f64::from(params.pinion.teeth);
    let (k, mass) = normal_direction_matrices(&params, PAPER_MESH_STIFFNESS);
    let m = modes(&params, PAPER_MESH_STIFFNESS).unwrap();
    let mm = nalgebra::Matrix4::from_diagonal(&nalgebra::Vector4::from(mass));
    for w in m.normal {
        let lambda = (w * zp).powi(2);
        let d = (k - mm * lambda).determinant();
        // Relative to the product of the diagonal magnitudes of K (the scale of the determinant).
        let scale: f64 = (0..4).map(|i| k[(i, i)].abs()).product();
        assert!((d / scale).abs() < 1e-9, "det/scale = {}", d / scale);
    }
    let pair = gearscope::geometry::basic::GearPair::new(&params);
    let rigid = nalgebra::Vector4::new(
        1.0 / pair.pinion.base_radius,
        1.0 / pair.gear.base_radius,
        0.0,
        0.0,
    );
    assert!((k * rigid).norm() < 1e-6 * k.norm() * rigid.norm());
}

#[test]
fn the_lowest_normal_mode_lies_below_the_stiff_bearing_mode_and_the_highest_above() {
    // Paper §4: "The lowest of the three frequencies is lower than the only one received when the
    // bearings were supposed to be stiff." Softening constraints lowers ω_1 (Rayleigh), and the
    // stiff-bearing mode is recovered as the bearing stiffness grows without bound.
    let mut params = Params::default();
    let m = modes(&params, PAPER_MESH_STIFFNESS).unwrap();
    assert!(m.normal[0] < m.stiff_bearing);
    params.pinion.bearing_stiffness = 1e14;
    params.gear.bearing_stiffness = 1e14;
    let stiff = modes(&params, PAPER_MESH_STIFFNESS).unwrap();
    // With c_p, c_g = 1e14 ≫ c the torsional mode is shifted by O(c/c_p) = 3e-6.
    assert!(
        rel(stiff.normal[0], stiff.stiff_bearing) < 1e-4,
        "{} vs {}",
        stiff.normal[0],
        stiff.stiff_bearing
    );
}

#[test]
fn critical_speeds_in_rpm_place_two_normal_modes_inside_the_paper_sweep() {
    let m = modes(&Params::default(), PAPER_MESH_STIFFNESS).unwrap();
    let n1 = rad_s_to_rpm(m.normal[0]);
    let n2 = rad_s_to_rpm(m.normal[1]);
    let n3 = rad_s_to_rpm(m.normal[2]);
    // n = 60 ω / 2π: 474 rad/s ↔ 4526 rpm, 654 ↔ 6245 (1 % as above).
    assert!(
        rel(n1, 4526.0) < 0.01 && rel(n2, 6245.0) < 0.01,
        "{n1} {n2}"
    );
    assert!(n3 > 7000.0 && n3 / 3.0 > 600.0);
    let cs = m.critical_speeds();
    assert!(rel(cs[2].fraction_rpm(3), n3 / 3.0) < 1e-12);
}

#[test]
fn non_positive_mesh_stiffness_is_rejected() {
    assert!(modes(&Params::default(), 0.0).is_err());
    assert!(modes(&Params::default(), f64::NAN).is_err());
}
