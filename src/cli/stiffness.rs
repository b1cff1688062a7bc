//! `gearscope stiffness`: single-pair and mesh stiffness over a mesh cycle from the
//! finite-element model, the ISO 6336-1 cross-check, and the FE model's size and build time.

use gearscope::compliance::stiffness::{
    iso6336_stiffness, mesh_cycle, static_mesh_point, stiffness_summary,
};
use gearscope::compliance::{ComplianceSettings, FeMesh};
use gearscope::geometry::Member;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Draw the mesh stiffness over the mesh cycle beside ISO 6336-1's c_γα·b to FILE.png or
    /// FILE.svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Static positions over one mesh cycle (one angular pitch of the pinion).
    #[arg(long, default_value_t = 48, value_parser = super::bounds::positions)]
    pub steps: usize,
    /// Build the FE tables even if a cached copy exists (and do not write one).
    #[arg(long)]
    pub no_cache: bool,
    /// Directory of the table cache (default: $GEARSCOPE_CACHE_DIR, $XDG_CACHE_HOME/gearscope,
    /// ~/.cache/gearscope).
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
}

#[derive(Serialize)]
struct MinMeanMax {
    min: f64,
    mean: f64,
    max: f64,
}

#[derive(Serialize)]
struct Iso {
    c_prime_n_per_mm_um: f64,
    c_gamma_alpha_n_per_mm_um: f64,
    c_prime_n_per_m: f64,
    c_gamma_alpha_n_per_m: f64,
}

#[derive(Serialize)]
struct FeSize {
    nodes: usize,
    elements: usize,
    free_dofs: usize,
    load_positions: usize,
    build_time_s: f64,
    from_cache: bool,
    shaft_radius_m: f64,
}

#[derive(Serialize)]
struct Position {
    pinion_angle_deg: f64,
    mesh_stiffness_n_per_m: f64,
    transmission_error_m: f64,
    total_force_n: f64,
    loaded_pairs: usize,
}

#[derive(Serialize)]
struct Report {
    brake_torque_n_m: f64,
    plane_model: gearscope::params::PlaneModel,
    depth_m: f64,
    mesh_stiffness_n_per_m: MinMeanMax,
    single_pair_stiffness_n_per_m: f64,
    iso6336: Iso,
    fe_model: std::collections::BTreeMap<&'static str, FeSize>,
    positions: Vec<Position>,
}

impl Args {
    /// The files this command line writes (checked before any work).
    pub fn paths(&self) -> super::FilePaths {
        super::FilePaths::new().output("--plot", self.plot.as_deref(), super::Kind::Figure)
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let settings = ComplianceSettings {
        use_cache: !args.no_cache,
        cache_dir: args.cache_dir.clone(),
        ..ComplianceSettings::default()
    };
    let model = FeMesh::new(params, &settings)?;
    let torque = params.drive.brake_torque;
    let points = mesh_cycle(&model, torque, args.steps.max(2))?;
    let (min, mean, max) = stiffness_summary(&points);
    // Single pair: at the pitch point (Γ_p = 0), inside the single-contact zone for ε < 2.
    let pitch = static_mesh_point(&model, 0.0, torque)?;
    let pair = model.kinematics().pair();
    let (c_prime, c_ga) = iso6336_stiffness(pair, params.geometry.rack.dedendum_factor);
    // 1 N/(mm µm) = 1e9 N/m²: times the face width L [m] gives N/m.
    let per_m = pair.face_width * 1e9;
    if let Some(path) = &args.plot {
        write_plot(path, &points, c_ga * per_m)?;
    }
    let fe_model = fe_model_sizes(&model, params);
    let report = Report {
        brake_torque_n_m: torque,
        plane_model: params.material.plane_model,
        depth_m: settings.depth,
        mesh_stiffness_n_per_m: MinMeanMax { min, mean, max },
        single_pair_stiffness_n_per_m: pitch.mesh_stiffness,
        iso6336: Iso {
            c_prime_n_per_mm_um: c_prime,
            c_gamma_alpha_n_per_mm_um: c_ga,
            c_prime_n_per_m: c_prime * per_m,
            c_gamma_alpha_n_per_m: c_ga * per_m,
        },
        fe_model,
        positions: points
            .iter()
            .map(|p| Position {
                pinion_angle_deg: p.pinion_angle.to_degrees(),
                mesh_stiffness_n_per_m: p.mesh_stiffness,
                transmission_error_m: p.transmission_error,
                total_force_n: p.total_force,
                loaded_pairs: p.contacts.iter().filter(|c| c.force > 0.0).count(),
            })
            .collect(),
    };
    if args.json {
        return super::emit(&format!("{}\n", serde_json::to_string_pretty(&report)?));
    }
    super::emit(&text(&report))
}

/// The finite-element models' sizes, build times and shaft radii, pinion and gear.
fn fe_model_sizes(
    model: &FeMesh,
    params: &gearscope::Params,
) -> std::collections::BTreeMap<&'static str, FeSize> {
    let mut fe_model = std::collections::BTreeMap::new();
    for (name, member, origin, shaft) in [
        (
            "pinion",
            Member::Pinion,
            model.origin[0],
            params.pinion.shaft_radius,
        ),
        (
            "gear",
            Member::Gear,
            model.origin[1],
            params.gear.shaft_radius,
        ),
    ] {
        let t = model.table(member);
        fe_model.insert(
            name,
            FeSize {
                nodes: t.nodes,
                elements: t.elements,
                free_dofs: t.free_dofs,
                load_positions: t.grid.len(),
                build_time_s: origin.time.as_secs_f64(),
                from_cache: origin.from_cache,
                shaft_radius_m: shaft,
            },
        );
    }
    fe_model
}

/// The human summary of `r`: the mesh stiffness range, the single pair, ISO 6336-1 and the FE
/// models.
fn text(r: &Report) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let (min, mean, max) = (
        r.mesh_stiffness_n_per_m.min,
        r.mesh_stiffness_n_per_m.mean,
        r.mesh_stiffness_n_per_m.max,
    );
    let (c_prime, c_ga) = (
        r.iso6336.c_prime_n_per_mm_um,
        r.iso6336.c_gamma_alpha_n_per_mm_um,
    );
    let _ = writeln!(
        o,
        "Mesh stiffness over one mesh cycle ({} positions, M_brake = {} N m, {:?}, h = {} mm):",
        r.positions.len(),
        r.brake_torque_n_m,
        r.plane_model,
        r.depth_m * 1e3
    );
    let _ = writeln!(
        o,
        "  min  {min:.4e} N/m\n  mean {mean:.4e} N/m\n  max  {max:.4e} N/m"
    );
    let _ = writeln!(
        o,
        "Single pair at the pitch point: {:.4e} N/m",
        r.single_pair_stiffness_n_per_m
    );
    let _ = writeln!(
        o,
        "ISO 6336-1: c' = {c_prime:.2} N/(mm µm) = {:.4e} N/m, c_γα = {c_ga:.2} N/(mm µm) = {:.4e} N/m",
        r.iso6336.c_prime_n_per_m,
        r.iso6336.c_gamma_alpha_n_per_m
    );
    for (name, s) in &r.fe_model {
        let _ = writeln!(
        o,
            "FE {name}: {} nodes, {} T6 elements, {} dofs, {} load positions, shaft r = {} mm, {} in {:.3} s",
            s.nodes,
            s.elements,
            s.free_dofs,
            s.load_positions,
            s.shaft_radius_m * 1e3,
            if s.from_cache { "loaded from cache" } else { "built" },
            s.build_time_s
        );
    }
    o
}

super::figure_fn! {
    "--plot";
    fn write_plot(
        path: &std::path::Path,
        points: &[gearscope::compliance::stiffness::StaticMeshPoint],
        iso_mean: f64,
    ) -> anyhow::Result<()> {
        let chart = crate::plot::figures::stiffness_chart(
            points,
            iso_mean,
            "Mesh stiffness over one mesh cycle at the brake torque",
        );
        crate::plot::draw(&chart, path, crate::plot::DEFAULT_SIZE)
    }
}
