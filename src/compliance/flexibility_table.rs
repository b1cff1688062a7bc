//! Flexibility tables α(Δ, s_load, s_eval) of one gear from its finite-element model (paper §3).
//!
//! # Frame
//! The FE model is built in the *tooth frame* of [`ToothProfile`]: the loaded tooth 0 symmetric
//! about +x, its working flank on the upper side; tooth k of the gear is tooth 0 turned by
//! +k·2π/z. So Δ = +1 is the neighbour on the side the working flank faces. For the pinion that
//! is the tooth ahead in the direction of rotation (Δ = t_i − t_j in its tooth numbering); for
//! the gear, whose working flank faces backwards, it is the tooth behind (Δ = −(t_i − t_j)). See
//! [`super::model`].
//!
//! # Load cases
//! A unit force [N] acts at the surface point s_load of tooth 0's working flank, along the inward
//! normal (as the mating tooth pushes). The table holds the displacement along the inward normal
//! of the point at depth h below s_eval on tooth Δ, [m/N]. The compression of the top layer
//! (surface to depth h) is the Hertz term u_c (see [`super::hertz`]), so that
//! α(0, s, s)·F + u_c(F) does not depend on h (checked in the tests).
//!
//! # Grid and interpolation
//! Load and evaluation positions share one grid in s: `involute_points` equally spaced from
//! just above the form point to the end of the involute, then `rounding_points` equally spaced
//! over the tip rounding. With the piecewise-linear map u(s) onto grid indices, values are
//! interpolated by uniform Catmull–Rom cubics in u (bicubic in (s_load, s_eval)), separately on
//! the involute and on the rounding.

use super::fe::{FeModel, MeshPoint};
use super::mesh::{mesh_region, PolygonMesh};
use super::settings::ComplianceSettings;
use crate::error::FeError;
use crate::geometry::{rotate, ToothProfile};
use crate::params::MaterialParams;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Neighbour offsets stored besides Δ = 0.
pub const NEIGHBOURS: [i32; 4] = [-2, -1, 1, 2];

/// The flank grid shared by load and evaluation positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlankGrid {
    /// Lowest position (just above the form point) [m].
    pub s_start: f64,
    /// End of the involute = start of the tip rounding [m].
    pub s_involute_end: f64,
    /// End of the tip rounding [m].
    pub s_end: f64,
    pub involute_points: usize,
    pub rounding_points: usize,
}

impl FlankGrid {
    /// Number of grid positions.
    pub fn len(&self) -> usize {
        self.involute_points + self.rounding_points - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid positions s_i [m].
    pub fn positions(&self) -> Vec<f64> {
        (0..self.len()).map(|i| self.position(i)).collect()
    }

    /// Position i [m].
    pub fn position(&self, i: usize) -> f64 {
        let ni = self.involute_points - 1;
        if i <= ni {
            self.s_start + (self.s_involute_end - self.s_start) * i as f64 / ni as f64
        } else {
            let nr = self.rounding_points - 1;
            self.s_involute_end + (self.s_end - self.s_involute_end) * (i - ni) as f64 / nr as f64
        }
    }

    /// Cubic stencil at s: Catmull–Rom weights on four consecutive grid positions. The
    /// involute and the rounding are separate pieces (the flexibility has a kink where the
    /// normal starts to turn), each with its own cubic; at a piece's ends the ghost points fold
    /// into at most three positions of the piece, and the window holds them with a zero weight
    /// beside (on a neighbouring position of the grid, which then counts nothing).
    #[inline]
    pub fn stencil(&self, s: f64) -> Stencil {
        let u = self.coordinate(s);
        let ni = self.involute_points - 1;
        let (offset, len, local) = if u <= ni as f64 {
            (0, self.involute_points, u)
        } else {
            (ni, self.rounding_points, u - ni as f64)
        };
        match cubic_stencil(local, len) {
            PieceStencil::Interior { first, weight } => Stencil {
                first: offset + first,
                weight,
            },
            PieceStencil::Folded {
                index: idx,
                weight: w,
            } => {
                // The folded points lie within four consecutive positions of the piece.
                let low = offset + idx.iter().copied().min().unwrap_or(0);
                let first = low.min(self.len().saturating_sub(4));
                let mut weight = [0.0; 4];
                for (i, w) in idx.iter().zip(w) {
                    weight[offset + i - first] += w;
                }
                Stencil { first, weight }
            }
        }
    }

    /// Continuous grid coordinate u(s) (piecewise linear, u = i at position i), clamped to the grid.
    #[inline]
    pub fn coordinate(&self, s: f64) -> f64 {
        let ni = (self.involute_points - 1) as f64;
        let nr = (self.rounding_points - 1) as f64;
        let u = if s <= self.s_involute_end {
            (s - self.s_start) / (self.s_involute_end - self.s_start) * ni
        } else {
            ni + (s - self.s_involute_end) / (self.s_end - self.s_involute_end) * nr
        };
        u.clamp(0.0, ni + nr)
    }
}

/// A cubic stencil within one piece of the grid ([`cubic_stencil`]).
enum PieceStencil {
    /// Inside the piece: the weights of the points first ..= first + 3.
    Interior { first: usize, weight: [f64; 4] },
    /// At its ends: the points and weights with the ghosts folded in ([`fold_ghosts`]).
    Folded { index: [usize; 4], weight: [f64; 4] },
}

/// Catmull–Rom weights of the 4 points around u ∈ [i, i+1] of a piece of n points, with
/// linearly extrapolated ghost points at the ends.
#[inline]
fn cubic_stencil(u: f64, n: usize) -> PieceStencil {
    // u ≥ 0 ([`FlankGrid::coordinate`] clamps it; NaN gives 0 either way): truncation is the
    // floor, without its library call.
    let i = (u as usize).min(n - 2);
    let t = u - i as f64;
    let (t2, t3) = (t * t, t * t * t);
    let w = [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ];
    if i >= 1 && i + 2 < n {
        // Interior: the four points i − 1 ..= i + 2 exist, no ghost to fold in (the general
        // path below gives the same indices and weights).
        return PieceStencil::Interior {
            first: i - 1,
            weight: w,
        };
    }
    let (index, weight) = fold_ghosts(i, w, n);
    PieceStencil::Folded { index, weight }
}

/// The end intervals of [`cubic_stencil`]: ghosts p_{-1} = 2 p_0 − p_1, p_n = 2 p_{n−1} − p_{n−2}
/// folded into the weights of the real points.
#[cold]
fn fold_ghosts(i: usize, w: [f64; 4], n: usize) -> ([usize; 4], [f64; 4]) {
    let mut idx = [0usize; 4];
    let mut wt = [0.0; 4];
    let mut k = 0;
    let add = |j: usize, w: f64, idx: &mut [usize; 4], wt: &mut [f64; 4], k: &mut usize| {
        if let Some(p) = idx[..*k].iter().position(|&x| x == j) {
            wt[p] += w;
        } else {
            idx[*k] = j;
            wt[*k] = w;
            *k += 1;
        }
    };
    for (m, wm) in w.iter().enumerate() {
        let j = i as isize - 1 + m as isize;
        if j < 0 {
            add(0, 2.0 * wm, &mut idx, &mut wt, &mut k);
            add(1, -wm, &mut idx, &mut wt, &mut k);
        } else if j as usize >= n {
            add(n - 1, 2.0 * wm, &mut idx, &mut wt, &mut k);
            add(n - 2, -wm, &mut idx, &mut wt, &mut k);
        } else {
            add(j as usize, *wm, &mut idx, &mut wt, &mut k);
        }
    }
    for m in k..4 {
        idx[m] = idx[0];
        wt[m] = 0.0;
    }
    (idx, wt)
}

/// The interpolation stencil of one flank position s: the Catmull–Rom weights of
/// [`FlankGrid::stencil`] on the grid positions `first .. first + 4`. A contact's stencil is
/// computed once per force solve and serves every table entry of that contact (as load and as
/// evaluation point).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stencil {
    pub first: usize,
    pub weight: [f64; 4],
}

/// The flexibilities of one gear (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlexibilityTable {
    pub grid: FlankGrid,
    /// Evaluation depth h [m].
    pub depth: f64,
    /// α(0, s_i, s_j) [m/N], row-major [load i][eval j].
    pub loaded_tooth: Vec<f64>,
    /// α(Δ, s_i, s_j) for Δ in [`NEIGHBOURS`] order, row-major [load i][eval j].
    pub neighbours: [Vec<f64>; 4],
    /// Size of the FE model: nodes, elements, free dofs.
    pub nodes: usize,
    pub elements: usize,
    pub free_dofs: usize,
}

impl FlexibilityTable {
    /// α(Δ, s_load, s_eval) [m/N] by cubic interpolation; Δ = 0 and s_load = s_eval reads the
    /// diagonal along itself (the function is smooth there, not across it). |Δ| > 2 gives 0.
    #[inline]
    pub fn flexibility(&self, delta: i32, s_load: f64, s_eval: f64) -> f64 {
        self.flexibility_at(delta, &self.stencil(s_load), &self.stencil(s_eval))
    }

    /// α(0, s, s) [m/N]: the loaded point's own flexibility, interpolated along the diagonal.
    #[inline]
    pub fn self_flexibility(&self, s: f64) -> f64 {
        self.self_flexibility_at(&self.stencil(s))
    }

    /// The interpolation stencil at the flank position s [m] ([`FlankGrid::stencil`]).
    #[inline]
    pub fn stencil(&self, s: f64) -> Stencil {
        self.grid.stencil(s)
    }

    /// [`Self::flexibility`] from the stencils of s_load and s_eval [m/N].
    #[inline]
    pub fn flexibility_at(&self, delta: i32, load: &Stencil, eval: &Stencil) -> f64 {
        let data = match delta {
            0 => &self.loaded_tooth,
            -2 => &self.neighbours[0],
            -1 => &self.neighbours[1],
            1 => &self.neighbours[2],
            2 => &self.neighbours[3],
            _ => return 0.0,
        };
        let n = self.grid.len();
        let (wl, we) = (&load.weight, &eval.weight);
        let mut v = 0.0;
        for (a, wa) in wl.iter().enumerate() {
            // Row `first + a` of the loads, its four evaluation columns (one bounds check).
            let start = (load.first + a) * n + eval.first;
            let row = &data[start..start + 4];
            v += wa * (we[0] * row[0] + we[1] * row[1] + we[2] * row[2] + we[3] * row[3]);
        }
        v
    }

    /// Whether the table can serve a gear whose grid is `grid` at the evaluation depth `depth`
    /// [m]: the same grid and depth, arrays of `grid.len()²` values, every one finite (a table
    /// read from a file is checked so before use; the interpolation indexes by the grid).
    pub fn check_shape(&self, grid: &FlankGrid, depth: f64) -> Result<(), String> {
        if self.grid != *grid {
            return Err(format!(
                "its grid {:?} is not the {:?} the settings give",
                self.grid, grid
            ));
        }
        if self.depth.to_bits() != depth.to_bits() {
            return Err(format!(
                "its depth {} m is not the settings' {depth} m",
                self.depth
            ));
        }
        let values = grid.len() * grid.len();
        let arrays = std::iter::once(&self.loaded_tooth).chain(&self.neighbours);
        for (data, what) in arrays.zip([
            "loaded tooth",
            "neighbour",
            "neighbour",
            "neighbour",
            "neighbour",
        ]) {
            if data.len() != values {
                return Err(format!(
                    "a {what} array of {} values, not {values}",
                    data.len()
                ));
            }
            if let Some(i) = data.iter().position(|v| !v.is_finite()) {
                return Err(format!("a {what} value that is not finite (entry {i})"));
            }
        }
        Ok(())
    }

    /// [`Self::self_flexibility`] from the stencil of s [m/N].
    #[inline]
    pub fn self_flexibility_at(&self, at: &Stencil) -> f64 {
        let n = self.grid.len();
        let w = &at.weight;
        (0..4)
            .map(|a| w[a] * self.loaded_tooth[(at.first + a) * (n + 1)])
            .sum()
    }
}

/// Boundary of the whole gear in the tooth frame, with the indices a load needs.
#[derive(Debug, Clone)]
pub struct GearBoundary {
    /// Closed outline of all teeth, counter-clockwise.
    pub outline: Vec<[f64; 2]>,
    /// Outline index of each load position of tooth 0's working flank (grid order).
    pub load_vertices: Vec<usize>,
    /// The shaft circle (a hole; clamped).
    pub shaft: Vec<[f64; 2]>,
}

#[inline]
fn polar(p: [f64; 2]) -> f64 {
    p[1].atan2(p[0])
}

/// Samples `curve` on t ∈ [0, 1] with chords ≤ `seg`, returning the points for t ∈ (0, 1]
/// (the start is the previous piece's end).
fn sample(curve: &dyn Fn(f64) -> [f64; 2], seg: f64, out: &mut Vec<[f64; 2]>) {
    const PROBE: usize = 64;
    let mut len = 0.0;
    let mut prev = curve(0.0);
    for i in 1..=PROBE {
        let p = curve(i as f64 / PROBE as f64);
        len += (p[0] - prev[0]).hypot(p[1] - prev[1]);
        prev = p;
    }
    let n = ((len / seg).ceil() as usize).clamp(1, 100_000);
    for j in 1..=n {
        out.push(curve(j as f64 / n as f64));
    }
}

/// Builds the boundary of the whole gear in the tooth frame: teeth 0..z, tooth k turned by
/// k·2π/z, and the shaft circle. Tooth 0's working flank carries the load grid as vertices,
/// refined to `settings.flank_segment`; the rest of the outline uses `settings.surface_segment`.
pub fn gear_boundary(
    profile: &ToothProfile,
    grid: &FlankGrid,
    settings: &ComplianceSettings,
    shaft_radius: f64,
) -> Result<GearBoundary> {
    let gear = profile.gear();
    let r_root = gear.root_radius;
    if !(shaft_radius > 0.0 && shaft_radius < 0.9 * r_root) {
        return Err(Error::out_of_range(
            "shaft_radius",
            shaft_radius,
            format!("0 < r_shaft < 0.9 · root radius = {:e} m", 0.9 * r_root),
        ));
    }
    let half = HalfTooth::new(profile, grid, settings);
    let (polygon, load_vertices) = half.outline();
    Ok(GearBoundary {
        outline: polygon,
        load_vertices,
        shaft: shaft_circle(shaft_radius, settings.surface_segment),
    })
}

/// The upper (working) half of one tooth of [`gear_boundary`], tooth frame, from the tip centre
/// to the space middle: tip land, rounding, involute, fillet, root land; with the angles and
/// radii its pieces are sampled between.
struct HalfTooth<'a> {
    profile: &'a ToothProfile,
    grid: &'a FlankGrid,
    settings: &'a ComplianceSettings,
    z: u32,
    pitch: f64,
    half_space: f64,
    r_root: f64,
    g: f64,
    limits: crate::geometry::profile::FlankLimits,
    rounding: f64,
    theta_max: f64,
    tip_end_angle: f64,
    root_start_angle: f64,
    r_tip: f64,
    fine: f64,
    coarse: f64,
}

impl<'a> HalfTooth<'a> {
    fn new(
        profile: &'a ToothProfile,
        grid: &'a FlankGrid,
        settings: &'a ComplianceSettings,
    ) -> Self {
        let gear = profile.gear();
        let z = gear.teeth;
        let pitch = 2.0 * PI / f64::from(z);
        let half_space = pitch / 2.0;
        let r_root = gear.root_radius;
        let g = gear.base_radius;
        let limits = profile.flank_limits();
        let rounding = profile.tip_rounding_angle();
        let theta_max = profile.fillet_parameter_range();
        let tip_end_angle = polar(profile.rounding_point(rounding).0);
        let root_start_angle = polar(profile.fillet_point(0.0));
        let r_tip = gear.tip_radius;
        let (fine, coarse) = (settings.flank_segment, settings.surface_segment);
        Self {
            profile,
            grid,
            settings,
            z,
            pitch,
            half_space,
            r_root,
            g,
            limits,
            rounding,
            theta_max,
            tip_end_angle,
            root_start_angle,
            r_tip,
            fine,
            coarse,
        }
    }

    /// The outline of all z teeth and the outline index of each load position.
    fn outline(&self) -> (Vec<[f64; 2]>, Vec<usize>) {
        let (z, pitch, half_space, r_root) = (self.z, self.pitch, self.half_space, self.r_root);
        let (coarse, settings) = (self.coarse, self.settings);
        let mut polygon: Vec<[f64; 2]> = Vec::new();
        let mut load_vertices = Vec::new();
        // Start at the space middle before tooth 0, then tooth 0, 1, …, z − 1 counter-clockwise.
        polygon.push([r_root * half_space.cos(), -r_root * half_space.sin()]);
        for k in 0..z {
            let turn = f64::from(k) * pitch;
            let mut upper = Vec::new();
            let mut loads = Vec::new();
            // Teeth beyond the stored neighbours (±2) only carry the body: coarser outline.
            let distance = k.min(z - k);
            let seg = if distance <= 3 {
                coarse
            } else {
                coarse * settings.far_teeth_coarsening
            };
            self.sample(k == 0, seg, &mut upper, &mut loads);
            let mut lower = Vec::new();
            self.sample(false, seg, &mut lower, &mut Vec::new());
            // Lower half: mirror, from the space middle (excluded: already in the polygon) up to the tip.
            for p in lower.iter().rev().skip(1) {
                polygon.push(rotate([p[0], -p[1]], turn));
            }
            let base = polygon.len();
            // Upper half from the tip centre (skip: it is the lower half's last point).
            for p in upper.iter().skip(1) {
                polygon.push(rotate(*p, turn));
            }
            if k == 0 {
                load_vertices = loads.iter().map(|&i| base + i - 1).collect();
            }
        }
        // The last tooth ends on the first point.
        polygon.pop();
        (polygon, load_vertices)
    }

    /// The half tooth sampled with chords ≤ `coarse` into `out`; `loaded` puts the grid in
    /// (its vertices' indices into `loads`).
    fn sample(&self, loaded: bool, coarse: f64, out: &mut Vec<[f64; 2]>, loads: &mut Vec<usize>) {
        let (profile, settings) = (self.profile, self.settings);
        let (r_tip, tip_end_angle, r_root) = (self.r_tip, self.tip_end_angle, self.r_root);
        let (fine, theta_max) = (self.fine, self.theta_max);
        let (root_start_angle, half_space) = (self.root_start_angle, self.half_space);
        out.push([r_tip, 0.0]);
        sample(
            &|t| {
                [
                    r_tip * (t * tip_end_angle).cos(),
                    r_tip * (t * tip_end_angle).sin(),
                ]
            },
            coarse.min(0.3 * r_tip * tip_end_angle.max(1e-9)),
            out,
        );
        if loaded {
            self.loaded_flank(out, loads);
        } else {
            self.unloaded_flank(coarse, out);
        }
        sample(
            &|t| profile.fillet_point(theta_max * (1.0 - t)),
            coarse.min(fine * 3.0 * coarse / settings.surface_segment),
            out,
        );
        sample(
            &|t| {
                let a = root_start_angle + t * (half_space - root_start_angle);
                [r_root * a.cos(), r_root * a.sin()]
            },
            coarse,
            out,
        );
    }

    /// The loaded flank: grid positions from the top down, each interval subdivided to `fine`,
    /// then the involute below the lowest grid point down to the form point.
    fn loaded_flank(&self, out: &mut Vec<[f64; 2]>, loads: &mut Vec<usize>) {
        let (profile, grid, limits) = (self.profile, self.grid, &self.limits);
        let (g, fine) = (self.g, self.fine);
        // Grid positions from the top down, each interval subdivided to `fine`.
        let m = grid.len();
        loads.resize(m, 0);
        loads[m - 1] = out.len() - 1;
        for i in (0..m - 1).rev() {
            let (s0, s1) = (grid.position(i + 1), grid.position(i));
            let k = (((s0 - s1) / fine).ceil() as usize).max(1);
            for j in 1..=k {
                let s = s0 + (s1 - s0) * j as f64 / k as f64;
                out.push(profile.flank_point_tooth_frame(s).position);
            }
            loads[i] = out.len() - 1;
        }
        // Below the lowest grid point down to the form point.
        let s_lo = grid.position(0);
        if s_lo > limits.form {
            let (ra, rb) = ((2.0 * g * s_lo).sqrt(), limits.form_roll_length);
            sample(&|t| profile.involute_point(ra + t * (rb - ra)).0, fine, out);
        }
    }

    /// An unloaded flank: the tip rounding and the involute, with chords ≤ `coarse`.
    fn unloaded_flank(&self, coarse: f64, out: &mut Vec<[f64; 2]>) {
        let (profile, limits, rounding) = (self.profile, &self.limits, self.rounding);
        sample(
            &|t| profile.rounding_point(rounding * (1.0 - t)).0,
            coarse.min(profile.gear().tip_rounding_radius * rounding / 4.0),
            out,
        );
        let (ra, rb) = (limits.involute_end_roll_length, limits.form_roll_length);
        sample(
            &|t| profile.involute_point(ra + t * (rb - ra)).0,
            coarse,
            out,
        );
    }
}

/// The shaft circle of radius `shaft_radius`, with chords of about 2 × `coarse` (at least 24).
fn shaft_circle(shaft_radius: f64, coarse: f64) -> Vec<[f64; 2]> {
    let n_shaft = ((2.0 * PI * shaft_radius / (2.0 * coarse)).ceil() as usize).max(24);
    (0..n_shaft)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / n_shaft as f64;
            [shaft_radius * a.cos(), shaft_radius * a.sin()]
        })
        .collect()
}

/// The flank grid of a gear from the settings.
pub fn flank_grid(profile: &ToothProfile, settings: &ComplianceSettings) -> Result<FlankGrid> {
    let limits = profile.flank_limits();
    if settings.involute_points < 4 || settings.rounding_points < 3 {
        return Err(Error::out_of_range(
            "compliance.involute_points / rounding_points",
            format!(
                "{} / {}",
                settings.involute_points, settings.rounding_points
            ),
            "≥ 4 / ≥ 3",
        ));
    }
    // Start a little above the form point so that the grid's first point is on the involute.
    let s_start = limits.form + 0.02 * (limits.involute_end - limits.form);
    Ok(FlankGrid {
        s_start,
        s_involute_end: limits.involute_end,
        s_end: limits.tip_rounding_end,
        involute_points: settings.involute_points,
        rounding_points: settings.rounding_points,
    })
}

/// Everything the table build produces besides the table: the FE model, for checks.
pub struct BuiltModel {
    pub table: FlexibilityTable,
    pub model: FeModel,
    pub boundary: GearBoundary,
    /// Located evaluation points [Δ index in −2..=2 + 2][grid j].
    pub eval_points: Vec<Vec<MeshPoint>>,
    /// Load node of each grid position.
    pub load_nodes: Vec<usize>,
}

/// The memory budget of the finite-element models of both gears [bytes].
pub const FE_MEMORY_BUDGET_BYTES: f64 = 8.0e9;

/// Peak memory per element of a gear's FE model and its table [bytes], measured: the tables of
/// a z = 200 and a z = 26 gear (m = 5 mm, 579 000 elements together) took 4.9 GB peak.
pub const FE_BYTES_PER_ELEMENT: f64 = 9.0e3;

/// The most elements the two gears' meshes may have together (the budget over the bytes per
/// element: about 890 000).
pub const MAX_FE_ELEMENTS: usize = (FE_MEMORY_BUDGET_BYTES / FE_BYTES_PER_ELEMENT) as usize;

/// The element count the mesher will produce for a gear, estimated from its outline without
/// meshing: 1.52 A / A_max + 2.38 N_b (A the body's area, A_max the largest element area, N_b
/// the outline's vertices), the least-squares fit (relative) to the production meshes of
/// z = 20 … 200 at m = 5 and 10 mm, all within 5 %.
pub fn estimated_elements(
    profile: &ToothProfile,
    shaft_radius: f64,
    settings: &ComplianceSettings,
) -> Result<usize> {
    let grid = flank_grid(profile, settings)?;
    let boundary = gear_boundary(profile, &grid, settings, shaft_radius)?;
    let area = polygon_area(&boundary.outline) - polygon_area(&boundary.shaft);
    let estimate = 1.52 * area / settings.max_element_area + 2.38 * boundary.outline.len() as f64;
    Ok(estimate.ceil() as usize)
}

/// The area enclosed by a closed polygon [m²] (shoelace formula).
fn polygon_area(polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    0.5 * twice.abs()
}

/// Builds the FE model of one gear and its flexibility table (see the module docs).
pub fn build_table(
    profile: &ToothProfile,
    material: &MaterialParams,
    face_width: f64,
    shaft_radius: f64,
    settings: &ComplianceSettings,
) -> Result<BuiltModel> {
    settings.validate()?;
    let grid = flank_grid(profile, settings)?;
    let boundary = gear_boundary(profile, &grid, settings, shaft_radius)?;
    let (outer, shaft) = mesh_gear(&boundary, settings)?;
    let mut clamped = shaft.boundary_nodes.clone();
    clamped.extend(&shaft.boundary_mid_nodes);
    let load_nodes: Vec<usize> = boundary
        .load_vertices
        .iter()
        .map(|&i| outer.boundary_nodes[i])
        .collect();
    let model = FeModel::new(outer.mesh, material, face_width, &clamped)?;
    let positions = grid.positions();
    let u = unit_load_displacements(&model, profile, &positions, &load_nodes)?;
    let (eval_points, values) = evaluation_rows(&model, profile, &positions, &u, settings)?;
    let mut it = values.into_iter();
    let (m2, m1, l0, p1, p2) = match (it.next(), it.next(), it.next(), it.next(), it.next()) {
        (Some(a), Some(b), Some(c), Some(d), Some(e)) => (a, b, c, d, e),
        _ => {
            return Err(FeError::MissingRows {
                found: eval_points.len(),
            }
            .into())
        }
    };
    let table = FlexibilityTable {
        grid,
        depth: settings.depth,
        loaded_tooth: l0,
        neighbours: [m2, m1, p1, p2],
        nodes: model.mesh.nodes.len(),
        elements: model.mesh.elements.len(),
        free_dofs: model.free_dofs(),
    };
    Ok(BuiltModel {
        table,
        model,
        boundary,
        eval_points,
        load_nodes,
    })
}

/// The meshed body of the gear and its shaft hole (the two loops of the boundary).
fn mesh_gear(
    boundary: &GearBoundary,
    settings: &ComplianceSettings,
) -> Result<(PolygonMesh, PolygonMesh)> {
    let mut loops = mesh_region(
        &[&boundary.outline, &boundary.shaft],
        settings.max_element_area,
        settings.min_angle_deg,
    )?;
    match (loops.len(), loops.pop()) {
        (2, Some(shaft)) => Ok((loops.remove(0), shaft)),
        (found, _) => Err(FeError::LostBoundaryLoop { expected: 2, found }.into()),
    }
}

/// Load cases: unit force along the inward normal at each grid position of tooth 0 (at
/// `positions`, on `load_nodes`), solved; an error where a displacement is not finite.
fn unit_load_displacements(
    model: &FeModel,
    profile: &ToothProfile,
    positions: &[f64],
    load_nodes: &[usize],
) -> Result<faer::Mat<f64>> {
    let n = positions.len();
    // Load cases: unit force along the inward normal at each grid position of tooth 0.
    let mut u = model.zero_loads(n);
    for (i, &s) in positions.iter().enumerate() {
        let fp = profile.flank_point_tooth_frame(s);
        model.add_nodal_force(&mut u, i, load_nodes[i], [-fp.normal[0], -fp.normal[1]]);
    }
    model.solve_in_place(&mut u);
    if let Some(load_case) =
        (0..n).find(|&c| (0..model.free_dofs()).any(|r| !u[(r, c)].is_finite()))
    {
        return Err(FeError::NonFiniteDisplacement {
            load_case,
            s_m: positions[load_case],
        }
        .into());
    }
    Ok(u)
}

/// The rows of the table for teeth Δ = −2..=2: the evaluation points at `settings.depth` below
/// each grid position of tooth Δ and, row-major (load i, point j), the normal displacement
/// −u_i(p_j)·n_j of each load case `u` there.
#[allow(clippy::type_complexity)]
fn evaluation_rows(
    model: &FeModel,
    profile: &ToothProfile,
    positions: &[f64],
    u: &faer::Mat<f64>,
    settings: &ComplianceSettings,
) -> Result<(Vec<Vec<MeshPoint>>, Vec<Vec<f64>>)> {
    let n = positions.len();
    let pitch = 2.0 * PI / f64::from(profile.gear().teeth);
    let mut eval_points = Vec::with_capacity(5);
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(5);
    for delta in -2..=2i32 {
        let turn = f64::from(delta) * pitch;
        let mut pts = Vec::with_capacity(n);
        let mut normals = Vec::with_capacity(n);
        for &s in positions {
            let fp = profile.flank_point_tooth_frame(s);
            let p = [
                fp.position[0] - settings.depth * fp.normal[0],
                fp.position[1] - settings.depth * fp.normal[1],
            ];
            let p = rotate(p, turn);
            let mp = model.mesh.locate(p).ok_or(FeError::OutsideMesh {
                delta,
                s_m: s,
                depth_m: settings.depth,
            })?;
            pts.push(mp);
            normals.push(rotate(fp.normal, turn));
        }
        let mut v = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let d = model.displacement_at(u, i, &pts[j]);
                v[i * n + j] = -(d[0] * normals[j][0] + d[1] * normals[j][1]);
            }
        }
        eval_points.push(pts);
        values.push(v);
    }
    Ok((eval_points, values))
}
