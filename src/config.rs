//! TOML configuration (engineering units in the key names) → validated SI [`crate::Params`].
//!
//! The file mirrors [`crate::Params`] section by section; every key carries its unit (`_mm`, `_deg`,
//! `_gpa`, `_n_per_m`, …). A key that is left out takes the paper's value (Table 1); an unknown key
//! is an error. `assets/presets/vedmar_andersson_2003.toml` lists every key.
//!
//! [`validate`] checks a [`crate::Params`] (from a file, the UI or code) and names the offending
//! field by its config key, with its value and the allowed range in the key's unit.

use crate::geometry::GearPair;
use crate::params::{
    DriveParams, GearParams, MaterialParams, MeshParams, PairGeometryParams, Params, PlaneModel,
    RackParams,
};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The paper's parameter set as the preset file, embedded so the binary works from any directory.
pub const PAPER_PRESET_TOML: &str = include_str!("../assets/presets/vedmar_andersson_2003.toml");

/// `[geometry]`: shared by both gears.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySection {
    pub module_mm: f64,
    pub pressure_angle_deg: f64,
    pub face_width_mm: f64,
    pub tip_rounding_radius_mm: f64,
    pub normal_backlash_mm: f64,
    pub rack_addendum_factor: f64,
    pub rack_dedendum_factor: f64,
    pub rack_root_radius_factor: f64,
}

/// `[pinion]` and `[gear]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSection {
    pub teeth: u32,
    pub profile_shift: f64,
    pub inertia_kg_m2: f64,
    pub mass_kg: f64,
    pub bearing_stiffness_n_per_m: f64,
    pub bearing_damping_n_s_per_m: f64,
    pub shaft_radius_mm: f64,
}

/// `[material]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    pub youngs_modulus_gpa: f64,
    pub poisson_ratio: f64,
    pub plane_model: PlaneModel,
}

/// `[drive]`: the external systems of Fig. 3 and the load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSection {
    pub input_inertia_kg_m2: f64,
    pub output_inertia_kg_m2: f64,
    pub input_stiffness_n_m_per_rad: f64,
    pub output_stiffness_n_m_per_rad: f64,
    pub input_damping_n_m_s_per_rad: f64,
    pub output_damping_n_m_s_per_rad: f64,
    pub brake_torque_n_m: f64,
}

/// `[mesh]`: damping and friction in the tooth contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSection {
    pub damping_n_s_per_m: f64,
    pub friction_coefficient: f64,
}

/// The whole configuration file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    pub geometry: GeometrySection,
    pub pinion: GearSection,
    pub gear: GearSection,
    pub material: MaterialSection,
    pub drive: DriveSection,
    pub mesh: MeshSection,
}

impl Default for ConfigFile {
    fn default() -> Self {
        ConfigFile::from(&Params::default())
    }
}

const MM: f64 = 1e-3;

impl From<&GearParams> for GearSection {
    fn from(g: &GearParams) -> Self {
        Self {
            teeth: g.teeth,
            profile_shift: g.profile_shift,
            inertia_kg_m2: g.inertia,
            mass_kg: g.mass,
            bearing_stiffness_n_per_m: g.bearing_stiffness,
            bearing_damping_n_s_per_m: g.bearing_damping,
            shaft_radius_mm: g.shaft_radius / MM,
        }
    }
}

impl From<&GearSection> for GearParams {
    fn from(g: &GearSection) -> Self {
        Self {
            teeth: g.teeth,
            profile_shift: g.profile_shift,
            inertia: g.inertia_kg_m2,
            mass: g.mass_kg,
            bearing_stiffness: g.bearing_stiffness_n_per_m,
            bearing_damping: g.bearing_damping_n_s_per_m,
            shaft_radius: g.shaft_radius_mm * MM,
        }
    }
}

impl From<&Params> for ConfigFile {
    fn from(p: &Params) -> Self {
        let g = &p.geometry;
        let d = &p.drive;
        Self {
            geometry: GeometrySection {
                module_mm: g.module / MM,
                pressure_angle_deg: g.pressure_angle.to_degrees(),
                face_width_mm: g.face_width / MM,
                tip_rounding_radius_mm: g.tip_rounding_radius / MM,
                normal_backlash_mm: g.normal_backlash / MM,
                rack_addendum_factor: g.rack.addendum_factor,
                rack_dedendum_factor: g.rack.dedendum_factor,
                rack_root_radius_factor: g.rack.root_radius_factor,
            },
            pinion: GearSection::from(&p.pinion),
            gear: GearSection::from(&p.gear),
            material: MaterialSection {
                youngs_modulus_gpa: p.material.youngs_modulus / 1e9,
                poisson_ratio: p.material.poisson_ratio,
                plane_model: p.material.plane_model,
            },
            drive: DriveSection {
                input_inertia_kg_m2: d.input_inertia,
                output_inertia_kg_m2: d.output_inertia,
                input_stiffness_n_m_per_rad: d.input_stiffness,
                output_stiffness_n_m_per_rad: d.output_stiffness,
                input_damping_n_m_s_per_rad: d.input_damping,
                output_damping_n_m_s_per_rad: d.output_damping,
                brake_torque_n_m: d.brake_torque,
            },
            mesh: MeshSection {
                damping_n_s_per_m: p.mesh.damping,
                friction_coefficient: p.mesh.friction_coefficient,
            },
        }
    }
}

impl From<&ConfigFile> for Params {
    fn from(c: &ConfigFile) -> Self {
        let g = &c.geometry;
        let d = &c.drive;
        Params {
            geometry: PairGeometryParams {
                module: g.module_mm * MM,
                pressure_angle: g.pressure_angle_deg.to_radians(),
                face_width: g.face_width_mm * MM,
                tip_rounding_radius: g.tip_rounding_radius_mm * MM,
                normal_backlash: g.normal_backlash_mm * MM,
                rack: RackParams {
                    addendum_factor: g.rack_addendum_factor,
                    dedendum_factor: g.rack_dedendum_factor,
                    root_radius_factor: g.rack_root_radius_factor,
                },
            },
            pinion: GearParams::from(&c.pinion),
            gear: GearParams::from(&c.gear),
            material: MaterialParams {
                youngs_modulus: c.material.youngs_modulus_gpa * 1e9,
                poisson_ratio: c.material.poisson_ratio,
                plane_model: c.material.plane_model,
            },
            drive: DriveParams {
                input_inertia: d.input_inertia_kg_m2,
                output_inertia: d.output_inertia_kg_m2,
                input_stiffness: d.input_stiffness_n_m_per_rad,
                output_stiffness: d.output_stiffness_n_m_per_rad,
                input_damping: d.input_damping_n_m_s_per_rad,
                output_damping: d.output_damping_n_m_s_per_rad,
                brake_torque: d.brake_torque_n_m,
            },
            mesh: MeshParams {
                damping: c.mesh.damping_n_s_per_m,
                friction_coefficient: c.mesh.friction_coefficient,
            },
        }
    }
}

/// Parses a configuration from TOML text and validates it. Keys left out take the paper's values.
pub fn parse(text: &str) -> Result<Params> {
    let user: toml::Table = toml::from_str(text).map_err(|e| Error::Config(e.to_string()))?;
    let mut merged =
        toml::Table::try_from(ConfigFile::default()).map_err(|e| Error::Config(e.to_string()))?;
    merge(&mut merged, user, "")?;
    let file: ConfigFile =
        ConfigFile::deserialize(merged).map_err(|e| Error::Config(e.to_string()))?;
    let params = Params::from(&file);
    validate(&params)?;
    Ok(params)
}

/// Overlays `user` on the defaults `base`, naming the key of any section given as a plain value.
fn merge(base: &mut toml::Table, user: toml::Table, prefix: &str) -> Result<()> {
    for (key, value) in user {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(u)) => merge(b, u, &path)?,
            (Some(toml::Value::Table(_)), other) => {
                return Err(Error::Config(format!(
                    "`{path}` must be a table ([{path}]), found {}",
                    other.type_str()
                )))
            }
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
    Ok(())
}

/// Reads, parses and validates a configuration file.
pub fn load(path: &Path) -> Result<Params> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse(&text).map_err(|e| match e {
        Error::Config(msg) => Error::Config(format!("{}: {msg}", path.display())),
        other => other,
    })
}

/// Loads and validates a configuration file, or returns the paper's parameters when `path` is `None`.
pub fn load_or_default(path: Option<&Path>) -> Result<Params> {
    match path {
        None => Ok(Params::default()),
        Some(p) => load(p),
    }
}

/// The parameters as a configuration file (engineering units), e.g. to save from the explorer.
pub fn to_toml(params: &Params) -> Result<String> {
    toml::to_string(&ConfigFile::from(params)).map_err(|e| Error::Config(e.to_string()))
}

/// A check of one field: its config key, its value in the key's unit.
struct Check<'a> {
    key: &'a str,
    value: f64,
}

impl Check<'_> {
    fn finite(&self) -> Result<&Self> {
        if self.value.is_finite() {
            Ok(self)
        } else {
            Err(Error::out_of_range(self.key, self.value, "a finite number"))
        }
    }
    fn positive(&self) -> Result<&Self> {
        self.finite()?;
        if self.value > 0.0 {
            Ok(self)
        } else {
            Err(Error::out_of_range(self.key, self.value, "> 0"))
        }
    }
    fn non_negative(&self) -> Result<&Self> {
        self.finite()?;
        if self.value >= 0.0 {
            Ok(self)
        } else {
            Err(Error::out_of_range(self.key, self.value, ">= 0"))
        }
    }
    /// lo ≤ value ≤ hi (closed), or open at either end.
    fn within(&self, lo: f64, hi: f64, lo_open: bool, hi_open: bool) -> Result<&Self> {
        self.finite()?;
        let lo_ok = if lo_open {
            self.value > lo
        } else {
            self.value >= lo
        };
        let hi_ok = if hi_open {
            self.value < hi
        } else {
            self.value <= hi
        };
        if lo_ok && hi_ok {
            Ok(self)
        } else {
            let (l, h) = (
                if lo_open { "(" } else { "[" },
                if hi_open { ")" } else { "]" },
            );
            Err(Error::out_of_range(
                self.key,
                self.value,
                format!("{l}{lo}, {hi}{h}"),
            ))
        }
    }
}

fn check(key: &str, value: f64) -> Check<'_> {
    Check { key, value }
}

/// Validates every field of `params`, and the geometric feasibility of the pair: no undercut, room
/// for the tip rounding, a rim under the teeth, contact ratio ≥ 1.
///
/// Errors name the field by its config key (`pinion.teeth`, `geometry.module_mm`) with its value and
/// the allowed range in that key's unit.
pub fn validate(p: &Params) -> Result<()> {
    let g = &p.geometry;
    check("geometry.module_mm", g.module / MM).within(0.0, 1000.0, true, false)?;
    check("geometry.pressure_angle_deg", g.pressure_angle.to_degrees())
        .within(10.0, 35.0, false, false)?;
    check("geometry.face_width_mm", g.face_width / MM).positive()?;
    check("geometry.normal_backlash_mm", g.normal_backlash / MM).within(
        0.0,
        0.5 * g.module / MM,
        false,
        false,
    )?;
    check("geometry.rack_addendum_factor", g.rack.addendum_factor)
        .within(0.5, 1.5, false, false)?;
    check("geometry.rack_dedendum_factor", g.rack.dedendum_factor).within(
        g.rack.addendum_factor,
        2.0,
        true,
        false,
    )?;
    // The rack's corner rounding must fit its tooth tip: ρ_f* ≤ (π/4 − h_f* tan α) cos α / (1 − sin α).
    let (s, c) = g.pressure_angle.sin_cos();
    let rho_max = (std::f64::consts::FRAC_PI_4 - g.rack.dedendum_factor * g.pressure_angle.tan())
        * c
        / (1.0 - s);
    check(
        "geometry.rack_root_radius_factor",
        g.rack.root_radius_factor,
    )
    .within(0.0, rho_max.max(0.0), false, false)?;
    check(
        "geometry.tip_rounding_radius_mm",
        g.tip_rounding_radius / MM,
    )
    .positive()?;

    for (name, gear) in [("pinion", &p.pinion), ("gear", &p.gear)] {
        let key = |k: &str| format!("{name}.{k}");
        check(&key("teeth"), f64::from(gear.teeth)).within(6.0, 1000.0, false, false)?;
        check(&key("profile_shift"), gear.profile_shift).within(-1.0, 1.5, false, false)?;
        check(&key("inertia_kg_m2"), gear.inertia).positive()?;
        check(&key("mass_kg"), gear.mass).positive()?;
        check(&key("bearing_stiffness_n_per_m"), gear.bearing_stiffness).positive()?;
        check(&key("bearing_damping_n_s_per_m"), gear.bearing_damping).non_negative()?;
        check(&key("shaft_radius_mm"), gear.shaft_radius / MM).finite()?;
    }

    let m = &p.material;
    check("material.youngs_modulus_gpa", m.youngs_modulus / 1e9).positive()?;
    check("material.poisson_ratio", m.poisson_ratio).within(0.0, 0.5, false, true)?;

    let d = &p.drive;
    check("drive.input_inertia_kg_m2", d.input_inertia).positive()?;
    check("drive.output_inertia_kg_m2", d.output_inertia).positive()?;
    check("drive.input_stiffness_n_m_per_rad", d.input_stiffness).positive()?;
    check("drive.output_stiffness_n_m_per_rad", d.output_stiffness).positive()?;
    check("drive.input_damping_n_m_s_per_rad", d.input_damping).non_negative()?;
    check("drive.output_damping_n_m_s_per_rad", d.output_damping).non_negative()?;
    check("drive.brake_torque_n_m", d.brake_torque).positive()?;
    check("mesh.damping_n_s_per_m", p.mesh.damping).non_negative()?;
    check("mesh.friction_coefficient", p.mesh.friction_coefficient)
        .within(0.0, 1.0, false, true)?;

    validate_geometry(p)
}

/// Feasibility of the rack-generated pair (run after the per-field checks).
fn validate_geometry(p: &Params) -> Result<()> {
    let pair = GearPair::new(p);
    let alpha = p.geometry.pressure_angle;
    let rack = &p.geometry.rack;
    for (name, gear, params) in [
        ("pinion", &pair.pinion, &p.pinion),
        ("gear", &pair.gear, &p.gear),
    ] {
        // Undercut: the end of the rack's straight flank, h_fl = h_f* − ρ_f*(1 − sin α) (plus the
        // thinning infeed) above the shifted reference line, must not pass the interference point:
        // z ≥ 2 (h_fl − x) / sin² α.
        let infeed = gear.thinning_normal / (2.0 * alpha.sin()) / gear.module;
        let h_fl = rack.dedendum_factor - rack.root_radius_factor * (1.0 - alpha.sin()) + infeed;
        let z_min = 2.0 * (h_fl - gear.profile_shift) / alpha.sin().powi(2);
        if f64::from(gear.teeth) < z_min {
            return Err(Error::out_of_range(
                format!("{name}.teeth"),
                gear.teeth,
                format!(
                    ">= {} (undercut limit for profile_shift {})",
                    z_min.ceil(),
                    gear.profile_shift
                ),
            ));
        }
        // Tip rounding: its centre (radius R_tip − r, on the involute offset by r/g towards the tooth
        // centre, cf. eq 8) must stay on its own half of the tooth, and on the involute above the base
        // circle.
        let r = gear.tip_rounding_radius;
        let fits = |r: f64| {
            let rc = gear.tip_radius - r;
            rc > gear.base_radius && gear.half_tooth_angle_at(rc) - r / gear.base_radius >= 0.0
        };
        if !fits(r) {
            let (mut lo, mut hi) = (0.0, r);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if fits(mid) {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let which = if name == "pinion" {
                "the pinion"
            } else {
                "the gear"
            };
            return Err(Error::out_of_range(
                "geometry.tip_rounding_radius_mm",
                r / MM,
                format!(
                    "(0, {:.4}] (the largest rounding the tip of {which} can hold)",
                    lo / MM
                ),
            ));
        }
        // A rim of at least one module between the root circle and the shaft seat.
        let max_shaft = gear.root_radius - gear.module;
        check(&format!("{name}.shaft_radius_mm"), params.shaft_radius / MM).within(
            0.0,
            max_shaft / MM,
            true,
            false,
        )?;
    }
    let eps = pair.contact_ratio();
    if eps.is_nan() || eps < 1.0 {
        return Err(Error::out_of_range(
            "geometry (contact ratio)",
            format!("{eps:.4}"),
            ">= 1: the teeth must overlap in mesh (raise the addendum, teeth or lower the pressure angle)",
        ));
    }
    Ok(())
}
