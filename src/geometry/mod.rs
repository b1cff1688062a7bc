//! Gear geometry: the involute, rack generation of one gear, and the gear pair.
//!
//! - [`involute`]: the involute function and its inverse.
//! - [`basic`]: closed-form radii, working pressure angle, contact ratio ([`GearGeometry`], [`GearPair`]).
//! - [`profile`]: the rack-generated tooth outline (involute, trochoidal fillet, tip rounding) and
//!   the working flank by flank coordinate ([`ToothProfile`]).
//! - [`modification`]: profile modifications (tip/root relief, a measured deviation) and
//!   manufacturing deviations (pitch, flank offsets, eccentricity) of a gear.

pub mod active_path;
pub mod basic;
pub mod involute;
pub mod modification;
pub mod profile;

pub use active_path::{active_path, active_start_roll_length, ActivePath};
pub use basic::{GearGeometry, GearPair, Member};
pub use modification::{FlankModification, Relief, ReliefShape};
pub use profile::{rotate, FlankLimits, FlankPoint, ToothProfile};
