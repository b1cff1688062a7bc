//! The scene built from the contact kinematics: the static scene of the pair (outlines,
//! circles, the line and path of contact), the gears' poses, and a contact as drawn.

use super::{ContactFrame, GearCircles, Pose, SceneStatic};
use crate::contact::{
    distance_from_line_of_action, gear_deflection_world, line_of_action, pinion_deflection_world,
    BearingDeflection, Contact, MeshKinematics,
};
use crate::geometry::GearPair;

/// Pose of the pinion: centre (0, 0) + deflection, angle +Γ_p.
pub fn pinion_pose(
    _kin: &MeshKinematics,
    gamma_pinion: f64,
    deflection: &BearingDeflection,
) -> Pose {
    Pose {
        centre: pinion_deflection_world(deflection),
        angle: gamma_pinion,
    }
}

/// Pose of the gear: centre (a_0, 0) + deflection, angle −Γ_g (Γ_g > 0 turns it clockwise).
pub fn gear_pose(kin: &MeshKinematics, gamma_gear: f64, deflection: &BearingDeflection) -> Pose {
    let d = gear_deflection_world(deflection);
    Pose {
        centre: [kin.pair().center_distance + d[0], d[1]],
        angle: -gamma_gear,
    }
}

/// The static scene of the pair: outlines in the local frames at `max_segment` [m], circles,
/// centres, the line of action and the path of contact between the tip circles (sharp tips).
pub fn scene_static(kin: &MeshKinematics, max_segment: f64) -> SceneStatic {
    let pair = kin.pair();
    let circles = |g: &crate::geometry::GearGeometry| GearCircles {
        base_radius: g.base_radius,
        pitch_radius: g.working_pitch_radius(),
        tip_radius: g.tip_radius,
        root_radius: g.root_radius,
    };
    let loa = line_of_action(kin.pair());
    let (s, c) = pair.working_pressure_angle.sin_cos();
    let n = [s, c];
    let rho_p = kin.pinion_profile().sharp_tip_roll_length();
    let rho_g = kin.gear_profile().sharp_tip_roll_length();
    let length = (loa[1][0] - loa[0][0]).hypot(loa[1][1] - loa[0][1]);
    SceneStatic {
        pinion_outline: kin.pinion_profile().gear_outline(max_segment),
        gear_outline: kin.gear_profile().gear_outline(max_segment),
        pinion_circles: circles(&pair.pinion),
        gear_circles: circles(&pair.gear),
        pinion_centre: [0.0, 0.0],
        gear_centre: [pair.center_distance, 0.0],
        line_of_action: loa,
        path_of_contact: [
            [
                loa[0][0] + (length - rho_g) * n[0],
                loa[0][1] + (length - rho_g) * n[1],
            ],
            [loa[0][0] + rho_p * n[0], loa[0][1] + rho_p * n[1]],
        ],
        pinion_teeth: pair.pinion.teeth,
        gear_teeth: pair.gear.teeth,
    }
}

/// A contact as drawn: midpoint of the two surface points, the normal, the force, the distance of
/// that point from the theoretical line of action.
pub fn contact_frame(pair: &GearPair, contact: &Contact, force: f64) -> ContactFrame {
    let point = [
        0.5 * (contact.point_pinion[0] + contact.point_gear[0]),
        0.5 * (contact.point_pinion[1] + contact.point_gear[1]),
    ];
    ContactFrame {
        pinion_tooth: contact.pinion_tooth,
        gear_tooth: contact.gear_tooth,
        kind: contact.kind,
        point,
        normal: contact.normal,
        force,
        overlap: contact.overlap,
        distance_from_line_of_action: distance_from_line_of_action(pair, point),
        back_flank: false,
    }
}

/// [`contact_frame`] for a back-flank contact (one mapped back by
/// [`crate::contact::BackFlankMirror::to_world`]): flagged, and its distance measured from the back line
/// of action, the working one mirrored in the line of centres (y → −y).
pub fn back_flank_contact_frame(pair: &GearPair, contact: &Contact, force: f64) -> ContactFrame {
    let frame = contact_frame(pair, contact, force);
    ContactFrame {
        distance_from_line_of_action: distance_from_line_of_action(
            pair,
            [frame.point[0], -frame.point[1]],
        ),
        back_flank: true,
        ..frame
    }
}
