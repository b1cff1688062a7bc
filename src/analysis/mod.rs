//! Analyses built on the solver: static mesh, steady-state run, speed sweep, modes (eqs 41–43),
//! friction estimate (eqs 44–47), spectra and their waterfall over a sweep, Campbell diagram,
//! dynamic factor beside ISO 6336-1.

pub mod campbell;
pub mod dynamic_factor;
pub mod events;
mod extremes;
pub mod friction_estimate;
pub mod iso_deviations;
pub mod mesh_model;
pub mod modes;
pub mod plausibility;
pub mod spectrum;
pub mod static_mesh;
pub mod steady_state;
pub mod sweep;
pub mod te_map;
pub mod torsional_chain;
pub mod waterfall;
