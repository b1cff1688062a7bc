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
//! The search per pair ([`Method::Fast`], see [`fast`]): none where neither flank's removal
//! changes over the bracket (the contact is then the involute contact moved by the removals);
//! elsewhere Newton's method on δ(ρ_A) with its exact first and second derivatives from a
//! predicted start, on [`Local`]: both modified involutes written about the unmodified contact
//! so that no trigonometric function is needed (the small turns by Taylor polynomials whose
//! remainders lie below rounding) — the same geometry as the exhaustive search's, not an
//! approximation of it. A tip contact under a tip relief on the tip's gear is searched as two
//! pieces ([`tip_pieces`]). The bracketed Brent search ([`Method::Exhaustive`]) runs only
//! where Newton's answer cannot be trusted (a measured profile, a maximum at a relief's start,
//! a bracket across another jump up of δ'); it cuts its bracket at the jumps up of δ', where
//! δ may have two maxima. `tests/modified_search.rs` holds the two to 1e-15 m in the overlap.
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
use std::cmp::Ordering;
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
            let lowest = if f.modification.measured_profile.is_empty() {
                // Reliefs: FlankModifier::new's lowest value (exact, or of 2001 samples).
                f.profile_lowest
            } else {
                (0..=n)
                    .map(|i| f.profile_removal(form + (end - form) * f64::from(i) / f64::from(n)))
                    .fold(f64::INFINITY, f64::min)
            };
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
    // The turn of a zero eccentricity is zero: no sine and cosine for it.
    let ring_offset = |f: &FlankModifier, angle: f64| {
        if f.modification.eccentricity == 0.0 {
            [0.0, 0.0]
        } else {
            rotate(f.eccentricity_local(), angle)
        }
    };
    let ep = ring_offset(&m.p, gamma_pinion);
    let eg = ring_offset(&m.g, -gamma_gear);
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
            refine(kin, m, &c, a, angles, offsets, &ideal, window.method)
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

/// How [`search`] locates the contact of a pair whose flanks carry a profile modification.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Method {
    /// [`fast`]: no search where the removal is flat around the contact, else Newton's method
    /// from the involute contact, with [`Method::Exhaustive`] where that cannot be trusted.
    Fast,
    /// Brent's method to 1e-12 m and the derivative polish on every pair: the reference the
    /// fast path is tested against (`tests/modified_search.rs`).
    Exhaustive,
}

/// One side of a refinement: the gear's profile, modifier, search constants, ring centre, its
/// tooth's world angle and flank offset.
struct Flank<'a> {
    profile: &'a ToothProfile,
    modifier: &'a FlankModifier,
    side: &'a Side,
    centre: [f64; 2],
    angle: f64,
    offset: f64,
}

/// One candidate pair: flank A's modified points against flank B's modified involute, over
/// the flank coordinates [lo, hi] of A around the involute (or tip) contact s0.
struct Pair<'a> {
    fa: Flank<'a>,
    fb: Flank<'a>,
    /// B's roll length at the unmodified contact [m] (picks the branch of its roll angle).
    rho_b0: f64,
    /// A's radius of curvature at the unmodified contact [m].
    curv_a: f64,
    s0: f64,
    lo: f64,
    hi: f64,
}

/// [`Pair`] for the exhaustive search, with the sine and cosine of A's tooth angle.
struct Refinement<'a> {
    pair: Pair<'a>,
    sin_a: f64,
    cos_a: f64,
}

impl Refinement<'_> {
    /// A's modified point at flank coordinate s, world frame, and its radius of curvature.
    fn point_a(&self, s: f64) -> ([f64; 2], f64) {
        let fa = &self.pair.fa;
        let (sin_a, cos_a) = (self.sin_a, self.cos_a);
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
    }

    /// Penetration of a point into B's modified involute, with B's roll length there, the
    /// tangent's polar angle and its direction (B's outward normal).
    fn penetration(&self, y: [f64; 2]) -> Option<(f64, f64, f64, [f64; 2])> {
        let fb = &self.pair.fb;
        let g_b = fb.side.base;
        let (phi, l, u) = tangent_from(y, fb.centre, g_b)?;
        let mut x = fb.angle + fb.side.eta - phi;
        x -= TAU * ((x - self.pair.rho_b0 / g_b) / TAU).round();
        let rho = g_b * x;
        let depth = rho - l - fb.modifier.profile_removal(rho) - fb.offset;
        Some((depth, rho, phi, u))
    }

    /// The depth δ(s) of the module docs (−∞ where A's point lies inside B's base circle).
    fn depth_at(&self, s: f64) -> f64 {
        self.penetration(self.point_a(s).0)
            .map_or(f64::NEG_INFINITY, |v| v.0)
    }
}

/// The largest penetration of flank A's modified points into flank B's modified involute near the
/// ideal contact `ideal` (see the module docs); `angles` and `offsets` are A's then B's.
#[allow(clippy::too_many_arguments)]
fn refine(
    kin: &MeshKinematics,
    m: &Modified,
    c: &Centres,
    a: Member,
    angles: [f64; 2],
    [off_p, off_g]: [f64; 2],
    ideal: &Geometric,
    method: Method,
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
    let (s_lo, s_hi) = (fa.side.s_form, fa.side.s_rounding_end);
    // The flatter of A's surfaces near s0 (a tip contact may move onto the involute below the
    // rounding, whose radius is the roll length there) bounds how far the contact can move.
    let rho_a = (2.0 * fa.side.base * s0.max(0.0)).sqrt().max(curv_a);
    let rel_radius = 1.0 / (1.0 / rho_a.max(1e-9) + 1.0 / rho_b0.max(1e-9));
    let range = m.p.profile_range + m.g.profile_range;
    let reach = 1.1 * (2.0 * rel_radius * range).sqrt() + 1e-6;
    let (lo, hi) = ((s0 - reach).max(s_lo), (s0 + reach).min(s_hi));
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let pair = Pair {
        fa,
        fb,
        rho_b0,
        curv_a,
        s0,
        lo,
        hi,
    };
    if method == Method::Fast {
        match fast(&pair, a, ideal, m.measured) {
            Fast::Flat(removal_a, removal_b) => {
                let removals = match a {
                    Member::Pinion => [off_p + removal_a, off_g + removal_b],
                    Member::Gear => [off_p + removal_b, off_g + removal_a],
                };
                return Some(offset_only(ideal, removals));
            }
            Fast::Found(geo) => return Some(geo),
            Fast::Undecided => {}
        }
    }
    let (sin_a, cos_a) = pair.fa.angle.sin_cos();
    let r = Refinement { pair, sin_a, cos_a };
    let s = exhaustive(&r, m.measured);
    finish(&r, a, s)
}

/// The exhaustive search of [`Refinement`]'s bracket for the maximiser of δ(s). Where δ' jumps
/// up inside the bracket (A's rounding start under a tip relief on A, B's involute end under a
/// tip relief on B, see [`fast`]) δ may have a maximum on each side: the bracket is cut there
/// and each piece searched, the deeper result kept (one Brent search over both could stop at
/// the shallower one).
fn exhaustive(r: &Refinement, measured: bool) -> f64 {
    let depth_at = |s: f64| r.depth_at(s);
    let (mut lo, mut hi) = (r.pair.lo, r.pair.hi);
    // Brent brackets the maximiser: to 1e-12 m where it is a kink of a relief (the start of a
    // linear relief, where the overlap's error is the relief's slope times the error), to what
    // function values resolve where it is smooth (δ is flat to rounding within ~1e-9 m of it);
    // the derivative polish then locates a smooth one to ~1e-12 m, so that the
    // overlap, the contact point and the lever arms are smooth functions of the configuration
    // to the static Newton's 1e-10 m Jacobian step.
    let search = |a: f64, b: f64| polish_max(&depth_at, brent_max(depth_at, a, b, 1e-12), a, b);
    if measured {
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
        return search(lo, hi);
    }
    let (fa, fb) = (&r.pair.fa, &r.pair.fb);
    let inside = |c: f64| c > lo && c < hi;
    let cut_a = Some(fa.side.s_end).filter(|&c| !fa.modifier.breaks()[1].is_nan() && inside(c));
    // B's roll length falls as s rises: bisect for where it passes ρ_e,B (to ~1e-12 of the
    // bracket; the cut need not be exact, a maximum cannot sit at a jump up of δ').
    let rho_e_b = fb.modifier.breaks()[1];
    let rho_b = |s: f64| r.penetration(r.point_a(s).0).map_or(f64::NAN, |v| v.1);
    let cut_b = if rho_e_b.is_nan() || (rho_b(lo) - rho_e_b) * (rho_b(hi) - rho_e_b) >= 0.0 {
        None
    } else {
        let (mut a, mut b) = (lo, hi);
        for _ in 0..40 {
            let mid = 0.5 * (a + b);
            if rho_b(mid) > rho_e_b {
                a = mid;
            } else {
                b = mid;
            }
        }
        Some(0.5 * (a + b)).filter(|&c| inside(c))
    };
    let mut cuts = [lo, cut_a.unwrap_or(hi), cut_b.unwrap_or(hi), hi];
    cuts.sort_by(f64::total_cmp);
    let mut best = (f64::NAN, f64::NEG_INFINITY);
    for w in cuts.windows(2) {
        if w[1] > w[0] {
            let s = search(w[0], w[1]);
            let d = depth_at(s);
            if d > best.1 || best.0.is_nan() {
                best = (s, d);
            }
        }
    }
    best.0
}

/// What [`fast`] found.
enum Fast {
    /// Both flanks' removals are constant (A's, B's [m]) wherever the contact can lie.
    Flat(f64, f64),
    /// The contact: a stationary point of δ away from the removals' breaks, or the tip
    /// rounding's contact moved by constant removals.
    Found(Geometric),
    /// Neither: the exhaustive search decides.
    Undecided,
}

/// The fast path of [`refine`]. First, where neither flank's removal changes over the bracket
/// (A's roll lengths of [lo, hi]; B's of the flank coordinates s_B0 ± 2 max(s0 − lo, hi − s0):
/// the foot of B's normal through A's point moves along B as that point moves along A, to a
/// factor 1 + d/ρ_B with d, its distance from B, far below ρ_B), the contact is the
/// involute contact moved by the removals, exactly what [`offset_only`] gives: no search.
/// Otherwise Newton's method on δ'(ρ_A) = 0 with the exact derivatives of [`Local`], from a
/// predicted start ([`predict`]), to ~1e-13 m ([`newton`]); its fixed point is a stationary
/// point of δ, and where it lies inside one smooth piece of both removals (no break within
/// 1e-11 m) and δ'' < 0 there, a smooth maximum: δ being unimodal on the bracket for reliefs
/// (which Brent's method assumes as well), the maximiser the exhaustive search polishes to
/// ~1e-12 m. A maximum at a break (the start of a linear relief, where the iterates cross it
/// back and forth): [`kink`]. A tip contact under a tip relief on the tip's gear:
/// [`tip_pieces`]. A bracket across another break where δ' jumps up (where δ may have two
/// maxima), a measured profile, an iterate that leaves the bracket, a non-negative curvature,
/// a break that is not the maximum, or no convergence in 8 steps: [`Fast::Undecided`].
fn fast(r: &Pair, a: Member, ideal: &Geometric, measured: bool) -> Fast {
    if measured {
        return Fast::Undecided;
    }
    let (fa, fb) = (&r.fa, &r.fb);
    let roll_a = |s: f64| (2.0 * fa.side.base * s.max(0.0)).sqrt();
    let g_b = fb.side.base;
    let s_b0 = r.rho_b0 * r.rho_b0 / (2.0 * g_b);
    let travel = 2.0 * (r.s0 - r.lo).max(r.hi - r.s0);
    let roll_b = |s: f64| (2.0 * g_b * s.max(0.0)).sqrt();
    let (b_lo, b_hi) = (roll_b(s_b0 - travel), roll_b(s_b0 + travel));
    let flat_a = fa.modifier.flat_over(roll_a(r.lo), roll_a(r.hi));
    let tip = ideal.kind != ContactKind::InvoluteInvolute;
    // B's only matters where A's is flat or for a tip contact ([`tip_pieces`]).
    let flat_b = (flat_a.is_some() || tip)
        .then(|| fb.modifier.flat_over(b_lo, b_hi))
        .flatten();
    if let (Some(da), Some(db)) = (flat_a, flat_b) {
        return Fast::Flat(da, db);
    }
    // B's outward normal at the unmodified contact, and its base tangent point's direction.
    let u_b0 = match a {
        Member::Pinion => [-ideal.n[0], -ideal.n[1]],
        Member::Gear => ideal.n,
    };
    let eb0 = [u_b0[1], -u_b0[0]];
    if tip {
        return tip_pieces(r, a, ideal, flat_b, eb0);
    }
    // Below A's rounding a tip relief's removal rises, on the rounding it is held: δ' jumps up
    // at the rounding's start s_e (likewise where B's roll length passes its involute's end
    // ρ_e,B under a tip relief). Past such a break the depth is still monotone when the
    // involute contact lies on the near side: for s0 ≤ s_e, δ(s) = δ_ideal(s) − Δ_A(s_e) −
    // Δ_B(ρ_B(s)) on the rounding falls from s_e, δ_ideal falling beyond s0 and Δ_B not falling
    // as ρ_B falls unless B's tip relief reaches below ρ_B0 (mirrored for B's break, which
    // lies below s0: unless A's tip relief reaches below ρ_A(s0)). Otherwise δ may have a
    // maximum on either side, and the exhaustive search decides as before.
    let (breaks_a, breaks_b) = (fa.modifier.breaks(), fb.modifier.breaks());
    let s_e = fa.side.s_end;
    let convex_a =
        !breaks_a[1].is_nan() && r.lo < s_e && r.hi > s_e && (r.s0 > s_e || breaks_b[0] < r.rho_b0);
    let rho_e_b = breaks_b[1];
    let convex_b =
        rho_e_b >= b_lo && rho_e_b <= b_hi && (r.rho_b0 > rho_e_b || breaks_a[0] < roll_a(r.s0));
    if convex_a || convex_b {
        return Fast::Undecided;
    }
    // The involute contact: A (the pinion) on its involute at ρ_A0 = curv_a, its outward
    // normal the common normal n, its base tangent point's direction n turned back by π/2.
    let n0 = ideal.n;
    let local = Local {
        fa,
        fb,
        rho_a0: r.curv_a,
        e0: [n0[1], -n0[0]],
        n0,
        rho_b0: r.rho_b0,
        eb0,
    };
    // The model is A's involute: the contact must lie below its rounding.
    let (rho_lo, rho_hi) = (roll_a(r.lo), roll_a(r.hi).min(fa.side.rho_end));
    let start = predict(&local);
    match newton(&local, start, None, rho_lo, rho_hi) {
        Some((x, jet)) => Fast::Found(local.geometric(a, x, &jet)),
        None => Fast::Undecided,
    }
}

/// A tip contact (A's rounding on B's involute) where A's removal changes over the bracket,
/// as under a tip relief on A: on the rounding the removal is held at Δ_A(ρ_e,A), below it it
/// falls. Where B's removal is one value Δ_B over all of B's points that can be reached (else
/// [`Fast::Undecided`]), δ on the rounding is the unmodified tip depth less the constants, so
/// its maximum there is the unmodified tip contact moved by them ([`offset_only`]); on A's
/// involute below the rounding (ρ_A ≤ ρ_e,A) δ is smooth and concave, rising to ρ_e,A (then no
/// deeper there than the rounding's maximum) or with its maximum inside, which Newton's method
/// on [`Local`] finds from ρ_e,A. The deeper of the two is the contact. δ' jumps up at ρ_e,A,
/// so both are compared: the exhaustive search, whose Brent bracket holds one of them,
/// finds the same where only one exists.
fn tip_pieces(r: &Pair, a: Member, ideal: &Geometric, flat_b: Option<f64>, eb0: [f64; 2]) -> Fast {
    let (fa, fb) = (&r.fa, &r.fb);
    let Some(removal_b) = flat_b else {
        return Fast::Undecided;
    };
    let s_e = fa.side.s_end;
    if !(r.s0 > s_e && r.lo < s_e) {
        return Fast::Undecided;
    }
    let g_a = fa.side.base;
    let rho_e = fa.side.rho_end;
    let removal_a = fa.modifier.profile_removal(rho_e);
    let round = offset_only(
        ideal,
        match a {
            Member::Pinion => [fa.offset + removal_a, fb.offset + removal_b],
            Member::Gear => [fb.offset + removal_b, fa.offset + removal_a],
        },
    );
    // A's involute anchored at its end: base tangent point at polar angle θ_A + η_A − ρ_e/g_A.
    let (sin, cos) = (fa.angle + fa.side.eta - rho_e / g_a).sin_cos();
    let local = Local {
        fa,
        fb,
        rho_a0: rho_e,
        e0: [cos, sin],
        n0: [-sin, cos],
        rho_b0: r.rho_b0,
        eb0,
    };
    let Some(end) = local.eval(rho_e) else {
        return Fast::Undecided;
    };
    if end.d2.partial_cmp(&0.0) != Some(Ordering::Less) {
        return Fast::Undecided;
    }
    if end.d1 >= 0.0 {
        return Fast::Found(round);
    }
    let rho_lo = (2.0 * g_a * r.lo.max(0.0)).sqrt();
    match newton(&local, rho_e, Some(end), rho_lo, rho_e) {
        Some((x, jet)) if jet.depth > round.overlap => Fast::Found(local.geometric(a, x, &jet)),
        Some(_) => Fast::Found(round),
        None => Fast::Undecided,
    }
}

/// Newton's method on δ'(ρ_A) = 0 over A's roll lengths (lo, hi) from `x` (with its jet, if
/// known): steps t = −δ'/δ'' while δ'' < 0. Newton's error after a step t is
/// ~|δ‴/(2δ'')| t², δ‴ estimated from the last two curvatures (at least 1/min(ρ_A, ρ_B) of δ'':
/// the unmodified δ'' = −(ρ_A/g_A²)(1 + ρ_A/ρ_B) changes on that scale). Once that is below
/// 1e-13 m with |t| ≤ 2e-8 m, or |t| ≤ 4e-12 m, the last jet is carried over the last step
/// ([`Jet::step`], its errors below 1e-11 m) and returned with its point. Where the iterates
/// cross one break of a removal back and forth, the maximum may be the break: [`kink`]
/// decides. None where an iterate leaves (lo, hi), the curvature is not negative, the point
/// found lies within 1e-11 m of a break (of A's removal in ρ_A, of B's in ρ_B) or 8 steps do
/// not converge.
fn newton(local: &Local, mut x: f64, known: Option<Jet>, lo: f64, hi: f64) -> Option<(f64, Jet)> {
    const TOL: f64 = 4e-12;
    const NEAR: f64 = 1e-11;
    let (breaks_a, breaks_b) = (local.fa.modifier.breaks(), local.fb.modifier.breaks());
    let below = |b: &[f64; 3], v: f64| b.iter().filter(|&&b| b < v).count();
    let mut known = known;
    let mut piece: Option<((usize, usize), f64, f64)> = None;
    let mut changes = 0;
    let mut last: Option<(f64, f64)> = None;
    for _ in 0..8 {
        let j = match known.take() {
            Some(j) => j,
            None => {
                if !(x > lo && x < hi) {
                    return None;
                }
                local.eval(x)?
            }
        };
        if j.d2.partial_cmp(&0.0) != Some(Ordering::Less) {
            return None;
        }
        let step = -j.d1 / j.d2;
        if !step.is_finite() {
            return None;
        }
        let here = (below(&breaks_a, x), below(&breaks_b, j.rho_b));
        if let Some((p, x_p, rho_b_p)) = piece {
            if p != here {
                changes += 1;
                if changes >= 2 {
                    // Back and forth across one break: the maximum may be the break itself.
                    let between = |b: &[f64; 3], u: f64, v: f64| {
                        b.iter().copied().find(|&b| (b - u) * (b - v) <= 0.0)
                    };
                    let at = if p.0 != here.0 {
                        Break::A(between(&breaks_a, x_p, x)?)
                    } else {
                        Break::B(between(&breaks_b, rho_b_p, j.rho_b)?)
                    };
                    return kink(local, x, j, at, lo, hi);
                }
            }
        }
        piece = Some((here, x, j.rho_b));
        let settled = step.abs() <= TOL
            || (step.abs() <= 2e-8
                && last.is_some_and(|(x0, d2_0)| {
                    let floor = j.d2.abs() / x.min(j.rho_b);
                    let third = ((j.d2 - d2_0) / (x - x0)).abs().max(floor);
                    third / (2.0 * j.d2.abs()) * step * step <= 1e-13
                }));
        if settled {
            let (x, j) = (x + step, j.step(step));
            // B's roll length moves at most ~ (g_B/ℓ)|p| ≤ 10 times as fast as A's here.
            let near_a = breaks_a.iter().any(|&b| (b - x).abs() <= NEAR);
            let near_b = breaks_b.iter().any(|&b| (b - j.rho_b).abs() <= 10.0 * NEAR);
            return (!near_a && !near_b && x > lo && x < hi).then_some((x, j));
        }
        last = Some((x, j.d2));
        x += step;
    }
    None
}

/// A break of one removal's slope: A's at a roll length of A, B's at a roll length of B.
#[derive(Clone, Copy)]
enum Break {
    A(f64),
    B(f64),
}

/// The maximum of δ at a break of a removal's slope (the start of a linear relief, where δ'
/// jumps down), from a point `x` (jet `j`) near it. The break's place in ρ_A: A's own, or
/// where B's roll length reaches B's (Newton's method on ρ_B(ρ_A) with its exact rate, to
/// 1e-14 m). It is the maximum when δ' > 0 just below it and δ' < 0 just above (at ±1e-12 m:
/// a smooth maximum that close to the break lies within ~1e-12 m of it); its jet is the one
/// below carried over the 1e-12 m ([`Jet::step`]). Else None.
fn kink(local: &Local, x: f64, j: Jet, at: Break, lo: f64, hi: f64) -> Option<(f64, Jet)> {
    const EPS: f64 = 1e-12;
    let xk = match at {
        Break::A(b) => b,
        Break::B(b) => {
            let (mut x, mut j) = (x, j);
            let mut done = false;
            for _ in 0..6 {
                let dx = (b - j.rho_b) / j.rate_b;
                if !dx.is_finite() {
                    return None;
                }
                x += dx;
                if dx.abs() <= 1e-14 {
                    done = true;
                    break;
                }
                if !(x > lo && x < hi) {
                    return None;
                }
                j = local.eval(x)?;
            }
            if !done {
                return None;
            }
            x
        }
    };
    if !(xk - EPS > lo && xk + EPS < hi) {
        return None;
    }
    let (below, above) = (local.eval(xk - EPS)?, local.eval(xk + EPS)?);
    (below.d1 > 0.0 && above.d1 < 0.0).then(|| (xk, below.step(EPS)))
}

/// The start of [`newton`] for an involute contact: one Newton step from ρ_A0 on δ's
/// derivatives there for the unmodified flanks (B's roll length moving at dρ_B/dρ_A =
/// −(g_B/ρ_B0)(ρ_A0/g_A), δ'' = −(ρ_A0/g_A²)(1 + ρ_A0/ρ_B0), [`Local::eval`] with no removal)
/// and the removals' slopes: δ'(ρ_A0) = −Δ_A' − Δ_B' dρ_B/dρ_A. Only a start: Newton's steps on
/// δ itself follow.
fn predict(l: &Local) -> f64 {
    let (g_a, g_b) = (l.fa.side.base, l.fb.side.base);
    let (rho_a, rho_b) = (l.rho_a0, l.rho_b0);
    let slope_a = l.fa.modifier.relief_jet(rho_a)[1];
    let slope_b = l.fb.modifier.relief_jet(rho_b)[1];
    let d1 = -slope_a + slope_b * (g_b / rho_b) * (rho_a / g_a);
    let d2 = -(rho_a / (g_a * g_a)) * (1.0 + rho_a / rho_b);
    let x = rho_a - d1 / d2;
    if x.is_finite() {
        x
    } else {
        rho_a
    }
}

/// δ and its first two derivatives in A's roll length at one point, with what the contact
/// needs: A's modified point Y, the direction e_B of the point where the tangent from Y touches
/// B's base circle, B's roll length there and B's removal (flank offset included); and, to
/// carry them over a short step ([`Jet::step`]), dY/dρ, d²Y/dρ² and B's rates.
#[derive(Clone, Copy)]
struct Jet {
    depth: f64,
    d1: f64,
    d2: f64,
    y: [f64; 2],
    e_b: [f64; 2],
    rho_b: f64,
    removal_b: f64,
    v: [f64; 2],
    acc: [f64; 2],
    /// dφ_B/dρ = −p/ℓ (as −turn_rate), dρ_B/dρ = g_B p/ℓ, dΔ_B/dρ_B.
    turn_rate: f64,
    rate_b: f64,
    slope_b: f64,
}

impl Jet {
    /// The jet's point moved by `t` along A's roll length, to second order in Y and δ and first
    /// order in B's quantities (de_B/dρ = −u p/ℓ, dρ_B/dρ = g_B p/ℓ). For |t| ≤ 2e-8 m the
    /// omitted terms are: in Y, |Y‴| t³/6 with |Y‴| ~ 1/g_A² ≈ 500 m⁻² (≈ 1e-21 m); in δ,
    /// |δ‴| t³/6 with |δ‴| ≲ 1e4 m⁻² (≈ 1e-20 m); in ρ_B, |ρ_B''| t²/2 with ρ_B'' ≈
    /// −g_B/(g_A ℓ) − g_B² ρ_A²/(g_A² ℓ³) ≲ 1e4 m⁻¹ for ℓ ≥ 5 mm, ρ_A ≤ 35 mm (≈ 2e-12 m, and B's
    /// point and flank coordinate with it); in e_B, (p t/ℓ)² ≲ 1e-11 (p ≤ 0.75).
    fn step(&self, t: f64) -> Jet {
        let u = [-self.e_b[1], self.e_b[0]];
        let turn = self.turn_rate * t;
        Jet {
            depth: self.depth + t * (self.d1 + 0.5 * t * self.d2),
            d1: self.d1 + t * self.d2,
            y: [
                self.y[0] + t * (self.v[0] + 0.5 * t * self.acc[0]),
                self.y[1] + t * (self.v[1] + 0.5 * t * self.acc[1]),
            ],
            e_b: [self.e_b[0] - turn * u[0], self.e_b[1] - turn * u[1]],
            rho_b: self.rho_b + self.rate_b * t,
            removal_b: self.removal_b + self.slope_b * self.rate_b * t,
            ..*self
        }
    }
}

/// A's modified involute and B's modified involute around an anchor, world frame, without
/// trigonometric functions. A's involute point of roll length ρ is
///   X(ρ) = C_A + g_A e(ψ) + ρ e(ψ + π/2),  ψ = ψ0 − (ρ − ρ0)/g_A,
/// so with e0 = e(ψ0), n0 = e(ψ0 + π/2) and x = (ρ − ρ0)/g_A, e(ψ) = cos x e0 − sin x n0 and
/// e(ψ + π/2) = cos x n0 + sin x e0 ([`small_sin_cos`]); the modified point is
/// Y = C_A + g_A e(ψ) + h e(ψ + π/2), h = ρ − Δ_A(ρ) − o_A. From Y, w = Y − C_B =
/// g_B e(φ) + ℓ e(φ + π/2) gives ℓ = √(|w|² − g_B²) and e(φ) = (g_B w + ℓ w⊥)/|w|² with
/// w⊥ = (w_y, −w_x), and B's roll length is ρ_B = ρ_B0 − g_B (φ − φ0), φ − φ0 =
/// 2 atan(sin/(1 + cos)) of the angle from e(φ0) to e(φ) ([`small_atan`]): the branch of the
/// exhaustive search's ρ_B near ρ_B0. δ = ρ_B − ℓ − Δ_B(ρ_B) − o_B.
struct Local<'a, 'b> {
    fa: &'b Flank<'a>,
    fb: &'b Flank<'a>,
    /// A's anchor: roll length ρ0 [m], e(ψ0) and e(ψ0 + π/2).
    rho_a0: f64,
    e0: [f64; 2],
    n0: [f64; 2],
    /// B's roll length at the anchor's contact [m] and e(φ0) there.
    rho_b0: f64,
    eb0: [f64; 2],
}

impl Local<'_, '_> {
    /// δ(ρ) with δ' and δ'' (None where Y lies inside B's base circle). With v = dY/dρ =
    /// −Δ_A' n + (h/g_A) e and a = dv/dρ = (−Δ_A'' − h/g_A²) n + ((1 − 2Δ_A')/g_A) e, and, for
    /// B, ∇(ρ_B − ℓ) = −u (u = e(φ + π/2), the level sets being the parallel involutes),
    /// ∇ρ_B = (g_B/ℓ) e(φ), ∇ℓ = u + (g_B/ℓ) e(φ), ∇φ = −e(φ)/ℓ: with p = e(φ)·v, q = u·v,
    /// k = g_B/ℓ,
    ///   δ'  = −q − Δ_B' k p,
    ///   δ'' = −p²/ℓ − u·a − Δ_B'' (k p)² − Δ_B' k (e(φ)·a − 2qp/ℓ − k p²/ℓ).
    /// Unmodified, at the contact, this is −(ρ_A/g_A²)(1 + ρ_A/ρ_B): −(1/ρ_A + 1/ρ_B) per unit
    /// flank coordinate squared (ds = (ρ/g) dρ). A unit test holds both to central differences.
    fn eval(&self, rho: f64) -> Option<Jet> {
        let (fa, fb) = (self.fa, self.fb);
        let (g_a, g_b) = (fa.side.base, fb.side.base);
        let (e0, n0) = (self.e0, self.n0);
        let (sx, cx) = small_sin_cos((rho - self.rho_a0) / g_a);
        let e = [cx * e0[0] - sx * n0[0], cx * e0[1] - sx * n0[1]];
        let n = [cx * n0[0] + sx * e0[0], cx * n0[1] + sx * e0[1]];
        let [da, da1, da2] = fa.modifier.relief_jet(rho);
        let h = rho - da - fa.offset;
        let y = [
            fa.centre[0] + g_a * e[0] + h * n[0],
            fa.centre[1] + g_a * e[1] + h * n[1],
        ];
        let (ve, vn) = (h / g_a, -da1);
        let (ae, an) = ((1.0 - 2.0 * da1) / g_a, -da2 - h / (g_a * g_a));
        let v = [ve * e[0] + vn * n[0], ve * e[1] + vn * n[1]];
        let acc = [ae * e[0] + an * n[0], ae * e[1] + an * n[1]];
        let w = [y[0] - fb.centre[0], y[1] - fb.centre[1]];
        let d2 = w[0] * w[0] + w[1] * w[1];
        if d2.partial_cmp(&(g_b * g_b)) != Some(Ordering::Greater) {
            return None;
        }
        let l = (d2 - g_b * g_b).sqrt();
        let e_b = [(g_b * w[0] + l * w[1]) / d2, (g_b * w[1] - l * w[0]) / d2];
        let u_b = [-e_b[1], e_b[0]];
        let eb0 = self.eb0;
        let (sin_d, cos_d) = (
            eb0[0] * e_b[1] - eb0[1] * e_b[0],
            eb0[0] * e_b[0] + eb0[1] * e_b[1],
        );
        let rho_b = self.rho_b0 - g_b * 2.0 * small_atan(sin_d / (1.0 + cos_d));
        let [db, db1, db2] = fb.modifier.relief_jet(rho_b);
        let removal_b = db + fb.offset;
        let depth = rho_b - l - removal_b;
        let p = e_b[0] * v[0] + e_b[1] * v[1];
        let q = u_b[0] * v[0] + u_b[1] * v[1];
        let k = g_b / l;
        let ua = u_b[0] * acc[0] + u_b[1] * acc[1];
        let ea = e_b[0] * acc[0] + e_b[1] * acc[1];
        let d1 = -q - db1 * k * p;
        let kp = k * p;
        let d2 = -p * p / l - ua - db2 * kp * kp - db1 * k * (ea - 2.0 * q * p / l - kp * p / l);
        Some(Jet {
            depth,
            d1,
            d2,
            y,
            e_b,
            rho_b,
            removal_b,
            v,
            acc,
            turn_rate: p / l,
            rate_b: kp,
            slope_b: db1,
        })
    }

    /// The contact at A's roll length `rho` from its jet (A on its involute).
    fn geometric(&self, a: Member, rho: f64, j: &Jet) -> Geometric {
        let fb = self.fb;
        let g_b = fb.side.base;
        let u = [-j.e_b[1], j.e_b[0]];
        let along = j.rho_b - j.removal_b;
        let xb = [
            fb.centre[0] + g_b * j.e_b[0] + along * u[0],
            fb.centre[1] + g_b * j.e_b[1] + along * u[1],
        ];
        let s = rho * rho / (2.0 * self.fa.side.base);
        let s_b = j.rho_b * j.rho_b / (2.0 * g_b);
        geometric(a, false, j.depth, j.y, xb, u, [s, s_b], [rho, j.rho_b])
    }
}

/// sin x and cos x: for |x| ≤ 0.05 (A's contact moves by at most ~1.1 √(2 R ΔΔ) ≈ 1.5 mm
/// along a base circle of 47 mm for the paper set and ΔΔ = 0.15 mm: |x| ≤ 0.03) their Taylor
/// polynomials to x⁹ and x¹⁰, whose first omitted terms, x¹¹/11! and x¹²/12!, are below
/// 1.2e-22 and 5e-25 there (far below the rounding of the results); else the library's.
#[inline]
fn small_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.05 {
        return x.sin_cos();
    }
    let x2 = x * x;
    let sin = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
    let cos = 1.0
        - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0 * (1.0 - x2 / 90.0))));
    (sin, cos)
}

/// atan t: for |t| ≤ 0.05 its Taylor polynomial to t¹¹ (the first omitted term, t¹³/13, is
/// below 1e-18 there, 2e-17 of t); else the library's. [`Local`] takes it of half the turn of
/// B's tangent point (~0.015 rad at most).
#[inline]
fn small_atan(t: f64) -> f64 {
    if t.abs() > 0.05 {
        return t.atan();
    }
    let t2 = t * t;
    t * (1.0
        - t2 * (1.0 / 3.0
            - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 * (1.0 / 11.0))))))
}

/// The contact of A (member `a`) at its point `y` on B's point `xb`, B's outward normal `u`;
/// flank coordinates and radii of curvature are A's then B's.
#[allow(clippy::too_many_arguments)]
fn geometric(
    a: Member,
    on_rounding: bool,
    overlap: f64,
    y: [f64; 2],
    xb: [f64; 2],
    u: [f64; 2],
    [s, s_b]: [f64; 2],
    [curv, rho_b]: [f64; 2],
) -> Geometric {
    match a {
        Member::Pinion => Geometric {
            kind: if on_rounding {
                ContactKind::PinionTipOnGearFlank
            } else {
                ContactKind::InvoluteInvolute
            },
            overlap,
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
            overlap,
            xp: xb,
            xg: y,
            n: u,
            flank_p: s_b,
            flank_g: s,
            curv_p: rho_b,
            curv_g: curv,
        },
    }
}

/// The contact of [`Refinement`] at A's flank coordinate `s` (the exhaustive search's).
fn finish(r: &Refinement, a: Member, s: f64) -> Option<Geometric> {
    let fb = &r.pair.fb;
    let g_b = fb.side.base;
    let (y, curv) = r.point_a(s);
    let (depth, rho_b, phi, u) = r.penetration(y)?;
    let e = [phi.cos(), phi.sin()];
    let removal_b = fb.modifier.profile_removal(rho_b) + fb.offset;
    let xb = [
        fb.centre[0] + g_b * e[0] + (rho_b - removal_b) * u[0],
        fb.centre[1] + g_b * e[1] + (rho_b - removal_b) * u[1],
    ];
    let s_b = rho_b * rho_b / (2.0 * g_b);
    let on_rounding = s > r.pair.fa.side.s_end;
    Some(geometric(
        a,
        on_rounding,
        depth,
        y,
        xb,
        u,
        [s, s_b],
        [curv, rho_b],
    ))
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
    use super::*;
    use crate::geometry::modification::{Relief, ReliefShape};
    use crate::geometry::GearPair;
    use crate::params::Params;

    #[test]
    fn the_local_model_gives_the_exhaustive_depth_and_its_derivatives() {
        // Parabolic and linear reliefs on both gears (Δ'' ≠ 0 and Δ' ≠ 0 on B as well as A),
        // flank offsets, A (the pinion) at an arbitrary angle, B turned so that its roll
        // length at A's anchor point is 20 mm.
        let relief = |amount: f64, length: f64, shape| Relief {
            amount,
            roll_length: length,
            shape,
        };
        let mut params = Params::default();
        let (p, g) = (
            &mut params.pinion.modification,
            &mut params.gear.modification,
        );
        p.tip_relief = relief(30e-6, 6e-3, ReliefShape::Parabolic);
        p.root_relief = relief(10e-6, 4e-3, ReliefShape::Linear);
        g.tip_relief = relief(50e-6, 8e-3, ReliefShape::Parabolic);
        g.root_relief = relief(20e-6, 5e-3, ReliefShape::Parabolic);
        let kin = MeshKinematics::new(&GearPair::new(&params)).unwrap();
        let m = kin.modified.as_deref().unwrap();
        let c = super::super::centres(&kin, &BearingDeflection::default()).unwrap();
        let (g_a, g_b) = (kin.p.base, kin.g.base);
        let theta_a = 0.3;
        let rho0 = 17e-3;
        let psi0 = theta_a + kin.p.eta - rho0 / g_a;
        let (e0, n0) = (unit(psi0), unit(psi0 + FRAC_PI_2));
        let h0 = rho0 - m.p.profile_removal(rho0) - 2e-6;
        let y0 = [
            c.cp[0] + g_a * e0[0] + h0 * n0[0],
            c.cp[1] + g_a * e0[1] + h0 * n0[1],
        ];
        let (phi0, _, _) = tangent_from(y0, c.cg, g_b).unwrap();
        let rho_b0 = 20e-3;
        let theta_b = phi0 - kin.g.eta + rho_b0 / g_b;
        let flanks = || {
            let fa = Flank {
                profile: &kin.pinion,
                modifier: &m.p,
                side: &kin.p,
                centre: c.cp,
                angle: theta_a,
                offset: 2e-6,
            };
            let fb = Flank {
                profile: &kin.gear,
                modifier: &m.g,
                side: &kin.g,
                centre: c.cg,
                angle: theta_b,
                offset: 3e-6,
            };
            (fa, fb)
        };
        let (fa, fb) = flanks();
        let local = Local {
            fa: &fa,
            fb: &fb,
            rho_a0: rho0,
            e0,
            n0,
            rho_b0,
            eb0: unit(phi0),
        };
        let (fa2, fb2) = flanks();
        let reference = Refinement {
            pair: Pair {
                fa: fa2,
                fb: fb2,
                rho_b0,
                curv_a: rho0,
                s0: 0.0,
                lo: 0.0,
                hi: 0.0,
            },
            sin_a: theta_a.sin(),
            cos_a: theta_a.cos(),
        };
        let depth = |rho: f64| reference.depth_at(rho * rho / (2.0 * g_a));
        let (breaks_a, breaks_b) = (m.p.breaks(), m.g.breaks());
        let h = 1e-5;
        let mut checked = 0;
        for i in -12..=12 {
            let rho = rho0 + 0.25e-3 * f64::from(i);
            let j = local.eval(rho).unwrap();
            // The depth: the same formulas to rounding (differences of ~0.1 m lengths).
            assert!(
                (j.depth - depth(rho)).abs() < 1e-15,
                "{rho}: {} {}",
                j.depth,
                depth(rho)
            );
            // The derivatives against central differences (h = 10 µm) of the exhaustive
            // search's depth, away from the breaks: truncation |δ'''| h²/6 and |δ''''| h²/12
            // with |δ'''| ≲ 1e3 m⁻², |δ''''| ≲ 1e5 m⁻³ (δ'' ≈ 10 m⁻¹ changing over the roll
            // lengths, ~1 cm), plus the rounding, 1e-17 m / h and 4e-17 m / h².
            let (rb_lo, rb_hi) = (
                local.eval(rho - h).unwrap().rho_b,
                local.eval(rho + h).unwrap().rho_b,
            );
            let near = breaks_a.iter().any(|b| (b - rho).abs() < 2.0 * h)
                || breaks_b.iter().any(|b| (b - rb_lo) * (b - rb_hi) <= 0.0);
            if near {
                continue;
            }
            let (fm, f0, fp) = (depth(rho - h), depth(rho), depth(rho + h));
            let d1 = (fp - fm) / (2.0 * h);
            let d2 = (fp - 2.0 * f0 + fm) / (h * h);
            assert!((j.d1 - d1).abs() < 1e-7, "{rho}: δ' {} against {d1}", j.d1);
            assert!((j.d2 - d2).abs() < 2e-6, "{rho}: δ'' {} against {d2}", j.d2);
            checked += 1;
        }
        assert!(checked > 15, "{checked}");
    }

    #[test]
    fn the_small_angle_series_match_the_library_functions() {
        for i in -100..=100 {
            let x = 0.05 * f64::from(i) / 100.0;
            let (s, c) = small_sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 2e-17 && (c - x.cos()).abs() < 2e-16,
                "{x}"
            );
            assert!((small_atan(x) - x.atan()).abs() < 2e-17, "{x}");
        }
    }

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
