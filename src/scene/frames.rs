//! Solver results → [`crate::scene::SceneFrame`]s, what the recorder and the explorer draw.
//!
//! Poses follow the crate's frames: pinion `Pose { centre: (0, 0) + d_p, angle: +Γ_p }`, gear
//! `Pose { centre: (a_0, 0) + d_g, angle: −Γ_g }`, where the world deflections are
//! d_p = (−δ_p,y, δ_p,x) and d_g = (δ_g,y, −δ_g,x) (bearing frames of [`crate::dynamics`]).

use super::build::{back_flank_contact_frame, contact_frame};
use super::{Pose, SceneFrame};
use crate::analysis::static_mesh::StaticSolution;
use crate::analysis::steady_state::HistorySample;
use crate::contact::{BearingDeflection, Contact};
use crate::dynamics::state::idx;
use crate::geometry::GearPair;

/// World-frame deflections (pinion, gear) [m] of the bearing-frame deflections.
pub fn world_deflections(d: &BearingDeflection) -> ([f64; 2], [f64; 2]) {
    (
        crate::contact::pinion_deflection_world(d),
        crate::contact::gear_deflection_world(d),
    )
}

/// The deflected poses of pinion and gear.
pub fn poses(pair: &GearPair, gamma_p: f64, gamma_g: f64, d: &BearingDeflection) -> (Pose, Pose) {
    let (dp, dg) = world_deflections(d);
    (
        Pose {
            centre: dp,
            angle: gamma_p,
        },
        Pose {
            centre: [pair.center_distance + dg[0], dg[1]],
            angle: -gamma_g,
        },
    )
}

/// Mesh stiffness as in the static rows: total load over the largest loaded overlap.
fn mesh_stiffness<'a>(items: impl Iterator<Item = (&'a Contact, f64)>) -> f64 {
    let (mut total, mut max_overlap) = (0.0, 0.0_f64);
    for (c, f) in items {
        if f > 0.0 {
            total += f;
            max_overlap = max_overlap.max(c.overlap);
        }
    }
    if max_overlap > 0.0 {
        total / max_overlap
    } else {
        0.0
    }
}

/// One frame of a dynamic history.
pub fn frame_from_sample(pair: &GearPair, s: &HistorySample) -> SceneFrame {
    let (gamma_p, gamma_g) = (s.state.q(idx::GAMMA_P), s.state.q(idx::GAMMA_G));
    let d = s.state.deflection();
    let (pinion_pose, gear_pose) = poses(pair, gamma_p, gamma_g, &d);
    let (dp, dg) = world_deflections(&d);
    SceneFrame {
        time: s.time,
        pinion_angle: gamma_p,
        pinion_pose,
        gear_pose,
        pinion_deflection: dp,
        gear_deflection: dg,
        contacts: s
            .contacts
            .iter()
            .map(|c| {
                if c.back_flank {
                    back_flank_contact_frame(pair, &c.contact, c.elastic_force)
                } else {
                    contact_frame(pair, &c.contact, c.elastic_force)
                }
            })
            .collect(),
        bearing_forces: s.bearing_forces,
        transmission_error: s.transmission_error,
        mesh_stiffness: mesh_stiffness(s.contacts.iter().map(|c| (&c.contact, c.elastic_force))),
    }
}

/// One frame of a static position (time 0).
pub fn frame_from_static(pair: &GearPair, s: &StaticSolution) -> SceneFrame {
    let (pinion_pose, gear_pose) = poses(pair, s.pinion_angle, s.gear_angle, &s.deflection);
    let (dp, dg) = world_deflections(&s.deflection);
    SceneFrame {
        time: 0.0,
        pinion_angle: s.pinion_angle,
        pinion_pose,
        gear_pose,
        pinion_deflection: dp,
        gear_deflection: dg,
        contacts: s
            .contacts
            .iter()
            .map(|c| contact_frame(pair, &c.loaded.contact, c.loaded.force))
            .collect(),
        bearing_forces: s.bearing_forces,
        transmission_error: s.transmission_error,
        mesh_stiffness: s.mesh_stiffness,
    }
}

/// Frames of a whole history.
pub fn frames_from_history(pair: &GearPair, samples: &[HistorySample]) -> Vec<SceneFrame> {
    samples.iter().map(|s| frame_from_sample(pair, s)).collect()
}

/// Frames of a static mesh.
pub fn frames_from_static(pair: &GearPair, rows: &[StaticSolution]) -> Vec<SceneFrame> {
    rows.iter().map(|s| frame_from_static(pair, s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::MeshKinematics;
    use crate::scene::{gear_pose, pinion_pose};
    use crate::Params;

    #[test]
    fn poses_agree_with_the_scene_builders_poses() {
        let pair = GearPair::new(&Params::default());
        let kin = MeshKinematics::new(&pair).unwrap();
        let d = BearingDeflection {
            pinion_x: 1e-5,
            pinion_y: -2e-5,
            gear_x: 3e-5,
            gear_y: 4e-6,
        };
        let (p, g) = poses(&pair, 0.3, 0.2, &d);
        assert_eq!(p, pinion_pose(&kin, 0.3, &d));
        assert_eq!(g, gear_pose(&kin, 0.2, &d));
    }
}
