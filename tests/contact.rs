//! Contact kinematics (paper §2, eqs 1–17) against closed forms and the paper's own equations.
//!
//! Physics stated: two rigid involute gears turned at the kinematic ratio touch with zero overlap
//! along the straight line of action; an extra rotation Δ of the pinion penetrates by g_p Δ; a
//! centre-distance increase Δa opens the mesh by Δa sin α_0; the overlap is C¹ where contact moves
//! from the involute onto the rounded tip; the pinion-tip case is the gear-tip case of the pair
//! with the gears swapped (rotated by π about the midpoint of the centres).

use gearscope::contact::{
    back_flank_clearance, find_contacts, BearingDeflection, Contact, ContactKind, MeshKinematics,
};
use gearscope::geometry::GearPair;
use gearscope::scene::{gear_pose, pinion_pose};
use gearscope::Params;

use common::paper;

mod common;

/// z = 17 / 43, x = 0.3 / −0.1.
fn shifted() -> Params {
    let mut p = Params::default();
    p.pinion.teeth = 17;
    p.pinion.profile_shift = 0.3;
    p.gear.teeth = 43;
    p.gear.profile_shift = -0.1;
    p
}

fn kin(params: &Params) -> MeshKinematics {
    MeshKinematics::new(&GearPair::new(params)).unwrap()
}

fn contacts(
    k: &MeshKinematics,
    gamma_p: f64,
    gamma_g: f64,
    d: &BearingDeflection,
    margin: f64,
) -> Vec<Contact> {
    let mut out = Vec::with_capacity(8);
    find_contacts(k, gamma_p, gamma_g, d, margin, &mut out);
    out
}

/// The contact of pinion tooth 0 with gear tooth 0, if reported.
fn pair0(
    k: &MeshKinematics,
    gamma_p: f64,
    gamma_g: f64,
    d: &BearingDeflection,
    margin: f64,
) -> Option<Contact> {
    contacts(k, gamma_p, gamma_g, d, margin)
        .into_iter()
        .find(|c| c.pinion_tooth == 0 && c.gear_tooth == 0)
}

const NONE: BearingDeflection = BearingDeflection {
    pinion_x: 0.0,
    pinion_y: 0.0,
    gear_x: 0.0,
    gear_y: 0.0,
};

#[test]
fn rigid_kinematic_rotation_gives_zero_involute_overlap_at_any_angle() {
    // δ = ρ_p + ρ_g − L is a difference of lengths ~30 mm: rounding ≈ 1e-17 m per term; angles up
    // to 1e4 rad are reduced by whole tooth pitches first, so 1e-12 m holds with margin.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let mut involute = 0;
        for i in 0..2000 {
            let gamma_p = -30.0 + 0.0317 * f64::from(i) + if i % 3 == 0 { 1.0e4 } else { 0.0 };
            let out = contacts(&k, gamma_p, k.rigid_gear_angle(gamma_p), &NONE, 1e-3);
            assert!(!out.is_empty(), "no contact at Γ_p = {gamma_p}");
            for c in &out {
                match c.kind {
                    ContactKind::InvoluteInvolute => {
                        involute += 1;
                        assert!(
                            c.overlap.abs() < 1e-12,
                            "δ = {} at Γ_p = {gamma_p}",
                            c.overlap
                        );
                    }
                    // A rounded corner lies inside the sharp one: it cannot touch at rigid.
                    _ => assert!(c.overlap <= 1e-15, "tip δ = {} at {gamma_p}", c.overlap),
                }
            }
        }
        assert!(involute > 2000);
    }
}

#[test]
fn an_extra_pinion_rotation_penetrates_by_base_radius_times_the_angle() {
    // Involute property: δ = g_p Δ exactly (not only to small-angle order) while on the involutes.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let gpb = k.pair().pinion.base_radius;
        for delta in [1e-6, 1e-4, 5e-4] {
            for i in 0..50 {
                let gamma_p = -0.2 + 0.008 * f64::from(i);
                for c in contacts(
                    &k,
                    gamma_p + delta,
                    k.rigid_gear_angle(gamma_p),
                    &NONE,
                    1e-3,
                ) {
                    if c.kind == ContactKind::InvoluteInvolute {
                        assert!(
                            (c.overlap - gpb * delta).abs() < 1e-12,
                            "{} vs {}",
                            c.overlap,
                            gpb * delta
                        );
                    }
                }
            }
        }
    }
}

/// Bisection for the pinion angle where pair (0, 0) changes from `inside` to not.
fn switch_angle(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> bool) -> f64 {
    assert!(f(lo) != f(hi), "bracket does not hold a switch");
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) == flo {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn overlap_and_its_derivative_are_continuous_where_contact_moves_onto_the_tip_rounding() {
    // Loaded path Γ_g = Γ_p z_p/z_g − Δ: on the involutes δ = g_g Δ is constant (dδ/dΓ_p = 0);
    // on the rounding it bends away quadratically. The one-sided difference quotients at the
    // switch must agree to O(h) (C¹, not C²): we check the jump shrinks in proportion to h and is
    // far below the slope scale g_p.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let delta = 2e-4;
        let gp_base = k.pair().pinion.base_radius;
        let d = |t: f64| {
            pair0(&k, t, k.rigid_gear_angle(t) - delta, &NONE, 1e-3).map(|c| (c.kind, c.overlap))
        };
        for (tip, lo, hi) in [
            (ContactKind::PinionTipOnGearFlank, 0.0, 0.5),
            (ContactKind::GearTipOnPinionFlank, -0.5, 0.0),
        ] {
            let on_involute = |t: f64| {
                d(t).map(|(kind, _)| kind == ContactKind::InvoluteInvolute)
                    .unwrap_or(false)
            };
            let is_tip = |t: f64| d(t).map(|(kind, _)| kind == tip).unwrap_or(false);
            let t0 = switch_angle(lo, hi, on_involute);
            let dir = if is_tip(t0 + 1e-9) { 1.0 } else { -1.0 };
            assert!(
                is_tip(t0 + dir * 1e-9) && on_involute(t0 - dir * 1e-9),
                "{tip:?}"
            );
            let at = |t: f64| d(t).unwrap().1;
            let jump = |h: f64| {
                let d_tip = (at(t0 + dir * h) - at(t0)) / h;
                let d_inv = (at(t0) - at(t0 - dir * h)) / h;
                (d_tip - d_inv).abs()
            };
            // Value continuity: both sides 1e-12 rad from the switch agree to 1e-15 m.
            assert!((at(t0 + 1e-12) - at(t0 - 1e-12)).abs() < 1e-15);
            let (j1, j2) = (jump(1e-6), jump(1e-5));
            println!("{tip:?} at Γ_p = {t0:.9} rad: dδ/dΓ_p jump {j2:.3e} m (h = 1e-5), {j1:.3e} m (h = 1e-6)");
            assert!(j1 < 1e-3 * gp_base, "{tip:?}: jump {j1} at h = 1e-6");
            assert!(
                j1 < 0.2 * j2,
                "{tip:?}: jump does not shrink with h: {j1} vs {j2}"
            );
        }
    }
}

#[test]
fn rigid_path_of_contact_is_the_closed_form_length_less_the_tip_rounding_loss() {
    // Closed form: sharp tips give ε·p_b = √(R_p² − g_p²) + √(R_g² − g_g²) − a_0 sin α_0; the
    // roundings end the involutes at ρ_e = r + g tan γ (eq 7), cutting ρ_tip − ρ_e per gear.
    // The path is measured by bisection on "pair (0, 0) overlaps ≥ −θ" under rigid motion. Past
    // the switch the rounding recedes quadratically, so the threshold lengthens the path by
    // c·√θ; Richardson extrapolation from θ = 1e-14 and 4e-14 m (L₀ = 2 L(θ) − L(4θ)) removes
    // that term; what remains (O(θ), bisection to 1e-15 rad) is below 1e-10 m.
    for params in [paper(), shifted()] {
        let pair = GearPair::new(&params);
        let k = MeshKinematics::new(&pair).unwrap();
        let path = |theta: f64| {
            let touches = |t: f64| {
                pair0(&k, t, k.rigid_gear_angle(t), &NONE, 1e-3)
                    .map(|c| c.overlap >= -theta)
                    .unwrap_or(false)
            };
            let start = switch_angle(-0.6, 0.0, touches);
            let end = switch_angle(0.0, 0.6, touches);
            pair.pinion.base_radius * (end - start)
        };
        let (l1, l4) = (path(1e-14), path(4e-14));
        let measured = 2.0 * l1 - l4;
        let loss = |g: &gearscope::geometry::GearGeometry| {
            let r = g.tip_rounding_radius;
            let gamma = (g.base_radius / (g.tip_radius - r)).acos();
            (g.tip_radius.powi(2) - g.base_radius.powi(2)).sqrt()
                - (r + g.base_radius * gamma.tan())
        };
        let sharp = pair.contact_ratio() * pair.base_pitch();
        let expected = sharp - loss(&pair.pinion) - loss(&pair.gear);
        println!(
            "z = {}/{}: path {:.6} mm, sharp ε·p_b {:.6} mm, the roundings shorten it by {:.6} mm \
             (ε {:.4} → {:.4})",
            pair.pinion.teeth,
            pair.gear.teeth,
            measured * 1e3,
            sharp * 1e3,
            (sharp - measured) * 1e3,
            pair.contact_ratio(),
            measured / pair.base_pitch()
        );
        assert!(
            (measured - expected).abs() < 1e-10,
            "{measured} vs {expected} ({l1}, {l4})"
        );
        let ap = k.active_path();
        assert!(
            (ap.length() - expected).abs() < 1e-12 && (ap.length_sharp() - sharp).abs() < 1e-12
        );
    }
}

#[test]
fn a_centre_distance_increase_opens_the_mesh_by_its_projection_on_the_normal() {
    // δ(a_0 + Δa) = δ(a_0) − Δa sin α_0 − Δa² cos²α_0 / (2 a_0 sin α_0) + O(Δa³/a_0²): the
    // first-order term is the requirement; with the second-order term (1.3e-11 m at Δa = 1 µm)
    // the remainder is < 1e-16 m, so 1e-14 m tests both.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let (s, co) = k.pair().working_pressure_angle.sin_cos();
        let a0 = k.pair().center_distance;
        let da = 1e-6;
        for split in [[1.0, 0.0], [0.0, 1.0], [0.3, 0.7]] {
            let d = BearingDeflection {
                pinion_y: split[0] * da,
                gear_y: split[1] * da,
                ..NONE
            };
            for i in 0..40 {
                let gamma_p = -0.2 + 0.01 * f64::from(i);
                let gamma_g = k.rigid_gear_angle(gamma_p) - 1e-4;
                let before = contacts(&k, gamma_p, gamma_g, &NONE, 1e-3);
                let after = contacts(&k, gamma_p, gamma_g, &d, 1e-3);
                for c in before
                    .iter()
                    .filter(|c| c.kind == ContactKind::InvoluteInvolute)
                {
                    let c2 = after
                        .iter()
                        .find(|x| x.pinion_tooth == c.pinion_tooth)
                        .unwrap();
                    assert!(c2.kind == ContactKind::InvoluteInvolute);
                    let first = -da * s;
                    let second = -da * da * co * co / (2.0 * a0 * s);
                    let change = c2.overlap - c.overlap;
                    assert!((change - first).abs() < 2e-11, "{change} vs {first}");
                    assert!(
                        (change - first - second).abs() < 1e-14,
                        "{change} vs {}",
                        first + second
                    );
                    assert!((c2.center_distance - k.pair().center_distance - da).abs() < 1e-15);
                }
            }
        }
    }
}

/// The pair with pinion and gear exchanged.
fn swapped(p: &Params) -> Params {
    let mut q = *p;
    std::mem::swap(&mut q.pinion, &mut q.gear);
    q
}

#[test]
fn the_gear_tip_case_is_the_pinion_tip_case_with_the_gears_swapped() {
    // Rotating the world by π about (a_0/2, 0) maps pair A onto pair B (gears swapped): B's pinion
    // is A's gear at Γ_p^B = −Γ_g^A, B's gear is A's pinion at Γ_g^B = −Γ_p^A, bearing frames map
    // onto bearing frames (B's pinion deflection = A's gear deflection), tooth k ↦ tooth −k, and
    // the force direction on the driven member is unchanged. Same formulas evaluated through the
    // other branch: agreement to rounding (1e-13 m, 1e-12 rad).
    let a = shifted();
    let b = swapped(&a);
    let (ka, kb) = (kin(&a), kin(&b));
    let a0 = ka.pair().center_distance;
    assert!((kb.pair().center_distance - a0).abs() < 1e-15);
    let mut seen = [false; 3];
    for i in 0..400 {
        let t = -0.5 + 0.0025 * f64::from(i);
        let da = BearingDeflection {
            pinion_x: 3e-6,
            pinion_y: -2e-6,
            gear_x: -1e-6,
            gear_y: 4e-6,
        };
        let db = BearingDeflection {
            pinion_x: da.gear_x,
            pinion_y: da.gear_y,
            gear_x: da.pinion_x,
            gear_y: da.pinion_y,
        };
        let (gpa, gga) = (t, ka.rigid_gear_angle(t) - 1e-4);
        let ca = contacts(&ka, gpa, gga, &da, 1e-4);
        let cb = contacts(&kb, -gga, -gpa, &db, 1e-4);
        assert_eq!(ca.len(), cb.len(), "at t = {t}");
        for x in &ca {
            let zb_p = kb.pair().pinion.teeth as i32;
            let zb_g = kb.pair().gear.teeth as i32;
            let y = cb
                .iter()
                .find(|y| {
                    y.pinion_tooth == (-x.gear_tooth).rem_euclid(zb_p)
                        && y.gear_tooth == (-x.pinion_tooth).rem_euclid(zb_g)
                })
                .unwrap_or_else(|| panic!("no partner for {x:?}"));
            let kind = match x.kind {
                ContactKind::InvoluteInvolute => {
                    seen[0] = true;
                    ContactKind::InvoluteInvolute
                }
                ContactKind::PinionTipOnGearFlank => {
                    seen[1] = true;
                    ContactKind::GearTipOnPinionFlank
                }
                ContactKind::GearTipOnPinionFlank => {
                    seen[2] = true;
                    ContactKind::PinionTipOnGearFlank
                }
            };
            assert_eq!(y.kind, kind);
            let close = |u: f64, v: f64| (u - v).abs() < 1e-12;
            assert!(
                (x.overlap - y.overlap).abs() < 1e-13,
                "{} vs {}",
                x.overlap,
                y.overlap
            );
            assert!(close(x.normal_angle, y.normal_angle) && close(x.tau, y.tau));
            assert!(close(x.lever_arm_normal_pinion, y.lever_arm_normal_gear));
            assert!(close(x.lever_arm_normal_gear, y.lever_arm_normal_pinion));
            assert!(close(
                x.lever_arm_friction_pinion,
                y.lever_arm_friction_gear
            ));
            assert!(close(
                x.lever_arm_friction_gear,
                y.lever_arm_friction_pinion
            ));
            assert!(close(x.flank_pinion, y.flank_gear) && close(x.flank_gear, y.flank_pinion));
            assert!(close(x.curvature_radius_pinion, y.curvature_radius_gear));
            assert!(close(x.normal[0], y.normal[0]) && close(x.normal[1], y.normal[1]));
            assert!(close(a0 - x.point_gear[0], y.point_pinion[0]));
            assert!(close(-x.point_gear[1], y.point_pinion[1]));
        }
    }
    assert!(seen.iter().all(|s| *s), "not every kind met: {seen:?}");
}

#[test]
fn pinion_tip_contact_agrees_with_the_papers_equations_7_to_17() {
    // Eqs 7–17 evaluated literally (identical gears as in the paper, τ ≠ 0 from the bearings).
    let params = paper();
    let k = kin(&params);
    let pair = *k.pair();
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let r = pair.pinion.tip_rounding_radius;
    let rt = pair.pinion.tip_radius;
    let a0 = pair.working_pressure_angle;
    let d = BearingDeflection {
        pinion_x: 4e-6,
        pinion_y: 3e-6,
        gear_x: 2e-6,
        gear_y: 5e-6,
    };
    let mut checked = 0;
    for i in 0..800 {
        let gamma_p = 0.05 + 0.00025 * f64::from(i);
        let gamma_g = k.rigid_gear_angle(gamma_p) - 1e-4;
        let Some(c) = pair0(&k, gamma_p, gamma_g, &d, 1e-3) else {
            continue;
        };
        if c.kind != ContactKind::PinionTipOnGearFlank {
            continue;
        }
        let a = (d.pinion_x + d.gear_x).hypot(pair.center_distance + d.pinion_y + d.gear_y); // 1
        let tau = ((d.pinion_x + d.gear_x) / a).asin(); // 2
        let gamma_pp = (g_p / (rt - r)).acos(); // 7
        let gamma = gamma_pp.tan() + r / g_p - a0.tan() + a0 - gamma_pp; // 8
        let kappa_p = gamma_p - gamma; // 9
        let (sk, ck) = (kappa_p + tau).sin_cos();
        let kappa_g = ((rt - r) * sk).atan2(a - (rt - r) * ck) + tau; // 10
        let gamma_g_ =
            (g_g / ((rt - r).powi(2) * sk * sk + (a - (rt - r) * ck).powi(2)).sqrt()).acos(); // 11
        let alpha = kappa_g + gamma_g_ - tau; // 12
        let h_gn = g_g; // 13
        let h_pn = a * alpha.cos() - h_gn; // 14
        let delta = g_g * (gamma_g_ + kappa_g + a0.tan() - a0 - gamma_g - gamma_g_.tan()) + r; // 15
        let h_gf = g_g * gamma_g_.tan() - r + delta; // 16
        let h_pf = h_pn * (alpha + kappa_p + tau).tan() + r; // 17
        let close = |x: f64, y: f64, what: &str| {
            assert!(
                (x - y).abs() < 1e-12,
                "{what}: {x} vs {y} at Γ_p = {gamma_p}"
            )
        };
        close(c.center_distance, a, "a");
        close(c.tau, tau, "τ");
        close(c.normal_angle, alpha, "α");
        close(c.overlap, delta, "δ");
        close(c.lever_arm_normal_gear, h_gn, "h_g,n");
        close(c.lever_arm_normal_pinion, h_pn, "h_p,n");
        close(c.lever_arm_friction_gear, h_gf, "h_g,f");
        close(c.lever_arm_friction_pinion, h_pf, "h_p,f");
        checked += 1;
    }
    assert!(checked > 10, "only {checked} tip contacts");
}

#[test]
fn involute_contact_agrees_with_the_papers_equations_1_to_6() {
    let params = shifted();
    let k = kin(&params);
    let pair = *k.pair();
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let a0 = pair.working_pressure_angle;
    let d = BearingDeflection {
        pinion_x: -4e-6,
        pinion_y: 3e-6,
        gear_x: 7e-6,
        gear_y: -5e-6,
    };
    for i in 0..50 {
        let gamma_p = -0.1 + 0.004 * f64::from(i);
        let gamma_g = k.rigid_gear_angle(gamma_p) - 1e-4;
        let c = pair0(&k, gamma_p, gamma_g, &d, 1e-3).unwrap();
        assert_eq!(c.kind, ContactKind::InvoluteInvolute);
        let a = (d.pinion_x + d.gear_x).hypot(pair.center_distance + d.pinion_y + d.gear_y); // 1
        let tau = ((d.pinion_x + d.gear_x) / a).asin(); // 2
        let alpha = ((g_p + g_g) / a).acos(); // 5
        let h_pf = g_p * (a0.tan() + gamma_p + alpha + tau - a0); // 3
        let h_gf = g_g * (a0.tan() - gamma_g + alpha + tau - a0); // 4
        let delta = h_pf + h_gf - (g_p + g_g) * alpha.tan(); // 6
        for (x, y) in [
            (c.tau, tau),
            (c.normal_angle, alpha),
            (c.lever_arm_friction_pinion, h_pf),
            (c.lever_arm_friction_gear, h_gf),
            (c.overlap, delta),
            (c.lever_arm_normal_pinion, g_p),
            (c.lever_arm_normal_gear, g_g),
            (c.curvature_radius_pinion, h_pf),
            (c.curvature_radius_gear, h_gf),
        ] {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
    }
}

#[test]
fn contact_points_lie_on_both_posed_flanks_and_are_overlap_apart_along_the_normal() {
    // X_g − X_p = −δ n; X_p is the pinion's flank point at `flank_pinion` under the pinion's pose,
    // with outward normal n; X_g the gear's at `flank_gear` with outward normal −n. At rigid
    // positions (δ = 0) the two coincide.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let d = BearingDeflection {
            pinion_x: 2e-6,
            pinion_y: -3e-6,
            gear_x: 1e-6,
            gear_y: 2e-6,
        };
        for (load, defl) in [(0.0, NONE), (1e-4, d)] {
            for i in 0..300 {
                let g_p = -0.6 + 0.004 * f64::from(i) + 250.0;
                let g_g = k.rigid_gear_angle(g_p) - load;
                let pp = pinion_pose(&k, g_p, &defl);
                let pg = gear_pose(&k, g_g, &defl);
                for c in contacts(&k, g_p, g_g, &defl, 1e-4) {
                    let dx = [
                        c.point_gear[0] - c.point_pinion[0],
                        c.point_gear[1] - c.point_pinion[1],
                    ];
                    assert!((dx[0] + c.overlap * c.normal[0]).abs() < 1e-14);
                    assert!((dx[1] + c.overlap * c.normal[1]).abs() < 1e-14);
                    if load == 0.0 && c.kind == ContactKind::InvoluteInvolute {
                        assert!(dx[0].hypot(dx[1]) < 1e-12);
                    }
                    let fp = k
                        .pinion_profile()
                        .flank_point(c.pinion_tooth, c.flank_pinion);
                    let fg = k.gear_profile().flank_point(c.gear_tooth, c.flank_gear);
                    let xp = pp.apply(fp.position);
                    let xg = pg.apply(fg.position);
                    let rot = |p: &gearscope::scene::Pose, v: [f64; 2]| {
                        let (s, cs) = p.angle.sin_cos();
                        [cs * v[0] - s * v[1], s * v[0] + cs * v[1]]
                    };
                    let np = rot(&pp, fp.normal);
                    let ng = rot(&pg, fg.normal);
                    // 1e-12 m: flank coordinates are s = ρ²/(2g) and back ρ = √(2 g s).
                    assert!(
                        (xp[0] - c.point_pinion[0]).hypot(xp[1] - c.point_pinion[1]) < 1e-12,
                        "{c:?}"
                    );
                    assert!(
                        (xg[0] - c.point_gear[0]).hypot(xg[1] - c.point_gear[1]) < 1e-12,
                        "{c:?}"
                    );
                    assert!((np[0] - c.normal[0]).hypot(np[1] - c.normal[1]) < 1e-9);
                    assert!((ng[0] + c.normal[0]).hypot(ng[1] + c.normal[1]) < 1e-9);
                    assert!((fp.curvature_radius - c.curvature_radius_pinion).abs() < 1e-12);
                    // The normal is the eq-level slope: n = (sin(α+τ), cos(α+τ)); the normal lever
                    // arms are the distances of the deflected centres from the normal line.
                    let (sn, cn) = (c.normal_angle + c.tau).sin_cos();
                    assert!((c.normal[0] - sn).abs() < 1e-15 && (c.normal[1] - cn).abs() < 1e-15);
                    let dist = |o: [f64; 2], x: [f64; 2]| (x[0] - o[0]) * cn - (x[1] - o[1]) * sn;
                    assert!(
                        (dist(pp.centre, c.point_pinion) - c.lever_arm_normal_pinion).abs() < 1e-15
                    );
                    assert!(
                        (-dist(pg.centre, c.point_gear) - c.lever_arm_normal_gear).abs() < 1e-15
                    );
                    assert!((fg.curvature_radius - c.curvature_radius_gear).abs() < 1e-12);
                }
            }
        }
    }
}

#[test]
fn back_flank_clearance_is_the_normal_backlash_at_rest_and_closes_linearly() {
    // Rigid, undeflected: the back-flank gap along the back line of action is j_n (paper:
    // 0.0725 m = 0.3625 mm). Turning the gear ahead by Δ closes it by g_g Δ (involute property).
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let jn = params.geometry.normal_backlash;
        let g_g = k.pair().gear.base_radius;
        for i in 0..100 {
            let g_p = -2.0 + 0.04 * f64::from(i);
            let rigid = k.rigid_gear_angle(g_p);
            let c0 = back_flank_clearance(&k, g_p, rigid, &NONE);
            assert!((c0 - jn).abs() < 1e-12, "{c0} vs {jn}");
            let c1 = back_flank_clearance(&k, g_p, rigid + 2.0 * jn / g_g, &NONE);
            assert!((c1 + jn).abs() < 1e-12, "{c1}");
        }
    }
}

#[test]
fn the_search_does_not_allocate_when_the_buffer_has_capacity() {
    let k = kin(&paper());
    let mut out = Vec::with_capacity(8);
    let ptr = out.as_ptr();
    for i in 0..100 {
        let g_p = 0.01 * f64::from(i);
        find_contacts(&k, g_p, k.rigid_gear_angle(g_p), &NONE, 1e-4, &mut out);
        assert!(out.len() <= 3);
    }
    assert_eq!(out.as_ptr(), ptr);
    assert_eq!(out.capacity(), 8);
}

#[test]
fn the_rest_angle_of_the_tip_rounding_centre_is_eq_8() {
    // Eq 8 (closed form from γ_p, r, α_0) against the rounding centre of the built profile, which
    // comes from the tooth thickness and the involute (an independent route).
    use gearscope::geometry::Member;
    for params in [paper(), shifted()] {
        let k = kin(&params);
        // Polar angles about each gear's own centre, in the world-aligned local frame at Γ = 0.
        for (member, prof) in [
            (Member::Pinion, k.pinion_profile()),
            (Member::Gear, k.gear_profile()),
        ] {
            let gamma = k.tip_rounding_rest_angle(member);
            let q = prof.tip_rounding_centre();
            let turn = prof.tooth_angle(0);
            let (s, c) = turn.sin_cos();
            let q = [c * q[0] - s * q[1], s * q[0] + c * q[1]];
            let angle = q[1].atan2(q[0]);
            let expected = match member {
                Member::Pinion => -gamma,
                Member::Gear => std::f64::consts::PI - gamma,
            };
            let pi = std::f64::consts::PI;
            let diff = (angle - expected + pi).rem_euclid(2.0 * pi) - pi;
            assert!(diff.abs() < 1e-14, "{member:?}: {angle} vs {expected}");
        }
    }
}

#[test]
fn bearing_frame_forces_of_eqs_26_to_29_point_along_the_contact_normal() {
    // Eqs 26–29: the tooth force F acts as (−F cos(α+τ), F sin(α+τ)) in *both* bearing frames;
    // mapped to the world it must be −F n on the pinion and +F n on the gear.
    use gearscope::contact::{bearing_to_world, world_to_bearing};
    use gearscope::geometry::Member;
    let k = kin(&shifted());
    let d = BearingDeflection {
        pinion_x: 5e-6,
        pinion_y: -2e-6,
        gear_x: 3e-6,
        gear_y: 1e-6,
    };
    let mut n_checked = 0;
    for i in 0..100 {
        let g_p = -0.3 + 0.006 * f64::from(i);
        for c in contacts(&k, g_p, k.rigid_gear_angle(g_p) - 1e-4, &d, 1e-5) {
            let ang = c.normal_angle + c.tau;
            let fb = (-ang.cos(), ang.sin());
            let on_pinion = bearing_to_world(Member::Pinion, fb.0, fb.1);
            let on_gear = bearing_to_world(Member::Gear, fb.0, fb.1);
            assert!(
                (on_pinion[0] + c.normal[0]).abs() < 1e-15
                    && (on_pinion[1] + c.normal[1]).abs() < 1e-15
            );
            assert!(
                (on_gear[0] - c.normal[0]).abs() < 1e-15
                    && (on_gear[1] - c.normal[1]).abs() < 1e-15
            );
            for m in [Member::Pinion, Member::Gear] {
                let (x, y) = world_to_bearing(m, bearing_to_world(m, fb.0, fb.1));
                assert!((x - fb.0).abs() < 1e-16 && (y - fb.1).abs() < 1e-16);
            }
            n_checked += 1;
        }
    }
    assert!(n_checked > 100);
}

#[test]
fn the_static_scene_carries_the_line_of_action_and_the_sharp_tip_path_of_contact() {
    // |T_p T_g| = a_0 sin α_0 and the path between the tip circles is ε·p_b (closed form in
    // basic.rs); both along (sin α_0, cos α_0).
    use gearscope::contact::distance_from_line_of_action;
    use gearscope::scene::scene_static;
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let pair = *k.pair();
        let sc = scene_static(&k, 1e-3);
        let len = |s: [[f64; 2]; 2]| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]);
        let a0 = pair.working_pressure_angle;
        assert!((len(sc.line_of_action) - pair.center_distance * a0.sin()).abs() < 1e-15);
        assert!((len(sc.path_of_contact) - pair.contact_ratio() * pair.base_pitch()).abs() < 1e-15);
        for p in sc.path_of_contact {
            assert!(distance_from_line_of_action(k.pair(), p).abs() < 1e-16);
        }
        // The pitch point lies on the line; a point 1 mm along (cos α_0, −sin α_0) is +1 mm off.
        let rw = pair.pinion.working_pitch_radius();
        assert!(distance_from_line_of_action(k.pair(), [rw, 0.0]).abs() < 1e-16);
        let off = [rw + 1e-3 * a0.cos(), -1e-3 * a0.sin()];
        assert!((distance_from_line_of_action(k.pair(), off) - 1e-3).abs() < 1e-15);
        assert_eq!(sc.pinion_teeth, pair.pinion.teeth);
        assert!(sc.pinion_outline.len() > 10 * pair.pinion.teeth as usize);
    }
}

#[test]
fn tooth_boundaries_run_from_space_middle_to_space_middle_and_tile_the_outline() {
    use gearscope::geometry::ToothProfile;
    let pair = GearPair::new(&shifted());
    for g in [pair.pinion, pair.gear] {
        let prof = ToothProfile::new(&g).unwrap();
        let outline = prof.gear_outline(0.5e-3);
        let b = prof.tooth_boundary(3, 0.5e-3);
        let half = std::f64::consts::PI / f64::from(g.teeth);
        let ends = [b[0], b[b.len() - 1]];
        let centre = prof.tooth_angle(3);
        for (p, sign) in ends.iter().zip([-1.0, 1.0]) {
            assert!((p[0].hypot(p[1]) - g.root_radius).abs() < 1e-15);
            let pi = std::f64::consts::PI;
            let rel = (p[1].atan2(p[0]) - centre - sign * half + pi).rem_euclid(2.0 * pi) - pi;
            assert!(rel.abs() < 1e-12, "{rel}");
        }
        // z boundaries (minus their shared end points) are exactly the outline's point count.
        assert_eq!(outline.len(), g.teeth as usize * (b.len() - 1));
        // Every boundary point is an outline point (same construction, turned by whole pitches).
        for p in &b {
            let nearest = outline
                .iter()
                .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-12);
        }
    }
}

#[test]
fn back_flank_contacts_of_the_mirrored_pair_come_back_on_the_back_line_of_action() {
    // Rigid, undeflected, the gear turned ahead by (j_n + e)/g_g: the back flanks overlap by e.
    // Seen through the mirror and mapped back, each involute contact must lie on the back line
    // of action (the working one mirrored in the line of centres), with the normal
    // (sin α_0, −cos α_0), lever arms −g_p, −g_g (the force turns the pinion forward and holds
    // the gear back), and the tooth indices of real teeth: one pitch further on, both indices
    // fall by one.
    for params in [paper(), shifted()] {
        let k = kin(&params);
        let pair = *k.pair();
        let (gp_base, gg_base) = (pair.pinion.base_radius, pair.gear.base_radius);
        let alpha0 = pair.working_pressure_angle;
        let e = 20e-6;
        let ahead = (params.geometry.normal_backlash + e) / gg_base;
        let pitch = std::f64::consts::TAU / f64::from(params.pinion.teeth);
        let mut previous: Option<(i32, i32)> = None;
        for step in 0..3 {
            let g_p = 0.3 * pitch + f64::from(step) * pitch;
            let g_g = k.rigid_gear_angle(g_p) + ahead;
            let m = k.back_flank_mirror(g_p, g_g, &NONE);
            let mut out = Vec::new();
            find_contacts(
                &k,
                m.gamma_pinion,
                m.gamma_gear,
                &m.deflection,
                1e-4,
                &mut out,
            );
            let back: Vec<Contact> = out
                .iter()
                .filter(|c| c.kind == ContactKind::InvoluteInvolute && c.overlap > 0.0)
                .map(|c| m.to_world(c))
                .collect();
            assert!(!back.is_empty(), "no back-flank contact at Γp = {g_p}");
            for c in &back {
                assert!((c.overlap - e).abs() < 1e-9, "overlap {}", c.overlap);
                assert!((c.normal[0] - alpha0.sin()).abs() < 1e-9);
                assert!((c.normal[1] + alpha0.cos()).abs() < 1e-9);
                assert!((c.lever_arm_normal_pinion + gp_base).abs() < 1e-9);
                assert!((c.lever_arm_normal_gear + gg_base).abs() < 1e-9);
                // n = (sin(α+τ), cos(α+τ)) still describes the normal.
                let t = c.normal_angle + c.tau;
                assert!(
                    (t.sin() - c.normal[0]).abs() < 1e-12 && (t.cos() - c.normal[1]).abs() < 1e-12
                );
                // On the back line of action, the working one mirrored in the line of
                // centres: the working line is p · (cos α_0, −sin α_0) = g_p, so the back one is
                // p · (cos α_0, sin α_0) = g_p.
                let p = c.point_pinion;
                assert!((p[0] * alpha0.cos() + p[1] * alpha0.sin() - gp_base).abs() < 1e-9);
                // The scene frame measures its distance from that back line, flagged.
                let frame = gearscope::scene::back_flank_contact_frame(&pair, c, 1.0);
                assert!(frame.back_flank && frame.distance_from_line_of_action.abs() < 1e-9);
            }
            let first = back
                .iter()
                .min_by_key(|c| c.pinion_tooth)
                .map(|c| (c.pinion_tooth, c.gear_tooth))
                .unwrap();
            if let Some((p0, g0)) = previous {
                let zp = params.pinion.teeth as i32;
                let zg = params.gear.teeth as i32;
                // The same place one pitch on holds the teeth numbered one less.
                assert!(
                    back.iter()
                        .any(|c| c.pinion_tooth == (p0 - 1).rem_euclid(zp)
                            && c.gear_tooth == (g0 - 1).rem_euclid(zg)),
                    "{first:?} after {:?}",
                    (p0, g0)
                );
            }
            previous = Some(first);
        }
    }
}
