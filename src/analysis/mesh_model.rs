//! The choice of mesh force model, one home for the CLI's `--model` and the explorer's selector.

use crate::compliance::{ComplianceSettings, FeMesh, MeshForceModel};
use crate::dynamics::reference_models::LinearMesh;
use crate::{Error, Params, Result};

/// Which mesh force model the solver uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum MeshModelChoice {
    /// The finite-element compliance with the Hertz near-contact term (the method, eqs 30–31).
    #[default]
    FiniteElement,
    /// A stand-in for checks: a linear spring per tooth pair on the real contact kinematics
    /// (eqs 1–17, tip-rounding contact), without the finite-element compliance.
    Linear {
        /// Stiffness of one tooth pair [N/m].
        pair_stiffness: f64,
    },
}

impl MeshModelChoice {
    /// Builds the model (the finite-element tables come from the cache that `compliance`
    /// selects, or are built). A non-positive or non-finite linear stiffness is refused naming
    /// `field` (the flag or panel field the user set it with).
    pub fn build(
        self,
        params: &Params,
        compliance: &ComplianceSettings,
        field: &str,
    ) -> Result<Box<dyn MeshForceModel>> {
        match self {
            MeshModelChoice::FiniteElement => Ok(Box::new(FeMesh::new(params, compliance)?)),
            MeshModelChoice::Linear { pair_stiffness } => {
                if !(pair_stiffness.is_finite() && pair_stiffness > 0.0 && pair_stiffness <= 1e13) {
                    return Err(Error::out_of_range(field, pair_stiffness, "(0, 1e13] N/m"));
                }
                Ok(Box::new(LinearMesh::new(params, pair_stiffness)?))
            }
        }
    }

    /// A line naming the model, for outputs.
    pub fn describe(self) -> String {
        match self {
            MeshModelChoice::FiniteElement => {
                "finite-element compliance + Hertz near-contact term".to_string()
            }
            MeshModelChoice::Linear { pair_stiffness } => {
                format!("linear stand-in, {pair_stiffness:.3e} N/m per pair")
            }
        }
    }
}
