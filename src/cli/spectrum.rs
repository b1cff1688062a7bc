//! `gearscope spectrum`: amplitude spectra of one steady-state run (transmission error, tooth
//! forces, bearing forces, shaft torques) in orders of the pinion rotation and in Hz.

use gearscope::analysis::spectrum::{run_spectra, Signal, SignalGroup, Spectrum, SpectrumSettings};
use gearscope::analysis::steady_state::{steady_state, RunSettings};
use std::fmt::Write as _;

/// `--signal` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SignalArg {
    /// Transmission error g_p Γ_p − g_g Γ_g [m].
    Te,
    /// Force on one pinion tooth and one gear tooth over a revolution [N].
    ToothForce,
    /// Bearing forces, pinion and gear × normal and frictional [N].
    BearingForce,
    /// Input and output shaft torques [N m].
    ShaftTorque,
}

impl SignalArg {
    fn group(self) -> SignalGroup {
        match self {
            SignalArg::Te => SignalGroup::TransmissionError,
            SignalArg::ToothForce => SignalGroup::ToothForce,
            SignalArg::BearingForce => SignalGroup::BearingForce,
            SignalArg::ShaftTorque => SignalGroup::ShaftTorque,
        }
    }
}

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("csv", |a| a.help("Write the lines (up to --max-order) as long-format CSV to FILE")),
    mut_arg("plot", |a| a.help("Write the spectrum figure (bars over order) to FILE.png or FILE.svg")),
)]
pub struct Args {
    /// Pinion speed [rpm] (1 ..= 20 000).
    #[arg(long, default_value_t = 2000.0, value_parser = super::bounds::rpm)]
    pub rpm: f64,
    /// Which signals (default: all).
    #[arg(long, value_enum)]
    pub signal: Option<SignalArg>,
    /// Friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings.
    #[arg(long)]
    pub stiff_bearings: bool,
    /// Mesh cycles recorded after the steady state (1 ..= 64): the record length.
    #[arg(long, default_value_t = 2, value_parser = super::bounds::output_cycles)]
    pub cycles: usize,
    /// Largest mesh cycles to reach steady state.
    #[arg(long, default_value_t = 600, value_parser = super::bounds::max_cycles)]
    pub max_cycles: usize,
    /// Keep every n-th step of the history (1 ..= 1000); a value that does not divide the
    /// steps per mesh cycle gives a record that is not a whole number of periods (Hann window).
    #[arg(long, default_value_t = 1)]
    pub output_every: usize,
    /// Highest order reported (in orders of the pinion rotation; 1 ..= 10 000; default 5 z_p).
    #[arg(long)]
    pub max_order: Option<f64>,
    /// Lines printed per signal in the human output (the largest, 1 ..= 1000).
    #[arg(long, default_value_t = 8)]
    pub lines: usize,
    /// Write the CSV/JSON/figure even when no steady state was reached (each then says NOT
    /// CONVERGED / `converged: false`); the exit code stays 1.
    #[arg(long)]
    pub allow_unconverged: bool,
    #[command(flatten)]
    pub output: super::OutputFlags,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

impl Args {
    /// The files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        self.output.paths()
    }
}

#[derive(serde::Serialize)]
struct SpectrumJson<'a> {
    signal: &'static str,
    unit: &'static str,
    window: gearscope::analysis::spectrum::Window,
    periods: f64,
    fundamental_hz: f64,
    rotation_hz: f64,
    mean: f64,
    lines: Vec<&'a gearscope::analysis::spectrum::SpectralLine>,
}

#[derive(serde::Serialize)]
struct OutputJson<'a> {
    rpm: f64,
    friction_coefficient: f64,
    stiff_bearings: bool,
    model: String,
    converged: bool,
    max_order: f64,
    spectra: Vec<SpectrumJson<'a>>,
}

/// Checks the flags (exit code 2 naming the flag) before any work.
fn validate(args: &Args) -> anyhow::Result<()> {
    super::check_range("--output-every", args.output_every as f64, 1.0, 1000.0)?;
    super::check_range("--lines", args.lines as f64, 1.0, 1000.0)?;
    if let Some(o) = args.max_order {
        super::check_range("--max-order", o, 1.0, 1e4)?;
    }
    Ok(())
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    // A period of per-tooth errors the run cannot resolve is refused before any work.
    gearscope::analysis::steady_state::resolvable_error_period(params)?;
    validate(args)?;
    let params = super::with_friction(params, args.mu)?;
    let (model, model_name) = super::run::build_model(&args.model, &params)?;
    let settings = RunSettings {
        rpm: args.rpm,
        stiff_bearings: args.stiff_bearings,
        output_cycles: args.cycles,
        max_cycles: args.max_cycles,
        output_every: args.output_every,
        ..RunSettings::default()
    };
    let r = steady_state(model.as_ref(), &params, &settings)?;
    let signals: &[Signal] = match args.signal {
        Some(s) => s.group().signals(),
        None => &Signal::ALL,
    };
    let spectra = run_spectra(&r, &params, signals, &SpectrumSettings::default())?;
    let max_order = args
        .max_order
        .unwrap_or(5.0 * f64::from(params.pinion.teeth));
    // A transient is never written as a result unless asked for, and then it says so.
    let write_results = r.converged || args.allow_unconverged;
    let not_converged = super::run::not_converged(&r);
    if let (Some(path), true) = (&args.output.csv, write_results) {
        let mark = not_converged
            .as_ref()
            .map_or(String::new(), |m| format!("# {m}\n"));
        let text = mark + &csv_text(&spectra, max_order);
        gearscope::output::write_text_atomically(path, &text)?;
    }
    if let (Some(path), true) = (&args.output.plot, write_results) {
        write_plot(path, &spectra, max_order, args.rpm, !r.converged)?;
    }
    if args.output.json && write_results {
        let out = OutputJson {
            rpm: args.rpm,
            friction_coefficient: params.mesh.friction_coefficient,
            stiff_bearings: args.stiff_bearings,
            model: model_name,
            converged: r.converged,
            max_order,
            spectra: spectra
                .iter()
                .map(|s| SpectrumJson {
                    signal: s.signal.name(),
                    unit: s.signal.unit(),
                    window: s.window,
                    periods: s.periods,
                    fundamental_hz: s.fundamental_hz,
                    rotation_hz: s.rotation_hz,
                    mean: s.mean(),
                    lines: s
                        .lines
                        .iter()
                        .filter(|l| l.order <= max_order + 1e-9)
                        .collect(),
                })
                .collect(),
        };
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
    } else {
        super::emit(&human(&spectra, args, &model_name, r.converged, max_order))?;
    }
    if let Some(m) = not_converged {
        let written = if write_results {
            "the outputs say so"
        } else {
            "no file written (--allow-unconverged writes them, marked)"
        };
        anyhow::bail!("{m}; {written}; raise --max-cycles");
    }
    Ok(())
}

/// The lines up to `max_order` as long-format CSV text (as `--csv` writes it).
pub(crate) fn csv_text(spectra: &[Spectrum], max_order: f64) -> String {
    let mut text = String::from("signal,unit,window,order,frequency_hz,amplitude,phase_rad\n");
    for s in spectra {
        for l in s.lines.iter().filter(|l| l.order <= max_order + 1e-9) {
            let _ = writeln!(
                text,
                "{},{},{},{},{},{:e},{}",
                s.signal.name(),
                s.signal.unit(),
                window_name(s),
                l.order,
                l.frequency_hz,
                l.amplitude,
                l.phase
            );
        }
    }
    text
}

fn window_name(s: &Spectrum) -> &'static str {
    match s.window {
        gearscope::analysis::spectrum::Window::Rectangular => "rectangular",
        gearscope::analysis::spectrum::Window::Hann => "hann",
    }
}

fn human(
    spectra: &[Spectrum],
    args: &Args,
    model: &str,
    converged: bool,
    max_order: f64,
) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Spectra at {} rpm ({model}){}: order 1 = pinion rotation {:.4} Hz",
        args.rpm,
        if converged { "" } else { " — NOT CONVERGED" },
        args.rpm / 60.0
    );
    for s in spectra {
        let note = match s.window {
            gearscope::analysis::spectrum::Window::Rectangular => {
                format!("{:.0} whole period(s), no window", s.periods)
            }
            gearscope::analysis::spectrum::Window::Hann => format!(
                "{:.3} periods — not whole: Hann window, amplitudes ±15 %, leakage into neighbours",
                s.periods
            ),
        };
        let _ = writeln!(
            o,
            "{} [{}]: mean {:.6e}; {note}",
            s.signal.label(),
            s.signal.unit(),
            s.mean()
        );
        let mut lines: Vec<_> = s
            .lines
            .iter()
            .filter(|l| l.bin > 0 && l.order <= max_order + 1e-9)
            .copied()
            .collect();
        lines.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
        lines.truncate(args.lines);
        lines.sort_by(|a, b| a.order.total_cmp(&b.order));
        let _ = writeln!(o, "  {:>9} {:>11} {:>14}", "order", "Hz", "amplitude");
        for l in lines {
            let _ = writeln!(
                o,
                "  {:>9.3} {:>11.2} {:>14.6e}",
                l.order, l.frequency_hz, l.amplitude
            );
        }
    }
    o
}

super::figure_fn! {
    "--plot";
    fn write_plot(
        path: &std::path::Path,
        spectra: &[Spectrum],
        max_order: f64,
        rpm: f64,
        unconverged: bool,
    ) -> anyhow::Result<()> {
        let mut chart = crate::plot::figures::spectrum_chart(spectra, max_order, rpm);
        if unconverged {
            chart.title.push_str(" (NOT CONVERGED)");
        }
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
