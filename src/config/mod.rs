//! TOML configuration (engineering units in the key names) → validated SI [`crate::Params`].
//!
//! The file has one table per [`Section`] (`[geometry]`, `[pinion]`, …); every key carries its
//! unit (`_mm`, `_deg`, `_gpa`, `_n_per_m`, …). A key that is left out takes the paper's value
//! (Table 1). Keys, units, ranges and defaults all come from [`crate::config::parameter_table`]; the
//! preset `assets/presets/vedmar_andersson_2003.toml` is [`to_toml`] of the defaults (a test
//! keeps it so).
//!
//! [`parse`] and [`apply_overrides`] report every problem at once ([`Error::InvalidFields`]):
//! unknown keys and sections (with the nearest known one), values of the wrong type, values out
//! of range (each with its key, the value as written and the allowed range in the key's unit),
//! and the feasibility of the pair as a whole ([`validate`]). A check whose bound follows from
//! other fields (a backlash within half the module, the pair's undercut limit) is made when
//! those fields are themselves valid, so one bad module is reported once.

pub mod input_file;
pub mod limits;
pub mod parameter_table;

use crate::error::{FieldError, FieldProblem};
use crate::geometry::{GearGeometry, GearPair};
use crate::params::{GearParams, Params};
use crate::{Error, Result};
use parameter_table::{Kind, ParamSpec, Section, PARAMETERS};
use std::path::Path;

/// The paper's parameter set as the preset file, embedded so the binary works from any directory.
pub const PAPER_PRESET_TOML: &str = include_str!("../../assets/presets/vedmar_andersson_2003.toml");

/// The largest input file (config, CSV) read [bytes]: far above any real config, far below
/// what could strain memory.
pub const MAX_INPUT_FILE_BYTES: u64 = 4 * 1024 * 1024;

/// Parses a configuration from TOML text and validates it. Keys left out take the paper's
/// values. Every problem is reported at once.
pub fn parse(text: &str) -> Result<Params> {
    parse_in(text, None)
}

/// [`parse`] for a file in the folder `base`: a relative `profile_deviation_csv` path is read
/// from there (from the working directory when `base` is None).
pub fn parse_in(text: &str, base: Option<&Path>) -> Result<Params> {
    let user: toml::Table = toml::from_str(text).map_err(|e| Error::ConfigSyntax {
        source: Box::new(e),
    })?;
    let mut params = Params::default();
    let mut reading = Reading::default();
    apply_table(&mut params, &user, base, &mut reading);
    for (section, gear) in [("pinion", &mut params.pinion), ("gear", &mut params.gear)] {
        let given = user
            .get(section)
            .and_then(|t| t.as_table())
            .is_some_and(|t| t.contains_key("shaft_radius_mm"));
        let derived = default_shaft_radius(&params.geometry, gear);
        // Only from a valid module and tooth count; a bad one is reported under its own key.
        if !given && derived.is_finite() && derived > 0.0 {
            gear.shaft_radius = derived;
        }
    }
    reading.finish(params)
}

/// What reading a file's tables or `--set` overrides gave: the keys that cannot be used
/// (unknown, a value of the wrong type), and the text of each value read, as the user wrote it.
#[derive(Default)]
struct Reading {
    errors: Vec<FieldError>,
    written: Vec<(&'static str, String)>,
}

impl Reading {
    /// `params`, or every problem at once: the keys that could not be read, and the range and
    /// feasibility problems of what was read ([`problems`]; a check that follows from a key
    /// that could not be read is not made), each bad value echoed as the user wrote it.
    fn finish(self, params: Params) -> Result<Params> {
        let Reading {
            mut errors,
            written,
        } = self;
        let unread: Vec<&str> = errors
            .iter()
            .filter_map(|e| parameter_table::spec(&e.field))
            .map(|s| s.key)
            .collect();
        errors.extend(problems_given(&params, &unread));
        for e in &mut errors {
            let range = matches!(
                e.problem,
                FieldProblem::OutOfRange | FieldProblem::NoAdmissibleValue
            );
            match written.iter().rev().find(|(key, _)| *key == e.field) {
                Some((_, text)) if range => e.value = text.clone(),
                _ => {}
            }
        }
        if errors.is_empty() {
            Ok(params)
        } else {
            Err(Error::InvalidFields { errors })
        }
    }
}

/// Sets every key of `user` on `params`; the keys that cannot be used (unknown, wrong type, an
/// integer that is not whole) go to `reading` — ranges are checked afterwards, on the whole set.
fn apply_table(
    params: &mut Params,
    user: &toml::Table,
    base: Option<&Path>,
    reading: &mut Reading,
) {
    for (section_name, value) in user {
        let Some(section) = Section::ALL.iter().find(|s| s.name() == section_name) else {
            reading.errors.push(outside_sections(section_name, value));
            continue;
        };
        let Some(keys) = value.as_table() else {
            reading.errors.push(FieldError::wrong_form(
                section_name.clone(),
                value.to_string(),
                format!("a table: a line [{section_name}], its keys below it"),
            ));
            continue;
        };
        apply_keys(params, *section, section_name, keys, base, reading);
    }
}

/// A top-level item of a file that is no section: a key written above every section header,
/// or an unknown section (with the nearest section, or the nearest key for a plain value).
fn outside_sections(name: &str, value: &toml::Value) -> FieldError {
    let home: Vec<String> = PARAMETERS
        .iter()
        .filter(|s| s.name() == name)
        .map(|s| format!("[{}]", s.section.name()))
        .collect();
    if !home.is_empty() {
        return FieldError::key(
            name,
            "a key outside any section",
            format!(
                "it is a key of {}: write it below that line",
                home.join(" or ")
            ),
            None,
        );
    }
    if value.is_table() {
        FieldError::key(
            format!("[{name}]"),
            "unknown section",
            format!("the sections are {}", section_list()),
            parameter_table::nearest_section(name).map(|s| format!("[{}]", s.name())),
        )
    } else {
        FieldError::key(
            name,
            "unknown key outside any section",
            format!("keys stand below a section line, one of {}", section_list()),
            parameter_table::nearest_key(None, name).map(String::from),
        )
    }
}

/// Sets the keys of the table `prefix` (`pinion`, `pinion.modification`) of `section`; a
/// sub-table whose keys belong to the section (`[pinion.modification]`) is read in turn.
fn apply_keys(
    params: &mut Params,
    section: Section,
    prefix: &str,
    keys: &toml::Table,
    base: Option<&Path>,
    reading: &mut Reading,
) {
    for (name, value) in keys {
        let key = format!("{prefix}.{name}");
        match (parameter_table::spec(&key), value) {
            (Some(spec), _) => match apply_value(params, spec, value, base) {
                Ok(()) => reading
                    .written
                    .extend(written_text(spec, value).map(|t| (spec.key, t))),
                Err(e) => reading.errors.push(e),
            },
            (None, toml::Value::Table(sub))
                if section
                    .parameters()
                    .any(|s| s.key.starts_with(&format!("{key}."))) =>
            {
                apply_keys(params, section, &key, sub, base, reading)
            }
            (None, _) => reading.errors.push(unknown_key(key, section, value)),
        }
    }
}

/// A number read from a file as a message echoes it: the number the user wrote, in the key's
/// unit (not converted to SI and back); None for lists, choices and paths.
fn written_text(spec: &ParamSpec, value: &toml::Value) -> Option<String> {
    match (spec.kind, value) {
        (Kind::Real | Kind::Integer, toml::Value::Integer(i)) => Some(i.to_string()),
        (Kind::Real, toml::Value::Float(f)) => Some(spec.format_shown(*f)),
        _ => None,
    }
}

/// The key `key` (`section.name`) of a file's `section` that the table does not have, with the
/// section's keys and the nearest key (or sub-table, for a table).
fn unknown_key(key: String, section: Section, value: &toml::Value) -> FieldError {
    let name = key.split_once('.').map_or(key.as_str(), |(_, n)| n);
    let suggestion = match value {
        toml::Value::Table(_) => {
            parameter_table::nearest_table(section, name).map(|t| format!("[{t}]"))
        }
        _ => parameter_table::nearest_key(Some(section), name).map(String::from),
    };
    FieldError::key(
        key,
        "unknown key",
        format!("[{}] has the keys {}", section.name(), key_list(section)),
        suggestion,
    )
}

/// The key of a `--set KEY=VALUE` that the table does not have: an unknown key of a section,
/// or an unknown section, with the nearest key.
fn unknown_set_key(key: &str) -> FieldError {
    let field = format!("--set {key}");
    let (section_name, name) = key.split_once('.').unwrap_or((key, ""));
    if let Some(section) = Section::ALL.iter().find(|s| s.name() == section_name) {
        return FieldError::key(
            field,
            "unknown key",
            format!("[{section_name}] has the keys {}", key_list(*section)),
            parameter_table::nearest_key(Some(*section), name).map(String::from),
        );
    }
    let suggestion = match parameter_table::nearest_section(section_name) {
        Some(section) => parameter_table::spec(&format!("{}.{name}", section.name()))
            .map(|s| s.key)
            .or_else(|| parameter_table::nearest_key(Some(section), name)),
        None => parameter_table::nearest_key(None, if name.is_empty() { key } else { name }),
    };
    FieldError::key(
        field,
        "unknown section",
        format!("the sections are {}", section_list()),
        suggestion.map(String::from),
    )
}

/// Reads a measured profile deviation CSV for the key `spec` (the path as written, relative to
/// `base` when given): an empty path clears it.
pub fn read_profile_deviation(
    spec: &ParamSpec,
    written: &str,
    base: Option<&Path>,
) -> Result<crate::geometry::modification::MeasuredProfile, FieldError> {
    use crate::geometry::modification::MeasuredProfile;
    if written.is_empty() {
        return Ok(MeasuredProfile::default());
    }
    let bad = |why: String| {
        FieldError::out_of_range(spec.key, parameter_table::toml_string(written), why)
    };
    let path = Path::new(written);
    let full = match base {
        Some(b) if path.is_relative() => b.join(path),
        _ => path.to_path_buf(),
    };
    let text =
        read_input_file(&full).map_err(|e| bad(format!("a readable file ({})", e.report())))?;
    profile_from_text(spec, written, &text)
}

/// A measured profile deviation from the text of its CSV file, named `written` (a path, or in a
/// browser the chosen file's name); errors name `spec`'s key.
pub fn profile_from_text(
    spec: &ParamSpec,
    written: &str,
    text: &str,
) -> Result<crate::geometry::modification::MeasuredProfile, FieldError> {
    use crate::geometry::modification::{parse_profile_csv, MeasuredProfile};
    let bad = |why: String| {
        FieldError::out_of_range(
            spec.key,
            parameter_table::toml_string(written),
            format!("a profile CSV with {why}"),
        )
    };
    let samples = parse_profile_csv(text).map_err(bad)?;
    MeasuredProfile::new(written, &samples).map_err(bad)
}

/// Sets one key from its TOML value (in the key's unit).
fn apply_value(
    params: &mut Params,
    spec: &ParamSpec,
    value: &toml::Value,
    base: Option<&Path>,
) -> Result<(), FieldError> {
    let form = |how: String| FieldError::wrong_form(spec.key, value.to_string(), how);
    let range = |p: &Params| FieldError::out_of_range(spec.key, value.to_string(), spec.allowed(p));
    let shown = match (spec.kind, value) {
        (Kind::Path(access), toml::Value::String(s)) => {
            let profile = read_profile_deviation(spec, s, base)?;
            (access.set)(params, profile);
            return Ok(());
        }
        (Kind::ToothList(access), toml::Value::Array(items)) => {
            let mut values = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    toml::Value::Float(f) => values.push(spec.conversion.to_si(*f)),
                    toml::Value::Integer(i) => values.push(spec.conversion.to_si(*i as f64)),
                    _ => return Err(form(how_to_write(spec, params, None))),
                }
            }
            if !(access.set)(params, &values) {
                return Err(range(params));
            }
            return Ok(());
        }
        (Kind::Choice(names), toml::Value::String(s)) => names
            .iter()
            .position(|n| n == s)
            .ok_or_else(|| range(params))?
            as f64,
        (Kind::Integer, toml::Value::Integer(i)) => {
            let v = *i as f64;
            // Out-of-range whole numbers are refused here, before they are stored in an
            // unsigned field (which would show a clamped value in the message).
            if !spec.accepts(&Params::default(), v) {
                return Err(range(params));
            }
            v
        }
        (Kind::Real, toml::Value::Float(f)) => *f,
        (Kind::Real, toml::Value::Integer(i)) => *i as f64,
        (_, toml::Value::Float(f)) => return Err(form(how_to_write(spec, params, Some(*f)))),
        _ => return Err(form(how_to_write(spec, params, None))),
    };
    spec.set_shown(params, shown);
    Ok(())
}

/// How a value of `spec` is written, for a value of the wrong type (`written`: the number
/// given, for a whole number written with a point or an exponent, `2e1`).
fn how_to_write(spec: &ParamSpec, p: &Params, written: Option<f64>) -> String {
    let allowed = spec.allowed(p);
    match spec.kind {
        Kind::Integer => {
            let example = written
                .filter(|f| f.is_finite() && f.fract() == 0.0 && f.abs() < 1e15)
                .map_or_else(|| spec.default_text(), |f| format!("{}", f as i64));
            format!(
                "a whole number without a point or exponent, e.g. {example}, in {}",
                allowed.trim_end_matches(", a whole number")
            )
        }
        Kind::Real => format!("a number in {allowed}"),
        Kind::ToothList(_) => format!("a list of numbers: {allowed}"),
        Kind::Path(_) => format!("a quoted path: {allowed}"),
        Kind::Choice(_) => allowed,
    }
}

/// The shaft seat radius of a gear whose config leaves `shaft_radius_mm` out: 0.3 × the
/// reference pitch radius r = m z / 2 (the paper's 15 mm for z = 20, m = 5 mm; a solid body
/// that scales with the gear, so that a large gear is not clamped on a thin shaft whose twist
/// would dominate the mesh stiffness), at most 3/4 of the rim radius r_f − m for small tooth
/// counts.
pub fn default_shaft_radius(
    geometry: &crate::params::PairGeometryParams,
    gear: &crate::params::GearParams,
) -> f64 {
    let m = geometry.module;
    let r = m * f64::from(gear.teeth) / 2.0;
    let r_root = r - (geometry.rack.dedendum_factor - gear.profile_shift) * m;
    (0.3 * r).min(0.75 * (r_root - m))
}

fn section_list() -> String {
    let names: Vec<String> = Section::ALL
        .iter()
        .map(|s| format!("[{}]", s.name()))
        .collect();
    names.join(", ")
}

fn key_list(section: Section) -> String {
    let names: Vec<&str> = section.parameters().map(|s| s.name()).collect();
    names.join(", ")
}

/// Reads a text input file (a config, a CSV): only a regular file (a link is followed), read
/// no further than [`MAX_INPUT_FILE_BYTES`] whatever size it reports; a special file, a
/// directory, a larger file or one that is not UTF-8 text is refused by name.
pub fn read_input_file(path: &Path) -> Result<String> {
    let refuse = |reason: String| Error::InputFile {
        path: path.display().to_string(),
        reason,
    };
    let bytes =
        input_file::read_bounded(path, MAX_INPUT_FILE_BYTES).map_err(|e| refuse(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| {
        refuse(format!(
            "not UTF-8 text (byte {} is not)",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Reads, parses and validates a configuration file; errors name the file.
pub fn load(path: &Path) -> Result<Params> {
    let text = read_input_file(path)?;
    parse_in(&text, path.parent()).map_err(|e| Error::InFile {
        path: path.display().to_string(),
        source: Box::new(e),
    })
}

/// Loads and validates a configuration file, or returns the paper's parameters when `path` is `None`.
pub fn load_or_default(path: Option<&Path>) -> Result<Params> {
    match path {
        None => Ok(Params::default()),
        Some(p) => load(p),
    }
}

/// Applies `KEY=VALUE` overrides (config keys, the value in the key's unit, as in the file:
/// `mesh.friction_coefficient=0.1`, `material.plane_model=plane_stress`) and validates the
/// result; every problem is reported at once, each under its key, the value as written.
pub fn apply_overrides(params: &Params, overrides: &[String]) -> Result<Params> {
    let mut out = *params;
    let mut reading = Reading::default();
    for text in overrides {
        if let Err(e) = apply_override(&mut out, text, &mut reading.written) {
            reading.errors.push(e);
        }
    }
    // A shaft seat that followed the gear's size (left out of the file) follows it still.
    let keys: Vec<&str> = overrides
        .iter()
        .filter_map(|o| o.split_once('=').map(|(k, _)| k.trim()))
        .collect();
    for (name, base, gear) in [
        ("pinion", &params.pinion, &mut out.pinion),
        ("gear", &params.gear, &mut out.gear),
    ] {
        let derived = base.shaft_radius == default_shaft_radius(&params.geometry, base);
        let scaled = default_shaft_radius(&out.geometry, gear);
        let given = keys.contains(&format!("{name}.shaft_radius_mm").as_str());
        if derived && !given && scaled.is_finite() && scaled > 0.0 {
            gear.shaft_radius = scaled;
        }
    }
    reading.finish(out)
}

/// Applies one `--set KEY=VALUE` to `out`; the value as written goes to `written`. One line:
/// a newline or other control character is refused (the value is read as TOML, where a
/// newline would start a line of its own).
fn apply_override(
    out: &mut Params,
    text: &str,
    written: &mut Vec<(&'static str, String)>,
) -> Result<(), FieldError> {
    if text.chars().any(char::is_control) {
        return Err(FieldError::wrong_form(
            format!("--set {text}"),
            "",
            "one line KEY=VALUE, without a newline or other control character",
        ));
    }
    let Some((key, value)) = text.split_once('=') else {
        return Err(FieldError::wrong_form(
            format!("--set {text}"),
            "",
            "KEY=VALUE with a config key (`gearscope parameters` lists them)",
        ));
    };
    let (key, value) = (key.trim(), value.trim());
    let spec = parameter_table::spec(key).ok_or_else(|| unknown_set_key(key))?;
    let as_written = |e: FieldError| FieldError {
        field: spec.key.to_string(),
        value: value.to_string(),
        ..e
    };
    // The value is read as TOML (a number, a list), a choice or path as a quoted or bare name.
    let parsed = match spec.kind {
        Kind::Choice(_) | Kind::Path(_) => {
            Some(toml::Value::String(value.trim_matches('"').to_string()))
        }
        _ => toml_value(value),
    };
    let Some(parsed) = parsed else {
        return Err(as_written(FieldError::wrong_form(
            "",
            "",
            how_to_write(spec, out, None),
        )));
    };
    apply_value(out, spec, &parsed, None).map_err(as_written)?;
    written.push((spec.key, value.to_string()));
    Ok(())
}

/// `text` read as one TOML value; None when it is not one.
fn toml_value(text: &str) -> Option<toml::Value> {
    let mut table: toml::Table = format!("v = {text}").parse().ok()?;
    let value = table.remove("v")?;
    table.is_empty().then_some(value)
}

/// The parameters as a configuration file (engineering units, a comment per key from the
/// parameter table), e.g. to save from the explorer.
pub fn to_toml(params: &Params) -> Result<String> {
    let mut out = String::from(
        "# gearscope configuration. Units are part of every key; a key left out takes the\n\
         # paper's value (Vedmar & Andersson 2003, Table 1). Written by gearscope from its\n\
         # parameter table (`gearscope parameters --markdown` lists keys, units and ranges).\n",
    );
    for section in Section::ALL {
        out.push_str(&format!("\n[{}]  # {}\n", section.name(), section.doc()));
        // Keys of sub-tables (`modification.tip_relief_um`) follow under their own header.
        let mut table = String::new();
        for spec in section.parameters() {
            let (sub, name) = match spec.name().rsplit_once('.') {
                Some((sub, name)) => (sub, name),
                None => ("", spec.name()),
            };
            if sub != table {
                out.push_str(&format!("\n[{}.{sub}]\n", section.name()));
                table = sub.to_string();
            }
            let line = format!("{name} = {}", spec.toml_value(params));
            out.push_str(&format!("{line:<40} # {}\n", spec.doc));
        }
    }
    Ok(out)
}

/// Every problem of `params` at once: each field's range (a derived end when the fields it
/// follows from are valid), then the feasibility of the pair (each check when the fields it
/// follows from are valid). Empty when valid.
pub fn problems(p: &Params) -> Vec<FieldError> {
    problems_given(p, &[])
}

/// [`problems`] beside the keys `unread` that could not be read: those are not checked, nor is
/// anything that follows from them.
fn problems_given(p: &Params, unread: &[&str]) -> Vec<FieldError> {
    let mut errors = parameter_table::field_errors_given(p, unread);
    let mut bad: Vec<&str> = unread.to_vec();
    bad.extend(
        errors
            .iter()
            .filter_map(|e| parameter_table::spec(&e.field))
            .map(|s| s.key),
    );
    errors.extend(geometry_problems(p, &bad));
    errors
}

/// Validates every field of `params`, and the geometric feasibility of the pair: no undercut,
/// room for the tip rounding, a rim under the teeth, contact ratio ≥ 1.
///
/// Errors name each field by its config key (`pinion.teeth`, `geometry.module_mm`) with its
/// value and the allowed range in that key's unit, all of them at once.
pub fn validate(p: &Params) -> Result<()> {
    let errors = problems(p);
    if errors.is_empty() {
        Ok(())
    } else {
        Err(Error::InvalidFields { errors })
    }
}

const MM: f64 = 1e-3;

/// Feasibility of the rack-generated pair, each check made when the fields it follows from
/// are valid (none of them in `bad`).
fn geometry_problems(p: &Params, bad: &[&str]) -> Vec<FieldError> {
    let valid = |key: &str| !bad.contains(&key);
    let mut errors = Vec::new();
    relief_problems(p, &valid, &mut errors);
    if !parameter_table::PAIR_KEYS.iter().all(|k| valid(k)) {
        return errors;
    }
    let pair = GearPair::new(p);
    measured_profile_problems(&pair, p, &mut errors);
    for (name, gear, params) in [
        ("pinion", &pair.pinion, &p.pinion),
        ("gear", &pair.gear, &p.gear),
    ] {
        undercut_problem(p, name, gear, &mut errors);
        tip_rounding_problem(name, gear, &mut errors);
        if valid(&format!("{name}.shaft_radius_mm")) {
            rim_problem(name, gear, params, &mut errors);
        }
    }
    contact_ratio_problem(&pair, &mut errors);
    errors
}

/// A tip or root relief with an amount needs a positive roll length.
fn relief_problems(p: &Params, valid: &dyn Fn(&str) -> bool, errors: &mut Vec<FieldError>) {
    for (name, m) in [
        ("pinion", &p.pinion.modification),
        ("gear", &p.gear.modification),
    ] {
        for (what, relief) in [("tip", &m.tip_relief), ("root", &m.root_relief)] {
            let amount = format!("{name}.modification.{what}_relief_um");
            let length = format!("{name}.modification.{what}_relief_roll_length_mm");
            if valid(&amount)
                && valid(&length)
                && relief.amount > 0.0
                && relief.roll_length.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            {
                errors.push(FieldError::out_of_range(
                    length,
                    limits::fmt_significant(relief.roll_length / MM),
                    format!("> 0 when {amount} > 0 (the relief needs a length)"),
                ));
            }
        }
    }
}

/// A measured profile's samples must name places on the flank, from the base circle (ρ = 0)
/// to the tip circle, ρ_a = √(r_a² − r_b²), and deviations within ±1000 µm (the bound of every
/// modification); the file's reader checks what it can on its own, with the line. The error
/// names the file, the data row and the column.
fn measured_profile_problems(pair: &GearPair, p: &Params, errors: &mut Vec<FieldError>) {
    use crate::params::modification::{MAX_PROFILE_DEVIATION, MAX_PROFILE_DEVIATION_UM};
    for (name, gear, m) in [
        ("pinion", &pair.pinion, &p.pinion.modification),
        ("gear", &pair.gear, &p.gear.modification),
    ] {
        let profile = &m.measured_profile;
        let tip = (gear.tip_radius.powi(2) - gear.base_radius.powi(2)).sqrt();
        if profile.is_empty() || !tip.is_finite() {
            continue;
        }
        let (roll, deviation) = profile.samples();
        let bad_roll = roll.iter().position(|&r| !(0.0..=tip).contains(&r));
        let bad_deviation = deviation
            .iter()
            .position(|d| !(-MAX_PROFILE_DEVIATION..=MAX_PROFILE_DEVIATION).contains(d));
        let allowed = match (bad_roll, bad_deviation) {
            (Some(row), _) => format!(
                "roll_length_mm within [0, {}] mm, from the base circle to the tip circle \
                 (data row {}, column roll_length_mm: {} mm)",
                limits::fmt_number(round_down(tip / MM)),
                row + 1,
                limits::fmt_number(roll[row] / MM)
            ),
            (None, Some(row)) => format!(
                "deviation_um within [-{MAX_PROFILE_DEVIATION_UM}, {MAX_PROFILE_DEVIATION_UM}] µm \
                 (data row {}, column deviation_um: {} µm)",
                row + 1,
                limits::fmt_number(deviation[row] / 1e-6)
            ),
            (None, None) => continue,
        };
        errors.push(FieldError::out_of_range(
            format!("{name}.modification.profile_deviation_csv"),
            parameter_table::toml_string(profile.path()),
            allowed,
        ));
    }
}

/// `v` rounded down to 4 decimals (a bound shown that is itself inside the range).
fn round_down(v: f64) -> f64 {
    (v * 1e4).floor() / 1e4
}

/// Undercut: the end of the rack's straight flank, h_fl = h_f* − ρ_f*(1 − sin α) (plus the
/// thinning infeed) above the shifted reference line, must not pass the interference point:
/// z ≥ 2 (h_fl − x) / sin² α.
fn undercut_problem(p: &Params, name: &str, gear: &GearGeometry, errors: &mut Vec<FieldError>) {
    let alpha = p.geometry.pressure_angle;
    let rack = &p.geometry.rack;
    let infeed = gear.thinning_normal / (2.0 * alpha.sin()) / gear.module;
    let h_fl = rack.dedendum_factor - rack.root_radius_factor * (1.0 - alpha.sin()) + infeed;
    let z_min = 2.0 * (h_fl - gear.profile_shift) / alpha.sin().powi(2);
    if f64::from(gear.teeth) < z_min {
        errors.push(FieldError::out_of_range(
            format!("{name}.teeth"),
            gear.teeth.to_string(),
            format!(
                ">= {} (undercut limit for profile_shift {})",
                z_min.ceil(),
                gear.profile_shift
            ),
        ));
    }
}

/// Tip rounding: its centre (radius R_tip − r, on the involute offset by r/g towards the tooth
/// centre, cf. eq 8) must stay on its own half of the tooth, and on the involute above the base
/// circle. Reported once, with the largest rounding the tip can hold (bisection), or, where the
/// tip holds none (pointed), the fields that make it so.
fn tip_rounding_problem(name: &str, gear: &GearGeometry, errors: &mut Vec<FieldError>) {
    const KEY: &str = "geometry.tip_rounding_radius_mm";
    let r = gear.tip_rounding_radius;
    let fits = |r: f64| {
        let rc = gear.tip_radius - r;
        rc > gear.base_radius && gear.half_tooth_angle_at(rc) - r / gear.base_radius >= 0.0
    };
    if fits(r) || errors.iter().any(|e| e.field == KEY) {
        return;
    }
    let (mut lo, mut hi) = (0.0, r);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            lo = mid
        } else {
            hi = mid
        }
    }
    let value = limits::fmt_significant(r / MM);
    errors.push(if lo > 0.0 {
        FieldError::out_of_range(
            KEY,
            value,
            format!(
                "(0, {}] (the largest rounding the tip of the {name} can hold)",
                limits::fmt_number(limits::round_inward(lo / MM, false))
            ),
        )
    } else {
        FieldError::no_admissible_value(
            KEY,
            value,
            format!(
                "the tip of the {name} holds no rounding (it is pointed, or inside the base \
                 circle); it follows from {name}.teeth, {name}.profile_shift, \
                 geometry.rack_addendum_factor, geometry.pressure_angle_deg and \
                 geometry.normal_backlash_mm: change one of those"
            ),
        )
    });
}

/// A rim of at least one module between the root circle and the shaft seat.
fn rim_problem(name: &str, gear: &GearGeometry, params: &GearParams, errors: &mut Vec<FieldError>) {
    let max_shaft = (gear.root_radius - gear.module) / MM;
    let shaft = params.shaft_radius / MM;
    if shaft > 0.0 && shaft <= max_shaft {
        return;
    }
    let field = format!("{name}.shaft_radius_mm");
    let value = limits::fmt_significant(shaft);
    errors.push(if max_shaft > 0.0 {
        FieldError::out_of_range(
            field,
            value,
            format!(
                "(0, {}] (root radius less one module: a rim under the teeth)",
                limits::fmt_number(limits::round_inward(max_shaft, false))
            ),
        )
    } else {
        FieldError::no_admissible_value(
            field,
            value,
            format!(
                "the root radius less one module (a rim under the teeth) is {} mm; it follows \
                 from {name}.teeth, {name}.profile_shift, geometry.rack_dedendum_factor and \
                 geometry.normal_backlash_mm: change one of those",
                limits::fmt_number(limits::round_inward(max_shaft, false))
            ),
        )
    });
}

/// The contact ratio must be at least 1.
fn contact_ratio_problem(pair: &GearPair, errors: &mut Vec<FieldError>) {
    let eps = pair.contact_ratio();
    if eps.is_nan() || eps < 1.0 {
        let value = if eps.is_finite() {
            format!("{eps:.4}")
        } else {
            "none (a tip circle lies inside its base circle)".to_string()
        };
        errors.push(FieldError::out_of_range(
            "geometry (contact ratio)",
            value,
            ">= 1: the teeth must overlap in mesh (raise the addendum, teeth or lower the \
             pressure angle)",
        ));
    }
}
