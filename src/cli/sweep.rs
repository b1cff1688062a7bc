//! `gearscope sweep`: steady-state peak-to-peak forces over a range of pinion speeds
//! (paper Figs 8–15), in parallel, with a progress bar and Ctrl-C keeping the finished rows.

use anyhow::Context;
use gearscope::analysis::modes::{modes, rad_s_to_rpm};
use gearscope::analysis::spectrum::Signal;
use gearscope::analysis::steady_state::RunSettings;
use gearscope::analysis::sweep::{curve_peaks, sweep, SweepCurve, SweepRow, SweepSettings};
use gearscope::analysis::waterfall::{sweep_with_spectra, Waterfall, WaterfallSettings};
use std::path::PathBuf;
use std::sync::atomic::Ordering;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("json", |a| a.help("Print JSON (rows, peaks, critical speeds) instead of a table")),
    mut_arg("plot", |a| a.help("Write the sweep figure (peak-to-peak curves, critical speeds marked; paper Figs 8–15) to FILE.png or FILE.svg")),
)]
pub struct Args {
    /// First pinion speed [rpm].
    #[arg(long, default_value_t = 600.0, value_parser = super::bounds::rpm)]
    pub from: f64,
    /// Last pinion speed [rpm] (inclusive).
    #[arg(long, default_value_t = 7000.0, value_parser = super::bounds::rpm)]
    pub to: f64,
    /// Speed step [rpm].
    #[arg(long, default_value_t = 10.0, value_parser = super::bounds::sweep_step)]
    pub step: f64,
    /// Coulomb friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings (the four bearing freedoms removed; paper Fig 12).
    #[arg(long)]
    pub stiff_bearings: bool,
    /// Largest number of mesh cycles each speed may take to reach steady state (a speed that
    /// needs more is marked `converged = false`). Gears whose teeth differ settle over whole
    /// revolutions and may need more than the default near a once-per-revolution resonance.
    #[arg(long, default_value_t = RunSettings::default().max_cycles, value_parser = super::bounds::max_cycles)]
    pub max_cycles: usize,
    #[command(flatten)]
    pub output: super::OutputFlags,
    /// Also save the sweep as a Rerun recording (peak-to-peak curves on an `rpm` timeline,
    /// markers at the critical speeds); needs the `rerun` feature.
    #[arg(long, value_name = "FILE.rrd")]
    pub out: Option<PathBuf>,
    /// Write the waterfall (the spectra of every speed's steady-state run, from the same runs)
    /// as long-format CSV to FILE: rpm, signal, order, frequency_hz, amplitude.
    #[arg(long, value_name = "FILE.csv")]
    pub spectra: Option<PathBuf>,
    /// Write the waterfall of --spectra-signal (colour map speed × order, dB) to FILE.png or
    /// FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub spectra_plot: Option<PathBuf>,
    /// The y axis of --spectra-plot: `order` (orders of the pinion rotation) or `hz` (each
    /// speed's orders at order · n / 60 Hz).
    #[arg(long, value_enum, default_value_t = SpectraAxis::Order)]
    pub spectra_axis: SpectraAxis,
    /// The signal of --spectra-plot (a signal name of the spectra CSV).
    #[arg(long, default_value = "gear_bearing_normal", value_parser = signal_name)]
    pub spectra_signal: String,
    /// Highest order kept in the spectra (orders of the pinion rotation; 1 ..= 10 000;
    /// default 5 z_p).
    #[arg(long)]
    pub max_order: Option<f64>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, value_parser = super::bounds::threads)]
    pub threads: usize,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

impl Args {
    /// The files this command line writes, each under its interrupted-sweep name too
    /// (`NAME.partial.EXT`); checked before any work.
    pub fn paths(&self) -> super::FilePaths {
        use super::Kind;
        let outputs = [
            ("--csv", &self.output.csv, Kind::File),
            ("--out", &self.out, Kind::Extension(&["rrd"])),
            ("--spectra", &self.spectra, Kind::File),
            ("--plot", &self.output.plot, Kind::Figure),
            ("--spectra-plot", &self.spectra_plot, Kind::Figure),
        ];
        let mut paths = super::FilePaths::new();
        for (flag, path, kind) in outputs {
            let partial = path.as_deref().map(partial_name);
            paths =
                paths
                    .output(flag, path.as_deref(), kind)
                    .output(flag, partial.as_deref(), kind);
        }
        paths
    }
}

#[derive(Debug, serde::Serialize)]
struct PeakJson {
    curve: &'static str,
    rpm: f64,
    value_n: f64,
    prominence_n: f64,
}

#[derive(Debug, serde::Serialize)]
struct SweepJson<'a> {
    model: String,
    friction_coefficient: f64,
    stiff_bearings: bool,
    /// True when Ctrl-C stopped the sweep early (the rows are those finished).
    interrupted: bool,
    speeds_requested: usize,
    critical_speeds_rpm: Vec<(&'static str, f64)>,
    peaks: Vec<PeakJson>,
    /// Results that are probably wrong, with what to check (empty when none).
    warnings: Vec<gearscope::analysis::plausibility::Warning>,
    rows: &'a [SweepRow],
}

/// clap parser of a signal name (`Signal::name`).
fn signal_name(s: &str) -> Result<String, String> {
    match Signal::ALL.iter().find(|x| x.name() == s) {
        Some(x) => Ok(x.name().to_string()),
        None => Err(format!(
            "allowed: {}",
            Signal::ALL.map(Signal::name).join(", ")
        )),
    }
}

/// The signal a name from [`signal_name`] stands for.
fn signal_of(name: &str) -> Signal {
    Signal::ALL
        .into_iter()
        .find(|x| x.name() == name)
        .unwrap_or(Signal::GearBearingNormal)
}

const CURVES: [(SweepCurve, &str); 5] = [
    (SweepCurve::PinionNormal, "pinion_normal_pp_n"),
    (SweepCurve::PinionFrictional, "pinion_frictional_pp_n"),
    (SweepCurve::GearNormal, "gear_normal_pp_n"),
    (SweepCurve::GearFrictional, "gear_frictional_pp_n"),
    (SweepCurve::MaxToothForce, "max_tooth_force_n"),
];

/// Peaks reported: prominence at least 5 % of the curve's median.
const REPORTED_PROMINENCE: f64 = 0.05;

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    // A period of per-tooth errors the run cannot resolve is refused before any work.
    gearscope::analysis::steady_state::resolvable_error_period(params)?;
    let params = super::with_friction(params, args.mu)?;
    let (settings, total) = checked_settings(args)?;
    if let Some(w) = super::max_cycles_warning(&settings.run, &params)? {
        eprintln!("warning: {w}");
    }
    let early = super::nominal_load_warnings(&params);
    gearscope::dynamics::stability::check_integrable(&params, args.stiff_bearings)?;
    let (model, model_name, mean_stiffness, _) = super::explain_failure(
        super::modes::solver_model(&args.model, &params),
        "the sweep's mesh model",
        !early.is_empty(),
    )?;
    let warnings = stiffness_warnings(args, &params, mean_stiffness, early);

    let spectra = spectra_settings(args, &params);
    let started = std::time::Instant::now();
    let (rows, waterfall, interrupted) = super::explain_failure(
        sweep_with_progress(model.as_ref(), &params, &settings, spectra.as_ref(), total),
        "the sweep",
        !warnings.is_empty(),
    )?;
    let elapsed = started.elapsed().as_secs_f64();

    let status = SweepStatus {
        finished: rows.len(),
        requested: total,
    };
    let csv_written = match &args.output.csv {
        Some(path) => Some(write_csv(path, &rows, status)?),
        None => None,
    };
    if let (Some(path), Some(w)) = (&args.spectra, &waterfall) {
        write_spectra_csv(path, w, status)?;
    }
    let m = modes(&params, mean_stiffness)?;
    let critical: Vec<(&'static str, f64)> = m
        .critical_speeds()
        .iter()
        .map(|c| (c.name, rad_s_to_rpm(c.rad_s)))
        .collect();
    write_figures(
        args,
        &params,
        status,
        &rows,
        waterfall.as_ref(),
        &critical,
        &m,
    )?;
    let peaks = reported_peaks(&rows, status);
    if args.output.json {
        let out = SweepJson {
            model: model_name.clone(),
            friction_coefficient: params.mesh.friction_coefficient,
            stiff_bearings: args.stiff_bearings,
            interrupted,
            speeds_requested: total,
            critical_speeds_rpm: critical,
            peaks,
            warnings,
            rows: &rows,
        };
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
    } else {
        let summary = Summary {
            model_name: &model_name,
            friction_coefficient: params.mesh.friction_coefficient,
            total,
            elapsed,
            mesh_stiffness: m.mesh_stiffness,
        };
        super::emit(&human(args, &summary, &rows, &critical, &peaks))?;
    }
    warn_back_flank_contact(&rows);
    if interrupted {
        anyhow::bail!(
            "interrupted: {} of {} speeds finished (no peaks computed){}",
            rows.len(),
            total,
            csv_written
                .map(|p| format!(", finished rows written to {}", p.display()))
                .unwrap_or_default()
        );
    }
    Ok(())
}

/// The `--plot` figure, the `--spectra-plot` waterfall and the `--out` recording, each under
/// its partial name if the sweep was interrupted ([`SweepStatus::output_path`]).
fn write_figures(
    args: &Args,
    params: &gearscope::Params,
    status: SweepStatus,
    rows: &[SweepRow],
    waterfall: Option<&Waterfall>,
    critical: &[(&'static str, f64)],
    m: &gearscope::analysis::modes::Modes,
) -> anyhow::Result<()> {
    if let Some(path) = &args.output.plot {
        let title = figure_title(args, params, status);
        write_sweep_plot(&status.output_path(path), rows, critical, &title)?;
    }
    if let (Some(path), Some(w)) = (&args.spectra_plot, waterfall) {
        write_waterfall_plot(
            &status.output_path(path),
            w,
            signal_of(&args.spectra_signal),
            args.spectra_axis,
        )?;
    }
    if let Some(path) = &args.out {
        write_recording(&status.output_path(path), rows, waterfall, m, status)?;
    }
    Ok(())
}

/// The sweep's settings and number of speeds, after every flag is checked (before any
/// computing; a huge speed count allocates nothing; the output paths are [`Args::paths`]).
fn checked_settings(args: &Args) -> anyhow::Result<(SweepSettings, usize)> {
    if args.out.is_some() && !cfg!(feature = "rerun") {
        // Say so before the sweep, not after minutes of solving.
        return Err(recording_unsupported());
    }
    let settings = SweepSettings {
        from_rpm: args.from,
        to_rpm: args.to,
        step_rpm: args.step,
        stiff_bearings: args.stiff_bearings,
        threads: args.threads,
        run: RunSettings {
            max_cycles: args.max_cycles,
            ..SweepSettings::default().run
        },
    };
    if args.to < args.from {
        return Err(gearscope::Error::out_of_range(
            "--to",
            args.to,
            format!(">= --from ({} rpm)", args.from),
        )
        .into());
    }
    let count = ((args.to - args.from) / args.step + 1e-9).floor() as u64 + 1;
    gearscope::config::limits::SWEEP_SPEEDS
        .check("--from/--to/--step (number of speeds)", count)?;
    let total = settings.speeds()?.len();
    if let Some(o) = args.max_order {
        super::check_range("--max-order", o, 1.0, 1e4)?;
    }
    Ok((settings, total))
}

/// The plausibility warnings of the sweep: those of the nominal load (`early`, already
/// printed) and the FE model's mean stiffness against ISO 6336-1 (printed now); kept for JSON.
fn stiffness_warnings(
    args: &Args,
    params: &gearscope::Params,
    mean_stiffness: f64,
    early: Vec<gearscope::analysis::plausibility::Warning>,
) -> Vec<gearscope::analysis::plausibility::Warning> {
    use gearscope::analysis::plausibility as p;
    let mut w = early;
    if args.model.model == super::ModelKind::Fe {
        w.extend(super::report_warnings(
            p::mesh_stiffness_check(params, mean_stiffness)
                .into_iter()
                .collect(),
        ));
    }
    w
}

/// The waterfall's settings when an output needs the spectra (--spectra, --spectra-plot, and
/// --out, whose recording holds them on the `rpm` timeline), else `None` (a plain sweep).
fn spectra_settings(args: &Args, params: &gearscope::Params) -> Option<WaterfallSettings> {
    let wanted = args.spectra.is_some() || args.spectra_plot.is_some() || args.out.is_some();
    wanted.then(|| {
        let mut s = WaterfallSettings::for_params(params);
        if let Some(o) = args.max_order {
            s.max_order = o;
        }
        s
    })
}

/// The title of the sweep's figures: μ, the bearings, and a partial sweep's note.
fn figure_title(args: &Args, params: &gearscope::Params, status: SweepStatus) -> String {
    format!(
        "Peak-to-peak bearing forces, μ = {}, {} bearings{}",
        params.mesh.friction_coefficient,
        if args.stiff_bearings {
            "stiff"
        } else {
            "elastic"
        },
        if status.complete() {
            String::new()
        } else {
            format!(
                " (INTERRUPTED: {} of {} speeds)",
                status.finished, status.requested
            )
        }
    )
}

/// Runs the sweep with a progress bar (and the spectra when `spectra` is given). First Ctrl-C:
/// the speeds in flight finish and the finished rows are kept (`true`: interrupted); second
/// Ctrl-C: leave at once (no output file is left half-written).
fn sweep_with_progress(
    model: &dyn gearscope::compliance::MeshForceModel,
    params: &gearscope::Params,
    settings: &SweepSettings,
    spectra: Option<&WaterfallSettings>,
    total: usize,
) -> anyhow::Result<(Vec<SweepRow>, Option<Waterfall>, bool)> {
    super::interrupt::graceful(true);
    let cancel = super::interrupt::cancel_flag();
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} speeds (eta {eta}) {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let progress = |p: gearscope::analysis::sweep::SweepProgress| {
        bar.set_position(p.done as u64);
        bar.set_message(format!("{:.0} rpm", p.rpm));
    };
    let (rows, waterfall) = match spectra {
        Some(s) => {
            let (rows, w) = sweep_with_spectra(model, params, settings, s, &progress, &cancel)?;
            (rows, Some(w))
        }
        None => (sweep(model, params, settings, &progress, &cancel)?, None),
    };
    bar.finish_and_clear();
    let interrupted = cancel.load(Ordering::SeqCst) && rows.len() < total;
    Ok((rows, waterfall, interrupted))
}

/// The peaks of every curve, or none for an incomplete sweep: peaks are never looked for
/// across missing speeds.
fn reported_peaks(rows: &[SweepRow], status: SweepStatus) -> Vec<PeakJson> {
    CURVES
        .iter()
        .filter(|_| status.complete())
        .flat_map(|&(curve, name)| {
            curve_peaks(rows, curve, REPORTED_PROMINENCE)
                .into_iter()
                .map(move |p| PeakJson {
                    curve: name,
                    rpm: p.rpm,
                    value_n: p.value,
                    prominence_n: p.prominence,
                })
        })
        .collect()
}

/// What the human summary says about the sweep as a whole.
struct Summary<'a> {
    model_name: &'a str,
    friction_coefficient: f64,
    total: usize,
    elapsed: f64,
    mesh_stiffness: f64,
}

/// The human summary: a title line, the table of rows, the critical speeds, the peaks and the
/// unconverged speeds and losses of contact.
fn human(
    args: &Args,
    s: &Summary,
    rows: &[SweepRow],
    critical: &[(&'static str, f64)],
    peaks: &[PeakJson],
) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Sweep {}–{} rpm step {} ({}, μ = {}, {} bearings): {} of {} speeds in {:.1} s",
        args.from,
        args.to,
        args.step,
        s.model_name,
        s.friction_coefficient,
        if args.stiff_bearings {
            "stiff"
        } else {
            "elastic"
        },
        rows.len(),
        s.total,
        s.elapsed
    );
    let _ = writeln!(
        o,
        "{:>7} {:>11} {:>11} {:>11} {:>11} {:>11} {:>5} {:>6}",
        "rpm", "pin_n_pp", "pin_f_pp", "gear_n_pp", "gear_f_pp", "max_F", "conv", "cycles"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:>7.0} {:>11.1} {:>11.1} {:>11.1} {:>11.1} {:>11.1} {:>5} {:>6}",
            r.rpm,
            r.pinion_normal_pp_n,
            r.pinion_frictional_pp_n,
            r.gear_normal_pp_n,
            r.gear_frictional_pp_n,
            r.max_tooth_force_n,
            r.converged,
            r.cycles
        );
    }
    let _ = writeln!(
        o,
        "Critical speeds (eqs 41–43, c = {:.3e} N/m):",
        s.mesh_stiffness
    );
    for (name, rpm) in critical {
        let _ = writeln!(o, "  {name:<24} {rpm:>7.0} rpm");
    }
    let _ = writeln!(
        o,
        "Peaks (prominence ≥ {:.0} % of the median):",
        REPORTED_PROMINENCE * 100.0
    );
    for p in peaks {
        let _ = writeln!(
            o,
            "  {:<24} {:>7.0} rpm  {:>10.1} N (prominence {:.1} N)",
            p.curve, p.rpm, p.value_n, p.prominence_n
        );
    }
    let unconverged = rows.iter().filter(|r| !r.converged).count();
    if unconverged > 0 {
        let _ = writeln!(
            o,
            "warning: {unconverged} speeds did not reach the steady-state criterion"
        );
    }
    let parted = speeds_where(rows, |r| r.contact_loss_fraction > 0.0);
    if !parted.is_empty() {
        let _ = writeln!(
            o,
            "loss of contact (teeth parted) at {} speeds: {} rpm",
            parted.len(),
            parted.join(", ")
        );
    }
    o
}

/// Back-flank contact is outside eqs 1–17: said on stderr whatever the output format.
fn warn_back_flank_contact(rows: &[SweepRow]) {
    let closed = speeds_where(rows, SweepRow::back_flank_contact);
    if !closed.is_empty() {
        eprintln!(
            "warning: the back flanks touched (backlash closed) at {} speeds: {} rpm \
             (rattle; back-flank contact is outside eqs 1–17, modelled by the mirrored flanks)",
            closed.len(),
            closed.join(", ")
        );
    }
}

/// The speeds [rpm] of the rows that satisfy `pred`.
fn speeds_where(rows: &[SweepRow], pred: impl Fn(&SweepRow) -> bool) -> Vec<String> {
    rows.iter()
        .filter(|r| pred(r))
        .map(|r| format!("{:.0}", r.rpm))
        .collect()
}

/// How much of the requested sweep finished.
#[derive(Debug, Clone, Copy)]
struct SweepStatus {
    finished: usize,
    requested: usize,
}

impl SweepStatus {
    fn complete(self) -> bool {
        self.finished == self.requested
    }

    /// Where an output goes: the path asked for when the sweep is complete, else its
    /// `NAME.partial.EXT` form (so a file under the asked name is always a whole sweep).
    fn output_path(self, path: &std::path::Path) -> std::path::PathBuf {
        if self.complete() {
            path.to_path_buf()
        } else {
            partial_name(path)
        }
    }

    /// The line that marks an interrupted sweep's files.
    fn note(self) -> String {
        format!(
            "interrupted: {} of {} speeds finished; the rows are every finished speed, \
             the missing speeds are absent and no peaks were computed",
            self.finished, self.requested
        )
    }
}

/// `sweep.csv` → `sweep.partial.csv`.
fn partial_name(path: &std::path::Path) -> std::path::PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    match path.extension() {
        Some(ext) => path.with_file_name(format!("{stem}.partial.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!("{stem}.partial")),
    }
}

/// Writes the rows (atomically); an interrupted sweep goes to `NAME.partial.csv` with a first
/// comment line that says so. Returns the path written.
fn write_csv(
    path: &std::path::Path,
    rows: &[SweepRow],
    status: SweepStatus,
) -> anyhow::Result<std::path::PathBuf> {
    let target = status.output_path(path);
    let mut text = String::new();
    if !status.complete() {
        text.push_str(&format!("# {}\n", status.note()));
    }
    text.push_str(SweepRow::CSV_HEADER);
    text.push('\n');
    for r in rows {
        text.push_str(&r.csv_line());
        text.push('\n');
    }
    gearscope::output::write_text_atomically(&target, &text)
        .with_context(|| format!("writing {}", target.display()))?;
    Ok(target)
}

/// The waterfall as long-format CSV text: a header, then rpm, signal, order, frequency_hz,
/// amplitude (in the signal's unit) per line.
pub(crate) fn spectra_csv(w: &Waterfall) -> String {
    use std::fmt::Write as _;
    let mut text = String::from("rpm,signal,order,frequency_hz,amplitude\n");
    for p in w.points() {
        let _ = writeln!(
            text,
            "{},{},{},{},{:e}",
            p.rpm,
            p.signal.name(),
            p.order,
            p.frequency_hz,
            p.amplitude
        );
    }
    text
}

/// Writes the waterfall as long-format CSV (atomically), the interrupted sweep's to
/// `NAME.partial.csv` with its first comment line, as [`write_csv`].
fn write_spectra_csv(
    path: &std::path::Path,
    w: &Waterfall,
    status: SweepStatus,
) -> anyhow::Result<std::path::PathBuf> {
    use std::fmt::Write as _;
    let target = status.output_path(path);
    let mut text = String::new();
    if !status.complete() {
        let _ = writeln!(text, "# {}", status.note());
    }
    text.push_str(&spectra_csv(w));
    gearscope::output::write_text_atomically(&target, &text)
        .with_context(|| format!("writing {}", target.display()))?;
    Ok(target)
}

super::figure_fn! {
    "--plot";
    fn write_sweep_plot(
        path: &std::path::Path,
        rows: &[SweepRow],
        critical: &[(&'static str, f64)],
        title: &str,
    ) -> anyhow::Result<()> {
        let critical: Vec<(String, f64)> = critical.iter().map(|&(n, r)| (n.to_string(), r)).collect();
        let chart = crate::plot::figures::sweep_chart(rows, &critical, title);
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}

/// The y axis of the waterfall figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SpectraAxis {
    /// Orders of the pinion rotation.
    Order,
    /// Frequency [Hz].
    Hz,
}

super::figure_fn! {
    "--spectra-plot";
    fn write_waterfall_plot(
        path: &std::path::Path,
        w: &Waterfall,
        signal: Signal,
        axis: SpectraAxis,
    ) -> anyhow::Result<()> {
        let map = match axis {
            SpectraAxis::Order => crate::plot::figures::waterfall_map(w, signal),
            SpectraAxis::Hz => crate::plot::figures::waterfall_map_hz(w, signal),
        }
        .ok_or_else(|| anyhow::anyhow!("--spectra-plot: no {} spectra to draw", signal.name()))?;
        crate::plot::draw_figure(&map, path, crate::plot::DEFAULT_SIZE)
    }
}

/// Saves the sweep as a Rerun recording (written to a temporary name, renamed when complete).
#[cfg(feature = "rerun")]
fn write_recording(
    path: &std::path::Path,
    rows: &[SweepRow],
    waterfall: Option<&Waterfall>,
    m: &gearscope::analysis::modes::Modes,
    status: SweepStatus,
) -> anyhow::Result<()> {
    use gearscope::record::{self, CriticalSpeed, SweepPoint};
    let points: Vec<SweepPoint> = rows.iter().map(SweepPoint::from).collect();
    let critical = CriticalSpeed::from_modes(m, 5);
    let (rec, storage) = record::memory_recording()?;
    record::log_sweep(&rec, &points, &critical)?;
    if let Some(w) = waterfall {
        record::log_waterfall(&rec, w)?;
    }
    let text = if status.complete() {
        format!("complete: {} speeds", status.finished)
    } else {
        status.note()
    };
    rec.log_static("sweep/status", &rerun::TextDocument::new(text))
        .map_err(|e| anyhow::anyhow!("recording the sweep status: {e}"))?;
    let size = record::save_atomically(path, &storage)?;
    eprintln!(
        "wrote {} ({:.2} MB): {} speeds",
        path.display(),
        size as f64 / 1e6,
        rows.len()
    );
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn write_recording(
    _path: &std::path::Path,
    _rows: &[SweepRow],
    _waterfall: Option<&Waterfall>,
    _m: &gearscope::analysis::modes::Modes,
    _status: SweepStatus,
) -> anyhow::Result<()> {
    Err(recording_unsupported())
}

fn recording_unsupported() -> anyhow::Error {
    gearscope::Error::out_of_range(
        "--out",
        "FILE.rrd",
        "only in a build with the `rerun` feature (cargo build --features rerun)",
    )
    .into()
}
