//! `gearscope dynamic-factor`: K_v,sim(n) from a speed sweep (largest dynamic over largest static
//! tooth force) beside ISO 6336-1 method B's K_v, with the resonance ratio N = n/n_E1 and the
//! standard's speed range.

use gearscope::analysis::dynamic_factor::{
    dynamic_factor, iso_method_b, static_max_tooth_force, DynamicFactorRow, IsoMethodB, IsoSettings,
};
use gearscope::analysis::sweep::{sweep, SweepSettings};
use std::fmt::Write as _;
use std::sync::atomic::AtomicBool;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("json", |a| a.help("Print JSON instead of the table")),
    mut_arg("plot", |a| a.help("Write the K_v figure to FILE.png or FILE.svg")),
)]
pub struct Args {
    /// First pinion speed [rpm] (1 ..= 20 000).
    #[arg(long, default_value_t = 600.0, value_parser = super::bounds::rpm)]
    pub from: f64,
    /// Last pinion speed [rpm], inclusive (≥ --from, ≤ 20 000).
    #[arg(long, default_value_t = 7000.0, value_parser = super::bounds::rpm)]
    pub to: f64,
    /// Speed step [rpm] (at most 10 000 speeds).
    #[arg(long, default_value_t = 100.0, value_parser = super::bounds::sweep_step)]
    pub step: f64,
    /// Friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings, for the sweep and the static analysis.
    #[arg(long)]
    pub stiff_bearings: bool,
    /// ISO 1328-1 accuracy grade Q for the deviations the modification does not give
    /// (1 ..= 12); default: the configuration's rating.accuracy_grade (6).
    #[arg(long)]
    pub grade: Option<f64>,
    /// Application factor K_A (1 ..= 5); default: the configuration's
    /// rating.application_factor (1).
    #[arg(long)]
    pub application_factor: Option<f64>,
    /// Base pitch deviation f_pb [µm] (0 ..= 500); default: from the configuration's pitch
    /// deviations, flank offsets and eccentricity, else from the grade.
    #[arg(long, value_name = "UM")]
    pub pitch_deviation: Option<f64>,
    /// Profile form deviation f_fα [µm] (0 ..= 500); default: from the configuration's
    /// measured profile, else from the grade.
    #[arg(long, value_name = "UM")]
    pub profile_deviation: Option<f64>,
    /// Tip relief C_a [µm] (0 ..= 500); default: the configuration's (the larger of the two
    /// gears'), else 0.
    #[arg(long, value_name = "UM")]
    pub tip_relief: Option<f64>,
    /// Worker threads (0: one per core; ≤ 256).
    #[arg(long, default_value_t = 0, value_parser = super::bounds::threads)]
    pub threads: usize,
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

fn validate(args: &Args) -> anyhow::Result<IsoSettings> {
    super::check_range("--to", args.to, args.from, 1e5)?;
    if (args.to - args.from) / args.step > 1e4 {
        return Err(gearscope::Error::out_of_range(
            "--step",
            args.step,
            "at most 10 000 speeds between --from and --to",
        )
        .into());
    }
    for (flag, v) in [
        ("--pitch-deviation", args.pitch_deviation),
        ("--profile-deviation", args.profile_deviation),
        ("--tip-relief", args.tip_relief),
    ] {
        if let Some(v) = v {
            super::check_range(flag, v, 0.0, 500.0)?;
        }
    }
    Ok(IsoSettings {
        pitch_deviation_um: args.pitch_deviation,
        profile_form_deviation_um: args.profile_deviation,
        tip_relief_um: args.tip_relief,
        ..IsoSettings::default()
    })
}

#[derive(serde::Serialize)]
struct OutputJson<'a> {
    model: String,
    friction_coefficient: f64,
    stiff_bearings: bool,
    static_max_tooth_force_n: f64,
    iso: &'a IsoMethodB,
    rows: &'a [DynamicFactorRow],
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let iso_settings = validate(args)?;
    let params = super::with_friction(params, args.mu)?;
    let params = super::with_flag(&params, "--grade", args.grade)?;
    let params = super::with_flag(&params, "--application-factor", args.application_factor)?;
    let iso = iso_method_b(&params, &iso_settings)?;
    let (model, model_name) = super::run::build_model(&args.model, &params)?;
    let f_static = static_max_tooth_force(model.as_ref(), &params, args.stiff_bearings)?;
    let settings = SweepSettings {
        from_rpm: args.from,
        to_rpm: args.to,
        step_rpm: args.step,
        stiff_bearings: args.stiff_bearings,
        threads: args.threads,
        ..SweepSettings::default()
    };
    let total = settings.speeds()?.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    let progress = |p: gearscope::analysis::sweep::SweepProgress| bar.set_position(p.done as u64);
    let cancel = AtomicBool::new(false);
    let sweep_rows = sweep(model.as_ref(), &params, &settings, &progress, &cancel)?;
    bar.finish_and_clear();
    let rows = dynamic_factor(&sweep_rows, f_static, &iso);
    if let Some(path) = &args.output.csv {
        let mut t = format!("{}\n", DynamicFactorRow::CSV_HEADER);
        for r in &rows {
            let _ = writeln!(t, "{}", r.csv_line());
        }
        gearscope::output::write_text_atomically(path, &t)?;
    }
    if let Some(path) = &args.output.plot {
        write_plot(path, &rows, &iso)?;
    }
    if args.output.json {
        let out = OutputJson {
            model: model_name,
            friction_coefficient: params.mesh.friction_coefficient,
            stiff_bearings: args.stiff_bearings,
            static_max_tooth_force_n: f_static,
            iso: &iso,
            rows: &rows,
        };
        super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
    } else {
        super::emit(&human(&rows, &iso, f_static, &model_name))?;
    }
    let unconverged = rows.iter().filter(|r| !r.converged).count();
    if unconverged > 0 {
        eprintln!("warning: {unconverged} speeds did not reach the steady-state criterion");
    }
    Ok(())
}

fn human(rows: &[DynamicFactorRow], iso: &IsoMethodB, f_static: f64, model: &str) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Dynamic factor ({model}); largest static tooth force {f_static:.1} N"
    );
    let _ = writeln!(
        o,
        "ISO 6336-1 method B (grade {}, K_A = {}): c′ = {:.3}, c_γα = {:.3} N/(mm µm), \
         m_red = {:.5} kg/mm, n_E1 = {:.0} rpm, N_S = {:.3}",
        iso.accuracy_grade,
        iso.application_factor,
        iso.c_prime,
        iso.c_gamma_alpha,
        iso.reduced_mass_kg_per_mm,
        iso.n_e1_rpm,
        iso.n_s
    );
    let _ = writeln!(
        o,
        "  f_pb = {:.2} µm ({}; eff {:.2}), f_fα = {:.2} µm ({}; eff {:.2}), C_a = {} µm ({}): \
         B_p = {:.4}, B_f = {:.4}, B_k = {:.4}",
        iso.f_pb_um,
        iso.f_pb_source.name(),
        iso.f_pb_eff_um,
        iso.f_f_alpha_um,
        iso.f_f_alpha_source.name(),
        iso.f_f_eff_um,
        iso.tip_relief_um,
        iso.tip_relief_source.name(),
        iso.b_p,
        iso.b_f,
        iso.b_k
    );
    let _ = writeln!(
        o,
        "{:>8} {:>8} {:>8} {:>8}  regime",
        "rpm", "kv_sim", "kv_iso", "n/n_E1"
    );
    for r in rows {
        let _ = writeln!(
            o,
            "{:>8.0} {:>8.4} {:>8.4} {:>8.4}  {}{}",
            r.rpm,
            r.kv_sim,
            r.kv_iso,
            r.n_over_n_e1,
            r.regime.name(),
            if r.converged { "" } else { " (not converged)" }
        );
    }
    o
}

super::figure_fn! {
    "--plot";
    fn write_plot(
        path: &std::path::Path,
        rows: &[DynamicFactorRow],
        iso: &IsoMethodB,
    ) -> anyhow::Result<()> {
        let chart = crate::plot::figures::dynamic_factor_chart(rows, iso);
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
