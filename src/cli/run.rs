//! `gearscope run`: the steady-state time history at one speed (paper Fig. 7).

use gearscope::analysis::steady_state::{steady_state, RunSettings, SteadyState};
use gearscope::dynamics::state::idx;
use serde::Serialize;
use std::path::PathBuf;

// The model flags live with the other shared flags; re-exported for the subcommands that
// name them through this module.
pub use super::{build_model, ModelArgs, ModelKind};

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("csv", |a| a.help("Write the history as CSV to FILE")),
    mut_arg("plot", |a| a.help("Write the figure (tooth and bearing forces over time, paper Fig. 7) to FILE.png or FILE.svg")),
)]
pub struct Args {
    /// Pinion speed [rpm].
    #[arg(long, default_value_t = 2000.0, value_parser = super::bounds::rpm)]
    pub rpm: f64,
    /// Friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings (removes the four bearing freedoms).
    #[arg(long)]
    pub stiff_bearings: bool,
    /// Mesh cycles of steady-state history to output (rounded up to whole periods of the
    /// per-tooth errors, one revolution of the gear that carries them, as the settle windows
    /// are).
    #[arg(long, default_value_t = 2, value_parser = super::bounds::output_cycles)]
    pub cycles: usize,
    /// Largest number of mesh cycles to reach steady state.
    #[arg(long, default_value_t = RunSettings::default().max_cycles, value_parser = super::bounds::max_cycles)]
    pub max_cycles: usize,
    /// Largest time step [s].
    #[arg(long, default_value_t = RunSettings::default().max_time_step, value_parser = super::bounds::max_time_step)]
    pub max_time_step: f64,
    #[command(flatten)]
    pub output: super::OutputFlags,
    /// Write the CSV/JSON even when no steady state was reached (the output then says
    /// `converged: false` / a first comment line); the exit code stays 1.
    #[arg(long)]
    pub allow_unconverged: bool,
    /// Write the contact events of the output window (entry, exit, separation, reimpact, back
    /// flanks, pairs in contact changed), each located between the integration steps, to
    /// FILE.csv or FILE.json.
    #[arg(long, value_name = "FILE.csv|FILE.json", value_parser = events_path)]
    pub events: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
}

impl Args {
    /// The files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        self.output.paths().output(
            "--events",
            self.events.as_deref(),
            super::Kind::Extension(&["csv", "json"]),
        )
    }
}

/// The format of an events file, from its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventsFormat {
    Csv,
    Json,
}

impl EventsFormat {
    /// `.csv` or `.json` (any case); None for anything else.
    pub fn of(path: &std::path::Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "csv" => Some(Self::Csv),
            "json" => Some(Self::Json),
            _ => None,
        }
    }
}

/// clap parser of `--events`: a path ending in .csv or .json.
fn events_path(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    match EventsFormat::of(&p) {
        Some(_) => Ok(p),
        None => Err("allowed: a file name ending in .csv or .json".into()),
    }
}

/// Writes `events` to `path` (CSV or JSON by its extension) through a temporary file.
pub fn write_events(
    path: &std::path::Path,
    events: &[gearscope::analysis::events::ContactEvent],
) -> anyhow::Result<()> {
    use gearscope::analysis::events::{events_csv, EventRecord};
    let text = match EventsFormat::of(path) {
        Some(EventsFormat::Json) => {
            let rows: Vec<EventRecord> = events.iter().map(EventRecord::from).collect();
            serde_json::to_string_pretty(&rows)? + "\n"
        }
        _ => events_csv(events),
    };
    gearscope::output::write_text_atomically(path, &text)?;
    Ok(())
}

#[derive(Serialize)]
struct ContactJson {
    pinion_tooth: i32,
    gear_tooth: i32,
    contact_type: &'static str,
    /// A contact of the back flanks (rattle through the backlash).
    back_flank: bool,
    force_n: f64,
    normal_force_n: f64,
    friction_force_n: f64,
    overlap_m: f64,
    point_m: [f64; 2],
}

#[derive(Serialize)]
struct SampleJson {
    time_s: f64,
    pinion_angle_deg: f64,
    gear_angle_deg: f64,
    transmission_error_m: f64,
    pinion_bearing_force_normal_n: f64,
    pinion_bearing_force_frictional_n: f64,
    gear_bearing_force_normal_n: f64,
    gear_bearing_force_frictional_n: f64,
    contacts: Vec<ContactJson>,
}

#[derive(Serialize)]
struct PeakToPeakJson {
    pinion_normal_pp_n: f64,
    pinion_frictional_pp_n: f64,
    gear_normal_pp_n: f64,
    gear_frictional_pp_n: f64,
    max_tooth_force_n: f64,
}

#[derive(Serialize)]
struct BackFlankJson {
    time_s: f64,
    pinion_angle_deg: f64,
    clearance_m: f64,
}

#[derive(Serialize)]
struct OutputJson {
    /// Results that are probably wrong, with what to check (empty when none).
    warnings: Vec<gearscope::analysis::plausibility::Warning>,
    rpm: f64,
    friction_coefficient: f64,
    stiff_bearings: bool,
    model: String,
    converged: bool,
    cycles: usize,
    last_change: f64,
    time_step_s: f64,
    steps_per_mesh_cycle: usize,
    mean_pinion_speed_rad_s: f64,
    requested_pinion_speed_rad_s: f64,
    contact_loss_fraction: f64,
    min_back_flank_clearance_m: f64,
    back_flank_contact: Option<BackFlankJson>,
    peak_to_peak: PeakToPeakJson,
    samples: Vec<SampleJson>,
}

fn midpoint(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

fn output_json(
    r: &SteadyState,
    args: &Args,
    mu: f64,
    model: String,
    warnings: Vec<gearscope::analysis::plausibility::Warning>,
) -> OutputJson {
    OutputJson {
        warnings,
        rpm: args.rpm,
        friction_coefficient: mu,
        stiff_bearings: args.stiff_bearings,
        model,
        converged: r.converged,
        cycles: r.cycles,
        last_change: r.last_change,
        time_step_s: r.time_step,
        steps_per_mesh_cycle: r.steps_per_mesh_cycle,
        mean_pinion_speed_rad_s: r.mean_pinion_speed,
        requested_pinion_speed_rad_s: r.requested_pinion_speed,
        contact_loss_fraction: r.contact_loss_fraction,
        min_back_flank_clearance_m: r.min_back_flank_clearance,
        back_flank_contact: r.back_flank_contact.map(|b| BackFlankJson {
            time_s: b.time,
            pinion_angle_deg: b.pinion_angle.to_degrees(),
            clearance_m: b.clearance,
        }),
        peak_to_peak: PeakToPeakJson {
            pinion_normal_pp_n: r.peak_to_peak.pinion_normal,
            pinion_frictional_pp_n: r.peak_to_peak.pinion_frictional,
            gear_normal_pp_n: r.peak_to_peak.gear_normal,
            gear_frictional_pp_n: r.peak_to_peak.gear_frictional,
            max_tooth_force_n: r.peak_to_peak.max_tooth_force,
        },
        samples: r
            .history
            .samples
            .iter()
            .map(|s| SampleJson {
                time_s: s.time,
                pinion_angle_deg: s.state.q(idx::GAMMA_P).to_degrees(),
                gear_angle_deg: s.state.q(idx::GAMMA_G).to_degrees(),
                transmission_error_m: s.transmission_error,
                pinion_bearing_force_normal_n: s.bearing_forces.pinion.normal,
                pinion_bearing_force_frictional_n: s.bearing_forces.pinion.frictional,
                gear_bearing_force_normal_n: s.bearing_forces.gear.normal,
                gear_bearing_force_frictional_n: s.bearing_forces.gear.frictional,
                contacts: s
                    .contacts
                    .iter()
                    .map(|c| ContactJson {
                        pinion_tooth: c.contact.pinion_tooth,
                        gear_tooth: c.contact.gear_tooth,
                        contact_type: c.contact.kind.name(),
                        back_flank: c.back_flank,
                        force_n: c.elastic_force,
                        normal_force_n: c.normal_force,
                        friction_force_n: c.friction_force,
                        overlap_m: c.contact.overlap,
                        point_m: midpoint(c.contact.point_pinion, c.contact.point_gear),
                    })
                    .collect(),
            })
            .collect(),
    }
}

pub(crate) fn write_csv(path: &std::path::Path, r: &SteadyState) -> anyhow::Result<()> {
    let samples = &r.history.samples;
    let max_contacts = samples.iter().map(|s| s.contacts.len()).max().unwrap_or(0);
    use std::fmt::Write as _;
    let mut f = String::new();
    if let Some(note) = not_converged(r) {
        writeln!(f, "# {note}")?;
    }
    write!(
        f,
        "time_s,pinion_angle_deg,gear_angle_deg,transmission_error_m,\
         pinion_bearing_force_normal_n,pinion_bearing_force_frictional_n,\
         gear_bearing_force_normal_n,gear_bearing_force_frictional_n"
    )?;
    for i in 0..max_contacts {
        write!(
            f,
            ",c{i}_pinion_tooth,c{i}_contact_type,c{i}_force_n,c{i}_overlap_m,c{i}_x_m,c{i}_y_m"
        )?;
    }
    writeln!(f)?;
    for s in samples {
        write!(
            f,
            "{:e},{},{},{:e},{},{},{},{}",
            s.time,
            s.state.q(idx::GAMMA_P).to_degrees(),
            s.state.q(idx::GAMMA_G).to_degrees(),
            s.transmission_error,
            s.bearing_forces.pinion.normal,
            s.bearing_forces.pinion.frictional,
            s.bearing_forces.gear.normal,
            s.bearing_forces.gear.frictional
        )?;
        for i in 0..max_contacts {
            match s.contacts.get(i) {
                Some(c) => {
                    let p = midpoint(c.contact.point_pinion, c.contact.point_gear);
                    write!(
                        f,
                        ",{},{}{},{},{:e},{},{}",
                        c.contact.pinion_tooth,
                        if c.back_flank { "back_flank_" } else { "" },
                        c.contact.kind.name(),
                        c.elastic_force,
                        c.contact.overlap,
                        p[0],
                        p[1]
                    )?
                }
                None => write!(f, ",,,,,,")?,
            }
        }
        writeln!(f)?;
    }
    gearscope::output::write_text_atomically(path, &f)?;
    Ok(())
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let params = super::with_friction(params, args.mu)?;
    let settings = run_settings(args);
    let (model, model_name, r, warnings) = solve(args, &params, &settings)?;
    // A transient is never written as a result unless asked for, and then it says so.
    let write_results = r.converged || args.allow_unconverged;
    let events = write_files(args, &params, model.as_ref(), &settings, &r, write_results)?;
    if args.output.json {
        if write_results {
            let out = output_json(
                &r,
                args,
                params.mesh.friction_coefficient,
                model_name,
                warnings,
            );
            super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        return unconverged_error(&r);
    }
    super::emit(&summary(
        args,
        &params,
        &model_name,
        &r,
        write_results,
        events,
    ))?;
    unconverged_error(&r)
}

/// The run's settings from the flags.
fn run_settings(args: &Args) -> RunSettings {
    RunSettings {
        rpm: args.rpm,
        stiff_bearings: args.stiff_bearings,
        output_cycles: args.cycles,
        max_cycles: args.max_cycles,
        max_time_step: args.max_time_step,
        ..RunSettings::default()
    }
}

/// The steady-state run (refused first if its error period cannot be resolved), with the
/// plausibility warnings of the nominal and of the largest tooth force.
#[allow(clippy::type_complexity)]
fn solve(
    args: &Args,
    params: &gearscope::Params,
    settings: &RunSettings,
) -> anyhow::Result<(
    Box<dyn gearscope::compliance::MeshForceModel>,
    String,
    SteadyState,
    Vec<gearscope::analysis::plausibility::Warning>,
)> {
    // A period of per-tooth errors the run cannot resolve is refused before any work.
    gearscope::analysis::steady_state::resolvable_error_period(params)?;
    if let Some(w) = super::max_cycles_warning(settings, params)? {
        eprintln!("warning: {w}");
    }
    let (model, model_name) = build_model(&args.model, params)?;
    let early = super::nominal_load_warnings(params);
    let r = super::explain_failure(
        steady_state(model.as_ref(), params, settings).map_err(Into::into),
        &format!("the run at {} rpm", args.rpm),
        !early.is_empty(),
    )?;
    // The largest tooth force of the run, where the nominal one did not already warn.
    let mut warnings = early;
    let late = gearscope::analysis::plausibility::tooth_force_check(
        params,
        r.peak_to_peak.max_tooth_force,
    );
    for w in late {
        if !warnings.iter().any(|o| o.code == w.code) {
            warnings.extend(super::report_warnings(vec![w]));
        }
    }
    Ok((model, model_name, r, warnings))
}

/// The `--csv` history, the `--plot` figure and the `--events` list, each only for a result
/// that may be written; returns the events' path and count.
fn write_files<'a>(
    args: &'a Args,
    params: &gearscope::Params,
    model: &dyn gearscope::compliance::MeshForceModel,
    settings: &RunSettings,
    r: &SteadyState,
    write_results: bool,
) -> anyhow::Result<Option<(&'a PathBuf, usize)>> {
    if let (Some(path), true) = (&args.output.csv, write_results) {
        write_csv(path, r)?;
    }
    if let (Some(path), true) = (&args.output.plot, write_results) {
        let title = format!(
            "Steady state at {} rpm, μ = {}{}",
            args.rpm,
            params.mesh.friction_coefficient,
            if r.converged { "" } else { " (NOT CONVERGED)" }
        );
        write_plot(path, r, &title)?;
    }
    let events = match (&args.events, write_results) {
        (Some(path), true) => {
            let events = gearscope::analysis::events::events_of_run(model, params, settings, r)?;
            write_events(path, &events)?;
            Some((path, events.len()))
        }
        _ => None,
    };
    Ok(events)
}

/// The human summary: convergence, time step, peak-to-peak forces, contact loss, back-flank
/// contact and the files written.
fn summary(
    args: &Args,
    params: &gearscope::Params,
    model_name: &str,
    r: &SteadyState,
    write_results: bool,
    events: Option<(&PathBuf, usize)>,
) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let pp = &r.peak_to_peak;
    let _ = writeln!(
        o,
        "steady-state run at {} rpm ({model_name}), μ = {}, {} bearings",
        args.rpm,
        params.mesh.friction_coefficient,
        if args.stiff_bearings {
            "stiff"
        } else {
            "elastic"
        }
    );
    if r.converged {
        let _ = writeln!(
            o,
            "  converged after {} mesh cycles (last change {:.2e})",
            r.cycles, r.last_change
        );
    } else {
        let _ = writeln!(
        o,
            "  NOT CONVERGED after {} mesh cycles (last change {:.2e}): the values below are a transient",
            r.cycles, r.last_change
        );
    }
    let _ = writeln!(
        o,
        "  time step {:.3e} s ({} per mesh cycle); mean pinion speed {:.4} rad/s (requested {:.4})",
        r.time_step, r.steps_per_mesh_cycle, r.mean_pinion_speed, r.requested_pinion_speed
    );
    let _ = writeln!(o, "  peak-to-peak over {} output cycles:", r.output_cycles);
    let _ = writeln!(
        o,
        "    pinion bearing, normal     {:10.1} N",
        pp.pinion_normal
    );
    let _ = writeln!(
        o,
        "    pinion bearing, frictional {:10.1} N",
        pp.pinion_frictional
    );
    let _ = writeln!(
        o,
        "    gear bearing, normal       {:10.1} N",
        pp.gear_normal
    );
    let _ = writeln!(
        o,
        "    gear bearing, frictional   {:10.1} N",
        pp.gear_frictional
    );
    let _ = writeln!(
        o,
        "  largest tooth force          {:10.1} N",
        pp.max_tooth_force
    );
    if r.contact_loss_fraction > 0.0 {
        let _ = writeln!(
            o,
            "  loss of contact during {:.1} % of the output window",
            100.0 * r.contact_loss_fraction
        );
    }
    let _ = match &r.back_flank_contact {
        Some(b) => writeln!(
            o,
            "  WARNING: the back flanks touched (backlash closed) at t = {:.4e} s, Γp = {:.3}° \
             (clearance {:.3e} m): rattle; back-flank contact is outside eqs 1–17, modelled by \
             the mirrored flanks",
            b.time,
            b.pinion_angle.to_degrees(),
            b.clearance
        ),
        None => writeln!(
            o,
            "  smallest back-flank clearance {:.3e} m (no back-flank contact)",
            r.min_back_flank_clearance
        ),
    };
    o.push_str(&files_written(args, write_results, events));
    o
}

/// The summary's lines on the files written (or not: a run without a steady state).
fn files_written(args: &Args, write_results: bool, events: Option<(&PathBuf, usize)>) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = match &args.output.csv {
        Some(path) if write_results => writeln!(o, "  history written to {}", path.display()),
        Some(path) => writeln!(
            o,
            "  {} not written: no steady state (--allow-unconverged writes it anyway)",
            path.display()
        ),
        None => Ok(()),
    };
    if let Some((path, n)) = events {
        let _ = writeln!(o, "  {n} contact events written to {}", path.display());
    }
    o
}

/// What a file of a run without a steady state says first (after `# ` in a CSV): `None` for a
/// converged run.
pub(crate) fn not_converged(r: &SteadyState) -> Option<String> {
    (!r.converged).then(|| {
        format!(
            "NOT CONVERGED after {} mesh cycles (last change {:.2e}): a transient, not a steady state",
            r.cycles, r.last_change
        )
    })
}

/// Exit code 1 for a run without a steady state, in text and JSON mode alike.
fn unconverged_error(r: &SteadyState) -> anyhow::Result<()> {
    if r.converged {
        Ok(())
    } else {
        anyhow::bail!(
            "no steady state within {} mesh cycles (last change {:.2e}): raise --max-cycles",
            r.cycles,
            r.last_change
        )
    }
}

super::figure_fn! {
    "--plot";
    fn write_plot(path: &std::path::Path, r: &SteadyState, title: &str) -> anyhow::Result<()> {
        let chart = crate::plot::figures::run_chart(r, title);
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
