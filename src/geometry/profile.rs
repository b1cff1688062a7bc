//! One rack-generated tooth profile: involute flank, trochoidal root fillet, rounded tip corner.
//!
//! # Frames
//! - *Tooth frame*: tooth symmetric about the +x axis, its **working flank on the upper side**
//!   (y > 0). All analytic pieces are built here.
//! - *Local frame* of the gear (see [`crate::scene`]): the tooth frame turned by
//!   [`ToothProfile::tooth_angle`]`(k)`. The pinion's tooth 0 lies just below its local +x axis
//!   (working flank = upper, leading face), the gear's tooth 0 just above its local −x axis (working
//!   flank = lower face); in both, tooth 0's working flank passes through the pitch point P (radius
//!   r_w = g / cos α_0 on the local x axis) at Γ = 0. Tooth k of the pinion is tooth 0 turned by
//!   +k·2π/z_p, tooth k of the gear by −k·2π/z_g (ahead in the direction of rotation).
//!
//! # The working flank, upper side of the tooth frame
//! - Involute: with η = s/(2r) + inv α the polar angle of its origin on the base circle, the point
//!   of roll length ρ is X = g e(φ) + ρ e(φ + π/2), φ = η − ρ/g, where e(θ) = (cos θ, sin θ); its
//!   polar angle is η − inv α_R (α_R the pressure angle at its radius), its outward normal
//!   e(φ + π/2), its radius of curvature ρ.
//! - Tip rounding (paper eq 7): a circle of radius r tangent to the involute and to the tip circle;
//!   its centre Q lies at radius R_tip − r on the involute's normal at roll length
//!   ρ_e = r + g tan γ (cos γ = g/(R_tip − r)). The outward normal turns clockwise by π/2 − γ
//!   from the involute's normal at ρ_e to the radial direction through Q.
//! - Root fillet: the trochoid enveloped by the basic rack's tip rounding (radius ρ_f) as the rack
//!   rolls on the generating pitch circle r; it meets the involute tangentially at the form point,
//!   whose roll length is ρ_form = r sin α + u_L / sin α (u_L the height of the rack's flank end
//!   above the rolling line, negative inwards).
//!
//! # Flank coordinate s
//! Arc length along the working flank from the involute's origin on the base circle:
//! s = ρ²/(2g) on the involute, continued over the tip rounding as s = s_e + r ψ (ψ the angle the
//! normal has turned on the rounding). See [`FlankLimits`].

use super::basic::{GearGeometry, Member};
use super::involute::inv;
use crate::{Error, Result};
use std::f64::consts::{FRAC_PI_2, PI};

/// e(θ) = (cos θ, sin θ).
#[inline]
pub(crate) fn unit(theta: f64) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    [c, s]
}

/// Rotates `p` by `angle` [rad] (counter-clockwise) about the origin: the one 2-D rotation of
/// the crate (nalgebra's), used by the flanks, the FE evaluation points and the scene poses.
#[inline]
pub fn rotate(p: [f64; 2], angle: f64) -> [f64; 2] {
    let r = nalgebra::Rotation2::new(angle) * nalgebra::Vector2::new(p[0], p[1]);
    [r.x, r.y]
}

/// A point of the working flank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankPoint {
    /// Position in the gear's local frame [m].
    pub position: [f64; 2],
    /// Outward unit normal of the tooth, local frame.
    pub normal: [f64; 2],
    /// Radius of curvature [m]: the roll length on the involute, r on the tip rounding.
    pub curvature_radius: f64,
}

/// Landmarks of the working flank, as flank coordinate s [m], roll length ρ [m] and radius [m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FlankLimits {
    /// Form point: the root fillet meets the involute.
    pub form: f64,
    pub form_roll_length: f64,
    pub form_radius: f64,
    /// End of the involute = start of the tip rounding (eq 7: ρ_e = r + g tan γ).
    pub involute_end: f64,
    pub involute_end_roll_length: f64,
    pub involute_end_radius: f64,
    /// End of the tip rounding, on the tip circle (s_e + r (π/2 − γ)).
    pub tip_rounding_end: f64,
    pub tip_rounding_end_radius: f64,
}

/// An error unless the gear's data are finite, z ≥ 3, m > 0, 0 < α < 90°, the tip rounding
/// radius positive and the rack root radius not negative.
fn check_gear(gear: &GearGeometry) -> Result<()> {
    let g = gear.base_radius;
    let r_ref = gear.pitch_radius;
    let alpha = gear.pressure_angle;
    let r_tip = gear.tip_radius;
    let r_round = gear.tip_rounding_radius;
    let rho_f = gear.rack_root_radius;
    let m = gear.module;
    let who = gear.member.name();
    let finite = [
        g,
        r_ref,
        alpha,
        r_tip,
        r_round,
        rho_f,
        m,
        gear.thinning_normal,
    ];
    if finite.iter().any(|v| !v.is_finite()) || !gear.working_pressure_angle.is_finite() {
        return Err(Error::out_of_range(
            format!("geometry ({who})"),
            "non-finite",
            "finite module, pressure angle, radii",
        ));
    }
    if !(g > 0.0 && m > 0.0 && gear.teeth >= 3) {
        return Err(Error::out_of_range(
            format!("{}.teeth / geometry.module", who),
            format!("z = {}, m = {m}", gear.teeth),
            "z ≥ 3 and m > 0",
        ));
    }
    if !(alpha > 0.0 && alpha < FRAC_PI_2) {
        return Err(Error::out_of_range(
            format!("geometry.pressure_angle ({who})"),
            alpha.to_degrees(),
            "0° < α < 90°",
        ));
    }
    if r_round <= 0.0 {
        return Err(Error::out_of_range(
            format!("geometry.tip_rounding_radius ({who})"),
            r_round,
            "> 0 (a sharp corner has zero curvature radius)",
        ));
    }
    if rho_f < 0.0 {
        return Err(Error::out_of_range(
            format!("geometry.rack.root_radius_factor ({who})"),
            rho_f / m,
            "≥ 0",
        ));
    }
    Ok(())
}

/// The tip rounding of eq 7: its angle γ (cos γ = g/(R_tip − r)), the involute's end roll
/// length ρ_e = r + g tan γ, the rounding's centre (tooth frame) and the polar angle where the
/// rounding meets the tip circle.
struct TipRounding {
    gamma: f64,
    rho_end: f64,
    rounding_centre: [f64; 2],
    tip_land_end: f64,
}

impl TipRounding {
    /// The rounding of `gear` whose working involute starts at polar angle `involute_origin`;
    /// an error where its centre lies inside the base circle or the tip land would be negative.
    fn new(gear: &GearGeometry, involute_origin: f64) -> Result<Self> {
        let (g, r_tip, r_round) = (gear.base_radius, gear.tip_radius, gear.tip_rounding_radius);
        let who = gear.member.name();
        // Tip rounding, eq 7.
        if r_tip - r_round <= g {
            return Err(Error::out_of_range(
                format!("geometry.tip_rounding_radius ({who})"),
                r_round,
                format!(
                    "< R_tip − g = {:.6e} m (the rounding centre must lie outside the base circle)",
                    r_tip - g
                ),
            ));
        }
        let gamma = (g / (r_tip - r_round)).acos();
        let rho_end = r_round + g * gamma.tan();
        let phi_end = involute_origin - rho_end / g;
        let rounding_centre = [
            g * phi_end.cos() + (rho_end - r_round) * (-phi_end.sin()),
            g * phi_end.sin() + (rho_end - r_round) * phi_end.cos(),
        ];
        let tip_land_end = rounding_centre[1].atan2(rounding_centre[0]);
        if tip_land_end <= 0.0 {
            return Err(Error::out_of_range(
                format!("geometry.tip_rounding_radius ({who})"),
                r_round,
                "small enough that the two roundings of a tooth tip do not overlap (the tip land \
                 would be negative)",
            ));
        }
        Ok(Self {
            gamma,
            rho_end,
            rounding_centre,
            tip_land_end,
        })
    }
}

/// The generating rack's tip rounding: its centre (u_C, v_C) in the rack frame at zero roll and
/// the roll length ρ_form of the form point it cuts.
struct RackTip {
    u_c: f64,
    v_c: f64,
    rho_form: f64,
}

impl RackTip {
    /// The rack of `gear`; an error for undercut, overlapping rack tip roundings or no involute
    /// left below `rho_end`.
    fn new(gear: &GearGeometry, rho_end: f64) -> Result<Self> {
        let (r_ref, alpha, r_round) = (
            gear.pitch_radius,
            gear.pressure_angle,
            gear.tip_rounding_radius,
        );
        let (rho_f, m, who) = (gear.rack_root_radius, gear.module, gear.member.name());
        // Rack generation. Rack frame: u outward from the rolling line (the generating pitch
        // circle), v along it; the rack space that forms the tooth is centred on v = 0.
        let infeed = gear.thinning_normal / (2.0 * alpha.sin());
        let u_ref = gear.profile_shift * m - infeed;
        let u_tip = u_ref - gear.rack_dedendum;
        let flank_v = |u: f64| PI * m / 4.0 - (u - u_ref) * alpha.tan();
        let u_c = u_tip + rho_f;
        let u_l = u_c - rho_f * alpha.sin();
        let v_c = flank_v(u_l) + rho_f * alpha.cos();
        let rho_form = r_ref * alpha.sin() + u_l / alpha.sin();
        if rho_form < 0.0 {
            return Err(Error::out_of_range(
                format!("{}.teeth", who),
                gear.teeth,
                format!(
                    "enough for no undercut with profile shift x = {} (the rack flank ends \
                     {:.3e} m below the interference point)",
                    gear.profile_shift,
                    -rho_form * alpha.sin()
                ),
            ));
        }
        if v_c >= PI * m / 2.0 {
            return Err(Error::out_of_range(
                format!("geometry.rack.root_radius_factor ({who})"),
                rho_f / m,
                "small enough that the rack tooth's two tip roundings do not overlap",
            ));
        }
        if rho_form >= rho_end {
            return Err(Error::out_of_range(
                format!("geometry.tip_rounding_radius ({who})"),
                r_round,
                "small enough to leave an involute between the form point and the rounding",
            ));
        }
        Ok(Self { u_c, v_c, rho_form })
    }
}

/// One rack-generated gear: involute, trochoidal fillet, tip rounding (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ToothProfile {
    gear: GearGeometry,
    /// Angle of tooth 0's centre line in the local frame [rad].
    orientation: f64,
    /// Turn from tooth k to tooth k+1 in the local frame: +2π/z (pinion) or −2π/z (gear) [rad].
    tooth_step: f64,
    /// Polar angle of the working involute's origin in the tooth frame, η = s/(2r) + inv α [rad].
    involute_origin: f64,
    /// Roll lengths of the form point and the involute end [m].
    rho_form: f64,
    rho_end: f64,
    /// Angle γ of eq 7: cos γ = g/(R_tip − r) [rad].
    gamma: f64,
    /// Centre Q of the tip rounding, tooth frame [m].
    rounding_centre: [f64; 2],
    /// Angle the normal turns over the tip rounding, π/2 − γ [rad].
    rounding_angle: f64,
    /// Rack tip-rounding centre (u_C, v_C) in the rack frame at zero roll [m], and ρ_f.
    rack_centre: [f64; 2],
    rack_root_radius: f64,
    /// Fillet parameter θ at the form point: π/2 − α [rad].
    fillet_theta_max: f64,
    /// Polar angles (tooth frame) where the fillet meets the root circle and where the rounding
    /// meets the tip circle [rad].
    root_land_start: f64,
    tip_land_end: f64,
}

impl ToothProfile {
    /// Builds the profile of one gear. Errors ([`Error::FieldOutOfRange`]) when the tooth cannot be
    /// generated: undercut (fewer teeth than the limit for the profile shift), a tip rounding the
    /// tip cannot hold, a rack root radius too large for the tooth space, no involute left.
    pub fn new(gear: &GearGeometry) -> Result<Self> {
        check_gear(gear)?;
        let (r_ref, alpha) = (gear.pitch_radius, gear.pressure_angle);
        let (rho_f, m, who) = (gear.rack_root_radius, gear.module, gear.member.name());
        let involute_origin = gear.thickness_at_pitch / (2.0 * r_ref) + inv(alpha);
        let tip = TipRounding::new(gear, involute_origin)?;
        let rack = RackTip::new(gear, tip.rho_end)?;
        let orientation_pinion = -(gear.thickness_at_pitch / (2.0 * r_ref) + inv(alpha)
            - inv(gear.working_pressure_angle));
        let (orientation, tooth_step) = match gear.member {
            Member::Pinion => (orientation_pinion, gear.angular_pitch()),
            Member::Gear => (PI + orientation_pinion, -gear.angular_pitch()),
        };
        let mut profile = Self {
            gear: *gear,
            orientation,
            tooth_step,
            involute_origin,
            rho_form: rack.rho_form,
            rho_end: tip.rho_end,
            gamma: tip.gamma,
            rounding_centre: tip.rounding_centre,
            rounding_angle: FRAC_PI_2 - tip.gamma,
            rack_centre: [rack.u_c, rack.v_c],
            rack_root_radius: rho_f,
            fillet_theta_max: FRAC_PI_2 - alpha,
            root_land_start: 0.0,
            tip_land_end: tip.tip_land_end,
        };
        let root_point = profile.fillet_point(0.0);
        profile.root_land_start = root_point[1].atan2(root_point[0]);
        if profile.root_land_start >= PI / f64::from(gear.teeth) {
            return Err(Error::out_of_range(
                format!("geometry.rack.root_radius_factor ({who})"),
                rho_f / m,
                "small enough that the root fillets of neighbouring teeth do not cross",
            ));
        }
        Ok(profile)
    }

    /// The closed-form geometry this profile was built from.
    pub fn gear(&self) -> &GearGeometry {
        &self.gear
    }

    /// Angle of tooth k's centre line (tooth frame +x axis) in the local frame [rad].
    pub fn tooth_angle(&self, tooth: i32) -> f64 {
        self.orientation + f64::from(tooth) * self.tooth_step
    }

    /// Turn from tooth k to tooth k+1 in the local frame (+2π/z pinion, −2π/z gear) [rad].
    pub fn tooth_step(&self) -> f64 {
        self.tooth_step
    }

    /// Polar angle η of the working involute's origin on the base circle, tooth frame [rad].
    pub fn involute_origin_angle(&self) -> f64 {
        self.involute_origin
    }

    /// Angle γ of eq 7 (pressure angle of the tip-rounding centre) [rad].
    pub fn tip_rounding_centre_angle(&self) -> f64 {
        self.gamma
    }

    /// Centre of the tip rounding of the working flank, tooth frame [m].
    pub fn tip_rounding_centre(&self) -> [f64; 2] {
        self.rounding_centre
    }

    /// Angle the normal turns over the tip rounding, π/2 − γ [rad].
    pub fn tip_rounding_angle(&self) -> f64 {
        self.rounding_angle
    }

    /// Involute parameter range of the working flank: roll lengths ρ of the form point and of the
    /// start of the tip rounding [m].
    pub fn involute_roll_range(&self) -> (f64, f64) {
        (self.rho_form, self.rho_end)
    }

    /// Roll length at the tip circle of the sharp-cornered involute, √(R_tip² − g²) [m].
    pub fn sharp_tip_roll_length(&self) -> f64 {
        (self.gear.tip_radius.powi(2) - self.gear.base_radius.powi(2)).sqrt()
    }

    /// Landmarks of the working flank.
    pub fn flank_limits(&self) -> FlankLimits {
        let g = self.gear.base_radius;
        let s_end = self.rho_end * self.rho_end / (2.0 * g);
        FlankLimits {
            form: self.rho_form * self.rho_form / (2.0 * g),
            form_roll_length: self.rho_form,
            form_radius: g.hypot(self.rho_form),
            involute_end: s_end,
            involute_end_roll_length: self.rho_end,
            involute_end_radius: g.hypot(self.rho_end),
            tip_rounding_end: s_end + self.gear.tip_rounding_radius * self.rounding_angle,
            tip_rounding_end_radius: self.gear.tip_radius,
        }
    }

    /// Point of the working flank in the tooth frame at flank coordinate s. For s beyond the
    /// rounding's end the end point is returned; below the form point the involute continues
    /// mathematically down to the base circle (s = 0, clamped there) although the real surface
    /// there is the fillet.
    pub fn flank_point_tooth_frame(&self, s: f64) -> FlankPoint {
        let g = self.gear.base_radius;
        let r = self.gear.tip_rounding_radius;
        let s_end = self.rho_end * self.rho_end / (2.0 * g);
        if s <= s_end {
            let rho = (2.0 * g * s.max(0.0)).sqrt();
            let (position, normal) = self.involute_point(rho);
            FlankPoint {
                position,
                normal,
                curvature_radius: rho,
            }
        } else {
            let psi = ((s - s_end) / r).min(self.rounding_angle);
            let (position, normal) = self.rounding_point(psi);
            FlankPoint {
                position,
                normal,
                curvature_radius: r,
            }
        }
    }

    /// Point of tooth k's working flank at flank coordinate s, local frame (see
    /// [`Self::flank_point_tooth_frame`] for s outside the flank).
    pub fn flank_point(&self, tooth: i32, s: f64) -> FlankPoint {
        let p = self.flank_point_tooth_frame(s);
        let turn = self.tooth_angle(tooth);
        FlankPoint {
            position: rotate(p.position, turn),
            normal: rotate(p.normal, turn),
            curvature_radius: p.curvature_radius,
        }
    }

    /// Involute point and outward normal at roll length ρ, tooth frame.
    pub fn involute_point(&self, rho: f64) -> ([f64; 2], [f64; 2]) {
        let g = self.gear.base_radius;
        let phi = self.involute_origin - rho / g;
        let t = unit(phi);
        let n = unit(phi + FRAC_PI_2);
        ([g * t[0] + rho * n[0], g * t[1] + rho * n[1]], n)
    }

    /// Tip-rounding point and outward normal after the normal has turned ψ ∈ [0, π/2 − γ]
    /// clockwise from the involute's end, tooth frame.
    pub fn rounding_point(&self, psi: f64) -> ([f64; 2], [f64; 2]) {
        let g = self.gear.base_radius;
        let phi_end = self.involute_origin - self.rho_end / g;
        let n = unit(phi_end + FRAC_PI_2 - psi);
        let r = self.gear.tip_rounding_radius;
        let q = self.rounding_centre;
        ([q[0] + r * n[0], q[1] + r * n[1]], n)
    }

    /// Polar angle (tooth frame) of the outward normal at the start of the tip rounding [rad].
    pub fn rounding_start_normal_angle(&self) -> f64 {
        self.involute_origin - self.rho_end / self.gear.base_radius + FRAC_PI_2
    }

    /// Root-fillet point, tooth frame, for the rack-rounding parameter θ ∈ [0, π/2 − α]:
    /// θ = 0 on the root circle, θ = π/2 − α at the form point. The rack's rounding point
    /// K = C + ρ_f (−cos θ, −sin θ) cuts the gear at the roll φ where the line from K through C
    /// passes the rolling point: v_C + r φ = u_C tan θ.
    pub fn fillet_point(&self, theta: f64) -> [f64; 2] {
        let r_ref = self.gear.pitch_radius;
        let [u_c, v_c] = self.rack_centre;
        let phi = (u_c * theta.tan() - v_c) / r_ref;
        let k = [
            u_c - self.rack_root_radius * theta.cos(),
            v_c - self.rack_root_radius * theta.sin(),
        ];
        rotate([r_ref + k[0], k[1] + r_ref * phi], -phi)
    }

    /// Parameter of the fillet at the form point, π/2 − α [rad].
    pub fn fillet_parameter_range(&self) -> f64 {
        self.fillet_theta_max
    }

    /// Half of one tooth in the tooth frame, counter-clockwise from the tooth's centre on the tip
    /// circle (polar angle 0) to the middle of the next tooth space (polar angle π/z), excluding
    /// that last point.
    fn upper_half(&self, max_segment: f64) -> Vec<[f64; 2]> {
        let max_segment = if max_segment.is_finite() && max_segment > 0.0 {
            max_segment
        } else {
            self.gear.module / 10.0
        };
        let r_tip = self.gear.tip_radius;
        let r_root = self.gear.root_radius;
        let g = self.gear.base_radius;
        let half_space = PI / f64::from(self.gear.teeth);
        let s_form = self.rho_form * self.rho_form / (2.0 * g);
        let s_end = self.rho_end * self.rho_end / (2.0 * g);
        let mut pts: Vec<[f64; 2]> = Vec::new();
        let tip_end = self.tip_land_end;
        let rounding = self.rounding_angle;
        let theta_max = self.fillet_theta_max;
        let root_start = self.root_land_start;
        // Each piece: a parametric curve on t ∈ [0, 1] and the angle its tangent turns. Each
        // piece's first point is the previous one's last and is emitted once.
        let pieces: [Piece<'_>; 5] = [
            (
                &|t| [r_tip * (t * tip_end).cos(), r_tip * (t * tip_end).sin()],
                tip_end,
            ),
            (&|t| self.rounding_point(rounding * (1.0 - t)).0, rounding),
            (
                &|t| {
                    self.involute_point((2.0 * g * (s_end + t * (s_form - s_end))).sqrt())
                        .0
                },
                (self.rho_end - self.rho_form) / g,
            ),
            (&|t| self.fillet_point(theta_max * (1.0 - t)), FRAC_PI_2),
            (
                &|t| {
                    let a = root_start + t * (half_space - root_start);
                    [r_root * a.cos(), r_root * a.sin()]
                },
                half_space - root_start,
            ),
        ];
        for (i, (curve, turn)) in pieces.iter().enumerate() {
            let (a, b) = (curve(0.0), curve(1.0));
            if (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-12 * self.gear.module {
                // A degenerate piece (e.g. no root land left): its end is the next one's start.
                continue;
            }
            let n = segments(curve, *turn, max_segment, if i == 1 { 6 } else { 2 });
            let first = if pts.is_empty() { 0 } else { 1 };
            for j in first..=n {
                if i == pieces.len() - 1 && j == n {
                    break;
                }
                pts.push(curve(j as f64 / n as f64));
            }
        }
        pts
    }

    /// Tooth k's boundary from the middle of the space on one side to the middle of the space on
    /// the other, counter-clockwise, local frame; both space-middle points included.
    pub fn tooth_boundary(&self, tooth: i32, max_segment: f64) -> Vec<[f64; 2]> {
        let turn = self.tooth_angle(tooth);
        let upper = self.upper_half(max_segment);
        let half_space = PI / f64::from(self.gear.teeth);
        let r_root = self.gear.root_radius;
        let mut out = Vec::with_capacity(2 * upper.len() + 2);
        out.push(rotate(
            [r_root * half_space.cos(), -r_root * half_space.sin()],
            turn,
        ));
        // Lower half: mirror of the upper half, traversed from the space up to the tip centre.
        for p in upper.iter().skip(1).rev() {
            out.push(rotate([p[0], -p[1]], turn));
        }
        for p in &upper {
            out.push(rotate(*p, turn));
        }
        out.push(rotate(
            [r_root * half_space.cos(), r_root * half_space.sin()],
            turn,
        ));
        out
    }

    /// Closed outline of the whole gear (all z teeth), local frame, counter-clockwise, no repeated
    /// last point; segments at most `max_segment` [m], finer on curves (each piece gets a point at
    /// least every 5° of tangent turn, the tip rounding at least 6 segments).
    pub fn gear_outline(&self, max_segment: f64) -> Vec<[f64; 2]> {
        let tooth = self.tooth_boundary(0, max_segment);
        let n_per = tooth.len() - 1;
        let z = self.gear.teeth;
        let pitch = self.gear.angular_pitch();
        let mut out = Vec::with_capacity(n_per * z as usize);
        for j in 0..z {
            let turn = f64::from(j) * pitch;
            out.extend(tooth[..n_per].iter().map(|p| rotate(*p, turn)));
        }
        out
    }
}

/// A parametric piece of the outline on t ∈ [0, 1] and the angle its tangent turns [rad].
type Piece<'a> = (&'a dyn Fn(f64) -> [f64; 2], f64);

/// Number of equal parameter steps so that no chord exceeds `max_segment` and the tangent turns
/// at most 5° per step.
fn segments(curve: &dyn Fn(f64) -> [f64; 2], turn: f64, max_segment: f64, min: usize) -> usize {
    const PROBE: usize = 64;
    let mut longest = 0.0_f64;
    let mut prev = curve(0.0);
    for i in 1..=PROBE {
        let p = curve(i as f64 / PROBE as f64);
        longest = longest.max((p[0] - prev[0]).hypot(p[1] - prev[1]));
        prev = p;
    }
    // 10 % above the probed peak speed keeps every chord under max_segment.
    let by_length = (1.1 * longest * PROBE as f64 / max_segment).ceil();
    let by_turn = (turn.abs() / 5f64.to_radians()).ceil();
    let n = by_length.max(by_turn).max(min as f64);
    if n.is_finite() {
        (n as usize).min(1_000_000)
    } else {
        min
    }
}
