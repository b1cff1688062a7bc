//! `gearscope contact --pinion-angle DEG [--gear-angle DEG] [--json]`: the tooth contacts at one
//! position (eqs 1–17), rigid gear angle Γ_g = Γ_p z_p / z_g unless given.

use anyhow::{bail, Context};
use gearscope::contact::{
    back_flank_clearance, distance_from_line_of_action, find_contacts, BearingDeflection,
    MeshKinematics,
};
use gearscope::geometry::GearPair;
use serde::Serialize;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Pinion rotation Γ_p from the pitch-point position [deg].
    #[arg(long, allow_hyphen_values = true, value_name = "DEG")]
    pub pinion_angle: f64,
    /// Gear rotation Γ_g [deg] (default: rigid, Γ_p z_p / z_g).
    #[arg(long, allow_hyphen_values = true, value_name = "DEG")]
    pub gear_angle: Option<f64>,
    /// Bearing deflections δ_p,x δ_p,y δ_g,x δ_g,y in the bearing frames [µm].
    #[arg(long, num_args = 4, allow_hyphen_values = true, value_names = ["PX", "PY", "GX", "GY"])]
    pub deflection_um: Option<Vec<f64>>,
    /// Also list pairs within this distance of contact [µm].
    #[arg(long, default_value_t = 10.0, value_name = "UM")]
    pub margin_um: f64,
    /// Print JSON (snake_case keys with unit suffixes) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One contact, SI units with unit suffixes.
#[derive(Debug, Clone, Serialize)]
pub struct ContactReport {
    pub pinion_tooth: i32,
    pub gear_tooth: i32,
    pub kind: &'static str,
    pub overlap_m: f64,
    pub normal_angle_deg: f64,
    pub lever_arm_normal_pinion_m: f64,
    pub lever_arm_normal_gear_m: f64,
    pub lever_arm_friction_pinion_m: f64,
    pub lever_arm_friction_gear_m: f64,
    pub point_pinion_m: [f64; 2],
    pub point_gear_m: [f64; 2],
    pub normal: [f64; 2],
    pub flank_pinion_m: f64,
    pub flank_gear_m: f64,
    pub curvature_radius_pinion_m: f64,
    pub curvature_radius_gear_m: f64,
    pub distance_from_line_of_action_m: f64,
}

/// All contacts at one position.
#[derive(Debug, Clone, Serialize)]
pub struct PositionReport {
    pub pinion_angle_deg: f64,
    pub gear_angle_deg: f64,
    pub center_distance_m: f64,
    pub tau_deg: f64,
    pub back_flank_clearance_m: f64,
    pub contacts: Vec<ContactReport>,
}

/// Computes the report.
pub fn report(args: &Args, params: &gearscope::Params) -> anyhow::Result<PositionReport> {
    check_flags(args)?;
    let deflection = bearing_deflection(args)?;
    let pair = GearPair::new(params);
    let kin = MeshKinematics::new(&pair).context("gear geometry")?;
    let gamma_p = args.pinion_angle.to_radians();
    let gamma_g = args
        .gear_angle
        .map(f64::to_radians)
        .unwrap_or_else(|| kin.rigid_gear_angle(gamma_p));
    let mut found = Vec::with_capacity(8);
    find_contacts(
        &kin,
        gamma_p,
        gamma_g,
        &deflection,
        args.margin_um * 1e-6,
        &mut found,
    );
    let dp = gearscope::contact::pinion_deflection_world(&deflection);
    let dg = gearscope::contact::gear_deflection_world(&deflection);
    let a = (pair.center_distance + dg[0] - dp[0]).hypot(dg[1] - dp[1]);
    let tau = -(dg[1] - dp[1]).atan2(pair.center_distance + dg[0] - dp[0]);
    let contacts = found.iter().map(|c| contact_report(&kin, c)).collect();
    Ok(PositionReport {
        pinion_angle_deg: args.pinion_angle,
        gear_angle_deg: gamma_g.to_degrees(),
        center_distance_m: a,
        tau_deg: tau.to_degrees(),
        back_flank_clearance_m: back_flank_clearance(&kin, gamma_p, gamma_g, &deflection),
        contacts,
    })
}

/// Refuses a `--pinion-angle` or `--gear-angle` past a hundred revolutions (or non-finite) and
/// a negative or non-finite `--margin-um`.
fn check_flags(args: &Args) -> anyhow::Result<()> {
    use gearscope::config::limits::ROTATION_ANGLE_DEG;
    ROTATION_ANGLE_DEG.check("--pinion-angle", args.pinion_angle)?;
    if let Some(g) = args.gear_angle {
        ROTATION_ANGLE_DEG.check("--gear-angle", g)?;
    }
    if !(args.margin_um.is_finite() && args.margin_um >= 0.0) {
        return Err(gearscope::Error::out_of_range(
            "--margin-um",
            args.margin_um,
            "finite and >= 0",
        )
        .into());
    }
    Ok(())
}

/// The bearing deflections of `--deflection-um` [µm → m] (none without the flag).
fn bearing_deflection(args: &Args) -> anyhow::Result<BearingDeflection> {
    let deflection = match args.deflection_um.as_deref() {
        None => BearingDeflection::default(),
        Some([px, py, gx, gy]) => {
            if [px, py, gx, gy].iter().any(|v| !v.is_finite()) {
                return Err(gearscope::Error::out_of_range(
                    "--deflection-um",
                    "a non-finite value",
                    "finite numbers [µm]",
                )
                .into());
            }
            BearingDeflection {
                pinion_x: px * 1e-6,
                pinion_y: py * 1e-6,
                gear_x: gx * 1e-6,
                gear_y: gy * 1e-6,
            }
        }
        Some(v) => bail!("--deflection-um takes 4 values, got {}", v.len()),
    };
    Ok(deflection)
}

/// One contact of the search as reported, with its midpoint's distance from the line of action.
fn contact_report(kin: &MeshKinematics, c: &gearscope::contact::Contact) -> ContactReport {
    let mid = [
        0.5 * (c.point_pinion[0] + c.point_gear[0]),
        0.5 * (c.point_pinion[1] + c.point_gear[1]),
    ];
    ContactReport {
        pinion_tooth: c.pinion_tooth,
        gear_tooth: c.gear_tooth,
        kind: c.kind.name(),
        overlap_m: c.overlap,
        normal_angle_deg: c.normal_angle.to_degrees(),
        lever_arm_normal_pinion_m: c.lever_arm_normal_pinion,
        lever_arm_normal_gear_m: c.lever_arm_normal_gear,
        lever_arm_friction_pinion_m: c.lever_arm_friction_pinion,
        lever_arm_friction_gear_m: c.lever_arm_friction_gear,
        point_pinion_m: c.point_pinion,
        point_gear_m: c.point_gear,
        normal: c.normal,
        flank_pinion_m: c.flank_pinion,
        flank_gear_m: c.flank_gear,
        curvature_radius_pinion_m: c.curvature_radius_pinion,
        curvature_radius_gear_m: c.curvature_radius_gear,
        distance_from_line_of_action_m: distance_from_line_of_action(kin.pair(), mid),
    }
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let r = report(args, params)?;
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
        return super::emit(&out);
    }
    writeln!(
        out,
        "Γ_p = {:.6}°, Γ_g = {:.6}°, a = {:.6} mm, τ = {:.6}°, back-flank clearance {:.4} µm",
        r.pinion_angle_deg,
        r.gear_angle_deg,
        r.center_distance_m * 1e3,
        r.tau_deg,
        r.back_flank_clearance_m * 1e6
    )?;
    if r.contacts.is_empty() {
        writeln!(out, "no tooth pair within the margin")?;
    }
    for c in &r.contacts {
        writeln!(
            out,
            "pinion tooth {} / gear tooth {}: {}, δ = {:.4} µm, α = {:.4}°, h_n = {:.4}/{:.4} mm, \
             h_f = {:.4}/{:.4} mm, s = {:.4}/{:.4} mm, ρ = {:.4}/{:.4} mm, off line {:.4} µm",
            c.pinion_tooth,
            c.gear_tooth,
            c.kind,
            c.overlap_m * 1e6,
            c.normal_angle_deg,
            c.lever_arm_normal_pinion_m * 1e3,
            c.lever_arm_normal_gear_m * 1e3,
            c.lever_arm_friction_pinion_m * 1e3,
            c.lever_arm_friction_gear_m * 1e3,
            c.flank_pinion_m * 1e3,
            c.flank_gear_m * 1e3,
            c.curvature_radius_pinion_m * 1e3,
            c.curvature_radius_gear_m * 1e3,
            c.distance_from_line_of_action_m * 1e6
        )?;
    }
    super::emit(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pitch_point_position_reports_one_zero_overlap_contact_at_the_pitch_point() {
        // Γ_p = 0 is the unloaded contact of tooth pair 0 at P = (r_w, 0) (paper §2); ε = 1.56
        // puts no other pair in contact there (single-pair zone spans ±0.44 p_b around P).
        let args = Args {
            pinion_angle: 0.0,
            gear_angle: None,
            deflection_um: None,
            margin_um: 1.0,
            json: true,
        };
        let r = report(&args, &gearscope::Params::default()).unwrap();
        let touching: Vec<_> = r.contacts.iter().filter(|c| c.overlap_m > -1e-12).collect();
        assert_eq!(touching.len(), 1, "{:?}", r.contacts);
        let c = touching[0];
        assert_eq!((c.pinion_tooth, c.gear_tooth), (0, 0));
        assert!((c.point_pinion_m[0] - 0.05).abs() < 1e-14 && c.point_pinion_m[1].abs() < 1e-14);
        assert!((c.normal_angle_deg - 20.0).abs() < 1e-12);
        assert!(c.distance_from_line_of_action_m.abs() < 1e-15);
        // Normal backlash of Table 1: 0.0725 m = 0.3625 mm.
        assert!((r.back_flank_clearance_m - 0.3625e-3).abs() < 1e-12);
    }
}
