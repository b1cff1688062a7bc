//! TOML configuration (engineering units in the key names) → validated SI [`crate::Params`].
//!
//! The file has one table per [`Section`] (`[geometry]`, `[pinion]`, …); every key carries its
//! unit (`_mm`, `_deg`, `_gpa`, `_n_per_m`, …). A key that is left out takes the paper's value
//! (Table 1). Keys, units, ranges and defaults all come from [`crate::config::parameter_table`]; the
//! preset `assets/presets/vedmar_andersson_2003.toml` is [`to_toml`] of the defaults (a test
//! keeps it so).
//!
//! [`parse`] reports every problem of a file at once ([`Error::InvalidFields`]): unknown keys,
//! values of the wrong type, values out of range (each with its key, value and the allowed
//! range in the key's unit); when every field is in range, [`validate`] goes on to check the
//! feasibility of the pair as a whole.

pub mod input_file;
pub mod limits;
pub mod parameter_table;

use crate::error::FieldError;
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
    let mut errors = apply_table(&mut params, &user, base);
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
    if errors.is_empty() {
        return validate(&params).map(|()| params);
    }
    // Range errors of the fields that were read, beside the key and type errors.
    let range_errors: Vec<FieldError> = parameter_table::field_errors(&params)
        .into_iter()
        .filter(|e| !errors.iter().any(|o| o.field == e.field))
        .collect();
    errors.extend(range_errors);
    Err(Error::InvalidFields { errors })
}

/// Sets every key of `user` on `params`; returns the keys that cannot be used (unknown, wrong
/// type, an integer that is not whole) — ranges are checked afterwards, on the whole set.
fn apply_table(params: &mut Params, user: &toml::Table, base: Option<&Path>) -> Vec<FieldError> {
    let mut errors = Vec::new();
    for (section_name, value) in user {
        let Some(section) = Section::ALL.iter().find(|s| s.name() == section_name) else {
            // A key written above every section header belongs to its section.
            let home: Vec<String> = PARAMETERS
                .iter()
                .filter(|s| s.name() == section_name)
                .map(|s| format!("[{}]", s.section.name()))
                .collect();
            errors.push(if home.is_empty() {
                FieldError {
                    field: section_name.clone(),
                    value: "(unknown section)".into(),
                    allowed: format!("one of the sections {}", section_list()),
                }
            } else {
                FieldError {
                    field: section_name.clone(),
                    value: format!("{value} (outside any section)"),
                    allowed: format!("a key of {}: write it below that line", home.join(" or ")),
                }
            });
            continue;
        };
        let Some(keys) = value.as_table() else {
            errors.push(FieldError {
                field: section_name.clone(),
                value: value.type_str().into(),
                allowed: format!("a table ([{section_name}])"),
            });
            continue;
        };
        apply_keys(params, *section, section_name, keys, base, &mut errors);
    }
    errors
}

/// Sets the keys of the table `prefix` (`pinion`, `pinion.modification`) of `section`; a
/// sub-table whose keys belong to the section (`[pinion.modification]`) is read in turn.
fn apply_keys(
    params: &mut Params,
    section: Section,
    prefix: &str,
    keys: &toml::Table,
    base: Option<&Path>,
    errors: &mut Vec<FieldError>,
) {
    for (name, value) in keys {
        let key = format!("{prefix}.{name}");
        match (parameter_table::spec(&key), value) {
            (Some(spec), _) => {
                if let Err(e) = apply_value(params, spec, value, base) {
                    errors.push(e);
                }
            }
            (None, toml::Value::Table(sub))
                if section
                    .parameters()
                    .any(|s| s.key.starts_with(&format!("{key}."))) =>
            {
                apply_keys(params, section, &key, sub, base, errors)
            }
            (None, _) => errors.push(FieldError {
                field: key,
                value: "(unknown key)".into(),
                allowed: format!("one of the keys {}", key_list(section)),
            }),
        }
    }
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
    let bad = |why: String| FieldError {
        field: spec.key.to_string(),
        value: parameter_table::toml_string(written),
        allowed: why,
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
    let bad = |why: String| FieldError {
        field: spec.key.to_string(),
        value: parameter_table::toml_string(written),
        allowed: format!("a profile CSV with {why}"),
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
    let wrong = |what: &str| FieldError {
        field: spec.key.to_string(),
        value: value.to_string(),
        allowed: what.to_string(),
    };
    let shown = match (spec.kind, value) {
        (Kind::Path(access), toml::Value::String(s)) => {
            let profile = read_profile_deviation(spec, s, base)?;
            (access.set)(params, profile);
            return Ok(());
        }
        (Kind::Path(_), _) => {
            return Err(wrong(&format!("a quoted path: {}", spec.allowed(params))))
        }
        (Kind::ToothList(access), toml::Value::Array(items)) => {
            let mut values = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    toml::Value::Float(f) => values.push(spec.conversion.to_si(*f)),
                    toml::Value::Integer(i) => values.push(spec.conversion.to_si(*i as f64)),
                    _ => {
                        return Err(wrong(&format!(
                            "a list of numbers: {}",
                            spec.allowed(params)
                        )))
                    }
                }
            }
            if !(access.set)(params, &values) {
                return Err(wrong(&spec.allowed(params)));
            }
            return Ok(());
        }
        (Kind::ToothList(_), _) => {
            return Err(wrong(&format!(
                "a list of numbers: {}",
                spec.allowed(params)
            )))
        }
        (Kind::Choice(names), toml::Value::String(s)) => names
            .iter()
            .position(|n| n == s)
            .ok_or_else(|| wrong(&spec.allowed(params)))?
            as f64,
        (Kind::Choice(_), _) => return Err(wrong(&spec.allowed(params))),
        (Kind::Integer, toml::Value::Integer(i)) => {
            let v = *i as f64;
            // Out-of-range whole numbers are refused here, before they are stored in an
            // unsigned field (which would show a clamped value in the message).
            if !spec.accepts(&Params::default(), v) {
                return Err(wrong(&spec.allowed(params)));
            }
            v
        }
        (Kind::Integer, _) => {
            return Err(wrong(&format!("a whole number, {}", spec.allowed(params))))
        }
        (Kind::Real, toml::Value::Float(f)) => *f,
        (Kind::Real, toml::Value::Integer(i)) => *i as f64,
        (Kind::Real, _) => return Err(wrong(&format!("a number, {}", spec.allowed(params)))),
    };
    spec.set_shown(params, shown);
    Ok(())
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
/// result; every problem is reported at once, each under the override as written.
pub fn apply_overrides(params: &Params, overrides: &[String]) -> Result<Params> {
    let mut out = *params;
    let mut errors = Vec::new();
    for text in overrides {
        let bad = |allowed: String| FieldError {
            field: format!("--set {text}"),
            value: text
                .split_once('=')
                .map_or("", |(_, v)| v)
                .trim()
                .to_string(),
            allowed,
        };
        let Some((key, value)) = text.split_once('=') else {
            errors.push(bad("KEY=VALUE with a config key".into()));
            continue;
        };
        let Some(spec) = parameter_table::spec(key.trim()) else {
            errors.push(bad(format!(
                "a config key: {}",
                PARAMETERS
                    .iter()
                    .map(|s| s.key)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
            continue;
        };
        // The value is read as TOML (a number, or a quoted or bare choice name).
        let value = value.trim();
        let parsed = match spec.kind {
            Kind::Choice(_) | Kind::Path(_) => {
                Ok(toml::Value::String(value.trim_matches('"').to_string()))
            }
            _ => format!("v = {value}")
                .parse::<toml::Table>()
                .map(|mut t| t.remove("v").unwrap_or(toml::Value::Boolean(false))),
        };
        match parsed {
            Ok(v) => {
                if let Err(mut e) = apply_value(&mut out, spec, &v, None) {
                    e.field = spec.key.to_string();
                    errors.push(e);
                }
            }
            Err(_) => errors.push(bad(spec.allowed(params))),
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
    if errors.is_empty() {
        validate(&out).map(|()| out)
    } else {
        Err(Error::InvalidFields { errors })
    }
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

/// Every problem of `params` at once: each field's range, then (when those all hold) the
/// feasibility of the pair. Empty when valid.
pub fn problems(p: &Params) -> Vec<FieldError> {
    let errors = parameter_table::field_errors(p);
    if errors.is_empty() {
        geometry_problems(p)
    } else {
        errors
    }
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

/// Feasibility of the rack-generated pair (run after the per-field checks).
fn geometry_problems(p: &Params) -> Vec<FieldError> {
    let pair = GearPair::new(p);
    let mut errors = Vec::new();
    relief_problems(p, &mut errors);
    measured_profile_problems(&pair, p, &mut errors);
    for (name, gear, params) in [
        ("pinion", &pair.pinion, &p.pinion),
        ("gear", &pair.gear, &p.gear),
    ] {
        undercut_problem(p, name, gear, &mut errors);
        tip_rounding_problem(name, gear, &mut errors);
        rim_problem(name, gear, params, &mut errors);
    }
    contact_ratio_problem(&pair, &mut errors);
    errors
}

/// A tip or root relief with an amount needs a positive roll length.
fn relief_problems(p: &Params, errors: &mut Vec<FieldError>) {
    for (name, m) in [
        ("pinion", &p.pinion.modification),
        ("gear", &p.gear.modification),
    ] {
        for (what, relief) in [("tip", &m.tip_relief), ("root", &m.root_relief)] {
            if relief.amount > 0.0
                && relief.roll_length.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            {
                errors.push(FieldError {
                    field: format!("{name}.modification.{what}_relief_roll_length_mm"),
                    value: limits::fmt_number(relief.roll_length / MM),
                    allowed: format!(
                        "> 0 when {name}.modification.{what}_relief_um > 0 (the relief needs a length)"
                    ),
                });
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
        errors.push(FieldError {
            field: format!("{name}.modification.profile_deviation_csv"),
            value: parameter_table::toml_string(profile.path()),
            allowed,
        });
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
        errors.push(FieldError {
            field: format!("{name}.teeth"),
            value: gear.teeth.to_string(),
            allowed: format!(
                ">= {} (undercut limit for profile_shift {})",
                z_min.ceil(),
                gear.profile_shift
            ),
        });
    }
}

/// Tip rounding: its centre (radius R_tip − r, on the involute offset by r/g towards the tooth
/// centre, cf. eq 8) must stay on its own half of the tooth, and on the involute above the base
/// circle. Reported once, with the largest rounding the tip can hold (bisection).
fn tip_rounding_problem(name: &str, gear: &GearGeometry, errors: &mut Vec<FieldError>) {
    let r = gear.tip_rounding_radius;
    let fits = |r: f64| {
        let rc = gear.tip_radius - r;
        rc > gear.base_radius && gear.half_tooth_angle_at(rc) - r / gear.base_radius >= 0.0
    };
    if !fits(r)
        && !errors
            .iter()
            .any(|e| e.field == "geometry.tip_rounding_radius_mm")
    {
        let (mut lo, mut hi) = (0.0, r);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                lo = mid
            } else {
                hi = mid
            }
        }
        errors.push(FieldError {
            field: "geometry.tip_rounding_radius_mm".into(),
            value: limits::fmt_number(r / MM),
            allowed: format!(
                "(0, {:.4}] (the largest rounding the tip of the {name} can hold)",
                lo / MM
            ),
        });
    }
}

/// A rim of at least one module between the root circle and the shaft seat.
fn rim_problem(name: &str, gear: &GearGeometry, params: &GearParams, errors: &mut Vec<FieldError>) {
    let max_shaft = (gear.root_radius - gear.module) / MM;
    let shaft = params.shaft_radius / MM;
    if !(shaft > 0.0 && shaft <= max_shaft) {
        errors.push(FieldError {
            field: format!("{name}.shaft_radius_mm"),
            value: limits::fmt_number(shaft),
            allowed: format!(
                "(0, {}] (root radius less one module: a rim under the teeth)",
                limits::fmt_number(max_shaft)
            ),
        });
    }
}

/// The contact ratio must be at least 1.
fn contact_ratio_problem(pair: &GearPair, errors: &mut Vec<FieldError>) {
    let eps = pair.contact_ratio();
    if eps.is_nan() || eps < 1.0 {
        errors.push(FieldError {
            field: "geometry (contact ratio)".into(),
            value: format!("{eps:.4}"),
            allowed: ">= 1: the teeth must overlap in mesh (raise the addendum, teeth or lower \
                      the pressure angle)"
                .into(),
        });
    }
}
