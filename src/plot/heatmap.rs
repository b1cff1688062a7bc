//! A colour map over a rectangular grid with a colour bar (the waterfall: speed × order, colour
//! the amplitude). Colours from plotters' viridis map (perceptually uniform, legible in grey
//! and to most colour-blind readers); cells are drawn as filled rectangles between the
//! midpoints of neighbouring grid values, so an uneven grid keeps its true spacing.

use super::{format_tick, Figure};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

/// A colour map: `values[i][j]` at x = `x[i]`, y = `y[j]` (both increasing), drawn with the
/// colour of its place in `range` (values outside it take the nearest end; non-finite values
/// leave their cell blank).
#[derive(Debug, Clone, Default)]
pub struct HeatMap {
    pub title: String,
    /// Axis titles with units.
    pub x_label: String,
    pub y_label: String,
    /// Title of the colour bar with its unit.
    pub value_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub values: Vec<Vec<f64>>,
    /// Colour range (low, high); `None`: the finite values' range.
    pub range: Option<(f64, f64)>,
    /// Per column, a factor on its y values (`None`: 1): the waterfall over frequency draws
    /// column i's orders at order × n_i / 60 Hz, so each column keeps its own cells.
    pub column_scale: Option<Vec<f64>>,
}

/// Edges of the cells around increasing centres `c`: midpoints, the ends half a spacing out.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

impl HeatMap {
    /// The colour range: `range`, else that of the finite values.
    fn value_range(&self) -> anyhow::Result<(f64, f64)> {
        if let Some(r) = self.range {
            return Ok(r);
        }
        let (lo, hi) = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            anyhow::bail!("nothing to plot: no finite value in the colour map");
        }
        Ok(if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, hi + 1.0)
        })
    }

    /// The corners of cell (`i`, `j`): between the midpoints of its neighbours in x and in y,
    /// the y edges times its column's scale.
    pub fn cell(&self, i: usize, j: usize) -> [(f64, f64); 2] {
        let (xe, ye) = (edges(&self.x), edges(&self.y));
        let f = self.column_scale.as_ref().map_or(1.0, |s| s[i]);
        [(xe[i], f * ye[j]), (xe[i + 1], f * ye[j + 1])]
    }

    fn check(&self) -> anyhow::Result<()> {
        if self.x.is_empty() || self.y.is_empty() {
            anyhow::bail!("nothing to plot: an empty colour map");
        }
        if self.values.len() != self.x.len() || self.values.iter().any(|c| c.len() != self.y.len())
        {
            anyhow::bail!("colour map: values do not match the grid");
        }
        if let Some(s) = &self.column_scale {
            if s.len() != self.x.len() || s.iter().any(|f| !(f.is_finite() && *f > 0.0)) {
                anyhow::bail!("colour map: a column scale for every column, each finite and > 0");
            }
        }
        Ok(())
    }
}

/// Colour of `v` in `(lo, hi)`.
fn colour(v: f64, (lo, hi): (f64, f64)) -> RGBColor {
    let t = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
    ViridisRGB::get_color(t)
}

impl Figure for HeatMap {
    fn render_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("{e}");
        self.check()?;
        let range = self.value_range()?;
        root.fill(&WHITE).map_err(err)?;
        let (w, _) = root.dim_in_pixel();
        let bar_width = 190.min(w / 4);
        let (main, bar) = root.split_horizontally(w - bar_width);
        let (xe, ye) = (edges(&self.x), edges(&self.y));
        let scale = |i: usize| self.column_scale.as_ref().map_or(1.0, |s| s[i]);
        let (x0, x1) = (xe[0], xe[xe.len() - 1]);
        let scales = (0..self.x.len()).map(scale);
        let (lo, hi) = scales.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
        let (y0, y1) = ((ye[0] * lo).min(ye[0] * hi), ye[ye.len() - 1] * hi);
        let mut c = ChartBuilder::on(&main)
            .caption(&self.title, ("sans-serif", 30))
            .margin(20)
            .x_label_area_size(70)
            .y_label_area_size(110)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        for (i, col) in self.values.iter().enumerate() {
            c.draw_series(
                col.iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(j, &v)| Rectangle::new(self.cell(i, j), colour(v, range).filled())),
            )
            .map_err(err)?;
        }
        c.configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style(("sans-serif", 24))
            .label_style(("sans-serif", 20))
            .x_label_formatter(&|v| format_tick(*v))
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(err)?;
        // The colour bar: 100 bands over the range, its axis titled with the value's unit.
        let mut b = ChartBuilder::on(&bar)
            .margin_top(70)
            .margin_bottom(90)
            .margin_right(20)
            .y_label_area_size(110)
            .build_cartesian_2d(0.0..1.0, range.0..range.1)
            .map_err(err)?;
        let bands = 100;
        let dv = (range.1 - range.0) / f64::from(bands);
        b.draw_series((0..bands).map(|k| {
            let v = range.0 + dv * f64::from(k);
            Rectangle::new(
                [(0.0, v), (1.0, v + dv)],
                colour(v + 0.5 * dv, range).filled(),
            )
        }))
        .map_err(err)?;
        b.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.value_label.as_str())
            .axis_desc_style(("sans-serif", 22))
            .label_style(("sans-serif", 20))
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(err)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_edges_lie_midway_and_half_a_spacing_beyond_the_ends() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[3.0]), vec![2.5, 3.5]);
    }

    #[test]
    fn a_column_scale_puts_each_order_at_its_frequency() {
        // The waterfall over frequency: orders 10, 20, 30 at 1000 and 3000 rpm, each column
        // scaled by n / 60; order 20 at 3000 rpm is f = 20 · 3000 / 60 = 1000 Hz.
        let map = HeatMap {
            x: vec![1000.0, 3000.0],
            y: vec![10.0, 20.0, 30.0],
            values: vec![vec![0.0; 3]; 2],
            column_scale: Some(vec![1000.0 / 60.0, 3000.0 / 60.0]),
            ..HeatMap::default()
        };
        let [(_, f0), (_, f1)] = map.cell(1, 1);
        assert!((f0 - 15.0 * 50.0).abs() < 1e-9 && (f1 - 25.0 * 50.0).abs() < 1e-9);
        assert!(f0 < 1000.0 && 1000.0 < f1);
        let [(x0, _), (x1, _)] = map.cell(0, 0);
        assert_eq!((x0, x1), (0.0, 2000.0));
        assert!(map.check().is_ok());
        let bad = HeatMap {
            column_scale: Some(vec![1.0]),
            ..map
        };
        assert!(bad.check().is_err(), "a scale for every column");
    }

    #[test]
    fn the_ends_of_the_range_take_the_ends_of_the_colour_map() {
        let r = (-60.0, 0.0);
        assert_eq!(colour(-100.0, r), ViridisRGB::get_color(0.0));
        assert_eq!(colour(5.0, r), ViridisRGB::get_color(1.0));
        assert_ne!(colour(-30.0, r), colour(-31.0, r));
    }
}
