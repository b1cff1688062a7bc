//! Gear geometry: the involute, rack generation of one gear, and the gear pair.
//!
//! - [`involute`]: the involute function and its inverse.
//! - [`basic`]: closed-form radii, working pressure angle, contact ratio ([`GearGeometry`], [`GearPair`]).
//! - [`profile`]: the rack-generated tooth outline (involute, trochoidal fillet, tip rounding) and
//!   the working flank by flank coordinate ([`ToothProfile`]).

pub mod basic;
pub mod involute;
pub mod profile;

pub use basic::{GearGeometry, GearPair, Member};
pub use profile::{rotate, FlankLimits, FlankPoint, ToothProfile};
