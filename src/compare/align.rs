//! Two signals on a common abscissa: linear interpolation on the union of their samples inside
//! the overlap, and the largest difference against the tolerance.

use super::{Signal, Tolerance};

/// How many out-of-tolerance abscissae a comparison lists (the count is always complete).
pub const LISTED_EXCEEDANCES: usize = 20;

/// One signal's comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SignalComparison {
    pub name: String,
    /// Column or entity in the baseline and the current file.
    pub baseline_source: String,
    pub current_source: String,
    pub unit: &'static str,
    /// Abscissae compared.
    pub points: usize,
    /// Largest |baseline value| over the compared abscissae (the tolerance's scale).
    pub scale: f64,
    /// Largest |current − baseline|.
    pub max_difference: f64,
    /// Where it is (abscissa, after alignment).
    pub at: f64,
    pub baseline_value: f64,
    pub current_value: f64,
    /// `abs + rel · scale`.
    pub allowed: f64,
    /// `max_difference / allowed` (infinite when nothing is allowed and it differs).
    pub excess: f64,
    pub moved: bool,
    /// Number of abscissae where the difference exceeds `allowed`.
    pub exceedances: usize,
    /// The first [`LISTED_EXCEEDANCES`] of them.
    pub exceeded_at: Vec<f64>,
}

/// `difference / allowed`, with 0/0 = 0 and NaN as infinite (a NaN never passes).
pub fn excess(difference: f64, allowed: f64) -> f64 {
    if difference.is_nan() || allowed.is_nan() {
        f64::INFINITY
    } else if difference == 0.0 {
        0.0
    } else {
        difference / allowed
    }
}

/// `difference ≤ allowed`, false when either is NaN.
pub fn within(difference: f64, allowed: f64) -> bool {
    matches!(
        difference.partial_cmp(&allowed),
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    )
}

/// The value of `s` at `x` by linear interpolation between its samples; outside them 0 for a
/// [`Signal::zero_outside`] signal, otherwise `None`.
pub fn value_at(s: &Signal, x: f64) -> Option<f64> {
    let (first, last) = (*s.x.first()?, *s.x.last()?);
    if x < first || x > last {
        return s.zero_outside.then_some(0.0);
    }
    let i = s.x.partition_point(|&xi| xi < x);
    if i < s.x.len() && s.x[i] == x {
        return Some(s.y[i]);
    }
    // first < x < last, so 0 < i < len.
    let (x0, x1, y0, y1) = (s.x[i - 1], s.x[i], s.y[i - 1], s.y[i]);
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}

/// The sorted, deduplicated union of the two signals' abscissae inside `[lo, hi]`.
fn grid(a: &Signal, b: &Signal, (lo, hi): (f64, f64)) -> Vec<f64> {
    let mut xs: Vec<f64> =
        a.x.iter()
            .chain(&b.x)
            .copied()
            .filter(|x| (lo..=hi).contains(x))
            .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

/// Compares `current` with `baseline` on the overlap `[lo, hi]`; `None` if they have no
/// abscissa in common there.
pub fn compare_signal(
    baseline: &Signal,
    current: &Signal,
    overlap: (f64, f64),
    tol: &Tolerance,
) -> Option<SignalComparison> {
    let pairs: Vec<(f64, f64, f64)> = grid(baseline, current, overlap)
        .into_iter()
        .filter_map(|x| Some((x, value_at(baseline, x)?, value_at(current, x)?)))
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let scale = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let allowed = tol.abs + tol.rel * scale;
    let mut worst = (f64::NEG_INFINITY, pairs[0]);
    let mut exceeded_at = Vec::new();
    let mut exceedances = 0;
    for &p in &pairs {
        let d = (p.2 - p.1).abs();
        let d_key = if d.is_nan() { f64::INFINITY } else { d };
        if d_key > worst.0 {
            worst = (d_key, p);
        }
        // NaN-safe: a NaN difference is outside.
        if !within(d, allowed) {
            exceedances += 1;
            if exceeded_at.len() < LISTED_EXCEEDANCES {
                exceeded_at.push(p.0);
            }
        }
    }
    let (_, (at, b, c)) = worst;
    let max_difference = (c - b).abs();
    Some(SignalComparison {
        name: baseline.name.clone(),
        baseline_source: baseline.source.clone(),
        current_source: current.source.clone(),
        unit: baseline.unit,
        points: pairs.len(),
        scale,
        max_difference,
        at,
        baseline_value: b,
        current_value: c,
        allowed,
        excess: excess(max_difference, allowed),
        moved: exceedances > 0,
        exceedances,
        exceeded_at,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(x: &[f64], y: &[f64]) -> Signal {
        Signal {
            name: "s".into(),
            source: "s".into(),
            unit: "N",
            x: x.to_vec(),
            y: y.to_vec(),
            zero_outside: false,
        }
    }

    #[test]
    fn interpolation_is_exact_for_a_straight_line_sampled_differently() {
        // y = 3x + 1 on two different grids: linear interpolation reproduces a line exactly
        // (up to rounding, 1e-12 of values ≈ 10).
        let a = signal(&[0.0, 1.0, 2.0, 3.0], &[1.0, 4.0, 7.0, 10.0]);
        let xb = [0.5, 1.25, 2.75];
        let b = signal(&xb, &xb.map(|x| 3.0 * x + 1.0));
        let tol = Tolerance {
            rel: 0.0,
            abs: 1e-12,
        };
        let r = compare_signal(&a, &b, (0.5, 2.75), &tol).expect("overlap");
        // 1 and 2 from the first, 0.5, 1.25 and 2.75 from the second.
        assert_eq!(r.points, 5, "union of the samples inside the overlap");
        assert!(r.max_difference < 1e-12, "{}", r.max_difference);
        assert!(!r.moved);
    }

    #[test]
    fn the_largest_difference_and_every_exceedance_are_found() {
        let a = signal(&[0.0, 1.0, 2.0, 3.0], &[10.0, 10.0, 10.0, 10.0]);
        let b = signal(&[0.0, 1.0, 2.0, 3.0], &[10.0, 10.5, 10.0, 12.0]);
        // Allowed: 0 + 0.01 · 10 = 0.1.
        let tol = Tolerance {
            rel: 0.01,
            abs: 0.0,
        };
        let r = compare_signal(&a, &b, (0.0, 3.0), &tol).expect("overlap");
        assert_eq!((r.at, r.max_difference), (3.0, 2.0));
        assert!((r.allowed - 0.1).abs() < 1e-15);
        assert!((r.excess - 20.0).abs() < 1e-12);
        assert_eq!(r.exceeded_at, vec![1.0, 3.0]);
    }

    #[test]
    fn a_signal_zero_outside_its_samples_reads_zero_there() {
        let mut a = signal(&[1.0, 2.0], &[0.0, 5.0]);
        a.zero_outside = true;
        assert_eq!(value_at(&a, 0.5), Some(0.0));
        assert_eq!(value_at(&a, 1.5), Some(2.5));
        a.zero_outside = false;
        assert_eq!(value_at(&a, 0.5), None);
    }

    #[test]
    fn a_nan_never_passes() {
        let a = signal(&[0.0], &[1.0]);
        let b = signal(&[0.0], &[f64::NAN]);
        let tol = Tolerance { rel: 1.0, abs: 1.0 };
        let r = compare_signal(&a, &b, (0.0, 0.0), &tol).expect("overlap");
        assert!(r.moved && r.excess.is_infinite());
    }
}
