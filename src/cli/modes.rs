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

/// One mode: the paper's critical pinion speed (natural frequency / z_p) and the natural
/// frequency itself.
#[derive(Debug, serde::Serialize)]
struct CriticalJson {
    name: &'static str,
    /// Critical pinion speed ω/z_p [rad/s] (what the paper calls ω_n,i).
    critical_pinion_speed_rad_s: f64,
    /// The same in rpm.
    critical_pinion_speed_rpm: f64,
    /// Natural frequency ω [Hz] (= z_p × critical pinion speed / 2π: the mesh frequency at
    /// the critical speed).
    natural_frequency_hz: f64,
    /// Fractions n/k of the critical pinion speed, k = 1…5 [rpm].
    critical_pinion_speed_fractions_rpm: [f64; 5],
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
        super::emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(&m, source.clone()))?
        ))
    } else {
        super::emit(&table(&m, &source))
    }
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
                critical_pinion_speed_rad_s: cs.rad_s,
                critical_pinion_speed_rpm: cs.rpm(),
                natural_frequency_hz: natural_frequency_hz(cs.rad_s, m.pinion_teeth),
                critical_pinion_speed_fractions_rpm: [1, 2, 3, 4, 5].map(|k| cs.fraction_rpm(k)),
            })
            .collect(),
    }
}

fn table(m: &Modes, source: &str) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Approximate natural frequencies (eqs 41–43), mesh stiffness c = {:.4e} N/m ({source})",
        m.mesh_stiffness
    );
    let _ = writeln!(
        o,
        "Critical pinion speeds = natural frequency / z_p (z_p = {}); fractions n/k excite through \
         the mesh-stiffness variation and the friction harmonics.",
        m.pinion_teeth
    );
    let _ = writeln!(
        o,
        "{:<24} {:>11} {:>10} | {:>8} {:>8} {:>8} {:>8} {:>8}",
        "mode", "natural Hz", "n_crit rpm", "n/2", "n/3", "n/4", "n/5", "rad/s"
    );
    for cs in m.critical_speeds() {
        let _ = writeln!(
            o,
            "{:<24} {:>11.1} {:>10.0} | {:>8.0} {:>8.0} {:>8.0} {:>8.0} {:>8.1}",
            cs.name,
            natural_frequency_hz(cs.rad_s, m.pinion_teeth),
            cs.rpm(),
            cs.fraction_rpm(2),
            cs.fraction_rpm(3),
            cs.fraction_rpm(4),
            cs.fraction_rpm(5),
            cs.rad_s
        );
    }
    let _ = writeln!(
        o,
        "(n_crit: critical pinion speed = natural frequency / z_p; rad/s: the same as ω/z_p)"
    );
    o
}

/// Natural frequency [Hz] of the mode whose critical pinion speed is `critical_rad_s`:
/// ω = z_p · ω_crit.
fn natural_frequency_hz(critical_rad_s: f64, pinion_teeth: u32) -> f64 {
    critical_rad_s * f64::from(pinion_teeth) / std::f64::consts::TAU
}
