//! The contact search on modified flanks (see [`crate::geometry::modification`]).
//!
//! # Method
//! The tooth places follow first: each tooth turned by its accumulated pitch deviation
//! (F_p,k / r), each tooth ring centred off its axis by its eccentricity (turning with the gear).
//! The search of eqs 1–17 then runs on these placed, *unmodified* flanks and gives each candidate
//! pair's involute (or tip-rounding) contact. The profile removal Δ(ρ) is what moves the contact
//! off it: a relieved flank is the involute moved inwards by Δ along its normal, so the overlap
//! of the modified pair is the largest penetration of a point Y(s) = X_A(s) − Δ_A(s) n_A(s) of
//! one flank (A: the tooth whose tip rounding is involved, else the pinion) into the other's
//! modified involute (B), measured along B's involute normal through Y — the tangent from Y to
//! B's base circle (eqs 11, 15):
//!   δ(s) = ρ_B(Y) − ℓ_B(Y) − Δ_B(ρ_B(Y)),  δ = max_s δ(s).
//! For the unmodified pair the maximum lies at the involute contact and equals eq 6 or 15. The
//! only approximation is that B's normal is its involute normal, not the slightly tilted normal of
//! the modified flank (tilt θ = dΔ/ds, ~0.01 rad for a 50 µm relief): the depth along the two
//! lines differs by δ(1 − cos θ), below 1e-3 µm. A point of A can only win where the removal
//! falls by more than the curvature gap w²/(2R) rises (R the relative radius of curvature), so
//! the maximum lies within w ≤ √(2 R ΔΔ) of the involute contact (ΔΔ the range of the removal
//! on both flanks); Brent's method finds it there (the reliefs make δ(s) concave; a measured
//! profile may not, so it is scanned first). Flank offsets shift δ by their amount.
//!
//! The back flanks are searched through the mirrored pair (`BackFlankMirror`) like the working
//! flanks, so they see the same profile modification (reliefs are ground on both flanks); the
//! per-tooth deviations and the eccentricity they see are those of the mirrored teeth, an
//! approximation that only matters when the backlash closes.

use super::{
    axes, line_of_centres, tangent_from, tip_contact, unit, CandidateWindow, Centres, Geometric,
    MeshKinematics, Side, Teeth, TipOf,
};
use crate::contact::{BearingDeflection, ContactKind};
use crate::geometry::modification::FlankModifier;
use crate::geometry::profile::rotate;
use crate::geometry::{Member, ToothProfile};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Both gears' modifiers and the extremes of their removal.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Modified {
    pub p: FlankModifier,
    pub g: FlankModifier,
    /// Smallest removal on each flank (profile plus the smallest tooth offset) [m].
    min_removal: [f64; 2],
    /// Whether a measured profile (possibly not unimodal) is present.
    measured: bool,
}

impl Modified {
    pub fn new(kin: &MeshKinematics) -> Self {
        let pair = kin.pair;
        let build = |member: Member| {
            let (profile, m) = match member {
                Member::Pinion => (&kin.pinion, &pair.pinion_modification),
                Member::Gear => (&kin.gear, &pair.gear_modification),
            };
            let (form, end) = profile.involute_roll_range();
            let g = profile.gear();
            FlankModifier::new(
                m,
                kin.active_start_roll_length(member),
                end,
                form,
                g.base_radius,
                g.pitch_radius,
            )
        };
        let (p, g) = (build(Member::Pinion), build(Member::Gear));
        let min_removal = |f: &FlankModifier, profile: &ToothProfile| {
            let (form, end) = profile.involute_roll_range();
            let n = 400;
            let lowest = (0..=n)
                .map(|i| f.profile_removal(form + (end - form) * f64::from(i) / f64::from(n)))
                .fold(f64::INFINITY, f64::min);
            let offset = f.tooth_offsets.iter().copied().fold(0.0_f64, f64::min);
            // The sampled minimum less the range covers what falls between samples.
            lowest - f.profile_range + offset
        };
        Self {
            min_removal: [min_removal(&p, &kin.pinion), min_removal(&g, &kin.gear)],
            measured: !(p.modification.measured_profile.is_empty()
                && g.modification.measured_profile.is_empty()),
            p,
            g,
        }
    }
}

/// [`super::search`] on the modified flanks (see the module docs).
pub(super) fn search(
    kin: &MeshKinematics,
    m: &Modified,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    window: CandidateWindow,
    mut emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    let margin = window.margin;
    let (axis_p, axis_g) = axes(kin, deflection);
    let ep = rotate(m.p.eccentricity_local(), gamma_pinion);
    let eg = rotate(m.g.eccentricity_local(), -gamma_gear);
    let ring_p = [axis_p[0] + ep[0], axis_p[1] + ep[1]];
    let ring_g = [axis_g[0] + eg[0], axis_g[1] + eg[1]];
    let Some(c) = line_of_centres(kin, ring_p, ring_g, axis_p, axis_g) else {
        return;
    };
    let (p, g) = (&kin.p, &kin.g);
    let (np, rem_p) = p.reduce(gamma_pinion);
    let (ng, rem_g) = g.reduce(gamma_gear);
    let ang_p = |kl: i64| rem_p + p.orientation + kl as f64 * p.pitch_angle;
    let ang_g = |jl: i64| -rem_g + g.orientation - jl as f64 * g.pitch_angle;
    let base_p = p.base * (ang_p(0) + p.eta - c.phi);
    let base_g = g.base * (ang_g(0) + g.eta - c.phi - PI);
    let padding = window.padding_pitches * p.base_pitch;
    let rho_lo = c.length - g.rho_tip - padding;
    let rho_hi = p.rho_tip + padding;
    let k_lo = ((rho_lo - base_p) / p.base_pitch).ceil() as i64;
    let k_hi = ((rho_hi - base_p) / p.base_pitch).floor() as i64;
    let n_inv = unit(c.phi + FRAC_PI_2);
    let (sin_phi, cos_phi) = c.phi.sin_cos();
    let tangent_p = [c.cp[0] + p.base * cos_phi, c.cp[1] + p.base * sin_phi];
    let tangent_g = [c.cg[0] - g.base * cos_phi, c.cg[1] - g.base * sin_phi];
    let profiled = m.p.profile_range + m.g.profile_range > 0.0;
    for kl in k_lo..=k_hi {
        let rho_p0 = base_p + kl as f64 * p.base_pitch;
        let jl = ((rho_p0 + base_g - c.length) / g.base_pitch).round() as i64;
        let rho_g0 = base_g - jl as f64 * g.base_pitch;
        let pinion_tooth = p.physical(kl, np);
        let gear_tooth = g.physical(jl, ng);
        // Pitch deviations: a pinion tooth ahead gains roll length, a gear tooth ahead loses it.
        let (turn_p, turn_g) = (m.p.tooth_turn(pinion_tooth), m.g.tooth_turn(gear_tooth));
        let rho_p = rho_p0 + p.base * turn_p;
        let rho_g = rho_g0 - g.base * turn_g;
        let (angle_p, angle_g) = (ang_p(kl) + turn_p, ang_g(jl) - turn_g);
        let offsets = [m.p.tooth_offset(pinion_tooth), m.g.tooth_offset(gear_tooth)];
        let (ideal, tip) = if rho_p > p.rho_end {
            (
                tip_contact(kin, &c, TipOf::Pinion, angle_p, angle_g, rho_g),
                Some(TipOf::Pinion),
            )
        } else if rho_g > g.rho_end {
            (
                tip_contact(kin, &c, TipOf::Gear, angle_g, angle_p, rho_p),
                Some(TipOf::Gear),
            )
        } else if rho_p >= p.rho_form && rho_g >= g.rho_form {
            let xp = [
                tangent_p[0] + rho_p * n_inv[0],
                tangent_p[1] + rho_p * n_inv[1],
            ];
            let xg = [
                tangent_g[0] - rho_g * n_inv[0],
                tangent_g[1] - rho_g * n_inv[1],
            ];
            (
                Some(Geometric {
                    kind: ContactKind::InvoluteInvolute,
                    overlap: rho_p + rho_g - c.length,
                    xp,
                    xg,
                    n: n_inv,
                    flank_p: rho_p * rho_p / (2.0 * p.base),
                    flank_g: rho_g * rho_g / (2.0 * g.base),
                    curv_p: rho_p,
                    curv_g: rho_g,
                }),
                None,
            )
        } else {
            (None, None)
        };
        let Some(ideal) = ideal else { continue };
        // No modified overlap can exceed the ideal one less the smallest removals.
        let bound = ideal.overlap - m.min_removal[0] - m.min_removal[1];
        if bound.is_nan() || bound <= -margin {
            continue;
        }
        let geo = if profiled {
            let a = match tip {
                Some(TipOf::Gear) => Member::Gear,
                _ => Member::Pinion,
            };
            let angles = match a {
                Member::Pinion => [angle_p, angle_g],
                Member::Gear => [angle_g, angle_p],
            };
            refine(kin, m, &c, a, angles, offsets, &ideal)
        } else {
            Some(offset_only(&ideal, offsets))
        };
        let Some(geo) = geo else { continue };
        if geo.overlap.is_nan() || geo.overlap <= -margin {
            continue;
        }
        emit(&c, (pinion_tooth, gear_tooth), geo);
    }
}

/// The ideal contact with each flank moved back by its tooth's offset along the normal.
fn offset_only(ideal: &Geometric, [off_p, off_g]: [f64; 2]) -> Geometric {
    let n = ideal.n;
    Geometric {
        overlap: ideal.overlap - off_p - off_g,
        xp: [ideal.xp[0] - off_p * n[0], ideal.xp[1] - off_p * n[1]],
        xg: [ideal.xg[0] + off_g * n[0], ideal.xg[1] + off_g * n[1]],
        ..*ideal
    }
}

/// One side of a refinement: the gear's profile, modifier, search constants, ring centre and
/// its tooth's world angle.
struct Flank<'a> {
    profile: &'a ToothProfile,
    modifier: &'a FlankModifier,
    side: &'a Side,
    centre: [f64; 2],
    angle: f64,
    offset: f64,
}

/// The largest penetration of flank A's modified points into flank B's modified involute near the
/// ideal contact `ideal` (see the module docs); `angles` and `offsets` are A's then B's.
fn refine(
    kin: &MeshKinematics,
    m: &Modified,
    c: &Centres,
    a: Member,
    angles: [f64; 2],
    [off_p, off_g]: [f64; 2],
    ideal: &Geometric,
) -> Option<Geometric> {
    let pinion = Flank {
        profile: &kin.pinion,
        modifier: &m.p,
        side: &kin.p,
        centre: c.cp,
        angle: 0.0,
        offset: off_p,
    };
    let gear = Flank {
        profile: &kin.gear,
        modifier: &m.g,
        side: &kin.g,
        centre: c.cg,
        angle: 0.0,
        offset: off_g,
    };
    let (mut fa, mut fb, s0, curv_a, rho_b0) = match a {
        Member::Pinion => (pinion, gear, ideal.flank_p, ideal.curv_p, ideal.curv_g),
        Member::Gear => (gear, pinion, ideal.flank_g, ideal.curv_g, ideal.curv_p),
    };
    fa.angle = angles[0];
    fb.angle = angles[1];
    let (sin_a, cos_a) = fa.angle.sin_cos();
    // A's modified point and outward normal at flank coordinate s, world frame.
    let point_a = |s: f64| {
        let fp = fa.profile.flank_point_tooth_frame(s);
        let x = [
            fa.centre[0] + cos_a * fp.position[0] - sin_a * fp.position[1],
            fa.centre[1] + sin_a * fp.position[0] + cos_a * fp.position[1],
        ];
        let n = [
            cos_a * fp.normal[0] - sin_a * fp.normal[1],
            sin_a * fp.normal[0] + cos_a * fp.normal[1],
        ];
        let d = fa.modifier.removal_at_flank(s) + fa.offset;
        ([x[0] - d * n[0], x[1] - d * n[1]], fp.curvature_radius)
    };
    let g_b = fb.side.base;
    // Penetration of a point into B's modified involute, with B's roll length there, the
    // tangent's polar angle and its direction (B's outward normal).
    let penetration = |y: [f64; 2]| {
        let (phi, l, u) = tangent_from(y, fb.centre, g_b)?;
        let mut x = fb.angle + fb.side.eta - phi;
        x -= TAU * ((x - rho_b0 / g_b) / TAU).round();
        let rho = g_b * x;
        let depth = rho - l - fb.modifier.profile_removal(rho) - fb.offset;
        Some((depth, rho, phi, u))
    };
    let depth_at = |s: f64| penetration(point_a(s).0).map_or(f64::NEG_INFINITY, |v| v.0);
    let limits = fa.profile.flank_limits();
    let (s_lo, s_hi) = (limits.form, limits.tip_rounding_end);
    // The flatter of A's surfaces near s0 (a tip contact may move onto the involute below the
    // rounding, whose radius is the roll length there) bounds how far the contact can move.
    let rho_a = (2.0 * fa.side.base * s0.max(0.0)).sqrt().max(curv_a);
    let rel_radius = 1.0 / (1.0 / rho_a.max(1e-9) + 1.0 / rho_b0.max(1e-9));
    let range = m.p.profile_range + m.g.profile_range;
    let reach = 1.1 * (2.0 * rel_radius * range).sqrt() + 1e-6;
    let (mut lo, mut hi) = ((s0 - reach).max(s_lo), (s0 + reach).min(s_hi));
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    if m.measured {
        // A measured profile need not give a unimodal depth: bracket the best of a scan.
        let n = 32;
        let step = (hi - lo) / f64::from(n);
        let best = (0..=n)
            .map(|i| lo + step * f64::from(i))
            .map(|s| (s, depth_at(s)))
            .fold(
                (lo, f64::NEG_INFINITY),
                |b, v| if v.1 > b.1 { v } else { b },
            );
        (lo, hi) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
    }
    // Brent brackets the maximiser: to 1e-12 m where it is a kink of a relief (the start of a
    // linear relief, where the overlap's error is the relief's slope times the error), to what
    // function values resolve where it is smooth (δ is flat to rounding within ~1e-9 m of it);
    // the derivative polish then locates a smooth one to ~1e-12 m, so that the
    // overlap, the contact point and the lever arms are smooth functions of the configuration
    // to the static Newton's 1e-10 m Jacobian step.
    let s = polish_max(&depth_at, brent_max(depth_at, lo, hi, 1e-12), lo, hi);
    let (y, curv) = point_a(s);
    let (depth, rho_b, phi, u) = penetration(y)?;
    let removal_b = fb.modifier.profile_removal(rho_b) + fb.offset;
    let xb = [
        fb.centre[0] + g_b * phi.cos() + (rho_b - removal_b) * u[0],
        fb.centre[1] + g_b * phi.sin() + (rho_b - removal_b) * u[1],
    ];
    let s_b = rho_b * rho_b / (2.0 * g_b);
    let on_rounding = s > limits.involute_end;
    Some(match a {
        Member::Pinion => Geometric {
            kind: if on_rounding {
                ContactKind::PinionTipOnGearFlank
            } else {
                ContactKind::InvoluteInvolute
            },
            overlap: depth,
            xp: y,
            xg: xb,
            n: [-u[0], -u[1]],
            flank_p: s,
            flank_g: s_b,
            curv_p: curv,
            curv_g: rho_b,
        },
        Member::Gear => Geometric {
            kind: if on_rounding {
                ContactKind::GearTipOnPinionFlank
            } else {
                ContactKind::InvoluteInvolute
            },
            overlap: depth,
            xp: xb,
            xg: y,
            n: u,
            flank_p: s_b,
            flank_g: s,
            curv_p: rho_b,
            curv_g: curv,
        },
    })
}

/// Newton steps on the central-difference derivative of `f` from `x` (a maximiser located
/// by function values, accurate only to ~√ε): each step (at most 10 h) x − h (f₊ − f₋) / (2 (f₊ − 2f₀ + f₋))
/// with h = 1e-7 m, whose rounding noise moves the root by ~ε|f| / (h |f''|) ≈ 1e-12 m. Kept
/// only while it stays inside [a, b], the curvature is negative and the value does not fall.
fn polish_max(f: &impl Fn(f64) -> f64, x: f64, a: f64, b: f64) -> f64 {
    const H: f64 = 1e-7;
    let mut x = x;
    for _ in 0..4 {
        if x - H < a || x + H > b {
            break;
        }
        let (fm, f0, fp) = (f(x - H), f(x), f(x + H));
        let curvature = fp - 2.0 * f0 + fm;
        // Not a maximum (or NaN): stop.
        if curvature.partial_cmp(&0.0) != Some(std::cmp::Ordering::Less) {
            break;
        }
        let step = (-H * (fp - fm) / (2.0 * curvature)).clamp(-10.0 * H, 10.0 * H);
        let next = x + step;
        // A fall of more than the rounding of f (a difference of roll lengths ~0.1 m, so
        // ~1e-17 m) means the step left the concave neighbourhood.
        if !(next > a && next < b) || f(next) < f0 - 1e-15 {
            break;
        }
        x = next;
        if step.abs() < 1e-13 {
            break;
        }
    }
    x
}

/// The maximiser of `f` on [a, b] by Brent's method (golden section with parabolic steps;
/// Brent 1973, ch. 5), to an absolute tolerance `tol` in x.
fn brent_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    const GOLDEN: f64 = 0.381_966_011_250_105_1;
    let g = |x: f64| -f(x);
    let (mut a, mut b) = (a, b);
    let mut x = a + GOLDEN * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (a + b);
        let tol1 = tol + 1e-13 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - mid).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if mid >= x { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= mid { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else if d > 0.0 {
            x + tol1
        } else {
            x - tol1
        };
        let fu = g(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    // The ends are candidates too (a maximum on the bracket's edge).
    let best = [(x, fx), (a, g(a)), (b, g(b))]
        .into_iter()
        .fold((x, fx), |m, c| if c.1 < m.1 { c } else { m });
    best.0
}

#[cfg(test)]
mod tests {
    use super::brent_max;

    #[test]
    fn brent_finds_a_smooth_maximum_and_a_kink() {
        let x = brent_max(|x| -(x - 0.3).powi(2), 0.0, 1.0, 1e-12);
        assert!((x - 0.3).abs() < 1e-8, "{x}");
        let x = brent_max(|x| -(x - 0.7).abs() - 0.1 * x, 0.0, 1.0, 1e-12);
        assert!((x - 0.7).abs() < 1e-9, "{x}");
        let x = brent_max(|x| x, 0.0, 1.0, 1e-12);
        assert!((x - 1.0).abs() < 1e-9, "{x}");
    }
}
