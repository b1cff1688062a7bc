//! The exhaustive search for the modified contact: Brent's method over the bracket, cut where
//! δ' jumps up, and the derivative polish. The reference the fast path is tested against.

use super::*;

/// The exhaustive search of [`Refinement`]'s bracket for the maximiser of δ(s). Where δ' jumps
/// up inside the bracket (A's rounding start under a tip relief on A, B's involute end under a
/// tip relief on B, see [`fast`]) δ may have a maximum on each side: the bracket is cut there
/// and each piece searched, the deeper result kept (one Brent search over both could stop at
/// the shallower one).
pub(super) fn exhaustive(r: &Refinement, measured: bool) -> f64 {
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

/// Newton steps on the central-difference derivative of `f` from `x` (a maximiser located
/// by function values, accurate only to ~√ε): each step (at most 10 h) x − h (f₊ − f₋) / (2 (f₊ − 2f₀ + f₋))
/// with h = 1e-7 m, whose rounding noise moves the root by ~ε|f| / (h |f''|) ≈ 1e-12 m. Kept
/// only while it stays inside [a, b], the curvature is negative and the value does not fall.
pub(super) fn polish_max(f: &impl Fn(f64) -> f64, x: f64, a: f64, b: f64) -> f64 {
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
pub(super) fn brent_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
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
