//! Newton's method for the modified contact on the exact local model ([`Local`]): both
//! modified involutes written about the unmodified contact, with no trigonometric function,
//! and the maximum at a removal's break ([`kink`]). See the parent module's docs.

use super::*;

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
pub(super) fn newton(
    local: &Local,
    mut x: f64,
    known: Option<Jet>,
    lo: f64,
    hi: f64,
) -> Option<(f64, Jet)> {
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
pub(super) enum Break {
    A(f64),
    B(f64),
}

/// The maximum of δ at a break of a removal's slope (the start of a linear relief, where δ'
/// jumps down), from a point `x` (jet `j`) near it. The break's place in ρ_A: A's own, or
/// where B's roll length reaches B's (Newton's method on ρ_B(ρ_A) with its exact rate, to
/// 1e-14 m). It is the maximum when δ' > 0 just below it and δ' < 0 just above (at ±1e-12 m:
/// a smooth maximum that close to the break lies within ~1e-12 m of it); its jet is the one
/// below carried over the 1e-12 m ([`Jet::step`]). Else None.
pub(super) fn kink(
    local: &Local,
    x: f64,
    j: Jet,
    at: Break,
    lo: f64,
    hi: f64,
) -> Option<(f64, Jet)> {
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
pub(super) fn predict(l: &Local) -> f64 {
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
pub(super) struct Jet {
    pub(super) depth: f64,
    pub(super) d1: f64,
    pub(super) d2: f64,
    pub(super) y: [f64; 2],
    pub(super) e_b: [f64; 2],
    pub(super) rho_b: f64,
    pub(super) removal_b: f64,
    pub(super) v: [f64; 2],
    pub(super) acc: [f64; 2],
    /// dφ_B/dρ = −p/ℓ (as −turn_rate), dρ_B/dρ = g_B p/ℓ, dΔ_B/dρ_B.
    pub(super) turn_rate: f64,
    pub(super) rate_b: f64,
    pub(super) slope_b: f64,
}

impl Jet {
    /// The jet's point moved by `t` along A's roll length, to second order in Y and δ and first
    /// order in B's quantities (de_B/dρ = −u p/ℓ, dρ_B/dρ = g_B p/ℓ). For |t| ≤ 2e-8 m the
    /// omitted terms are: in Y, |Y‴| t³/6 with |Y‴| ~ 1/g_A² ≈ 500 m⁻² (≈ 1e-21 m); in δ,
    /// |δ‴| t³/6 with |δ‴| ≲ 1e4 m⁻² (≈ 1e-20 m); in ρ_B, |ρ_B''| t²/2 with ρ_B'' ≈
    /// −g_B/(g_A ℓ) − g_B² ρ_A²/(g_A² ℓ³) ≲ 1e4 m⁻¹ for ℓ ≥ 5 mm, ρ_A ≤ 35 mm (≈ 2e-12 m, and B's
    /// point and flank coordinate with it); in e_B, (p t/ℓ)² ≲ 1e-11 (p ≤ 0.75).
    pub(super) fn step(&self, t: f64) -> Jet {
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
pub(super) struct Local<'a, 'b> {
    pub(super) fa: &'b Flank<'a>,
    pub(super) fb: &'b Flank<'a>,
    /// A's anchor: roll length ρ0 [m], e(ψ0) and e(ψ0 + π/2).
    pub(super) rho_a0: f64,
    pub(super) e0: [f64; 2],
    pub(super) n0: [f64; 2],
    /// B's roll length at the anchor's contact [m] and e(φ0) there.
    pub(super) rho_b0: f64,
    pub(super) eb0: [f64; 2],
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
    pub(super) fn eval(&self, rho: f64) -> Option<Jet> {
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
    pub(super) fn geometric(&self, a: Member, rho: f64, j: &Jet) -> Geometric {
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
pub(super) fn small_sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.05 {
        return x.sin_cos();
    }
    // Nested Horner forms with the reciprocals of the factorials' ratios folded at compile
    // time (a multiplication where a division by each constant would cost its latency).
    let x2 = x * x;
    let sin = x
        * (1.0
            - x2 * (1.0 / 6.0)
                * (1.0
                    - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0)))));
    let cos = 1.0
        - x2 * 0.5
            * (1.0
                - x2 * (1.0 / 12.0)
                    * (1.0
                        - x2 * (1.0 / 30.0)
                            * (1.0 - x2 * (1.0 / 56.0) * (1.0 - x2 * (1.0 / 90.0)))));
    (sin, cos)
}
