//! Mesh compliance: a 2-D finite-element model of each gear plus the analytical Hertz
//! near-contact term, and the contact forces of eqs 30–31.
//!
//! - [`fe`]: 2-D linear elasticity, quadratic triangles, sparse Cholesky (faer).
//! - [`mesh`]: constrained Delaunay meshing with quality refinement (spade).
//! - [`hertz`]: the near-contact compression u_c(F).
//! - [`solve`]: the complementarity solve of eqs 30–31.
//! - [`table`]: the flexibility tables α(Δ, s_load, s_eval) of one gear.
//! - [`settings`]: mesh, grid, depth and cache settings.
//! - [`cache`]: the disk cache of the tables (hash key + checksum).
//! - [`model`]: [`FeMesh`], the finite-element [`MeshForceModel`].
//! - [`stiffness`]: static mesh stiffness over a mesh cycle, ISO 6336-1 cross-check.

pub mod cache;
pub mod fe;
pub mod hertz;
pub mod mesh;
pub mod model;
pub mod settings;
pub mod solve;
pub mod stiffness;
pub mod table;

pub use model::FeMesh;
pub use settings::ComplianceSettings;
pub use table::FlexibilityTable;

use crate::contact::{BearingDeflection, Contact};

/// A contact with its normal force F_i from eqs 30–31 (F_i ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadedContact {
    pub contact: Contact,
    /// Normal tooth force F_i [N]; 0 for a contact whose overlap is taken up by its neighbours.
    pub force: f64,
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
}
