//! Settings of the compliance model: FE mesh, load grid, evaluation depth, cache.

use super::solve::ForceSolveSettings;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Settings of the FE model and of the flexibility tables. `Default` is the production mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComplianceSettings {
    /// Boundary segment length on the loaded working flank [m] (default 0.1 mm).
    pub flank_segment: f64,
    /// Boundary segment length elsewhere on the outline [m] (default 0.5 mm).
    pub surface_segment: f64,
    /// Factor on `surface_segment` for teeth more than three teeth away from the loaded one
    /// (default 3; 1 = uniform).
    pub far_teeth_coarsening: f64,
    /// Largest element area in the body [m²] (default 2 mm²).
    pub max_element_area: f64,
    /// Smallest element angle the Delaunay refinement aims for [deg] (default 25).
    pub min_angle_deg: f64,
    /// Load/evaluation positions on the involute, from just above the form point to the start of
    /// the tip rounding (default 31).
    pub involute_points: usize,
    /// Positions on the tip rounding, including its start (default 10).
    pub rounding_points: usize,
    /// Depth h below the surface where the FE displacement is read [m] (default 0.5 mm; the
    /// Hertz term covers the layer above it).
    pub depth: f64,
    /// Directory of the table cache; `None` = `$GEARSCOPE_CACHE_DIR`, else
    /// `$XDG_CACHE_HOME/gearscope`, else `~/.cache/gearscope`.
    pub cache_dir: Option<PathBuf>,
    /// Read and write the disk cache (default true).
    pub use_cache: bool,
    /// Tolerances of the contact-force solve (eqs 30–31).
    #[serde(skip)]
    pub force_solve: ForceSolveSettings,
    /// Margin of the contact search [m]: pairs with overlap > −margin are reported (default 1 µm).
    pub contact_margin: f64,
}

impl Default for ComplianceSettings {
    fn default() -> Self {
        Self {
            flank_segment: 0.1e-3,
            surface_segment: 0.5e-3,
            far_teeth_coarsening: 3.0,
            max_element_area: 2.0e-6,
            min_angle_deg: 25.0,
            involute_points: 31,
            rounding_points: 10,
            depth: 0.5e-3,
            cache_dir: None,
            use_cache: true,
            force_solve: ForceSolveSettings::default(),
            contact_margin: 1.0e-6,
        }
    }
}

impl ComplianceSettings {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<()> {
        let pos = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::out_of_range(
                    format!("compliance.{field}"),
                    v,
                    "finite and > 0",
                ))
            }
        };
        pos("flank_segment", self.flank_segment)?;
        pos("surface_segment", self.surface_segment)?;
        pos("max_element_area", self.max_element_area)?;
        if !(self.far_teeth_coarsening.is_finite() && self.far_teeth_coarsening >= 1.0) {
            return Err(Error::out_of_range(
                "compliance.far_teeth_coarsening",
                self.far_teeth_coarsening,
                "finite and ≥ 1",
            ));
        }
        pos("depth", self.depth)?;
        if !(self.min_angle_deg > 0.0 && self.min_angle_deg <= 30.0) {
            return Err(Error::out_of_range(
                "compliance.min_angle_deg",
                self.min_angle_deg,
                "0 < angle ≤ 30° (Delaunay refinement terminates)",
            ));
        }
        // A cubic stencil needs four points on the involute and two on the rounding.
        for (field, points, least) in [
            ("involute_points", self.involute_points, 4),
            ("rounding_points", self.rounding_points, 2),
        ] {
            if points < least {
                return Err(Error::out_of_range(
                    format!("compliance.{field}"),
                    points,
                    format!("≥ {least}"),
                ));
            }
        }
        if !(self.contact_margin.is_finite() && self.contact_margin >= 0.0) {
            return Err(Error::out_of_range(
                "compliance.contact_margin",
                self.contact_margin,
                "finite and ≥ 0 m",
            ));
        }
        Ok(())
    }
}
