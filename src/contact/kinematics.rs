//! The contact search at a deformed position (paper §2, eqs 1–17 and the mirrored case).
//!
//! # Method
//! Both gears' working flanks are involutes whose normals are tangent to the base circles. With
//! the deflected centres C_p, C_g (D = C_g − C_p, a = |D|, eq 1; τ the clockwise turn of D, eq 2)
//! the common normal of two involutes is the internal tangent of the base circles: it touches the
//! pinion's base circle at polar angle φ_p = arg D − α with cos α = (g_p + g_g)/a (eq 5) and runs
//! along n = (sin(α+τ), cos(α+τ)), the direction of the force on the gear. The roll lengths of
//! the two flanks on it are (eqs 3–4)
//!   ρ_p = g_p (η_p,w − φ_p),   ρ_g = g_g (η_g,w − φ_p − π),
//! η_·,w the world polar angles of the involutes' origins, and the overlap is (eq 6)
//!   δ = ρ_p + ρ_g − a sin α.
//! A rounded tip corner (centre Q, radius r) on the other gear's involute (eqs 7–17): the normal
//! through Q is the tangent from Q to that gear's base circle, of length ℓ = √(|Q − C|² − g²) =
//! g tan γ_g (eq 11), and δ = ρ + r − ℓ (eq 15), ρ the roll length of the flank point on it.
//! The paper's angles κ_p, κ_g, γ_g are not formed; the same quantities follow from the vectors,
//! and the integration tests check them against eqs 8–17 directly.
//!
//! Which surfaces touch: the pair's involute contact is computed first; if the pinion's roll
//! length there is past the start of its tip rounding (ρ_p > ρ_e,p) the pinion's rounding touches
//! the gear flank, if the gear's is (ρ_g > ρ_e,g) the gear's rounding touches the pinion flank.
//! At ρ_p = ρ_e,p both formulas give the same line, the same overlap and — the rounding being
//! tangent to the involute — the same derivative, so δ is C¹ across the switch.
//!
//! Lever arms, for contact points X_p, X_g and normal n (eqs 3–4, 13–14, 16–17):
//! h_p,n = (X_p − C_p) × n, h_g,n = −(X_g − C_g) × n, h_p,f = (X_p − C_p)·n,
//! h_g,f = −(X_g − C_g)·n. For an involute point these are g and the roll length ρ.

use super::frames::{gear_deflection_world, pinion_deflection_world};
use super::rounding::{ceil, floor, round};
use super::{BearingDeflection, Contact, ContactKind};
use crate::geometry::profile::rotate;
use crate::geometry::{ActivePath, GearPair, ToothProfile};
use crate::Result;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

mod modified;

/// Per-gear constants of the search.
#[derive(Debug, Clone, PartialEq)]
struct Side {
    /// Base radius g [m], its inverse [1/m], base pitch p_b [m], angular pitch 2π/z [rad], z.
    base: f64,
    inv_base: f64,
    base_pitch: f64,
    pitch_angle: f64,
    /// 1/p_b [1/m]: the candidate window and the matching tooth multiply by it (a division's
    /// latency per use; they only pick integers, whose rounding edges no contact lies on).
    inv_base_pitch: f64,
    teeth: i64,
    /// Local-frame angle of tooth 0's centre line, and its working involute origin in the tooth
    /// frame η [rad].
    orientation: f64,
    eta: f64,
    /// Roll lengths: form point, involute end, sharp tip [m].
    rho_form: f64,
    rho_end: f64,
    rho_tip: f64,
    /// Tip rounding: radius r, centre (tooth frame), turn π/2 − γ, start-normal angle (tooth
    /// frame), flank coordinate at its start.
    r: f64,
    centre: [f64; 2],
    psi_max: f64,
    start_normal: f64,
    s_end: f64,
    /// Flank coordinates of the form point and of the rounding's end [m].
    s_form: f64,
    s_rounding_end: f64,
}

impl Side {
    fn new(p: &ToothProfile) -> Self {
        let g = p.gear();
        let (rho_form, rho_end) = p.involute_roll_range();
        let limits = p.flank_limits();
        Side {
            base: g.base_radius,
            inv_base: 1.0 / g.base_radius,
            base_pitch: g.base_pitch,
            pitch_angle: g.angular_pitch(),
            inv_base_pitch: 1.0 / g.base_pitch,
            teeth: i64::from(g.teeth),
            orientation: p.tooth_angle(0),
            eta: p.involute_origin_angle(),
            rho_form,
            rho_end,
            rho_tip: p.sharp_tip_roll_length(),
            r: g.tip_rounding_radius,
            centre: p.tip_rounding_centre(),
            psi_max: p.tip_rounding_angle(),
            start_normal: p.rounding_start_normal_angle(),
            s_end: limits.involute_end,
            s_form: limits.form,
            s_rounding_end: limits.tip_rounding_end,
        }
    }

    /// Γ = n·(2π/z) + rem with rem ∈ [0, 2π/z): keeps angles small for any Γ.
    fn reduce(&self, gamma: f64) -> (i64, f64) {
        let n = floor(gamma / self.pitch_angle);
        let rem = gamma - n * self.pitch_angle;
        // `as` saturates; |Γ| beyond 1e18 rad is no physical state.
        (n as i64, rem)
    }

    fn physical(&self, local: i64, n: i64) -> i32 {
        // rem_euclid lies in [0, z), z < 2³¹. Wrapping: a diverged state (Γ = ±∞ saturates n)
        // must reach the non-finite checks downstream, not overflow here.
        local.wrapping_sub(n).rem_euclid(self.teeth) as i32
    }
}

/// The candidate tooth window of a contact search at one position: the pinion teeth (local
/// indices [`Self::k_lo`]`..=`[`Self::k_hi`], counted from the tooth nearest the pinion's
/// reduced angle) whose roll length on the line of centres' normal reaches at most
/// `padding_pitches` base pitches past both gears' sharp tips, with each tooth's world angle,
/// its pair's gear tooth and both teeth's roll lengths (eqs 3–4 on the normal of eq 5).
#[derive(Clone, Copy)]
struct ToothWindow<'a> {
    p: &'a Side,
    g: &'a Side,
    /// Whole pitches and remainder of each gear's angle ([`Side::reduce`]).
    np: i64,
    rem_p: f64,
    ng: i64,
    rem_g: f64,
    /// Roll lengths of local tooth 0 of each gear on the line of centres' normal [m].
    base_p: f64,
    base_g: f64,
    /// The normal's length a sin α [m].
    length: f64,
    /// First and last candidate pinion tooth (local indices).
    k_lo: i64,
    k_hi: i64,
}

impl<'a> ToothWindow<'a> {
    /// The window of the teeth at angles Γ_p, Γ_g about the line of centres `c`.
    #[inline(always)]
    fn new(
        kin: &'a MeshKinematics,
        c: &Centres,
        gamma_pinion: f64,
        gamma_gear: f64,
        padding_pitches: f64,
    ) -> Self {
        let (p, g) = (&kin.p, &kin.g);
        let (np, rem_p) = p.reduce(gamma_pinion);
        let (ng, rem_g) = g.reduce(gamma_gear);
        let mut w = Self {
            p,
            g,
            np,
            rem_p,
            ng,
            rem_g,
            base_p: 0.0,
            base_g: 0.0,
            length: c.length,
            k_lo: 0,
            k_hi: 0,
        };
        w.base_p = p.base * (w.angle_p(0) + p.eta - c.phi);
        w.base_g = g.base * (w.angle_g(0) + g.eta - c.phi - PI);
        let padding = padding_pitches * p.base_pitch;
        let rho_lo = c.length - g.rho_tip - padding;
        let rho_hi = p.rho_tip + padding;
        w.k_lo = ceil((rho_lo - w.base_p) * p.inv_base_pitch) as i64;
        w.k_hi = floor((rho_hi - w.base_p) * p.inv_base_pitch) as i64;
        w
    }

    /// World angle of pinion tooth `kl` (local index) [rad].
    #[inline(always)]
    fn angle_p(&self, kl: i64) -> f64 {
        let p = self.p;
        self.rem_p + p.orientation + kl as f64 * p.pitch_angle
    }

    /// World angle of gear tooth `jl` (local index) [rad].
    #[inline(always)]
    fn angle_g(&self, jl: i64) -> f64 {
        let g = self.g;
        -self.rem_g + g.orientation - jl as f64 * g.pitch_angle
    }

    /// Candidate kl's roll lengths on the line of centres' normal and its gear tooth:
    /// (ρ_p, jl, ρ_g).
    #[inline(always)]
    fn rolls(&self, kl: i64) -> (f64, i64, f64) {
        let (p, g) = (self.p, self.g);
        let rho_p = self.base_p + kl as f64 * p.base_pitch;
        let jl = round((rho_p + self.base_g - self.length) * g.inv_base_pitch) as i64;
        (rho_p, jl, self.base_g - jl as f64 * g.base_pitch)
    }

    /// The physical teeth of the local pair (kl, jl) (an integer division each: taken only
    /// where a per-tooth value is looked up, and for the contacts handed on).
    #[inline(always)]
    fn physical(&self, kl: i64, jl: i64) -> Teeth {
        (self.p.physical(kl, self.np), self.g.physical(jl, self.ng))
    }
}

/// Everything the contact search needs, precomputed from the pair and both tooth profiles.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshKinematics {
    pair: GearPair,
    pinion: ToothProfile,
    gear: ToothProfile,
    p: Side,
    g: Side,
    /// Both gears' modifications evaluated on their flanks; None for ideal gears, whose search
    /// is then exactly that of eqs 1–17.
    modified: Option<Box<modified::Modified>>,
}

impl MeshKinematics {
    /// Builds both tooth profiles (errors as [`ToothProfile::new`]).
    pub fn new(pair: &GearPair) -> Result<Self> {
        let pinion = ToothProfile::new(&pair.pinion)?;
        let gear = ToothProfile::new(&pair.gear)?;
        let mut kin = Self {
            pair: *pair,
            p: Side::new(&pinion),
            g: Side::new(&gear),
            pinion,
            gear,
            modified: None,
        };
        if !(pair.pinion_modification.is_none() && pair.gear_modification.is_none()) {
            kin.modified = Some(Box::new(modified::Modified::new(&kin)));
        }
        Ok(kin)
    }

    /// Each gear's modification evaluated on its flank (pinion, gear), or None for the ideal
    /// pair. The fields are public for drawing: relief starts, per-tooth turns and offsets.
    pub fn modifiers(
        &self,
    ) -> Option<(
        &crate::geometry::modification::FlankModifier,
        &crate::geometry::modification::FlankModifier,
    )> {
        self.modified.as_deref().map(|m| (&m.p, &m.g))
    }

    /// Roll length where the active profile of `member` starts (rigid, undeflected) [m]: the
    /// pinion's at the gear's involute end, the gear's at the pinion's (each at least its form
    /// point). Root reliefs are measured from here.
    pub fn active_start_roll_length(&self, member: crate::geometry::Member) -> f64 {
        crate::geometry::active_start_roll_length(&self.pair, &self.pinion, &self.gear, member)
    }

    pub fn pair(&self) -> &GearPair {
        &self.pair
    }

    pub fn pinion_profile(&self) -> &ToothProfile {
        &self.pinion
    }

    pub fn gear_profile(&self) -> &ToothProfile {
        &self.gear
    }

    /// Rigid gear angle for a pinion angle: Γ_g = Γ_p z_p / z_g.
    pub fn rigid_gear_angle(&self, gamma_pinion: f64) -> f64 {
        gamma_pinion * self.p.teeth as f64 / self.g.teeth as f64
    }

    /// Angle γ of eq 8: at Γ = 0 the centre of `member`'s tooth-0 tip rounding lies at this angle
    /// from the line of centres, γ = tan γ_m + r/g_m − tan α_0 + α_0 − γ_m (γ_m of eq 7) [rad]
    /// (pinion: below the line, polar angle −γ; gear: above it, polar angle π − γ about its centre).
    pub fn tip_rounding_rest_angle(&self, member: crate::geometry::Member) -> f64 {
        let (side, profile) = match member {
            crate::geometry::Member::Pinion => (&self.p, &self.pinion),
            crate::geometry::Member::Gear => (&self.g, &self.gear),
        };
        let gm = profile.tip_rounding_centre_angle();
        let a0 = self.pair.working_pressure_angle;
        gm.tan() + side.r / side.base - a0.tan() + a0 - gm
    }

    /// Rigid active path on the line of action (undeflected), with and without the tip roundings.
    pub fn active_path(&self) -> ActivePath {
        crate::geometry::active_path(&self.pair, &self.pinion, &self.gear)
    }
}

/// The line of centres at a deflected position.
#[derive(Debug, Clone, Copy)]
struct Centres {
    /// Centres of the tooth rings [m] (the axes, unless a ring is eccentric).
    cp: [f64; 2],
    cg: [f64; 2],
    /// The axes of rotation [m]: the lever arms are taken about them.
    axis_p: [f64; 2],
    axis_g: [f64; 2],
    /// Centre distance a (eq 1) and τ (eq 2).
    a: f64,
    tau: f64,
    /// Pinion base tangent angle φ_p of the involute normal, and its length a sin α.
    phi: f64,
    length: f64,
    /// Pressure angle α at the deflected centres (eq 5): cos α = (g_p + g_g)/a.
    alpha: f64,
    /// (cos φ_p, sin φ_p), formed from D and α without trigonometry.
    e_phi: [f64; 2],
}

fn centres(kin: &MeshKinematics, deflection: &BearingDeflection) -> Option<Centres> {
    let (axis_p, axis_g) = axes(kin, deflection);
    line_of_centres(kin, axis_p, axis_g, axis_p, axis_g)
}

/// The axes of rotation at the bearing deflections, world frame [m].
fn axes(kin: &MeshKinematics, deflection: &BearingDeflection) -> ([f64; 2], [f64; 2]) {
    let dp = pinion_deflection_world(deflection);
    let dg = gear_deflection_world(deflection);
    (dp, [kin.pair.center_distance + dg[0], dg[1]])
}

/// The line of centres of the tooth rings centred at `cp`, `cg`, turning about the axes
/// `axis_p`, `axis_g` (eqs 1–2, 5).
fn line_of_centres(
    kin: &MeshKinematics,
    cp: [f64; 2],
    cg: [f64; 2],
    axis_p: [f64; 2],
    axis_g: [f64; 2],
) -> Option<Centres> {
    let d = [cg[0] - cp[0], cg[1] - cp[1]];
    // |D| is a centre distance, far from the range where the squares could overflow.
    let a = (d[0] * d[0] + d[1] * d[1]).sqrt();
    let sum = kin.p.base + kin.g.base;
    if !(a.is_finite() && a > sum) {
        return None;
    }
    // arg D = atan(D_y/D_x) for D_x > 0 (D_y is a deflection, D_x near the centre distance).
    let tau = if d[0] > 0.0 {
        -small_atan(d[1] / d[0])
    } else {
        -d[1].atan2(d[0])
    };
    let alpha = (sum / a).acos();
    let length = (a * a - sum * sum).sqrt();
    // e(φ_p) = e(arg D) e(−α) as complex numbers, with e(arg D) = D/a and
    // e(−α) = (g_p + g_g, −a sin α)/a.
    let a2 = a * a;
    let e_phi = [
        (d[0] * sum + d[1] * length) / a2,
        (d[1] * sum - d[0] * length) / a2,
    ];
    Some(Centres {
        cp,
        cg,
        axis_p,
        axis_g,
        a,
        tau,
        phi: -tau - alpha,
        length,
        alpha,
        e_phi,
    })
}

impl Centres {
    /// The involute normal n = e(φ_p + π/2) = (sin(α+τ), cos(α+τ)).
    fn n_inv(&self) -> [f64; 2] {
        [-self.e_phi[1], self.e_phi[0]]
    }

    /// The contact of the two involutes at the roll lengths ρ_p, ρ_g on the line of action
    /// (eqs 3–6): the points at those distances from the base tangent points
    /// T_p = C_p + g_p e(φ_p), T_g = C_g − g_g e(φ_p) along the involute normal.
    fn involute_contact(&self, p: &Side, g: &Side, rho_p: f64, rho_g: f64) -> Geometric {
        let (e, n) = (self.e_phi, self.n_inv());
        let tangent_p = [self.cp[0] + p.base * e[0], self.cp[1] + p.base * e[1]];
        let tangent_g = [self.cg[0] - g.base * e[0], self.cg[1] - g.base * e[1]];
        Geometric {
            kind: ContactKind::InvoluteInvolute,
            overlap: rho_p + rho_g - self.length,
            xp: [tangent_p[0] + rho_p * n[0], tangent_p[1] + rho_p * n[1]],
            xg: [tangent_g[0] - rho_g * n[0], tangent_g[1] - rho_g * n[1]],
            n,
            slope: self.alpha + self.tau,
            flank_p: 0.5 * rho_p * rho_p * p.inv_base,
            flank_g: 0.5 * rho_g * rho_g * g.inv_base,
            curv_p: rho_p,
            curv_g: rho_g,
        }
    }
}

#[inline]
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
#[inline]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
#[inline]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
/// Wraps an angle into (−π, π].
#[inline]
fn wrap(x: f64) -> f64 {
    x - TAU * ceil((x + PI) / TAU) + TAU
}

/// atan t: for |t| ≤ 0.05 its Taylor polynomial to t¹¹ (the first omitted term, t¹³/13, is
/// below 1e-18 there, 2e-17 of t); else the library's. The modified search's local model takes
/// it of half the turn of B's tangent point (~0.015 rad at most), the line of centres of its
/// slope (deflections over the centre distance, ~1e-4).
#[inline]
fn small_atan(t: f64) -> f64 {
    if t.abs() > 0.05 {
        return t.atan();
    }
    let t2 = t * t;
    t * (1.0
        - t2 * (1.0 / 3.0
            - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0 - t2 * (1.0 / 11.0))))))
}

/// Tangent from a point `q` to the base circle (centre `c`, radius `g`) along which the circle's
/// working involutes have their normal: returns the tangent point's polar angle φ, the tangent
/// length ℓ and the unit direction u = e(φ + π/2) from the tangent point towards `q`.
///
/// The tangent point's direction e(φ) is arg w turned back by β, cos β = g/|w|, sin β = ℓ/|w|
/// (w = q − c), formed without trigonometry; φ ∈ (−π, π] is its angle, and u = (−sin φ, cos φ).
fn tangent_from(q: [f64; 2], c: [f64; 2], g: f64) -> Option<(f64, f64, [f64; 2])> {
    let (l, e) = tangent_point(q, c, g)?;
    Some((e[1].atan2(e[0]), l, [-e[1], e[0]]))
}

/// [`tangent_from`]'s tangent length ℓ and tangent point direction e(φ), without its angle.
#[inline]
fn tangent_point(q: [f64; 2], c: [f64; 2], g: f64) -> Option<(f64, [f64; 2])> {
    let w = sub(q, c);
    let d2 = dot(w, w);
    if d2.is_nan() || d2 <= g * g {
        return None;
    }
    let l = (d2 - g * g).sqrt();
    Some((l, [(w[0] * g + w[1] * l) / d2, (w[1] * g - w[0] * l) / d2]))
}

/// Every tooth pair in contact or within `margin` [m] of it (overlap > −margin), for any Γ_p, Γ_g
/// and bearing deflections (eqs 1–17 and the mirrored case). `out` is cleared first; no
/// allocation when it has capacity (five contacts suffice for any contact ratio below 4).
///
/// Tooth indices are the physical teeth, in [0, z). A configuration without a line of action
/// (non-finite input, or centres closer than g_p + g_g) gives no contacts.
pub fn find_contacts(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    margin: f64,
    out: &mut Vec<Contact>,
) {
    find_contacts_by(
        kin,
        gamma_pinion,
        gamma_gear,
        deflection,
        margin,
        modified::Method::Fast,
        out,
    );
}

/// [`find_contacts`] with each modified pair's contact found by the exhaustive search (Brent's
/// method and the derivative polish on every pair, no fast path): the reference that
/// `tests/modified_search.rs` holds the fast path to. Identical to [`find_contacts`] for
/// unmodified flanks.
#[doc(hidden)]
pub fn find_contacts_exhaustive(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    margin: f64,
    out: &mut Vec<Contact>,
) {
    find_contacts_by(
        kin,
        gamma_pinion,
        gamma_gear,
        deflection,
        margin,
        modified::Method::Exhaustive,
        out,
    );
}

fn find_contacts_by(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    margin: f64,
    method: modified::Method,
    out: &mut Vec<Contact>,
) {
    out.clear();
    let window = CandidateWindow {
        method,
        ..CandidateWindow::near_the_flanks(margin)
    };
    search(
        kin,
        gamma_pinion,
        gamma_gear,
        deflection,
        window,
        |c, teeth, geo| out.push(contact(c, teeth, &geo)),
    );
}

/// How far past the sharp tips (in base pitches) [`find_contacts`] looks for candidate pairs.
/// A tooth touches the other gear's flank only with its involute or its tip rounding, both
/// inside the sharp tip, so the pair's roll length on the common involute normal (which bearing
/// deflections shift by their own size, micrometres) lies below the sharp tip's whenever it
/// touches: a quarter pitch (≈ 3 mm for the paper set) leaves room for deflections a thousand
/// times the largest the bearings see. A unit test checks the result against the full pitch.
const FIND_PADDING_PITCHES: f64 = 0.25;

/// Which candidate pairs a search visits and which it hands on.
#[derive(Debug, Clone, Copy)]
struct CandidateWindow {
    /// Candidates reach this many base pitches past each gear's sharp tip.
    padding_pitches: f64,
    /// Contacts with overlap ≤ −margin [m] are dropped.
    margin: f64,
    /// How a modified pair's contact is located.
    method: modified::Method,
    /// Only the deepest contact is wanted: a modified search may skip the pairs that cannot be
    /// deeper than one it has found ([`back_flank_clearance`]).
    deepest_only: bool,
    /// Instead of each pair's contact, its involute contact on the line of centres' normal
    /// (ρ_p + ρ_g − a sin α, less a modified pair's smallest removals): a bound on any of its
    /// contacts, without locating one ([`back_flank_clearance_bound`]).
    involute_bound: bool,
}

impl CandidateWindow {
    /// The contacts within `margin` of touching ([`find_contacts`]).
    fn near_the_flanks(margin: f64) -> Self {
        Self {
            padding_pitches: FIND_PADDING_PITCHES,
            margin,
            method: modified::Method::Fast,
            deepest_only: false,
            involute_bound: false,
        }
    }
    /// The deepest of every pair with a point on both flanks, up to a whole pitch past the
    /// tips ([`back_flank_clearance`]).
    fn deepest_of_every_pair() -> Self {
        Self {
            padding_pitches: 1.0,
            margin: 1.0,
            method: modified::Method::Fast,
            deepest_only: true,
            involute_bound: false,
        }
    }
    /// The involute bound of every pair [`Self::deepest_of_every_pair`] visits
    /// ([`back_flank_clearance_bound`]).
    fn involute_bound_of_every_pair() -> Self {
        Self {
            involute_bound: true,
            ..Self::deepest_of_every_pair()
        }
    }
}

/// Physical tooth indices (pinion, gear) of a candidate pair.
type Teeth = (i32, i32);

/// The contact of a candidate pair found by [`search`]: lever arms and normal slope from its
/// points and normal.
fn contact(c: &Centres, (pinion_tooth, gear_tooth): Teeth, geo: &Geometric) -> Contact {
    let dp = sub(geo.xp, c.axis_p);
    let dg = sub(geo.xg, c.axis_g);
    Contact {
        pinion_tooth,
        gear_tooth,
        kind: geo.kind,
        overlap: geo.overlap,
        normal_angle: geo.slope - c.tau,
        tau: c.tau,
        center_distance: c.a,
        lever_arm_normal_pinion: cross(dp, geo.n),
        lever_arm_normal_gear: -cross(dg, geo.n),
        lever_arm_friction_pinion: dot(dp, geo.n),
        lever_arm_friction_gear: -dot(dg, geo.n),
        point_pinion: geo.xp,
        point_gear: geo.xg,
        normal: geo.n,
        flank_pinion: geo.flank_p,
        flank_gear: geo.flank_g,
        curvature_radius_pinion: geo.curv_p,
        curvature_radius_gear: geo.curv_g,
    }
}

/// The search behind [`find_contacts`]: hands every candidate pair of `window` within its
/// margin to `emit`, with the line of centres and the pair's teeth.
fn search(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    window: CandidateWindow,
    emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    let margin = window.margin;
    if !(gamma_pinion.is_finite() && gamma_gear.is_finite() && margin.is_finite()) {
        return;
    }
    let Some(m) = kin.modified.as_deref() else {
        let unmodified = |_: &Centres, _: [f64; 2], _: Option<TipOf>, geo: Geometric| Some(geo);
        return search_placed(
            kin,
            gamma_pinion,
            gamma_gear,
            deflection,
            window,
            unmodified,
            emit,
        );
    };
    // The deepest-only search keeps the modified search's own order by bound: through the
    // unmodified candidates it refined more pairs (37.7 M instructions against 36.6 M for ten
    // relieved cycles).
    if window.deepest_only || window.involute_bound || !m.placed_as_unmodified() {
        return modified::search(kin, m, gamma_pinion, gamma_gear, deflection, window, emit);
    }
    // Teeth where the unmodified search places them, no removal below zero
    // ([`modified::Modified::placed_as_unmodified`]): its candidates within the margin, each
    // pair's modified contact.
    let refined = |c: &Centres, angles: [f64; 2], tip: Option<TipOf>, geo: Geometric| {
        modified::modified_contact(kin, m, c, angles, [0.0; 2], tip, &geo, window)
    };
    search_placed(
        kin,
        gamma_pinion,
        gamma_gear,
        deflection,
        window,
        refined,
        emit,
    );
}

/// [`search`] over the teeth placed by the gears' angles alone: `contact` turns each
/// candidate's unmodified contact (within the margin) into the one handed on, given the line of
/// centres, the teeth's world angles (pinion, gear) and the rounding in contact, if any.
#[inline(always)]
fn search_placed(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    window: CandidateWindow,
    contact: impl Fn(&Centres, [f64; 2], Option<TipOf>, Geometric) -> Option<Geometric>,
    mut emit: impl FnMut(&Centres, Teeth, Geometric),
) {
    let margin = window.margin;
    let Some(c) = centres(kin, deflection) else {
        return;
    };
    let (p, g) = (&kin.p, &kin.g);
    let w = ToothWindow::new(kin, &c, gamma_pinion, gamma_gear, window.padding_pitches);
    // The deepest-only search visits the pairs in involute contact first, then only the tip
    // pairs whose involute overlap could beat the deepest of those: a tip rounding lies inside
    // the sharp tooth, whose deepest point behind the other flank (involutes of one base circle
    // are parallel curves) is its involute's point on the common normal, so a tip contact's
    // overlap is at most its pair's involute overlap ρ_p + ρ_g − a sin α. (A unit test holds
    // this search to the one that visits every pair, bit for bit.)
    #[derive(Clone, Copy)]
    enum Pass {
        Every,
        InvoluteContacts,
        TipsThatCouldBeDeeper,
    }
    let passes: &[Pass] = if window.deepest_only {
        &[Pass::InvoluteContacts, Pass::TipsThatCouldBeDeeper]
    } else {
        &[Pass::Every]
    };
    if window.involute_bound {
        for kl in w.k_lo..=w.k_hi {
            let (rho_p, jl, rho_g) = w.rolls(kl);
            let geo = c.involute_contact(p, g, rho_p, rho_g);
            emit(&c, w.physical(kl, jl), geo);
        }
        return;
    }
    let mut deepest = f64::NEG_INFINITY;
    for &pass in passes {
        for kl in w.k_lo..=w.k_hi {
            let (rho_p, jl, rho_g) = w.rolls(kl);
            let tip = rho_p > p.rho_end || rho_g > g.rho_end;
            match pass {
                Pass::InvoluteContacts if tip => continue,
                Pass::TipsThatCouldBeDeeper if !tip || rho_p + rho_g - c.length <= deepest => {
                    continue
                }
                _ => {}
            }
            let (unmodified, tip) = if rho_p > p.rho_end {
                let geo = tip_contact(kin, &c, TipOf::Pinion, w.angle_p(kl), rho_g);
                (geo, Some(TipOf::Pinion))
            } else if rho_g > g.rho_end {
                (
                    tip_contact(kin, &c, TipOf::Gear, w.angle_g(jl), rho_p),
                    Some(TipOf::Gear),
                )
            } else if rho_p >= p.rho_form && rho_g >= g.rho_form {
                (Some(c.involute_contact(p, g, rho_p, rho_g)), None)
            } else {
                (None, None)
            };
            let Some(geo) = unmodified else { continue };
            if geo.overlap.is_nan() || geo.overlap <= -margin {
                continue;
            }
            let Some(geo) = contact(&c, [w.angle_p(kl), w.angle_g(jl)], tip, geo) else {
                continue;
            };
            deepest = deepest.max(geo.overlap);
            emit(&c, w.physical(kl, jl), geo);
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TipOf {
    Pinion,
    Gear,
}

#[derive(Clone, Copy)]
struct Geometric {
    kind: ContactKind,
    overlap: f64,
    xp: [f64; 2],
    xg: [f64; 2],
    n: [f64; 2],
    /// The normal's slope α + τ, n = (sin(α+τ), cos(α+τ)) [rad] (the contact's normal angle
    /// plus τ), kept where it is known without an arc tangent.
    slope: f64,
    flank_p: f64,
    flank_g: f64,
    curv_p: f64,
    curv_g: f64,
}

/// A rounded tip corner of `tip` (tooth at world angle `tip_angle`) on the other gear's working
/// involute, whose roll length on the line of centres' involute normal is `rho_guess` (the
/// pair's involute contact; it places the flank and picks the branch of its roll angle) (eqs
/// 7–17 and mirror).
fn tip_contact(
    kin: &MeshKinematics,
    c: &Centres,
    tip: TipOf,
    tip_angle: f64,
    rho_guess: f64,
) -> Option<Geometric> {
    let (ts, fs, tip_centre, flank_centre) = match tip {
        TipOf::Pinion => (&kin.p, &kin.g, c.cp, c.cg),
        TipOf::Gear => (&kin.g, &kin.p, c.cg, c.cp),
    };
    let qc = rotate(ts.centre, tip_angle);
    let q = [tip_centre[0] + qc[0], tip_centre[1] + qc[1]];
    let (l, e_phi) = tangent_point(q, flank_centre, fs.base)?;
    let u = [-e_phi[1], e_phi[0]];
    // The tangent point's turn d from the involute contact's on the line of centres' normal
    // (the flank's base tangent point there: e(φ_p) for the pinion, e(φ_p + π) for the gear),
    // a small angle (the tip contact lies within ~1 mm of the line of action) by
    // [`small_atan`]: φ = φ_ref + d and the roll angle falls by d, ρ = ρ_guess − g d (the
    // branch of the involute contact's roll angle).
    let (phi_ref, e_ref) = match tip {
        TipOf::Pinion => (c.phi + PI, [-c.e_phi[0], -c.e_phi[1]]),
        TipOf::Gear => (c.phi, c.e_phi),
    };
    let (sin_d, cos_d) = (cross(e_ref, e_phi), dot(e_ref, e_phi));
    let d = 2.0 * small_atan(sin_d / (1.0 + cos_d));
    let phi = phi_ref + d;
    let rho = rho_guess - fs.base * d;
    if !(rho >= fs.rho_form && rho <= fs.rho_end) {
        return None;
    }
    let overlap = rho + ts.r - l;
    let x_flank = [
        flank_centre[0] + fs.base * e_phi[0] + rho * u[0],
        flank_centre[1] + fs.base * e_phi[1] + rho * u[1],
    ];
    let x_tip = [q[0] - ts.r * u[0], q[1] - ts.r * u[1]];
    // The tip's outward normal is −u, at the world angle θ; its turn from the rounding's
    // start, clockwise positive.
    // −u = e(φ − π/2): θ = φ − π/2, wrapped.
    let theta = wrap(phi - FRAC_PI_2);
    let psi = wrap(tip_angle + ts.start_normal - theta);
    if psi > ts.psi_max {
        return None;
    }
    // The normal n (−u for the pinion's tip, u for the gear's) is the line of centres' involute
    // normal (sin(α+τ), cos(α+τ)) turned by −d: its slope is α + τ − d.
    let slope = wrap(c.alpha + c.tau - d);
    let s_tip = ts.s_end + ts.r * psi.max(0.0);
    let s_flank = rho * rho / (2.0 * fs.base);
    Some(match tip {
        TipOf::Pinion => Geometric {
            kind: ContactKind::PinionTipOnGearFlank,
            overlap,
            xp: x_tip,
            xg: x_flank,
            n: [-u[0], -u[1]],
            slope,
            flank_p: s_tip,
            flank_g: s_flank,
            curv_p: ts.r,
            curv_g: rho,
        },
        TipOf::Gear => Geometric {
            kind: ContactKind::GearTipOnPinionFlank,
            overlap,
            xp: x_flank,
            xg: x_tip,
            n: u,
            slope,
            flank_p: s_flank,
            flank_g: s_tip,
            curv_p: rho,
            curv_g: ts.r,
        },
    })
}

/// Minimum clearance between the non-working (back) flanks at a configuration [m]; negative when
/// the backlash has closed (back-flank interpenetration). At rigid, undeflected positions it is
/// the normal backlash j_n.
///
/// The teeth are symmetric, so the back flanks are the mirror images of the working flanks: in
/// the world mirrored in its x axis (y → −y) the back flanks are working flanks of the mirrored
/// gears, which are the same gears at Γ'_p = −Γ_p − 2 o_p and Γ'_g = −Γ_g + 2 o_g (o the local
/// angle of tooth 0's centre line) with the bearing x components reversed. The clearance is minus
/// the largest overlap [`find_contacts`] finds there, tip roundings included. Returns +∞ when no
/// back pair lies within the flanks: a configuration without a line of action, or non-finite
/// input (which [`find_contacts`] likewise answers with no contacts).
pub fn back_flank_clearance(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
) -> f64 {
    // Every candidate pair on the flanks (the margin of 1 m admits all); only the deepest counts.
    let window = CandidateWindow::deepest_of_every_pair();
    -deepest_back_overlap(kin, gamma_pinion, gamma_gear, deflection, window)
}

/// The largest overlap `window`'s search finds on the back flanks (the mirrored pair's working
/// flanks, [`back_flank_clearance`]); −∞ where it finds none.
fn deepest_back_overlap(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
    window: CandidateWindow,
) -> f64 {
    let m = kin.back_flank_mirror(gamma_pinion, gamma_gear, deflection);
    let mut worst = f64::NEG_INFINITY;
    search(
        kin,
        m.gamma_pinion,
        m.gamma_gear,
        &m.deflection,
        window,
        |_, _, geo| worst = worst.max(geo.overlap),
    );
    worst
}

/// A lower bound of [`back_flank_clearance`] that locates no contact [m]: minus the largest
/// involute overlap ρ_p + ρ_g − a sin α of the same candidate pairs (a tip rounding lies inside
/// the sharp tooth, so no contact of a pair is deeper than its involute contact on the line of
/// centres' normal, the bound the deepest-only search already takes), less a modified pair's
/// smallest removals, and less [`BACK_FLANK_BOUND_MARGIN`] for the rounding of both searches.
/// For ideal gears all pairs' involute overlaps are one value (their roll lengths differ by
/// base pitches), and at least one pair is in involute contact, so the bound is the clearance
/// less the margin; a relief adds its amount at the deepest pair's contact at most.
pub fn back_flank_clearance_bound(
    kin: &MeshKinematics,
    gamma_pinion: f64,
    gamma_gear: f64,
    deflection: &BearingDeflection,
) -> f64 {
    let window = CandidateWindow::involute_bound_of_every_pair();
    -deepest_back_overlap(kin, gamma_pinion, gamma_gear, deflection, window)
        - BACK_FLANK_BOUND_MARGIN
}

/// What [`back_flank_clearance_bound`] takes off for rounding [m]: a nanometre, above both the
/// searches' rounding (~1e-19 m) and the modified search's expansion bound (1e-10 m).
pub const BACK_FLANK_BOUND_MARGIN: f64 = 1e-9;

/// The back flanks of a configuration seen as the working flanks of the mirrored pair (see
/// [`back_flank_clearance`]): a mesh force model evaluated at the mirrored rotations and
/// deflections gives the back-flank contacts and forces, and [`BackFlankMirror::to_world`]
/// turns each contact back into the real pair's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackFlankMirror {
    /// Mirrored rotations Γ'_p = −Γ_p − 2 o_p, Γ'_g = −Γ_g + 2 o_g (Γ reduced to one pitch
    /// first) [rad] and bearing deflections with their x components reversed.
    pub gamma_pinion: f64,
    pub gamma_gear: f64,
    pub deflection: BearingDeflection,
    /// Whole pitches taken off each Γ by the reduction, and the tooth numbers.
    pinion_pitches: i64,
    gear_pitches: i64,
    pinion_teeth: i64,
    gear_teeth: i64,
}

impl MeshKinematics {
    /// The mirrored view of the back flanks at Γ_p, Γ_g and the bearing deflections.
    pub fn back_flank_mirror(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
    ) -> BackFlankMirror {
        // Reduce first so that the mirrored angles stay small for any Γ.
        let (n_p, rem_p) = self.p.reduce(gamma_pinion);
        let (n_g, rem_g) = self.g.reduce(gamma_gear);
        BackFlankMirror {
            gamma_pinion: -rem_p - 2.0 * self.p.orientation,
            gamma_gear: -rem_g + 2.0 * self.g.orientation,
            deflection: BearingDeflection {
                pinion_x: -deflection.pinion_x,
                pinion_y: deflection.pinion_y,
                gear_x: -deflection.gear_x,
                gear_y: deflection.gear_y,
            },
            pinion_pitches: n_p,
            gear_pitches: n_g,
            pinion_teeth: self.p.teeth,
            gear_teeth: self.g.teeth,
        }
    }
}

impl BackFlankMirror {
    /// A contact of the mirrored pair as the back-flank contact of the real one: points and
    /// normal mirrored back (y → −y), τ and the normal lever arms reversed, α → π − α (so that
    /// n = (sin(α+τ), cos(α+τ)) still holds), and the real teeth's indices (mirrored tooth k is
    /// real tooth −(k + n), n the pitches taken off Γ). With it eqs 20–29 apply unchanged: the
    /// normal force turns the pinion forward and the gear back, and a positive friction force
    /// of the mirrored pair is a negative one here (eq 21 changes sign with the reflection).
    pub fn to_world(&self, c: &Contact) -> Contact {
        let flip = |v: [f64; 2]| [v[0], -v[1]];
        Contact {
            // Wrapping: a diverged state (pitches saturated at ±2⁶³) must reach the non-finite
            // checks downstream, not overflow here.
            pinion_tooth: i64::from(c.pinion_tooth)
                .wrapping_add(self.pinion_pitches)
                .wrapping_neg()
                .rem_euclid(self.pinion_teeth) as i32,
            gear_tooth: i64::from(c.gear_tooth)
                .wrapping_add(self.gear_pitches)
                .wrapping_neg()
                .rem_euclid(self.gear_teeth) as i32,
            normal_angle: PI - c.normal_angle,
            tau: -c.tau,
            lever_arm_normal_pinion: -c.lever_arm_normal_pinion,
            lever_arm_normal_gear: -c.lever_arm_normal_gear,
            point_pinion: flip(c.point_pinion),
            point_gear: flip(c.point_gear),
            normal: flip(c.normal),
            ..*c
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    /// Bearing deflections for the search tests: none, a few tens of µm, and `large` [m] on
    /// every component in alternating directions.
    fn test_deflections(large: f64) -> [BearingDeflection; 3] {
        [
            BearingDeflection::default(),
            BearingDeflection {
                pinion_x: 3e-5,
                pinion_y: -2e-5,
                gear_x: -1e-5,
                gear_y: 4e-5,
            },
            BearingDeflection {
                pinion_x: -large,
                pinion_y: large,
                gear_x: large,
                gear_y: -large,
            },
        ]
    }

    /// The contacts of a search visiting candidates up to `padding_pitches` past the tips.
    fn contacts_with_padding(
        kin: &MeshKinematics,
        gamma: (f64, f64),
        deflection: &BearingDeflection,
        margin: f64,
        padding_pitches: f64,
    ) -> Vec<Contact> {
        let mut out = Vec::new();
        let window = CandidateWindow {
            padding_pitches,
            margin,
            method: modified::Method::Fast,
            deepest_only: false,
            involute_bound: false,
        };
        search(
            kin,
            gamma.0,
            gamma.1,
            deflection,
            window,
            |c, teeth, geo| out.push(contact(c, teeth, &geo)),
        );
        out
    }

    /// The deepest overlap of the deepest-only search against that of the search visiting every
    /// pair, bit for bit, over two pitches in fine steps, gear lags from separated teeth to deep
    /// overlap and three deflections, and the involute bound ([`back_flank_clearance_bound`]'s)
    /// against both: never below them by its margin; returns the pairs each located and the
    /// configurations whose deepest contact is a tip rounding's.
    fn deepest_only_against_every_pair(
        params: &Params,
        deflections: &[BearingDeflection],
    ) -> (usize, usize, usize) {
        let kin = MeshKinematics::new(&GearPair::new(params)).unwrap();
        let pitch = kin.p.pitch_angle;
        let g_g = kin.g.base;
        let deepest = |window: CandidateWindow, gamma: (f64, f64), d: &BearingDeflection| {
            let (mut worst, mut located) = (f64::NEG_INFINITY, 0usize);
            let mut kind = ContactKind::InvoluteInvolute;
            search(&kin, gamma.0, gamma.1, d, window, |_, _, geo| {
                if geo.overlap > worst {
                    (worst, kind) = (geo.overlap, geo.kind);
                }
                located += 1;
            });
            (worst, located, kind != ContactKind::InvoluteInvolute)
        };
        let every = CandidateWindow {
            deepest_only: false,
            ..CandidateWindow::deepest_of_every_pair()
        };
        let (mut located_all, mut located_deepest, mut tips) = (0usize, 0usize, 0usize);
        for i in 0..600 {
            let gamma_p = -pitch + 2.0 * pitch * f64::from(i) / 600.0;
            for lag in [-4e-4, -2e-5, 0.0, 3e-5, 2e-4, 1e-3] {
                let gamma = (gamma_p, kin.rigid_gear_angle(gamma_p) + lag / g_g);
                for d in deflections {
                    let (a, na, tip) = deepest(every, gamma, d);
                    let (b, nb, _) = deepest(CandidateWindow::deepest_of_every_pair(), gamma, d);
                    let (bound, _, _) =
                        deepest(CandidateWindow::involute_bound_of_every_pair(), gamma, d);
                    assert!(
                        bound + BACK_FLANK_BOUND_MARGIN >= a,
                        "Γ_p = {gamma_p}, lag {lag} m, {d:?}: bound {bound} below {a}"
                    );
                    tips += usize::from(tip);
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "Γ_p = {gamma_p}, lag {lag} m, {d:?}: {a} against {b}"
                    );
                    located_all += na;
                    located_deepest += nb;
                }
            }
        }
        (located_all, located_deepest, tips)
    }

    #[test]
    fn the_deepest_only_search_of_modified_flanks_finds_the_deepest_of_every_pair_bit_for_bit() {
        // back_flank_clearance skips the modified pairs whose bound cannot beat the deepest
        // found: parabolic tip and linear root reliefs with pitch deviations, flank offsets and
        // an eccentricity give the same deepest overlap, and the skip does skip.
        use crate::geometry::modification::{Relief, ReliefShape, ToothValues};
        let mut params = Params::default();
        let teeth = [params.pinion.teeth, params.gear.teeth];
        for (k, m) in [
            &mut params.pinion.modification,
            &mut params.gear.modification,
        ]
        .into_iter()
        .enumerate()
        {
            m.tip_relief = Relief {
                amount: 20e-6,
                roll_length: 6e-3,
                shape: ReliefShape::Parabolic,
            };
            m.root_relief = Relief {
                amount: 8e-6,
                roll_length: 3e-3,
                shape: ReliefShape::Linear,
            };
            let n = teeth[k] as usize;
            let pitch: Vec<f64> = (0..n).map(|i| 3e-6 * ((i * 7 % 5) as f64 - 2.0)).collect();
            let offsets: Vec<f64> = (0..n).map(|i| if i == 3 { 10e-6 } else { 0.0 }).collect();
            m.pitch_deviations = ToothValues::new(&pitch).unwrap();
            m.flank_offsets = ToothValues::new(&offsets).unwrap();
            m.eccentricity = 15e-6;
            m.eccentricity_phase = 0.7;
        }
        let (all, deepest, _) = deepest_only_against_every_pair(&params, &test_deflections(2e-4));
        assert!(2 * deepest < all, "{deepest} of {all} pairs located");
    }

    #[test]
    fn the_deepest_only_search_of_ideal_flanks_finds_the_deepest_of_every_pair_bit_for_bit() {
        // On ideal flanks a tip contact is visited only if its pair's involute overlap could
        // beat the deepest involute contact. The paper set, and 14/15 shifted teeth with
        // roundings of 0.3 m pulled 1.6 and 2.4 mm apart (a contact ratio below 1: at some
        // positions no pair is in involute contact and a tip pair is the deepest), give the
        // deepest overlap of visiting every pair.
        let (all, deepest, _) =
            deepest_only_against_every_pair(&Params::default(), &test_deflections(2e-4));
        assert!(2 * deepest < all, "{deepest} of {all} pairs located");
        let mut short = Params::default();
        short.pinion.teeth = 14;
        short.gear.teeth = 15;
        short.pinion.profile_shift = 0.3;
        short.gear.profile_shift = 0.3;
        short.geometry.tip_rounding_radius = 0.3 * short.geometry.module;
        // The centres 1.6 mm and 2.4 mm apart.
        let apart = [0.8e-3, 1.2e-3].map(|e| BearingDeflection {
            pinion_y: e,
            gear_y: e,
            ..BearingDeflection::default()
        });
        let (all, deepest, tips) = deepest_only_against_every_pair(&short, &apart);
        assert!(deepest < all, "{deepest} of {all} pairs located");
        assert!(tips > 0, "no position whose deepest contact is a tip's");
    }

    #[test]
    fn the_narrow_candidate_window_finds_exactly_the_contacts_of_a_whole_pitch() {
        // find_contacts visits candidates a quarter pitch past the sharp tips; the search before
        // it visited a whole pitch. Over two mesh cycles in fine steps, with the gear turned
        // back and forth by up to ±0.2 mm on the line of action (separated teeth to deep
        // overlap) and bearing deflections up to 0.5 mm (a hundred times those of the paper's
        // runs), both give the same contacts, bit for bit, tip-rounding contacts included.
        let params = Params::default();
        let kin = MeshKinematics::new(&GearPair::new(&params)).unwrap();
        let pitch = kin.p.pitch_angle;
        let g_g = kin.g.base;
        let deflections = test_deflections(5e-4);
        let (mut compared, mut tips, mut missed_by_too_narrow) = (0usize, 0usize, 0usize);
        for i in 0..4000 {
            let gamma_p = -pitch + 2.0 * pitch * f64::from(i) / 4000.0;
            for lag in [-2e-4, -2e-5, 0.0, 1e-5, 5e-5, 2e-4] {
                let gamma_g = kin.rigid_gear_angle(gamma_p) + lag / g_g;
                for d in &deflections {
                    let mut narrow = Vec::new();
                    find_contacts(&kin, gamma_p, gamma_g, d, 1e-6, &mut narrow);
                    let wide = contacts_with_padding(&kin, (gamma_p, gamma_g), d, 1e-6, 1.0);
                    assert_eq!(narrow, wide, "Γ_p = {gamma_p}, lag {lag} m, {d:?}");
                    // The comparison can fail: a window ending 0.3 pitch inside the sharp
                    // tips misses the tip-rounding contacts.
                    let too_narrow = contacts_with_padding(&kin, (gamma_p, gamma_g), d, 1e-6, -0.3);
                    missed_by_too_narrow += wide.len() - too_narrow.len();
                    compared += wide.len();
                    tips += wide
                        .iter()
                        .filter(|c| c.kind != ContactKind::InvoluteInvolute)
                        .count();
                }
            }
        }
        assert!(
            compared > 10_000 && tips > 1_000,
            "{compared} contacts, {tips} tips"
        );
        assert!(missed_by_too_narrow > 100, "{missed_by_too_narrow}");
    }

    #[test]
    fn reliefs_on_teeth_placed_as_unmodified_give_the_general_modified_search_s_contacts() {
        // Without pitch deviations, flank offsets or an eccentricity, find_contacts takes the
        // unmodified search's candidates and refines each pair; the modified search places
        // every tooth itself. Tip and root reliefs (linear on one gear, parabolic on the
        // other) over two mesh cycles, gear lags from separated teeth to deep overlap and
        // three deflections give the same contacts, bit for bit, many of them moved by the
        // reliefs.
        use crate::geometry::modification::{Relief, ReliefShape};
        let mut params = Params::default();
        for (m, shape) in [
            (&mut params.pinion.modification, ReliefShape::Linear),
            (&mut params.gear.modification, ReliefShape::Parabolic),
        ] {
            m.tip_relief = Relief {
                amount: 25e-6,
                roll_length: 7e-3,
                shape,
            };
            m.root_relief = Relief {
                amount: 6e-6,
                roll_length: 2e-3,
                shape,
            };
        }
        let kin = MeshKinematics::new(&GearPair::new(&params)).unwrap();
        let m = kin.modified.as_deref().unwrap();
        assert!(m.placed_as_unmodified());
        let pitch = kin.p.pitch_angle;
        let g_g = kin.g.base;
        let window = CandidateWindow::near_the_flanks(1e-6);
        let (mut compared, mut moved, mut tips) = (0usize, 0usize, 0usize);
        for i in 0..1500 {
            let gamma_p = -pitch + 2.0 * pitch * f64::from(i) / 1500.0;
            for lag in [-2e-4, -2e-5, 0.0, 1e-5, 5e-5, 2e-4] {
                let gamma_g = kin.rigid_gear_angle(gamma_p) + lag / g_g;
                for d in &test_deflections(5e-4) {
                    let mut general = Vec::new();
                    modified::search(&kin, m, gamma_p, gamma_g, d, window, |c, teeth, geo| {
                        general.push(contact(c, teeth, &geo))
                    });
                    let mut found = Vec::new();
                    find_contacts(&kin, gamma_p, gamma_g, d, 1e-6, &mut found);
                    assert_eq!(found, general, "Γ_p = {gamma_p}, lag {lag} m, {d:?}");
                    let mut ideal = Vec::new();
                    let unmodified = |_: &Centres, _: [f64; 2], _: Option<TipOf>, g| Some(g);
                    search_placed(&kin, gamma_p, gamma_g, d, window, unmodified, |c, t, g| {
                        ideal.push(contact(c, t, &g))
                    });
                    moved += found
                        .iter()
                        .filter(|f| {
                            let same = |c: &&Contact| {
                                (c.pinion_tooth, c.gear_tooth) == (f.pinion_tooth, f.gear_tooth)
                            };
                            ideal
                                .iter()
                                .find(same)
                                .is_some_and(|c| c.overlap - f.overlap > 1e-7)
                        })
                        .count();
                    compared += found.len();
                    tips += found
                        .iter()
                        .filter(|c| c.kind != ContactKind::InvoluteInvolute)
                        .count();
                }
            }
        }
        eprintln!("{compared} contacts, {moved} moved by the reliefs, {tips} tips");
        assert!(
            compared > 5_000 && moved > 1_000 && tips > 300,
            "{compared} contacts, {moved} moved by the reliefs, {tips} tips"
        );
    }
}
