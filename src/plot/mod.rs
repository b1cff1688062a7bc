//! Figures as files (PNG or SVG), headless, with `plotters` (feature `plot`).
//!
//! One chart type covers the figures of the analysis commands: x–y curves, point markers,
//! stems (spectrum bars) and labelled vertical markers (critical speeds). Text is drawn with the
//! Ubuntu Light face embedded by `epaint_default_fonts` through plotters' `ab_glyph` backend, so
//! no system font (fontconfig) is needed; in an SVG the text stays text.
//!
//! Files are written completely or not at all: the figure is drawn in memory (an SVG string,
//! or RGB pixels that the `png` crate encodes) and written through
//! [`gearscope::output::write_atomically`] (a registered temporary, renamed when complete; the
//! signal handler removes it on Ctrl-C).
//!
//! [`figures`] builds the charts of the analyses (Figs 6–15 style); [`heatmap`] draws a colour
//! map with a colour bar (the waterfall).

pub mod figures;
pub mod heatmap;

use anyhow::{bail, Context};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// Default figure size [px]: readable at 1200 × 800.
pub const DEFAULT_SIZE: (u32, u32) = (1200, 800);

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    /// Dashed line.
    Dashed,
    Points,
    /// Vertical stems from y = 0 (spectrum bars).
    Stems,
}

/// One series of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Colour (r, g, b); `None`: the next of the palette.
    pub colour: Option<(u8, u8, u8)>,
}

/// A labelled vertical marker (e.g. a critical speed).
#[derive(Debug, Clone)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// An x–y chart.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    /// Axis titles, with units, e.g. "pinion speed n [rpm]".
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
    /// Axis ranges; `None`: from the data (y from 0 when all data are ≥ 0).
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Text notes at data coordinates.
    pub notes: Vec<(f64, f64, String)>,
    /// Series on a second y axis at the right (another quantity over the same x).
    pub secondary: Option<SecondaryAxis>,
}

/// A second y axis at the right of a chart, with its own series.
#[derive(Debug, Clone, Default)]
pub struct SecondaryAxis {
    /// Axis title with its unit.
    pub label: String,
    pub series: Vec<Series>,
    /// Range; `None`: from the data.
    pub range: Option<(f64, f64)>,
}

/// Image format, from the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    /// The format of `path` (`.png` or `.svg`, any case), or an error naming `flag`.
    pub fn of(path: &Path, flag: &str) -> anyhow::Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(gearscope::Error::out_of_range(
                flag,
                path.display(),
                "a file name ending in.png or.svg",
            )
            .into()),
        }
    }
}

static FONT: Once = Once::new();

/// Registers the embedded font as plotters' "sans-serif" (once).
fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TrueType font shipped by egui; if registration ever failed the
        // charts would error on their first text, which `draw` reports.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

/// Checks the figure size flag: each side 200..= 8000 px.
pub fn check_size(size: (u32, u32), flag: &str) -> anyhow::Result<()> {
    for v in [size.0, size.1] {
        if !(200..=8000).contains(&v) {
            return Err(gearscope::Error::out_of_range(flag, v, "200..= 8000 px").into());
        }
    }
    Ok(())
}

/// Draws `chart` into `path` (PNG or SVG by extension) at `size` pixels.
pub fn draw(chart: &Chart, path: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    draw_figure(chart, path, size)
}

impl Figure for Chart {
    fn render_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        render(self, root)
    }
}

/// Something that draws itself on a plotters drawing area of either backend.
pub trait Figure {
    fn render_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// Draws `figure` into `path` (PNG or SVG by extension) at `size` pixels, atomically.
pub fn draw_figure<F: Figure>(figure: &F, path: &Path, size: (u32, u32)) -> anyhow::Result<()> {
    let format = Format::of(path, "--plot")?;
    check_size(size, "--plot-size")?;
    register_font();
    let context = || format!("drawing {}", path.display());
    match format {
        Format::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                figure.render_on(&root).with_context(context)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("{e}"))
                    .with_context(context)?;
            }
            gearscope::output::write_text_atomically(path, &text)?;
        }
        Format::Png => {
            let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
                figure.render_on(&root).with_context(context)?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("{e}"))
                    .with_context(context)?;
            }
            gearscope::output::write_atomically(path, |w| encode_png(w, &pixels, size, path))?;
        }
    }
    Ok(())
}

/// Encodes RGB pixels as an 8-bit PNG into `w`.
fn encode_png(
    w: &mut impl std::io::Write,
    pixels: &[u8],
    (width, height): (u32, u32),
    path: &Path,
) -> gearscope::Result<()> {
    let io = |e: png::EncodingError| gearscope::Error::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    };
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io)?;
    writer.write_image_data(pixels).map_err(io)?;
    writer.finish().map_err(io)
}

/// Data bounds of the chart's series and markers, padded.
fn bounds(chart: &Chart) -> anyhow::Result<((f64, f64), (f64, f64))> {
    let pts = chart.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
    let mut any = false;
    let mut all_nonneg = true;
    for &(x, y) in pts {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        any = true;
        x0 = x0.min(x);
        x1 = x1.max(x);
        if y < 0.0 {
            all_nonneg = false;
        }
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !any {
        bail!("nothing to plot: no finite data");
    }
    if !all_nonneg {
        // y0 already includes the negative values; y range need not include 0 then.
        let (lo, hi) = chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
        y0 = lo;
        y1 = hi;
    }
    let x = chart.x_range.unwrap_or_else(|| pad(x0, x1, 0.0));
    let y = chart
        .y_range
        .unwrap_or_else(|| pad(y0, y1, if all_nonneg { 0.0 } else { 0.05 }));
    let y = if all_nonneg && chart.y_range.is_none() {
        (0.0, y.1 + 0.05 * (y.1 - 0.0).max(f64::MIN_POSITIVE))
    } else {
        y
    };
    Ok((x, y))
}

fn pad(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - frac * span, hi + frac * span)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - d, hi + d)
    }
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn render<DB: DrawingBackend>(chart: &Chart, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(drawing_error)?;
    let ((x0, x1), (y0, y1)) = bounds(chart)?;
    // The legend goes in a strip below the chart, never over the data.
    let entries = legend_entries(chart);
    let (w, h) = root.dim_in_pixel();
    let strip = legend_strip_height(entries.len(), h);
    let (root, legend_area) = root.split_vertically(h - strip);
    let root = &root;
    let (s0, s1) = secondary_range(chart, (x0, x1))?;
    let mut c = chart_with_axes(root, chart, (x0, x1), (y0, y1), (s0, s1))?;
    draw_primary_series(&mut c, chart)?;
    draw_secondary_axis(&mut c, chart)?;
    draw_notes(&mut c, chart)?;
    draw_markers(&mut c, chart, (x0, x1), (y0, y1))?;
    draw_legend(&legend_area, &entries, w).map_err(drawing_error)?;
    Ok(())
}

/// A plotters drawing error as an `anyhow` error with its message.
fn drawing_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> anyhow::Error {
    anyhow::anyhow!("{e}")
}

/// The coordinates of either axis of a chart: x and y in `f64`.
type Coords = plotters::coord::cartesian::Cartesian2d<
    plotters::coord::types::RangedCoordf64,
    plotters::coord::types::RangedCoordf64,
>;

/// A chart with its secondary axis over the same x (a unit range when it has none).
type DualChart<'a, DB> = plotters::chart::DualCoordChartContext<'a, DB, Coords, Coords>;

/// The secondary axis' range over the x range `(x0, x1)` (a unit range when there is none:
/// nothing is drawn on it).
fn secondary_range(chart: &Chart, (x0, x1): (f64, f64)) -> anyhow::Result<(f64, f64)> {
    let range = match &chart.secondary {
        Some(sec) => {
            bounds(&Chart {
                series: sec.series.clone(),
                x_range: Some((x0, x1)),
                y_range: sec.range,
                ..Chart::default()
            })?
            .1
        }
        None => (0.0, 1.0),
    };
    Ok(range)
}

/// The chart's frame on `root`: caption, label areas (the right one only with a secondary
/// axis), the primary coordinates `(x0, x1)` × `(y0, y1)`, the secondary `(s0, s1)`, and the
/// primary mesh with its axis descriptions and ticks.
fn chart_with_axes<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    chart: &Chart,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (s0, s1): (f64, f64),
) -> anyhow::Result<DualChart<'a, DB>> {
    let mut c = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 30))
        .margin(20)
        .x_label_area_size(70)
        .y_label_area_size(110)
        .right_y_label_area_size(if chart.secondary.is_some() { 110 } else { 0 })
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(drawing_error)?
        .set_secondary_coord(x0..x1, s0..s1);
    c.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .axis_desc_style(("sans-serif", 24))
        .label_style(("sans-serif", 20))
        .y_label_formatter(&|v| format_tick(*v))
        .x_label_formatter(&|v| format_tick(*v))
        .draw()
        .map_err(drawing_error)?;
    Ok(c)
}

/// The series of the primary axis, each in its shape and colour.
fn draw_primary_series<DB: DrawingBackend>(
    c: &mut DualChart<'_, DB>,
    chart: &Chart,
) -> anyhow::Result<()> {
    for (i, s) in chart.series.iter().enumerate() {
        let (shape, _) = series_shape(s, i);
        match shape {
            Shape::Line(pts, style) => c.draw_series(LineSeries::new(pts, style)),
            Shape::Dashed(pts, style) => c.draw_series(DashedLineSeries::new(pts, 12, 8, style)),
            Shape::Points(pts, colour) => {
                c.draw_series(pts.into_iter().map(|p| Circle::new(p, 5, colour.filled())))
            }
            Shape::Stems(pts, colour) => c
                .draw_series(pts.into_iter().map(|(x, y)| {
                    PathElement::new(vec![(x, 0.0), (x, y)], colour.stroke_width(4))
                })),
        }
        .map_err(drawing_error)?;
    }
    Ok(())
}

/// The secondary axis with its description and ticks, and its series (their colours continue
/// after the primary ones).
fn draw_secondary_axis<DB: DrawingBackend>(
    c: &mut DualChart<'_, DB>,
    chart: &Chart,
) -> anyhow::Result<()> {
    if let Some(sec) = &chart.secondary {
        c.configure_secondary_axes()
            .y_desc(sec.label.as_str())
            .axis_desc_style(("sans-serif", 24))
            .label_style(("sans-serif", 20))
            .y_label_formatter(&|v| format_tick(*v))
            .draw()
            .map_err(drawing_error)?;
        for (i, s) in sec.series.iter().enumerate() {
            let (shape, _) = series_shape(s, chart.series.len() + i);
            match shape {
                Shape::Line(pts, style) => c.draw_secondary_series(LineSeries::new(pts, style)),
                Shape::Dashed(pts, style) => {
                    c.draw_secondary_series(DashedLineSeries::new(pts, 12, 8, style))
                }
                Shape::Points(pts, colour) => c.draw_secondary_series(
                    pts.into_iter().map(|p| Circle::new(p, 5, colour.filled())),
                ),
                Shape::Stems(pts, colour) => {
                    c.draw_secondary_series(pts.into_iter().map(|(x, y)| {
                        PathElement::new(vec![(x, 0.0), (x, y)], colour.stroke_width(4))
                    }))
                }
            }
            .map_err(drawing_error)?;
        }
    }
    Ok(())
}

/// The chart's notes: text at data coordinates.
fn draw_notes<DB: DrawingBackend>(c: &mut DualChart<'_, DB>, chart: &Chart) -> anyhow::Result<()> {
    for (x, y, text) in &chart.notes {
        c.draw_series(std::iter::once(Text::new(
            text.clone(),
            (*x, *y),
            ("sans-serif", 20).into_font().color(&BLACK),
        )))
        .map_err(drawing_error)?;
    }
    Ok(())
}

/// The markers inside the x range `(x0, x1)`: a grey vertical line over `(y0, y1)` each, with
/// its label near the top.
fn draw_markers<DB: DrawingBackend>(
    c: &mut DualChart<'_, DB>,
    chart: &Chart,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> anyhow::Result<()> {
    for (i, m) in chart.markers.iter().enumerate() {
        if !(x0..=x1).contains(&m.x) {
            continue;
        }
        let grey = RGBColor(110, 110, 110);
        c.draw_series(std::iter::once(PathElement::new(
            vec![(m.x, y0), (m.x, y1)],
            grey.stroke_width(1),
        )))
        .map_err(drawing_error)?;
        // Stagger the labels so that neighbours do not overlap.
        let frac = 0.97 - 0.05 * (i % 4) as f64;
        c.draw_series(std::iter::once(Text::new(
            m.label.clone(),
            (m.x, y0 + frac * (y1 - y0)),
            ("sans-serif", 18).into_font().color(&grey),
        )))
        .map_err(drawing_error)?;
    }
    Ok(())
}

/// Legend rows [px] and the font size of the legend strip.
const LEGEND_ROW: u32 = 24;
const LEGEND_FONT: u32 = 17;

/// The labelled series of `chart` (primary, then the secondary axis') with their line styles.
fn legend_entries(chart: &Chart) -> Vec<(String, ShapeStyle, bool)> {
    let primary = chart.series.iter().enumerate();
    let secondary = chart
        .secondary
        .iter()
        .flat_map(|sec| sec.series.iter())
        .enumerate()
        .map(|(i, s)| (chart.series.len() + i, s));
    primary
        .chain(secondary)
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(i, s)| {
            let points = matches!(s.style, Style::Points);
            (s.label.clone(), series_shape(s, i).1, points)
        })
        .collect()
}

/// Height [px] of the legend strip for `n` entries in two columns (at most a third of `h`).
fn legend_strip_height(n: usize, h: u32) -> u32 {
    let rows = n.div_ceil(2) as u32;
    if rows == 0 {
        0
    } else {
        (rows * LEGEND_ROW + 16).min(h / 3)
    }
}

/// Draws the legend entries in two columns on `area`, `width` px wide: a swatch of each
/// series' line (or point) and its label.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, ShapeStyle, bool)],
    width: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let column = (width as i32 - 160) / 2;
    for (k, (label, style, points)) in entries.iter().enumerate() {
        let x = 130 + column * (k % 2) as i32;
        let y = 8 + LEGEND_ROW as i32 * (k / 2) as i32 + LEGEND_ROW as i32 / 2;
        if *points {
            area.draw(&Circle::new((x + 15, y), 5, style.color.filled()))?;
        } else {
            area.draw(&PathElement::new(vec![(x, y), (x + 30, y)], *style))?;
        }
        area.draw(&Text::new(
            label.clone(),
            (x + 40, y - LEGEND_FONT as i32 / 2 - 1),
            ("sans-serif", LEGEND_FONT).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

/// A series' finite points in the form it is drawn in.
enum Shape {
    Line(Vec<(f64, f64)>, ShapeStyle),
    Dashed(Vec<(f64, f64)>, ShapeStyle),
    Points(Vec<(f64, f64)>, RGBColor),
    Stems(Vec<(f64, f64)>, RGBColor),
}

/// The shape of series `s` (the `index`-th of the chart: its palette colour) and its legend's
/// line style.
fn series_shape(s: &Series, index: usize) -> (Shape, ShapeStyle) {
    let colour = s
        .colour
        .map_or(COLOURS[index % COLOURS.len()], |(r, g, b)| {
            RGBColor(r, g, b)
        });
    let style = colour.stroke_width(3);
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let shape = match s.style {
        Style::Line => Shape::Line(pts, style),
        Style::Dashed => Shape::Dashed(pts, style),
        Style::Points => Shape::Points(pts, colour),
        Style::Stems => Shape::Stems(pts, colour),
    };
    (shape, style)
}

/// Tick labels: plain for moderate magnitudes, scientific otherwise.
fn format_tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// The TE map: the loaded transmission error's peak-to-peak over the brake torque
/// [µm against N m], solid for `rows`, dashed for `baseline` (the same pair without its
/// modifications) when given, with a marker at the design torque `design_torque` [N m].
pub fn te_map_chart(
    rows: &[gearscope::analysis::te_map::TeMapRow],
    baseline: Option<&[gearscope::analysis::te_map::TeMapRow]>,
    label: &str,
    design_torque: f64,
) -> Chart {
    let curve = |rs: &[gearscope::analysis::te_map::TeMapRow]| {
        rs.iter()
            .map(|r| (r.torque_n_m, r.te_pp_m * 1e6))
            .collect::<Vec<_>>()
    };
    let mut series = vec![Series {
        label: format!("TE peak-to-peak, {label}"),
        points: curve(rows),
        style: Style::Line,
        colour: Some((200, 40, 40)),
    }];
    if let Some(b) = baseline {
        series.push(Series {
            label: "TE peak-to-peak, unmodified flanks".into(),
            points: curve(b),
            style: Style::Dashed,
            colour: Some((40, 80, 200)),
        });
    }
    Chart {
        title: "Loaded static transmission error over the brake torque".into(),
        x_label: "brake torque M_brake [N m]".into(),
        y_label: "transmission error, peak-to-peak [µm]".into(),
        series,
        markers: vec![Marker {
            x: design_torque,
            label: format!("design torque {design_torque:.0} N m"),
        }],
        ..Chart::default()
    }
}
