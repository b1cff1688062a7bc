//! Subcommands of the `gearscope` binary: each parses its flags (clap) and prints what the library
//! computes, human-readable by default and machine-readable with `--json`/`--csv`.

/// A figure-drawing function of a subcommand, compiled with the `plot` feature as written and
/// without it as a stub that draws nothing: the one place the subcommands' figures test for the
/// feature.
///
/// `figure_fn! { "--plot"; fn write_plot(path: &Path, data: &T) -> anyhow::Result<()> { .. } }`:
/// the first parameter is the figure's path; in a build without the feature the function
/// returns the error [`check_figure_flag`] gives for the flag (`--plot` above) and that path.
macro_rules! figure_fn {
    (
        $flag:literal;
        $(#[$attr:meta])*
        fn $name:ident($path:ident: $path_ty:ty $(, $arg:ident: $arg_ty:ty)* $(,)?)
            -> anyhow::Result<()> $body:block
    ) => {
        $(#[$attr])*
        fn $name($path: $path_ty $(, $arg: $arg_ty)*) -> anyhow::Result<()> {
            #[cfg(feature = "plot")]
            {
                $body
            }
            #[cfg(not(feature = "plot"))]
            {
                $(let _ = $arg;)*
                $crate::cli::check_figure_flag($flag, Some($path))
            }
        }
    };
}
pub(crate) use figure_fn;

/// Code that only a build with the `plot` feature has: the report's figures (a build without
/// the feature refuses the report before any work, [`require_plot`]). Items (`figure_only! {
/// items fn .. }`) or the statements of a block (`figure_only!({ .. })`).
macro_rules! figure_only {
    (items $($item:item)*) => {
        $(
            #[cfg(feature = "plot")]
            $item
        )*
    };
    ($block:block) => {
        #[cfg(feature = "plot")]
        $block
    };
}
pub(crate) use figure_only;

pub mod bounds;
pub mod campbell;
pub mod compare;
pub mod contact;
pub mod dynamic_factor;
#[cfg(feature = "gui")]
pub mod explore;
pub mod file_paths;
pub mod friction_estimate;
pub mod geometry;
pub mod interrupt;
pub mod modes;
pub mod parameters;
#[cfg(feature = "rerun")]
pub mod record;
// Without the `plot` feature the report refuses at once, so its figure helpers and what only
// they use are dead code there.
#[cfg_attr(
    not(feature = "plot"),
    allow(dead_code, unused_imports, unused_variables)
)]
pub mod report;
pub mod run;
#[cfg(feature = "gui")]
pub mod snapshot;
pub mod spectrum;
pub mod static_mesh;
pub mod stdout;
pub mod stiffness;
pub mod sweep;
pub mod te_map;

pub use file_paths::{FilePaths, Kind};
use gearscope::analysis::mesh_model::MeshModelChoice;
pub use stdout::emit;

/// The output flags of the subcommands that write a table, a figure and JSON (flattened into
/// their `Args`). A subcommand whose files hold something else says so in its own help text
/// (`#[command(mut_arg("csv", |a| a.help(..)))]`); the flags' names and behaviour are these.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct OutputFlags {
    /// Write the rows as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<std::path::PathBuf>,
    /// Print JSON instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Write the figure to FILE.png or FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<std::path::PathBuf>,
}

impl OutputFlags {
    /// The files these flags write (`--csv`, the `--plot` figure), to be checked before any
    /// work with the subcommand's other files.
    pub fn paths(&self) -> FilePaths {
        FilePaths::new()
            .output("--csv", self.csv.as_deref(), Kind::File)
            .output("--plot", self.plot.as_deref(), Kind::Figure)
    }
}

/// Which mesh force model the solver subcommands use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelKind {
    /// The finite-element compliance model with the Hertz near-contact term (the method).
    Fe,
    /// A stand-in for checks: a linear spring per tooth pair (`--pair-stiffness`) on the real
    /// contact kinematics (eqs 1–17, tip-rounding contact), without the finite-element
    /// compliance.
    Linear,
}

/// Model selection shared by the solver subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Mesh force model.
    #[arg(long, value_enum, default_value_t = ModelKind::Fe)]
    pub model: ModelKind,
    /// Pair stiffness of `--model linear` [N/m].
    #[arg(long, default_value_t = 2.0e8, value_name = "N_PER_M")]
    pub pair_stiffness: f64,
    /// Build the FE tables even if a cached copy exists (and do not write one).
    #[arg(long)]
    pub no_cache: bool,
    /// Directory of the FE table cache (default: $GEARSCOPE_CACHE_DIR, $XDG_CACHE_HOME/gearscope,
    /// ~/.cache/gearscope).
    #[arg(long, value_name = "DIR")]
    pub cache_dir: Option<std::path::PathBuf>,
}

impl ModelArgs {
    /// The finite-element settings these flags select (cache on/off, cache directory).
    pub fn compliance_settings(&self) -> gearscope::compliance::ComplianceSettings {
        gearscope::compliance::ComplianceSettings {
            use_cache: !self.no_cache,
            cache_dir: self.cache_dir.clone(),
            ..Default::default()
        }
    }

    /// The library's model choice these flags select.
    pub fn choice(&self) -> MeshModelChoice {
        match self.model {
            ModelKind::Fe => MeshModelChoice::FiniteElement,
            ModelKind::Linear => MeshModelChoice::Linear {
                pair_stiffness: self.pair_stiffness,
            },
        }
    }
}

/// Builds the selected model, with a name for the output.
pub fn build_model(
    args: &ModelArgs,
    params: &gearscope::Params,
) -> anyhow::Result<(Box<dyn gearscope::compliance::MeshForceModel>, String)> {
    let choice = args.choice();
    let model = choice.build(params, &args.compliance_settings(), "--pair-stiffness")?;
    Ok((model, choice.describe()))
}

/// The warning for a `--max-cycles` below the fewest mesh cycles in which a run of `settings`
/// can settle ([`RunSettings::least_settle_cycles`]), said before any work: such a run can only
/// end unconverged.
pub fn max_cycles_warning(
    settings: &gearscope::analysis::steady_state::RunSettings,
    params: &gearscope::Params,
) -> anyhow::Result<Option<String>> {
    let least = settings.least_settle_cycles(params)?;
    let windows = settings.windows_compared();
    let window = least / windows;
    let why = if window > settings.window_cycles {
        format!("{windows} windows of {window} mesh cycles, whole periods of the teeth's errors")
    } else {
        format!("{windows} windows that agree")
    };
    Ok((settings.max_cycles < least).then(|| {
        format!(
            "--max-cycles {} is fewer than the {least} mesh cycles a steady state needs here \
             ({why}): the run cannot converge; give --max-cycles {least} or more",
            settings.max_cycles,
        )
    }))
}

/// The parameters with a `--mu` override applied, checked against the range of the parameter
/// the flag overrides in the parameter table (`mesh.friction_coefficient`); an error names the
/// flag (exit code 2).
pub fn with_friction(
    params: &gearscope::Params,
    mu: Option<f64>,
) -> anyhow::Result<gearscope::Params> {
    with_flag(params, "--mu", mu)
}

/// The parameters with the table parameter that `flag` overrides set to `value` (in the
/// parameter's unit), checked against its range; an error names the flag.
pub fn with_flag(
    params: &gearscope::Params,
    flag: &str,
    value: Option<f64>,
) -> anyhow::Result<gearscope::Params> {
    let mut params = *params;
    let Some(value) = value else {
        return Ok(params);
    };
    let spec = gearscope::config::parameter_table::spec_by_flag(flag)
        .ok_or_else(|| anyhow::anyhow!("no parameter is overridden by {flag}"))?;
    if let Some(e) = spec.check_named(flag, &params, value) {
        return Err(gearscope::Error::InvalidFields { errors: vec![e] }.into());
    }
    spec.set_shown(&mut params, value);
    gearscope::config::validate(&params)?;
    Ok(params)
}

/// Removes the temporaries an earlier, killed gearscope left beside the output `path`, saying
/// so on stderr.
pub fn remove_stale_temporaries(path: &std::path::Path) {
    for stale in gearscope::output::remove_stale_partials(path) {
        eprintln!(
            "removed {} (left by an interrupted earlier run)",
            stale.display()
        );
    }
}

/// Prints each plausibility warning on stderr (whatever the output format) and returns them
/// for the JSON `warnings` list.
pub fn report_warnings(
    warnings: Vec<gearscope::analysis::plausibility::Warning>,
) -> Vec<gearscope::analysis::plausibility::Warning> {
    for w in &warnings {
        eprintln!("warning: {}", w.message);
    }
    warnings
}

/// A solver failure of `what` with a context that points at the plausibility warnings printed
/// before it, or else at the inputs that most often cause one. Bad input (a refusal that
/// already names the key and its range) passes unchanged.
pub fn explain_failure<T>(
    result: anyhow::Result<T>,
    what: &str,
    warned: bool,
) -> anyhow::Result<T> {
    result.map_err(|e| {
        let bad_input = e.chain().any(|c| {
            c.downcast_ref::<gearscope::Error>()
                .is_some_and(gearscope::Error::is_bad_input)
        });
        if bad_input {
            return e;
        }
        let hint = if warned {
            "see the warning above"
        } else {
            "check the load (drive.brake_torque_n_m) and the bearing stiffnesses"
        };
        e.context(format!("{what} failed ({hint})"))
    })
}

/// The plausibility warnings of the nominal tooth force M_brake/g_g, printed before any solving
/// (the solve may then fail on them).
pub fn nominal_load_warnings(
    params: &gearscope::Params,
) -> Vec<gearscope::analysis::plausibility::Warning> {
    use gearscope::analysis::plausibility as p;
    report_warnings(p::tooth_force_check(params, p::nominal_tooth_force(params)))
}

/// Checks that `value` of `flag` is finite and within [lo, hi] (exit code 2 otherwise).
pub fn check_range(flag: &str, value: f64, lo: f64, hi: f64) -> anyhow::Result<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(gearscope::Error::out_of_range(flag, value, format!("[{lo}, {hi}]")).into())
    }
}

/// Checks a figure flag (`--plot FILE`, `--spectra-plot FILE`) before any work: `.png` or
/// `.svg`, and a build with the `plot` feature (exit code 2 otherwise).
pub fn check_figure_flag(flag: &str, path: Option<&std::path::Path>) -> anyhow::Result<()> {
    let Some(path) = path else { return Ok(()) };
    #[cfg(feature = "plot")]
    {
        crate::plot::Format::of(path, flag).map(|_| ())
    }
    #[cfg(not(feature = "plot"))]
    {
        require_plot(flag, path.display())
    }
}

/// Refuses `value` of `flag` (exit code 2) in a build without the `plot` feature; Ok in a
/// build with it.
pub fn require_plot(flag: &str, value: impl std::fmt::Display) -> anyhow::Result<()> {
    if cfg!(feature = "plot") {
        return Ok(());
    }
    Err(gearscope::Error::out_of_range(
        flag,
        value,
        "only in a build with the `plot` feature (cargo build --features plot)",
    )
    .into())
}
