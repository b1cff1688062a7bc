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
//! The search per pair ([`Method::Fast`], see [`fast`]). An involute contact first: the
//! maximum of δ's expansion about the unmodified contact, third order in its geometry and
//! exact in the removals ([`expansion`]), where it decides — its omitted terms bounded by
//! 1e-10 m in the overlap (a thousandth of the 0.1 µm; 0.04 N at the mesh's
//! ~4e8 N/m) and 1e-8 m in B's roll length — and δ has a single maximum below A's rounding.
//! Otherwise: none where neither flank's removal changes over the bracket (the contact is then
//! the involute contact moved by the removals); elsewhere Newton's method on δ(ρ_A) with its
//! exact first and second derivatives from a predicted start, on [`Local`]: both modified
//! involutes written about the unmodified contact so that no trigonometric function is needed
//! (the small turns by Taylor polynomials whose remainders lie below rounding) — the same
//! geometry as the exhaustive search's, not an approximation of it. A tip contact under a tip
//! relief on the tip's gear is searched as two pieces ([`tip_pieces`]). The bracketed Brent
//! search ([`Method::Exhaustive`]) runs only where Newton's answer cannot be trusted (a
//! measured profile, a maximum at a relief's start, a bracket across another jump up of δ');
//! it cuts its bracket at the jumps up of δ', where δ may have two maxima.
//! `tests/modified_search.rs` holds the fast search to the exhaustive one: within the
//! expansion's bound in the overlap, ~1e-15 m where Newton's method decides.
//!
//! The back flanks are searched through the mirrored pair (`BackFlankMirror`) like the working
//! flanks, so they see the same profile modification (reliefs are ground on both flanks); the
//! per-tooth deviations and the eccentricity they see are those of the mirrored teeth, an
//! approximation that only matters when the backlash closes.

use super::{
    axes, line_of_centres, small_atan, tangent_from, tip_contact, CandidateWindow, Centres,
    Geometric, MeshKinematics, Side, Teeth, TipOf, ToothWindow,
};
use crate::contact::rounding::round;
use crate::contact::{BearingDeflection, ContactKind};
use crate::geometry::modification::FlankModifier;
use crate::geometry::profile::rotate;
use crate::geometry::{Member, ToothProfile};
use std::cmp::Ordering;
use std::f64::consts::TAU;

mod exhaustive;
mod expansion;
mod newton;

use exhaustive::exhaustive;
use expansion::expanded;
use newton::{newton, predict, Local};

/// Both gears' modifiers and the extremes of their removal.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Modified {
    pub p: FlankModifier,
    pub g: FlankModifier,
    /// Smallest removal on each flank (profile plus the smallest tooth offset) [m].
    min_removal: [f64; 2],
    /// Whether a measured profile (possibly not unimodal) is present.
    measured: bool,
    /// Whether either gear has per-tooth pitch deviations or flank offsets.
    per_tooth: bool,
}

impl Modified {
    /// Whether every tooth sits where the unmodified search places it (no pitch deviation,
    /// flank offset or eccentricity) and no removal is negative: then every pair's modified
    /// overlap is at most its unmodified one, and the unmodified search's candidates within
    /// a margin hold every modified contact within it.
    pub fn placed_as_unmodified(&self) -> bool {
        !self.per_tooth
            && self.p.modification.eccentricity == 0.0
            && self.g.modification.eccentricity == 0.0
            && self.min_removal[0] >= 0.0
            && self.min_removal[1] >= 0.0
    }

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
            let offset = f.tooth_offsets.iter().copied().fold(0.0_f64, f64::min);
            // Reliefs: their monotone pieces' bound. A measured profile: FlankModifier::new's
            // sampled minimum less the range covers what falls between samples.
            let lowest = f
                .lowest_over(form, end)
                .unwrap_or(f.profile_lowest - f.profile_range);
            lowest + offset
        };
        Self {
            min_removal: [min_removal(&p, &kin.pinion), min_removal(&g, &kin.gear)],
            measured: !(p.modification.measured_profile.is_empty()
                && g.modification.measured_profile.is_empty()),
            per_tooth: [&p, &g]
                .iter()
                .any(|f| !(f.tooth_turns.is_empty() && f.tooth_offsets.is_empty())),
            p,
            g,
        }
    }
}

/// [`super::search`] on the modified flanks (see the module docs), placing every tooth by its
/// pitch deviation and its ring's eccentricity. Where no tooth is moved
/// ([`Modified::placed_as_unmodified`]) the unmodified search's candidates are refined instead
/// ([`modified_contact`]), the same contacts without this enumeration's per-tooth work.
pub(super) fn search(
    kin: &MeshKinematics,
    m: &Modified,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    window: CandidateWindow,
    emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    let margin = window.margin;
    let Some(c) = ring_centres(kin, m, gamma_pinion, gamma_gear, deflection) else {
        return;
    };
    let w = ToothWindow::new(kin, &c, gamma_pinion, gamma_gear, window.padding_pitches);
    let pairs = PlacedPairs {
        kin,
        m,
        c: &c,
        w,
        margin,
    };
    if window.involute_bound {
        return emit_involute_bounds(&pairs, emit);
    }
    if window.deepest_only {
        return emit_deepest(&pairs, window, emit);
    }
    emit_within_margin(&pairs, window, emit);
}

/// The line of centres of the tooth rings as placed: each ring centred off its axis (at the
/// bearing deflections) by its eccentricity, turning with its gear; none where
/// [`line_of_centres`] has none.
#[inline]
fn ring_centres(
    kin: &MeshKinematics,
    m: &Modified,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
) -> Option<Centres> {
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
    line_of_centres(kin, ring_p, ring_g, axis_p, axis_g)
}

/// The candidate pairs of [`search`] at one position: the tooth window about the rings' line of
/// centres, each pair placed by its teeth's pitch deviations and flank offsets.
struct PlacedPairs<'a> {
    kin: &'a MeshKinematics,
    m: &'a Modified,
    c: &'a Centres,
    w: ToothWindow<'a>,
    /// Contacts with overlap ≤ −margin [m] are dropped.
    margin: f64,
}

impl PlacedPairs<'_> {
    /// The pair kl as placed: its gear tooth's local index, both teeth's turns by their pitch
    /// deviations and flank offsets, and their roll lengths on the line of centres' normal.
    #[inline(always)]
    fn placed(&self, kl: i64) -> (i64, (f64, f64), [f64; 2], (f64, f64)) {
        let (p, g, m) = (&self.kin.p, &self.kin.g, self.m);
        let (rho_p0, jl, rho_g0) = self.w.rolls(kl);
        let (turns, offsets) = if m.per_tooth {
            let (kp, kg) = self.w.physical(kl, jl);
            (
                (m.p.tooth_turn(kp), m.g.tooth_turn(kg)),
                [m.p.tooth_offset(kp), m.g.tooth_offset(kg)],
            )
        } else {
            ((0.0, 0.0), [0.0, 0.0])
        };
        // Pitch deviations: a pinion tooth ahead gains roll length, a gear tooth ahead loses it.
        let rho = (rho_p0 + p.base * turns.0, rho_g0 - g.base * turns.1);
        (jl, turns, offsets, rho)
    }

    /// The candidate pair kl: its teeth, flank angles and offsets, its ideal contact and the
    /// bound on its modified overlap (none where it has no point on both flanks).
    #[inline(always)]
    fn candidate(&self, kl: i64) -> Option<Candidate> {
        let (kin, m, c) = (self.kin, self.m, self.c);
        let (p, g) = (&kin.p, &kin.g);
        let (jl, (turn_p, turn_g), offsets, (rho_p, rho_g)) = self.placed(kl);
        let (angle_p, angle_g) = (self.w.angle_p(kl) + turn_p, self.w.angle_g(jl) - turn_g);
        let (ideal, tip) = if rho_p > p.rho_end {
            (
                tip_contact(kin, c, TipOf::Pinion, angle_p, rho_g),
                Some(TipOf::Pinion),
            )
        } else if rho_g > g.rho_end {
            (
                tip_contact(kin, c, TipOf::Gear, angle_g, rho_p),
                Some(TipOf::Gear),
            )
        } else if rho_p >= p.rho_form && rho_g >= g.rho_form {
            (Some(c.involute_contact(p, g, rho_p, rho_g)), None)
        } else {
            (None, None)
        };
        let ideal = ideal?;
        // No modified overlap can exceed the ideal one less the smallest removals.
        let bound = ideal.overlap - m.min_removal[0] - m.min_removal[1];
        (!bound.is_nan() && bound > -self.margin).then_some(Candidate {
            local: (kl, jl),
            angles: [angle_p, angle_g],
            offsets,
            ideal,
            tip,
            bound,
        })
    }

    /// The modified contact of candidate `k`, if within the margin.
    #[inline(always)]
    fn modified(&self, k: &Candidate, window: CandidateWindow) -> Option<Geometric> {
        modified_contact(
            self.kin, self.m, self.c, k.angles, k.offsets, k.tip, &k.ideal, window,
        )
    }
}

/// [`CandidateWindow::involute_bound`]: each pair's involute contact on the line of centres'
/// normal, less the smallest removals (no modified overlap of a pair exceeds it).
#[inline]
fn emit_involute_bounds(pairs: &PlacedPairs, mut emit: impl FnMut(&Centres, Teeth, Geometric)) {
    let (p, g, c) = (&pairs.kin.p, &pairs.kin.g, pairs.c);
    let minimum = pairs.m.min_removal[0] + pairs.m.min_removal[1];
    for kl in pairs.w.k_lo..=pairs.w.k_hi {
        let (jl, _, _, (rho_p, rho_g)) = pairs.placed(kl);
        let mut geo = c.involute_contact(p, g, rho_p, rho_g);
        geo.overlap -= minimum;
        emit(c, pairs.w.physical(kl, jl), geo);
    }
}

/// [`CandidateWindow::deepest_only`]: only the deepest contact matters. As in the ideal search,
/// the pairs in involute contact first, in the order of their bounds, then the tip pairs whose
/// involute overlap ρ_p + ρ_g − a sin α could beat the deepest overlap found (a tip rounding
/// lies inside the sharp tooth, so a pair's contact is at most that, less the removals), each
/// taken only while its bound, then its contact's, exceeds the deepest found.
#[inline]
fn emit_deepest(
    pairs: &PlacedPairs,
    window: CandidateWindow,
    mut emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    let (p, g, c) = (&pairs.kin.p, &pairs.kin.g, pairs.c);
    let margin = pairs.margin;
    let minimum = pairs.m.min_removal[0] + pairs.m.min_removal[1];
    let mut order = [(false, f64::NEG_INFINITY, 0_i64); MAX_DEEPEST_CANDIDATES];
    let mut count = 0;
    let mut deepest = f64::NEG_INFINITY;
    let mut visit = |kl: i64, deepest: &mut f64| {
        let Some(k) = pairs.candidate(kl) else { return };
        if k.bound > *deepest {
            if let Some(geo) = pairs.modified(&k, window) {
                *deepest = deepest.max(geo.overlap);
                emit(c, pairs.w.physical(k.local.0, k.local.1), geo);
            }
        }
    };
    for kl in pairs.w.k_lo..=pairs.w.k_hi {
        let (_, _, _, (rho_p, rho_g)) = pairs.placed(kl);
        let bound = rho_p + rho_g - c.length - minimum;
        if bound.is_nan() || bound <= -margin {
            continue;
        }
        if count == MAX_DEEPEST_CANDIDATES {
            // More pairs than the array holds: take this one now, unsorted.
            visit(kl, &mut deepest);
            continue;
        }
        order[count] = (rho_p > p.rho_end || rho_g > g.rho_end, bound, kl);
        count += 1;
    }
    let order = &mut order[..count];
    // Involute contacts (false) first, each group by falling bound.
    order.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)));
    for &(_, bound, kl) in order.iter() {
        if bound > deepest {
            visit(kl, &mut deepest);
        }
    }
}

/// Every pair's modified contact within the margin.
#[inline]
fn emit_within_margin(
    pairs: &PlacedPairs,
    window: CandidateWindow,
    mut emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    for kl in pairs.w.k_lo..=pairs.w.k_hi {
        let Some(k) = pairs.candidate(kl) else {
            continue;
        };
        if let Some(geo) = pairs.modified(&k, window) {
            emit(pairs.c, pairs.w.physical(k.local.0, k.local.1), geo);
        }
    }
}

/// The modified contact of a candidate pair whose teeth lie at the world angles `angles`
/// (pinion, gear; pitch deviations included) with flank offsets `offsets`, from its
/// unmodified contact `ideal` (on the tip rounding of `tip`, if any), if within `window`'s
/// margin.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn modified_contact(
    kin: &MeshKinematics,
    m: &Modified,
    c: &Centres,
    angles: [f64; 2],
    offsets: [f64; 2],
    tip: Option<TipOf>,
    ideal: &Geometric,
    window: CandidateWindow,
) -> Option<Geometric> {
    let geo = if m.p.profile_range + m.g.profile_range > 0.0 {
        let a = match tip {
            Some(TipOf::Gear) => Member::Gear,
            _ => Member::Pinion,
        };
        let angles = match a {
            Member::Pinion => angles,
            Member::Gear => [angles[1], angles[0]],
        };
        refine(kin, m, c, a, angles, offsets, ideal, window.method)
    } else {
        Some(offset_only(ideal, offsets))
    }?;
    (!geo.overlap.is_nan() && geo.overlap > -window.margin).then_some(geo)
}

/// The most candidate pairs [`search`] sorts by their bound when only the deepest contact is
/// asked for (a whole pitch past each tip holds about four for the paper's pair).
const MAX_DEEPEST_CANDIDATES: usize = 16;

/// A candidate pair of [`search`] before its modified contact is located.
#[derive(Clone, Copy)]
struct Candidate {
    /// Local indices (kl, jl) of the pinion's and the gear's tooth.
    local: (i64, i64),
    /// World angles of the pinion's and the gear's tooth, pitch deviations included [rad].
    angles: [f64; 2],
    /// Flank offsets of the two teeth [m].
    offsets: [f64; 2],
    ideal: Geometric,
    tip: Option<TipOf>,
    /// No modified overlap of the pair exceeds this [m].
    bound: f64,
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
    fn penetration(&self, y: [f64; 2]) -> Option<(f64, f64, [f64; 2])> {
        let fb = &self.pair.fb;
        let g_b = fb.side.base;
        let (phi, l, u) = tangent_from(y, fb.centre, g_b)?;
        let mut x = fb.angle + fb.side.eta - phi;
        x -= TAU * round((x - self.pair.rho_b0 / g_b) / TAU);
        let rho = g_b * x;
        let depth = rho - l - fb.modifier.profile_removal(rho) - fb.offset;
        Some((depth, rho, u))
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
    let range = m.p.profile_range + m.g.profile_range;
    if method == Method::Fast && !m.measured && ideal.kind == ContactKind::InvoluteInvolute {
        // Both points of the involute contact between the reliefs: there each removal is at its
        // smallest, zero, so no other point of A can lie deeper in B than the unmodified
        // contact's (δ_ideal(s) ≤ δ_ideal(s0) and both removals ≥ 0): it is the contact.
        if fa.modifier.unrelieved_at(curv_a) && fb.modifier.unrelieved_at(rho_b0) {
            return Some(offset_only(ideal, [off_p, off_g]));
        }
        if let Some(geo) = involute_expanded(&fa, &fb, ideal, range) {
            return Some(geo);
        }
    }
    let (s_lo, s_hi) = (fa.side.s_form, fa.side.s_rounding_end);
    // The flatter of A's surfaces near s0 (a tip contact may move onto the involute below the
    // rounding, whose radius is the roll length there) bounds how far the contact can move.
    // (An involute contact's is its roll length: no square root.)
    let rho_a = if ideal.kind == ContactKind::InvoluteInvolute {
        curv_a
    } else {
        (2.0 * fa.side.base * s0.max(0.0)).sqrt().max(curv_a)
    };
    let (ra, rb) = (rho_a.max(1e-9), rho_b0.max(1e-9));
    let rel_radius = ra * rb / (ra + rb);
    let reach = BRACKET_FACTOR * (2.0 * rel_radius * range).sqrt() + BRACKET_PAD;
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

/// [`refine`]'s bracket about the unmodified contact reaches w = F √(2 R ΔΔ) + pad (R the
/// relative radius of curvature, ΔΔ the removals' range, flank coordinates): F and the pad.
const BRACKET_FACTOR: f64 = 1.1;
const BRACKET_PAD: f64 = 1e-6;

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

/// [`expanded`] on an involute contact (A the pinion) before [`refine`]'s bracket is formed,
/// where δ has a single maximum on A's involute below its rounding: not where the bracket
/// reaches across an involute's end under a tip relief with the other flank inside its tip
/// relief (the conditions of [`fast`]'s exact path), here on a bracket at least as wide and
/// without its square roots. The bracket's half-width w ([`BRACKET_FACTOR`], [`BRACKET_PAD`])
/// enters squared, bounded by w² ≤ 2 (F² · 2 R ΔΔ) + 2 pad²; B's flank coordinates reached,
/// by 2w. None where those conditions or the
/// expansion do not decide (the bracketed path then decides as before).
fn involute_expanded(fa: &Flank, fb: &Flank, ideal: &Geometric, range: f64) -> Option<Geometric> {
    let (s0, rho_a0, rho_b0) = (ideal.flank_p, ideal.curv_p, ideal.curv_g);
    let (ra, rb) = (rho_a0.max(1e-9), rho_b0.max(1e-9));
    let w2 = 2.0 * (BRACKET_FACTOR * BRACKET_FACTOR * 2.0 * (ra * rb / (ra + rb)) * range)
        + 2.0 * BRACKET_PAD * BRACKET_PAD;
    let (breaks_a, breaks_b) = (fa.modifier.breaks(), fb.modifier.breaks());
    let s_e = fa.side.s_end;
    let near = |d: f64, w2: f64| d * d <= w2;
    let convex_a =
        !breaks_a[1].is_nan() && (s_e <= s0 || near(s_e - s0, w2)) && breaks_b[0] < rho_b0;
    let s_b0 = 0.5 * rho_b0 * rho_b0 * fb.side.inv_base;
    let convex_b = !breaks_b[1].is_nan()
        && near(fb.side.s_end - s_b0, 4.0 * w2)
        && (rho_b0 > breaks_b[1] || breaks_a[0] < rho_a0);
    if convex_a || convex_b || s0 >= s_e || s0.is_nan() {
        return None;
    }
    let geo = expanded(fa, fb, ideal, [rho_a0, rho_b0], [fa.side.s_form, s_e])?;
    near(geo.flank_p - s0, w2).then_some(geo)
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
            slope: (-u[0]).atan2(-u[1]),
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
            slope: u[0].atan2(u[1]),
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
    let (depth, rho_b, u) = r.penetration(y)?;
    let e = [u[1], -u[0]];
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

#[cfg(test)]
mod tests {
    use super::exhaustive::brent_max;
    use super::newton::small_sin_cos;
    use super::*;
    use crate::geometry::modification::{Relief, ReliefShape};
    use crate::geometry::profile::unit;
    use crate::geometry::GearPair;
    use crate::params::Params;
    use std::f64::consts::FRAC_PI_2;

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
