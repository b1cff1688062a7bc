//! Adaptive refinement of outlines in screen space.
//!
//! The solver's outlines are polylines fine enough for the finite-element model, not for a zoom
//! into a 0.25 mm tip rounding at thousands of pixels per millimetre. Each frame, every outline
//! segment that is visible and longer than a few pixels on screen is replaced by a centripetal
//! Catmull–Rom spline through it and its neighbours (Barry & Goldman's pyramid form), which
//! reproduces a circular arc sampled at 10° to about 10⁻⁵ of its radius (see the tests), so the
//! rounding looks smooth at any zoom. Corners (a turn of more than [`CORNER_ANGLE`]) stay sharp.

/// Turn angle [rad] above which a vertex is a corner, not a sample of a smooth curve.
pub const CORNER_ANGLE: f64 = 0.6;
/// Most pieces one segment is cut into.
pub const MAX_PIECES: usize = 512;

/// Refines the closed polyline `points` (pixels) into `out` (cleared first): segments that reach
/// into `viewport` = `[xmin, ymin, xmax, ymax]` and are longer than `max_len` pixels are
/// subdivided along a centripetal Catmull–Rom spline; the others are kept. The result is closed
/// (last point ≠ first) and starts with `points[0]`.
pub fn refine_closed(
    points: &[[f64; 2]],
    viewport: [f64; 4],
    max_len: f64,
    out: &mut Vec<[f64; 2]>,
) {
    out.clear();
    let n = points.len();
    if n < 3 {
        out.extend_from_slice(points);
        return;
    }
    let max_len = max_len.max(0.25);
    for i in 0..n {
        let p1 = points[i];
        let p2 = points[(i + 1) % n];
        out.push(p1);
        let len = dist(p1, p2);
        if len.is_nan() || len <= max_len || !segment_near(p1, p2, viewport, len) {
            continue;
        }
        let p0 = points[(i + n - 1) % n];
        let p3 = points[(i + 2) % n];
        // At a corner the neighbour across it does not belong to this curve: mirror instead.
        let p0 = if turn_angle(p0, p1, p2) > CORNER_ANGLE {
            mirror(p2, p1)
        } else {
            p0
        };
        let p3 = if turn_angle(p1, p2, p3) > CORNER_ANGLE {
            mirror(p1, p2)
        } else {
            p3
        };
        let pieces = ((len / max_len).ceil() as usize).clamp(1, MAX_PIECES);
        for k in 1..pieces {
            out.push(catmull_rom_centripetal(
                p0,
                p1,
                p2,
                p3,
                k as f64 / pieces as f64,
            ));
        }
    }
}

/// Copies the closed polyline `points` into `out` (cleared first) without the points closer than
/// `min_len` to the last point kept: at a coarse zoom the solver's outline has several points per
/// pixel, which cost line instances and fill triangles and show nothing.
pub fn decimate_closed(points: &[[f64; 2]], min_len: f64, out: &mut Vec<[f64; 2]>) {
    out.clear();
    for &p in points {
        match out.last() {
            Some(&q) if dist(p, q) < min_len => {}
            _ => out.push(p),
        }
    }
    // The closing segment may be short too.
    while out.len() > 3 && dist(out[out.len() - 1], out[0]) < min_len {
        out.pop();
    }
}

/// Point at fraction `u` ∈ [0, 1] of the way from `p1` to `p2` on the centripetal (α = ½)
/// Catmull–Rom spline through `p0, p1, p2, p3`.
pub fn catmull_rom_centripetal(
    p0: [f64; 2],
    p1: [f64; 2],
    p2: [f64; 2],
    p3: [f64; 2],
    u: f64,
) -> [f64; 2] {
    // Knot spacing |Δp|^½, guarded against coincident points.
    let knot = |a: [f64; 2], b: [f64; 2]| dist(a, b).sqrt().max(1e-12);
    let t0 = 0.0;
    let t1 = t0 + knot(p0, p1);
    let t2 = t1 + knot(p1, p2);
    let t3 = t2 + knot(p2, p3);
    let t = t1 + u * (t2 - t1);
    let lerp = |a: [f64; 2], b: [f64; 2], ta: f64, tb: f64| {
        let wa = (tb - t) / (tb - ta);
        let wb = (t - ta) / (tb - ta);
        [wa * a[0] + wb * b[0], wa * a[1] + wb * b[1]]
    };
    let a1 = lerp(p0, p1, t0, t1);
    let a2 = lerp(p1, p2, t1, t2);
    let a3 = lerp(p2, p3, t2, t3);
    let b1 = lerp(a1, a2, t0, t2);
    let b2 = lerp(a2, a3, t1, t3);
    lerp(b1, b2, t1, t2)
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

fn mirror(p: [f64; 2], about: [f64; 2]) -> [f64; 2] {
    [2.0 * about[0] - p[0], 2.0 * about[1] - p[1]]
}

/// Angle [rad] between the directions a→b and b→c (0 for a straight continuation).
fn turn_angle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1]];
    let v = [c[0] - b[0], c[1] - b[1]];
    let cross = u[0] * v[1] - u[1] * v[0];
    let dot = u[0] * v[0] + u[1] * v[1];
    cross.atan2(dot).abs()
}

/// Whether the segment (with a bulge up to its own length) can reach into the viewport.
fn segment_near(a: [f64; 2], b: [f64; 2], viewport: [f64; 4], len: f64) -> bool {
    let m = len;
    a[0].min(b[0]) - m <= viewport[2]
        && a[0].max(b[0]) + m >= viewport[0]
        && a[1].min(b[1]) - m <= viewport[3]
        && a[1].max(b[1]) + m >= viewport[1]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(radius: f64, n: usize) -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                [radius * t.cos(), radius * t.sin()]
            })
            .collect()
    }

    #[test]
    fn refined_circle_lies_on_the_circle_far_closer_than_its_chords() {
        // A circle of radius 1000 px sampled every 10° (36 points): a straight chord strays
        // R (1 − cos 5°) = 3.8 px from the arc. The refined spline must stay within 1 % of that
        // (0.04 px): the centripetal spline's error on an arc is O(Δθ⁴), ≈ 1e-5 R here.
        let r = 1000.0;
        let pts = circle(r, 36);
        let mut out = Vec::new();
        refine_closed(&pts, [-2e3, -2e3, 2e3, 2e3], 2.0, &mut out);
        let chord_error = r * (1.0 - (5f64).to_radians().cos());
        let worst = out
            .iter()
            .map(|p| (p[0].hypot(p[1]) - r).abs())
            .fold(0.0, f64::max);
        assert!(
            out.len() > 36 * 50,
            "refined to ≤ 2 px: {} points",
            out.len()
        );
        assert!(
            worst < 0.01 * chord_error,
            "worst deviation {worst} px vs chord {chord_error} px"
        );
    }

    #[test]
    fn refined_segments_are_no_longer_than_asked() {
        let pts = circle(500.0, 24);
        let mut out = Vec::new();
        refine_closed(&pts, [-1e3, -1e3, 1e3, 1e3], 3.0, &mut out);
        let n = out.len();
        // The spline's arc is at most a few per cent longer than the chord the piece count is
        // based on, so allow 3 px × 1.05.
        let longest = (0..n)
            .map(|i| dist(out[i], out[(i + 1) % n]))
            .fold(0.0, f64::max);
        assert!(longest <= 3.0 * 1.05, "longest {longest}");
    }

    #[test]
    fn decimation_keeps_points_at_least_the_asked_distance_apart() {
        let pts = circle(100.0, 3600); // 0.17 px apart
        let mut out = Vec::new();
        decimate_closed(&pts, 1.0, &mut out);
        let n = out.len();
        let shortest = (0..n)
            .map(|i| dist(out[i], out[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min);
        assert!(shortest >= 1.0, "{shortest}");
        // Every dropped point lies within 1 px of a kept one: about 2π·100 / 1 ≈ 628 remain.
        assert!((600..=640).contains(&n), "{n}");
    }

    #[test]
    fn segments_outside_the_viewport_are_left_alone() {
        let pts = circle(500.0, 24);
        let mut out = Vec::new();
        // A viewport far away from the circle.
        refine_closed(&pts, [5e3, 5e3, 6e3, 6e3], 1.0, &mut out);
        assert_eq!(out, pts);
    }

    #[test]
    fn corners_of_a_square_stay_sharp_and_edges_straight() {
        let sq = vec![[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]];
        let mut out = Vec::new();
        refine_closed(&sq, [-1e3, -1e3, 1e3, 1e3], 5.0, &mut out);
        // Every refined point must lie on the square's boundary (mirrored end tangents make each
        // edge's spline a straight line): distance to the nearest edge below round-off.
        for p in &out {
            let d = p[0]
                .abs()
                .min((p[0] - 100.0).abs())
                .min(p[1].abs())
                .min((p[1] - 100.0).abs());
            assert!(d < 1e-9, "{p:?} off the square by {d}");
        }
        assert!(out.len() >= 4 * 20);
    }
}
