//! `gearscope campbell`: the Campbell diagram — natural frequencies of eqs 41–43 over speed,
//! mesh harmonics k z_p n/60 as rays, their crossings (the critical speeds of `modes`).

use gearscope::analysis::campbell::{campbell, Campbell};
use gearscope::analysis::modes::modes;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("csv", |a| a.help("Write lines and crossings as CSV to FILE")),
    mut_arg("plot", |a| a.help("Write the Campbell diagram to FILE.png or FILE.svg")),
)]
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
    #[command(flatten)]
    pub output: super::OutputFlags,
    /// A sweep CSV (`gearscope sweep --csv`): its response is drawn on top of the diagram
    /// (right axis) and its largest peak-to-peak speeds listed beside the crossings.
    #[arg(long, value_name = "FILE.csv")]
    pub sweep: Option<PathBuf>,
    /// The sweep curve drawn with --sweep: a column of the sweep CSV.
    #[arg(long, default_value = "pinion_normal_pp_n", value_parser = sweep_column)]
    pub sweep_curve: String,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

impl Args {
    /// The files this command line reads and writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        self.output.paths().input("--sweep", self.sweep.as_deref())
    }
}

fn validate(args: &Args) -> anyhow::Result<()> {
    super::check_range("--to", args.to, args.from + 1e-9, 1e5)?;
    super::check_range("--harmonics", f64::from(args.harmonics), 1.0, 20.0)?;
    if let Some(c) = args.mesh_stiffness {
        super::check_range("--mesh-stiffness", c, 1.0, 1e13)?;
    }
    if args.sweep.is_some() && args.output.plot.is_none() && !args.output.json {
        return Err(gearscope::Error::out_of_range(
            "--sweep",
            "without --plot or --json",
            "together with --plot FILE (the response is drawn) or --json",
        )
        .into());
    }
    Ok(())
}

/// The sweep CSV columns `--sweep-curve` may name.
const SWEEP_COLUMNS: [&str; 5] = [
    "pinion_normal_pp_n",
    "pinion_frictional_pp_n",
    "gear_normal_pp_n",
    "gear_frictional_pp_n",
    "max_tooth_force_n",
];

fn sweep_column(s: &str) -> Result<String, String> {
    if SWEEP_COLUMNS.contains(&s) {
        Ok(s.to_string())
    } else {
        Err(format!("allowed: {}", SWEEP_COLUMNS.join(", ")))
    }
}

/// One curve of a sweep CSV: (rpm, value [N]) and its legend.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepResponse {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Whether the CSV says it is an interrupted sweep (`# interrupted: …`).
    pub partial: bool,
}

/// Reads column `column` of the sweep CSV `path` (as `gearscope sweep --csv` writes it; a
/// first `#` line marks an interrupted sweep). Errors name `--sweep`, the line and the column.
pub fn read_sweep_csv(path: &std::path::Path, column: &str) -> anyhow::Result<SweepResponse> {
    let text = gearscope::config::read_input_file(path)
        .map_err(|e| anyhow::Error::from(e).context("reading --sweep"))?;
    let mut partial = false;
    let mut lines = text.lines().enumerate().filter(|(_, l)| {
        let comment = l.starts_with('#');
        partial |= comment && l.contains("interrupted");
        !comment && !l.trim().is_empty()
    });
    let bad = |line: usize, what: String| -> anyhow::Error {
        gearscope::Error::InputFile {
            path: path.display().to_string(),
            reason: format!("--sweep line {}: {what}", line + 1),
        }
        .into()
    };
    let (hl, header) = lines.next().ok_or_else(|| {
        bad(
            0,
            "no header (a sweep CSV from `gearscope sweep --csv`)".into(),
        )
    })?;
    let names: Vec<&str> = header.split(',').collect();
    let find = |name: &str| names.iter().position(|n| n.trim() == name);
    let (Some(rpm_col), Some(col)) = (find("rpm"), find(column)) else {
        return Err(bad(
            hl,
            format!("the header has no `rpm` and `{column}` columns"),
        ));
    };
    let mut points = Vec::new();
    for (i, l) in lines {
        let fields: Vec<&str> = l.split(',').collect();
        let num = |c: usize| -> anyhow::Result<f64> {
            let f = fields
                .get(c)
                .ok_or_else(|| bad(i, format!("no column {}", c + 1)))?;
            let v: f64 = f
                .trim()
                .parse()
                .map_err(|_| bad(i, format!("{f:?} is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(i, format!("{f} is not finite")))
            }
        };
        points.push((num(rpm_col)?, num(col)?));
    }
    if points.is_empty() {
        return Err(bad(hl, "no rows".into()));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(SweepResponse {
        label: format!(
            "{column} from {}{}",
            path.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            if partial { " (interrupted sweep)" } else { "" }
        ),
        points,
        partial,
    })
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    validate(args)?;
    // The sweep is read (and refused when it is unusable) before any work.
    let response = match &args.sweep {
        Some(path) => Some(read_sweep_csv(path, &args.sweep_curve)?),
        None => None,
    };
    let (c, source) = match args.mesh_stiffness {
        Some(c) => (c, "--mesh-stiffness".to_string()),
        None => {
            let (_, _, c, source) = super::modes::solver_model(&args.model, params)?;
            (c, source)
        }
    };
    let m = modes(params, c)?;
    let d = campbell(&m, args.from, args.to, args.harmonics)?;
    if let Some(path) = &args.output.csv {
        gearscope::output::write_text_atomically(path, &csv(&d))?;
    }
    if let Some(path) = &args.output.plot {
        write_plot(path, &d, response.as_ref())?;
    }
    if args.output.json {
        #[derive(serde::Serialize)]
        struct WithSweep<'a> {
            #[serde(flatten)]
            campbell: &'a Campbell,
            sweep: Option<&'a SweepResponse>,
        }
        let out = WithSweep {
            campbell: &d,
            sweep: response.as_ref(),
        };
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))
    } else {
        super::emit(&human(&d, &source))
    }
}

/// CSV: one row per natural frequency (`kind` = line, harmonic empty) and per crossing.
pub(crate) fn csv(d: &Campbell) -> String {
    let mut t = String::from("kind,name,harmonic,rpm,hz\n");
    // The mode names hold commas (ω_n,1): quoted, as RFC 4180 has it.
    for l in &d.lines {
        let _ = writeln!(t, "line,\"{}\",,,{}", l.name, l.hz);
    }
    for x in &d.crossings {
        let _ = writeln!(
            t,
            "crossing,\"{}\",{},{},{}",
            x.name, x.harmonic, x.rpm, x.hz
        );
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

super::figure_fn! {
    "--plot";
    fn write_plot(
        path: &std::path::Path,
        d: &Campbell,
        response: Option<&SweepResponse>,
    ) -> anyhow::Result<()> {
        let response = response.map(|r| (r.label.as_str(), r.points.clone()));
        crate::plot::draw(
            &crate::plot::figures::campbell_chart(d, response),
            path,
            crate::plot::DEFAULT_SIZE,
        )
    }
}
