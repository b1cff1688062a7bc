//! Profile modifications and manufacturing deviations in the contact search (issue 12).
//!
//! Physics checked here:
//! - The overlap the search finds on relieved flanks is the largest penetration of the one
//!   modified flank into the other, computed here independently: both modified flanks as point
//!   sets (the involute and rounding of [`ToothProfile`] moved inwards along their normals by the
//!   removal the relief defines), the depth of each pinion point below the gear's modified flank
//!   from its nearest point (a golden-section distance minimisation, no base-circle tangent).
//! - A uniform flank offset lowers the overlap by exactly its amount.
//! - The ideal pair is untouched: with every modification key at its default the parameter set,
//!   the pair and the contacts are those of the paper set, bit for bit.

use gearscope::contact::{find_contacts, BearingDeflection, Contact, MeshKinematics};
use gearscope::geometry::modification::{Relief, ReliefShape, ToothValues};
use gearscope::geometry::{GearPair, Member, ToothProfile};
use gearscope::Params;

/// The paper set with a tip relief on the pinion and a root relief on the gear, C = 50 µm.
fn relieved(shape: ReliefShape, length: f64) -> Params {
    let mut p = Params::default();
    p.pinion.modification.tip_relief = Relief {
        amount: 50e-6,
        roll_length: length,
        shape,
    };
    p.gear.modification.root_relief = Relief {
        amount: 50e-6,
        roll_length: length,
        shape,
    };
    p
}

/// The removal the relief definitions give at roll length ρ of `member` (module docs of
/// `geometry::modification`), written out here from the definition.
fn removal(p: &Params, kin: &MeshKinematics, member: Member, rho: f64) -> f64 {
    let (profile, m) = match member {
        Member::Pinion => (kin.pinion_profile(), &p.pinion.modification),
        Member::Gear => (kin.gear_profile(), &p.gear.modification),
    };
    let rho_e = profile.involute_roll_range().1;
    let rho = rho.min(rho_e);
    let rho_s = kin.active_start_roll_length(member);
    let shape = |r: &Relief, t: f64| {
        if t <= 0.0 {
            0.0
        } else if r.shape == ReliefShape::Linear {
            r.amount * t
        } else {
            r.amount * t * t
        }
    };
    let tip = &m.tip_relief;
    let root = &m.root_relief;
    let mut v = 0.0;
    if tip.amount > 0.0 {
        v += shape(tip, (rho - (rho_e - tip.roll_length)) / tip.roll_length);
    }
    if root.amount > 0.0 {
        v += shape(root, (rho_s + root.roll_length - rho) / root.roll_length);
    }
    v
}

/// A modified flank point of `tooth` in the world at pose (centre, angle), flank coordinate s.
fn modified_point(
    p: &Params,
    kin: &MeshKinematics,
    member: Member,
    profile: &ToothProfile,
    pose: ([f64; 2], f64),
    tooth: i32,
    s: f64,
) -> [f64; 2] {
    let fp = profile.flank_point(tooth, s);
    let g = profile.gear().base_radius;
    let rho = (2.0 * g * s).sqrt();
    let d = removal(p, kin, member, rho);
    let local = [
        fp.position[0] - d * fp.normal[0],
        fp.position[1] - d * fp.normal[1],
    ];
    let (sn, cs) = pose.1.sin_cos();
    [
        pose.0[0] + cs * local[0] - sn * local[1],
        pose.0[1] + sn * local[0] + cs * local[1],
    ]
}

/// Golden-section minimiser of `f` on [a, b].
fn golden_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..120 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The independent overlap of pinion tooth `tp` and gear tooth `tg` at rigid, undeflected
/// positions Γ_p, Γ_g: max over pinion flank points of their depth below the gear's modified
/// flank (nearest-point distance, signed by the side).
fn exact_overlap(p: &Params, kin: &MeshKinematics, gamma_p: f64, gamma_g: f64, c: &Contact) -> f64 {
    let (pp, pg) = (kin.pinion_profile(), kin.gear_profile());
    let pose_p = ([0.0, 0.0], gamma_p);
    let pose_g = ([kin.pair().center_distance, 0.0], -gamma_g);
    let lim_p = pp.flank_limits();
    let lim_g = pg.flank_limits();
    let gear_point = |s: f64| modified_point(p, kin, Member::Gear, pg, pose_g, c.gear_tooth, s);
    let depth = |s_p: f64| {
        let y = modified_point(p, kin, Member::Pinion, pp, pose_p, c.pinion_tooth, s_p);
        let dist2 = |s: f64| {
            let x = gear_point(s);
            (x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2)
        };
        let window = 3e-3;
        let s = golden_min(
            dist2,
            (c.flank_gear - window).max(lim_g.form),
            (c.flank_gear + window).min(lim_g.involute_end),
        );
        let x = gear_point(s);
        // The gear's modified flank's outward normal from the chord of its neighbours.
        let (a, b) = (gear_point(s - 1e-7), gear_point(s + 1e-7));
        let t = [b[0] - a[0], b[1] - a[1]];
        let n_unmod = pg.flank_point(c.gear_tooth, s).normal;
        let (sn, cs) = (-gamma_g).sin_cos();
        let n_world = [
            cs * n_unmod[0] - sn * n_unmod[1],
            sn * n_unmod[0] + cs * n_unmod[1],
        ];
        let mut n = [-t[1], t[0]];
        let len = n[0].hypot(n[1]);
        n = [n[0] / len, n[1] / len];
        if n[0] * n_world[0] + n[1] * n_world[1] < 0.0 {
            n = [-n[0], -n[1]];
        }
        // Inside the gear (behind its outward normal): positive depth.
        -((y[0] - x[0]) * n[0] + (y[1] - x[1]) * n[1])
    };
    let window = 3e-3;
    let lo = (c.flank_pinion - window).max(lim_p.form);
    let hi = (c.flank_pinion + window).min(lim_p.tip_rounding_end);
    // A dense scan, then golden section around the best sample (the depth is unimodal here).
    let n = 600;
    let step = (hi - lo) / f64::from(n);
    let best = (0..=n)
        .map(|i| lo + step * f64::from(i))
        .max_by(|a, b| depth(*a).total_cmp(&depth(*b)))
        .unwrap();
    let s = golden_min(|s| -depth(s), (best - step).max(lo), (best + step).min(hi));
    depth(s)
}

#[test]
fn the_overlap_on_a_50_um_relief_matches_the_exact_modified_geometry_within_0_1_um() {
    let mut compared = 0;
    let mut moved = 0;
    let mut worst = 0.0_f64;
    for (shape, length) in [
        (ReliefShape::Linear, 4e-3),
        (ReliefShape::Parabolic, 6e-3),
        (ReliefShape::Linear, 1e-3),
    ] {
        let p = relieved(shape, length);
        let kin = MeshKinematics::new(&GearPair::new(&p)).unwrap();
        let ideal = MeshKinematics::new(&GearPair::new(&Params::default())).unwrap();
        let pitch = std::f64::consts::TAU / 20.0;
        let g_g = kin.pair().gear.base_radius;
        // From before the pitch point to the end of contact of pair (0, 0): the pinion's tip
        // (relieved) meets the gear's root (relieved); the gear lags so that the ideal overlap
        // is 20 … 80 µm.
        for i in 0..12 {
            let gamma_p = 0.2 * pitch + 0.9 * pitch * f64::from(i) / 11.0;
            for lag in [20e-6, 50e-6, 80e-6] {
                let gamma_g = kin.rigid_gear_angle(gamma_p) - lag / g_g;
                let mut found = Vec::new();
                find_contacts(
                    &kin,
                    gamma_p,
                    gamma_g,
                    &BearingDeflection::default(),
                    1e-4,
                    &mut found,
                );
                let mut ideal_found = Vec::new();
                find_contacts(
                    &ideal,
                    gamma_p,
                    gamma_g,
                    &BearingDeflection::default(),
                    1e-4,
                    &mut ideal_found,
                );
                for c in found
                    .iter()
                    .filter(|c| c.pinion_tooth == 0 && c.overlap > 0.0)
                {
                    let exact = exact_overlap(&p, &kin, gamma_p, gamma_g, c);
                    assert!(
                        (c.overlap - exact).abs() < 0.1e-6,
                        "{shape:?} L = {length} Γ_p = {gamma_p}, lag {lag}: search {:.4} µm, exact {:.4} µm",
                        c.overlap * 1e6,
                        exact * 1e6
                    );
                    compared += 1;
                    worst = worst.max((c.overlap - exact).abs());
                    let before = ideal_found
                        .iter()
                        .find(|o| o.pinion_tooth == c.pinion_tooth && o.gear_tooth == c.gear_tooth)
                        .unwrap();
                    if before.overlap - c.overlap > 1e-6 {
                        moved += 1;
                    }
                }
            }
        }
    }
    eprintln!(
        "{compared} contacts, {moved} relieved by > 1 µm, worst |search − exact| = {:.2e} m",
        worst
    );
    // The check can fail: a third of the contacts lie on relieved flanks and lose overlap.
    assert!(
        compared > 60 && moved > 15,
        "{compared} compared, {moved} relieved"
    );
}

#[test]
fn a_uniform_flank_offset_lowers_every_overlap_by_its_amount() {
    let mut p = Params::default();
    p.pinion.modification.flank_offsets = ToothValues::new(&[5e-6; 20]).unwrap();
    let kin = MeshKinematics::new(&GearPair::new(&p)).unwrap();
    let ideal = MeshKinematics::new(&GearPair::new(&Params::default())).unwrap();
    let d = BearingDeflection::default();
    for i in 0..50 {
        let gamma_p = 0.01 * f64::from(i);
        let gamma_g = ideal.rigid_gear_angle(gamma_p) - 2e-4;
        let (mut a, mut b) = (Vec::new(), Vec::new());
        find_contacts(&kin, gamma_p, gamma_g, &d, 1e-3, &mut a);
        find_contacts(&ideal, gamma_p, gamma_g, &d, 1e-3, &mut b);
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (y.overlap - x.overlap - 5e-6).abs() < 1e-15,
                "{} {}",
                x.overlap,
                y.overlap
            );
        }
    }
}

#[test]
fn without_a_modification_the_pair_and_its_contacts_are_the_papers_bit_for_bit() {
    let text = "[pinion.modification]\ntip_relief_um = 0.0\npitch_deviations_um = []\n\
                [gear.modification]\neccentricity_um = 0\nprofile_deviation_csv = \"\"\n";
    let p = gearscope::config::parse(text).unwrap();
    assert_eq!(p, Params::default());
    let kin = MeshKinematics::new(&GearPair::new(&p)).unwrap();
    assert!(kin.modifiers().is_none());
}

#[test]
fn the_overlap_on_relieved_flanks_is_continuous_in_the_gear_angle() {
    // Newton's central differences need δ(Γ_g) free of jumps: over a fine sweep of the gear
    // angle the overlap changes by g_g ΔΓ_g to first order (dδ/d(g_g Γ_g) = −1 on the line of
    // action, less on a tip), never by more than twice that.
    let mut p = relieved(ReliefShape::Linear, 7e-3);
    p.gear.modification.tip_relief = p.pinion.modification.tip_relief;
    let kin = MeshKinematics::new(&GearPair::new(&p)).unwrap();
    let g_g = kin.pair().gear.base_radius;
    let d = BearingDeflection {
        pinion_x: -5e-6,
        pinion_y: 3e-6,
        gear_x: -4e-6,
        gear_y: 2e-6,
    };
    let step = 1e-10;
    let mut worst = 0.0_f64;
    for i in 0..400 {
        let gamma_p = -0.3 + 0.6 * f64::from(i) / 400.0;
        let gg0 = kin.rigid_gear_angle(gamma_p) - 30e-6 / g_g;
        let at = |k: f64| {
            let mut out = Vec::new();
            find_contacts(&kin, gamma_p, gg0 + k * step / g_g, &d, 1e-4, &mut out);
            out.iter()
                .map(|c| ((c.pinion_tooth, c.gear_tooth), c.overlap))
                .collect::<Vec<_>>()
        };
        let (a, b) = (at(0.0), at(1.0));
        for (x, y) in a.iter().zip(&b) {
            if x.0 == y.0 {
                let r = (x.1 - y.1).abs() / step;
                worst = worst.max(r);
            }
        }
    }
    assert!(worst < 2.0, "largest |dδ| / (g_g dΓ_g) = {worst}");
}
