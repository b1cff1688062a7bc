//! Frames: bearing deflections ↔ world vectors, gear poses, the theoretical line of action, and
//! the static scene of the pair.
//!
//! Bearing frames (paper Fig. 4, eqs 1, 26–29): pinion x_b = +y_world, y_b = −x_world; gear
//! x_b = −y_world, y_b = +x_world. Each y_b points away from the other gear, so that eq 1 reads
//! a = √((δ_p,x + δ_g,x)² + (a_0 + δ_p,y + δ_g,y)²).

use super::kinematics::MeshKinematics;
use super::BearingDeflection;
use crate::geometry::GearPair;
use crate::geometry::Member;
use crate::scene::{ContactFrame, GearCircles, Pose, SceneStatic};

/// A deflection given in `member`'s bearing frame as a world vector [m].
pub fn bearing_to_world(member: Member, x_b: f64, y_b: f64) -> [f64; 2] {
    match member {
        Member::Pinion => [-y_b, x_b],
        Member::Gear => [y_b, -x_b],
    }
}

/// A world vector in `member`'s bearing frame, (x_b, y_b) [m].
pub fn world_to_bearing(member: Member, v: [f64; 2]) -> (f64, f64) {
    match member {
        Member::Pinion => (v[1], -v[0]),
        Member::Gear => (-v[1], v[0]),
    }
}

/// World displacement of the pinion centre [m].
pub fn pinion_deflection_world(deflection: &BearingDeflection) -> [f64; 2] {
    bearing_to_world(Member::Pinion, deflection.pinion_x, deflection.pinion_y)
}

/// World displacement of the gear centre [m].
pub fn gear_deflection_world(deflection: &BearingDeflection) -> [f64; 2] {
    bearing_to_world(Member::Gear, deflection.gear_x, deflection.gear_y)
}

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

/// End points of the theoretical (rigid, straight) line of action, world frame: the base-circle
/// tangent points T_p = g_p (cos α_0, −sin α_0) and T_g = (a_0, 0) − g_g (cos α_0, −sin α_0).
pub fn line_of_action(pair: &GearPair) -> [[f64; 2]; 2] {
    let (s, c) = pair.working_pressure_angle.sin_cos();
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    [
        [g_p * c, -g_p * s],
        [pair.center_distance - g_g * c, g_g * s],
    ]
}

/// Signed distance of a world point from the theoretical straight line of action [m], positive on
/// the side of (cos α_0, −sin α_0) (the direction from the pinion centre to T_p, i.e. below/right
/// of the line).
pub fn distance_from_line_of_action(pair: &GearPair, point: [f64; 2]) -> f64 {
    let [tp, _] = line_of_action(pair);
    let (s, c) = pair.working_pressure_angle.sin_cos();
    (point[0] - tp[0]) * c - (point[1] - tp[1]) * s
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
pub fn contact_frame(pair: &GearPair, contact: &super::Contact, force: f64) -> ContactFrame {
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
/// [`super::BackFlankMirror::to_world`]): flagged, and its distance measured from the back line
/// of action, the working one mirrored in the line of centres (y → −y).
pub fn back_flank_contact_frame(
    pair: &GearPair,
    contact: &super::Contact,
    force: f64,
) -> ContactFrame {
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
