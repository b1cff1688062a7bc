//! Mesh compliance: a 2-D finite-element model of each gear plus the analytical Hertz
//! near-contact term, and the contact forces of eqs 30–31.
//!
//! - [`fe`]: 2-D linear elasticity, quadratic triangles, sparse Cholesky (faer).
//! - [`mesh`]: constrained Delaunay meshing with quality refinement (spade).
//! - [`hertz`]: the near-contact compression u_c(F).
//! - [`solve`]: the complementarity solve of eqs 30–31.
//! - [`table`]: the flexibility tables α(Δ, s_load, s_eval) of one gear.
//! - [`settings`]: mesh, grid, depth and cache settings.
//! - [`FeError`] (in [`crate::error`]): what failed in the finite-element model and where.
//! - [`cache`]: the disk cache of the tables (hash key + checksum).
//! - [`model`]: [`FeMesh`], the finite-element [`MeshForceModel`].
//! - [`stiffness`]: static mesh stiffness over a mesh cycle, ISO 6336-1 cross-check.
//!
//! # Frames and signs
//! - Each gear's FE model is built in the *tooth frame* of
//!   [`crate::geometry::ToothProfile`]: loaded tooth 0 symmetric about +x with its working flank
//!   on the upper side, tooth k turned by +k·2π/z, the shaft seat (radius
//!   [`crate::params::GearParams::shaft_radius`]) clamped. The whole gear is modelled, so there
//!   are no sector cut faces.
//! - Load: unit force at flank coordinate s (arc length from the involute's origin on the base
//!   circle, continued over the tip rounding; the index of [`crate::contact::Contact`]'s
//!   `flank_pinion`/`flank_gear`) along the inward normal. Flexibility: the displacement along the
//!   inward normal at depth h below the evaluation point [m/N], positive when it closes the
//!   contact.
//! - Tooth offsets Δ: +1 is the neighbour the working flank faces. The pinion's working flank
//!   faces its rotation (counter-clockwise; tooth k + 1 is ahead), the gear's faces backwards,
//!   so Δ_p = t_i − t_j and Δ_g = −(t_i − t_j) for contacts i, j on physical teeth t (wrapped to
//!   (−z/2, z/2]).
//! - Forces: F_i ≥ 0 [N] is the normal force on the gear along the contact normal (and its
//!   opposite on the pinion), eqs 30–31.

pub mod cache;
pub use crate::error::FeError;
pub mod fe;
pub mod flexibility_table;
pub mod hertz;
pub mod mesh;
pub mod model;
pub mod settings;
pub mod solve;
pub mod stiffness;

pub use flexibility_table::FlexibilityTable;
pub use model::FeMesh;
pub use settings::ComplianceSettings;

use crate::contact::{BearingDeflection, Contact};

/// A contact with its normal force F_i from eqs 30–31 (F_i ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadedContact {
    pub contact: Contact,
    /// Normal tooth force F_i [N]; 0 for a contact whose overlap is taken up by its neighbours.
    pub force: f64,
    /// The near-contact compression u_c(F_i) [m] and its slope u_c′(F_i) [m/N] where the force
    /// solve found F_i > 0 (0 otherwise, and for models without a near-contact term): where a
    /// nearby solve of the same pair predicts its start ([`solve::ContactLawPoint`]). Not a
    /// result: not serialised.
    #[serde(skip)]
    pub compression: f64,
    #[serde(skip)]
    pub compression_slope: f64,
}

impl LoadedContact {
    /// A contact with its force and no near-contact law point.
    pub fn new(contact: Contact, force: f64) -> Self {
        Self {
            contact,
            force,
            compression: 0.0,
            compression_slope: 0.0,
        }
    }
}

/// Maps a configuration of the gear pair to its contacts and their normal forces: the contact
/// kinematics (eqs 1–17) followed by the compliance solve (eqs 30–31).
///
/// The dynamics and the static analysis depend only on this trait, so that a simple model can
/// stand in for the finite-element one in their tests.
pub trait MeshForceModel: Send + Sync {
    /// Fills `out` (cleared first) with every contact at rotations Γ_p, Γ_g [rad] and the bearing
    /// deflections, each with its force.
    fn loaded_contacts(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        out: &mut Vec<LoadedContact>,
    ) -> crate::Result<()>;

    /// [`Self::loaded_contacts`] where a nearby earlier evaluation found `previous` (the
    /// previous stage of a time step, say): a model that iterates may start there. The result
    /// is the same to the model's tolerance; by default `previous` is not used.
    fn loaded_contacts_near(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        previous: &[LoadedContact],
        out: &mut Vec<LoadedContact>,
    ) -> crate::Result<()> {
        let _ = previous;
        self.loaded_contacts(gamma_pinion, gamma_gear, deflection, out)
    }
}
