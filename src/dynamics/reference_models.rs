//! Simple mesh force models that stand in for the finite-element one in tests and benchmarks.
//!
//! [`InvoluteLinearMesh`] evaluates the involute–involute contact of eqs 1–6 for each tooth pair
//! directly and loads it with a linear spring F = k·δ (δ > 0). Its lever arms are the base radii
//! (eq 13 for involute contact), and dδ/dt equals Δv_n of eq 20 exactly, so with
//! [`ContactLimits::Perpetual`] (one pair, flanks without ends) it is conservative with the
//! strain energy ½ k max(δ, 0)².

use crate::compliance::{LoadedContact, MeshForceModel};
use crate::contact::{BearingDeflection, Contact, ContactKind};
use crate::geometry::GearPair;
use crate::params::Params;
use std::f64::consts::TAU;

/// Which tooth pairs [`InvoluteLinearMesh`] considers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLimits {
    /// Tooth pair 0 only, on involutes without ends (for conservation tests).
    Perpetual,
    /// Every pair whose roll lengths lie on both involutes, ending at the sharp tip circles.
    SharpTips,
}

/// Linear spring on the involute–involute contact of eqs 1–6.
#[derive(Debug, Clone, Copy)]
pub struct InvoluteLinearMesh {
    pub pair: GearPair,
    /// Contact stiffness k [N/m] of each tooth pair.
    pub stiffness: f64,
    pub limits: ContactLimits,
    /// With [`ContactLimits::SharpTips`]: length [m] over which the pair stiffness ramps
    /// smoothly (C¹) from 0 at a tip to k, so that the force has no jump when a pair enters or
    /// leaves (the real model gets this from the tip rounding). 0 = abrupt. Not conservative.
    pub tip_ramp: f64,
}

impl InvoluteLinearMesh {
    pub fn new(params: &Params, stiffness: f64, limits: ContactLimits) -> Self {
        Self {
            pair: GearPair::new(params),
            stiffness,
            limits,
            tip_ramp: 0.0,
        }
    }

    /// Overlap δ of tooth pair 0 ignoring the tip limits (eq 6).
    pub fn overlap(&self, gamma_pinion: f64, gamma_gear: f64, d: &BearingDeflection) -> f64 {
        self.contact(0, gamma_pinion, gamma_gear, d).overlap
    }

    /// Mesh strain energy ½ Σ k δ_i² over the loaded pairs [J].
    pub fn strain_energy(&self, gamma_pinion: f64, gamma_gear: f64, d: &BearingDeflection) -> f64 {
        let mut out = Vec::new();
        // The model never fails.
        let _ = self.loaded_contacts(gamma_pinion, gamma_gear, d, &mut out);
        out.iter()
            .map(|c| 0.5 * c.force * c.force / self.stiffness)
            .sum()
    }

    fn contact(
        &self,
        k: i32,
        gamma_pinion: f64,
        gamma_gear: f64,
        d: &BearingDeflection,
    ) -> Contact {
        let (g_p, g_g) = (self.pair.pinion.base_radius, self.pair.gear.base_radius);
        let a0 = self.pair.center_distance;
        let alpha0 = self.pair.working_pressure_angle;
        let (zp, zg) = (
            f64::from(self.pair.pinion.teeth),
            f64::from(self.pair.gear.teeth),
        );
        let sx = d.pinion_x + d.gear_x;
        let sy = a0 + d.pinion_y + d.gear_y;
        let a = sx.hypot(sy); // eq 1
        let tau = (sx / a).asin(); // eq 2
        let alpha = ((g_p + g_g) / a).acos(); // eq 5
        let gpk = gamma_pinion + f64::from(k) * TAU / zp;
        let ggk = gamma_gear + f64::from(k) * TAU / zg;
        let hpf = g_p * (alpha0.tan() + gpk + alpha + tau - alpha0); // eq 3
        let hgf = g_g * (alpha0.tan() - ggk + alpha + tau - alpha0); // eq 4
        let overlap = hpf + hgf - (g_p + g_g) * alpha.tan(); // eq 6
        let theta = alpha + tau;
        let (s, c) = theta.sin_cos();
        let normal = [s, c];
        let cp = [-d.pinion_y, d.pinion_x];
        let cg = [a0 + d.gear_y, -d.gear_x];
        let tp = [cp[0] + g_p * c, cp[1] - g_p * s];
        let tg = [cg[0] - g_g * c, cg[1] + g_g * s];
        Contact {
            pinion_tooth: k,
            gear_tooth: k,
            kind: ContactKind::InvoluteInvolute,
            overlap,
            normal_angle: alpha,
            tau,
            center_distance: a,
            lever_arm_normal_pinion: g_p,
            lever_arm_normal_gear: g_g,
            lever_arm_friction_pinion: hpf,
            lever_arm_friction_gear: hgf,
            point_pinion: [tp[0] + hpf * s, tp[1] + hpf * c],
            point_gear: [tg[0] - hgf * s, tg[1] - hgf * c],
            normal,
            flank_pinion: hpf * hpf / (2.0 * g_p),
            flank_gear: hgf * hgf / (2.0 * g_g),
            curvature_radius_pinion: hpf,
            curvature_radius_gear: hgf,
        }
    }
}

impl MeshForceModel for InvoluteLinearMesh {
    fn loaded_contacts(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        out: &mut Vec<LoadedContact>,
    ) -> crate::Result<()> {
        out.clear();
        let force = |c: &Contact| (self.stiffness * c.overlap).max(0.0);
        match self.limits {
            ContactLimits::Perpetual => {
                let c = self.contact(0, gamma_pinion, gamma_gear, deflection);
                out.push(LoadedContact::new(c, force(&c)));
            }
            ContactLimits::SharpTips => {
                let p = &self.pair.pinion;
                let g = &self.pair.gear;
                let rho_p = (p.tip_radius.powi(2) - p.base_radius.powi(2)).sqrt();
                let rho_g = (g.tip_radius.powi(2) - g.base_radius.powi(2)).sqrt();
                let zp = f64::from(p.teeth);
                // The tooth nearest the pitch point, then its neighbours.
                let centre = (-gamma_pinion * zp / TAU).round();
                if !centre.is_finite() || centre.abs() > 1e12 {
                    return Err(crate::Error::out_of_range(
                        "pinion angle",
                        gamma_pinion,
                        "finite and below 1e11 revolutions",
                    ));
                }
                let centre = centre as i32;
                for k in centre - 2..=centre + 2 {
                    let c = self.contact(k, gamma_pinion, gamma_gear, deflection);
                    let on_flanks = c.lever_arm_friction_pinion > 0.0
                        && c.lever_arm_friction_pinion <= rho_p
                        && c.lever_arm_friction_gear > 0.0
                        && c.lever_arm_friction_gear <= rho_g;
                    if on_flanks {
                        let mut f = force(&c);
                        if self.tip_ramp > 0.0 {
                            let margin = (rho_p - c.lever_arm_friction_pinion)
                                .min(rho_g - c.lever_arm_friction_gear);
                            let w = (margin / self.tip_ramp).clamp(0.0, 1.0);
                            f *= w * w * (3.0 - 2.0 * w);
                        }
                        out.push(LoadedContact::new(c, f));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Linear spring F = k·δ (δ > 0) on every contact that [`crate::contact::find_contacts`] finds:
/// the real contact kinematics (tip-rounding contact outside the line of action, extended
/// contact at entry and exit) without the finite-element compliance. Conservative with the
/// strain energy ½ Σ k max(δ_i, 0)² when the kinematics' lever arms are the derivatives of the
/// overlaps (which the energy test checks).
#[derive(Debug, Clone)]
pub struct LinearMesh {
    pub kinematics: crate::contact::MeshKinematics,
    /// Contact stiffness k [N/m] of each tooth pair.
    pub stiffness: f64,
    /// Search margin of `find_contacts` [m] (contacts with overlap > −margin are listed).
    pub margin: f64,
}

impl LinearMesh {
    pub fn new(params: &Params, stiffness: f64) -> crate::Result<Self> {
        Ok(Self {
            kinematics: crate::contact::MeshKinematics::new(&GearPair::new(params))?,
            stiffness,
            margin: 1e-5,
        })
    }

    /// Mesh strain energy ½ Σ k max(δ_i, 0)² [J].
    pub fn strain_energy(&self, gamma_pinion: f64, gamma_gear: f64, d: &BearingDeflection) -> f64 {
        let mut out = Vec::new();
        crate::contact::find_contacts(
            &self.kinematics,
            gamma_pinion,
            gamma_gear,
            d,
            self.margin,
            &mut out,
        );
        out.iter()
            .map(|c| 0.5 * self.stiffness * c.overlap.max(0.0).powi(2))
            .sum()
    }
}

thread_local! {
    static CONTACTS: std::cell::RefCell<Vec<Contact>> = std::cell::RefCell::new(Vec::with_capacity(8));
}

impl MeshForceModel for LinearMesh {
    fn loaded_contacts(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        out: &mut Vec<LoadedContact>,
    ) -> crate::Result<()> {
        out.clear();
        CONTACTS.with(|cell| {
            let mut contacts = cell.borrow_mut();
            crate::contact::find_contacts(
                &self.kinematics,
                gamma_pinion,
                gamma_gear,
                deflection,
                self.margin,
                &mut contacts,
            );
            out.extend(
                contacts
                    .iter()
                    .map(|c| LoadedContact::new(*c, (self.stiffness * c.overlap).max(0.0))),
            );
        });
        Ok(())
    }
}
