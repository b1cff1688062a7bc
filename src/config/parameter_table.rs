//! One description of every user parameter: the single home of its key, label, unit, range,
//! default and accessor.
//!
//! The configuration file ([`crate::config`]: parsing, validation, writing), the explorer's
//! parameter panel, the CLI overrides (`--set KEY=VALUE`, `--mu`) and the parameter table of docs/parameters.md
//! (`gearscope parameters --markdown`) are all generated from [`PARAMETERS`]. A parameter is
//! added here, and nowhere else.
//!
//! Values are *shown* in the key's engineering unit (mm, deg, GPa …) and stored in SI in
//! [`Params`]; [`Conversion`] converts between the two exactly as the config file always did.

use super::limits::{fmt_number, fmt_significant, round_inward};
use crate::error::FieldError;
use crate::params::modification::{MeasuredProfile, ReliefShape, ToothValues, RELIEF_SHAPES};
use crate::params::{Params, PlaneModel};

/// The sections of the configuration file, in file order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Section {
    Geometry,
    Pinion,
    Gear,
    Material,
    Drive,
    Mesh,
    Rating,
}

impl Section {
    /// Every section, in file order.
    pub const ALL: [Section; 7] = [
        Section::Geometry,
        Section::Pinion,
        Section::Gear,
        Section::Material,
        Section::Drive,
        Section::Mesh,
        Section::Rating,
    ];

    /// The TOML table name (`[geometry]`).
    pub fn name(self) -> &'static str {
        match self {
            Section::Geometry => "geometry",
            Section::Pinion => "pinion",
            Section::Gear => "gear",
            Section::Material => "material",
            Section::Drive => "drive",
            Section::Mesh => "mesh",
            Section::Rating => "rating",
        }
    }

    /// The heading shown in the explorer and the docs.
    pub fn title(self) -> &'static str {
        match self {
            Section::Geometry => "Geometry",
            Section::Pinion => "Pinion",
            Section::Gear => "Gear",
            Section::Material => "Material",
            Section::Drive => "Drive",
            Section::Mesh => "Mesh",
            Section::Rating => "Rating (ISO 6336-1)",
        }
    }

    /// What the section holds (a line for the docs and the generated TOML).
    pub fn doc(self) -> &'static str {
        match self {
            Section::Geometry => "shared by both gears",
            Section::Pinion => "the driving gear, its bearing and its finite-element model",
            Section::Gear => "the driven gear, its bearing and its finite-element model",
            Section::Material => "elastic material of both gears",
            Section::Drive => "the external systems of Fig. 3 and the load",
            Section::Mesh => "damping and friction in the tooth contacts",
            Section::Rating => {
                "not in the paper: the ISO 6336-1 rating that `dynamic-factor` and `report` \
                 set beside the simulated dynamic factor"
            }
        }
    }

    /// The parameters of this section, in file order.
    pub fn parameters(self) -> impl Iterator<Item = &'static ParamSpec> {
        PARAMETERS.iter().filter(move |s| s.section == self)
    }
}

/// How a shown value (the key's unit) converts to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Conversion {
    /// SI = shown × factor (mm: 1e-3, GPa: 1e9, none: 1).
    Factor(f64),
    /// SI [rad] = shown [deg] converted by `to_radians`.
    Degrees,
    /// SI = shown / divisor (µm: 1e6; exact round trips where a factor 1e-6 is not).
    Divisor(f64),
}

impl Conversion {
    pub fn to_si(self, shown: f64) -> f64 {
        match self {
            Conversion::Factor(f) => shown * f,
            Conversion::Degrees => shown.to_radians(),
            Conversion::Divisor(d) => shown / d,
        }
    }
    pub fn from_si(self, si: f64) -> f64 {
        match self {
            Conversion::Factor(f) => si / f,
            Conversion::Degrees => si.to_degrees(),
            Conversion::Divisor(d) => si * d,
        }
    }
}

/// What kind of value a parameter takes.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// A real number.
    Real,
    /// A whole number (tooth counts).
    Integer,
    /// One of the listed names; the accessor's value is the index into the list.
    Choice(&'static [&'static str]),
    /// One real number per tooth of a gear (its length must equal that gear's tooth count; an
    /// empty list: none), each in the parameter's range and unit. The scalar accessors are
    /// unused; [`ListAccess`] reads and writes the list.
    ToothList(ListAccess),
    /// The path of a measured profile-deviation CSV file, read at the edge (config, panel);
    /// empty: none. [`PathAccess`] reads and writes what was read.
    Path(PathAccess),
}

impl PartialEq for Kind {
    /// Kinds are equal when they are the same variant (choices: with the same names).
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Kind::Choice(a), Kind::Choice(b)) => a == b,
            _ => std::mem::discriminant(self) == std::mem::discriminant(other),
        }
    }
}

/// Accessors of a per-tooth list (SI values).
#[derive(Debug, Clone, Copy)]
pub struct ListAccess {
    /// The tooth count the list's length must equal.
    pub teeth: fn(&Params) -> u32,
    pub get: fn(&Params) -> &[f64],
    /// Sets the list; false (nothing set) when it is longer than
    /// [`crate::geometry::modification::MAX_LISTED_TEETH`].
    pub set: fn(&mut Params, &[f64]) -> bool,
}

/// Accessors of a measured profile deviation read from a file.
#[derive(Debug, Clone, Copy)]
pub struct PathAccess {
    pub get: fn(&Params) -> &MeasuredProfile,
    pub set: fn(&mut Params, MeasuredProfile),
}

/// One end of an allowed range, in the shown unit.
#[derive(Debug, Clone, Copy)]
pub enum Limit {
    /// No limit at this end (choices only: every number parameter is bounded on both sides).
    None,
    /// A fixed value.
    Fixed(f64),
    /// A value that follows from other parameters, with the reason shown to the user and the
    /// keys of the parameters it follows from (checked only when those are valid themselves).
    Derived(fn(&Params) -> f64, &'static str, &'static [&'static str]),
}

/// One end of a range: the limit and whether it is excluded.
#[derive(Debug, Clone, Copy)]
pub struct Bound {
    pub limit: Limit,
    /// The limit itself is not allowed (`(0, …` rather than `[0, …`).
    pub open: bool,
}

const fn closed(v: f64) -> Bound {
    Bound {
        limit: Limit::Fixed(v),
        open: false,
    }
}

const fn open(v: f64) -> Bound {
    Bound {
        limit: Limit::Fixed(v),
        open: true,
    }
}

const NONE: Bound = Bound {
    limit: Limit::None,
    open: false,
};

impl Bound {
    /// The limit's value for the parameter set `p` (None: unlimited, or a derived limit that
    /// cannot be evaluated because other fields are themselves invalid).
    pub fn value(&self, p: &Params) -> Option<f64> {
        match self.limit {
            Limit::None => None,
            Limit::Fixed(v) => Some(v),
            Limit::Derived(f, ..) => Some(f(p)).filter(|v| v.is_finite()),
        }
    }
}

/// One user parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Config key, `section.name_unit` (`geometry.module_mm`): the name in files, errors and
    /// the panel.
    pub key: &'static str,
    pub section: Section,
    /// Label in the explorer (with the paper's symbol).
    pub label: &'static str,
    /// Unit of the shown value ("" for dimensionless).
    pub unit: &'static str,
    pub conversion: Conversion,
    pub kind: Kind,
    /// Allowed range of the shown value.
    pub min: Bound,
    pub max: Bound,
    /// One line: what it is and where it comes from (the paper's symbol, or "not in the paper").
    pub doc: &'static str,
    /// SI value (a choice: its index).
    pub get: fn(&Params) -> f64,
    /// Sets the SI value (a choice: its index).
    pub set: fn(&mut Params, f64),
    /// The CLI flag that overrides this parameter on the subcommands that take it.
    pub flag: Option<&'static str>,
}

impl ParamSpec {
    /// The key without its section (`module_mm`).
    pub fn name(&self) -> &'static str {
        self.key.split_once('.').map_or(self.key, |(_, name)| name)
    }

    /// The value in the key's unit.
    pub fn shown(&self, p: &Params) -> f64 {
        self.conversion.from_si((self.get)(p))
    }

    /// Sets the value given in the key's unit.
    pub fn set_shown(&self, p: &mut Params, shown: f64) {
        (self.set)(p, self.conversion.to_si(shown))
    }

    /// The default (the paper's Table 1), in the key's unit.
    pub fn default_shown(&self) -> f64 {
        self.shown(&Params::default())
    }

    /// The value as text shows it: a choice's name, a whole number, or a real number to 12
    /// significant digits ([`fmt_significant`]: what the user wrote, not the unit conversion's
    /// last digits).
    pub fn format_shown(&self, shown: f64) -> String {
        match self.kind {
            Kind::Choice(names) => names
                .get(shown as usize)
                .map_or_else(|| fmt_number(shown), |n| (*n).to_string()),
            Kind::Integer => format!("{shown}"),
            Kind::Real | Kind::ToothList(_) | Kind::Path(_) => fmt_significant(shown),
        }
    }

    /// The value in `p` as written in a configuration file: a number, a quoted choice name,
    /// a list of numbers in the key's unit, or a quoted path.
    pub fn toml_value(&self, p: &Params) -> String {
        match self.kind {
            Kind::ToothList(list) => {
                let items: Vec<String> = (list.get)(p)
                    .iter()
                    .map(|v| toml_float(self.conversion.from_si(*v)))
                    .collect();
                format!("[{}]", items.join(", "))
            }
            Kind::Path(path) => toml_string((path.get)(p).path()),
            Kind::Choice(_) => toml_string(&self.format_shown(self.shown(p))),
            Kind::Integer => format!("{}", self.shown(p)),
            Kind::Real => toml_float(self.shown(p)),
        }
    }

    /// The default as the docs show it.
    pub fn default_text(&self) -> String {
        match self.kind {
            Kind::ToothList(_) | Kind::Path(_) => "none".into(),
            _ => self.format_shown(self.default_shown()),
        }
    }

    /// The allowed range in words, in the key's unit, for the parameter set `p`:
    /// `[0, 1)`, `(0, 2.5 (0.5 × module_mm)]`, `one of "plane_strain", "plane_stress"`; when
    /// other fields leave the range empty, why ([`ParamSpec::empty_range`]).
    pub fn allowed(&self, p: &Params) -> String {
        self.allowed_with(p, true)
    }

    /// [`ParamSpec::allowed`]; with `evaluate` false a derived end is named by its reason
    /// alone (the fields it follows from are themselves invalid, so its value means nothing).
    pub fn allowed_with(&self, p: &Params, evaluate: bool) -> String {
        if let Kind::Choice(names) = self.kind {
            let list: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
            return format!("one of {}", list.join(", "));
        }
        if let Kind::Path(_) = self.kind {
            return format!(
                "\"\" (none) or a CSV file of at most {} bytes with the columns roll_length_mm, \
                 deviation_um: 2 to {} rows, roll length strictly increasing, finite numbers",
                crate::config::MAX_INPUT_FILE_BYTES,
                crate::geometry::modification::MAX_PROFILE_SAMPLES
            );
        }
        if let Some(why) = self.empty_range(p).filter(|_| evaluate) {
            return format!("none: {why}");
        }
        let whole = if self.kind == Kind::Integer {
            ", a whole number"
        } else {
            ""
        };
        let range = format!("{}{whole}", self.interval(p, evaluate));
        match self.kind {
            Kind::ToothList(list) => format!(
                "[] (none) or one value per tooth ({} values, at most {}), each in {range}",
                (list.teeth)(p),
                crate::geometry::modification::MAX_LISTED_TEETH
            ),
            _ => range,
        }
    }

    /// The range as an interval, `[0, 2.5 (0.5 × module_mm)]`: a derived end shown to 6
    /// significant digits, rounded into the range so that the number shown is itself allowed
    /// (only its reason where it is not `evaluate`d or cannot be).
    fn interval(&self, p: &Params, evaluate: bool) -> String {
        let end = |b: &Bound, is_lower: bool| match b.limit {
            Limit::None => "∞".to_string(),
            Limit::Fixed(v) => fmt_number(v),
            Limit::Derived(_, why, _) => match b.value(p).filter(|_| evaluate) {
                Some(v) => format!("{} ({why})", fmt_number(round_inward(v, is_lower))),
                None => why.to_string(),
            },
        };
        let lo = if self.min.open { "(" } else { "[" };
        let hi = if self.max.open { ")" } else { "]" };
        format!(
            "{lo}{}, {}{hi}",
            end(&self.min, true),
            end(&self.max, false)
        )
    }

    /// Why no value is admissible, when a derived end of the range leaves it empty for `p` (an
    /// upper end below the lower one): the end, its value, and the fields it follows from.
    pub fn empty_range(&self, p: &Params) -> Option<String> {
        let (lo, hi) = (self.min.value(p)?, self.max.value(p)?);
        let empty = lo > hi || (lo == hi && (self.min.open || self.max.open));
        let (end, bound, value, other, other_value) = match (self.min.limit, self.max.limit) {
            (_, Limit::Derived(..)) => ("upper", &self.max, hi, "lower", lo),
            (Limit::Derived(..), _) => ("lower", &self.min, lo, "upper", hi),
            _ => return None,
        };
        let Limit::Derived(_, why, deps) = bound.limit else {
            return None;
        };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        empty.then(|| {
            format!(
                "the {end} end ({why}) is {}{unit} here, past the {other} end {}; it follows \
                 from {}: change one of those",
                fmt_number(round_inward(value, end == "lower")),
                fmt_number(other_value),
                deps.join(", ")
            )
        })
    }

    /// Whether `shown` (in the key's unit) lies in the allowed range for the parameter set `p`.
    pub fn accepts(&self, p: &Params, shown: f64) -> bool {
        if !shown.is_finite() {
            return false;
        }
        match self.kind {
            Kind::Choice(names) => return shown >= 0.0 && (shown as usize) < names.len(),
            Kind::Integer if shown.fract() != 0.0 => return false,
            _ => {}
        }
        let above = match self.min.value(p) {
            None => true,
            Some(lo) if self.min.open => shown > lo,
            Some(lo) => shown >= lo,
        };
        let below = match self.max.value(p) {
            None => true,
            Some(hi) if self.max.open => shown < hi,
            Some(hi) => shown <= hi,
        };
        above && below
    }

    /// The error for `shown` under the name `field` (the key, or the CLI flag), if it is out of
    /// range (or other fields leave no value in range).
    pub fn check_named(&self, field: &str, p: &Params, shown: f64) -> Option<FieldError> {
        if self.accepts(p, shown) {
            return None;
        }
        let value = self.format_shown(shown);
        Some(match self.empty_range(p) {
            Some(why) => FieldError::no_admissible_value(field, value, why),
            None => FieldError::out_of_range(field, value, self.allowed(p)),
        })
    }

    /// The error for this parameter's value in `p`, if it is out of range.
    pub fn check(&self, p: &Params) -> Option<FieldError> {
        match self.kind {
            Kind::ToothList(list) => {
                let values = (list.get)(p);
                let teeth = (list.teeth)(p) as usize;
                let scalar = ParamSpec {
                    kind: Kind::Real,
                    ..*self
                };
                let bad_length = !values.is_empty() && values.len() != teeth;
                let bad_value = values
                    .iter()
                    .any(|v| !scalar.accepts(p, self.conversion.from_si(*v)));
                (bad_length || bad_value).then(|| {
                    FieldError::out_of_range(
                        self.key,
                        format!("{} ({} values)", self.toml_value(p), values.len()),
                        self.allowed(p),
                    )
                })
            }
            // What was read was checked when it was read (see `crate::config`).
            Kind::Path(_) => None,
            _ => self.check_named(self.key, p, self.shown(p)),
        }
    }

    /// Whether either end of the range follows from other parameters.
    pub fn has_derived_limit(&self) -> bool {
        matches!(self.min.limit, Limit::Derived(..)) || matches!(self.max.limit, Limit::Derived(..))
    }

    /// The keys of the parameters a derived end of the range follows from (none for fixed ends).
    pub fn depends_on(&self) -> impl Iterator<Item = &'static str> {
        let deps = |l: Limit| -> &'static [&'static str] {
            match l {
                Limit::Derived(_, _, deps) => deps,
                _ => &[],
            }
        };
        deps(self.min.limit)
            .iter()
            .chain(deps(self.max.limit))
            .copied()
    }

    /// The error for this parameter's value in `p` against the fixed ends of its range only
    /// (a derived end is checked once the fields it follows from are valid); the range shown
    /// evaluates a derived end where `deps_valid`.
    fn check_fixed(&self, p: &Params, deps_valid: bool) -> Option<FieldError> {
        let fixed_only = ParamSpec {
            min: if matches!(self.min.limit, Limit::Derived(..)) {
                NONE
            } else {
                self.min
            },
            max: if matches!(self.max.limit, Limit::Derived(..)) {
                NONE
            } else {
                self.max
            },
            ..*self
        };
        fixed_only.check(p).map(|e| FieldError {
            allowed: self.allowed_with(p, deps_valid),
            ..e
        })
    }
}

/// The parameter with config key `key`.
pub fn spec(key: &str) -> Option<&'static ParamSpec> {
    PARAMETERS.iter().find(|s| s.key == key)
}

/// The parameter that the CLI flag `flag` (`--mu`) overrides.
pub fn spec_by_flag(flag: &str) -> Option<&'static ParamSpec> {
    PARAMETERS.iter().find(|s| s.flag == Some(flag))
}

/// The keys the rack-generated pair ([`crate::geometry::GearPair`]) and its tooth outlines
/// follow from: every shared geometry key, and each gear's tooth count and profile shift.
pub const PAIR_KEYS: [&str; 12] = [
    "geometry.module_mm",
    "geometry.pressure_angle_deg",
    "geometry.face_width_mm",
    "geometry.tip_rounding_radius_mm",
    "geometry.normal_backlash_mm",
    "geometry.rack_addendum_factor",
    "geometry.rack_dedendum_factor",
    "geometry.rack_root_radius_factor",
    "pinion.teeth",
    "pinion.profile_shift",
    "gear.teeth",
    "gear.profile_shift",
];

/// Every parameter whose value in `p` is out of its range (each field on its own; the
/// feasibility of the pair as a whole is [`crate::config::validate`]'s second step).
pub fn field_errors(p: &Params) -> Vec<FieldError> {
    field_errors_given(p, &[])
}

/// [`field_errors`] beside the keys `invalid` already found unusable (a value of the wrong
/// type): those are not checked again.
///
/// Every fixed end is checked; a derived end (`normal_backlash_mm` ≤ 0.5 × `module_mm`) is
/// checked when every field it follows from is valid, so that one bad module is reported once,
/// not again under each field whose range follows from it, while a bad field elsewhere (a
/// friction of 2) hides nothing. The errors come in table order.
pub fn field_errors_given(p: &Params, invalid: &[&str]) -> Vec<FieldError> {
    let unchecked = |s: &ParamSpec| !invalid.contains(&s.key);
    let fixed_bad: Vec<&'static str> = PARAMETERS
        .iter()
        .filter(|s| unchecked(s) && s.check_fixed(p, false).is_some())
        .map(|s| s.key)
        .collect();
    let mut bad: Vec<&str> = invalid.iter().copied().chain(fixed_bad.clone()).collect();
    let mut errors = Vec::new();
    // Table order: a derived end that follows from another derived end (the rack's root radius
    // from its dedendum) comes after it.
    for s in PARAMETERS.iter().filter(|s| unchecked(s)) {
        let deps_valid = s.depends_on().all(|d| !bad.contains(&d));
        let error = if fixed_bad.contains(&s.key) {
            s.check_fixed(p, deps_valid)
        } else if s.has_derived_limit() && deps_valid {
            s.check(p)
        } else {
            None
        };
        if let Some(e) = error {
            bad.push(s.key);
            errors.push(e);
        }
    }
    errors
}

/// How alike (Jaro–Winkler, 1 = the same) a written name must be to a known one for
/// [`nearest_key`] and [`nearest_section`] to suggest it.
const SUGGESTION_SIMILARITY: f64 = 0.8;

/// The key nearest to `name`, a key without its section (`friction`, `modification.tip_relief`),
/// preferring the keys of `section`; None when none is near enough.
pub fn nearest_key(section: Option<Section>, name: &str) -> Option<&'static str> {
    nearest(
        PARAMETERS
            .iter()
            .map(|s| (s.name(), Some(s.section) == section, s.key)),
        name,
    )
}

/// The sub-table of `section` nearest to `name` (`modification`), as `section.table`.
pub fn nearest_table(section: Section, name: &str) -> Option<String> {
    let tables = section.parameters().filter_map(|s| {
        s.name()
            .rsplit_once('.')
            .map(|(table, _)| (table, true, table))
    });
    nearest(tables, name).map(|table| format!("{}.{table}", section.name()))
}

/// The section nearest to `name`; None when none is near enough.
pub fn nearest_section(name: &str) -> Option<Section> {
    let names = Section::ALL.iter().map(|s| (s.name(), false, *s));
    nearest(names, name)
}

/// The longest written name compared for a suggestion [bytes], twice the longest key: the
/// similarity takes time in proportion to the product of the lengths, and a longer name is
/// near no key.
const MAX_SUGGESTED_FROM: usize = 100;

/// The candidate `(name, preferred, what)` whose name is nearest to `written`, the first of
/// equals; a preferred one wins a near tie.
fn nearest<T>(
    candidates: impl Iterator<Item = (&'static str, bool, T)>,
    written: &str,
) -> Option<T> {
    if written.len() > MAX_SUGGESTED_FROM {
        return None;
    }
    let mut best: Option<(f64, T)> = None;
    for (name, preferred, what) in candidates {
        let similarity = strsim::jaro_winkler(written, name);
        if similarity < SUGGESTION_SIMILARITY {
            continue;
        }
        let score = similarity + if preferred { 0.05 } else { 0.0 };
        if best.as_ref().is_none_or(|(b, _)| score > *b) {
            best = Some((score, what));
        }
    }
    best.map(|(_, what)| what)
}

/// The parameter table of docs/parameters.md (Markdown), one row per parameter.
pub fn markdown() -> String {
    let mut out = String::from("| key | unit | default (Table 1) | allowed | meaning |\n");
    out.push_str("|---|---|---|---|---|\n");
    let p = Params::default();
    for s in PARAMETERS {
        let unit = if s.unit.is_empty() { "–" } else { s.unit };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            s.key,
            unit,
            s.default_text(),
            s.allowed(&p).replace('|', "\\|"),
            s.doc
        ));
    }
    out
}

/// A float as TOML writes it, shortest round-trip form, always with a `.` or an exponent.
pub fn toml_float(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let text = fmt_number(v);
    if text.contains(['.', 'e']) {
        text
    } else {
        format!("{text}.0")
    }
}

/// A TOML basic string.
pub fn toml_string(v: &str) -> String {
    toml::Value::String(v.to_string()).to_string()
}

const MM: Conversion = Conversion::Factor(1e-3);
const UM: Conversion = Conversion::Divisor(1e6);
const GPA: Conversion = Conversion::Factor(1e9);
const SI: Conversion = Conversion::Factor(1.0);

/// The rack's corner rounding must fit its tooth tip:
/// ρ_f* ≤ (π/4 − h_f* tan α) cos α / (1 − sin α).
fn rack_root_radius_limit(p: &Params) -> f64 {
    let g = &p.geometry;
    let (s, c) = g.pressure_angle.sin_cos();
    ((std::f64::consts::FRAC_PI_4 - g.rack.dedendum_factor * g.pressure_angle.tan()) * c
        / (1.0 - s))
        .max(0.0)
}

/// Declares the parameters of one gear (`pinion` or `gear`): the same keys, each spelled once.
macro_rules! gear_parameters {
    ($section:expr, $who:ident, $z:literal, $c:literal, $d:literal, $j:literal, $m:literal) => {
        [
            ParamSpec {
                key: concat!(stringify!($who), ".teeth"),
                section: $section,
                label: concat!("teeth ", $z),
                unit: "",
                conversion: SI,
                kind: Kind::Integer,
                min: closed(6.0),
                max: closed(1000.0),
                doc: concat!("number of teeth ", $z, " (Table 1: 20)"),
                get: |p| f64::from(p.$who.teeth),
                set: |p, v| p.$who.teeth = v.round().clamp(0.0, f64::from(u32::MAX)) as u32,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".profile_shift"),
                section: $section,
                label: "profile shift x",
                unit: "",
                conversion: SI,
                kind: Kind::Real,
                min: closed(-1.0),
                max: closed(1.5),
                doc: "profile shift coefficient x, times the module (the paper's set is unshifted)",
                get: |p| p.$who.profile_shift,
                set: |p, v| p.$who.profile_shift = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".inertia_kg_m2"),
                section: $section,
                label: concat!("inertia ", $j),
                unit: "kg m²",
                conversion: SI,
                kind: Kind::Real,
                min: open(0.0),
                max: closed(1e6),
                doc: concat!("polar mass moment of inertia ", $j),
                get: |p| p.$who.inertia,
                set: |p, v| p.$who.inertia = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".mass_kg"),
                section: $section,
                label: concat!("mass ", $m),
                unit: "kg",
                conversion: SI,
                kind: Kind::Real,
                min: open(0.0),
                max: closed(1e6),
                doc: concat!("mass ", $m),
                get: |p| p.$who.mass,
                set: |p, v| p.$who.mass = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".bearing_stiffness_n_per_m"),
                section: $section,
                label: concat!("bearing stiffness ", $c),
                unit: "N/m",
                conversion: SI,
                kind: Kind::Real,
                min: open(0.0),
                max: closed(1e13),
                doc: concat!("bearing stiffness ", $c, ", the same in x and y"),
                get: |p| p.$who.bearing_stiffness,
                set: |p, v| p.$who.bearing_stiffness = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".bearing_damping_n_s_per_m"),
                section: $section,
                label: concat!("bearing damping ", $d),
                unit: "N s/m",
                conversion: SI,
                kind: Kind::Real,
                min: closed(0.0),
                max: closed(1e9),
                doc: concat!("bearing damping ", $d),
                get: |p| p.$who.bearing_damping,
                set: |p, v| p.$who.bearing_damping = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".shaft_radius_mm"),
                section: $section,
                label: "shaft seat radius",
                unit: "mm",
                conversion: MM,
                kind: Kind::Real,
                min: open(0.0),
                max: closed(10_000.0),
                doc: "not in the paper: radius where the finite-element model is clamped; \
                      left out: 0.3 × the pitch radius (at most the root radius less one module)",
                get: |p| p.$who.shaft_radius,
                set: |p, v| p.$who.shaft_radius = v,
                flag: None,
            },
        ]
    };
}

/// Length of the active profile of a gear (from its start to the start of the tip rounding,
/// rigid) [mm]: the longest a relief may be. NaN when the pair cannot be built.
fn active_profile_mm(p: &Params, pinion: bool) -> f64 {
    let mut ideal = *p;
    ideal.pinion.modification = Default::default();
    ideal.gear.modification = Default::default();
    let pair = crate::geometry::GearPair::new(&ideal);
    let profiles = crate::geometry::ToothProfile::new(&pair.pinion)
        .and_then(|p| Ok((p, crate::geometry::ToothProfile::new(&pair.gear)?)));
    match profiles {
        Ok((pinion_profile, gear_profile)) => {
            let (member, profile) = if pinion {
                (crate::geometry::Member::Pinion, &pinion_profile)
            } else {
                (crate::geometry::Member::Gear, &gear_profile)
            };
            let start = crate::geometry::active_start_roll_length(
                &pair,
                &pinion_profile,
                &gear_profile,
                member,
            );
            (profile.involute_roll_range().1 - start) / 1e-3
        }
        Err(_) => f64::NAN,
    }
}

/// Declares the `[pinion.modification]` / `[gear.modification]` keys of one gear.
macro_rules! modification_parameters {
    ($section:expr, $who:ident, $is_pinion:literal) => {
        [
            ParamSpec {
                key: concat!(stringify!($who), ".modification.tip_relief_um"),
                section: $section,
                label: "tip relief C_a",
                unit: "µm",
                conversion: UM,
                kind: Kind::Real,
                min: closed(0.0),
                max: closed(1000.0),
                doc: "not in the paper: tip relief amount C_a at the start of the tip rounding (VDI 2608), material removed normal to the flank; 0: none",
                get: |p| p.$who.modification.tip_relief.amount,
                set: |p, v| p.$who.modification.tip_relief.amount = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.tip_relief_roll_length_mm"),
                section: $section,
                label: "tip relief length L_a",
                unit: "mm",
                conversion: MM,
                kind: Kind::Real,
                min: closed(0.0),
                max: Bound {
                    limit: Limit::Derived(|p| active_profile_mm(p, $is_pinion), "the active profile's length", &PAIR_KEYS),
                    open: false,
                },
                doc: "not in the paper: tip relief length L_a along the line of action, back from the start of the tip rounding (> 0 with a relief)",
                get: |p| p.$who.modification.tip_relief.roll_length,
                set: |p, v| p.$who.modification.tip_relief.roll_length = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.tip_relief_shape"),
                section: $section,
                label: "tip relief shape",
                unit: "",
                conversion: SI,
                kind: Kind::Choice(RELIEF_SHAPES),
                min: NONE,
                max: NONE,
                doc: "not in the paper: tip relief over its length, linear (C_a t) or parabolic (C_a t²)",
                get: |p| p.$who.modification.tip_relief.shape.index() as f64,
                set: |p, v| p.$who.modification.tip_relief.shape = ReliefShape::from_index(v),
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.root_relief_um"),
                section: $section,
                label: "root relief C_f",
                unit: "µm",
                conversion: UM,
                kind: Kind::Real,
                min: closed(0.0),
                max: closed(1000.0),
                doc: "not in the paper: root relief amount C_f at the start of the active profile; 0: none",
                get: |p| p.$who.modification.root_relief.amount,
                set: |p, v| p.$who.modification.root_relief.amount = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.root_relief_roll_length_mm"),
                section: $section,
                label: "root relief length L_f",
                unit: "mm",
                conversion: MM,
                kind: Kind::Real,
                min: closed(0.0),
                max: Bound {
                    limit: Limit::Derived(|p| active_profile_mm(p, $is_pinion), "the active profile's length", &PAIR_KEYS),
                    open: false,
                },
                doc: "not in the paper: root relief length L_f along the line of action from the start of the active profile (> 0 with a relief)",
                get: |p| p.$who.modification.root_relief.roll_length,
                set: |p, v| p.$who.modification.root_relief.roll_length = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.root_relief_shape"),
                section: $section,
                label: "root relief shape",
                unit: "",
                conversion: SI,
                kind: Kind::Choice(RELIEF_SHAPES),
                min: NONE,
                max: NONE,
                doc: "not in the paper: root relief over its length, linear or parabolic",
                get: |p| p.$who.modification.root_relief.shape.index() as f64,
                set: |p, v| p.$who.modification.root_relief.shape = ReliefShape::from_index(v),
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.profile_deviation_csv"),
                section: $section,
                label: "measured profile (CSV)",
                unit: "",
                conversion: SI,
                kind: Kind::Path(PathAccess {
                    get: |p| &p.$who.modification.measured_profile,
                    set: |p, v| p.$who.modification.measured_profile = v,
                }),
                min: NONE,
                max: NONE,
                doc: "not in the paper: measured profile deviation (roll_length_mm, deviation_um; material removed positive), interpolated smoothly and added to the reliefs; a relative path is read from the config file's folder",
                get: |_| 0.0,
                set: |_, _| {},
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.pitch_deviations_um"),
                section: $section,
                label: "pitch deviations f_pt,k",
                unit: "µm",
                conversion: UM,
                kind: Kind::ToothList(ListAccess {
                    teeth: |p| p.$who.teeth,
                    get: |p| p.$who.modification.pitch_deviations.as_slice(),
                    set: |p, v| match ToothValues::new(v) {
                        Some(t) => {
                            p.$who.modification.pitch_deviations = t;
                            true
                        }
                        None => false,
                    },
                }),
                min: closed(-1000.0),
                max: closed(1000.0),
                doc: "not in the paper: single pitch deviation f_pt,k of each tooth (ISO 1328-1: actual minus theoretical pitch from tooth k−1 to k on the reference circle), accumulated into the tooth's place",
                get: |_| 0.0,
                set: |_, _| {},
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.flank_offsets_um"),
                section: $section,
                label: "flank offsets",
                unit: "µm",
                conversion: UM,
                kind: Kind::ToothList(ListAccess {
                    teeth: |p| p.$who.teeth,
                    get: |p| p.$who.modification.flank_offsets.as_slice(),
                    set: |p, v| match ToothValues::new(v) {
                        Some(t) => {
                            p.$who.modification.flank_offsets = t;
                            true
                        }
                        None => false,
                    },
                }),
                min: closed(-1000.0),
                max: closed(1000.0),
                doc: "not in the paper: material removed uniformly from each tooth's working flank (a tooth ground back)",
                get: |_| 0.0,
                set: |_, _| {},
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.eccentricity_um"),
                section: $section,
                label: "eccentricity e",
                unit: "µm",
                conversion: UM,
                kind: Kind::Real,
                min: closed(0.0),
                max: closed(1000.0),
                doc: "not in the paper: offset e of the tooth ring's centre from the axis, turning with the gear (radial runout F_r = 2e)",
                get: |p| p.$who.modification.eccentricity,
                set: |p, v| p.$who.modification.eccentricity = v,
                flag: None,
            },
            ParamSpec {
                key: concat!(stringify!($who), ".modification.eccentricity_phase_deg"),
                section: $section,
                label: "eccentricity phase φ_e",
                unit: "°",
                conversion: Conversion::Degrees,
                kind: Kind::Real,
                min: closed(-360.0),
                max: closed(360.0),
                doc: "not in the paper: direction of the eccentricity in the gear's local frame, from the line through tooth 0's working flank at the pitch point",
                get: |p| p.$who.modification.eccentricity_phase,
                set: |p, v| p.$who.modification.eccentricity_phase = v,
                flag: None,
            },
        ]
    };
}

const PINION_MODIFICATION: [ParamSpec; 11] =
    modification_parameters!(Section::Pinion, pinion, true);
const GEAR_MODIFICATION: [ParamSpec; 11] = modification_parameters!(Section::Gear, gear, false);

const PINION: [ParamSpec; 7] =
    gear_parameters!(Section::Pinion, pinion, "z_p", "c_p", "d_p", "J_p", "m_p");
const GEAR: [ParamSpec; 7] =
    gear_parameters!(Section::Gear, gear, "z_g", "c_g", "d_g", "J_g", "m_g");

const GEOMETRY: [ParamSpec; 8] = [
    ParamSpec {
        key: "geometry.module_mm",
        section: Section::Geometry,
        label: "module m",
        unit: "mm",
        conversion: MM,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(1000.0),
        doc: "basic rack module m",
        get: |p| p.geometry.module,
        set: |p, v| p.geometry.module = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.pressure_angle_deg",
        section: Section::Geometry,
        label: "pressure angle α",
        unit: "°",
        conversion: Conversion::Degrees,
        kind: Kind::Real,
        min: closed(10.0),
        max: closed(35.0),
        doc: "basic rack pressure angle α",
        get: |p| p.geometry.pressure_angle,
        set: |p, v| p.geometry.pressure_angle = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.face_width_mm",
        section: Section::Geometry,
        label: "face width L",
        unit: "mm",
        conversion: MM,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(10_000.0),
        doc: "face width L",
        get: |p| p.geometry.face_width,
        set: |p, v| p.geometry.face_width = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.tip_rounding_radius_mm",
        section: Section::Geometry,
        label: "tip rounding r",
        unit: "mm",
        conversion: MM,
        kind: Kind::Real,
        min: open(0.0),
        max: Bound {
            limit: Limit::Derived(|p| p.geometry.module / 1e-3, "module_mm", &["geometry.module_mm"]),
            open: false,
        },
        doc: "tooth tip corner rounding radius r (Table 1: 0.05 m); it must also fit the tip",
        get: |p| p.geometry.tip_rounding_radius,
        set: |p, v| p.geometry.tip_rounding_radius = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.normal_backlash_mm",
        section: Section::Geometry,
        label: "normal backlash j_n",
        unit: "mm",
        conversion: MM,
        kind: Kind::Real,
        min: closed(0.0),
        max: Bound {
            limit: Limit::Derived(
                |p| 0.5 * p.geometry.module / 1e-3,
                "0.5 × module_mm",
                &["geometry.module_mm"],
            ),
            open: false,
        },
        doc: "normal backlash j_n (Table 1: 0.0725 m), split equally between the gears as tooth thinning",
        get: |p| p.geometry.normal_backlash,
        set: |p, v| p.geometry.normal_backlash = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.rack_addendum_factor",
        section: Section::Geometry,
        label: "rack addendum h_a*",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.5),
        max: closed(1.5),
        doc: "not in the paper: basic rack addendum h_a* (the gear tooth's addendum), times the module",
        get: |p| p.geometry.rack.addendum_factor,
        set: |p, v| p.geometry.rack.addendum_factor = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.rack_dedendum_factor",
        section: Section::Geometry,
        label: "rack dedendum h_f*",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: Bound {
            limit: Limit::Derived(
                |p| p.geometry.rack.addendum_factor,
                "rack_addendum_factor",
                &["geometry.rack_addendum_factor"],
            ),
            open: true,
        },
        max: closed(2.0),
        doc: "not in the paper: basic rack dedendum h_f*, times the module",
        get: |p| p.geometry.rack.dedendum_factor,
        set: |p, v| p.geometry.rack.dedendum_factor = v,
        flag: None,
    },
    ParamSpec {
        key: "geometry.rack_root_radius_factor",
        section: Section::Geometry,
        label: "rack root radius ρ_f*",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: Bound {
            limit: Limit::Derived(
                rack_root_radius_limit,
                "the largest the rack tip holds",
                &["geometry.pressure_angle_deg", "geometry.rack_dedendum_factor"],
            ),
            open: false,
        },
        doc: "not in the paper: radius of the rack's tip corner rounding ρ_f*, times the module",
        get: |p| p.geometry.rack.root_radius_factor,
        set: |p, v| p.geometry.rack.root_radius_factor = v,
        flag: None,
    },
];

/// The plane models' names in the file, in [`PlaneModel`] index order.
pub const PLANE_MODELS: &[&str] = &["plane_strain", "plane_stress"];

const MATERIAL: [ParamSpec; 3] = [
    ParamSpec {
        key: "material.youngs_modulus_gpa",
        section: Section::Material,
        label: "Young's modulus E",
        unit: "GPa",
        conversion: GPA,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(10_000.0),
        doc: "not in the paper: Young's modulus E (steel)",
        get: |p| p.material.youngs_modulus,
        set: |p, v| p.material.youngs_modulus = v,
        flag: None,
    },
    ParamSpec {
        key: "material.poisson_ratio",
        section: Section::Material,
        label: "Poisson's ratio ν",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: open(0.5),
        doc: "not in the paper: Poisson's ratio ν (steel)",
        get: |p| p.material.poisson_ratio,
        set: |p, v| p.material.poisson_ratio = v,
        flag: None,
    },
    ParamSpec {
        key: "material.plane_model",
        section: Section::Material,
        label: "plane model",
        unit: "",
        conversion: SI,
        kind: Kind::Choice(PLANE_MODELS),
        min: NONE,
        max: NONE,
        doc: "not in the paper: plane strain (ε_z = 0, wide faces) or plane stress (σ_z = 0, thin gears)",
        get: |p| match p.material.plane_model {
            PlaneModel::PlaneStrain => 0.0,
            PlaneModel::PlaneStress => 1.0,
        },
        set: |p, v| {
            p.material.plane_model = if v == 1.0 {
                PlaneModel::PlaneStress
            } else {
                PlaneModel::PlaneStrain
            }
        },
        flag: None,
    },
];

const DRIVE: [ParamSpec; 7] = [
    ParamSpec {
        key: "drive.input_inertia_kg_m2",
        section: Section::Drive,
        label: "input inertia J₁",
        unit: "kg m²",
        conversion: SI,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(1e6),
        doc: "input inertia J_1",
        get: |p| p.drive.input_inertia,
        set: |p, v| p.drive.input_inertia = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.output_inertia_kg_m2",
        section: Section::Drive,
        label: "output inertia J₂",
        unit: "kg m²",
        conversion: SI,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(1e6),
        doc: "output inertia J_2",
        get: |p| p.drive.output_inertia,
        set: |p, v| p.drive.output_inertia = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.input_stiffness_n_m_per_rad",
        section: Section::Drive,
        label: "input shaft c₁",
        unit: "N m/rad",
        conversion: SI,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(1e10),
        doc: "input shaft torsional stiffness c_1",
        get: |p| p.drive.input_stiffness,
        set: |p, v| p.drive.input_stiffness = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.output_stiffness_n_m_per_rad",
        section: Section::Drive,
        label: "output shaft c₂",
        unit: "N m/rad",
        conversion: SI,
        kind: Kind::Real,
        min: open(0.0),
        max: closed(1e10),
        doc: "output shaft torsional stiffness c_2",
        get: |p| p.drive.output_stiffness,
        set: |p, v| p.drive.output_stiffness = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.input_damping_n_m_s_per_rad",
        section: Section::Drive,
        label: "input damping d₁",
        unit: "N m s/rad",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: closed(1e6),
        doc: "input shaft damping d_1",
        get: |p| p.drive.input_damping,
        set: |p, v| p.drive.input_damping = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.output_damping_n_m_s_per_rad",
        section: Section::Drive,
        label: "output damping d₂",
        unit: "N m s/rad",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: closed(1e6),
        doc: "output shaft damping d_2",
        get: |p| p.drive.output_damping,
        set: |p, v| p.drive.output_damping = v,
        flag: None,
    },
    ParamSpec {
        key: "drive.brake_torque_n_m",
        section: Section::Drive,
        label: "brake torque M",
        unit: "N m",
        conversion: SI,
        kind: Kind::Real,
        min: closed(crate::config::limits::BRAKE_TORQUE_N_M.min),
        max: closed(crate::config::limits::BRAKE_TORQUE_N_M.max),
        doc: "braking torque M_brake on the output (from 0.1 N m: lighter loads deflect the \
              teeth less than double precision resolves)",
        get: |p| p.drive.brake_torque,
        set: |p, v| p.drive.brake_torque = v,
        flag: None,
    },
];

const MESH: [ParamSpec; 2] = [
    ParamSpec {
        key: "mesh.damping_n_s_per_m",
        section: Section::Mesh,
        label: "mesh damping d",
        unit: "N s/m",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: closed(1e9),
        doc: "gear mesh damping d, acting on Δv_n (eqs 23–24)",
        get: |p| p.mesh.damping,
        set: |p, v| p.mesh.damping = v,
        flag: None,
    },
    ParamSpec {
        key: "mesh.friction_coefficient",
        section: Section::Mesh,
        label: "friction μ",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: closed(0.0),
        max: open(1.0),
        doc: "Coulomb friction coefficient μ (eqs 23–29)",
        get: |p| p.mesh.friction_coefficient,
        set: |p, v| p.mesh.friction_coefficient = v,
        flag: Some("--mu"),
    },
];

const RATING: [ParamSpec; 2] = [
    ParamSpec {
        key: "rating.accuracy_grade",
        section: Section::Rating,
        label: "accuracy grade Q",
        unit: "",
        conversion: SI,
        kind: Kind::Integer,
        min: closed(1.0),
        max: closed(12.0),
        doc: "not in the paper: ISO 1328-1 accuracy grade Q; K_v (ISO 6336-1 method B) takes \
              its pitch and profile tolerances where the modification lists no deviation",
        get: |p| f64::from(p.rating.accuracy_grade),
        set: |p, v| p.rating.accuracy_grade = v.round().clamp(0.0, f64::from(u32::MAX)) as u32,
        flag: Some("--grade"),
    },
    ParamSpec {
        key: "rating.application_factor",
        section: Section::Rating,
        label: "application factor K_A",
        unit: "",
        conversion: SI,
        kind: Kind::Real,
        min: closed(1.0),
        max: closed(5.0),
        doc: "not in the paper: application factor K_A (ISO 6336-1) in the line load of K_v's \
              method B; 1: the steady load the simulation applies",
        get: |p| p.rating.application_factor,
        set: |p, v| p.rating.application_factor = v,
        flag: Some("--application-factor"),
    },
];

const fn concat_specs<const N: usize>(groups: [&[ParamSpec]; 9]) -> [ParamSpec; N] {
    let mut out = [GEOMETRY[0]; N];
    let mut n = 0;
    let mut g = 0;
    while g < groups.len() {
        let mut i = 0;
        while i < groups[g].len() {
            out[n] = groups[g][i];
            n += 1;
            i += 1;
        }
        g += 1;
    }
    assert!(n == N, "PARAMETERS: wrong count");
    out
}

/// Every user parameter, in file order (the sections of [`Section::ALL`]).
pub static PARAMETERS: [ParamSpec; 58] = concat_specs([
    &GEOMETRY,
    &PINION,
    &PINION_MODIFICATION,
    &GEAR,
    &GEAR_MODIFICATION,
    &MATERIAL,
    &DRIVE,
    &MESH,
    &RATING,
]);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_belong_to_their_section() {
        let mut seen = std::collections::HashSet::new();
        for s in &PARAMETERS {
            assert!(seen.insert(s.key), "{} twice", s.key);
            assert_eq!(s.key.split('.').next(), Some(s.section.name()), "{}", s.key);
        }
    }

    #[test]
    fn every_default_is_accepted_by_its_own_range() {
        let p = Params::default();
        assert!(field_errors(&p).is_empty(), "{:?}", field_errors(&p));
    }

    #[test]
    fn every_number_parameter_is_bounded_on_both_sides() {
        for s in &PARAMETERS {
            if !matches!(s.kind, Kind::Choice(_) | Kind::Path(_)) {
                assert!(
                    !matches!(s.min.limit, Limit::None),
                    "{} has no lower bound",
                    s.key
                );
                assert!(
                    !matches!(s.max.limit, Limit::None),
                    "{} has no upper bound",
                    s.key
                );
            }
        }
    }

    #[test]
    fn every_accessor_reads_back_what_it_writes_and_touches_only_its_field() {
        for s in PARAMETERS
            .iter()
            .filter(|s| !matches!(s.kind, Kind::ToothList(_) | Kind::Path(_)))
        {
            let mut p = Params::default();
            let v = match s.kind {
                Kind::Integer => 23.0,
                Kind::Choice(_) => 1.0,
                _ => 0.123,
            };
            (s.set)(&mut p, v);
            assert_eq!((s.get)(&p), v, "{}", s.key);
            // Exactly one parameter changed: this one.
            let changed: Vec<&str> = PARAMETERS
                .iter()
                .filter(|o| (o.get)(&p) != (o.get)(&Params::default()))
                .map(|o| o.key)
                .collect();
            assert_eq!(changed, vec![s.key]);
        }
    }

    #[test]
    fn a_derived_end_that_empties_the_range_is_named_with_the_fields_it_follows_from() {
        let spec = ParamSpec {
            max: Bound {
                limit: Limit::Derived(|_| -1.5, "a test length", &["geometry.module_mm"]),
                open: false,
            },
            ..*spec("geometry.normal_backlash_mm").unwrap()
        };
        let p = Params::default();
        let e = spec.check(&p).expect("no value is admissible");
        assert_eq!(e.problem, crate::error::FieldProblem::NoAdmissibleValue);
        assert!(e.allowed.contains("a test length"), "{e}");
        assert!(e.allowed.contains("-1.5 mm"), "{e}");
        assert!(e.allowed.contains("geometry.module_mm"), "{e}");
        assert!(
            spec.allowed(&p).starts_with("none: "),
            "{}",
            spec.allowed(&p)
        );
        // Not evaluated (the field it follows from is itself bad): the reason alone.
        assert_eq!(spec.allowed_with(&p, false), "[0, a test length]");
    }

    #[test]
    fn ranges_read_as_intervals_in_the_keys_unit() {
        let p = Params::default();
        assert_eq!(
            spec("mesh.friction_coefficient").unwrap().allowed(&p),
            "[0, 1)"
        );
        assert_eq!(
            spec("geometry.normal_backlash_mm").unwrap().allowed(&p),
            "[0, 2.5 (0.5 × module_mm)]"
        );
        assert_eq!(
            spec("pinion.teeth").unwrap().allowed(&p),
            "[6, 1000], a whole number"
        );
    }
}
