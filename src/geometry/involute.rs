//! The involute function inv α = tan α − α and its inverse.

/// inv α = tan α − α.
pub fn inv(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

/// Inverse of the involute function on [0, π/2): the α with tan α − α = `value` (`value` ≥ 0).
///
/// Newton iteration from the series start α ≈ (3 v)^{1/3}; converges to machine precision in a
/// handful of steps for the values met in gearing.
pub fn inv_inverse(value: f64) -> f64 {
    if value <= 0.0 {
        return 0.0;
    }
    let mut alpha = (3.0 * value).cbrt().min(1.5);
    for _ in 0..50 {
        let t = alpha.tan();
        let f = t - alpha - value;
        let df = t * t; // d/dα (tan α − α) = tan² α
        let step = f / df;
        alpha -= step;
        if step.abs() < 1e-15 * alpha.max(1e-300) {
            break;
        }
    }
    alpha
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn involute_of_twenty_degrees_matches_tables() {
        // inv 20° = 0.014904383867336 (tabulated).
        assert!((inv(20f64.to_radians()) - 0.014_904_383_867_336).abs() < 1e-14);
    }

    #[test]
    fn inverse_involute_round_trips() {
        for deg in [1.0, 5.0, 14.5, 20.0, 25.0, 35.0, 50.0, 70.0] {
            let a = f64::to_radians(deg);
            assert!((inv_inverse(inv(a)) - a).abs() < 1e-13, "{deg}");
        }
    }
}
