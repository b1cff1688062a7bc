//! `gearscope static`: the static analysis through one tooth mesh (paper Fig. 6).

use super::run::{build_model, ModelArgs};
use anyhow::Context as _;
use gearscope::analysis::static_mesh::{
    static_mesh, static_revolutions, StaticSettings, StaticSolution,
};
use serde::Serialize;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
#[command(
    mut_arg("plot", |a| a.help("Write the figure (tooth and bearing forces over the pinion angle, paper Fig. 6) to FILE.png or FILE.svg")),
)]
pub struct Args {
    /// Friction coefficient μ (default: the configuration's, 0.05 for the paper set).
    #[arg(long)]
    pub mu: Option<f64>,
    /// Rigid bearings.
    #[arg(long)]
    pub stiff_bearings: bool,
    /// Number of pinion positions from entry to exit (with --revolutions: over the whole
    /// range; default 12 per mesh cycle).
    #[arg(long, value_parser = super::bounds::positions)]
    pub positions: Option<usize>,
    /// Cover K pinion revolutions instead of one tooth mesh (needed once teeth differ: pitch
    /// deviations, flank offsets, eccentricity).
    #[arg(long, value_name = "K", value_parser = super::bounds::revolutions)]
    pub revolutions: Option<f64>,
    #[command(flatten)]
    pub output: super::OutputFlags,
    #[command(flatten)]
    pub model: ModelArgs,
}

impl Args {
    /// The files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        self.output.paths()
    }
}

#[derive(Serialize)]
struct ToothForceJson {
    pinion_tooth: i32,
    gear_tooth: i32,
    force_n: f64,
    overlap_m: f64,
    contact_type: &'static str,
    point_m: [f64; 2],
    distance_from_line_of_action_m: f64,
}

#[derive(Serialize)]
struct RowJson {
    pinion_angle_deg: f64,
    gear_angle_deg: f64,
    tooth_forces_n: Vec<ToothForceJson>,
    bearing_force_normal_n: f64,
    bearing_force_frictional_n: f64,
    pinion_torque_n_m: f64,
    transmission_error_m: f64,
    mesh_stiffness_n_per_m: f64,
}

#[derive(Serialize)]
struct OutputJson {
    friction_coefficient: f64,
    stiff_bearings: bool,
    model: String,
    largest_distance_from_line_of_action_m: f64,
    /// Results that are probably wrong, with what to check (empty when none).
    warnings: Vec<gearscope::analysis::plausibility::Warning>,
    /// Entry and exit of tooth pair (0, 0), each located between the positions by bisection,
    /// in the terms of `run --events` (no time).
    contact_events: Vec<gearscope::analysis::events::EventRecord>,
    rows: Vec<RowJson>,
}

fn row_json(r: &StaticSolution) -> RowJson {
    RowJson {
        pinion_angle_deg: r.pinion_angle.to_degrees(),
        gear_angle_deg: r.gear_angle.to_degrees(),
        tooth_forces_n: r
            .contacts
            .iter()
            .map(|c| ToothForceJson {
                pinion_tooth: c.loaded.contact.pinion_tooth,
                gear_tooth: c.loaded.contact.gear_tooth,
                force_n: c.loaded.force,
                overlap_m: c.loaded.contact.overlap,
                contact_type: c.loaded.contact.kind.name(),
                point_m: c.point,
                distance_from_line_of_action_m: c.distance_from_line_of_action,
            })
            .collect(),
        bearing_force_normal_n: r.bearing_forces.pinion.normal,
        bearing_force_frictional_n: r.bearing_forces.pinion.frictional,
        pinion_torque_n_m: r.pinion_torque,
        transmission_error_m: r.transmission_error,
        mesh_stiffness_n_per_m: r.mesh_stiffness,
    }
}

/// Largest |distance from the line of action| among loaded contacts [m].
fn largest_distance(rows: &[StaticSolution]) -> f64 {
    rows.iter()
        .flat_map(|r| r.contacts.iter())
        .filter(|c| c.loaded.force > 0.0)
        .map(|c| c.distance_from_line_of_action.abs())
        .fold(0.0, f64::max)
}

pub(crate) fn write_csv(path: &std::path::Path, rows: &[StaticSolution]) -> anyhow::Result<()> {
    let max_contacts = rows.iter().map(|r| r.contacts.len()).max().unwrap_or(0);
    use std::fmt::Write as _;
    let mut f = String::new();
    write!(
        f,
        "pinion_angle_deg,gear_angle_deg,bearing_force_normal_n,bearing_force_frictional_n,\
         pinion_torque_n_m,transmission_error_m,mesh_stiffness_n_per_m"
    )?;
    for i in 0..max_contacts {
        write!(
            f,
            ",c{i}_pinion_tooth,c{i}_contact_type,c{i}_force_n,c{i}_overlap_m,c{i}_x_m,c{i}_y_m,\
             c{i}_distance_from_line_of_action_m"
        )?;
    }
    writeln!(f)?;
    for r in rows {
        write!(
            f,
            "{},{},{},{},{},{:e},{}",
            r.pinion_angle.to_degrees(),
            r.gear_angle.to_degrees(),
            r.bearing_forces.pinion.normal,
            r.bearing_forces.pinion.frictional,
            r.pinion_torque,
            r.transmission_error,
            r.mesh_stiffness
        )?;
        for i in 0..max_contacts {
            match r.contacts.get(i) {
                Some(c) => write!(
                    f,
                    ",{},{},{},{:e},{},{},{:e}",
                    c.loaded.contact.pinion_tooth,
                    c.loaded.contact.kind.name(),
                    c.loaded.force,
                    c.loaded.contact.overlap,
                    c.point[0],
                    c.point[1],
                    c.distance_from_line_of_action
                )?,
                None => write!(f, ",,,,,,,")?,
            }
        }
        writeln!(f)?;
    }
    gearscope::output::write_text_atomically(path, &f)?;
    Ok(())
}

/// Plausibility of the static results: the mean mesh stiffness against ISO 6336-1, the
/// largest single-contact force against the face width's elastic capacity.
fn static_warnings(
    params: &gearscope::Params,
    rows: &[StaticSolution],
) -> Vec<gearscope::analysis::plausibility::Warning> {
    use gearscope::analysis::plausibility::{mesh_stiffness_check, tooth_force_check};
    let stiffness: Vec<f64> = rows
        .iter()
        .map(|r| r.mesh_stiffness)
        .filter(|k| k.is_finite())
        .collect();
    let mut out = Vec::new();
    if !stiffness.is_empty() {
        let mean = stiffness.iter().sum::<f64>() / stiffness.len() as f64;
        out.extend(mesh_stiffness_check(params, mean));
    }
    let largest = rows
        .iter()
        .flat_map(|r| r.contacts.iter().map(|c| c.loaded.force))
        .fold(0.0, f64::max);
    out.extend(tooth_force_check(params, largest));
    out
}

/// The positions asked for: `--positions`, else 241 over one mesh or 12 per mesh cycle over
/// `--revolutions` (at most the bound of `--positions`).
fn positions(args: &Args, params: &gearscope::Params) -> usize {
    match (args.positions, args.revolutions) {
        (Some(n), _) => n,
        (None, None) => 241,
        (None, Some(k)) => {
            let cycles = k * f64::from(params.pinion.teeth);
            let max = gearscope::config::limits::POSITIONS.max as f64;
            ((12.0 * cycles).ceil() + 1.0).min(max) as usize
        }
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let params = super::with_friction(params, args.mu)?;
    let (model, model_name) = build_model(&args.model, &params)?;
    let positions = positions(args, &params);
    let settings = StaticSettings {
        stiff_bearings: args.stiff_bearings,
        positions,
        ..StaticSettings::default()
    };
    let (rows, mut warnings) = solve(args, model.as_ref(), &params, &settings)?;
    write_files(args, &params, &rows)?;
    // Entry and exit of pair (0, 0).
    let events = gearscope::analysis::events::static_events(
        model.as_ref(),
        &params,
        &settings,
        &rows,
        gearscope::analysis::events::STATIC_EVENT_ANGLE_TOLERANCE,
    )
    .context(
        "locating where pair (0, 0) enters and leaves contact between the analysed positions \
         (the positions themselves converged)",
    )?;
    let largest = largest_distance(&rows);
    // After the solve: the stiffness, and the largest real tooth force (reported only where
    // the nominal force had not already raised the same warning).
    for w in static_warnings(&params, &rows) {
        if !warnings.iter().any(|o| o.code == w.code) {
            warnings.extend(super::report_warnings(vec![w]));
        }
    }
    if args.output.json {
        let out = OutputJson {
            friction_coefficient: params.mesh.friction_coefficient,
            stiff_bearings: args.stiff_bearings,
            model: model_name,
            largest_distance_from_line_of_action_m: largest,
            warnings,
            contact_events: events.iter().map(Into::into).collect(),
            rows: rows.iter().map(row_json).collect(),
        };
        return super::emit(&format!("{}\n", serde_json::to_string_pretty(&out)?));
    }
    super::emit(&summary(
        args,
        &params,
        &model_name,
        &rows,
        &events,
        largest,
    ))
}

/// The static equilibria over `settings.positions` (one mesh or `--revolutions`), with the
/// plausibility warnings of the nominal load.
fn solve(
    args: &Args,
    model: &dyn gearscope::compliance::MeshForceModel,
    params: &gearscope::Params,
    settings: &StaticSettings,
) -> anyhow::Result<(
    Vec<StaticSolution>,
    Vec<gearscope::analysis::plausibility::Warning>,
)> {
    let positions = settings.positions;
    // Loads the face cannot carry are said before the solve, which may then fail on them.
    let warnings = super::report_warnings(gearscope::analysis::plausibility::tooth_force_check(
        params,
        gearscope::analysis::plausibility::nominal_tooth_force(params),
    ));
    let rows = match args.revolutions {
        Some(k) => static_revolutions(model, params, settings, k),
        None => static_mesh(model, params, settings),
    }
    .map_err(|e| {
        let hint = if warnings.is_empty() {
            "check the load (drive.brake_torque_n_m) and the bearing stiffnesses"
        } else {
            "see the warning above"
        };
        anyhow::Error::from(e).context(format!(
            "static analysis over {positions} positions found no equilibrium ({hint})"
        ))
    })?;
    Ok((rows, warnings))
}

/// The `--csv` rows and the `--plot` figure.
fn write_files(
    args: &Args,
    params: &gearscope::Params,
    rows: &[StaticSolution],
) -> anyhow::Result<()> {
    if let Some(path) = &args.output.csv {
        write_csv(path, rows)?;
    }
    if let Some(path) = &args.output.plot {
        let title = format!(
            "Static tooth and bearing forces, μ = {}, M_brake = {} N m",
            params.mesh.friction_coefficient, params.drive.brake_torque
        );
        write_plot(path, rows, &title)?;
    }
    Ok(())
}

/// The human summary: largest forces, bearing force ranges, mean stiffness and the entry and
/// exit of pair (0, 0).
fn summary(
    args: &Args,
    params: &gearscope::Params,
    model_name: &str,
    rows: &[StaticSolution],
    events: &[gearscope::analysis::events::ContactEvent],
    largest: f64,
) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let max_total = rows
        .iter()
        .map(|r| r.total_tooth_force())
        .fold(0.0, f64::max);
    let max_single = rows
        .iter()
        .flat_map(|r| r.contacts.iter())
        .map(|c| c.loaded.force)
        .fold(0.0, f64::max);
    let (bn_min, bn_max) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, r| {
            (
                a.0.min(r.bearing_forces.pinion.normal),
                a.1.max(r.bearing_forces.pinion.normal),
            )
        });
    let (bf_min, bf_max) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, r| {
            (
                a.0.min(r.bearing_forces.pinion.frictional),
                a.1.max(r.bearing_forces.pinion.frictional),
            )
        });
    let loaded: Vec<&StaticSolution> = rows.iter().filter(|r| r.mesh_stiffness > 0.0).collect();
    let mean_k = loaded.iter().map(|r| r.mesh_stiffness).sum::<f64>() / loaded.len().max(1) as f64;
    let _ = writeln!(
        o,
        "static mesh ({model_name}), μ = {}, M_brake = {} N m, {} bearings, {} positions from Γp = {:.3}° to {:.3}°",
        params.mesh.friction_coefficient,
        params.drive.brake_torque,
        if args.stiff_bearings { "stiff" } else { "elastic" },
        rows.len(),
        rows.first().map_or(0.0, |r| r.pinion_angle.to_degrees()),
        rows.last().map_or(0.0, |r| r.pinion_angle.to_degrees()),
    );
    let _ = writeln!(o, "  largest single tooth force   {max_single:10.1} N");
    let _ = writeln!(o, "  largest total tooth force    {max_total:10.1} N");
    let _ = writeln!(
        o,
        "  bearing force, normal        {bn_min:10.1} … {bn_max:.1} N"
    );
    let _ = writeln!(
        o,
        "  bearing force, frictional    {bf_min:10.1} … {bf_max:.1} N"
    );
    let _ = writeln!(o, "  mean mesh stiffness (loaded) {mean_k:10.4e} N/m");
    let _ = writeln!(
        o,
        "  largest distance of a loaded contact from the line of action {largest:.3e} m"
    );
    for e in events {
        let _ = writeln!(
            o,
            "  {:5} of pair (0, 0) at Γp = {:.4}° ({}): {:.3e} m from the line of action, roll \
             lengths {:.4e} m (pinion) / {:.4e} m (gear)",
            e.kind.name(),
            e.pinion_angle.to_degrees(),
            e.contact_type.name(),
            e.distance_from_line_of_action,
            e.roll_length_pinion,
            e.roll_length_gear
        );
    }
    if let Some(path) = &args.output.csv {
        let _ = writeln!(o, "  rows written to {}", path.display());
    }
    o
}

super::figure_fn! {
    "--plot";
    fn write_plot(path: &std::path::Path, rows: &[StaticSolution], title: &str) -> anyhow::Result<()> {
        let chart = crate::plot::figures::static_chart(rows, title);
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
