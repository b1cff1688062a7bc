//! Static mesh stiffness over a mesh cycle (rigid bearings, no friction), and the ISO 6336-1
//! cross-check.
//!
//! At each pinion angle Γ_p the gear is turned back from its rigid position by θ until the normal
//! forces balance the brake torque, Σ F_i h_g,n,i = M_brake. The transmission error along the
//! line of action is δ = θ g_g, the mesh stiffness c = Σ F_i / δ (the paper's "load over
//! overlap", about 3e8 N/m for its gear set).

use super::model::FeMesh;
use super::LoadedContact;
use crate::contact::BearingDeflection;
use crate::geometry::GearPair;
use crate::{Error, Result};

/// One static position.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticMeshPoint {
    /// Pinion angle Γ_p [rad].
    pub pinion_angle: f64,
    /// Transmission error along the line of action, θ g_g [m].
    pub transmission_error: f64,
    /// Σ F_i [N].
    pub total_force: f64,
    /// Σ F_i / δ [N/m].
    pub mesh_stiffness: f64,
    /// The loaded contacts (force 0 for the unloaded ones).
    pub contacts: Vec<LoadedContact>,
}

/// Solves the torque balance at `pinion_angle` for `brake_torque` [N m].
pub fn static_mesh_point(
    model: &FeMesh,
    pinion_angle: f64,
    brake_torque: f64,
) -> Result<StaticMeshPoint> {
    if !(brake_torque.is_finite() && brake_torque > 0.0) {
        return Err(Error::out_of_range(
            "brake torque",
            brake_torque,
            "finite and > 0 N m",
        ));
    }
    let kin = model.kinematics();
    let g_g = kin.pair().gear.base_radius;
    let rigid = kin.rigid_gear_angle(pinion_angle);
    let none = BearingDeflection::default();
    let mut out = Vec::with_capacity(8);
    let mut contacts = Vec::with_capacity(8);
    let mut moment = |theta: f64, out: &mut Vec<LoadedContact>| -> Result<f64> {
        crate::contact::find_contacts(
            kin,
            pinion_angle,
            rigid - theta,
            &none,
            model.settings().contact_margin,
            &mut contacts,
        );
        out.clear();
        model.solve_forces(&contacts, out)?;
        Ok(out
            .iter()
            .map(|c| c.force * c.contact.lever_arm_normal_gear)
            .sum())
    };
    // Bracket: θ_hi from a stiffness guess, doubled until the torque is exceeded.
    let mut lo = 0.0;
    let mut m_lo = moment(lo, &mut out)? - brake_torque;
    if m_lo >= 0.0 {
        return Err(flanks_carry_at_rest(
            pinion_angle,
            m_lo + brake_torque,
            brake_torque,
        ));
    }
    let mut hi = 2.0 * brake_torque / (3e8 * g_g * g_g);
    let mut m_hi = moment(hi, &mut out)? - brake_torque;
    let mut doublings = 0;
    while m_hi < 0.0 {
        lo = hi;
        m_lo = m_hi;
        hi *= 2.0;
        m_hi = moment(hi, &mut out)? - brake_torque;
        doublings += 1;
        if doublings > 60 {
            return Err(Error::NoConvergence {
                what: "the static torque balance of the mesh stiffness (the teeth never carried \
                       the brake torque, however far the gear was turned back)",
                iterations: doublings,
                residual: m_hi,
            });
        }
    }
    // Illinois regula falsi on M(θ) − M_brake (monotone in θ).
    let mut side = 0;
    for _ in 0..200 {
        let theta = (lo * m_hi - hi * m_lo) / (m_hi - m_lo);
        let m = moment(theta, &mut out)? - brake_torque;
        if m.abs() <= 1e-11 * brake_torque || (hi - lo) <= 1e-15 * hi {
            let total: f64 = out.iter().map(|c| c.force).sum();
            let te = theta * g_g;
            return Ok(StaticMeshPoint {
                pinion_angle,
                transmission_error: te,
                total_force: total,
                mesh_stiffness: total / te,
                contacts: out,
            });
        }
        if m < 0.0 {
            lo = theta;
            m_lo = m;
            if side == -1 {
                m_hi /= 2.0;
            }
            side = -1;
        } else {
            hi = theta;
            m_hi = m;
            if side == 1 {
                m_lo /= 2.0;
            }
            side = 1;
        }
    }
    Err(Error::NoConvergence {
        what: "static torque balance",
        iterations: 200,
        residual: m_hi.abs().min(m_lo.abs()),
    })
}

/// The error where the flanks carry the brake torque with the gear at its rigid place: the
/// deflection δ of Σ F/δ would be negative (material added beyond the involute).
fn flanks_carry_at_rest(pinion_angle: f64, moment: f64, brake_torque: f64) -> Error {
    Error::NonPhysical {
        quantity: "mesh stiffness",
        why: format!(
            "with the gear at its rigid place the flanks already carry {moment:.4e} N m, more \
             than the brake torque {brake_torque:.4e} N m, so the deflection δ of Σ F/δ would \
             be negative: the modifications add material beyond the involute (negative flank \
             offsets, pitch or profile deviations); take it away"
        ),
    }
    .at_position(pinion_angle)
}

/// `steps` equally spaced positions over one angular pitch of the pinion, starting at
/// Γ_p = −π/z_p (the pitch point Γ_p = 0 in the middle).
pub fn mesh_cycle(model: &FeMesh, brake_torque: f64, steps: usize) -> Result<Vec<StaticMeshPoint>> {
    let zp = f64::from(model.kinematics().pair().pinion.teeth);
    let pitch = 2.0 * std::f64::consts::PI / zp;
    (0..steps.max(1))
        .map(|i| {
            let g = -pitch / 2.0 + pitch * i as f64 / steps.max(1) as f64;
            static_mesh_point(model, g, brake_torque)
        })
        .collect()
}

/// min, mean, max of the mesh stiffness over the positions [N/m].
pub fn stiffness_summary(points: &[StaticMeshPoint]) -> (f64, f64, f64) {
    let k: Vec<f64> = points.iter().map(|p| p.mesh_stiffness).collect();
    let min = k.iter().copied().fold(f64::INFINITY, f64::min);
    let max = k.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = k.iter().sum::<f64>() / k.len().max(1) as f64;
    (min, mean, max)
}

/// ISO 6336-1 (method B) single-pair stiffness c′ and mesh stiffness c_γα [N/(mm µm)] for solid
/// spur gears: 1/q′ = c′_th with q′ = 0.04723 + 0.15551/z_1 + 0.25791/z_2 − 0.00635 x_1
/// − 0.11654 x_1/z_1 − 0.00193 x_2 − 0.24188 x_2/z_2 + 0.00529 x_1² + 0.00182 x_2²,
/// c′ = c′_th C_M C_R C_B (C_M = 0.8, C_R = 1, C_B = [1 + 0.5 (1.2 − h_fP/m)][1 − 0.02 (20° − α)]),
/// c_γα = c′ (0.75 ε_α + 0.25).
pub fn iso6336_stiffness(pair: &GearPair, dedendum_factor: f64) -> (f64, f64) {
    let (z1, z2) = (f64::from(pair.pinion.teeth), f64::from(pair.gear.teeth));
    let (x1, x2) = (pair.pinion.profile_shift, pair.gear.profile_shift);
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2
        - 0.00635 * x1
        - 0.11654 * x1 / z1
        - 0.00193 * x2
        - 0.24188 * x2 / z2
        + 0.00529 * x1 * x1
        + 0.00182 * x2 * x2;
    let alpha_deg = pair.pinion.pressure_angle.to_degrees();
    let c_b = (1.0 + 0.5 * (1.2 - dedendum_factor)) * (1.0 - 0.02 * (20.0 - alpha_deg));
    let c_prime = (1.0 / q) * 0.8 * 1.0 * c_b;
    let c_gamma_alpha = c_prime * (0.75 * pair.contact_ratio() + 0.25);
    (c_prime, c_gamma_alpha)
}
