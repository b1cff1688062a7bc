//! `gearscope explore`: the interactive explorer window.

use gearscope::app::plot_tabs::PlotTab;
use gearscope::app::worker::{ModelChoice, RunMode};
use gearscope::app::{run_native, ExploreOptions};
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, Default, clap::Args)]
pub struct Args {
    /// Take a screenshot to this PNG after `--frames` frames and exit (for tests and the docs' pictures).
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Frames to show (after the first result arrives) before the screenshot.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub frames: u32,
    /// Start in the `pair` or the `mesh` view.
    #[arg(long, value_parser = ["pair", "mesh"])]
    pub view: Option<String>,
    /// Start with this bearing-deflection exaggeration (1–2000).
    #[arg(long, value_parser = super::bounds::exaggeration)]
    pub exaggeration: Option<f64>,
    /// Start with this pinion speed [rpm].
    #[arg(long, value_parser = super::bounds::rpm)]
    pub rpm: Option<f64>,
    /// Start with this solver: `dynamic` (steady state, default), `static` or `kinematic`
    /// (rigid unloaded teeth, instant).
    #[arg(long, value_parser = ["dynamic", "static", "kinematic"])]
    pub solver: Option<String>,
    /// Mesh force model: `fe` (finite element + Hertz, default) or `linear` (stand-in).
    #[arg(long, value_parser = ["fe", "linear"])]
    pub model: Option<String>,
    /// Start a speed sweep at once, `FROM:TO:STEP` in rpm (e.g. `600:7000:50`), on the sweep tab.
    #[arg(long, value_name = "FROM:TO:STEP")]
    pub sweep: Option<String>,
    /// Plot shown first: `tooth-forces`, `bearing-forces`, `overlap`, `te`, `sweep`,
    /// `spectrum`, `waterfall`, `campbell` or `dynamic-factor`.
    #[arg(long, value_parser = ["tooth-forces", "bearing-forces", "overlap", "te", "sweep",
        "spectrum", "waterfall", "campbell", "dynamic-factor"])]
    pub plot: Option<String>,
}

/// Parses `FROM:TO:STEP` [rpm].
fn parse_sweep(s: &str) -> anyhow::Result<[f64; 3]> {
    let v: Vec<f64> = s
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| {
            gearscope::Error::out_of_range("--sweep", s, format!("FROM:TO:STEP in rpm ({e})"))
        })?;
    match v.as_slice() {
        [a, b, c] if a.is_finite() && *a > 0.0 && b >= a && b.is_finite() && *c > 0.0 => {
            Ok([*a, *b, *c])
        }
        _ => Err(gearscope::Error::out_of_range(
            "--sweep",
            s,
            "FROM:TO:STEP with 0 < FROM ≤ TO and STEP > 0",
        )
        .into()),
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let sweep = args.sweep.as_deref().map(parse_sweep).transpose()?;
    run_native(
        *params,
        ExploreOptions {
            screenshot: args.screenshot.clone(),
            // `Default` (no subcommand) gives 0: still take the screenshot after one frame.
            frames: args.frames.max(1),
            view: args
                .view
                .as_deref()
                .and_then(gearscope::render::View::parse),
            exaggeration: args.exaggeration,
            rpm: args.rpm,
            mode: args.solver.as_deref().map(|s| match s {
                "static" => RunMode::Static,
                "kinematic" => RunMode::Kinematic,
                _ => RunMode::Dynamic,
            }),
            model: args.model.as_deref().map(|m| match m {
                "linear" => ModelChoice::Linear {
                    pair_stiffness: 2.0e8,
                },
                _ => ModelChoice::FiniteElement,
            }),
            sweep,
            plot: args.plot.as_deref().map(|p| match p {
                "bearing-forces" => PlotTab::BearingForces,
                "overlap" => PlotTab::Overlap,
                "te" => PlotTab::TransmissionError,
                "sweep" => PlotTab::Sweep,
                "spectrum" => PlotTab::Spectrum,
                "waterfall" => PlotTab::Waterfall,
                "campbell" => PlotTab::Campbell,
                "dynamic-factor" => PlotTab::DynamicFactor,
                _ => PlotTab::ToothForces,
            }),
        },
    )
}
