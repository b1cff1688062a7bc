//! `gearscope record`: a steady-state run as a Rerun recording, saved to a file or streamed to a
//! running viewer.

use anyhow::Context as _;
use gearscope::analysis::steady_state::{steady_state, RunSettings};
use gearscope::record::{self, RecordSettings};
use gearscope::scene::frames_from_history;
use gearscope::scene::{SceneFrame, SceneStatic};
use std::path::PathBuf;
use std::time::Duration;

/// How long `--connect` waits for a viewer to accept the connection, and then the data.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(3);
const STREAM_TIMEOUT: Duration = Duration::from_secs(30);

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("sink").required(true).args(["out", "connect"])))]
pub struct Args {
    /// Pinion speed [rpm].
    #[arg(long, value_parser = super::bounds::rpm)]
    pub rpm: f64,
    /// Mesh cycles of steady state to record.
    #[arg(long, default_value_t = 3, value_parser = super::bounds::output_cycles)]
    pub cycles: usize,
    /// Largest number of mesh cycles to reach steady state.
    #[arg(long, default_value_t = RunSettings::default().max_cycles, value_parser = super::bounds::max_cycles)]
    pub max_cycles: usize,
    /// Write the recording even when no steady state was reached (its `config/recording`
    /// then says `converged: false`); the exit code stays 1.
    #[arg(long)]
    pub allow_unconverged: bool,
    /// Friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings (the paper's stiff-bearing case).
    #[arg(long)]
    pub stiff_bearings: bool,
    /// Logged frames per mesh cycle (decimation of the solver output).
    #[arg(long, default_value_t = RecordSettings::default().frames_per_mesh_cycle, value_parser = super::bounds::frames_per_cycle)]
    pub frames_per_cycle: usize,
    /// Factor on the bearing deflections when drawing the gears (1 = true scale).
    #[arg(long, default_value_t = RecordSettings::default().deflection_exaggeration, value_parser = super::bounds::exaggeration)]
    pub deflection_exaggeration: f64,
    /// Draw the path of contact over only the last K mesh cycles (default: the whole run).
    #[arg(long, value_name = "K", value_parser = super::bounds::contact_path_cycles)]
    pub contact_path_cycles: Option<f64>,
    /// Write the recording to FILE.rrd (via a temporary file, renamed when complete).
    #[arg(long, value_name = "FILE.rrd")]
    pub out: Option<PathBuf>,
    /// Stream to a running viewer instead, at ADDR (HOST:PORT or rerun+http://HOST:PORT/proxy;
    /// default: the SDK's rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

impl Args {
    /// The recording this command line writes: `--out` ends in `.rrd` (checked before any
    /// work).
    pub fn paths(&self) -> super::FilePaths {
        super::FilePaths::new().output(
            "--out",
            self.out.as_deref(),
            super::Kind::Extension(&["rrd"]),
        )
    }
}

/// What the solver hands the recorder: the static scene, the frames, and a line describing the run.
struct Run {
    /// Whether the run settled (an unconverged one is recorded only with --allow-unconverged).
    converged: bool,
    /// Mesh cycles run before the output window.
    cycles: usize,
    scene: SceneStatic,
    frames: Vec<SceneFrame>,
    description: String,
    /// Critical speeds of eqs 41–43 at the model's mean mesh stiffness.
    critical: Vec<record::CriticalSpeed>,
    critical_source: String,
    /// Contact events of the recorded window.
    events: Vec<gearscope::analysis::events::ContactEvent>,
    /// Spectra of the recorded window and the highest order logged (5 z_p).
    spectra: Vec<gearscope::analysis::spectrum::Spectrum>,
    max_order: f64,
}

/// Largest segment of the recorded tooth outlines [m] (1/50 of the paper's module).
const OUTLINE_MAX_SEGMENT: f64 = 0.1e-3;

/// The steady-state run to record: the static scene from the contact module, the frames from
/// the solver (`analysis::steady_state` → `scene::frames`).
fn simulate(args: &Args, params: &gearscope::Params) -> anyhow::Result<Run> {
    let pair = gearscope::geometry::GearPair::new(params);
    let kin = gearscope::contact::MeshKinematics::new(&pair)?;
    let scene = gearscope::scene::scene_static(&kin, OUTLINE_MAX_SEGMENT);
    let (model, model_name, mean_stiffness, stiffness_source) =
        super::modes::solver_model(&args.model, params)?;
    let modes = gearscope::analysis::modes::modes(params, mean_stiffness)?;
    let critical = record::CriticalSpeed::from_modes(&modes, 5);
    let critical_source = format!(
        "Eqs 41–43 with c = {mean_stiffness:.4e} N/m ({stiffness_source}); fractions 1/2…1/5."
    );
    let settings = RunSettings {
        rpm: args.rpm,
        stiff_bearings: args.stiff_bearings,
        output_cycles: args.cycles,
        max_cycles: args.max_cycles,
        ..RunSettings::default()
    };
    let result = steady_state(model.as_ref(), params, &settings)?;
    // A transient is never recorded as a result unless asked for, and then it says so.
    if !result.converged && !args.allow_unconverged {
        anyhow::bail!(
            "no steady state within {} mesh cycles at {} rpm (last change {:.2e}): nothing \
             recorded; raise --max-cycles, or --allow-unconverged to record the transient",
            result.cycles,
            args.rpm,
            result.last_change
        );
    }
    let frames = frames_from_history(&pair, &result.history.samples);
    let events =
        gearscope::analysis::events::events_of_run(model.as_ref(), params, &settings, &result)?;
    let spectra = gearscope::analysis::spectrum::run_spectra(
        &result,
        params,
        &gearscope::analysis::spectrum::Signal::ALL,
        &gearscope::analysis::spectrum::SpectrumSettings::default(),
    )?;
    let description = format!(
        "Steady state at {} rpm, {} mesh cycles recorded after {} cycles (converged: {}), \
         μ = {}, {} bearings, model: {model_name}.",
        args.rpm,
        result.output_cycles,
        result.cycles,
        result.converged,
        params.mesh.friction_coefficient,
        if args.stiff_bearings {
            "stiff"
        } else {
            "elastic"
        }
    );
    Ok(Run {
        converged: result.converged,
        cycles: result.cycles,
        scene,
        frames,
        description,
        critical,
        critical_source,
        events,
        spectra,
        max_order: 5.0 * f64::from(params.pinion.teeth),
    })
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    // A period of per-tooth errors the run cannot resolve is refused before any work.
    gearscope::analysis::steady_state::resolvable_error_period(params)?;
    let params = super::with_friction(params, args.mu)?;
    let mut settings = RecordSettings {
        frames_per_mesh_cycle: args.frames_per_cycle,
        deflection_exaggeration: args.deflection_exaggeration,
        contact_path_cycles: args.contact_path_cycles,
        ..RecordSettings::default()
    };
    settings.validate()?;
    // Before minutes of solving: say when the file would be very large (logged frames are at
    // most --frames-per-cycle per mesh cycle).
    // --cycles is rounded up to whole periods of per-tooth errors, as the run will.
    let cycles = RunSettings {
        output_cycles: args.cycles,
        ..RunSettings::default()
    }
    .in_whole_error_periods(&params)?
    .output_cycles;
    if let Some(w) =
        record::size::large_recording_warning(cycles.saturating_mul(args.frames_per_cycle))
    {
        eprintln!("warning: {w}");
    }

    // Connect first, so that a missing viewer is reported before minutes of solving.
    let streaming = match &args.connect {
        Some(addr) => {
            let addr = (!addr.is_empty()).then_some(addr.as_str());
            Some(record::connect(addr, CONNECT_TIMEOUT)?)
        }
        None => None,
    };

    let run = simulate(args, &params)?;
    settings.reference_force = params.drive.brake_torque / run.scene.gear_circles.base_radius;
    settings.validate()?;

    let log_all = |rec: &rerun::RecordingStream| -> anyhow::Result<record::FramesSummary> {
        record::log_blueprint(rec, &run.scene)?;
        record::log_config(rec, &params, &settings, &run.description)?;
        record::log_critical_speeds(rec, &run.critical, &run.critical_source)?;
        record::log_static(rec, &run.scene, &settings)?;
        record::log_modification(rec, &params)?;
        let summary = record::log_frames(rec, &run.scene, &run.frames, &settings)?;
        record::log_events(rec, &run.events, summary.time_span(&run.frames))?;
        record::log_run_spectra(rec, &run.spectra, run.max_order)?;
        Ok(summary)
    };

    if let Some(rec) = streaming {
        let summary = log_all(&rec)?;
        record::finish_stream(&rec, STREAM_TIMEOUT)?;
        eprintln!(
            "streamed {} frames ({} solver steps) to the viewer",
            summary.logged.len(),
            run.frames.len()
        );
        return unconverged_error(&run);
    }
    let out = args
        .out
        .as_ref()
        .context("either --out FILE.rrd or --connect is required")?;
    let (rec, storage) = record::memory_recording()?;
    let summary = log_all(&rec)?;
    let size = record::save_atomically(out, &storage)?;
    eprintln!(
        "wrote {} ({:.2} MB): {} frames of {} solver steps, {} per mesh cycle",
        out.display(),
        size as f64 / 1e6,
        summary.logged.len(),
        run.frames.len(),
        settings.frames_per_mesh_cycle
    );
    unconverged_error(&run)
}

/// Exit code 1 for a recording of a run without a steady state (written only with
/// --allow-unconverged, and marked so inside).
fn unconverged_error(run: &Run) -> anyhow::Result<()> {
    if run.converged {
        return Ok(());
    }
    anyhow::bail!(
        "no steady state within {} mesh cycles: the recording holds a transient (its \
         config/recording says converged: false); raise --max-cycles",
        run.cycles
    )
}
