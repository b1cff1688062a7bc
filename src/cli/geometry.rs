//! `gearscope geometry [--json]`: the derived geometry of the pair (radii, contact ratio, base
//! pitch, centre distance, active profile limits).

use anyhow::Context;
use gearscope::contact::MeshKinematics;
use gearscope::geometry::{GearGeometry, GearPair, ToothProfile};
use serde::Serialize;

/// Arguments of this subcommand.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print JSON (snake_case keys with unit suffixes) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One gear's derived geometry [m, deg].
#[derive(Debug, Clone, Serialize)]
pub struct GearReport {
    pub teeth: u32,
    pub profile_shift: f64,
    pub base_radius_m: f64,
    /// Reference (generating) pitch radius m z / 2.
    pub pitch_radius_m: f64,
    /// Working pitch radius g / cos α_0.
    pub working_pitch_radius_m: f64,
    pub tip_radius_m: f64,
    pub root_radius_m: f64,
    /// Fillet meets involute.
    pub form_radius_m: f64,
    /// Involute meets tip rounding (eq 7).
    pub tip_rounding_start_radius_m: f64,
    pub tip_rounding_radius_m: f64,
    /// γ of eq 7: cos γ = g / (R_tip − r).
    pub tip_rounding_centre_angle_deg: f64,
    /// Circular tooth thickness at the reference circle, after thinning for backlash.
    pub thickness_at_pitch_m: f64,
    /// Rigid active profile (with tip roundings): radii where contact starts and ends.
    pub active_profile_start_radius_m: f64,
    pub active_profile_end_radius_m: f64,
    /// Flank coordinates (arc length from the involute's origin) of the landmarks.
    pub form_flank_m: f64,
    pub tip_rounding_start_flank_m: f64,
    pub tip_rounding_end_flank_m: f64,
}

/// The pair's derived geometry.
#[derive(Debug, Clone, Serialize)]
pub struct GeometryReport {
    pub module_m: f64,
    pub face_width_m: f64,
    pub center_distance_m: f64,
    pub working_pressure_angle_deg: f64,
    pub base_pitch_m: f64,
    pub normal_backlash_m: f64,
    /// Theoretical contact ratio (sharp tips), paper Table 1: 1.56.
    pub contact_ratio: f64,
    /// Rigid contact ratio with the tip roundings.
    pub contact_ratio_with_tip_rounding: f64,
    pub path_of_contact_m: f64,
    pub path_of_contact_with_tip_rounding_m: f64,
    pub pinion: GearReport,
    pub gear: GearReport,
}

fn gear_report(g: &GearGeometry, prof: &ToothProfile, rho_start: f64, rho_end: f64) -> GearReport {
    let lim = prof.flank_limits();
    let radius = |rho: f64| g.base_radius.hypot(rho);
    GearReport {
        teeth: g.teeth,
        profile_shift: g.profile_shift,
        base_radius_m: g.base_radius,
        pitch_radius_m: g.pitch_radius,
        working_pitch_radius_m: g.working_pitch_radius(),
        tip_radius_m: g.tip_radius,
        root_radius_m: g.root_radius,
        form_radius_m: lim.form_radius,
        tip_rounding_start_radius_m: lim.involute_end_radius,
        tip_rounding_radius_m: g.tip_rounding_radius,
        tip_rounding_centre_angle_deg: prof.tip_rounding_centre_angle().to_degrees(),
        thickness_at_pitch_m: g.thickness_at_pitch,
        active_profile_start_radius_m: radius(rho_start),
        active_profile_end_radius_m: radius(rho_end),
        form_flank_m: lim.form,
        tip_rounding_start_flank_m: lim.involute_end,
        tip_rounding_end_flank_m: lim.tip_rounding_end,
    }
}

/// Computes the report (errors when a tooth cannot be generated).
pub fn report(params: &gearscope::Params) -> anyhow::Result<GeometryReport> {
    let pair = GearPair::new(params);
    let kin = MeshKinematics::new(&pair).context("gear geometry")?;
    let path = kin.active_path();
    let l0 = pair.center_distance * pair.working_pressure_angle.sin();
    let pinion = gear_report(
        &pair.pinion,
        kin.pinion_profile(),
        path.start_pinion_roll_length,
        path.end_pinion_roll_length,
    );
    let gear = gear_report(
        &pair.gear,
        kin.gear_profile(),
        l0 - path.end_pinion_roll_length,
        l0 - path.start_pinion_roll_length,
    );
    Ok(GeometryReport {
        module_m: pair.pinion.module,
        face_width_m: pair.face_width,
        center_distance_m: pair.center_distance,
        working_pressure_angle_deg: pair.working_pressure_angle.to_degrees(),
        base_pitch_m: pair.base_pitch(),
        normal_backlash_m: params.geometry.normal_backlash,
        contact_ratio: pair.contact_ratio(),
        contact_ratio_with_tip_rounding: path.length() / pair.base_pitch(),
        path_of_contact_m: pair.path_of_contact_length(),
        path_of_contact_with_tip_rounding_m: path.length(),
        pinion,
        gear,
    })
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let r = report(params)?;
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
        return super::emit(&out);
    }
    let mm = 1e3;
    writeln!(
        out,
        "module {:.4} mm, face width {:.3} mm",
        r.module_m * mm,
        r.face_width_m * mm
    )?;
    writeln!(
        out,
        "centre distance a_0 = {:.4} mm, working pressure angle α_0 = {:.4}°",
        r.center_distance_m * mm,
        r.working_pressure_angle_deg
    )?;
    writeln!(
        out,
        "base pitch p_b = {:.4} mm, normal backlash j_n = {:.4} mm",
        r.base_pitch_m * mm,
        r.normal_backlash_m * mm
    )?;
    writeln!(
            out,
        "contact ratio ε = {:.4} (sharp tips, path {:.4} mm); with tip roundings {:.4} (path {:.4} mm)",
        r.contact_ratio,
        r.path_of_contact_m * mm,
        r.contact_ratio_with_tip_rounding,
        r.path_of_contact_with_tip_rounding_m * mm
    )?;
    for (name, g) in [("pinion", &r.pinion), ("gear", &r.gear)] {
        writeln!(out, "{name}: z = {}, x = {}", g.teeth, g.profile_shift)?;
        writeln!(
            out,
            "  radii [mm]: base {:.4}, reference pitch {:.4}, working pitch {:.4}, tip {:.4}, root {:.4}",
            g.base_radius_m * mm,
            g.pitch_radius_m * mm,
            g.working_pitch_radius_m * mm,
            g.tip_radius_m * mm,
            g.root_radius_m * mm
        )?;
        writeln!(
            out,
            "  profile [mm]: form {:.4}, tip rounding r = {:.4} from {:.4} (γ = {:.4}°); active {:.4} … {:.4}",
            g.form_radius_m * mm,
            g.tip_rounding_radius_m * mm,
            g.tip_rounding_start_radius_m * mm,
            g.tip_rounding_centre_angle_deg,
            g.active_profile_start_radius_m * mm,
            g.active_profile_end_radius_m * mm
        )?;
        writeln!(
            out,
            "  flank coordinate s [mm]: form {:.4}, rounding {:.4} … {:.4}; thickness at pitch {:.4}",
            g.form_flank_m * mm,
            g.tip_rounding_start_flank_m * mm,
            g.tip_rounding_end_flank_m * mm,
            g.thickness_at_pitch_m * mm
        )?;
    }
    super::emit(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_json_report_carries_the_contract_keys_with_paper_values() {
        let r = report(&gearscope::Params::default()).unwrap();
        let v = serde_json::to_value(&r).unwrap();
        // Table 1: ε = 1.56; a_0 = m (z_p + z_g)/2 = 100 mm; p_b = π m cos 20° = 14.7607 mm.
        assert!((v["contact_ratio"].as_f64().unwrap() - 1.56).abs() < 0.005);
        assert!((v["center_distance_m"].as_f64().unwrap() - 0.1).abs() < 1e-14);
        let pb = std::f64::consts::PI * 5e-3 * 20f64.to_radians().cos();
        assert!((v["base_pitch_m"].as_f64().unwrap() - pb).abs() < 1e-15);
        for g in ["pinion", "gear"] {
            for key in [
                "base_radius_m",
                "pitch_radius_m",
                "tip_radius_m",
                "root_radius_m",
            ] {
                assert!(v[g][key].as_f64().is_some(), "{g}.{key}");
            }
            assert!((v[g]["tip_radius_m"].as_f64().unwrap() - 0.055).abs() < 1e-15);
        }
    }
}
