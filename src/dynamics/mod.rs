//! Equations of motion of the gear pair on elastic bearings (paper eqs 18–29) and their
//! fixed-step Runge–Kutta integration, stopping at the switches of the contact forces
//! ([`switching`]).
//!
//! # Degrees of freedom and frames
//! The state holds the eight coordinates of the paper's Fig. 3 and their velocities:
//! Γ_1, Γ_p, Γ_g, Γ_2 [rad] and δ_p,x, δ_p,y, δ_g,x, δ_g,y [m] (see [`State`]).
//! - World frame: x right, y up; pinion centre at (0, 0), gear centre at (a_0, 0). The pinion
//!   drives counter-clockwise, the gear turns clockwise; Γ_g > 0 turns the gear clockwise.
//! - Bearing frames (Fig. 4): pinion x_b = +y_world, y_b = −x_world; gear x_b = −y_world,
//!   y_b = +x_world. In them the tooth force F acts on both gears as (−F cos(α+τ), F sin(α+τ)),
//!   eqs 26–29; the normal and frictional bearing directions are those of eqs 39–40 with α = α_0.
//! - Contacts come from a [`crate::compliance::MeshForceModel`] at every evaluation of the
//!   right-hand side (no precomputed stiffness curve).
//!
//! # Modelling decisions (where the paper leaves a choice)
//! - **Mesh damping** acts only on a loaded contact (F_i > 0) and the total normal force is
//!   clamped, N_i = max(0, F_i + d·Δv_n,i), so that damping never pulls separating teeth
//!   together. N_i enters all of eqs 23–29 (the paper writes the damping term only in the
//!   torque equations 23–24; applying it to the bearings too makes the mesh force one force
//!   acting equal and opposite on the two teeth, which is what keeps d ≥ 0 dissipative).
//! - **Coulomb friction** μ·N_i·sign(Δv_f,i) with a *regularised sign*: sign(v) is replaced by
//!   clamp(v / v_ε, −1, 1) with the velocity scale v_ε = [`DynamicsOptions::friction_velocity_scale`]
//!   (default 0.01 m/s, a fraction of a percent of the sliding speeds at the slowest speed of the
//!   paper's sweep). A test shows that halving v_ε does not change the peak-to-peak forces.
//!   This also models sticking at the pitch point where the kinematic sliding speed passes zero.
//! - **Speed**: by default the input inertia is driven at constant speed, Γ_1 = Ω t
//!   ([`InputDrive::ConstantSpeed`]), so the mean pinion speed over any window equals Ω up to the
//!   bounded shaft twist. This replaces the input inertia J_1 by an infinite one; the two low
//!   "external" modes of the chain J_1–c_1–(J_p, J_g)–c_2–J_2 move from ≈ 111 and 2003 rad/s
//!   (free input, J_1 = 0.62 kg m²) to 78.2 and 2001.0 rad/s ([`external_mode_frequencies`]).
//!   The upper one (pinion and gear turning together against both shafts, J_2 nearly still) is
//!   practically unchanged; its damping comes only from d_1, d_2 (ζ ≈ 5e-3 for the paper's
//!   0.04 N m s), so its transients take ≈ 0.1 s per e-fold to die out, those of the lower one
//!   (ζ ≈ 4e-4) ≈ 32 s; the steady-state run therefore starts both on their forced response
//!   ([`crate::analysis::torsional_chain`]). Its mesh-frequency critical speed is
//!   2001/z_p rad/s = 956 rpm. [`InputDrive::Torque`] keeps J_1 free under a constant M_drive
//!   (used by the energy tests).
//! - **Back flanks** (the backlash closed; outside eqs 1–17): whenever no working flank is
//!   loaded, the mesh force model is also evaluated on the mirrored pair
//!   ([`crate::contact::BackFlankMirror`]: the world reflected in the line of centres, where the
//!   symmetric teeth's back flanks are working flanks), and its contacts are mapped back to the
//!   real frame (normal lever arms and τ reversed, α → π − α), after which eqs 20–29 apply
//!   unchanged; such contacts carry [`ContactForce::back_flank`]. A test shows a free rattle
//!   onto the back flanks conserving energy.
//! - **Stiff bearings** ([`DynamicsOptions::stiff_bearings`]) hold the four bearing
//!   coordinates at zero; the bearing force is then the sum of the tooth forces.

pub mod bearing_forces;
pub mod equations;
pub mod integrator;
pub mod reference_models;
pub mod stability;
pub mod state;
pub mod switching;

pub use bearing_forces::{BearingForce, BearingForces};
pub use equations::{
    external_mode_frequencies, ContactForce, DynamicsOptions, Forces, GearTrain, InputDrive,
};
pub use integrator::Rk4;
pub use state::State;
pub use switching::SwitchedRk4;
