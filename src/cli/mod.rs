//! Subcommands of the `gearscope` binary: each parses its flags (clap) and prints what the library
//! computes, human-readable by default and machine-readable with `--json`/`--csv`.

pub mod campbell;
pub mod contact;
pub mod dynamic_factor;
#[cfg(feature = "gui")]
pub mod explore;
pub mod friction_estimate;
pub mod geometry;
pub mod modes;
#[cfg(feature = "rerun")]
pub mod record;
pub mod run;
#[cfg(feature = "gui")]
pub mod snapshot;
pub mod spectrum;
pub mod static_mesh;
pub mod stiffness;
pub mod sweep;

/// The parameters with a `--mu` override applied, checked against the same range as the config
/// file's `mesh.friction_coefficient` (an error names the flag; exit code 2).
pub fn with_friction(
    params: &gearscope::Params,
    mu: Option<f64>,
) -> anyhow::Result<gearscope::Params> {
    let mut params = *params;
    if let Some(mu) = mu {
        if !(mu.is_finite() && (0.0..1.0).contains(&mu)) {
            return Err(gearscope::Error::out_of_range("--mu", mu, "[0, 1)").into());
        }
        params.mesh.friction_coefficient = mu;
    }
    Ok(params)
}

/// Writes to stdout; a closed pipe (`| head`) ends quietly.
pub fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

/// Writes `text` to `path` completely or not at all: to a temporary name beside it, then renamed.
pub fn write_atomically(path: &std::path::Path, text: &str) -> anyhow::Result<()> {
    use anyhow::Context as _;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))
}

/// Checks that `value` of `flag` is finite and within [lo, hi] (exit code 2 otherwise).
pub fn check_range(flag: &str, value: f64, lo: f64, hi: f64) -> anyhow::Result<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(gearscope::Error::out_of_range(flag, value, format!("[{lo}, {hi}]")).into())
    }
}

/// Checks a `--plot FILE` flag before any work: `.png` or `.svg`, and a build with the `plot`
/// feature (exit code 2 otherwise).
pub fn check_plot_flag(path: Option<&std::path::Path>) -> anyhow::Result<()> {
    let Some(path) = path else { return Ok(()) };
    #[cfg(feature = "plot")]
    {
        crate::plot::Format::of(path, "--plot").map(|_| ())
    }
    #[cfg(not(feature = "plot"))]
    {
        Err(gearscope::Error::out_of_range(
            "--plot",
            path.display(),
            "only in a build with the `plot` feature (cargo build --features plot)",
        )
        .into())
    }
}

/// Checks that `value` of `flag` is finite and within (0, hi] (exit code 2 otherwise).
pub fn check_positive(flag: &str, value: f64, hi: f64) -> anyhow::Result<f64> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(value)
    } else {
        Err(gearscope::Error::out_of_range(flag, value, format!("(0, {hi}]")).into())
    }
}
