//! Geometry of one rack-generated gear against closed forms.
//!
//! Every number is checked against an independent value: the textbook formulas for radii and
//! thickness, the involute function tan α − α, arc lengths measured on fine polylines, and the
//! tangency conditions that the rack generation and the tip rounding must satisfy.

use gearscope::geometry::involute::inv;
use gearscope::geometry::{GearPair, Member, ToothProfile};
use gearscope::Params;

use common::paper_pair as paper;

mod common;

/// z = 17 / 43 with profile shift 0.3 / −0.1: unequal, shifted, near the undercut limit.
fn shifted() -> GearPair {
    let mut p = Params::default();
    p.pinion.teeth = 17;
    p.pinion.profile_shift = 0.3;
    p.gear.teeth = 43;
    p.gear.profile_shift = -0.1;
    GearPair::new(&p)
}

fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[test]
fn radii_of_the_shifted_pinion_match_the_textbook_formulas() {
    // m = 5 mm, z = 17, x = 0.3, α = 20°, h_a* = 1, h_f* = 1.25, thinning j_n/2 = 0.18125 mm
    // taken by extra infeed e = (j_n/2)/(2 sin α).
    let pair = shifted();
    let p = pair.pinion;
    let m = 5e-3;
    let r = m * 17.0 / 2.0;
    let e = 0.0725 * m / 2.0 / (2.0 * 20f64.to_radians().sin());
    assert!((p.pitch_radius - 0.0425).abs() < 1e-15);
    assert!((p.base_radius - r * 20f64.to_radians().cos()).abs() < 1e-15);
    assert!((p.tip_radius - (r + m * 1.3)).abs() < 1e-15);
    assert!((p.root_radius - (r - m * 0.95 - e)).abs() < 1e-15);
    // The generated outline reaches exactly these radii (1e-12 m: rounding of a few trig calls).
    let prof = ToothProfile::new(&p).unwrap();
    let outline = prof.gear_outline(0.2e-3);
    let rmax = outline.iter().map(|q| norm(*q)).fold(0.0, f64::max);
    let rmin = outline.iter().map(|q| norm(*q)).fold(1.0, f64::min);
    assert!((rmax - p.tip_radius).abs() < 1e-12, "{rmax}");
    assert!((rmin - p.root_radius).abs() < 1e-12, "{rmin}");
}

/// Polar angle at which the ray at `radius` crosses the polyline segment-wise (first crossing with
/// positive polar angle on the upper flank of the tooth boundary).
fn crossing_angle(poly: &[[f64; 2]], radius: f64, upper: bool) -> f64 {
    for w in poly.windows(2) {
        let (ra, rb) = (norm(w[0]), norm(w[1]));
        if (ra - radius) * (rb - radius) <= 0.0 && ra != rb {
            let t = (radius - ra) / (rb - ra);
            let p = [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
            if (p[1] > 0.0) == upper {
                return p[1].atan2(p[0]);
            }
        }
    }
    f64::NAN
}

#[test]
fn tooth_thickness_at_the_pitch_circle_matches_the_rack_closed_form() {
    // Circular thickness on the reference circle: s = m (π/2 + 2 x tan α) − (j_n/2)/cos α.
    // Measured on the outline (tooth 0 turned back into the tooth frame), the chord between two
    // outline points 50 µm apart deviates from the involute by < 1e-9 m at this radius.
    for pair in [paper(), shifted()] {
        for gear in [pair.pinion, pair.gear] {
            let prof = ToothProfile::new(&gear).unwrap();
            let turn = prof.tooth_angle(0);
            let poly: Vec<[f64; 2]> = prof
                .tooth_boundary(0, 5e-6)
                .iter()
                .map(|p| {
                    let (s, c) = (-turn).sin_cos();
                    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
                })
                .collect();
            let r = gear.pitch_radius;
            let a_up = crossing_angle(&poly, r, true);
            let a_lo = crossing_angle(&poly, r, false);
            let measured = r * (a_up - a_lo);
            let m = gear.module;
            let alpha = gear.pressure_angle;
            let expected = m
                * (std::f64::consts::FRAC_PI_2 + 2.0 * gear.profile_shift * alpha.tan())
                - 0.0725 * m / 2.0 / alpha.cos();
            assert!(
                (measured - expected).abs() < 1e-8,
                "z = {}: {measured} vs {expected}",
                gear.teeth
            );
        }
    }
}

#[test]
fn involute_points_have_polar_angle_eta_minus_inv_and_arc_length_rho_squared_over_2g() {
    let pair = paper();
    let prof = ToothProfile::new(&pair.pinion).unwrap();
    let g = pair.pinion.base_radius;
    let eta = prof.involute_origin_angle();
    let lim = prof.flank_limits();
    // Polar angle η − inv α_R with cos α_R = g/R: the involute function computed as tan α − α.
    for k in 0..=10 {
        let s = lim.form + (lim.involute_end - lim.form) * f64::from(k) / 10.0;
        let p = prof.flank_point_tooth_frame(s).position;
        let radius = norm(p);
        let alpha_r = (g / radius).acos();
        let expected = eta - (alpha_r.tan() - alpha_r);
        assert!((p[1].atan2(p[0]) - expected).abs() < 1e-13, "s = {s}");
        assert!((inv(alpha_r) - (alpha_r.tan() - alpha_r)).abs() < 1e-16);
    }
    // Arc length: a polyline of n chords converges as 1/n²; 20 000 chords over ~10 mm err < 1e-12 m.
    let n = 20_000;
    let mut len = 0.0;
    let mut prev = prof.involute_point(prof.involute_roll_range().0).0;
    let (r0, r1) = prof.involute_roll_range();
    for i in 1..=n {
        let rho = r0 + (r1 - r0) * f64::from(i) / f64::from(n);
        let p = prof.involute_point(rho).0;
        len += norm(sub(p, prev));
        prev = p;
    }
    assert!((len - (lim.involute_end - lim.form)).abs() < 1e-10, "{len}");
}

#[test]
fn the_root_fillet_meets_the_involute_tangentially_at_the_form_point() {
    for pair in [paper(), shifted()] {
        for gear in [pair.pinion, pair.gear] {
            let prof = ToothProfile::new(&gear).unwrap();
            let th = prof.fillet_parameter_range();
            let (rho_form, _) = prof.involute_roll_range();
            // Closed form of the form point: ρ_form = r sin α + u_L / sin α with u_L the end of
            // the rack flank relative to the rolling line.
            let m = gear.module;
            let a = gear.pressure_angle;
            let u_l = gear.profile_shift * m
                - gear.thinning_normal / (2.0 * a.sin())
                - gear.rack_dedendum
                + gear.rack_root_radius * (1.0 - a.sin());
            assert!((rho_form - (gear.pitch_radius * a.sin() + u_l / a.sin())).abs() < 1e-15);
            let (p_inv, n_inv) = prof.involute_point(rho_form);
            let p_fil = prof.fillet_point(th);
            assert!(
                norm(sub(p_inv, p_fil)) < 1e-12,
                "{:?} vs {:?}",
                p_inv,
                p_fil
            );
            // Fillet tangent by a central difference (error O(h²) ≈ 1e-10 rad) ⟂ involute normal.
            let h = 1e-5;
            let d = sub(prof.fillet_point(th + h), prof.fillet_point(th - h));
            let cos = (d[0] * n_inv[0] + d[1] * n_inv[1]) / norm(d);
            assert!(cos.abs() < 1e-8, "z = {}: cos = {cos}", gear.teeth);
            // The fillet ends on the root circle.
            assert!((norm(prof.fillet_point(0.0)) - gear.root_radius).abs() < 1e-15);
        }
    }
}

#[test]
fn the_tip_rounding_is_tangent_to_the_involute_and_to_the_tip_circle() {
    for pair in [paper(), shifted()] {
        for gear in [pair.pinion, pair.gear] {
            let prof = ToothProfile::new(&gear).unwrap();
            let (_, rho_e) = prof.involute_roll_range();
            let r = gear.tip_rounding_radius;
            // Eq 7: cos γ = g/(R_tip − r); the involute ends at ρ_e = r + g tan γ.
            let gamma = (gear.base_radius / (gear.tip_radius - r)).acos();
            assert!((prof.tip_rounding_centre_angle() - gamma).abs() < 1e-15);
            assert!((rho_e - (r + gear.base_radius * gamma.tan())).abs() < 1e-15);
            let (pi, ni) = prof.involute_point(rho_e);
            let (p0, n0) = prof.rounding_point(0.0);
            assert!(norm(sub(pi, p0)) < 1e-15 && norm(sub(ni, n0)) < 1e-15);
            let (p1, n1) = prof.rounding_point(prof.tip_rounding_angle());
            assert!((norm(p1) - gear.tip_radius).abs() < 1e-15);
            // Radial normal: n ∥ p.
            assert!((n1[0] * p1[1] - n1[1] * p1[0]).abs() / norm(p1) < 1e-14);
            // The centre is r inside both curves.
            let q = prof.tip_rounding_centre();
            assert!((norm(q) - (gear.tip_radius - r)).abs() < 1e-15);
        }
    }
}

#[test]
fn the_outline_is_closed_counter_clockwise_and_its_segments_respect_the_limit() {
    let pair = shifted();
    for gear in [pair.pinion, pair.gear] {
        let prof = ToothProfile::new(&gear).unwrap();
        for max in [1e-3, 0.2e-3] {
            let o = prof.gear_outline(max);
            let mut area = 0.0;
            for i in 0..o.len() {
                let (p, q) = (o[i], o[(i + 1) % o.len()]);
                area += 0.5 * (p[0] * q[1] - p[1] * q[0]);
                let seg = norm(sub(q, p));
                assert!(seg <= max && seg > 0.0, "segment {seg} at {i}");
            }
            // Counter-clockwise, and between the root and tip discs.
            let pi = std::f64::consts::PI;
            assert!(area > pi * gear.root_radius.powi(2) && area < pi * gear.tip_radius.powi(2));
            // The tip rounding gets at least 6 segments even at 1 mm spacing (it is 0.25 mm long).
            let on_rounding = o
                .iter()
                .filter(|p| {
                    let rr = norm(**p);
                    rr > prof.flank_limits().involute_end_radius + 1e-9
                        && rr < gear.tip_radius - 1e-9
                })
                .count();
            assert!(on_rounding >= 2 * 5 * gear.teeth as usize, "{on_rounding}");
        }
    }
}

#[test]
fn tooth_zero_working_flanks_pass_through_the_pitch_point() {
    // Pinion: P at (r_w, 0) local; gear: P at (−r_w,g, 0) local (frames of the crate).
    for pair in [paper(), shifted()] {
        for (gear, sign) in [(pair.pinion, 1.0), (pair.gear, -1.0)] {
            let prof = ToothProfile::new(&gear).unwrap();
            let rw = gear.base_radius / pair.working_pressure_angle.cos();
            let rho = (rw * rw - gear.base_radius.powi(2)).sqrt();
            let p = prof.flank_point(0, rho * rho / (2.0 * gear.base_radius));
            assert!((p.position[0] - sign * rw).abs() < 1e-14 && p.position[1].abs() < 1e-14);
            // Outward normal along ±(sin α_0, cos α_0): the force direction on the gear.
            let a0 = pair.working_pressure_angle;
            assert!((p.normal[0] - sign * a0.sin()).abs() < 1e-14);
            assert!((p.normal[1] - sign * a0.cos()).abs() < 1e-14);
            // Tooth 1 is ahead in the direction of rotation (CCW pinion, CW gear).
            let step = prof.tooth_angle(1) - prof.tooth_angle(0);
            let expected = match gear.member {
                Member::Pinion => gear.angular_pitch(),
                Member::Gear => -gear.angular_pitch(),
            };
            assert!((step - expected).abs() < 1e-15);
        }
    }
}

#[test]
fn impossible_teeth_are_refused_with_the_field_named() {
    let mut p = Params::default();
    p.pinion.teeth = 12; // below the undercut limit 2/sin²20° ≈ 17.1 for x = 0
    let pair = GearPair::new(&p);
    let err = ToothProfile::new(&pair.pinion).unwrap_err().to_string();
    assert!(err.contains("teeth"), "{err}");
    let mut p = Params::default();
    p.geometry.tip_rounding_radius = 4.0e-3; // wider than the 5 mm module's tooth tip
    let pair = GearPair::new(&p);
    let err = ToothProfile::new(&pair.pinion).unwrap_err().to_string();
    assert!(err.contains("tip_rounding_radius"), "{err}");
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

#[test]
fn a_tooth_boundary_is_simple_and_its_radius_falls_monotonically_from_tip_to_root() {
    // A loop in the fillet (undercut) or a rounding that overshoots would break either property.
    let mut near_limit = Params::default();
    // Just above the undercut limit 2 (1 + e/m) / sin²α = 18.0 (the backlash infeed e deepens the
    // cut; z = 18 is refused by 0.8 µm).
    near_limit.pinion.teeth = 19;
    for params in [Params::default(), near_limit] {
        let pair = GearPair::new(&params);
        let mut shifted_params = params;
        shifted_params.pinion.teeth = 17;
        shifted_params.pinion.profile_shift = 0.3;
        for gear in [
            pair.pinion,
            pair.gear,
            GearPair::new(&shifted_params).pinion,
        ] {
            let prof = ToothProfile::new(&gear).unwrap();
            let b = prof.tooth_boundary(0, 0.1e-3);
            for i in 0..b.len() - 1 {
                for j in i + 2..b.len() - 1 {
                    assert!(
                        !segments_cross(b[i], b[i + 1], b[j], b[j + 1]),
                        "z = {}: segments {i} and {j} cross",
                        gear.teeth
                    );
                }
            }
            // Upper half: from the tip centre (middle index) to the space middle (last point).
            let mid = b.len() / 2;
            for w in b[mid..].windows(2) {
                assert!(norm(w[1]) <= norm(w[0]) + 1e-15, "z = {}", gear.teeth);
            }
        }
    }
}
