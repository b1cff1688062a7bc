//! The extremes of the window quantities of a run (the peak-to-peak bearing forces of eqs 39–40
//! and the largest tooth force), from the samples at the grid times t_k = k Δt.
//!
//! A sampled maximum misses the true one by up to ≈ (ω Δt)²/8 of the amplitude of a component at
//! ω: 1.4 % of the amplitude at the stiffest mode (≈ 3.4e4 rad/s) for a 10 µs step. Where a
//! sample is a local extreme of its two neighbours, the vertex of the parabola through the three
//! (for a sinusoid the error falls as Δt⁴: 4.5e-4 of the amplitude at 20 samples per
//! period, against 2.5 % sampled) counts as a candidate as well, so the extreme reported is
//! the larger of the sampled one and the vertex.

/// Quantities tracked: the four bearing components (pinion n, f, gear n, f) and the largest
/// elastic tooth force.
const QUANTITIES: usize = 5;

/// Running extremes over a window of equally spaced samples.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extremes {
    min: [f64; QUANTITIES],
    max: [f64; QUANTITIES],
    /// The last two samples (older first) and how many of them are filled; kept across windows
    /// ([`Self::next_window`]) since an extreme can fall at a window's first sample.
    recent: [[f64; QUANTITIES]; 2],
    filled: usize,
}

/// The extreme value of the parabola through (−1, a), (0, b), (1, c) (a, b, c equally spaced),
/// where b is a local extreme of the three.
fn vertex(a: f64, b: f64, c: f64) -> f64 {
    let curvature = a - 2.0 * b + c;
    if curvature == 0.0 {
        return b;
    }
    let offset = 0.5 * (a - c) / curvature;
    b - 0.25 * (a - c) * offset
}

impl Extremes {
    pub(crate) fn new() -> Self {
        Self {
            min: [f64::INFINITY; QUANTITIES],
            max: [f64::NEG_INFINITY; QUANTITIES],
            recent: [[0.0; QUANTITIES]; 2],
            filled: 0,
        }
    }

    /// Empty extremes for the next window, continuing from this one's last samples.
    pub(crate) fn next_window(&self) -> Self {
        Self {
            min: [f64::INFINITY; QUANTITIES],
            max: [f64::NEG_INFINITY; QUANTITIES],
            ..*self
        }
    }

    /// Adds the sample of the bearing components `bearing` [N] and the largest tooth force
    /// `max_force` [N].
    pub(crate) fn add(&mut self, bearing: [f64; 4], max_force: f64) {
        let v = [bearing[0], bearing[1], bearing[2], bearing[3], max_force];
        for ((lo, hi), x) in self.min.iter_mut().zip(self.max.iter_mut()).zip(v) {
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
        if self.filled == 2 {
            for (i, &c) in v.iter().enumerate() {
                let (a, b) = (self.recent[0][i], self.recent[1][i]);
                if b >= a && b >= c {
                    self.max[i] = self.max[i].max(vertex(a, b, c));
                } else if b <= a && b <= c {
                    self.min[i] = self.min[i].min(vertex(a, b, c));
                }
            }
        }
        self.recent = [self.recent[1], v];
        self.filled = (self.filled + 1).min(2);
    }

    /// Peak-to-peak of the four bearing components and the largest tooth force (0 over an empty
    /// window).
    pub(crate) fn peak_to_peak_and_max(&self) -> ([f64; 4], f64) {
        let pp = |i: usize| {
            if self.max[i] >= self.min[i] {
                self.max[i] - self.min[i]
            } else {
                0.0
            }
        };
        ([pp(0), pp(1), pp(2), pp(3)], self.max[4].max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vertex_of_a_sampled_parabola_is_its_extreme() {
        // y = 5 − 3 (x − 0.3)² sampled at −1, 0, 1: maximum 5 at x = 0.3.
        let y = |x: f64| 5.0 - 3.0 * (x - 0.3) * (x - 0.3);
        assert!((vertex(y(-1.0), y(0.0), y(1.0)) - 5.0).abs() < 1e-14);
        assert_eq!(vertex(2.0, 2.0, 2.0), 2.0);
    }

    #[test]
    fn a_sampled_sine_s_peak_to_peak_is_found_to_fourth_order() {
        // sin(ωt) sampled at 20 points per period, over phases of the grid: the samples alone
        // miss the peak-to-peak 2 by up to 2(1 − cos(π/20)) = 0.025, the vertices by 4.5e-4.
        let (mut worst, mut worst_sampled) = (0.0f64, 0.0f64);
        for j in 0..20 {
            let phase = f64::from(j) / 20.0;
            let mut ext = Extremes::new();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..45 {
                let v = (std::f64::consts::TAU * (f64::from(k) + phase) / 20.0).sin();
                ext.add([v, 0.0, 0.0, 0.0], 10.0 + v);
                (lo, hi) = (lo.min(v), hi.max(v));
            }
            let (pp, max) = ext.peak_to_peak_and_max();
            worst = worst.max((pp[0] - 2.0).abs()).max(2.0 * (max - 11.0).abs());
            worst_sampled = worst_sampled.max((hi - lo - 2.0).abs());
        }
        assert!(worst < 6e-4, "{worst:e}");
        assert!(worst_sampled > 2e-2, "{worst_sampled:e}");
    }

    #[test]
    fn a_window_continues_from_the_last_samples_of_the_one_before() {
        let mut ext = Extremes::new();
        ext.add([0.0; 4], 1.0);
        ext.add([0.0; 4], 3.0);
        let mut next = ext.next_window();
        next.add([0.0; 4], 1.0);
        // The vertex through 1, 3, 1 is 3; the window holds only the sample 1 but the vertex
        // of its first triple counts.
        assert_eq!(next.peak_to_peak_and_max().1, 3.0);
        assert_eq!(Extremes::new().peak_to_peak_and_max(), ([0.0; 4], 0.0));
    }
}
