//! Plausibility checks: numbers that are probably wrong say so.
//!
//! A valid but unusual gear can give a result that is an order of magnitude off without any
//! error (a large gear clamped on a thin shaft seat, whose body twist then dominates the mesh
//! stiffness), or a load that the elastic half-plane model of eqs 30–31 cannot carry. Each
//! check returns a [`Warning`] that says why and what to check; the CLI prints them on stderr
//! and lists them in its JSON as `warnings`.

use crate::compliance::hertz::{effective_radius, half_width, HertzMaterial};
use crate::compliance::stiffness::iso6336_stiffness;
use crate::geometry::GearPair;
use crate::Params;

/// A result that is probably wrong, with what to check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Warning {
    /// Stable identifier (`mesh_stiffness_vs_iso`, `contact_half_width`, `contact_pressure`).
    pub code: &'static str,
    pub message: String,
}

/// The FE mesh stiffness may differ from ISO 6336-1's c_γα·b by at most this factor either way
/// before it is flagged (ISO's method B formulas are an empirical fit for solid steel gears;
/// the paper's pair differs by ≈ 10–20 %).
pub const STIFFNESS_RATIO_LIMIT: f64 = 2.0;

/// Largest Hertz contact half-width, as a fraction of the module, that the model treats as a
/// near-contact term under a curved flank (eqs 30–31 assume b small beside the tooth).
pub const HALF_WIDTH_LIMIT_MODULES: f64 = 0.1;

/// Largest Hertz pressure p_0 [Pa] regarded as elastic: above the allowable contact stress of
/// any gear steel (case-hardened steels allow ≈ 1.5 GPa, ISO 6336-5).
pub const CONTACT_PRESSURE_LIMIT_PA: f64 = 3.0e9;

/// Compares the mean mesh stiffness `mean_stiffness` [N/m] of the model with ISO 6336-1's
/// c_γα·b (method B, [`iso6336_stiffness`]). The check is for the shaft seats and the bodies:
/// where teeth stand off their neighbours by more than the mesh's static deflection
/// ([`teeth_set_back`]), the teeth set back may carry nothing and the pair may mesh on one
/// tooth pair at a time, so a low mean is then compared with the single-pair stiffness c′·b.
pub fn mesh_stiffness_check(params: &Params, mean_stiffness: f64) -> Option<Warning> {
    let pair = GearPair::new(params);
    let (c_single, c_ga) = iso6336_stiffness(&pair, params.geometry.rack.dedendum_factor);
    // c [N/(mm µm)] × b [mm] → N/µm → × 1e6 N/m.
    let per_metre = params.geometry.face_width * 1e3 * 1e6;
    let iso = c_ga * per_metre;
    let ratio = mean_stiffness / iso;
    let set_back = teeth_set_back(params, iso);
    let lowest = match set_back {
        Some(_) => c_single * per_metre / iso / STIFFNESS_RATIO_LIMIT,
        None => 1.0 / STIFFNESS_RATIO_LIMIT,
    };
    if ratio.is_finite() && (lowest..=STIFFNESS_RATIO_LIMIT).contains(&ratio) {
        return None;
    }
    let why_set_back = set_back.map_or(String::new(), |spread| {
        format!(
            " (already allowing for teeth set back by up to {:.0} µm, which may leave one \
             tooth pair alone in mesh: ISO's single-pair c′·b = {:.3e} N/m)",
            spread * 1e6,
            c_single * per_metre
        )
    });
    Some(Warning {
        code: "mesh_stiffness_vs_iso",
        message: format!(
            "the finite-element mean mesh stiffness {mean_stiffness:.3e} N/m is {ratio:.2} × \
             ISO 6336-1's c_γα·b = {iso:.3e} N/m (more than a factor {STIFFNESS_RATIO_LIMIT} \
             off{why_set_back}): check the shaft seats (pinion.shaft_radius_mm, \
             gear.shaft_radius_mm — a thin seat lets the body twist dominate), the face width \
             and the material"
        ),
    })
}

/// The largest spread [m] of one gear's flank offsets or single pitch deviations where it
/// exceeds the static deflection of the mesh under the nominal load, F/(c_γα·b) (`iso` [N/m]):
/// teeth that stand that far off their neighbours do not all share the load.
pub fn teeth_set_back(params: &Params, iso: f64) -> Option<f64> {
    // The teeth's spread among themselves: a value shared by every tooth only turns the gear.
    let spread = |values: &[f64]| {
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        if values.is_empty() {
            0.0
        } else {
            max - min
        }
    };
    let largest = [&params.pinion.modification, &params.gear.modification]
        .iter()
        .flat_map(|m| [m.flank_offsets.as_slice(), m.pitch_deviations.as_slice()])
        .map(spread)
        .fold(0.0_f64, f64::max);
    let deflection = nominal_tooth_force(params) / iso;
    (largest > deflection).then_some(largest)
}

/// Checks that `force` [N] on one tooth pair at the pitch point stays elastic and small
/// enough for the Hertz near-contact term: half-width and pressure against the limits above.
pub fn tooth_force_check(params: &Params, force: f64) -> Vec<Warning> {
    let pair = GearPair::new(params);
    let alpha = pair.working_pressure_angle;
    // Radii of curvature at the pitch point: ρ = r_b tan α_w.
    let rho_p = pair.pinion.base_radius * alpha.tan();
    let rho_g = pair.gear.base_radius * alpha.tan();
    let r = effective_radius(rho_p, rho_g);
    let material = HertzMaterial::new(&params.material);
    let b = half_width(force, r, &material, params.geometry.face_width);
    let p0 = 2.0 * force / (std::f64::consts::PI * b * params.geometry.face_width);
    let mut out = Vec::new();
    let limit = HALF_WIDTH_LIMIT_MODULES * params.geometry.module;
    if b > limit {
        out.push(Warning {
            code: "contact_half_width",
            message: format!(
                "load too high for this face width: a tooth force of {force:.4e} N gives a Hertz \
                 contact half-width of {:.3} mm, more than {HALF_WIDTH_LIMIT_MODULES} module \
                 ({:.3} mm), where the near-contact term of eqs 30–31 no longer holds: lower \
                 drive.brake_torque_n_m or widen geometry.face_width_mm",
                b * 1e3,
                limit * 1e3
            ),
        });
    }
    if p0 > CONTACT_PRESSURE_LIMIT_PA {
        out.push(Warning {
            code: "contact_pressure",
            message: format!(
                "load too high for this face width: a tooth force of {force:.4e} N gives a Hertz \
                 pressure of {:.2} GPa, above the {:.1} GPa no gear steel carries elastically: \
                 lower drive.brake_torque_n_m or widen geometry.face_width_mm",
                p0 / 1e9,
                CONTACT_PRESSURE_LIMIT_PA / 1e9
            ),
        });
    }
    out
}

/// The nominal tooth force F = M_brake / r_b,g (one pair carrying the whole load) [N].
pub fn nominal_tooth_force(params: &Params) -> f64 {
    params.drive.brake_torque / GearPair::new(params).gear.base_radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::modification::ToothValues;

    #[test]
    fn the_papers_pair_raises_no_warning() {
        let p = Params::default();
        assert!(tooth_force_check(&p, nominal_tooth_force(&p)).is_empty());
        // ISO c_γα·b for the paper pair, a stiffness within the factor 2 passes.
        let pair = GearPair::new(&p);
        let (_, c_ga) = iso6336_stiffness(&pair, p.geometry.rack.dedendum_factor);
        let iso = c_ga * 25.0 * 1e6;
        assert!(mesh_stiffness_check(&p, 1.5 * iso).is_none());
        assert!(mesh_stiffness_check(&p, 0.6 * iso).is_none());
        assert!(mesh_stiffness_check(&p, 0.4 * iso).is_some());
        assert!(mesh_stiffness_check(&p, f64::NAN).is_some());
    }

    #[test]
    fn teeth_set_back_on_purpose_are_compared_with_the_single_pair_stiffness() {
        // One tooth standing 500 µm proud of the others (a measurement set-up that loads one
        // pair alone): its mean stiffness tends to the single-pair c′·b, and ISO's
        // c_γα = c′ (0.75 ε_α + 0.25) makes c′·b/c_γα·b = 1/(0.75 ε_α + 0.25).
        let mut p = Params::default();
        let offsets: Vec<f64> = (0..p.pinion.teeth)
            .map(|k| if k == 0 { 0.0 } else { 500e-6 })
            .collect();
        p.pinion.modification.flank_offsets = ToothValues::new(&offsets).unwrap();
        let pair = GearPair::new(&p);
        let (c_single, c_ga) = iso6336_stiffness(&pair, p.geometry.rack.dedendum_factor);
        let iso = c_ga * 25.0 * 1e6;
        assert_eq!(teeth_set_back(&p, iso), Some(500e-6));
        let single = c_single / c_ga;
        // 0.44 × ISO (what such a pair gives) is no longer flagged; it was with equal teeth.
        assert!(mesh_stiffness_check(&p, 0.44 * iso).is_none());
        assert!(mesh_stiffness_check(&Params::default(), 0.44 * iso).is_some());
        // Below half the single-pair stiffness (a thin shaft seat) it still is, and says why.
        let w = mesh_stiffness_check(&p, 0.49 * single * iso).unwrap();
        assert!(w.message.contains("500 µm") && w.message.contains("shaft_radius_mm"));
        assert!(mesh_stiffness_check(&p, 0.51 * single * iso).is_none());
        // Offsets well inside the static deflection (≈ 50 µm here) change nothing.
        let small: Vec<f64> = offsets.iter().map(|v| v * 1e-3).collect();
        p.pinion.modification.flank_offsets = ToothValues::new(&small).unwrap();
        assert_eq!(teeth_set_back(&p, iso), None);
        assert!(mesh_stiffness_check(&p, 0.44 * iso).is_some());
    }

    #[test]
    fn a_huge_torque_on_a_narrow_face_is_flagged_with_what_to_change() {
        let mut p = Params::default();
        p.drive.brake_torque = 1e6;
        p.geometry.face_width = 1e-3;
        let w = tooth_force_check(&p, nominal_tooth_force(&p));
        let codes: Vec<&str> = w.iter().map(|w| w.code).collect();
        assert_eq!(codes, ["contact_half_width", "contact_pressure"]);
        assert!(w[0].message.contains("face_width_mm"));
        // Hertz by hand for the nominal force: b = √(8 F (1−ν²) R / (π E L)).
        let pair = GearPair::new(&p);
        let f = 1e6 / pair.gear.base_radius;
        let rho = pair.pinion.base_radius * pair.working_pressure_angle.tan();
        let r = rho / 2.0;
        let b = (8.0 * f * (1.0 - 0.09) * r / (std::f64::consts::PI * 206e9 * 1e-3)).sqrt();
        assert!(
            w[0].message.contains(&format!("{:.3} mm", b * 1e3)),
            "{}",
            w[0].message
        );
    }
}
