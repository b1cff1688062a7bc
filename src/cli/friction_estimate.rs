//! `gearscope friction-estimate`: the frictional-direction bearing force estimate of eqs 44–47
//! from the static analysis, beside the paper's eq 47 and, optionally, a dynamic sweep.

use anyhow::Context;
use gearscope::analysis::friction_estimate::{
    friction_estimate, static_frictional_force, FrictionEstimate, FrictionEstimateSettings,
    PAPER_DELTA_F,
};
use gearscope::analysis::static_mesh::StaticSettings;
use std::path::{Path, PathBuf};

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Fourier terms kept in the sums (the paper needs at least 5).
    #[arg(long, default_value_t = 20, value_parser = super::bounds::harmonics)]
    pub harmonics: usize,
    /// A sweep CSV (`gearscope sweep --csv`) whose frictional peak-to-peak forces near the same
    /// speeds (largest within ±3 %) are printed beside the estimate.
    #[arg(long, value_name = "FILE")]
    pub sweep_csv: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Draw the estimate at its speeds (points), and the --sweep-csv's frictional curves when
    /// given, to FILE.png or FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

#[derive(Debug, serde::Serialize)]
struct EstimateJson {
    model: String,
    fractions: [u32; 4],
    pinion_rpm: [f64; 4],
    gear_rpm: [f64; 4],
    /// ΔF_p,f at ω_p,f / i, i = 1…4 [N] (full Fourier series).
    delta_f_pinion_n: [f64; 4],
    /// ΔF_g,f at ω_g,f / i [N].
    delta_f_gear_n: [f64; 4],
    delta_f_pinion_sine_only_n: [f64; 4],
    delta_f_gear_sine_only_n: [f64; 4],
    /// The paper's eq 47 values: only for the paper's own configuration (Table 1), else null.
    paper_delta_f_pinion_n: Option<[f64; 4]>,
    paper_delta_f_gear_n: Option<[f64; 4]>,
    /// Fourier coefficients of the static frictional bearing force, j = 1…J [N].
    b_j_n: Vec<f64>,
    a_j_n: Vec<f64>,
    mean_n: f64,
    sweep_pinion_frictional_pp_n: Option<[f64; 4]>,
    sweep_gear_frictional_pp_n: Option<[f64; 4]>,
}

impl Args {
    /// The files this command line reads and writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        super::FilePaths::new()
            .input("--sweep-csv", self.sweep_csv.as_deref())
            .output("--plot", self.plot.as_deref(), super::Kind::Figure)
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let settings = FrictionEstimateSettings {
        harmonics: args.harmonics,
        ..FrictionEstimateSettings::default()
    };
    // The sweep is read (and refused when it is unusable) before any work.
    let curves = match &args.sweep_csv {
        Some(path) => Some(
            frictional_curves(path).with_context(|| format!("reading sweep {}", path.display()))?,
        ),
        None => None,
    };
    let (model, model_name, _, _) = super::modes::solver_model(&args.model, params)?;
    let samples = static_frictional_force(
        model.as_ref(),
        params,
        &StaticSettings::default(),
        &settings,
    )?;
    let e = friction_estimate(&samples, params, &settings)?;
    let from_sweep = curves.as_ref().map(|rows| sweep_peaks(rows, &e));
    if let Some(path) = &args.plot {
        write_plot(path, &e, curves.as_deref().unwrap_or(&[]))?;
    }
    // The paper's numbers belong to the paper's gear set: shown beside ours only for it.
    let paper = (*params == gearscope::Params::default()).then_some(PAPER_DELTA_F);
    if args.json {
        let out = EstimateJson {
            model: model_name.clone(),
            fractions: e.fractions,
            pinion_rpm: e.pinion_rpm,
            gear_rpm: e.gear_rpm,
            delta_f_pinion_n: e.delta_f_pinion,
            delta_f_gear_n: e.delta_f_gear,
            delta_f_pinion_sine_only_n: e.delta_f_pinion_sine_only,
            delta_f_gear_sine_only_n: e.delta_f_gear_sine_only,
            paper_delta_f_pinion_n: paper.map(|p| p.0),
            paper_delta_f_gear_n: paper.map(|p| p.1),
            b_j_n: e.series.sin.clone(),
            a_j_n: e.series.cos.clone(),
            mean_n: e.series.mean,
            sweep_pinion_frictional_pp_n: from_sweep.map(|s| s.0),
            sweep_gear_frictional_pp_n: from_sweep.map(|s| s.1),
        };
        return super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?));
    }
    super::emit(&human(&e, &model_name, params, paper, from_sweep))
}

/// Paper or sweep values of ΔF at the four speeds, pinion and gear [N].
type PerSpeed = ([f64; 4], [f64; 4]);

/// The human table: the Fourier coefficients of the static frictional force, then ΔF at each
/// speed beside the paper's values and the sweep's.
fn human(
    e: &FrictionEstimate,
    model_name: &str,
    params: &gearscope::Params,
    paper: Option<PerSpeed>,
    from_sweep: Option<PerSpeed>,
) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Frictional-direction bearing force estimate (eqs 44–47), {model_name}, μ = {}",
        params.mesh.friction_coefficient
    );
    let _ = writeln!(
        o,
        "Static frictional bearing force over one mesh period, Fourier coefficients [N]:"
    );
    let _ = writeln!(o, "  mean a_0 = {:.1}", e.series.mean);
    for (k, (a, b)) in e.series.cos.iter().zip(&e.series.sin).enumerate() {
        let _ = writeln!(o, "  j = {:>2}: b_j = {:>9.1}   a_j = {:>9.1}", k + 1, b, a);
    }
    let _ = writeln!(
        o,
        "{:>3} {:>8} {:>11} {:>11} {:>9} {:>10} | {:>8} {:>11} {:>11} {:>9} {:>10}",
        "i",
        "n_p rpm",
        "ΔF_p,f",
        "sine-only",
        "paper",
        "sweep",
        "n_g rpm",
        "ΔF_g,f",
        "sine-only",
        "paper",
        "sweep"
    );
    for k in 0..4 {
        let sw = |v: Option<f64>| v.map(|x| format!("{x:.0}")).unwrap_or_else(|| "-".into());
        let paper_p = sw(paper.map(|p| p.0[k]));
        let paper_g = sw(paper.map(|p| p.1[k]));
        let _ = writeln!(
            o,
            "{:>3} {:>8.0} {:>11.0} {:>11.0} {:>9} {:>10} | {:>8.0} {:>11.0} {:>11.0} {:>9} {:>10}",
            e.fractions[k],
            e.pinion_rpm[k],
            e.delta_f_pinion[k],
            e.delta_f_pinion_sine_only[k],
            paper_p,
            sw(from_sweep.map(|s| s.0[k])),
            e.gear_rpm[k],
            e.delta_f_gear[k],
            e.delta_f_gear_sine_only[k],
            paper_g,
            sw(from_sweep.map(|s| s.1[k])),
        );
    }
    if paper.is_none() {
        let _ = writeln!(
            o,
            "(paper column: only for the paper's configuration, Table 1)"
        );
    }
    o
}

super::figure_fn! {
    "--plot";
    /// The figure: the estimate's points and the sweep's frictional curves (rpm, pinion, gear).
    fn write_plot(path: &Path, e: &FrictionEstimate, sweep: &[(f64, f64, f64)]) -> anyhow::Result<()> {
        let pts = |rpm: &[f64; 4], f: &[f64; 4]| -> Vec<(f64, f64)> {
            rpm.iter().copied().zip(f.iter().copied()).collect()
        };
        let chart = crate::plot::figures::friction_estimate_chart(
            &sweep.iter().map(|r| (r.0, r.1)).collect::<Vec<_>>(),
            &sweep.iter().map(|r| (r.0, r.2)).collect::<Vec<_>>(),
            &pts(&e.pinion_rpm, &e.delta_f_pinion),
            &pts(&e.gear_rpm, &e.delta_f_gear),
        );
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}

/// Largest pinion and gear frictional peak-to-peak forces of the sweep's rows within ±3 % of
/// each critical speed of the estimate (NaN where the sweep does not cover it).
fn sweep_peaks(rows: &[(f64, f64, f64)], e: &FrictionEstimate) -> ([f64; 4], [f64; 4]) {
    let window_max = |target: f64, pick: fn(&(f64, f64, f64)) -> f64| {
        rows.iter()
            .filter(|r| ((r.0 - target) / target).abs() <= 0.03)
            .map(pick)
            .fold(f64::NAN, f64::max)
    };
    let mut p = [f64::NAN; 4];
    let mut g = [f64::NAN; 4];
    for k in 0..4 {
        p[k] = window_max(e.pinion_rpm[k], |r| r.1);
        g[k] = window_max(e.gear_rpm[k], |r| r.2);
    }
    (p, g)
}

/// (rpm, pinion, gear frictional peak-to-peak [N]) of every row of a sweep CSV (`#` lines and
/// blank lines skipped). A missing column, a short line or a value that is not a finite number
/// is refused naming the file, the line and the column.
fn frictional_curves(path: &Path) -> anyhow::Result<Vec<(f64, f64, f64)>> {
    let text = gearscope::config::read_input_file(path)?;
    let bad = |line: usize, what: String| -> anyhow::Error {
        gearscope::Error::InputFile {
            path: path.display().to_string(),
            reason: format!("--sweep-csv line {line}: {what}"),
        }
        .into()
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
    let (header_line, header) = lines.next().ok_or_else(|| {
        bad(
            1,
            "no header (a sweep CSV from `gearscope sweep --csv`)".into(),
        )
    })?;
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| bad(header_line, format!("the header has no column `{name}`")))
    };
    let columns = [
        ("rpm", col("rpm")?),
        ("pinion_frictional_pp_n", col("pinion_frictional_pp_n")?),
        ("gear_frictional_pp_n", col("gear_frictional_pp_n")?),
    ];
    let mut rows = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').collect();
        let mut v = [0.0; 3];
        for (out, (name, c)) in v.iter_mut().zip(columns) {
            let field = fields
                .get(c)
                .ok_or_else(|| bad(line, format!("no value in column `{name}`")))?
                .trim();
            *out = field
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(
                        line,
                        format!("column `{name}`: `{field}` is not a finite number"),
                    )
                })?;
        }
        rows.push((v[0], v[1], v[2]));
    }
    Ok(rows)
}
