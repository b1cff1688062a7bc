//! Gear geometry: the involute, rack generation of one gear, and the gear pair.
//!
//! - [`involute`]: the involute function and its inverse.
//! - [`basic`]: closed-form radii, working pressure angle, contact ratio ([`GearGeometry`], [`GearPair`]).

pub mod basic;
pub mod involute;

pub use basic::{GearGeometry, GearPair, Member};
