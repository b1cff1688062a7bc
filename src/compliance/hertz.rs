//! The near-contact term u_c(F) (paper §3, after Ref. [6]): the compression between the surface
//! and the depth h of a plane-strain half-plane under a Hertz pressure of half-width b.
//!
//! On the symmetry axis of the pressure p(x) = p_0 √(1 − x²/b²), p_0 = 2F/(π b L), the stresses at
//! depth z are σ_z = −p_0 b/√(b² + z²) and σ_x = −p_0 [(b² + 2z²)/(b √(b² + z²)) − 2z/b]; the plane
//! strain ε_z = [(1 − ν²) σ_z − ν (1 + ν) σ_x]/E integrated from 0 to h gives
//!
//! u_c(F) = 2F(1−ν²)/(πEL) · [asinh(h/b) − ν/(1−ν) · (h/b) · (√(1+(h/b)²) − h/b)],
//! b = √(8F(1−ν²)R/(πEL)), 1/R = 1/ρ_p + 1/ρ_g.
//!
//! A plane-stress model uses the same formula with the equivalent plane-strain constants
//! Ē = E(1+2ν)/(1+ν)², ν̄ = ν/(1+ν).

use crate::params::{MaterialParams, PlaneModel};

/// Elastic constants as the plane-strain formula uses them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMaterial {
    /// E [Pa] (plane-strain equivalent).
    pub youngs_modulus: f64,
    /// ν (plane-strain equivalent).
    pub poisson_ratio: f64,
}

impl HertzMaterial {
    pub fn new(material: &MaterialParams) -> Self {
        let (e, nu) = (material.youngs_modulus, material.poisson_ratio);
        match material.plane_model {
            PlaneModel::PlaneStrain => Self {
                youngs_modulus: e,
                poisson_ratio: nu,
            },
            PlaneModel::PlaneStress => Self {
                youngs_modulus: e * (1.0 + 2.0 * nu) / (1.0 + nu).powi(2),
                poisson_ratio: nu / (1.0 + nu),
            },
        }
    }
}

/// Effective radius R of two contacting surfaces, 1/R = 1/ρ_p + 1/ρ_g [m].
pub fn effective_radius(rho_pinion: f64, rho_gear: f64) -> f64 {
    1.0 / (1.0 / rho_pinion + 1.0 / rho_gear)
}

/// Hertz half-width b = √(8F(1−ν²)R/(πEL)) [m] for the force F [N] on the face width L [m],
/// when both bodies share E, ν.
pub fn half_width(force: f64, radius: f64, material: &HertzMaterial, face_width: f64) -> f64 {
    let (e, nu) = (material.youngs_modulus, material.poisson_ratio);
    (8.0 * force * (1.0 - nu * nu) * radius / (std::f64::consts::PI * e * face_width)).sqrt()
}

/// The bracket f(t) = asinh t − ν/(1−ν) · t · (√(1+t²) − t), t = h/b, and its first two
/// derivatives.
#[inline]
fn bracket(t: f64, nu: f64) -> (f64, f64, f64) {
    let k = nu / (1.0 - nu);
    let r = (1.0 + t * t).sqrt();
    let inv_r = 1.0 / r;
    // √(1+t²) − t = 1/(√(1+t²) + t) avoids cancellation for large t.
    let g = 1.0 / (r + t);
    // asinh t = ln(t + √(1+t²)), exact for t ≥ 0 (no cancellation; t = h/b > 0 always here),
    // with the root already at hand: std's asinh recomputes it through hypot and log1p.
    let asinh = if t >= 0.0 { (t + r).ln() } else { t.asinh() };
    let f = asinh - k * t * g;
    // d/dt [t(√(1+t²) − t)] = √(1+t²) + t²/√(1+t²) − 2t = (√(1+t²) − t)² / √(1+t²)
    let df = (1.0 - k * g * g) * inv_r;
    // With g′ = −g/r: d/dt (g²/r) = −g² (2r + t)/r³, and d/dt (1/r) = −t/r³.
    let d2f = (-t + k * g * g * (2.0 * r + t)) * (inv_r * inv_r * inv_r);
    (f, df, d2f)
}

/// u_c(F) [m] of one body at depth h [m], and du_c/dF [m/N].
///
/// F ≤ 0 gives (0, +∞-free large slope): the term is extended oddly, u_c(−F) = −u_c(F), so that a
/// Newton iteration may pass through zero; callers never report a negative force.
pub fn compression(
    force: f64,
    depth: f64,
    radius: f64,
    material: &HertzMaterial,
    face_width: f64,
) -> (f64, f64) {
    let c = compression_with_curvature(force, depth, radius, material, face_width);
    (c.u, c.du)
}

/// u_c, du_c/dF and d²u_c/dF² of [`compression`] at one force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compression {
    /// u_c(F) [m].
    pub u: f64,
    /// du_c/dF [m/N].
    pub du: f64,
    /// d²u_c/dF² [m/N²]: with t = h/b ∝ F^(−1/2), u_c = c F f(t) gives
    /// u_c″ = −c t (f′ − t f″)/(4F). Odd extension: u_c″(−F) = −u_c″(F).
    pub d2u: f64,
}

/// [`compression`] with its second derivative (the force solve's estimate of the residual a
/// Newton step leaves, [`super::solve`]).
pub fn compression_with_curvature(
    force: f64,
    depth: f64,
    radius: f64,
    material: &HertzMaterial,
    face_width: f64,
) -> Compression {
    let f_abs = force.abs();
    let (e, nu) = (material.youngs_modulus, material.poisson_ratio);
    // The factors that do not depend on F first: of the chain F → b → t → the bracket, only
    // the square root and the division by b remain (b = √(4 c F R), `half_width`'s value).
    let c = 2.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e * face_width);
    // Below this force b ≫ … would exceed h by far; the bracket's slope at F → 0 grows like
    // ln(1/F); F = 1e-12 N keeps it finite.
    let f_eff = f_abs.max(1e-12);
    let b = (4.0 * c * f_eff * radius).sqrt();
    let t = depth / b;
    let (f, df, d2f) = bracket(t, nu);
    let u = c * f_abs * f;
    // dt/dF = −t/(2F) ⇒ du/dF = c [f − (t/2) f'(t)]
    let du = c * (f - 0.5 * t * df);
    // d/dF [f − (t/2) f′] = (dt/dF) (f′/2 − (t/2) f″).
    let d2u = -c * t * (df - t * d2f) / (4.0 * f_eff);
    Compression {
        u: u.copysign(force),
        du,
        d2u: if force < 0.0 { -d2u } else { d2u },
    }
}
