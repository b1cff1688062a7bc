//! The parameter editor: every field of [`Params`] with its unit, validated before it is applied.
//!
//! The editor works on a draft copy. Each frame the draft is validated; an invalid field is
//! marked red with the reason and the draft cannot be applied, so the solver only ever sees
//! valid parameters. Values are shown in engineering units (mm, deg, GPa…) and stored in SI.

use crate::config::parameter_table::{Kind, ParamSpec, Section};
use crate::error::FieldError;
use crate::params::Params;
use eframe::egui;
use std::path::Path;

/// Problems with `params`: (config key, explanation); empty when valid.
///
/// The same validation as a configuration file ([`crate::config::validate`]: ranges per field,
/// then the feasibility of the pair), then the geometry build the solver starts with. Each
/// problem is listed under the key it names, so the panel can mark that field.
pub fn validate(params: &Params) -> Vec<(String, String)> {
    let as_pair = |e: &FieldError| (field_key(&e.field), e.to_string());
    let problems = crate::config::problems(params);
    if !problems.is_empty() {
        return problems.iter().map(as_pair).collect();
    }
    let pair = crate::geometry::GearPair::new(params);
    match crate::contact::MeshKinematics::new(&pair) {
        Ok(_) => Vec::new(),
        Err(e) => vec![(error_key(&e), e.report())],
    }
}

/// The panel field a problem belongs to: the table key it starts with (`geometry (contact
/// ratio)` → `geometry`), so that derived problems mark the section at least.
fn field_key(field: &str) -> String {
    let head = field.split([' ', '(']).next().unwrap_or(field);
    head.to_string()
}

fn error_key(e: &crate::Error) -> String {
    match e {
        crate::Error::FieldOutOfRange { field, .. } => field_key(field),
        _ => "geometry".to_string(),
    }
}

/// Loads parameters from a configuration file (TOML, units in the keys).
pub fn load_toml(path: &Path) -> Result<Params, String> {
    crate::config::load(path).map_err(|e| e.report())
}

/// Saves parameters as a configuration file (TOML, units in the keys), atomically
/// ([`crate::output::write_text_atomically`]), so a failed save leaves no half file.
pub fn save_toml(path: &Path, params: &Params) -> Result<(), String> {
    let text = crate::config::to_toml(params).map_err(|e| e.report())?;
    crate::output::write_text_atomically(path, &text)
        .map(|_| ())
        .map_err(|e| e.report())
}

/// The editor's state.
pub struct ParamsPanel {
    pub draft: Params,
    pub errors: Vec<(String, String)>,
    pub file: String,
    pub file_message: Option<(bool, String)>,
    /// Text being edited in the list and path fields (by key), and the problems of texts that
    /// could not be read (never applied).
    texts: std::collections::HashMap<&'static str, String>,
    text_errors: Vec<(String, String)>,
    /// The per-tooth list open in its table window (config key).
    table_open: Option<&'static str>,
    /// The file dialog open for a path field (its config key), until it answers.
    picking: Option<(&'static str, Picking)>,
}

/// Where a file dialog's answer arrives: on the desktop the chosen path, from the thread that
/// waits on the desktop's dialog (`None`: cancelled, or no dialog available); in a browser the
/// chosen file's name and text.
#[cfg(not(target_arch = "wasm32"))]
type Picking = std::sync::mpsc::Receiver<Option<std::path::PathBuf>>;
#[cfg(target_arch = "wasm32")]
type Picking = super::browser::FilePicker;

impl ParamsPanel {
    pub fn new(params: &Params) -> Self {
        Self {
            draft: *params,
            errors: validate(params),
            file: "gearscope.toml".into(),
            file_message: None,
            texts: Default::default(),
            text_errors: Vec::new(),
            table_open: None,
            picking: None,
        }
    }

    /// Draws the editor; returns parameters to apply when the user asks and they are valid.
    pub fn ui(&mut self, ui: &mut egui::Ui, applied: &Params) -> Option<Params> {
        let mut changed = self.preset_row(ui, applied);
        changed |= self.section_grids(ui);
        changed |= self.tooth_table(ui.ctx());
        changed |= self.take_picked_file();
        if changed {
            self.errors = validate(&self.draft);
            self.errors.extend(self.text_errors.iter().cloned());
        }
        self.show_errors(ui);
        let apply = self.apply_row(ui, applied);
        ui.separator();
        // In a browser the explorer offers the browser's file dialog and a download instead.
        #[cfg(not(target_arch = "wasm32"))]
        self.file_rows(ui, applied);
        self.show_file_message(ui);
        apply
    }

    /// The row of "Paper preset (Table 1)" and "Revert"; returns whether the draft changed.
    fn preset_row(&mut self, ui: &mut egui::Ui, applied: &Params) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            if ui
                .button("Paper preset (Table 1)")
                .on_hover_text("Vedmar & Andersson (2003), Table 1")
                .clicked()
            {
                self.draft = Params::default();
                self.texts.clear();
                self.text_errors.clear();
                changed = true;
            }
            if ui
                .button("Revert")
                .on_hover_text("Back to the parameters in use")
                .clicked()
            {
                self.draft = *applied;
                self.texts.clear();
                self.text_errors.clear();
                changed = true;
            }
        });
        changed
    }

    /// One collapsing grid per section of the parameter table, each marked for the browser
    /// page's driver; returns whether the draft changed.
    fn section_grids(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        for section in Section::ALL {
            let header = egui::CollapsingHeader::new(section.title())
                .default_open(section == Section::Geometry)
                .show(ui, |ui| {
                    egui::Grid::new(("params", section.name()))
                        .num_columns(3)
                        .striped(true)
                        .show(ui, |ui| {
                            for spec in section.parameters() {
                                changed |= self.field_row(ui, spec);
                            }
                        });
                })
                .header_response;
            super::marks::mark(
                ui.ctx(),
                &super::marks::section(section.name()),
                header.rect,
            );
        }
        changed
    }

    /// The problems that keep the draft from being applied, if any.
    fn show_errors(&self, ui: &mut egui::Ui) {
        if !self.errors.is_empty() {
            ui.colored_label(
                egui::Color32::from_rgb(235, 90, 90),
                "Not applied — fix first:",
            );
            for (_, msg) in &self.errors {
                ui.colored_label(egui::Color32::from_rgb(235, 120, 120), format!("• {msg}"));
            }
        }
    }

    /// The "Apply" button (enabled for a valid, edited draft); returns the draft when clicked.
    fn apply_row(&self, ui: &mut egui::Ui, applied: &Params) -> Option<Params> {
        let mut apply = None;
        let dirty = self.draft != *applied;
        ui.horizontal(|ui| {
            let ok = self.errors.is_empty() && dirty;
            let button = ui
                .add_enabled(ok, egui::Button::new("Apply"))
                .on_disabled_hover_text(if dirty {
                    "invalid values are never applied"
                } else {
                    "nothing changed"
                });
            super::marks::mark(ui.ctx(), super::marks::APPLY_PARAMS, button.rect);
            if button.clicked() {
                apply = Some(self.draft);
            }
            if dirty {
                ui.label("(edited)");
            }
        });
        apply
    }

    /// The configuration file's path and its "Load" and "Save" buttons (the desktop only).
    #[cfg(not(target_arch = "wasm32"))]
    fn file_rows(&mut self, ui: &mut egui::Ui, applied: &Params) {
        ui.horizontal(|ui| {
            let label = ui.label("TOML");
            ui.text_edit_singleline(&mut self.file)
                .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            if ui.button("Load").clicked() {
                match load_toml(Path::new(&self.file)) {
                    Ok(p) => {
                        self.draft = p;
                        self.texts.clear();
                        self.text_errors.clear();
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
    }

    /// The last load or save's outcome, green or red.
    fn show_file_message(&self, ui: &mut egui::Ui) {
        if let Some((ok, msg)) = &self.file_message {
            let c = if *ok {
                egui::Color32::from_rgb(120, 200, 120)
            } else {
                egui::Color32::from_rgb(235, 110, 110)
            };
            ui.colored_label(c, msg);
        }
    }
}

impl ParamsPanel {
    /// One row of the grid: label (hover: the config key and its doc), editor, unit. A field
    /// with a problem is outlined red, the reason on hover. Returns whether the draft changed.
    fn field_row(&mut self, ui: &mut egui::Ui, spec: &ParamSpec) -> bool {
        let error = self
            .errors
            .iter()
            .find(|(k, _)| k == spec.key)
            .map(|(_, m)| m.clone());
        let label = ui
            .label(spec.label)
            .on_hover_text(format!("{}: {}", spec.key, spec.doc));
        let mut changed = false;
        let mut resp = match spec.kind {
            Kind::Choice(names) => {
                let mut index = spec.shown(&self.draft) as usize;
                let before = index;
                let resp = egui::ComboBox::from_id_salt(spec.key)
                    .selected_text(names.get(index).copied().unwrap_or("?"))
                    .show_ui(ui, |ui| {
                        for (i, name) in names.iter().enumerate() {
                            ui.selectable_value(&mut index, i, *name);
                        }
                    })
                    .response
                    .labelled_by(label.id);
                if index != before {
                    spec.set_shown(&mut self.draft, index as f64);
                    changed = true;
                }
                resp
            }
            Kind::Integer | Kind::Real => {
                let integer = spec.kind == Kind::Integer;
                let mut shown = spec.shown(&self.draft);
                let speed = drag_speed(shown, integer);
                let mut dv = egui::DragValue::new(&mut shown).speed(speed);
                dv = if integer {
                    dv.fixed_decimals(0)
                } else {
                    dv.max_decimals(6)
                };
                let resp = ui.add(dv).labelled_by(label.id);
                if resp.changed() {
                    spec.set_shown(&mut self.draft, shown);
                    changed = true;
                }
                resp
            }
            Kind::ToothList(_) | Kind::Path(_) => {
                let (resp, edited) = self.text_field(ui, spec, label.id);
                changed |= edited;
                resp
            }
        };
        if let Some(msg) = &error {
            resp = resp.on_hover_text(msg);
            ui.painter().rect_stroke(
                resp.rect.expand(1.0),
                2.0,
                egui::Stroke::new(1.5, egui::Color32::from_rgb(235, 70, 70)),
                egui::StrokeKind::Outside,
            );
        }
        ui.label(spec.unit);
        ui.end_row();
        changed
    }
}

impl ParamsPanel {
    /// A list (comma-separated values in the key's unit) or path field: applied to the draft
    /// when it reads, else listed as a problem of its key. Returns the response and whether
    /// the draft (or the problems) changed.
    fn text_field(
        &mut self,
        ui: &mut egui::Ui,
        spec: &ParamSpec,
        label: egui::Id,
    ) -> (egui::Response, bool) {
        let shown = match spec.kind {
            Kind::Path(access) => (access.get)(&self.draft).path().to_string(),
            _ => {
                let v = spec.toml_value(&self.draft);
                v.trim_start_matches('[').trim_end_matches(']').to_string()
            }
        };
        let buf = self.texts.entry(spec.key).or_insert(shown);
        let (resp, table, browse) = ui
            .horizontal(|ui| {
                // Room for the button after the field within the panel's width (the default
                // width of a text field pushed it past the panel's edge). The row must stay
                // narrower than the room it has, or the panel grows to it frame after frame: the
                // button's text, its padding and the spacing before it, with a margin.
                let style = ui.style();
                let button = 2.0 * style.spacing.button_padding.x
                    + style.spacing.item_spacing.x
                    + 8.0 * egui::TextStyle::Button.resolve(style).size;
                let width = (ui.available_width() - button).max(80.0);
                let resp = ui
                    .add(egui::TextEdit::singleline(buf).desired_width(width))
                    .labelled_by(label);
                let (table, browse) = match spec.kind {
                    Kind::ToothList(_) => (
                        ui.small_button("table")
                            .on_hover_text("edit the list tooth by tooth")
                            .clicked(),
                        false,
                    ),
                    _ => {
                        let browse = ui
                            .small_button("browse")
                            .on_hover_text("choose the CSV file in a file dialog");
                        super::marks::mark(ui.ctx(), &super::marks::browse(spec.key), browse.rect);
                        (false, browse.clicked())
                    }
                };
                (resp, table, browse)
            })
            .inner;
        if table {
            self.table_open = Some(spec.key);
        }
        let commit = match spec.kind {
            Kind::Path(_) => resp.lost_focus(),
            _ => resp.changed(),
        };
        let text = buf.trim().to_string();
        if browse {
            self.open_file_dialog(ui.ctx(), spec.key);
        }
        if !commit {
            return (resp, false);
        }
        self.commit_text(spec, &text);
        (resp, true)
    }
}

impl ParamsPanel {
    /// Sets a list or path field from its text, or lists the text's problem under its key.
    fn commit_text(&mut self, spec: &ParamSpec, text: &str) {
        let text = text.to_string();
        let result = match spec.kind {
            Kind::Path(access) => crate::config::read_profile_deviation(spec, &text, None)
                .map(|m| (access.set)(&mut self.draft, m))
                .map_err(|e| e.to_string()),
            Kind::ToothList(access) => {
                let values: Result<Vec<f64>, _> = text
                    .split(',')
                    .map(str::trim)
                    .filter(|t| !t.is_empty())
                    .map(|t| t.parse::<f64>().map(|v| spec.conversion.to_si(v)))
                    .collect();
                match values {
                    Ok(v) if (access.set)(&mut self.draft, &v) => Ok(()),
                    _ => Err(format!(
                        "{} = {text} is not a list of numbers: {}",
                        spec.key,
                        spec.allowed(&self.draft)
                    )),
                }
            }
            _ => Ok(()),
        };
        self.text_errors.retain(|(k, _)| k != spec.key);
        if let Err(msg) = result {
            self.text_errors.push((spec.key.to_string(), msg));
        }
    }

    /// What a path field's file dialog answers: the chosen file's path, read as if typed.
    pub fn file_chosen(&mut self, key: &str, path: &Path) {
        let Some(spec) = crate::config::parameter_table::spec(key) else {
            return;
        };
        let text = path.display().to_string();
        self.texts.insert(spec.key, text.clone());
        self.commit_text(spec, &text);
        self.errors = validate(&self.draft);
        self.errors.extend(self.text_errors.iter().cloned());
    }

    /// Opens the desktop's file dialog for the path field `key`, on a thread of its own (the
    /// dialog blocks until answered; the UI keeps drawing).
    #[cfg(not(target_arch = "wasm32"))]
    fn open_file_dialog(&mut self, ctx: &egui::Context, key: &'static str) {
        let (tx, rx) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        let start = self
            .texts
            .get(key)
            .and_then(|t| Path::new(t).parent().map(Path::to_path_buf))
            .filter(|d| d.is_dir());
        let spawned = std::thread::Builder::new()
            .name("file dialog".into())
            .spawn(move || {
                let mut dialog = rfd::FileDialog::new().add_filter("profile CSV", &["csv"]);
                if let Some(dir) = start {
                    dialog = dialog.set_directory(dir);
                }
                let _ = tx.send(dialog.pick_file());
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => self.picking = Some((key, rx)),
            Err(e) => self.file_message = Some((false, format!("no file dialog: {e}"))),
        }
    }

    /// Opens the browser's file dialog for the path field `key`.
    #[cfg(target_arch = "wasm32")]
    fn open_file_dialog(&mut self, ctx: &egui::Context, key: &'static str) {
        let picker = super::browser::FilePicker::default();
        let ctx = ctx.clone();
        match picker.open(".csv", move || ctx.request_repaint()) {
            Ok(()) => self.picking = Some((key, picker)),
            Err(e) => self.file_message = Some((false, e)),
        }
    }

    /// Applies the open file dialog's answer once it has come; returns whether it did.
    #[cfg(not(target_arch = "wasm32"))]
    fn take_picked_file(&mut self) -> bool {
        let Some((key, rx)) = &self.picking else {
            return false;
        };
        let key = *key;
        match rx.try_recv() {
            Err(std::sync::mpsc::TryRecvError::Empty) => false,
            Ok(Some(path)) => {
                self.picking = None;
                self.file_chosen(key, &path);
                true
            }
            Ok(None) | Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.picking = None;
                self.file_message = Some((
                    false,
                    "no file chosen (where the desktop has no XDG file-chooser portal, type the path)"
                        .into(),
                ));
                false
            }
        }
    }

    /// Applies the browser's chosen file (read as text there) once it has come.
    #[cfg(target_arch = "wasm32")]
    fn take_picked_file(&mut self) -> bool {
        let Some((key, picker)) = &self.picking else {
            return false;
        };
        let key = *key;
        let Some(picked) = picker.take() else {
            return false;
        };
        self.picking = None;
        let Some(spec) = crate::config::parameter_table::spec(key) else {
            return false;
        };
        let Kind::Path(access) = spec.kind else {
            return false;
        };
        self.text_errors.retain(|(k, _)| k != key);
        match picked.map_err(|e| e).and_then(|(name, text)| {
            crate::config::profile_from_text(spec, &name, &text)
                .map(|m| (name, m))
                .map_err(|e| e.to_string())
        }) {
            Ok((name, m)) => {
                (access.set)(&mut self.draft, m);
                self.texts.insert(spec.key, name);
            }
            Err(msg) => self.text_errors.push((key.to_string(), msg)),
        }
        true
    }

    /// The open per-tooth list as a table (one value per tooth, numbered as the solver numbers
    /// the teeth, from 0), in a window; the list is set on the draft as it is edited, and then
    /// validated as any field. Returns whether the draft changed.
    fn tooth_table(&mut self, ctx: &egui::Context) -> bool {
        let Some(key) = self.table_open else {
            return false;
        };
        let Some((spec, access)) =
            crate::config::parameter_table::spec(key).and_then(|s| match s.kind {
                Kind::ToothList(a) => Some((s, a)),
                _ => None,
            })
        else {
            self.table_open = None;
            return false;
        };
        let teeth = (access.teeth)(&self.draft) as usize;
        let mut values: Vec<f64> = (access.get)(&self.draft)
            .iter()
            .map(|&v| spec.conversion.from_si(v))
            .collect();
        let (mut open, mut changed) = (true, false);
        egui::Window::new(format!("{} [{}]", spec.label, spec.unit))
            .id(egui::Id::unique(("tooth table", key)))
            .open(&mut open)
            .resizable(true)
            .show(ctx, |ui| {
                ui.label(format!("{key}: one value per tooth, {teeth} teeth"));
                ui.horizontal(|ui| {
                    if values.len() != teeth
                        && ui
                            .button(format!("{teeth} values"))
                            .on_hover_text("pads with 0 or drops the values past the last tooth")
                            .clicked()
                    {
                        values.resize(teeth, 0.0);
                        changed = true;
                    }
                    if !values.is_empty() && ui.button("no list").clicked() {
                        values.clear();
                        changed = true;
                    }
                });
                if !values.is_empty() && values.len() != teeth {
                    ui.colored_label(
                        egui::Color32::from_rgb(235, 110, 110),
                        format!("{} values for {teeth} teeth", values.len()),
                    );
                }
                egui::ScrollArea::vertical()
                    .max_height(320.0)
                    .show(ui, |ui| {
                        egui::Grid::new(("tooth table grid", key))
                            .striped(true)
                            .show(ui, |ui| {
                                for (k, v) in values.iter_mut().enumerate() {
                                    let label = ui.label(format!("tooth {k}"));
                                    changed |= ui
                                        .add(egui::DragValue::new(v).speed(0.1).max_decimals(6))
                                        .labelled_by(label.id)
                                        .changed();
                                    ui.label(spec.unit);
                                    ui.end_row();
                                }
                            });
                    });
            });
        if !open {
            self.table_open = None;
        }
        if !changed {
            return false;
        }
        let si: Vec<f64> = values.iter().map(|&v| spec.conversion.to_si(v)).collect();
        self.text_errors.retain(|(k, _)| k != key);
        if !(access.set)(&mut self.draft, &si) {
            self.text_errors.push((
                key.to_string(),
                format!("{key}: {} values: {}", si.len(), spec.allowed(&self.draft)),
            ));
        }
        // The row's text shows the edited list.
        self.texts.remove(key);
        true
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
    fn every_panel_field_is_a_config_key_and_every_config_key_has_a_field() {
        // The panel draws `Section::parameters()`; the config file reads `parameter_table::spec`. Both
        // lists must be the same set of keys, and each key must be one the config file takes.
        let panel: Vec<&str> = Section::ALL
            .iter()
            .flat_map(|s| s.parameters())
            .map(|s| s.key)
            .collect();
        let config_keys: Vec<&str> = crate::config::parameter_table::PARAMETERS
            .iter()
            .map(|s| s.key)
            .collect();
        assert_eq!(panel, config_keys);
        let written = crate::config::to_toml(&Params::default()).unwrap();
        let table: toml::Table = written.parse().unwrap();
        for key in panel {
            let mut parts = key.split('.');
            let mut node = &table[parts.next().unwrap()];
            for part in parts {
                node = node
                    .get(part)
                    .unwrap_or_else(|| panic!("{key} not in the saved file"));
            }
        }
    }

    #[test]
    fn every_problem_of_a_draft_is_listed_under_its_key() {
        let mut p = Params::default();
        p.geometry.module = -5e-3;
        p.mesh.friction_coefficient = 2.0;
        let keys: Vec<String> = validate(&p).into_iter().map(|(k, _)| k).collect();
        assert!(keys.contains(&"geometry.module_mm".to_string()), "{keys:?}");
        assert!(
            keys.contains(&"mesh.friction_coefficient".to_string()),
            "{keys:?}"
        );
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
