//! The 2-D camera: world metres ↔ pixels, pan, zoom about a point, and the two standard views.
//!
//! Pixels have their origin at the top-left corner of the viewport, x to the right and y down; the
//! world has y up (see [`crate::scene`]). The mapping is kept in `f64` on the CPU so that a zoom
//! deep into a tip rounding (≈ 1 µm per pixel at 0.1 m from the origin) loses no precision.

use crate::scene::SceneStatic;

/// Smallest and largest zoom [pixels per metre]: 1 px = 10 mm … 1 px = 10 nm.
pub const ZOOM_LIMITS: (f64, f64) = (1.0e2, 1.0e8);

/// A 2-D orthographic camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// World point shown at the centre of the viewport [m].
    pub centre: [f64; 2],
    /// Zoom [pixels per metre].
    pub pixels_per_metre: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            centre: [0.05, 0.0],
            pixels_per_metre: 5000.0,
        }
    }
}

/// Which standard view to frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum View {
    /// Both gears whole.
    #[default]
    Pair,
    /// The path of contact and the teeth around it.
    Mesh,
}

impl View {
    /// Parses `pair` or `mesh`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "pair" => Some(View::Pair),
            "mesh" => Some(View::Mesh),
            _ => None,
        }
    }
}

impl Camera {
    /// Maps a world point [m] to pixels in a viewport of `size` pixels.
    pub fn world_to_px(&self, p: [f64; 2], size: [f64; 2]) -> [f64; 2] {
        [
            0.5 * size[0] + (p[0] - self.centre[0]) * self.pixels_per_metre,
            0.5 * size[1] - (p[1] - self.centre[1]) * self.pixels_per_metre,
        ]
    }

    /// Maps a pixel position back to the world [m].
    pub fn px_to_world(&self, px: [f64; 2], size: [f64; 2]) -> [f64; 2] {
        [
            self.centre[0] + (px[0] - 0.5 * size[0]) / self.pixels_per_metre,
            self.centre[1] - (px[1] - 0.5 * size[1]) / self.pixels_per_metre,
        ]
    }

    /// Moves the view by a drag of `delta_px` pixels (the world follows the cursor).
    pub fn pan_px(&mut self, delta_px: [f64; 2]) {
        self.centre[0] -= delta_px[0] / self.pixels_per_metre;
        self.centre[1] += delta_px[1] / self.pixels_per_metre;
    }

    /// Zooms by `factor` (> 1 magnifies) keeping the world point under `anchor_px` fixed on screen.
    /// The zoom is clamped to [`ZOOM_LIMITS`]; a non-finite or non-positive factor is ignored.
    pub fn zoom_about(&mut self, anchor_px: [f64; 2], factor: f64, size: [f64; 2]) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let anchor_world = self.px_to_world(anchor_px, size);
        self.pixels_per_metre =
            (self.pixels_per_metre * factor).clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1);
        // Solve world_to_px(anchor_world) = anchor_px for the new centre.
        self.centre[0] = anchor_world[0] - (anchor_px[0] - 0.5 * size[0]) / self.pixels_per_metre;
        self.centre[1] = anchor_world[1] + (anchor_px[1] - 0.5 * size[1]) / self.pixels_per_metre;
    }

    /// A camera showing the world box `[xmin, ymin, xmax, ymax]` whole, centred, in `size` pixels.
    pub fn fit(bounds: [f64; 4], size: [f64; 2]) -> Self {
        let w = (bounds[2] - bounds[0]).max(1e-9);
        let h = (bounds[3] - bounds[1]).max(1e-9);
        let s = (size[0].max(1.0) / w).min(size[1].max(1.0) / h);
        Self {
            centre: [0.5 * (bounds[0] + bounds[2]), 0.5 * (bounds[1] + bounds[3])],
            pixels_per_metre: s.clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1),
        }
    }

    /// The standard view `view` of `scene` in a viewport of `size` pixels.
    pub fn framing(view: View, scene: &SceneStatic, size: [f64; 2]) -> Self {
        Self::framing_displaced(view, scene, [[0.0; 2]; 2], size)
    }

    /// [`Self::framing`] with the gears drawn `displacement` [m] (pinion, gear) away from their
    /// nominal centres (the exaggerated bearing deflection): the whole-pair view holds both the
    /// nominal and the displaced tip circles, so that the gears stay in view at any
    /// exaggeration. The mesh view frames the mesh zone as before.
    pub fn framing_displaced(
        view: View,
        scene: &SceneStatic,
        displacement: [[f64; 2]; 2],
        size: [f64; 2],
    ) -> Self {
        match view {
            View::Pair => {
                let rp = scene.pinion_circles.tip_radius;
                let rg = scene.gear_circles.tip_radius;
                let margin = 0.04 * (rp + rg);
                let (cp, cg) = (scene.pinion_centre, scene.gear_centre);
                let [dp, dg] = displacement;
                let circles = [
                    (cp, rp),
                    ([cp[0] + dp[0], cp[1] + dp[1]], rp),
                    (cg, rg),
                    ([cg[0] + dg[0], cg[1] + dg[1]], rg),
                ];
                let mut b = [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ];
                for (c, r) in circles {
                    b = [
                        b[0].min(c[0] - r),
                        b[1].min(c[1] - r),
                        b[2].max(c[0] + r),
                        b[3].max(c[1] + r),
                    ];
                }
                Self::fit(
                    [b[0] - margin, b[1] - margin, b[2] + margin, b[3] + margin],
                    size,
                )
            }
            View::Mesh => {
                // Centre on the middle of the path of contact; show it with about two tooth depths
                // around it so that the entering and leaving teeth are whole.
                let [a, b] = scene.path_of_contact;
                let centre = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                let depth = scene.pinion_circles.tip_radius - scene.pinion_circles.root_radius;
                let half = 0.5 * length.max(depth) + 1.5 * depth;
                Self::fit(
                    [
                        centre[0] - half,
                        centre[1] - half,
                        centre[0] + half,
                        centre[1] + half,
                    ],
                    size,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_whole_pair_view_keeps_displaced_gears_in_view() {
        // The paper pair, its gear drawn 20 mm off (10 µm of deflection × 2000): every extreme
        // point of both tip circles, nominal and displaced, lies inside the viewport.
        let pair = crate::geometry::GearPair::new(&crate::Params::default());
        let kin = crate::contact::MeshKinematics::new(&pair).expect("paper geometry");
        let scene = crate::scene::scene_static(&kin, 1e-3);
        let size = [1280.0, 800.0];
        let displacement = [[0.0, -0.012], [0.020, 0.015]];
        let inside = |cam: &Camera| {
            let mut all = true;
            for (c, r, d) in [
                (
                    scene.pinion_centre,
                    scene.pinion_circles.tip_radius,
                    displacement[0],
                ),
                (
                    scene.gear_centre,
                    scene.gear_circles.tip_radius,
                    displacement[1],
                ),
            ] {
                for centre in [c, [c[0] + d[0], c[1] + d[1]]] {
                    for (dx, dy) in [(r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)] {
                        let px = cam.world_to_px([centre[0] + dx, centre[1] + dy], size);
                        all &= (0.0..=size[0]).contains(&px[0]) && (0.0..=size[1]).contains(&px[1]);
                    }
                }
            }
            all
        };
        assert!(inside(&Camera::framing_displaced(
            View::Pair,
            &scene,
            displacement,
            size
        )));
        // The nominal framing does not: the displacement matters at this size.
        assert!(!inside(&Camera::framing(View::Pair, &scene, size)));
    }

    #[test]
    fn world_to_pixel_and_back_is_the_identity() {
        let cam = Camera {
            centre: [0.07, -0.01],
            pixels_per_metre: 12_345.0,
        };
        let size = [1280.0, 800.0];
        let p = [0.0812, 0.0033];
        let q = cam.px_to_world(cam.world_to_px(p, size), size);
        // Two f64 affine maps: round-off of a few ulps of 0.1 m.
        assert!((p[0] - q[0]).abs() < 1e-15 && (p[1] - q[1]).abs() < 1e-15);
    }

    #[test]
    fn zoom_keeps_the_world_point_under_the_cursor_fixed() {
        let mut cam = Camera::default();
        let size = [1000.0, 600.0];
        let anchor = [730.0, 122.0];
        let before = cam.px_to_world(anchor, size);
        cam.zoom_about(anchor, 37.0, size);
        let after = cam.px_to_world(anchor, size);
        assert!((cam.pixels_per_metre - 5000.0 * 37.0).abs() < 1e-9);
        // Exact up to round-off (a few ulps of 0.1 m).
        assert!((before[0] - after[0]).abs() < 1e-15 && (before[1] - after[1]).abs() < 1e-15);
    }

    #[test]
    fn panning_moves_the_world_with_the_cursor() {
        let mut cam = Camera::default();
        let size = [800.0, 800.0];
        let p = [0.06, 0.01];
        let before = cam.world_to_px(p, size);
        cam.pan_px([15.0, -7.0]);
        let after = cam.world_to_px(p, size);
        assert!((after[0] - before[0] - 15.0).abs() < 1e-9);
        assert!((after[1] - before[1] + 7.0).abs() < 1e-9);
    }

    #[test]
    fn fit_shows_the_whole_box_centred() {
        let size = [1280.0, 800.0];
        let cam = Camera::fit([-0.06, -0.06, 0.16, 0.06], size);
        let lo = cam.world_to_px([-0.06, -0.06], size);
        let hi = cam.world_to_px([0.16, 0.06], size);
        // The width is the binding side: 0.22 m over 1280 px.
        assert!((lo[0] - 0.0).abs() < 1e-9 && (hi[0] - 1280.0).abs() < 1e-9);
        assert!(lo[1] <= 800.0 && hi[1] >= 0.0);
        assert!(((lo[1] + hi[1]) / 2.0 - 400.0).abs() < 1e-9);
    }
}
