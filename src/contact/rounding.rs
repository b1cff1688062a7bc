//! `floor`, `ceil` and `round` of the contact search without a library call.
//!
//! On the baseline x86-64 target (no SSE4.1 `roundsd`) `f64::floor`, `ceil` and `round` are
//! calls into the compiler's soft-float library, and the contact search takes several of them
//! per candidate pair (the tooth reduction, the candidate window, the matching tooth, the roll
//! angle's branch): about 2 % of a run's instructions and time. Below 2⁵² in magnitude every
//! `f64` with a fraction converts exactly to `i64` by truncation (one instruction), and
//! x − trunc(x) is exact, so each function here is the library's, bit for bit (the sign of a
//! zero aside, which no caller uses); outside that range, and for NaN and ±∞, it is the
//! library call itself.

/// Magnitudes below which [`trunc_fast`] converts through `i64` (2⁵²: every larger `f64` is
/// an integer already).
const EXACT: f64 = 4_503_599_627_370_496.0;

/// trunc x through `i64` where that is exact, else None.
#[inline]
fn trunc_fast(x: f64) -> Option<f64> {
    (x.abs() < EXACT).then_some(x as i64 as f64)
}

/// ⌊x⌋ ([`f64::floor`]; 0.0 where the library gives −0.0).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    match trunc_fast(x) {
        Some(t) if x < t => t - 1.0,
        Some(t) => t,
        None => x.floor(),
    }
}

/// ⌈x⌉ ([`f64::ceil`]; 0.0 where the library gives −0.0).
#[inline]
pub(crate) fn ceil(x: f64) -> f64 {
    match trunc_fast(x) {
        Some(t) if x > t => t + 1.0,
        Some(t) => t,
        None => x.ceil(),
    }
}

/// x rounded to the nearest integer, halves away from zero ([`f64::round`]; 0.0 where the
/// library gives −0.0).
#[inline]
pub(crate) fn round(x: f64) -> f64 {
    match trunc_fast(x) {
        Some(t) => {
            let fraction = x - t;
            if fraction >= 0.5 {
                t + 1.0
            } else if fraction <= -0.5 {
                t - 1.0
            } else {
                t
            }
        }
        None => x.round(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values where rounding is delicate: halves and their neighbours, integers and theirs,
    /// tiny and huge magnitudes, the 2⁵² boundary, non-finite values; then a dense sweep.
    fn probes() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            0.5,
            -0.5,
            0.49999999999999994,
            -0.49999999999999994,
            1.5,
            -1.5,
            2.5,
            -2.5,
            EXACT,
            -EXACT,
            EXACT - 0.5,
            -(EXACT - 0.5),
            EXACT * 2.0 + 2.0,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for k in -40..=40 {
            let k = f64::from(k);
            for base in [k, k + 0.5, k * 1e6 + 0.5, k * 1e12 + 0.5] {
                v.extend([base, base.next_up(), base.next_down()]);
            }
        }
        for i in 0..20_000 {
            // Irrational steps through ±1e4.
            v.push((f64::from(i) - 10_000.0) * std::f64::consts::E * 0.3713);
        }
        v
    }

    fn same(a: f64, b: f64) -> bool {
        // Equal values (a zero's sign is not held), or both NaN.
        a == b || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn floor_ceil_and_round_are_the_librarys() {
        for x in probes() {
            assert!(same(floor(x), x.floor()), "floor {x:e}");
            assert!(same(ceil(x), x.ceil()), "ceil {x:e}");
            assert!(same(round(x), x.round()), "round {x:e}");
        }
        assert!(floor(f64::NAN).is_nan() && ceil(f64::NAN).is_nan() && round(f64::NAN).is_nan());
    }
}
