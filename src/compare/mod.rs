//! A regression gate: two results of the same kind (a `run`, `sweep` or `static` CSV/JSON file,
//! or a `.rrd` recording) compared signal by signal.
//!
//! # What is compared
//! Each input is read into a [`Dataset`]: its kind ([`Kind`]), the parameters it carries (a flat
//! key → value map; a recording's `config/parameters` TOML, a JSON file's top-level settings, a
//! CSV file none), its signals (sampled curves `x → y` on one axis: time, pinion angle or pinion
//! speed) and its scalars (single values such as critical speeds).
//!
//! Signal names are shared by all formats (`bearing_force/pinion/normal`, `transmission_error`,
//! `tooth_force/0`, `peak_to_peak/gear_frictional`, `critical_speed/normal_1`, …). Tooth forces
//! are numbered by their order of entry into the output window (the first pair carrying force is
//! `tooth_force/0`), because the tooth indices themselves depend on how many cycles the run
//! needed to settle, which a change of parameters alters.
//!
//! # Alignment
//! Two signals are compared on the union of their sample abscissae inside the overlap of the two
//! datasets' ranges, each linearly interpolated there. Time and angle axes are by default measured
//! from each output's first sample ([`Align::Start`]): a steady-state output window begins after a
//! whole number of mesh cycles at the same drive phase, but that number depends on how fast the
//! run settled. [`Align::Absolute`] compares the abscissae as written. Sweeps are always aligned on
//! the absolute pinion speed.
//!
//! # Tolerance
//! A signal is within tolerance when, at every compared abscissa,
//! `|current − baseline| ≤ abs + rel · scale`, with `scale` = the largest |baseline value| of that
//! signal over the compared range (a scalar: its |baseline value|). The scale is the magnitude of
//! the load the signal carries: a force fluctuating about a large mean (a normal bearing force) is
//! judged against that mean, one oscillating about zero (a frictional bearing force) against its
//! amplitude, and, unlike the peak-to-peak value, it does not vanish for a constant signal. `abs`
//! is in the signal's own SI unit and keeps signals that are zero in the baseline from demanding an
//! exact match. Results are ordered by `|Δ| / (abs + rel · scale)`, largest first.

mod align;
mod params;
mod result_files;
#[cfg(feature = "rerun")]
pub mod rrd;

pub use align::{compare_signal, SignalComparison};
pub use params::{describe as describe_param, flatten_toml, ParamDiff, GEAR_SET_KEYS};

use std::collections::BTreeMap;
use std::path::Path;

/// Largest CSV or JSON input read [bytes] (64 MiB): ample for a run of thousands of samples, and
/// a bound on what a wrong path can make the gate allocate.
pub const MAX_TABLE_BYTES: u64 = 64 << 20;

/// Why two inputs cannot be compared (exit code 2 at the command line).
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A file that cannot be read or decoded.
    #[error("{path}: {reason}")]
    Unreadable { path: String, reason: String },
    /// Two results that cannot be compared with each other.
    #[error("{0}")]
    Incompatible(String),
}

impl CompareError {
    fn unreadable(path: &Path, reason: impl std::fmt::Display) -> Self {
        Self::Unreadable {
            path: path.display().to_string(),
            reason: reason.to_string(),
        }
    }
}

/// What a result file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A steady-state time history (`gearscope run`, `gearscope record`).
    Run,
    /// Peak-to-peak values over pinion speeds (`gearscope sweep`, `sweep --out`).
    Sweep,
    /// Static positions through one mesh (`gearscope static`).
    Static,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Run => "run",
            Kind::Sweep => "sweep",
            Kind::Static => "static",
        }
    }
}

/// The file format a dataset was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    Csv,
    Json,
    Rrd,
}

/// The abscissa of a dataset's signals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Simulated time [s].
    Time,
    /// Pinion angle Γ_p [°].
    PinionAngle,
    /// Pinion speed [rpm].
    Rpm,
}

impl Axis {
    /// Symbol and unit for the report: `t` [s], `Γp` [°], `n` [rpm].
    pub fn symbol(self) -> (&'static str, &'static str) {
        match self {
            Axis::Time => ("t", "s"),
            Axis::PinionAngle => ("Γp", "°"),
            Axis::Rpm => ("n", "rpm"),
        }
    }
}

/// Which timeline a run is aligned on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RunAxis {
    #[default]
    Time,
    PinionAngle,
}

/// How time and angle abscissae are aligned (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Align {
    /// Each dataset's abscissae measured from its first sample.
    #[default]
    Start,
    /// The abscissae as written.
    Absolute,
}

/// One sampled curve `x → y`, sorted by `x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Shared name (see the module doc).
    pub name: String,
    /// Where it came from in the file (column or entity), for the report.
    pub source: String,
    /// SI unit of the values.
    pub unit: &'static str,
    /// Abscissae, ascending.
    pub x: Vec<f64>,
    /// Values.
    pub y: Vec<f64>,
    /// The signal is 0 outside its samples (a tooth pair's force between meetings, as recorded).
    pub zero_outside: bool,
}

/// One single value (a critical speed, a run's peak-to-peak value).
#[derive(Debug, Clone, PartialEq)]
pub struct Scalar {
    pub name: String,
    pub unit: &'static str,
    pub value: f64,
}

/// A result file, read.
#[derive(Debug, Clone)]
pub struct Dataset {
    pub kind: Kind,
    pub format: Format,
    pub axis: Axis,
    /// Parameters the file carries (flattened `section.key` → value as text); `None` when the
    /// format carries none (CSV).
    pub parameters: Option<BTreeMap<String, String>>,
    pub signals: Vec<Signal>,
    pub scalars: Vec<Scalar>,
    /// Notes on what was read or left out.
    pub notes: Vec<String>,
}

impl Dataset {
    /// Range of the abscissae of the signals that are not zero outside their samples.
    pub fn range(&self) -> Option<(f64, f64)> {
        let mut own = self.signals.iter().filter(|s| !s.zero_outside).peekable();
        let iter: Box<dyn Iterator<Item = &Signal>> = if own.peek().is_some() {
            Box::new(own)
        } else {
            Box::new(self.signals.iter())
        };
        iter.filter_map(|s| Some((*s.x.first()?, *s.x.last()?)))
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }

    /// Shifts time/angle abscissae so that the dataset starts at 0 ([`Align::Start`]).
    pub fn align_start(&mut self) {
        if self.axis == Axis::Rpm {
            return;
        }
        if let Some((lo, _)) = self.range() {
            for s in &mut self.signals {
                s.x.iter_mut().for_each(|x| *x -= lo);
            }
        }
    }

    /// Renames the `tooth_force/*` signals by their order of entry: first abscissa with a positive
    /// force, then last such abscissa; the old name goes into `source`.
    fn number_tooth_forces(&mut self) {
        let key = |s: &Signal| {
            let loaded = s.x.iter().zip(&s.y).filter(|(_, y)| **y > 0.0);
            let first = loaded.clone().map(|(x, _)| *x).next();
            let last = loaded.map(|(x, _)| *x).next_back();
            (
                first.unwrap_or(f64::INFINITY),
                last.unwrap_or(f64::INFINITY),
            )
        };
        let (mut teeth, others): (Vec<Signal>, Vec<Signal>) = std::mem::take(&mut self.signals)
            .into_iter()
            .partition(|s| s.name.starts_with(TOOTH_FORCE));
        teeth.sort_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        for (rank, s) in teeth.iter_mut().enumerate() {
            s.name = format!("{TOOTH_FORCE}{rank}");
        }
        self.signals = others;
        self.signals.extend(teeth);
    }

    /// Keeps the signals and scalars whose name starts with one of `prefixes` (all if empty).
    pub fn select(&mut self, prefixes: &[String]) {
        if prefixes.is_empty() {
            return;
        }
        let keep = |name: &str| prefixes.iter().any(|p| name.starts_with(p.as_str()));
        self.signals.retain(|s| keep(&s.name));
        self.scalars.retain(|s| keep(&s.name));
    }
}

/// Prefix of the tooth-force signals, numbered by order of entry.
pub const TOOTH_FORCE: &str = "tooth_force/";

/// Settings of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance `rel` (of the signal's scale, see the module doc).
    pub rel: f64,
    /// Absolute tolerance `abs` in each signal's SI unit.
    pub abs: f64,
}

/// Settings of [`compare`].
#[derive(Debug, Clone)]
pub struct Options {
    pub tolerance: Tolerance,
    /// Keep only signals whose names start with one of these (all when empty).
    pub signals: Vec<String>,
    pub align: Align,
    /// Compare even when the parameters (other than the gear set) differ.
    pub allow_different_config: bool,
}

/// A scalar's comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScalarComparison {
    pub name: String,
    pub unit: &'static str,
    pub baseline: f64,
    pub current: f64,
    pub difference: f64,
    pub allowed: f64,
    /// `difference / allowed` (infinite when nothing is allowed and it differs).
    pub excess: f64,
    pub moved: bool,
}

/// What [`compare`] found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Report {
    pub kind: Kind,
    pub baseline_format: Format,
    pub current_format: Format,
    pub axis: Axis,
    pub align: Align,
    pub rel_tolerance: f64,
    pub abs_tolerance: f64,
    /// Compared range of the abscissa (after alignment).
    pub overlap: (f64, f64),
    /// Differences of the parameters; `None` when either file carries none.
    pub parameter_differences: Option<Vec<ParamDiff>>,
    /// Signals, largest `excess` first.
    pub signals: Vec<SignalComparison>,
    /// Scalars, largest `excess` first.
    pub scalars: Vec<ScalarComparison>,
    /// Signal or scalar names found in only one of the two (each counts as moved).
    pub only_in_baseline: Vec<String>,
    pub only_in_current: Vec<String>,
    pub notes: Vec<String>,
}

impl Report {
    /// Whether anything moved beyond its tolerance (or appeared/disappeared).
    pub fn moved(&self) -> bool {
        self.signals.iter().any(|s| s.moved)
            || self.scalars.iter().any(|s| s.moved)
            || !self.only_in_baseline.is_empty()
            || !self.only_in_current.is_empty()
    }
}

/// Reads a result file: `.csv`, `.json` or (feature `rerun`) `.rrd`, by extension. Only a
/// regular file is read; CSV and JSON no further than [`MAX_TABLE_BYTES`] (whatever size the
/// file reports), recordings streamed. A number that is not finite is refused, naming the
/// line (row) and column.
pub fn load(path: &Path, run_axis: RunAxis) -> Result<Dataset, CompareError> {
    let meta = std::fs::metadata(path).map_err(|e| CompareError::unreadable(path, e))?;
    if !meta.is_file() {
        return Err(CompareError::unreadable(path, "not a regular file"));
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let mut data = match ext.as_str() {
        "csv" | "json" => {
            let bytes = crate::config::input_file::read_bounded(path, MAX_TABLE_BYTES)
                .map_err(|e| CompareError::unreadable(path, e))?;
            let text = String::from_utf8(bytes)
                .map_err(|_| CompareError::unreadable(path, "not UTF-8 text"))?;
            if ext == "csv" {
                result_files::read_csv(&text, run_axis)
            } else {
                result_files::read_json(&text, run_axis)
            }
            .map_err(|e| CompareError::unreadable(path, e))?
        }
        "rrd" => read_rrd(path, run_axis)?,
        _ => {
            return Err(CompareError::unreadable(
                path,
                "unknown extension: expected .csv, .json or .rrd",
            ))
        }
    };
    data.number_tooth_forces();
    Ok(data)
}

#[cfg(feature = "rerun")]
fn read_rrd(path: &Path, run_axis: RunAxis) -> Result<Dataset, CompareError> {
    rrd::read(path, run_axis)
}

#[cfg(not(feature = "rerun"))]
fn read_rrd(path: &Path, _run_axis: RunAxis) -> Result<Dataset, CompareError> {
    Err(CompareError::unreadable(
        path,
        "reading .rrd recordings needs a build with the `rerun` feature",
    ))
}

/// Compares `current` against `baseline`. Fails ([`CompareError::Incompatible`]) for different
/// kinds or axes, a different gear set, different parameters without
/// [`Options::allow_different_config`], or no overlap of the abscissae.
pub fn compare(
    mut baseline: Dataset,
    mut current: Dataset,
    options: &Options,
) -> Result<Report, CompareError> {
    check_comparable(&baseline, &current)?;
    let mut notes = Vec::new();
    if baseline.format != current.format {
        notes.push(format!(
            "different formats ({:?} and {:?}): only the data both carry are compared",
            baseline.format, current.format
        ));
    }
    let parameter_differences = parameter_differences(&baseline, &current, &mut notes);
    if let Some(diffs) = &parameter_differences {
        params::check(diffs, options.allow_different_config).map_err(CompareError::Incompatible)?;
    }
    if options.align == Align::Start {
        baseline.align_start();
        current.align_start();
    }
    let overlap = overlap(&baseline, &current)?;
    baseline.select(&options.signals);
    current.select(&options.signals);
    scalars_both_carry(&mut baseline, &mut current, &mut notes);
    dataset_notes(&baseline, &current, &mut notes);
    let mut only_in_baseline = Vec::new();
    let mut only_in_current = Vec::new();
    let signals = compare_signals(
        &baseline,
        &current,
        overlap,
        options,
        (&mut only_in_baseline, &mut only_in_current),
    );
    let scalars = compare_scalars(
        &baseline,
        &current,
        options,
        (&mut only_in_baseline, &mut only_in_current),
    );
    if signals.is_empty() && scalars.is_empty() {
        return Err(nothing_in_common(options));
    }
    Ok(Report {
        kind: baseline.kind,
        baseline_format: baseline.format,
        current_format: current.format,
        axis: baseline.axis,
        align: if baseline.axis == Axis::Rpm {
            Align::Absolute
        } else {
            options.align
        },
        rel_tolerance: options.tolerance.rel,
        abs_tolerance: options.tolerance.abs,
        overlap,
        parameter_differences,
        signals,
        scalars,
        only_in_baseline,
        only_in_current,
        notes,
    })
}

/// An error unless the two datasets are of one kind, on one axis, and both recordings or
/// both tables.
fn check_comparable(baseline: &Dataset, current: &Dataset) -> Result<(), CompareError> {
    if baseline.kind != current.kind {
        return Err(CompareError::Incompatible(format!(
            "different kinds: the baseline is a {} result, the current a {} result",
            baseline.kind.name(),
            current.kind.name()
        )));
    }
    if baseline.axis != current.axis {
        return Err(CompareError::Incompatible(format!(
            "different axes: {:?} and {:?}",
            baseline.axis, current.axis
        )));
    }
    if (baseline.format == Format::Rrd) != (current.format == Format::Rrd) {
        return Err(CompareError::Incompatible(format!(
            "a recording and a table ({:?} and {:?}): a recording holds decimated frames and other \
             signals, so compare two recordings or two CSV/JSON results",
            baseline.format, current.format
        )));
    }
    Ok(())
}

/// Leaves out, with a note, the scalars of one dataset when the other's format carries none
/// (a CSV file holds no single values: a run's peak-to-peak values, a sweep's critical speeds
/// are in its JSON only), so that a file and its CSV form compare only what both carry.
fn scalars_both_carry(baseline: &mut Dataset, current: &mut Dataset, notes: &mut Vec<String>) {
    let carries = |d: &Dataset| d.format != Format::Csv;
    if carries(baseline) == carries(current) {
        return;
    }
    let (with, side, other) = if carries(baseline) {
        (baseline, "baseline", current.format)
    } else {
        (current, "current", baseline.format)
    };
    let names: Vec<String> = with.scalars.drain(..).map(|s| s.name).collect();
    if !names.is_empty() {
        notes.push(format!(
            "not compared: {} (only the {side} carries them; a {other:?} file holds no single values)",
            names.join(", ")
        ));
    }
}

/// The datasets' own notes: once as both's where they agree, else each with its dataset.
fn dataset_notes(baseline: &Dataset, current: &Dataset, notes: &mut Vec<String>) {
    if baseline.notes == current.notes {
        notes.extend(baseline.notes.iter().map(|n| format!("both: {n}")));
    } else {
        notes.extend(baseline.notes.iter().map(|n| format!("baseline: {n}")));
        notes.extend(current.notes.iter().map(|n| format!("current: {n}")));
    }
}

/// The parameters' differences where both datasets carry parameters; else none, with a note
/// of which carries none.
fn parameter_differences(
    baseline: &Dataset,
    current: &Dataset,
    notes: &mut Vec<String>,
) -> Option<Vec<ParamDiff>> {
    match (&baseline.parameters, &current.parameters) {
        (Some(b), Some(c)) => Some(params::differences(b, c)),
        (b, c) => {
            let which = |d: &Dataset, p: &Option<BTreeMap<String, String>>| match (p, d.format) {
                (Some(_), _) => None,
                (None, Format::Rrd) => Some("a recording without `config/parameters`"),
                (None, _) => Some("a CSV file"),
            };
            let mut what: Vec<&str> = [which(baseline, b), which(current, c)]
                .into_iter()
                .flatten()
                .collect();
            what.dedup();
            notes.push(format!(
                "no parameters to compare ({} carries none): only the data are compared",
                what.join(", ")
            ));
            None
        }
    }
}

/// The signals both datasets carry, compared over `overlap`, largest `excess` first; the names
/// found in only one of them pushed to (`only_in_baseline`, `only_in_current`).
fn compare_signals(
    baseline: &Dataset,
    current: &Dataset,
    overlap: (f64, f64),
    options: &Options,
    (only_in_baseline, only_in_current): (&mut Vec<String>, &mut Vec<String>),
) -> Vec<SignalComparison> {
    let mut signals = Vec::new();
    for b in &baseline.signals {
        match current.signals.iter().find(|c| c.name == b.name) {
            Some(c) => {
                if let Some(r) = compare_signal(b, c, overlap, &options.tolerance) {
                    signals.push(r);
                }
            }
            None => only_in_baseline.push(b.name.clone()),
        }
    }
    only_in_current.extend(
        current
            .signals
            .iter()
            .filter(|c| !baseline.signals.iter().any(|b| b.name == c.name))
            .map(|c| c.name.clone()),
    );
    signals.sort_by(|a, b| b.excess.total_cmp(&a.excess));
    signals
}

/// The scalars both datasets carry, compared, largest `excess` first; the names found in only
/// one of them pushed to (`only_in_baseline`, `only_in_current`).
fn compare_scalars(
    baseline: &Dataset,
    current: &Dataset,
    options: &Options,
    (only_in_baseline, only_in_current): (&mut Vec<String>, &mut Vec<String>),
) -> Vec<ScalarComparison> {
    let mut scalars = Vec::new();
    for b in &baseline.scalars {
        match current.scalars.iter().find(|c| c.name == b.name) {
            Some(c) => scalars.push(compare_scalar(b, c, &options.tolerance)),
            None => only_in_baseline.push(b.name.clone()),
        }
    }
    only_in_current.extend(
        current
            .scalars
            .iter()
            .filter(|c| !baseline.scalars.iter().any(|b| b.name == c.name))
            .map(|c| c.name.clone()),
    );
    scalars.sort_by(|a, b| b.excess.total_cmp(&a.excess));
    scalars
}

/// The error for no signal or scalar in common (among those `options` select).
fn nothing_in_common(options: &Options) -> CompareError {
    CompareError::Incompatible(if options.signals.is_empty() {
        "no signal in common".to_string()
    } else {
        format!(
            "no signal in common matches --signals {}",
            options.signals.join(",")
        )
    })
}

/// The common range of the two datasets' abscissae.
fn overlap(baseline: &Dataset, current: &Dataset) -> Result<(f64, f64), CompareError> {
    let (symbol, unit) = baseline.axis.symbol();
    let (b, c) = match (baseline.range(), current.range()) {
        (Some(b), Some(c)) => (b, c),
        (None, _) => {
            return Err(CompareError::Incompatible(
                "the baseline has no samples".into(),
            ))
        }
        (_, None) => {
            return Err(CompareError::Incompatible(
                "the current has no samples".into(),
            ))
        }
    };
    let (lo, hi) = (b.0.max(c.0), b.1.min(c.1));
    if lo > hi {
        return Err(CompareError::Incompatible(format!(
            "no overlap: the baseline covers {symbol} = {:.6e} … {:.6e} {unit}, the current \
             {:.6e} … {:.6e} {unit}",
            b.0, b.1, c.0, c.1
        )));
    }
    Ok((lo, hi))
}

/// `|c − b|` against `abs + rel·|b|`.
fn compare_scalar(b: &Scalar, c: &Scalar, tol: &Tolerance) -> ScalarComparison {
    let difference = (c.value - b.value).abs();
    let allowed = tol.abs + tol.rel * b.value.abs();
    ScalarComparison {
        name: b.name.clone(),
        unit: b.unit,
        baseline: b.value,
        current: c.value,
        difference,
        allowed,
        excess: align::excess(difference, allowed),
        moved: !align::within(difference, allowed),
    }
}
