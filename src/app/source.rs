//! Scenes from the solver: what the explorer and `gearscope snapshot` draw.
//!
//! Everything here goes through the solver's public API ([`crate::contact`] for the geometry,
//! the contact search and the poses), so the explorer never computes physics of its own.

use crate::contact::{self, BearingDeflection, MeshKinematics};
use crate::dynamics::{BearingForce, BearingForces};
use crate::geometry::GearPair;
use crate::scene::{self, SceneFrame, SceneStatic};
use crate::{Params, Result};

/// Longest outline segment asked of the geometry [m]; the renderer refines on screen beyond it.
pub const OUTLINE_MAX_SEGMENT: f64 = 0.2e-3;
/// Contacts within this gap [m] are shown (as unloaded, geometric contacts) in kinematic scenes:
/// with rigid teeth the tip roundings never touch, so entry and exit show only with a margin.
pub const KINEMATIC_MARGIN: f64 = 20.0e-6;

/// The solver objects a scene is drawn from.
pub struct SceneSource {
    pub params: Params,
    pub kinematics: MeshKinematics,
    pub scene: SceneStatic,
}

impl SceneSource {
    /// Builds the geometry of the pair (errors when the parameters give an impossible gear).
    pub fn new(params: &Params) -> Result<Self> {
        let pair = GearPair::new(params);
        let kinematics = MeshKinematics::new(&pair)?;
        let scene = scene::scene_static(&kinematics, OUTLINE_MAX_SEGMENT);
        Ok(Self {
            params: *params,
            kinematics,
            scene,
        })
    }

    /// Angular pitch of the pinion 2π/z_p [rad]: one mesh cycle.
    pub fn mesh_cycle_angle(&self) -> f64 {
        std::f64::consts::TAU / f64::from(self.params.pinion.teeth)
    }

    /// Rigid kinematic gear angle Γ_g = Γ_p z_p / z_g.
    pub fn rigid_gear_angle(&self, gamma_pinion: f64) -> f64 {
        self.kinematics.rigid_gear_angle(gamma_pinion)
    }

    /// The rigid, unloaded state at pinion angle Γ_p [rad]: no deflection, contacts found with
    /// [`KINEMATIC_MARGIN`], every force 0.
    pub fn kinematic_frame(&self, gamma_pinion: f64) -> SceneFrame {
        let gamma_gear = self.rigid_gear_angle(gamma_pinion);
        let deflection = BearingDeflection::default();
        let mut contacts = Vec::new();
        contact::find_contacts(
            &self.kinematics,
            gamma_pinion,
            gamma_gear,
            &deflection,
            KINEMATIC_MARGIN,
            &mut contacts,
        );
        let pair = self.kinematics.pair();
        SceneFrame {
            time: 0.0,
            pinion_angle: gamma_pinion,
            pinion_pose: scene::pinion_pose(&self.kinematics, gamma_pinion, &deflection),
            gear_pose: scene::gear_pose(&self.kinematics, gamma_gear, &deflection),
            pinion_deflection: [0.0; 2],
            gear_deflection: [0.0; 2],
            contacts: contacts
                .iter()
                .map(|c| scene::contact_frame(self.kinematics.pair(), c, 0.0))
                .collect(),
            bearing_forces: BearingForces {
                pinion: BearingForce {
                    normal: 0.0,
                    frictional: 0.0,
                },
                gear: BearingForce {
                    normal: 0.0,
                    frictional: 0.0,
                },
            },
            transmission_error: pair.pinion.base_radius * gamma_pinion
                - pair.gear.base_radius * gamma_gear,
            mesh_stiffness: 0.0,
        }
    }

    /// `samples` kinematic frames over one mesh cycle starting at Γ_p = `start` [rad].
    pub fn kinematic_cycle(&self, start: f64, samples: usize) -> Vec<SceneFrame> {
        let step = self.mesh_cycle_angle() / samples.max(1) as f64;
        (0..samples.max(1))
            .map(|k| self.kinematic_frame(start + step * k as f64))
            .collect()
    }
}
