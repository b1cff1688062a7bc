//! The deviations of ISO 6336-1 method B (the dynamic factor's B_p, B_f, B_k) taken from the
//! configuration's modification (`[pinion.modification]`, `[gear.modification]`), where it
//! gives them. SI units (m) throughout; [`super::dynamic_factor`] converts to the standard's µm.
//!
//! - Base pitch deviation f_pb: along the line of action, each tooth's working flank lies at
//!   e_k = ± g F_p,k / r − o_k from its ideal place (the pitch deviations' turn of the tooth, F_p,k
//!   accumulated from the single pitch deviations less their mean, as the contact search places
//!   the tooth: a pinion tooth ahead gains roll length, a gear tooth ahead loses it; o_k the
//!   flank offset, material removed). Adjacent teeth differ by
//!   f_pb,k = e_k − e_(k−1) = ± cos α (f_pt,k − f̄_pt) − (o_k − o_(k−1))
//!   (g/r = cos α), cyclically over the gear. An eccentricity e moves the flanks along the line of
//!   action by e cos(θ_k + ψ) (the involute normals all lie on the line), which differs between
//!   adjacent teeth by at most 2 e sin(π/z); it is added to the largest |f_pb,k| as a bound,
//!   since where on the ring it peaks is not matched with the listed deviations. ISO 6336-1 takes
//!   the larger of the pinion's and the wheel's f_pb.
//! - Profile form deviation f_fα (ISO 1328-1): the measured deviation (`profile_deviation_csv`,
//!   the deviation from the design profile: the reliefs are design, not deviation) over its
//!   samples' range within the active profile, less its least-squares mean profile line; f_fα is
//!   the distance between the two lines parallel to it that enclose the trace (largest minus
//!   smallest residual). The larger of the two gears.
//! - Tip relief C_a: the design amount of the tip relief; for a pair relieved differently the
//!   larger of the two (one C_a enters B_k; a stated choice, the text of the standard was not
//!   checked here).

use crate::contact::MeshKinematics;
use crate::geometry::modification::FlankModification;
use crate::geometry::{GearPair, Member};
use crate::{Params, Result};

/// Samples of the measured deviation's evaluation range for the least-squares line.
const FORM_SAMPLES: usize = 1001;

/// The larger of the two gears' base pitch deviations f_pb [m] (module docs), or None when
/// neither gear lists pitch deviations, flank offsets or an eccentricity.
pub fn base_pitch_deviation(params: &Params) -> Option<f64> {
    let cos_alpha = params.geometry.pressure_angle.cos();
    let gears = [
        (&params.pinion.modification, params.pinion.teeth, 1.0),
        (&params.gear.modification, params.gear.teeth, -1.0),
    ];
    if gears.iter().all(|(m, _, _)| !places_teeth(m)) {
        return None;
    }
    Some(
        gears
            .iter()
            .map(|&(m, z, sign)| gear_base_pitch_deviation(m, z, sign * cos_alpha))
            .fold(0.0, f64::max),
    )
}

/// Whether the modification moves any tooth from its ideal place.
fn places_teeth(m: &FlankModification) -> bool {
    m.pitch_deviations.as_slice().iter().any(|v| *v != 0.0)
        || m.flank_offsets.as_slice().iter().any(|v| *v != 0.0)
        || m.eccentricity != 0.0
}

/// Largest |f_pb,k| of one gear with `z` teeth plus its eccentricity's bound; `projection` is
/// ± cos α (the sign of a tooth ahead on the line of action: + pinion, − gear).
fn gear_base_pitch_deviation(m: &FlankModification, z: u32, projection: f64) -> f64 {
    let f = m.pitch_deviations.as_slice();
    let o = m.flank_offsets.as_slice();
    let n = f.len().max(o.len());
    let mean = if f.is_empty() {
        0.0
    } else {
        f.iter().sum::<f64>() / f.len() as f64
    };
    let offset = |k: usize| o.get(k).copied().unwrap_or(0.0);
    let largest = (0..n)
        .map(|k| {
            let pitch = f.get(k).map_or(0.0, |v| projection * (v - mean));
            let previous = (k + n - 1) % n;
            (pitch - (offset(k) - offset(previous))).abs()
        })
        .fold(0.0, f64::max);
    let eccentric = 2.0 * m.eccentricity.abs() * (std::f64::consts::PI / f64::from(z.max(1))).sin();
    largest + eccentric
}

/// The larger of the two gears' profile form deviations f_fα [m] of their measured profiles
/// (module docs), or None when neither gear has one.
pub fn profile_form_deviation(params: &Params) -> Result<Option<f64>> {
    let measured = |m: &FlankModification| !m.measured_profile.is_empty();
    if !measured(&params.pinion.modification) && !measured(&params.gear.modification) {
        return Ok(None);
    }
    let mut ideal = *params;
    ideal.pinion.modification = FlankModification::default();
    ideal.gear.modification = FlankModification::default();
    let kin = MeshKinematics::new(&GearPair::new(&ideal))?;
    let mut largest = 0.0_f64;
    for (member, m) in [
        (Member::Pinion, &params.pinion.modification),
        (Member::Gear, &params.gear.modification),
    ] {
        if !measured(m) {
            continue;
        }
        let profile = match member {
            Member::Pinion => kin.pinion_profile(),
            Member::Gear => kin.gear_profile(),
        };
        let active = (
            kin.active_start_roll_length(member),
            profile.involute_roll_range().1,
        );
        largest = largest.max(form_deviation(m, active));
    }
    Ok(Some(largest))
}

/// f_fα of one gear's measured profile over its samples' range within `active` (ρ_s, ρ_e) [m].
fn form_deviation(m: &FlankModification, active: (f64, f64)) -> f64 {
    let profile = &m.measured_profile;
    let (x, _) = profile.samples();
    let lo = x[0].max(active.0);
    let hi = x[x.len() - 1].min(active.1);
    if hi <= lo {
        // No sample on the active profile: the deviation is held constant there.
        return 0.0;
    }
    let points: Vec<(f64, f64)> = (0..FORM_SAMPLES)
        .map(|i| {
            let rho = lo + (hi - lo) * i as f64 / (FORM_SAMPLES - 1) as f64;
            (rho, profile.deviation_at(rho))
        })
        .collect();
    let (slope, intercept) = least_squares_line(&points);
    let residual = |&(x, y): &(f64, f64)| y - (intercept + slope * x);
    let hi = points
        .iter()
        .map(residual)
        .fold(f64::NEG_INFINITY, f64::max);
    let lo = points.iter().map(residual).fold(f64::INFINITY, f64::min);
    hi - lo
}

/// The least-squares line y = intercept + slope x through `points` (at least two distinct x).
fn least_squares_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// The design tip relief C_a [m]: the larger of the two gears' (module docs), or None when
/// neither gear has one.
pub fn tip_relief(params: &Params) -> Option<f64> {
    let amount = |m: &FlankModification| {
        let r = &m.tip_relief;
        if r.is_none() {
            0.0
        } else {
            r.amount
        }
    };
    let c_a = amount(&params.pinion.modification).max(amount(&params.gear.modification));
    (c_a > 0.0).then_some(c_a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::modification::ToothValues;

    #[test]
    fn the_least_squares_line_of_a_line_is_the_line() {
        let pts: Vec<(f64, f64)> = (0..5)
            .map(|i| (f64::from(i), 2.0 + 0.5 * f64::from(i)))
            .collect();
        let (s, c) = least_squares_line(&pts);
        assert!(
            (s - 0.5).abs() < 1e-15 && (c - 2.0).abs() < 1e-15,
            "{s} {c}"
        );
    }

    #[test]
    fn one_tooth_ahead_gives_a_base_pitch_deviation_on_each_side_of_it() {
        // f_pt = +10 µm on tooth 3 of 20: the mean is 0.5 µm; tooth 3 is 9.5 µm cos α ahead of
        // tooth 2, and tooth 4 is 0.5 µm cos α behind tooth 3 ... the largest step is at tooth 3.
        let mut m = FlankModification::default();
        let mut f = [0.0; 20];
        f[3] = 10e-6;
        m.pitch_deviations = ToothValues::new(&f).unwrap();
        let c = 20f64.to_radians().cos();
        let got = gear_base_pitch_deviation(&m, 20, c);
        assert!((got - 9.5e-6 * c).abs() < 1e-18, "{got:e}");
        // A flank offset of 4 µm on tooth 7 alone: the steps into and out of it are 4 µm.
        let mut m = FlankModification::default();
        let mut o = [0.0; 20];
        o[7] = 4e-6;
        m.flank_offsets = ToothValues::new(&o).unwrap();
        assert!((gear_base_pitch_deviation(&m, 20, c) - 4e-6).abs() < 1e-18);
    }
}
