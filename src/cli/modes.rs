//! `gearscope modes`: approximate natural frequencies and critical pinion speeds (eqs 41–43).

use gearscope::analysis::modes::{modes, Modes};
use gearscope::compliance::stiffness::{mesh_cycle, stiffness_summary};
use gearscope::compliance::{FeMesh, MeshForceModel};

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Constant mesh stiffness c [N/m]; default: the mean of the finite-element mesh stiffness.
    #[arg(long, value_name = "N_PER_M")]
    pub mesh_stiffness: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The mesh model whose mean stiffness is used without --mesh-stiffness.
    #[command(flatten)]
    pub model: super::run::ModelArgs,
}

/// JSON output (units in the key suffixes).
#[derive(Debug, serde::Serialize)]
struct ModesJson {
    mesh_stiffness_n_per_m: f64,
    mesh_stiffness_source: String,
    /// ω_n,1, ω_n,2, ω_n,3 ascending: critical pinion speeds [rad/s].
    normal_rad_s: [f64; 3],
    pinion_frictional_rad_s: f64,
    gear_frictional_rad_s: f64,
    stiff_bearing_rad_s: f64,
    critical_speeds: Vec<CriticalJson>,
}

#[derive(Debug, serde::Serialize)]
struct CriticalJson {
    name: &'static str,
    rad_s: f64,
    rpm: f64,
    /// n/k for k = 1…5 [rpm].
    fractions_rpm: [f64; 5],
}

/// Positions over one mesh cycle for the mean finite-element mesh stiffness (as `gearscope
/// stiffness`'s default).
const MEAN_STIFFNESS_POSITIONS: usize = 48;

/// The selected mesh model, its name, and its mean mesh stiffness c [N/m] (the c of eqs 41–43)
/// with where that came from.
///
/// - finite-element model ([`FeMesh`], the disk cache of its tables applies): the mean of
///   Σ F_i / δ over one mesh cycle under M_brake (`compliance::stiffness::mesh_cycle`);
/// - linear involute stand-in: k ε (k per pair in single contact, 2k in double; the tip ramp of
///   the stand-in is ignored).
pub fn solver_model(
    model: &super::run::ModelArgs,
    params: &gearscope::Params,
) -> anyhow::Result<(Box<dyn MeshForceModel>, String, f64, String)> {
    match model.model {
        super::run::ModelKind::Fe => {
            let fe = FeMesh::new(params, &model.compliance_settings())?;
            let points = mesh_cycle(&fe, params.drive.brake_torque, MEAN_STIFFNESS_POSITIONS)?;
            let (_, mean, _) = stiffness_summary(&points);
            if !(mean.is_finite() && mean > 0.0) {
                anyhow::bail!("finite-element mean mesh stiffness is {mean} N/m");
            }
            Ok((
                Box::new(fe),
                "finite-element mesh".into(),
                mean,
                format!(
                    "mean of the finite-element mesh over {MEAN_STIFFNESS_POSITIONS} positions"
                ),
            ))
        }
        super::run::ModelKind::Linear => {
            let (m, name) = super::run::build_model(model, params)?;
            let eps = gearscope::geometry::basic::GearPair::new(params).contact_ratio();
            Ok((
                m,
                name,
                model.pair_stiffness * eps,
                format!("mean of the linear stand-in, k ε with ε = {eps:.3}"),
            ))
        }
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    let (c, source) = match args.mesh_stiffness {
        Some(c) => (c, "--mesh-stiffness".to_string()),
        None => {
            let (_, _, c, source) = solver_model(&args.model, params)?;
            (c, source)
        }
    };
    let m = modes(params, c)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(&m, source.clone()))?
        );
    } else {
        print_table(&m, &source);
    }
    Ok(())
}

fn to_json(m: &Modes, source: String) -> ModesJson {
    ModesJson {
        mesh_stiffness_n_per_m: m.mesh_stiffness,
        mesh_stiffness_source: source,
        normal_rad_s: m.normal,
        pinion_frictional_rad_s: m.pinion_frictional,
        gear_frictional_rad_s: m.gear_frictional,
        stiff_bearing_rad_s: m.stiff_bearing,
        critical_speeds: m
            .critical_speeds()
            .iter()
            .map(|cs| CriticalJson {
                name: cs.name,
                rad_s: cs.rad_s,
                rpm: cs.rpm(),
                fractions_rpm: [1, 2, 3, 4, 5].map(|k| cs.fraction_rpm(k)),
            })
            .collect(),
    }
}

fn print_table(m: &Modes, source: &str) {
    println!(
        "Approximate natural frequencies (eqs 41–43), mesh stiffness c = {:.4e} N/m ({source})",
        m.mesh_stiffness
    );
    println!(
        "Critical pinion speeds = natural frequency / z_p (z_p = {}); fractions n/k excite through \
         the mesh-stiffness variation and the friction harmonics.",
        m.pinion_teeth
    );
    println!(
        "{:<24} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "mode", "rad/s", "rpm", "n/2", "n/3", "n/4", "n/5"
    );
    for cs in m.critical_speeds() {
        println!(
            "{:<24} {:>9.1} {:>9.0} {:>9.0} {:>9.0} {:>9.0} {:>9.0}",
            cs.name,
            cs.rad_s,
            cs.rpm(),
            cs.fraction_rpm(2),
            cs.fraction_rpm(3),
            cs.fraction_rpm(4),
            cs.fraction_rpm(5)
        );
    }
}
