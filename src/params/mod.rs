//! Model parameters in SI units (paper Table 1 is the `Default`).
//!
//! These are the solver's own, validated, SI structs. The TOML config file (see
//! [`crate::config`]) uses engineering units in its key names and converts into these.
//! [`crate::config::parameter_table`] describes every user parameter once (key, unit, range,
//! default, accessor): the config file, its validation, the explorer's panel, the CLI overrides
//! and the docs all read it. This module is plain data: it imports nothing of the solver.

pub mod modification;

use serde::{Deserialize, Serialize};

/// Basic rack (generating tool) proportions, as multiples of the module.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RackParams {
    /// Rack addendum factor h_a* (generated tooth's addendum), default 1.0.
    pub addendum_factor: f64,
    /// Rack dedendum factor h_f* (depth cut below the pitch line), default 1.25.
    pub dedendum_factor: f64,
    /// Radius of the rack tip corner rounding, as a multiple of the module ρ_f*, default 0.38.
    pub root_radius_factor: f64,
}

impl Default for RackParams {
    fn default() -> Self {
        Self {
            addendum_factor: 1.0,
            dedendum_factor: 1.25,
            root_radius_factor: 0.38,
        }
    }
}

/// Geometry shared by both gears of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairGeometryParams {
    /// Module m [m]. Paper: 5 mm.
    pub module: f64,
    /// Pressure angle of the basic rack α [rad]. Paper: 20°.
    pub pressure_angle: f64,
    /// Face width L [m]. Paper: 25 mm.
    pub face_width: f64,
    /// Tooth tip corner rounding radius r [m]. Paper: 0.05 m (0.25 mm).
    pub tip_rounding_radius: f64,
    /// Normal backlash j_n [m], split equally between the two gears as tooth thinning.
    /// Paper: 0.0725 m (0.3625 mm).
    pub normal_backlash: f64,
    /// Basic rack proportions.
    pub rack: RackParams,
}

impl Default for PairGeometryParams {
    fn default() -> Self {
        let module = 5.0e-3;
        Self {
            module,
            pressure_angle: 20f64.to_radians(),
            face_width: 25.0e-3,
            tip_rounding_radius: 0.05 * module,
            normal_backlash: 0.0725 * module,
            rack: RackParams::default(),
        }
    }
}

/// One gear (pinion or gear): its teeth and its mounting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GearParams {
    /// Number of teeth z. Paper: 20.
    pub teeth: u32,
    /// Profile shift coefficient x (dimensionless, times the module). Paper: 0.
    pub profile_shift: f64,
    /// Polar mass moment of inertia J [kg m²]. Paper: 0.0019.
    pub inertia: f64,
    /// Mass m [kg]. Paper: 1.53.
    pub mass: f64,
    /// Bearing stiffness c_p / c_g [N/m], the same in x and y. Paper: 2e8 (pinion), 3e8 (gear).
    pub bearing_stiffness: f64,
    /// Bearing damping d_p / d_g [N s/m]. Paper: 1400.
    pub bearing_damping: f64,
    /// Radius of the shaft seat [m], where the finite-element model is clamped.
    /// Not in the paper; default 15 mm (0.3 × pitch radius): the paper's m and J match a solid
    /// steel disc (ρπL·r² = 1.53 kg at r ≈ 49.8 mm), so the body is modelled solid down to a
    /// 30 mm shaft seat.
    pub shaft_radius: f64,
    /// Profile modifications and manufacturing deviations (config `[pinion.modification]` /
    /// `[gear.modification]`). Default: none (the paper's ideal involute).
    #[serde(default)]
    pub modification: modification::FlankModification,
}

impl GearParams {
    fn paper(bearing_stiffness: f64) -> Self {
        Self {
            teeth: 20,
            profile_shift: 0.0,
            inertia: 0.0019,
            mass: 1.53,
            bearing_stiffness,
            bearing_damping: 1400.0,
            shaft_radius: 15.0e-3,
            modification: Default::default(),
        }
    }
}

/// Plane model of the 2-D finite-element gear.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PlaneModel {
    /// ε_z = 0: appropriate for a face width large compared with the tooth thickness.
    #[default]
    PlaneStrain,
    /// σ_z = 0: appropriate for thin gears.
    PlaneStress,
}

/// Elastic material of both gears.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MaterialParams {
    /// Young's modulus E [Pa]. Not in the paper; steel 206 GPa.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν. Not in the paper; steel 0.3.
    pub poisson_ratio: f64,
    /// Plane strain (default) or plane stress.
    pub plane_model: PlaneModel,
}

impl Default for MaterialParams {
    fn default() -> Self {
        Self {
            youngs_modulus: 206.0e9,
            poisson_ratio: 0.3,
            plane_model: PlaneModel::PlaneStrain,
        }
    }
}

/// The external systems at each side of the gear set (Fig. 3) and the load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriveParams {
    /// Input inertia J_1 [kg m²]. Paper: 0.62.
    pub input_inertia: f64,
    /// Output inertia J_2 [kg m²]. Paper: 0.62.
    pub output_inertia: f64,
    /// Input shaft stiffness c_1 [N m/rad]. Paper: 7596.
    pub input_stiffness: f64,
    /// Output shaft stiffness c_2 [N m/rad]. Paper: 7596.
    pub output_stiffness: f64,
    /// Input shaft damping d_1 [N m s/rad]. Paper: 0.04.
    pub input_damping: f64,
    /// Output shaft damping d_2 [N m s/rad]. Paper: 0.04.
    pub output_damping: f64,
    /// Braking torque M_brake on the output [N m]. Paper: 1000.
    pub brake_torque: f64,
}

impl Default for DriveParams {
    fn default() -> Self {
        Self {
            input_inertia: 0.62,
            output_inertia: 0.62,
            input_stiffness: 7596.0,
            output_stiffness: 7596.0,
            input_damping: 0.04,
            output_damping: 0.04,
            brake_torque: 1000.0,
        }
    }
}

/// The gear mesh: damping and friction in the tooth contacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshParams {
    /// Gear mesh damping d [N s/m], acting on Δv_n (eqs 23–24). Paper: 700.
    pub damping: f64,
    /// Coulomb friction coefficient μ (eqs 23–29). Paper: 0.05.
    pub friction_coefficient: f64,
}

impl Default for MeshParams {
    fn default() -> Self {
        Self {
            damping: 700.0,
            friction_coefficient: 0.05,
        }
    }
}

/// The pair's rating after ISO 6336-1 (not in the paper): what the dynamic factor of method B
/// ([`crate::analysis::dynamic_factor`]) needs beyond the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RatingParams {
    /// ISO 1328-1 accuracy grade Q (1 ..= 12): the deviations K_v assumes where the
    /// modification gives none. Default 6.
    pub accuracy_grade: u32,
    /// Application factor K_A (ISO 6336-1 clause 5) in the line load of K_v. Default 1 (the
    /// simulation's load is steady).
    pub application_factor: f64,
}

impl Default for RatingParams {
    fn default() -> Self {
        Self {
            accuracy_grade: 6,
            application_factor: 1.0,
        }
    }
}

/// Every parameter of the model, SI units. `Default` is the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub geometry: PairGeometryParams,
    pub pinion: GearParams,
    pub gear: GearParams,
    pub material: MaterialParams,
    pub drive: DriveParams,
    pub mesh: MeshParams,
    /// Not a model parameter: the ISO 6336-1 rating shown beside the simulation.
    #[serde(default)]
    pub rating: RatingParams,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            geometry: PairGeometryParams::default(),
            pinion: GearParams::paper(2.0e8),
            gear: GearParams::paper(3.0e8),
            material: MaterialParams::default(),
            drive: DriveParams::default(),
            mesh: MeshParams::default(),
            rating: RatingParams::default(),
        }
    }
}
