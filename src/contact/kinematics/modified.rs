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
//! elsewhere Newton's method on central differences from a predicted start, the bracketed
//! Brent search ([`Method::Exhaustive`]) only where Newton's answer cannot be trusted (a
//! measured profile, a maximum at a relief's start, the tip rounding's start under a tip
//! relief). `tests/modified_search.rs` holds the two to 1e-15 m in the overlap.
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
use std::cmp::Ordering::Less;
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

/// The search for one candidate pair: flank A's modified points against flank B's modified
/// involute, over the flank coordinates [lo, hi] of A around the involute contact s0.
struct Refinement<'a> {
    fa: Flank<'a>,
    fb: Flank<'a>,
    /// sin and cos of A's tooth angle.
    sin_a: f64,
    cos_a: f64,
    /// B's roll length at the involute contact [m] (picks the branch of its roll angle).
    rho_b0: f64,
    /// A's radius of curvature at the involute contact [m].
    curv_a: f64,
    s0: f64,
    lo: f64,
    hi: f64,
    limits: crate::geometry::profile::FlankLimits,
}

impl Refinement<'_> {
    /// A's modified point at flank coordinate s, world frame, and its radius of curvature.
    fn point_a(&self, s: f64) -> ([f64; 2], f64) {
        let fa = &self.fa;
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
        let fb = &self.fb;
        let g_b = fb.side.base;
        let (phi, l, u) = tangent_from(y, fb.centre, g_b)?;
        let mut x = fb.angle + fb.side.eta - phi;
        x -= TAU * ((x - self.rho_b0 / g_b) / TAU).round();
        let rho = g_b * x;
        let depth = rho - l - fb.modifier.profile_removal(rho) - fb.offset;
        Some((depth, rho, phi, u))
    }

    /// The depth δ(s) of the module docs (−∞ where A's point lies inside B's base circle).
    fn depth_at(&self, s: f64) -> f64 {
        self.penetration(self.point_a(s).0)
            .map_or(f64::NEG_INFINITY, |v| v.0)
    }

    /// [`Self::point_a`] with one sine–cosine: on the involute A's point is
    /// g e(φ) + ρ e(φ + π/2), φ = η − ρ/g, its outward normal e(φ + π/2). Agrees with
    /// [`Self::point_a`] to rounding (~1e-17 m).
    fn point_a_fast(&self, s: f64) -> ([f64; 2], f64) {
        let fa = &self.fa;
        let g = fa.side.base;
        let rho_a = (2.0 * g * s.max(0.0)).sqrt();
        let (p, n, curv) = if s <= fa.side.s_end {
            let (sin, cos) = (fa.side.eta - rho_a / g).sin_cos();
            (
                [g * cos - rho_a * sin, g * sin + rho_a * cos],
                [-sin, cos],
                rho_a,
            )
        } else {
            let fp = fa.profile.flank_point_tooth_frame(s);
            (fp.position, fp.normal, fp.curvature_radius)
        };
        let (sin_a, cos_a) = (self.sin_a, self.cos_a);
        let d = fa.modifier.profile_removal(rho_a) + fa.offset;
        let p = [p[0] - d * n[0], p[1] - d * n[1]];
        let y = [
            fa.centre[0] + cos_a * p[0] - sin_a * p[1],
            fa.centre[1] + sin_a * p[0] + cos_a * p[1],
        ];
        (y, curv)
    }

    /// [`Self::penetration`] with one arctangent and no sine or cosine: the tangent from y
    /// touches B's base circle at e(φ), and y − C_B = g e(φ) + ℓ e(φ + π/2), so
    /// e(φ) = (g w + ℓ w⊥)/|w|² with w⊥ = (w_y, −w_x). Returns the depth, B's roll length and
    /// e(φ); agrees with [`Self::penetration`] to rounding.
    fn penetration_fast(&self, y: [f64; 2]) -> Option<(f64, f64, [f64; 2])> {
        let fb = &self.fb;
        let g_b = fb.side.base;
        let w = [y[0] - fb.centre[0], y[1] - fb.centre[1]];
        let d2 = w[0] * w[0] + w[1] * w[1];
        if d2.is_nan() || d2 <= g_b * g_b {
            return None;
        }
        let l = (d2 - g_b * g_b).sqrt();
        let e = [(g_b * w[0] + l * w[1]) / d2, (g_b * w[1] - l * w[0]) / d2];
        let phi = e[1].atan2(e[0]);
        let mut x = fb.angle + fb.side.eta - phi;
        x -= TAU * ((x - self.rho_b0 / g_b) / TAU).round();
        let rho = g_b * x;
        let depth = rho - l - fb.modifier.profile_removal(rho) - fb.offset;
        Some((depth, rho, e))
    }

    /// [`Self::depth_at`] and B's roll length there, for the Newton iteration, from
    /// [`Self::point_a_fast`] and [`Self::penetration_fast`].
    fn depth_and_roll(&self, s: f64) -> (f64, f64) {
        self.penetration_fast(self.point_a_fast(s).0)
            .map_or((f64::NEG_INFINITY, f64::NAN), |(depth, rho, _)| {
                (depth, rho)
            })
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
    let (sin_a, cos_a) = fa.angle.sin_cos();
    let limits = fa.profile.flank_limits();
    let (s_lo, s_hi) = (limits.form, limits.tip_rounding_end);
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
    let r = Refinement {
        fa,
        fb,
        sin_a,
        cos_a,
        rho_b0,
        curv_a,
        s0,
        lo,
        hi,
        limits,
    };
    let (s, fast_finish) = match method {
        Method::Exhaustive => (exhaustive(&r, m.measured), false),
        Method::Fast => match fast(&r, m.measured) {
            Fast::Flat(removal_a, removal_b) => {
                let removals = match a {
                    Member::Pinion => [off_p + removal_a, off_g + removal_b],
                    Member::Gear => [off_p + removal_b, off_g + removal_a],
                };
                return Some(offset_only(ideal, removals));
            }
            Fast::At(s) => (s, true),
            Fast::Undecided => (exhaustive(&r, m.measured), false),
        },
    };
    finish(&r, a, s, fast_finish)
}

/// The exhaustive search of [`Refinement`]'s bracket for the maximiser of δ(s).
fn exhaustive(r: &Refinement, measured: bool) -> f64 {
    let depth_at = |s: f64| r.depth_at(s);
    let (mut lo, mut hi) = (r.lo, r.hi);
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
    }
    // Brent brackets the maximiser: to 1e-12 m where it is a kink of a relief (the start of a
    // linear relief, where the overlap's error is the relief's slope times the error), to what
    // function values resolve where it is smooth (δ is flat to rounding within ~1e-9 m of it);
    // the derivative polish then locates a smooth one to ~1e-12 m, so that the
    // overlap, the contact point and the lever arms are smooth functions of the configuration
    // to the static Newton's 1e-10 m Jacobian step.
    polish_max(&depth_at, brent_max(depth_at, lo, hi, 1e-12), lo, hi)
}

/// What [`fast`] found.
enum Fast {
    /// Both flanks' removals are constant (A's, B's [m]) wherever the contact can lie.
    Flat(f64, f64),
    /// The maximiser, a stationary point of δ away from the removals' breaks.
    At(f64),
    /// Neither: the exhaustive search decides.
    Undecided,
}

/// The fast path of [`refine`]. First, where neither flank's removal changes over the bracket
/// (A's roll lengths of [lo, hi]; B's of the flank coordinates s_B0 ± 2 max(s0 − lo, hi − s0):
/// the foot of B's normal through A's point moves along B as that point moves along A, to a
/// factor 1 + d/ρ_B with d, its distance from B, far below ρ_B), the contact is the
/// involute contact moved by the removals, exactly what [`offset_only`] gives: no search.
/// Otherwise Newton's method on δ'(s) from s0 with the central differences of [`polish_max`]
/// (h = 1e-7 m), to a step below 1e-12 m. Its fixed point is a stationary point of δ; where no
/// break of either removal lies within the last stencil it is a smooth maximum and, δ being
/// unimodal on the bracket for reliefs (which Brent's method assumes as well), the maximiser
/// the exhaustive search polishes to the same ~1e-12 m. A maximum at a break (the start of a
/// linear relief), a bracket across a break where δ' jumps up (where δ may have two maxima),
/// a measured profile, a step that leaves the bracket or goes downhill, a non-negative
/// curvature, or no convergence in 8 steps: [`Fast::Undecided`].
fn fast(r: &Refinement, measured: bool) -> Fast {
    if measured {
        return Fast::Undecided;
    }
    let (fa, fb) = (&r.fa, &r.fb);
    let roll_a = |s: f64| (2.0 * fa.side.base * s.max(0.0)).sqrt();
    let g_b = fb.side.base;
    let s_b0 = r.rho_b0 * r.rho_b0 / (2.0 * g_b);
    let travel = 2.0 * (r.s0 - r.lo).max(r.hi - r.s0);
    let roll_b = |s: f64| (2.0 * g_b * s.max(0.0)).sqrt();
    if let (Some(da), Some(db)) = (
        fa.modifier.flat_over(roll_a(r.lo), roll_a(r.hi)),
        fb.modifier
            .flat_over(roll_b(s_b0 - travel), roll_b(s_b0 + travel)),
    ) {
        return Fast::Flat(da, db);
    }
    // Below A's rounding a tip relief's removal rises, on the rounding it is held: δ' jumps up
    // at the rounding's start s_e (likewise where B's roll length passes its involute's end
    // ρ_e,B under a tip relief). Past such a break the depth is still monotone when the
    // involute contact lies on the near side: for s0 ≤ s_e, δ(s) = δ_ideal(s) − Δ_A(s_e) −
    // Δ_B(ρ_B(s)) on the rounding falls from s_e, δ_ideal falling beyond s0 and Δ_B not falling
    // as ρ_B falls unless B's tip relief reaches below ρ_B0 (mirrored for B's break, which
    // lies below s0: unless A's tip relief reaches below ρ_A(s0)). Otherwise δ may have a
    // maximum on either side, and the exhaustive search decides as before.
    let (breaks_rho_a, breaks_rho_b) = (fa.modifier.breaks(), fb.modifier.breaks());
    let convex_a = !breaks_rho_a[1].is_nan()
        && r.lo < fa.side.s_end
        && r.hi > fa.side.s_end
        && (r.s0 > fa.side.s_end || breaks_rho_b[0] < r.rho_b0);
    let rho_e_b = breaks_rho_b[1];
    let convex_b = rho_e_b >= roll_b(s_b0 - travel)
        && rho_e_b <= roll_b(s_b0 + travel)
        && (r.rho_b0 > rho_e_b || breaks_rho_a[0] < roll_a(r.s0));
    if convex_a || convex_b {
        return Fast::Undecided;
    }
    const H: f64 = 1e-7;
    let breaks_a = fa
        .modifier
        .breaks()
        .map(|rho| rho * rho / (2.0 * fa.side.base));
    let breaks_b = fb.modifier.breaks();
    // Newton's error after a step d is ~|δ‴/(2δ″)| d², and |δ‴/δ″| is at most the larger
    // curvature of the two surfaces: a step below √(1e-12 m · R_min) leaves ≲ 1e-12 m.
    let converged = (1e-12 * r.curv_a.min(r.rho_b0)).sqrt();
    let mut x = predict(r);
    let mut f_last = f64::NEG_INFINITY;
    for _ in 0..8 {
        if !(x - H > r.lo && x + H < r.hi) {
            return Fast::Undecided;
        }
        let (fm, rho_m) = r.depth_and_roll(x - H);
        let (f0, _) = r.depth_and_roll(x);
        let (fp, rho_p) = r.depth_and_roll(x + H);
        let curvature = fp - 2.0 * f0 + fm;
        if f0 < f_last - 1e-15 || curvature.partial_cmp(&0.0) != Some(Less) {
            return Fast::Undecided;
        }
        let step = -H * (fp - fm) / (2.0 * curvature);
        if !step.is_finite() {
            return Fast::Undecided;
        }
        // No break within the stencil widened by the step: A's in s, B's in its roll length,
        // which moves at (ρ₊ − ρ₋)/(2h) per unit of s.
        let reach = H + step.abs();
        let reach_b = (rho_p - rho_m).abs() * reach / (2.0 * H);
        let mid_b = 0.5 * (rho_m + rho_p);
        let near_break = breaks_a.iter().any(|&b| (b - x).abs() <= reach)
            || breaks_b.iter().any(|&b| (b - mid_b).abs() <= reach_b);
        if near_break {
            return Fast::Undecided;
        }
        x += step;
        f_last = f0;
        if step.abs() <= converged {
            return if x > r.lo && x < r.hi {
                Fast::At(x)
            } else {
                Fast::Undecided
            };
        }
    }
    Fast::Undecided
}

/// The start of [`fast`]'s Newton iteration: one Newton step from s0 on a model of δ near the
/// involute contact, where the unmodified depth has its maximum: δ'(s0) = −dΔ_A/ds − dΔ_B/ds,
/// with dρ_A/ds = g_A/ρ_A on A's involute (0 on its rounding, where the removal is held) and
/// dρ_B/ds = −g_B/ρ_B (B's contact moves towards its root as A's moves towards its tip, at
/// the same speed along the flanks), and δ''(s0) = −(1/R_A + 1/R_B), R the radii of curvature
/// there. Only a start: Newton's steps on δ itself follow.
fn predict(r: &Refinement) -> f64 {
    let (fa, fb) = (&r.fa, &r.fb);
    let (g_a, g_b) = (fa.side.base, fb.side.base);
    let rho_a = (2.0 * g_a * r.s0.max(0.0)).sqrt();
    let slope_a = fa.modifier.relief_slope(rho_a) * g_a / rho_a;
    let slope_b = -fb.modifier.relief_slope(r.rho_b0) * g_b / r.rho_b0;
    let curvature = -(1.0 / r.curv_a + 1.0 / r.rho_b0);
    let x = r.s0 + (slope_a + slope_b) / curvature;
    if x.is_finite() && x > r.lo && x < r.hi {
        x
    } else {
        r.s0
    }
}

/// The contact of [`Refinement`] at A's flank coordinate `s`.
/// `fast`: from [`Refinement::point_a_fast`] and [`Refinement::penetration_fast`] (the same
/// to rounding), else as the exhaustive search always did.
fn finish(r: &Refinement, a: Member, s: f64, fast: bool) -> Option<Geometric> {
    let fb = &r.fb;
    let g_b = fb.side.base;
    let (y, curv, depth, rho_b, e, u) = if fast {
        let (y, curv) = r.point_a_fast(s);
        let (depth, rho_b, e) = r.penetration_fast(y)?;
        (y, curv, depth, rho_b, e, [-e[1], e[0]])
    } else {
        let (y, curv) = r.point_a(s);
        let (depth, rho_b, phi, u) = r.penetration(y)?;
        (y, curv, depth, rho_b, [phi.cos(), phi.sin()], u)
    };
    let removal_b = fb.modifier.profile_removal(rho_b) + fb.offset;
    let xb = [
        fb.centre[0] + g_b * e[0] + (rho_b - removal_b) * u[0],
        fb.centre[1] + g_b * e[1] + (rho_b - removal_b) * u[1],
    ];
    let s_b = rho_b * rho_b / (2.0 * g_b);
    let on_rounding = s > r.limits.involute_end;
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
