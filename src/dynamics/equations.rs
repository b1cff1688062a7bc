//! The right-hand side of the equations of motion: shaft torques (eqs 18–19), relative
//! velocities at each contact (eqs 20–21) and the equations of motion (eqs 22–29).

use super::state::{idx, State, COORDINATES};
use crate::compliance::{LoadedContact, MeshForceModel};
use crate::contact::{Contact, MeshKinematics};
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;

/// How the input side is driven.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputDrive {
    /// The input inertia turns at the constant speed Ω [rad/s]: Γ_1 = Γ_1(0) + Ω t, Γ̈_1 = 0.
    /// The mean pinion speed then equals Ω exactly in steady state.
    ConstantSpeed { speed_rad_s: f64 },
    /// The input inertia J_1 is free under the constant torque M_drive [N m] (eq 22).
    Torque { drive_torque_n_m: f64 },
}

/// Options of the equations of motion (see the module docs of [`crate::dynamics`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DynamicsOptions {
    /// Hold the four bearing deflections at zero (paper Fig. 12, Ref. 6). Default false.
    pub stiff_bearings: bool,
    /// How the input is driven. Default: constant speed 0 (set it from the run's speed).
    pub input: InputDrive,
    /// Velocity scale v_ε [m/s] of the regularised friction sign clamp(Δv_f/v_ε, −1, 1);
    /// 0 gives the discontinuous sign. Default 0.01 m/s.
    pub friction_velocity_scale: f64,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        Self {
            stiff_bearings: false,
            input: InputDrive::ConstantSpeed { speed_rad_s: 0.0 },
            friction_velocity_scale: 0.01,
        }
    }
}

/// One contact with the forces of eqs 23–29 acting in it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactForce {
    pub contact: Contact,
    /// Elastic normal force F_i from the compliance model (eqs 30–31) [N].
    pub elastic_force: f64,
    /// Total normal force N_i = max(0, F_i + d Δv_n,i) for F_i > 0, else 0 [N].
    pub normal_force: f64,
    /// Signed friction force μ N_i sign(Δv_f,i) [N] (positive along the pinion's frictional
    /// direction (sin(α+τ), cos(α+τ)) of its bearing frame).
    pub friction_force: f64,
    /// Relative normal (approach) velocity Δv_n (eq 20) [m/s].
    pub normal_velocity: f64,
    /// Relative sliding velocity Δv_f (eq 21) [m/s].
    pub sliding_velocity: f64,
    /// A contact of the back flanks (the backlash closed; see [`GearTrain::evaluate`]). Its
    /// `contact` is in the real pair's frame ([`crate::contact::BackFlankMirror::to_world`]).
    #[serde(default)]
    pub back_flank: bool,
}

/// Everything the right-hand side computes at one state (reused buffer: no allocation once
/// the contact vector has grown to the largest number of contacts).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Forces {
    pub contacts: Vec<ContactForce>,
    /// Shaft torques M_p (eq 18) and M_g (eq 19) [N m].
    pub shaft_torque_pinion: f64,
    pub shaft_torque_gear: f64,
    /// Mesh torques Σ(N h_p,n − F_f h_p,f) resisting the pinion (eq 23) and
    /// Σ(N h_g,n − F_f h_g,f) driving the gear (eq 24) [N m].
    pub mesh_torque_pinion: f64,
    pub mesh_torque_gear: f64,
    /// Sum of the tooth forces on each gear in its bearing frame (the sums of eqs 26–29) [N].
    pub tooth_force_pinion: [f64; 2],
    pub tooth_force_gear: [f64; 2],
    /// Forces in the bearings, c δ + d δ̇ in each bearing frame [N] (with stiff bearings: the
    /// tooth force sum, which the rigid bearing carries). The force the bearing exerts on the
    /// gear is the negative of this.
    pub bearing_force_pinion: [f64; 2],
    pub bearing_force_gear: [f64; 2],
}

/// Moment and bearing-frame force on each gear from one contact carrying the normal force N and
/// the signed friction force F_f (the summands of eqs 23–29).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLoad {
    /// Σ term of eq 23: N h_p,n − F_f h_p,f (resists the pinion's rotation).
    pub torque_pinion: f64,
    /// Σ term of eq 24: N h_g,n − F_f h_g,f (drives the gear).
    pub torque_gear: f64,
    /// Σ term of eqs 26–27 (pinion) and 28–29 (gear), bearing frames:
    /// (−N cos(α+τ) + F_f sin(α+τ), N sin(α+τ) + F_f cos(α+τ)); the same on both gears.
    pub force: [f64; 2],
}

/// The summands of eqs 23–29 for one contact. (sin(α+τ), cos(α+τ)) is the contact's unit
/// normal [`Contact::normal`] (world frame), which every contact carries.
pub fn contact_load(contact: &Contact, normal: f64, friction: f64) -> ContactLoad {
    let [s, c] = contact.normal;
    contact_load_along(contact, normal, friction, s, c)
}

/// [`contact_load`] with (sin(α+τ), cos(α+τ)) of the contact already known.
#[inline]
fn contact_load_along(
    contact: &Contact,
    normal: f64,
    friction: f64,
    s: f64,
    c: f64,
) -> ContactLoad {
    ContactLoad {
        torque_pinion: normal * contact.lever_arm_normal_pinion
            - friction * contact.lever_arm_friction_pinion,
        torque_gear: normal * contact.lever_arm_normal_gear
            - friction * contact.lever_arm_friction_gear,
        force: [-normal * c + friction * s, normal * s + friction * c],
    }
}

/// Regularised sign clamp(v/v_ε, −1, 1); v_ε = 0 gives sign(v) with sign(0) = 0.
pub fn regularised_sign(v: f64, scale: f64) -> f64 {
    if scale > 0.0 {
        (v / scale).clamp(-1.0, 1.0)
    } else if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Forces {
    /// Eqs 18–19: the shaft torques at state `y`; the mesh torques and tooth force sums
    /// zeroed for [`Self::add_contact`].
    #[inline]
    fn set_shaft_torques(&mut self, p: &Params, y: &State) {
        let (gamma_1, gamma_p, gamma_g, gamma_2) = (
            y.q(idx::GAMMA_1),
            y.q(idx::GAMMA_P),
            y.q(idx::GAMMA_G),
            y.q(idx::GAMMA_2),
        );
        let (w1, wp, wg, w2) = (
            y.v(idx::GAMMA_1),
            y.v(idx::GAMMA_P),
            y.v(idx::GAMMA_G),
            y.v(idx::GAMMA_2),
        );
        // Eqs 18–19.
        self.shaft_torque_pinion =
            p.drive.input_stiffness * (gamma_1 - gamma_p) + p.drive.input_damping * (w1 - wp);
        self.shaft_torque_gear =
            p.drive.output_stiffness * (gamma_g - gamma_2) + p.drive.output_damping * (wg - w2);
        self.mesh_torque_pinion = 0.0;
        self.mesh_torque_gear = 0.0;
        self.tooth_force_pinion = [0.0; 2];
        self.tooth_force_gear = [0.0; 2];
    }

    /// One contact's force and its summands of eqs 23–29 added to the sums.
    #[inline]
    fn add_contact(&mut self, (force, load): (ContactForce, ContactLoad)) {
        self.mesh_torque_pinion += load.torque_pinion;
        self.mesh_torque_gear += load.torque_gear;
        self.tooth_force_pinion[0] += load.force[0];
        self.tooth_force_pinion[1] += load.force[1];
        self.tooth_force_gear[0] += load.force[0];
        self.tooth_force_gear[1] += load.force[1];
        self.contacts.push(force);
    }

    /// The bearing forces c δ + d δ̇ at the deflections `d` and their rates `dv`; with stiff
    /// bearings the tooth force sums.
    #[inline]
    fn set_bearing_forces(
        &mut self,
        p: &Params,
        stiff_bearings: bool,
        d: &crate::contact::BearingDeflection,
        dv: &crate::contact::BearingDeflection,
    ) {
        if stiff_bearings {
            // The rigid bearing carries the tooth forces (what c δ would be in equilibrium).
            self.bearing_force_pinion = self.tooth_force_pinion;
            self.bearing_force_gear = self.tooth_force_gear;
        } else {
            let (cp, dp) = (p.pinion.bearing_stiffness, p.pinion.bearing_damping);
            let (cg, dg) = (p.gear.bearing_stiffness, p.gear.bearing_damping);
            self.bearing_force_pinion = [
                cp * d.pinion_x + dp * dv.pinion_x,
                cp * d.pinion_y + dp * dv.pinion_y,
            ];
            self.bearing_force_gear = [
                cg * d.gear_x + dg * dv.gear_x,
                cg * d.gear_y + dg * dv.gear_y,
            ];
        }
    }
}

/// The gears' speeds and the sums of both bearings' deflection rates, as eqs 20–21 use them.
struct MeshVelocities {
    wp: f64,
    wg: f64,
    sum_vx: f64,
    sum_vy: f64,
}

impl MeshVelocities {
    /// The velocities at state `y`, whose bearing deflection rates are `dv`.
    #[inline]
    fn new(y: &State, dv: &crate::contact::BearingDeflection) -> Self {
        Self {
            wp: y.v(idx::GAMMA_P),
            wg: y.v(idx::GAMMA_G),
            sum_vx: dv.pinion_x + dv.gear_x,
            sum_vy: dv.pinion_y + dv.gear_y,
        }
    }

    /// The relative normal (eq 20) and sliding (eq 21) velocities at contact `c`, whose unit
    /// normal is (s, co) = (sin(α+τ), cos(α+τ)).
    #[inline]
    fn relative(&self, c: &Contact, s: f64, co: f64) -> (f64, f64) {
        let (wp, wg, sum_vx, sum_vy) = (self.wp, self.wg, self.sum_vx, self.sum_vy);
        // Eq 20.
        let dvn = wp * c.lever_arm_normal_pinion + sum_vx * co
            - sum_vy * s
            - wg * c.lever_arm_normal_gear;
        // Eq 21.
        let dvf = wg * c.lever_arm_friction_gear
            - wp * c.lever_arm_friction_pinion
            - sum_vx * s
            - sum_vy * co;
        (dvn, dvf)
    }
}

/// The contact law of one evaluation: friction coefficient μ, mesh damping d, the friction
/// sign's velocity scale and the pairs evaluated as before their entry
/// ([`GearTrain::continue_before_entry`]).
struct ContactLaw<'a> {
    mu: f64,
    damping: f64,
    friction_velocity_scale: f64,
    before_entry: &'a [(i32, i32, bool)],
}

impl ContactLaw<'_> {
    /// The normal force N = max(0, F + d Δv_n) (F alone for a pair before its entry, 0 for
    /// F ≤ 0), the friction force μ N sign(Δv_f) and their summands of eqs 23–29 in the loaded
    /// contact `lc`.
    #[inline]
    fn contact_force(
        &self,
        lc: &LoadedContact,
        back_flank: bool,
        v: &MeshVelocities,
    ) -> (ContactForce, ContactLoad) {
        let c = &lc.contact;
        // (sin(α+τ), cos(α+τ)): the unit normal the contact carries.
        let [s, co] = c.normal;
        let (dvn, dvf) = v.relative(c, s, co);
        let normal = if lc.force <= 0.0 {
            0.0
        } else if !self.before_entry.is_empty()
            && self
                .before_entry
                .contains(&(c.pinion_tooth, c.gear_tooth, back_flank))
        {
            lc.force
        } else {
            (lc.force + self.damping * dvn).max(0.0)
        };
        let friction = self.mu * normal * regularised_sign(dvf, self.friction_velocity_scale);
        let load = contact_load_along(c, normal, friction, s, co);
        let force = ContactForce {
            contact: *c,
            elastic_force: lc.force,
            normal_force: normal,
            friction_force: friction,
            normal_velocity: dvn,
            sliding_velocity: dvf,
            back_flank,
        };
        (force, load)
    }
}

/// An error unless the loaded contact's force and overlap are finite.
#[inline]
fn check_finite(lc: &LoadedContact, back_flank: bool, t: f64, gamma_p: f64) -> Result<()> {
    let c = &lc.contact;
    if !lc.force.is_finite() || !c.overlap.is_finite() {
        return Err(Error::NonFinite {
            quantity: format!(
                "tooth force of pinion tooth {} / gear tooth {}{}",
                c.pinion_tooth,
                c.gear_tooth,
                if back_flank { " (back flanks)" } else { "" }
            ),
            time_s: t,
            pinion_angle_deg: gamma_p.to_degrees(),
        });
    }
    Ok(())
}

/// The gear train of Fig. 3 driven through a mesh force model: evaluates eqs 18–29.
pub struct GearTrain<'a> {
    model: &'a dyn MeshForceModel,
    params: Params,
    options: DynamicsOptions,
    kinematics: MeshKinematics,
    loaded: Vec<LoadedContact>,
    /// The working-flank contacts of the evaluation before, where the mesh model may start its
    /// force solve ([`MeshForceModel::loaded_contacts_near`]).
    previous_loaded: Vec<LoadedContact>,
    back_loaded: Vec<LoadedContact>,
    /// Pairs (pinion tooth, gear tooth, back flank) evaluated as before their entry
    /// ([`Self::continue_before_entry`]).
    before_entry: Vec<(i32, i32, bool)>,
    forces: Forces,
}

impl<'a> GearTrain<'a> {
    /// Checks the parameters the equations divide by or multiply with.
    pub fn new(
        model: &'a dyn MeshForceModel,
        params: &Params,
        options: DynamicsOptions,
    ) -> Result<Self> {
        let positive = [
            ("drive.input_inertia_kg_m2", params.drive.input_inertia),
            ("drive.output_inertia_kg_m2", params.drive.output_inertia),
            ("pinion.inertia_kg_m2", params.pinion.inertia),
            ("gear.inertia_kg_m2", params.gear.inertia),
            ("pinion.mass_kg", params.pinion.mass),
            ("gear.mass_kg", params.gear.mass),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::out_of_range(field, value, "finite and > 0"));
            }
        }
        let non_negative = [
            (
                "drive.input_stiffness_n_m_per_rad",
                params.drive.input_stiffness,
            ),
            (
                "drive.output_stiffness_n_m_per_rad",
                params.drive.output_stiffness,
            ),
            (
                "drive.input_damping_n_m_s_per_rad",
                params.drive.input_damping,
            ),
            (
                "drive.output_damping_n_m_s_per_rad",
                params.drive.output_damping,
            ),
            (
                "pinion.bearing_stiffness_n_per_m",
                params.pinion.bearing_stiffness,
            ),
            (
                "gear.bearing_stiffness_n_per_m",
                params.gear.bearing_stiffness,
            ),
            (
                "pinion.bearing_damping_n_s_per_m",
                params.pinion.bearing_damping,
            ),
            (
                "gear.bearing_damping_n_s_per_m",
                params.gear.bearing_damping,
            ),
            ("mesh.damping_n_s_per_m", params.mesh.damping),
            (
                "mesh.friction_coefficient",
                params.mesh.friction_coefficient,
            ),
            ("friction_velocity_scale", options.friction_velocity_scale),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::out_of_range(field, value, "finite and ≥ 0"));
            }
        }
        if !params.drive.brake_torque.is_finite() {
            return Err(Error::out_of_range(
                "drive.brake_torque_n_m",
                params.drive.brake_torque,
                "finite",
            ));
        }
        Ok(Self {
            model,
            params: *params,
            options,
            kinematics: MeshKinematics::new(&GearPair::new(params))?,
            loaded: Vec::with_capacity(8),
            previous_loaded: Vec::with_capacity(8),
            back_loaded: Vec::with_capacity(8),
            before_entry: Vec::new(),
            forces: Forces {
                contacts: Vec::with_capacity(8),
                ..Forces::default()
            },
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }
    pub fn options(&self) -> &DynamicsOptions {
        &self.options
    }
    pub fn model(&self) -> &'a dyn MeshForceModel {
        self.model
    }
    /// The contact kinematics of the pair (used for the back flanks).
    pub fn kinematics(&self) -> &MeshKinematics {
        &self.kinematics
    }
    /// The forces of the last [`Self::evaluate`].
    pub fn forces(&self) -> &Forces {
        &self.forces
    }

    /// Evaluates the given pairs (pinion tooth, gear tooth, back flank) as they were before
    /// their entry, until called again (an empty list ends it): without the damping term, so
    /// that their normal force N = F rises from 0 continuously instead of jumping to d Δv_n.
    /// This is the smooth continuation of the regime before an entry, which a Runge–Kutta
    /// step that ends at the entry must see in all its stages ([`super::switching`]).
    pub fn continue_before_entry(&mut self, pairs: &[(i32, i32, bool)]) {
        self.before_entry.clear();
        self.before_entry.extend_from_slice(pairs);
    }

    /// Evaluates every force at state `y` (time `t` only for error messages) into
    /// [`Self::forces`].
    pub fn evaluate(&mut self, t: f64, y: &State) -> Result<()> {
        let (gamma_p, gamma_g) = (y.q(idx::GAMMA_P), y.q(idx::GAMMA_G));
        let d = y.deflection();
        let dv = y.deflection_rate();
        self.load_flanks(t, gamma_p, gamma_g, &d)?;
        let p = &self.params;
        let f = &mut self.forces;
        f.contacts.clear();
        f.set_shaft_torques(p, y);
        let velocities = MeshVelocities::new(y, &dv);
        let law = ContactLaw {
            mu: p.mesh.friction_coefficient,
            damping: p.mesh.damping,
            friction_velocity_scale: self.options.friction_velocity_scale,
            before_entry: &self.before_entry,
        };
        let working = self.loaded.iter().map(|lc| (lc, false));
        let back = self.back_loaded.iter().map(|lc| (lc, true));
        for (lc, back_flank) in working.chain(back) {
            check_finite(lc, back_flank, t, gamma_p)?;
            f.add_contact(law.contact_force(lc, back_flank, &velocities));
        }
        f.set_bearing_forces(p, self.options.stiff_bearings, &d, &dv);
        Ok(())
    }

    /// The loaded contacts at the pinion and gear angles `gamma_p`, `gamma_g` and the bearing
    /// deflections `d`: the working flanks' into `loaded`, the back flanks' into `back_loaded`.
    #[inline]
    fn load_flanks(
        &mut self,
        t: f64,
        gamma_p: f64,
        gamma_g: f64,
        d: &crate::contact::BearingDeflection,
    ) -> Result<()> {
        let when = |e: Error| match e {
            // The mesh model does not know the time: say when.
            Error::NonFinite { quantity, .. } => Error::NonFinite {
                quantity,
                time_s: t,
                pinion_angle_deg: gamma_p.to_degrees(),
            },
            other => other,
        };
        // The previous evaluation (a stage of the same or the last step) is close by: the force
        // solve starts from its forces.
        std::mem::swap(&mut self.loaded, &mut self.previous_loaded);
        self.model
            .loaded_contacts_near(gamma_p, gamma_g, d, &self.previous_loaded, &mut self.loaded)
            .map_err(when)?;
        // Back flanks: only while no working flank is loaded (with a positive backlash both
        // cannot touch at once). The mesh model sees them as the working flanks of the mirrored
        // pair; the contacts come back in the real frame, where eqs 20–29 hold unchanged.
        self.back_loaded.clear();
        if !self.loaded.iter().any(|lc| lc.force > 0.0) {
            let m = self.kinematics.back_flank_mirror(gamma_p, gamma_g, d);
            self.model
                .loaded_contacts(
                    m.gamma_pinion,
                    m.gamma_gear,
                    &m.deflection,
                    &mut self.back_loaded,
                )
                .map_err(when)?;
            self.back_loaded
                .retain(|lc| lc.force > 0.0 || !lc.force.is_finite());
            for lc in &mut self.back_loaded {
                lc.contact = m.to_world(&lc.contact);
            }
        }
        Ok(())
    }

    /// dy/dt at state `y`: velocities and the accelerations of eqs 22–29.
    pub fn derivative(&mut self, t: f64, y: &State, dy: &mut State) -> Result<()> {
        self.evaluate(t, y)?;
        let p = &self.params;
        let f = &self.forces;
        for i in 0..COORDINATES {
            dy.y[i] = y.v(i);
        }
        let acc_1 = match self.options.input {
            InputDrive::ConstantSpeed { .. } => 0.0,
            InputDrive::Torque { drive_torque_n_m } => {
                (drive_torque_n_m - f.shaft_torque_pinion) / p.drive.input_inertia
            }
        };
        dy.set_v(idx::GAMMA_1, acc_1);
        // Eq 23.
        dy.set_v(
            idx::GAMMA_P,
            (f.shaft_torque_pinion - f.mesh_torque_pinion) / p.pinion.inertia,
        );
        // Eq 24.
        dy.set_v(
            idx::GAMMA_G,
            (-f.shaft_torque_gear + f.mesh_torque_gear) / p.gear.inertia,
        );
        // Eq 25.
        dy.set_v(
            idx::GAMMA_2,
            (f.shaft_torque_gear - p.drive.brake_torque) / p.drive.output_inertia,
        );
        if self.options.stiff_bearings {
            for i in idx::PINION_X..=idx::GEAR_Y {
                dy.y[i] = 0.0;
                dy.set_v(i, 0.0);
            }
        } else {
            // Eqs 26–29.
            let (mp, mg) = (p.pinion.mass, p.gear.mass);
            dy.set_v(
                idx::PINION_X,
                (f.tooth_force_pinion[0] - f.bearing_force_pinion[0]) / mp,
            );
            dy.set_v(
                idx::PINION_Y,
                (f.tooth_force_pinion[1] - f.bearing_force_pinion[1]) / mp,
            );
            dy.set_v(
                idx::GEAR_X,
                (f.tooth_force_gear[0] - f.bearing_force_gear[0]) / mg,
            );
            dy.set_v(
                idx::GEAR_Y,
                (f.tooth_force_gear[1] - f.bearing_force_gear[1]) / mg,
            );
        }
        Ok(())
    }

    /// Kinetic energy plus the strain energy of the shafts and bearings [J] (the mesh strain
    /// energy belongs to the mesh model and is not included).
    pub fn mechanical_energy(&self, y: &State) -> f64 {
        let p = &self.params;
        let kinetic = 0.5
            * (p.drive.input_inertia * y.v(idx::GAMMA_1).powi(2)
                + p.pinion.inertia * y.v(idx::GAMMA_P).powi(2)
                + p.gear.inertia * y.v(idx::GAMMA_G).powi(2)
                + p.drive.output_inertia * y.v(idx::GAMMA_2).powi(2)
                + p.pinion.mass * (y.v(idx::PINION_X).powi(2) + y.v(idx::PINION_Y).powi(2))
                + p.gear.mass * (y.v(idx::GEAR_X).powi(2) + y.v(idx::GEAR_Y).powi(2)));
        let shafts = 0.5
            * (p.drive.input_stiffness * (y.q(idx::GAMMA_1) - y.q(idx::GAMMA_P)).powi(2)
                + p.drive.output_stiffness * (y.q(idx::GAMMA_G) - y.q(idx::GAMMA_2)).powi(2));
        let bearings = 0.5
            * (p.pinion.bearing_stiffness
                * (y.q(idx::PINION_X).powi(2) + y.q(idx::PINION_Y).powi(2))
                + p.gear.bearing_stiffness * (y.q(idx::GEAR_X).powi(2) + y.q(idx::GEAR_Y).powi(2)));
        kinetic + shafts + bearings
    }
}

/// Natural frequencies [rad/s] of the torsional chain J_1 – c_1 – (J_p + J_g/i²) – c_2/i² –
/// J_2/i² with the mesh taken as rigid (i = z_g/z_p), ascending and without the rigid-body mode:
/// the two low "external" modes of the paper. With [`InputDrive::ConstantSpeed`] the input is
/// held (J_1 → ∞).
pub fn external_mode_frequencies(params: &Params, input: &InputDrive) -> Result<Vec<f64>> {
    use nalgebra::{DMatrix, SymmetricEigen};
    let ratio = f64::from(params.gear.teeth) / f64::from(params.pinion.teeth);
    let c1 = params.drive.input_stiffness;
    let c2 = params.drive.output_stiffness / ratio.powi(2);
    let jm = params.pinion.inertia + params.gear.inertia / ratio.powi(2);
    let j1 = params.drive.input_inertia;
    let j2 = params.drive.output_inertia / ratio.powi(2);
    let (k, m): (DMatrix<f64>, Vec<f64>) = match input {
        InputDrive::Torque { .. } => (
            DMatrix::from_row_slice(3, 3, &[c1, -c1, 0.0, -c1, c1 + c2, -c2, 0.0, -c2, c2]),
            vec![j1, jm, j2],
        ),
        InputDrive::ConstantSpeed { .. } => (
            DMatrix::from_row_slice(2, 2, &[c1 + c2, -c2, -c2, c2]),
            vec![jm, j2],
        ),
    };
    if m.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(Error::out_of_range("inertia", format!("{m:?}"), "> 0"));
    }
    let n = m.len();
    let scaled = DMatrix::from_fn(n, n, |i, j| k[(i, j)] / (m[i] * m[j]).sqrt());
    let eig = SymmetricEigen::new(scaled);
    let mut w: Vec<f64> = eig
        .eigenvalues
        .iter()
        .filter(|l| **l > 1e-9 * (c1 + c2) / jm)
        .map(|l| l.sqrt())
        .collect();
    w.sort_by(|a, b| a.total_cmp(b));
    Ok(w)
}
