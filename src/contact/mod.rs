//! Contact kinematics from the deformed positions (paper §2, eqs 1–17).
//!
//! Given the rotations Γ_p, Γ_g and the bearing deflections, finds every tooth pair in contact
//! (or within a margin of it): the overlap δ, the normal slope α, the lever arms and the contact
//! points. Contact may leave the straight line of action at entry and exit, where a rounded tip
//! corner meets the other gear's involute flank.

//!
//! - [`kinematics`]: [`MeshKinematics`], [`find_contacts`], [`back_flank_clearance`] and the
//!   mirrored view of the back flanks ([`BackFlankMirror`]).
//! - [`frames`]: bearing frames ↔ world, poses, the line of action, the static scene.
//!
//! # Frames and signs (fixed for the whole crate)
//! - World: x right, y up [m]; pinion centre at (0, 0), gear centre at (a_0, 0) (undeflected).
//!   The pinion drives counter-clockwise, the gear turns clockwise; the pitch point is
//!   P = (g_p / cos α_0, 0). The force on the gear acts along n = (sin(α+τ), cos(α+τ)), at rest
//!   (sin α_0, cos α_0); the line of action runs from T_p = g_p (cos α_0, −sin α_0) up to
//!   T_g = (a_0, 0) − g_g (cos α_0, −sin α_0). Contact starts near T_p (pinion root, gear tip).
//! - Poses: pinion `{centre: deflection, angle: +Γ_p}`, gear `{centre: (a_0, 0) + deflection,
//!   angle: −Γ_g}`. Rigid motion: Γ_g = Γ_p z_p / z_g. Γ is never wrapped by the caller.
//! - Bearing frames: pinion x_b = +y, y_b = −x; gear x_b = −y, y_b = +x (each y_b away from the
//!   other gear), so a = √((δ_p,x+δ_g,x)² + (a_0+δ_p,y+δ_g,y)²) (eq 1) and sin τ =
//!   (δ_p,x+δ_g,x)/a (eq 2): τ > 0 turns the line of centres clockwise.
//! - Normal angle α: n = (sin(α+τ), cos(α+τ)); the paper's bearing forces (eqs 26–29) then are
//!   (−F cos(α+τ), F sin(α+τ)) in both bearing frames.
//! - Flank coordinate: see [`crate::geometry::profile`].

pub mod flank_view;
pub mod frames;
pub mod kinematics;
mod rounding;

pub use crate::geometry::ActivePath;
pub use frames::{
    bearing_to_world, distance_from_line_of_action, gear_deflection_world, line_of_action,
    pinion_deflection_world, world_to_bearing,
};
pub use kinematics::{
    back_flank_clearance, back_flank_clearance_bound, find_contacts, BackFlankMirror,
    MeshKinematics,
};

use serde::{Deserialize, Serialize};

/// Which surfaces touch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// Involute flank on involute flank (eqs 1–6).
    InvoluteInvolute,
    /// The pinion's rounded tip corner on the gear's involute flank (eqs 7–17).
    PinionTipOnGearFlank,
    /// The gear's rounded tip corner on the pinion's involute flank (eqs 7–17 with p ↔ g, Γ → −Γ).
    GearTipOnPinionFlank,
}

impl ContactKind {
    pub fn name(self) -> &'static str {
        match self {
            ContactKind::InvoluteInvolute => "involute_involute",
            ContactKind::PinionTipOnGearFlank => "pinion_tip_on_gear_flank",
            ContactKind::GearTipOnPinionFlank => "gear_tip_on_pinion_flank",
        }
    }
}

/// Bearing deflections δ_p,x, δ_p,y, δ_g,x, δ_g,y [m], each in its gear's bearing frame (paper Fig. 4):
/// y along the line of centres pointing away from the other gear, so that eq 1 reads
/// a = √((δ_p,x + δ_g,x)² + (a_0 + δ_p,y + δ_g,y)²).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BearingDeflection {
    pub pinion_x: f64,
    pub pinion_y: f64,
    pub gear_x: f64,
    pub gear_y: f64,
}

/// One tooth pair in contact, or within the search margin of it, at one configuration.
///
/// Angles in radians, lengths in metres. Symbols follow the paper (Figs 1, 2, 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Tooth index on each gear (tooth 0 of each meets at the pitch point at Γ_p = Γ_g = 0;
    /// tooth k is tooth 0 turned by k·2π/z in the direction of rotation).
    pub pinion_tooth: i32,
    pub gear_tooth: i32,
    pub kind: ContactKind,
    /// Overlap δ of the undeformed surfaces (eqs 6, 15); > 0 means interpenetration.
    pub overlap: f64,
    /// Slope α of the contact normal (eqs 5, 12).
    pub normal_angle: f64,
    /// Rotation τ of the line of centres (eq 2).
    pub tau: f64,
    /// Centre distance a (eq 1).
    pub center_distance: f64,
    /// Lever arms of the normal force h_p,n, h_g,n (eqs 13–14; g_p, g_g for involute contact).
    pub lever_arm_normal_pinion: f64,
    pub lever_arm_normal_gear: f64,
    /// Lever arms of the friction force h_p,f, h_g,f (eqs 3–4, 16–17).
    pub lever_arm_friction_pinion: f64,
    pub lever_arm_friction_gear: f64,
    /// Contact point on each gear's (undeformed) surface, world frame (see [`crate::scene`]).
    pub point_pinion: [f64; 2],
    pub point_gear: [f64; 2],
    /// Unit normal in the world frame, pointing from the pinion into the gear (the direction of
    /// the force on the gear).
    pub normal: [f64; 2],
    /// Where on each working flank the contact lies: the flank coordinate s of
    /// [`crate::geometry`] (arc length from the involute's origin on the base circle, continued
    /// over the tip rounding). The compliance tables are indexed by it.
    pub flank_pinion: f64,
    pub flank_gear: f64,
    /// Radii of curvature of the two surfaces at the contact (involute: the roll length;
    /// tip rounding: r).
    pub curvature_radius_pinion: f64,
    pub curvature_radius_gear: f64,
}
