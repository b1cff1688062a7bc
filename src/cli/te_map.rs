//! `gearscope te-map`: the loaded static transmission error for a family of torques.

use super::run::{build_model, ModelArgs};
use gearscope::analysis::static_mesh::StaticSettings;
use gearscope::analysis::te_map::{te_map, torque_steps, TeMapRow};

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("json", |a| a.help("Print JSON instead of the table")),
    mut_arg("plot", |a| a.help("Draw the map to FILE.png or FILE.svg (with, dashed, the same pair without its modifications when it has any)")),
)]
pub struct Args {
    /// Smallest brake torque [N m] (default: a tenth of the configuration's).
    #[arg(long, value_parser = super::bounds::te_map_torque)]
    pub from_torque_n_m: Option<f64>,
    /// Largest brake torque [N m] (default: twice the configuration's).
    #[arg(long, value_parser = super::bounds::te_map_torque)]
    pub to_torque_n_m: Option<f64>,
    /// Number of torques, both ends included.
    #[arg(long, default_value_t = 11, value_parser = super::bounds::te_map_steps)]
    pub steps: usize,
    /// Cover K pinion revolutions instead of one tooth mesh.
    #[arg(long, value_name = "K", value_parser = super::bounds::revolutions)]
    pub revolutions: Option<f64>,
    /// Pinion positions per torque (default 121 over one mesh, 12 per mesh cycle otherwise).
    #[arg(long, value_parser = super::bounds::positions)]
    pub positions: Option<usize>,
    /// Friction coefficient μ (default: the configuration's).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings.
    #[arg(long)]
    pub stiff_bearings: bool,
    #[command(flatten)]
    pub output: super::OutputFlags,
    #[command(flatten)]
    pub model: ModelArgs,
}

fn csv_text(rows: &[TeMapRow]) -> String {
    let mut out = String::from("torque_n_m,te_pp_m,te_mean_m,max_tooth_force_n\n");
    for r in rows {
        out.push_str(&format!(
            "{},{:e},{:e},{}\n",
            r.torque_n_m, r.te_pp_m, r.te_mean_m, r.max_tooth_force_n
        ));
    }
    out
}

impl Args {
    /// The files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        self.output.paths()
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let params = super::with_friction(params, args.mu)?;
    let nominal = params.drive.brake_torque;
    let from = args.from_torque_n_m.unwrap_or(0.1 * nominal);
    let to = args.to_torque_n_m.unwrap_or(2.0 * nominal);
    if from > to {
        anyhow::bail!(gearscope::Error::out_of_range(
            "--from-torque-n-m",
            from,
            format!("≤ --to-torque-n-m = {to}"),
        ));
    }
    let (model, model_name) = build_model(&args.model, &params)?;
    let positions = match (args.positions, args.revolutions) {
        (Some(n), _) => n,
        (None, None) => 121,
        (None, Some(k)) => ((12.0 * k * f64::from(params.pinion.teeth)).ceil() + 1.0)
            .min(gearscope::config::limits::POSITIONS.max as f64)
            as usize,
    };
    let settings = StaticSettings {
        stiff_bearings: args.stiff_bearings,
        positions,
        ..StaticSettings::default()
    };
    let torques = torque_steps(from, to, args.steps);
    let rows = te_map(
        model.as_ref(),
        &params,
        &settings,
        &torques,
        args.revolutions,
    )?;
    if let Some(path) = &args.output.csv {
        gearscope::output::write_text_atomically(path, &csv_text(&rows))?;
    }
    if let Some(path) = &args.output.plot {
        write_plot(path, args, &params, &settings, &torques, &rows)?;
    }
    if args.output.json {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            model: String,
            friction_coefficient: f64,
            revolutions: Option<f64>,
            positions: usize,
            rows: &'a [TeMapRow],
        }
        let out = Out {
            model: model_name,
            friction_coefficient: params.mesh.friction_coefficient,
            revolutions: args.revolutions,
            positions,
            rows: &rows,
        };
        return super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?));
    }
    let mut text = format!(
        "TE map ({model_name}), μ = {}, {positions} positions per torque\n  torque [N m]   TE p-p [µm]   TE mean [µm]   max tooth force [N]\n",
        params.mesh.friction_coefficient
    );
    for r in &rows {
        text.push_str(&format!(
            "  {:12.1}   {:11.3}   {:12.3}   {:19.1}\n",
            r.torque_n_m,
            r.te_pp_m * 1e6,
            r.te_mean_m * 1e6,
            r.max_tooth_force_n
        ));
    }
    super::emit(&text)
}

super::figure_fn! {
    "--plot";
    /// The map as a figure; a modified pair is drawn against the same pair without modifications.
    fn write_plot(
        path: &std::path::Path,
        args: &Args,
        params: &gearscope::Params,
        settings: &StaticSettings,
        torques: &[f64],
        rows: &[TeMapRow],
    ) -> anyhow::Result<()> {
        let modified = !(params.pinion.modification.is_none() && params.gear.modification.is_none());
        let baseline = if modified {
            let mut ideal = *params;
            ideal.pinion.modification = Default::default();
            ideal.gear.modification = Default::default();
            let (model, _) = build_model(&args.model, &ideal)?;
            Some(te_map(
                model.as_ref(),
                &ideal,
                settings,
                torques,
                args.revolutions,
            )?)
        } else {
            None
        };
        let label = if modified {
            "modified flanks"
        } else {
            "unmodified flanks"
        };
        let chart =
            crate::plot::te_map_chart(rows, baseline.as_deref(), label, params.drive.brake_torque);
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
