//! `gearscope campbell`: the Campbell diagram — natural frequencies of eqs 41–43 over speed,
//! mesh harmonics k z_p n/60 as rays, their crossings (the critical speeds of `modes`).

use gearscope::analysis::campbell::{campbell, Campbell};
use gearscope::analysis::modes::modes;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Lowest pinion speed [rpm] (the shared speed range, 1 ..= 20 000).
    #[arg(long, default_value_t = 1.0, value_parser = super::bounds::rpm)]
    pub from: f64,
    /// Highest pinion speed [rpm] (> --from, ≤ 20 000).
    #[arg(long, default_value_t = 8000.0, value_parser = super::bounds::rpm)]
    pub to: f64,
    /// Mesh harmonics drawn, k = 1 ..= N (1 ..= 20).
    #[arg(long, default_value_t = 5)]
    pub harmonics: u32,
    /// Constant mesh stiffness c [N/m]; default: the mean of the selected mesh model.
    #[arg(long, value_name = "N_PER_M")]
    pub mesh_stiffness: Option<f64>,
    /// Write lines and crossings as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Print JSON instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Write the Campbell diagram to FILE.png or FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

fn validate(args: &Args) -> anyhow::Result<()> {
    super::check_range("--to", args.to, args.from + 1e-9, 1e5)?;
    super::check_range("--harmonics", f64::from(args.harmonics), 1.0, 20.0)?;
    if let Some(c) = args.mesh_stiffness {
        super::check_range("--mesh-stiffness", c, 1.0, 1e13)?;
    }
    super::check_plot_flag(args.plot.as_deref())
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    validate(args)?;
    let (c, source) = match args.mesh_stiffness {
        Some(c) => (c, "--mesh-stiffness".to_string()),
        None => {
            let (_, _, c, source) = super::modes::solver_model(&args.model, params)?;
            (c, source)
        }
    };
    let m = modes(params, c)?;
    let d = campbell(&m, args.from, args.to, args.harmonics)?;
    if let Some(path) = &args.csv {
        super::write_atomically(path, &csv(&d))?;
    }
    if let Some(path) = &args.plot {
        write_plot(path, &d)?;
    }
    if args.json {
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&d)?))
    } else {
        super::emit(&human(&d, &source))
    }
}

/// CSV: one row per natural frequency (`kind` = line, harmonic empty) and per crossing.
fn csv(d: &Campbell) -> String {
    let mut t = String::from("kind,name,harmonic,rpm,hz\n");
    for l in &d.lines {
        let _ = writeln!(t, "line,{},,,{}", l.name, l.hz);
    }
    for x in &d.crossings {
        let _ = writeln!(t, "crossing,{},{},{},{}", x.name, x.harmonic, x.rpm, x.hz);
    }
    t
}

fn human(d: &Campbell, source: &str) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Campbell diagram {}–{} rpm, c = {:.4e} N/m ({source}), z_p = {}, mesh harmonics k = 1…{}",
        d.from_rpm, d.to_rpm, d.mesh_stiffness, d.pinion_teeth, d.harmonics
    );
    let _ = writeln!(o, "Natural frequencies (eqs 41–43):");
    for l in &d.lines {
        let _ = writeln!(o, "  {:<24} {:>10.1} Hz", l.name, l.hz);
    }
    let _ = writeln!(
        o,
        "Crossings k z_p n/60 = f (critical speeds) inside the range:"
    );
    let _ = writeln!(o, "  {:<24} {:>3} {:>9} {:>10}", "mode", "k", "rpm", "Hz");
    for x in &d.crossings {
        let _ = writeln!(
            o,
            "  {:<24} {:>3} {:>9.0} {:>10.1}",
            x.name, x.harmonic, x.rpm, x.hz
        );
    }
    o
}

#[cfg(feature = "plot")]
fn write_plot(path: &std::path::Path, d: &Campbell) -> anyhow::Result<()> {
    use crate::plot::{draw, Chart, Series, Style, DEFAULT_SIZE};
    let mut series: Vec<Series> = d
        .lines
        .iter()
        .map(|l| Series {
            label: format!("{} = {:.0} Hz", l.name, l.hz),
            points: vec![(d.from_rpm, l.hz), (d.to_rpm, l.hz)],
            style: Style::Line,
            colour: None,
        })
        .collect();
    let top = d.lines.iter().map(|l| l.hz).fold(0.0, f64::max) * 1.15;
    let mut notes = Vec::new();
    for k in 1..=d.harmonics {
        // Clip each ray at the top of the frequency axis.
        let n_top = (60.0 * top / (f64::from(k) * f64::from(d.pinion_teeth))).min(d.to_rpm);
        series.push(Series {
            label: if k == 1 {
                "mesh harmonics k z_p n/60, k = 1…".to_string() + &d.harmonics.to_string()
            } else {
                String::new()
            },
            points: vec![
                (d.from_rpm, d.ray_hz(k, d.from_rpm)),
                (n_top, d.ray_hz(k, n_top)),
            ],
            style: Style::Dashed,
            colour: Some((120, 120, 120)),
        });
        // The label just inside the end of the ray (the right edge would cut it).
        let n_label = n_top - 0.05 * (d.to_rpm - d.from_rpm);
        notes.push((n_label, d.ray_hz(k, n_label), format!("k = {k}")));
    }
    series.push(Series {
        label: "crossings (critical speeds)".into(),
        points: d.crossings.iter().map(|x| (x.rpm, x.hz)).collect(),
        style: Style::Points,
        colour: Some((0, 0, 0)),
    });
    let chart = Chart {
        title: "Campbell diagram".into(),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "frequency [Hz]".into(),
        series,
        x_range: Some((d.from_rpm, d.to_rpm)),
        y_range: Some((0.0, top)),
        notes,
        ..Chart::default()
    };
    draw(&chart, path, DEFAULT_SIZE)
}

#[cfg(not(feature = "plot"))]
fn write_plot(path: &std::path::Path, _d: &Campbell) -> anyhow::Result<()> {
    super::check_plot_flag(Some(path))
}
