//! The loaded transmission-error map: the static transmission error
//! TE = g_p Γ_p − g_g Γ_g ([`super::static_mesh`]) over one mesh cycle, or over whole pinion
//! revolutions, for a family of brake torques — the map a gear engineer reads a relief from
//! (its peak-to-peak has a minimum near the design load of a well-chosen tip relief).

use super::static_mesh::{
    mesh_angle_range, static_mesh, static_revolutions, StaticSettings, StaticSolution,
};
use crate::compliance::MeshForceModel;
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;

/// One torque of the map.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TeMapRow {
    /// Brake torque M_brake [N m].
    pub torque_n_m: f64,
    /// Peak-to-peak and mean of the transmission error [m].
    pub te_pp_m: f64,
    pub te_mean_m: f64,
    /// Largest single tooth force [N].
    pub max_tooth_force_n: f64,
}

/// Peak-to-peak and mean TE of static rows. Over one tooth mesh (`revolutions` None) the mean is
/// taken over the first whole angular pitch only (TE repeats with the pitch; the mesh range is
/// longer); over revolutions, over all rows but the last (the last repeats the first).
pub fn te_statistics(
    rows: &[StaticSolution],
    pair: &GearPair,
    revolutions: Option<f64>,
) -> (f64, f64) {
    let te: Vec<f64> = rows.iter().map(|r| r.transmission_error).collect();
    let (lo, hi) = te
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let cycle: Vec<f64> = match revolutions {
        Some(_) => te[..te.len().saturating_sub(1).max(1)].to_vec(),
        None => {
            let (from, _) = mesh_angle_range(pair);
            let pitch = pair.pinion.angular_pitch();
            rows.iter()
                .filter(|r| r.pinion_angle < from + pitch)
                .map(|r| r.transmission_error)
                .collect()
        }
    };
    let mean = cycle.iter().sum::<f64>() / cycle.len().max(1) as f64;
    (hi - lo, mean)
}

/// The map at each brake torque of `torques` [N m] (each > 0): the static analysis of
/// `settings` over one mesh, or over `revolutions` pinion revolutions.
pub fn te_map(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &StaticSettings,
    torques: &[f64],
    revolutions: Option<f64>,
) -> Result<Vec<TeMapRow>> {
    let pair = GearPair::new(params);
    let mut out = Vec::with_capacity(torques.len());
    for &torque in torques {
        if !(torque.is_finite() && torque > 0.0) {
            return Err(Error::out_of_range("torque", torque, "finite and > 0"));
        }
        let mut p = *params;
        p.drive.brake_torque = torque;
        let rows = match revolutions {
            Some(k) => static_revolutions(model, &p, settings, k),
            None => static_mesh(model, &p, settings),
        }
        .map_err(|e| Error::AtTorque {
            torque_n_m: torque,
            source: Box::new(e),
        })?;
        let (te_pp_m, te_mean_m) = te_statistics(&rows, &pair, revolutions);
        let max_tooth_force_n = rows
            .iter()
            .flat_map(|r| r.contacts.iter().map(|c| c.loaded.force))
            .fold(0.0, f64::max);
        out.push(TeMapRow {
            torque_n_m: torque,
            te_pp_m,
            te_mean_m,
            max_tooth_force_n,
        });
    }
    Ok(out)
}

/// `steps` torques equally spaced from `from` to `to` [N m] (both included; one step: `from`).
pub fn torque_steps(from: f64, to: f64, steps: usize) -> Vec<f64> {
    match steps {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}
