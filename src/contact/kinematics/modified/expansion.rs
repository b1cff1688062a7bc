//! The modified contact of an involute pair from an expansion about the unmodified contact:
//! no trigonometric function, no square root, a few evaluations of the removals' jets. See the
//! parent module's docs for the depth δ(ρ_A) it maximises.
//!
//! # Model
//! At the involute contact A's modified point Y0 (roll length ρ_A0) lies on the line of action,
//! which is B's involute normal there: B's roll length through it is ρ_B0, its distance from
//! B's base tangent point ℓ0 = ρ_B0 − δ0 + Δ_A(ρ_A0) + o_A. With x = ρ_A − ρ_A0 the depth of the
//! parent module is, to third order in x in its geometric part and exactly in the removals,
//!   δ(x) = δ0 − o_A − o_B − ½ κ x² + ⅙ δ₃ x³ − Δ_A(ρ_A0 + x) − Δ_B(ρ_B(x)),
//!   ρ_B(x) = ρ_B0 + r₁ x + ½ r₂ x² + ⅙ r₃ x³.
//! With h = ρ_A0 − Δ_A − o_A, t = h/g_A, k = g_B/ℓ0 (Δ_A' the slope at ρ_A0):
//!   κ = t²/ℓ0 + h/g_A²,   δ₃ = −(3t/ℓ0 + 2/g_A)/g_A − k t³/ℓ0²,
//!   r₁ = −k t,   r₂ = k (−(1 − 2Δ_A')/g_A + 2Δ_A' t/ℓ0 − k t²/ℓ0),
//!   r₃ = k t ((t − 3k)/(g_A ℓ0) + 1/g_A² + 2κ/ℓ0 − 3k²t²/ℓ0²):
//! the derivatives of [`super::newton::Local::eval`]'s formulas at Y0 (p = −t, q = Δ_A',
//! dq/dx = κ, de_B/dx = −(p/ℓ) u, du/dx = (p/ℓ) e_B there), the third ones without the
//! removals' small share (~Δ_A' of them). [`Expansion::omitted`] bounds the first omitted
//! terms; a unit test holds the depth and ρ_B against the exact model within them.
//!
//! The reliefs being convex in the roll length (a linear relief's slope jumps up at its start,
//! a parabolic one's rises) and κ > 0, δ(x) is concave on A's involute while neither flank
//! reaches the end of its involute under a tip relief, where the held removal makes δ' jump
//! up. Newton's method on one smooth piece of both removals converges in two or three steps;
//! where a step crosses a break, either the maximum lies past it (step again from there) or
//! δ' changes sign at it (the maximum is the break). A relief moves the contact by
//! |x| ≲ Δ'/κ: about 120 µm for the tip-relief preset (15 µm over 7.7 mm), where the omitted
//! terms stay below 1e-11 m in the depth on most of the flank. Past an involute's end, outside
//! A's bracket, or where the bounds exceed 1e-11 m (depth) or 1e-9 m (ρ_B): None, and Newton's
//! method on the exact model decides.

use super::{Flank, Geometric};
use crate::contact::ContactKind;

/// The expansion of the module docs about an involute contact.
struct Expansion<'a, 'b> {
    fa: &'b Flank<'a>,
    fb: &'b Flank<'a>,
    rho_a0: f64,
    rho_b0: f64,
    /// −δ'' of the geometric part [1/m] and its third derivative δ₃ [1/m²].
    kappa: f64,
    d3: f64,
    /// dρ_B/dx and its next two derivatives [1, 1/m, 1/m²].
    r1: f64,
    r2: f64,
    r3: f64,
    /// The rates S of [`Self::omitted`] [1/m].
    s_depth: f64,
    s_rho_b: f64,
}

/// δ(x) less its constant part, with δ' and δ'', and B's roll length.
#[derive(Clone, Copy)]
struct Point {
    value: f64,
    d1: f64,
    d2: f64,
    rho_b: f64,
    /// dρ_B/dx.
    rate: f64,
    /// The removals Δ_A(ρ_A0 + x), Δ_B(ρ_B(x)) [m] and their jets' slopes and curvatures
    /// (A's in ρ_A, B's in ρ_B).
    removals: [f64; 2],
    slopes: [f64; 2],
    curvatures: [f64; 2],
}

impl Point {
    /// The point moved by a step t on the same smooth piece of both removals (no break
    /// between): the depth by its second-order Taylor polynomial (the omitted |δ₃| t³/6 is
    /// below 2e-16 m for t ≤ 1 µm), ρ_B by the expansion, the removals by theirs, exact on a
    /// piece (polynomials of degree two). Its δ' and δ'' are left as they were.
    fn advanced(self, t: f64, end: End) -> Point {
        let rho_b = end.rho_b;
        let db = rho_b - self.rho_b;
        let [sa, sb] = self.slopes;
        let [ca, cb] = self.curvatures;
        Point {
            value: self.value + t * (self.d1 + 0.5 * t * self.d2),
            rho_b,
            rate: end.rate,
            removals: [
                self.removals[0] + t * (sa + 0.5 * t * ca),
                self.removals[1] + db * (sb + 0.5 * db * cb),
            ],
            ..self
        }
    }

    /// [`Expansion::at`] at x + t from this point at x, with the removals' jets carried along
    /// their piece instead of evaluated afresh: exact where no break lies between (each piece
    /// of a relief is a polynomial of degree two in the roll length, [`super::FlankModifier`]).
    fn moved(self, e: &Expansion, x: f64, t: f64, end: End) -> Point {
        let to = x + t;
        let db = end.rho_b - self.rho_b;
        let [sa, sb] = self.slopes;
        let [ca, cb] = self.curvatures;
        let jet_a = [self.removals[0] + t * (sa + 0.5 * t * ca), sa + t * ca, ca];
        let jet_b = [
            self.removals[1] + db * (sb + 0.5 * db * cb),
            sb + db * cb,
            cb,
        ];
        e.point(to, end, jet_a, jet_b)
    }
}

impl<'a, 'b> Expansion<'a, 'b> {
    /// The coefficients at the anchor: A's modified point at distance `h` along its normal from
    /// its base tangent point, `l0` from B's, A's removal slope `da1` there.
    fn new(
        fa: &'b Flank<'a>,
        fb: &'b Flank<'a>,
        [rho_a0, rho_b0]: [f64; 2],
        h: f64,
        l0: f64,
        da1: f64,
    ) -> Self {
        let (ig, il) = (fa.side.inv_base, 1.0 / l0);
        let (t, k) = (h * ig, fb.side.base * il);
        let (tl, kt) = (t * il, k * t);
        let kappa = t * tl + h * ig * ig;
        let r3_bracket =
            (t - 3.0 * k) * ig * il + ig * ig + 2.0 * kappa * il - 3.0 * kt * kt * il * il;
        // The rates S of [`Self::omitted`].
        let s = 3.0 / h + ig;
        Expansion {
            fa,
            fb,
            rho_a0,
            rho_b0,
            kappa,
            d3: -(3.0 * tl + 2.0 * ig) * ig - kt * tl * tl,
            r1: -kt,
            r2: k * (-(1.0 - 2.0 * da1) * ig + 2.0 * da1 * tl - kt * tl),
            r3: kt * r3_bracket,
            s_depth: s + 3.0 * kt * il,
            s_rho_b: s + 5.0 * kt * il,
        }
    }

    fn rho_b(&self, x: f64) -> f64 {
        self.rho_b0 + x * (self.r1 + x * (0.5 * self.r2 + x * self.r3 * (1.0 / 6.0)))
    }

    /// dρ_B/dx.
    fn rate_b(&self, x: f64) -> f64 {
        self.r1 + x * (self.r2 + 0.5 * self.r3 * x)
    }

    /// Bounds on the omitted terms at x [m]: of the depth, |δ⁗| x⁴/24 plus B's removal slope
    /// times the omitted term of ρ_B; of ρ_B, |ρ_B⁗| x⁴/24. Each fourth derivative is taken as
    /// the third times the rate S at which its largest term changes along A's roll length,
    /// t = h/g_A growing at 1/h of itself and k = g_B/ℓ at k t/ℓ: for δ₃'s k t³/ℓ0²,
    /// 3/h + 3 k t/ℓ0; for r₃'s k³ t³/ℓ0², 3/h + 5 k t/ℓ0; and 1/g_A for the rest. The terms
    /// beyond add about S|x| of it each: doubled, the bounds cover them for S|x| ≤ ½, and are
    /// infinite beyond.
    fn omitted(&self, x: f64, slope_b: f64) -> [f64; 2] {
        if self.s_rho_b * x.abs() > 0.5 {
            return [f64::INFINITY; 2];
        }
        let x4 = (x * x) * (x * x) * (1.0 / 12.0);
        let rho_b = self.r3.abs() * self.s_rho_b * x4;
        [
            self.d3.abs() * self.s_depth * x4 + slope_b.abs() * rho_b,
            rho_b,
        ]
    }

    /// The farthest x where [`Self::omitted`] is finite.
    fn reach(&self) -> f64 {
        0.5 / self.s_rho_b
    }

    fn at(&self, x: f64) -> Point {
        self.at_with(x, self.fa.modifier.relief_jet(self.rho_a0 + x))
    }

    /// [`Self::at`] with A's removal jet there at hand.
    fn at_with(&self, x: f64, jet_a: [f64; 3]) -> Point {
        let end = self.end(x);
        self.point(x, end, jet_a, self.fb.modifier.relief_jet(end.rho_b))
    }

    /// The point at x from ρ_B and its rate there and both removals' jets (A's in ρ_A, B's in
    /// ρ_B: value, slope, curvature).
    fn point(&self, x: f64, end: End, [a0, a1, a2]: [f64; 3], [b0, b1, b2]: [f64; 3]) -> Point {
        let End { rho_b, rate } = end;
        Point {
            value: x * x * (self.d3 * x * (1.0 / 6.0) - 0.5 * self.kappa) - a0 - b0,
            d1: x * (0.5 * self.d3 * x - self.kappa) - a1 - b1 * rate,
            d2: self.d3 * x - self.kappa - a2 - b2 * rate * rate - b1 * (self.r2 + self.r3 * x),
            rho_b,
            rate,
            removals: [a0, b0],
            slopes: [a1, b1],
            curvatures: [a2, b2],
        }
    }

    /// ρ_B and its rate at x.
    fn end(&self, x: f64) -> End {
        End {
            rho_b: self.rho_b(x),
            rate: self.rate_b(x),
        }
    }

    /// What lies strictly between x = `from` and `to` (see [`Crossing`]): A's breaks at
    /// ρ_A0 + x, B's where ρ_B(x) reaches them — located (Newton's method on ρ_B(x) = b from
    /// the chord's root) only for a break that ρ_B passes between the two, ρ_B being monotone
    /// there where its rate keeps its sign at both ends (its rate is r₁ + r₂ x + ½ r₃ x², and
    /// |r₂ x|, |r₃ x²| ≪ |r₁| over the steps the bounds accept). ρ_B and its rate at both
    /// ends (`start`, `end`) are the caller's.
    fn crossing(&self, from: f64, start: End, to: f64, end: End) -> Crossing {
        if start.rate * end.rate <= 0.0 {
            return Crossing::Undecided;
        }
        let (lo, hi) = (from.min(to), from.max(to));
        let mut best: Option<(f64, bool)> = None;
        let mut consider = |x: f64, end: bool| {
            if x > lo && x < hi && best.is_none_or(|(b, _)| (x - from).abs() < (b - from).abs()) {
                best = Some((x, end));
            }
        };
        for (i, &b) in self.fa.modifier.breaks().iter().enumerate() {
            consider(b - self.rho_a0, i == 1);
        }
        let (rb_from, rb_to) = (start.rho_b, end.rho_b);
        let (rb_lo, rb_hi) = (rb_from.min(rb_to), rb_from.max(rb_to));
        for (i, &b) in self.fb.modifier.breaks().iter().enumerate() {
            if !(b > rb_lo && b < rb_hi) {
                continue;
            }
            // The chord's root, then Newton's steps: the first error, ~|r₂/r₁| (to − from)²,
            // falls to its square relative to the step at each; three reach ~1e-16 of it.
            let mut x = from + (b - rb_from) * (to - from) / (rb_to - rb_from);
            for _ in 0..3 {
                x -= (self.rho_b(x) - b) / self.rate_b(x);
            }
            consider(x, i == 1);
        }
        match best {
            None => Crossing::None(end),
            // The held removal past an involute's end makes δ' jump up: not concave.
            Some((_, true)) => Crossing::Undecided,
            Some((x, false)) => Crossing::Break(x),
        }
    }
}

/// ρ_B and dρ_B/dx at one x.
#[derive(Clone, Copy)]
struct End {
    rho_b: f64,
    rate: f64,
}

/// What a step of the expansion's Newton iteration crosses.
enum Crossing {
    /// No break of either removal; ρ_B and its rate at the step's end.
    None(End),
    /// First a break of a removal's slope (a relief's start), at this x.
    Break(f64),
    /// An involute's end under a tip relief, or a reversal of ρ_B: the expansion does not
    /// decide.
    Undecided,
}

/// The modified contact of an involute contact `ideal` (A the pinion, on its involute at
/// roll length ρ_A0; B's ρ_B0: `rho`) by the expansion of the module docs, A's flank coordinate
/// held inside the open interval `flank` [m]; None where the expansion does not decide.
pub(super) fn expanded(
    fa: &Flank,
    fb: &Flank,
    ideal: &Geometric,
    [rho_a0, rho_b0]: [f64; 2],
    [s_lo, s_hi]: [f64; 2],
) -> Option<Geometric> {
    const PAST: f64 = 1e-10;
    // Newton's error after a step t is ~|δ‴/(2δ'')| t² ≲ 50 t²/m: 5e-11 m for t = 1 µm.
    const SETTLED: f64 = 1e-6;
    if ideal.kind != ContactKind::InvoluteInvolute {
        return None;
    }
    let jet_a = fa.modifier.relief_jet(rho_a0);
    let [da0, da1, _] = jet_a;
    let h = rho_a0 - da0 - fa.offset;
    let l0 = rho_b0 - ideal.overlap + da0 + fa.offset;
    if !(l0 > 0.0 && h > 0.0) {
        return None;
    }
    let e = Expansion::new(fa, fb, [rho_a0, rho_b0], h, l0, da1);
    // A break at the anchor itself needs no care: the jets there are those of the piece that
    // holds it (a relief's start belongs to the side outside the relief), a step into the
    // other piece is followed by one back across the break if δ' changes sign there, and the
    // crossing then finds the kink.
    let reach = e.reach();
    let mut x = 0.0;
    let mut p = e.at_with(0.0, jet_a);
    let mut best = None;
    for _ in 0..8 {
        if p.d2.partial_cmp(&0.0) != Some(std::cmp::Ordering::Less) {
            return None;
        }
        let target = x - p.d1 / p.d2;
        if target.is_nan() || target.abs() > reach {
            return None;
        }
        let here = End {
            rho_b: p.rho_b,
            rate: p.rate,
        };
        match e.crossing(x, here, target, e.end(target)) {
            Crossing::None(end) => {
                let t = target - x;
                if t.abs() <= SETTLED {
                    best = Some((target, p.advanced(t, end)));
                    break;
                }
                (x, p) = (target, p.moved(&e, x, t, end));
            }
            Crossing::Undecided => return None,
            Crossing::Break(b) => {
                let side = (target - b).signum() * PAST;
                let past = e.at(b + side);
                if past.d1.signum() == p.d1.signum() {
                    (x, p) = (b + side, past);
                } else {
                    // δ' changes sign at the break: the maximum is the break itself.
                    best = Some((b, e.at(b)));
                    break;
                }
            }
        }
    }
    let (x, p) = best?;
    let [depth_error, rho_b_error] = e.omitted(x, p.slopes[1]);
    let s = (rho_a0 + x) * (rho_a0 + x) * 0.5 * fa.side.inv_base;
    if !(s > s_lo && s < s_hi && depth_error <= 1e-10 && rho_b_error <= 1e-8) {
        return None;
    }
    Some(contact(&e, ideal, x, p))
}

/// The contact at x: A's modified point turned from the anchor's by x/g_A, B's point on its
/// modified involute where B's base tangent point has turned by −(ρ_B − ρ_B0)/g_B.
fn contact(e: &Expansion, ideal: &Geometric, x: f64, p: Point) -> Geometric {
    use super::newton::small_sin_cos;
    let (fa, fb) = (e.fa, e.fb);
    let (g_a, g_b) = (fa.side.base, fb.side.base);
    let n0 = ideal.n;
    let e0 = [n0[1], -n0[0]];
    let rho_a = e.rho_a0 + x;
    let h = rho_a - p.removals[0] - fa.offset;
    let (sx, cx) = small_sin_cos(x / g_a);
    let ea = [cx * e0[0] - sx * n0[0], cx * e0[1] - sx * n0[1]];
    let na = [cx * n0[0] + sx * e0[0], cx * n0[1] + sx * e0[1]];
    let y = [
        fa.centre[0] + g_a * ea[0] + h * na[0],
        fa.centre[1] + g_a * ea[1] + h * na[1],
    ];
    // B's base tangent direction at the anchor is −e0; it turns by dφ.
    let dphi = -(p.rho_b - e.rho_b0) / g_b;
    let (sd, cd) = small_sin_cos(dphi);
    let eb = [-(cd * e0[0] - sd * e0[1]), -(sd * e0[0] + cd * e0[1])];
    let u = [-eb[1], eb[0]];
    let along = p.rho_b - p.removals[1] - fb.offset;
    let xb = [
        fb.centre[0] + g_b * eb[0] + along * u[0],
        fb.centre[1] + g_b * eb[1] + along * u[1],
    ];
    Geometric {
        kind: ContactKind::InvoluteInvolute,
        overlap: ideal.overlap - fa.offset - fb.offset + p.value,
        xp: y,
        xg: xb,
        n: [-u[0], -u[1]],
        slope: ideal.slope - dphi,
        flank_p: 0.5 * rho_a * rho_a * fa.side.inv_base,
        flank_g: 0.5 * p.rho_b * p.rho_b * fb.side.inv_base,
        curv_p: rho_a,
        curv_g: p.rho_b,
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::{centres, MeshKinematics};
    use super::super::newton::Local;
    use super::*;
    use crate::contact::BearingDeflection;
    use crate::geometry::modification::{Relief, ReliefShape};
    use crate::geometry::GearPair;
    use crate::params::Params;

    #[test]
    fn the_expansion_follows_the_exact_local_depth_to_fourth_order_and_its_steps_the_fresh_jets() {
        let relief = |amount: f64, length: f64| Relief {
            amount,
            roll_length: length,
            shape: ReliefShape::Parabolic,
        };
        let mut params = Params::default();
        params.pinion.modification.tip_relief = relief(30e-6, 6e-3);
        params.gear.modification.tip_relief = relief(40e-6, 8e-3);
        let kin = MeshKinematics::new(&GearPair::new(&params)).unwrap();
        let m = kin.modified.as_deref().unwrap();
        let c = centres(&kin, &BearingDeflection::default()).unwrap();
        let (mut checked, mut moved_checked) = (0, 0);
        for rho_p in [7e-3, 9e-3, 15e-3, 22e-3, 26e-3, 29e-3] {
            let rho_g = c.length - rho_p + 5e-6;
            let ideal = c.involute_contact(&kin.p, &kin.g, rho_p, rho_g);
            let fa = Flank {
                profile: &kin.pinion,
                modifier: &m.p,
                side: &kin.p,
                centre: c.cp,
                angle: 0.0,
                offset: 2e-6,
            };
            let fb = Flank {
                profile: &kin.gear,
                modifier: &m.g,
                side: &kin.g,
                centre: c.cg,
                angle: 0.0,
                offset: 1e-6,
            };
            let n0 = ideal.n;
            let e0 = [n0[1], -n0[0]];
            let local = Local {
                fa: &fa,
                fb: &fb,
                rho_a0: rho_p,
                e0,
                n0,
                rho_b0: rho_g,
                eb0: [-e0[0], -e0[1]],
            };
            let [da0, da1, _] = fa.modifier.relief_jet(rho_p);
            let h = rho_p - da0 - fa.offset;
            let l0 = rho_g - ideal.overlap + da0 + fa.offset;
            let e = Expansion::new(&fa, &fb, [rho_p, rho_g], h, l0, da1);
            let base = ideal.overlap - fa.offset - fb.offset;
            // The Newton steps carry the removals' jets along their piece: the same point
            // as evaluated afresh, to rounding, where no break lies between.
            for (x, t) in [(0.0, 1.2e-4), (0.0, -8e-5), (5e-5, -2e-6), (-1e-4, 3e-5)] {
                let Crossing::None(end) = e.crossing(x, e.end(x), x + t, e.end(x + t)) else {
                    continue;
                };
                let (moved, fresh) = (e.at(x).moved(&e, x, t, end), e.at(x + t));
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                assert!(close(moved.value, fresh.value, 1e-5), "{x} {t}");
                assert!(close(moved.d1, fresh.d1, 1.0) && close(moved.d2, fresh.d2, 1e3));
                assert!(close(moved.removals[0], fresh.removals[0], 1e-5));
                assert!(close(moved.removals[1], fresh.removals[1], 1e-5));
                assert_eq!(moved.rho_b, fresh.rho_b);
                moved_checked += 1;
            }
            for x in [-3e-4, -1e-4, -3e-5, 0.0, 3e-5, 1e-4, 3e-4] {
                let exact = local.eval(rho_p + x).unwrap();
                let model = e.at(x);
                let [depth_bound, rho_b_bound] = e.omitted(x, model.slopes[1]);
                let (depth_error, rho_b_error) = (
                    (base + model.value - exact.depth).abs(),
                    (model.rho_b - exact.rho_b).abs(),
                );
                eprintln!(
                    "ρ_p {rho_p}, x {x:e}: depth {depth_error:e} (bound {depth_bound:e}), \
                     ρ_B {rho_b_error:e} (bound {rho_b_bound:e})"
                );
                if depth_bound.is_infinite() {
                    continue;
                }
                // Within the bounds, plus the rounding of the depth (~1e-17 m) and of ρ_B.
                assert!(depth_error <= depth_bound + 1e-16, "ρ_p {rho_p}, x {x}");
                assert!(rho_b_error <= rho_b_bound + 1e-16, "ρ_p {rho_p}, x {x}");
                checked += 1;
            }
        }
        assert!(checked >= 30, "{checked}");
        assert!(moved_checked >= 12, "{moved_checked}");
    }
}
