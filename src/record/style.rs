//! How the recorded scene is drawn: the explorer's colours (`render::style::Palette::default()`,
//! the one colour vocabulary of the docs, explorer and recording; a test checks that the values
//! agree), line widths in the viewer's UI points (so that they read the same at any zoom, like the
//! explorer's pixel widths) and the draw order (higher on top).
//!
//! The scene lies on a backdrop of the explorer's background colour, so that it reads the same on
//! the viewer's light and dark theme.

use crate::contact::ContactKind;
use crate::scene::ContactFrame;

/// An sRGB colour with straight alpha, 8 bits per channel.
pub type Rgba8 = [u8; 4];

const fn opaque(r: u8, g: u8, b: u8) -> Rgba8 {
    [r, g, b, 255]
}

/// Alpha 0–1 to 8 bits, as the explorer's `rgba8(r, g, b, a)` stores it (a × 255, rounded).
const fn alpha(r: u8, g: u8, b: u8, a_percent: u32) -> Rgba8 {
    [r, g, b, ((a_percent * 255 + 50) / 100) as u8]
}

/// The explorer's colours (src/render/style.rs, `Palette::default()`).
pub mod palette {
    use super::{alpha, opaque, Rgba8};
    pub const BACKGROUND: Rgba8 = opaque(24, 27, 33);
    pub const PINION_FILL: Rgba8 = opaque(74, 118, 168);
    pub const GEAR_FILL: Rgba8 = opaque(176, 124, 64);
    pub const OUTLINE: Rgba8 = opaque(12, 14, 18);
    pub const GHOST: Rgba8 = alpha(220, 220, 230, 35);
    pub const BASE_CIRCLE: Rgba8 = alpha(120, 200, 255, 55);
    pub const PITCH_CIRCLE: Rgba8 = alpha(255, 255, 255, 45);
    pub const TIP_CIRCLE: Rgba8 = alpha(255, 170, 120, 55);
    pub const LINE_OF_ACTION: Rgba8 = opaque(236, 222, 92);
    pub const PATH_OF_CONTACT: Rgba8 = opaque(255, 248, 200);
    pub const INVOLUTE_CONTACT: Rgba8 = opaque(60, 220, 110);
    pub const PINION_TIP_CONTACT: Rgba8 = opaque(236, 52, 84);
    pub const GEAR_TIP_CONTACT: Rgba8 = opaque(190, 80, 240);
    pub const BACK_FLANK_CONTACT: Rgba8 = opaque(255, 140, 0);
    pub const FORCE_ARROW: Rgba8 = opaque(250, 250, 250);
    pub const CENTRE_MARK: Rgba8 = opaque(230, 230, 230);
}

/// The marker colour of a contact type (the explorer's `Palette::contact`).
pub fn contact_kind_color(kind: ContactKind) -> Rgba8 {
    match kind {
        ContactKind::InvoluteInvolute => palette::INVOLUTE_CONTACT,
        ContactKind::PinionTipOnGearFlank => palette::PINION_TIP_CONTACT,
        ContactKind::GearTipOnPinionFlank => palette::GEAR_TIP_CONTACT,
    }
}

/// The marker colour of a contact: its type's, or the back-flank colour (the explorer's
/// `Palette::contact_frame`).
pub fn contact_color(c: &ContactFrame) -> Rgba8 {
    if c.back_flank {
        palette::BACK_FLANK_CONTACT
    } else {
        contact_kind_color(c.kind)
    }
}

/// The colour as the SDK takes it.
pub fn rr(c: Rgba8) -> rerun::Color {
    rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

/// Line half-widths in UI points (the explorer's widths in pixels, halved).
pub mod width {
    /// Tooth outline: the explorer's 1.3 px stroke, a little bolder over the fill.
    pub const OUTLINE: f32 = 0.8;
    pub const CIRCLE: f32 = 0.5;
    pub const LINE_OF_ACTION: f32 = 0.9;
    pub const PATH_OF_CONTACT: f32 = 1.2;
    pub const FORCE_ARROW: f32 = 1.0;
}

/// Contact marker radius [UI points] of a contact carrying `force` [N]: the explorer's
/// `RenderOptions::marker_radius_px`, the area growing with the force from 5 (no load) to 14 at
/// 2.5 × the reference force `f_ref`.
pub fn marker_radius(force: f64, f_ref: f64) -> f32 {
    let f = (force / f_ref.max(1e-9)).clamp(0.0, 2.5);
    (5.0 + 5.7 * f.sqrt()) as f32
}

/// Draw order (higher on top).
pub mod order {
    pub const BACKDROP: f32 = -100.0;
    pub const FILL: f32 = 1.0;
    pub const CIRCLES: f32 = 2.0;
    pub const OUTLINE: f32 = 3.0;
    pub const LINE_OF_ACTION: f32 = 4.0;
    pub const PATH_OF_CONTACT: f32 = 5.0;
    pub const FORCE_ARROWS: f32 = 6.0;
    pub const CONTACT_POINTS: f32 = 7.0;
    pub const LABELS: f32 = 8.0;
}

/// Even–odd scanline fill of a closed polygon (last point ≠ first) [m]: horizontal segments
/// `spacing` apart (the first half a spacing above the lowest point), each from an edge crossing
/// to the next. Drawn as line strips of half-width ≥ spacing / 2 they cover the polygon without a
/// gap; their round caps reach at most one half-width beyond the edge, under the outline.
pub fn scanline_fill(polygon: &[[f64; 2]], spacing: f64) -> Vec<[[f32; 2]; 2]> {
    let n = polygon.len();
    if n < 3 || !(spacing.is_finite() && spacing > 0.0) {
        return Vec::new();
    }
    let (lo, hi) = polygon
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[1]), hi.max(p[1]))
        });
    let rows = ((hi - lo) / spacing).floor() as usize;
    let mut segments = Vec::new();
    let mut xs = Vec::new();
    for row in 0..=rows {
        let y = lo + (row as f64 + 0.5) * spacing;
        if y >= hi {
            break;
        }
        xs.clear();
        for i in 0..n {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            // Half-open in y, so that a vertex on the scanline counts once.
            if (a[1] <= y) != (b[1] <= y) {
                xs.push(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            segments.push([[pair[0] as f32, y as f32], [pair[1] as f32, y as f32]]);
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Area of the fill: Σ segment length × spacing, against the polygon's exact area.
    fn filled_area(polygon: &[[f64; 2]], spacing: f64) -> f64 {
        scanline_fill(polygon, spacing)
            .iter()
            .map(|[a, b]| f64::from(b[0] - a[0]) * spacing)
            .sum()
    }

    #[test]
    fn the_fill_of_a_square_with_a_square_hole_has_the_area_of_the_ring() {
        // Outer 0…1 square, inner 0.25…0.75 hole (even–odd: the hole stays empty), as one
        // polygon with a zero-width bridge. Area 1 − 0.25 = 0.75; the midpoint rule is exact for
        // a piecewise-constant width except in the rows that cut a horizontal edge (none here:
        // the rows at (k + ½)·h with h = 1/64 never hit y = 0.25 or 0.75).
        let ring = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.25],
            [0.25, 0.25],
            [0.25, 0.75],
            [0.75, 0.75],
            [0.75, 0.25],
            [0.0, 0.25],
        ];
        let area = filled_area(&ring, 1.0 / 64.0);
        assert!((area - 0.75).abs() < 1e-6, "{area}");
    }

    #[test]
    fn the_fill_of_a_disc_converges_to_its_area() {
        // The midpoint rule on a circle: error O(h^1.5) from the rows near the poles; at
        // h = r/200 it is below 0.05 %.
        let disc: Vec<[f64; 2]> = (0..2000)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 2000.0;
                [t.cos(), t.sin()]
            })
            .collect();
        let area = filled_area(&disc, 1.0 / 200.0);
        // The exact area of the inscribed 2000-gon: n/2 · sin(2π/n).
        let exact = 1000.0 * (std::f64::consts::TAU / 2000.0).sin();
        assert!((area / exact - 1.0).abs() < 5e-4, "{area} vs {exact}");
    }
}
