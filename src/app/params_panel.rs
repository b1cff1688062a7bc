//! The parameter editor: every field of [`Params`] with its unit, validated before it is applied.
//!
//! The editor works on a draft copy. Each frame the draft is validated; an invalid field is
//! marked red with the reason and the draft cannot be applied, so the solver only ever sees
//! valid parameters. Values are shown in engineering units (mm, deg, GPa…) and stored in SI.

use crate::params::{Params, PlaneModel};
use eframe::egui;
use std::path::Path;

/// One editable scalar of [`Params`].
pub struct Field {
    /// Dotted name, as in the configuration and in validation messages.
    pub key: &'static str,
    pub label: &'static str,
    /// Unit shown (after scaling by `scale`).
    pub unit: &'static str,
    /// Shown value = SI value × scale.
    pub scale: f64,
    pub get: fn(&Params) -> f64,
    pub set: fn(&mut Params, f64),
    /// Whole numbers only (tooth counts).
    pub integer: bool,
}

macro_rules! field {
    ($key:literal, $label:literal, $unit:literal, $scale:expr, $($path:ident).+) => {
        Field {
            key: $key,
            label: $label,
            unit: $unit,
            scale: $scale,
            get: |p| p.$($path).+,
            set: |p, v| p.$($path).+ = v,
            integer: false,
        }
    };
}

/// Every scalar field, grouped as in [`Params`].
pub fn fields() -> Vec<(&'static str, Vec<Field>)> {
    let deg = 180.0 / std::f64::consts::PI;
    let teeth = |key, label, get: fn(&Params) -> f64, set: fn(&mut Params, f64)| Field {
        key,
        label,
        unit: "",
        scale: 1.0,
        get,
        set,
        integer: true,
    };
    let gear = |who: &'static str| -> Vec<Field> {
        let pinion = who == "pinion";
        macro_rules! g {
            ($f:ident) => {
                if pinion {
                    (|p: &Params| p.pinion.$f) as fn(&Params) -> f64
                } else {
                    (|p: &Params| p.gear.$f) as fn(&Params) -> f64
                }
            };
        }
        macro_rules! s {
            ($f:ident) => {
                if pinion {
                    (|p: &mut Params, v: f64| p.pinion.$f = v) as fn(&mut Params, f64)
                } else {
                    (|p: &mut Params, v: f64| p.gear.$f = v) as fn(&mut Params, f64)
                }
            };
        }
        let k = |name: &'static str| -> &'static str {
            match (pinion, name) {
                (true, "teeth") => "pinion.teeth",
                (true, "x") => "pinion.profile_shift",
                (true, "J") => "pinion.inertia_kg_m2",
                (true, "m") => "pinion.mass_kg",
                (true, "c") => "pinion.bearing_stiffness_n_per_m",
                (true, "d") => "pinion.bearing_damping_n_s_per_m",
                (true, "shaft") => "pinion.shaft_radius_mm",
                (false, "teeth") => "gear.teeth",
                (false, "x") => "gear.profile_shift",
                (false, "J") => "gear.inertia_kg_m2",
                (false, "m") => "gear.mass_kg",
                (false, "c") => "gear.bearing_stiffness_n_per_m",
                (false, "d") => "gear.bearing_damping_n_s_per_m",
                _ => "gear.shaft_radius_mm",
            }
        };
        vec![
            teeth(
                k("teeth"),
                "teeth z",
                if pinion {
                    |p: &Params| f64::from(p.pinion.teeth)
                } else {
                    |p: &Params| f64::from(p.gear.teeth)
                },
                if pinion {
                    |p: &mut Params, v: f64| p.pinion.teeth = v.round().clamp(0.0, 1e6) as u32
                } else {
                    |p: &mut Params, v: f64| p.gear.teeth = v.round().clamp(0.0, 1e6) as u32
                },
            ),
            Field {
                key: k("x"),
                label: "profile shift x",
                unit: "",
                scale: 1.0,
                get: g!(profile_shift),
                set: s!(profile_shift),
                integer: false,
            },
            Field {
                key: k("J"),
                label: "inertia J",
                unit: "kg m²",
                scale: 1.0,
                get: g!(inertia),
                set: s!(inertia),
                integer: false,
            },
            Field {
                key: k("m"),
                label: "mass",
                unit: "kg",
                scale: 1.0,
                get: g!(mass),
                set: s!(mass),
                integer: false,
            },
            Field {
                key: k("c"),
                label: "bearing stiffness c",
                unit: "N/m",
                scale: 1.0,
                get: g!(bearing_stiffness),
                set: s!(bearing_stiffness),
                integer: false,
            },
            Field {
                key: k("d"),
                label: "bearing damping d",
                unit: "N s/m",
                scale: 1.0,
                get: g!(bearing_damping),
                set: s!(bearing_damping),
                integer: false,
            },
            Field {
                key: k("shaft"),
                label: "shaft seat radius",
                unit: "mm",
                scale: 1e3,
                get: g!(shaft_radius),
                set: s!(shaft_radius),
                integer: false,
            },
        ]
    };
    vec![
        (
            "Geometry",
            vec![
                field!("geometry.module_mm", "module m", "mm", 1e3, geometry.module),
                field!(
                    "geometry.pressure_angle_deg",
                    "pressure angle α",
                    "°",
                    deg,
                    geometry.pressure_angle
                ),
                field!(
                    "geometry.face_width_mm",
                    "face width L",
                    "mm",
                    1e3,
                    geometry.face_width
                ),
                field!(
                    "geometry.tip_rounding_radius_mm",
                    "tip rounding r",
                    "mm",
                    1e3,
                    geometry.tip_rounding_radius
                ),
                field!(
                    "geometry.normal_backlash_mm",
                    "normal backlash j_n",
                    "mm",
                    1e3,
                    geometry.normal_backlash
                ),
                field!(
                    "geometry.rack_addendum_factor",
                    "rack addendum h_a*",
                    "",
                    1.0,
                    geometry.rack.addendum_factor
                ),
                field!(
                    "geometry.rack_dedendum_factor",
                    "rack dedendum h_f*",
                    "",
                    1.0,
                    geometry.rack.dedendum_factor
                ),
                field!(
                    "geometry.rack_root_radius_factor",
                    "rack root radius ρ_f*",
                    "",
                    1.0,
                    geometry.rack.root_radius_factor
                ),
            ],
        ),
        ("Pinion", gear("pinion")),
        ("Gear", gear("gear")),
        (
            "Material",
            vec![
                field!(
                    "material.youngs_modulus_gpa",
                    "Young's modulus E",
                    "GPa",
                    1e-9,
                    material.youngs_modulus
                ),
                field!(
                    "material.poisson_ratio",
                    "Poisson's ratio ν",
                    "",
                    1.0,
                    material.poisson_ratio
                ),
            ],
        ),
        (
            "Drive",
            vec![
                field!(
                    "drive.input_inertia_kg_m2",
                    "input inertia J₁",
                    "kg m²",
                    1.0,
                    drive.input_inertia
                ),
                field!(
                    "drive.output_inertia_kg_m2",
                    "output inertia J₂",
                    "kg m²",
                    1.0,
                    drive.output_inertia
                ),
                field!(
                    "drive.input_stiffness_n_m_per_rad",
                    "input shaft c₁",
                    "N m/rad",
                    1.0,
                    drive.input_stiffness
                ),
                field!(
                    "drive.output_stiffness_n_m_per_rad",
                    "output shaft c₂",
                    "N m/rad",
                    1.0,
                    drive.output_stiffness
                ),
                field!(
                    "drive.input_damping_n_m_s_per_rad",
                    "input damping d₁",
                    "N m s/rad",
                    1.0,
                    drive.input_damping
                ),
                field!(
                    "drive.output_damping_n_m_s_per_rad",
                    "output damping d₂",
                    "N m s/rad",
                    1.0,
                    drive.output_damping
                ),
                field!(
                    "drive.brake_torque_n_m",
                    "brake torque M",
                    "N m",
                    1.0,
                    drive.brake_torque
                ),
            ],
        ),
        (
            "Mesh",
            vec![
                field!(
                    "mesh.damping_n_s_per_m",
                    "mesh damping d",
                    "N s/m",
                    1.0,
                    mesh.damping
                ),
                field!(
                    "mesh.friction_coefficient",
                    "friction μ",
                    "",
                    1.0,
                    mesh.friction_coefficient
                ),
            ],
        ),
    ]
}

/// Problems with `params`: (config key, explanation); empty when valid.
///
/// The same validation as a configuration file ([`crate::config::validate`]: ranges per field,
/// then the feasibility of the pair), then the geometry build the solver starts with.
pub fn validate(params: &Params) -> Vec<(String, String)> {
    let key_of = |e: &crate::Error| match e {
        crate::Error::FieldOutOfRange { field, .. } => field.clone(),
        _ => "geometry".to_string(),
    };
    if let Err(e) = crate::config::validate(params) {
        return vec![(key_of(&e), e.to_string())];
    }
    let pair = crate::geometry::GearPair::new(params);
    match crate::contact::MeshKinematics::new(&pair) {
        Ok(_) => Vec::new(),
        Err(e) => vec![(key_of(&e), e.to_string())],
    }
}

/// Loads parameters from a configuration file (TOML, units in the keys).
pub fn load_toml(path: &Path) -> Result<Params, String> {
    crate::config::load(path).map_err(|e| e.to_string())
}

/// Saves parameters as a configuration file (TOML, units in the keys).
pub fn save_toml(path: &Path, params: &Params) -> Result<(), String> {
    let text = crate::config::to_toml(params).map_err(|e| e.to_string())?;
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The editor's state.
pub struct ParamsPanel {
    pub draft: Params,
    pub errors: Vec<(String, String)>,
    pub file: String,
    pub file_message: Option<(bool, String)>,
}

impl ParamsPanel {
    pub fn new(params: &Params) -> Self {
        Self {
            draft: *params,
            errors: validate(params),
            file: "gearscope.toml".into(),
            file_message: None,
        }
    }

    /// Draws the editor; returns parameters to apply when the user asks and they are valid.
    pub fn ui(&mut self, ui: &mut egui::Ui, applied: &Params) -> Option<Params> {
        let mut apply = None;
        let mut changed = false;
        ui.horizontal(|ui| {
            if ui
                .button("Paper preset (Table 1)")
                .on_hover_text("Vedmar & Andersson (2003), Table 1")
                .clicked()
            {
                self.draft = Params::default();
                changed = true;
            }
            if ui
                .button("Revert")
                .on_hover_text("Back to the parameters in use")
                .clicked()
            {
                self.draft = *applied;
                changed = true;
            }
        });
        for (group, list) in fields() {
            egui::CollapsingHeader::new(group)
                .default_open(group == "Geometry")
                .show(ui, |ui| {
                    egui::Grid::new(("params", group))
                        .num_columns(3)
                        .striped(true)
                        .show(ui, |ui| {
                            for f in &list {
                                let error = self
                                    .errors
                                    .iter()
                                    .find(|(k, _)| k == f.key)
                                    .map(|(_, m)| m.clone());
                                let label = ui.label(f.label);
                                let mut shown = (f.get)(&self.draft) * f.scale;
                                let speed = drag_speed(shown, f.integer);
                                let mut dv = egui::DragValue::new(&mut shown).speed(speed);
                                if f.integer {
                                    dv = dv.fixed_decimals(0);
                                } else {
                                    dv = dv.max_decimals(6);
                                }
                                let mut resp = ui.add(dv);
                                if resp.changed() {
                                    (f.set)(&mut self.draft, shown / f.scale);
                                    changed = true;
                                }
                                if let Some(msg) = &error {
                                    resp = resp.on_hover_text(msg);
                                    ui.painter().rect_stroke(
                                        resp.rect.expand(1.0),
                                        2.0,
                                        egui::Stroke::new(
                                            1.5,
                                            egui::Color32::from_rgb(235, 70, 70),
                                        ),
                                        egui::StrokeKind::Outside,
                                    );
                                }
                                label.on_hover_text(f.key);
                                ui.label(f.unit);
                                ui.end_row();
                            }
                            if group == "Material" {
                                ui.label("plane model");
                                egui::ComboBox::from_id_salt("plane_model")
                                    .selected_text(match self.draft.material.plane_model {
                                        PlaneModel::PlaneStrain => "plane strain",
                                        PlaneModel::PlaneStress => "plane stress",
                                    })
                                    .show_ui(ui, |ui| {
                                        changed |= ui
                                            .selectable_value(
                                                &mut self.draft.material.plane_model,
                                                PlaneModel::PlaneStrain,
                                                "plane strain",
                                            )
                                            .changed();
                                        changed |= ui
                                            .selectable_value(
                                                &mut self.draft.material.plane_model,
                                                PlaneModel::PlaneStress,
                                                "plane stress",
                                            )
                                            .changed();
                                    });
                                ui.label("");
                                ui.end_row();
                            }
                        });
                });
        }
        if changed {
            self.errors = validate(&self.draft);
        }
        if !self.errors.is_empty() {
            ui.colored_label(
                egui::Color32::from_rgb(235, 90, 90),
                "Not applied — fix first:",
            );
            for (_, msg) in &self.errors {
                ui.colored_label(egui::Color32::from_rgb(235, 120, 120), format!("• {msg}"));
            }
        }
        let dirty = self.draft != *applied;
        ui.horizontal(|ui| {
            let ok = self.errors.is_empty() && dirty;
            if ui
                .add_enabled(ok, egui::Button::new("Apply"))
                .on_disabled_hover_text(if dirty {
                    "invalid values are never applied"
                } else {
                    "nothing changed"
                })
                .clicked()
            {
                apply = Some(self.draft);
            }
            if dirty {
                ui.label("(edited)");
            }
        });
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("TOML");
            ui.text_edit_singleline(&mut self.file);
        });
        ui.horizontal(|ui| {
            if ui.button("Load").clicked() {
                match load_toml(Path::new(&self.file)) {
                    Ok(p) => {
                        self.draft = p;
                        self.errors = validate(&p);
                        self.file_message =
                            Some((true, format!("loaded {} (press Apply)", self.file)));
                    }
                    Err(e) => self.file_message = Some((false, e)),
                }
            }
            if ui
                .button("Save")
                .on_hover_text("saves the parameters in use")
                .clicked()
            {
                self.file_message = Some(match save_toml(Path::new(&self.file), applied) {
                    Ok(()) => (true, format!("saved {}", self.file)),
                    Err(e) => (false, e),
                });
            }
        });
        if let Some((ok, msg)) = &self.file_message {
            let c = if *ok {
                egui::Color32::from_rgb(120, 200, 120)
            } else {
                egui::Color32::from_rgb(235, 110, 110)
            };
            ui.colored_label(c, msg);
        }
        apply
    }
}

fn drag_speed(v: f64, integer: bool) -> f64 {
    if integer {
        0.1
    } else {
        (v.abs() * 0.005).max(1e-6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_parameters_are_valid() {
        assert!(
            validate(&Params::default()).is_empty(),
            "{:?}",
            validate(&Params::default())
        );
    }

    #[test]
    fn a_negative_module_is_marked_on_its_config_key() {
        let mut p = Params::default();
        p.geometry.module = -5e-3;
        let e = validate(&p);
        assert!(e.iter().any(|(k, _)| k == "geometry.module_mm"), "{e:?}");
    }

    #[test]
    fn every_field_reads_back_what_it_writes() {
        // get ∘ set must be the identity on each field (catches a getter and setter that
        // address different fields).
        for (_, group) in fields() {
            for f in group {
                let mut p = Params::default();
                let v = if f.integer { 23.0 } else { 0.123 };
                (f.set)(&mut p, v);
                assert_eq!((f.get)(&p), v, "{}", f.key);
                assert_ne!(p, Params::default(), "{} changed nothing", f.key);
            }
        }
    }

    #[test]
    fn saved_parameters_load_back_unchanged() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("p.toml");
        let mut p = Params::default();
        p.mesh.friction_coefficient = 0.1;
        save_toml(&path, &p).expect("save");
        assert_eq!(load_toml(&path).expect("load"), p);
    }
}
