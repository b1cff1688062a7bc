//! Subcommands of the `gearscope` binary: each parses its flags (clap) and prints what the library
//! computes, human-readable by default and machine-readable with `--json`/`--csv`.

pub mod compare;
pub mod contact;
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
