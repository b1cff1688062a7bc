//! Placeholder: the owning engineer replaces this file.

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(_args: &Args, _params: &gearscope::Params) -> anyhow::Result<()> {
    anyhow::bail!("not implemented yet")
}
