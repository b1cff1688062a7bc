//! Closed-form geometry of one rack-generated spur gear and of the pair.
//!
//! Conventions (used throughout the crate):
//! - The pinion drives: its working (loaded) flank and the gear's working flank meet on the
//!   line of action through the pitch point.
//! - Γ_p = Γ_g = 0 is the unloaded contact at the pitch point of tooth 0 of each gear (paper §2).
//! - Tooth k of a gear is tooth 0 turned by k·2π/z (k may be negative).

use super::involute::{inv, inv_inverse};
use super::modification::FlankModification;
use crate::params::{PairGeometryParams, Params};

/// Which member of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Member {
    Pinion,
    Gear,
}

impl Member {
    pub fn other(self) -> Self {
        match self {
            Member::Pinion => Member::Gear,
            Member::Gear => Member::Pinion,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Member::Pinion => "pinion",
            Member::Gear => "gear",
        }
    }
}

/// Closed-form geometry of one rack-generated gear (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearGeometry {
    /// Number of teeth z.
    pub teeth: u32,
    /// Module m [m].
    pub module: f64,
    /// Rack (reference) pressure angle α [rad].
    pub pressure_angle: f64,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Reference (generating pitch) radius r = m z / 2 [m].
    pub pitch_radius: f64,
    /// Base radius g = r cos α [m] (paper: g_p, g_g).
    pub base_radius: f64,
    /// Tip radius R_tip = r + m (h_a* + x) [m].
    pub tip_radius: f64,
    /// Root radius r_f = r − m (h_f* − x) − e, where e is the extra tool infeed that thins the tooth
    /// for backlash [m].
    pub root_radius: f64,
    /// Tip corner rounding radius r [m] (paper eq 7).
    pub tip_rounding_radius: f64,
    /// Basic-rack root (tip-corner) radius ρ_f = ρ_f* m [m].
    pub rack_root_radius: f64,
    /// Rack addendum h_a* m and dedendum h_f* m [m].
    pub rack_addendum: f64,
    pub rack_dedendum: f64,
    /// Reduction of the normal tooth thickness for backlash (this gear's share of j_n) [m].
    pub thinning_normal: f64,
    /// Circular tooth thickness at the reference circle, after thinning [m]:
    /// s = m (π/2 + 2 x tan α) − thinning_normal / cos α.
    pub thickness_at_pitch: f64,
    /// Base pitch p_b = 2π g / z [m].
    pub base_pitch: f64,
    /// Working pressure angle α_0 of the pair this gear runs in [rad]. It fixes the orientation of
    /// the gear's local frame (tooth 0's working flank passes through the pitch point at Γ = 0).
    /// [`GearGeometry::new`] sets the rack angle (right for x_p + x_g = 0); [`GearPair::new`] sets α_0.
    pub working_pressure_angle: f64,
    /// Which member of the pair this gear is: the pinion's tooth 0 lies just below its local +x
    /// axis, the gear's just above its local −x axis. [`GearGeometry::new`] sets `Pinion`;
    /// [`GearPair::new`] sets `Gear` for the gear.
    pub member: Member,
}

impl GearGeometry {
    /// Geometry of one gear from the shared pair parameters, its tooth count and profile shift,
    /// taking `thinning_normal` of the backlash.
    pub fn new(
        pair: &PairGeometryParams,
        teeth: u32,
        profile_shift: f64,
        thinning_normal: f64,
    ) -> Self {
        let m = pair.module;
        let alpha = pair.pressure_angle;
        let pitch_radius = m * f64::from(teeth) / 2.0;
        let base_radius = pitch_radius * alpha.cos();
        // The tooth is thinned by advancing the tool by e: each flank moves e·sin α along its normal.
        let infeed = thinning_normal / (2.0 * alpha.sin());
        Self {
            teeth,
            module: m,
            pressure_angle: alpha,
            profile_shift,
            pitch_radius,
            base_radius,
            tip_radius: pitch_radius + m * (pair.rack.addendum_factor + profile_shift),
            root_radius: pitch_radius - m * (pair.rack.dedendum_factor - profile_shift) - infeed,
            tip_rounding_radius: pair.tip_rounding_radius,
            rack_root_radius: pair.rack.root_radius_factor * m,
            rack_addendum: pair.rack.addendum_factor * m,
            rack_dedendum: pair.rack.dedendum_factor * m,
            thinning_normal,
            thickness_at_pitch: m
                * (std::f64::consts::FRAC_PI_2 + 2.0 * profile_shift * alpha.tan())
                - thinning_normal / alpha.cos(),
            base_pitch: 2.0 * std::f64::consts::PI * base_radius / f64::from(teeth),
            working_pressure_angle: alpha,
            member: Member::Pinion,
        }
    }

    /// Angular pitch 2π/z [rad].
    pub fn angular_pitch(&self) -> f64 {
        2.0 * std::f64::consts::PI / f64::from(self.teeth)
    }

    /// Half the tooth's angular thickness at radius `radius` on the involute:
    /// ψ(R) = s/(2r) + inv α − inv α_R with cos α_R = g/R.
    pub fn half_tooth_angle_at(&self, radius: f64) -> f64 {
        let alpha_r = (self.base_radius / radius).clamp(-1.0, 1.0).acos();
        self.thickness_at_pitch / (2.0 * self.pitch_radius) + inv(self.pressure_angle)
            - inv(alpha_r)
    }

    /// Working pitch radius r_w = g / cos α_0 [m].
    pub fn working_pitch_radius(&self) -> f64 {
        self.base_radius / self.working_pressure_angle.cos()
    }

    /// Pressure angle γ at which the centre of the tip rounding lies: cos γ = g/(R_tip − r) (eq 7).
    pub fn tip_rounding_centre_angle(&self) -> f64 {
        (self.base_radius / (self.tip_radius - self.tip_rounding_radius)).acos()
    }
}

/// The meshing pair, assembled without backlash change of centre distance: the backlash comes
/// from tooth thinning, so the centre distance is the zero-backlash one for the profile shifts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearPair {
    pub pinion: GearGeometry,
    pub gear: GearGeometry,
    /// Unloaded centre distance a_0 [m].
    pub center_distance: f64,
    /// Working pressure angle α_0 [rad]: inv α_0 = inv α + 2 tan α (x_p + x_g)/(z_p + z_g).
    pub working_pressure_angle: f64,
    /// Face width L [m].
    pub face_width: f64,
    /// Each gear's profile modifications and deviations (none for the paper's set); the contact
    /// search meets the modified flanks ([`crate::contact::MeshKinematics`]).
    pub pinion_modification: FlankModification,
    pub gear_modification: FlankModification,
}

impl GearPair {
    /// Builds the pair from the parameters. The normal backlash is split equally between the gears.
    pub fn new(params: &Params) -> Self {
        let geo = &params.geometry;
        let half_backlash = geo.normal_backlash / 2.0;
        let pinion = GearGeometry::new(
            geo,
            params.pinion.teeth,
            params.pinion.profile_shift,
            half_backlash,
        );
        let gear = GearGeometry::new(
            geo,
            params.gear.teeth,
            params.gear.profile_shift,
            half_backlash,
        );
        let alpha = geo.pressure_angle;
        let zsum = f64::from(params.pinion.teeth + params.gear.teeth);
        let xsum = params.pinion.profile_shift + params.gear.profile_shift;
        let working_pressure_angle = inv_inverse(inv(alpha) + 2.0 * alpha.tan() * xsum / zsum);
        let center_distance =
            (pinion.base_radius + gear.base_radius) / working_pressure_angle.cos();
        let mut pinion = pinion;
        let mut gear = gear;
        pinion.working_pressure_angle = working_pressure_angle;
        pinion.member = Member::Pinion;
        gear.working_pressure_angle = working_pressure_angle;
        gear.member = Member::Gear;
        Self {
            pinion,
            gear,
            center_distance,
            working_pressure_angle,
            face_width: geo.face_width,
            pinion_modification: params.pinion.modification,
            gear_modification: params.gear.modification,
        }
    }

    pub fn member(&self, which: Member) -> &GearGeometry {
        match which {
            Member::Pinion => &self.pinion,
            Member::Gear => &self.gear,
        }
    }

    /// Base pitch p_b [m] (equal for both gears).
    pub fn base_pitch(&self) -> f64 {
        self.pinion.base_pitch
    }

    /// Length of the theoretical path of contact between the tip circles (sharp tips) [m]:
    /// √(R_tip,p² − g_p²) + √(R_tip,g² − g_g²) − a_0 sin α_0.
    pub fn path_of_contact_length(&self) -> f64 {
        let p = &self.pinion;
        let g = &self.gear;
        (p.tip_radius.powi(2) - p.base_radius.powi(2)).sqrt()
            + (g.tip_radius.powi(2) - g.base_radius.powi(2)).sqrt()
            - self.center_distance * self.working_pressure_angle.sin()
    }

    /// Theoretical contact ratio ε = path of contact / base pitch (paper Table 1: 1.56).
    pub fn contact_ratio(&self) -> f64 {
        self.path_of_contact_length() / self.base_pitch()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_set_radii_match_closed_forms() {
        let pair = GearPair::new(&Params::default());
        let p = pair.pinion;
        assert!((p.pitch_radius - 0.050).abs() < 1e-15);
        assert!((p.base_radius - 0.050 * 20f64.to_radians().cos()).abs() < 1e-15);
        assert!((p.tip_radius - 0.055).abs() < 1e-15);
        assert!((pair.center_distance - 0.100).abs() < 1e-14);
        assert!((pair.working_pressure_angle - 20f64.to_radians()).abs() < 1e-14);
    }

    #[test]
    fn paper_set_contact_ratio_is_1_557() {
        // Table 1 gives ε = 1.56. By hand: (2·√(55² − 46.985²) − 100·sin 20°) / (π·5·cos 20°)
        // = (57.1777 − 34.2020) / 14.7607 = 1.55684.
        let eps = GearPair::new(&Params::default()).contact_ratio();
        assert!((eps - 1.55684).abs() < 2e-5, "ε = {eps}");
        assert!((eps - 1.56).abs() < 0.005, "rounds to Table 1's 1.56");
    }

    #[test]
    fn profile_shift_moves_the_centre_distance_by_the_textbook_amount() {
        // z = 20 + 40, x = 0.3 + 0.2 at 20°: inv α_w = 0.0149044 + 2·tan20·0.5/60 = 0.0209709,
        // α_w = 22.1155°… a = 150 mm · cos20/cos α_w.
        let mut params = Params::default();
        params.gear.teeth = 40;
        params.pinion.profile_shift = 0.3;
        params.gear.profile_shift = 0.2;
        let pair = GearPair::new(&params);
        let expected_inv = inv(20f64.to_radians()) + 2.0 * 20f64.to_radians().tan() * 0.5 / 60.0;
        assert!((inv(pair.working_pressure_angle) - expected_inv).abs() < 1e-15);
        let a = 0.150 * 20f64.to_radians().cos() / pair.working_pressure_angle.cos();
        assert!((pair.center_distance - a).abs() < 1e-14);
        assert!(pair.center_distance > 0.150);
    }
}
