//! Approximate natural frequencies and critical pinion speeds (paper §4, eqs 33–43).
//!
//! # Model
//! The external inertias J_1, J_2 are taken to turn at constant speed (M_p = M_drive,
//! M_g = M_brake), the mesh is a constant spring c acting along the fixed normal direction given by
//! the pressure angle α_0, friction and all damping are dropped (eqs 33–38). With the mesh
//! deformation u = Γ_p g_p − Γ_g g_g + δ_p,n + δ_g,n and the bearing deflections split into the
//! normal and frictional directions (eqs 39–40, in the bearing frames of `src/contact/frames.rs`: pinion
//! x_b = +y_world, y_b = −x_world; gear x_b = −y_world, y_b = +x_world), the system separates into
//!
//! - eq 41, three coupled normal-direction modes in (u, δ_p,n, δ_g,n):
//!   ```text
//!   ü     + c (g_p²/J_p + g_g²/J_g + 1/m_p + 1/m_g) u + (c_p/m_p) δ_p,n + (c_g/m_g) δ_g,n = …
//!   δ̈_p,n + (c/m_p) u + (c_p/m_p) δ_p,n                                               = 0
//!   δ̈_g,n + (c/m_g) u                   + (c_g/m_g) δ_g,n                             = 0
//!   ```
//!   (the text of the paper lost the diagonal entries c_p/m_p and c_g/m_g of the matrix; they
//!   follow from eqs 35–39);
//! - eqs 42–43, the two uncoupled frictional-direction modes ω² = c_p/m_p and ω² = c_g/m_g.
//!
//! The eq 41 matrix is not symmetric. Here it is obtained instead from the symmetric generalised
//! problem K φ = ω² M φ in the physical coordinates q = (Γ_p, Γ_g, δ_p,n, δ_g,n) with
//! M = diag(J_p, J_g, m_p, m_g) and the strain energy V = ½ c u² + ½ c_p δ_p,n² + ½ c_g δ_g,n²,
//! u = g_p Γ_p − g_g Γ_g + δ_p,n + δ_g,n. It has the rigid rotation (ω = 0) plus the three
//! roots of eq 41; it is solved with nalgebra's symmetric eigen-decomposition of M^{-1/2} K M^{-1/2}.
//! (The tests check the result against the eigenvalues of the eq 41 matrix itself.)
//!
//! # Stiff bearings (ω_n,0)
//! With rigid bearings δ_p,n = δ_g,n = 0 and eq 41 reduces to its first row,
//! ü + c (g_p²/J_p + g_g²/J_g) u = …, the single torsional mode ω² = c (g_p²/J_p + g_g²/J_g).
//!
//! # Critical pinion speeds
//! The mesh excites at the tooth-mesh frequency z_p Ω_p (Ω_p the pinion's angular speed), so a
//! natural frequency ω is reached when Ω_p = ω / z_p — the paper's "division by z_p". The paper's
//! ω_n,1 … ω_g,f are these critical pinion angular speeds [rad/s]; in rpm n = 60 ω/(2π z_p).
//! Parametric excitation (the mesh stiffness varies over the mesh cycle) and the harmonics of the
//! friction force also excite them at the integer fractions Ω_p = ω / (k z_p), k = 2, 3, …

use crate::geometry::basic::GearPair;
use crate::{Error, Params, Result};
use nalgebra::{Matrix3, Matrix4, SymmetricEigen};

/// Natural frequencies of the simplified model of eqs 33–43, as critical pinion angular speeds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Modes {
    /// The constant mesh stiffness c used [N/m].
    pub mesh_stiffness: f64,
    /// Number of pinion teeth z_p that divides the natural frequencies.
    pub pinion_teeth: u32,
    /// ω_n,1 < ω_n,2 < ω_n,3: critical pinion speeds of the normal-direction modes of eq 41 [rad/s].
    pub normal: [f64; 3],
    /// ω_p,f = √(c_p/m_p)/z_p, eq 42 [rad/s].
    pub pinion_frictional: f64,
    /// ω_g,f = √(c_g/m_g)/z_p, eq 43 [rad/s].
    pub gear_frictional: f64,
    /// ω_n,0 = √(c (g_p²/J_p + g_g²/J_g))/z_p, the single mode with stiff bearings [rad/s].
    pub stiff_bearing: f64,
}

/// One critical speed, with its name for display.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CriticalSpeed {
    /// Paper symbol, e.g. `"ω_n,1"`.
    pub name: &'static str,
    /// Critical pinion angular speed [rad/s].
    pub rad_s: f64,
}

impl CriticalSpeed {
    /// Critical pinion speed [rpm]: n = 60 ω / (2π).
    pub fn rpm(&self) -> f64 {
        rad_s_to_rpm(self.rad_s)
    }

    /// Pinion speed [rpm] at the integer fraction 1/k of the critical speed (k ≥ 1).
    pub fn fraction_rpm(&self, k: u32) -> f64 {
        self.rpm() / f64::from(k.max(1))
    }
}

/// Pinion angular speed [rad/s] → rpm.
pub fn rad_s_to_rpm(omega: f64) -> f64 {
    omega * 30.0 / std::f64::consts::PI
}

/// rpm → pinion angular speed [rad/s].
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

impl Modes {
    /// All six critical speeds in the paper's order: ω_n,1, ω_n,2, ω_n,3, ω_p,f, ω_g,f, ω_n,0.
    pub fn critical_speeds(&self) -> [CriticalSpeed; 6] {
        [
            CriticalSpeed {
                name: "ω_n,1",
                rad_s: self.normal[0],
            },
            CriticalSpeed {
                name: "ω_n,2",
                rad_s: self.normal[1],
            },
            CriticalSpeed {
                name: "ω_n,3",
                rad_s: self.normal[2],
            },
            CriticalSpeed {
                name: "ω_p,f",
                rad_s: self.pinion_frictional,
            },
            CriticalSpeed {
                name: "ω_g,f",
                rad_s: self.gear_frictional,
            },
            CriticalSpeed {
                name: "ω_n,0 (stiff bearings)",
                rad_s: self.stiff_bearing,
            },
        ]
    }
}

fn positive(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(field, value, "finite and > 0"))
    }
}

/// The normal-direction stiffness and mass matrices of the model in q = (Γ_p, Γ_g, δ_p,n, δ_g,n)
/// (module docs): K = c b bᵀ + diag(0, 0, c_p, c_g) with b = (g_p, −g_g, 1, 1) from
/// u = bᵀ q, and M = diag(J_p, J_g, m_p, m_g).
pub fn normal_direction_matrices(params: &Params, mesh_stiffness: f64) -> (Matrix4<f64>, [f64; 4]) {
    let pair = GearPair::new(params);
    let b = nalgebra::Vector4::new(pair.pinion.base_radius, -pair.gear.base_radius, 1.0, 1.0);
    let mut k = b * b.transpose() * mesh_stiffness;
    k[(2, 2)] += params.pinion.bearing_stiffness;
    k[(3, 3)] += params.gear.bearing_stiffness;
    let m = [
        params.pinion.inertia,
        params.gear.inertia,
        params.pinion.mass,
        params.gear.mass,
    ];
    (k, m)
}

/// The (non-symmetric) matrix of eq 41 acting on (u, δ_p,n, δ_g,n), with the diagonal bearing
/// terms restored (module docs). Its eigenvalues are the squared natural frequencies ω².
pub fn eq41_matrix(params: &Params, mesh_stiffness: f64) -> Matrix3<f64> {
    let pair = GearPair::new(params);
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let (jp, jg) = (params.pinion.inertia, params.gear.inertia);
    let (mp, mg) = (params.pinion.mass, params.gear.mass);
    let (cp, cg) = (
        params.pinion.bearing_stiffness,
        params.gear.bearing_stiffness,
    );
    let c = mesh_stiffness;
    Matrix3::new(
        c * (g_p * g_p / jp + g_g * g_g / jg + 1.0 / mp + 1.0 / mg),
        cp / mp,
        cg / mg,
        c / mp,
        cp / mp,
        0.0,
        c / mg,
        0.0,
        cg / mg,
    )
}

/// Natural frequencies of eqs 41–43 and the stiff-bearing torsional mode for a constant mesh
/// stiffness `mesh_stiffness` [N/m], returned as critical pinion speeds (÷ z_p) in rad/s.
pub fn modes(params: &Params, mesh_stiffness: f64) -> Result<Modes> {
    let c = positive("mesh_stiffness", mesh_stiffness)?;
    let cp = positive("pinion.bearing_stiffness", params.pinion.bearing_stiffness)?;
    let cg = positive("gear.bearing_stiffness", params.gear.bearing_stiffness)?;
    let mp = positive("pinion.mass", params.pinion.mass)?;
    let mg = positive("gear.mass", params.gear.mass)?;
    let jp = positive("pinion.inertia", params.pinion.inertia)?;
    let jg = positive("gear.inertia", params.gear.inertia)?;
    if params.pinion.teeth == 0 {
        return Err(Error::out_of_range("pinion.teeth", 0, ">= 1"));
    }
    let zp = f64::from(params.pinion.teeth);
    let pair = GearPair::new(params);
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);

    // Mass-normalised stiffness A = M^{-1/2} K M^{-1/2}: symmetric, eigenvalues ω².
    let (k, m) = normal_direction_matrices(params, c);
    let mut a = k;
    for i in 0..4 {
        for j in 0..4 {
            a[(i, j)] /= (m[i] * m[j]).sqrt();
        }
    }
    let eigen = SymmetricEigen::new(a);
    let mut omega_sq: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
    omega_sq.sort_by(f64::total_cmp);
    // omega_sq[0] is the rigid rotation (0 up to round-off, relative to the largest).
    let scale = omega_sq[3].abs();
    if !(omega_sq[0].abs() <= 1e-9 * scale && omega_sq[1] > 0.0 && scale.is_finite()) {
        return Err(Error::NoConvergence {
            what: "modes: eigen-decomposition of the normal-direction model (expected one rigid \
                   mode and three positive ω²)",
            iterations: 0,
            residual: omega_sq[0] / scale,
        });
    }
    let normal = [
        omega_sq[1].sqrt() / zp,
        omega_sq[2].sqrt() / zp,
        omega_sq[3].sqrt() / zp,
    ];
    Ok(Modes {
        mesh_stiffness: c,
        pinion_teeth: params.pinion.teeth,
        normal,
        pinion_frictional: (cp / mp).sqrt() / zp,
        gear_frictional: (cg / mg).sqrt() / zp,
        stiff_bearing: (c * (g_p * g_p / jp + g_g * g_g / jg)).sqrt() / zp,
    })
}
