//! `gearscope explore`: the interactive explorer window.

use gearscope::app::{run_native, ExploreOptions};
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, Default, clap::Args)]
pub struct Args {
    /// Take a screenshot to this PNG after `--frames` frames and exit (for tests and the README).
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Frames to show (after the first result arrives) before the screenshot.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub frames: u32,
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    run_native(
        *params,
        ExploreOptions {
            screenshot: args.screenshot.clone(),
            // `Default` (no subcommand) gives 0: still take the screenshot after one frame.
            frames: args.frames.max(1),
        },
    )
}
