//! `gearscope report --out DIR`: the paper's analyses (Vedmar & Andersson 2003, §4) as files —
//! each figure as PNG and SVG, its CSV, and a static `index.html` (no scripts) that shows them
//! with a line on what each means and the paper figure it corresponds to.
//!
//! The analyses: the static mesh at μ = 0.05 (Fig. 6), the 2000 rpm steady state (Fig. 7) and
//! its spectra, the sweeps 600–7000 rpm with μ = 0.05 (Figs 8–11, 13), μ = 0 (Fig. 14 style)
//! and stiff bearings (Fig. 12), the critical speeds of eqs 41–43, the friction estimate of
//! eqs 44–47, the waterfall of the μ = 0.05 sweep, the Campbell diagram with that sweep on
//! top, and the dynamic factor beside ISO 6336-1. One mesh model (built once) serves them all.
//!
//! Every file is written atomically ([`gearscope::output::write_atomically`], the figures too),
//! and `index.html` last, after an earlier report's index was removed first: Ctrl-C (the default
//! handler of [`super::interrupt`]) removes the file in flight and leaves only complete files and
//! no index.
//
// Without the `plot` feature the command refuses at once (`run`, [`super::require_plot`]): its
// figure code is compiled only with the feature ([`super::figure_only`]).

use super::run::ModelArgs;
use gearscope::analysis::campbell::campbell;
use gearscope::analysis::dynamic_factor::{
    dynamic_factor, iso_method_b, DynamicFactorRow, IsoSettings,
};
use gearscope::analysis::friction_estimate::{
    friction_estimate, static_frictional_force, FrictionEstimate, FrictionEstimateSettings,
};
use gearscope::analysis::modes::{modes, rad_s_to_rpm, Modes};
use gearscope::analysis::spectrum::{run_spectra, Signal, SignalGroup, SpectrumSettings};
use gearscope::analysis::static_mesh::{static_mesh, StaticSettings};
use gearscope::analysis::steady_state::{steady_state, RunSettings};
use gearscope::analysis::sweep::{sweep, SweepProgress, SweepRow, SweepSettings};
use gearscope::analysis::waterfall::{sweep_with_spectra, WaterfallSettings};
use gearscope::compliance::MeshForceModel;
use gearscope::Params;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created if missing; files in it of the same names are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// First speed of the sweeps [rpm] (paper: 600).
    #[arg(long, default_value_t = 600.0, value_parser = super::bounds::rpm)]
    pub from: f64,
    /// Last speed of the sweeps [rpm] (paper: 7000).
    #[arg(long, default_value_t = 7000.0, value_parser = super::bounds::rpm)]
    pub to: f64,
    /// Speed step of the sweeps [rpm] (paper figures: 10; a coarse step gives a quick report).
    #[arg(long, default_value_t = 10.0, value_parser = super::bounds::sweep_step)]
    pub step: f64,
    /// Speed of the time history and its spectra [rpm] (paper Fig. 7: 2000).
    #[arg(long, default_value_t = 2000.0, value_parser = super::bounds::rpm)]
    pub rpm: f64,
    /// Figure size in pixels, WIDTHxHEIGHT (each 200 ..= 8000).
    #[arg(long, default_value = "1200x800", value_parser = figure_size)]
    pub size: (u32, u32),
    /// Worker threads of the sweeps (0: one per core).
    #[arg(long, default_value_t = 0, value_parser = super::bounds::threads)]
    pub threads: usize,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The figures of the report, each written as `STEM.png` and `STEM.svg`.
const FIGURES: [&str; 11] = [
    "static",
    "run",
    "spectrum",
    "sweep_mu005",
    "waterfall",
    "waterfall_hz",
    "sweep_mu0",
    "sweep_stiff",
    "friction_estimate",
    "campbell",
    "dynamic_factor",
];

/// The tables of the report.
const TABLES: [&str; 11] = [
    "static.csv",
    "run.csv",
    "spectrum.csv",
    "modes.csv",
    "sweep_mu005.csv",
    "waterfall.csv",
    "sweep_mu0.csv",
    "sweep_stiff.csv",
    "friction_estimate.csv",
    "campbell.csv",
    "dynamic_factor.csv",
];

/// The index, written last.
const INDEX: &str = "index.html";

/// Every file the report writes in its folder.
fn report_files() -> impl Iterator<Item = String> {
    FIGURES
        .iter()
        .flat_map(|stem| [format!("{stem}.png"), format!("{stem}.svg")])
        .chain(TABLES.iter().map(|t| t.to_string()))
        .chain([INDEX.to_string()])
}

impl Args {
    /// The folder and the files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        super::FilePaths::new().folder("--out", &self.out, report_files())
    }
}

/// clap parser of `--size`: `WIDTHxHEIGHT`, each side 200 ..= 8000 px.
fn figure_size(s: &str) -> Result<(u32, u32), String> {
    let allowed = "allowed: WIDTHxHEIGHT, each 200 ..= 8000 px (e.g. 1200x800)";
    let (w, h) = s.split_once(['x', 'X']).ok_or(allowed)?;
    let side = |v: &str| -> Result<u32, String> {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (200..=8000).contains(v))
            .ok_or_else(|| allowed.to_string())
    };
    Ok((side(w)?, side(h)?))
}

/// The friction coefficient of the paper's analyses (§4).
const PAPER_MU: f64 = 0.05;

/// One section of the index: a figure (PNG + SVG under `stem`), the CSVs it was drawn from.
struct Entry {
    title: String,
    /// The paper figure or equation it corresponds to.
    paper: &'static str,
    /// What it shows, one line.
    what: String,
    /// Figure file stem (`stem.png`, `stem.svg`), if the entry has a figure.
    figure: Option<String>,
    csv: Vec<String>,
}

/// The report being written: its folder, figure size, entries so far and the progress bar.
struct Report {
    dir: PathBuf,
    size: (u32, u32),
    entries: Vec<Entry>,
    bar: indicatif::ProgressBar,
}

impl Report {
    fn path(&self, name: &str) -> PathBuf {
        // Every file is in the list checked before any work ([`Args::paths`]).
        debug_assert!(
            report_files().any(|f| f == name),
            "{name} not in report_files"
        );
        self.dir.join(name)
    }

    fn csv(&self, name: &str, text: &str) -> anyhow::Result<()> {
        gearscope::output::write_text_atomically(&self.path(name), text)?;
        Ok(())
    }

    fn stage(&self, message: &str) {
        self.bar.set_message(message.to_string());
    }

    fn step(&self) {
        self.bar.inc(1);
    }
}

super::figure_only! {
    items
    impl Report {
        /// Draws `figure` to `stem.png` and `stem.svg` in the report's folder.
        fn figure<F: crate::plot::Figure>(&self, stem: &str, figure: &F) -> anyhow::Result<()> {
            for ext in ["png", "svg"] {
                crate::plot::draw_figure(figure, &self.path(&format!("{stem}.{ext}")), self.size)?;
            }
            Ok(())
        }
    }
}

/// Checks the flags before any work, creates the output folder (its paths are checked with
/// [`Args::paths`]) and removes an earlier report's index, so that an index is only ever
/// beside the figures it names; returns the sweep settings with μ left to each sweep.
fn prepare(args: &Args) -> anyhow::Result<SweepSettings> {
    super::check_range("--to", args.to, args.from, 20000.0)?;
    let count = ((args.to - args.from) / args.step + 1e-9).floor() as u64 + 1;
    gearscope::config::limits::SWEEP_SPEEDS
        .check("--from/--to/--step (number of speeds)", count)?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        gearscope::Error::out_of_range(
            "--out",
            args.out.display(),
            format!("a folder that can be created ({e})"),
        )
    })?;
    remove_old_index(&args.out)?;
    Ok(SweepSettings {
        from_rpm: args.from,
        to_rpm: args.to,
        step_rpm: args.step,
        threads: args.threads,
        ..SweepSettings::default()
    })
}

/// Removes the index of an earlier report in `dir`: until the new index is written last, the
/// folder has none (an interrupted report leaves no index that names figures of another run).
fn remove_old_index(dir: &std::path::Path) -> anyhow::Result<()> {
    let index = dir.join(INDEX);
    match std::fs::remove_file(&index) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(gearscope::Error::out_of_range(
            "--out",
            dir.display(),
            format!("a folder whose earlier {INDEX} can be removed ({e})"),
        )
        .into()),
        _ => Ok(()),
    }
}

pub fn run(args: &Args, params: &Params) -> anyhow::Result<()> {
    // A period of per-tooth errors the run cannot resolve is refused before any work.
    gearscope::analysis::steady_state::resolvable_error_period(params)?;
    super::require_plot("report", "figures")?;
    let p05 = super::with_friction(params, Some(PAPER_MU))?;
    let p0 = super::with_friction(params, Some(0.0))?;
    gearscope::dynamics::stability::check_integrable(&p05, false)?;
    gearscope::dynamics::stability::check_integrable(&p05, true)?;
    let settings = prepare(args)?;
    let speeds = settings.speeds()?.len() as u64;
    // Units of work: 3 sweeps of `speeds`, and 8 other stages.
    let bar = indicatif::ProgressBar::new(3 * speeds + 8);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} (eta {eta}) {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut r = Report {
        dir: args.out.clone(),
        size: args.size,
        entries: Vec::new(),
        bar,
    };
    let started = std::time::Instant::now();
    r.stage("mesh model");
    let (model, model_name, c, c_source) = super::modes::solver_model(&args.model, &p05)?;
    r.step();
    let f_static = static_section(&mut r, model.as_ref(), &p05)?;
    run_section(&mut r, model.as_ref(), &p05, args.rpm)?;
    let m = modes(&p05, c)?;
    modes_section(&mut r, &m, &c_source)?;
    let elastic = sweep_sections(&mut r, model.as_ref(), (&p05, &p0), &settings, &m)?;
    friction_section(&mut r, model.as_ref(), &p05, &elastic)?;
    campbell_section(&mut r, &m, &elastic)?;
    dynamic_factor_section(&mut r, &p05, &elastic, f_static)?;
    r.stage("index");
    let html = index_html(&r.entries, &model_name, args);
    gearscope::output::write_text_atomically(&r.path(INDEX), &html)?;
    r.step();
    r.bar.finish_and_clear();
    let files = count_files(&r.entries) + 1;
    eprintln!(
        "wrote {files} files to {} in {:.1} s (open index.html)",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Files named by the entries (each figure twice, PNG and SVG).
fn count_files(entries: &[Entry]) -> usize {
    entries
        .iter()
        .map(|e| e.csv.len() + 2 * usize::from(e.figure.is_some()))
        .sum()
}

/// Fig. 6: the static mesh at μ = 0.05. Returns the largest static tooth force [N] (the K_v,sim
/// denominator, as `dynamic_factor::static_max_tooth_force` takes it from the same analysis).
fn static_section(r: &mut Report, model: &dyn MeshForceModel, p: &Params) -> anyhow::Result<f64> {
    r.stage("static mesh (Fig. 6)");
    let rows = static_mesh(model, p, &StaticSettings::default())?;
    super::static_mesh::write_csv(&r.path("static.csv"), &rows)?;
    super::figure_only!({
        r.figure(
            "static",
            &crate::plot::figures::static_chart(
                &rows,
                &format!(
                    "Static tooth and bearing forces, μ = {}",
                    p.mesh.friction_coefficient
                ),
            ),
        )?;
    });
    let f_max = rows
        .iter()
        .flat_map(|s| s.contacts.iter().map(|c| c.loaded.force))
        .fold(0.0, f64::max);
    r.entries.push(Entry {
        title: "Static tooth forces through one mesh".into(),
        paper: "Fig. 6",
        what: format!(
            "The force on each pinion tooth and the pinion bearing forces, quasi-static, over the \
             pinion angle (μ = {}): load sharing between one and two pairs; largest tooth force \
             {f_max:.0} N.",
            p.mesh.friction_coefficient
        ),
        figure: Some("static".into()),
        csv: vec!["static.csv".into()],
    });
    r.step();
    Ok(f_max)
}

/// Fig. 7 and the spectra of the same run.
fn run_section(
    r: &mut Report,
    model: &dyn MeshForceModel,
    p: &Params,
    rpm: f64,
) -> anyhow::Result<()> {
    r.stage("steady-state run (Fig. 7)");
    let settings = RunSettings {
        rpm,
        ..RunSettings::default()
    };
    let run = steady_state(model, p, &settings)?;
    if !run.converged {
        anyhow::bail!(
            "the run at {rpm} rpm reached no steady state within {} mesh cycles",
            run.cycles
        );
    }
    super::run::write_csv(&r.path("run.csv"), &run)?;
    super::figure_only!({
        r.figure(
            "run",
            &crate::plot::figures::run_chart(&run, &format!("Steady state at {rpm} rpm, μ = 0.05")),
        )?;
    });
    r.entries.push(Entry {
        title: format!("Dynamic tooth and bearing forces at {rpm} rpm"),
        paper: "Fig. 7",
        what: "The steady-state tooth forces and pinion bearing forces over two mesh cycles: \
               the dynamic overshoot at the change between one and two loaded pairs."
            .into(),
        figure: Some("run".into()),
        csv: vec!["run.csv".into()],
    });
    r.step();
    r.stage("spectra");
    let spectra = run_spectra(&run, p, &Signal::ALL, &SpectrumSettings::default())?;
    let max_order = 5.0 * f64::from(p.pinion.teeth);
    r.csv(
        "spectrum.csv",
        &super::spectrum::csv_text(&spectra, max_order),
    )?;
    super::figure_only!({
        let bearings: Vec<_> = spectra
            .iter()
            .filter(|s| SignalGroup::BearingForce.signals().contains(&s.signal))
            .cloned()
            .collect();
        r.figure(
            "spectrum",
            &crate::plot::figures::spectrum_chart(&bearings, max_order, rpm),
        )?;
    });
    r.entries.push(Entry {
        title: format!("Spectra of the bearing forces at {rpm} rpm"),
        paper: "— (the paper shows time traces)",
        what: format!(
            "Amplitudes of the bearing forces over orders of the pinion rotation (the mesh \
             order is z_p = {}), from whole mesh cycles without a window; the CSV holds every \
             signal (transmission error, tooth forces, shaft torques too).",
            p.pinion.teeth
        ),
        figure: Some("spectrum".into()),
        csv: vec!["spectrum.csv".into()],
    });
    r.step();
    Ok(())
}

/// The critical speeds of eqs 41–43 (a table; the Campbell diagram draws them).
fn modes_section(r: &mut Report, m: &Modes, source: &str) -> anyhow::Result<()> {
    r.stage("modes (eqs 41–43)");
    let mut t = String::from("name,critical_pinion_speed_rad_s,critical_pinion_speed_rpm\n");
    for c in m.critical_speeds() {
        // The names hold commas (ω_n,1): quoted, as RFC 4180 has it.
        let _ = writeln!(t, "\"{}\",{},{}", c.name, c.rad_s, rad_s_to_rpm(c.rad_s));
    }
    r.csv("modes.csv", &t)?;
    r.entries.push(Entry {
        title: "Critical speeds".into(),
        paper: "eqs 41–43",
        what: format!(
            "The pinion speeds where the mesh frequency meets a natural frequency (normal \
             direction, frictional directions, stiff bearings), with c = {:.4e} N/m ({source}).",
            m.mesh_stiffness
        ),
        figure: None,
        csv: vec!["modes.csv".into()],
    });
    r.step();
    Ok(())
}

/// The critical speeds as (name, rpm) for the sweep figures' markers.
fn critical(m: &Modes) -> Vec<(String, f64)> {
    m.critical_speeds()
        .iter()
        .map(|c| (c.name.to_string(), rad_s_to_rpm(c.rad_s)))
        .collect()
}

/// A sweep's CSV text (as `gearscope sweep --csv` writes a complete sweep).
fn sweep_csv(rows: &[SweepRow]) -> String {
    let mut t = format!("{}\n", SweepRow::CSV_HEADER);
    for row in rows {
        let _ = writeln!(t, "{}", row.csv_line());
    }
    t
}

/// The three sweeps (Figs 8–15) and the waterfall of the first; returns its rows.
fn sweep_sections(
    r: &mut Report,
    model: &dyn MeshForceModel,
    (p05, p0): (&Params, &Params),
    settings: &SweepSettings,
    m: &Modes,
) -> anyhow::Result<Vec<SweepRow>> {
    let never = AtomicBool::new(false);
    let base = r.bar.position();
    let progress = |p: SweepProgress| r.bar.set_position(base + p.done as u64);
    r.stage("sweep μ = 0.05 with spectra (Figs 8–11, 13)");
    let ws = WaterfallSettings::for_params(p05);
    let (elastic, waterfall) = sweep_with_spectra(model, p05, settings, &ws, &progress, &never)?;
    r.csv("sweep_mu005.csv", &sweep_csv(&elastic))?;
    r.csv("waterfall.csv", &super::sweep::spectra_csv(&waterfall))?;
    super::figure_only!({
        use crate::plot::figures::{sweep_chart, waterfall_map, waterfall_map_hz};
        r.figure(
            "sweep_mu005",
            &sweep_chart(
                &elastic,
                &critical(m),
                "Peak-to-peak forces, μ = 0.05, elastic bearings",
            ),
        )?;
        let map = waterfall_map(&waterfall, Signal::GearBearingNormal)
            .ok_or_else(|| anyhow::anyhow!("the waterfall has no gear bearing force spectra"))?;
        r.figure("waterfall", &map)?;
        let map = waterfall_map_hz(&waterfall, Signal::GearBearingNormal)
            .ok_or_else(|| anyhow::anyhow!("the waterfall has no gear bearing force spectra"))?;
        r.figure("waterfall_hz", &map)?;
    });
    push_elastic_sweep_entries(r);
    for (stem, title, paper, p, stiff, what) in [
        (
            "sweep_mu0",
            "Speed sweep without friction, μ = 0",
            "Figs 14–15 (and Fig. 13's μ = 0 curve)",
            p0,
            false,
            "Without friction the frictional-direction forces nearly vanish: their peaks in \
             the μ = 0.05 sweep come from friction.",
        ),
        (
            "sweep_stiff",
            "Speed sweep with stiff bearings, μ = 0.05",
            "Fig. 12",
            p05,
            true,
            "With rigid bearings only the torsional mode is left: one resonance (ω_s) and its \
             fractions; the bearing forces are the mesh forces themselves.",
        ),
    ] {
        r.stage(title);
        let base = r.bar.position();
        let progress = |q: SweepProgress| r.bar.set_position(base + q.done as u64);
        let s = SweepSettings {
            stiff_bearings: stiff,
            ..settings.clone()
        };
        let rows = sweep(model, p, &s, &progress, &never)?;
        r.csv(&format!("{stem}.csv"), &sweep_csv(&rows))?;
        super::figure_only!({
            r.figure(
                stem,
                &crate::plot::figures::sweep_chart(&rows, &critical(m), title),
            )?;
        });
        r.entries.push(Entry {
            title: title.into(),
            paper,
            what: what.into(),
            figure: Some(stem.into()),
            csv: vec![format!("{stem}.csv")],
        });
    }
    Ok(elastic)
}

/// The index entries of the μ = 0.05 sweep and of its waterfall over order and over frequency.
fn push_elastic_sweep_entries(r: &mut Report) {
    r.entries.push(Entry {
        title: "Speed sweep, μ = 0.05, elastic bearings".into(),
        paper: "Figs 8–11 and 13",
        what: "Peak-to-peak bearing forces (normal and frictional, pinion and gear) and the \
               largest tooth force over speed, critical speeds of eqs 41–43 marked: resonances \
               at the critical speeds and at their integer fractions (parametric excitation)."
            .into(),
        figure: Some("sweep_mu005".into()),
        csv: vec!["sweep_mu005.csv".into()],
    });
    r.entries.push(Entry {
        title: "Waterfall of the μ = 0.05 sweep".into(),
        paper: "— (the spectra behind Fig. 9)",
        what: "The gear bearing force (normal) over speed and order, in dB re 1 N: the mesh \
               order and its harmonics light up where they cross a natural frequency; the CSV \
               holds every signal."
            .into(),
        figure: Some("waterfall".into()),
        csv: vec!["waterfall.csv".into()],
    });
    r.entries.push(Entry {
        title: "The same waterfall over speed and frequency".into(),
        paper: "— (the waterfall above, over frequency)",
        what: "Each speed's orders at order · n / 60 Hz: the mesh harmonics are rays from the \
               origin, and a resonance is a horizontal band at its natural frequency, where \
               the rays light up as they cross it (the Campbell diagram's picture, measured)."
            .into(),
        figure: Some("waterfall_hz".into()),
        csv: vec!["waterfall.csv".into()],
    });
}

/// Eqs 44–47 beside the μ = 0.05 sweep's frictional curves.
fn friction_section(
    r: &mut Report,
    model: &dyn MeshForceModel,
    p: &Params,
    rows: &[SweepRow],
) -> anyhow::Result<()> {
    r.stage("friction estimate (eqs 44–47)");
    let settings = FrictionEstimateSettings::default();
    let samples = static_frictional_force(model, p, &StaticSettings::default(), &settings)?;
    let e: FrictionEstimate = friction_estimate(&samples, p, &settings)?;
    let mut t = String::from("i,pinion_rpm,delta_f_pinion_n,gear_rpm,delta_f_gear_n\n");
    for k in 0..e.fractions.len() {
        let _ = writeln!(
            t,
            "{},{},{},{},{}",
            e.fractions[k], e.pinion_rpm[k], e.delta_f_pinion[k], e.gear_rpm[k], e.delta_f_gear[k]
        );
    }
    r.csv("friction_estimate.csv", &t)?;
    super::figure_only!({
        let pts = |rpm: &[f64; 4], f: &[f64; 4]| -> Vec<(f64, f64)> {
            rpm.iter().copied().zip(f.iter().copied()).collect()
        };
        r.figure(
            "friction_estimate",
            &crate::plot::figures::friction_estimate_chart(
                &rows
                    .iter()
                    .map(|r| (r.rpm, r.pinion_frictional_pp_n))
                    .collect::<Vec<_>>(),
                &rows
                    .iter()
                    .map(|r| (r.rpm, r.gear_frictional_pp_n))
                    .collect::<Vec<_>>(),
                &pts(&e.pinion_rpm, &e.delta_f_pinion),
                &pts(&e.gear_rpm, &e.delta_f_gear),
            ),
        )?;
    });
    r.entries.push(Entry {
        title: "Friction estimate against the sweep".into(),
        paper: "eqs 44–47 (§4, beside Figs 10–11)",
        what: "The static frictional force as a Fourier series driving each bearing as an \
               oscillator: its peak-to-peak at ω_f/i (points) against the dynamic sweep's \
               frictional peaks (lines)."
            .into(),
        figure: Some("friction_estimate".into()),
        csv: vec!["friction_estimate.csv".into()],
    });
    r.step();
    Ok(())
}

/// The Campbell diagram over the sweep's range with its pinion-normal response on top.
fn campbell_section(r: &mut Report, m: &Modes, rows: &[SweepRow]) -> anyhow::Result<()> {
    r.stage("Campbell diagram");
    let (from, to) = (
        rows.first().map_or(600.0, |x| x.rpm),
        rows.last().map_or(7000.0, |x| x.rpm),
    );
    let d = campbell(m, from.min(to - 1.0).max(1.0), to, 5)?;
    r.csv("campbell.csv", &super::campbell::csv(&d))?;
    super::figure_only!({
        let response: Vec<(f64, f64)> =
            rows.iter().map(|x| (x.rpm, x.pinion_normal_pp_n)).collect();
        r.figure(
            "campbell",
            &crate::plot::figures::campbell_chart(
                &d,
                Some(("pinion bearing, normal, μ = 0.05", response)),
            ),
        )?;
    });
    r.entries.push(Entry {
        title: "Campbell diagram".into(),
        paper: "eqs 41–43 (the critical speeds of §4)",
        what: "Natural frequencies as lines, mesh harmonics k z_p n/60 as rays; where they \
               cross are the critical speeds, and the sweep's response (right axis) peaks there."
            .into(),
        figure: Some("campbell".into()),
        csv: vec!["campbell.csv".into()],
    });
    r.step();
    Ok(())
}

/// K_v,sim from the μ = 0.05 sweep beside ISO 6336-1 method B (the configuration's rating and
/// deviations).
fn dynamic_factor_section(
    r: &mut Report,
    p: &Params,
    rows: &[SweepRow],
    f_static: f64,
) -> anyhow::Result<()> {
    r.stage("dynamic factor");
    let iso = iso_method_b(p, &IsoSettings::default())?;
    let kv = dynamic_factor(rows, f_static, &iso);
    let mut t = format!("{}\n", DynamicFactorRow::CSV_HEADER);
    for row in &kv {
        let _ = writeln!(t, "{}", row.csv_line());
    }
    r.csv("dynamic_factor.csv", &t)?;
    super::figure_only!({
        r.figure(
            "dynamic_factor",
            &crate::plot::figures::dynamic_factor_chart(&kv, &iso),
        )?;
    });
    r.entries.push(Entry {
        title: "Dynamic factor beside ISO 6336-1".into(),
        paper: "§1 (the introduction's criticism of monotonic dynamic factors)",
        what: format!(
            "K_v,sim = largest dynamic / largest static tooth force over speed against ISO \
             6336-1 method B (grade {}, f_pb = {:.1} µm from the {}, f_fα = {:.1} µm from the \
             {}, C_a = {:.1} µm, n_E1 = {:.0} rpm): the standard knows one resonance, the \
             simulation shows several.",
            iso.accuracy_grade,
            iso.f_pb_um,
            iso.f_pb_source.name(),
            iso.f_f_alpha_um,
            iso.f_f_alpha_source.name(),
            iso.tip_relief_um,
            iso.n_e1_rpm
        ),
        figure: Some("dynamic_factor".into()),
        csv: vec!["dynamic_factor.csv".into()],
    });
    r.step();
    Ok(())
}

/// Escapes text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The static index: one section per entry with its figure (PNG shown, SVG linked), its paper
/// figure, what it shows and its CSVs.
fn index_html(entries: &[Entry], model: &str, args: &Args) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>gearscope report</title>\n<style>body{{font-family:sans-serif;max-width:1250px;\
         margin:auto;padding:1em}}img{{max-width:100%;border:1px solid #ccc}}\
         .paper{{color:#555}}</style>\n</head>\n<body>\n<h1>gearscope report</h1>\n\
         <p>The analyses of Vedmar &amp; Andersson (2003) for this configuration: mesh force model \
         {}; sweeps {}–{} rpm in steps of {} rpm; time history at {} rpm.</p>\n",
        esc(model),
        args.from,
        args.to,
        args.step,
        args.rpm
    );
    for e in entries {
        let _ = write!(
            h,
            "<section>\n<h2>{}</h2>\n<p class=\"paper\">Paper: {}</p>\n<p>{}</p>\n",
            esc(&e.title),
            esc(e.paper),
            esc(&e.what)
        );
        if let Some(stem) = &e.figure {
            let _ = write!(
                h,
                "<p><img src=\"{s}.png\" alt=\"{t}\"></p>\n<p>Figure: <a href=\"{s}.png\">{s}.png\
                 </a>, <a href=\"{s}.svg\">{s}.svg</a></p>\n",
                s = esc(stem),
                t = esc(&e.title)
            );
        }
        let links: Vec<String> = e
            .csv
            .iter()
            .map(|c| format!("<a href=\"{0}\">{0}</a>", esc(c)))
            .collect();
        let _ = write!(h, "<p>Data: {}</p>\n</section>\n", links.join(", "));
    }
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figure_size_flag_takes_width_x_height_within_its_range() {
        assert_eq!(figure_size("1200x800"), Ok((1200, 800)));
        assert_eq!(figure_size("640X480"), Ok((640, 480)));
        for bad in ["1200", "100x800", "1200x9000", "axb", ""] {
            assert!(figure_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn html_text_is_escaped() {
        assert_eq!(esc("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
