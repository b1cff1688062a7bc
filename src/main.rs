//! The `gearscope` command line: solver subcommands, headless recording and the explorer.

mod cli;
#[cfg(feature = "plot")]
mod plot;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "gearscope",
    version,
    about = "Dynamic loads on spur gear teeth and elastic bearings (Vedmar & Andersson 2003)"
)]
struct Cli {
    /// Configuration file (TOML); default: the paper's Table 1 (assets/presets/vedmar_andersson_2003.toml).
    #[arg(long, global = true, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Override one parameter: a config key and a value in the key's unit
    /// (`--set mesh.friction_coefficient=0.1`); repeatable. `gearscope parameters` lists the keys.
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Every parameter: config key, unit, default (Table 1), allowed range.
    Parameters(cli::parameters::Args),
    /// Derived gear geometry: radii, contact ratio, base pitch, active profile.
    Geometry(cli::geometry::Args),
    /// Tooth contacts at one position (eqs 1–17).
    Contact(cli::contact::Args),
    /// Single-pair and mesh stiffness from the finite-element model, with the ISO 6336-1 cross-check.
    Stiffness(cli::stiffness::Args),
    /// Static analysis through one tooth mesh (paper Fig. 6).
    Static(cli::static_mesh::Args),
    /// Loaded static transmission error over a mesh cycle for a family of torques.
    TeMap(cli::te_map::Args),
    /// Approximate natural frequencies and critical speeds (eqs 41–43).
    Modes(cli::modes::Args),
    /// Frictional-direction bearing force estimate from the static force (eqs 44–47).
    FrictionEstimate(cli::friction_estimate::Args),
    /// Steady-state dynamic run at one speed (paper Fig. 7).
    Run(cli::run::Args),
    /// Speed sweep of peak-to-peak forces (paper Figs 8–15).
    Sweep(cli::sweep::Args),
    /// Amplitude spectra of a steady-state run (orders of the pinion rotation and Hz).
    Spectrum(cli::spectrum::Args),
    /// Campbell diagram: natural frequencies (eqs 41–43), mesh harmonics and critical speeds.
    Campbell(cli::campbell::Args),
    /// Dynamic factor over speed: simulated beside ISO 6336-1 method B.
    DynamicFactor(cli::dynamic_factor::Args),
    /// The paper's analyses as figures (PNG + SVG), CSVs and a static index.html in a folder.
    Report(cli::report::Args),
    /// Compare two results (run/sweep/static CSV or JSON, or .rrd recordings): a regression gate.
    Compare(cli::compare::Args),
    /// Save or stream a Rerun recording of a run.
    #[cfg(feature = "rerun")]
    Record(cli::record::Args),
    /// Save or stream a Rerun recording of a run (this build lacks it: feature `rerun`).
    #[cfg(not(feature = "rerun"))]
    Record(NotBuilt),
    /// Open the interactive explorer (the default with no subcommand).
    #[cfg(feature = "gui")]
    Explore(cli::explore::Args),
    /// Open the interactive explorer (this build lacks it: feature `gui`).
    #[cfg(not(feature = "gui"))]
    Explore(NotBuilt),
    /// Render the scene offscreen to a PNG.
    #[cfg(feature = "gui")]
    Snapshot(cli::snapshot::Args),
    /// Render the scene offscreen to a PNG (this build lacks it: feature `gui`).
    #[cfg(not(feature = "gui"))]
    Snapshot(NotBuilt),
}

/// The arguments of a subcommand this build lacks, taken whole: the user reads which feature
/// builds it rather than a parse error.
#[derive(Debug, clap::Args)]
struct NotBuilt {
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
    _args: Vec<String>,
}

/// The message for a subcommand of a feature this build lacks (exit code 2).
#[allow(dead_code)] // unused where every feature is on
fn not_built(subcommand: &str, feature: &str) -> ExitCode {
    eprintln!(
        "gearscope: this build has no `{subcommand}` (feature `{feature}`): \
         `cargo run --release --features {feature} -- {subcommand} …` builds and runs it"
    );
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    // Every file the command line reads and writes, checked before any work.
    if let Err(e) = file_paths(&cli).check() {
        return report_error(&e);
    }
    cli::interrupt::install();
    let params = match gearscope::config::load_or_default(cli.config.as_deref())
        .and_then(|p| gearscope::config::apply_overrides(&p, &cli.overrides))
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("gearscope: {}", e.report());
            return ExitCode::from(2);
        }
    };
    let result = match &cli.command {
        Some(Command::Parameters(a)) => cli::parameters::run(a, &params),
        Some(Command::Geometry(a)) => cli::geometry::run(a, &params),
        Some(Command::Contact(a)) => cli::contact::run(a, &params),
        Some(Command::Stiffness(a)) => cli::stiffness::run(a, &params),
        Some(Command::Static(a)) => cli::static_mesh::run(a, &params),
        Some(Command::TeMap(a)) => cli::te_map::run(a, &params),
        Some(Command::Modes(a)) => cli::modes::run(a, &params),
        Some(Command::FrictionEstimate(a)) => cli::friction_estimate::run(a, &params),
        Some(Command::Run(a)) => cli::run::run(a, &params),
        Some(Command::Sweep(a)) => cli::sweep::run(a, &params),
        Some(Command::Spectrum(a)) => cli::spectrum::run(a, &params),
        Some(Command::Campbell(a)) => cli::campbell::run(a, &params),
        Some(Command::DynamicFactor(a)) => cli::dynamic_factor::run(a, &params),
        Some(Command::Report(a)) => cli::report::run(a, &params),
        // Exit codes of its own: 0 within tolerance, 1 moved, 2 unusable input.
        Some(Command::Compare(a)) => return cli::compare::run(a),
        #[cfg(feature = "rerun")]
        Some(Command::Record(a)) => cli::record::run(a, &params),
        #[cfg(not(feature = "rerun"))]
        Some(Command::Record(_)) => return not_built("record", "rerun"),
        #[cfg(feature = "gui")]
        Some(Command::Explore(a)) => cli::explore::run(a, &params),
        #[cfg(not(feature = "gui"))]
        Some(Command::Explore(_)) => return not_built("explore", "gui"),
        #[cfg(feature = "gui")]
        Some(Command::Snapshot(a)) => cli::snapshot::run(a, &params),
        #[cfg(not(feature = "gui"))]
        Some(Command::Snapshot(_)) => return not_built("snapshot", "gui"),
        None => no_subcommand(&params),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report_error(&e),
    }
}

/// Prints `e` on stderr; bad input (a value out of range, a malformed file, an unusable output
/// path) is exit code 2, failures while working 1.
fn report_error(e: &anyhow::Error) -> ExitCode {
    eprintln!("gearscope: {e:#}");
    if e.chain().any(|c| {
        c.downcast_ref::<gearscope::Error>()
            .is_some_and(|e| e.is_bad_input())
    }) {
        ExitCode::from(2)
    } else {
        ExitCode::FAILURE
    }
}

/// The exit of a command line clap did not run: help and version (exit code 0; a closed pipe
/// ends them quietly, any other failure to print them is exit code 1) or a parse error (2).
fn clap_exit(e: &clap::Error) -> ExitCode {
    let code = if e.use_stderr() { 2 } else { 0 };
    match e.print() {
        Err(io) if code == 0 && io.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("gearscope: cannot write to stdout: {io}");
            ExitCode::FAILURE
        }
        _ => ExitCode::from(code),
    }
}

/// The files the command line reads (`--config` and the subcommand's inputs) and writes.
fn file_paths(cli: &Cli) -> cli::FilePaths {
    let paths = match &cli.command {
        Some(Command::Static(a)) => a.paths(),
        Some(Command::TeMap(a)) => a.paths(),
        Some(Command::Stiffness(a)) => a.paths(),
        Some(Command::FrictionEstimate(a)) => a.paths(),
        Some(Command::Run(a)) => a.paths(),
        Some(Command::Sweep(a)) => a.paths(),
        Some(Command::Spectrum(a)) => a.paths(),
        Some(Command::Campbell(a)) => a.paths(),
        Some(Command::DynamicFactor(a)) => a.paths(),
        Some(Command::Report(a)) => a.paths(),
        Some(Command::Compare(a)) => a.paths(),
        #[cfg(feature = "rerun")]
        Some(Command::Record(a)) => a.paths(),
        #[cfg(not(feature = "rerun"))]
        Some(Command::Record(_)) => cli::FilePaths::new(),
        // These print only; the explorer and the snapshot check their own files.
        Some(
            Command::Parameters(_)
            | Command::Geometry(_)
            | Command::Contact(_)
            | Command::Modes(_)
            | Command::Explore(_)
            | Command::Snapshot(_),
        )
        | None => cli::FilePaths::new(),
    };
    paths.input("--config", cli.config.as_deref())
}

#[cfg(feature = "gui")]
fn no_subcommand(params: &gearscope::Params) -> anyhow::Result<()> {
    cli::explore::run(&cli::explore::Args::default(), params)
}

#[cfg(not(feature = "gui"))]
fn no_subcommand(_params: &gearscope::Params) -> anyhow::Result<()> {
    anyhow::bail!(
        "this build has no explorer (feature `gui`): `cargo run --release --features gui` opens \
         it; `gearscope --help` lists the subcommands"
    )
}
