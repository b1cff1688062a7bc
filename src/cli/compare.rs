//! `gearscope compare`: a regression gate between a baseline result and a current one (see
//! [`gearscope::compare`] for what is compared and how the tolerance works).
//!
//! Exit codes: 0 everything within tolerance, 1 something moved, 2 unusable input (unreadable or
//! truncated files, different kinds, a different gear set, different parameters without
//! `--allow-different-config`, no overlap, bad flags).

use gearscope::compare::{self, Align, Options, Report, RunAxis, Tolerance};
use std::path::PathBuf;
use std::process::ExitCode;

/// Timeline a run is compared on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AxisArg {
    /// Simulated time [s].
    Time,
    /// Pinion angle Γp [°].
    Angle,
}

/// How time/angle abscissae are aligned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AlignArg {
    /// Each measured from its output's first sample (steady-state windows start after a whole,
    /// run-dependent number of mesh cycles).
    Start,
    /// As written in the files.
    Absolute,
}

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The reference result (.csv, .json or .rrd).
    pub baseline: PathBuf,
    /// The result to check against it (same kind).
    pub current: PathBuf,
    /// Relative tolerance: |current − baseline| ≤ ABS + REL × max|baseline| per signal.
    #[arg(long, value_name = "REL", default_value_t = 1e-3)]
    pub tolerance: f64,
    /// Absolute tolerance, in each signal's SI unit (N, m, N/m, rpm).
    #[arg(long, value_name = "VALUE", default_value_t = 0.0)]
    pub abs_tolerance: f64,
    /// Compare only signals whose names start with one of these (comma-separated), e.g.
    /// `bearing_force,transmission_error`.
    #[arg(long, value_delimiter = ',', value_name = "PREFIX,…")]
    pub signals: Vec<String>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Compare even when the parameters differ (a different gear set is still refused).
    #[arg(long)]
    pub allow_different_config: bool,
    /// Timeline of run results.
    #[arg(long, value_enum, default_value_t = AxisArg::Time)]
    pub axis: AxisArg,
    /// Alignment of the time/angle abscissae (sweeps are always compared on absolute rpm).
    #[arg(long, value_enum, default_value_t = AlignArg::Start)]
    pub align: AlignArg,
    /// Write both results overlaid to DIFF.rrd (baseline/… and current/…); needs the `rerun`
    /// feature.
    #[arg(long, value_name = "DIFF.rrd")]
    pub out: Option<PathBuf>,
}

impl Args {
    /// The files this command line reads and writes: `--out` must end in `.rrd` and name
    /// neither input (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        super::FilePaths::new()
            .input("<BASELINE>", Some(&self.baseline))
            .input("<CURRENT>", Some(&self.current))
            .output(
                "--out",
                self.out.as_deref(),
                super::Kind::Extension(&["rrd"]),
            )
    }
}

/// Runs the comparison and maps the outcome to the exit code.
pub fn run(args: &Args) -> ExitCode {
    match gate(args) {
        Ok(false) => ExitCode::SUCCESS,
        Ok(true) => ExitCode::from(1),
        Err(e) => {
            eprintln!("gearscope compare: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn check_tolerance(flag: &str, v: f64) -> anyhow::Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(gearscope::Error::out_of_range(flag, v, "finite and ≥ 0").into())
    }
}

/// Whether something moved; an error for unusable input.
fn gate(args: &Args) -> anyhow::Result<bool> {
    check_tolerance("--tolerance", args.tolerance)?;
    check_tolerance("--abs-tolerance", args.abs_tolerance)?;
    if args.out.is_some() && !cfg!(feature = "rerun") {
        return Err(gearscope::Error::out_of_range(
            "--out",
            "DIFF.rrd",
            "only in a build with the `rerun` feature",
        )
        .into());
    }
    let run_axis = match args.axis {
        AxisArg::Time => RunAxis::Time,
        AxisArg::Angle => RunAxis::PinionAngle,
    };
    let options = Options {
        tolerance: Tolerance {
            rel: args.tolerance,
            abs: args.abs_tolerance,
        },
        signals: args.signals.clone(),
        align: match args.align {
            AlignArg::Start => Align::Start,
            AlignArg::Absolute => Align::Absolute,
        },
        allow_different_config: args.allow_different_config,
    };
    let baseline = compare::load(&args.baseline, run_axis)?;
    let current = compare::load(&args.current, run_axis)?;
    let overlay = args
        .out
        .as_ref()
        .map(|_| (baseline.clone(), current.clone()));
    let report = compare::compare(baseline, current, &options)?;
    if let (Some(path), Some((b, c))) = (&args.out, overlay) {
        write_overlay(path, &b, &c, &options)?;
    }
    let moved = report.moved();
    if args.json {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            baseline: String,
            current: String,
            moved: bool,
            #[serde(flatten)]
            report: &'a Report,
        }
        let out = Out {
            baseline: args.baseline.display().to_string(),
            current: args.current.display().to_string(),
            moved,
            report: &report,
        };
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
    } else {
        super::emit(&human(args, &report))?;
    }
    Ok(moved)
}

#[cfg(feature = "rerun")]
fn write_overlay(
    path: &std::path::Path,
    b: &compare::Dataset,
    c: &compare::Dataset,
    options: &Options,
) -> anyhow::Result<()> {
    let size = compare::rrd::write_overlay(path, b, c, options)?;
    eprintln!(
        "wrote {} ({:.2} MB): baseline/… and current/… overlaid",
        path.display(),
        size as f64 / 1e6
    );
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn write_overlay(
    _path: &std::path::Path,
    _b: &compare::Dataset,
    _c: &compare::Dataset,
    _options: &Options,
) -> anyhow::Result<()> {
    anyhow::bail!("--out DIFF.rrd needs a build with the `rerun` feature")
}

/// `t = 1.234e-4 s`, `n = 2000 rpm`.
fn at(axis: compare::Axis, x: f64) -> String {
    let (symbol, unit) = axis.symbol();
    match axis {
        compare::Axis::Rpm => format!("{symbol} = {x:.0} {unit}"),
        compare::Axis::PinionAngle => format!("{symbol} = {x:.3}{unit}"),
        compare::Axis::Time => format!("{symbol} = {x:.4e} {unit}"),
    }
}

/// The human report: parameters first, then what moved, largest first.
fn human(args: &Args, r: &Report) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    write_inputs(&mut s, args, r);
    write_verdict(&mut s, r);
    write_signals(&mut s, r);
    write_scalars(&mut s, r);
    for n in &r.only_in_baseline {
        let _ = writeln!(s, "✗ {n}: only in the baseline");
    }
    for n in &r.only_in_current {
        let _ = writeln!(s, "✗ {n}: only in the current");
    }
    s
}

/// The inputs: the two files and their formats, the parameter differences, the notes and the
/// axis and tolerance of the comparison.
fn write_inputs(s: &mut String, args: &Args, r: &Report) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "compare {} ({} {:?}) → {} ({:?})",
        args.baseline.display(),
        r.kind.name(),
        r.baseline_format,
        args.current.display(),
        r.current_format
    );
    match &r.parameter_differences {
        Some(d) if d.is_empty() => {
            let _ = writeln!(s, "parameters: identical");
        }
        Some(d) => {
            let _ = writeln!(
                s,
                "PARAMETERS DIFFER ({} key(s); compared anyway, --allow-different-config):",
                d.len()
            );
            for p in d {
                let _ = writeln!(s, "  {}", compare::describe_param(p));
            }
        }
        None => {}
    }
    for n in &r.notes {
        let _ = writeln!(s, "note: {n}");
    }
    let (symbol, unit) = r.axis.symbol();
    let _ = writeln!(
        s,
        "aligned on {symbol} [{unit}]{}, overlap {} … {}; tolerance |Δ| ≤ {} + {} × max|baseline| per signal",
        match (r.axis, r.align) {
            (compare::Axis::Rpm, _) => "",
            (_, Align::Start) => " from each output's start",
            (_, Align::Absolute) => " as written",
        },
        fmt_x(r.axis, r.overlap.0),
        fmt_x(r.axis, r.overlap.1),
        r.abs_tolerance,
        r.rel_tolerance
    );
}

/// The verdict (how many signals and scalars moved) and the signal table's header.
fn write_verdict(s: &mut String, r: &Report) {
    use std::fmt::Write as _;
    let moved_signals = r.signals.iter().filter(|c| c.moved).count();
    let moved_scalars = r.scalars.iter().filter(|c| c.moved).count();
    let _ = writeln!(
        s,
        "{}: {moved_signals} of {} signals and {moved_scalars} of {} scalars outside tolerance{}",
        if r.moved() { "MOVED" } else { "OK" },
        r.signals.len(),
        r.scalars.len(),
        if r.only_in_baseline.is_empty() && r.only_in_current.is_empty() {
            String::new()
        } else {
            format!(
                "; {} only in the baseline, {} only in the current",
                r.only_in_baseline.len(),
                r.only_in_current.len()
            )
        }
    );
    let _ = writeln!(
        s,
        "  {:<34} {:>22} {:>12} {:>12} {:>12} {:>9}  baseline → current",
        "signal", "where (largest |Δ|)", "|Δ|", "allowed", "scale", "|Δ|/allow"
    );
}

/// One line per signal: where its largest |Δ| is, against what it was allowed.
fn write_signals(s: &mut String, r: &Report) {
    use std::fmt::Write as _;
    for c in &r.signals {
        let _ = writeln!(
            s,
            "{} {:<34} {:>22} {:>12.4e} {:>12.4e} {:>12.4e} {:>9.3}  {:.6e} → {:.6e} {}{}",
            if c.moved { "✗" } else { " " },
            c.name,
            at(r.axis, c.at),
            c.max_difference,
            c.allowed,
            c.scale,
            c.excess,
            c.baseline_value,
            c.current_value,
            c.unit,
            exceeded(r.axis, c)
        );
    }
}

/// The scalars within tolerance in one line, each moved one in its own.
fn write_scalars(s: &mut String, r: &Report) {
    use std::fmt::Write as _;
    let quiet = r.scalars.iter().filter(|c| !c.moved).count();
    if quiet > 0 {
        let largest = r
            .scalars
            .iter()
            .filter(|c| !c.moved)
            .map(|c| c.excess)
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  {quiet} scalars (critical speeds, peak-to-peak values) within tolerance, largest |Δ|/allowed {largest:.3}"
        );
    }
    for c in r.scalars.iter().filter(|c| c.moved) {
        let _ = writeln!(
            s,
            "{} {:<34} {:>22} {:>12.4e} {:>12.4e} {:>12.4e} {:>9.3}  {:.6e} → {:.6e} {}",
            if c.moved { "✗" } else { " " },
            c.name,
            "(single value)",
            c.difference,
            c.allowed,
            c.baseline.abs(),
            c.excess,
            c.baseline,
            c.current,
            c.unit
        );
    }
}

fn fmt_x(axis: compare::Axis, x: f64) -> String {
    let (_, unit) = axis.symbol();
    match axis {
        compare::Axis::Time => format!("{x:.4e} {unit}"),
        compare::Axis::PinionAngle => format!("{x:.3}{unit}"),
        compare::Axis::Rpm => format!("{x:.0} {unit}"),
    }
}

/// Out-of-tolerance abscissae listed per signal in the human report (the JSON has more).
const LISTED: usize = 6;

/// `; outside at 3 of 41 points: n = 2000 rpm, …` for a moved signal.
fn exceeded(axis: compare::Axis, c: &compare::SignalComparison) -> String {
    if !c.moved {
        return String::new();
    }
    let (symbol, unit) = axis.symbol();
    let list: Vec<String> = c
        .exceeded_at
        .iter()
        .take(LISTED)
        .map(|&x| fmt_x(axis, x).trim_end_matches(unit).trim().to_string())
        .collect();
    format!(
        "; outside at {} of {} points: {symbol} = {}{} {unit}",
        c.exceedances,
        c.points,
        list.join(", "),
        if c.exceedances > list.len() {
            ", …"
        } else {
            ""
        }
    )
}
