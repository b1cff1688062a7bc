//! Axis ticks at 1, 2 and 5 × 10^k for every plot of the explorer.
//!
//! egui_plot's default grid steps by decades only, and labels a tick only where its decade is
//! at least 20 pt (y) or 60 pt (x) from the next. A curve that spans less than two decades' worth
//! of the axis then gets a single labelled tick — the transmission error of a run in a low plot
//! panel shows one number on its y axis. Here the marks step by the smallest of 1, 2, 5 × 10^k
//! that egui_plot's minimum grid spacing allows, and each mark carries the coarsest step of the
//! nested chain 1 → 5 → 10 (or 2 → 10, 5 → 10) that divides it, so labels thin out on that chain
//! instead of jumping a decade at a time.

use egui_plot::{GridInput, GridMark, Plot};
use std::ops::RangeInclusive;

/// At most this many marks per axis (a degenerate range draws none rather than millions).
const MAX_MARKS: f64 = 2000.0;

/// The leading digit (1, 2 or 5) of a step of the 1-2-5 sequence.
fn mantissa(step: f64) -> f64 {
    (step / 10f64.powf(step.log10().floor())).round()
}

/// The smallest of 1, 2, 5 × 10^k that is at least `min_step` (> 0, finite).
pub fn nice_step(min_step: f64) -> f64 {
    let decade = 10f64.powf(min_step.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&s| s >= min_step * (1.0 - 1e-12))
        .unwrap_or(10.0 * decade)
}

/// The next coarser step of the nested chain: 1 → 5, 2 → 10, 5 → 10 (× 10^k).
fn coarser(step: f64) -> f64 {
    match mantissa(step) as i64 {
        1 => 5.0 * step,
        2 => 5.0 * step,
        _ => 2.0 * step,
    }
}

/// Whether `value` is a whole multiple of `step` (to rounding).
fn is_multiple(value: f64, step: f64) -> bool {
    let q = value / step;
    (q - q.round()).abs() < 1e-6
}

/// The grid marks of one axis (an egui_plot grid spacer).
pub fn grid_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let min_step = input.base_step_size;
    if !(lo.is_finite() && hi.is_finite() && hi > lo && min_step > 0.0 && min_step.is_finite()) {
        return Vec::new();
    }
    let step = nice_step(min_step);
    if (hi - lo) / step > MAX_MARKS {
        return Vec::new();
    }
    let chain: Vec<f64> = std::iter::successors(Some(step), |&s| Some(coarser(s)))
        .take(8)
        .collect();
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|i| {
            let value = i as f64 * step;
            let level = chain
                .iter()
                .rev()
                .find(|&&s| is_multiple(value, s))
                .copied()
                .unwrap_or(step);
            GridMark {
                value,
                step_size: level,
            }
        })
        .collect()
}

/// A tick's label with as many decimals as its step needs (0.5 → one, 0.05 → two).
pub fn tick_label(mark: GridMark, _range: &RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10()).ceil().max(0.0) as usize;
    format!("{:.*}", decimals, mark.value)
}

/// `plot` with 1-2-5 ticks on both axes.
pub fn with_ticks(plot: Plot<'_>) -> Plot<'_> {
    plot.x_grid_spacer(grid_marks)
        .y_grid_spacer(grid_marks)
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_the_smallest_one_two_five_above_the_minimum() {
        for (min, want) in [
            (0.7, 1.0),
            (1.0, 1.0),
            (1.3, 2.0),
            (2.5, 5.0),
            (7.0, 10.0),
            (0.013, 0.02),
            (420.0, 500.0),
        ] {
            assert!(
                (nice_step(min) - want).abs() < 1e-12 * want,
                "{min}: {}",
                nice_step(min)
            );
        }
    }

    #[test]
    fn marks_cover_the_range_and_carry_the_coarsest_dividing_step() {
        let marks = grid_marks(GridInput {
            bounds: (-3.1, 27.0),
            base_step_size: 0.9,
        });
        let values: Vec<f64> = marks.iter().map(|m| m.value).collect();
        assert_eq!(values.first(), Some(&-3.0));
        assert_eq!(values.last(), Some(&27.0));
        assert_eq!(values.len(), 31);
        let level = |v: f64| marks.iter().find(|m| m.value == v).map(|m| m.step_size);
        assert_eq!(level(7.0), Some(1.0));
        assert_eq!(level(15.0), Some(5.0));
        assert_eq!(level(20.0), Some(10.0));
        assert_eq!(
            level(0.0),
            Some(5000.0),
            "zero divides every step of the chain"
        );
    }

    #[test]
    fn degenerate_ranges_draw_no_marks() {
        for (bounds, step) in [
            ((0.0, 0.0), 1.0),
            ((f64::NAN, 1.0), 1.0),
            ((0.0, 1.0), 0.0),
            ((0.0, 1e12), 1e-3),
        ] {
            assert!(grid_marks(GridInput {
                bounds,
                base_step_size: step
            })
            .is_empty());
        }
    }

    #[test]
    fn labels_have_the_decimals_their_step_needs() {
        let at = |value, step_size| tick_label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(at(0.5, 0.5), "0.5");
        assert_eq!(at(2.5, 0.5), "2.5");
        assert_eq!(at(0.05, 0.05), "0.05");
        assert_eq!(at(300.0, 100.0), "300");
        assert_eq!(at(-20.0, 10.0), "-20");
    }
}
