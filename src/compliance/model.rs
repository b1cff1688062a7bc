//! [`FeMesh`]: the finite-element [`MeshForceModel`] — contact kinematics (eqs 1–17) followed
//! by the coupled force solve of eqs 30–31 with both gears' flexibility tables.
//!
//! Tooth offsets: contact i lies on pinion tooth t_i and gear tooth t_i' (physical indices in
//! [0, z), tooth k ahead of tooth k−1 in each gear's direction of rotation). The pinion's
//! working flank faces its direction of rotation, so its table offset is Δ_p = t_j → t_i wrapped
//! to (−z/2, z/2]; the gear's working flank faces backwards, so Δ_g = −(t_i' − t_j') wrapped
//! (see [`super::flexibility_table`] for the tables' frame). Then α_p,i,j = α_p(Δ_p, s_p,j, s_p,i), and for
//! i = j the table's diagonal α_p(0, s, s).

use super::cache;
pub use super::cache::TableOrigin;
use super::flexibility_table::{FlexibilityTable, Stencil};
use super::hertz::{effective_radius, HertzMaterial};
use super::settings::ComplianceSettings;
use super::solve::{solve_contact_forces_predicted, ContactLawPoint, NearContactLaw, MAX_CONTACTS};
use super::{LoadedContact, MeshForceModel};
use crate::contact::{find_contacts, BearingDeflection, Contact, MeshKinematics};
use crate::geometry::{GearPair, Member};
use crate::params::Params;
use crate::{Error, Result};
use std::cell::RefCell;

/// The working-array size of the common force solve ([`FeMesh::solve_forces_near`]).
const FEW_CONTACTS: usize = 4;

/// Wraps a tooth-index difference into (−z/2, z/2].
#[inline]
fn wrap(d: i32, z: i32) -> i32 {
    // Two physical indices in [0, z) differ by less than z: no division.
    let r = if (0..z).contains(&d) {
        d
    } else if (-z..0).contains(&d) {
        d + z
    } else {
        d.rem_euclid(z)
    };
    if 2 * r > z {
        r - z
    } else {
        r
    }
}

/// The table stencils of one contact: at its flank position on the pinion and on the gear.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactStencils {
    pub pinion: Stencil,
    pub gear: Stencil,
}

/// The finite-element mesh-force model of a gear pair.
#[derive(Debug, Clone)]
pub struct FeMesh {
    kin: MeshKinematics,
    pinion: FlexibilityTable,
    gear: FlexibilityTable,
    hertz: HertzMaterial,
    face_width: f64,
    settings: ComplianceSettings,
    /// Where each table came from.
    pub origin: [TableOrigin; 2],
}

thread_local! {
    static SCRATCH: RefCell<Vec<Contact>> = RefCell::new(Vec::with_capacity(2 * MAX_CONTACTS));
}

/// Refuses, before any meshing, gears whose two FE meshes would exceed the memory budget
/// ([`super::flexibility_table::MAX_FE_ELEMENTS`]).
fn check_mesh_size(
    kin: &MeshKinematics,
    params: &Params,
    settings: &ComplianceSettings,
) -> Result<()> {
    use super::flexibility_table::{estimated_elements, FE_MEMORY_BUDGET_BYTES, MAX_FE_ELEMENTS};
    let pinion = estimated_elements(kin.pinion_profile(), params.pinion.shaft_radius, settings)?;
    let gear = estimated_elements(kin.gear_profile(), params.gear.shaft_radius, settings)?;
    if pinion + gear <= MAX_FE_ELEMENTS {
        return Ok(());
    }
    let pair = kin.pair();
    Err(crate::error::FeError::MeshTooLarge {
        estimated_elements: pinion + gear,
        limit: MAX_FE_ELEMENTS,
        budget_gb: FE_MEMORY_BUDGET_BYTES / 1e9,
        what: format!(
            "pinion z = {} about {pinion}, gear z = {} about {gear}, module {} mm",
            pair.pinion.teeth,
            pair.gear.teeth,
            params.geometry.module * 1e3
        ),
    }
    .into())
}

impl FeMesh {
    /// Builds (or loads from the cache) both gears' tables for `params`.
    pub fn new(params: &Params, settings: &ComplianceSettings) -> Result<Self> {
        settings.validate()?;
        let pair = GearPair::new(params);
        let kin = MeshKinematics::new(&pair)?;
        check_mesh_size(&kin, params, settings)?;
        // The two gears' models are independent: build them side by side.
        let (p, g) = rayon::join(
            || cache::table_for(&kin, Member::Pinion, params, settings),
            || cache::table_for(&kin, Member::Gear, params, settings),
        );
        let ((pinion, op), (gear, og)) = (p?, g?);
        Ok(Self::from_tables(
            kin,
            pinion,
            gear,
            params,
            settings,
            [op, og],
        ))
    }

    /// Assembles the model from given tables.
    pub fn from_tables(
        kin: MeshKinematics,
        pinion: FlexibilityTable,
        gear: FlexibilityTable,
        params: &Params,
        settings: &ComplianceSettings,
        origin: [TableOrigin; 2],
    ) -> Self {
        Self {
            face_width: kin.pair().face_width,
            kin,
            pinion,
            gear,
            hertz: HertzMaterial::new(&params.material),
            settings: settings.clone(),
            origin,
        }
    }

    pub fn kinematics(&self) -> &MeshKinematics {
        &self.kin
    }

    pub fn table(&self, member: Member) -> &FlexibilityTable {
        match member {
            Member::Pinion => &self.pinion,
            Member::Gear => &self.gear,
        }
    }

    pub fn settings(&self) -> &ComplianceSettings {
        &self.settings
    }

    /// The coupled flexibility α_p,i,j + α_g,i,j [m/N] of contacts i and j (eq 30).
    #[inline]
    pub fn flexibility(&self, ci: &Contact, cj: &Contact) -> f64 {
        self.flexibility_at(ci, cj, &self.stencils(ci), &self.stencils(cj))
    }

    /// The interpolation stencils of a contact's flank positions on the pinion's and the gear's
    /// table ([`FlexibilityTable::stencil`]).
    #[inline]
    pub fn stencils(&self, c: &Contact) -> ContactStencils {
        ContactStencils {
            pinion: self.pinion.stencil(c.flank_pinion),
            gear: self.gear.stencil(c.flank_gear),
        }
    }

    /// [`Self::flexibility`] with the contacts' stencils given ([`Self::stencils`]) [m/N].
    #[inline]
    pub fn flexibility_at(
        &self,
        ci: &Contact,
        cj: &Contact,
        si: &ContactStencils,
        sj: &ContactStencils,
    ) -> f64 {
        let zp = self.kin.pair().pinion.teeth as i32;
        let zg = self.kin.pair().gear.teeth as i32;
        let dp = wrap(ci.pinion_tooth - cj.pinion_tooth, zp);
        let dg = -wrap(ci.gear_tooth - cj.gear_tooth, zg);
        let ap = if dp == 0 {
            self.pinion.self_flexibility_at(&si.pinion)
        } else {
            self.pinion.flexibility_at(dp, &sj.pinion, &si.pinion)
        };
        let ag = if dg == 0 {
            self.gear.self_flexibility_at(&si.gear)
        } else {
            self.gear.flexibility_at(dg, &sj.gear, &si.gear)
        };
        ap + ag
    }

    /// The near-contact law of a contact (Hertz term of both gears).
    #[inline]
    pub fn near_contact_law(&self, c: &Contact) -> NearContactLaw {
        NearContactLaw {
            radius: effective_radius(c.curvature_radius_pinion, c.curvature_radius_gear),
            depth_pinion: self.pinion.depth,
            depth_gear: self.gear.depth,
            face_width: self.face_width,
            material: self.hertz,
        }
    }

    /// Forces of given contacts (eqs 30–31), appended to `out` in the same order.
    pub fn solve_forces(&self, contacts: &[Contact], out: &mut Vec<LoadedContact>) -> Result<()> {
        self.solve_forces_near(contacts, &[], out)
    }

    /// [`Self::solve_forces`] with the force solve started from the forces and law points that
    /// `previous` gives for the same tooth pairs (a nearby earlier solve; [`solve_contact_forces_predicted`]).
    pub fn solve_forces_near(
        &self,
        contacts: &[Contact],
        previous: &[LoadedContact],
        out: &mut Vec<LoadedContact>,
    ) -> Result<()> {
        let k = contacts.len();
        if k > MAX_CONTACTS {
            return Err(Error::out_of_range(
                "simultaneous contacts",
                k,
                format!("≤ {MAX_CONTACTS}"),
            ));
        }
        // Working arrays of the size needed: one or two contacts are the rule (clearing arrays
        // of MAX_CONTACTS on every solve cost 5 % of a run).
        if k <= FEW_CONTACTS {
            self.solve_few::<FEW_CONTACTS>(contacts, previous, out)
        } else {
            self.solve_few::<MAX_CONTACTS>(contacts, previous, out)
        }
    }

    /// [`Self::solve_forces_near`] on at most `N` contacts ([`solve_contact_forces_predicted`]).
    fn solve_few<const N: usize>(
        &self,
        contacts: &[Contact],
        previous: &[LoadedContact],
        out: &mut Vec<LoadedContact>,
    ) -> Result<()> {
        let k = contacts.len();
        let mut flex = [[0.0; N]; N];
        let mut overlap = [0.0; N];
        let mut laws = [NearContactLaw {
            radius: 1.0,
            depth_pinion: 1.0,
            depth_gear: 1.0,
            face_width: 1.0,
            material: self.hertz,
        }; N];
        let mut stencils = [ContactStencils::default(); N];
        for (i, ci) in contacts.iter().enumerate() {
            let finite = [
                ci.overlap,
                ci.flank_pinion,
                ci.flank_gear,
                ci.curvature_radius_pinion,
                ci.curvature_radius_gear,
            ];
            if finite.iter().any(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    quantity: format!(
                        "contact of pinion tooth {} / gear tooth {} (overlap, flank or curvature)",
                        ci.pinion_tooth, ci.gear_tooth
                    ),
                    time_s: f64::NAN,
                    pinion_angle_deg: f64::NAN,
                });
            }
            overlap[i] = ci.overlap;
            laws[i] = self.near_contact_law(ci);
            stencils[i] = self.stencils(ci);
        }
        // Each contact's stencils once, then the k² table entries from them.
        for (i, ci) in contacts.iter().enumerate() {
            for (j, cj) in contacts.iter().enumerate() {
                flex[i][j] = self.flexibility_at(ci, cj, &stencils[i], &stencils[j]);
            }
        }
        let mut start = [ContactLawPoint::default(); N];
        for (s, c) in start.iter_mut().zip(contacts) {
            let same_pair = |p: &&LoadedContact| {
                p.contact.pinion_tooth == c.pinion_tooth && p.contact.gear_tooth == c.gear_tooth
            };
            if let Some(p) = previous.iter().find(same_pair) {
                *s = ContactLawPoint {
                    force: p.force,
                    compression: p.compression,
                    slope: p.compression_slope,
                };
            }
        }
        let mut solved = [ContactLawPoint::default(); N];
        solve_contact_forces_predicted(
            &overlap[..k],
            &flex,
            &laws[..k],
            &self.settings.force_solve,
            &start[..k],
            &mut solved[..k],
        )?;
        out.extend(
            contacts
                .iter()
                .zip(solved.iter())
                .map(|(c, s)| LoadedContact {
                    contact: *c,
                    force: s.force,
                    compression: s.compression,
                    compression_slope: s.slope,
                }),
        );
        Ok(())
    }
}

impl MeshForceModel for FeMesh {
    fn loaded_contacts(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        out: &mut Vec<LoadedContact>,
    ) -> Result<()> {
        self.loaded_contacts_near(gamma_pinion, gamma_gear, deflection, &[], out)
    }

    fn loaded_contacts_near(
        &self,
        gamma_pinion: f64,
        gamma_gear: f64,
        deflection: &BearingDeflection,
        previous: &[LoadedContact],
        out: &mut Vec<LoadedContact>,
    ) -> Result<()> {
        out.clear();
        SCRATCH
            .with(|cell| {
                let mut contacts = cell.borrow_mut();
                find_contacts(
                    &self.kin,
                    gamma_pinion,
                    gamma_gear,
                    deflection,
                    self.settings.contact_margin,
                    &mut contacts,
                );
                self.solve_forces_near(&contacts, previous, out)
            })
            .map_err(|e| match e {
                Error::NonFinite { quantity, .. } => Error::NonFinite {
                    quantity,
                    time_s: f64::NAN,
                    pinion_angle_deg: gamma_pinion.to_degrees(),
                },
                other => other,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_solve_on_few_contacts_is_the_solve_on_max_contacts_bit_for_bit() {
        // solve_forces_near sizes its working arrays to the contacts it has: the same solve
        // with arrays of MAX_CONTACTS must give the same forces and law points, bit for bit,
        // over a mesh cycle of loaded positions (one and two loaded pairs, and pairs within the
        // margin or shielded that carry nothing).
        let params = Params::default();
        let fe = FeMesh::new(&params, &ComplianceSettings::default()).unwrap();
        let kin = fe.kinematics();
        let pitch = std::f64::consts::TAU / f64::from(params.pinion.teeth);
        let (mut few, mut max) = (Vec::new(), Vec::new());
        let mut contacts = Vec::new();
        let mut sizes = [0usize; 3];
        for i in 0..200 {
            let gamma_p = pitch * f64::from(i) / 200.0;
            // The gear lagging by 40 µm along the base circle: every pair in contact loaded.
            let gamma_g = kin.rigid_gear_angle(gamma_p) - 40e-6 / kin.pair().gear.base_radius;
            find_contacts(
                kin,
                gamma_p,
                gamma_g,
                &BearingDeflection::default(),
                fe.settings.contact_margin,
                &mut contacts,
            );
            let previous = few.clone();
            few.clear();
            max.clear();
            fe.solve_few::<FEW_CONTACTS>(&contacts, &previous, &mut few)
                .unwrap();
            fe.solve_few::<MAX_CONTACTS>(&contacts, &previous, &mut max)
                .unwrap();
            sizes[few.iter().filter(|c| c.force > 0.0).count().min(2)] += 1;
            for (a, b) in few.iter().zip(&max) {
                assert_eq!(a.force.to_bits(), b.force.to_bits(), "Γ_p = {gamma_p}");
                assert_eq!(a.compression.to_bits(), b.compression.to_bits());
                assert_eq!(a.compression_slope.to_bits(), b.compression_slope.to_bits());
            }
            assert_eq!(few.len(), max.len());
        }
        assert!(
            sizes[1] > 0 && sizes[2] > 0,
            "contacts per position {sizes:?}"
        );
    }
}
