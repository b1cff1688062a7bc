//! Frames: bearing deflections ↔ world vectors and the theoretical line of action.
//!
//! Bearing frames (paper Fig. 4, eqs 1, 26–29): pinion x_b = +y_world, y_b = −x_world; gear
//! x_b = −y_world, y_b = +x_world. Each y_b points away from the other gear, so that eq 1 reads
//! a = √((δ_p,x + δ_g,x)² + (a_0 + δ_p,y + δ_g,y)²).

use super::BearingDeflection;
use crate::geometry::GearPair;
use crate::geometry::Member;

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
