//! The modified working flank as a picture: the flank the contact search meets
//! ([`super::kinematics`], modified search), its removal from the involute exaggerated so that
//! micrometres show at the scale of a tooth, beside the unmodified flank, with the relief starts
//! marked. Gear-local frame, metres; the explorer places it with the gear's pose.
//!
//! Drawn: the profile removal Δ(ρ) (tip and root relief, measured deviation) and the tooth's
//! flank offset, both along the outward normal, as in the search (Y = X − Δ n). Pitch
//! deviations and eccentricity move a whole tooth or the tooth ring, not the flank's shape; they
//! show in the transmission error, not here.

use super::MeshKinematics;
use crate::geometry::modification::FlankModifier;
use crate::geometry::{Member, ToothProfile};

/// One working flank, unmodified and modified.
#[derive(Debug, Clone, PartialEq)]
pub struct FlankView {
    /// Points of the unmodified flank (involute and tip rounding), form point to tip [m].
    pub ideal: Vec<[f64; 2]>,
    /// The same points moved inwards by `exaggeration` × their removal [m].
    pub modified: Vec<[f64; 2]>,
    /// Where the tip relief and the root relief start on the unmodified flank [m] (those
    /// present).
    pub relief_starts: Vec<[f64; 2]>,
}

/// The working flank of `tooth` of `member`, modified flank exaggerated `exaggeration` times,
/// sampled at `samples` ≥ 2 points of equal flank-coordinate spacing. `None` for a gear without
/// a flank modification (nothing to draw).
pub fn flank_view(
    kin: &MeshKinematics,
    member: Member,
    tooth: i32,
    exaggeration: f64,
    samples: usize,
) -> Option<FlankView> {
    let (pinion, gear) = kin.modifiers()?;
    let (modifier, profile) = match member {
        Member::Pinion => (pinion, kin.pinion_profile()),
        Member::Gear => (gear, kin.gear_profile()),
    };
    if !modifier.modification.has_profile() && modifier.tooth_offset(tooth) == 0.0 {
        return None;
    }
    let limits = profile.flank_limits();
    let n = samples.max(2);
    let (mut ideal, mut modified) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        let s = limits.form + (limits.tip_rounding_end - limits.form) * i as f64 / (n - 1) as f64;
        let f = profile.flank_point(tooth, s);
        let d = exaggeration * (modifier.removal_at_flank(s) + modifier.tooth_offset(tooth));
        ideal.push(f.position);
        modified.push([
            f.position[0] - d * f.normal[0],
            f.position[1] - d * f.normal[1],
        ]);
    }
    Some(FlankView {
        ideal,
        modified,
        relief_starts: relief_starts(modifier, profile, tooth),
    })
}

/// The tip relief's start ρ_e − L_a and the root relief's start ρ_s + L_f on the flank, for the
/// reliefs present.
fn relief_starts(modifier: &FlankModifier, profile: &ToothProfile, tooth: i32) -> Vec<[f64; 2]> {
    let m = &modifier.modification;
    let g = profile.gear().base_radius;
    [
        (
            &m.tip_relief,
            modifier.involute_end_roll_length - m.tip_relief.roll_length,
        ),
        (
            &m.root_relief,
            modifier.active_start_roll_length + m.root_relief.roll_length,
        ),
    ]
    .into_iter()
    .filter(|(relief, _)| !relief.is_none())
    .map(|(_, rho)| profile.flank_point(tooth, rho * rho / (2.0 * g)).position)
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::modification::{Relief, ReliefShape};
    use crate::geometry::GearPair;
    use crate::Params;

    fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    #[test]
    fn a_linear_tip_relief_is_drawn_its_amount_times_the_exaggeration_inside_the_involute_end() {
        let (amount, length) = (20e-6, 2e-3);
        let mut params = Params::default();
        params.pinion.modification.tip_relief = Relief {
            amount,
            roll_length: length,
            shape: ReliefShape::Linear,
        };
        let kin = MeshKinematics::new(&GearPair::new(&params)).expect("paper geometry");
        let x = 500.0;
        let view = flank_view(&kin, Member::Pinion, 3, x, 400).expect("a modified pinion");
        assert!(
            flank_view(&kin, Member::Gear, 3, x, 400).is_none(),
            "gear unmodified"
        );
        let profile = kin.pinion_profile();
        let limits = profile.flank_limits();
        let g = profile.gear().base_radius;
        // Sample by sample: the drawn distance is x × the relief's own definition (linear in the
        // roll length from its start, C_a at the involute end, C_a on the tip rounding).
        let rho_start = limits.involute_end_roll_length - length;
        for (i, (a, b)) in view.ideal.iter().zip(&view.modified).enumerate() {
            let s = limits.form
                + (limits.tip_rounding_end - limits.form) * i as f64
                    / (view.ideal.len() - 1) as f64;
            let rho = (2.0 * g * s).sqrt().min(limits.involute_end_roll_length);
            let expected = x * amount * ((rho - rho_start) / length).clamp(0.0, 1.0);
            assert!(
                (distance(*a, *b) - expected).abs() < 1e-12 + 1e-9 * expected,
                "sample {i}: {} vs {expected}",
                distance(*a, *b)
            );
        }
        // One mark, on the flank where the relief starts (radius √(g² + ρ²)).
        assert_eq!(view.relief_starts.len(), 1);
        let r = view.relief_starts[0][0].hypot(view.relief_starts[0][1]);
        assert!((r - g.hypot(rho_start)).abs() < 1e-12, "{r}");
    }

    #[test]
    fn the_ideal_pair_has_nothing_to_draw() {
        let kin = MeshKinematics::new(&GearPair::new(&Params::default())).expect("paper");
        assert!(flank_view(&kin, Member::Pinion, 0, 500.0, 10).is_none());
    }
}
