//! What the recording and the renderer draw: the solver's state as geometry in the world frame.
//!
//! This is the one interface between the solver (geometry → … → analysis) and the two consumers
//! ([`crate::record`] for Rerun, `render`/`app` for the explorer). Both draw from these structs and
//! nothing else, so the explorer and a recording always show the same thing.
//!
//! World frame: x to the right, y up, metres. The pinion's undeflected centre is at the origin and
//! the gear's at (a_0, 0). A gear's outline is given in its own local frame; a [`Pose`] maps it
//! into the world: `world = centre + R(angle) · local`.

mod build;
pub mod frames;

pub use build::{back_flank_contact_frame, contact_frame, gear_pose, pinion_pose, scene_static};
pub use frames::{frames_from_history, frames_from_static};

use crate::contact::ContactKind;
use crate::dynamics::BearingForces;
use serde::{Deserialize, Serialize};

/// A rigid placement of a gear in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Centre of the gear [m] (nominal centre plus bearing deflection).
    pub centre: [f64; 2],
    /// Rotation of the local frame relative to the world [rad], counter-clockwise positive.
    pub angle: f64,
}

impl Pose {
    /// Maps a point of the gear's local frame into the world.
    pub fn apply(&self, local: [f64; 2]) -> [f64; 2] {
        let r = crate::geometry::rotate(local, self.angle);
        [self.centre[0] + r[0], self.centre[1] + r[1]]
    }
}

/// What never changes during a run: outlines, circles, the line of action.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneStatic {
    /// Closed outline of the whole pinion (all teeth) in its local frame [m]; last point ≠ first.
    pub pinion_outline: Vec<[f64; 2]>,
    /// Closed outline of the whole gear in its local frame [m].
    pub gear_outline: Vec<[f64; 2]>,
    pub pinion_circles: GearCircles,
    pub gear_circles: GearCircles,
    /// Undeflected centres in the world frame [m].
    pub pinion_centre: [f64; 2],
    pub gear_centre: [f64; 2],
    /// The theoretical (rigid, straight) line of action between the two base-circle tangent points,
    /// world frame [m].
    pub line_of_action: [[f64; 2]; 2],
    /// The active part of it, between the tip circles (sharp tips) [m].
    pub path_of_contact: [[f64; 2]; 2],
    /// Teeth z_p, z_g.
    pub pinion_teeth: u32,
    pub gear_teeth: u32,
}

/// Reference circles of one gear [m].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GearCircles {
    pub base_radius: f64,
    pub pitch_radius: f64,
    pub tip_radius: f64,
    pub root_radius: f64,
}

/// One tooth contact at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactFrame {
    /// Tooth indices (tooth 0 of each meets the other's tooth 0 at the pitch point at Γ = 0).
    pub pinion_tooth: i32,
    pub gear_tooth: i32,
    pub kind: ContactKind,
    /// Contact point in the world frame [m] (midway between the two surfaces' points).
    pub point: [f64; 2],
    /// Unit contact normal in the world frame, the direction of the force on the gear.
    pub normal: [f64; 2],
    /// Normal tooth force F_i [N] (0 for a contact that is geometric only).
    pub force: f64,
    /// Overlap δ_i [m].
    pub overlap: f64,
    /// Signed distance from the theoretical straight line of action [m] (for a back-flank
    /// contact: from the back line of action, the working one mirrored in the line of centres).
    pub distance_from_line_of_action: f64,
    /// A contact of the back flanks (the backlash closed: rattle).
    #[serde(default)]
    pub back_flank: bool,
}

/// The state at one instant, ready to draw.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SceneFrame {
    /// Simulated time [s] (0 for static positions).
    pub time: f64,
    /// Pinion rotation from the pitch-point position, Γ_p [rad].
    pub pinion_angle: f64,
    /// Deflected poses (centres include the *true* bearing deflection, unexaggerated).
    pub pinion_pose: Pose,
    pub gear_pose: Pose,
    /// Bearing deflections in world coordinates [m] (pose centre minus nominal centre), kept
    /// separately so that a consumer can exaggerate them.
    pub pinion_deflection: [f64; 2],
    pub gear_deflection: [f64; 2],
    pub contacts: Vec<ContactFrame>,
    /// Bearing forces [N] in the normal (along the unloaded line of action) and frictional
    /// (perpendicular) directions.
    pub bearing_forces: BearingForces,
    /// Transmission error g_p Γ_p − g_g Γ_g [m].
    pub transmission_error: f64,
    /// Mesh stiffness (total load over overlap) [N/m]; 0 when unloaded.
    pub mesh_stiffness: f64,
}

/// The marker colour of a contact event's kind (sRGB, straight alpha), the same in the explorer
/// (event list, plot marks, scene markers) and the recording (`world/events/{kind}`).
pub fn event_colour(kind: crate::analysis::events::EventKind) -> [u8; 4] {
    use crate::analysis::events::EventKind;
    match kind {
        EventKind::Entry => [40, 200, 80, 255],
        EventKind::Exit => [230, 60, 60, 255],
        EventKind::Separation => [250, 170, 30, 255],
        EventKind::Reimpact => [200, 40, 200, 255],
        EventKind::BackFlankEntry | EventKind::BackFlankExit => [120, 120, 255, 255],
        EventKind::PairsInContactChanged => [200, 200, 200, 255],
    }
}
