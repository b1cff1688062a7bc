//! The rigid active path of contact on the line of action, and where each flank's active
//! profile starts: geometry alone (the tooth profiles of both gears, undeflected), so that the
//! parameter limits and the contact search read the same numbers.

use super::{GearPair, Member, ToothProfile};

/// Rigid start and end of the active profile, as pinion roll lengths on the line of action [m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ActivePath {
    /// With the tip roundings: from the gear's involute end to the pinion's.
    pub start_pinion_roll_length: f64,
    pub end_pinion_roll_length: f64,
    /// With sharp tips (tip circles), for comparison: length ε·p_b.
    pub start_pinion_roll_length_sharp: f64,
    pub end_pinion_roll_length_sharp: f64,
}

impl ActivePath {
    pub fn length(&self) -> f64 {
        self.end_pinion_roll_length - self.start_pinion_roll_length
    }
    pub fn length_sharp(&self) -> f64 {
        self.end_pinion_roll_length_sharp - self.start_pinion_roll_length_sharp
    }
}

/// Rigid active path on the line of action (undeflected), with and without the tip roundings,
/// in the pinion's roll length: from the gear's involute end (at least the pinion's form point)
/// to the pinion's involute end.
pub fn active_path(pair: &GearPair, pinion: &ToothProfile, gear: &ToothProfile) -> ActivePath {
    let l0 = pair.center_distance * pair.working_pressure_angle.sin();
    let (p_form, p_end) = pinion.involute_roll_range();
    let (_, g_end) = gear.involute_roll_range();
    ActivePath {
        start_pinion_roll_length: (l0 - g_end).max(p_form),
        end_pinion_roll_length: p_end,
        start_pinion_roll_length_sharp: l0 - gear.sharp_tip_roll_length(),
        end_pinion_roll_length_sharp: pinion.sharp_tip_roll_length(),
    }
}

/// Roll length where the active profile of `member` starts (rigid, undeflected) [m]: the
/// pinion's at the gear's involute end, the gear's at the pinion's (each at least its form
/// point). Root reliefs are measured from here.
pub fn active_start_roll_length(
    pair: &GearPair,
    pinion: &ToothProfile,
    gear: &ToothProfile,
    member: Member,
) -> f64 {
    let l0 = pair.center_distance * pair.working_pressure_angle.sin();
    let ((p_form, p_end), (g_form, g_end)) =
        (pinion.involute_roll_range(), gear.involute_roll_range());
    match member {
        Member::Pinion => (l0 - g_end).max(p_form),
        Member::Gear => (l0 - p_end).max(g_form),
    }
}
